//! The sweep: an arm following its search lanes, and what stops it. A
//! fresh contact opens push-and-classify; a known object is marked and
//! flown over; a surface seen near but not touched, one riding ahead of
//! the hand, drag on its wrist (`mission::unfelt`), or a wrist blocked by
//! something the skin does not feel, stops or steps the hand too.

use handsight_robot::{EePose, Hand, HandCommand, Twist};
use nalgebra::{Point3, Vector3};

use super::safety::inside_workspace;
use super::stepping::STOP;
use super::unfelt::{counts_as_marked, drag_step, near_unmarked, riding_unmarked};
use super::world::{arm_of, ArmSlot};
use super::{ContactState, MissionError, MissionWorld, Recognised, SafetyLimits};
use crate::skills::{max_cell_force_n, move_through, robot_pose, skin_guard_away, SkillsConfig};

/// `hand`'s wrist force in the world frame, N (the hand's weight included).
pub(super) fn wrist_force_world_n(w: &MissionWorld, hand: Hand) -> Vector3<f64> {
    let h = &w.observation.hands[hand];
    h.pose.to_isometry().rotation * h.wrist_wrench.force
}

/// `hand`'s wrist force (world frame) less its free-sweep baseline, N;
/// `None` before a baseline was taken.
fn wrist_off_baseline(w: &MissionWorld, hand: Hand) -> Option<Vector3<f64>> {
    w.wrist_free_n[hand].map(|b| wrist_force_world_n(w, hand) - b)
}

/// Whether a moving `hand` presses something hard, and if so the direction
/// (unit, world) to back off along and why: a skin cell past the skills'
/// guard ([`skin_guard_away`]), or the wrist force off its free-sweep
/// baseline by more than `sweep_block_force_n` (an unskinned edge in
/// contact: seen, the hand's edge pushing the other hand's cells past
/// their 15 N limit).
pub(super) fn pressed_hard(w: &MissionWorld, hand: Hand) -> Option<(Vector3<f64>, String)> {
    let skills = &w.spec.runtime.skills;
    let h = &w.observation.hands[hand];
    if let Some(away) = skin_guard_away(h, skills) {
        return Some((
            away,
            format!(
                "a skin cell felt {:.2} N > runtime.skills.guard_skin_cell_force_n = {} N",
                max_cell_force_n(h),
                skills.guard_skin_cell_force_n
            ),
        ));
    }
    let off = wrist_off_baseline(w, hand)?;
    let off_n = off.norm();
    (off_n > skills.sweep_block_force_n).then(|| {
        (
            off / off_n,
            format!(
                "its wrist force is {off_n:.1} N off its free-sweep baseline \
                 (runtime.skills.sweep_block_force_n = {} N)",
                skills.sweep_block_force_n
            ),
        )
    })
}

