//! Map integration from synthetic frames.

mod common;

use std::collections::BTreeSet;

use common::{crossing_length, map, ray, sweep_frame};
use handsight_planning::{Arm, ObjectLabel, PlanningError, TactileFrame, VoxelState};
use nalgebra::{Point3, UnitQuaternion};

/// Every voxel a segment crosses with a length above `min_len`.
fn crossed(
    m: &handsight_planning::VoxelMap,
    a: &Point3<f64>,
    b: &Point3<f64>,
    min_len: f64,
) -> BTreeSet<[usize; 3]> {
    let g = m.grid();
    let [nx, ny, nz] = g.dims();
    let s = g.voxel_size_m();
    let mut out = BTreeSet::new();
    for ix in 0..nx {
        for iy in 0..ny {
            for iz in 0..nz {
                let lo = g.voxel_min_m([ix, iy, iz]);
                let hi = lo + nalgebra::Vector3::repeat(s);
                if crossing_length(a, b, &lo, &hi) > min_len {
                    out.insert([ix, iy, iz]);
                }
            }
        }
    }
    out
}

fn free_voxels(m: &handsight_planning::VoxelMap) -> BTreeSet<[usize; 3]> {
    m.observed_voxels()
        .into_iter()
        .filter(|v| v.state == VoxelState::Free)
        .map(|v| v.index)
        .collect()
}

#[test]
fn a_ray_without_detection_frees_exactly_the_voxels_it_crosses_up_to_d_max() {
    let mut m = map();
    let origin = Point3::new(0.5013, 0.0171, 0.0333);
    let dir = nalgebra::Vector3::new(0.6, -0.3, 0.5).normalize();
    let stats = m
        .integrate(&[TactileFrame {
            rays: vec![ray(origin.into(), dir.into(), None)],
            ..Default::default()
        }])
        .unwrap();
    let end = origin + dir * 0.03;
    let expected = crossed(&m, &origin, &end, 0.0);
    assert!(
        expected.len() >= 3,
        "the test ray should cross several voxels"
    );
    assert_eq!(free_voxels(&m), expected);
    assert_eq!(stats.newly_free, expected.len());
}

#[test]
fn a_ray_longer_than_d_max_counts_as_no_detection() {
    let mut a = map();
    let mut b = map();
    let r = |hit| ray([0.5013, 0.0171, 0.0333], [1.0, 0.2, 0.1], hit);
    a.integrate(&[TactileFrame {
        rays: vec![r(None)],
        ..Default::default()
    }])
    .unwrap();
    b.integrate(&[TactileFrame {
        rays: vec![r(Some(0.2))],
        ..Default::default()
    }])
    .unwrap();
    assert_eq!(free_voxels(&a), free_voxels(&b));
}

#[test]
fn a_ray_with_a_detection_frees_up_to_but_not_the_hit_voxel() {
    let mut m = map();
    // Along +x from near the end of voxel ix = 10, hit 2.5 cm away in ix = 12.
    let origin = Point3::new(0.30 + 10.9 * 0.02, 0.011, 0.031);
    m.integrate(&[TactileFrame {
        rays: vec![ray(origin.into(), [1.0, 0.0, 0.0], Some(0.025))],
        ..Default::default()
    }])
    .unwrap();
    let free = free_voxels(&m);
    assert!(free.contains(&[10, 20, 1]) && free.contains(&[11, 20, 1]));
    assert!(!free.contains(&[12, 20, 1]), "{free:?}");
    assert_eq!(free.len(), 2);
}

