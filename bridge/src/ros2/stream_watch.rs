//! The watchdog of one incoming stream: when its newest usable sample
//! arrived (receiver's monotonic clock), and that sample's stamp, so that
//! stale streams and reordered samples are caught.

use std::time::{Duration, Instant};

use handsight_robot::RobotError;

use super::rejections::{RejectReason, Rejection};

/// One stream's freshness.
#[derive(Clone, Debug)]
pub struct StreamWatch {
    topic: String,
    max_age: Duration,
    last_arrival: Option<Instant>,
    last_stamp_ns: Option<u64>,
    refused_since_taken: Option<String>,
}

impl StreamWatch {
    /// A stream on `topic` whose newest sample may be `max_age_ms` old.
    pub fn new(topic: &str, max_age_ms: f64) -> Self {
        Self {
            topic: topic.to_string(),
            max_age: Duration::from_secs_f64(max_age_ms / 1000.0),
            last_arrival: None,
            last_stamp_ns: None,
            refused_since_taken: None,
        }
    }

    /// The topic.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Refuses a sample stamped before the newest one taken (equal stamps
    /// pass: a driver may publish one reading twice).
    pub fn check_order(&self, stamp_ns: u64) -> Result<(), Rejection> {
        match self.last_stamp_ns {
            Some(last) if stamp_ns < last => Err(Rejection {
                reason: RejectReason::OutOfOrder,
                detail: format!(
                    "{}: stamp {stamp_ns} ns is {:.3} ms before the newest sample taken",
                    self.topic,
                    (last - stamp_ns) as f64 / 1e6
                ),
            }),
            _ => Ok(()),
        }
    }

    /// Notes a usable sample stamped `stamp_ns` that arrived at `now`.
    pub fn mark(&mut self, stamp_ns: u64, now: Instant) {
        self.last_arrival = Some(now);
        self.last_stamp_ns = Some(stamp_ns);
        self.refused_since_taken = None;
    }

    /// Notes a refused sample, so that a stream gone stale because its
    /// messages are refused says why.
    pub fn refused(&mut self, rejection: &Rejection) {
        self.refused_since_taken = Some(rejection.to_string());
    }

    /// True once a usable sample has arrived.
    pub fn started(&self) -> bool {
        self.last_arrival.is_some()
    }

    /// Age of the newest usable sample at `now`; `None` before the first.
    pub fn age(&self, now: Instant) -> Option<Duration> {
        self.last_arrival.map(|t| now.saturating_duration_since(t))
    }

    /// `RobotError::Stale` when the newest sample is older than allowed at
    /// `now`, or none ever came.
    pub fn check_fresh(&self, now: Instant) -> Result<(), RobotError> {
        let age = self.age(now);
        match age {
            Some(a) if a <= self.max_age => Ok(()),
            _ => Err(RobotError::Stale {
                what: match &self.refused_since_taken {
                    Some(r) => format!("{} (its messages are refused: {r})", self.topic),
                    None => self.topic.clone(),
                },
                age_ms: age.map_or(f64::INFINITY, |a| a.as_secs_f64() * 1000.0),
                max_age_ms: self.max_age.as_secs_f64() * 1000.0,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_and_reordered_samples_are_caught() {
        let t0 = Instant::now();
        let mut w = StreamWatch::new("/left/wrench", 100.0);
        let e = w.check_fresh(t0).unwrap_err();
        assert!(matches!(e, RobotError::Stale { age_ms, .. } if age_ms.is_infinite()));
        w.mark(1_000, t0);
        w.check_fresh(t0 + Duration::from_millis(100)).unwrap();
        let e = w.check_fresh(t0 + Duration::from_millis(101)).unwrap_err();
        assert!(e.to_string().contains("/left/wrench"), "{e}");
        assert!(w.check_order(1_000).is_ok());
        let late = w.check_order(999).unwrap_err();
        assert_eq!(late.reason, RejectReason::OutOfOrder);
        w.refused(&late);
        let e = w.check_fresh(t0 + Duration::from_millis(200)).unwrap_err();
        assert!(
            e.to_string().contains("refused") && e.to_string().contains("out_of_order"),
            "{e}"
        );
        w.mark(2_000, t0 + Duration::from_millis(200));
        assert!(w
            .check_fresh(t0 + Duration::from_millis(400))
            .unwrap_err()
            .to_string()
            .find("refused")
            .is_none());
    }
}
