//! The representations of eq. 3-10 against frames computed by hand.

use handsight_perception::{
    contact_normal, detect_contacts, frame_features, skin_wrenches, tactile_point_cloud,
    ContactConfig, ObjectCentreEstimator, PerceptionError, RepresentationConfig, CELLS,
};
use handsight_robot::{EePose, HandObservation, PerHand, SkinLayout};
use nalgebra::{UnitQuaternion, Vector3};

const EPS: f64 = 1e-12;

/// The hand at (1, 2, 3) m, turned 90 degrees about world z: hand x is
/// world y, hand y is world -x.
fn hand() -> HandObservation {
    let pose = EePose::new(
        Vector3::new(1.0, 2.0, 3.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
    );
    HandObservation::idle(pose, &SkinLayout::tomm_hand())
}

/// Hand frame to world for the pose of [`hand`], by hand: (x, y, z) -> (1 - y, 2 + x, 3 + z).
fn to_world(x: f64, y: f64, z: f64) -> [f64; 3] {
    [1.0 - y, 2.0 + x, 3.0 + z]
}

fn close(a: &[f64], b: &[f64], what: &str) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() < 1e-9, "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn point_cloud_of_a_hand_computed_frame() {
    let config = RepresentationConfig::default();
    let mut h = hand();
    // Cell 0: first palm cell, centre (x0, -0.015 sqrt 3, 0.015), normal +z
    // (x0 from the layout: its row offset is the robot crate's choice).
    let y0 = -0.015 * 3f64.sqrt();
    let c0 = h.skin.cells[0].pose_in_hand.translation.vector;
    let x0 = c0.x;
    close(&[c0.y, c0.z], &[y0, 0.015], "layout cell 0");
    close(
        h.skin.cells[0].normal_in_hand().as_slice(),
        &[0.0, 0.0, 1.0],
        "cell 0 normal",
    );
    close(
        h.skin.cells[32].pose_in_hand.translation.vector.as_slice(),
        &[0.06, -0.03, 0.0],
        "cell 32",
    );
    close(
        h.skin.cells[32].normal_in_hand().as_slice(),
        &[1.0, 0.0, 0.0],
        "cell 32 normal",
    );
    h.skin.cells[0].distance_m = Some(0.01);
    h.skin.cells[0].proximity_raw = 0.7;
    h.skin.cells[0].forces_n = [1.0, 1.0, 0.5];
    // Cell 1: a distance beyond range is clipped to d_max.
    h.skin.cells[1].distance_m = Some(0.05);
    h.skin.cells[1].forces_n = [20.0, 0.0, 0.0];
    // Cell 32: first fingertip cell, centre (0.06, -0.03, 0), normal +x; nothing detected.
    // Cell 33: a dropout.
    h.skin.cells[33].valid = false;
    h.skin.cells[33].distance_m = Some(0.001);
    h.skin.cells[33].proximity_raw = 0.9;
    let cloud = tactile_point_cloud(PerHand::new(Some(&h), None), &config).unwrap();
    let p = &cloud.points;
    let mut expected = to_world(x0, y0, 0.025).to_vec();
    expected.extend([0.7, 1.0 - 0.01 / 0.03, 2.5 / 5.0]);
    close(&p[0], &expected, "point 0");
    let c1 = h.skin.cells[1].pose_in_hand.translation.vector;
    let mut expected = to_world(c1.x, c1.y, 0.045).to_vec();
    expected.extend([0.0, 0.0, 1.0]);
    close(&p[1], &expected, "point 1 (clipped rho, force saturates)");
    let mut expected = to_world(0.09, -0.03, 0.0).to_vec();
    expected.extend([0.0, 0.0, 0.0]);
    close(&p[32], &expected, "point 32 (no detection: rho = d_max)");
    let c33 = h.skin.cells[33].pose_in_hand.translation.vector;
    let mut expected = to_world(c33.x + 0.03, c33.y, c33.z).to_vec();
    expected.extend([0.0, 0.0, 0.0]);
    close(&p[33], &expected, "point 33 (invalid cell)");
    // The hand mask: left active, right masked out and zero.
    assert!(cloud.mask[..44].iter().all(|&m| m));
    assert!(cloud.mask[44..].iter().all(|&m| !m));
    assert!(p[44..].iter().all(|q| q.iter().all(|&v| v == 0.0)));
    let both = tactile_point_cloud(PerHand::new(Some(&h), Some(&h)), &config).unwrap();
    assert!(both.mask.iter().all(|&m| m));
    close(&both.points[44], &both.points[0], "right copy");
    assert!(tactile_point_cloud(PerHand::new(None, None), &config).is_err());
}

