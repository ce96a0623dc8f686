//! The push that starts classification (paper 003, III-B b, eq. 3): the
//! contact normal `n = (p_hand - mean(p_contact)) / ||.||`, projected onto
//! the table plane, and a push of about 5 cm along `-n`, into the object.

use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::{PlanningError, PushConfig};

/// Where the push normal came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormalSource {
    /// Eq. 3 on the contact points.
    Contacts,
    /// Eq. 3 was degenerate (contact under or over the hand); the opposite
    /// of the hand's approach direction was used instead.
    ApproachDirection,
}

/// A straight push.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushPlan {
    /// Hand centre at the start.
    pub start_m: Point3<f64>,
    /// Hand centre at the end.
    pub end_m: Point3<f64>,
    /// The contact normal in the table plane, pointing from the object to
    /// the hand.
    pub normal: Unit<Vector3<f64>>,
    /// Where `normal` came from.
    pub normal_source: NormalSource,
    /// Speed limit.
    pub max_speed_m_per_s: f64,
    /// Force limit.
    pub max_force_n: f64,
}

impl PushPlan {
    /// Push direction, `-normal`.
    pub fn direction(&self) -> Unit<Vector3<f64>> {
        -self.normal
    }

    /// Push length.
    pub fn distance_m(&self) -> f64 {
        (self.end_m - self.start_m).norm()
    }

    /// Shortest time at the speed limit.
    pub fn min_duration_s(&self) -> f64 {
        self.distance_m() / self.max_speed_m_per_s
    }
}

/// Eq. 3 without projection: the unit vector from the mean contact point to
/// the hand. Errors on no contacts, non-finite input, or a hand on the mean.
pub fn contact_normal(
    hand_m: &Point3<f64>,
    contacts: &[Point3<f64>],
) -> Result<Unit<Vector3<f64>>, PlanningError> {
    let d = hand_minus_mean(hand_m, contacts)?;
    Unit::try_new(d, 1e-12).ok_or(PlanningError::DegenerateNormal {
        length_m: d.norm(),
        horizontal_fraction: 0.0,
        min_length_m: 1e-12,
        min_horizontal_fraction: 0.0,
    })
}

fn hand_minus_mean(
    hand_m: &Point3<f64>,
    contacts: &[Point3<f64>],
) -> Result<Vector3<f64>, PlanningError> {
    if contacts.is_empty() {
        return Err(PlanningError::Empty {
            what: "contact points",
        });
    }
    if !hand_m.iter().all(|x| x.is_finite()) {
        return Err(PlanningError::NonFinite {
            what: "hand position".into(),
        });
    }
    let mut sum = Vector3::zeros();
    for (i, c) in contacts.iter().enumerate() {
        if !c.iter().all(|x| x.is_finite()) {
            return Err(PlanningError::NonFinite {
                what: format!("contact point {i}"),
            });
        }
        sum += c.coords;
    }
    Ok(hand_m.coords - sum / contacts.len() as f64)
}

/// Eq. 3 projected onto the table plane, with the degenerate guard: when
/// `|p_hand - mean|` is below `min_normal_length_m` or its horizontal share
/// below `min_horizontal_fraction`, the opposite of `approach_direction`
/// (the way the hand was moving when it met the object) is used, if that is
/// horizontal enough; otherwise the error says which guard failed.
pub fn push_normal(
    hand_m: &Point3<f64>,
    contacts: &[Point3<f64>],
    approach_direction: Option<&Vector3<f64>>,
    cfg: &PushConfig,
) -> Result<(Unit<Vector3<f64>>, NormalSource), PlanningError> {
    let d = hand_minus_mean(hand_m, contacts)?;
    let length_m = d.norm();
    let horizontal = Vector3::new(d.x, d.y, 0.0);
    let horizontal_fraction = if length_m > 0.0 {
        horizontal.norm() / length_m
    } else {
        0.0
    };
    if length_m >= cfg.min_normal_length_m && horizontal_fraction >= cfg.min_horizontal_fraction {
        return Ok((Unit::new_normalize(horizontal), NormalSource::Contacts));
    }
    if let Some(a) = approach_direction {
        let n = a.norm();
        let h = Vector3::new(-a.x, -a.y, 0.0);
        if n.is_finite() && n > 0.0 && h.norm() / n >= cfg.min_horizontal_fraction {
            return Ok((Unit::new_normalize(h), NormalSource::ApproachDirection));
        }
    }
    Err(PlanningError::DegenerateNormal {
        length_m,
        horizontal_fraction,
        min_length_m: cfg.min_normal_length_m,
        min_horizontal_fraction: cfg.min_horizontal_fraction,
    })
}

