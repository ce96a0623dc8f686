//! `handsight sim show` end to end, through the binary.

use std::path::PathBuf;
use std::process::{Command, Output};

fn handsight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_handsight"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run handsight")
}

fn temp_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("handsight-sim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn show_draws_workspace_objects_hands_cells_and_trails() {
    let out_path = temp_dir().join("demo.svg");
    let out = handsight(&[
        "sim",
        "show",
        "configs/scenes/retrieval_demo.toml",
        "--out",
        out_path.to_str().unwrap(),
        "--trajectory-s",
        "1.0",
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&out_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // 3 placed + 4 scattered objects, each labelled.
    assert_eq!(
        svg.matches("</text>").count(),
        7 + 2,
        "7 objects and 2 hands"
    );
    assert!(svg.contains("tomato_soup_can (light)") && svg.contains("cracker_box (medium)"));
    // 2 x 44 skin cells as r=3 dots, two trails.
    assert_eq!(svg.matches(r#"r="3""#).count(), 88);
    assert_eq!(svg.matches("<polyline").count(), 2);
}

#[test]
fn a_bad_scene_exits_2_naming_file_line_and_object() {
    let dir = temp_dir();
    let scene = dir.join("bad.toml");
    std::fs::write(
        &scene,
        "[[object]]\nname = \"tomato_soap_can\"\nweight = \"light\"\nposition_m = [0.3, 0.0]\n",
    )
    .unwrap();
    let out = handsight(&[
        "sim",
        "show",
        scene.to_str().unwrap(),
        "--out",
        dir.join("x.svg").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("bad.toml:2")
            && err.contains("tomato_soap_can")
            && err.contains("object[0].name"),
        "{err}"
    );
}
