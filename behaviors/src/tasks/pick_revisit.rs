//! `PickRevisit`: before ending `not_found`, pick the contact most likely
//! to have been the target after all.

use crate::mission::{ContactState, MissionHandle};
use crate::tree::leaves::SyncAction;
use crate::tree::{NodeError, PortSpec, TickCtx};

use super::task_context::need;

/// A single-hand decision that is confidently wrong loses the target for
/// good in paper 003's flow: it is marked and flown over. Once the search
/// is over without the target, this picks, among the contacts not yet
/// revisited (nor weighed out of the target's class by a lift), the one
/// whose evidence (every push's voted posterior and the
/// verification's, multiplied) gives the target (object and weight) the
/// most probability, if at least `runtime.min_revisit_probability`, and
/// at most `runtime.max_revisits` revisits per mission. A revisited
/// contact whose verification named the target below
/// `runtime.verification_threshold` may be picked once more, with a
/// verification left (`runtime.max_verification_attempts`): the squeeze
/// doubted it rather than rejected it, as a sweep meeting such a
/// candidate again would verify it again. The tree then verifies it with
/// both hands where it was last touched; only a verification naming the
/// target leads to the grasp, so a revisit never lifts what verification
/// does not confirm.
///
/// - SUCCESS: `contact` is the contact to revisit (marked as revisited).
/// - FAILURE: no contact left to revisit (or the budget is spent).
///
/// Ports: `contact` (output, int).
///
/// ```xml
/// <PickRevisit contact="{candidate}"/>
/// ```
pub struct PickRevisit {
    /// The mission, when built by one.
    pub handle: Option<MissionHandle>,
}

/// Its ports.
pub fn ports() -> Vec<PortSpec> {
    vec![PortSpec::output::<i64>(
        "contact",
        "the contact to revisit (the likeliest target)",
    )]
}

impl SyncAction for PickRevisit {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<bool, NodeError> {
        let mut w = need(&self.handle, "PickRevisit")?.lock();
        let rt = w.spec.runtime.clone();
        let target = w.spec.target;
        let fusion = w.spec.perception.fusion.clone();
        let done: u32 = w.contacts.iter().map(|c| c.revisits).sum();
        if done >= rt.max_revisits {
            return Ok(false);
        }
        let open = |c: &&ContactState| {
            c.weighed_out_n.is_none()
                && match c.revisits {
                    0 => true,
                    1 => w.verification_doubts_target(c.id, rt.verification_threshold),
                    _ => false,
                }
        };
        let mut best: Option<(f64, u32)> = None;
        for c in w.contacts.iter().filter(open) {
            let p = c.target_probability(&target, &fusion);
            if p >= rt.min_revisit_probability && best.is_none_or(|(b, _)| p > b) {
                best = Some((p, c.id));
            }
        }
        let Some((p, id)) = best else {
            return Ok(false);
        };
        let revisits = w.contact_mut(id).map_or(0, |c| {
            c.revisits += 1;
            c.revisits
        });
        let again = if revisits > 1 {
            " again, its verification unsure"
        } else {
            ""
        };
        w.note(format!(
            "search over without the target: revisiting contact {id}{again} (target probability \
             {p:.3})"
        ));
        drop(w);
        ctx.set_output("contact", id as i64)?;
        Ok(true)
    }
}
