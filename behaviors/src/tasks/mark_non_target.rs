//! `MarkNonTarget`: the contact becomes a collision region of the map.

use crate::mission::MissionHandle;
use crate::tree::leaves::SyncAction;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::{contact_port, need, policy_port, read_contact, read_policy};

/// Labels the contact's voxels in the map as a non-target object (its
/// class and confidence under `evidence_policy`, or verification's when it
/// ran): the planner then lifts the hand over it, to the highest contact
/// seen in its columns plus the margin (paper 003, III-B b).
///
/// - SUCCESS: marked (its earlier marks, which a push left behind, are
///   dropped), or already marked and no contact voxel to mark anew.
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
        let c = w
            .contact(id)
            .ok_or_else(|| NodeError::new(format!("MarkNonTarget: no contact {id}")))?;
        let seeds: Vec<_> = c.points_m.iter().rev().copied().collect();
        let label = w.non_target_label(id, policy);
        // Marked where it was last touched; earlier marks are dropped (the
        // pushes moved it away from them).
        if w.mark_contact_at(id, &seeds, label, true) {
            return Ok(true);
        }
        let c = w.contact(id);
        Ok(c.and_then(|c| c.map_object)
            .is_some_and(|o| w.map.object(o).is_ok()))
    }
}
