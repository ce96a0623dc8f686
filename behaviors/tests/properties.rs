//! Properties over random trees of built-in nodes and test leaves:
//! after any sequence of ticks followed by a halt, no node is left RUNNING
//! and every leaf that was running was halted exactly once; and no input,
//! however malformed, makes the XML loader panic.

use std::sync::{Arc, Mutex};
use std::time::Duration;

use handsight_behaviors::tree::leaves::StatefulAction;
use handsight_behaviors::tree::{NodeError, NodeStatus, Registry, TickCtx, TreeDocument};
use proptest::prelude::*;

/// The world of the test leaves: per leaf, the result it will give.
#[derive(Default)]
struct World {
    results: Vec<bool>,
    running: Vec<bool>,
    double_halts: usize,
}

struct Leaf {
    /// The leaf type: which result it gives.
    index: usize,
    /// This instance's slot in `World::running`.
    instance: usize,
    world: Arc<Mutex<World>>,
    done_at: Duration,
    duration: Duration,
}

impl StatefulAction for Leaf {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut w = self.world.lock().unwrap();
        if self.duration.is_zero() {
            return Ok(status_of(w.results[self.index]));
        }
        w.running[self.instance] = true;
        self.done_at = ctx.now() + self.duration;
        Ok(NodeStatus::Running)
    }
    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut w = self.world.lock().unwrap();
        if ctx.now() >= self.done_at {
            w.running[self.instance] = false;
            return Ok(status_of(w.results[self.index]));
        }
        Ok(NodeStatus::Running)
    }
    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {
        let mut w = self.world.lock().unwrap();
        if !w.running[self.instance] {
            w.double_halts += 1;
        }
        w.running[self.instance] = false;
    }
}

fn status_of(ok: bool) -> NodeStatus {
    if ok {
        NodeStatus::Success
    } else {
        NodeStatus::Failure
    }
}

const LEAVES: usize = 6;

fn registry(world: &Arc<Mutex<World>>) -> Registry {
    let mut reg = Registry::with_builtins();
    for i in 0..LEAVES {
        let w = world.clone();
        // Leaves 0..3 finish at once, 3..6 run for 10, 20, 30 ms.
        let duration = Duration::from_millis(if i < 3 { 0 } else { 10 * (i as u64 - 2) });
        reg.register_stateful_action(&format!("L{i}"), vec![], "test leaf", move |_| {
            let instance = {
                let mut world = w.lock().unwrap();
                world.running.push(false);
                world.running.len() - 1
            };
            Ok(Leaf {
                index: i,
                instance,
                world: w.clone(),
                done_at: Duration::ZERO,
                duration,
            })
        })
        .unwrap();
    }
    reg
}

fn tree_xml() -> impl Strategy<Value = String> {
    let leaf = (0..LEAVES).prop_map(|i| format!("<L{i}/>"));
    leaf.prop_recursive(4, 40, 4, |inner| {
        let children = prop::collection::vec(inner.clone(), 1..4).prop_map(|v| v.concat());
        let two_or_three = prop::collection::vec(inner.clone(), 2..4).prop_map(|v| v.concat());
        prop_oneof![
            children
                .clone()
                .prop_map(|c| format!("<Sequence>{c}</Sequence>")),
            children
                .clone()
                .prop_map(|c| format!("<SequenceWithMemory>{c}</SequenceWithMemory>")),
            children
                .clone()
                .prop_map(|c| format!("<Fallback>{c}</Fallback>")),
            children
                .clone()
                .prop_map(|c| format!("<ReactiveSequence>{c}</ReactiveSequence>")),
            children
                .clone()
                .prop_map(|c| format!("<ReactiveFallback>{c}</ReactiveFallback>")),
            children
                .clone()
                .prop_map(|c| format!("<Parallel success_count=\"1\">{c}</Parallel>")),
            children.prop_map(|c| format!("<ParallelAll>{c}</ParallelAll>")),
            two_or_three
                .clone()
                .prop_map(|c| format!("<IfThenElse>{c}</IfThenElse>")),
            two_or_three.prop_map(|c| format!("<WhileDoElse>{c}</WhileDoElse>")),
            inner
                .clone()
                .prop_map(|c| format!("<Inverter>{c}</Inverter>")),
            inner.clone().prop_map(|c| format!(
                "<RetryUntilSuccessful num_attempts=\"2\">{c}</RetryUntilSuccessful>"
            )),
            inner
                .clone()
                .prop_map(|c| format!("<Repeat num_cycles=\"2\">{c}</Repeat>")),
            inner
                .clone()
                .prop_map(|c| format!("<Timeout msec=\"15\">{c}</Timeout>")),
            inner
                .clone()
                .prop_map(|c| format!("<Delay delay_msec=\"5\">{c}</Delay>")),
            inner
                .clone()
                .prop_map(|c| format!("<KeepRunningUntilFailure>{c}</KeepRunningUntilFailure>")),
            inner
                .clone()
                .prop_map(|c| format!("<RunOnce>{c}</RunOnce>")),
            inner.prop_map(|c| format!("<ForceSuccess _while=\"go\">{c}</ForceSuccess>")),
        ]
    })
}

