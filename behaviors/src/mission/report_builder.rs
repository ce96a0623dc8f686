//! The mission report from the runtime's state (`report.json`), without
//! ground truth (the caller scores it against the simulator).

use handsight_perception::{FusionRule, Label};
use handsight_robot::{Hand, Robot};

use super::contact_state::Belief;
use super::runtime::Mission;
use super::{
    ClassName, ContactReport, Identification, LabelConfidence, MissionOutcome, MissionReport,
    PerArm, PushReport,
};

/// A label by name, with the mission's class names.
pub fn class_name(label: &Label, class_names: &[String]) -> ClassName {
    ClassName {
        object: class_names
            .get(label.object)
            .cloned()
            .unwrap_or_else(|| format!("class_{}", label.object)),
        weight: label.weight.name().to_string(),
    }
}

fn confidence(b: &Belief, names: &[String]) -> LabelConfidence {
    LabelConfidence {
        label: class_name(&b.label, names),
        object_confidence: b.object_confidence,
        weight_confidence: b.weight_confidence,
    }
}

/// The policy's name as mission files spell it.
pub fn policy_name(policy: FusionRule) -> &'static str {
    match policy {
        FusionRule::MaxConfidence => "max_confidence",
        FusionRule::Fused => "fused",
    }
}

pub(super) fn build<R: Robot>(m: &Mission<R>, wall_time_s: f64) -> MissionReport {
    let w = m.world.lock();
    let names = &m.spec.class_names;
    let fusion = &m.spec.perception.fusion;
    let mut contacts = Vec::new();
    for c in &w.contacts {
        let pushes = c
            .pushes
            .iter()
            .filter_map(|p| {
                let b = Belief::of_vote(&p.vote).ok()?;
                Some(PushReport {
                    hand: p.hand.unwrap_or(c.hand),
                    start_m: [p.start_m.x, p.start_m.y, p.start_m.z],
                    normal: [-p.direction.x, -p.direction.y, -p.direction.z],
                    decision: confidence(&b, names),
                })
            })
            .collect();
        let belief = c.belief(m.spec.evidence_policy, fusion).ok().flatten();
        let centre = w.contact_centre_m(c.id).unwrap_or_default();
        contacts.push(ContactReport {
            id: c.id,
            hand: c.hand,
            centre_m: [centre.x, centre.y, centre.z],
            pushes,
            belief: belief
                .map(|b| confidence(&b, names))
                .unwrap_or(LabelConfidence {
                    label: ClassName {
                        object: "negative".into(),
                        weight: "none".into(),
                    },
                    object_confidence: 0.0,
                    weight_confidence: 0.0,
                }),
            taken_as_target: c.taken_as_target,
            verification: c
                .verified_belief(m.spec.evidence_policy, fusion)
                .ok()
                .flatten()
                .map(|b| confidence(&b, names)),
            grasp_centres_m: c.grasp_centres_m.iter().map(|p| [p.x, p.y, p.z]).collect(),
            weighed_out_n: c.weighed_out_n,
        });
    }
    let identified = w.identified.and_then(|id| {
        let r = contacts.iter().find(|c| c.id == id)?;
        Some(Identification {
            contact_id: id,
            single_hand: r.belief.clone(),
            verification: r.verification.clone(),
        })
    });
    let cov_l = w
        .map
        .search_coverage(handsight_planning::Arm::Left, &m.spec.planning);
    let cov_r = w
        .map
        .search_coverage(handsight_planning::Arm::Right, &m.spec.planning);
    let (outcome, reason) = m
        .finished
        .clone()
        .or_else(|| w.outcome.clone())
        .unwrap_or((MissionOutcome::Aborted, "still running".into()));
    MissionReport {
        mission: m.spec.name.clone(),
        seed: m.spec.seed,
        outcome,
        reason,
        target: class_name(&m.spec.target, names),
        classifier: m.classifier.name(),
        evidence_policy: policy_name(m.spec.evidence_policy).to_string(),
        identified,
        contacts,
        coverage: PerArm {
            left: cov_l.fraction(),
            right: cov_r.fraction(),
        },
        coverage_total: cov_l.plus(cov_r).fraction(),
        sim_time_s: m.elapsed_s(),
        wall_time_s,
        path_length_m: PerArm {
            left: m.path_length_m.left,
            right: m.path_length_m.right,
        },
        paths_m: Hand::BOTH
            .iter()
            .map(|h| (*h, m.paths[*h].clone()))
            .collect(),
        peak_skin_cell_force_n: m.peaks.skin_cell_force_n,
        peak_wrist_force_n: m.peaks.wrist_force_n,
        grip_force_n: PerArm {
            left: w.grip_force_n.left,
            right: w.grip_force_n.right,
        },
        lift_height_m: w.lift.0,
        hold_time_s: w.lift.1,
        carried_load_n: w.carried_load_n,
        notes: w.notes.clone(),
        ground_truth: None,
    }
}
