//! `MarkNonTarget`: the contact becomes a collision region of the map.

use handsight_planning::ObjectLabel;

use crate::mission::{class_name, MissionHandle};
use crate::tree::leaves::SyncAction;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::{contact_port, need, policy_port, read_contact, read_policy};

/// Labels the contact's voxels in the map as a non-target object (its
/// class and confidence under `evidence_policy`, or verification's when it
/// ran): the planner then lifts the hand over it, to the highest contact
/// seen in its columns plus the margin (paper 003, III-B b).
///
/// - SUCCESS: marked (or already marked).
/// - FAILURE: none of its contact points lies in a contact voxel (nothing
///   to mark).
///
/// Ports: `contact` (int), `evidence_policy` (string, default `{evidence_policy}`).
///
/// ```xml
/// <MarkNonTarget contact="{contact}"/>
/// ```
pub struct MarkNonTarget {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![contact_port(), policy_port()]
}

impl SyncAction for MarkNonTarget {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let id = read_contact(ctx)?;
        let policy = read_policy(ctx)?;
        let mut w = need(&self.handle, "MarkNonTarget")?.lock();
        let fusion = w.spec.perception.fusion.clone();
        let names = w.spec.class_names.clone();
        let c = w
            .contact(id)
            .ok_or_else(|| NodeError::new(format!("MarkNonTarget: no contact {id}")))?;
        if let Some(o) = c.map_object {
            if w.map.object(o).is_ok() {
                return Ok(true);
            }
        }
        let belief = match c.verification_belief() {
            Ok(Some(b)) => Some(b),
            _ => c.belief(policy, &fusion).ok().flatten(),
        };
        let label = ObjectLabel {
            class: belief
                .map(|b| class_name(&b.label, &names).object)
                .unwrap_or_else(|| "unclassified".into()),
            confidence: belief
                .map(|b| b.object_confidence.clamp(0.0, 1.0))
                .unwrap_or(0.0),
            is_target: false,
        };
        let seeds: Vec<_> = c.points_m.iter().rev().copied().collect();
        for seed in seeds {
            if let Ok(object) = w.map.label_object(&seed, label.clone()) {
                if let Some(c) = w.contact_mut(id) {
                    c.map_object = Some(object);
                }
                return Ok(true);
            }
        }
        Ok(false)
    }
}
