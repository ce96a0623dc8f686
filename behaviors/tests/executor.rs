//! The executor: several trees ticked from one loop at a fixed period
//! against an explicit clock, with wake-ups.

mod common;

use std::sync::{Arc, Mutex};
use std::time::Duration;

use common::*;
use handsight_behaviors::tree::{
    Executor, NodeStatus, Observer, Registry, SimClock, Transition, WallClock,
};

#[test]
fn several_trees_tick_from_one_loop_on_the_simulated_clock() {
    let reg = Registry::with_builtins();
    let fast = reg
        .create_tree_from_text(&doc(r#"<Sleep msec="30"/>"#), None)
        .unwrap();
    let slow = reg
        .create_tree_from_text(
            &doc(r#"<Sequence><Sleep msec="100"/><AlwaysFailure/></Sequence>"#),
            None,
        )
        .unwrap();
    let mut exec = Executor::new(Box::new(SimClock::new()), Duration::from_millis(10));
    exec.add("fast", fast);
    exec.add("slow", slow);
    exec.run(None).unwrap();
    let tasks = exec.tasks();
    assert_eq!((tasks[0].status, tasks[0].ticks), (NodeStatus::Success, 4));
    assert_eq!((tasks[1].status, tasks[1].ticks), (NodeStatus::Failure, 11));
    assert_eq!(exec.ticks(), 11);
    assert_eq!(exec.now(), Duration::from_millis(100));
}

#[test]
fn max_ticks_stops_and_halt_all_cleans_up() {
    let mut reg = Registry::with_builtins();
    let action = async_action(&mut reg, "Work", 10_000, NodeStatus::Success);
    let tree = reg.create_tree_from_text(&doc("<Work/>"), None).unwrap();
    let mut exec = Executor::new(Box::new(SimClock::new()), Duration::from_millis(10));
    exec.add("work", tree);
    exec.run(Some(5)).unwrap();
    assert_eq!(exec.tasks()[0].status, NodeStatus::Running);
    exec.halt_all().unwrap();
    assert_eq!(action.halts(), 1);
}

/// Records the time of each transition.
struct Times(Arc<Mutex<Vec<Duration>>>);

impl Observer for Times {
    fn on_transition(&mut self, t: &Transition<'_>) {
        self.0.lock().unwrap().push(t.time);
    }
}

#[test]
fn a_wake_up_ticks_again_without_advancing_simulated_time() {
    let mut reg = Registry::with_builtins();
    let flaky = sync_action(&mut reg, "Flaky", NodeStatus::Failure);
    let mut tree = reg
        .create_tree_from_text(
            &doc(r#"<RetryUntilSuccessful num_attempts="5"><Flaky/></RetryUntilSuccessful>"#),
            None,
        )
        .unwrap();
    let times = Arc::new(Mutex::new(Vec::new()));
    tree.add_observer(Times(times.clone()));
    let mut exec = Executor::new(Box::new(SimClock::new()), Duration::from_millis(10));
    exec.add("retry", tree);
    exec.run(None).unwrap();
    assert_eq!(exec.tasks()[0].status, NodeStatus::Failure);
    assert_eq!(flaky.ticks(), 5);
    assert_eq!(exec.ticks(), 1, "every attempt ran within the first period");
    assert!(times.lock().unwrap().iter().all(|t| t.is_zero()));
}

#[test]
fn wall_clock_executor_runs_in_real_time() {
    let reg = Registry::with_builtins();
    let tree = reg
        .create_tree_from_text(&doc(r#"<Sleep msec="30"/>"#), None)
        .unwrap();
    let mut exec = Executor::new(Box::new(WallClock::new()), Duration::from_millis(5));
    exec.add("sleep", tree);
    exec.run(Some(10_000)).unwrap();
    assert_eq!(exec.tasks()[0].status, NodeStatus::Success);
    assert!(exec.now() >= Duration::from_millis(30));
}
