//! The simulator's parameters, with their defaults and ranges.
//!
//! Values not in the papers are stated as such; they are chosen to be
//! plausible for the TOMM hands and their skin and belong in
//! `configs/sim.toml`, where a campaign can change them.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::sim_robot::hand_footprint_m;
use crate::{SceneArea, SimError};

/// Everything the simulated robot needs besides the scene.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Seed of every random number (sensor noise, offsets, faults).
    pub seed: u64,
    /// The table, the workspace and the physics step.
    pub world: WorldConfig,
    /// The two floating hands and their compliant drive.
    pub hands: HandDriveConfig,
    /// The skin cells' sensor model.
    pub skin: SkinNoiseConfig,
    /// The wrist F/T sensors' model.
    pub wrist_ft: WristFtConfig,
}

/// The table, the workspace and the physics step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldConfig {
    /// Workspace on the table, `[depth along x, width along y]`, m. The
    /// workspace spans `x in [0, depth]`, `y in [-width/2, width/2]`, table
    /// top at `z = 0`. Paper setup: 0.6 x 0.8 m.
    pub workspace_size_m: [f64; 2],
    /// Table margin around the workspace, m.
    pub table_margin_m: f64,
    /// Table surface friction coefficient.
    pub table_friction: f64,
    /// Gravity, m/s^2 (acts along -z).
    pub gravity_m_per_s2: f64,
    /// Physics step, s; each `Robot::step(dt)` runs `ceil(dt / physics_dt_s)`
    /// of them. 2 ms keeps the stiff hand drive and the contacts stable.
    pub physics_dt_s: f64,
    /// Rapier solver iterations per physics step.
    pub solver_iterations: usize,
    /// Angular damping of every object, 1/s: a stand-in for rolling
    /// resistance, which rapier does not model (a pushed ball stops).
    pub object_angular_damping: f64,
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            workspace_size_m: [0.6, 0.8],
            table_margin_m: 0.2,
            table_friction: 0.5,
            gravity_m_per_s2: 9.81,
            physics_dt_s: 0.002,
            solver_iterations: 4,
            object_angular_damping: 0.5,
        }
    }
}

impl WorldConfig {
    /// The workspace `[x_min, x_max, y_min, y_max]`, m.
    pub fn workspace_bounds_m(&self) -> [f64; 4] {
        let [d, w] = self.workspace_size_m;
        [0.0, d, -w / 2.0, w / 2.0]
    }
}

/// A floating hand coupled to its set-point by a force-bounded spring-damper
/// (the arm's admittance/impedance loop is not simulated joint by joint).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandDriveConfig {
    /// Hand mass, kg (not in the paper; a skin-covered hand, as control's
    /// tool-gravity default).
    pub mass_kg: f64,
    /// Friction of the skin's surface.
    pub friction: f64,
    /// Translational stiffness of the coupling, N/m.
    pub stiffness_n_per_m: f64,
    /// Translational damping, N s/m (about critical for the mass).
    pub damping_n_s_per_m: f64,
    /// Rotational stiffness, N m/rad.
    pub rotational_stiffness_nm_per_rad: f64,
    /// Rotational damping, N m s/rad.
    pub rotational_damping_nm_s_per_rad: f64,
    /// Largest force the drive applies, N (an arm's payload limit).
    pub max_force_n: f64,
    /// Largest torque the drive applies, N m.
    pub max_torque_nm: f64,
    /// Largest set-point speed, m/s.
    pub max_speed_m_per_s: f64,
    /// Largest set-point angular speed, rad/s.
    pub max_angular_speed_rad_per_s: f64,
    /// How far beyond the workspace edges the set-point may go, m.
    pub workspace_margin_m: f64,
    /// Set-point height limits `[min, max]` of the hand origin, m.
    pub height_limits_m: [f64; 2],
    /// Start positions `[x, y, z]` of the left and right hands, m.
    pub start_positions_m: [[f64; 3]; 2],
}

