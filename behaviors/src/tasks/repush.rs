//! `Repush`: go round the object and push it again on a new side.

use handsight_planning::{CollisionRegion, RepushOutcome, RepushPlan};
use handsight_robot::{EePose, Hand};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

use crate::mission::{
    arm_of, ArmSlot, ArmTask, ArmTaskKind, MissionHandle, MissionWorld, CENTRE_POINTS,
};
use crate::skills::{PathFollower, SkillsConfig};
use crate::tree::leaves::StatefulAction;
use crate::tree::{NodeError, NodeStatus, PortSpec, TickCtx};

use super::arm_task_poll::{halt_arm_task, poll_arm_task};
use super::push_classify::WORKSPACE_MARGIN_M;
use super::task_context::{contact_port, hand_port, need, read_contact, read_hand};

/// How far a hand going round an object keeps from the other hand's
/// footprint, m.
const OTHER_HAND_CLEARANCE_M: f64 = 0.02;

/// What `hand` going round an object (a re-push, or a first push moved to
/// another side) keeps to: the table-plane box for its centre, its arm's
/// region grown by `planning.push.repush_reach_m` (over the split, past
/// the map's edge) and cut to the workspace box less
/// [`WORKSPACE_MARGIN_M`]; and the obstacles, the map's collision regions
/// and a column round the other hand (its footprint turned any way about
/// z, plus [`OTHER_HAND_CLEARANCE_M`], from the table up past its arm).
/// A sweeping other hand that moves in meanwhile holds still while it
/// senses this one (the sweep's rule for the other hand near).
///
/// The marked regions of contact `id`'s own object, round `centre`, are
/// no obstacles ([`MissionWorld::obstacles_to`]): the way round keeps the
/// hand's distance from the centre, and kept, they would block every side.
pub(super) fn going_round_limits(
    w: &MissionWorld,
    hand: Hand,
    id: u32,
    centre: &Point3<f64>,
) -> ([[f64; 2]; 2], Vec<CollisionRegion>) {
    let limits = &w.spec.limits;
    let (lo, hi) = (limits.workspace_min_m, limits.workspace_max_m);
    let m = WORKSPACE_MARGIN_M;
    let workspace = [[lo[0] + m, lo[1] + m], [hi[0] - m, hi[1] - m]];
    let area = w
        .map
        .arm_region(arm_of(hand))
        .grown_xy_m(w.spec.planning.push.repush_reach_m, workspace);
    let mut obstacles = w.obstacles_to(id, Some(centre), w.map.collision_margin_m());
    obstacles.push(other_hand_column(w, hand));
    (area, obstacles)
}

/// The column round the hand other than `hand` that `hand` keeps out of:
/// its footprint turned any way about z, plus [`OTHER_HAND_CLEARANCE_M`],
/// from the table up past its arm.
pub(super) fn other_hand_column(w: &MissionWorld, hand: Hand) -> CollisionRegion {
    hand_column(w, &w.hand_point(hand.other()), w.table_z_m())
}

/// The column round a hand at `at`: its footprint turned any way about z,
/// plus [`OTHER_HAND_CLEARANCE_M`], from `floor_z_m` up past its arm.
pub(super) fn hand_column(w: &MissionWorld, at: &Point3<f64>, floor_z_m: f64) -> CollisionRegion {
    let half = w.spec.planning.hand.half_extents_m;
    CollisionRegion::column(
        at,
        half[0].hypot(half[1]) + OTHER_HAND_CLEARANCE_M,
        floor_z_m,
        at.z + half[2] + 1.0,
    )
}

