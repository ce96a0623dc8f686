//! The singulating push: an object hemmed in by its neighbours is pushed to
//! where a bimanual grasp fits.

mod common;

use handsight_planning::{
    plan_singulation, synthesize_bimanual_grasp, CollisionRegion, GraspSynthesis, PlanningConfig,
    PlanningError, SingulationOutcome, SingulationPlan, SingulationScene, SINGULATION_SIDES,
};
use nalgebra::{Point3, UnitQuaternion};

use common::{assert_points_clear_of as assert_clear_of, cylinder_cloud};

fn region(x: [f64; 2], y: [f64; 2], top: f64) -> CollisionRegion {
    CollisionRegion {
        min_m: Point3::new(x[0], y[0], 0.0),
        max_m: Point3::new(x[1], y[1], top),
        object: None,
    }
}

fn scene<'a>(cloud: &'a [Point3<f64>], obstacles: &'a [CollisionRegion]) -> SingulationScene<'a> {
    SingulationScene {
        cloud,
        grasp_obstacles: obstacles,
        hand_obstacles: [obstacles, obstacles],
        hands_m: [Point3::new(0.3, 0.25, 0.085), Point3::new(0.3, -0.3, 0.085)],
        hand_rotations: [UnitQuaternion::identity(); 2],
        table_z_m: 0.0,
        transit_z_m: 0.3,
        object_area_xy_m: [[0.04, -0.36], [0.58, 0.36]],
        push_distance_m: PlanningConfig::default().push.singulation_push_m,
    }
}

fn planned(s: &SingulationScene<'_>) -> SingulationPlan {
    match plan_singulation(s, &PlanningConfig::default()).unwrap() {
        SingulationOutcome::Planned(p) => *p,
        SingulationOutcome::NoSide(why) => panic!("no side: {why}"),
    }
}

fn distance_xy(p: &Point3<f64>, r: &CollisionRegion) -> f64 {
    let dx = (r.min_m.x - p.x).max(p.x - r.max_m.x).max(0.0);
    let dy = (r.min_m.y - p.y).max(p.y - r.max_m.y).max(0.0);
    dx.hypot(dy)
}

#[test]
fn a_can_hemmed_in_by_two_boxes_is_pushed_to_where_a_grasp_fits() {
    // Seen in a learned campaign (mission 83): a can 2.5 cm from two
    // cereal boxes on its +y side. The left hand must stay left of the
    // right one, so every lateral axis puts a hand between the can and the
    // boxes, where a 4 cm thick hand does not fit.
    let cloud = cylinder_cloud([0.48, -0.18], 0.033, 0.1);
    let boxes = [
        region([0.47, 0.54], [-0.122, -0.04], 0.12),
        region([0.38, 0.50], [-0.122, 0.08], 0.26),
    ];
    let cfg = PlanningConfig::default();
    assert!(
        matches!(
            synthesize_bimanual_grasp(&cloud, &boxes, 0.0, &cfg).unwrap(),
            GraspSynthesis::Infeasible(_)
        ),
        "the scene is not hemmed in"
    );
    let s = scene(&cloud, &boxes);
    let plan = planned(&s);
    // The hand cannot stand between the can and the boxes to push it
    // straight away from them: it pushes it along them, out from under
    // the shorter one, and never nearer either.
    assert!(plan.clearance_after_m > 0.0, "{plan:?}");
    for b in &boxes {
        assert!(
            distance_xy(&plan.centre_after_m, b) >= distance_xy(&plan.centre_m, b),
            "pushed nearer {b:?}: {plan:?}"
        );
    }
    let moved: Vec<_> = cloud
        .iter()
        .map(|p| p + (plan.centre_after_m - plan.centre_m))
        .collect();
    match synthesize_bimanual_grasp(&moved, &boxes, 0.0, &cfg).unwrap() {
        GraspSynthesis::Feasible(g) => {
            assert!(
                (g.centre_m - plan.grasp_after.centre_m).norm() < 1e-9,
                "{g:?}"
            );
            assert_eq!(g.axis, plan.grasp_after.axis);
        }
        GraspSynthesis::Infeasible(why) => panic!("no grasp after the push: {why:?}"),
    }
    // Down over the start and the push touch neither box; the push starts
    // clear of the can and ends 8 cm on.
    let start = *plan.path_m.last().unwrap();
    assert_clear_of(&plan.path_m[1..], &boxes);
    assert_clear_of(&[start, plan.push_end_m], &boxes);
    let gap = (start.x - 0.48).hypot(start.y + 0.18) - 0.033;
    assert!(gap > 0.02 - 1e-9, "the hand starts on the can: gap {gap}");
    assert!(((start - plan.push_end_m).norm() - 0.08).abs() < 1e-9);
    assert_eq!(plan.path_m[0].z, 0.3, "up where it stands first");
    // The hand nearer the side pushed from pushes, and the plan is
    // deterministic.
    assert_eq!(plan.arm, handsight_planning::Arm::Right, "{plan:?}");
    assert_eq!(plan, planned(&s));
}

