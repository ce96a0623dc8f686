//! The push and verification-squeeze skills on the simulated robot: a push
//! moves a can about 5 cm and records a classifiable trajectory; a squeeze
//! brings both palms onto a box at the 0.3 N contact threshold and records
//! both hands.

use std::path::PathBuf;

use handsight_behaviors::skills::{
    robot_orientation, GraspLiftHold, LoadWindow, PathFollower, PushSkill, SkillStatus,
    SkillsConfig, VerificationSqueeze,
};
use handsight_control::ControlConfig;
use handsight_perception::{RepresentationConfig, WeightClass as Class, WindowingConfig, CELLS};
use handsight_robot::{Command, EePose, Hand, HandCommand, PerHand, Robot};
use handsight_sim::{Catalogue, ObjectShape, Placement, Scene, SimConfig, SimRobot, WeightClass};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

const DT_S: f64 = 0.01;

fn configs() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs")
}

fn can_scene(config: &SimConfig, weight: &str) -> Scene {
    let catalogue = Catalogue::load(&configs().join("objects.toml")).unwrap();
    Scene::parse(
        &format!("[[object]]\nname = \"tomato_soup_can\"\nweight = \"{weight}\"\nposition_m = [0.25, 0.2]\n"),
        "can.toml",
        &catalogue,
        config.scene_area(),
    )
    .unwrap()
}

fn yaw(rad: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rad)
}

/// Steps the robot with `f` giving the command, until `f` says stop or
/// `max_s` passes; returns the simulated time used.
/// One 8 x `width_m` x 10 cm box centred at (0.3, 0) m, unturned.
fn box_at_x_0_3(weight: WeightClass, mass_kg: f64, width_m: f64, friction: f64) -> Scene {
    Scene {
        placements: vec![Placement {
            name: "test_box".into(),
            weight,
            mass_kg,
            shape: ObjectShape::Box {
                size_m: [0.08, width_m, 0.1],
            },
            friction,
            position_m: [0.3, 0.0],
            yaw_rad: 0.0,
        }],
    }
}

/// The squeeze's hand orientations: the left palm faces -y (planner yaw
/// -90 degrees), the right +y.
fn palms_facing_each_other() -> (UnitQuaternion<f64>, UnitQuaternion<f64>) {
    (
        robot_orientation(&yaw(-std::f64::consts::FRAC_PI_2)),
        robot_orientation(&yaw(std::f64::consts::FRAC_PI_2)),
    )
}

fn drive(
    robot: &mut SimRobot,
    max_s: f64,
    mut f: impl FnMut(&handsight_robot::Observation) -> Option<Command>,
) -> f64 {
    let mut t = 0.0;
    while t < max_s {
        let obs = robot.observe().unwrap();
        let Some(cmd) = f(&obs) else { break };
        robot.command(&cmd).unwrap();
        robot.step(DT_S).unwrap();
        t += DT_S;
    }
    t
}

/// Steps `squeeze` on `robot` until it finishes or `max_s` passes;
/// returns the time used and each hand's peak skin cell force, N.
fn run_squeeze(
    robot: &mut SimRobot,
    squeeze: &mut VerificationSqueeze,
    max_s: f64,
) -> (f64, PerHand<f64>) {
    let repr = RepresentationConfig::default();
    let mut peak_n = PerHand::new(0.0, 0.0);
    let used = drive(robot, max_s, |obs| {
        for hand in Hand::BOTH {
            peak_n[hand] = f64::max(
                peak_n[hand],
                handsight_behaviors::skills::max_cell_force_n(&obs.hands[hand]),
            );
        }
        let cmd = squeeze.step(obs, DT_S, &repr).unwrap();
        (!squeeze.status().is_finished()).then_some(Command {
            hands: cmd,
            gripper_width_m: None,
        })
    });
    (used, peak_n)
}

/// Pushes a can of `weight` 5 cm along +x with the left hand; returns the
/// finished skill and how far the can moved.
fn push_can(weight: &str) -> (PushSkill, f64) {
    push_can_with(weight, SkillsConfig::default())
}

