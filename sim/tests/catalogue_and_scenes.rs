//! Every catalogue object spawns, settles and stays; every scene file loads;
//! bad scenes get clear errors.

mod common;

use common::*;
use handsight_robot::Robot;
use handsight_sim::{Scene, SimConfig, SimError, SimRobot};

#[test]
fn the_catalogue_has_33_objects_negative_and_61_categories() {
    let c = catalogue();
    assert_eq!(c.object.len(), 34);
    assert_eq!(c.object.iter().filter(|o| o.shape.is_some()).count(), 33);
    assert!(c.get("negative").is_some_and(|o| o.shape.is_none()));
    assert_eq!(c.category_count(), 61);
}

#[test]
fn every_object_and_weight_spawns_settles_and_stays_on_the_table() {
    let c = catalogue();
    let config = SimConfig::with_seed(0);
    for o in c.object.iter().filter(|o| o.shape.is_some()) {
        for w in &o.weights {
            let text = format!(
                "[[object]]\nname = \"{}\"\nweight = \"{}\"\nposition_m = [0.3, 0.0]\n",
                o.name,
                w.class.name()
            );
            let scene = scene_text(&text, &config);
            let mut robot = SimRobot::new(config.clone(), &scene).unwrap();
            let start = robot.ground_truth().objects[0].pose;
            for _ in 0..150 {
                robot.step(DT_S).unwrap();
            }
            let end = robot.ground_truth().objects[0].pose;
            let moved = (end.translation.vector - start.translation.vector).norm();
            let turned = end.rotation.angle_to(&start.rotation);
            assert!(
                moved < 0.005,
                "{} {} moved {moved} m while settling",
                o.name,
                w.class.name()
            );
            assert!(
                turned < 0.05,
                "{} {} turned {turned} rad while settling",
                o.name,
                w.class.name()
            );
        }
    }
}

#[test]
fn every_scene_file_under_configs_loads() {
    let c = catalogue();
    let config = SimConfig::load(&configs().join("sim.toml")).unwrap();
    assert_eq!(
        config,
        SimConfig::default(),
        "configs/sim.toml holds the defaults"
    );
    let mut n = 0;
    for dir in ["scenes", "missions"] {
        let Ok(entries) = std::fs::read_dir(configs().join(dir)) else {
            continue;
        };
        for e in entries {
            let path = e.unwrap().path();
            if path.extension().is_some_and(|x| x == "toml")
                && std::fs::read_to_string(&path)
                    .unwrap()
                    .contains("[[object]]")
                    | std::fs::read_to_string(&path)
                        .unwrap()
                        .contains("[scatter]")
            {
                let scene =
                    Scene::load(&path, &c, config.scene_area()).unwrap_or_else(|e| panic!("{e}"));
                SimRobot::new(config.clone(), &scene).unwrap();
                n += 1;
            }
        }
    }
    assert!(n >= 3, "{n} scene files");
    let clutter = Scene::load(
        &configs().join("scenes/clutter_10.toml"),
        &c,
        config.scene_area(),
    )
    .unwrap();
    assert_eq!(clutter.placements.len(), 10);
}

fn parse_err(text: &str) -> SimError {
    Scene::parse(
        text,
        "bad.toml",
        &catalogue(),
        SimConfig::default().scene_area(),
    )
    .unwrap_err()
}

#[test]
fn objects_stand_clear_of_where_the_hands_start() {
    // The left hand starts at [0.05, 0.2, 0.065], 3 cm deep and 8 cm wide
    // on the table (palm forward along +x).
    let config = SimConfig::default();
    let left = handsight_sim::hand_footprint_m(config.hands.start_positions_m[0]);
    let want = [0.035, 0.065, 0.16, 0.24];
    assert!(
        left.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9),
        "{left:?}"
    );
    let mug_at = |x: f64| {
        format!("[[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [{x}, 0.2]\n")
    };
    let e = parse_err(&mug_at(0.08));
    assert!(
        matches!(e, SimError::InHandsWay { .. })
            && e.to_string()
                .contains("bad.toml: object[0].position_m: mug")
            && e.to_string()
                .contains("the left hand's start (hands.start_positions_m[0])"),
        "{e}"
    );
    // 0.14 m from the hand's origin is clear of it.
    parse_err_free(&mug_at(0.14));
    // A scene built without the hands kept clear is refused by the robot.
    let scene = Scene::parse(
        &mug_at(0.08),
        "bare.toml",
        &catalogue(),
        config.world.workspace_bounds_m(),
    )
    .unwrap();
    let e = SimRobot::new(config, &scene).err().expect("refused");
    assert!(
        matches!(e, SimError::InHandsWay { .. })
            && e.to_string().contains("scene: placement 0: mug"),
        "{e}"
    );
}

fn parse_err_free(text: &str) {
    Scene::parse(
        text,
        "ok.toml",
        &catalogue(),
        SimConfig::default().scene_area(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn bad_scenes_name_the_file_the_line_and_the_problem() {
    let e =
        parse_err("\n[[object]]\nname = \"soup\"\nweight = \"heavy\"\nposition_m = [0.3, 0.0]\n");
    let m = e.to_string();
    assert!(
        matches!(e, SimError::Unknown { line: 3, .. })
            && m.contains("bad.toml:3")
            && m.contains("`soup`")
            && m.contains("tomato_soup_can"),
        "{m}"
    );
    let e = parse_err("[[object]]\nname = \"mug\"\nweight = \"heavy\"\nposition_m = [0.3, 0.0]\n");
    assert!(
        e.to_string().contains("unknown weight `heavy`") && e.to_string().contains("light, medium"),
        "{e}"
    );
    let e = parse_err("[[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [0.3, 0.0]\n[[object]]\nname = \"bowl\"\nweight = \"light\"\nposition_m = [0.33, 0.0]\n");
    assert!(
        matches!(e, SimError::Overlap { .. })
            && e.to_string()
                .contains("object[0] (mug) and object[1] (bowl)"),
        "{e}"
    );
    let e = parse_err("[[object]]\nname = \"mug\"\nweight = \"light\"\nposition_m = [0.59, 0.0]\n");
    assert!(
        matches!(e, SimError::OutsideWorkspace { .. })
            && e.to_string().contains("object[0].position_m"),
        "{e}"
    );
    let e = parse_err("[[object]]\nname = \"mug\"\nweight = \"light\"\nposition = [0.3, 0.0]\n");
    assert!(
        matches!(e, SimError::Parse { .. }) && e.to_string().contains("line"),
        "{e}"
    );
    let e = parse_err("[scatter]\nseed = 1\ncount = 45\n");
    assert!(matches!(e, SimError::ScatterFailed { .. }), "{e}");
}
