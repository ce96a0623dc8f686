//! `IsUndecided`: is a candidate whose verification or grasp failed still
//! to be decided (taken up again later rather than marked)?

use crate::mission::MissionHandle;
use crate::tree::leaves::ConditionCheck;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::{contact_port, need, read_contact};

/// Whether the contact is still undecided: a candidate whose bimanual
/// verification ended before classifying it (no feasible grasp, the
/// squeeze touched something on the way) or named the target but whose
/// grasp then failed, with verifications left
/// (`runtime.max_verification_attempts`, 2); or a contact below tau_cls
/// with pushes left. Such a contact is not marked: a sweep that meets it
/// again takes it up (a new first push, then the paper's flow), and the
/// end-of-search revisit may verify it.
///
/// - SUCCESS: undecided.
/// - FAILURE: decided (verification rejected it, or no tries left).
///
/// Ports: `contact` (int).
///
/// ```xml
/// <IsUndecided contact="{candidate}"/>
/// ```
pub struct IsUndecided {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![contact_port()]
}

impl ConditionCheck for IsUndecided {
    fn check(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let id = read_contact(ctx)?;
        let w = need(&self.handle, "IsUndecided")?.lock();
        if w.contact(id).is_none() {
            return Err(NodeError::new(format!("IsUndecided: no contact {id}")));
        }
        Ok(w.is_unfinished(id))
    }
}