/// Whether the sweeping `hand` is blocked by something its skin does not
/// feel: its wrist force (world frame) is more than
/// `skills.sweep_block_force_n` off the baseline it has while sweeping
/// without skin contact (updated here on such cycles, from readings within
/// `runtime.wrist_tare_outlier_n` of it). If so, the unit
/// direction of that difference: the way the obstacle pushes the hand.
/// Notes the start of each block.
fn wrist_blocked(
    w: &mut MissionWorld,
    hand: Hand,
    no_contact: bool,
    dt_s: f64,
) -> Option<Vector3<f64>> {
    let force = wrist_force_world_n(w, hand);
    let tau_s = w.spec.runtime.skin_baseline_tau_s;
    let limit = w.spec.runtime.skills.sweep_block_force_n;
    let off = wrist_off_baseline(w, hand).unwrap_or_else(Vector3::zeros);
    let off_n = off.norm();
    let blocked = off_n > limit;
    // A reading off the baseline by more than the tare's outlier bound is
    // something pushing, not the free hand: a slow push the baseline
    // followed would hide the block, and when it let go the hand read
    // blocked by nothing and backed off to the workspace's edge (seen:
    // the two hands pressing 12 to 16 N on each other's bare edges, the
    // right one then pinned at the edge for 500 s, skipping a waypoint
    // every 3 s until the time limit).
    let free = off_n <= w.spec.runtime.wrist_tare_outlier_n;
    if no_contact && free {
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
        let p = w.observation.hands[hand].pose.position_m;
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

/// How far a blocked sweeping hand backs off, m.
const BACK_OFF_M: f64 = 0.01;

/// A backing-off hand stops this far inside the workspace box, m.
const BACK_OFF_MARGIN_M: f64 = 0.02;

/// A press this close to the hand's last press is the same one again, m.
const PRESS_AGAIN_M: f64 = 0.03;

/// Follows the arm's search lanes; stops and opens a contact when the hand
/// meets an object that is not already marked.
pub(super) fn sweep(
    w: &mut MissionWorld,
    hand: Hand,
    dt_s: f64,
) -> Result<HandCommand, MissionError> {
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
    let riding = riding_unmarked(w, hand, &regions);
    let rides = !riding.is_empty() && !near_persists && fresh.len() <= encounter_cells;
    if rides {
        let p = w.observation.hands[hand].pose.position_m;
        w.note(format!(
            "{} hand at {:?}: {} cells ahead have seen an unmarked surface keep its distance \
             for {} s while the hand advanced: met as an object it pushes",
            hand.name(),
            [p.x, p.y, p.z],
            riding.len(),
            w.spec.runtime.riding_persist_s
        ));
        fresh = riding;
    }
    let rt = &w.spec.runtime;
    if near_persists
        || rides
        || fresh.len() > encounter_cells
        || (!fresh.is_empty()
            && (force_n >= rt.encounter_force_n
                || w.fresh_contact_s[hand] >= rt.encounter_persist_s))
    {
        w.near_surface_s[hand] = 0.0;
        w.fresh_contact_s[hand] = 0.0;
        w.riding[hand].reset();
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
    // A cell pressed past the skills' guard by what the sweep does not
    // take as an object (the other hand, seen and left out; something
    // under a rising hand) backs the hand off as a wrist block does
    // (pressing on, or holding still while the other hand moved into it,
    // a cell went past the 15 N safety limit in 3 of 200 learned missions).
    let skin_pressed = skin_guard_away(&w.observation.hands[hand], &skills);
    let blocked = wrist_blocked(w, hand, set_is_empty, dt_s).or(skin_pressed);
    if let Some(step) = drag_step(w, hand, set_is_empty && blocked.is_none()) {
        w.backing_off[hand] = Some(step);
    }
    let pose = w.observation.hands[hand].pose;
    let limits = &w.spec.limits;
    let mut backing = w.backing_off[hand];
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
        if let Some(away) = skin_pressed {
            command = back_off(away, &skills);
        } else if let Some(b) = backing {
            // A back-off under way goes on (one away from the other
            // hand, after a path up stalled against it, most of all).
            (command, backing) = back_off_step(b, &pose, limits, &skills, dt_s);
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
        // Back off along the force that blocks it (held still, the hand
        // kept pressing and stayed blocked) for `BACK_OFF_M` whatever the
        // force does meanwhile (backing off one cycle at a time, the hand
        // swept on at full speed whenever the force dipped under the
        // limit and so drove on into what blocked it), and never out of
        // the workspace: no progress, so the stall rule gives the
        // waypoint up.
        if let Some(away) = blocked {
            if backing.is_none() {
                backing = Some((away, BACK_OFF_M));
            }
        }
        if let Some(b) = backing {
            (command, backing) = back_off_step(b, &pose, limits, &skills, dt_s);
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
    w.backing_off[hand] = backing;
    if let Some(p) = skipped {
        w.note(format!(
            "{} hand made no progress for {stall_limit_s} s; waypoint {:?} skipped",
            hand.name(),
            [p.x, p.y, p.z]
        ));
    }
    Ok(command)
}

/// One cycle of a back-off `(away, left_m)` (unit direction, world; the
/// distance still to go, m) from `pose`: the command and what is left of
/// it. It stops `BACK_OFF_MARGIN_M` inside the workspace box.
fn back_off_step(
    (away, left_m): (Vector3<f64>, f64),
    pose: &EePose,
    limits: &SafetyLimits,
    skills: &SkillsConfig,
    dt_s: f64,
) -> (HandCommand, Option<(Vector3<f64>, f64)>) {
    let step_m = 0.5 * skills.sweep_speed_m_per_s * dt_s;
    let ahead = Point3::from(pose.position_m + away * (step_m + BACK_OFF_MARGIN_M));
    if inside_workspace(&ahead, limits, 0.0) {
        let rest = (left_m > step_m).then_some((away, left_m - step_m));
        (back_off(away, skills), rest)
    } else {
        (STOP, None)
    }
}

/// Backing off along `away` (unit, world) at half the sweep speed.
pub(super) fn back_off(away: Vector3<f64>, skills: &SkillsConfig) -> HandCommand {
    HandCommand::Twist(Twist::new(
        away * (0.5 * skills.sweep_speed_m_per_s),
        Vector3::zeros(),
    ))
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