fn push_can_with(weight: &str, skills: SkillsConfig) -> (PushSkill, f64) {
    let config = SimConfig::with_seed(11);
    let scene = can_scene(&config, weight);
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let control = ControlConfig::default();
    let repr = RepresentationConfig::default();
    // To 5 mm short of the can's face, palm forward (planner yaw 0).
    let face_x = 0.25 - 0.0335;
    let start = Isometry3::from_parts(
        Translation3::new(face_x - 0.015 - 0.005, 0.2, 0.065),
        robot_orientation(&yaw(0.0)),
    );
    let mut path = PathFollower::new(vec![start], skills.transit_speed_m_per_s);
    drive(&mut robot, 6.0, |obs| {
        let twist = path.step(&obs.hands.left.pose, &skills);
        let mut c = Command::hold();
        c.hands.left = HandCommand::Twist(twist);
        (!path.is_done()).then_some(c)
    });
    assert!(path.is_done(), "the hand did not reach the can");
    let can_before = robot.ground_truth().objects[0].pose.translation.x;
    let mut push = PushSkill::new(Hand::Left, Vector3::x(), &control.push, &skills).unwrap();
    let used = drive(&mut robot, 10.0, |obs| {
        let cmd = push.step(obs, DT_S, &repr).unwrap();
        let mut c = Command::hold();
        c.hands.left = cmd;
        (!push.status().is_finished()).then_some(c)
    });
    assert_eq!(push.status(), &SkillStatus::Succeeded, "after {used} s");
    let moved = robot.ground_truth().objects[0].pose.translation.x - can_before;
    let frames = push.trajectory().frames().len();
    eprintln!(
        "push {weight}: {used:.2} s, can moved {moved:.4} m, {frames} frames, peak {:.2} N, blocked {}",
        push.peak_contact_force_n(),
        push.blocked()
    );
    if push.guard().is_some() {
        return (push, moved);
    }
    let windows = WindowingConfig::default().count(frames);
    assert!(windows >= 2, "{frames} frames give {windows} windows");
    let mask = push.trajectory().hand_mask();
    assert!(mask[..CELLS / 2].iter().all(|m| *m) && mask[CELLS / 2..].iter().all(|m| !*m));
    assert_eq!(push.trajectory().hands(), vec![Hand::Left]);
    assert!(push.peak_contact_force_n() < control.push.force_limit_n);
    (push, moved)
}

#[test]
fn a_push_moves_a_light_can_about_5cm_and_records_a_classifiable_trajectory() {
    let (push, moved) = push_can("light");
    assert!(moved > 0.025 && moved < 0.06, "can moved {moved} m");
    assert!(!push.blocked());
    assert!(push.peak_contact_force_n() > 0.1);
}

#[test]
fn a_heavy_can_holds_the_force_limited_push_back_and_the_push_still_ends() {
    // The blocked-push force D_x * v (60 N s/m * 2.5 cm/s = 1.5 N) is less
    // than table friction on 349 g: the hand stops, the push ends on time.
    let (push, moved) = push_can("heavy");
    assert!(push.blocked());
    assert!(moved.abs() < 0.01, "can moved {moved} m");
    assert!(push.peak_contact_force_n() > 1.0);
}

#[test]
fn a_push_stops_pressing_at_the_skills_cell_guard_below_the_safety_limit() {
    // A guard below what the push's contact needs (the can is pushed at a
    // few newtons on a cell): the push ends there, cut short, and backs off.
    let skills = SkillsConfig {
        guard_skin_cell_force_n: 0.15,
        ..SkillsConfig::default()
    };
    let (push, moved) = push_can_with("light", skills);
    assert_eq!(push.status(), &SkillStatus::Succeeded);
    assert!(push.blocked(), "the push was not cut short");
    let why = push.guard().unwrap_or_default();
    assert!(why.contains("guard_skin_cell_force_n"), "{why}");
    assert!(moved < 0.02, "can moved {moved} m");
}

