//! `Singulate`: push a candidate that no bimanual grasp fits beside its
//! neighbours to where one does.

use handsight_planning::{plan_singulation, SingulationOutcome, SingulationScene};
use handsight_robot::Hand;
use nalgebra::{Isometry3, Point3, Translation3};

use crate::mission::{arm_of, hand_of, ArmSlot, ArmTask, ArmTaskKind, MissionHandle};
use crate::skills::PathFollower;
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::arm_task_poll::{halt_arm_task, poll_arm_task};
use super::push_classify::object_area_xy_m;
use super::repush::hand_column;
use super::task_context::{contact_port, need, read_contact};
use super::verify_bimanual::{grasp_cloud, grasp_obstacles};

/// How far under the risen other hand the pushing hand's obstacle column
/// starts, m.
const CLEARANCE_BELOW_M: f64 = 0.02;

/// Not in paper 003, whose verification simply fails among close
/// neighbours: when the candidate's last verification found no feasible
/// grasp (every lateral axis puts a hand where a neighbour stands), one
/// hand pushes it to where a grasp fits
/// ([`handsight_planning::plan_singulation`]: from the side whose push
/// leaves it farthest from its neighbours, never into one, never off the
/// searched table, `planning.push.singulation_push_m` long), at most
/// `runtime.max_singulations` times per contact. The other hand first
/// rises straight up to transit height, out of the way, and holds there.
/// The hand whose arm reaches the side, the nearer first, rises where it
/// stands, moves over the push's start at transit height, comes down
/// beside the object and pushes. The push is classified like any other
/// (more evidence for the verification that follows, which plans from the
/// cloud moved as the push was planned to move it,
/// `ContactState::singulated_cloud`). The verification that found no
/// grasp never moved the hands: the one after the push continues it
/// (`ContactState::verification_attempts` is given back).
///
/// - SUCCESS: the push was made and classified.
/// - FAILURE: at once when the last verification did not end for want of
///   a feasible grasp, the contact's singulations are spent, or no side
///   works (noted with the count per reason); or the motion failed (it
///   touched something on its way down, timed out).
/// - RUNNING: moving or pushing.
/// - halted: both hands stop (zero twist) where they are.
///
/// Ports: `contact` (int).
///
/// ```xml
/// <Singulate contact="{candidate}"/>
/// ```
pub struct Singulate {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
    /// The hand pushing, once planned.
    pub hand: Option<Hand>,
    /// The contact's grasp cloud moved as the push is planned to move it.
    pub moved_cloud: Vec<Point3<f64>>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![contact_port()]
}

