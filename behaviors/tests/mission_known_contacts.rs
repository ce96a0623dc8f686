//! The rules behind issue 8's mission fixes, on the mission world of a
//! simulated run that has not stepped: an object a sweep meets again is
//! recognised by its estimated centre (a decided one is passed over, an
//! undecided one taken up, never pushed and classified as new); centre
//! estimates stay on the table; a candidate whose verification failed
//! before classifying it stays undecided for a second try; the
//! end-of-search revisit ranks contacts by the target's probability; going
//! round or grasping a contact, its own object's marks are no obstacles;
//! and a note the tree's retries repeat at once is kept once.

mod mission_common;

use handsight_behaviors::mission::{ContactState, Mission, MissionWorld, PushRecord, Recognised};
use handsight_perception::{
    ClassVote, Label, Posterior, Vote, WeightClass, OBJECT_CLASSES, WEIGHT_CLASSES,
};
use handsight_planning::{CollisionRegion, ObjectId, ObjectLabel, TactileFrame};
use handsight_robot::Hand;
use handsight_sim::SimRobot;
use mission_common::*;
use nalgebra::{Point3, Vector3};

fn mission() -> Mission<SimRobot> {
    let seed = 3;
    let config = sim_config(seed);
    let scene = scene(
        "[[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [0.25, -0.15]\n",
        &config,
    );
    let robot = SimRobot::new(config, &scene).unwrap();
    Mission::new(
        spec("tomato_soup_can", WeightClass::Light, seed),
        robot,
        perfect(seed),
    )
    .unwrap()
}

/// A push along +x whose windows all say `object`/`weight` at `confidence`
/// (the rest of the mass spread evenly).
fn push(object: usize, weight: WeightClass, confidence: f64) -> PushRecord {
    let mut p = Posterior {
        object: [(1.0 - confidence) / (OBJECT_CLASSES - 1) as f64; OBJECT_CLASSES],
        weight: [(1.0 - confidence) / (WEIGHT_CLASSES - 1) as f64; WEIGHT_CLASSES],
    };
    p.object[object] = confidence;
    p.weight[weight.index()] = confidence;
    let vote = |class| ClassVote {
        class,
        confidence,
        votes: 3,
        windows: 3,
    };
    PushRecord {
        hand: Some(Hand::Right),
        start_m: Vector3::new(0.15, -0.15, 0.06),
        direction: Vector3::x(),
        surface_normal: None,
        posteriors: vec![p; 3],
        vote: Vote {
            object: vote(object),
            weight: vote(weight.index()),
        },
    }
}

/// A contact met at points around `(x, y)` with the given pushes.
fn contact(w: &mut MissionWorld, x: f64, y: f64, pushes: Vec<PushRecord>) -> u32 {
    let id = w.contacts.len() as u32;
    let points = (0..20)
        .map(|k| Point3::new(x, y + 0.002 * k as f64, 0.06))
        .collect();
    let mut c = ContactState::new(id, Hand::Right, points);
    c.pushes = pushes;
    w.contacts.push(c);
    id
}

fn points_at(x: f64, y: f64) -> Vec<Point3<f64>> {
    (0..8)
        .map(|k| Point3::new(x, y + 0.003 * k as f64, 0.06))
        .collect()
}

#[test]
fn a_decided_object_met_again_beside_its_marked_side_is_recognised_not_new() {
    let m = mission();
    let mut w = m.world().lock();
    let mug = class_of("mug");
    // Pushed along +x at x = 0.20: its centre is estimated 4 cm further in.
    let id = contact(
        &mut w,
        0.20,
        -0.15,
        vec![push(mug, WeightClass::Light, 0.97)],
    );
    let centre = w.contact_centre_m(id).unwrap();
    assert!((centre.x - 0.24).abs() < 1e-9, "{centre:?}");
    // The far side of the mug, met by the other hand.
    assert_eq!(
        w.recognise(Hand::Left, &points_at(0.28, -0.15)),
        Some(Recognised::Known(id))
    );
    // Another object 20 cm away is new.
    assert_eq!(w.recognise(Hand::Left, &points_at(0.28, 0.10)), None);
}

