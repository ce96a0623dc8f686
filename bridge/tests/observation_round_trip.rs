//! Observation -> MCAP -> Observation: every field comes back equal (the
//! time to the nanosecond a ROS stamp holds), through every topic of the
//! robot boundary, and damaged or malformed files are refused with the
//! topic, time and field named.

use std::io::Cursor;

use handsight_bridge::mcap::msgs::handsight_msgs::SkinFrame as SkinFrameMsg;
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::{
    ns_to_time_s, time_s_to_ns, ObservationReader, ObservationWriter, Recorder, RecorderOptions,
    RecordingReader, StopCause,
};
use handsight_bridge::BridgeError;
use handsight_robot::{
    Command, EePose, GripperObservation, HandCommand, HandObservation, Observation, PerHand,
    SkinLayout, Twist, Wrench,
};
use nalgebra::{UnitQuaternion, Vector3};

/// A deterministic pseudo-random number in [0, 1) from a counter.
fn noise(i: u64) -> f64 {
    let x = i.wrapping_mul(0x9E37_79B9_7F4A_7C15).rotate_left(17) ^ 0xD1B5_4A32_D192_ED03;
    (x.wrapping_mul(0xBF58_476D_1CE4_E5B9) >> 11) as f64 / (1u64 << 53) as f64
}

/// Frame `i` of a made-up run: moving hands, wrenches, skin readings with
/// detected and undetected distances, invalid cells, a gripper on some
/// frames, and the right hand's cell frames changing at frame 20.
fn observation(i: u64, layout: &SkinLayout) -> Observation {
    let hand = |h: u64| {
        let seed = i * 1000 + h * 500;
        let pose = EePose::new(
            Vector3::new(noise(seed), noise(seed + 1), 0.1 + noise(seed + 2)),
            UnitQuaternion::from_euler_angles(noise(seed + 3), noise(seed + 4), noise(seed + 5)),
        );
        let mut obs = HandObservation::idle(pose, layout);
        obs.twist = Twist::new(
            Vector3::new(noise(seed + 6) - 0.5, 0.01, -0.02),
            Vector3::new(0.0, noise(seed + 7), 0.3),
        );
        obs.wrist_wrench = Wrench::new(
            Vector3::new(noise(seed + 8) * 3.0, -1.5, 9.81),
            Vector3::new(0.01, noise(seed + 9), -0.2),
        );
        for (k, cell) in obs.skin.cells.iter_mut().enumerate() {
            let s = seed + 10 + 7 * k as u64;
            cell.proximity_raw = noise(s);
            cell.distance_m = (noise(s + 1) < 0.6).then(|| 0.03 * noise(s + 2));
            cell.forces_n = [noise(s + 3), 0.5 * noise(s + 4), 0.0];
            cell.valid = noise(s + 5) > 0.1;
            if h == 1 && i >= 20 {
                cell.pose_in_hand.translation.vector.z += 0.001;
            }
        }
        obs
    };
    let mut obs = Observation::new(i as f64 * 0.01, PerHand::new(hand(0), hand(1)));
    if i.is_multiple_of(3) {
        obs.gripper = Some(GripperObservation {
            width_m: 0.05 + 0.001 * i as f64,
            force_n: noise(i),
        });
    }
    obs
}

fn command(i: u64) -> Command {
    let mut c = Command::hold();
    c.hands.left = HandCommand::Twist(Twist::new(Vector3::new(0.05, 0.0, -0.01), Vector3::zeros()));
    if i.is_multiple_of(5) {
        c.hands.right = HandCommand::Pose(EePose::identity());
        c.gripper_width_m = Some(0.04);
    }
    c
}

