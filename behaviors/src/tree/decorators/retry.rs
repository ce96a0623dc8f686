//! `RetryUntilSuccessful`: ticks a failing child again, up to N attempts.

use super::looping::Looping;

/// - child SUCCESS: SUCCESS (the attempt count resets);
/// - child FAILURE: try again until `num_attempts` attempts have failed,
///   then FAILURE; -1 tries forever. After a child that failed on its first
///   tick, the node returns RUNNING and asks for an immediate re-tick (as
///   BT.CPP does with its wake-up signal), so the tree stays responsive and
///   one executor tick still runs every synchronous attempt;
/// - child RUNNING: RUNNING;
/// - child SKIPPED: SKIPPED (the count is kept).
///
/// Ports: `num_attempts` (int): attempts before giving up, -1 forever.
///
/// ```xml
/// <RetryUntilSuccessful num_attempts="3">
///   <PushAndClassify/>
/// </RetryUntilSuccessful>
/// ```
pub type RetryUntilSuccessful = Looping<true>;
