//! CDR has no field names: a struct whose fields are not in the `.msg`
//! order encodes silently wrong. Each Rust struct's serde field order must
//! be the `.msg` text's field order, name for name.

use std::fmt;

use handsight_bridge::mcap::msgs::builtin_interfaces::{Duration, Time};
use handsight_bridge::mcap::msgs::geometry_msgs::*;
use handsight_bridge::mcap::msgs::handsight_msgs::*;
use handsight_bridge::mcap::msgs::sensor_msgs::{JointState, PointCloud2, PointField};
use handsight_bridge::mcap::msgs::std_msgs::{ColorRGBA, Header};
use handsight_bridge::mcap::msgs::tf2_msgs::TFMessage;
use handsight_bridge::mcap::msgs::visualization_msgs::{Marker, MarkerArray};
use handsight_bridge::mcap::RosMessage;
use serde::de::{Deserializer, IgnoredAny, MapAccess, Visitor};

/// The top-level keys of a JSON object, in order.
struct OrderedKeys(Vec<String>);

impl<'de> serde::Deserialize<'de> for OrderedKeys {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct KeysVisitor;
        impl<'de> Visitor<'de> for KeysVisitor {
            type Value = OrderedKeys;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an object")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<OrderedKeys, A::Error> {
                let mut keys = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    map.next_value::<IgnoredAny>()?;
                    keys.push(key);
                }
                Ok(OrderedKeys(keys))
            }
        }
        deserializer.deserialize_map(KeysVisitor)
    }
}

/// Field names of a `.msg` text in order: constants (`TYPE NAME=value`),
/// comments and blank lines skipped; defaults (`float64 w 1`) kept.
fn msg_fields(text: &str) -> Vec<String> {
    text.lines()
        .map(|line| line.split('#').next().unwrap().trim())
        .filter(|line| !line.is_empty() && !line.contains('='))
        .map(|line| line.split_whitespace().nth(1).unwrap().to_string())
        .collect()
}

fn check<T: RosMessage + Default>() {
    let json = serde_json::to_string(&T::default()).unwrap();
    let OrderedKeys(keys) = serde_json::from_str(&json).unwrap();
    assert_eq!(
        keys,
        msg_fields(T::DEFINITION.text),
        "{}",
        T::DEFINITION.name
    );
}

#[test]
fn every_struct_follows_its_msg_field_order() {
    check::<Time>();
    check::<Duration>();
    check::<Header>();
    check::<ColorRGBA>();
    check::<Vector3>();
    check::<Point>();
    check::<Quaternion>();
    check::<Pose>();
    check::<PoseStamped>();
    check::<PoseArray>();
    check::<Wrench>();
    check::<WrenchStamped>();
    check::<Twist>();
    check::<TwistStamped>();
    check::<Transform>();
    check::<TransformStamped>();
    check::<TFMessage>();
    check::<PointField>();
    check::<PointCloud2>();
    check::<JointState>();
    check::<Marker>();
    check::<MarkerArray>();
    check::<SkinFrame>();
    check::<ClassifierBelief>();
    check::<TreeTransition>();
    check::<MissionOutcome>();
}

#[test]
fn the_msg_parser_skips_constants_and_keeps_defaults() {
    let fields = msg_fields("uint8 A=1\n# c\nfloat64 x 0  # d\nstring name\n");
    assert_eq!(fields, ["x", "name"]);
}
