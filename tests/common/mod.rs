//! Shared by the scripted task tests: run a mission file through the
//! binary into a fresh directory and read its report.

#![allow(dead_code)]

use std::ops::Deref;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use handsight_behaviors::mission::{MissionOutcome, MissionReport};

/// Runs `handsight ARGS` from the project root.
pub fn handsight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsight"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run handsight")
}

/// A fresh directory for one test's outputs, removed when the test passes
/// (a mission's recording is tens of MB, and CI machines have little disk)
/// and kept, with its path printed, when the test fails.
pub struct ScratchDir(PathBuf);

impl Deref for ScratchDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for ScratchDir {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept for inspection: {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// A fresh directory for one test's outputs.
pub fn out_dir(test: &str) -> ScratchDir {
    let dir = std::env::temp_dir().join(format!("handsight-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    ScratchDir(dir)
}

/// What one run left behind.
pub struct Run {
    /// The exit code.
    pub code: Option<i32>,
    /// stderr, for messages.
    pub stderr: String,
    /// The run directory (removed when the test passes).
    pub dir: ScratchDir,
    /// `report.json`.
    pub report: MissionReport,
}

impl Run {
    /// Asserts the mission ended `outcome`, showing its reason and stderr
    /// when it did not.
    pub fn assert_outcome(&self, outcome: MissionOutcome) {
        let r = &self.report;
        assert_eq!(r.outcome, outcome, "{}: {}", r.reason, self.stderr);
    }
}

/// Runs `tests/missions/<mission>.toml` into a fresh directory named
/// `<test>` and reads its report.
pub fn run_mission(mission: &str, test: &str) -> Run {
    run_mission_file(&format!("tests/missions/{mission}.toml"), test)
}

/// Runs the mission file at `path` (from the project root) into a fresh
/// directory named `<test>` and reads its report.
pub fn run_mission_file(path: &str, test: &str) -> Run {
    run_mission_args(path, test, &[])
}

/// Runs `tests/missions/<mission>.toml` with `--seed seed` (a campaign's
/// mission seed can pass TOML's integer range) into `<test>`.
pub fn run_mission_seeded(mission: &str, test: &str, seed: u64) -> Run {
    let seed = seed.to_string();
    run_mission_args(
        &format!("tests/missions/{mission}.toml"),
        test,
        &["--seed", &seed],
    )
}

/// Runs the mission file at `path` with the extra `args` into `<test>`.
fn run_mission_args(path: &str, test: &str, args: &[&str]) -> Run {
    let dir = out_dir(test);
    let mut all = vec!["run", path, "--out", dir.to_str().unwrap()];
    all.extend_from_slice(args);
    let out = handsight(&all);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let text = std::fs::read_to_string(dir.join("report.json"))
        .unwrap_or_else(|e| panic!("{path}: no report.json ({e}); stderr:\n{stderr}"));
    let report: MissionReport = serde_json::from_str(&text).expect("report.json parses");
    assert!(dir.join("summary.svg").is_file(), "{path}: no summary.svg");
    Run {
        code: out.status.code(),
        stderr,
        dir,
        report,
    }
}