/// The arm task that moves the hand (now at `pose`, held at `orientation`)
/// along `plan`'s way round the object to its push's start, at transit
/// speed, then pushes (`PushClassify` going round uses it too).
pub(super) fn reposition_to(
    plan: &RepushPlan,
    pose: &EePose,
    orientation: UnitQuaternion<f64>,
    skills: &SkillsConfig,
) -> ArmTaskKind {
    let waypoints: Vec<Isometry3<f64>> = plan
        .reposition_m
        .iter()
        .chain(std::iter::once(&plan.push.start_m))
        .map(|p| Isometry3::from_parts(Translation3::from(p.coords), orientation))
        .collect();
    let path = PathFollower::new(waypoints, skills.transit_speed_m_per_s);
    let length = path.remaining_length_m(pose);
    ArmTaskKind::Reposition {
        path,
        direction: plan.push.direction().into_inner(),
        elapsed_s: 0.0,
        timeout_s: skills.timeout_s(length / skills.transit_speed_m_per_s),
        push_distance_m: None,
    }
}

/// Plans the next re-push (paper 003: translate the hand tangentially
/// round the estimated object centre, then push along the new normal),
/// moves the hand there, pushes, and has the push classified.
///
/// - SUCCESS: the re-push was classified; the contact's belief is updated.
/// - FAILURE: `max_repushes` re-pushes already made at this contact, no
///   free side left, or the motion failed.
/// - RUNNING: moving round or pushing.
/// - halted: the hand stops (zero twist) where it is.
///
/// Ports: `hand` (string: left | right), `contact` (int), `max_repushes`
/// (int, default the mission's `runtime.max_repushes`, paper 003: 3).
///
/// ```xml
/// <Repush hand="left" contact="{contact}"/>
/// ```
pub struct Repush {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![
        hand_port(),
        contact_port(),
        PortSpec::input::<i64>(
            "max_repushes",
            "re-pushes allowed per contact after the first push",
        )
        .default_value("{max_repushes}"),
    ]
}

impl StatefulAction for Repush {
    fn on_start(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let hand = read_hand(ctx)?;
        let id = read_contact(ctx)?;
        let max: i64 = ctx.input("max_repushes")?;
        let mut w = need(&self.handle, "Repush")?.lock();
        let here = w.hand_point(hand);
        let orientation = w.observation.hands[hand].pose.orientation;
        let planning = w.spec.planning.clone();
        let skills = w.spec.runtime.skills.clone();
        let Some(c) = w.contact(id) else {
            return Err(NodeError::new(format!("Repush: no contact {id}")));
        };
        if c.pushes.len() as i64 > max {
            return Ok(NodeStatus::Failure);
        }
        // Round the centre of the side the last push felt.
        let centre = c
            .last_side_centre_m(CENTRE_POINTS, &planning.push)
            .filter(|_| c.repush.is_some());
        let Some(centre) = centre else {
            w.note(format!(
                "re-push of contact {id}: no re-push planner, no push yet or no centre"
            ));
            return Ok(NodeStatus::Failure);
        };
        let (area, regions) = going_round_limits(&w, hand, id, &centre);
        let Some(planner) = w.contact_mut(id).and_then(|c| c.repush.as_mut()) else {
            return Err(NodeError::new(format!("Repush: no contact {id}")));
        };
        let plan = match planner.next(&here, &centre, &regions, Some(area)) {
            Ok(RepushOutcome::Planned(plan)) => plan,
            other => {
                let why = match other {
                    Ok(RepushOutcome::NoFreeSide(sides)) => format!("no free side: {sides}"),
                    Ok(o) => format!("{o:?}"),
                    Err(e) => e.to_string(),
                };
                w.note(format!("re-push of contact {id}: none planned ({why})"));
                return Ok(NodeStatus::Failure);
            }
        };
        let kind = reposition_to(&plan, &w.observation.hands[hand].pose, orientation, &skills);
        w.arms[hand] = ArmSlot::Task(ArmTask {
            contact: id,
            kind,
            outcome: None,
        });
        Ok(NodeStatus::Running)
    }

    fn on_running(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        poll_arm_task(need(&self.handle, "Repush")?, read_hand(ctx)?)
    }

    fn on_halted(&mut self, ctx: &mut TickCtx<'_>) {
        halt_arm_task(&self.handle, read_hand(ctx));
    }
}
