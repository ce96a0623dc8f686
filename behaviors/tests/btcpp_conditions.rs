//! Pre- and post-condition cases from BehaviorTree.CPP's
//! `tests/gtest_preconditions.cpp` and `tests/gtest_postconditions.cpp`.

mod common;

use common::*;
use handsight_behaviors::tree::{NodeStatus, Registry, Value};

use NodeStatus::{Failure, Running, Success};

/// The issue's case 5, BT.CPP `Preconditions.WhileCallsOnHalt`: `_while`
/// turning false halts the running node, runs `_onHalted`, and the node
/// returns SKIPPED (so its parent Sequence goes on).
#[test]
fn while_calls_on_halt() {
    let mut reg = Registry::with_builtins();
    let action = async_action(&mut reg, "KeepRunning", 10_000, Success);
    let xml = doc(r#"<Sequence>
             <Script code="A := 1; B := 0"/>
             <KeepRunning _while="A == 1" _onHalted="B = 69"/>
           </Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    tree.blackboard().set("A", 0i64).unwrap();
    assert_eq!(
        tick_at(&mut tree, 10),
        Success,
        "the skipped child lets the Sequence succeed"
    );
    assert_eq!(action.halts(), 1);
    assert_eq!(tree.blackboard().get("B"), Some(Value::Int(69)));
    assert!(all_idle(&tree));
}

/// BT.CPP `Preconditions.Basic`: `_failureIf`, `_successIf` and `_skipIf`
/// decide instead of the node, which is not ticked.
#[test]
fn preconditions_basic() {
    let mut reg = Registry::with_builtins();
    let a = sync_action(&mut reg, "A", Success);
    let xml = doc(r#"<Sequence>
             <Script code="counter := 1"/>
             <A _skipIf="counter == 1"/>
             <A _successIf="counter == 1" name="A2"/>
             <ForceSuccess><A _failureIf="counter == 1" name="A3"/></ForceSuccess>
             <A _skipIf="counter == 2" name="A4"/>
           </Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    assert_eq!(a.ticks(), 1, "only A4 is ticked");
    let xml = doc(r#"<Sequence><Script code="x := 3"/><A _failureIf="x > 2"/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Failure);
}

/// BT.CPP `Preconditions.Issue585`-style: pre-conditions are checked only
/// when a node starts from IDLE, not while it runs (except `_while`).
#[test]
fn preconditions_checked_only_when_starting() {
    let mut reg = Registry::with_builtins();
    let a = async_action(&mut reg, "A", 50, Success);
    let xml = doc(r#"<Sequence><Script code="stop := false"/><A _failureIf="stop"/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    tree.blackboard().set("stop", true).unwrap();
    assert_eq!(tick_at(&mut tree, 50), Success);
    assert_eq!(a.halts(), 0);
}

/// BT.CPP `PostConditions.BasicTest`: `_onSuccess`, `_onFailure` and `_post`
/// run when the node finishes.
#[test]
fn postconditions_basic() {
    let mut reg = Registry::with_builtins();
    let _ok = sync_action(&mut reg, "Ok", Success);
    let _bad = sync_action(&mut reg, "Bad", Failure);
    let xml = doc(r#"<Sequence>
             <Script code="A := 0; B := 0; C := 0; D := 0"/>
             <Ok _onSuccess="A = 42" _onFailure="A = 13"/>
             <ForceSuccess><Bad _onSuccess="B = 42" _onFailure="B = 13" _post="C = 7"/></ForceSuccess>
             <Sleep msec="20" _post="D = D + 1"/>
           </Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(
        tree.blackboard().get("D"),
        Some(Value::Int(0)),
        "_post waits for the end"
    );
    assert_eq!(tick_at(&mut tree, 20), Success);
    let bb = tree.blackboard();
    assert_eq!(bb.get("A"), Some(Value::Int(42)));
    assert_eq!(bb.get("B"), Some(Value::Int(13)));
    assert_eq!(bb.get("C"), Some(Value::Int(7)));
    assert_eq!(bb.get("D"), Some(Value::Int(1)));
}

/// BT.CPP `Preconditions.ScriptCondition` / `Enums`: a ScriptCondition with
/// a registered enum.
#[test]
fn script_condition_with_enums() {
    let mut reg = Registry::with_builtins();
    reg.register_enum("SLIDING", 0);
    reg.register_enum("APPROPRIATE", 1);
    let xml = doc(r#"<Sequence>
             <Script code="state := APPROPRIATE"/>
             <ScriptCondition code="state == APPROPRIATE &amp;&amp; state != SLIDING"/>
           </Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
}

/// A runtime script error is an error of the tree naming the node.
#[test]
fn script_runtime_error_names_the_node() {
    let reg = Registry::with_builtins();
    let xml = doc(r#"<Sequence><Script name="bump" code="missing = 1"/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    tree.set_time(std::time::Duration::ZERO);
    let err = tree.tick_once().unwrap_err().to_string();
    assert!(err.contains("Main/Sequence/bump"), "{err}");
}
