//! The zig-zag search: coverage, lane overlap, lifting over collision
//! regions, unreachable voxels and the verdict (re-planning and hand-over:
//! `replanning.rs`).

mod common;

use common::{assert_clear_of, assert_smooth, cfg, execute, label_box, map, run, run_for, HAND};
use handsight_planning::{
    lane_layout, plan_zigzag, Arm, ArmSearch, BimanualSearch, BimanualStatus, CollisionRegion,
    PathPoint, SearchStatus, VoxelMap,
};
use nalgebra::Point3;

#[test]
fn an_empty_region_is_covered_completely_with_lane_overlap_within_config() {
    let c = cfg();
    for arm in [Arm::Left, Arm::Right] {
        let mut m = map();
        let region = m.arm_region(arm);
        let plan = plan_zigzag(&region, &c, &[]).unwrap();
        let l = &plan.layout;
        let n = l.lanes_y_m.len();
        assert!(n >= 2);
        // At least the configured overlap, with the fewest lanes that give it.
        assert!(l.overlap_fraction >= c.zigzag.lane_overlap_fraction - 1e-12);
        let nominal = c.zigzag.sensing_width_m * (1.0 - c.zigzag.lane_overlap_fraction);
        assert!(l.spacing_m * (n - 1) as f64 / (n - 2) as f64 > nominal);
        // The hand's footprint never leaves the arm's region.
        for w in &plan.waypoints {
            let p = w.position_m;
            assert!(p.y - HAND[1] >= region.min_xy_m[1] - 1e-12);
            assert!(p.y + HAND[1] <= region.max_xy_m[1] + 1e-12);
            assert!(p.x - HAND[0] >= region.min_xy_m[0] - 1e-12);
            assert!(p.x + HAND[0] <= region.max_xy_m[0] + 1e-12);
            assert!((p.z - plan.sweep_z_m).abs() < 1e-12);
        }
        execute(&mut m, &plan.waypoints, &plan.hand_rotation);
        assert_eq!(m.coverage(arm).fraction(), 1.0, "{arm:?}");
        assert_eq!(
            m.coverage(arm.other()).explored,
            0,
            "regions do not overlap"
        );
    }
}

#[test]
fn lanes_follow_the_configured_split() {
    let mut c = cfg();
    c.map.split_fraction = 0.25;
    let m = VoxelMap::new(&c.map, &c.hand).unwrap();
    let right = m.arm_region(Arm::Right);
    let left = m.arm_region(Arm::Left);
    assert!((right.max_xy_m[1] - (-0.2)).abs() < 1e-9);
    assert_eq!(right.max_xy_m[1], left.min_xy_m[1]);
    let lr = lane_layout(&right, &c);
    let ll = lane_layout(&left, &c);
    assert!(lr.lanes_y_m.len() < ll.lanes_y_m.len());
}

#[test]
fn the_path_lifts_over_a_non_target_and_never_enters_it_below_its_height() {
    let c = cfg();
    let mut m = map();
    label_box(&mut m, [0.55, -0.25], [0.04, 0.03], 0.09, false);
    let regions = m.collision_regions();
    assert_eq!(regions.len(), 1);
    let plan = plan_zigzag(&m.arm_region(Arm::Right), &c, &regions).unwrap();
    assert_clear_of(&plan.waypoints, &regions);
    // And with parry, against the configured hand box.
    let hand = handsight_planning::HandShape::from_config(&c.hand);
    assert_eq!(
        hand.first_path_collision(&plan.hand_rotation, &plan.positions(), &regions),
        None
    );
    // The same lanes without the lift would hit the box.
    let flat: Vec<_> = plan
        .positions()
        .into_iter()
        .map(|p| Point3::new(p.x, p.y, plan.sweep_z_m))
        .collect();
    assert!(hand
        .first_path_collision(&plan.hand_rotation, &flat, &regions)
        .is_some());
    assert_smooth(&plan.waypoints, c.zigzag.max_ramp_slope);
    let top = plan
        .waypoints
        .iter()
        .map(|w| w.position_m.z)
        .fold(0.0, f64::max);
    assert!(
        top >= regions[0].max_m.z + HAND[2],
        "the hand passes over the box"
    );
    // It comes back down and resumes the lane: the last waypoint is at sweep height.
    assert_eq!(plan.waypoints.last().unwrap().position_m.z, plan.sweep_z_m);
    // The left region's path is unaffected.
    let left = plan_zigzag(&m.arm_region(Arm::Left), &c, &regions).unwrap();
    assert!(left
        .waypoints
        .iter()
        .all(|w| w.position_m.z == left.sweep_z_m));
}

