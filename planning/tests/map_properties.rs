//! Properties of the voxel map under random frame sequences.

mod common;

use std::collections::HashMap;

use common::{crossing_length, map};
use handsight_planning::{Arm, HandSweep, ProximityRay, TactileFrame, VoxelMap, VoxelState};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn point() -> impl Strategy<Value = Point3<f64>> {
    // A little beyond the map on every side, to exercise clipping.
    (0.25..0.95f64, -0.45..0.45f64, -0.02..0.2f64).prop_map(|(x, y, z)| Point3::new(x, y, z))
}

fn direction() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("non-zero", |(x, y, z)| x * x + y * y + z * z > 1e-4)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn ray() -> impl Strategy<Value = ProximityRay> {
    (point(), direction(), proptest::option::of(0.0..0.05f64)).prop_map(
        |(origin, direction, hit)| ProximityRay {
            origin,
            direction,
            hit_distance_m: hit,
        },
    )
}

fn hand_pose() -> impl Strategy<Value = Isometry3<f64>> {
    (point(), -3.2..3.2f64, -0.3..0.3f64).prop_map(|(p, yaw, roll)| {
        Isometry3::from_parts(
            Translation3::from(p.coords),
            UnitQuaternion::from_euler_angles(roll, 0.0, yaw),
        )
    })
}

fn frame() -> impl Strategy<Value = TactileFrame> {
    (
        proptest::collection::vec(point(), 0..6),
        proptest::collection::vec(ray(), 0..12),
        proptest::option::of((
            hand_pose(),
            (-0.03..0.03f64, -0.03..0.03f64, -0.02..0.02f64),
        )),
    )
        .prop_map(|(contacts, rays, sweep)| TactileFrame {
            contacts,
            rays,
            sweep: sweep.map(|(from, (dx, dy, dz))| HandSweep {
                from,
                to: Isometry3::from_parts(
                    Translation3::new(
                        from.translation.x + dx,
                        from.translation.y + dy,
                        from.translation.z + dz,
                    ),
                    from.rotation,
                ),
            }),
        })
}

#[derive(Debug, Clone)]
enum Op {
    Integrate(Vec<TactileFrame>),
    Clear(Point3<f64>, Point3<f64>),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => proptest::collection::vec(frame(), 1..3).prop_map(Op::Integrate),
        1 => (point(), (0.0..0.15f64, 0.0..0.15f64, 0.0..0.1f64)).prop_map(|(a, (w, d, h))| {
            Op::Clear(a, Point3::new(a.x + w, a.y + d, a.z + h))
        }),
    ]
}

/// Whether the cube of side `size_m` about `centre` lies inside the volume
/// the hand box swept (pure translation, as [`frame`] makes them): each
/// corner inside the box at some point of the motion (the swept volume of
/// a translated box is convex).
fn cube_inside_sweep(centre: &Point3<f64>, size_m: f64, s: &HandSweep, h: &Vector3<f64>) -> bool {
    let poses: Vec<_> = (0..=200)
        .map(|k| s.from.lerp_slerp(&s.to, k as f64 / 200.0))
        .collect();
    let half = size_m / 2.0;
    (0..8).all(|k| {
        let corner = centre
            + Vector3::new(
                if k & 1 == 0 { -half } else { half },
                if k & 2 == 0 { -half } else { half },
                if k & 4 == 0 { -half } else { half },
            );
        poses.iter().any(|p| {
            let q = p.inverse_transform_point(&corner);
            q.x.abs() <= h.x + 1e-3 && q.y.abs() <= h.y + 1e-3 && q.z.abs() <= h.z + 1e-3
        })
    })
}

/// What the map must hold: each contacted voxel's highest contact z.
type Shadow = HashMap<usize, f64>;

fn check(m: &VoxelMap, shadow: &Shadow) -> Result<(), TestCaseError> {
    for (i, s) in m.states().iter().enumerate() {
        match shadow.get(&i) {
            Some(_) => prop_assert_eq!(*s, VoxelState::Contact, "voxel {} lost its contact", i),
            None => prop_assert!(
                *s != VoxelState::Contact,
                "voxel {} is contact without a contact point",
                i
            ),
        }
    }
    let g = m.grid();
    let [nx, ny, _] = g.dims();
    let mut columns: HashMap<(usize, usize), f64> = HashMap::new();
    for (&i, &z) in shadow {
        let [ix, iy, _] = g.unflat(i);
        let e = columns.entry((ix, iy)).or_insert(f64::NEG_INFINITY);
        *e = e.max(z);
    }
    for ix in 0..nx {
        for iy in 0..ny {
            prop_assert_eq!(
                m.column_max_contact_z_m(ix, iy),
                columns.get(&(ix, iy)).copied()
            );
        }
    }
    Ok(())
}

