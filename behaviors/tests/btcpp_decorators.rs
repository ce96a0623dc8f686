//! Decorator cases from BehaviorTree.CPP's `tests/gtest_decorator.cpp`.

mod common;

use std::time::Duration;

use common::*;
use handsight_behaviors::tree::{NodeStatus, Registry};

use NodeStatus::{Failure, Running, Skipped, Success};

/// The issue's case 2, BT.CPP `RetryTest.RetryTestA`: RetryUntilSuccessful(3)
/// over a failing child gives FAILURE after three child ticks; with a
/// succeeding child, SUCCESS after one.
#[test]
fn retry_test_a() {
    let mut reg = Registry::with_builtins();
    let action = sync_action(&mut reg, "A", Failure);
    let xml = doc(r#"<RetryUntilSuccessful num_attempts="3"><A/></RetryUntilSuccessful>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Failure);
    assert_eq!(action.ticks(), 3);
    action.set_result(Success);
    assert_eq!(tick_at(&mut tree, 10), Success);
    assert_eq!(action.ticks(), 4);
}

/// The RUNNING + wake-up that BT.CPP's RetryNode returns between synchronous
/// attempts: one exact tick runs one attempt.
#[test]
fn retry_yields_between_synchronous_attempts() {
    let mut reg = Registry::with_builtins();
    let action = sync_action(&mut reg, "A", Failure);
    let xml = doc(r#"<RetryUntilSuccessful num_attempts="3"><A/></RetryUntilSuccessful>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tree.tick_exactly_once().unwrap(), Running);
    assert_eq!(action.ticks(), 1);
    assert_eq!(tree.tick_exactly_once().unwrap(), Running);
    assert_eq!(tree.tick_exactly_once().unwrap(), Failure);
    assert_eq!(action.ticks(), 3);
}

/// BT.CPP `RepeatTest.RepeatTestA` and `RepeatTestAsync`.
#[test]
fn repeat_test() {
    let mut reg = Registry::with_builtins();
    let sync = sync_action(&mut reg, "S", Success);
    let xml = doc(r#"<Repeat num_cycles="3"><S/></Repeat>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    assert_eq!(sync.ticks(), 3);
    sync.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 10), Failure);
    assert_eq!(sync.ticks(), 4);

    let asynchronous = async_action(&mut reg, "A", 20, Success);
    let xml = doc(r#"<Repeat num_cycles="2"><A/></Repeat>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    let (status, ticks) = tree
        .tick_while_running(&mut sim(), Duration::from_millis(10), Some(100))
        .unwrap();
    assert_eq!(status, Success);
    assert_eq!(
        ticks, 5,
        "2 x (start + one tick per 10 ms of 20 ms) and the end"
    );
    assert_eq!(asynchronous.halts(), 0);
}

/// The issue's case 3, BT.CPP `DeadlineTest.DeadlineTriggeredTest`:
/// Timeout(100 ms) over a 150 ms action fails on the first tick at or after
/// 100 ms, with the child halted.
#[test]
fn deadline_triggered() {
    let mut reg = Registry::with_builtins();
    let action = async_action(&mut reg, "A", 150, Success);
    let xml = doc(r#"<Timeout msec="100"><A/></Timeout>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    for t in (0..100).step_by(10) {
        assert_eq!(tick_at(&mut tree, t), Running, "at {t} ms");
    }
    assert_eq!(tick_at(&mut tree, 100), Failure);
    assert_eq!(action.halts(), 1);
    assert!(all_idle(&tree));
}

/// BT.CPP `DeadlineTest.DeadlineNotTriggeredTest`.
#[test]
fn deadline_not_triggered() {
    let mut reg = Registry::with_builtins();
    let action = async_action(&mut reg, "A", 50, Success);
    let xml = doc(r#"<Timeout msec="100"><A/></Timeout>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(tick_at(&mut tree, 50), Success);
    assert_eq!(action.halts(), 0);
}

/// BT.CPP `Decorator.DelayWithXML`: the child is not ticked before the delay.
#[test]
fn delay_waits_before_the_child() {
    let mut reg = Registry::with_builtins();
    let action = sync_action(&mut reg, "A", Success);
    let xml = doc(r#"<Delay delay_msec="50"><A/></Delay>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(tick_at(&mut tree, 40), Running);
    assert_eq!(action.ticks(), 0);
    assert_eq!(tick_at(&mut tree, 50), Success);
    assert_eq!(action.ticks(), 1);
}

/// BT.CPP `Decorator.RunOnce`: the child runs once, then the node is skipped
/// (or repeats the result with then_skip="false").
#[test]
fn run_once() {
    let mut reg = Registry::with_builtins();
    let action = sync_action(&mut reg, "A", Success);
    let xml = doc(r#"<Sequence><RunOnce><A/></RunOnce><AlwaysSuccess/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    for t in 0..5 {
        assert_eq!(tick_at(&mut tree, t * 10), Success);
    }
    assert_eq!(action.ticks(), 1);
    let xml = doc(r#"<RunOnce then_skip="false"><A/></RunOnce>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    action.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 0), Failure);
    action.set_result(Success);
    assert_eq!(tick_at(&mut tree, 10), Failure, "the first result again");
    assert_eq!(action.ticks(), 2);
}

/// BT.CPP `Decorator` cases for Inverter, ForceSuccess, ForceFailure.
#[test]
fn inverter_and_force() {
    let mut reg = Registry::with_builtins();
    let _s = sync_action(&mut reg, "S", Success);
    let _f = sync_action(&mut reg, "F", Failure);
    let run = async_action(&mut reg, "R", 100, Success);
    let cases = [
        ("<Inverter><S/></Inverter>", Failure),
        ("<Inverter><F/></Inverter>", Success),
        ("<ForceSuccess><F/></ForceSuccess>", Success),
        ("<ForceFailure><S/></ForceFailure>", Failure),
        ("<Inverter><R/></Inverter>", Running),
        ("<Inverter><S _skipIf=\"true\"/></Inverter>", Skipped),
    ];
    for (body, expected) in cases {
        let mut tree = reg.create_tree_from_text(&doc(body), None).unwrap();
        assert_eq!(tick_at(&mut tree, 0), expected, "{body}");
    }
    assert_eq!(run.halts(), 0);
}

/// BT.CPP `Decorator.KeepRunningUntilFailure`.
#[test]
fn keep_running_until_failure() {
    let mut reg = Registry::with_builtins();
    let action = sync_action(&mut reg, "A", Success);
    let xml = doc("<KeepRunningUntilFailure><A/></KeepRunningUntilFailure>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(tick_at(&mut tree, 10), Running);
    action.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 20), Failure);
    assert_eq!(action.ticks(), 3);
}

/// BT.CPP `SleepTest` (gtest_sleep): Sleep waits on the tree's clock.
#[test]
fn sleep_uses_tree_time() {
    let reg = Registry::with_builtins();
    let xml = doc(r#"<Sequence><Sleep msec="100"/><AlwaysSuccess/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    let (status, ticks) = tree
        .tick_while_running(&mut sim(), Duration::from_millis(10), None)
        .unwrap();
    assert_eq!(status, Success);
    assert_eq!(ticks, 11);
    assert_eq!(tree.time(), Duration::from_millis(100));
}
