//! The mission's safety limits, checked on every observation: skin cell
//! and wrist forces, the workspace box, the time limit. Crossing one ends
//! the mission `Aborted` with the reason this check gives.

use handsight_robot::{Hand, Observation};

use super::SafetyLimits;

/// Peak forces seen so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Peaks {
    /// Largest skin cell total force, N.
    pub skin_cell_force_n: f64,
    /// Largest wrist force magnitude, N.
    pub wrist_force_n: f64,
}

/// Checks `obs` against `limits` (`elapsed_s` since the mission began),
/// updating `peaks`; `Some(reason)` when a limit is crossed.
pub fn check_limits(
    obs: &Observation,
    limits: &SafetyLimits,
    elapsed_s: f64,
    peaks: &mut Peaks,
) -> Option<String> {
    let mut crossed = None;
    for hand in Hand::BOTH {
        let h = &obs.hands[hand];
        for (k, c) in h.skin.cells.iter().enumerate() {
            if !c.valid {
                continue;
            }
            let f = c.total_force_n();
            peaks.skin_cell_force_n = peaks.skin_cell_force_n.max(f);
            if f > limits.max_skin_cell_force_n && crossed.is_none() {
                crossed = Some(format!(
                    "safety: {} hand skin cell {k} felt {f:.2} N > limits.max_skin_cell_force_n = {} N",
                    hand.name(),
                    limits.max_skin_cell_force_n
                ));
            }
        }
        let w = h.wrist_wrench.force.norm();
        peaks.wrist_force_n = peaks.wrist_force_n.max(w);
        if w > limits.max_wrist_force_n && crossed.is_none() {
            crossed = Some(format!(
                "safety: {} wrist force {w:.2} N > limits.max_wrist_force_n = {} N",
                hand.name(),
                limits.max_wrist_force_n
            ));
        }
        let p = h.pose.position_m;
        for axis in 0..3 {
            let (lo, hi) = (limits.workspace_min_m[axis], limits.workspace_max_m[axis]);
            if (p[axis] < lo || p[axis] > hi) && crossed.is_none() {
                crossed = Some(format!(
                    "safety: {} hand at {:?} m left the workspace box (axis {axis}: [{lo}, {hi}] m)",
                    hand.name(),
                    [p.x, p.y, p.z]
                ));
            }
        }
    }
    if elapsed_s > limits.time_limit_s && crossed.is_none() {
        crossed = Some(format!(
            "time limit: {elapsed_s:.2} s > limits.time_limit_s = {} s",
            limits.time_limit_s
        ));
    }
    crossed
}
