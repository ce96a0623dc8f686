//! `Repeat`: ticks a succeeding child again, N times.

use super::looping::Looping;

/// - child SUCCESS: run it again until it has succeeded `num_cycles` times
///   (-1: forever), then SUCCESS. After a child that succeeded on its first
///   tick, the node returns RUNNING and asks for an immediate re-tick, as
///   BT.CPP does;
/// - child FAILURE: FAILURE (the count resets);
/// - child RUNNING: RUNNING;
/// - child SKIPPED: SKIPPED (the count is kept).
///
/// Ports: `num_cycles` (int): repetitions, -1 forever.
///
/// ```xml
/// <Repeat num_cycles="3">
///   <SweepLane/>
/// </Repeat>
/// ```
pub type Repeat = Looping<false>;
