//! Per-cycle perception for the runtime: each hand's contacts (table
//! touches left out) and the tactile frames the voxel map integrates.

use handsight_perception::{detect_contacts, ContactSet, PerceptionConfig};
use handsight_planning::{HandSweep, ProximityRay, TactileFrame};
use handsight_robot::HandObservation;
use nalgebra::{Isometry3, Point3, Vector3};

use super::MissionError;
use crate::skills::planner_pose;

/// Contacts of `hand`, without points within `table_band_m` of the table
/// (the fingertips' proximity sees the table while sweeping low).
pub fn hand_contacts(
    hand: &HandObservation,
    perception: &PerceptionConfig,
    table_z_m: f64,
    table_band_m: f64,
) -> Result<ContactSet, MissionError> {
    let raw = detect_contacts(hand, &perception.contact, &perception.representation)?;
    let mut out = ContactSet::default();
    for (cell, p) in raw.cells.iter().zip(&raw.points_m) {
        if p.z > table_z_m + table_band_m {
            out.cells.push(*cell);
            out.points_m.push(*p);
        }
    }
    Ok(out)
}

/// The surfaces `hand`'s cells see at raw proximity above `near_raw`
/// (force left out), without points within `table_band_m` of the table:
/// what the sweep's near-surface rule watches.
pub fn hand_near_surfaces(
    hand: &HandObservation,
    perception: &PerceptionConfig,
    near_raw: f64,
    table_z_m: f64,
    table_band_m: f64,
) -> Result<ContactSet, MissionError> {
    let mut near = perception.clone();
    near.contact.proximity_threshold = near_raw;
    near.contact.force_threshold_n = f64::INFINITY;
    hand_contacts(hand, &near, table_z_m, table_band_m)
}

/// `contacts` without the points that lie on the `other` hand (inside its
/// box, planner half extents `half_extents_m` grown by `margin_m`): the
/// skin sees the other hand when the two come close (where the arms'
/// regions meet, or both at one object), and a moving hand is not an
/// object to mark, meet or push (the runtime applies this while the other
/// hand moves; a parked hand is met as a fixed obstacle).
pub fn without_other_hand(
    contacts: ContactSet,
    other: &HandObservation,
    half_extents_m: [f64; 3],
    margin_m: f64,
) -> ContactSet {
    let mut out = ContactSet::default();
    for (cell, p) in contacts.cells.iter().zip(&contacts.points_m) {
        if !on_hand(&Point3::from(*p), other, half_extents_m, margin_m) {
            out.cells.push(*cell);
            out.points_m.push(*p);
        }
    }
    out
}

/// Whether world point `p` lies on `hand` or the arm above it: within its
/// box (the planner's `half_extents_m`: x palm normal, y width, z up)
/// grown by `margin_m`, or anywhere over that box's footprint above it
/// (the wrist and the arm: seen, two hands rising side by side at 0.3 m
/// took each other's wrists for an object, whose contact then had its
/// grasp planned 0.29 m over the table).
pub fn on_hand(
    p: &Point3<f64>,
    hand: &HandObservation,
    half_extents_m: [f64; 3],
    margin_m: f64,
) -> bool {
    let local = hand.pose.to_isometry().inverse_transform_point(p);
    // Robot hand frame: x along the fingers (the planner's z; the fingers
    // point down, the arm is toward -x), y across the palm, z out of the
    // palm (the planner's x).
    let half = [
        half_extents_m[2] + margin_m,
        half_extents_m[1] + margin_m,
        half_extents_m[0] + margin_m,
    ];
    local[0] <= half[0] && (1..3).all(|a| local[a].abs() <= half[a])
}

/// Into the object `contacts` touch, from `hand`'s skin: the mean outward
/// normal of the contacting cells (world frame), projected onto the table
/// plane and made unit. `None` without contacts, or when their mean
/// normal's horizontal part is under `min_horizontal` (the object lies
/// under or over the hand).
pub fn contact_surface_normal(
    hand: &HandObservation,
    contacts: &ContactSet,
    min_horizontal: f64,
) -> Option<Vector3<f64>> {
    let rotation = hand.pose.to_isometry().rotation;
    let normals: Vec<Vector3<f64>> = contacts
        .cells
        .iter()
        .filter_map(|&k| hand.skin.cells.get(k))
        .map(|cell| rotation * cell.normal_in_hand())
        .collect();
    if normals.is_empty() {
        return None;
    }
    let mean = normals.iter().sum::<Vector3<f64>>() / normals.len() as f64;
    let flat = Vector3::new(mean.x, mean.y, 0.0);
    let length = flat.norm();
    (length >= min_horizontal && length > 0.0).then(|| flat / length)
}

