//! A hand pushing a can, the skin feeling it, proximity, and dead cells.

mod common;

use common::*;
use handsight_robot::{Command, Hand, HandCommand, Robot, SkinRegion, Twist};
use handsight_sim::{palm_forward, SimConfig, SimRobot};
use nalgebra::Vector3;

const CAN: &str =
    "[[object]]\nname = \"tomato_soup_can\"\nweight = \"heavy\"\nposition_m = [0.25, 0.2]\n";

fn push_5cm(
    config: SimConfig,
    dead: Option<usize>,
) -> (SimRobot, Vec<handsight_robot::Observation>) {
    let scene = scene_text(CAN, &config);
    let mut robot = SimRobot::new(config, &scene).unwrap();
    if let Some(c) = dead {
        robot.set_cell_dead(Hand::Left, c, true).unwrap();
    }
    let can_x = 0.25 - 0.0335;
    let palm_x = robot.hand_pose(Hand::Left).translation.x + 0.015;
    // Up to the can, then 5 cm on along the table at 5 cm/s.
    let mut frames = Vec::new();
    let mut cmd = Command::hold();
    cmd.hands.left = HandCommand::Twist(Twist::new(Vector3::new(0.05, 0.0, 0.0), Vector3::zeros()));
    robot.command(&cmd).unwrap();
    let steps = (((can_x - palm_x) + 0.05) / 0.05 / DT_S).round() as usize;
    for _ in 0..steps {
        robot.step(DT_S).unwrap();
        frames.push(robot.observe().unwrap());
    }
    run(&mut robot, &Command::hold(), 0.5);
    (robot, frames)
}

#[test]
fn a_hand_pushed_5cm_into_a_can_moves_it_and_the_facing_cells_feel_it() {
    let (robot, frames) = push_5cm(SimConfig::with_seed(1), None);
    let truth = robot.ground_truth();
    let can = &truth.objects[0];
    let moved = can.pose.translation.x - 0.25;
    assert!(moved > 0.03 && moved < 0.06, "can moved {moved} m");
    assert!(
        (can.pose.translation.y - 0.2).abs() < 0.02,
        "can drifted sideways to y = {}",
        can.pose.translation.y
    );
    let layout = robot.skin_layout(Hand::Left).clone();
    let mut palm_peak = 0.0f64;
    let mut back_peak = 0.0f64;
    for f in &frames {
        f.validate(44).unwrap();
        let (mut palm, mut back) = (0.0, 0.0);
        for (k, c) in f.hands.left.skin.cells.iter().enumerate() {
            match layout.cells[k].region {
                SkinRegion::Palm => palm += c.total_force_n(),
                SkinRegion::Back => back += c.total_force_n().abs(),
                _ => {}
            }
        }
        palm_peak = palm_peak.max(palm);
        back_peak = back_peak.max(back);
    }
    // Pushing a 349 g can against table friction takes about 1.5 N.
    assert!(palm_peak > 1.0, "palm peak {palm_peak} N");
    assert!(
        back_peak < 0.3 * palm_peak,
        "back cells read {back_peak} N, palm {palm_peak} N"
    );
    // The wrist F/T sees the push too: the can pushes back along -x world,
    // which is hand -z with the palm forward.
    let pushing: Vec<f64> = frames
        .iter()
        .map(|f| f.hands.left.wrist_wrench.force.z)
        .collect();
    let min = pushing.iter().cloned().fold(f64::INFINITY, f64::min);
    eprintln!("can moved {moved} m, palm peak {palm_peak} N, back peak {back_peak} N, wrist z min {min} N");
    assert!(min < -0.8, "wrist F/T z min {min} N");
    // The right hand stayed put and felt nothing.
    let right = frames
        .last()
        .unwrap()
        .hands
        .right
        .skin
        .cells
        .iter()
        .map(|c| c.total_force_n())
        .sum::<f64>();
    assert!(right.abs() < 0.5, "right hand reads {right} N");
}

#[test]
fn a_dead_cell_reads_nothing_while_its_neighbours_feel_the_push() {
    // Find the cell that feels the most, then kill it and push again.
    let (_, frames) = push_5cm(SimConfig::with_seed(2), None);
    let (best, _) = (0..44)
        .map(|k| {
            (
                k,
                frames
                    .iter()
                    .map(|f| f.hands.left.skin.cells[k].total_force_n())
                    .sum::<f64>(),
            )
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let (_, frames) = push_5cm(SimConfig::with_seed(2), Some(best));
    let mut others = 0.0;
    for f in &frames {
        let c = &f.hands.left.skin.cells[best];
        assert!(
            !c.valid && c.forces_n == [0.0; 3] && c.distance_m.is_none() && c.proximity_raw == 0.0
        );
        others += f
            .hands
            .left
            .skin
            .cells
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != best)
            .map(|(_, c)| c.total_force_n())
            .sum::<f64>();
    }
    assert!(others > 10.0, "the other cells read {others} N s in all");
}

#[test]
fn proximity_reads_the_true_distance_within_the_noise() {
    let config = SimConfig::with_seed(3);
    let scene = scene_text(
        "[[object]]\nname = \"cracker_box\"\nweight = \"heavy\"\nposition_m = [0.2, 0.2]\n",
        &config,
    );
    let mut robot = SimRobot::new(config.clone(), &scene).unwrap();
    // Palm 1.2 cm in front of the box's near face (x = 0.2 - 0.03).
    let gap = 0.012;
    let target = Vector3::new(0.2 - 0.03 - gap - 0.015, 0.2, 0.065);
    go_to(
        &mut robot,
        [
            (target, palm_forward()),
            (Vector3::new(0.05, -0.2, 0.065), palm_forward()),
        ],
        2.0,
    );
    let s = &config.skin;
    let layout = robot.skin_layout(Hand::Left).clone();
    let mut checked = 0;
    for _ in 0..50 {
        robot.step(DT_S).unwrap();
        let obs = robot.observe().unwrap();
        let pose = robot.hand_pose(Hand::Left);
        let box_face_x = robot.ground_truth().objects[0].pose.translation.x - 0.03;
        for (k, c) in obs.hands.left.skin.cells.iter().enumerate() {
            if layout.cells[k].region != SkinRegion::Palm || !c.valid {
                continue;
            }
            let cell = pose * layout.cells[k].position_in_hand_m();
            let true_d = box_face_x - cell.x;
            let raw = (-true_d / s.proximity_decay_m).exp();
            let t = robot.time_s();
            let sigma_raw = (s.proximity_noise.powi(2)
                + s.proximity_offset_sigma.powi(2)
                + s.proximity_drift_per_sqrt_s.powi(2) * t)
                .sqrt();
            let tolerance = 4.0 * s.proximity_decay_m * sigma_raw / raw;
            let d = c.distance_m.expect("a surface 12 mm away is in range");
            assert!(
                (d - true_d).abs() < tolerance,
                "cell {k}: read {d} m, true {true_d} m, tolerance {tolerance} m"
            );
            checked += 1;
        }
        // The back of the hand sees nothing within 3 cm.
        for (k, c) in obs.hands.left.skin.cells.iter().enumerate() {
            if layout.cells[k].region == SkinRegion::Back && c.valid {
                assert!(
                    c.distance_m.is_none(),
                    "back cell {k} sees {:?}",
                    c.distance_m
                );
            }
        }
    }
    assert!(checked > 50 * 15, "{checked} readings checked");
}