#[test]
fn a_squeeze_hand_that_touches_something_on_its_way_stops_instead_of_driving_on() {
    let config = SimConfig::with_seed(13);
    let scene = box_at_x_0_3(WeightClass::Heavy, 2.0, 0.08, 0.8);
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let skills = SkillsConfig::default();
    let control = ControlConfig::default();
    let (left_q, right_q) = palms_facing_each_other();
    let at = |y: f64, q| Isometry3::from_parts(Translation3::new(0.3, y, 0.065), q);
    let obs = robot.observe().unwrap();
    let start = PerHand::new(obs.hands.left.pose, obs.hands.right.pose);
    // The left hand's way runs through the box (a grasp planned from a
    // cloud that put the box elsewhere), then back to its pre-touch pose.
    let paths = PerHand::new(
        vec![at(0.15, left_q), at(-0.15, left_q), at(0.09, left_q)],
        vec![at(-0.15, right_q), at(-0.09, right_q)],
    );
    let mut squeeze = VerificationSqueeze::new(
        paths,
        PerHand::new(-Vector3::y(), Vector3::y()),
        &control.grasp_closing,
        &skills,
        start,
    )
    .unwrap();
    let (used, peak) = run_squeeze(&mut robot, &mut squeeze, 30.0);
    let peak_n = peak.left;
    let status = squeeze.status().clone();
    eprintln!("squeeze through a box: {status:?} after {used:.2} s, peak cell {peak_n:.2} N");
    let SkillStatus::Failed(why) = status else {
        panic!("the squeeze did not stop: {status:?}");
    };
    assert!(why.contains("touched something"), "{why}");
    let limit = handsight_behaviors::mission::SafetyLimits::default().max_skin_cell_force_n;
    assert!(peak_n < limit / 2.0, "peak {peak_n} N");
    // What it touched is told, for the grasp to be planned around: the
    // pressed cells lie on the left hand's leading side, at the box's +y
    // face (0.08 x 0.08 m, centred at x 0.3, y 0), within a cell's reach.
    let touch = squeeze.approach_touch().expect("the touch is recorded");
    assert_eq!(touch.hand, Hand::Left);
    assert!(!touch.points_m.is_empty());
    for p in &touch.points_m {
        assert!(
            (p.x - 0.3).abs() < 0.06 && (p.y - 0.04).abs() < 0.015 && p.z < 0.12,
            "{p}"
        );
    }
}

#[test]
fn a_squeeze_with_nothing_between_the_palms_stops_before_the_hands_press_each_other() {
    // The grasp's centre is where no object is (a pushed object's centre
    // estimated wrong): closing, the palms would meet and the skin would
    // take the other hand for the object.
    let config = SimConfig::with_seed(14);
    let mut robot = SimRobot::new(config, &Scene::default()).unwrap();
    let skills = SkillsConfig::default();
    let control = ControlConfig::default();
    let (left_q, right_q) = palms_facing_each_other();
    let at = |y: f64, q| Isometry3::from_parts(Translation3::new(0.3, y, 0.065), q);
    let obs = robot.observe().unwrap();
    let start = PerHand::new(obs.hands.left.pose, obs.hands.right.pose);
    let paths = PerHand::new(
        vec![at(0.12, left_q), at(0.07, left_q)],
        vec![at(-0.12, right_q), at(-0.07, right_q)],
    );
    let palm_offset_m = 0.015;
    let mut squeeze = VerificationSqueeze::new(
        paths,
        PerHand::new(-Vector3::y(), Vector3::y()),
        &control.grasp_closing,
        &skills,
        start,
    )
    .unwrap()
    .with_centre(Point3::new(0.3, 0.0, 0.065), palm_offset_m);
    let (used, peak) = run_squeeze(&mut robot, &mut squeeze, 60.0);
    let peak_n = peak.left.max(peak.right);
    let status = squeeze.status().clone();
    eprintln!("squeeze on nothing: {status:?} after {used:.2} s, peak cell {peak_n:.2} N");
    let SkillStatus::Failed(why) = status else {
        panic!("the squeeze did not stop: {status:?}");
    };
    assert!(why.contains("nothing between the palms"), "{why}");
    assert!(squeeze.trajectory().frames().is_empty());
    // Stopped a palm's thickness short of the centre: the palms never met.
    let obs = robot.observe().unwrap();
    let gap_m = obs.hands.left.pose.position_m.y - obs.hands.right.pose.position_m.y;
    assert!(gap_m > 2.0 * palm_offset_m, "origins {gap_m} m apart");
    assert!(peak_n < skills.approach_touch_force_n, "peak {peak_n} N");
}

