//! Determinism, interrupts and the safety limits of the mission runtime on
//! the simulated robot: one seed gives bit-identical cycles and reports; an
//! interrupt mid-run ends it aborted with both hands still; a force limit,
//! the workspace box and the time limit each abort with a reason naming
//! the limit.

mod mission_common;

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

use handsight_behaviors::mission::{Mission, MissionOutcome, MissionPhase, MissionSpec};
use handsight_perception::WeightClass;
use handsight_robot::{Hand, Robot};
use handsight_sim::SimRobot;
use mission_common::*;

const LONE_CAN: &str =
    "[[object]]\nname = \"tomato_soup_can\"\nweight = \"light\"\nposition_m = [0.25, 0.15]\n";

fn mission(seed: u64, edit: impl FnOnce(&mut MissionSpec)) -> Mission<SimRobot> {
    let config = sim_config(seed);
    let scene = scene(LONE_CAN, &config);
    let robot = SimRobot::new(config, &scene).unwrap();
    let mut spec = spec("tomato_soup_can", WeightClass::Light, seed);
    edit(&mut spec);
    Mission::new(spec, robot, perfect(seed)).unwrap()
}

/// Runs to the end; one hash per cycle of everything the cycle exposed
/// (observation, command, beliefs, phase, transitions), by their exact
/// `Debug` text (floats print round-trip exact).
fn run_hashed(m: &mut Mission<SimRobot>) -> (MissionOutcome, Vec<u64>) {
    let mut hashes = Vec::new();
    loop {
        let done = m.step().unwrap();
        let r = m.cycle();
        let mut h = DefaultHasher::new();
        format!(
            "{:?}{:?}{:?}{:?}{:?}{}",
            r.observation, r.command, r.beliefs, r.phase, r.transitions, r.pushes
        )
        .hash(&mut h);
        hashes.push(h.finish());
        if let Some(o) = done {
            return (o, hashes);
        }
    }
}

#[test]
fn one_seed_twice_gives_identical_cycles_and_reports() {
    let mut a = mission(21, |_| {});
    let mut b = mission(21, |_| {});
    let (oa, ha) = run_hashed(&mut a);
    let (ob, hb) = run_hashed(&mut b);
    assert_eq!(oa, MissionOutcome::Retrieved, "{:?}", a.end_reason());
    assert_eq!(oa, ob);
    assert_eq!(ha.len(), hb.len());
    let first_diff = ha.iter().zip(&hb).position(|(x, y)| x != y);
    assert_eq!(first_diff, None, "cycles differ from cycle {first_diff:?}");
    let ra = serde_json::to_string(&a.report(0.0)).unwrap();
    let rb = serde_json::to_string(&b.report(0.0)).unwrap();
    assert_eq!(ra, rb);
    // A different seed gives a different run (noise, classifier draws).
    let mut c = mission(22, |_| {});
    let (_, hc) = run_hashed(&mut c);
    assert_ne!(ha, hc);
}

#[test]
fn an_interrupt_mid_run_aborts_and_leaves_no_hand_moving() {
    let mut m = mission(23, |_| {});
    for _ in 0..800 {
        assert_eq!(m.step().unwrap(), None);
    }
    let moving = m.cycle().observation.hands.left.twist.linear.norm()
        + m.cycle().observation.hands.right.twist.linear.norm();
    assert!(
        moving > 0.01,
        "the hands were not moving before the interrupt"
    );
    m.interrupt("interrupted by the user (Ctrl-C)");
    assert_eq!(m.step().unwrap(), Some(MissionOutcome::Aborted));
    assert_eq!(m.cycle().phase, MissionPhase::Done);
    let report = m.report(1.0);
    assert_eq!(report.outcome, MissionOutcome::Aborted);
    assert!(report.reason.contains("Ctrl-C"), "{}", report.reason);
    // Further steps keep the verdict; the hands come to rest and stay.
    assert_eq!(m.step().unwrap(), Some(MissionOutcome::Aborted));
    let robot = m.robot_mut();
    for _ in 0..50 {
        robot.step(0.01).unwrap();
    }
    let before = robot.observe().unwrap();
    for _ in 0..100 {
        robot.step(0.01).unwrap();
    }
    let after = robot.observe().unwrap();
    for hand in Hand::BOTH {
        let d = (after.hands[hand].pose.position_m - before.hands[hand].pose.position_m).norm();
        let v = after.hands[hand].twist.linear.norm();
        assert!(
            d < 0.002 && v < 0.005,
            "{hand:?} moved {d} m, moves at {v} m/s"
        );
    }
}