#[test]
fn an_undecided_contact_met_again_is_taken_up_and_one_out_of_pushes_is_passed_over() {
    let m = mission();
    let mut w = m.world().lock();
    let mug = class_of("mug");
    let low = contact(
        &mut w,
        0.20,
        -0.15,
        vec![push(mug, WeightClass::Light, 0.6)],
    );
    assert!(w.is_unfinished(low));
    assert_eq!(
        w.recognise(Hand::Left, &points_at(0.27, -0.15)),
        Some(Recognised::Unfinished(low))
    );
    // Four pushes (the first and three re-pushes), still below tau_cls:
    // decided as it is, never pushed a fifth time.
    let spent = contact(
        &mut w,
        0.20,
        0.15,
        vec![push(mug, WeightClass::Light, 0.6); 4],
    );
    assert!(!w.is_unfinished(spent));
    assert_eq!(
        w.recognise(Hand::Left, &points_at(0.27, 0.15)),
        Some(Recognised::Known(spent))
    );
}

/// A contact whose one push named the light can at 0.95, taken for the
/// target, with one verification started.
fn candidate(w: &mut MissionWorld) -> u32 {
    let can = class_of("tomato_soup_can");
    let id = contact(w, 0.20, -0.15, vec![push(can, WeightClass::Light, 0.95)]);
    let c = w.contact_mut(id).unwrap();
    c.taken_as_target = true;
    c.verification_attempts = 1;
    id
}

#[test]
fn a_candidate_whose_verification_never_classified_it_stays_undecided_for_a_second_try() {
    let m = mission();
    let mut w = m.world().lock();
    let id = candidate(&mut w);
    assert!(w.is_unfinished(id), "one failed verification: undecided");
    w.contact_mut(id).unwrap().verification_attempts = 2;
    assert!(!w.is_unfinished(id), "out of verifications");
    // A verification that rejected it decides it at once.
    w.contact_mut(id).unwrap().verification_attempts = 1;
    w.contact_mut(id).unwrap().verification = Some(push(class_of("mug"), WeightClass::Light, 0.9));
    assert!(!w.is_unfinished(id));
}

#[test]
fn a_verification_names_the_target_only_at_its_threshold_and_else_leaves_it_undecided() {
    let m = mission();
    let mut w = m.world().lock();
    let can = class_of("tomato_soup_can");
    let id = candidate(&mut w);
    assert!(!w.verification_names_target(id, 0.9), "not verified yet");
    // The squeeze names the can, but at 0.6 (the spec's policy is the
    // paper's: the squeeze's own vote).
    w.contact_mut(id).unwrap().verification = Some(push(can, WeightClass::Light, 0.6));
    assert!(!w.verification_names_target(id, 0.9));
    assert!(w.verification_names_target(id, 0.6));
    assert!(
        w.is_unfinished(id),
        "an unconfident target: verified again later"
    );
    // The right object but the wrong weight is not the target at any confidence.
    w.contact_mut(id).unwrap().verification = Some(push(can, WeightClass::Heavy, 0.99));
    assert!(!w.verification_names_target(id, 0.5));
}

#[test]
fn centre_estimates_stay_on_the_table() {
    let m = mission();
    let mut w = m.world().lock();
    let mug = class_of("mug");
    // Contact points past the map's front edge (x < 0), pushed along -x.
    let id = contact(
        &mut w,
        -0.01,
        0.0,
        vec![push(mug, WeightClass::Light, 0.97)],
    );
    w.contact_mut(id).unwrap().pushes[0].direction = -Vector3::x();
    let [lo, hi] = w.map_bounds_xy_m();
    let c = w.contact_centre_m(id).unwrap();
    assert!(
        c.x >= lo[0] && c.x <= hi[0] && c.y >= lo[1] && c.y <= hi[1],
        "{c:?}"
    );
}

#[test]
fn the_target_probability_ranks_a_misread_target_above_a_plain_non_target() {
    let m = mission();
    let mut w = m.world().lock();
    let target = Label::new(class_of("tomato_soup_can"), WeightClass::Light).unwrap();
    let mug = class_of("mug");
    let plain = contact(
        &mut w,
        0.20,
        -0.15,
        vec![push(mug, WeightClass::Light, 0.95)],
    );
    // Read as a mug, but with a third of the object mass on the can.
    let mut misread = push(mug, WeightClass::Light, 0.6);
    for p in &mut misread.posteriors {
        p.object.fill(0.1 / (OBJECT_CLASSES - 2) as f64);
        p.object[mug] = 0.6;
        p.object[target.object] = 0.3;
    }
    let doubt = contact(&mut w, 0.20, 0.15, vec![misread]);
    let fusion = w.spec.perception.fusion.clone();
    let p_plain = w
        .contact(plain)
        .unwrap()
        .target_probability(&target, &fusion);
    let p_doubt = w
        .contact(doubt)
        .unwrap()
        .target_probability(&target, &fusion);
    assert!(p_doubt > 10.0 * p_plain, "{p_doubt} vs {p_plain}");
}

