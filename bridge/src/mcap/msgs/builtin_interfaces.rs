//! `builtin_interfaces`: time and duration.

use serde::{Deserialize, Serialize};

const NANOS_PER_SEC: u64 = 1_000_000_000;

/// `builtin_interfaces/msg/Time`: a point in time, seconds and nanoseconds
/// since the clock's zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, in `[0, 1e9)`.
    pub nanosec: u32,
}

impl Time {
    /// The time `nanos` nanoseconds after the clock's zero. Saturates at
    /// `i32::MAX` seconds (year 2038 for Unix time), as rclcpp refuses more.
    pub fn from_nanos(nanos: u64) -> Self {
        let sec = (nanos / NANOS_PER_SEC).min(i32::MAX as u64) as i32;
        Self {
            sec,
            nanosec: (nanos % NANOS_PER_SEC) as u32,
        }
    }

    /// Nanoseconds since the clock's zero; times before zero give 0.
    pub fn as_nanos(&self) -> u64 {
        if self.sec < 0 {
            return 0;
        }
        self.sec as u64 * NANOS_PER_SEC + self.nanosec as u64
    }
}

/// `builtin_interfaces/msg/Duration`: a signed span of time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Duration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, in `[0, 1e9)`, added to `sec`.
    pub nanosec: u32,
}

ros_message!(Time, "builtin_interfaces", "Time", []);
ros_message!(Duration, "builtin_interfaces", "Duration", []);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanoseconds_split_into_seconds_and_back() {
        let t = Time::from_nanos(3_000_000_007);
        assert_eq!((t.sec, t.nanosec), (3, 7));
        assert_eq!(t.as_nanos(), 3_000_000_007);
        assert_eq!(Time::from_nanos(999_999_999).sec, 0);
    }

    #[test]
    fn out_of_range_times_saturate() {
        assert_eq!(Time::from_nanos(u64::MAX).sec, i32::MAX);
        assert_eq!(
            Time {
                sec: -1,
                nanosec: 5
            }
            .as_nanos(),
            0
        );
    }
}
