//! Scripted task test 7 (issue 8): one seed twice gives identical reports
//! (all but the wall time) and identical recordings.

mod common;

use handsight_bridge::mcap::{RecordedMessage, RecordingReader};

#[test]
fn one_seed_twice_gives_identical_reports_and_recordings() {
    let a = common::run_mission("determinism", "task-determinism-a");
    let b = common::run_mission("determinism", "task-determinism-b");
    let mut ra = a.report.clone();
    let mut rb = b.report.clone();
    ra.wall_time_s = 0.0;
    rb.wall_time_s = 0.0;
    // Bit for bit: compare the JSON text, not float tolerance.
    assert_eq!(
        serde_json::to_string(&ra).unwrap(),
        serde_json::to_string(&rb).unwrap()
    );
    let svg_a = std::fs::read_to_string(a.dir.join("summary.svg")).unwrap();
    let svg_b = std::fs::read_to_string(b.dir.join("summary.svg")).unwrap();
    let strip = |s: &str| {
        s.lines()
            .filter(|l| !l.contains("wall"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(strip(&svg_a), strip(&svg_b));
    // The recordings: every message identical (topic, times, CDR bytes);
    // only the result metadata differs, by the wall time in the report.
    let read = |dir: &std::path::Path| {
        let mut reader = RecordingReader::open(dir.join("recording.mcap")).unwrap();
        let messages: Vec<RecordedMessage> = reader.by_ref().collect();
        assert!(reader.stop().is_none(), "{:?}", reader.stop());
        messages
    };
    let (ma, mb) = (read(&a.dir), read(&b.dir));
    assert!(ma.len() > 1000, "{} messages", ma.len());
    assert_eq!(ma.len(), mb.len());
    for (x, y) in ma.iter().zip(&mb) {
        assert_eq!(x, y, "first difference on {}", x.topic);
    }
}
