//! `AllocateGraspForce`: each hand's grip force from the weight class, by
//! the grasp force SOCP (Clarabel).

use handsight_control::{AllocationOutcome, Contact, ForceAllocator, Objective, WeightClass};
use handsight_perception::WeightClass as PerceivedWeight;
use handsight_robot::{Hand, PerHand};
use nalgebra::Vector3;

use crate::mission::{BimanualKind, MissionHandle};
use crate::skills::palm_normal;
use crate::tree::leaves::SyncAction;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::{contact_port, need, read_contact};

fn control_weight(w: PerceivedWeight) -> WeightClass {
    match w {
        PerceivedWeight::None => WeightClass::None,
        PerceivedWeight::Light => WeightClass::Light,
        PerceivedWeight::Medium => WeightClass::Medium,
        PerceivedWeight::Heavy => WeightClass::Heavy,
    }
}

/// While both hands touch the candidate: one contact per hand at the mean
/// of its skin contact points (the palm centre when no cell is over the
/// contact threshold), inward normal along the palm, friction
/// `runtime.skills.assumed_friction`; the load is the predicted weight
/// class's (verification's, else the single-hand belief's) weight times
/// the safety factor plus the margin, against gravity. The minimum-sum-of-
/// squares allocation gives each hand's normal force, kept inside the
/// closing controller's range.
///
/// - SUCCESS: allocated; the outputs and the mission's grip forces are set.
/// - FAILURE: no belief, the hands are not squeezing, or the allocation is
///   infeasible (the outcome is a value, not an error).
///
/// Ports: `contact` (int), `grip_force_left_n` / `grip_force_right_n`
/// (output, double, N).
///
/// ```xml
/// <AllocateGraspForce contact="{candidate}" grip_force_left_n="{grip_left_n}" grip_force_right_n="{grip_right_n}"/>
/// ```
pub struct AllocateGraspForce {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![
        contact_port(),
        PortSpec::output::<f64>("grip_force_left_n", "left hand normal force, N"),
        PortSpec::output::<f64>("grip_force_right_n", "right hand normal force, N"),
    ]
}

impl SyncAction for AllocateGraspForce {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let id = read_contact(ctx)?;
        let mut w = need(&self.handle, "AllocateGraspForce")?.lock();
        let c = w
            .contact(id)
            .ok_or_else(|| NodeError::new(format!("AllocateGraspForce: no contact {id}")))?;
        let belief = match c.verified_belief(w.spec.evidence_policy, &w.spec.perception.fusion) {
            Ok(Some(b)) => Some(b),
            _ => c
                .belief(w.spec.evidence_policy, &w.spec.perception.fusion)
                .ok()
                .flatten(),
        };
        let Some(belief) = belief else {
            w.note(format!("force allocation for contact {id}: no belief"));
            return Ok(false);
        };
        let mut contacts = Vec::new();
        for hand in Hand::BOTH {
            let set = &w.contact_sets[hand];
            let n = palm_normal(&w.observation.hands[hand]);
            // No cell over the threshold this cycle (a light touch at the
            // 0.3 N closing force): the palm's centre is the contact.
            let palm = w.observation.hands[hand].pose.position_m
                + n * w.spec.planning.hand.half_extents_m[0];
            let mean = set.mean_point_m().unwrap_or(palm);
            contacts.push(Contact::new(
                mean,
                n,
                w.spec.runtime.skills.assumed_friction,
                hand,
            ));
        }
        let centre = (contacts[0].position_m + contacts[1].position_m) / 2.0;
        let load = &w.spec.control.grasp_load;
        let problem = load.problem(
            contacts,
            centre,
            control_weight(belief.label.weight),
            -Vector3::z(),
            Objective::MinSumSquares,
        );
        let allocation = ForceAllocator::solve_once(&problem, &w.spec.control.force_allocation)
            .map_err(|e| NodeError::new(format!("AllocateGraspForce: {e}")))?;
        let AllocationOutcome::Solved(forces) = allocation.outcome.clone() else {
            // Where each hand feels the object says why: infeasible mostly
            // means the palms do not press on opposite sides of one object
            // (a hand on a neighbour, or on an edge), and such a grasp
            // drops what it lifts.
            let at: Vec<String> = problem
                .contacts
                .iter()
                .map(|c| {
                    let p = c.position_m;
                    format!("{} [{:.3}, {:.3}, {:.3}]", c.hand.name(), p.x, p.y, p.z)
                })
                .collect();
            w.note(format!(
                "force allocation for contact {id}: {:?} (contacts: {})",
                allocation.outcome,
                at.join(", ")
            ));
            return Ok(false);
        };
        let closing = &w.spec.control.grasp_closing;
        let lo = closing.contact_threshold_n * 1.01;
        let hi = closing.force_limit_n * 0.95;
        let mut grip = PerHand::new(0.0, 0.0);
        for h in &forces.hands {
            grip[h.hand] = h.normal_force_n.clamp(lo, hi);
        }
        if !matches!(
            w.bimanual.as_ref().map(|t| &t.kind),
            Some(BimanualKind::Squeeze(_))
        ) {
            w.note(format!(
                "force allocation for contact {id}: the hands are not squeezing it"
            ));
            return Ok(false);
        }
        w.grip_force_n = grip;
        drop(w);
        ctx.set_output("grip_force_left_n", grip.left)?;
        ctx.set_output("grip_force_right_n", grip.right)?;
        Ok(true)
    }
}
