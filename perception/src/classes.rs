//! The classifier's label spaces: 34 object classes (33 objects and a
//! negative class) and 4 weight classes.

use serde::{Deserialize, Serialize};

use crate::PerceptionError;

/// Object classes: 33 objects plus the negative class (paper Sec. III-A).
pub const OBJECT_CLASSES: usize = 34;

/// Weight classes: `none, light, medium, heavy`.
pub const WEIGHT_CLASSES: usize = 4;

/// The object class index of "no object" (the paper's negative class). The
/// object catalogue maps the other indices, 0..33, to names.
pub const NEGATIVE_OBJECT: usize = OBJECT_CLASSES - 1;

/// A weight class (paper Sec. IV-A): light 0-150 g, medium 150-300 g, heavy
/// more than 300 g; `None` goes with the negative object class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightClass {
    /// No object (the negative class).
    None,
    /// 0 to 0.150 kg.
    Light,
    /// 0.150 to 0.300 kg.
    Medium,
    /// Over 0.300 kg.
    Heavy,
}

impl WeightClass {
    /// All four, in index order.
    pub const ALL: [WeightClass; WEIGHT_CLASSES] =
        [Self::None, Self::Light, Self::Medium, Self::Heavy];

    /// The index of the class in the weight head's output.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class at index `i` of the weight head's output.
    pub fn from_index(i: usize) -> Result<Self, PerceptionError> {
        Self::ALL
            .get(i)
            .copied()
            .ok_or(PerceptionError::WrongShape {
                what: "weight class index".into(),
                expected: WEIGHT_CLASSES,
                actual: i,
            })
    }

    /// The class of an object of mass `mass_kg` (boundaries belong to the
    /// lighter class: exactly 0.150 kg is light).
    pub fn from_mass_kg(mass_kg: f64) -> Self {
        if mass_kg <= 0.150 {
            Self::Light
        } else if mass_kg <= 0.300 {
            Self::Medium
        } else {
            Self::Heavy
        }
    }

    /// The heaviest mass of the class, kg (its upper boundary belongs to
    /// it); `None` for heavy, which has no bound. The negative class's is
    /// 0: no object.
    pub fn max_mass_kg(self) -> Option<f64> {
        match self {
            Self::None => Some(0.0),
            Self::Light => Some(0.150),
            Self::Medium => Some(0.300),
            Self::Heavy => None,
        }
    }

    /// The lower-case name used in configs and reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Light => "light",
            Self::Medium => "medium",
            Self::Heavy => "heavy",
        }
    }
}

/// A label pair: what the object is and how heavy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Label {
    /// Object class index in `0..OBJECT_CLASSES`.
    pub object: usize,
    /// Weight class.
    pub weight: WeightClass,
}

impl Label {
    /// A label, checking the object index.
    pub fn new(object: usize, weight: WeightClass) -> Result<Self, PerceptionError> {
        if object >= OBJECT_CLASSES {
            return Err(PerceptionError::WrongShape {
                what: "object class index".into(),
                expected: OBJECT_CLASSES,
                actual: object,
            });
        }
        Ok(Self { object, weight })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_classes_by_mass_and_index() {
        assert_eq!(WeightClass::from_mass_kg(0.150), WeightClass::Light);
        assert_eq!(WeightClass::from_mass_kg(0.151), WeightClass::Medium);
        assert_eq!(WeightClass::from_mass_kg(0.301), WeightClass::Heavy);
        for (i, w) in WeightClass::ALL.iter().enumerate() {
            assert_eq!(w.index(), i);
            assert_eq!(WeightClass::from_index(i).unwrap(), *w);
        }
        assert!(WeightClass::from_index(4).is_err());
        assert!(Label::new(34, WeightClass::None).is_err());
    }
}