#[test]
fn virtual_wrenches_of_a_hand_computed_frame() {
    let config = RepresentationConfig {
        force_gain: 2.0,
        proximity_gain_n: 3.0,
        ..RepresentationConfig::default()
    };
    let mut h = hand();
    h.skin.cells[0].forces_n = [1.0, 1.0, 1.0];
    h.skin.cells[32].proximity_raw = 0.5;
    let w = skin_wrenches(&h, &config).unwrap();
    let c0 = h.skin.cells[0].pose_in_hand.translation.vector;
    let (x0, y0, z0) = (c0.x, c0.y, c0.z);
    assert!((z0 - 0.015).abs() < EPS);
    // Force: f = (0, 0, 2 * 3) at (x0, y0, z0): tau = t x f = (6 y0, -6 x0, 0).
    close(w.force.force.as_slice(), &[0.0, 0.0, 6.0], "force F");
    close(
        w.force.torque.as_slice(),
        &[6.0 * y0, -6.0 * x0, 0.0],
        "force tau",
    );
    // Proximity: f = (3 * 0.5, 0, 0) at (0.06, -0.03, 0): tau = (0, 0, 0.045).
    close(w.proximity.force.as_slice(), &[1.5, 0.0, 0.0], "prox F");
    close(
        w.proximity.torque.as_slice(),
        &[0.0, 0.0, 0.045],
        "prox tau",
    );
    let a = w.to_array();
    assert!((a[2] - 6.0).abs() < EPS && (a[6] - 1.5).abs() < EPS);
    // A dropped cell adds nothing.
    h.skin.cells[0].valid = false;
    let w = skin_wrenches(&h, &config).unwrap();
    assert!(w.force.force.norm() < EPS);
}

#[test]
fn contacts_normal_and_object_centre() {
    let representation = RepresentationConfig::default();
    let contact = ContactConfig::default();
    let mut h = hand();
    let y0 = -0.015 * 3f64.sqrt();
    // Four palm cells pressed (cells 0..4: one row at y0, 2 cm apart).
    for k in 0..4 {
        h.skin.cells[k].forces_n = [0.2, 0.0, 0.0];
        h.skin.cells[k].distance_m = Some(0.0);
    }
    // A cell just below both thresholds is not in contact.
    h.skin.cells[10].forces_n = [0.1, 0.0, 0.0];
    h.skin.cells[10].proximity_raw = 0.6;
    // A cell over the proximity threshold is.
    h.skin.cells[32].proximity_raw = 0.61;
    h.skin.cells[32].distance_m = Some(0.01);
    let set = detect_contacts(&h, &contact, &representation).unwrap();
    assert_eq!(set.cells, vec![0, 1, 2, 3, 32]);
    assert!(set.object_encountered(&contact), "5 > 1 cells");
    // A pressed cell whose proximity ray sees nothing (an edge or a curved
    // side pressing it) touches the object on the skin, not 3 cm out
    // where its tactile point cloud point lies.
    let mut edge = h.clone();
    edge.skin.cells[0].distance_m = None;
    let on_skin = detect_contacts(&edge, &contact, &representation).unwrap();
    let c0 = edge.skin.cells[0].pose_in_hand.translation.vector;
    close(
        on_skin.points_m[0].as_slice(),
        &to_world(c0.x, c0.y, c0.z),
        "pressed cell on the skin",
    );
    let cloud = handsight_perception::hand_points(&edge, &representation).unwrap();
    let out = c0 + edge.skin.cells[0].normal_in_hand() * representation.max_distance_m;
    close(
        &cloud[0][..3],
        &to_world(out.x, out.y, out.z),
        "its cloud point",
    );

    // The same hand at the table: contact points below min_contact_height_m
    // (1 cm) are the table and are left out. Hand z is world z here, and no
    // point is more than 4.5 cm above the hand origin.
    let mut low = h.clone();
    low.pose.position_m.z = -0.05;
    let on_table = detect_contacts(&low, &contact, &representation).unwrap();
    assert!(on_table.cells.is_empty(), "{:?}", on_table.cells);
    let mut keep_low = contact.clone();
    keep_low.min_contact_height_m = -1.0;
    let all = detect_contacts(&low, &keep_low, &representation).unwrap();
    assert_eq!(all.cells, vec![0, 1, 2, 3, 32]);
    let mut bad = contact.clone();
    bad.min_contact_height_m = f64::NAN;
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("contact.min_contact_height_m"), "{e}");
    let mut fewer = set.clone();
    fewer.cells.truncate(2);
    assert!(fewer.object_encountered(&contact), "2 > 1 cells");
    fewer.cells.truncate(1);
    assert!(
        !fewer.object_encountered(&contact),
        "1 cell is not more than 1"
    );
    // Mean contact point by hand, in the hand frame then the world.
    let x0 = h.skin.cells[0].pose_in_hand.translation.vector.x;
    let xs = [x0, x0 + 0.02, x0 + 0.04, x0 + 0.06];
    for (k, x) in xs.iter().enumerate() {
        let c = h.skin.cells[k].pose_in_hand.translation.vector;
        close(c.as_slice(), &[*x, y0, 0.015], "palm row 0");
    }
    let mean_hand = [
        (xs.iter().sum::<f64>() + 0.07) / 5.0,
        (4.0 * y0 - 0.03) / 5.0,
        (4.0 * 0.015) / 5.0,
    ];
    let mean_world = to_world(mean_hand[0], mean_hand[1], mean_hand[2]);
    close(
        set.mean_point_m().unwrap().as_slice(),
        &mean_world,
        "mean contact",
    );
    let hand_pos = Vector3::new(1.0, 2.0, 3.0);
    let n = contact_normal(&hand_pos, &set).unwrap();
    let d = hand_pos - Vector3::from(mean_world);
    close(n.as_slice(), (d / d.norm()).as_slice(), "eq. 3 normal");
    assert!(contact_normal(&hand_pos, &Default::default()).is_none());
    // The centre accumulates over frames.
    let mut centre = ObjectCentreEstimator::new();
    assert!(centre.centre_m().is_none());
    centre.add(&set);
    let mut h2 = hand();
    h2.pose.position_m += Vector3::new(0.1, 0.0, 0.0);
    h2.skin.cells[0].forces_n = [1.0, 0.0, 0.0];
    h2.skin.cells[0].distance_m = Some(0.0);
    let set2 = detect_contacts(&h2, &contact, &representation).unwrap();
    centre.add(&set2);
    assert_eq!(centre.count(), 6);
    let sum: Vector3<f64> = set.points_m.iter().chain(&set2.points_m).sum();
    close(
        centre.centre_m().unwrap().as_slice(),
        (sum / 6.0).as_slice(),
        "centre",
    );
}

