//! The missions' planning on the simulated table (configs/missions/
//! planning_sim.toml) can grasp an object anywhere the scenes put one: the
//! grasp reach boxes were the real arms' (x >= 0.15 m), which turned down
//! every verification of a candidate in the front 15 cm of the table, and
//! the 10 cm approach ruled out a candidate with a neighbour a hand away.

use std::path::PathBuf;

use handsight_planning::{
    synthesize_bimanual_grasp, CollisionRegion, GraspSynthesis, PlanningConfig,
};
use nalgebra::Point3;

fn planning() -> PlanningConfig {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/missions/planning_sim.toml");
    PlanningConfig::from_file(&path).unwrap()
}

/// A can's cloud (radius 3.35 cm, 4-10 cm up) centred at `(x, y)`.
fn can(x: f64, y: f64) -> Vec<Point3<f64>> {
    let mut cloud = Vec::new();
    for k in 0..36 {
        let a = k as f64 * std::f64::consts::TAU / 36.0;
        for z in [0.04, 0.07, 0.10] {
            cloud.push(Point3::new(x + 0.0335 * a.cos(), y + 0.0335 * a.sin(), z));
        }
    }
    cloud
}

#[test]
fn a_can_near_the_front_edge_of_the_simulated_table_can_be_grasped() {
    let cfg = planning();
    for (x, y) in [(0.07, -0.2), (0.10, 0.25), (0.5, 0.33), (0.3, -0.34)] {
        let s = synthesize_bimanual_grasp(&can(x, y), &[], 0.0, &cfg).unwrap();
        assert!(
            matches!(s, GraspSynthesis::Feasible(_)),
            "can at ({x}, {y}): {s:?}"
        );
    }
}

#[test]
fn a_neighbour_a_hand_width_beside_the_grasp_axis_does_not_rule_it_out() {
    let cfg = planning();
    // A marked region starting 14 cm from the can's centre along +y: the
    // left hand's approach and retreat fit in between (a tilted axis would
    // take a hand off the front of the table).
    let neighbour = CollisionRegion {
        min_m: Point3::new(0.10, 0.28, 0.0),
        max_m: Point3::new(0.25, 0.36, 0.12),
        object: None,
    };
    let s = synthesize_bimanual_grasp(&can(0.16, 0.14), &[neighbour], 0.0, &cfg).unwrap();
    assert!(matches!(s, GraspSynthesis::Feasible(_)), "{s:?}");
}
