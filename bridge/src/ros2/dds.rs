//! Setting up the DDS side: a participant in the configured domain, one
//! node, and typed topics with the bridge's QoS (best effort for sensors,
//! reliable for commands, both volatile and keep-last).

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher,
    QosProfile, Subscription,
};

use super::Ros2Config;
use crate::mcap::RosMessage;
use crate::BridgeError;

/// Best effort, volatile, keep the last `depth`: a lost sensor sample is
/// replaced by the next one 10 ms later, never resent late.
pub fn sensor_qos(depth: usize) -> QosProfile {
    QosProfile::subscription_default()
        .reliability_best_effort()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// Reliable, volatile, keep the last `depth`; a full send window fails at
/// once rather than stall the control cycle.
pub fn command_qos(depth: usize) -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::Fail)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

fn ros2_error(what: impl Into<String>, reason: impl ToString) -> BridgeError {
    BridgeError::Ros2 {
        what: what.into(),
        reason: reason.to_string(),
    }
}

/// A context in the configured domain (`ROS_DOMAIN_ID` unless the config
/// names one) and a node called `node_name` in the config's namespace.
pub fn open_node(config: &Ros2Config, node_name: &str) -> Result<(Context, Node), BridgeError> {
    config.validate()?;
    let domain_id = config.resolve_domain_id()?;
    let context = Context::with_options(ContextOptions::new().domain_id(domain_id))
        .map_err(|e| ros2_error(format!("DDS participant in domain {domain_id}"), e))?;
    let name = NodeName::new(&config.namespace, node_name)
        .map_err(|e| ros2_error(format!("node name {node_name}"), format!("{e:?}")))?;
    let node = context
        .new_node(name, NodeOptions::new().enable_rosout(false))
        .map_err(|e| ros2_error(format!("node {node_name}"), format!("{e:?}")))?;
    Ok((context, node))
}

/// The DDS type name of `M`, from its ROS name `pkg/msg/Type`.
pub fn type_name<M: RosMessage>() -> MessageTypeName {
    let full = M::DEFINITION.name;
    let mut parts = full.split('/');
    let package = parts.next().unwrap_or(full);
    let ty = parts.next_back().unwrap_or(full);
    MessageTypeName::new(package, ty)
}

fn topic<M: RosMessage>(
    node: &mut Node,
    name: &str,
    qos: &QosProfile,
) -> Result<ros2_client::dds::rustdds::Topic, BridgeError> {
    let ros_name =
        Name::parse(name).map_err(|e| ros2_error(format!("topic {name}"), format!("{e:?}")))?;
    node.create_topic(&ros_name, type_name::<M>(), qos)
        .map_err(|e| ros2_error(format!("topic {name} ({})", M::DEFINITION.name), e))
}

/// A subscription to `name` carrying `M`.
pub fn subscribe<M: RosMessage + 'static>(
    node: &mut Node,
    name: &str,
    qos: QosProfile,
) -> Result<Subscription<M>, BridgeError> {
    let t = topic::<M>(node, name, &qos)?;
    node.create_subscription(&t, Some(qos))
        .map_err(|e| ros2_error(format!("subscription to {name}"), e))
}

/// A publisher on `name` carrying `M`.
pub fn advertise<M: RosMessage>(
    node: &mut Node,
    name: &str,
    qos: QosProfile,
) -> Result<Publisher<M>, BridgeError> {
    let t = topic::<M>(node, name, &qos)?;
    node.create_publisher(&t, Some(qos))
        .map_err(|e| ros2_error(format!("publisher on {name}"), e))
}

/// Takes every sample waiting on `sub` (subscriptions are edge-triggered,
/// so they must be drained), at most `limit`, calling `each` with the
/// message and its arrival. Returns the number of samples that could not be
/// decoded; a decoding error ends the drain for this cycle.
pub fn drain<M: RosMessage + 'static>(
    sub: &Subscription<M>,
    limit: usize,
    mut each: impl FnMut(M, &ros2_client::MessageInfo),
) -> u64 {
    for _ in 0..limit {
        match sub.take() {
            Ok(Some((message, info))) => each(message, &info),
            Ok(None) => return 0,
            Err(_) => return 1,
        }
    }
    0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mcap::msgs::geometry_msgs::WrenchStamped;
    use crate::mcap::msgs::handsight_msgs::SkinFrame;

    #[test]
    fn dds_type_names_follow_the_ros_convention() {
        let t = type_name::<WrenchStamped>();
        assert_eq!(
            (t.package_name(), t.type_name()),
            ("geometry_msgs", "WrenchStamped")
        );
        assert_eq!(
            type_name::<WrenchStamped>().dds_msg_type(),
            "geometry_msgs::msg::dds_::WrenchStamped_"
        );
        assert_eq!(type_name::<SkinFrame>().package_name(), "handsight_msgs");
    }
}
