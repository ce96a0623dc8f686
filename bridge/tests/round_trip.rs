//! Write-read round trips: every message type through a recording and
//! back, the recording's ROS 2 conventions as the `mcap` crate's own reader
//! sees them, and the synthetic mission read whole.

use std::collections::BTreeMap;
use std::io::Cursor;

use handsight_bridge::mcap::msgs::builtin_interfaces::{Duration, Time};
use handsight_bridge::mcap::msgs::geometry_msgs::*;
use handsight_bridge::mcap::msgs::handsight_msgs::*;
use handsight_bridge::mcap::msgs::sensor_msgs::{
    tactile_cloud, ColoredPoint, PointCloud2, PointField,
};
use handsight_bridge::mcap::msgs::std_msgs::{ColorRGBA, Header};
use handsight_bridge::mcap::msgs::tf2_msgs::TFMessage;
use handsight_bridge::mcap::msgs::visualization_msgs::{Marker, MarkerArray};
use handsight_bridge::mcap::sample::write_sample_mission;
use handsight_bridge::mcap::{
    schema_text, summarize_reader, QosProfile, Recorder, RecorderOptions, RecordingReader,
    RosMessage,
};

fn header(t: u64) -> Header {
    Header::new(t, "left_hand")
}

fn v(x: f64, y: f64, z: f64) -> Vector3 {
    Vector3 { x, y, z }
}

fn pose() -> Pose {
    Pose {
        position: Point {
            x: 0.1,
            y: -0.2,
            z: 0.3,
        },
        orientation: Quaternion {
            x: 0.0,
            y: 0.6,
            z: 0.0,
            w: 0.8,
        },
    }
}

fn transform_stamped() -> TransformStamped {
    TransformStamped {
        header: Header::new(5, "world"),
        child_frame_id: "right_hand".into(),
        transform: Transform {
            translation: v(1.0, 2.0, 3.0),
            rotation: Quaternion::default(),
        },
    }
}

fn marker() -> Marker {
    Marker {
        header: header(9),
        ns: "voxels".into(),
        id: 3,
        r#type: Marker::CUBE_LIST,
        action: Marker::ADD,
        pose: pose(),
        scale: v(0.02, 0.02, 0.02),
        color: ColorRGBA {
            r: 1.0,
            g: 0.5,
            b: 0.25,
            a: 1.0,
        },
        lifetime: Duration { sec: 1, nanosec: 5 },
        frame_locked: true,
        points: vec![
            Point {
                x: 1.0,
                y: 2.0,
                z: 3.0,
            },
            Point::default(),
        ],
        colors: vec![
            ColorRGBA::default(),
            ColorRGBA {
                r: 0.1,
                g: 0.2,
                b: 0.3,
                a: 0.4,
            },
        ],
        text: "map".into(),
        mesh_resource: String::new(),
        mesh_use_embedded_materials: false,
    }
}

/// Writes `message` on its own topic in a fresh recording (zstd, the
/// default), reads the recording back and decodes the one message.
fn round_trip<T: RosMessage + Clone + std::fmt::Debug + PartialEq>(message: T) {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let topic = recorder
        .add_topic::<T>("/test", QosProfile::DEFAULT)
        .unwrap();
    recorder.write(&topic, 42, 41, &message).unwrap();
    recorder.write(&topic, 43, 43, &message).unwrap();
    let bytes = recorder.finish().unwrap().into_inner();
    let mut reader = RecordingReader::from_bytes(&bytes);
    let read: Vec<_> = reader.by_ref().collect();
    assert_eq!(reader.stop(), None, "{}", T::DEFINITION.name);
    assert_eq!(read.len(), 2);
    assert_eq!(&*read[0].type_name, T::DEFINITION.name);
    assert_eq!((read[0].log_time_ns, read[0].publish_time_ns), (42, 41));
    assert_eq!((read[0].sequence, read[1].sequence), (0, 1));
    assert_eq!(
        read[0].decode::<T>().unwrap(),
        message,
        "{}",
        T::DEFINITION.name
    );
    assert_eq!(read[1].decode::<T>().unwrap(), message);
}

