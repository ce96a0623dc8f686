//! `handsight run` and `handsight campaign` through the binary: bad mission
//! files (scripted task test 9), exit codes, the outputs of a run, an
//! interrupted run's report and recording (test 8's binary half), the
//! robot choice, and a small campaign with its shards merged.

mod common;

use common::{handsight, out_dir, run_mission};
use handsight_behaviors::mission::MissionOutcome;
use handsight_bridge::mcap::{topics, RecordingReader};

fn stderr_of(args: &[&str]) -> (Option<i32>, String) {
    let out = handsight(args);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_mission_files_give_clear_errors() {
    let dir = out_dir("mission-cli-bad");
    let out = dir.to_str().unwrap();
    let (code, err) = stderr_of(&["run", "tests/missions/bad_unknown_class.toml", "--out", out]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("target.object = \"teapot\""), "{err}");
    assert!(
        err.contains("unknown object class; valid: tomato_soup_can"),
        "{err}"
    );
    assert!(
        err.contains("bad_unknown_class.toml:"),
        "names the file and line: {err}"
    );

    let (code, err) = stderr_of(&["run", "tests/missions/bad_missing_model.toml", "--out", out]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("classifier.model"), "{err}");
    assert!(err.contains("no_such_model"), "{err}");

    let (code, err) = stderr_of(&["run", "tests/missions/bad_unknown_node.toml", "--out", out]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("TeleportTheTarget"), "{err}");
    assert!(err.contains("unknown_node_tree.xml"), "{err}");

    let (code, err) = stderr_of(&["run", "tests/missions/no_such_mission.toml"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("no_such_mission.toml"), "{err}");
}

#[test]
fn the_calibrated_classifier_is_refused_on_ros2() {
    let (code, err) = stderr_of(&[
        "run",
        "tests/missions/lone_target.toml",
        "--robot",
        "ros2",
        "--out",
        out_dir("mission-cli-ros2").to_str().unwrap(),
    ]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("the calibrated classifier reads simulator ground truth"),
        "{err}"
    );
}

#[test]
fn an_interrupted_run_stops_safely_and_still_writes_report_and_recording() {
    let dir = out_dir("mission-cli-interrupt");
    let out = handsight(&[
        "run",
        "tests/missions/among_non_targets.toml",
        "--out",
        dir.to_str().unwrap(),
        "--interrupt-at-s",
        "15",
        "--progress",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "aborted is exit code 2: {err}");
    // The live status line was drawn (forced with --progress).
    assert!(err.contains("coverage L"), "{err}");
    let report: handsight_behaviors::mission::MissionReport =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(report.outcome, MissionOutcome::Aborted);
    assert!(
        report.reason.contains("interrupted (Ctrl-C)"),
        "{}",
        report.reason
    );
    assert!(
        report.sim_time_s > 14.9 && report.sim_time_s < 30.0,
        "{}",
        report.sim_time_s
    );
    let recording = dir.join("recording.mcap");
    let replay = handsight(&["replay", recording.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&replay.stdout);
    assert_eq!(
        replay.status.code(),
        Some(0),
        "{text}{}",
        String::from_utf8_lossy(&replay.stderr)
    );
    assert!(text.contains("aborted"), "{text}");
    let mut reader = RecordingReader::open(&recording).unwrap();
    let outcomes = reader
        .by_ref()
        .filter(|m| &*m.topic == topics::MISSION_OUTCOME)
        .count();
    assert!(reader.stop().is_none(), "{:?}", reader.stop());
    assert_eq!(outcomes, 1);
}

#[test]
fn a_run_writes_report_summary_and_recording_and_exits_by_outcome() {
    let run = run_mission("lone_target", "mission-cli-outputs");
    assert_eq!(
        run.report.outcome,
        MissionOutcome::Retrieved,
        "{}",
        run.stderr
    );
    assert_eq!(run.code, Some(0));
    assert_eq!(run.report.mission, "lone_target");
    assert_eq!(run.report.classifier, "calibrated");
    assert_eq!(run.report.evidence_policy, "max_confidence");
    let svg = std::fs::read_to_string(run.dir.join("summary.svg")).unwrap();
    assert!(svg.contains("RETRIEVED") && svg.contains("tomato_soup_can"));
    assert!(run.dir.join("recording.mcap").is_file());
}

#[test]
fn a_small_campaign_and_its_merged_shards_agree() {
    let whole = out_dir("mission-cli-campaign");
    let a = out_dir("mission-cli-campaign-a");
    let b = out_dir("mission-cli-campaign-b");
    let merged = out_dir("mission-cli-campaign-merged");
    let base = [
        "campaign",
        "tests/missions/campaign_small.toml",
        "--runs",
        "4",
        "--seed",
        "9",
        "--jobs",
        "2",
    ];
    let run = |extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let out = handsight(&args);
        let stderr = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(0), "{stderr}");
        stderr
    };
    // stderr is not a terminal here: a line per finished mission.
    let log = run(&["--out", whole.to_str().unwrap()]);
    let lines: Vec<&str> = log
        .lines()
        .filter(|l| l.starts_with("campaign: "))
        .collect();
    assert_eq!(lines.len(), 4, "{log}");
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("campaign: 4/4: mission ")),
        "{log}"
    );
    assert!(
        lines
            .iter()
            .all(|l| l.contains(" s simulated") || l.contains("error")),
        "{log}"
    );
    run(&[
        "--shard",
        "1/2",
        "--out",
        a.to_str().unwrap(),
        "--summaries",
    ]);
    run(&["--shard", "2/2", "--out", b.to_str().unwrap()]);
    let out = handsight(&[
        "campaign",
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |d: &std::path::Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("campaign.json")).unwrap()).unwrap()
    };
    // --summaries: each mission of the shard (0 and 2) has its report and
    // map figure, the report the one in campaign.json.
    let shard = read(&a);
    for (k, index) in [(0, "000"), (1, "002")] {
        let dir = a.join("missions").join(index);
        assert!(dir.join("summary.svg").is_file(), "{}", dir.display());
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap())
                .unwrap();
        assert_eq!(report, shard["missions"][k]["report"], "mission {index}");
    }
    assert!(!a.join("missions").join("001").exists());
    assert!(!b.join("missions").exists());
    let (w, m) = (read(&whole), read(&merged));
    assert_eq!(w["missions"].as_array().unwrap().len(), 4);
    assert_eq!(w["summary"]["errors"], 0, "{}", w["missions"]);
    assert_eq!(w["summary"]["runs"], 4);
    // The same missions, whichever machine ran them (wall time aside).
    let strip = |v: &serde_json::Value| {
        let mut v = v["missions"].clone();
        for run in v.as_array_mut().unwrap() {
            if let Some(r) = run.get_mut("report").filter(|r| !r.is_null()) {
                r["wall_time_s"] = serde_json::Value::from(0.0);
            }
        }
        v
    };
    assert_eq!(strip(&w), strip(&m));
    // A campaign killed after its first mission, in the middle of writing
    // the second's line, resumes with the rest and ends with the same
    // missions.
    let journal = whole.join("missions.jsonl");
    let text = std::fs::read_to_string(&journal).unwrap();
    let kept: Vec<&str> = text.lines().take(2).collect();
    std::fs::write(
        &journal,
        format!("{}\n{{\"index\": 3, \"se", kept.join("\n")),
    )
    .unwrap();
    std::fs::remove_file(whole.join("campaign.json")).unwrap();
    let log = run(&["--out", whole.to_str().unwrap(), "--resume"]);
    assert!(
        log.contains("resuming: 1 of 4 missions already finished"),
        "{log}"
    );
    assert!(
        log.contains("missions.jsonl line 3"),
        "the cut line is named: {log}"
    );
    assert_eq!(
        log.lines().filter(|l| l.contains(" s simulated")).count(),
        3,
        "{log}"
    );
    assert_eq!(strip(&read(&whole)), strip(&w));
    for figure in [
        "success_rate.svg",
        "accuracy.svg",
        "verification_corrections.svg",
        "pushes_per_contact.svg",
        "time_to_retrieve.svg",
        "coverage_absent.svg",
        "failures.svg",
    ] {
        assert!(merged.join(figure).is_file(), "{figure}");
    }
}
