//! The campaign's figures from its mission reports (issue 8): success
//! rates, accuracy at single-hand and after verification, the errors
//! verification corrected (the paper's Table III), pushes per contact, time
//! to retrieve, coverage when the target is absent and failures by cause.
//!
//! Accuracy is counted per contact against the simulator's ground truth
//! (`report.ground_truth.contacts`); reports without ground truth add to
//! the outcome counts only.

use std::collections::BTreeMap;

use handsight_behaviors::mission::{ClassName, LabelConfidence, MissionOutcome, MissionReport};
use serde::{Deserialize, Serialize};

/// Coverage counted as complete when the target is absent (issue 8: 99 %).
pub const FULL_COVERAGE: f64 = 0.99;

/// Object, weight and joint accuracy over `n` decisions.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Accuracy {
    /// Decisions scored.
    pub n: usize,
    /// Right objects.
    pub object_right: usize,
    /// Right weights.
    pub weight_right: usize,
    /// Both right.
    pub joint_right: usize,
}

impl Accuracy {
    fn add(&mut self, decision: &LabelConfidence, truth: &ClassName) {
        let o = decision.label.object == truth.object;
        let w = decision.label.weight == truth.weight;
        self.n += 1;
        self.object_right += o as usize;
        self.weight_right += w as usize;
        self.joint_right += (o && w) as usize;
    }

    /// `[object, weight, joint]` as shares, `None` without decisions.
    pub fn rates(&self) -> Option<[f64; 3]> {
        (self.n > 0).then(|| {
            let n = self.n as f64;
            [
                self.object_right as f64 / n,
                self.weight_right as f64 / n,
                self.joint_right as f64 / n,
            ]
        })
    }
}

/// Single-hand errors of verified contacts and how many verification fixed
/// (and how many right single-hand decisions it turned wrong).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Corrections {
    /// Contacts verified with ground truth.
    pub verified: usize,
    /// `[object, weight, joint]` single-hand errors among them.
    pub errors: [usize; 3],
    /// Of those, right after verification.
    pub corrected: [usize; 3],
    /// Single-hand right, verification wrong.
    pub introduced: [usize; 3],
}

/// A distribution's size, median and 90th percentile.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Samples.
    pub n: usize,
    /// Median (`None` without samples).
    pub median: Option<f64>,
    /// 90th percentile (nearest rank).
    pub p90: Option<f64>,
    /// Smallest sample.
    pub min: Option<f64>,
    /// Mean.
    pub mean: Option<f64>,
}

impl Spread {
    /// The spread of `values` (any order).
    pub fn of(values: &[f64]) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            return Self::default();
        }
        let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        let median = if v.len() % 2 == 1 {
            v[v.len() / 2]
        } else {
            (v[v.len() / 2 - 1] + v[v.len() / 2]) / 2.0
        };
        Self {
            n: v.len(),
            median: Some(median),
            p90: Some(rank(0.9)),
            min: Some(v[0]),
            mean: Some(v.iter().sum::<f64>() / v.len() as f64),
        }
    }
}

/// Every figure of a campaign.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CampaignSummary {
    /// Missions that produced a report.
    pub runs: usize,
    /// Missions that failed with an error (no report).
    pub errors: usize,
    /// Reports whose scene held the target.
    pub target_present: usize,
    /// Reports whose scene did not.
    pub target_absent: usize,
    /// Outcome counts by name.
    pub outcomes: BTreeMap<String, usize>,
    /// Retrieved / target present.
    pub success_rate_present: Option<f64>,
    /// Not found / target absent.
    pub success_rate_absent: Option<f64>,
    /// Right outcomes (retrieved when present, not found when absent) / runs.
    pub success_rate: Option<f64>,
    /// Objects lifted that were not the target.
    pub wrong_objects_lifted: usize,
    /// Every pushed contact's single-hand belief.
    pub single_hand: Accuracy,
    /// Every verified contact's verification decision.
    pub verification: Accuracy,
    /// Table III: what verification corrected.
    pub corrections: Corrections,
    /// Contacts by number of pushes (index = pushes).
    pub pushes_per_contact: Vec<usize>,
    /// Mean pushes per contact.
    pub mean_pushes_per_contact: Option<f64>,
    /// Simulated time of retrieved missions, s.
    pub time_to_retrieve_s: Spread,
    /// Total coverage of missions without the target.
    pub coverage_absent: Spread,
    /// Of those, how many reached [`FULL_COVERAGE`].
    pub coverage_absent_full: usize,
    /// Wrong outcomes by cause.
    pub failures: BTreeMap<String, usize>,
    /// Simulated time of all missions, s.
    pub sim_time_total_s: f64,
    /// Wall time of all missions, s (summed over workers).
    pub wall_time_total_s: f64,
    /// How far each verification grasp's centre lay from the nearest
    /// object's true centre in the table plane as it was planned, m.
    #[serde(default)]
    pub grasp_centre_error_m: Spread,
    /// Of those grasps, how many were centred within
    /// [`GRASP_CENTRE_NEAR_M`] of an object.
    #[serde(default)]
    pub grasp_centres_near: usize,
}

