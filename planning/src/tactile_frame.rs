//! One hand's tactile data for one time step, as plain world-frame
//! geometry. The mission converts the robot's skin observation into this.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::PlanningError;

/// One hand's tactile data for one time step, in the world frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TactileFrame {
    /// Points of the tactile point cloud that are in contact.
    pub contacts: Vec<Point3<f64>>,
    /// One proximity ray per skin cell.
    pub rays: Vec<ProximityRay>,
    /// The hand's motion since the previous frame (its box sweeps free space).
    pub sweep: Option<HandSweep>,
}

/// A skin cell's proximity measurement as a ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProximityRay {
    /// The cell's position.
    pub origin: Point3<f64>,
    /// The cell's outward normal (need not be unit length, must not be zero).
    pub direction: Vector3<f64>,
    /// Distance to the detected surface, or `None` when nothing was detected
    /// within range. A distance beyond the map's proximity range counts as no
    /// detection.
    pub hit_distance_m: Option<f64>,
}

/// The hand's pose at the previous frame and at this one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandSweep {
    /// Pose at the previous frame (the first frame: the same as `to`).
    pub from: Isometry3<f64>,
    /// Pose now.
    pub to: Isometry3<f64>,
}

fn finite_point(p: &Point3<f64>, what: impl FnOnce() -> String) -> Result<(), PlanningError> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(PlanningError::NonFinite { what: what() })
    }
}

fn finite_pose(p: &Isometry3<f64>, what: impl Fn() -> String) -> Result<(), PlanningError> {
    let q = p.rotation.coords;
    if p.translation.vector.iter().all(|x| x.is_finite()) && q.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(PlanningError::NonFinite { what: what() })
    }
}

impl TactileFrame {
    /// Checks every number, naming the first bad one; `frame` is this
    /// frame's position in the batch, for the message.
    pub fn validate(&self, frame: usize) -> Result<(), PlanningError> {
        for (i, c) in self.contacts.iter().enumerate() {
            finite_point(c, || format!("frame {frame} contact {i}"))?;
        }
        for (i, r) in self.rays.iter().enumerate() {
            finite_point(&r.origin, || format!("frame {frame} ray {i} origin"))?;
            let n = r.direction.norm();
            if !n.is_finite() {
                return Err(PlanningError::NonFinite {
                    what: format!("frame {frame} ray {i} direction"),
                });
            }
            if n < 1e-12 {
                return Err(PlanningError::InvalidInput {
                    what: format!("frame {frame} ray {i} direction length"),
                    value: n.to_string(),
                    range: "> 0",
                });
            }
            if let Some(d) = r.hit_distance_m {
                if d.is_nan() || d < 0.0 {
                    return Err(PlanningError::InvalidInput {
                        what: format!("frame {frame} ray {i} hit_distance_m"),
                        value: d.to_string(),
                        range: "[0, inf]",
                    });
                }
            }
        }
        if let Some(s) = &self.sweep {
            finite_pose(&s.from, || format!("frame {frame} sweep.from"))?;
            finite_pose(&s.to, || format!("frame {frame} sweep.to"))?;
        }
        Ok(())
    }
}
