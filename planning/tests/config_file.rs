//! `configs/planning.toml` loads, validates and holds the defaults.

use std::path::Path;

use handsight_planning::{PlanningConfig, PlanningError};

fn config_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/planning.toml")
}

#[test]
fn the_shipped_config_loads_and_equals_the_defaults() {
    let loaded = PlanningConfig::from_file(&config_path()).unwrap();
    assert_eq!(loaded, PlanningConfig::default());
}

#[test]
fn a_bad_value_names_its_field() {
    let text = std::fs::read_to_string(config_path()).unwrap();
    let bad = text.replace("push_distance_m = 0.05", "push_distance_m = -0.05");
    let config: PlanningConfig = toml::from_str(&bad).unwrap();
    let e = config.validate().unwrap_err();
    assert!(
        matches!(
            e,
            PlanningError::InvalidConfig {
                field: "push.push_distance_m",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn a_missing_file_is_a_read_error() {
    let e = PlanningConfig::from_file(Path::new("/nonexistent/planning.toml")).unwrap_err();
    assert!(matches!(e, PlanningError::ConfigRead { .. }), "{e}");
}

#[test]
fn a_shortest_approach_longer_than_the_approach_is_refused() {
    let mut config = PlanningConfig::default();
    config.grasp.min_approach_distance_m = config.grasp.approach_distance_m + 0.01;
    let e = config.validate().unwrap_err();
    assert!(
        matches!(
            e,
            PlanningError::InvalidConfig {
                field: "grasp.min_approach_distance_m",
                range: "(0, grasp.approach_distance_m]",
                ..
            }
        ),
        "{e}"
    );
}

/// Each of `bad` set by `set` is refused with an error naming `field`
/// and its allowed `range`.
fn assert_refused(field: &str, range: &str, bad: &[f64], set: impl Fn(&mut PlanningConfig, f64)) {
    for &v in bad {
        let mut config = PlanningConfig::default();
        set(&mut config, v);
        match config.validate() {
            Err(PlanningError::InvalidConfig {
                field: f, range: r, ..
            }) => assert_eq!((f, r), (field, range), "{v}"),
            other => panic!("{field} = {v}: {other:?}"),
        }
    }
}

#[test]
fn a_grasp_obstacle_margin_out_of_range_is_refused() {
    assert_refused(
        "grasp.obstacle_margin_m",
        "[0, 0.1] m",
        &[-0.01, 0.2, f64::NAN],
        |c, v| c.grasp.obstacle_margin_m = v,
    );
}

#[test]
fn a_re_push_reach_out_of_range_is_refused() {
    assert_refused(
        "push.repush_reach_m",
        "[0, 0.3] m",
        &[-0.01, 0.31, f64::NAN],
        |c, v| c.push.repush_reach_m = v,
    );
}
