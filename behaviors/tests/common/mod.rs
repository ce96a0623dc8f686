//! Test nodes modelled on BT.CPP's own test fixtures (`ConditionTestNode`,
//! `AsyncActionTest`, `SyncActionTest`): their result can be changed between
//! ticks, and they count ticks and halts.

#![allow(dead_code)]

use std::sync::{Arc, Mutex};
use std::time::Duration;

use handsight_behaviors::tree::leaves::StatefulAction;
use handsight_behaviors::tree::{
    NodeError, NodeStatus, Registry, SimClock, TickCtx, TransitionLog, Tree,
};

/// What a test node does, shared with the test that drives it.
#[derive(Debug)]
pub struct ProbeState {
    /// What the node returns when it finishes.
    pub result: NodeStatus,
    /// How long an asynchronous node runs (tree time) before finishing.
    pub duration: Duration,
    /// Ticks received.
    pub ticks: usize,
    /// Halts received while running.
    pub halts: usize,
}

/// A handle to a test node's state.
#[derive(Clone, Debug)]
pub struct Probe(pub Arc<Mutex<ProbeState>>);

impl Probe {
    pub fn new(result: NodeStatus, duration_ms: u64) -> Self {
        Probe(Arc::new(Mutex::new(ProbeState {
            result,
            duration: Duration::from_millis(duration_ms),
            ticks: 0,
            halts: 0,
        })))
    }
    pub fn set_result(&self, r: NodeStatus) {
        self.0.lock().unwrap().result = r;
    }
    pub fn ticks(&self) -> usize {
        self.0.lock().unwrap().ticks
    }
    pub fn halts(&self) -> usize {
        self.0.lock().unwrap().halts
    }
}

struct AsyncTest {
    probe: Probe,
    done_at: Duration,
}

impl StatefulAction for AsyncTest {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut s = self.probe.0.lock().unwrap();
        s.ticks += 1;
        if s.duration.is_zero() {
            return Ok(s.result);
        }
        self.done_at = ctx.now() + s.duration;
        Ok(NodeStatus::Running)
    }
    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut s = self.probe.0.lock().unwrap();
        s.ticks += 1;
        Ok(if ctx.now() >= self.done_at {
            s.result
        } else {
            NodeStatus::Running
        })
    }
    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {
        self.probe.0.lock().unwrap().halts += 1;
    }
}

/// Registers a condition `id` whose result the probe sets.
pub fn condition(reg: &mut Registry, id: &str, result: NodeStatus) -> Probe {
    let probe = Probe::new(result, 0);
    let p = probe.clone();
    reg.register_condition(id, vec![], "test condition", move |_| {
        let p = p.clone();
        Ok(move |_: &mut TickCtx<'_>| {
            let mut s = p.0.lock().unwrap();
            s.ticks += 1;
            Ok(s.result == NodeStatus::Success)
        })
    })
    .unwrap();
    probe
}

/// Registers a synchronous action `id`.
pub fn sync_action(reg: &mut Registry, id: &str, result: NodeStatus) -> Probe {
    let probe = Probe::new(result, 0);
    let p = probe.clone();
    reg.register_sync_action(id, vec![], "test action", move |_| {
        let p = p.clone();
        Ok(move |_: &mut TickCtx<'_>| {
            let mut s = p.0.lock().unwrap();
            s.ticks += 1;
            Ok(s.result == NodeStatus::Success)
        })
    })
    .unwrap();
    probe
}

/// Registers an asynchronous action `id` that runs for `ms` of tree time.
pub fn async_action(reg: &mut Registry, id: &str, ms: u64, result: NodeStatus) -> Probe {
    let probe = Probe::new(result, ms);
    let p = probe.clone();
    reg.register_stateful_action(id, vec![], "test async action", move |_| {
        Ok(AsyncTest {
            probe: p.clone(),
            done_at: Duration::ZERO,
        })
    })
    .unwrap();
    probe
}

/// Wraps a tree body in a BT.CPP v4 document.
pub fn doc(body: &str) -> String {
    format!(r#"<root BTCPP_format="4"><BehaviorTree ID="Main">{body}</BehaviorTree></root>"#)
}

/// Ticks once at tree time `ms`.
pub fn tick_at(tree: &mut Tree, ms: u64) -> NodeStatus {
    tree.set_time(Duration::from_millis(ms));
    tree.tick_once().expect("tick")
}

/// The status of the node whose name is `name`.
pub fn status_of(tree: &Tree, name: &str) -> NodeStatus {
    let mut found = None;
    tree.root().visit(0, &mut |n, _| {
        if n.name() == name {
            found = Some(n.status());
        }
    });
    found.unwrap_or_else(|| panic!("no node named {name}"))
}

/// Every node's status is IDLE.
pub fn all_idle(tree: &Tree) -> bool {
    let mut ok = true;
    tree.root()
        .visit(0, &mut |n, _| ok &= n.status() == NodeStatus::Idle);
    ok
}

/// A shared transition log attached to the tree.
pub fn observe(tree: &mut Tree) -> Arc<Mutex<TransitionLog>> {
    let log = TransitionLog::shared();
    tree.add_observer(log.clone());
    log
}

/// A simulated clock for `tick_while_running`.
pub fn sim() -> SimClock {
    SimClock::new()
}
