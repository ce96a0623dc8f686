//! Contact detection, the contact normal of eq. 3 and the object centre.
//!
//! A cell is in contact when its total force exceeds `force_threshold_n` or
//! its raw proximity exceeds `proximity_threshold` (cells whose data did not
//! arrive never are). A pressed cell's contact point is its centre on the
//! skin (the object presses it there; its proximity ray can miss an edge or
//! a curved side and read nothing, which the tactile point cloud displaces
//! to `max_distance_m`, 3 cm out in the air). A cell in contact by
//! proximity alone has its point in the tactile point cloud (the cell
//! centre displaced by `rho` along the normal, in the world: a few mm).
//! An object is encountered when more than `encounter_cells` cells are in
//! contact. Cells whose contact point lies below `min_contact_height_m` feel
//! the table, not an object, and are left out.

use handsight_robot::{HandObservation, CELLS_PER_HAND};
use nalgebra::{Point3, Unit, Vector3};

use crate::tactile_point_cloud::{hand_points, point_position_m};
use crate::{ContactConfig, PerceptionError, RepresentationConfig};

/// One hand's contacts in one frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ContactSet {
    /// Indices of the cells in contact, in layout order.
    pub cells: Vec<usize>,
    /// Their contact points, m, world frame.
    pub points_m: Vec<Vector3<f64>>,
}

impl ContactSet {
    /// Whether this frame counts as "an object is encountered".
    pub fn object_encountered(&self, config: &ContactConfig) -> bool {
        self.cells.len() > config.encounter_cells
    }

    /// The mean contact point, m; `None` without contacts.
    pub fn mean_point_m(&self) -> Option<Vector3<f64>> {
        if self.points_m.is_empty() {
            return None;
        }
        Some(self.points_m.iter().sum::<Vector3<f64>>() / self.points_m.len() as f64)
    }
}

/// The contacts of one hand.
pub fn detect_contacts(
    hand: &HandObservation,
    contact: &ContactConfig,
    representation: &RepresentationConfig,
) -> Result<ContactSet, PerceptionError> {
    let points = hand_points(hand, representation)?;
    let world_from_hand = hand.pose.to_isometry();
    let mut set = ContactSet::default();
    for (k, cell) in hand.skin.cells.iter().enumerate().take(CELLS_PER_HAND) {
        let pressed = cell.total_force_n() > contact.force_threshold_n;
        let touching = cell.valid && (pressed || cell.proximity_raw > contact.proximity_threshold);
        if touching {
            let point = if pressed {
                (world_from_hand * Point3::from(cell.pose_in_hand.translation.vector)).coords
            } else {
                point_position_m(&points, k)
            };
            if point.z >= contact.min_contact_height_m {
                set.cells.push(k);
                set.points_m.push(point);
            }
        }
    }
    Ok(set)
}

/// Eq. 3: the unit vector from the mean contact point to the hand,
/// `n = (p_hand - mean(p_contact)) / ||.||`. `None` without contacts or when
/// the mean contact point is within 1e-9 m of the hand (no direction).
pub fn contact_normal(
    hand_position_m: &Vector3<f64>,
    contacts: &ContactSet,
) -> Option<Unit<Vector3<f64>>> {
    let mean = contacts.mean_point_m()?;
    Unit::try_new(hand_position_m - mean, 1e-9)
}

/// The object centre estimated from every contact point seen so far (their
/// mean), accumulated over frames and pushes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjectCentreEstimator {
    sum_m: Vector3<f64>,
    count: usize,
}

impl ObjectCentreEstimator {
    /// An estimator that has seen nothing.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a frame's contact points.
    pub fn add(&mut self, contacts: &ContactSet) {
        for p in &contacts.points_m {
            self.sum_m += p;
            self.count += 1;
        }
    }

    /// How many contact points went in.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The estimated centre, m, world frame; `None` before any contact.
    pub fn centre_m(&self) -> Option<Vector3<f64>> {
        (self.count > 0).then(|| self.sum_m / self.count as f64)
    }
}
