//! The QoS a topic was offered with, written into the channel metadata key
//! `offered_qos_profiles` as rosbag2 does, with integer enums (Humble reads
//! only those).

/// Which samples a publisher keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum History {
    /// Keep the last `depth` samples (rmw value 1).
    KeepLast,
    /// Keep every sample (rmw value 2).
    KeepAll,
}

/// Whether delivery is retried.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reliability {
    /// Retried until delivered (rmw value 1).
    Reliable,
    /// Sent once (rmw value 2).
    BestEffort,
}

/// Whether late subscribers get old samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Durability {
    /// Late subscribers get the last `depth` samples (rmw value 1).
    TransientLocal,
    /// Late subscribers get only new samples (rmw value 2).
    Volatile,
}

/// One offered QoS profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct QosProfile {
    /// History policy.
    pub history: History,
    /// Samples kept under `KeepLast`.
    pub depth: u32,
    /// Reliability policy.
    pub reliability: Reliability,
    /// Durability policy.
    pub durability: Durability,
}

impl QosProfile {
    /// Sensor data: keep last 5, best effort, volatile (rclcpp's
    /// `SensorDataQoS`).
    pub const SENSOR_DATA: Self = Self {
        history: History::KeepLast,
        depth: 5,
        reliability: Reliability::BestEffort,
        durability: Durability::Volatile,
    };
    /// The ROS 2 default: keep last 10, reliable, volatile.
    pub const DEFAULT: Self = Self {
        history: History::KeepLast,
        depth: 10,
        reliability: Reliability::Reliable,
        durability: Durability::Volatile,
    };
    /// Rare events that must all arrive: keep last 100, reliable, volatile.
    pub const EVENTS: Self = Self {
        history: History::KeepLast,
        depth: 100,
        reliability: Reliability::Reliable,
        durability: Durability::Volatile,
    };

    /// Data that changes rarely and that a late subscriber needs (the skin
    /// cell frames): keep last 1, reliable, transient local (latched).
    pub const LATCHED: Self = Self {
        history: History::KeepLast,
        depth: 1,
        reliability: Reliability::Reliable,
        durability: Durability::TransientLocal,
    };

    /// The `offered_qos_profiles` YAML for this profile alone, as rosbag2
    /// (Humble) writes it: a list of one mapping; the unset deadline,
    /// lifespan and lease duration are "infinite" (`2147483647 s`,
    /// `4294967295 ns`), liveliness 1 is automatic.
    pub fn offered_yaml(&self) -> String {
        let history = match self.history {
            History::KeepLast => 1,
            History::KeepAll => 2,
        };
        let reliability = match self.reliability {
            Reliability::Reliable => 1,
            Reliability::BestEffort => 2,
        };
        let durability = match self.durability {
            Durability::TransientLocal => 1,
            Durability::Volatile => 2,
        };
        let infinite = "\n    sec: 2147483647\n    nsec: 4294967295";
        format!(
            "- history: {history}\n  depth: {depth}\n  reliability: {reliability}\n  durability: {durability}\n  deadline:{infinite}\n  lifespan:{infinite}\n  liveliness: 1\n  liveliness_lease_duration:{infinite}\n  avoid_ros_namespace_conventions: false",
            depth = self.depth
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sensor_data_yaml_uses_integer_enums() {
        let yaml = QosProfile::SENSOR_DATA.offered_yaml();
        assert!(yaml.starts_with("- history: 1\n  depth: 5\n  reliability: 2\n  durability: 2\n"));
        assert!(yaml.contains("  liveliness: 1\n"));
        assert!(!yaml.contains("best_effort"), "{yaml}");
    }

    #[test]
    fn default_is_reliable_volatile() {
        let yaml = QosProfile::DEFAULT.offered_yaml();
        assert!(yaml.contains("reliability: 1\n  durability: 2\n"));
    }
}