#[test]
fn contact_overrides_free_until_the_hands_body_passes_through_it() {
    let mut m = map();
    let q = UnitQuaternion::identity();
    let p = Point3::new(0.5, 0.0, 0.09);
    let c = Point3::new(0.505, 0.005, 0.045);
    m.integrate(&[sweep_frame(&p, &p, &q)]).unwrap();
    assert_eq!(m.state_at(&c), Some(VoxelState::Free));
    let contact = |m: &mut handsight_planning::VoxelMap, c: Point3<f64>| {
        m.integrate(&[TactileFrame {
            contacts: vec![c],
            ..Default::default()
        }])
        .unwrap()
    };
    contact(&mut m, c);
    assert_eq!(m.state_at(&c), Some(VoxelState::Contact));
    // A ray through it, and a hand whose palm (x +-2 cm about its centre)
    // comes up to the voxel [0.50, 0.52] but not wholly over it, leave it
    // contact.
    let short = Point3::new(0.47, 0.0, 0.09);
    m.integrate(&[TactileFrame {
        rays: vec![ray([0.495, 0.005, 0.045], [1.0, 0.0, 0.0], None)],
        sweep: sweep_frame(&Point3::new(0.45, 0.0, 0.09), &short, &q).sweep,
        ..Default::default()
    }])
    .unwrap();
    assert_eq!(m.state_at(&c), Some(VoxelState::Contact));
    // The hand's body passing wholly through it (what a pushed object's
    // trail is) frees it and its column height.
    let stats = m
        .integrate(&[sweep_frame(&short, &Point3::new(0.54, 0.0, 0.09), &q)])
        .unwrap();
    assert_eq!(stats.cleared_contact, 1);
    assert_eq!(m.state_at(&c), Some(VoxelState::Free));
    assert_eq!(m.max_contact_z_at_m(c.x, c.y), None);
    // clear_region sets any voxel back to unknown.
    contact(&mut m, c);
    let cleared = m
        .clear_region(
            &Point3::new(0.49, -0.01, 0.0),
            &Point3::new(0.52, 0.02, 0.06),
        )
        .unwrap();
    assert!(cleared > 0);
    assert_eq!(m.state_at(&c), Some(VoxelState::Unknown));
    assert_eq!(m.max_contact_z_at_m(c.x, c.y), None);
}

#[test]
fn column_heights_are_the_highest_contact_in_each_column() {
    let mut m = map();
    let pts = vec![
        Point3::new(0.505, 0.005, 0.013),
        Point3::new(0.505, 0.005, 0.087),
        Point3::new(0.509, 0.011, 0.042),
        Point3::new(0.565, 0.005, 0.021),
    ];
    m.integrate(&[TactileFrame {
        contacts: pts,
        ..Default::default()
    }])
    .unwrap();
    assert_eq!(m.max_contact_z_at_m(0.501, 0.001), Some(0.087));
    assert_eq!(m.max_contact_z_at_m(0.561, 0.001), Some(0.021));
    assert_eq!(m.max_contact_z_at_m(0.531, 0.001), None);
    // Clearing the top part of a column recomputes its height from what is left.
    m.clear_region(
        &Point3::new(0.50, 0.0, 0.06),
        &Point3::new(0.52, 0.02, 0.15),
    )
    .unwrap();
    assert_eq!(m.max_contact_z_at_m(0.501, 0.001), Some(0.042));
}

#[test]
fn queries_outside_the_grid_are_none_not_a_panic() {
    let m = map();
    assert_eq!(m.state([30, 0, 0]), None);
    assert_eq!(m.state([0, 0, 7]), Some(VoxelState::Unknown));
    assert_eq!(m.column_max_contact_z_m(0, 40), None);
    assert_eq!(m.state_at(&Point3::new(f64::NAN, 0.0, 0.0)), None);
}

#[test]
fn a_contact_above_the_ceiling_marks_its_columns_top_voxel_at_its_real_height() {
    let mut m = map();
    let top = m.grid().origin_m().z + m.grid().dims()[2] as f64 * m.grid().voxel_size_m();
    let above = Point3::new(0.505, 0.005, top + 0.085);
    let s = m
        .integrate(&[TactileFrame {
            contacts: vec![above],
            ..Default::default()
        }])
        .unwrap();
    assert_eq!(s.contacts_outside, 0);
    assert_eq!(s.newly_contact, 1);
    assert_eq!(
        m.state_at(&Point3::new(0.505, 0.005, top - 0.01)),
        Some(VoxelState::Contact)
    );
    assert_eq!(m.max_contact_z_at_m(0.501, 0.001), Some(top + 0.085));
    // Labelled from the contact above the ceiling, its region stands as
    // tall as it was felt, plus the margin.
    let id = m
        .label_object(
            &above,
            ObjectLabel {
                class: "pitcher_base".into(),
                confidence: 0.95,
                is_target: false,
            },
        )
        .unwrap();
    assert_eq!(m.object_bounds(id).unwrap().max_m.z, top + 0.085);
    assert!((m.collision_regions()[0].max_m.z - (top + 0.085 + 0.02)).abs() < 1e-12);
}

#[test]
fn contacts_outside_the_map_are_counted_not_stored() {
    let mut m = map();
    let s = m
        .integrate(&[TactileFrame {
            contacts: vec![Point3::new(2.0, 0.0, 0.0), Point3::new(0.5, 0.0, 0.05)],
            ..Default::default()
        }])
        .unwrap();
    assert_eq!(s.contacts_outside, 1);
    assert_eq!(s.newly_contact, 1);
}