#[test]
fn a_target_is_not_a_collision_region() {
    let c = cfg();
    let mut m = map();
    label_box(&mut m, [0.55, -0.25], [0.04, 0.03], 0.09, true);
    assert!(m.collision_regions().is_empty());
    let plan = plan_zigzag(&m.arm_region(Arm::Right), &c, &m.collision_regions()).unwrap();
    assert!(plan
        .waypoints
        .iter()
        .all(|w| w.position_m.z == plan.sweep_z_m));
}

#[test]
fn a_full_search_without_the_target_reports_done_then_not_found() {
    let c = cfg();
    let mut m = map();
    let mut both = BimanualSearch::new(&m, &c).unwrap();
    assert_eq!(both.status(&m), BimanualStatus::Searching);
    assert!(matches!(
        both.left.status(&m),
        SearchStatus::Exploring { .. }
    ));
    run(&mut both.left, &mut m, None);
    run(&mut both.right, &mut m, None);
    assert!(matches!(both.left.status(&m), SearchStatus::Done { .. }));
    match both.status(&m) {
        BimanualStatus::NotFound { left, right } => {
            assert_eq!(left.fraction(), 1.0);
            assert_eq!(right.fraction(), 1.0);
        }
        other => panic!("expected not found, got {other:?}"),
    }
}

#[test]
fn a_search_past_an_obstacle_covers_what_the_lift_left_and_ends_done() {
    let c = cfg();
    let mut m = map();
    label_box(&mut m, [0.55, 0.25], [0.04, 0.03], 0.09, false);
    let regions = m.collision_regions();
    let mut s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
    assert_clear_of(s.waypoints(), &regions);
    assert_smooth(s.waypoints(), c.zigzag.max_ramp_slope);
    assert_inside(s.waypoints(), &m.arm_region(Arm::Left));
    // Gap passes follow the lanes.
    assert!(s.waypoints().iter().any(|w| w.lane_s_m.is_none()));
    run(&mut s, &mut m, None);
    // The voxels under the lifted hand beside the box (ramps included) are
    // swept by the gap passes; only the collision margin round the box,
    // below its top, is unreachable.
    let coverage = m.search_coverage(Arm::Left, &c);
    eprintln!(
        "one box: {coverage:?}: {:.4} of the reachable, {:.4} of all",
        coverage.fraction(),
        coverage.fraction_of_all()
    );
    assert!(coverage.unreachable > 0);
    assert!(coverage.fraction() >= 0.99, "{coverage:?}");
    match s.status(&m) {
        SearchStatus::Done { coverage: reported } => assert_eq!(reported, coverage),
        other => panic!("expected a done search, got {other:?}"),
    }
}

/// Boxes `(centre, half extents, height)` spread over the left region.
const SCATTER: [([f64; 2], [f64; 2], f64); 6] = [
    ([0.42, 0.10], [0.04, 0.03], 0.09),
    ([0.60, 0.30], [0.03, 0.03], 0.12),
    ([0.78, 0.12], [0.05, 0.04], 0.06),
    ([0.45, 0.31], [0.03, 0.04], 0.10),
    ([0.62, 0.08], [0.03, 0.02], 0.05),
    ([0.80, 0.32], [0.04, 0.03], 0.08),
];

#[test]
fn a_search_among_two_to_six_non_targets_covers_at_least_99_percent() {
    let c = cfg();
    for n in 2..=6 {
        let mut m = map();
        for (centre, half, h) in &SCATTER[..n] {
            label_box(&mut m, *centre, *half, *h, false);
        }
        let regions = m.collision_regions();
        assert_eq!(regions.len(), n);
        let mut s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
        assert_clear_of(s.waypoints(), &regions);
        assert_smooth(s.waypoints(), c.zigzag.max_ramp_slope);
        assert_inside(s.waypoints(), &m.arm_region(Arm::Left));
        run(&mut s, &mut m, None);
        let coverage = m.search_coverage(Arm::Left, &c);
        eprintln!(
            "{n} boxes: {coverage:?}: {:.4} of the reachable, {:.4} of all",
            coverage.fraction(),
            coverage.fraction_of_all()
        );
        // Measured with the defaults: 1.0000 of the reachable for 2 to 6
        // boxes (see the README).
        assert!(coverage.fraction() >= 0.99, "{n} boxes: {coverage:?}");
        assert!(
            matches!(s.status(&m), SearchStatus::Done { .. }),
            "{n} boxes: {:?}",
            s.status(&m)
        );
        // The search ends with a verdict and the coverage it reached.
        match s.status(&m) {
            SearchStatus::Done { coverage: got } | SearchStatus::Exhausted { coverage: got } => {
                assert_eq!(got, coverage)
            }
            other => panic!("{n} boxes: {other:?}"),
        }
    }
}

