//! The skills' half of a cycle: each arm's (or both hands') skill is
//! stepped with this cycle's observation, finished pushes and squeezes are
//! classified, and sweeps that meet an object open a new contact.

use handsight_perception::{contact_onset, PushClassification, VoteOutcome};
use handsight_planning::CollisionRegion;
use handsight_robot::{Command, Hand, HandCommand, Twist};
use nalgebra::{Point3, Vector3};

use super::perceive::{hand_near_surfaces, without_other_hand};
use super::world::{arm_of, ArmSlot, ArmTaskKind, BimanualKind};
use super::{
    BeliefEvent, BeliefStage, ContactState, MissionClassifier, MissionError, MissionWorld,
    PushRecord, Recognised,
};
use crate::skills::{max_cell_force_n, move_through, robot_pose, touched, PushSkill, SkillStatus};

const STOP: HandCommand = HandCommand::Twist(Twist {
    linear: nalgebra::Vector3::new(0.0, 0.0, 0.0),
    angular: nalgebra::Vector3::new(0.0, 0.0, 0.0),
});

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
                            nalgebra::Vector3::zeros(),
                            nalgebra::Vector3::zeros(),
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
                        if let Some(load) = g.carried_load_n() {
                            w.note(format!(
                                "grasp of contact {id}: the wrists carry {load:.3} N more holding"
                            ));
                        }
                    }
                    SkillStatus::Failed(r) => {
                        let r = r.clone();
                        task.outcome = Some(Err(r.clone()));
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
    match &mut w.arms[hand] {
        ArmSlot::Idle => Ok(STOP),
        ArmSlot::Sweep { lift_first } => {
            if let Some(path) = lift_first {
                if !path.is_done() {
                    let twist = path.step(&w.observation.hands[hand].pose, &skills);
                    return Ok(HandCommand::Twist(twist));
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
                } => {
                    *elapsed_s += dt_s;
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
                        let push = PushSkill::new(hand, *direction, &w.spec.control.push, &skills)?;
                        task.kind = ArmTaskKind::Push(Box::new(push));
                    } else if *elapsed_s > *timeout_s {
                        task.outcome = Some(Err(format!(
                            "re-push repositioning not finished after {timeout_s:.1} s"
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
                    let trajectory = match status {
                        SkillStatus::Succeeded => Some(push.trajectory().clone()),
                        _ => None,
                    };
                    if let SkillStatus::Failed(r) = &status {
                        task.outcome = Some(Err(r.clone()));
                    }
                    if let Some(c) = w.contacts.iter_mut().find(|c| c.id == id) {
                        c.add_points(points);
                    }
                    if let Some(t) = trajectory {
                        let outcome = classify(
                            w,
                            id,
                            BeliefStage::SingleHand,
                            &t,
                            start,
                            direction,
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

/// Whether the sweeping `hand` is blocked by something its skin does not
/// feel: its wrist force (world frame) is more than
/// `skills.sweep_block_force_n` off the baseline it has while sweeping
/// without skin contact (updated here on such cycles). If so, the unit
/// direction of that difference: the way the obstacle pushes the hand.
/// Notes the start of each block.
fn wrist_blocked(
    w: &mut MissionWorld,
    hand: Hand,
    no_contact: bool,
    dt_s: f64,
) -> Option<Vector3<f64>> {
    let h = &w.observation.hands[hand];
    let force = h.pose.to_isometry().rotation * h.wrist_wrench.force;
    let tau_s = w.spec.runtime.skin_baseline_tau_s;
    let limit = w.spec.runtime.skills.sweep_block_force_n;
    let off = w.wrist_free_n[hand].map_or_else(Vector3::zeros, |b| force - b);
    let off_n = off.norm();
    let blocked = off_n > limit;
    if no_contact && !blocked {
        let b = w.wrist_free_n[hand].get_or_insert(force);
        *b += (force - *b) * (dt_s / tau_s).min(1.0);
    }
    // Noted once per stall time: backing off ends a block and the path
    // may lead into it again.
    let now = w.observation.time_s;
    if blocked
        && !w.blocked[hand]
        && now - w.block_noted_s[hand] >= w.spec.runtime.skills.sweep_stall_s
    {
        w.block_noted_s[hand] = now;
        let p = h.pose.position_m;
        w.note(format!(
            "{} hand blocked at {:?}: its wrist force is {off_n:.1} N off its free-sweep \
             baseline with no skin force (skills.sweep_block_force_n = {limit} N): backing off",
            hand.name(),
            [p.x, p.y, p.z]
        ));
    }
    w.blocked[hand] = blocked;
    blocked.then(|| off / off_n)
}

/// The points `hand`'s cells see at raw proximity above
/// `runtime.near_proximity_raw` that lie within the map's bounds, outside
/// every collision region (grown by 1 cm, as the sweep's contacts are
/// judged) and off the other hand.
fn near_unmarked(
    w: &MissionWorld,
    hand: Hand,
    regions: &[CollisionRegion],
) -> Result<Vec<Point3<f64>>, MissionError> {
    let rt = &w.spec.runtime;
    if rt.near_proximity_raw >= 1.0 {
        return Ok(Vec::new());
    }
    let obs = &w.observation.hands[hand];
    let seen = hand_near_surfaces(
        obs,
        &w.spec.perception,
        rt.near_proximity_raw,
        w.table_z_m(),
        rt.table_contact_band_m,
    )?;
    let seen = without_other_hand(
        seen,
        &w.observation.hands[hand.other()],
        w.spec.planning.hand.half_extents_m,
        rt.other_hand_margin_m,
    );
    let bounds = w.map_bounds_xy_m();
    Ok(seen
        .points_m
        .iter()
        .map(|p| Point3::from(*p))
        .filter(|p| !counts_as_marked(p, bounds, regions))
        .collect())
}

/// Whether the sweep treats point `p` as marked: beyond the map's
/// table-plane `bounds` (`[min, max]`), or within 1 cm of a collision
/// region.
fn counts_as_marked(p: &Point3<f64>, [lo, hi]: [[f64; 2]; 2], regions: &[CollisionRegion]) -> bool {
    let outside = p.x < lo[0] || p.y < lo[1] || p.x > hi[0] || p.y > hi[1];
    outside
        || regions
            .iter()
            .any(|r| (0..3).all(|a| p[a] >= r.min_m[a] - 0.01 && p[a] <= r.max_m[a] + 0.01))
}

/// A press this close to the hand's last press is the same one again, m.
const PRESS_AGAIN_M: f64 = 0.03;

/// Follows the arm's search lanes; stops and opens a contact when the hand
/// meets an object that is not already marked.
fn sweep(w: &mut MissionWorld, hand: Hand, dt_s: f64) -> Result<HandCommand, MissionError> {
    let skills = w.spec.runtime.skills.clone();
    let regions = w.map.collision_regions();
    let set = &w.contact_sets[hand];
    let set_is_empty = set.cells.is_empty();
    let cells = &w.observation.hands[hand].skin.cells;
    let mut fresh = Vec::new();
    let mut pressed = Vec::new();
    let mut force_n = 0.0;
    let mut pressed_max_n: f64 = 0.0;
    // Points beyond the map's table-plane bounds (an object pushed off the
    // workspace) are outside the search: the map cannot mark them, so as
    // fresh points they would be met as a new contact every cycle. They
    // count as marked: pressed hard they re-plan, else the stall rule.
    let bounds = w.map_bounds_xy_m();
    for (k, p) in set.cells.iter().zip(&set.points_m) {
        let p = Point3::from(*p);
        let marked = counts_as_marked(&p, bounds, &regions);
        let cell_force_n = cells.get(*k).map_or(0.0, |c| c.total_force_n().max(0.0));
        if !marked {
            fresh.push(p);
            force_n += cell_force_n;
        } else if cell_force_n >= 0.5 * skills.guard_skin_cell_force_n {
            pressed.push(p);
            pressed_max_n = f64::max(pressed_max_n, cell_force_n);
        }
    }
    // A hand that presses a marked object it should pass over, at half
    // the skills' cell guard force (the object is taller than the contacts
    // it was marked from showed, or it moved into the lanes), re-plans over
    // the map as it is now: the map has taken in the higher contacts, so
    // the new path lifts higher. Lighter touches (brushing a region's
    // margin) are left to the stall rule below.
    // At most once per `sweep_stall_s`: a new path that still presses is
    // followed (or given up by the stall rule) rather than re-planned again.
    // A press where this hand last pressed (within `PRESS_AGAIN_M`) comes
    // from the re-planned path: re-planning again would lead back there
    // again (seen: the same press every 31 s for 300 s), so the lane's
    // waypoint is given up instead, as the stall rule would.
    let now = w.observation.time_s;
    if !pressed.is_empty() && now - w.last_pass_over_s[hand] >= skills.sweep_stall_s {
        w.last_pass_over_s[hand] = now;
        let at = pressed[0];
        let again = w.last_press_m[hand].is_some_and(|p| (p - at).norm() < PRESS_AGAIN_M);
        w.last_press_m[hand] = Some(at);
        if again {
            let search = w.search.arm_mut(arm_of(hand));
            let skipped = search.next_pose().map(|n| n.translation.vector);
            search.advance();
            w.sweep_progress[hand] = (f64::INFINITY, 0.0);
            w.note(format!(
                "{} hand pressed the marked object at {:?} again after re-planning: waypoint {:?} skipped",
                hand.name(),
                [at.x, at.y, at.z],
                skipped.map(|v| [v.x, v.y, v.z])
            ));
            return Ok(STOP);
        }
        w.note(format!(
            "{} hand pressed a marked object at {:?}: re-planned over it",
            hand.name(),
            [at.x, at.y, at.z]
        ));
        return Ok(pass_over(w, hand, &pressed, None));
    }
    // Between re-plans a path that presses at the skills' cell guard is not
    // followed further into the object: the hand holds still until the
    // next re-plan or skip (pressing on, a fingertip cell went past the
    // 15 N safety limit in 26 of 400 calibrated campaign missions).
    if pressed_max_n >= skills.guard_skin_cell_force_n {
        return Ok(STOP);
    }
    if fresh.is_empty() {
        w.fresh_contact_s[hand] = 0.0;
    } else {
        w.fresh_contact_s[hand] += dt_s;
    }
    // Surfaces seen near (not touched) that are not marked: persisting
    // while the hand sweeps, they are an object it pushes along where no
    // cell is.
    let near = near_unmarked(w, hand, &regions)?;
    let encounter_cells = w.spec.perception.contact.encounter_cells;
    if near.len() > encounter_cells {
        w.near_surface_s[hand] += dt_s;
    } else {
        w.near_surface_s[hand] = 0.0;
    }
    let rt = &w.spec.runtime;
    let near_persists = w.near_surface_s[hand] >= rt.near_persist_s;
    if near_persists && fresh.len() <= encounter_cells {
        let p = w.observation.hands[hand].pose.position_m;
        w.note(format!(
            "{} hand at {:?}: {} cells have seen an unmarked surface within raw proximity {} \
             for {} s: met as an object",
            hand.name(),
            [p.x, p.y, p.z],
            near.len(),
            rt.near_proximity_raw,
            rt.near_persist_s
        ));
        fresh = near;
    }
    let rt = &w.spec.runtime;
    if near_persists
        || fresh.len() > encounter_cells
        || (!fresh.is_empty()
            && (force_n >= rt.encounter_force_n
                || w.fresh_contact_s[hand] >= rt.encounter_persist_s))
    {
        w.near_surface_s[hand] = 0.0;
        w.fresh_contact_s[hand] = 0.0;
        let v = w.observation.hands[hand].twist.linear;
        let approach = (v.norm() > 1e-4).then_some(v);
        // A pass over that does not take the hand off the object within
        // `sweep_stall_s` (its points could not be marked, or the new path
        // leads straight back) is not repeated: the object is met as new.
        let recent_pass = now - w.last_pass_over_s[hand] < skills.sweep_stall_s;
        let recognised = match w.recognise(hand, &fresh) {
            Some(Recognised::Known(_)) if recent_pass => None,
            r => r,
        };
        let id = match recognised {
            Some(Recognised::Known(id)) => {
                w.last_pass_over_s[hand] = now;
                w.note(format!(
                    "{} hand met contact {id} again: marked where it stands, passed over",
                    hand.name()
                ));
                return Ok(pass_over(w, hand, &fresh, Some(id)));
            }
            Some(Recognised::Unfinished(id)) => {
                w.note(format!(
                    "{} hand met undecided contact {id} again: taken up again",
                    hand.name()
                ));
                w.unmark_contact(id);
                if let Some(c) = w.contact_mut(id) {
                    c.add_points(fresh.iter().copied());
                    c.encounter_m = fresh;
                    c.approach_direction = approach;
                    c.hand = hand;
                    c.taken_up += 1;
                }
                id
            }
            None => {
                let id = w.contacts.len() as u32;
                let mut c = ContactState::new(id, hand, fresh);
                c.approach_direction = approach;
                w.contacts.push(c);
                id
            }
        };
        w.encounters[hand] = Some(id);
        w.arms[hand] = ArmSlot::Idle;
        return Ok(STOP);
    }
    let blocked = wrist_blocked(w, hand, set_is_empty, dt_s);
    let pose = w.observation.hands[hand].pose;
    let stall_limit_s = skills.sweep_stall_s;
    let (best_m, stalled_s) = &mut w.sweep_progress[hand];
    let other_near = w.other_hand_near[hand];
    let search = w.search.arm_mut(arm_of(hand));
    let mut skipped = None;
    let mut command = STOP;
    if other_near {
        // The other hand is within this hand's skin range (the arms'
        // regions meet, or it is pushing nearby): hold still and let it
        // move on rather than sweep into it; after `sweep_stall_s` the
        // stall rule gives the waypoint up.
        *stalled_s += dt_s;
        if *stalled_s > stall_limit_s {
            if let Some(next) = search.next_pose() {
                skipped = Some(next.translation.vector);
            }
            search.advance();
            *best_m = f64::INFINITY;
            *stalled_s = 0.0;
        }
    }
    while let Some(next) = search.next_pose().filter(|_| !other_near) {
        let target = robot_pose(&next);
        let d = crate::skills::distance_m(&pose, &target);
        if d < skills.waypoint_tolerance_m {
            search.advance();
            *best_m = f64::INFINITY;
            *stalled_s = 0.0;
            continue;
        }
        // A hand held back by something the skin does not feel makes no
        // progress: after `sweep_stall_s` the waypoint is given up.
        if d < *best_m - 0.001 {
            *best_m = d;
            *stalled_s = 0.0;
        } else {
            *stalled_s += dt_s;
        }
        if *stalled_s > stall_limit_s {
            skipped = Some(next.translation.vector);
            search.advance();
            *best_m = f64::INFINITY;
            *stalled_s = 0.0;
            continue;
        }
        if let Some(away) = blocked {
            // Back off along the force that blocks it (held still, the
            // hand kept pressing and stayed blocked): no progress, so the
            // stall rule gives the waypoint up.
            command = HandCommand::Twist(Twist::new(
                away * (0.5 * skills.sweep_speed_m_per_s),
                Vector3::zeros(),
            ));
            break;
        }
        // Lane waypoints are 1 cm apart: sweep through them at full speed.
        command = HandCommand::Twist(move_through(
            &pose,
            &target,
            skills.rotation_gain_per_s,
            skills.sweep_speed_m_per_s,
        ));
        break;
    }
    if let Some(p) = skipped {
        w.note(format!(
            "{} hand made no progress for {stall_limit_s} s; waypoint {:?} skipped",
            hand.name(),
            [p.x, p.y, p.z]
        ));
    }
    Ok(command)
}

/// The sweeping `hand` touches a known object at `points`: they are marked
/// (as contact `id`'s object, or as the marked object they lie in) and the
/// arm re-plans over the map, rising first if it must; the hand stops this
/// cycle.
fn pass_over(
    w: &mut MissionWorld,
    hand: Hand,
    points: &[Point3<f64>],
    id: Option<u32>,
) -> HandCommand {
    match id {
        Some(id) => {
            if let Some(c) = w.contact_mut(id) {
                c.add_points(points.iter().copied());
            }
            let label = w.non_target_label(id, w.spec.evidence_policy);
            w.mark_contact_at(id, points, label, false);
        }
        None => {
            // Relabel the marked object the points lie in, so that its
            // region takes in the contacts seen since it was marked.
            let objects: Vec<_> = w.map.objects().to_vec();
            for p in points {
                let Some(v) = w.map.grid().locate(p) else {
                    continue;
                };
                let flat = w.map.grid().flat(v);
                if let Some(o) = objects
                    .iter()
                    .find(|o| o.voxels().binary_search(&flat).is_ok())
                {
                    let _ = w.map.label_object(p, o.label().clone());
                    break;
                }
            }
        }
    }
    w.resume_sweep(hand);
    STOP
}

/// Classifies a finished push (or squeeze) of contact `id`, records it on
/// the contact and as a belief event; `Err(reason)` when it gave no vote.
#[allow(clippy::too_many_arguments)]
fn classify<R>(
    w: &mut MissionWorld,
    id: u32,
    stage: BeliefStage,
    trajectory: &crate::skills::Trajectory,
    start_m: nalgebra::Vector3<f64>,
    direction: nalgebra::Vector3<f64>,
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
        start_m,
        direction,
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
