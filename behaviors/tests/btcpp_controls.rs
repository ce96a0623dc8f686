//! Control-node cases from BehaviorTree.CPP's `tests/gtest_sequence.cpp`,
//! `gtest_fallback.cpp`, `gtest_reactive.cpp`, `gtest_parallel.cpp`,
//! `gtest_if_then_else.cpp`, `gtest_while_do_else.cpp` and `gtest_switch.cpp`.

mod common;

use common::*;
use handsight_behaviors::tree::{NodeStatus, Registry};

use NodeStatus::{Failure, Idle, Running, Skipped, Success};

/// BT.CPP `ComplexSequenceTest.ComplexSequenceConditions2ToFalse` (and the
/// issue's case 1): ReactiveSequence[Sequence[C1, C2], A1 (async, 100 ms)].
#[test]
fn complex_sequence_condition_2_to_false() {
    let mut reg = Registry::with_builtins();
    let _c1 = condition(&mut reg, "C1", Success);
    let c2 = condition(&mut reg, "C2", Success);
    let a1 = async_action(&mut reg, "A1", 100, Success);
    let xml = doc("<ReactiveSequence><Sequence><C1/><C2/></Sequence><A1/></ReactiveSequence>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    let log = observe(&mut tree);
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(status_of(&tree, "A1"), Running);
    c2.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 10), Failure);
    assert_eq!(a1.halts(), 1, "A1 is halted");
    assert!(all_idle(&tree), "every node is IDLE after the failure");
    let log = log.lock().unwrap();
    let a1_changes: Vec<_> = log
        .records
        .iter()
        .filter(|r| r.path.ends_with("/A1"))
        .map(|r| (r.previous, r.new))
        .collect();
    assert_eq!(a1_changes, vec![(Idle, Running), (Running, Idle)]);
}

