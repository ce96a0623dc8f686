//! Re-planning an arm's search: after a push, after its path ended, at the
//! lanes' end after many re-plans, and one arm taking over the other's
//! lanes round its stopped hand.

mod common;

use common::{
    assert_clear_of, assert_smooth, cfg, label_box, map, pose, run, run_for, sweep_frame, HAND,
};
use handsight_planning::{Arm, ArmSearch, BimanualSearch, BimanualStatus, SearchStatus, VoxelMap};
use nalgebra::{Point3, UnitQuaternion};

#[test]
fn replanning_after_a_push_resumes_the_lanes_where_the_hand_left_them() {
    let c = cfg();
    let mut m = map();
    let mut s = ArmSearch::new(&m, Arm::Right, &c).unwrap();
    for _ in 0..40 {
        s.advance();
    }
    let progress = s.progress_m();
    assert!(progress > 0.3);
    // The hand met an object, pushed it 5 cm forward, and it was labelled a non-target.
    let hand = s.next_pose().unwrap().translation.vector;
    let hand = Point3::new(hand.x + 0.05, hand.y, hand.z);
    label_box(&mut m, [hand.x + 0.06, hand.y], [0.03, 0.03], 0.07, false);
    let regions = m.collision_regions();
    s.replan(&hand, &regions).unwrap();
    let path = s.waypoints();
    assert_eq!(path[0].position_m, hand);
    // Resumes at the lane point it had reached, and never goes back.
    let resumed: Vec<f64> = path.iter().filter_map(|w| w.lane_s_m).collect();
    assert!((resumed[0] - progress).abs() < 1e-9);
    assert!(resumed.windows(2).all(|w| w[1] >= w[0]));
    // The connecting move is checked except its first step out of the margin.
    let from = path.iter().position(|w| w.lane_s_m.is_some()).unwrap();
    assert_clear_of(&path[from..], &regions);
    assert_smooth(&path[from..], c.zigzag.max_ramp_slope);
}

#[test]
fn when_one_arm_stops_the_other_takes_over_its_lanes_around_the_stopped_hand() {
    let c = cfg();
    let mut m = map();
    let mut both = BimanualSearch::new(&m, &c).unwrap();
    // The right arm sweeps part of its region, then stops (say it holds an object).
    let swept = {
        let right = &mut both.right;
        let q = right.hand_rotation();
        let mut last = None;
        for _ in 0..120 {
            let p = Point3::from(right.next_pose().unwrap().translation.vector);
            m.integrate(&[sweep_frame(&last.unwrap_or(p), &p, &q)])
                .unwrap();
            last = Some(p);
            right.advance();
        }
        last.unwrap()
    };
    let stopped = pose(&swept, &UnitQuaternion::identity());
    let left_start = Point3::from(both.left.next_pose().unwrap().translation.vector);
    both.hand_over(Arm::Right, &stopped, &left_start, &m)
        .unwrap();
    assert!(matches!(
        both.right.status(&m),
        SearchStatus::Stopped { .. }
    ));
    assert!(both.right.next_pose().is_none());
    // The left arm's path never comes near the stopped hand.
    for w in both.left.waypoints() {
        let p = w.position_m;
        let apart_x = (p.x - swept.x).abs() >= 2.0 * HAND[0] + 0.02;
        let apart_y = (p.y - swept.y).abs() >= 2.0 * HAND[1] + 0.02;
        assert!(
            apart_x || apart_y,
            "{p:?} too close to the stopped hand at {swept:?}"
        );
    }
    run(&mut both.left, &mut m, Some(left_start));
    assert_eq!(m.coverage(Arm::Left).fraction(), 1.0);
    let right = m.coverage(Arm::Right).fraction();
    assert!(
        right > 0.9,
        "the left arm swept most of the right region: {right}"
    );
    // Only the stopped hand's keep-out is left unexplored, so the verdict is not found.
    match both.status(&m) {
        BimanualStatus::NotFound { left, right } => {
            assert_eq!(left.fraction(), 1.0);
            assert!(right.fraction() < 1.0);
        }
        other => panic!("expected not found, got {other:?}"),
    }
}

#[test]
fn after_the_path_ends_replanning_with_the_map_covers_what_it_still_lacks() {
    let c = cfg();
    let mut m = map();
    label_box(&mut m, [0.55, 0.25], [0.04, 0.03], 0.09, false);
    let mut s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
    run(&mut s, &mut m, None);
    assert!(matches!(s.status(&m), SearchStatus::Done { .. }));
    // A push moved something: a patch away from the box is unknown again.
    clear_a_patch_away_from_the_box(&mut m);
    assert!(matches!(s.status(&m), SearchStatus::Exhausted { .. }));
    let hand = s.waypoints().last().unwrap().position_m;
    s.replan_with_map(&hand, &m).unwrap();
    assert!(s.next_pose().is_some());
    assert_clear_of(s.waypoints(), &m.collision_regions());
    // Smooth from where the connecting move (vertical legs) meets the path.
    let from = s
        .waypoints()
        .iter()
        .position(|w| w.lane_s_m.is_some())
        .unwrap();
    assert_smooth(&s.waypoints()[from..], c.zigzag.max_ramp_slope);
    run(&mut s, &mut m, Some(hand));
    assert_fully_covered(&s, &m, "after the re-plan");
}

#[test]
fn after_replans_on_the_way_the_lanes_end_still_replans_over_what_is_unknown() {
    // Progress along the lanes is summed from each re-planned stretch's arc
    // lengths and may pass the lanes' end by rounding; a re-plan there must
    // still plan gap passes, not nothing.
    let c = cfg();
    // Re-planning every 5, 7 or 13 waypoints four times ended it past the
    // end without the tolerance (found by trying 5 to 259).
    for every in [5, 7, 13] {
        let mut m = map();
        label_box(&mut m, [0.55, 0.25], [0.04, 0.03], 0.09, false);
        let mut s = ArmSearch::new(&m, Arm::Left, &c).unwrap();
        let mut from = None;
        for _ in 0..4 {
            from = run_for(&mut s, &mut m, from, every).1.or(from);
            s.replan(&from.unwrap(), &m.collision_regions()).unwrap();
        }
        run(&mut s, &mut m, from);
        let hand = s.waypoints().last().unwrap().position_m;
        clear_a_patch_away_from_the_box(&mut m);
        s.replan_with_map(&hand, &m).unwrap();
        assert!(
            s.next_pose().is_some(),
            "re-planned every {every} waypoints"
        );
        run(&mut s, &mut m, Some(hand));
        assert_fully_covered(&s, &m, &format!("re-planned every {every} waypoints"));
    }
}

/// Makes a patch beside the box (`label_box` at [0.55, 0.25]) unknown
/// again, as a push that moved something does.
fn clear_a_patch_away_from_the_box(m: &mut VoxelMap) {
    let cleared = m
        .clear_region(
            &Point3::new(0.70, 0.05, 0.0),
            &Point3::new(0.80, 0.12, 0.16),
        )
        .unwrap();
    assert!(cleared > 0);
}

/// The search ended `Done` with every reachable voxel explored.
fn assert_fully_covered(s: &ArmSearch, m: &VoxelMap, what: &str) {
    match s.status(m) {
        SearchStatus::Done { coverage } => assert_eq!(coverage.fraction(), 1.0, "{what}"),
        other => panic!("{what}: expected done, got {other:?}"),
    }
}