/// The hand's footprint stays inside the arm's region (and so the map).
fn assert_inside(path: &[PathPoint], region: &handsight_planning::ArmRegion) {
    for w in path {
        let p = w.position_m;
        assert!(p.x - HAND[0] >= region.min_xy_m[0] - 1e-9, "{p:?}");
        assert!(p.x + HAND[0] <= region.max_xy_m[0] + 1e-9, "{p:?}");
        assert!(p.y - HAND[1] >= region.min_xy_m[1] - 1e-9, "{p:?}");
        assert!(p.y + HAND[1] <= region.max_xy_m[1] + 1e-9, "{p:?}");
    }
}

/// The unreachable-voxel rule, checked by brute force: a voxel is
/// unreachable exactly when no hand centre (on a 2.5 mm grid over the
/// hand-centre box) at the lowest height clear of every collision region
/// there holds it. Here: the margin round the box below its top, and the
/// 8 cm gap between the box's margin and the region's far edge (narrower
/// than the 9 cm hand plus clearance) below the lifted hand.
#[test]
fn voxels_the_hand_cannot_reach_are_counted_apart_not_as_explored() {
    let c = cfg();
    let mut m = map();
    label_box(&mut m, [0.55, 0.25], [0.04, 0.03], 0.09, false);
    let regions = m.collision_regions();
    let region = m.arm_region(Arm::Left);
    let fresh = m.search_coverage(Arm::Left, &c);
    let raw = m.coverage(Arm::Left);
    assert_eq!(raw.unreachable, 0, "the map alone applies no rule");
    assert_eq!(fresh.explored, raw.explored);
    // Brute force.
    let grid = m.grid().clone();
    let [nx, _, nz] = grid.dims();
    let clear = c.zigzag.lift_clearance_m;
    let sweep_z = region.table_z_m + c.zigzag.sweep_clearance_m + HAND[2];
    let lowest = |x: f64, y: f64| {
        regions
            .iter()
            .filter(|r| {
                let e = 1e-6;
                x > r.min_m.x - HAND[0] - clear + e
                    && x < r.max_m.x + HAND[0] + clear - e
                    && y > r.min_m.y - HAND[1] - clear + e
                    && y < r.max_m.y + HAND[1] + clear - e
            })
            .map(|r| r.max_m.z + HAND[2] + clear)
            .fold(sweep_z, f64::max)
    };
    let step = 0.0025;
    let (x0, x1) = (region.min_xy_m[0] + HAND[0], region.max_xy_m[0] - HAND[0]);
    let (y0, y1) = (region.min_xy_m[1] + HAND[1], region.max_xy_m[1] - HAND[1]);
    let mut unreachable = 0;
    let mut in_gap = 0;
    for ix in 0..nx {
        for iy in region.iy_begin..region.iy_end {
            let v = grid.centre_m([ix, iy, 0]);
            // The lowest box bottom over this column.
            let mut bottom = f64::INFINITY;
            let mut x = x0;
            while x <= x1 + 1e-9 {
                let mut y = y0;
                while y <= y1 + 1e-9 {
                    if (x - v.x).abs() <= HAND[0] - 1e-6 && (y - v.y).abs() <= HAND[1] - 1e-6 {
                        bottom = bottom.min(lowest(x, y) - HAND[2]);
                    }
                    y += step;
                }
                x += step;
            }
            for iz in 0..nz {
                let p = grid.centre_m([ix, iy, iz]);
                let known = m.state([ix, iy, iz]) != Some(handsight_planning::VoxelState::Unknown);
                let inside_object = m.objects().iter().any(|o| {
                    let b = m.object_bounds(o.id()).unwrap();
                    (b.min_m.x..=b.max_m.x).contains(&p.x)
                        && (b.min_m.y..=b.max_m.y).contains(&p.y)
                        && (b.min_m.z..=b.max_m.z).contains(&p.z)
                });
                if !known && !inside_object && p.z < bottom {
                    unreachable += 1;
                    if p.y > regions[0].max_m.y {
                        in_gap += 1;
                    }
                }
            }
        }
    }
    assert!(in_gap > 0, "the narrow gap holds unreachable voxels");
    assert_eq!(fresh.unreachable, unreachable);
    // They are left out of the fraction, not counted as explored.
    assert_eq!(
        fresh.fraction(),
        fresh.explored as f64 / (fresh.total - fresh.unreachable) as f64
    );
    assert!(fresh.fraction_of_all() < fresh.fraction());
    // The searches report the same rule.
    let s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
    assert_eq!(s.coverage(&m), fresh);
}