impl StatefulAction for Singulate {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let id = read_contact(ctx)?;
        self.hand = None;
        let mut w = need(&self.handle, "Singulate")?.lock();
        let max = w.spec.runtime.max_singulations;
        let Some(c) = w.contact(id) else {
            return Err(NodeError::new(format!("Singulate: no contact {id}")));
        };
        if !c.grasp_infeasible || c.singulations >= max {
            return Ok(NodeStatus::Failure);
        }
        let cloud = grasp_cloud(c, &w.spec.planning.push);
        let grasp_obstacles = grasp_obstacles(&w, c);
        let transit_z = w.transit_z_m();
        // Left then right, as the planner takes them.
        let index = |h: Hand| usize::from(h == Hand::Right);
        let hands_m = Hand::BOTH.map(|h| w.hand_point(h));
        // Where each hand goes out of the other's way: straight up to
        // transit height.
        let risen = hands_m.map(|p| Point3::new(p.x, p.y, transit_z.max(p.z)));
        // The grasp's obstacles, not grown by the map's margin (the way
        // down and the push are guarded: a touch ends them), and the other
        // hand risen out of the way (its column from just under it up).
        let half_z = w.spec.planning.hand.half_extents_m[2];
        let hand_obstacles = Hand::BOTH.map(|h| {
            let other = risen[index(h.other())];
            let mut regions = grasp_obstacles.clone();
            regions.push(hand_column(
                &w,
                &other,
                other.z - half_z - CLEARANCE_BELOW_M,
            ));
            regions
        });
        let hand_rotations = Hand::BOTH.map(|h| w.search.arm_mut(arm_of(h)).hand_rotation());
        let planning = w.spec.planning.clone();
        let scene = SingulationScene {
            cloud: &cloud,
            grasp_obstacles: &grasp_obstacles,
            hand_obstacles: [&hand_obstacles[0], &hand_obstacles[1]],
            hands_m,
            hand_rotations,
            table_z_m: w.table_z_m(),
            transit_z_m: transit_z,
            object_area_xy_m: object_area_xy_m(
                w.map_bounds_xy_m(),
                planning.push.assumed_object_radius_m,
            ),
            push_distance_m: planning.push.singulation_push_m,
        };
        let plan = match plan_singulation(&scene, &planning)
            .map_err(|e| NodeError::new(format!("Singulate: {e}")))?
        {
            SingulationOutcome::Planned(plan) => plan,
            SingulationOutcome::NoSide(why) => {
                w.note(format!(
                    "singulation of contact {id}: no side gives a grasp ({why})"
                ));
                return Ok(NodeStatus::Failure);
            }
        };
        let hand = hand_of(plan.arm);
        let other = hand.other();
        if !matches!(w.arms[hand], ArmSlot::Idle) || !matches!(w.arms[other], ArmSlot::Idle) {
            return Ok(NodeStatus::Failure);
        }
        let c = &plan.centre_m;
        let a = &plan.centre_after_m;
        w.note(format!(
            "singulation of contact {id}: the {} hand pushes it {:.3} m from [{:.3}, {:.3}] to [{:.3}, {:.3}], {:.3} m clear of its nearest neighbour, where a grasp fits",
            hand.name(),
            planning.push.singulation_push_m,
            c.x,
            c.y,
            a.x,
            a.y,
            plan.clearance_after_m
        ));
        let skills = w.spec.runtime.skills.clone();
        let pose = w.observation.hands[hand].pose;
        let waypoints: Vec<Isometry3<f64>> = plan
            .path_m
            .iter()
            .map(|p| Isometry3::from_parts(Translation3::from(p.coords), pose.orientation))
            .collect();
        let path = PathFollower::new(waypoints, skills.transit_speed_m_per_s);
        let length = path.remaining_length_m(&pose);
        let kind = ArmTaskKind::Reposition {
            path,
            direction: plan.direction,
            elapsed_s: 0.0,
            timeout_s: skills.timeout_s(length / skills.transit_speed_m_per_s),
            push_distance_m: Some(planning.push.singulation_push_m),
        };
        if let Some(c) = w.contact_mut(id) {
            c.singulations += 1;
        }
        let shift = plan.centre_after_m - plan.centre_m;
        self.moved_cloud = cloud.iter().map(|p| p + shift).collect();
        w.arms[hand] = ArmSlot::Task(ArmTask {
            contact: id,
            kind,
            outcome: None,
        });
        let pose = w.observation.hands[other].pose;
        let up = risen[index(other)];
        let path = PathFollower::new(
            vec![Isometry3::from_parts(
                Translation3::from(up.coords),
                pose.orientation,
            )],
            skills.transit_speed_m_per_s,
        );
        let length = path.remaining_length_m(&pose);
        w.arms[other] = ArmSlot::Task(ArmTask {
            contact: id,
            kind: ArmTaskKind::Clear {
                path,
                elapsed_s: 0.0,
                timeout_s: skills.timeout_s(length / skills.transit_speed_m_per_s),
            },
            outcome: None,
        });
        self.hand = Some(hand);
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let id = read_contact(ctx)?;
        let handle = need(&self.handle, "Singulate")?;
        let hand = self
            .hand
            .ok_or_else(|| NodeError::new("Singulate: running with no hand"))?;
        let failed = match &handle.lock().arms[hand] {
            ArmSlot::Task(ArmTask {
                outcome: Some(Err(why)),
                ..
            }) => Some(why.clone()),
            _ => None,
        };
        let status = poll_arm_task(handle, hand)?;
        if status == NodeStatus::Running {
            return Ok(status);
        }
        let mut w = handle.lock();
        // The other hand holds where it rose to.
        w.arms[hand.other()] = ArmSlot::Idle;
        self.hand = None;
        if let Some(why) = failed {
            w.note(format!(
                "singulation of contact {id}: the push failed: {why}"
            ));
        }
        if status == NodeStatus::Success {
            let moved = std::mem::take(&mut self.moved_cloud);
            if let Some(c) = w.contact_mut(id) {
                c.verification_attempts = c.verification_attempts.saturating_sub(1);
                c.singulated_cloud = Some((moved, c.point_additions));
            }
        }
        Ok(status)
    }

    fn on_halted(&mut self, _ctx: &mut TickCtx<'_>) {
        if let Some(hand) = self.hand.take() {
            halt_arm_task(&self.handle, Ok(hand));
            halt_arm_task(&self.handle, Ok(hand.other()));
        }
    }
}
