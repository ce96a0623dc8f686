//! The skills' half of a cycle: each arm's (or both hands') skill is
//! stepped with this cycle's observation, finished pushes and squeezes are
//! classified, and sweeps (`sweep.rs`) that meet an object open a new
//! contact.

use handsight_perception::{contact_onset, PushClassification, VoteOutcome};
use handsight_robot::{Command, Hand, HandCommand, Twist};
use nalgebra::Point3;

use super::perceive::contact_surface_normal;
use super::sweep::sweep;
use super::world::{ArmSlot, ArmTaskKind, BimanualKind};
use super::{BeliefEvent, BeliefStage, MissionClassifier, MissionError, MissionWorld, PushRecord};
use crate::skills::{guard_crossed, max_cell_force_n, touched, PushSkill, SkillStatus};

pub(super) const STOP: HandCommand = HandCommand::Twist(Twist {
    linear: nalgebra::Vector3::new(0.0, 0.0, 0.0),
    angular: nalgebra::Vector3::new(0.0, 0.0, 0.0),
});

/// How far a hand whose path up stalled backs away from the other hand,
/// m (hands pressed edge to edge part with a couple of centimetres).
const LIFT_STALL_BACK_OFF_M: f64 = 0.03;

/// Steps every active skill; returns the command for both hands.
pub fn step_skills<R>(
    w: &mut MissionWorld,
    dt_s: f64,
    robot: &R,
    classifier: &mut MissionClassifier<R>,
) -> Result<Command, MissionError> {
    let mut command = Command::hold();
    command.hands.left = STOP;
    command.hands.right = STOP;
    if w.bimanual.is_some() {
        step_bimanual(w, dt_s, robot, classifier, &mut command)?;
        return Ok(command);
    }
    for hand in Hand::BOTH {
        command.hands[hand] = step_arm(w, hand, dt_s, robot, classifier)?;
    }
    Ok(command)
}

fn step_bimanual<R>(
    w: &mut MissionWorld,
    dt_s: f64,
    robot: &R,
    classifier: &mut MissionClassifier<R>,
    command: &mut Command,
) -> Result<(), MissionError> {
    let repr = w.spec.perception.representation.clone();
    let Some(task) = w.bimanual.as_mut() else {
        return Ok(());
    };
    let id = task.contact;
    match &mut task.kind {
        BimanualKind::Squeeze(s) => {
            command.hands = s.step(&w.observation, dt_s, &repr)?;
            let status = s.status().clone();
            if s.touching() {
                let points: Vec<Point3<f64>> = Hand::BOTH
                    .iter()
                    .flat_map(|h| w.contact_sets[*h].points_m.iter().map(|p| Point3::from(*p)))
                    .collect();
                if let Some(c) = w.contacts.iter_mut().find(|c| c.id == id) {
                    c.add_points(points);
                }
            }
            if task.outcome.is_none() {
                match status {
                    SkillStatus::Succeeded => {
                        let trajectory = s.trajectory().clone();
                        let outcome = classify(
                            w,
                            id,
                            BeliefStage::Verification,
                            &trajectory,
                            None,
                            nalgebra::Vector3::zeros(),
                            nalgebra::Vector3::zeros(),
                            None,
                            robot,
                            classifier,
                        )?;
                        if let Some(t) = w.bimanual.as_mut() {
                            t.outcome = Some(outcome);
                        }
                    }
                    SkillStatus::Failed(r) => task.outcome = Some(Err(r)),
                    SkillStatus::Running => {}
                }
            }
            if let Some(Some(Err(r))) = w.bimanual.as_ref().map(|t| t.outcome.clone()) {
                if !w.notes.last().is_some_and(|n| n.ends_with(&r)) {
                    w.note(format!("verification of contact {id}: {r}"));
                }
            }
        }
        BimanualKind::GraspLift(g) => {
            command.hands = g.step(&w.observation, dt_s, &repr)?;
            w.lift = (g.lifted_m().max(w.lift.0), g.held_s());
            if let Some(load) = g.carried_load_n() {
                w.carried_load_n = Some(load);
            }
            if task.outcome.is_none() {
                match g.status() {
                    SkillStatus::Succeeded => {
                        task.outcome = Some(Ok(()));
                        if let (Some(load), Some(weighed)) = (g.carried_load_n(), g.weighed_n()) {
                            w.note(format!(
                                "grasp of contact {id}: the wrists carry {load:.3} N more holding \
                                 than gripping, {weighed:.3} N more than free"
                            ));
                        }
                    }
                    SkillStatus::Failed(r) => {
                        let r = r.clone();
                        task.outcome = Some(Err(r.clone()));
                        if let Some(load) = g.weighed_out_n() {
                            if let Some(c) = w.contact_mut(id) {
                                c.weighed_out_n = Some(load);
                            }
                        }
                        w.note(format!("grasp of contact {id}: {r}"));
                    }
                    SkillStatus::Running => {}
                }
            }
        }
    }
    Ok(())
}

