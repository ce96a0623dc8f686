//! Recording cost of a mission's per-cycle topics as `handsight run`
//! writes them: the robot boundary through `ObservationWriter` (/tf, per
//! hand pose, velocity, wrist wrench, 44-cell skin frame, twist command)
//! plus, per hand, the 44-point tactile cloud and the two virtual
//! wrenches: 17 messages a cycle, 1,700 per mission second (the rare
//! topics, map, beliefs and transitions, add under 1 %). Into a sink that
//! counts bytes (no disk); zstd in the writing thread.
//!
//! Run: `cargo bench -p handsight-bridge --bench observation_recording -- --warm-up-time 1 --measurement-time 3`

use std::io::{Seek, SeekFrom, Write};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use handsight_bridge::mcap::msgs::geometry_msgs::WrenchStamped;
use handsight_bridge::mcap::msgs::sensor_msgs::{tactile_cloud, ColoredPoint, PointCloud2};
use handsight_bridge::mcap::msgs::std_msgs::Header;
use handsight_bridge::mcap::{
    hand_frame, topics, wrench_msg, ObservationWriter, Recorder, RecorderOptions, TopicHandle,
};
use handsight_robot::{
    Command, EePose, Hand, HandCommand, HandObservation, Observation, PerHand, SkinLayout, Twist,
    Wrench,
};
use nalgebra::{UnitQuaternion, Vector3};

#[derive(Default)]
struct CountingSink {
    position: u64,
    len: u64,
}

impl Write for CountingSink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.position += buf.len() as u64;
        self.len = self.len.max(self.position);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Seek for CountingSink {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.position = match pos {
            SeekFrom::Start(p) => p,
            SeekFrom::End(d) => (self.len as i64 + d) as u64,
            SeekFrom::Current(d) => (self.position as i64 + d) as u64,
        };
        Ok(self.position)
    }
}

struct Mission {
    writer: ObservationWriter,
    clouds: [TopicHandle<PointCloud2>; 2],
    virtual_wrenches: [TopicHandle<WrenchStamped>; 4],
    observation: Observation,
    points: Vec<ColoredPoint>,
    cycle: u64,
}

impl Mission {
    fn new(recorder: &mut Recorder<CountingSink>) -> Self {
        let layout = SkinLayout::tomm_hand();
        let writer = ObservationWriter::register(recorder).unwrap();
        let clouds = Hand::BOTH.map(|h| {
            recorder
                .add_topic(
                    &topics::hand_topic(h.name(), topics::SKIN_CLOUD),
                    topics::SENSOR_QOS,
                )
                .unwrap()
        });
        let virtual_wrenches = [0, 1, 2, 3].map(|i| {
            let hand = Hand::BOTH[i / 2].name();
            let leaf = ["virtual_wrench/force", "virtual_wrench/proximity"][i % 2];
            recorder
                .add_topic(&topics::hand_topic(hand, leaf), topics::SENSOR_QOS)
                .unwrap()
        });
        let hand = HandObservation::idle(EePose::identity(), &layout);
        Self {
            writer,
            clouds,
            virtual_wrenches,
            observation: Observation::new(0.0, PerHand::new(hand.clone(), hand)),
            points: vec![ColoredPoint::default(); 44],
            cycle: 0,
        }
    }