#[test]
fn every_message_type_round_trips() {
    round_trip(Time {
        sec: 12,
        nanosec: 999_999_999,
    });
    round_trip(Duration {
        sec: -3,
        nanosec: 7,
    });
    round_trip(header(1_500_000_000));
    round_trip(ColorRGBA {
        r: 0.1,
        g: 0.2,
        b: 0.3,
        a: 0.4,
    });
    round_trip(v(1.0, -2.0, 3.5));
    round_trip(Point {
        x: 1.0,
        y: 2.0,
        z: 3.0,
    });
    round_trip(Quaternion {
        x: 0.5,
        y: 0.5,
        z: 0.5,
        w: 0.5,
    });
    round_trip(pose());
    round_trip(PoseStamped {
        header: header(2),
        pose: pose(),
    });
    let wrench = Wrench {
        force: v(1.0, 2.0, 3.0),
        torque: v(-0.1, 0.2, -0.3),
    };
    round_trip(wrench);
    round_trip(WrenchStamped {
        header: header(3),
        wrench,
    });
    let twist = Twist {
        linear: v(0.05, 0.0, -0.01),
        angular: v(0.0, 0.1, 0.0),
    };
    round_trip(twist);
    round_trip(TwistStamped {
        header: header(4),
        twist,
    });
    round_trip(transform_stamped().transform);
    round_trip(transform_stamped());
    round_trip(TFMessage {
        transforms: vec![transform_stamped(), transform_stamped()],
    });
    round_trip(PointField {
        name: "x".into(),
        offset: 0,
        datatype: PointField::FLOAT32,
        count: 1,
    });
    let points: Vec<ColoredPoint> = (0..44)
        .map(|k| ColoredPoint {
            xyz: [k as f32, -(k as f32), 0.5],
            rgb: [k as u8, 1, 2],
        })
        .collect();
    round_trip::<PointCloud2>(tactile_cloud(header(6), &points));
    round_trip(marker());
    round_trip(MarkerArray {
        markers: vec![marker(), marker()],
    });
    round_trip(SkinFrame {
        header: header(7),
        hand: "left".into(),
        proximity_raw: vec![0.0, 0.5, 1.0],
        distance_m: vec![0.01, 0.02, 0.03],
        forces_n: vec![0.1; 9],
        valid: vec![true, false, true],
    });
    round_trip(ClassifierBelief {
        header: header(8),
        classifier: "grasp_state".into(),
        labels: vec!["stable".into(), "slipping".into(), "crushing".into()],
        probabilities: vec![0.7, 0.2, 0.1],
        decision: "stable".into(),
        confidence: 0.7,
        window_count: 12,
        contact_id: 3,
        push_index: 2,
        stage: "single_hand".into(),
        hands: vec!["left".into()],
        start: Time::from_nanos(1_000_000_000),
        end: Time::from_nanos(3_000_000_001),
        combined_decision: "stable".into(),
        combined_confidence: 0.75,
    });
    round_trip(TreeTransition {
        header: header(10),
        tree_id: "Retrieve".into(),
        node_uid: 65535,
        node_name: "Push".into(),
        node_path: "Retrieve/Push".into(),
        previous_status: TreeTransition::RUNNING,
        status: TreeTransition::FAILURE,
    });
    round_trip(MissionOutcome {
        header: header(11),
        mission: "retrieve_mug".into(),
        result: MissionOutcome::FAILED,
        reason: "timeout after 120 s".into(),
        duration_s: 120.0,
    });
}

#[test]
fn nan_distance_survives_the_round_trip() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let topic = recorder
        .add_topic::<SkinFrame>("/left/skin/raw", QosProfile::SENSOR_DATA)
        .unwrap();
    let frame = SkinFrame {
        distance_m: vec![f64::NAN, 0.02],
        ..SkinFrame::default()
    };
    recorder.write(&topic, 1, 1, &frame).unwrap();
    let bytes = recorder.finish().unwrap().into_inner();
    let read: Vec<_> = RecordingReader::from_bytes(&bytes).collect();
    let back = read[0].decode::<SkinFrame>().unwrap();
    assert!(back.distance_m[0].is_nan());
    assert_eq!(back.distance_m[1], 0.02);
}

