//! What the sweep asks about an object its hand may push where no cell
//! touches it: surfaces seen near and unmarked (the near-surface rule),
//! one that rides ahead of the hand (`mission::riding`), and drag on the
//! wrist (`mission::drag`); and which points count as marked.

use handsight_planning::CollisionRegion;
use handsight_robot::{Hand, HandObservation, Observation};
use nalgebra::{Point3, Vector3};

use super::perceive::{hand_near_surfaces, on_hand};
use super::sweep::wrist_force_world_n;
use super::{MissionError, MissionSpec, MissionWorld};

/// Which points a sweeping hand's cells see may be an object to meet:
/// above the table's band (`runtime.table_contact_band_m`), not marked
/// ([`counts_as_marked`]) and not on the other hand (its box grown by
/// `runtime.other_hand_margin_m`).
struct ObjectPoints<'a> {
    table_top_m: f64,
    bounds: [[f64; 2]; 2],
    regions: &'a [CollisionRegion],
    other: &'a HandObservation,
    other_half_m: [f64; 3],
    other_margin_m: f64,
}

impl<'a> ObjectPoints<'a> {
    /// For `hand`, from the world's table height and map bounds, its
    /// `observation` and `spec` (taken apart, so that the caller may
    /// borrow the world's other fields meanwhile).
    fn new(
        (table_z_m, bounds): (f64, [[f64; 2]; 2]),
        observation: &'a Observation,
        spec: &MissionSpec,
        hand: Hand,
        regions: &'a [CollisionRegion],
    ) -> Self {
        Self {
            table_top_m: table_z_m + spec.runtime.table_contact_band_m,
            bounds,
            regions,
            other: &observation.hands[hand.other()],
            other_half_m: spec.planning.hand.half_extents_m,
            other_margin_m: spec.runtime.other_hand_margin_m,
        }
    }

    fn admits(&self, p: &Point3<f64>) -> bool {
        p.z > self.table_top_m
            && !counts_as_marked(p, self.bounds, self.regions)
            && !on_hand(p, self.other, self.other_half_m, self.other_margin_m)
    }
}

/// The points `hand`'s cells see at raw proximity above
/// `runtime.near_proximity_raw` that may be an object ([`ObjectPoints`]).
pub(super) fn near_unmarked(
    w: &MissionWorld,
    hand: Hand,
    regions: &[CollisionRegion],
) -> Result<Vec<Point3<f64>>, MissionError> {
    let rt = &w.spec.runtime;
    if rt.near_proximity_raw >= 1.0 {
        return Ok(Vec::new());
    }
    let seen = hand_near_surfaces(
        &w.observation.hands[hand],
        &w.spec.perception,
        rt.near_proximity_raw,
        w.table_z_m(),
        rt.table_contact_band_m,
    )?;
    let points = ObjectPoints::new(
        (w.table_z_m(), w.map_bounds_xy_m()),
        &w.observation,
        &w.spec,
        hand,
        regions,
    );
    Ok(seen
        .points_m
        .iter()
        .map(|p| Point3::from(*p))
        .filter(|p| points.admits(p))
        .collect())
}

/// The points `hand`'s riding watch reports this frame (see
/// `mission::riding`): seen ahead at an unchanged distance while the hand
/// advanced, where they may be an object ([`ObjectPoints`]).
pub(super) fn riding_unmarked(
    w: &mut MissionWorld,
    hand: Hand,
    regions: &[CollisionRegion],
) -> Vec<Point3<f64>> {
    let table_and_bounds = (w.table_z_m(), w.map_bounds_xy_m());
    let MissionWorld {
        riding,
        observation,
        spec,
        ..
    } = w;
    let points = ObjectPoints::new(table_and_bounds, observation, spec, hand, regions);
    riding[hand].update(
        &observation.hands[hand],
        observation.time_s,
        &spec.runtime.riding(),
        |p| points.admits(p),
    )
}

/// Where `hand` steps when its drag watch (see `mission::drag`) finds it
/// pushing something no cell sees (`watch`: no skin contact and not
/// blocked): towards the drag's side by `runtime.drag_step_m` and 2 cm on,
/// as a unit direction (world) and a distance, m. A drag within 2 cm of
/// the hand's middle (the cells there would see it) is left alone.
pub(super) fn drag_step(
    w: &mut MissionWorld,
    hand: Hand,
    watch: bool,
) -> Option<(Vector3<f64>, f64)> {
    if !watch {
        w.drag[hand].reset();
        return None;
    }
    let h = &w.observation.hands[hand];
    let force = wrist_force_world_n(w, hand);
    let torque = h.pose.to_isometry().rotation * h.wrist_wrench.torque;
    let now = w.observation.time_s;
    let rt = &w.spec.runtime;
    let drag = w.drag[hand].update(h, force, torque, now, &rt.drag())?;
    if drag.offset_m.abs() < DRAG_CENTRE_M {
        return None;
    }
    let step = drag.across * (rt.drag_step_m * drag.offset_m.signum()) + drag.ahead * DRAG_ON_M;
    let p = h.pose.position_m;
    w.note(format!(
        "{} hand at {:?}: its wrist reads {:.3} N against its steady sweep, {:.3} m across \
         from its middle, and no cell touches: stepping towards it",
        hand.name(),
        [p.x, p.y, p.z],
        drag.force_n,
        drag.offset_m
    ));
    Some((step.normalize(), step.norm()))
}

/// A drag this near the hand's middle is seen by its cells, m.
const DRAG_CENTRE_M: f64 = 0.02;

/// How far on a drag's step takes the hand, m.
const DRAG_ON_M: f64 = 0.02;

/// Whether the sweep treats point `p` as marked: beyond the map's
/// table-plane `bounds` (`[min, max]`), or within 1 cm of a collision
/// region.
pub(super) fn counts_as_marked(
    p: &Point3<f64>,
    [lo, hi]: [[f64; 2]; 2],
    regions: &[CollisionRegion],
) -> bool {
    let outside = p.x < lo[0] || p.y < lo[1] || p.x > hi[0] || p.y > hi[1];
    outside
        || regions
            .iter()
            .any(|r| (0..3).all(|a| p[a] >= r.min_m[a] - 0.01 && p[a] <= r.max_m[a] + 0.01))
}
