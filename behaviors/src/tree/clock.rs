//! Time for the trees: a simulated clock (deterministic, as fast as the
//! machine allows) or the wall clock, and the wake-up signal that lets a node
//! ask to be ticked again at once.

use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// Where the executor gets the time and how it waits for the next tick.
pub trait Clock: Send {
    /// Time since the clock started.
    fn now(&self) -> Duration;
    /// Waits until `deadline` (time since start), or until `wake_up` fires.
    fn sleep_until(&mut self, deadline: Duration, wake_up: &WakeUp);
}

/// A simulated clock: time advances only when the executor sleeps, by
/// exactly the time it asked for, so one run is reproducible bit for bit.
#[derive(Debug, Default, Clone)]
pub struct SimClock {
    now: Duration,
}

impl SimClock {
    /// A clock at time zero.
    pub fn new() -> Self {
        Self::default()
    }

    /// Moves the clock forward.
    pub fn advance(&mut self, dt: Duration) {
        self.now += dt;
    }
}

impl Clock for SimClock {
    fn now(&self) -> Duration {
        self.now
    }

    fn sleep_until(&mut self, deadline: Duration, wake_up: &WakeUp) {
        // A pending wake-up means "tick again now": simulated time does not move.
        if wake_up.take() {
            return;
        }
        self.now = self.now.max(deadline);
    }
}

/// The wall clock, for a real robot.
#[derive(Debug, Clone)]
pub struct WallClock {
    start: Instant,
}

impl Default for WallClock {
    fn default() -> Self {
        Self {
            start: Instant::now(),
        }
    }
}

impl WallClock {
    /// A clock starting now.
    pub fn new() -> Self {
        Self::default()
    }
}

impl Clock for WallClock {
    fn now(&self) -> Duration {
        self.start.elapsed()
    }

    fn sleep_until(&mut self, deadline: Duration, wake_up: &WakeUp) {
        let now = self.now();
        if deadline > now {
            wake_up.wait_for(deadline - now);
        } else {
            wake_up.take();
        }
    }
}

/// A flag a node (or another thread) raises to have its tree ticked again
/// without waiting for the next period.
#[derive(Debug, Default, Clone)]
pub struct WakeUp {
    inner: Arc<(Mutex<bool>, Condvar)>,
}

impl WakeUp {
    /// A lowered flag.
    pub fn new() -> Self {
        Self::default()
    }

    /// Raises the flag and wakes a waiting executor.
    pub fn emit(&self) {
        let (flag, cv) = &*self.inner;
        *flag.lock().unwrap_or_else(|e| e.into_inner()) = true;
        cv.notify_all();
    }

    /// Lowers the flag; returns whether it was raised.
    pub fn take(&self) -> bool {
        let (flag, _) = &*self.inner;
        std::mem::take(&mut *flag.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// Waits until the flag is raised or `timeout` passes; lowers it and
    /// returns whether it was raised.
    pub fn wait_for(&self, timeout: Duration) -> bool {
        let (flag, cv) = &*self.inner;
        let guard = flag.lock().unwrap_or_else(|e| e.into_inner());
        let (mut guard, _) = cv
            .wait_timeout_while(guard, timeout, |raised| !*raised)
            .unwrap_or_else(|e| e.into_inner());
        std::mem::take(&mut *guard)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sim_clock_jumps_to_deadline_unless_woken() {
        let mut clock = SimClock::new();
        let wake = WakeUp::new();
        clock.sleep_until(Duration::from_millis(10), &wake);
        assert_eq!(clock.now(), Duration::from_millis(10));
        wake.emit();
        clock.sleep_until(Duration::from_millis(20), &wake);
        assert_eq!(clock.now(), Duration::from_millis(10));
        assert!(!wake.take());
    }
}
