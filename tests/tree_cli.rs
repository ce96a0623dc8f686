//! `handsight tree run | check | show` end to end, through the binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn handsight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsight"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run handsight")
}

fn temp_tree(name: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsight-tree-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!(r#"<root BTCPP_format="4"><BehaviorTree ID="T">{body}</BehaviorTree></root>"#),
    )
    .unwrap();
    path
}

#[test]
fn demo_runs_to_success_and_prints_transitions() {
    let out = handsight(&["tree", "run", "configs/trees/demo.xml"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("Demo/mission/lift_and_hold"), "{stdout}");
    assert!(stdout.contains("IDLE -> RUNNING"));
    assert!(
        stdout.trim_end().ends_with("s of simulated time)"),
        "{stdout}"
    );
}

#[test]
fn json_is_one_object_with_numbers_as_numbers() {
    let out = handsight(&["tree", "run", "configs/trees/demo.xml", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(v["status"], "SUCCESS");
    assert_eq!(v["ticks"], 421);
    assert_eq!(v["blackboard"]["pushes"], 2);
    assert_eq!(v["blackboard"]["confidence"], 0.95);
    assert!(out.stderr.is_empty());
}

#[test]
fn the_same_run_twice_gives_the_same_output() {
    let a = handsight(&["tree", "run", "configs/trees/demo.xml"]);
    let b = handsight(&["tree", "run", "configs/trees/demo.xml"]);
    assert_eq!(a.stdout, b.stdout);
}

#[test]
fn trace_goes_to_stderr_and_set_seeds_the_blackboard() {
    let tree = temp_tree(
        "set.xml",
        r#"<Sequence><ScriptCondition code="speed > 1.5 &amp;&amp; name == 'left'"/><Script code="n := n + 1"/></Sequence>"#,
    );
    let out = handsight(&[
        "tree",
        "run",
        tree.to_str().unwrap(),
        "--json",
        "--trace",
        "--set",
        "speed=2.5",
        "--set",
        "name=left",
        "--set",
        "n=41",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["blackboard"]["n"], 42.0);
    assert_eq!(v["blackboard"]["name"], "left");
    assert!(String::from_utf8(out.stderr)
        .unwrap()
        .contains("IDLE -> RUNNING"));
}

#[test]
fn exit_codes_for_failure_unfinished_and_error() {
    let fail = temp_tree("fail.xml", "<AlwaysFailure/>");
    let out = handsight(&["tree", "run", fail.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["status"], "FAILURE");

    let long = temp_tree("long.xml", r#"<Sleep msec="1000"/>"#);
    let out = handsight(&[
        "tree",
        "run",
        long.to_str().unwrap(),
        "--json",
        "--max-ticks",
        "3",
    ]);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        (v["status"].as_str(), v["ticks"].as_u64()),
        (Some("RUNNING"), Some(3))
    );

    let out = handsight(&["tree", "run", "tests/fixtures/broken_tree.xml"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.contains("tests/fixtures/broken_tree.xml:4:7"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn check_reports_every_problem_with_positions() {
    let out = handsight(&["tree", "check", "tests/fixtures/broken_tree.xml"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8(out.stderr).unwrap();
    for expected in [
        "broken_tree.xml:4:14: node 'Sleep': unknown port 'msecs'",
        "broken_tree.xml:4:7: node 'Sleep': missing port 'msec'",
        "broken_tree.xml:5:7: node 'Fallbak': unknown node ID 'Fallbak'; did you mean 'Fallback'",
        "broken_tree.xml:8:30: node 'Script': script syntax error",
        "4 problems",
    ] {
        assert!(
            stderr.contains(expected),
            "missing {expected:?} in\n{stderr}"
        );
    }
    let out = handsight(&["tree", "check", "configs/trees/demo.xml"]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn show_draws_the_tree_with_ports() {
    let out = handsight(&["tree", "show", "configs/trees/demo.xml"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.starts_with("Demo (24 nodes)"), "{stdout}");
    assert!(
        stdout.contains("└── lift_and_hold (Sleep) msec=\"2000\""),
        "{stdout}"
    );
}

#[test]
fn every_tree_under_configs_checks_clean() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/trees");
    let mut checked = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "xml") {
            let out = handsight(&["tree", "check", path.to_str().unwrap()]);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            checked += 1;
        }
    }
    assert!(checked >= 1);
}
