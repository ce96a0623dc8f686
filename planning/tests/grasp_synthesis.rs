//! Bimanual grasp synthesis on boxes, cylinders and a bowl.

mod common;

use std::f64::consts::PI;

use common::cylinder_cloud;

use handsight_planning::{
    synthesize_bimanual_grasp, BimanualGrasp, CollisionRegion, GraspSynthesis, PlanningConfig,
    PlanningError,
};
use nalgebra::{Point3, Vector3};

const HX: f64 = 0.02;

fn box_cloud(centre: [f64; 2], half: [f64; 2], height: f64, yaw: f64) -> Vec<Point3<f64>> {
    let (s, c) = yaw.sin_cos();
    let mut pts = Vec::new();
    for i in 0..=10 {
        for k in 0..=5 {
            let u = -1.0 + i as f64 / 5.0;
            let z = height * k as f64 / 5.0;
            for (x, y) in [
                (u * half[0], -half[1]),
                (u * half[0], half[1]),
                (-half[0], u * half[1]),
                (half[0], u * half[1]),
            ] {
                pts.push(Point3::new(
                    centre[0] + c * x - s * y,
                    centre[1] + s * x + c * y,
                    z,
                ));
            }
        }
    }
    pts
}

/// A hemispherical bowl of radius `r`, resting on the table, open at the top.
fn bowl_cloud(centre: [f64; 2], r: f64) -> Vec<Point3<f64>> {
    let mut pts = Vec::new();
    for i in 0..=8 {
        let polar = (i as f64 / 8.0) * PI / 2.0;
        for j in 0..24 {
            let a = j as f64 * PI / 12.0;
            let ring = r * polar.sin();
            pts.push(Point3::new(
                centre[0] + ring * a.cos(),
                centre[1] + ring * a.sin(),
                r - r * polar.cos(),
            ));
        }
    }
    pts
}

fn feasible(cloud: &[Point3<f64>], regions: &[CollisionRegion]) -> BimanualGrasp {
    match synthesize_bimanual_grasp(cloud, regions, 0.0, &PlanningConfig::default()).unwrap() {
        GraspSynthesis::Feasible(g) => *g,
        GraspSynthesis::Infeasible(why) => panic!("no grasp: {why:?}"),
    }
}

/// Opposing hands on one line through the centre, palms facing it.
fn assert_opposing(g: &BimanualGrasp) {
    let l = g.left.grasp_pose.translation.vector;
    let r = g.right.grasp_pose.translation.vector;
    assert!(l.y > r.y, "left hand left of the right one");
    for h in [&g.left, &g.right] {
        let p = h.grasp_pose.translation.vector;
        let to_centre = Vector3::new(g.centre_m.x - p.x, g.centre_m.y - p.y, 0.0).normalize();
        assert!(
            h.palm_normal.dot(&to_centre) > 1.0 - 1e-9,
            "palm normal points at the centre"
        );
        // The palm normal is the hand frame's +x.
        let x = h.grasp_pose.rotation * Vector3::x();
        assert!((x - h.palm_normal.into_inner()).norm() < 1e-9);
        // Approach and retreat lie outside, on the same line.
        let a = h.approach_pose.translation.vector;
        assert!((a - g.centre_m.coords).xy().norm() > (p - g.centre_m.coords).xy().norm());
        let out = (a - p).normalize();
        assert!(out.dot(&-h.palm_normal.into_inner()) > 1.0 - 1e-9);
        assert!((h.touch_distance_m - (g.width_m / 2.0 + HX)).abs() < 1e-12);
        assert!(((p - g.centre_m.coords).xy().norm() - h.touch_distance_m).abs() < 1e-9);
    }
    assert!(g.left.palm_normal.dot(&g.right.palm_normal) < -1.0 + 1e-9);
}

#[test]
fn a_box_is_grasped_across_its_narrow_side() {
    let cloud = box_cloud([0.6, 0.0], [0.06, 0.03], 0.1, 0.0);
    let g = feasible(&cloud, &[]);
    assert_opposing(&g);
    assert!(g.axis.dot(&Vector3::y()) > 1.0 - 1e-9, "{:?}", g.axis);
    assert!((g.width_m - 0.06).abs() < 1e-9);
    assert!((g.centre_m.x - 0.6).abs() < 1e-9 && g.centre_m.y.abs() < 1e-9);
}

#[test]
fn a_turned_box_is_grasped_along_its_turned_narrow_axis() {
    let yaw: f64 = 30.0_f64.to_radians();
    let cloud = box_cloud([0.6, 0.1], [0.06, 0.03], 0.1, yaw);
    let g = feasible(&cloud, &[]);
    assert_opposing(&g);
    let narrow = Vector3::new(-yaw.sin(), yaw.cos(), 0.0);
    assert!(
        g.axis.dot(&narrow).abs() > 5.0_f64.to_radians().cos() - 1e-9,
        "{:?}",
        g.axis
    );
    assert!((g.centre_m.x - 0.6).abs() < 1e-3 && (g.centre_m.y - 0.1).abs() < 1e-3);
}