/// The first push: from the hand's position, `push_distance_m` along `-n`.
pub fn plan_push(
    hand_m: &Point3<f64>,
    contacts: &[Point3<f64>],
    approach_direction: Option<&Vector3<f64>>,
    cfg: &PushConfig,
) -> Result<PushPlan, PlanningError> {
    cfg.validate()?;
    let (normal, normal_source) = push_normal(hand_m, contacts, approach_direction, cfg)?;
    Ok(PushPlan {
        start_m: *hand_m,
        end_m: hand_m - normal.into_inner() * cfg.push_distance_m,
        normal,
        normal_source,
        max_speed_m_per_s: cfg.max_speed_m_per_s,
        max_force_n: cfg.max_force_n,
    })
}

/// Estimated object centre from one side's contacts: their mean, moved
/// `assumed_object_radius_m` into the object along `-normal`, at the
/// contacts' mean height.
pub fn estimate_object_centre(
    contacts: &[Point3<f64>],
    normal: &Unit<Vector3<f64>>,
    cfg: &PushConfig,
) -> Result<Point3<f64>, PlanningError> {
    let mean = hand_minus_mean(&Point3::origin(), contacts)?;
    Ok(Point3::from(-mean) - normal.into_inner() * cfg.assumed_object_radius_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq3_points_from_contacts_to_hand() {
        let n = contact_normal(
            &Point3::new(0.0, 0.0, 0.0),
            &[Point3::new(1.0, 1.0, 0.0), Point3::new(1.0, -1.0, 0.0)],
        )
        .unwrap();
        assert!((n.into_inner() - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn projection_drops_the_vertical_part() {
        let cfg = PushConfig::default();
        let (n, src) = push_normal(
            &Point3::new(0.0, 0.0, 0.1),
            &[Point3::new(0.05, 0.0, 0.05)],
            None,
            &cfg,
        )
        .unwrap();
        assert_eq!(src, NormalSource::Contacts);
        assert!((n.into_inner() - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn contact_under_the_hand_uses_the_approach_or_errors() {
        let cfg = PushConfig::default();
        let hand = Point3::new(0.5, 0.0, 0.1);
        let under = [Point3::new(0.5, 0.001, 0.0)];
        let e = push_normal(&hand, &under, None, &cfg).unwrap_err();
        assert!(matches!(e, PlanningError::DegenerateNormal { .. }), "{e}");
        let (n, src) =
            push_normal(&hand, &under, Some(&Vector3::new(0.0, 1.0, 0.0)), &cfg).unwrap();
        assert_eq!(src, NormalSource::ApproachDirection);
        assert!((n.into_inner() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
        assert!(push_normal(&hand, &under, Some(&Vector3::new(0.0, 0.0, -1.0)), &cfg).is_err());
    }

    #[test]
    fn empty_and_nan_inputs_are_errors() {
        let cfg = PushConfig::default();
        let hand = Point3::new(0.5, 0.0, 0.1);
        assert!(matches!(
            plan_push(&hand, &[], None, &cfg),
            Err(PlanningError::Empty { .. })
        ));
        assert!(matches!(
            plan_push(&hand, &[Point3::new(f64::NAN, 0.0, 0.0)], None, &cfg),
            Err(PlanningError::NonFinite { .. })
        ));
    }

    #[test]
    fn push_is_five_cm_into_the_object() {
        let cfg = PushConfig::default();
        let p = plan_push(
            &Point3::new(0.5, 0.0, 0.085),
            &[Point3::new(0.53, 0.0, 0.05)],
            None,
            &cfg,
        )
        .unwrap();
        assert!((p.distance_m() - 0.05).abs() < 1e-12);
        assert!((p.end_m - Point3::new(0.55, 0.0, 0.085)).norm() < 1e-12);
        assert!((p.min_duration_s() - 2.0).abs() < 1e-9);
    }
}