/// A squeeze with both palms at x = `x_m`, 6.5 cm up, coming in along y
/// (the left from +y) to a gap short of an object `half_width_m` wide
/// either side of y = 0, its centre check there.
fn squeeze_along_y(
    robot: &mut SimRobot,
    x_m: f64,
    half_width_m: f64,
    skills: &SkillsConfig,
) -> VerificationSqueeze {
    let control = ControlConfig::default();
    let gap = half_width_m + 0.015 + skills.pre_touch_gap_m;
    let (left_q, right_q) = palms_facing_each_other();
    let at = |y: f64, q| Isometry3::from_parts(Translation3::new(x_m, y, 0.065), q);
    let obs = robot.observe().unwrap();
    let start = PerHand::new(obs.hands.left.pose, obs.hands.right.pose);
    let paths = PerHand::new(
        vec![at(gap + 0.05, left_q), at(gap, left_q)],
        vec![at(-gap - 0.05, right_q), at(-gap, right_q)],
    );
    VerificationSqueeze::new(
        paths,
        PerHand::new(-Vector3::y(), Vector3::y()),
        &control.grasp_closing,
        skills,
        start,
    )
    .unwrap()
    .with_centre(Point3::new(x_m, 0.0, 0.065), 0.015)
}

/// Squeezes an 8 cm wide box of `mass_kg` at (0.3, 0) between both palms,
/// closing along -y (left) and +y (right); the squeeze has succeeded.
/// Returns the robot, the squeeze (still holding) and the time it took.
fn squeezed_box(mass_kg: f64) -> (SimRobot, VerificationSqueeze, f64) {
    let config = SimConfig::with_seed(12);
    let half_width = 0.04;
    let scene = box_at_x_0_3(WeightClass::Medium, mass_kg, 2.0 * half_width, 0.5);
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let skills = SkillsConfig::default();
    // The box is where the grasp's centre is: the centre check never fires.
    let mut squeeze = squeeze_along_y(&mut robot, 0.3, half_width, &skills);
    let (used, _) = run_squeeze(&mut robot, &mut squeeze, 30.0);
    assert_eq!(squeeze.status(), &SkillStatus::Succeeded, "after {used} s");
    (robot, squeeze, used)
}

#[test]
fn a_verification_squeeze_touches_a_box_with_both_palms_and_records_both_hands() {
    let (mut robot, mut squeeze, used) = squeezed_box(0.2);
    let repr = RepresentationConfig::default();
    let frames = squeeze.trajectory().frames().len();
    let f = squeeze.contact_force_n();
    eprintln!(
        "squeeze: {used:.2} s, {frames} frames, contact {:.3} / {:.3} N",
        f.left, f.right
    );
    assert!(WindowingConfig::default().count(frames) >= 1);
    assert!(squeeze.trajectory().hand_mask().iter().all(|m| *m));
    assert_eq!(squeeze.trajectory().hands(), vec![Hand::Left, Hand::Right]);
    // The box's face is as wide as the palms: nothing to re-centre on.
    let obs = robot.observe().unwrap();
    assert!(!squeeze.recentre(&obs), "{:?}", squeeze.recentres());
    // Holding on, both palms press the box, gently: around the 0.3 N
    // threshold, far below the limit (ground truth, averaged over 0.5 s).
    let mut pressed = PerHand::new(0.0, 0.0);
    let steps = 50;
    for _ in 0..steps {
        let obs = robot.observe().unwrap();
        let hands = squeeze.step(&obs, DT_S, &repr).unwrap();
        robot
            .command(&Command {
                hands,
                gripper_width_m: None,
            })
            .unwrap();
        robot.step(DT_S).unwrap();
        let truth = robot.ground_truth();
        for hand in Hand::BOTH {
            pressed[hand] += truth.hand_contacts_n[hand]
                .iter()
                .map(|(_, f)| f)
                .sum::<f64>()
                / steps as f64;
        }
    }
    eprintln!(
        "held with {:.3} / {:.3} N (truth)",
        pressed.left, pressed.right
    );
    for hand in Hand::BOTH {
        assert!(
            pressed[hand] > 0.05 && pressed[hand] < 3.0,
            "{hand:?} presses {} N",
            pressed[hand]
        );
    }
    // Squeezing gently does not shove the box off its place.
    let moved =
        robot.ground_truth().objects[0].pose.translation.vector - Vector3::new(0.3, 0.0, 0.05);
    assert!(moved.xy().norm() < 0.02, "box moved {moved:?}");
    let _ = EePose::identity();
}