/// Marks an object standing at `(x, y)`, `2 half` across (m), in the map
/// (its four faces felt), for contact `id`.
fn mark_box(w: &mut MissionWorld, id: u32, (x, y): (f64, f64), half: [f64; 2]) -> ObjectId {
    let table = w.table_z_m();
    let mut contacts = Vec::new();
    for i in -10..=10 {
        for k in 0..4 {
            let u = i as f64 / 10.0;
            let z = table + 0.01 + 0.02 * k as f64;
            contacts.extend([
                Point3::new(x + u * half[0], y - half[1], z),
                Point3::new(x + u * half[0], y + half[1], z),
                Point3::new(x - half[0], y + u * half[1], z),
                Point3::new(x + half[0], y + u * half[1], z),
            ]);
        }
    }
    w.map
        .integrate(&[TactileFrame {
            contacts,
            ..Default::default()
        }])
        .unwrap();
    let label = ObjectLabel {
        class: "mug".into(),
        confidence: 0.95,
        is_target: false,
    };
    let seed = Point3::new(x - half[0], y, table + 0.03);
    assert!(w.mark_contact_at(id, &[seed], label, false));
    w.contact(id).unwrap().marks[0]
}

#[test]
fn obstacles_to_a_contact_leave_out_its_own_object_and_keep_its_neighbours() {
    let m = mission();
    let mut w = m.world().lock();
    let mug = class_of("mug");
    // Pushed along +x at x = 0.20: its centre is estimated at (0.24, -0.15).
    let here = contact(
        &mut w,
        0.20,
        -0.15,
        vec![push(mug, WeightClass::Light, 0.6)],
    );
    let other = contact(
        &mut w,
        0.31,
        0.10,
        vec![push(mug, WeightClass::Light, 0.97)],
    );
    let stale = contact(
        &mut w,
        0.22,
        -0.02,
        vec![push(mug, WeightClass::Light, 0.97)],
    );
    // Its own mark where it stood before a push moved it 25 cm.
    let own = mark_box(&mut w, here, (0.10, 0.10), [0.03, 0.03]);
    let neighbour = mark_box(&mut w, other, (0.34, 0.10), [0.03, 0.03]);
    // Another contact's mark reaching over this object's centre, though
    // its own centre is 11 cm away.
    let same = mark_box(&mut w, stale, (0.24, -0.02), [0.02, 0.13]);
    let objects = |regions: &[CollisionRegion]| {
        let mut o: Vec<ObjectId> = regions.iter().filter_map(|r| r.object).collect();
        o.sort();
        o
    };
    let sorted = |mut v: Vec<ObjectId>| {
        v.sort();
        v
    };
    let centre = w.contact_centre_m(here).unwrap();
    assert!((centre.x - 0.24).abs() < 1e-9, "{centre:?}");
    let same_centre = w.map.object_bounds(same).unwrap().centre_m();
    assert!((same_centre.y - centre.y).abs() > 0.07, "{same_centre:?}");
    assert_eq!(
        objects(&w.obstacles_to(here, Some(&centre), 0.0)),
        vec![neighbour]
    );
    // Without a centre only its own marks are left out.
    assert_eq!(
        objects(&w.obstacles_to(here, None, 0.0)),
        sorted(vec![neighbour, same])
    );
    // From the neighbour, this contact's object is an obstacle.
    let far = w.contact_centre_m(other).unwrap();
    assert_eq!(
        objects(&w.obstacles_to(other, Some(&far), 0.0)),
        sorted(vec![own, same])
    );
    // The margin grows every region kept.
    let grown = w.obstacles_to(here, Some(&centre), 0.02);
    let bare = w.obstacles_to(here, Some(&centre), 0.0);
    assert!((grown[0].min_m.x - (bare[0].min_m.x - 0.02)).abs() < 1e-12);
    assert!((grown[0].max_m.y - (bare[0].max_m.y + 0.02)).abs() < 1e-12);
}

#[test]
fn a_note_repeated_at_the_same_time_is_kept_once() {
    let m = mission();
    let mut w = m.world().lock();
    let before = w.notes.len();
    for _ in 0..3 {
        w.note("re-push of contact 4: none planned");
    }
    w.note("re-push of contact 5: none planned");
    w.note("re-push of contact 4: none planned");
    assert_eq!(w.notes.len(), before + 3, "{:#?}", w.notes);
}