#[test]
fn decoding_as_the_wrong_type_is_refused() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let topic = recorder
        .add_topic::<WrenchStamped>("/left/wrench", QosProfile::SENSOR_DATA)
        .unwrap();
    recorder
        .write(&topic, 1, 1, &WrenchStamped::default())
        .unwrap();
    let bytes = recorder.finish().unwrap().into_inner();
    let read: Vec<_> = RecordingReader::from_bytes(&bytes).collect();
    let error = read[0].decode::<PoseStamped>().unwrap_err().to_string();
    assert!(
        error.contains("/left/wrench") && error.contains("WrenchStamped"),
        "{error}"
    );
}

#[test]
fn topics_are_registered_once_and_absolute() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    recorder
        .add_topic::<WrenchStamped>("/left/wrench", QosProfile::SENSOR_DATA)
        .unwrap();
    let again = recorder.add_topic::<WrenchStamped>("/left/wrench", QosProfile::SENSOR_DATA);
    assert!(again
        .unwrap_err()
        .to_string()
        .contains("already registered"));
    let relative = recorder.add_topic::<WrenchStamped>("left/wrench", QosProfile::SENSOR_DATA);
    assert!(relative
        .unwrap_err()
        .to_string()
        .contains("starts with '/'"));
    let mut other = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let foreign = other
        .add_topic::<WrenchStamped>("/x", QosProfile::SENSOR_DATA)
        .unwrap();
    let error = recorder
        .write(&foreign, 0, 0, &WrenchStamped::default())
        .unwrap_err();
    assert!(error.to_string().contains("another recorder"));
}

/// The file as rosbag2 expects it, seen through the `mcap` crate's reader.
#[test]
fn recording_follows_ros2_conventions() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let count = write_sample_mission(&mut recorder, 120).unwrap();
    let bytes = recorder.finish().unwrap().into_inner();

    let header = mcap::read::LinearReader::new(&bytes)
        .unwrap()
        .find_map(|r| match r.unwrap() {
            mcap::records::Record::Header(h) => Some(h),
            _ => None,
        })
        .unwrap();
    assert_eq!(header.profile, "ros2");

    let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
    let stats = summary.stats.as_ref().expect("statistics in the summary");
    assert_eq!(stats.message_count, count);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, 120 * 10_000_000);
    assert!(summary
        .chunk_indexes
        .iter()
        .all(|c| c.compression == "zstd"));
    assert_eq!(summary.channels.len(), 17);
    for channel in summary.channels.values() {
        assert_eq!(channel.message_encoding, "cdr", "{}", channel.topic);
        let qos = &channel.metadata["offered_qos_profiles"];
        assert!(qos.starts_with("- history: 1\n"), "{qos}");
        let schema = channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "ros2msg");
        assert!(schema.name.contains("/msg/"), "{}", schema.name);
    }
    let wrench = summary
        .channels
        .values()
        .find(|c| c.topic == "/left/wrench")
        .unwrap();
    let schema = wrench.schema.as_ref().unwrap();
    assert_eq!(schema.name, "geometry_msgs/msg/WrenchStamped");
    assert_eq!(
        std::str::from_utf8(&schema.data).unwrap(),
        schema_text(&WrenchStamped::DEFINITION)
    );
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        assert_eq!(message.data[..4], [0x00, 0x01, 0x00, 0x00]);
    }
    let metadata_names: Vec<_> = summary
        .metadata_indexes
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    assert_eq!(metadata_names, ["handsight.mission_config"]);
}

#[test]
fn schema_text_lists_each_dependency_once_after_a_delimiter() {
    let text = schema_text(&WrenchStamped::DEFINITION);
    let delimiter = format!("{}\nMSG: ", "=".repeat(80));
    let sections: Vec<&str> = text.split(&delimiter).collect();
    let names: Vec<&str> = sections[1..]
        .iter()
        .map(|s| s.lines().next().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "std_msgs/msg/Header",
            "builtin_interfaces/msg/Time",
            "geometry_msgs/msg/Wrench",
            "geometry_msgs/msg/Vector3"
        ]
    );
    assert!(sections[0].contains("std_msgs/Header header\nWrench wrench"));
    let marker = schema_text(&MarkerArray::DEFINITION);
    assert_eq!(marker.matches("MSG: std_msgs/msg/Header\n").count(), 1);
    assert_eq!(marker.matches("MSG: geometry_msgs/msg/Point\n").count(), 1);
}