/// Squeezes a medium tomato soup can (6.6 cm across) standing at (0.3, 0)
/// with both palms closing along y, their middles `off_m` along x from the
/// can's axis; returns the finished squeeze and the robot.
fn squeeze_can_off_centre(off_m: f64, skills: &SkillsConfig) -> (VerificationSqueeze, SimRobot) {
    let config = SimConfig::with_seed(21);
    let catalogue = Catalogue::load(&configs().join("objects.toml")).unwrap();
    let scene = Scene::parse(
        "[[object]]\nname = \"tomato_soup_can\"\nweight = \"medium\"\nposition_m = [0.3, 0.0]\n",
        "can.toml",
        &catalogue,
        config.scene_area(),
    )
    .unwrap();
    let mut robot = SimRobot::new(config, &scene).unwrap();
    let mut squeeze = squeeze_along_y(&mut robot, 0.3 + off_m, 0.033, skills);
    let (mut used, _) = run_squeeze(&mut robot, &mut squeeze, 40.0);
    // Recorded and holding; the mission asks for the re-centring once the
    // verification named the target.
    assert_eq!(squeeze.status(), &SkillStatus::Succeeded);
    let obs = robot.observe().unwrap();
    if squeeze.recentre(&obs) {
        assert_eq!(squeeze.status(), &SkillStatus::Running);
        used += run_squeeze(&mut robot, &mut squeeze, 40.0).0;
    }
    assert!(!squeeze.recentre(&obs), "only once");
    eprintln!(
        "squeeze {off_m} m off the can: {:?} after {used:.2} s, re-centred {:?}",
        squeeze.status(),
        squeeze.recentres()
    );
    (squeeze, robot)
}

#[test]
fn a_squeeze_that_feels_the_can_off_its_palms_middle_moves_across_and_closes_again() {
    // 4 cm off: the can (3.3 cm radius) touches the 8 cm wide palms at
    // their edges.
    let skills = SkillsConfig::default();
    let (squeeze, mut robot) = squeeze_can_off_centre(0.04, &skills);
    assert_eq!(squeeze.status(), &SkillStatus::Succeeded);
    // Across the palms is +x (up crossed with the left hand's -y); both
    // palms felt the can toward -x. The palm's outer cell rows are 2.6 cm
    // from its middle, so a can 4 cm off reads about that: the first
    // re-centring moves the hands part of the way, the second the rest.
    let recentres = squeeze.recentres();
    assert_eq!(recentres.len(), 2, "{recentres:?}");
    for r in recentres {
        assert!((r.across - Vector3::x()).norm() < 1e-9, "{:?}", r.across);
        assert!(r.palm_offsets_m.iter().all(|o| *o < 0.0), "{r:?}");
        assert!(r.shift_m.y.abs() < 1e-9 && r.shift_m.z.abs() < 1e-9);
    }
    let shift_m: f64 = recentres.iter().map(|r| r.shift_m.x).sum();
    assert!((shift_m + 0.04).abs() < 0.012, "moved {shift_m} m");
    // The classification's frames are the first closing's, both hands.
    assert!(WindowingConfig::default().count(squeeze.trajectory().frames().len()) >= 1);
    assert!(squeeze.trajectory().hand_mask().iter().all(|m| *m));
    // Both palms now hold the can near their middles.
    let obs = robot.observe().unwrap();
    let can = robot.ground_truth().objects[0].pose.translation.vector;
    for hand in Hand::BOTH {
        let across = obs.hands[hand].pose.position_m.x - can.x;
        assert!(
            across.abs() < 0.012,
            "{hand:?} {across} m across from the can"
        );
    }
    // Never with max_recentres 0 (the paper's squeeze): the hands stay off.
    let paper = SkillsConfig {
        max_recentres: 0,
        ..SkillsConfig::default()
    };
    let (squeeze, mut robot) = squeeze_can_off_centre(0.04, &paper);
    assert_eq!(squeeze.status(), &SkillStatus::Succeeded);
    assert!(squeeze.recentres().is_empty());
    let obs = robot.observe().unwrap();
    let can = robot.ground_truth().objects[0].pose.translation.vector;
    assert!(obs.hands.left.pose.position_m.x - can.x > 0.025);
    // Nor for a can the palms already hold within the offset.
    let (squeeze, _) = squeeze_can_off_centre(0.005, &skills);
    assert_eq!(squeeze.status(), &SkillStatus::Succeeded);
    assert!(squeeze.recentres().is_empty(), "{:?}", squeeze.recentres());
}

