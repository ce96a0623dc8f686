//! Where a hand's skin cells sit: the hand's box, and each cell's pose and
//! outward normal in the hand frame. The simulator builds its skin from it
//! and perception builds point clouds and virtual wrenches from it.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::check_finite;
use crate::RobotError;

/// Which part of the hand a cell covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SkinRegion {
    /// The palm (hand frame +z face).
    Palm,
    /// The back of the hand (-z face).
    Back,
    /// The fingertip edge (+x face).
    TipEdge,
    /// A side edge (+y or -y face).
    SideEdge,
}

/// One cell's place on the hand.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkinCellPose {
    /// Which face it covers.
    pub region: SkinRegion,
    /// The cell frame in the hand frame: origin at the cell's centre on the
    /// hand's surface, local z the outward normal (the proximity sensor's
    /// axis and the direction of the virtual force, paper eq. 7).
    pub pose_in_hand: Isometry3<f64>,
}

impl SkinCellPose {
    /// The cell's centre in the hand frame, m.
    pub fn position_in_hand_m(&self) -> Point3<f64> {
        Point3::from(self.pose_in_hand.translation.vector)
    }

    /// The cell's outward unit normal in the hand frame.
    pub fn normal_in_hand(&self) -> Vector3<f64> {
        self.pose_in_hand.rotation * Vector3::z()
    }
}

/// A hand's skin: the hand body as a box, and its cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkinLayout {
    /// Half extents of the hand's box (x along the fingers, y across the
    /// palm, z out of the palm), m. The hand frame is at the box's centre.
    pub hand_half_extents_m: Vector3<f64>,
    /// Radius of a cell's sensitive disc (the hexagon's inscribed circle), m.
    pub cell_radius_m: f64,
    /// Centres of the three force sub-electrodes in the cell's xy plane, m.
    pub sub_electrode_offsets_m: [Vector2<f64>; 3],
    /// The cells, in a fixed order that every frame's readings follow.
    pub cells: Vec<SkinCellPose>,
}

impl Default for SkinLayout {
    fn default() -> Self {
        Self::tomm_hand()
    }
}

/// Cells per hand on the paper's robot (TOMM): 44.
pub const CELLS_PER_HAND: usize = 44;