#[test]
fn a_can_walled_in_on_every_side_has_no_side_and_says_why() {
    let cloud = cylinder_cloud([0.3, 0.0], 0.033, 0.1);
    let walls = [
        region([0.2, 0.4], [0.04, 0.1], 0.12),
        region([0.2, 0.4], [-0.1, -0.04], 0.12),
        region([0.34, 0.4], [-0.1, 0.1], 0.12),
        region([0.2, 0.26], [-0.1, 0.1], 0.12),
    ];
    match plan_singulation(&scene(&cloud, &walls), &PlanningConfig::default()).unwrap() {
        SingulationOutcome::NoSide(why) => {
            assert_eq!(why.into_obstacle, SINGULATION_SIDES, "{why}");
        }
        SingulationOutcome::Planned(p) => panic!("pushed into a wall: {p:?}"),
    }
    // At the table's edge, the sides pushing it off are counted as such.
    let edge = cylinder_cloud([0.56, 0.0], 0.033, 0.1);
    match plan_singulation(&scene(&edge, &[]), &PlanningConfig::default()).unwrap() {
        SingulationOutcome::Planned(p) => assert!(p.centre_after_m.x <= 0.58, "{p:?}"),
        SingulationOutcome::NoSide(why) => panic!("{why}"),
    }
    let mut s = scene(&edge, &[]);
    s.object_area_xy_m = [[0.55, -0.36], [0.57, 0.36]];
    match plan_singulation(&s, &PlanningConfig::default()).unwrap() {
        SingulationOutcome::NoSide(why) => assert!(why.pushes_out > 0, "{why}"),
        SingulationOutcome::Planned(p) => assert!(p.centre_after_m.x >= 0.55, "{p:?}"),
    }
}

#[test]
fn empty_or_non_finite_inputs_are_errors() {
    let cfg = PlanningConfig::default();
    let e = plan_singulation(&scene(&[], &[]), &cfg).unwrap_err();
    assert!(matches!(e, PlanningError::Empty { .. }), "{e}");
    let cloud = vec![Point3::new(0.3, f64::NAN, 0.05)];
    let e = plan_singulation(&scene(&cloud, &[]), &cfg).unwrap_err();
    assert!(e.to_string().contains("point 0"), "{e}");
    let cloud = cylinder_cloud([0.3, 0.0], 0.033, 0.1);
    let mut s = scene(&cloud, &[]);
    s.hands_m[1].x = f64::INFINITY;
    assert!(matches!(
        plan_singulation(&s, &cfg).unwrap_err(),
        PlanningError::NonFinite { .. }
    ));
    s = scene(&cloud, &[]);
    s.push_distance_m = 0.0;
    let e = plan_singulation(&s, &cfg).unwrap_err();
    assert!(e.to_string().contains("push distance"), "{e}");
}
