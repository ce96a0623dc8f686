//! Time for the trees: a simulated clock (deterministic, as fast as the
//! machine allows) or the wall clock, and the wake-up signal that lets a node
//! ask to be ticked again at once.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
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
///
/// Raising and taking the flag are single atomic operations (a node may
/// raise it at every tick); the mutex and condition variable are touched
/// only while an executor is actually waiting.
#[derive(Debug, Default, Clone)]
pub struct WakeUp {
    inner: Arc<WakeUpInner>,
}

#[derive(Debug, Default)]
struct WakeUpInner {
    raised: AtomicBool,
    waiters: AtomicUsize,
    lock: Mutex<()>,
    cv: Condvar,
}

impl WakeUp {
    /// A lowered flag.
    pub fn new() -> Self {
        Self::default()
    }

    /// Raises the flag and wakes a waiting executor.
    pub fn emit(&self) {
        let inner = &*self.inner;
        inner.raised.store(true, Ordering::Release);
        if inner.waiters.load(Ordering::Acquire) > 0 {
            // Taking the lock orders this notify after the waiter's check.
            let _guard = inner.lock.lock().unwrap_or_else(|e| e.into_inner());
            inner.cv.notify_all();
        }
    }

    /// Lowers the flag; returns whether it was raised.
    pub fn take(&self) -> bool {
        self.inner.raised.swap(false, Ordering::AcqRel)
    }

    /// Waits until the flag is raised or `timeout` passes; lowers it and
    /// returns whether it was raised.
    pub fn wait_for(&self, timeout: Duration) -> bool {
        let inner = &*self.inner;
        inner.waiters.fetch_add(1, Ordering::AcqRel);
        let guard = inner.lock.lock().unwrap_or_else(|e| e.into_inner());
        let _unused = inner
            .cv
            .wait_timeout_while(guard, timeout, |_| !inner.raised.load(Ordering::Acquire))
            .unwrap_or_else(|e| e.into_inner());
        inner.waiters.fetch_sub(1, Ordering::AcqRel);
        self.take()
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

    #[test]
    fn wall_clock_wait_is_cut_short_by_a_wake_up_from_another_thread() {
        let wake = WakeUp::new();
        let other = wake.clone();
        let t = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(20));
            other.emit();
        });
        let start = std::time::Instant::now();
        assert!(wake.wait_for(Duration::from_secs(30)));
        assert!(start.elapsed() < Duration::from_secs(30));
        t.join().unwrap();
        assert!(
            !wake.wait_for(Duration::from_millis(1)),
            "the flag was lowered"
        );
    }
}
