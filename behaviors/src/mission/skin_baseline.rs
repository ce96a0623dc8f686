//! Per-cell skin force baselines. A skin's force channels carry per-cell
//! offsets and drift (a few hundredths of a newton per sub-electrode, more
//! after minutes), so a fixed 0.1 N contact threshold on raw readings
//! starts to fire on nothing. While a cell's proximity sees no surface
//! within range it cannot be touched, so its reading is its offset: the
//! baseline follows it there (first-order, time constant `tau_s`) and is
//! subtracted from every reading.

use handsight_robot::{Hand, Observation, PerHand, CELLS_PER_HAND};

/// The baselines of both hands' cells.
#[derive(Clone, Debug)]
pub struct SkinBaseline {
    forces_n: PerHand<Vec<[f64; 3]>>,
    seen: PerHand<Vec<bool>>,
    tau_s: f64,
}

impl SkinBaseline {
    /// Zero baselines, following with time constant `tau_s`.
    pub fn new(tau_s: f64) -> Self {
        Self {
            forces_n: PerHand::new(
                vec![[0.0; 3]; CELLS_PER_HAND],
                vec![[0.0; 3]; CELLS_PER_HAND],
            ),
            seen: PerHand::new(vec![false; CELLS_PER_HAND], vec![false; CELLS_PER_HAND]),
            tau_s,
        }
    }

    /// Updates the baselines from `obs` (a cell with no surface in range
    /// takes its first such reading at once, then follows) and writes the
    /// corrected readings into `out`.
    pub fn correct(&mut self, obs: &Observation, dt_s: f64, out: &mut Observation) {
        out.clone_from(obs);
        let alpha = (dt_s / self.tau_s).clamp(0.0, 1.0);
        for hand in Hand::BOTH {
            let base = &mut self.forces_n[hand];
            let seen = &mut self.seen[hand];
            for (k, cell) in out.hands[hand].skin.cells.iter_mut().enumerate() {
                if k >= base.len() || !cell.valid {
                    continue;
                }
                if cell.distance_m.is_none() {
                    for (b, f) in base[k].iter_mut().zip(cell.forces_n) {
                        *b = if seen[k] { *b + alpha * (f - *b) } else { f };
                    }
                    seen[k] = true;
                }
                for (f, b) in cell.forces_n.iter_mut().zip(base[k]) {
                    *f -= b;
                }
            }
        }
    }
}