impl Default for HandDriveConfig {
    fn default() -> Self {
        Self {
            mass_kg: 0.8,
            friction: 0.8,
            stiffness_n_per_m: 2000.0,
            damping_n_s_per_m: 80.0,
            rotational_stiffness_nm_per_rad: 20.0,
            rotational_damping_nm_s_per_rad: 0.35,
            max_force_n: 40.0,
            max_torque_nm: 4.0,
            max_speed_m_per_s: 0.25,
            max_angular_speed_rad_per_s: 1.5,
            workspace_margin_m: 0.1,
            height_limits_m: [0.0, 0.5],
            start_positions_m: [[0.05, 0.2, 0.065], [0.05, -0.2, 0.065]],
        }
    }
}

/// The skin cells' sensor model (not in the paper beyond "noise and drift";
/// figures chosen for a capacitive force / optical proximity cell).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SkinNoiseConfig {
    /// Proximity detection range, m (paper: d_max = 0.03 m).
    pub proximity_range_m: f64,
    /// Decay length of the raw proximity curve `raw = exp(-d / decay)`, m.
    pub proximity_decay_m: f64,
    /// Standard deviation of the raw proximity noise per frame.
    pub proximity_noise: f64,
    /// Standard deviation of the per-recording raw proximity offset.
    pub proximity_offset_sigma: f64,
    /// Raw proximity drift, a random walk, per sqrt(s).
    pub proximity_drift_per_sqrt_s: f64,
    /// Standard deviation of each sub-electrode's force noise, N.
    pub force_noise_n: f64,
    /// Standard deviation of each sub-electrode's per-recording offset, N.
    pub force_offset_sigma_n: f64,
    /// Sub-electrode force drift, a random walk, N per sqrt(s).
    pub force_drift_n_per_sqrt_s: f64,
    /// How far the elastomer cover spreads a contact's force over
    /// neighbouring cells (Gaussian standard deviation), m.
    pub force_spread_m: f64,
    /// Probability that a cell's data are missing in a frame.
    pub dropout_probability: f64,
    /// Dead cells of the left hand (layout indices).
    pub dead_cells_left: Vec<usize>,
    /// Dead cells of the right hand (layout indices).
    pub dead_cells_right: Vec<usize>,
}

impl Default for SkinNoiseConfig {
    fn default() -> Self {
        Self {
            proximity_range_m: 0.03,
            proximity_decay_m: 0.01,
            proximity_noise: 0.003,
            proximity_offset_sigma: 0.003,
            proximity_drift_per_sqrt_s: 0.0005,
            force_noise_n: 0.01,
            force_offset_sigma_n: 0.02,
            force_drift_n_per_sqrt_s: 0.002,
            force_spread_m: 0.008,
            dropout_probability: 0.001,
            dead_cells_left: Vec::new(),
            dead_cells_right: Vec::new(),
        }
    }
}

/// The wrist F/T sensors' model (a 6-axis strain-gauge sensor; figures not
/// in the paper).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WristFtConfig {
    /// Force noise per axis per frame, N.
    pub force_noise_n: f64,
    /// Torque noise per axis per frame, N m.
    pub torque_noise_nm: f64,
    /// Per-recording force bias per axis (standard deviation), N.
    pub force_bias_sigma_n: f64,
    /// Per-recording torque bias per axis (standard deviation), N m.
    pub torque_bias_sigma_nm: f64,
}

impl Default for WristFtConfig {
    fn default() -> Self {
        Self {
            force_noise_n: 0.05,
            torque_noise_nm: 0.003,
            force_bias_sigma_n: 0.3,
            torque_bias_sigma_nm: 0.01,
        }
    }
}

fn check(path: &str, field: &str, v: f64, ok: bool, range: &str) -> Result<(), SimError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(SimError::invalid(path, field, v, range))
    }
}

