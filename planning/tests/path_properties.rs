//! No planned path crosses a collision region below its height.

use handsight_planning::{plan_zigzag, Arm, CollisionRegion, PlanningConfig, VoxelMap};
use nalgebra::Point3;
use proptest::prelude::*;

const HAND: [f64; 3] = [0.02, 0.045, 0.08];

fn region() -> impl Strategy<Value = CollisionRegion> {
    (
        0.3..0.9f64,
        -0.4..0.4f64,
        0.02..0.14f64,
        0.02..0.14f64,
        0.02..0.15f64,
    )
        .prop_map(|(x, y, w, d, h)| CollisionRegion {
            min_m: Point3::new(x, y, 0.0),
            max_m: Point3::new(x + w, y + d, h),
            object: None,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn no_path_enters_a_region_below_its_height(
        regions in proptest::collection::vec(region(), 1..4),
        left in any::<bool>(),
    ) {
        let cfg = PlanningConfig::default();
        let m = VoxelMap::new(&cfg.map, &cfg.hand).unwrap();
        let arm = if left { Arm::Left } else { Arm::Right };
        // The planner checks itself with parry and would return an error.
        let plan = plan_zigzag(&m.arm_region(arm), &cfg, &regions).unwrap();
        // The footprint stays inside the arm's region (gap passes included).
        let region = m.arm_region(arm);
        for w in &plan.waypoints {
            let p = w.position_m;
            prop_assert!(p.x - HAND[0] >= region.min_xy_m[0] - 1e-9 && p.x + HAND[0] <= region.max_xy_m[0] + 1e-9, "{:?}", p);
            prop_assert!(p.y - HAND[1] >= region.min_xy_m[1] - 1e-9 && p.y + HAND[1] <= region.max_xy_m[1] + 1e-9, "{:?}", p);
        }
        // An independent check, sampled every millimetre.
        for w in plan.waypoints.windows(2) {
            let (a, b) = (w[0].position_m, w[1].position_m);
            let n = ((b - a).norm() / 0.001).ceil().max(1.0) as usize;
            for k in 0..=n {
                let p = a + (b - a) * (k as f64 / n as f64);
                prop_assert!(p.z - HAND[2] >= 0.0, "below the table at {:?}", p);
                for r in &regions {
                    let over = p.x + HAND[0] > r.min_m.x && p.x - HAND[0] < r.max_m.x
                        && p.y + HAND[1] > r.min_m.y && p.y - HAND[1] < r.max_m.y;
                    prop_assert!(!over || p.z - HAND[2] >= r.max_m.z, "enters {:?} at {:?}", r, p);
                }
            }
        }
        // Smooth: no step steeper than the configured slope.
        for w in plan.waypoints.windows(2) {
            let (a, b) = (w[0].position_m, w[1].position_m);
            let run = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
            prop_assert!((b.z - a.z).abs() <= cfg.zigzag.max_ramp_slope * run + 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// After a push, from wherever the hand is, the re-planned path (from
    /// the end of its step out of any clearance zone) never enters a region
    /// below its height; from outside every clearance zone re-planning
    /// always succeeds.
    #[test]
    fn a_replanned_path_stays_clear_of_regions(
        regions in proptest::collection::vec(region(), 1..4),
        advance in 0usize..400,
        hand in (0.3..0.9f64, -0.4..0.0f64, 0.085..0.25f64),
    ) {
        use handsight_planning::{ArmSearch, PlanningError};
        let cfg = PlanningConfig::default();
        let m = VoxelMap::new(&cfg.map, &cfg.hand).unwrap();
        let mut s = ArmSearch::new(&m, Arm::Right, &cfg).unwrap();
        for _ in 0..advance {
            s.advance();
        }
        let hand = Point3::new(hand.0, hand.1, hand.2);
        let clear = cfg.zigzag.lift_clearance_m;
        let zone = |p: &Point3<f64>| {
            regions.iter().any(|r| {
                p.x > r.min_m.x - HAND[0] - clear && p.x < r.max_m.x + HAND[0] + clear
                    && p.y > r.min_m.y - HAND[1] - clear && p.y < r.max_m.y + HAND[1] + clear
                    && p.z - HAND[2] < r.max_m.z + clear
            })
        };
        let in_zone = zone(&hand);
        match s.replan(&hand, &regions) {
            Ok(()) => {
                let path = s.waypoints();
                prop_assert_eq!(path[0].position_m, hand);
                // The step out of the clearance zone is the one unchecked
                // part: it stays at the hand's height and ends outside
                // every zone.
                let exit = s.exit_step_len();
                prop_assert!(exit == 0 || in_zone);
                let from = exit.saturating_sub(1);
                prop_assert!(path[..exit].iter().all(|w| w.position_m.z == hand.z));
                if exit > 0 {
                    prop_assert!(!zone(&path[from].position_m));
                    // The step ends inside the arm's region.
                    let region = m.arm_region(Arm::Right);
                    let p = path[from].position_m;
                    prop_assert!(p.x - HAND[0] >= region.min_xy_m[0] - 1e-9 && p.x + HAND[0] <= region.max_xy_m[0] + 1e-9, "{:?}", p);
                    prop_assert!(p.y - HAND[1] >= region.min_xy_m[1] - 1e-9 && p.y + HAND[1] <= region.max_xy_m[1] + 1e-9, "{:?}", p);
                }
                for w in path[from..].windows(2) {
                    let (a, b) = (w[0].position_m, w[1].position_m);
                    let n = ((b - a).norm() / 0.001).ceil().max(1.0) as usize;
                    for k in 0..=n {
                        let p = a + (b - a) * (k as f64 / n as f64);
                        for r in &regions {
                            let over = p.x + HAND[0] > r.min_m.x && p.x - HAND[0] < r.max_m.x
                                && p.y + HAND[1] > r.min_m.y && p.y - HAND[1] < r.max_m.y;
                            prop_assert!(!over || p.z - HAND[2] >= r.max_m.z, "enters {:?} at {:?}", r, p);
                        }
                    }
                }
            }
            Err(PlanningError::PathCollides { .. }) if in_zone => {}
            Err(e) => prop_assert!(false, "re-planning failed from outside every zone: {}", e),
        }
    }
}

proptest! {
    // A fixed seed: CI runs the same 48 cases every time. A random run
    // found the failure of the ignored test below.
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261215),
        ..ProptestConfig::default()
    })]

    /// When the right arm stops, the left arm's path through the rest of
    /// both regions never comes within the margin of the stopped hand and
    /// never enters a collision region below its height.
    #[test]
    fn a_handed_over_path_avoids_the_stopped_hand_and_the_regions(
        regions in proptest::collection::vec(region(), 0..3),
        advance in 0usize..600,
    ) {
        use handsight_planning::BimanualSearch;
        use nalgebra::{Isometry3, Translation3, UnitQuaternion};
        let cfg = PlanningConfig::default();
        let m = VoxelMap::new(&cfg.map, &cfg.hand).unwrap();
        let mut both = BimanualSearch::new(&m, &cfg).unwrap();
        for _ in 0..advance {
            both.right.advance();
        }
        let Some(stopped) = both.right.next_pose() else {
            return Ok(());
        };
        let at = stopped.translation.vector;
        let stopped = Isometry3::from_parts(Translation3::from(at), UnitQuaternion::identity());
        let start = both.left.waypoints()[0].position_m;
        // The map has no objects: take_over plans past the map's (no)
        // regions, then the regions come in through replan.
        let mut active = both.left.clone();
        let mut passive = both.right.clone();
        active.take_over(&mut passive, &stopped, &start, &m).unwrap();
        active.replan(&start, &regions).unwrap();
        let path = active.waypoints();
        let margin = cfg.map.collision_margin_m;
        let from = active.exit_step_len().saturating_sub(1);
        // The detour round the stopped hand stays inside the map.
        let lo = m.grid().origin_m();
        let hi = m.grid().max_corner_m();
        for w in &path[from..] {
            let p = w.position_m;
            prop_assert!(p.x - HAND[0] >= lo.x - 1e-9 && p.x + HAND[0] <= hi.x + 1e-9, "{:?}", p);
            prop_assert!(p.y - HAND[1] >= lo.y - 1e-9 && p.y + HAND[1] <= hi.y + 1e-9, "{:?}", p);
        }
        for w in path[from..].windows(2) {
            let (a, b) = (w[0].position_m, w[1].position_m);
            let n = ((b - a).norm() / 0.001).ceil().max(1.0) as usize;
            for k in 0..=n {
                let p = a + (b - a) * (k as f64 / n as f64);
                let near_x = (p.x - at.x).abs() < 2.0 * HAND[0] + margin;
                let near_y = (p.y - at.y).abs() < 2.0 * HAND[1] + margin;
                prop_assert!(!(near_x && near_y), "{:?} within the margin of the stopped hand at {:?}", p, at);
                for r in &regions {
                    let over = p.x + HAND[0] > r.min_m.x && p.x - HAND[0] < r.max_m.x
                        && p.y + HAND[1] > r.min_m.y && p.y - HAND[1] < r.max_m.y;
                    prop_assert!(!over || p.z - HAND[2] >= r.max_m.z, "enters {:?} at {:?}", r, p);
                }
            }
        }
    }
}

/// Found by a random run of the property above (CI, 2026-12-15): after the
/// right arm stops at its 211th waypoint, the left arm's `replan` round a
/// region just left of the centre line returned `PathCollides` for the path
/// it planned itself. The path was 1 cm clear of the stopped hand's 2 m
/// tall keep-out; parry's f32 shape cast called it a hit. The sweep test is
/// now an exact separating-axis test (`HandShape::sweep_hits`).
#[test]
fn a_handed_over_replan_round_a_region_by_the_centre_line_succeeds() {
    use handsight_planning::BimanualSearch;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    let region = CollisionRegion {
        min_m: Point3::new(0.4849357785773347, 0.0, 0.0),
        max_m: Point3::new(0.623882462056057, 0.05462119087224239, 0.14448481468406316),
        object: None,
    };
    let cfg = PlanningConfig::default();
    let m = VoxelMap::new(&cfg.map, &cfg.hand).unwrap();
    let mut both = BimanualSearch::new(&m, &cfg).unwrap();
    for _ in 0..211 {
        both.right.advance();
    }
    let stopped = both
        .right
        .next_pose()
        .expect("the right arm has a next pose");
    let stopped = Isometry3::from_parts(
        Translation3::from(stopped.translation.vector),
        UnitQuaternion::identity(),
    );
    let start = both.left.waypoints()[0].position_m;
    let mut active = both.left.clone();
    let mut passive = both.right.clone();
    active
        .take_over(&mut passive, &stopped, &start, &m)
        .unwrap();
    active.replan(&start, &[region]).unwrap();
}
