//! The benchmark tree: about 1,000 nodes mixing sequences, fallbacks,
//! reactive nodes, decorators, conditions and actions, where about half of
//! the leaves flip their result at every tick. Shared by the tick bench and
//! the allocation test.

#![allow(dead_code)]

use handsight_behaviors::tree::leaves::StatefulAction;
use handsight_behaviors::tree::{NodeError, NodeStatus, Registry, TickCtx};

/// A condition whose result flips at every tick.
struct Flip {
    ticks: u64,
}

/// An action that runs for one tick, then succeeds.
struct Work;

impl StatefulAction for Work {
    fn on_start(&mut self, _ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(NodeStatus::Running)
    }
    fn on_running(&mut self, _ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        Ok(NodeStatus::Success)
    }
    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {}
}

/// Registers `Flip`, `Steady` and `Work`.
pub fn register(reg: &mut Registry) {
    reg.register_condition("Flip", vec![], "flips every tick", |_| {
        let mut flip = Flip { ticks: 0 };
        Ok(move |_: &mut TickCtx<'_>| {
            flip.ticks += 1;
            Ok(flip.ticks.is_multiple_of(2))
        })
    })
    .unwrap();
    reg.register_condition("Steady", vec![], "always true", |_| {
        Ok(|_: &mut TickCtx<'_>| Ok(true))
    })
    .unwrap();
    reg.register_stateful_action("Work", vec![], "runs one tick", |_| Ok(Work))
        .unwrap();
}

/// One block of 13 nodes: 6 leaves, of which the 3 `Flip` conditions change result every tick and `Work` runs and finishes on alternate ticks.
const BLOCK: &str = r#"
<Sequence>
  <ForceSuccess>
    <ReactiveFallback>
      <Flip/>
      <Work/>
    </ReactiveFallback>
  </ForceSuccess>
  <Fallback>
    <Inverter><Flip/></Inverter>
    <Steady/>
  </Fallback>
  <ReactiveSequence>
    <Steady/>
    <RetryUntilSuccessful num_attempts="2"><Flip/></RetryUntilSuccessful>
  </ReactiveSequence>
</Sequence>"#;

/// Nodes in one block.
pub const BLOCK_NODES: usize = 13;

/// A tree of `blocks` blocks under a `Parallel` root that waits for all.
pub fn tree_xml(blocks: usize) -> String {
    let mut xml = String::from(
        r#"<root BTCPP_format="4"><BehaviorTree ID="Bench"><Parallel success_count="-1" failure_count="-1">"#,
    );
    for _ in 0..blocks {
        xml.push_str(BLOCK);
    }
    xml.push_str("</Parallel></BehaviorTree></root>");
    xml
}
