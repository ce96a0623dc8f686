//! Recording cost for a 100 Hz mission's topic mix (the synthetic mission
//! of `handsight_bridge::mcap::sample`: /tf, six topics per hand every
//! cycle, beliefs, tree transitions, the voxel map).
//!
//! 1. `long_run`: one pass of 1 million messages into a byte-counting
//!    sink, printing messages/s, MB/s, the real-time factor, and memory
//!    (live Rust heap from a counting allocator, and the process RSS, which
//!    also sees zstd's C allocations) every 100k messages: bounded memory
//!    means flat columns.
//! 2. `read_back`: 100 s of mission read back whole, and decoded.
//! 3. criterion `record_one_second`: 100 cycles (one mission second) per
//!    iteration, as throughput.
//!
//! Run: `cargo bench -p handsight-bridge --bench recorder -- --warm-up-time 1 --measurement-time 3`

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::{Seek, SeekFrom, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use criterion::{criterion_group, Criterion, Throughput};
use handsight_bridge::mcap::sample::{MissionTopics, SampleMission, CYCLE_NS};
use handsight_bridge::mcap::{
    RecordedMessage, Recorder, RecorderOptions, RecordingReader, RosMessage,
};

struct CountingAllocator;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

/// Discards bytes but keeps the file's length and position, so the writer
/// can seek back to patch chunk headers as on a real file.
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

fn rss_kib(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

/// Uncompressed CDR bytes the mission writes per second, measured by a
/// recording without compression.
fn long_run() {
    const TARGET: u64 = 1_000_000;
    let mut recorder = Recorder::new(
        CountingSink::default(),
        RecorderOptions::default(),
        "<sink>",
    )
    .unwrap();
    let topics = MissionTopics::register(&mut recorder).unwrap();
    let mut mission = SampleMission::new();
    let mut written = 0u64;
    let mut cycle = 0u64;
    let mut next_report = 100_000u64;
    println!("long_run: messages  live_heap_kib  peak_heap_kib  rss_kib");
    let start = Instant::now();
    while written < TARGET {
        written += u64::from(mission.write_cycle(&mut recorder, &topics, cycle).unwrap());
        cycle += 1;
        if written >= next_report {
            println!(
                "long_run: {written:>8}  {:>13}  {:>13}  {:>7}",
                LIVE.load(Ordering::Relaxed) / 1024,
                PEAK.load(Ordering::Relaxed) / 1024,
                rss_kib("VmRSS:")
            );
            next_report += 100_000;
        }
    }
    let sink = recorder.finish().unwrap();
    let wall_s = start.elapsed().as_secs_f64();
    let mission_s = (cycle * CYCLE_NS) as f64 * 1e-9;

    // The same run without compression gives the CDR volume.
    let raw = RecorderOptions {
        compression: None,
        ..RecorderOptions::default()
    };
    let mut recorder = Recorder::new(CountingSink::default(), raw, "<sink>").unwrap();
    let topics = MissionTopics::register(&mut recorder).unwrap();
    let mut mission = SampleMission::new();
    for c in 0..cycle {
        mission.write_cycle(&mut recorder, &topics, c).unwrap();
    }
    let raw_len = recorder.finish().unwrap().len;

    println!(
        "long_run: {written} messages, {cycle} cycles = {mission_s:.0} s of mission in {wall_s:.2} s wall: {:.0} messages/s, {:.1} MB/s uncompressed (CDR and MCAP records; {:.1} MB/s written, zstd ratio {:.2}), {:.0}x real time; peak heap {} KiB, peak RSS {} KiB",
        written as f64 / wall_s,
        raw_len as f64 / wall_s / 1e6,
        sink.len as f64 / wall_s / 1e6,
        raw_len as f64 / sink.len as f64,
        mission_s / wall_s,
        PEAK.load(Ordering::Relaxed) / 1024,
        rss_kib("VmHWM:"),
    );
}

/// Reading back: 100 s of mission recorded in memory (zstd), then read
/// whole by `RecordingReader` (decompression, CRC checks, one owned message
/// each) and every message decoded to its type.
fn read_back() {
    let mut recorder = Recorder::new(
        std::io::Cursor::new(Vec::new()),
        RecorderOptions::default(),
        "<memory>",
    )
    .unwrap();
    let topics = MissionTopics::register(&mut recorder).unwrap();
    let mut mission = SampleMission::new();
    for cycle in 0..10_000 {
        mission.write_cycle(&mut recorder, &topics, cycle).unwrap();
    }
    let bytes = recorder.finish().unwrap().into_inner();
    let start = Instant::now();
    let mut count = 0u64;
    let mut payload = 0u64;
    for message in RecordingReader::from_bytes(&bytes) {
        count += 1;
        payload += message.data.len() as u64;
    }
    let read_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut decoded = 0u64;
    for message in RecordingReader::from_bytes(&bytes) {
        decode_any(&message);
        decoded += 1;
    }
    let decode_s = start.elapsed().as_secs_f64();
    println!(
        "read_back: {count} messages ({:.1} MB of CDR) read in {read_s:.3} s: {:.0} messages/s, {:.0} MB/s; read and decoded in {decode_s:.3} s: {:.0} messages/s, {:.0}x real time",
        payload as f64 / 1e6,
        count as f64 / read_s,
        payload as f64 / read_s / 1e6,
        decoded as f64 / decode_s,
        100.0 / decode_s,
    );
}

fn decode_any(message: &RecordedMessage) {
    use handsight_bridge::mcap::msgs::{
        geometry_msgs::*, handsight_msgs::*, sensor_msgs::PointCloud2, tf2_msgs::TFMessage,
        visualization_msgs::MarkerArray,
    };
    fn go<T: RosMessage>(message: &RecordedMessage) {
        std::hint::black_box(message.decode::<T>().unwrap());
    }
    match &*message.type_name {
        "geometry_msgs/msg/WrenchStamped" => go::<WrenchStamped>(message),
        "geometry_msgs/msg/PoseStamped" => go::<PoseStamped>(message),
        "geometry_msgs/msg/TwistStamped" => go::<TwistStamped>(message),
        "handsight_msgs/msg/SkinFrame" => go::<SkinFrame>(message),
        "sensor_msgs/msg/PointCloud2" => go::<PointCloud2>(message),
        "tf2_msgs/msg/TFMessage" => go::<TFMessage>(message),
        "visualization_msgs/msg/MarkerArray" => go::<MarkerArray>(message),
        "handsight_msgs/msg/ClassifierBelief" => go::<ClassifierBelief>(message),
        "handsight_msgs/msg/TreeTransition" => go::<TreeTransition>(message),
        "handsight_msgs/msg/MissionOutcome" => go::<MissionOutcome>(message),
        other => panic!("no decoder for {other}"),
    }
}

fn record_one_second(c: &mut Criterion) {
    // Messages in one mission second, counted once.
    let mut probe = Recorder::new(
        CountingSink::default(),
        RecorderOptions::default(),
        "<sink>",
    )
    .unwrap();
    let probe_topics = MissionTopics::register(&mut probe).unwrap();
    let mut probe_mission = SampleMission::new();
    let per_second: u64 = (0..100)
        .map(|cycle| {
            u64::from(
                probe_mission
                    .write_cycle(&mut probe, &probe_topics, cycle)
                    .unwrap(),
            )
        })
        .sum();

    let mut group = c.benchmark_group("recorder");
    group.throughput(Throughput::Elements(per_second));
    let mut recorder = Recorder::new(
        CountingSink::default(),
        RecorderOptions::default(),
        "<sink>",
    )
    .unwrap();
    let topics = MissionTopics::register(&mut recorder).unwrap();
    let mut mission = SampleMission::new();
    let mut cycle = 0u64;
    group.bench_function("one_mission_second_zstd", |b| {
        b.iter(|| {
            for _ in 0..100 {
                mission.write_cycle(&mut recorder, &topics, cycle).unwrap();
                cycle += 1;
            }
        })
    });
    group.finish();
}

criterion_group!(benches, record_one_second);

fn main() {
    long_run();
    read_back();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
