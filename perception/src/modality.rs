//! The five input streams of eq. 1 and which of them a window carries.

use serde::{Deserialize, Serialize};

use crate::PerceptionError;

/// Skin cells over both hands (44 each); the left hand's are `0..44`.
pub const CELLS: usize = 88;
/// Features per tactile point: `x, y, z, r, g, b` (eq. 4).
pub const POINT_FEATURES: usize = 6;
/// Raw skin features per frame: proximity, force and distance of each of
/// the 88 cells (`s_t`, 3 x 88), stored channel-major.
pub const RAW_SKIN_FEATURES: usize = 3 * CELLS;
/// Virtual skin wrench features per frame: force wrench then proximity
/// wrench, 2 x 6 (eq. 10).
pub const SKIN_WRENCH_FEATURES: usize = 12;
/// Pose features per frame: `x, y, z, qx, qy, qz, qw`.
pub const POSE_FEATURES: usize = 7;
/// Wrist force/torque features per frame.
pub const WRIST_WRENCH_FEATURES: usize = 6;

/// One of the five modalities (the paper's M1 to M5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Modality {
    /// M1: the tactile point cloud.
    PointCloud,
    /// M2: raw skin signals.
    RawSkin,
    /// M3: the virtual skin wrenches.
    SkinWrenches,
    /// M4: the end-effector pose.
    Pose,
    /// M5: the wrist force/torque wrench.
    WristWrench,
}

impl Modality {
    /// All five, M1 to M5, in token order.
    pub const ALL: [Modality; 5] = [
        Self::PointCloud,
        Self::RawSkin,
        Self::SkinWrenches,
        Self::Pose,
        Self::WristWrench,
    ];

    /// Features per frame of this modality.
    pub fn features(self) -> usize {
        match self {
            Self::PointCloud => CELLS * POINT_FEATURES,
            Self::RawSkin => RAW_SKIN_FEATURES,
            Self::SkinWrenches => SKIN_WRENCH_FEATURES,
            Self::Pose => POSE_FEATURES,
            Self::WristWrench => WRIST_WRENCH_FEATURES,
        }
    }

    /// Token index, 0 for M1 to 4 for M5.
    pub fn index(self) -> usize {
        self as usize
    }
}

/// Which modalities a window carries; missing ones are masked out of the
/// fusion (eq. 15).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Availability(pub [bool; 5]);

impl Availability {
    /// All five modalities.
    pub fn all() -> Self {
        Self([true; 5])
    }

    /// From the paper's subset names, e.g. `M123` or `M12345`.
    pub fn from_subset(name: &str) -> Result<Self, PerceptionError> {
        let digits = name.strip_prefix('M').unwrap_or("");
        let mut a = [false; 5];
        for ch in digits.chars() {
            match ch.to_digit(10) {
                Some(d @ 1..=5) => a[d as usize - 1] = true,
                _ => {
                    return Err(PerceptionError::BadInput {
                        what: format!("modality subset `{name}`"),
                        reason: "expected M followed by digits 1 to 5, e.g. M123".into(),
                    })
                }
            }
        }
        if !a.iter().any(|&x| x) {
            return Err(PerceptionError::BadInput {
                what: format!("modality subset `{name}`"),
                reason: "names no modality".into(),
            });
        }
        Ok(Self(a))
    }

    /// Whether modality `m` is present.
    pub fn has(&self, m: Modality) -> bool {
        self.0[m.index()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_parse() {
        assert_eq!(
            Availability::from_subset("M12345").unwrap(),
            Availability::all()
        );
        let a = Availability::from_subset("M13").unwrap();
        assert!(
            a.has(Modality::PointCloud)
                && !a.has(Modality::RawSkin)
                && a.has(Modality::SkinWrenches)
        );
        assert!(Availability::from_subset("M").is_err());
        assert!(Availability::from_subset("M16").is_err());
        assert!(Availability::from_subset("123").is_err());
    }
}