proptest! {
    // A fixed seed: every run (CI included) tries the same cases.
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261222),
        ..ProptestConfig::default()
    })]

    #[test]
    fn halt_leaves_nothing_running(
        body in tree_xml(),
        steps in prop::collection::vec((prop::collection::vec(any::<bool>(), LEAVES), any::<bool>()), 1..12),
    ) {
        let world = Arc::new(Mutex::new(World {
            results: vec![true; LEAVES],
            running: Vec::new(),
            double_halts: 0,
        }));
        let reg = registry(&world);
        let xml = format!(
            r#"<root BTCPP_format="4"><BehaviorTree ID="M"><Sequence><Script code="go := true"/>{body}</Sequence></BehaviorTree></root>"#
        );
        let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
        for (k, (results, go)) in steps.iter().enumerate() {
            world.lock().unwrap().results = results.clone();
            tree.blackboard().set("go", *go).unwrap();
            tree.set_time(Duration::from_millis(7 * k as u64));
            // A tick may fail (two running children of a reactive node is an
            // error, as in BT.CPP); the halt below must clean up regardless.
            let _ = tree.tick_once();
        }
        tree.halt().unwrap();
        let mut running = Vec::new();
        tree.root().visit(0, &mut |n, _| {
            if n.status() != NodeStatus::Idle {
                running.push(format!("{} {}", n.path(), n.status()));
            }
        });
        prop_assert!(running.is_empty(), "not idle after halt: {:?}\n{}", running, xml);
        let w = world.lock().unwrap();
        prop_assert_eq!(w.double_halts, 0, "a leaf was halted while not running");
        prop_assert!(w.running.iter().all(|r| !r), "a running leaf was never halted: {:?}", w.running);
    }

    #[test]
    fn malformed_xml_never_panics(
        cut in 0usize..400,
        insert in "[<>/=\"{}@ a-zA-Z0-9_]{0,12}",
        at in 0usize..400,
    ) {
        let reg = Registry::with_builtins();
        let valid = r#"<root BTCPP_format="4" main_tree_to_execute="M"><BehaviorTree ID="M"><Sequence name="s"><Script code="x := 1"/><SubTree ID="S" v="{x}"/><Timeout msec="10"><Sleep msec="5"/></Timeout></Sequence></BehaviorTree><BehaviorTree ID="S"><ScriptCondition code="v == 1"/></BehaviorTree></root>"#;
        let mut text: String = valid.chars().take(cut.max(1)).collect();
        let at = at.min(text.len());
        let at = (0..=at).rev().find(|i| text.is_char_boundary(*i)).unwrap_or(0);
        text.insert_str(at, &insert);
        let doc = TreeDocument::from_str(&text, "fuzz.xml", std::path::Path::new("."));
        let _ = reg.check(&doc);
        if let Ok(mut tree) = reg.create_tree(&doc, None, Default::default()) {
            for k in 0..5 {
                tree.set_time(Duration::from_millis(k * 3));
                if tree.tick_once().is_err() {
                    break;
                }
            }
            tree.halt().unwrap();
        }
    }
}
