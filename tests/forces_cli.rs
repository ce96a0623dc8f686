//! `handsight forces PROBLEM.json` end to end through the built binary.

use std::path::Path;
use std::process::Command;

fn run(problem: &Path) -> (Option<i32>, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_handsight"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("forces")
        .arg(problem)
        .output()
        .expect("run handsight");
    (
        output.status.code(),
        String::from_utf8(output.stdout).unwrap(),
        String::from_utf8(output.stderr).unwrap(),
    )
}

fn example(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs/forces")
        .join(name)
}

#[test]
fn the_antipodal_example_prints_mg_over_two_mu_per_hand() {
    let (code, stdout, stderr) = run(&example("antipodal_300g.json"));
    assert_eq!(code, Some(0), "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(json["status"], "solved");
    // 4.4145 N of load (300 g x 1.5 x 9.81), mu = 0.5: 4.4145 N per side.
    for hand in json["hands"].as_array().unwrap() {
        let f = hand["normal_force_n"].as_f64().unwrap();
        assert!((f - 4.4145).abs() < 1e-4, "{f}");
    }
    assert_eq!(json["contact_forces_n"].as_array().unwrap().len(), 2);
    assert!(json["residual_force_n"].as_f64().unwrap() < 1e-6);
    assert!(json["solve_time_s"].as_f64().unwrap() > 0.0);
}

#[test]
fn an_infeasible_problem_is_an_outcome_with_its_own_exit_status() {
    let (code, stdout, _) = run(&example("single_contact.json"));
    assert_eq!(code, Some(2));
    let json: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(json["status"], "infeasible");
}

#[test]
fn a_bad_file_gets_an_error_naming_the_field() {
    let dir = std::env::temp_dir().join(format!("handsight-forces-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(example("antipodal_300g.json")).unwrap();

    let typo = dir.join("typo.json");
    std::fs::write(
        &typo,
        good.replacen("friction_coefficient", "friction_coeficient", 1),
    )
    .unwrap();
    let (code, _, stderr) = run(&typo);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("friction_coeficient"), "{stderr}");

    let negative = dir.join("negative.json");
    std::fs::write(
        &negative,
        good.replacen(
            "\"friction_coefficient\": 0.5, \"hand\": \"left\"",
            "\"friction_coefficient\": -0.5, \"hand\": \"left\"",
            1,
        ),
    )
    .unwrap();
    let (code, _, stderr) = run(&negative);
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("contacts[1].friction_coefficient"),
        "{stderr}"
    );

    let missing = dir.join("missing.json");
    std::fs::write(
        &missing,
        good.replacen("\"max_normal_force_n\": 25.0,", "", 1),
    )
    .unwrap();
    let (code, _, stderr) = run(&missing);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("max_normal_force_n"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}