fn step_arm<R>(
    w: &mut MissionWorld,
    hand: Hand,
    dt_s: f64,
    robot: &R,
    classifier: &mut MissionClassifier<R>,
) -> Result<HandCommand, MissionError> {
    let skills = w.spec.runtime.skills.clone();
    let repr = w.spec.perception.representation.clone();
    // Whether the hand presses something hard, asked only where it is
    // acted on: on a path up and over a marked object, and repositioning.
    let guarded = match &w.arms[hand] {
        ArmSlot::Sweep { lift_first } => lift_first.as_ref().is_some_and(|p| !p.is_done()),
        ArmSlot::Task(t) => t.outcome.is_none() && matches!(t.kind, ArmTaskKind::Reposition { .. }),
        ArmSlot::Idle => false,
    };
    let pressed = if guarded {
        super::sweep::pressed_hard(w, hand)
    } else {
        None
    };
    if !matches!(w.arms[hand], ArmSlot::Sweep { .. }) {
        // A back-off belongs to the sweep it interrupted.
        w.backing_off[hand] = None;
    }
    match &mut w.arms[hand] {
        ArmSlot::Idle => Ok(STOP),
        ArmSlot::Sweep { lift_first } => {
            if lift_first.as_ref().is_some_and(|p| !p.is_done()) {
                // The path up and over runs into something (the other
                // hand, seen: rising into its fingertips from below): the
                // hand backs off and the sweep's own rules (blocks,
                // stalls, the other hand near) take over from here.
                if let Some((away, _)) = pressed {
                    *lift_first = None;
                    return Ok(super::sweep::back_off(away, &skills));
                }
            }
            if let Some(path) = lift_first {
                if !path.is_done() {
                    let pose = w.observation.hands[hand].pose;
                    // A path up that makes no progress for `sweep_stall_s`
                    // is given up (seen: both hands rising side by side
                    // pressed 3 N on each other's bare edges, neither
                    // reaching its point, for 840 s until the time limit);
                    // the hand backs away from the other one and the
                    // sweep's rules take over.
                    let (best_m, stalled_s) = &mut w.sweep_progress[hand];
                    let left_m = path.remaining_length_m(&pose);
                    if left_m < *best_m - 0.001 {
                        (*best_m, *stalled_s) = (left_m, 0.0);
                    } else {
                        *stalled_s += dt_s;
                    }
                    if *stalled_s <= skills.sweep_stall_s {
                        return Ok(HandCommand::Twist(path.step(&pose, &skills)));
                    }
                    *lift_first = None;
                    w.sweep_progress[hand] = (f64::INFINITY, 0.0);
                    let other = w.observation.hands[hand.other()].pose.position_m;
                    let away = pose.position_m - other;
                    let away = nalgebra::Vector3::new(away.x, away.y, 0.0);
                    if away.norm() > 1e-6 {
                        w.backing_off[hand] = Some((away.normalize(), LIFT_STALL_BACK_OFF_M));
                    }
                    w.note(format!(
                        "{} hand's path up made no progress for {} s, {left_m:.3} m short: \
                         given up, backing away from the other hand",
                        hand.name(),
                        skills.sweep_stall_s
                    ));
                }
            }
            sweep(w, hand, dt_s)
        }
        ArmSlot::Task(task) => {
            if task.outcome.is_some() {
                return Ok(STOP);
            }
            let id = task.contact;
            match &mut task.kind {
                ArmTaskKind::Reposition {
                    path,
                    direction,
                    elapsed_s,
                    timeout_s,
                    push_distance_m,
                } => {
                    *elapsed_s += dt_s;
                    // Pressed hard on any leg, the first (straight up,
                    // where `touched` is not asked) too, or past the
                    // wrist guard: the repositioning ends rather than
                    // pressing on.
                    let why = pressed
                        .map(|(_, why)| why)
                        .or_else(|| guard_crossed(&w.observation.hands[hand], &skills));
                    if let Some(why) = why {
                        task.outcome = Some(Err(format!("re-push repositioning stopped: {why}")));
                        return Ok(STOP);
                    }
                    let mut twist = path.step(&w.observation.hands[hand].pose, &skills);
                    let touching =
                        path.reached() >= 1 && touched(&w.observation.hands[hand], &skills);
                    if touching && path.reached() + 1 >= path.len() {
                        // On the move in to the push start: the object is
                        // already here, push from where the hand is.
                        path.finish();
                        twist = handsight_robot::Twist::zero();
                    } else if touching {
                        // Going round hit something (the object larger than
                        // estimated, or another one): stop rather than press on.
                        task.outcome = Some(Err(format!(
                            "re-push repositioning touched something ({:.2} N on a skin cell)",
                            max_cell_force_n(&w.observation.hands[hand])
                        )));
                        return Ok(STOP);
                    }
                    if path.is_done() {
                        let mut config = w.spec.control.push.clone();
                        if let Some(d) = push_distance_m {
                            config.push_distance_m = *d;
                        }
                        let push = PushSkill::new(hand, *direction, &config, &skills)?;
                        task.kind = ArmTaskKind::Push(Box::new(push));
                    } else if *elapsed_s > *timeout_s {
                        task.outcome = Some(Err(format!(
                            "re-push repositioning not finished after {timeout_s:.1} s"
                        )));
                        return Ok(STOP);
                    }
                    Ok(HandCommand::Twist(twist))
                }
                ArmTaskKind::Clear {
                    path,
                    elapsed_s,
                    timeout_s,
                } => {
                    *elapsed_s += dt_s;
                    let twist = path.step(&w.observation.hands[hand].pose, &skills);
                    if path.is_done() {
                        task.outcome = Some(Ok(()));
                        return Ok(STOP);
                    }
                    if *elapsed_s > *timeout_s {
                        task.outcome = Some(Err(format!(
                            "clearing the way not finished after {timeout_s:.1} s"
                        )));
                        return Ok(STOP);
                    }
                    Ok(HandCommand::Twist(twist))
                }
                ArmTaskKind::Push(push) => {
                    let cmd = push.step(&w.observation, dt_s, &repr)?;
                    let status = push.status().clone();
                    let points: Vec<Point3<f64>> = w.contact_sets[hand]
                        .points_m
                        .iter()
                        .map(|p| Point3::from(*p))
                        .collect();
                    let start = push.start_m().unwrap_or_default();
                    let direction = push.direction().into_inner();
                    let surface = contact_surface_normal(
                        &w.observation.hands[hand],
                        &w.contact_sets[hand],
                        w.spec.planning.push.min_horizontal_fraction,
                    );
                    let trajectory = match status {
                        SkillStatus::Succeeded => Some(push.trajectory().clone()),
                        _ => None,
                    };
                    let failed = matches!(status, SkillStatus::Failed(_));
                    if let SkillStatus::Failed(r) = &status {
                        task.outcome = Some(Err(r.clone()));
                    }
                    let ended = failed || trajectory.is_some();
                    let mut normal = None;
                    if let Some(c) = w.contacts.iter_mut().find(|c| c.id == id) {
                        // The push ends backed off the object: what it
                        // felt is the last it touched.
                        c.push_touch.feel(surface, &points);
                        c.add_points(points);
                        if ended {
                            let touch = std::mem::take(&mut c.push_touch);
                            normal = touch.normal;
                            if !touch.points_m.is_empty() {
                                c.set_felt(touch);
                            }
                        }
                    }
                    if let Some(t) = trajectory {
                        let outcome = classify(
                            w,
                            id,
                            BeliefStage::SingleHand,
                            &t,
                            Some(hand),
                            start,
                            direction,
                            normal,
                            robot,
                            classifier,
                        )?;
                        if let ArmSlot::Task(task) = &mut w.arms[hand] {
                            task.outcome = Some(outcome);
                        }
                    }
                    Ok(cmd)
                }
            }
        }
    }
}