#[test]
fn an_obstacle_too_tall_to_pass_over_is_a_clear_error() {
    let c = cfg();
    let m = map();
    let tall = CollisionRegion {
        min_m: Point3::new(0.5, 0.1, 0.0),
        max_m: Point3::new(0.6, 0.2, c.zigzag.max_lift_m + 0.01),
        object: None,
    };
    let e = plan_zigzag(&m.arm_region(Arm::Left), &c, &[tall]).unwrap_err();
    assert!(
        matches!(
            e,
            handsight_planning::PlanningError::ObstacleTooTall { region: 0, .. }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("zigzag.max_lift_m"), "{e}");
    // Just low enough passes.
    let ok = CollisionRegion {
        max_m: Point3::new(
            0.6,
            0.2,
            c.zigzag.max_lift_m - c.zigzag.lift_clearance_m - 0.001,
        ),
        ..tall
    };
    plan_zigzag(&m.arm_region(Arm::Left), &c, &[ok]).unwrap();
}

#[test]
fn a_search_goes_round_an_obstacle_too_tall_to_pass_over_and_covers_the_rest() {
    let c = cfg();
    let mut m = map();
    // Felt up to 0.31 m (above the map's ceiling): passing over it needs
    // the hand's bottom higher than zigzag.max_lift_m.
    label_box(
        &mut m,
        [0.55, 0.25],
        [0.04, 0.03],
        c.zigzag.max_lift_m + 0.01,
        false,
    );
    let regions = m.collision_regions();
    assert!(regions[0].max_m.z > c.zigzag.max_lift_m);
    let mut s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
    assert_clear_of(s.waypoints(), &regions);
    // Never over it either: the lanes go round.
    let over = |w: &PathPoint| {
        let p = w.position_m;
        p.x > regions[0].min_m.x
            && p.x < regions[0].max_m.x
            && p.y > regions[0].min_m.y
            && p.y < regions[0].max_m.y
    };
    assert!(!s.waypoints().iter().any(over));
    assert_inside(s.waypoints(), &m.arm_region(Arm::Left));
    // Re-planning from halfway (as after a push elsewhere) keeps going round.
    let half = s.waypoints().len() / 2;
    let hand = run_for(&mut s, &mut m, None, half).1.unwrap();
    s.replan(&hand, &regions).unwrap();
    assert!(!s.waypoints().iter().any(over));
    run(&mut s, &mut m, Some(hand));
    // Everything but the region's columns, their margin and the gap
    // between it and the border is explored (the search's own rule, which
    // knows its keep-outs).
    let coverage = s.coverage(&m);
    eprintln!("one too-tall box: {coverage:?}");
    assert!(coverage.unreachable > 0);
    assert!(coverage.fraction() >= 0.99, "{coverage:?}");
    assert!(
        matches!(s.status(&m), SearchStatus::Done { .. }),
        "{:?}",
        s.status(&m)
    );
}

#[test]
fn a_malformed_collision_region_is_an_error() {
    let c = cfg();
    let m = map();
    let bad = CollisionRegion {
        min_m: Point3::new(0.5, 0.0, 0.0),
        max_m: Point3::new(0.4, 0.1, f64::NAN),
        object: None,
    };
    let e = plan_zigzag(&m.arm_region(Arm::Left), &c, &[bad]).unwrap_err();
    assert!(e.to_string().contains("collision region 0"), "{e}");
}