#[test]
fn a_cylinder_is_grasped_through_its_axis() {
    let cloud = cylinder_cloud([0.55, -0.1], 0.035, 0.1);
    let g = feasible(&cloud, &[]);
    assert_opposing(&g);
    assert!((g.width_m - 0.07).abs() < 1e-3);
    assert!((g.centre_m.x - 0.55).abs() < 1e-3 && (g.centre_m.y + 0.1).abs() < 1e-3);
    assert!(
        (g.centre_m.z - 0.09).abs() < 1e-9,
        "raised so the hand clears the table"
    );
}

#[test]
fn a_bowl_is_grasped_across_its_rim() {
    let cloud = bowl_cloud([0.6, 0.05], 0.07);
    let g = feasible(&cloud, &[]);
    assert_opposing(&g);
    assert!((g.width_m - 0.14).abs() < 2e-3);
    assert!((g.centre_m.x - 0.6).abs() < 1e-3 && (g.centre_m.y - 0.05).abs() < 1e-3);
}

#[test]
fn an_axis_whose_approach_hits_a_collision_region_is_skipped() {
    let cloud = box_cloud([0.6, 0.0], [0.06, 0.03], 0.1, 0.0);
    // A neighbour just left of the box, where the left hand would come in.
    let neighbour = CollisionRegion {
        min_m: Point3::new(0.55, 0.08, 0.0),
        max_m: Point3::new(0.65, 0.2, 0.12),
        object: None,
    };
    match synthesize_bimanual_grasp(&cloud, &[neighbour], 0.0, &PlanningConfig::default()).unwrap()
    {
        GraspSynthesis::Feasible(g) => {
            assert_opposing(&g);
            assert!(
                g.axis.dot(&Vector3::y()) < 1.0 - 1e-6,
                "the blocked axis was chosen"
            );
        }
        GraspSynthesis::Infeasible(why) => assert!(why.colliding > 0, "{why:?}"),
    }
}

#[test]
fn among_close_neighbours_the_hands_come_in_from_a_shorter_approach() {
    // A can with neighbours 12 cm from its centre on every side: every
    // axis's full 10 cm approach starts inside one of them, a 3 cm one
    // between them and the can.
    let cloud = cylinder_cloud([0.55, 0.0], 0.035, 0.1);
    let region = |x: [f64; 2], y: [f64; 2]| CollisionRegion {
        min_m: Point3::new(x[0], y[0], 0.0),
        max_m: Point3::new(x[1], y[1], 0.12),
        object: None,
    };
    let neighbours = [
        region([0.3, 0.8], [0.12, 0.3]),
        region([0.3, 0.8], [-0.3, -0.12]),
        region([0.67, 0.8], [-0.3, 0.3]),
        region([0.3, 0.43], [-0.3, 0.3]),
    ];
    let mut full_only = PlanningConfig::default();
    full_only.grasp.min_approach_distance_m = full_only.grasp.approach_distance_m;
    match synthesize_bimanual_grasp(&cloud, &neighbours, 0.0, &full_only).unwrap() {
        GraspSynthesis::Infeasible(why) => assert!(why.colliding > 0, "{why:?}"),
        GraspSynthesis::Feasible(g) => panic!("the full approach was free: {g:?}"),
    }
    let g = feasible(&cloud, &neighbours);
    assert_opposing(&g);
    for h in [&g.left, &g.right] {
        assert!(
            h.approach_travel_m < full_only.grasp.approach_distance_m
                && h.approach_travel_m >= 0.03 - 1e-9,
            "approach {} m",
            h.approach_travel_m
        );
        let retreat = (h.retreat_pose.translation.vector - h.grasp_pose.translation.vector).norm();
        assert!(retreat <= h.approach_travel_m + 1e-9, "retreat {retreat} m");
    }
}

#[test]
fn an_object_out_of_reach_or_too_wide_is_infeasible_not_an_error() {
    let far = cylinder_cloud([1.5, 0.0], 0.03, 0.1);
    match synthesize_bimanual_grasp(&far, &[], 0.0, &PlanningConfig::default()).unwrap() {
        GraspSynthesis::Infeasible(why) => assert!(why.unreachable > 0),
        GraspSynthesis::Feasible(g) => panic!("grasped an unreachable object: {g:?}"),
    }
    let wide = box_cloud([0.6, 0.0], [0.3, 0.3], 0.1, 0.0);
    match synthesize_bimanual_grasp(&wide, &[], 0.0, &PlanningConfig::default()).unwrap() {
        GraspSynthesis::Infeasible(why) => assert!(why.too_wide > 0),
        GraspSynthesis::Feasible(g) => panic!("grasped a too wide object: {g:?}"),
    }
}

#[test]
fn empty_or_non_finite_clouds_are_errors() {
    let cfg = PlanningConfig::default();
    assert!(matches!(
        synthesize_bimanual_grasp(&[], &[], 0.0, &cfg),
        Err(PlanningError::Empty { .. })
    ));
    let nan = [Point3::new(0.6, f64::NAN, 0.0)];
    assert!(matches!(
        synthesize_bimanual_grasp(&nan, &[], 0.0, &cfg),
        Err(PlanningError::NonFinite { .. })
    ));
}

#[test]
fn synthesis_is_deterministic() {
    let cloud = bowl_cloud([0.6, 0.05], 0.07);
    assert_eq!(feasible(&cloud, &[]), feasible(&cloud, &[]));
}
