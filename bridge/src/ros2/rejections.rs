//! Why an incoming message was refused, and how many were.

use std::fmt;

/// Why a received message was not used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RejectReason {
    /// A number was NaN or infinite (a skin distance's NaN, which means
    /// "nothing in range", is allowed).
    NonFinite,
    /// The header's frame id was not the configured one.
    WrongFrame,
    /// A skin message's arrays did not match the declared layout, or it
    /// named the other hand.
    WrongSize,
    /// A value was outside its physical range (proximity outside `[0, 1]`,
    /// a negative distance, a quaternion far from unit length).
    OutOfRange,
    /// Its stamp was older than the newest sample already taken on that
    /// topic (best-effort delivery may reorder).
    OutOfOrder,
    /// The middleware could not decode it.
    Undecodable,
}

impl RejectReason {
    /// The reason as a word, for reports.
    pub fn name(self) -> &'static str {
        match self {
            RejectReason::NonFinite => "non_finite",
            RejectReason::WrongFrame => "wrong_frame",
            RejectReason::WrongSize => "wrong_size",
            RejectReason::OutOfRange => "out_of_range",
            RejectReason::OutOfOrder => "out_of_order",
            RejectReason::Undecodable => "undecodable",
        }
    }
}

/// A refused message: why, and a sentence naming the topic and field.
#[derive(Clone, Debug, PartialEq)]
pub struct Rejection {
    /// The cause.
    pub reason: RejectReason,
    /// E.g. `/left/wrench: wrench.force.y is NaN`.
    pub detail: String,
}

impl fmt::Display for Rejection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} ({})", self.detail, self.reason.name())
    }
}

/// Counts of accepted and refused messages since the bridge started.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RejectionCounts {
    /// Messages taken and used.
    pub accepted: u64,
    /// Refused: NaN or infinite numbers.
    pub non_finite: u64,
    /// Refused: wrong frame id.
    pub wrong_frame: u64,
    /// Refused: sizes that differ from the declared skin layout, or the
    /// wrong hand.
    pub wrong_size: u64,
    /// Refused: values outside their physical range.
    pub out_of_range: u64,
    /// Refused: older than a sample already taken.
    pub out_of_order: u64,
    /// Refused: could not be decoded.
    pub undecodable: u64,
    /// The most recent refusal, for logs and reports.
    pub last: Option<String>,
}

impl RejectionCounts {
    /// Counts one refusal and remembers it as the latest.
    pub fn record(&mut self, rejection: &Rejection) {
        *match rejection.reason {
            RejectReason::NonFinite => &mut self.non_finite,
            RejectReason::WrongFrame => &mut self.wrong_frame,
            RejectReason::WrongSize => &mut self.wrong_size,
            RejectReason::OutOfRange => &mut self.out_of_range,
            RejectReason::OutOfOrder => &mut self.out_of_order,
            RejectReason::Undecodable => &mut self.undecodable,
        } += 1;
        self.last = Some(rejection.to_string());
    }

    /// All refusals.
    pub fn rejected(&self) -> u64 {
        self.non_finite
            + self.wrong_frame
            + self.wrong_size
            + self.out_of_range
            + self.out_of_order
            + self.undecodable
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_reason_counts_in_its_own_field() {
        let mut c = RejectionCounts::default();
        for reason in [
            RejectReason::NonFinite,
            RejectReason::WrongFrame,
            RejectReason::WrongFrame,
            RejectReason::OutOfOrder,
        ] {
            c.record(&Rejection {
                reason,
                detail: "/left/wrench: x".into(),
            });
        }
        assert_eq!((c.non_finite, c.wrong_frame, c.out_of_order), (1, 2, 1));
        assert_eq!(c.rejected(), 4);
        assert_eq!(c.last.as_deref(), Some("/left/wrench: x (out_of_order)"));
    }
}