impl SimConfig {
    /// A configuration with every default and this seed.
    pub fn with_seed(seed: u64) -> Self {
        Self {
            seed,
            ..Self::default()
        }
    }

    /// Where a scene's objects may stand: the workspace, clear of both
    /// hands' footprints at their start poses (`hands.start_positions_m`).
    pub fn scene_area(&self) -> SceneArea {
        let keep_clear = self
            .hands
            .start_positions_m
            .iter()
            .zip(["left", "right"])
            .enumerate()
            .map(|(k, (p, hand))| {
                (
                    hand_footprint_m(*p),
                    format!("the {hand} hand's start (hands.start_positions_m[{k}])"),
                )
            })
            .collect();
        SceneArea {
            workspace_m: self.world.workspace_bounds_m(),
            keep_clear,
        }
    }

    /// Reads and validates a TOML file.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Io {
            path: p.clone(),
            message: e.to_string(),
        })?;
        let config: SimConfig = toml::from_str(&text).map_err(|e| SimError::Parse {
            path: p.clone(),
            message: e.to_string(),
        })?;
        config.validate(&p)?;
        Ok(config)
    }

    /// Checks every field; `path` names the file in messages.
    pub fn validate(&self, path: &str) -> Result<(), SimError> {
        let w = &self.world;
        for (i, s) in w.workspace_size_m.iter().enumerate() {
            check(
                path,
                &format!("world.workspace_size_m[{i}]"),
                *s,
                (0.1..=5.0).contains(s),
                "[0.1, 5] m",
            )?;
        }
        check(
            path,
            "world.table_margin_m",
            w.table_margin_m,
            (0.0..=2.0).contains(&w.table_margin_m),
            "[0, 2] m",
        )?;
        check(
            path,
            "world.table_friction",
            w.table_friction,
            (0.0..=2.0).contains(&w.table_friction),
            "[0, 2]",
        )?;
        check(
            path,
            "world.gravity_m_per_s2",
            w.gravity_m_per_s2,
            (0.0..=20.0).contains(&w.gravity_m_per_s2),
            "[0, 20] m/s^2",
        )?;
        check(
            path,
            "world.physics_dt_s",
            w.physics_dt_s,
            w.physics_dt_s > 0.0 && w.physics_dt_s <= 0.01,
            "(0, 0.01] s",
        )?;
        check(
            path,
            "world.object_angular_damping",
            w.object_angular_damping,
            (0.0..=10.0).contains(&w.object_angular_damping),
            "[0, 10] 1/s",
        )?;
        if !(1..=50).contains(&w.solver_iterations) {
            return Err(SimError::invalid(
                path,
                "world.solver_iterations",
                w.solver_iterations,
                "[1, 50]",
            ));
        }
        let h = &self.hands;
        let positive = [
            ("hands.mass_kg", h.mass_kg, 20.0),
            ("hands.stiffness_n_per_m", h.stiffness_n_per_m, 1e5),
            ("hands.damping_n_s_per_m", h.damping_n_s_per_m, 1e4),
            (
                "hands.rotational_stiffness_nm_per_rad",
                h.rotational_stiffness_nm_per_rad,
                1e3,
            ),
            (
                "hands.rotational_damping_nm_s_per_rad",
                h.rotational_damping_nm_s_per_rad,
                1e2,
            ),
            ("hands.max_force_n", h.max_force_n, 1e3),
            ("hands.max_torque_nm", h.max_torque_nm, 1e2),
            ("hands.max_speed_m_per_s", h.max_speed_m_per_s, 5.0),
            (
                "hands.max_angular_speed_rad_per_s",
                h.max_angular_speed_rad_per_s,
                20.0,
            ),
        ];
        for (name, v, max) in positive {
            check(path, name, v, v > 0.0 && v <= max, &format!("(0, {max}]"))?;
        }
        check(
            path,
            "hands.friction",
            h.friction,
            (0.0..=2.0).contains(&h.friction),
            "[0, 2]",
        )?;
        check(
            path,
            "hands.workspace_margin_m",
            h.workspace_margin_m,
            (0.0..=1.0).contains(&h.workspace_margin_m),
            "[0, 1] m",
        )?;
        let [lo, hi] = h.height_limits_m;
        check(
            path,
            "hands.height_limits_m[0]",
            lo,
            lo >= -0.1 && lo < hi,
            "[-0.1, height_limits_m[1]) m",
        )?;
        check(
            path,
            "hands.height_limits_m[1]",
            hi,
            hi <= 2.0,
            "(height_limits_m[0], 2] m",
        )?;
        for (k, p) in h.start_positions_m.iter().enumerate() {
            for (i, v) in p.iter().enumerate() {
                check(
                    path,
                    &format!("hands.start_positions_m[{k}][{i}]"),
                    *v,
                    true,
                    "finite",
                )?;
            }
        }
        let s = &self.skin;
        check(
            path,
            "skin.proximity_range_m",
            s.proximity_range_m,
            s.proximity_range_m > 0.0 && s.proximity_range_m <= 0.2,
            "(0, 0.2] m",
        )?;
        check(
            path,
            "skin.proximity_decay_m",
            s.proximity_decay_m,
            s.proximity_decay_m > 0.0 && s.proximity_decay_m <= 0.2,
            "(0, 0.2] m",
        )?;
        check(
            path,
            "skin.force_spread_m",
            s.force_spread_m,
            s.force_spread_m > 0.0 && s.force_spread_m <= 0.05,
            "(0, 0.05] m",
        )?;
        let sigmas = [
            ("skin.proximity_noise", s.proximity_noise),
            ("skin.proximity_offset_sigma", s.proximity_offset_sigma),
            (
                "skin.proximity_drift_per_sqrt_s",
                s.proximity_drift_per_sqrt_s,
            ),
            ("skin.force_noise_n", s.force_noise_n),
            ("skin.force_offset_sigma_n", s.force_offset_sigma_n),
            ("skin.force_drift_n_per_sqrt_s", s.force_drift_n_per_sqrt_s),
            ("wrist_ft.force_noise_n", self.wrist_ft.force_noise_n),
            ("wrist_ft.torque_noise_nm", self.wrist_ft.torque_noise_nm),
            (
                "wrist_ft.force_bias_sigma_n",
                self.wrist_ft.force_bias_sigma_n,
            ),
            (
                "wrist_ft.torque_bias_sigma_nm",
                self.wrist_ft.torque_bias_sigma_nm,
            ),
        ];
        for (name, v) in sigmas {
            check(path, name, v, (0.0..=10.0).contains(&v), "[0, 10]")?;
        }
        check(
            path,
            "skin.dropout_probability",
            s.dropout_probability,
            (0.0..=1.0).contains(&s.dropout_probability),
            "[0, 1]",
        )?;
        for (name, list) in [
            ("skin.dead_cells_left", &s.dead_cells_left),
            ("skin.dead_cells_right", &s.dead_cells_right),
        ] {
            for (i, c) in list.iter().enumerate() {
                if *c >= handsight_robot::CELLS_PER_HAND {
                    return Err(SimError::invalid(
                        path,
                        format!("{name}[{i}]"),
                        c,
                        "[0, 43]",
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        SimConfig::default().validate("<default>").unwrap();
        let mut c = SimConfig::default();
        c.hands.max_force_n = -1.0;
        let e = c.validate("sim.toml").unwrap_err().to_string();
        assert!(
            e.contains("sim.toml") && e.contains("hands.max_force_n") && e.contains("(0, 1000]"),
            "{e}"
        );
        let mut c = SimConfig::default();
        c.skin.dead_cells_right = vec![3, 44];
        let e = c.validate("x").unwrap_err().to_string();
        assert!(e.contains("skin.dead_cells_right[1]"), "{e}");
    }
}