/// Squeezes the 8 cm box of `mass_kg` at (0.3, 0) between both palms, then
/// grips it with 4 N a hand, lifts and holds it, weighing it against
/// `window`; returns the finished grasp and the robot.
fn squeeze_and_lift(mass_kg: f64, window: LoadWindow) -> (GraspLiftHold, SimRobot) {
    let (mut robot, squeeze, _) = squeezed_box(mass_kg);
    let skills = SkillsConfig::default();
    let control = ControlConfig::default();
    let repr = RepresentationConfig::default();
    let mut grasp = GraspLiftHold::new(
        PerHand::new(-Vector3::y(), Vector3::y()),
        PerHand::new(4.0, 4.0),
        squeeze.tare(),
        &control.grasp_closing,
        &skills,
    )
    .unwrap()
    .with_expected_load(window, squeeze.free_wrists_z_n());
    drive(&mut robot, 30.0, |obs| {
        let hands = grasp.step(obs, DT_S, &repr).unwrap();
        (!grasp.status().is_finished()).then_some(Command {
            hands,
            gripper_width_m: None,
        })
    });
    (grasp, robot)
}

/// The window of a target of `weight` class and catalogue `mass_kg`.
fn window(weight: Class, mass_kg: Option<f64>) -> LoadWindow {
    LoadWindow::for_target(weight, mass_kg, 9.81, &SkillsConfig::default()).expect("bounded")
}

/// The box is back on the table where it stood and no hand touches it.
fn assert_set_down(robot: &SimRobot) {
    let truth = robot.ground_truth();
    let z = truth.objects[0].pose.translation.z;
    assert!((z - 0.05).abs() < 0.01, "box at z {z}");
    for hand in Hand::BOTH {
        let pressed: f64 = truth.hand_contacts_n[hand].iter().map(|(_, f)| f).sum();
        assert!(pressed < 0.05, "{hand:?} still presses {pressed} N");
    }
}

#[test]
fn a_lift_heavier_than_the_target_class_sets_the_object_down_and_lets_go() {
    // 250 g (2.45 N) against a light target's 150 g + 0.5 N tolerance.
    let (grasp, robot) = squeeze_and_lift(0.25, window(Class::Light, None));
    let SkillStatus::Failed(why) = grasp.status() else {
        panic!("weighed out: {:?}", grasp.status());
    };
    assert!(
        why.contains("not the target") && why.contains("set down") && why.contains("over"),
        "{why}"
    );
    let load = grasp.weighed_out_n().expect("weighed out");
    assert!((load - 0.25 * 9.81).abs() < 0.5, "carried {load} N");
    assert_set_down(&robot);
    // Within its class's bound the same box is held.
    let (grasp, robot) = squeeze_and_lift(0.25, window(Class::Medium, None));
    assert_eq!(grasp.status(), &SkillStatus::Succeeded);
    assert_eq!(grasp.weighed_out_n(), None);
    let z = robot.ground_truth().objects[0].pose.translation.z;
    assert!(z > 0.05 + 0.08, "held at z {z}");
}

#[test]
fn a_lift_weighed_against_the_target_s_catalogue_mass_refuses_either_side() {
    // A 100 g box where the target is a 70 g can (0.687 N, window
    // 0.687 +- 0.203 N): a cube the classifier took for the can.
    let (grasp, robot) = squeeze_and_lift(0.10, window(Class::Light, Some(0.07)));
    let SkillStatus::Failed(why) = grasp.status() else {
        panic!("weighed out: {:?}", grasp.status());
    };
    assert!(why.contains("over the target's catalogue weight"), "{why}");
    assert_set_down(&robot);
    // A 40 g box: lighter than the can by more than the window.
    let (grasp, robot) = squeeze_and_lift(0.04, window(Class::Light, Some(0.07)));
    let SkillStatus::Failed(why) = grasp.status() else {
        panic!("weighed out: {:?}", grasp.status());
    };
    assert!(why.contains("under the target's catalogue weight"), "{why}");
    let load = grasp.weighed_out_n().expect("weighed out");
    assert!((load - 0.04 * 9.81).abs() < 0.15, "carried {load} N");
    assert_set_down(&robot);
    // The can's own mass is held.
    let (grasp, _) = squeeze_and_lift(0.07, window(Class::Light, Some(0.07)));
    assert_eq!(grasp.status(), &SkillStatus::Succeeded);
}
