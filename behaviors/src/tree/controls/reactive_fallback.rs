//! `ReactiveFallback`: a fallback that re-tries every child at every tick.

use super::reactive::Reactive;

/// Ticks every child from the first at every tick, so a higher-priority
/// child that starts to succeed preempts a running lower-priority one.
///
/// - child FAILURE: go on; after the last, reset and return FAILURE;
/// - child SUCCESS: reset every child (halting a running one), SUCCESS;
/// - child RUNNING: halt every other child, return RUNNING. Only one child
///   may ever be the running one: a second is an error, as in BT.CPP;
/// - child SKIPPED: reset it and go on; SKIPPED when all were skipped.
///
/// ```xml
/// <ReactiveFallback>
///   <IsGoalReached/>
///   <MoveTowardsGoal/>
/// </ReactiveFallback>
/// ```
pub type ReactiveFallback = Reactive<true>;
