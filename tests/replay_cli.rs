//! `handsight replay` end to end: write the synthetic sample, summarise it,
//! summarise a truncated copy, and refuse a missing file.

use std::path::PathBuf;
use std::process::{Command, Output};

fn handsight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsight"))
        .args(args)
        .output()
        .expect("handsight runs")
}

fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsight-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn replay_summarises_a_sample_and_a_truncated_copy() {
    let path = temp_path("sample.mcap");
    let path_str = path.to_str().unwrap();
    let out = handsight(&["replay", "--write-sample", "--cycles", "150", path_str]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let written: u64 = stdout.split_whitespace().nth(1).unwrap().parse().unwrap();

    let out = handsight(&["replay", path_str]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("profile: ros2"), "{stdout}");
    assert!(
        stdout.contains(&format!("messages: {written} on 17 topics over 1.500 s")),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "/left/wrench           geometry_msgs/msg/WrenchStamped            150     100.0"
        ),
        "{stdout}"
    );
    assert!(
        stdout.contains("mission outcome: synthetic_sample succeeded after 1.500 s"),
        "{stdout}"
    );
    assert!(
        stdout.contains("metadata handsight.mission_config: 3 entries"),
        "{stdout}"
    );
    assert!(
        stdout.contains("recording read whole to its end"),
        "{stdout}"
    );
    assert!(
        stdout.contains(&format!("statistics record: {written} messages, as read")),
        "{stdout}"
    );

    let bytes = std::fs::read(&path).unwrap();
    let cut = bytes.len() * 2 / 3;
    let truncated = temp_path("truncated.mcap");
    std::fs::write(&truncated, &bytes[..cut]).unwrap();
    let out = handsight(&["replay", truncated.to_str().unwrap()]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(2), "{stdout}");
    assert!(
        stdout.contains("damaged recording: stopped at byte"),
        "{stdout}"
    );
    assert!(stdout.contains(&format!("of {cut} after")), "{stdout}");
    assert!(
        stdout.contains("mission outcome: none recorded"),
        "{stdout}"
    );
    std::fs::remove_dir_all(path.parent().unwrap()).ok();
}

#[test]
fn replay_of_a_missing_file_fails_with_its_name() {
    let out = handsight(&["replay", "/nonexistent/recording.mcap"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("opening /nonexistent/recording.mcap"),
        "{stderr}"
    );
}

#[test]
fn replay_of_a_file_that_is_not_mcap_says_so() {
    let path = temp_path("not.mcap");
    std::fs::write(&path, b"this is not an mcap file at all").unwrap();
    let out = handsight(&["replay", path.to_str().unwrap()]);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(2), "{stdout}");
    assert!(stdout.contains("Bad magic"), "{stdout}");
    assert!(stdout.contains("after 0 whole messages"), "{stdout}");
}
