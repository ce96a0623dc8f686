//! A surface riding ahead of a sweeping hand: an object the hand pushes
//! where no cell touches it.
//!
//! The back's three rows of cells leave 1.3 cm strips bare at its edges. A
//! can whose centre lies just outside the hand's edge is met by that bare
//! corner: too light to press a cell (a 70 g can slides on 0.24 N), seen by
//! one column of cells at 13 mm, it is pushed along the lane and off the
//! map (7 of the 19 targets a 200-mission learned campaign never touched).
//! A static surface ahead of a moving hand comes closer at the hand's
//! speed; one that keeps its distance while the hand advances travels with
//! it. That is what this watch looks for, cell by cell.

use handsight_robot::HandObservation;
use nalgebra::{Point3, Vector3};

/// The watch's settings (from `RuntimeConfig`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RidingSettings {
    /// How long a cell must see a surface ahead at an unchanged distance, s
    /// (0: the watch is off).
    pub persist_s: f64,
    /// How far the distance may wander and still count as unchanged, m.
    pub tolerance_m: f64,
    /// How far the hand must advance meanwhile, along its motion, m.
    pub min_travel_m: f64,
}

/// A watch not updated for this long has missed frames (the hand did
/// something else): it starts over, s.
const STALE_S: f64 = 0.05;

/// A hand moving slower than this is not sweeping anything along, m/s.
const MIN_SPEED_M_PER_S: f64 = 0.01;

/// A cell looks ahead when its outward normal lies within 45 degrees of the
/// hand's horizontal motion.
const AHEAD_COSINE: f64 = std::f64::consts::FRAC_1_SQRT_2;

#[derive(Clone, Copy, Debug)]
struct Seen {
    since_s: f64,
    distance_m: f64,
    hand_from_m: Vector3<f64>,
}

/// One hand's watch: for each cell, since when and at what distance it has
/// seen a surface ahead.
#[derive(Clone, Debug, Default)]
pub struct RidingWatch {
    cells: Vec<Option<Seen>>,
    last_s: f64,
}

impl RidingWatch {
    /// Takes in a frame at `now_s`; returns the points (world) of the cells
    /// that have seen a surface ahead at an unchanged distance for
    /// `settings.persist_s` while the hand advanced `settings.min_travel_m`.
    /// `counts` says which seen points may be an object (not the table, a
    /// marked object or the other hand): the others are not watched.
    pub fn update(
        &mut self,
        hand: &HandObservation,
        now_s: f64,
        settings: &RidingSettings,
        counts: impl Fn(&Point3<f64>) -> bool,
    ) -> Vec<Point3<f64>> {
        let cells = &hand.skin.cells;
        self.cells.resize(cells.len(), None);
        let stale = now_s - self.last_s > STALE_S;
        self.last_s = now_s;
        let mut riding = Vec::new();
        let v = hand.twist.linear;
        let motion = Vector3::new(v.x, v.y, 0.0);
        if stale || settings.persist_s <= 0.0 || motion.norm() < MIN_SPEED_M_PER_S {
            self.reset();
            return riding;
        }
        let ahead = motion.normalize();
        let pose = hand.pose.to_isometry();
        let at = hand.pose.position_m;
        for (state, cell) in self.cells.iter_mut().zip(cells) {
            if !cell.valid {
                // A dropped frame says nothing: the watch goes on.
                continue;
            }
            let frame = pose * cell.pose_in_hand;
            let normal = frame.rotation * Vector3::z();
            let seen = cell.distance_m.and_then(|d| {
                let p = Point3::from(frame.translation.vector) + normal * d;
                (normal.dot(&ahead) >= AHEAD_COSINE && counts(&p)).then_some((d, p))
            });
            let Some((d, p)) = seen else {
                *state = None;
                continue;
            };
            match state {
                Some(s) if (d - s.distance_m).abs() <= settings.tolerance_m => {
                    let travelled = (at - s.hand_from_m).dot(&ahead);
                    if now_s - s.since_s >= settings.persist_s && travelled >= settings.min_travel_m
                    {
                        riding.push(p);
                    }
                }
                _ => {
                    *state = Some(Seen {
                        since_s: now_s,
                        distance_m: d,
                        hand_from_m: at,
                    })
                }
            }
        }
        riding
    }