/// BT.CPP `ComplexSequenceTest.ComplexSequenceConditions1ToFalse`.
#[test]
fn complex_sequence_condition_1_to_false() {
    let mut reg = Registry::with_builtins();
    let c1 = condition(&mut reg, "C1", Success);
    let c2 = condition(&mut reg, "C2", Success);
    let a1 = async_action(&mut reg, "A1", 100, Success);
    let xml = doc("<ReactiveSequence><Sequence><C1/><C2/></Sequence><A1/></ReactiveSequence>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    c1.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 10), Failure);
    assert_eq!(c2.ticks(), 1, "C2 is not ticked after C1 fails");
    assert_eq!(a1.halts(), 1);
    assert!(all_idle(&tree));
}

/// BT.CPP `SimpleSequenceTest.ConditionTurnToFalse`: a plain Sequence does
/// not re-check a condition before a running action.
#[test]
fn simple_sequence_condition_turn_to_false() {
    let mut reg = Registry::with_builtins();
    let c = condition(&mut reg, "C", Success);
    let a = async_action(&mut reg, "A", 100, Success);
    let xml = doc("<Sequence><C/><A/></Sequence>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    c.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 10), Running);
    assert_eq!(c.ticks(), 1);
    assert_eq!(tick_at(&mut tree, 100), Success);
    assert_eq!(a.halts(), 0);
    assert!(all_idle(&tree));
}

/// BT.CPP `SequenceTripleActionTest`: three actions run one after another.
#[test]
fn sequence_triple_action() {
    let mut reg = Registry::with_builtins();
    let a1 = async_action(&mut reg, "A1", 20, Success);
    let a2 = async_action(&mut reg, "A2", 20, Success);
    let a3 = async_action(&mut reg, "A3", 20, Success);
    let mut tree = reg
        .create_tree_from_text(&doc("<Sequence><A1/><A2/><A3/></Sequence>"), None)
        .unwrap();
    let mut status = Running;
    let mut t = 0;
    while status == Running {
        status = tick_at(&mut tree, t);
        t += 10;
    }
    assert_eq!(status, Success);
    assert!(a1.ticks() >= 2 && a2.ticks() >= 2 && a3.ticks() >= 2);
}

/// BT.CPP `SequenceWithMemoryTest.ConditionTurnToFalse` and
/// `Action2FailureTest`: after a failure the sequence resumes at the child
/// that failed, not at the start.
#[test]
fn sequence_with_memory_resumes_at_failed_child() {
    let mut reg = Registry::with_builtins();
    let c = condition(&mut reg, "C", Success);
    let a1 = sync_action(&mut reg, "A1", Success);
    let a2 = sync_action(&mut reg, "A2", Failure);
    let mut tree = reg
        .create_tree_from_text(
            &doc("<SequenceWithMemory><C/><A1/><A2/></SequenceWithMemory>"),
            None,
        )
        .unwrap();
    assert_eq!(tick_at(&mut tree, 0), Failure);
    assert_eq!((c.ticks(), a1.ticks(), a2.ticks()), (1, 1, 1));
    a2.set_result(Success);
    assert_eq!(tick_at(&mut tree, 10), Success);
    assert_eq!((c.ticks(), a1.ticks(), a2.ticks()), (1, 1, 2));
}

/// BT.CPP `SimpleFallbackTest.ConditionTrue`: the first success ends it.
#[test]
fn simple_fallback_condition_true() {
    let mut reg = Registry::with_builtins();
    let _c = condition(&mut reg, "C", Success);
    let a = async_action(&mut reg, "A", 100, Success);
    let mut tree = reg
        .create_tree_from_text(&doc("<Fallback><C/><A/></Fallback>"), None)
        .unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    assert_eq!(a.ticks(), 0);
    assert_eq!(status_of(&tree, "A"), Idle);
    assert_eq!(status_of(&tree, "Fallback"), Idle);
    tree.halt().unwrap();
    assert!(all_idle(&tree));
}

/// BT.CPP `SimpleFallbackTest.ConditionChangeWhileRunning`: a plain Fallback
/// does not re-check the condition while the action runs.
#[test]
fn simple_fallback_condition_change_while_running() {
    let mut reg = Registry::with_builtins();
    let c = condition(&mut reg, "C", Failure);
    let _a = async_action(&mut reg, "A", 100, Success);
    let mut tree = reg
        .create_tree_from_text(&doc("<Fallback><C/><A/></Fallback>"), None)
        .unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    c.set_result(Success);
    assert_eq!(tick_at(&mut tree, 10), Running);
    assert_eq!(c.ticks(), 1);
}

/// BT.CPP `ReactiveFallbackTest.Condition1ToTrue`: a condition turning true
/// preempts the running action.
#[test]
fn reactive_fallback_condition_1_to_true() {
    let mut reg = Registry::with_builtins();
    let c1 = condition(&mut reg, "C1", Failure);
    let _c2 = condition(&mut reg, "C2", Failure);
    let a = async_action(&mut reg, "A", 100, Success);
    let mut tree = reg
        .create_tree_from_text(
            &doc("<ReactiveFallback><C1/><C2/><A/></ReactiveFallback>"),
            None,
        )
        .unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    c1.set_result(Success);
    assert_eq!(tick_at(&mut tree, 10), Success);
    assert_eq!(a.halts(), 1);
    assert!(all_idle(&tree));
}

/// BT.CPP `ReactiveSequence` "only a single child can return RUNNING".
#[test]
fn reactive_sequence_rejects_two_running_children() {
    let mut reg = Registry::with_builtins();
    let _a = async_action(&mut reg, "A", 20, Success);
    let _b = async_action(&mut reg, "B", 50, Success);
    let mut tree = reg
        .create_tree_from_text(&doc("<ReactiveSequence><A/><B/></ReactiveSequence>"), None)
        .unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    tree.set_time(std::time::Duration::from_millis(30));
    let err = tree.tick_once().unwrap_err().to_string();
    assert!(err.contains("only a single child"), "{err}");
}

/// The issue's case 4, BT.CPP `SimpleParallelTest.Threshold_3`: with
/// success_count=3 over four children the node succeeds when three have
/// succeeded, and halts the fourth.
#[test]
fn parallel_threshold_3() {
    let mut reg = Registry::with_builtins();
    let _c1 = condition(&mut reg, "C1", Success);
    let _c2 = condition(&mut reg, "C2", Success);
    let a1 = async_action(&mut reg, "A1", 100, Success);
    let a2 = async_action(&mut reg, "A2", 500, Success);
    let xml = doc(r#"<Parallel success_count="3"><C1/><C2/><A1/><A2/></Parallel>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(tick_at(&mut tree, 50), Running);
    assert_eq!(tick_at(&mut tree, 150), Success);
    assert_eq!(a1.halts(), 0);
    assert_eq!(a2.halts(), 1, "the fourth child is halted");
    assert!(all_idle(&tree));
}

/// BT.CPP `SimpleParallelTest.Threshold_neg2` and `FailingParallel`: a
/// negative threshold counts from the end, and a failure that makes success
/// impossible fails at once.
#[test]
fn parallel_negative_threshold_and_early_failure() {
    let mut reg = Registry::with_builtins();
    let _s = sync_action(&mut reg, "S", Success);
    let _f = sync_action(&mut reg, "F", Failure);
    let a = async_action(&mut reg, "A", 100, Success);
    let xml =
        doc(r#"<Parallel success_count="-2" failure_count="2"><S/><A/><S name="S2"/></Parallel>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success, "-2 of 3 children = 2");
    assert_eq!(a.halts(), 1);

    let xml = doc(r#"<Parallel success_count="-1" failure_count="3"><F/><A/><S/></Parallel>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(
        tick_at(&mut tree, 0),
        Failure,
        "3 successes are no longer possible"
    );
}

/// BT.CPP `ParallelAll` (gtest_parallel `ParallelAll.FailingParallel`): all
/// children run to the end, then failures are counted.
#[test]
fn parallel_all_counts_failures_after_all_finish() {
    let mut reg = Registry::with_builtins();
    let _f = sync_action(&mut reg, "F", Failure);
    let a = async_action(&mut reg, "A", 100, Success);
    let xml = doc(r#"<ParallelAll max_failures="1"><F/><A/></ParallelAll>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(tick_at(&mut tree, 100), Failure);
    assert_eq!(a.halts(), 0, "the other child ran to completion");
    let xml = doc(r#"<ParallelAll max_failures="2"><F/><A/></ParallelAll>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(tick_at(&mut tree, 100), Success);
}

/// BT.CPP `IfThenElseTest` cases: the condition picks the branch.
#[test]
fn if_then_else_picks_branch() {
    let mut reg = Registry::with_builtins();
    let c = condition(&mut reg, "C", Success);
    let then = sync_action(&mut reg, "Then", Success);
    let other = sync_action(&mut reg, "Else", Failure);
    let xml = doc("<IfThenElse><C/><Then/><Else/></IfThenElse>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    c.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 10), Failure);
    assert_eq!((then.ticks(), other.ticks()), (1, 1));
    let xml = doc("<IfThenElse><C/><Then/></IfThenElse>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(
        tick_at(&mut tree, 0),
        Failure,
        "two children: a false condition fails"
    );
}

/// BT.CPP `WhileDoElseTest.ConditionChanged`: the condition is re-checked
/// and the running branch halted when it changes.
#[test]
fn while_do_else_condition_changed() {
    let mut reg = Registry::with_builtins();
    let c = condition(&mut reg, "C", Success);
    let a = async_action(&mut reg, "A", 100, Success);
    let b = async_action(&mut reg, "B", 100, Success);
    let xml = doc("<WhileDoElse><C/><A/><B/></WhileDoElse>");
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(status_of(&tree, "A"), Running);
    c.set_result(Failure);
    assert_eq!(tick_at(&mut tree, 10), Running);
    assert_eq!(a.halts(), 1);
    assert_eq!(status_of(&tree, "B"), Running);
    assert_eq!(tick_at(&mut tree, 110), Success);
    assert_eq!(b.halts(), 0);
}

/// BT.CPP `SwitchTest.Case2`, `DefaultCase` and `CaseSwitchToDefault`.
#[test]
fn switch_picks_case_or_default() {
    let mut reg = Registry::with_builtins();
    let one = async_action(&mut reg, "One", 100, Success);
    let _two = async_action(&mut reg, "Two", 100, Success);
    let _def = async_action(&mut reg, "Default", 100, Success);
    let xml = r#"<root BTCPP_format="4"><BehaviorTree ID="Main">
        <Switch2 variable="{var}" case_1="1" case_2="42">
          <One/><Two/><Default/>
        </Switch2></BehaviorTree></root>"#;
    let mut tree = reg.create_tree_from_text(xml, None).unwrap();
    tree.blackboard().set("var", "1").unwrap();
    assert_eq!(tick_at(&mut tree, 0), Running);
    assert_eq!(status_of(&tree, "One"), Running);
    tree.blackboard().set("var", "42.0").unwrap();
    assert_eq!(tick_at(&mut tree, 10), Running);
    assert_eq!(one.halts(), 1, "switching case halts the running child");
    assert_eq!(status_of(&tree, "Two"), Running);
    tree.blackboard().set("var", "nothing").unwrap();
    assert_eq!(tick_at(&mut tree, 20), Running);
    assert_eq!(status_of(&tree, "Default"), Running);
}

/// BT.CPP `SkippingLogic.SkipAll`: a Sequence whose children are all skipped
/// is skipped itself. The skipped children keep IDLE. (As in BT.CPP, the
/// Sequence itself was marked RUNNING when it started and SKIPPED does not
/// change a status, so it stays so until its parent resets it or the tree
/// is halted.)
#[test]
fn sequence_of_skipped_children_is_skipped() {
    let mut reg = Registry::with_builtins();
    let a = sync_action(&mut reg, "A", Success);
    let xml =
        doc(r#"<Sequence><Fallback _skipIf="true"><A/></Fallback><A _skipIf="true"/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    tree.set_time(std::time::Duration::ZERO);
    assert_eq!(tree.tick_exactly_once().unwrap(), Skipped);
    assert_eq!(a.ticks(), 0);
    assert_eq!(status_of(&tree, "A"), Idle);
    assert_eq!(status_of(&tree, "Fallback"), Idle);
    tree.halt().unwrap();
    assert!(all_idle(&tree));
}