#[test]
fn frame_features_layout_and_bad_frames() {
    // World-frame points first; hand-relative ones (the default) are
    // checked against them below.
    let config = RepresentationConfig {
        points_relative_to_hand: false,
        ..RepresentationConfig::default()
    };
    let mut left = hand();
    left.skin.cells[5].proximity_raw = 0.4;
    left.skin.cells[5].forces_n = [0.5, 0.5, 0.0];
    left.skin.cells[5].distance_m = Some(0.02);
    left.wrist_wrench.force.z = -4.0;
    let right = HandObservation::idle(EePose::identity(), &SkinLayout::tomm_hand());
    let (f, mask) = frame_features(PerHand::new(Some(&left), Some(&right)), &config).unwrap();
    assert_eq!(mask, [true; CELLS]);
    assert_eq!(f.raw_skin[5], 0.4);
    assert_eq!(f.raw_skin[CELLS + 5], 1.0);
    assert!((f.raw_skin[2 * CELLS + 5] - 0.02).abs() < 1e-7);
    assert!(
        (f.raw_skin[2 * CELLS + 44] - 0.03).abs() < 1e-7,
        "right hand, nothing detected"
    );
    assert_eq!(
        &f.pose[..3],
        &[1.0, 2.0, 3.0],
        "the primary (left) hand's pose"
    );
    assert_eq!(f.wrist_wrench[2], -4.0);
    let relative = RepresentationConfig {
        points_relative_to_hand: true,
        ..config.clone()
    };
    let (g, _) = frame_features(PerHand::new(Some(&left), Some(&right)), &relative).unwrap();
    for k in [0, 5, 43, 44, 87] {
        for c in 0..3 {
            let expected = f.point_cloud[k][c] - f.pose[c];
            assert!(
                (g.point_cloud[k][c] - expected).abs() < 1e-6,
                "point {k}[{c}]"
            );
        }
        assert_eq!(
            g.point_cloud[k][3..],
            f.point_cloud[k][3..],
            "colours unchanged"
        );
    }
    let (f, mask) = frame_features(PerHand::new(None, Some(&right)), &config).unwrap();
    assert!(!mask[0] && mask[44]);
    assert_eq!(f.pose[6], 1.0);
    assert_eq!(f.raw_skin[2 * CELLS], 0.0, "inactive hand: zeros");
    // Bad frames are errors naming the field.
    let mut bad = left.clone();
    bad.skin.cells[7].forces_n[1] = f64::NAN;
    let e = frame_features(PerHand::new(Some(&bad), None), &config).unwrap_err();
    assert!(
        matches!(e, PerceptionError::BadInput { .. })
            && e.to_string().contains("cells[7].forces_n[1]"),
        "{e}"
    );
    let mut short = left.clone();
    short.skin.cells.pop();
    assert!(frame_features(PerHand::new(Some(&short), None), &config).is_err());
}
