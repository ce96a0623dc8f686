//! Putting an arm back on its lanes: re-planned from where the hand is
//! over the map's current collision regions (so it lifts over every marked
//! non-target), rising straight up first when no way on starts where it
//! is (e.g. inside the margin of the object just met), to a height that
//! clears every marked object.

use handsight_planning::SearchStatus;
use handsight_robot::Hand;
use nalgebra::{Isometry3, Point3, Translation3};

use super::world::{arm_of, ArmSlot, MissionWorld};
use crate::skills::PathFollower;

impl MissionWorld {
    /// The hand-centre height for moves over the workspace (world, m): the
    /// table plus `transit_height_m`, or higher where a marked object's
    /// region reaches above the hand's underside there (a cracker box
    /// stands 21 cm), so that rising straight up and crossing clear it;
    /// never above what both arms reach (`planning.grasp`'s reach boxes:
    /// seen, a mark grown to 0.38 m sent the hands toward 0.52 m, over the
    /// simulated arms' 0.50 m, and each waypoint there waited out its
    /// 3 s stall, 110 s in all).
    pub fn transit_z_m(&self) -> f64 {
        let half_z = self.spec.planning.hand.half_extents_m[2];
        let clearance = self.spec.planning.zigzag.lift_clearance_m + self.map.collision_margin_m();
        let g = &self.spec.planning.grasp;
        let reach = g.left_reach_max_m[2].min(g.right_reach_max_m[2]);
        self.map
            .collision_regions()
            .iter()
            .map(|r| r.max_m.z + half_z + clearance)
            .fold(
                self.table_z_m() + self.spec.runtime.skills.transit_height_m,
                f64::max,
            )
            .min(reach)
    }

    /// Sets `hand`'s arm sweeping again, re-planned from here (see the
    /// module). An arm with no way on even from straight above stops its
    /// search where it is, with a note.
    pub fn resume_sweep(&mut self, hand: Hand) {
        let here = self.hand_point(hand);
        let pose = self.observation.hands[hand].pose;
        let lifted = Point3::new(here.x, here.y, self.transit_z_m());
        let speed = self.spec.runtime.skills.transit_speed_m_per_s;
        let MissionWorld { search, map, .. } = self;
        let arm = search.arm_mut(arm_of(hand));
        let mut lift_first = None;
        let mut stopped = None;
        // An arm whose path had ended short of full coverage (`Exhausted`)
        // re-plans too: the map may now show more to sweep (an object met
        // again and marked where it stands leaves its old place unswept).
        let sweeps_on = !matches!(
            arm.status(map),
            SearchStatus::Done { .. } | SearchStatus::Stopped { .. }
        );
        if sweeps_on && arm.replan_with_map(&here, map).is_err() {
            match arm.replan_with_map(&lifted, map) {
                Ok(()) => {
                    let up =
                        Isometry3::from_parts(Translation3::from(lifted.coords), pose.orientation);
                    lift_first = Some(PathFollower::new(vec![up], speed));
                }
                Err(e) => {
                    // No way on: this arm's search ends where it is.
                    arm.stop();
                    stopped = Some(e);
                }
            }
        }
        if let Some(e) = stopped {
            self.note(format!(
                "{} arm search stopped: no way on from {here:?}: {e}",
                hand.name()
            ));
        }
        self.sweep_progress[hand] = (f64::INFINITY, 0.0);
        self.arms[hand] = ArmSlot::Sweep { lift_first };
    }
}