impl SkinLayout {
    /// The paper's hand: a 0.12 x 0.08 x 0.03 m box with 44 hexagonal cells
    /// at 2 cm pitch: 20 on the palm (four offset rows of five), 12 on the
    /// back (three rows of four), 4 on the fingertip edge and 4 on each side
    /// edge. The wrist end (-x) carries no cells.
    pub fn tomm_hand() -> Self {
        let pitch_m = 0.02;
        let row_m = pitch_m * 3f64.sqrt() / 2.0;
        let half = Vector3::new(0.06, 0.04, 0.015);
        let mut cells = Vec::with_capacity(CELLS_PER_HAND);
        let palm = UnitQuaternion::identity();
        let back = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let tip = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), FRAC_PI_2);
        let side_pos = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), -FRAC_PI_2);
        let side_neg = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2);
        let mut push = |region, p: Vector3<f64>, r: UnitQuaternion<f64>| {
            cells.push(SkinCellPose {
                region,
                pose_in_hand: Isometry3::from_parts(Translation3::from(p), r),
            })
        };
        for row in 0..4 {
            let y = (row as f64 - 1.5) * row_m;
            let shift = if row % 2 == 0 { -0.25 } else { 0.25 } * pitch_m;
            for col in 0..5 {
                let x = (col as f64 - 2.0) * pitch_m + shift;
                push(SkinRegion::Palm, Vector3::new(x, y, half.z), palm);
            }
        }
        for row in 0..3 {
            let y = (row as f64 - 1.0) * row_m;
            let shift = if row % 2 == 0 { 0.25 } else { -0.25 } * pitch_m;
            for col in 0..4 {
                let x = (col as f64 - 1.5) * pitch_m + shift;
                push(SkinRegion::Back, Vector3::new(x, y, -half.z), back);
            }
        }
        for k in 0..4 {
            let y = (k as f64 - 1.5) * pitch_m;
            push(SkinRegion::TipEdge, Vector3::new(half.x, y, 0.0), tip);
        }
        for (sign, r) in [(1.0, side_pos), (-1.0, side_neg)] {
            for k in 0..4 {
                let x = (k as f64 - 1.5) * pitch_m;
                push(SkinRegion::SideEdge, Vector3::new(x, sign * half.y, 0.0), r);
            }
        }
        let sub_r = 0.005;
        let sub = |a: f64| Vector2::new(sub_r * a.cos(), sub_r * a.sin());
        let third = 2.0 * std::f64::consts::PI / 3.0;
        Self {
            hand_half_extents_m: half,
            cell_radius_m: pitch_m / 2.0,
            sub_electrode_offsets_m: [
                sub(FRAC_PI_2),
                sub(FRAC_PI_2 + third),
                sub(FRAC_PI_2 + 2.0 * third),
            ],
            cells,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when the layout has no cells.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Checks the layout: positive finite box and radius, unit normals,
    /// every cell centre on the box's surface (within 1 mm).
    pub fn validate(&self) -> Result<(), RobotError> {
        for (k, h) in self.hand_half_extents_m.iter().enumerate() {
            check_finite(|| format!("skin layout hand_half_extents_m[{k}]"), *h)?;
            if *h <= 0.0 {
                return Err(RobotError::OutOfRange {
                    what: format!("skin layout hand_half_extents_m[{k}]"),
                    value: *h,
                    range: "> 0 m",
                });
            }
        }
        check_finite(|| "skin layout cell_radius_m".into(), self.cell_radius_m)?;
        if self.cell_radius_m <= 0.0 {
            return Err(RobotError::OutOfRange {
                what: "skin layout cell_radius_m".into(),
                value: self.cell_radius_m,
                range: "> 0 m",
            });
        }
        for (i, c) in self.cells.iter().enumerate() {
            let p = c.pose_in_hand.translation.vector;
            for k in 0..3 {
                check_finite(|| format!("skin layout cells[{i}] position[{k}]"), p[k])?;
            }
            let outside = (p.abs() - self.hand_half_extents_m).max();
            let on_face = (0..3).any(|k| (p[k].abs() - self.hand_half_extents_m[k]).abs() < 1e-3);
            if outside > 1e-3 || !on_face {
                return Err(RobotError::OutOfRange {
                    what: format!("skin layout cells[{i}] distance outside the hand box"),
                    value: outside,
                    range: "on the box surface within 1e-3 m",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_hand_has_44_cells_on_its_surface_with_outward_normals() {
        let l = SkinLayout::tomm_hand();
        assert_eq!(l.len(), CELLS_PER_HAND);
        l.validate().unwrap();
        for c in &l.cells {
            let p = c.position_in_hand_m().coords;
            let n = c.normal_in_hand();
            assert!((n.norm() - 1.0).abs() < 1e-12);
            // Outward: the normal points away from the box centre, along the
            // axis of the face the cell sits on.
            let axis = (0..3)
                .max_by(|&a, &b| {
                    (p[a] / l.hand_half_extents_m[a])
                        .abs()
                        .total_cmp(&(p[b] / l.hand_half_extents_m[b]).abs())
                })
                .unwrap();
            assert!(n[axis] * p[axis].signum() > 0.999, "{c:?}");
        }
        // Neighbouring cells are about one pitch apart, never overlapping.
        for (i, a) in l.cells.iter().enumerate() {
            for b in &l.cells[i + 1..] {
                let d = (a.position_in_hand_m() - b.position_in_hand_m()).norm();
                assert!(d > 0.0199, "cells {d} m apart");
            }
        }
        let palm = l
            .cells
            .iter()
            .filter(|c| c.region == SkinRegion::Palm)
            .count();
        assert_eq!(palm, 20);
    }

    #[test]
    fn a_cell_off_the_surface_is_named() {
        let mut l = SkinLayout::tomm_hand();
        l.cells[7].pose_in_hand.translation.vector.z += 0.01;
        let err = l.validate().unwrap_err();
        assert!(err.to_string().contains("cells[7]"), "{err}");
    }
}