proptest! {
    // A fixed seed: every run (CI included) tries the same cases.
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261221),
        ..ProptestConfig::default()
    })]

    /// Random frame sequences turn a contact voxel free only where a hand's
    /// body passed wholly through it, never make a
    /// voxel contact without a contact point, keep column heights exact, and
    /// never lower coverage except after an explicit clear.
    #[test]
    fn frames_keep_contact_and_coverage_monotone(ops in proptest::collection::vec(op(), 1..12)) {
        let mut m = map();
        let mut shadow = Shadow::new();
        let mut coverage = [0usize; 2];
        for op in ops {
            match op {
                Op::Integrate(frames) => {
                    m.integrate(&frames).unwrap();
                    // A contact voxel may turn free only where a hand's
                    // body passed wholly through it (a pushed object's
                    // trail): all eight corners inside the swept box.
                    let g = m.grid().clone();
                    let h = m.hand_half_extents_m();
                    let mut lost = Vec::new();
                    for &i in shadow.keys() {
                        if m.states()[i] == VoxelState::Contact {
                            continue;
                        }
                        let swept = frames.iter().filter_map(|f| f.sweep.as_ref()).any(|s| {
                            cube_inside_sweep(&g.centre_m(g.unflat(i)), g.voxel_size_m(), s, &h)
                        });
                        prop_assert!(swept, "voxel {} lost its contact outside any hand sweep", i);
                        lost.push(i);
                    }
                    for i in lost {
                        shadow.remove(&i);
                    }
                    for f in &frames {
                        for c in &f.contacts {
                            // Above the ceiling, over the map: the column's top voxel.
                            let g = m.grid();
                            let top = g.origin_m().z + g.dims()[2] as f64 * g.voxel_size_m();
                            let at = Point3::new(c.x, c.y, c.z.min(top - 0.5 * g.voxel_size_m()));
                            if let Some(v) = g.locate(&at) {
                                let e = shadow.entry(m.grid().flat(v)).or_insert(f64::NEG_INFINITY);
                                *e = e.max(c.z);
                            }
                        }
                    }
                    let now = [m.coverage(Arm::Left).explored, m.coverage(Arm::Right).explored];
                    prop_assert!(now[0] >= coverage[0] && now[1] >= coverage[1],
                        "coverage fell from {:?} to {:?} without a clear", coverage, now);
                    coverage = now;
                }
                Op::Clear(lo, hi) => {
                    m.clear_region(&lo, &hi).unwrap();
                    let g = m.grid().clone();
                    shadow.retain(|&i, _| {
                        let c = g.centre_m(g.unflat(i));
                        !((lo.x..=hi.x).contains(&c.x) && (lo.y..=hi.y).contains(&c.y) && (lo.z..=hi.z).contains(&c.z))
                    });
                    coverage = [m.coverage(Arm::Left).explored, m.coverage(Arm::Right).explored];
                }
            }
            check(&m, &shadow)?;
        }
    }

    /// The sweep is conservative: every voxel it frees has its centre
    /// inside the hand box somewhere on the interpolated motion.
    #[test]
    fn a_sweep_frees_only_space_the_hand_passed_through(
        from in hand_pose(),
        d in (-0.04..0.04f64, -0.04..0.04f64, -0.03..0.03f64),
        turn in (-0.6..0.6f64, -0.3..0.3f64),
    ) {
        let to = Isometry3::from_parts(
            Translation3::new(from.translation.x + d.0, from.translation.y + d.1, from.translation.z + d.2),
            UnitQuaternion::from_euler_angles(turn.1, 0.0, turn.0) * from.rotation,
        );
        let mut m = map();
        m.integrate(&[TactileFrame { sweep: Some(HandSweep { from, to }), ..Default::default() }]).unwrap();
        let h = m.hand_half_extents_m();
        let g = m.grid();
        let poses: Vec<_> = (0..=400).map(|k| from.lerp_slerp(&to, k as f64 / 400.0)).collect();
        for (i, state) in m.states().iter().enumerate() {
            if *state != VoxelState::Free {
                continue;
            }
            let c = g.centre_m(g.unflat(i));
            let inside = poses.iter().any(|p| {
                let q = p.inverse_transform_point(&c);
                q.x.abs() <= h.x + 5e-4 && q.y.abs() <= h.y + 5e-4 && q.z.abs() <= h.z + 5e-4
            });
            prop_assert!(inside, "voxel centre {:?} freed but never inside the hand", c);
        }
    }

    /// A ray without detection frees every voxel its first d_max crosses
    /// and nothing it does not touch.
    #[test]
    fn a_ray_frees_exactly_the_voxels_it_crosses(r in ray()) {
        let r = ProximityRay { hit_distance_m: None, ..r };
        let mut m = map();
        m.integrate(&[TactileFrame { rays: vec![r], ..Default::default() }]).unwrap();
        let end = r.origin + r.direction.normalize() * 0.03;
        let g = m.grid();
        let s = g.voxel_size_m();
        for (i, state) in m.states().iter().enumerate() {
            let v = g.unflat(i);
            let lo = g.voxel_min_m(v);
            let hi = lo + Vector3::repeat(s);
            let len = crossing_length(&r.origin, &end, &lo, &hi);
            if len > 1e-9 {
                prop_assert_eq!(*state, VoxelState::Free, "crossed voxel {:?} ({} m) not freed", v, len);
            }
            if *state == VoxelState::Free {
                // Touches the segment (grazing voxels may or may not be freed).
                let grown_lo = lo - Vector3::repeat(1e-9);
                let grown_hi = hi + Vector3::repeat(1e-9);
                prop_assert!(crossing_length(&r.origin, &end, &grown_lo, &grown_hi) > 0.0
                    || (r.origin - end).norm() < 1e-12,
                    "freed voxel {:?} is not on the ray", v);
            }
        }
    }
}