    /// One cycle with values that change (so zstd sees a moving signal).
    fn write_cycle(&mut self, recorder: &mut Recorder<CountingSink>) -> u64 {
        let t = self.cycle as f64 * 0.01;
        self.observation.time_s = t;
        for (i, hand) in [
            &mut self.observation.hands.left,
            &mut self.observation.hands.right,
        ]
        .into_iter()
        .enumerate()
        {
            let phase = t + i as f64;
            hand.pose = EePose::new(
                Vector3::new(0.3 + 0.05 * phase.sin(), 0.2 - 0.4 * i as f64, 0.1),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1 * phase),
            );
            hand.twist = Twist::new(Vector3::new(0.05 * phase.cos(), 0.0, 0.0), Vector3::zeros());
            hand.wrist_wrench = Wrench::new(
                Vector3::new(0.3 * phase.sin(), 0.1, 9.8),
                Vector3::new(0.0, 0.02 * phase.cos(), 0.0),
            );
            for (k, cell) in hand.skin.cells.iter_mut().enumerate() {
                let s = (phase * 3.0 + k as f64 * 0.3).sin();
                cell.proximity_raw = 0.5 + 0.5 * s;
                cell.distance_m = (s > -0.5).then_some(0.015 + 0.01 * s);
                cell.forces_n = [0.1 * (1.0 + s), 0.05, 0.0];
            }
        }
        let mut written = self
            .writer
            .write_observation(recorder, &self.observation)
            .unwrap();
        let mut command = Command::hold();
        command.hands.left = HandCommand::Twist(self.observation.hands.left.twist);
        written += self.writer.write_command(recorder, t, &command).unwrap();
        let t_ns = (t * 1e9).round() as u64;
        for (i, hand) in Hand::BOTH.iter().enumerate() {
            for (k, p) in self.points.iter_mut().enumerate() {
                let s = (t * 3.0 + k as f64 * 0.3).sin() as f32;
                *p = ColoredPoint {
                    xyz: [0.3 + 0.01 * s, 0.2 - 0.4 * i as f32, 0.1 + 0.001 * k as f32],
                    rgb: [(128.0 + 127.0 * s) as u8, 200, 10],
                };
            }
            let cloud = tactile_cloud(Header::new(t_ns, "world"), &self.points);
            recorder.write(&self.clouds[i], t_ns, t_ns, &cloud).unwrap();
            for j in 0..2 {
                let msg = WrenchStamped {
                    header: Header::new(t_ns, hand_frame(hand.name())),
                    wrench: wrench_msg(&self.observation.hands[*hand].wrist_wrench),
                };
                recorder
                    .write(&self.virtual_wrenches[2 * i + j], t_ns, t_ns, &msg)
                    .unwrap();
            }
            written += 3;
        }
        self.cycle += 1;
        written
    }
}

fn one_mission_second(c: &mut Criterion) {
    let mut recorder = Recorder::new(
        CountingSink::default(),
        RecorderOptions::default(),
        "<sink>",
    )
    .unwrap();
    let mut mission = Mission::new(&mut recorder);
    // Messages and compressed bytes of the first 10 mission seconds.
    let mut messages = 0;
    for _ in 0..1000 {
        messages += mission.write_cycle(&mut recorder);
    }
    let sink = recorder.finish().unwrap();
    let raw_options = RecorderOptions {
        compression: None,
        ..RecorderOptions::default()
    };
    let mut raw = Recorder::new(CountingSink::default(), raw_options, "<sink>").unwrap();
    let mut raw_mission = Mission::new(&mut raw);
    for _ in 0..1000 {
        raw_mission.write_cycle(&mut raw);
    }
    let raw_sink = raw.finish().unwrap();
    println!(
        "mission mix: {} messages per mission second, {:.0} kB per mission second uncompressed, \
         {:.0} kB written (zstd)",
        messages / 10,
        raw_sink.len as f64 / 10.0 / 1e3,
        sink.len as f64 / 10.0 / 1e3
    );

    let mut recorder = Recorder::new(
        CountingSink::default(),
        RecorderOptions::default(),
        "<sink>",
    )
    .unwrap();
    let mut mission = Mission::new(&mut recorder);
    let mut group = c.benchmark_group("observation_recording");
    group.throughput(Throughput::Elements(messages / 10));
    group.bench_function("one_mission_second_zstd", |b| {
        b.iter(|| {
            for _ in 0..100 {
                mission.write_cycle(&mut recorder);
            }
        })
    });
    group.finish();
}

criterion_group!(benches, one_mission_second);
criterion_main!(benches);
