//! Per-cycle perception for the runtime: each hand's contacts (table
//! touches left out) and the tactile frames the voxel map integrates.

use handsight_perception::{detect_contacts, ContactSet, PerceptionConfig};
use handsight_planning::{HandSweep, ProximityRay, TactileFrame};
use handsight_robot::HandObservation;
use nalgebra::{Isometry3, Point3};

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