/// Every non-primitive field type in every schema has its `MSG:` section.
#[test]
fn every_field_type_is_defined_in_the_schema() {
    const PRIMITIVES: [&str; 16] = [
        "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
        "uint32", "int64", "uint64", "string", "wstring", "time",
    ];
    let definitions = [
        &TFMessage::DEFINITION,
        &WrenchStamped::DEFINITION,
        &PoseStamped::DEFINITION,
        &TwistStamped::DEFINITION,
        &PointCloud2::DEFINITION,
        &MarkerArray::DEFINITION,
        &SkinFrame::DEFINITION,
        &ClassifierBelief::DEFINITION,
        &TreeTransition::DEFINITION,
        &MissionOutcome::DEFINITION,
    ];
    for definition in definitions {
        let text = schema_text(definition);
        let delimiter = format!("{}\nMSG: ", "=".repeat(80));
        let mut package_of_section = vec![definition.name.split('/').next().unwrap().to_string()];
        let mut defined: Vec<String> = vec![definition.name.to_string()];
        for section in text.split(&delimiter).skip(1) {
            let name = section.lines().next().unwrap();
            defined.push(name.to_string());
            package_of_section.push(name.split('/').next().unwrap().to_string());
        }
        for (i, section) in text.split(&delimiter).enumerate() {
            let body = if i == 0 {
                section
            } else {
                section.split_once('\n').unwrap().1
            };
            for line in body.lines() {
                let line = line.split('#').next().unwrap().trim();
                let Some(field_type) = line.split_whitespace().next() else {
                    continue;
                };
                if line.contains('=') {
                    continue; // a constant
                }
                let base = field_type.split('[').next().unwrap();
                if PRIMITIVES.contains(&base) {
                    continue;
                }
                let full = match base.split_once('/') {
                    Some((package, name)) => format!("{package}/msg/{name}"),
                    None => format!("{}/msg/{base}", package_of_section[i]),
                };
                assert!(
                    defined.contains(&full),
                    "{}: {full} not defined",
                    definition.name
                );
            }
        }
    }
}

#[test]
fn sample_mission_reads_back_whole_with_its_outcome() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions {
            chunk_size_bytes: 16 * 1024,
            ..RecorderOptions::default()
        },
        "<memory>",
    )
    .unwrap();
    let count = write_sample_mission(&mut recorder, 200).unwrap();
    let bytes = recorder.finish().unwrap().into_inner();
    let summary = summarize_reader(RecordingReader::from_bytes(&bytes));
    assert_eq!(summary.stop, None);
    assert_eq!(summary.message_count, count);
    assert_eq!(summary.statistics_message_count, Some(count));
    assert_eq!(summary.profile.as_deref(), Some("ros2"));
    assert_eq!(summary.topics.len(), 17);
    let left_wrench = summary
        .topics
        .iter()
        .find(|t| t.topic == "/left/wrench")
        .unwrap();
    assert_eq!(left_wrench.count, 200);
    assert_eq!(left_wrench.type_name, "geometry_msgs/msg/WrenchStamped");
    assert!((summary.duration_s() - 2.0).abs() < 1e-9);
    let outcome = summary.mission_outcome.expect("outcome recorded");
    assert_eq!(outcome.result, "succeeded");
    assert_eq!(summary.metadata[0].0, "handsight.mission_config");
    assert_eq!(summary.metadata[0].1["cycles"], "200");
    let map: BTreeMap<_, _> = summary
        .topics
        .iter()
        .map(|t| (t.topic.clone(), t.count))
        .collect();
    assert_eq!(map["/map/voxels"], 2);
    assert_eq!(map["/perception/beliefs"], 20);
    assert_eq!(map["/tree/transitions"], 8);
}
