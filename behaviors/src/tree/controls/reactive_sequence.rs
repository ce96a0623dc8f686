//! `ReactiveSequence`: a sequence that re-checks every child at every tick.

use super::reactive::Reactive;

/// Ticks every child from the first at every tick, so conditions before a
/// running action are re-evaluated and can preempt it.
///
/// - child SUCCESS: go on; after the last, reset and return SUCCESS;
/// - child FAILURE: reset every child (halting a running one), FAILURE;
/// - child RUNNING: halt every other child, return RUNNING. Only one child
///   may ever be the running one: a second is an error, as in BT.CPP;
/// - child SKIPPED: reset it and go on; SKIPPED when all were skipped.
///
/// ```xml
/// <ReactiveSequence>
///   <BatteryOk/>
///   <FollowPath path="{path}"/>
/// </ReactiveSequence>
/// ```
pub type ReactiveSequence = Reactive<false>;