fn record(frames: u64, chunk_size_bytes: u64) -> (Vec<Observation>, Vec<u8>) {
    let layout = SkinLayout::tomm_hand();
    let options = RecorderOptions {
        chunk_size_bytes,
        ..RecorderOptions::default()
    };
    let mut recorder = Recorder::new(Cursor::new(Vec::new()), options, "<memory>").unwrap();
    let mut writer = ObservationWriter::register(&mut recorder).unwrap();
    let mut written = Vec::new();
    for i in 0..frames {
        let obs = observation(i, &layout);
        writer.write_observation(&mut recorder, &obs).unwrap();
        writer
            .write_command(&mut recorder, obs.time_s, &command(i))
            .unwrap();
        written.push(obs);
    }
    (written, recorder.finish().unwrap().into_inner())
}

/// What reading back gives for `obs`: its time rounded to the nanosecond.
fn as_recorded(obs: &Observation) -> Observation {
    let mut expected = obs.clone();
    expected.time_s = ns_to_time_s(time_s_to_ns("t", obs.time_s).unwrap());
    assert!((expected.time_s - obs.time_s).abs() <= 0.5e-9);
    expected
}

#[test]
fn every_field_round_trips() {
    let (written, bytes) = record(40, 1 << 20);
    let mut reader = ObservationReader::new(RecordingReader::from_bytes(&bytes));
    let read: Vec<Observation> = reader.by_ref().map(Result::unwrap).collect();
    assert!(reader.stop().is_none(), "{:?}", reader.stop());
    assert_eq!(reader.dropped_frames(), 0);
    assert_eq!(read.len(), written.len());
    for (back, obs) in read.iter().zip(&written) {
        assert_eq!(back, &as_recorded(obs), "frame at {} s", obs.time_s);
        // Bit for bit, the values perception reads.
        let cell = &back.hands.left.skin.cells[7];
        let orig = &obs.hands.left.skin.cells[7];
        assert_eq!(cell.proximity_raw.to_bits(), orig.proximity_raw.to_bits());
        assert_eq!(
            back.hands.right.pose.orientation.coords.map(f64::to_bits),
            obs.hands.right.pose.orientation.coords.map(f64::to_bits)
        );
    }
    // The cell frames went out twice per hand at most (left once, right
    // again when they changed).
    let cell_pose_messages = RecordingReader::from_bytes(&bytes)
        .filter(|m| m.topic.ends_with("skin/cell_poses"))
        .count();
    assert_eq!(cell_pose_messages, 3);
    let commands = RecordingReader::from_bytes(&bytes)
        .filter(|m| m.topic.contains("cmd_") || &*m.topic == "/gripper/command")
        .count();
    assert_eq!(commands, 40 * 2 + 8);
}

#[test]
fn a_truncated_recording_reads_whole_frames_up_to_the_damage() {
    let (written, bytes) = record(60, 16 * 1024);
    // A third and half way: inside the messages; 100 bytes short: inside
    // the summary, after every message.
    for cut in [bytes.len() / 3, bytes.len() / 2, bytes.len() - 100] {
        let mut reader = ObservationReader::new(RecordingReader::from_bytes(&bytes[..cut]));
        let read: Vec<Observation> = reader.by_ref().map(Result::unwrap).collect();
        let stop = reader.stop().expect("a cut file stops early");
        assert_eq!(stop.cause, StopCause::Truncated, "cut at {cut}");
        assert!(
            !read.is_empty() && read.len() <= written.len(),
            "cut at {cut}"
        );
        if cut < bytes.len() / 2 + 1 {
            assert!(read.len() < written.len(), "cut at {cut}");
        }
        for (back, obs) in read.iter().zip(&written) {
            assert_eq!(back, &as_recorded(obs));
        }
    }
}

#[test]
fn unrecordable_times_are_refused() {
    let layout = SkinLayout::tomm_hand();
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let mut writer = ObservationWriter::register(&mut recorder).unwrap();
    for bad in [-0.01, f64::NAN, f64::INFINITY] {
        let mut obs = observation(0, &layout);
        obs.time_s = bad;
        let error = writer.write_observation(&mut recorder, &obs).unwrap_err();
        assert!(error.to_string().contains("observation.time_s"), "{error}");
    }
}

