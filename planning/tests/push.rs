//! Push and re-push directions on a box and a cylinder.

use std::f64::consts::{FRAC_PI_2, PI};

use handsight_planning::{
    plan_push, Arm, ArmRegion, CollisionRegion, HandShape, NormalSource, PushConfig, RepushOutcome,
    RepushPlanner, SideRejections,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

const HX: f64 = 0.02;

/// A face patch of an axis-aligned box 10 x 6 x 8 cm centred at (0.6, 0):
/// the contacts a hand on side `side` (+x, -x, +y, -y) would feel, and the
/// hand's centre just outside it (slightly higher than the patch).
fn box_side(side: [f64; 2]) -> (Point3<f64>, Vec<Point3<f64>>) {
    let (c, half) = ([0.6, 0.0], [0.05, 0.03]);
    let face = [c[0] + side[0] * half[0], c[1] + side[1] * half[1]];
    let hand = Point3::new(face[0] + side[0] * HX, face[1] + side[1] * HX, 0.085);
    let tangent = [-side[1], side[0]];
    let mut pts = Vec::new();
    for i in -3..=3 {
        for k in 0..5 {
            let t = 0.01 * i as f64;
            pts.push(Point3::new(
                face[0] + tangent[0] * t,
                face[1] + tangent[1] * t,
                0.01 + 0.015 * k as f64,
            ));
        }
    }
    (hand, pts)
}

/// Contacts on a cylinder (radius 4 cm at (0.6, 0)) within 30 degrees of
/// `angle`, and a hand just outside.
fn cylinder_side(angle: f64) -> (Point3<f64>, Vec<Point3<f64>>) {
    let r = 0.04;
    let hand = Point3::new(0.6 + (r + HX) * angle.cos(), (r + HX) * angle.sin(), 0.085);
    let mut pts = Vec::new();
    for i in -3..=3 {
        let a = angle + (i as f64) * (PI / 6.0) / 3.0;
        for k in 0..4 {
            pts.push(Point3::new(
                0.6 + r * a.cos(),
                r * a.sin(),
                0.02 * (k + 1) as f64,
            ));
        }
    }
    (hand, pts)
}

#[test]
fn pushes_go_into_each_side_of_a_box() {
    let cfg = PushConfig::default();
    for side in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
        let (hand, contacts) = box_side(side);
        let p = plan_push(&hand, &contacts, None, &cfg).unwrap();
        assert_eq!(p.normal_source, NormalSource::Contacts);
        let want = Vector3::new(-side[0], -side[1], 0.0);
        assert!(
            (p.direction().into_inner() - want).norm() < 1e-9,
            "{side:?}: {:?}",
            p.direction()
        );
        assert!((p.distance_m() - cfg.push_distance_m).abs() < 1e-12);
        assert_eq!(p.end_m.z, hand.z, "the push stays in the table plane");
        assert_eq!(p.max_force_n, cfg.max_force_n);
    }
}

#[test]
fn pushes_go_towards_a_cylinders_axis_from_any_side() {
    let cfg = PushConfig::default();
    for k in 0..12 {
        let angle = k as f64 * PI / 6.0;
        let (hand, contacts) = cylinder_side(angle);
        let p = plan_push(&hand, &contacts, None, &cfg).unwrap();
        let want = -Vector3::new(angle.cos(), angle.sin(), 0.0);
        assert!(
            (p.direction().into_inner() - want).norm() < 1e-9,
            "angle {angle}"
        );
        // Pushing along it moves the hand straight at the axis.
        let to_axis = Vector3::new(0.6 - hand.x, -hand.y, 0.0).normalize();
        assert!(p.direction().dot(&to_axis) > 1.0 - 1e-9);
    }
}

fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    d.min(2.0 * PI - d)
}

