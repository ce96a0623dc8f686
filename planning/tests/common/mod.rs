//! Helpers shared by the behaviour tests.
#![allow(dead_code)]

use handsight_planning::{
    ArmSearch, CollisionRegion, HandSweep, ObjectLabel, PathPoint, PlanningConfig, ProximityRay,
    TactileFrame, VoxelMap,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

pub fn cfg() -> PlanningConfig {
    PlanningConfig::default()
}

pub fn map() -> VoxelMap {
    let c = cfg();
    VoxelMap::new(&c.map, &c.hand).unwrap()
}

pub fn ray(origin: [f64; 3], direction: [f64; 3], hit: Option<f64>) -> ProximityRay {
    ProximityRay {
        origin: Point3::from(origin),
        direction: Vector3::from(direction),
        hit_distance_m: hit,
    }
}

pub fn pose(p: &Point3<f64>, rotation: &UnitQuaternion<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(p.coords), *rotation)
}

pub fn sweep_frame(
    from: &Point3<f64>,
    to: &Point3<f64>,
    rotation: &UnitQuaternion<f64>,
) -> TactileFrame {
    TactileFrame {
        sweep: Some(HandSweep {
            from: pose(from, rotation),
            to: pose(to, rotation),
        }),
        ..TactileFrame::default()
    }
}

/// Moves the hand along a path, integrating its sweep between waypoints.
pub fn execute(map: &mut VoxelMap, path: &[PathPoint], rotation: &UnitQuaternion<f64>) {
    for w in path.windows(2) {
        map.integrate(&[sweep_frame(&w[0].position_m, &w[1].position_m, rotation)])
            .unwrap();
    }
}

/// The crossing length of segment a -> b with the axis-aligned box [lo, hi].
pub fn crossing_length(
    a: &Point3<f64>,
    b: &Point3<f64>,
    lo: &Point3<f64>,
    hi: &Point3<f64>,
) -> f64 {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for k in 0..3 {
        if d[k].abs() < 1e-15 {
            if a[k] < lo[k] || a[k] > hi[k] {
                return 0.0;
            }
        } else {
            let ta = (lo[k] - a[k]) / d[k];
            let tb = (hi[k] - a[k]) / d[k];
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
        }
    }
    ((t1 - t0).max(0.0)) * d.norm()
}

/// Touches a box's four sides (7 x 7 contacts each) and labels it.
pub fn label_box(m: &mut VoxelMap, centre: [f64; 2], half: [f64; 2], height: f64, target: bool) {
    let mut pts = Vec::new();
    for i in 0..=6 {
        for k in 0..=6 {
            let u = -1.0 + i as f64 / 3.0;
            let z = height * k as f64 / 6.0;
            pts.push(Point3::new(centre[0] + u * half[0], centre[1] - half[1], z));
            pts.push(Point3::new(centre[0] + u * half[0], centre[1] + half[1], z));
            pts.push(Point3::new(centre[0] - half[0], centre[1] + u * half[1], z));
            pts.push(Point3::new(centre[0] + half[0], centre[1] + u * half[1], z));
        }
    }
    m.integrate(&[TactileFrame {
        contacts: pts,
        ..Default::default()
    }])
    .unwrap();
    m.label_object(
        &Point3::new(centre[0] - half[0], centre[1], height / 2.0),
        ObjectLabel {
            class: "box".into(),
            confidence: 0.95,
            is_target: target,
        },
    )
    .unwrap();
}

/// Drives a search to its end, integrating the hand's sweep.
pub fn run(search: &mut ArmSearch, m: &mut VoxelMap, from: Option<Point3<f64>>) -> usize {
    run_for(search, m, from, usize::MAX).0
}

/// Drives a search for at most `max_steps` waypoints, integrating the
/// hand's sweep: the steps taken and the last waypoint reached.
pub fn run_for(
    search: &mut ArmSearch,
    m: &mut VoxelMap,
    from: Option<Point3<f64>>,
    max_steps: usize,
) -> (usize, Option<Point3<f64>>) {
    let q = search.hand_rotation();
    let mut last = from;
    let mut steps = 0;
    while let Some(p) = search.next_pose().filter(|_| steps < max_steps) {
        let here = Point3::from(p.translation.vector);
        let prev = last.unwrap_or(here);
        m.integrate(&[sweep_frame(&prev, &here, &q)]).unwrap();
        last = Some(here);
        search.advance();
        steps += 1;
    }
    (steps, last)
}

/// Points round a vertical cylinder of radius `r` on the table at
/// `centre`, 36 round by 6 up to `height`.
pub fn cylinder_cloud(centre: [f64; 2], r: f64, height: f64) -> Vec<Point3<f64>> {
    let mut pts = Vec::new();
    for i in 0..36 {
        let a = i as f64 * std::f64::consts::PI / 18.0;
        for k in 0..=5 {
            pts.push(Point3::new(
                centre[0] + r * a.cos(),
                centre[1] + r * a.sin(),
                height * k as f64 / 5.0,
            ));
        }
    }
    pts
}

/// The planner's default hand box half extents (x palm normal, y width, z up), m.
pub const HAND: [f64; 3] = [0.02, 0.045, 0.08];

/// Independent check (no parry): sampled every millimetre, the hand box
/// never overlaps a region's box below the region's top.
pub fn assert_clear_of(path: &[PathPoint], regions: &[CollisionRegion]) {
    let points: Vec<Point3<f64>> = path.iter().map(|p| p.position_m).collect();
    assert_points_clear_of(&points, regions);
}

/// [`assert_clear_of`] for a polyline of hand positions (world-aligned
/// hand box).
pub fn assert_points_clear_of(path: &[Point3<f64>], regions: &[CollisionRegion]) {
    for (i, w) in path.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let n = ((b - a).norm() / 0.001).ceil().max(1.0) as usize;
        for k in 0..=n {
            let p = a + (b - a) * (k as f64 / n as f64);
            for r in regions {
                let overlap_xy = p.x + HAND[0] > r.min_m.x
                    && p.x - HAND[0] < r.max_m.x
                    && p.y + HAND[1] > r.min_m.y
                    && p.y - HAND[1] < r.max_m.y;
                assert!(
                    !overlap_xy || p.z - HAND[2] >= r.max_m.z,
                    "segment {i} enters {r:?} at {p:?}"
                );
            }
        }
    }
}

/// Heights are continuous and no steeper than the configured slope (with
/// the cosine ramp's pi/2 peak factor already inside the bound).
pub fn assert_smooth(path: &[PathPoint], max_slope: f64) {
    for w in path.windows(2) {
        let (a, b) = (w[0].position_m, w[1].position_m);
        let run = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
        let rise = (b.z - a.z).abs();
        assert!(
            rise <= max_slope * run + 1e-9,
            "rise {rise} over run {run} at {a:?}"
        );
    }
}
