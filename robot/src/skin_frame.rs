//! One hand's skin at one time step: a reading per cell, in layout order.

use serde::{Deserialize, Serialize};

use crate::error::check_finite;
use crate::{RobotError, SkinCellReading, SkinLayout};

/// One hand's skin readings for one frame, one per cell in the order of the
/// hand's [`SkinLayout`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkinFrame {
    /// The readings, `cells[k]` for layout cell `k`.
    pub cells: Vec<SkinCellReading>,
}

impl SkinFrame {
    /// A frame in which every cell of `layout` sees and feels nothing.
    pub fn idle(layout: &SkinLayout) -> Self {
        Self {
            cells: layout
                .cells
                .iter()
                .map(|c| SkinCellReading::idle(c.pose_in_hand))
                .collect(),
        }
    }

    /// How many cells report valid data this frame.
    pub fn valid_count(&self) -> usize {
        self.cells.iter().filter(|c| c.valid).count()
    }

    /// Checks the frame: `expected_cells` readings, every number finite,
    /// proximity in `[0, 1]`, distances in `[0, inf)`; `what` names the frame
    /// in messages (e.g. `left.skin`).
    pub fn validate(&self, what: &str, expected_cells: usize) -> Result<(), RobotError> {
        if self.cells.len() != expected_cells {
            return Err(RobotError::WrongSize {
                what: format!("{what}.cells"),
                expected: expected_cells,
                actual: self.cells.len(),
            });
        }
        for (k, c) in self.cells.iter().enumerate() {
            let t = c.pose_in_hand.translation.vector;
            let q = c.pose_in_hand.rotation.coords;
            for (i, v) in t.iter().chain(q.iter()).enumerate() {
                check_finite(|| format!("{what}.cells[{k}].pose_in_hand[{i}]"), *v)?;
            }
            check_finite(
                || format!("{what}.cells[{k}].proximity_raw"),
                c.proximity_raw,
            )?;
            if !(0.0..=1.0).contains(&c.proximity_raw) {
                return Err(RobotError::OutOfRange {
                    what: format!("{what}.cells[{k}].proximity_raw"),
                    value: c.proximity_raw,
                    range: "[0, 1]",
                });
            }
            if let Some(d) = c.distance_m {
                check_finite(|| format!("{what}.cells[{k}].distance_m"), d)?;
                if d < 0.0 {
                    return Err(RobotError::OutOfRange {
                        what: format!("{what}.cells[{k}].distance_m"),
                        value: d,
                        range: "[0, inf) m",
                    });
                }
            }
            for (i, f) in c.forces_n.iter().enumerate() {
                check_finite(|| format!("{what}.cells[{k}].forces_n[{i}]"), *f)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_frames_name_the_field() {
        let layout = SkinLayout::tomm_hand();
        let mut f = SkinFrame::idle(&layout);
        assert!(f.validate("left.skin", 44).is_ok());
        assert_eq!(f.valid_count(), 44);
        f.cells[5].forces_n[2] = f64::NAN;
        let e = f.validate("left.skin", 44).unwrap_err().to_string();
        assert!(e.contains("left.skin.cells[5].forces_n[2]"), "{e}");
        f.cells[5].forces_n[2] = 0.0;
        f.cells[9].distance_m = Some(-0.01);
        let e = f.validate("left.skin", 44).unwrap_err().to_string();
        assert!(
            e.contains("cells[9].distance_m") && e.contains("[0, inf)"),
            "{e}"
        );
        f.cells.pop();
        assert!(matches!(
            f.validate("left.skin", 44),
            Err(RobotError::WrongSize {
                expected: 44,
                actual: 43,
                ..
            })
        ));
    }
}