/// A verification grasp centred this near an object's true centre is
/// counted as on it, m (a hand's palm offset).
pub const GRASP_CENTRE_NEAR_M: f64 = 0.02;

/// A failure's cause: for aborted missions the reason up to its first
/// number, `(` or `[`, without the hand; the outcome otherwise.
fn failure_cause(r: &MissionReport, present: Option<bool>) -> Option<String> {
    match (r.outcome, present) {
        (MissionOutcome::Retrieved, _) | (MissionOutcome::NotFound, Some(false)) => None,
        (MissionOutcome::NotFound, _) => Some("not_found with the target present".to_string()),
        (MissionOutcome::WrongObject, _) => Some("wrong_object".to_string()),
        (MissionOutcome::Aborted, _) => {
            // "safety: right hand skin cell 35 felt 15.1 N > ..." groups as
            // "safety: hand skin cell": up to the first number, hands dropped.
            let head: String = r
                .reason
                .split(|c: char| c.is_ascii_digit() || c == '(' || c == '[')
                .next()
                .unwrap_or("")
                .replace("left ", "")
                .replace("right ", "");
            let head = head.trim().trim_end_matches(':').trim();
            Some(format!(
                "aborted: {}",
                if head.is_empty() { "no reason" } else { head }
            ))
        }
    }
}

impl CampaignSummary {
    /// The figures of `reports`, with `errors` missions that gave none.
    pub fn of(reports: &[MissionReport], errors: usize) -> Self {
        let mut s = Self {
            runs: reports.len(),
            errors,
            ..Self::default()
        };
        let mut right = 0usize;
        let mut times = Vec::new();
        let mut coverage = Vec::new();
        let mut pushes_total = 0usize;
        let mut contacts_total = 0usize;
        let grasp_errors: Vec<f64> = reports
            .iter()
            .filter_map(|r| r.ground_truth.as_ref())
            .flat_map(|g| g.grasp_centre_errors.iter().map(|e| e.distance_m))
            .collect();
        s.grasp_centre_error_m = Spread::of(&grasp_errors);
        s.grasp_centres_near = grasp_errors
            .iter()
            .filter(|&&d| d <= GRASP_CENTRE_NEAR_M)
            .count();
        for r in reports {
            *s.outcomes.entry(r.outcome.to_string()).or_default() += 1;
            s.sim_time_total_s += r.sim_time_s;
            s.wall_time_total_s += r.wall_time_s;
            let present = r.ground_truth.as_ref().map(|g| g.target_present);
            match present {
                Some(true) => s.target_present += 1,
                Some(false) => s.target_absent += 1,
                None => {}
            }
            match (r.outcome, present) {
                (MissionOutcome::Retrieved, Some(true)) => {
                    right += 1;
                    times.push(r.sim_time_s);
                }
                (MissionOutcome::NotFound, Some(false)) => right += 1,
                _ => {}
            }
            if present == Some(false) {
                coverage.push(r.coverage_total);
                s.coverage_absent_full += (r.coverage_total >= FULL_COVERAGE) as usize;
            }
            if r.outcome == MissionOutcome::WrongObject {
                s.wrong_objects_lifted += 1;
            }
            if let Some(cause) = failure_cause(r, present) {
                *s.failures.entry(cause).or_default() += 1;
            }
            for c in &r.contacts {
                let n = c.pushes.len();
                if s.pushes_per_contact.len() <= n {
                    s.pushes_per_contact.resize(n + 1, 0);
                }
                s.pushes_per_contact[n] += 1;
                pushes_total += n;
                contacts_total += 1;
                // A contact never pushed (the mission ended or moved on
                // first) has no single-hand decision to score.
                if n == 0 {
                    continue;
                }
                let Some(truth) = r
                    .ground_truth
                    .as_ref()
                    .and_then(|g| g.contacts.iter().find(|(id, _)| *id == c.id))
                    .map(|(_, t)| t)
                else {
                    continue;
                };
                s.single_hand.add(&c.belief, truth);
                if let Some(v) = &c.verification {
                    s.verification.add(v, truth);
                    s.corrections.verified += 1;
                    let sh = [
                        c.belief.label.object == truth.object,
                        c.belief.label.weight == truth.weight,
                    ];
                    let ve = [
                        v.label.object == truth.object,
                        v.label.weight == truth.weight,
                    ];
                    let sh = [sh[0], sh[1], sh[0] && sh[1]];
                    let ve = [ve[0], ve[1], ve[0] && ve[1]];
                    for k in 0..3 {
                        if !sh[k] {
                            s.corrections.errors[k] += 1;
                            s.corrections.corrected[k] += ve[k] as usize;
                        } else if !ve[k] {
                            s.corrections.introduced[k] += 1;
                        }
                    }
                }
            }
        }
        let share = |a: usize, b: usize| (b > 0).then(|| a as f64 / b as f64);
        s.success_rate_present = share(times.len(), s.target_present);
        s.success_rate_absent = share(
            reports
                .iter()
                .filter(|r| {
                    r.outcome == MissionOutcome::NotFound
                        && r.ground_truth.as_ref().is_some_and(|g| !g.target_present)
                })
                .count(),
            s.target_absent,
        );
        s.success_rate = share(right, reports.len() + errors);
        if errors > 0 {
            s.failures.insert("error (no report)".to_string(), errors);
        }
        s.mean_pushes_per_contact = share(pushes_total, contacts_total);
        s.time_to_retrieve_s = Spread::of(&times);
        s.coverage_absent = Spread::of(&coverage);
        s
    }
}