#[test]
fn each_safety_limit_aborts_with_a_reason_naming_it() {
    type Edit = Box<dyn Fn(&mut MissionSpec)>;
    let cases: [(&str, Edit); 3] = [
        (
            "limits.max_skin_cell_force_n",
            Box::new(|s| {
                // The skills' guard stays below the limit (a config error
                // otherwise); the sweep's first touch still crosses both.
                s.limits.max_skin_cell_force_n = 0.15;
                s.runtime.skills.guard_skin_cell_force_n = 0.1;
            }),
        ),
        (
            "workspace box",
            Box::new(|s| s.limits.workspace_max_m[0] = 0.2),
        ),
        (
            "limits.time_limit_s",
            Box::new(|s| s.limits.time_limit_s = 3.0),
        ),
    ];
    for (i, (name, edit)) in cases.into_iter().enumerate() {
        let mut m = mission(30 + i as u64, |s| edit(s));
        let outcome = run_to_end(&mut m);
        let reason = m.end_reason().unwrap_or_default().to_string();
        eprintln!("{name}: {outcome:?} after {:.2} s: {reason}", m.elapsed_s());
        assert_eq!(outcome, MissionOutcome::Aborted, "{name}: {reason}");
        assert!(reason.contains(name), "{name}: {reason}");
        if name != "limits.time_limit_s" {
            // Which skill crossed it: "..., while left hand sweeping, ...".
            assert!(reason.contains(", while "), "{name}: {reason}");
        }
        let c = m.cycle().command;
        assert_eq!(c, handsight_behaviors::skills::safe_stop(), "{name}");
    }
}

#[test]
fn a_bad_tree_or_config_is_an_error_naming_it() {
    let config = sim_config(1);
    let scene = scene(LONE_CAN, &config);
    // The error a spec is refused with.
    let refused = |s| {
        Mission::new(
            s,
            SimRobot::new(config.clone(), &scene).unwrap(),
            perfect(1),
        )
        .err()
        .unwrap()
        .to_string()
    };
    let mut s = spec("tomato_soup_can", WeightClass::Light, 1);
    s.tree_path = configs().join("trees/no_such_tree.xml");
    let e = refused(s);
    assert!(e.contains("no_such_tree.xml"), "{e}");
    let mut s = spec("tomato_soup_can", WeightClass::Light, 1);
    s.runtime.skills.sweep_speed_m_per_s = -1.0;
    let e = refused(s);
    assert!(e.contains("runtime.skills.sweep_speed_m_per_s"), "{e}");
    let mut s = spec("tomato_soup_can", WeightClass::Light, 1);
    s.runtime.skills.recentre_offset_m = f64::NAN;
    let e = refused(s);
    assert!(
        e.contains("runtime.skills.recentre_offset_m") && e.contains("(0, 0.1]"),
        "{e}"
    );
    let mut s = spec("tomato_soup_can", WeightClass::Light, 1);
    s.runtime.skills.max_recentres = 11;
    let e = refused(s);
    assert!(
        e.contains("runtime.skills.max_recentres") && e.contains("[0, 10]"),
        "{e}"
    );
    // A skill guard at or above its safety limit would leave the safety
    // layer to stop every hard press.
    let mut s = spec("tomato_soup_can", WeightClass::Light, 1);
    s.runtime.skills.guard_skin_cell_force_n = s.limits.max_skin_cell_force_n;
    let e = refused(s);
    assert!(e.contains("runtime.skills.guard_skin_cell_force_n"), "{e}");
}