/// Classifies a finished push (or squeeze) of contact `id`, records it on
/// the contact and as a belief event; `Err(reason)` when it gave no vote.
#[allow(clippy::too_many_arguments)]
fn classify<R>(
    w: &mut MissionWorld,
    id: u32,
    stage: BeliefStage,
    trajectory: &crate::skills::Trajectory,
    hand: Option<Hand>,
    start_m: nalgebra::Vector3<f64>,
    direction: nalgebra::Vector3<f64>,
    surface_normal: Option<nalgebra::Vector3<f64>>,
    robot: &R,
    classifier: &mut MissionClassifier<R>,
) -> Result<Result<(), String>, MissionError> {
    let policy = w.spec.evidence_policy;
    let fusion = w.spec.perception.fusion.clone();
    let windowing = w.spec.perception.windowing;
    let contact = w.spec.perception.contact.clone();
    let Some(c) = w.contacts.iter_mut().find(|c| c.id == id) else {
        return Ok(Err(format!("contact {id} is unknown")));
    };
    let point = c
        .recent_mean_m(200)
        .map(|p| [p.x, p.y, p.z])
        .unwrap_or([start_m.x, start_m.y, start_m.z]);
    let PushClassification { posteriors, vote } =
        classifier.classify(robot, stage, trajectory, point, &windowing, &contact)?;
    let VoteOutcome::Decided(vote) = vote else {
        return Ok(Err(format!(
            "{} frames ({} from the contact onset): too few for one window of {}",
            trajectory.frames().len(),
            trajectory.frames().len() - contact_onset(trajectory.frames(), &contact),
            windowing.length_frames
        )));
    };
    let record = PushRecord {
        hand,
        start_m,
        direction,
        surface_normal,
        posteriors,
        vote,
    };
    let windows = record.posteriors.len();
    let own = super::Belief::of_vote(&vote)?;
    let posterior = super::belief_posterior(&record);
    match stage {
        BeliefStage::SingleHand => c.pushes.push(record),
        BeliefStage::Verification => c.verification = Some(record),
    }
    let combined = match stage {
        BeliefStage::SingleHand => c.belief(policy, &fusion)?.unwrap_or(own),
        BeliefStage::Verification => own,
    };
    let push_index = match stage {
        BeliefStage::SingleHand => c.pushes.len() as u32,
        BeliefStage::Verification => 0,
    };
    w.beliefs.push(BeliefEvent {
        contact_id: id,
        push_index,
        stage,
        hands: trajectory.hands(),
        start_time_s: trajectory.start_time_s(),
        end_time_s: trajectory.end_time_s(),
        windows,
        posterior,
        decision: own.label,
        object_confidence: own.object_confidence,
        weight_confidence: own.weight_confidence,
        combined: combined.label,
        combined_confidence: combined.object_confidence,
    });
    Ok(Ok(()))
}
