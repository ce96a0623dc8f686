//! Following a list of hand poses in free space, one after the other, at a
//! capped speed: the motion under lane sweeps, re-push repositioning and
//! grasp approaches.

use handsight_robot::{EePose, Twist};
use nalgebra::Isometry3;

use super::pose_tracking::{distance_m, move_through, track_pose};
use super::SkillsConfig;

/// A path of robot-frame hand poses and how far along it the hand is.
#[derive(Clone, Debug)]
pub struct PathFollower {
    waypoints: Vec<Isometry3<f64>>,
    cursor: usize,
    speed_m_per_s: f64,
}

impl PathFollower {
    /// A path through `waypoints` at up to `speed_m_per_s`.
    pub fn new(waypoints: Vec<Isometry3<f64>>, speed_m_per_s: f64) -> Self {
        Self {
            waypoints,
            cursor: 0,
            speed_m_per_s,
        }
    }

    /// The twist toward the current waypoint; moves on to the next one when
    /// the hand is within `waypoint_tolerance_m` (the last one within half
    /// of it). Zero once the path is done.
    pub fn step(&mut self, pose: &EePose, cfg: &SkillsConfig) -> Twist {
        while let Some(w) = self.waypoints.get(self.cursor) {
            let last = self.cursor + 1 == self.waypoints.len();
            let tolerance = if last {
                cfg.waypoint_tolerance_m * 0.5
            } else {
                cfg.waypoint_tolerance_m
            };
            if distance_m(pose, w) < tolerance {
                self.cursor += 1;
                continue;
            }
            // Through intermediate waypoints at full speed; slow down
            // proportionally only onto the last.
            if !last {
                return move_through(pose, w, cfg.rotation_gain_per_s, self.speed_m_per_s);
            }
            return track_pose(
                pose,
                w,
                cfg.position_gain_per_s,
                cfg.rotation_gain_per_s,
                self.speed_m_per_s,
            );
        }
        Twist::zero()
    }

    /// Whether every waypoint has been reached.
    pub fn is_done(&self) -> bool {
        self.cursor >= self.waypoints.len()
    }

    /// How many waypoints the path has.
    pub fn len(&self) -> usize {
        self.waypoints.len()
    }

    /// Whether the path has no waypoints.
    pub fn is_empty(&self) -> bool {
        self.waypoints.is_empty()
    }

    /// Ends the path where the hand is (every waypoint counts as reached).
    pub fn finish(&mut self) {
        self.cursor = self.waypoints.len();
    }

    /// How many waypoints have been reached.
    pub fn reached(&self) -> usize {
        self.cursor
    }

    /// Path length from `from` through every remaining waypoint, m.
    pub fn remaining_length_m(&self, from: &EePose) -> f64 {
        let mut at = from.position_m;
        let mut total = 0.0;
        for w in &self.waypoints[self.cursor.min(self.waypoints.len())..] {
            total += (w.translation.vector - at).norm();
            at = w.translation.vector;
        }
        total
    }
}