#[test]
fn three_re_pushes_come_from_three_new_sides_then_stop() {
    let cfg = PushConfig::default();
    let (hand, contacts) = box_side([-1.0, 0.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    let hand_shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    let mut planner =
        RepushPlanner::new(&first, hand_shape, UnitQuaternion::identity(), &cfg).unwrap();
    // The box slid along with the push: its centre moved 5 cm in +x.
    let centre = Point3::new(0.65, 0.0, 0.085);
    let mut at = first.end_m;
    let mut sides = vec![PI];
    for _ in 0..3 {
        match planner.next(&at, &centre, &[], None).unwrap() {
            RepushOutcome::Planned(plan) => {
                // It starts where the hand is and goes round at a constant radius.
                assert_eq!(plan.reposition_m[0], at);
                let radius =
                    |p: &Point3<f64>| ((p.x - centre.x).powi(2) + (p.y - centre.y).powi(2)).sqrt();
                let r = radius(&plan.reposition_m[1]);
                assert!(plan.reposition_m[1..]
                    .iter()
                    .all(|p| (radius(p) - r).abs() < 1e-9));
                // The push aims at the centre from the new side.
                let to_centre = (centre - plan.push.start_m).normalize();
                assert!(plan.push.direction().dot(&to_centre) > 1.0 - 1e-9);
                for s in &sides {
                    assert!(
                        angle_between(*s, plan.side_rad) >= FRAC_PI_2 - 1e-9,
                        "side reused"
                    );
                }
                sides.push(plan.side_rad);
                at = plan.push.end_m;
            }
            other => panic!("expected a re-push, got {other:?}"),
        }
    }
    assert_eq!(
        planner.next(&at, &centre, &[], None).unwrap(),
        RepushOutcome::LimitReached
    );
    assert_eq!(planner.sides_used_rad().len(), 4);
}

#[test]
fn re_pushes_never_pass_through_a_known_collision_region() {
    let cfg = PushConfig::default();
    let (hand, contacts) = box_side([-1.0, 0.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    let shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    let mut planner = RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg).unwrap();
    // The box slid 5 cm with the push.
    let centre = Point3::new(0.65, 0.0, 0.085);
    // A tall neighbour 5 cm off the box's -y face: the hand cannot stand on
    // that side (turning +90 degrees from the -x side), and reaching the far
    // (+x) side the short way would pass it, so that side is reached the
    // long way round.
    let blocker = CollisionRegion {
        min_m: Point3::new(0.60, -0.13, 0.0),
        max_m: Point3::new(0.70, -0.08, 0.2),
        object: None,
    };
    let mut used = Vec::new();
    while let RepushOutcome::Planned(plan) = planner
        .next(&first.end_m, &centre, &[blocker], None)
        .unwrap()
    {
        let mut path = plan.reposition_m.clone();
        path.push(plan.push.end_m);
        assert_eq!(
            shape.first_path_collision(&UnitQuaternion::identity(), &path, &[blocker]),
            None
        );
        used.push(plan.side_rad);
    }
    assert_eq!(used.len(), 2, "the two unblocked sides: {used:?}");
    assert!(
        used.iter().all(|s| angle_between(*s, -FRAC_PI_2) > 1e-6),
        "the blocked side was used"
    );
}

#[test]
fn a_marked_neighbour_the_hand_already_stands_in_blocks_only_what_follows_the_back_off() {
    let cfg = PushConfig::default();
    let (hand, contacts) = box_side([-1.0, 0.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    let shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    let at = first.end_m;
    let centre = Point3::new(0.65, 0.0, 0.085);
    // A neighbour's grown region beside the box, overlapping the hand's
    // front edge where it stands (5 mm in x, 5 mm in y); backing off 2 cm
    // in -x leaves it.
    let neighbour = CollisionRegion {
        min_m: Point3::new(at.x + HX - 0.005, -0.08, 0.0),
        max_m: Point3::new(at.x + 0.04, -0.045 + 0.005, 0.2),
        object: None,
    };
    let here = Isometry3::from_parts(Translation3::from(at.coords), UnitQuaternion::identity());
    assert!(shape.intersects(&here, &neighbour));
    let mut planner = RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg).unwrap();
    let RepushOutcome::Planned(plan) = planner.next(&at, &centre, &[neighbour], None).unwrap()
    else {
        panic!("no re-push from beside the neighbour");
    };
    // From the back-off's end on, the way is clear of it, as is the push.
    let mut rest = plan.reposition_m[1..].to_vec();
    rest.push(plan.push.end_m);
    assert_eq!(
        shape.first_path_collision(&UnitQuaternion::identity(), &rest, &[neighbour]),
        None
    );
    // A neighbour the hand does not stand in still blocks the back-off.
    let beside = CollisionRegion {
        min_m: Point3::new(at.x - 0.03, -0.08, 0.0),
        max_m: Point3::new(at.x - HX - 0.005, -0.045 + 0.005, 0.2),
        object: None,
    };
    assert!(!shape.intersects(&here, &beside));
    let mut planner = RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg).unwrap();
    if let RepushOutcome::Planned(plan) = planner.next(&at, &centre, &[beside], None).unwrap() {
        let mut all = plan.reposition_m.clone();
        all.push(plan.push.end_m);
        assert_eq!(
            shape.first_path_collision(&UnitQuaternion::identity(), &all, &[beside]),
            None
        );
    }
}

#[test]
fn no_free_side_when_every_side_is_blocked_or_outside_the_area() {
    let cfg = PushConfig::default();
    let (hand, contacts) = box_side([-1.0, 0.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    let shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    let mut planner = RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg).unwrap();
    let centre = Point3::new(0.6, 0.0, 0.085);
    // Only a strip narrower than the circle round the object is allowed.
    let area = Some([[0.4, -0.02], [0.7, 0.02]]);
    // The three sides (+90, -90, 180 degrees from the first) all leave it.
    assert_eq!(
        planner.next(&first.end_m, &centre, &[], area).unwrap(),
        RepushOutcome::NoFreeSide(SideRejections {
            outside_allowed: 3,
            ..SideRejections::default()
        })
    );
}

#[test]
fn the_degenerate_normal_falls_back_to_the_approach_direction() {
    let cfg = PushConfig::default();
    let hand = Point3::new(0.6, 0.0, 0.12);
    let below = vec![Point3::new(0.6, 0.0, 0.04), Point3::new(0.601, 0.0, 0.04)];
    let p = plan_push(&hand, &below, Some(&Vector3::new(1.0, 0.0, -0.1)), &cfg).unwrap();
    assert_eq!(p.normal_source, NormalSource::ApproachDirection);
    assert!(p.direction().dot(&Vector3::x()) > 0.99);
}

#[test]
fn a_first_push_off_the_object_area_goes_round_to_a_side_that_keeps_it_in() {
    let cfg = PushConfig::default();
    // The hand meets the box on its +x side, moving in -x: pushing from
    // there would move the box's centre from x = 0.6 to 0.55, past the
    // object area's edge at x = 0.58.
    let (hand, contacts) = box_side([1.0, 0.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    assert!(first.direction().dot(&Vector3::x()) < -0.99);
    let shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    let area = [[0.58, -0.3], [0.9, 0.3]];
    let mut planner = RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg)
        .unwrap()
        .with_object_area(area);
    let centre = Point3::new(0.6, 0.0, 0.085);
    let RepushOutcome::Planned(plan) = planner
        .first_from_another_side(&hand, &centre, &[], None)
        .unwrap()
    else {
        panic!("expected a side that keeps the box in");
    };
    // The nearest turn comes first: from the +y side, pushing in -y (the
    // box stays at x = 0.6).
    assert!(
        angle_between(plan.side_rad, FRAC_PI_2) < 1e-9,
        "{}",
        plan.side_rad
    );
    let after = centre - plan.push.normal.into_inner() * cfg.push_distance_m;
    assert!(after.x >= area[0][0] && after.y >= area[0][1] && after.y <= area[1][1]);
    // It became the first push's side, and it was not counted as a
    // re-push: the -x and -y sides are left (+x is the side given up).
    let mut at = plan.push.end_m;
    let mut sides = Vec::new();
    while let RepushOutcome::Planned(p) = planner.next(&at, &centre, &[], None).unwrap() {
        at = p.push.end_m;
        sides.push(p.side_rad);
    }
    assert_eq!(sides.len(), 2, "{sides:?}");
    assert!(sides.iter().all(|s| angle_between(*s, 0.0) > 1e-6));
}

#[test]
fn a_re_push_that_would_push_the_object_out_of_its_area_is_skipped() {
    let cfg = PushConfig::default();
    let (hand, contacts) = box_side([-1.0, 0.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    let shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    // Pushing from the -y side (in +y) would take the centre from y = 0 to
    // 0.05, past the area's edge at 0.03.
    let area = [[0.3, -0.3], [0.9, 0.03]];
    let mut planner = RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg)
        .unwrap()
        .with_object_area(area);
    let centre = Point3::new(0.65, 0.0, 0.085);
    let mut at = first.end_m;
    let mut sides = Vec::new();
    while let RepushOutcome::Planned(p) = planner.next(&at, &centre, &[], None).unwrap() {
        at = p.push.end_m;
        sides.push(p.side_rad);
    }
    assert_eq!(sides.len(), 2, "{sides:?}");
    assert!(
        sides.iter().all(|s| angle_between(*s, -FRAC_PI_2) > 1e-6),
        "the -y side was used: {sides:?}"
    );
}

#[test]
fn a_box_on_the_arms_split_is_re_pushed_from_the_far_side_within_the_reach_not_into_the_other_hand()
{
    let cfg = PushConfig::default();
    // The right arm's region ends at the split y = 0.055, half a centimetre
    // past the box's centre line once the first push (from -y) has moved
    // it 5 cm.
    let region = ArmRegion {
        arm: Arm::Right,
        iy_begin: 0,
        iy_end: 22,
        min_xy_m: [0.3, -0.4],
        max_xy_m: [0.9, 0.055],
        table_z_m: 0.0,
    };
    let workspace = [[0.0, -0.55], [1.0, 0.55]];
    let (hand, contacts) = box_side([0.0, -1.0]);
    let first = plan_push(&hand, &contacts, None, &cfg).unwrap();
    let shape = HandShape {
        half_extents_m: Vector3::new(HX, 0.045, 0.08),
    };
    let centre = Point3::new(0.6, 0.05, 0.085);
    let re_push_sides = |area: [[f64; 2]; 2], regions: &[CollisionRegion]| {
        let mut planner =
            RepushPlanner::new(&first, shape, UnitQuaternion::identity(), &cfg).unwrap();
        let mut sides = Vec::new();
        loop {
            match planner
                .next(&first.end_m, &centre, regions, Some(area))
                .unwrap()
            {
                RepushOutcome::Planned(plan) => sides.push(plan.side_rad.to_degrees().round()),
                other => return (sides, other),
            }
        }
    };
    // Within the region alone the far (+y) side is out of reach.
    let (sides, end) = re_push_sides(region.grown_xy_m(0.0, workspace), &[]);
    assert_eq!(sides.len(), 2, "{sides:?}");
    assert_eq!(
        end,
        RepushOutcome::NoFreeSide(SideRejections {
            used: 2,
            outside_allowed: 1,
            ..SideRejections::default()
        })
    );
    // Reaching 8 cm over the split, it is the third re-push.
    let reach = region.grown_xy_m(cfg.repush_reach_m, workspace);
    assert_boxes_close(reach, [[0.22, -0.48], [0.98, 0.135]]);
    let (sides, end) = re_push_sides(reach, &[]);
    assert_eq!(sides.len(), 3, "{sides:?}");
    assert!(sides.iter().any(|s| (s - 90.0).abs() < 1e-9), "{sides:?}");
    assert_eq!(end, RepushOutcome::LimitReached);
    // With the other hand standing there, that side is blocked.
    let other_hand = CollisionRegion::column(&Point3::new(0.6, 0.19, 0.085), 0.07, 0.0, 1.0);
    let (sides, end) = re_push_sides(reach, &[other_hand]);
    assert_eq!(sides.len(), 2, "{sides:?}");
    assert_eq!(
        end,
        RepushOutcome::NoFreeSide(SideRejections {
            used: 2,
            collides: 1,
            ..SideRejections::default()
        })
    );
}

#[test]
fn a_region_grown_by_the_reach_is_cut_to_the_workspace() {
    let region = ArmRegion {
        arm: Arm::Left,
        iy_begin: 20,
        iy_end: 40,
        min_xy_m: [0.0, 0.0],
        max_xy_m: [0.6, 0.4],
        table_z_m: 0.0,
    };
    let workspace = [[-0.02, -0.52], [0.77, 0.45]];
    assert_boxes_close(
        region.grown_xy_m(0.08, workspace),
        [[-0.02, -0.08], [0.68, 0.45]],
    );
    // A workspace that misses the region leaves nothing inside.
    let [lo, hi] = region.grown_xy_m(0.0, [[0.7, 0.0], [0.9, 0.4]]);
    assert!(lo[0] > hi[0]);
}

fn assert_boxes_close(a: [[f64; 2]; 2], b: [[f64; 2]; 2]) {
    let close = (0..2).all(|i| (0..2).all(|k| (a[i][k] - b[i][k]).abs() < 1e-12));
    assert!(close, "{a:?} != {b:?}");
}