/// Hand-made reports for the tests of the summary, the figures and the
/// summary SVG.
#[cfg(test)]
pub(crate) mod fixtures {
    use handsight_behaviors::mission::{
        ClassName, ContactReport, GroundTruthScore, Identification, LabelConfidence,
        MissionOutcome, MissionReport, PerArm, PushReport,
    };
    use handsight_robot::Hand;

    pub fn name(object: &str, weight: &str) -> ClassName {
        ClassName {
            object: object.into(),
            weight: weight.into(),
        }
    }

    pub fn decision(object: &str, weight: &str, confidence: f64) -> LabelConfidence {
        LabelConfidence {
            label: name(object, weight),
            object_confidence: confidence,
            weight_confidence: confidence,
        }
    }

    /// A contact with `pushes` pushes deciding `belief`, verified as
    /// `verification`.
    pub fn contact(
        id: u32,
        pushes: usize,
        belief: LabelConfidence,
        verification: Option<LabelConfidence>,
    ) -> ContactReport {
        ContactReport {
            id,
            hand: Hand::Left,
            centre_m: [0.3, 0.1, 0.05],
            pushes: (0..pushes)
                .map(|k| PushReport {
                    hand: Hand::Left,
                    start_m: [0.25, 0.1 + 0.01 * k as f64, 0.05],
                    normal: [1.0, 0.0, 0.0],
                    decision: belief.clone(),
                })
                .collect(),
            taken_as_target: verification.is_some(),
            belief,
            verification,
            grasp_centres_m: Vec::new(),
            weighed_out_n: None,
        }
    }