#[test]
fn a_malformed_skin_frame_names_topic_time_and_field() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let cell_poses = recorder
        .add_topic::<handsight_bridge::mcap::msgs::geometry_msgs::PoseArray>(
            "/left/skin/cell_poses",
            handsight_bridge::mcap::QosProfile::DEFAULT,
        )
        .unwrap();
    let skin = recorder
        .add_topic::<SkinFrameMsg>(
            "/left/skin/raw",
            handsight_bridge::mcap::QosProfile::DEFAULT,
        )
        .unwrap();
    let poses = vec![Default::default(); 44];
    recorder
        .write(
            &cell_poses,
            5,
            5,
            &handsight_bridge::mcap::msgs::geometry_msgs::PoseArray {
                header: Header::new(5, "left_hand"),
                poses,
            },
        )
        .unwrap();
    let short = SkinFrameMsg {
        header: Header::new(5, "left_hand"),
        hand: "left".into(),
        proximity_raw: vec![0.0; 44],
        distance_m: vec![f64::NAN; 44],
        forces_n: vec![0.0; 43 * 3],
        valid: vec![true; 44],
    };
    recorder.write(&skin, 5, 5, &short).unwrap();
    let bytes = recorder.finish().unwrap().into_inner();
    let mut reader = ObservationReader::new(RecordingReader::from_bytes(&bytes));
    let error = reader.next().unwrap().unwrap_err();
    assert!(matches!(error, BridgeError::BadRecordedValue { .. }));
    let text = error.to_string();
    assert!(
        text.contains("/left/skin/raw") && text.contains("5 ns") && text.contains("forces_n"),
        "{text}"
    );
    assert!(text.contains("129 entries, expected 132"), "{text}");
}

#[test]
fn one_input_gives_one_file_bit_for_bit() {
    let (_, first) = record(30, 8 * 1024);
    let (_, second) = record(30, 8 * 1024);
    assert_eq!(first, second);
}

proptest::proptest! {
    // A fixed seed: every run (CI included) tries the same cases.
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261225),
        ..proptest::prelude::ProptestConfig::default()
    })]

    /// Cut anywhere: no panic, and what is read is a prefix of what was
    /// written, frame for frame.
    #[test]
    fn a_cut_anywhere_reads_a_prefix_of_whole_frames(cut_share in 0.0f64..1.0) {
        let (written, bytes) = RECORDING.with(|r| r.clone());
        let cut = (cut_share * bytes.len() as f64) as usize;
        let mut reader = ObservationReader::new(RecordingReader::from_bytes(&bytes[..cut]));
        let mut read = 0;
        for (back, obs) in reader.by_ref().zip(&written) {
            proptest::prop_assert_eq!(&back.unwrap(), &as_recorded(obs));
            read += 1;
        }
        proptest::prop_assert!(read <= written.len());
        proptest::prop_assert!(reader.stop().is_some() || read == written.len());
    }
}

thread_local! {
    static RECORDING: (Vec<Observation>, Vec<u8>) = record(40, 8 * 1024);
}

#[test]
fn the_robot_boundary_sample_reads_back_with_its_gripper() {
    let mut recorder = Recorder::new(
        Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let written =
        handsight_bridge::mcap::sample::write_sample_robot_boundary(&mut recorder, 50).unwrap();
    // Per frame: /tf, gripper state, 4 per hand, a twist and a pose
    // command and the gripper width (13); the cell frames once per hand.
    assert_eq!(written, 50 * 13 + 2);
    let bytes = recorder.finish().unwrap().into_inner();
    let read: Vec<Observation> = ObservationReader::new(RecordingReader::from_bytes(&bytes))
        .map(Result::unwrap)
        .collect();
    assert_eq!(read.len(), 50);
    assert!(read.iter().all(|o| o.gripper.is_some()));
    assert!(read.iter().all(|o| o.validate(44).is_ok()));
}