#[test]
fn bad_input_is_an_error_and_leaves_the_map_unchanged() {
    let mut m = map();
    let bad = [
        TactileFrame {
            contacts: vec![Point3::new(0.5, 0.0, 0.05)],
            ..Default::default()
        },
        TactileFrame {
            rays: vec![ray([0.5, 0.0, f64::NAN], [1.0, 0.0, 0.0], None)],
            ..Default::default()
        },
    ];
    let e = m.integrate(&bad).unwrap_err();
    assert!(e.to_string().contains("frame 1 ray 0 origin"), "{e}");
    assert_eq!(m.state_counts()[0], m.grid().len());
    let zero = TactileFrame {
        rays: vec![ray([0.5, 0.0, 0.05], [0.0, 0.0, 0.0], None)],
        ..Default::default()
    };
    assert!(matches!(
        m.integrate(&[zero]),
        Err(PlanningError::InvalidInput { .. })
    ));
    let negative = TactileFrame {
        rays: vec![ray([0.5, 0.0, 0.05], [1.0, 0.0, 0.0], Some(-0.01))],
        ..Default::default()
    };
    assert!(matches!(
        m.integrate(&[negative]),
        Err(PlanningError::InvalidInput { .. })
    ));
}

/// Contact points on the four sides and top of an axis-aligned box.
fn box_contacts(centre: [f64; 2], half: [f64; 2], height: f64) -> Vec<Point3<f64>> {
    let mut pts = Vec::new();
    let n = 8;
    for i in 0..=n {
        for k in 0..=n {
            let u = -1.0 + 2.0 * i as f64 / n as f64;
            let z = height * k as f64 / n as f64;
            pts.push(Point3::new(centre[0] + u * half[0], centre[1] - half[1], z));
            pts.push(Point3::new(centre[0] + u * half[0], centre[1] + half[1], z));
            pts.push(Point3::new(centre[0] - half[0], centre[1] + u * half[1], z));
            pts.push(Point3::new(centre[0] + half[0], centre[1] + u * half[1], z));
        }
    }
    pts
}

#[test]
fn a_non_target_object_becomes_a_collision_region_above_its_contacts() {
    let mut m = map();
    let contacts = box_contacts([0.61, 0.21], [0.03, 0.02], 0.083);
    m.integrate(&[TactileFrame {
        contacts,
        ..Default::default()
    }])
    .unwrap();
    let id = m
        .label_object(
            &Point3::new(0.58, 0.21, 0.04),
            ObjectLabel {
                class: "cracker_box".into(),
                confidence: 0.95,
                is_target: false,
            },
        )
        .unwrap();
    let b = m.object_bounds(id).unwrap();
    assert_eq!(b.max_m.z, 0.083);
    // Columns from x 0.58 .. 0.64 and y 0.19 .. 0.23 in whole voxels.
    assert!(
        (b.min_m.x - 0.56).abs() < 1e-9 && (b.max_m.x - 0.66).abs() < 1e-9,
        "{b:?}"
    );
    let regions = m.collision_regions();
    assert_eq!(regions.len(), 1);
    let r = regions[0];
    assert!((r.max_m.z - (0.083 + 0.02)).abs() < 1e-12);
    assert!((r.min_m.x - (b.min_m.x - 0.02)).abs() < 1e-12);
    assert_eq!(r.min_m.z, 0.0);
    // The grasp's own margin: the bounds themselves at 0, never shrunk.
    for (margin, grown) in [(0.0, 0.0), (0.01, 0.01), (-0.05, 0.0)] {
        let g = m.collision_regions_with_margin(margin)[0];
        assert!((g.min_m.x - (b.min_m.x - grown)).abs() < 1e-12, "{margin}");
        assert!((g.max_m.y - (b.max_m.y + grown)).abs() < 1e-12, "{margin}");
        assert!((g.max_m.z - (b.max_m.z + grown)).abs() < 1e-12, "{margin}");
        assert_eq!(g.min_m.z, 0.0);
    }
    // A target is labelled but is no collision region.
    let t = box_contacts([0.41, -0.21], [0.02, 0.02], 0.05);
    m.integrate(&[TactileFrame {
        contacts: t,
        ..Default::default()
    }])
    .unwrap();
    m.label_object(
        &Point3::new(0.39, -0.21, 0.02),
        ObjectLabel {
            class: "tomato_soup_can".into(),
            confidence: 0.92,
            is_target: true,
        },
    )
    .unwrap();
    assert_eq!(m.objects().len(), 2);
    assert_eq!(m.collision_regions().len(), 1);
}