    /// Forgets what every cell has seen (the hand stopped sweeping).
    pub fn reset(&mut self) {
        self.cells.iter_mut().for_each(|c| *c = None);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_robot::{EePose, SkinCellReading, Twist};
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};

    const SETTINGS: RidingSettings = RidingSettings {
        persist_s: 0.6,
        tolerance_m: 0.004,
        min_travel_m: 0.02,
    };

    /// A hand at `x` moving along -x at 5 cm/s, one cell facing -x at the
    /// hand origin that sees a surface `d` ahead (or nothing).
    fn hand(x: f64, d: Option<f64>) -> HandObservation {
        let facing_minus_x =
            UnitQuaternion::rotation_between(&Vector3::z(), &-Vector3::x()).expect("not opposite");
        let mut cell = SkinCellReading::idle(Isometry3::from_parts(
            Translation3::identity(),
            facing_minus_x,
        ));
        cell.distance_m = d;
        let mut obs = HandObservation {
            pose: EePose::new(Vector3::new(x, 0.0, 0.1), UnitQuaternion::identity()),
            twist: Twist::new(Vector3::new(-0.05, 0.0, 0.0), Vector3::zeros()),
            wrist_wrench: Default::default(),
            skin: Default::default(),
        };
        obs.skin.cells = vec![cell];
        obs
    }

    /// Steps the watch 1 s at 100 Hz with the hand sweeping -x from x = 0.3;
    /// `distance(t)` is what the cell sees. Returns when it first fired.
    fn first_riding(distance: impl Fn(f64) -> Option<f64>) -> Option<f64> {
        let mut watch = RidingWatch::default();
        (0..100).map(|i| i as f64 * 0.01).find(|&t| {
            let obs = hand(0.3 - 0.05 * t, distance(t));
            !watch.update(&obs, t, &SETTINGS, |_| true).is_empty()
        })
    }

    #[test]
    fn a_surface_that_keeps_its_distance_rides_with_the_hand() {
        // 13 mm ahead throughout (the can at the bare corner), with 1 mm
        // of wander: fires once 0.6 s and 3 cm of travel have passed.
        let t = first_riding(|t| Some(0.013 + 0.001 * (t * 20.0).sin())).expect("fires");
        assert!((t - 0.6).abs() < 0.011, "fired at {t} s");
    }

    #[test]
    fn a_static_surface_ahead_comes_closer_and_never_rides() {
        // 25 mm ahead at t = 0, closing at the hand's 5 cm/s until touched.
        assert_eq!(
            first_riding(|t| Some(0.025 - 0.05 * t).filter(|d| *d > 0.0)),
            None
        );
    }

    #[test]
    fn a_surface_beside_the_hand_or_a_still_hand_never_rides() {
        let (mut beside, mut stopped) = (RidingWatch::default(), RidingWatch::default());
        // The cell faces +y, across the motion: a box side it slides past.
        let mut side = hand(0.3, Some(0.01));
        side.skin.cells[0].pose_in_hand = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::y()).expect("not opposite"),
        );
        let mut still = hand(0.3, Some(0.01));
        still.twist = Twist::zero();
        for i in 0..200 {
            let t = i as f64 * 0.01;
            side.pose.position_m.x = 0.3 - 0.05 * t;
            assert!(beside.update(&side, t, &SETTINGS, |_| true).is_empty());
            assert!(stopped.update(&still, t, &SETTINGS, |_| true).is_empty());
        }
    }

    #[test]
    fn points_that_do_not_count_are_not_watched_and_off_is_off() {
        let off = RidingSettings {
            persist_s: 0.0,
            ..SETTINGS
        };
        let (mut ignored, mut switched_off) = (RidingWatch::default(), RidingWatch::default());
        for i in 0..200 {
            let t = i as f64 * 0.01;
            let obs = hand(0.3 - 0.05 * t, Some(0.013));
            assert!(ignored.update(&obs, t, &SETTINGS, |_| false).is_empty());
            assert!(switched_off.update(&obs, t, &off, |_| true).is_empty());
        }
    }
}
