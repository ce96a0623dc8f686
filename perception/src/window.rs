//! One classifier input: `T` frames of the five modalities, the hand mask
//! and the modality availability.

use crate::error::check_slice;
use crate::{
    Availability, Modality, PerceptionError, CELLS, POINT_FEATURES, POSE_FEATURES,
    RAW_SKIN_FEATURES, SKIN_WRENCH_FEATURES, WRIST_WRENCH_FEATURES,
};

/// One frame of eq. 1, as the classifier reads it (f32, physical units
/// before normalisation: m, N, N m, dimensionless proximity).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameFeatures {
    /// `P_t`, 88 x 6, row per cell: `x, y, z` (m, world frame, or relative
    /// to the primary hand with `points_relative_to_hand`) and `r, g, b`.
    pub point_cloud: [[f32; POINT_FEATURES]; CELLS],
    /// `s_t`, 3 x 88, channel-major: 88 proximities, 88 forces (N), 88
    /// distances (m, `rho`).
    pub raw_skin: [f32; RAW_SKIN_FEATURES],
    /// `W_skin`, force wrench then proximity wrench (N, N m; virtual units
    /// for proximity).
    pub skin_wrenches: [f32; SKIN_WRENCH_FEATURES],
    /// `q_t`: `x, y, z` (m) and `qx, qy, qz, qw`.
    pub pose: [f32; POSE_FEATURES],
    /// `W_ft` (N, N m).
    pub wrist_wrench: [f32; WRIST_WRENCH_FEATURES],
}

impl Default for FrameFeatures {
    fn default() -> Self {
        Self {
            point_cloud: [[0.0; POINT_FEATURES]; CELLS],
            raw_skin: [0.0; RAW_SKIN_FEATURES],
            skin_wrenches: [0.0; SKIN_WRENCH_FEATURES],
            pose: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            wrist_wrench: [0.0; WRIST_WRENCH_FEATURES],
        }
    }
}

/// A window: each modality's frames stored time-major, flat (`frames x
/// features`), plus which hand's points are active and which modalities are
/// present. Build it with [`Window::from_frames`] or fill the fields and
/// call [`Window::validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    /// Frames in the window, `T`.
    pub frames: usize,
    /// `frames x 88 x 6`.
    pub point_cloud: Vec<f32>,
    /// `frames x 264`.
    pub raw_skin: Vec<f32>,
    /// `frames x 12`.
    pub skin_wrenches: Vec<f32>,
    /// `frames x 7`.
    pub pose: Vec<f32>,
    /// `frames x 6`.
    pub wrist_wrench: Vec<f32>,
    /// Which of the 88 points are active (left hand `0..44`, right `44..88`).
    pub hand_mask: [bool; CELLS],
    /// Which modalities the window carries.
    pub availability: Availability,
}

impl Window {
    /// A window from its frames.
    pub fn from_frames(
        frames: &[FrameFeatures],
        hand_mask: [bool; CELLS],
        availability: Availability,
    ) -> Result<Self, PerceptionError> {
        let n = frames.len();
        let mut w = Self {
            frames: n,
            point_cloud: Vec::with_capacity(n * CELLS * POINT_FEATURES),
            raw_skin: Vec::with_capacity(n * RAW_SKIN_FEATURES),
            skin_wrenches: Vec::with_capacity(n * SKIN_WRENCH_FEATURES),
            pose: Vec::with_capacity(n * POSE_FEATURES),
            wrist_wrench: Vec::with_capacity(n * WRIST_WRENCH_FEATURES),
            hand_mask,
            availability,
        };
        for f in frames {
            w.point_cloud.extend(f.point_cloud.iter().flatten());
            w.raw_skin.extend_from_slice(&f.raw_skin);
            w.skin_wrenches.extend_from_slice(&f.skin_wrenches);
            w.pose.extend_from_slice(&f.pose);
            w.wrist_wrench.extend_from_slice(&f.wrist_wrench);
        }
        w.validate()?;
        Ok(w)
    }

    /// The flat data of modality `m`.
    pub fn modality(&self, m: Modality) -> &[f32] {
        match m {
            Modality::PointCloud => &self.point_cloud,
            Modality::RawSkin => &self.raw_skin,
            Modality::SkinWrenches => &self.skin_wrenches,
            Modality::Pose => &self.pose,
            Modality::WristWrench => &self.wrist_wrench,
        }
    }

    /// The flat data of modality `m`, mutable.
    pub fn modality_mut(&mut self, m: Modality) -> &mut [f32] {
        match m {
            Modality::PointCloud => &mut self.point_cloud,
            Modality::RawSkin => &mut self.raw_skin,
            Modality::SkinWrenches => &mut self.skin_wrenches,
            Modality::Pose => &mut self.pose,
            Modality::WristWrench => &mut self.wrist_wrench,
        }
    }

    /// Checks the shapes (`frames x features` per modality), that every
    /// number is finite, that at least one modality is present and that a
    /// present point cloud has at least one active point.
    pub fn validate(&self) -> Result<(), PerceptionError> {
        if self.frames == 0 {
            return Err(PerceptionError::WrongShape {
                what: "window.frames".into(),
                expected: 1,
                actual: 0,
            });
        }
        for m in Modality::ALL {
            let what = format!("window.{}", modality_name(m));
            check_slice(&what, self.modality(m), self.frames * m.features())?;
        }
        if !self.availability.0.iter().any(|&a| a) {
            return Err(PerceptionError::BadInput {
                what: "window.availability".into(),
                reason: "no modality is available".into(),
            });
        }
        if self.availability.has(Modality::PointCloud) && !self.hand_mask.iter().any(|&m| m) {
            return Err(PerceptionError::BadInput {
                what: "window.hand_mask".into(),
                reason: "the point cloud is available but no point is active".into(),
            });
        }
        Ok(())
    }
}

/// The field name of modality `m` in [`Window`].
pub fn modality_name(m: Modality) -> &'static str {
    match m {
        Modality::PointCloud => "point_cloud",
        Modality::RawSkin => "raw_skin",
        Modality::SkinWrenches => "skin_wrenches",
        Modality::Pose => "pose",
        Modality::WristWrench => "wrist_wrench",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_check_shape_values_and_mask() {
        let frames = vec![FrameFeatures::default(); 4];
        let mut mask = [false; CELLS];
        mask[..44].fill(true);
        let w = Window::from_frames(&frames, mask, Availability::all()).unwrap();
        assert_eq!(w.point_cloud.len(), 4 * 88 * 6);
        let mut bad = w.clone();
        bad.pose.pop();
        let e = bad.validate().unwrap_err();
        assert!(
            matches!(e, PerceptionError::WrongShape { .. })
                && e.to_string().contains("window.pose"),
            "{e}"
        );
        let mut bad = w.clone();
        bad.raw_skin[17] = f32::NAN;
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("window.raw_skin[17]"), "{e}");
        let mut bad = w.clone();
        bad.hand_mask = [false; CELLS];
        assert!(bad.validate().is_err());
        bad.availability = Availability::from_subset("M2345").unwrap();
        bad.validate().unwrap();
        assert!(Window::from_frames(&[], mask, Availability::all()).is_err());
    }
}