#[test]
fn labelling_where_there_is_no_contact_is_an_error() {
    let mut m = map();
    let e = m
        .label_object(
            &Point3::new(0.5, 0.0, 0.05),
            ObjectLabel {
                class: "x".into(),
                confidence: 0.5,
                is_target: false,
            },
        )
        .unwrap_err();
    assert!(matches!(e, PlanningError::NoContactAt { .. }), "{e}");
}

#[test]
fn clearing_an_object_after_a_push_drops_its_label() {
    let mut m = map();
    m.integrate(&[TactileFrame {
        contacts: box_contacts([0.61, 0.21], [0.03, 0.02], 0.06),
        ..Default::default()
    }])
    .unwrap();
    let id = m
        .label_object(
            &Point3::new(0.58, 0.21, 0.04),
            ObjectLabel {
                class: "box".into(),
                confidence: 0.95,
                is_target: false,
            },
        )
        .unwrap();
    let n = m.clear_object(id).unwrap();
    assert_eq!(n, 48, "every contact voxel of the box");
    assert_eq!(m.state_counts()[2], 0);
    assert!(m.objects().is_empty());
    assert!(m.collision_regions().is_empty());
    assert!(matches!(
        m.object_bounds(id),
        Err(PlanningError::UnknownObject { .. })
    ));
}

#[test]
fn coverage_is_per_arm_region() {
    let mut m = map();
    assert_eq!(m.coverage(Arm::Left).fraction(), 0.0);
    // Sweep a tall hand over every column of the left region.
    let q = UnitQuaternion::identity();
    let r = m.arm_region(Arm::Left);
    let mut y = r.min_xy_m[1] + 0.045;
    while y < r.max_xy_m[1] + 0.045 {
        let yy = y.min(r.max_xy_m[1] - 0.045);
        m.integrate(&[sweep_frame(
            &Point3::new(r.min_xy_m[0] + 0.02, yy, 0.085),
            &Point3::new(r.max_xy_m[0] - 0.02, yy, 0.085),
            &q,
        )])
        .unwrap();
        y += 0.08;
    }
    assert_eq!(m.coverage(Arm::Left).fraction(), 1.0);
    assert_eq!(m.coverage(Arm::Right).explored, 0);
    let l = m.arm_region(Arm::Left);
    let rr = m.arm_region(Arm::Right);
    assert_eq!(
        rr.iy_end, l.iy_begin,
        "regions tile the map without overlap"
    );
}

#[test]
fn export_lists_observed_voxels_and_svg_draws_every_column() {
    let mut m = map();
    let q = UnitQuaternion::identity();
    let p = Point3::new(0.5, 0.0, 0.09);
    m.integrate(&[sweep_frame(&p, &p, &q)]).unwrap();
    m.integrate(&[TactileFrame {
        contacts: box_contacts([0.61, 0.21], [0.03, 0.02], 0.06),
        ..Default::default()
    }])
    .unwrap();
    m.label_object(
        &Point3::new(0.58, 0.21, 0.04),
        ObjectLabel {
            class: "box".into(),
            confidence: 0.95,
            is_target: false,
        },
    )
    .unwrap();
    let [_, free, contact] = m.state_counts();
    let snap = m.snapshot();
    assert_eq!(snap.voxels.len(), free + contact);
    assert_eq!(snap.objects.len(), 1);
    assert_eq!(snap.collision_regions.len(), 1);
    let json = serde_json::to_string(&snap).unwrap();
    let back: handsight_planning::MapSnapshot = serde_json::from_str(&json).unwrap();
    let key = |m: &handsight_planning::MapSnapshot| {
        m.voxels
            .iter()
            .map(|v| (v.index, v.state))
            .collect::<Vec<_>>()
    };
    assert!(
        key(&back) == key(&snap),
        "voxel indices and states survive JSON"
    );
    assert!(back.objects[0].class == "box" && back.coverage_left == snap.coverage_left);
    let svg = m.to_svg(8);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let [nx, ny, _] = m.grid().dims();
    // One rect per column, one per collision region.
    assert_eq!(svg.matches("<rect").count(), nx * ny + 1);
    assert!(svg.contains("stroke-dasharray"));
    // Contact columns are drawn red (rgb(220, g, g)), fully free ones pale green.
    let contact_columns = (0..nx)
        .flat_map(|ix| (0..ny).map(move |iy| (ix, iy)))
        .filter(|&(ix, iy)| m.column_max_contact_z_m(ix, iy).is_some())
        .count();
    assert!(contact_columns > 0);
    assert_eq!(svg.matches("fill=\"rgb(220,").count(), contact_columns);
    assert_eq!(
        svg.matches("rgb(232,246,232)").count(),
        4 * 2,
        "the hand's 2 x 4 free columns"
    );
}