/// The map's view of one hand this cycle: its contacts, one proximity ray
/// per working cell, and the hand's motion since `previous` (planner
/// frame, for the hand box sweep).
pub fn tactile_frame(
    hand: &HandObservation,
    contacts: &ContactSet,
    previous: Option<&Isometry3<f64>>,
) -> TactileFrame {
    let pose = hand.pose.to_isometry();
    let rays = hand
        .skin
        .cells
        .iter()
        .filter(|c| c.valid)
        .map(|c| {
            let cell = pose * c.pose_in_hand;
            ProximityRay {
                origin: Point3::from(cell.translation.vector),
                direction: pose.rotation * c.normal_in_hand(),
                hit_distance_m: c.distance_m,
            }
        })
        .collect();
    let now = planner_pose(&pose);
    TactileFrame {
        contacts: contacts.points_m.iter().map(|p| Point3::from(*p)).collect(),
        rays,
        sweep: Some(HandSweep {
            from: previous.copied().unwrap_or(now),
            to: now,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_robot::EePose;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn points_on_the_other_hand_are_not_contacts() {
        // The other hand at (0.3, 0, 0.1), fingers down (robot x = -z), palm
        // facing +x: its box is 4 cm thick along x, 9 cm wide along y and
        // 16 cm tall, grown by 2 cm.
        let other = HandObservation {
            pose: EePose {
                position_m: Vector3::new(0.3, 0.0, 0.1),
                orientation: UnitQuaternion::from_axis_angle(
                    &Vector3::y_axis(),
                    std::f64::consts::FRAC_PI_2,
                ),
            },
            ..HandObservation::default()
        };
        let contacts = ContactSet {
            cells: vec![1, 2, 3, 4, 5, 6],
            points_m: vec![
                Vector3::new(0.335, 0.02, 0.15), // on its palm side, within 2 cm
                Vector3::new(0.3, 0.06, 0.03),   // by its fingertips, at its side
                Vector3::new(0.38, 0.0, 0.1),    // 8 cm in front of the palm
                Vector3::new(0.31, 0.03, 0.45),  // its arm, 27 cm over its top
                Vector3::new(0.3, 0.0, -0.005),  // under its fingertips, past 2 cm
                Vector3::new(0.36, 0.0, 0.4),    // over the table, in front of its arm
            ],
        };
        let kept = without_other_hand(contacts, &other, [0.02, 0.045, 0.08], 0.02);
        assert_eq!(kept.cells, vec![3, 5, 6]);
    }

    #[test]
    fn near_surfaces_are_the_cells_seeing_a_surface_above_the_near_threshold() {
        use handsight_robot::{SkinFrame, SkinLayout};
        let mut hand = HandObservation {
            pose: EePose {
                position_m: Vector3::new(0.3, 0.0, 0.1),
                orientation: UnitQuaternion::from_axis_angle(
                    &Vector3::y_axis(),
                    std::f64::consts::FRAC_PI_2,
                ),
            },
            skin: SkinFrame::idle(&SkinLayout::tomm_hand()),
            ..HandObservation::default()
        };
        for c in hand.skin.cells.iter_mut() {
            c.valid = true;
        }
        let mut sees = |k: usize, raw: f64, d: f64| {
            let c = &mut hand.skin.cells[k];
            c.proximity_raw = raw;
            c.distance_m = Some(d);
        };
        sees(5, 0.7, 0.004); // palm cell, touching (raw 0.7 > 0.6)
        sees(28, 0.35, 0.0105); // back cell, 1 cm off the object
        sees(29, 0.25, 0.014); // back cell, below 0.3
        sees(33, 0.08, 0.025); // fingertip, the table 2.5 cm below
        hand.skin.cells[10].forces_n = [0.2; 3]; // pressed, sees nothing
        let perception = PerceptionConfig::default();
        let touching = hand_contacts(&hand, &perception, 0.0, 0.012).unwrap();
        assert_eq!(touching.cells, vec![5, 10]);
        let near = hand_near_surfaces(&hand, &perception, 0.3, 0.0, 0.012).unwrap();
        assert_eq!(near.cells, vec![5, 28]);
        // Each point lies along its cell's normal at the distance seen.
        let pose = hand.pose.to_isometry();
        let cell = pose * hand.skin.cells[28].pose_in_hand;
        let expected = cell.translation.vector + cell.rotation * Vector3::z() * 0.0105;
        assert!((near.points_m[1] - expected).norm() < 1e-9);
    }

    #[test]
    fn the_surface_normal_is_the_touching_cells_outward_normal_in_the_table_plane() {
        use handsight_robot::{SkinFrame, SkinLayout};
        // Fingers down, palm facing +x, then turned 30 degrees about z: the
        // palm faces (cos 30, sin 30, 0).
        let yaw = 30f64.to_radians();
        let hand = HandObservation {
            pose: EePose {
                position_m: Vector3::new(0.3, 0.0, 0.1),
                orientation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
                    * UnitQuaternion::from_axis_angle(
                        &Vector3::y_axis(),
                        std::f64::consts::FRAC_PI_2,
                    ),
            },
            skin: SkinFrame::idle(&SkinLayout::tomm_hand()),
            ..HandObservation::default()
        };
        let set = |cells: Vec<usize>| ContactSet {
            points_m: vec![Vector3::zeros(); cells.len()],
            cells,
        };
        let palm = contact_surface_normal(&hand, &set(vec![4, 5]), 0.2).unwrap();
        assert!(
            (palm - Vector3::new(yaw.cos(), yaw.sin(), 0.0)).norm() < 1e-9,
            "{palm}"
        );
        // A palm cell and a back cell: no side to speak of.
        assert_eq!(contact_surface_normal(&hand, &set(vec![5, 28]), 0.2), None);
        assert_eq!(contact_surface_normal(&hand, &set(vec![]), 0.2), None);
    }
}
