//! The model of one hand's skin electronics: how true distances and forces
//! become readings, with noise, per-recording offsets, drift, dropout and
//! dead cells.
//!
//! Proximity: the optical sensor's raw output falls with distance as
//! `raw = exp(-d / decay)`; the reading is that plus a per-recording offset,
//! a random-walk drift and white noise, clipped to `[0, 1]`. The calibrated
//! distance inverts the nominal curve, so offset and drift show up as
//! distance errors, as on a real skin. Below the raw value at the detection
//! range the cell reports no detection.
//!
//! Force: each sub-electrode reads its share of the normal force plus an
//! offset, drift and noise (no clipping: a real capacitive channel reads
//! slightly negative at rest after a zero offset).

use handsight_robot::{SkinCellReading, SkinLayout};

use crate::{Noise, SkinNoiseConfig};

#[derive(Clone, Debug, Default)]
struct CellState {
    proximity_offset: f64,
    proximity_drift: f64,
    force_offset_n: [f64; 3],
    force_drift_n: [f64; 3],
    dead: bool,
}

/// One hand's skin sensor state.
#[derive(Clone, Debug)]
pub struct SkinSensor {
    cells: Vec<CellState>,
}

impl SkinSensor {
    /// A fresh recording: offsets drawn from `noise`, drift zero, the given
    /// cells dead.
    pub fn new(
        config: &SkinNoiseConfig,
        layout: &SkinLayout,
        dead: &[usize],
        noise: &mut Noise,
    ) -> Self {
        let cells = (0..layout.len())
            .map(|k| CellState {
                proximity_offset: noise.gaussian(config.proximity_offset_sigma),
                proximity_drift: 0.0,
                force_offset_n: [
                    noise.gaussian(config.force_offset_sigma_n),
                    noise.gaussian(config.force_offset_sigma_n),
                    noise.gaussian(config.force_offset_sigma_n),
                ],
                force_drift_n: [0.0; 3],
                dead: dead.contains(&k),
            })
            .collect();
        Self { cells }
    }

    /// Marks a cell dead (it then reads nothing) or alive again.
    pub fn set_dead(&mut self, cell: usize, dead: bool) {
        self.cells[cell].dead = dead;
    }

    /// True when the cell is dead.
    pub fn is_dead(&self, cell: usize) -> bool {
        self.cells[cell].dead
    }

    /// Advances the drifts by `dt_s`.
    pub fn drift(&mut self, config: &SkinNoiseConfig, dt_s: f64, noise: &mut Noise) {
        let root = dt_s.sqrt();
        for c in &mut self.cells {
            c.proximity_drift += noise.gaussian(config.proximity_drift_per_sqrt_s * root);
            for d in &mut c.force_drift_n {
                *d += noise.gaussian(config.force_drift_n_per_sqrt_s * root);
            }
        }
    }

    /// Writes cell `k`'s reading for a true distance (`None`: nothing within
    /// range) and true sub-electrode forces. Draws the same number of random
    /// numbers whatever the inputs, so one fault never shifts the rest.
    pub fn read(
        &self,
        config: &SkinNoiseConfig,
        k: usize,
        true_distance_m: Option<f64>,
        true_forces_n: &[f64; 3],
        noise: &mut Noise,
        out: &mut SkinCellReading,
    ) {
        let c = &self.cells[k];
        let dropped = noise.chance(config.dropout_probability);
        let prox_noise = noise.gaussian(config.proximity_noise);
        let force_noise = [
            noise.gaussian(config.force_noise_n),
            noise.gaussian(config.force_noise_n),
            noise.gaussian(config.force_noise_n),
        ];
        if c.dead || dropped {
            out.proximity_raw = 0.0;
            out.distance_m = None;
            out.forces_n = [0.0; 3];
            out.valid = false;
            return;
        }
        let true_raw = true_distance_m.map_or(0.0, |d| (-d / config.proximity_decay_m).exp());
        let raw = (true_raw + c.proximity_offset + c.proximity_drift + prox_noise).clamp(0.0, 1.0);
        let threshold = (-config.proximity_range_m / config.proximity_decay_m).exp();
        out.proximity_raw = raw;
        out.distance_m = (raw >= threshold).then(|| -config.proximity_decay_m * raw.ln());
        for i in 0..3 {
            out.forces_n[i] =
                true_forces_n[i] + c.force_offset_n[i] + c.force_drift_n[i] + force_noise[i];
        }
        out.valid = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clean_sensor_inverts_its_curve_and_a_dead_one_reads_nothing() {
        let config = SkinNoiseConfig {
            proximity_noise: 0.0,
            proximity_offset_sigma: 0.0,
            force_noise_n: 0.0,
            force_offset_sigma_n: 0.0,
            dropout_probability: 0.0,
            ..SkinNoiseConfig::default()
        };
        let layout = SkinLayout::tomm_hand();
        let mut noise = Noise::new(1, 1);
        let mut s = SkinSensor::new(&config, &layout, &[3], &mut noise);
        let mut r = SkinCellReading::idle(layout.cells[0].pose_in_hand);
        s.read(
            &config,
            0,
            Some(0.012),
            &[0.1, 0.2, 0.3],
            &mut noise,
            &mut r,
        );
        assert!((r.distance_m.unwrap() - 0.012).abs() < 1e-12 && r.valid);
        assert!((r.total_force_n() - 0.6).abs() < 1e-12);
        s.read(&config, 0, Some(0.035), &[0.0; 3], &mut noise, &mut r);
        assert_eq!(r.distance_m, None);
        s.read(&config, 3, Some(0.01), &[1.0; 3], &mut noise, &mut r);
        assert!(!r.valid && r.distance_m.is_none() && r.forces_n == [0.0; 3]);
        s.set_dead(3, false);
        s.read(&config, 3, Some(0.01), &[1.0; 3], &mut noise, &mut r);
        assert!(r.valid);
    }
}