    pub fn report(
        outcome: MissionOutcome,
        target_present: bool,
        contacts: Vec<ContactReport>,
        truths: Vec<(u32, ClassName)>,
        sim_time_s: f64,
        coverage_total: f64,
    ) -> MissionReport {
        let identified =
            contacts
                .iter()
                .find(|c| c.verification.is_some())
                .map(|c| Identification {
                    contact_id: c.id,
                    single_hand: c.belief.clone(),
                    verification: c.verification.clone(),
                });
        MissionReport {
            mission: "test".into(),
            seed: 1,
            outcome,
            reason: match outcome {
                MissionOutcome::Aborted => "time limit: 600 s simulated".into(),
                _ => "done".into(),
            },
            target: name("mug", "light"),
            classifier: "calibrated".into(),
            evidence_policy: "max_confidence".into(),
            identified,
            contacts,
            coverage: PerArm {
                left: coverage_total,
                right: coverage_total,
            },
            coverage_total,
            sim_time_s,
            wall_time_s: sim_time_s / 20.0,
            path_length_m: PerArm {
                left: 2.0,
                right: 1.5,
            },
            paths_m: vec![
                (Hand::Left, vec![[0.1, 0.3], [0.5, 0.3], [0.5, 0.2]]),
                (Hand::Right, vec![[0.1, -0.3], [0.5, -0.3]]),
            ],
            peak_skin_cell_force_n: 1.2,
            peak_wrist_force_n: 6.0,
            grip_force_n: PerArm {
                left: 2.0,
                right: 2.0,
            },
            lift_height_m: 0.1,
            hold_time_s: 2.0,
            carried_load_n: Some(0.7),
            notes: Vec::new(),
            ground_truth: Some(GroundTruthScore {
                target_present,
                lifted: None,
                contacts: truths,
                single_hand_correct: None,
                verification_correct: None,
                grasp_centre_errors: Vec::new(),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fixtures::*;
    use super::*;
    use handsight_behaviors::mission::GraspCentreError;

    #[test]
    fn figures_of_hand_made_reports() {
        let mut reports = vec![
            // Retrieved after a single-hand weight error that verification fixed.
            report(
                MissionOutcome::Retrieved,
                true,
                vec![
                    contact(0, 2, decision("bowl", "medium", 0.95), None),
                    contact(
                        1,
                        1,
                        decision("mug", "heavy", 0.92),
                        Some(decision("mug", "light", 0.97)),
                    ),
                    // Met, never pushed: not scored.
                    contact(2, 0, decision("negative", "none", 0.0), None),
                ],
                vec![
                    (0, name("bowl", "medium")),
                    (1, name("mug", "light")),
                    (2, name("cup", "light")),
                ],
                100.0,
                0.6,
            ),
            report(
                MissionOutcome::Retrieved,
                true,
                vec![contact(
                    0,
                    4,
                    decision("mug", "light", 0.91),
                    Some(decision("mug", "light", 0.99)),
                )],
                vec![(0, name("mug", "light"))],
                200.0,
                0.5,
            ),
            report(
                MissionOutcome::NotFound,
                false,
                vec![],
                vec![],
                300.0,
                0.995,
            ),
            report(MissionOutcome::NotFound, false, vec![], vec![], 310.0, 0.97),
            report(MissionOutcome::Aborted, true, vec![], vec![], 600.0, 0.9),
        ];
        let grasp = |distance_m: f64| GraspCentreError {
            contact_id: 1,
            centre_m: [0.3, 0.1, 0.09],
            distance_m,
            nearest: name("mug", "light"),
        };
        for (r, errors) in reports.iter_mut().zip([vec![0.01], vec![0.05, 0.03]]) {
            if let Some(g) = r.ground_truth.as_mut() {
                g.grasp_centre_errors = errors.into_iter().map(grasp).collect();
            }
        }
        let s = CampaignSummary::of(&reports, 1);
        assert_eq!(s.grasp_centre_error_m.n, 3);
        assert_eq!(s.grasp_centre_error_m.median, Some(0.03));
        assert_eq!(s.grasp_centres_near, 1);
        assert_eq!((s.runs, s.errors), (5, 1));
        assert_eq!((s.target_present, s.target_absent), (3, 2));
        assert_eq!(s.success_rate_present, Some(2.0 / 3.0));
        assert_eq!(s.success_rate_absent, Some(1.0));
        assert_eq!(s.success_rate, Some(4.0 / 6.0));
        assert_eq!(s.single_hand.n, 3);
        assert_eq!(
            (
                s.single_hand.object_right,
                s.single_hand.weight_right,
                s.single_hand.joint_right
            ),
            (3, 2, 2)
        );
        assert_eq!(s.verification.n, 2);
        assert_eq!(s.verification.joint_right, 2);
        assert_eq!(s.corrections.verified, 2);
        assert_eq!(s.corrections.errors, [0, 1, 1]);
        assert_eq!(s.corrections.corrected, [0, 1, 1]);
        assert_eq!(s.pushes_per_contact, vec![1, 1, 1, 0, 1]);
        assert_eq!(s.mean_pushes_per_contact, Some(7.0 / 4.0));
        assert_eq!(s.time_to_retrieve_s.median, Some(150.0));
        assert_eq!(s.time_to_retrieve_s.p90, Some(200.0));
        assert_eq!(s.coverage_absent.n, 2);
        assert_eq!(s.coverage_absent_full, 1);
        assert_eq!(s.failures.get("aborted: time limit"), Some(&1));
        assert_eq!(s.failures.get("error (no report)"), Some(&1));
        assert_eq!(s.wrong_objects_lifted, 0);
        let figures = crate::campaign::plots::figures(&s);
        assert_eq!(figures.len(), 7);
        for (name, svg) in &figures {
            let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(doc.root_element().tag_name().name(), "svg");
        }
        let success = &figures[0].1;
        assert!(success.contains("66.7 %") && success.contains("100.0 %"));
    }

    #[test]
    fn spread_percentiles() {
        let s = Spread::of(&[5.0, 1.0, 3.0, 2.0, 4.0, 6.0, 7.0, 8.0, 9.0, 10.0]);
        assert_eq!(s.median, Some(5.5));
        assert_eq!(s.p90, Some(9.0));
        assert_eq!(s.min, Some(1.0));
        assert_eq!(Spread::of(&[]).median, None);
    }
}
