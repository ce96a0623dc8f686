//! `configs/control.toml` loads, validates, and says what the defaults say.

use handsight_control::{ControlConfig, ControlError};

const FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/control.toml");

#[test]
fn the_control_config_file_loads_and_equals_the_defaults() {
    let text = std::fs::read_to_string(FILE).expect("configs/control.toml");
    let config = ControlConfig::from_toml(&text).unwrap();
    assert_eq!(config, ControlConfig::default());
    assert_eq!(config.grasp_closing.contact_threshold_n, 0.3);
}

#[test]
fn unknown_keys_and_bad_values_are_named() {
    let err = ControlConfig::from_toml("[push]\npush_sped_m_per_s = 0.02\n").unwrap_err();
    assert!(
        matches!(&err, ControlError::Config(m) if m.contains("push_sped_m_per_s")),
        "{err}"
    );
    let err = ControlConfig::from_toml("[width_regulation]\ngain_mm = -1.0\n").unwrap_err();
    assert!(
        err.to_string().contains("width_regulation.gain_mm"),
        "{err}"
    );
    let err =
        ControlConfig::from_toml("[push.admittance]\nmass_kg = [1.0, 0.0, 1.0]\n").unwrap_err();
    assert!(
        err.to_string().contains("push.admittance.mass_kg[1]"),
        "{err}"
    );
}
