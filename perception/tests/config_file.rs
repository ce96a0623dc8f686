//! `configs/perception.toml` loads, validates and holds the defaults.

use std::path::Path;

use handsight_perception::{ClassifierKind, PerceptionConfig};

#[test]
fn the_shipped_config_is_the_default() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../configs/perception.toml");
    let config = PerceptionConfig::load(&path).unwrap();
    assert_eq!(config, PerceptionConfig::default());
    assert_eq!(config.classifier, ClassifierKind::Learned);
    assert_eq!(config.windowing.length_frames, 100);
}

#[test]
fn unknown_fields_and_bad_values_are_named() {
    let e = PerceptionConfig::from_toml(
        "[windowing]\nlength_frames = 100\nstride_frame = 40\n",
        "t.toml",
    )
    .unwrap_err();
    assert!(e.to_string().contains("stride_frame"), "{e}");
    let e = PerceptionConfig::from_toml(
        "[contact]\nforce_threshold_n = -1.0\nproximity_threshold = 0.5\nencounter_cells = 3\n",
        "t.toml",
    )
    .unwrap_err();
    assert!(e.to_string().contains("contact.force_threshold_n"), "{e}");
    let e = PerceptionConfig::from_toml(
        "[windowing]\nlength_frames = 50\nstride_frames = 20\n",
        "t.toml",
    )
    .unwrap_err();
    assert!(e.to_string().contains("learned.window_frames"), "{e}");
    let e = PerceptionConfig::load(Path::new("/nonexistent/perception.toml")).unwrap_err();
    assert!(
        e.to_string().contains("/nonexistent/perception.toml"),
        "{e}"
    );
}
