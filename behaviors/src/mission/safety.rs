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

/// Whether a hand centre at `p_m` stays at least `margin_m` inside the
/// workspace box of `limits`: skills plan their motions (a push's end) to
/// stay in, rather than leave the box and have the mission aborted.
pub fn inside_workspace(p_m: &nalgebra::Point3<f64>, limits: &SafetyLimits, margin_m: f64) -> bool {
    (0..3).all(|a| {
        p_m[a] >= limits.workspace_min_m[a] + margin_m
            && p_m[a] <= limits.workspace_max_m[a] - margin_m
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    #[test]
    fn a_push_ending_past_the_front_edge_is_outside() {
        let limits = SafetyLimits::default();
        assert!(inside_workspace(&Point3::new(0.1, 0.0, 0.2), &limits, 0.02));
        // 5 cm along -x from x = 0.02 ends at -0.03, 2 cm short of the box.
        assert!(!inside_workspace(
            &Point3::new(-0.03, 0.0, 0.2),
            &limits,
            0.03
        ));
        assert!(!inside_workspace(
            &Point3::new(0.1, 0.54, 0.2),
            &limits,
            0.02
        ));
    }
}
