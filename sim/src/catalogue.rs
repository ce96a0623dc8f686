//! The object catalogue (`configs/objects.toml`): the paper's 33 objects and
//! the `negative` class, each with its shape, friction and weight variants.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::SimError;

/// The paper's weight classes (SPEC section 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightClass {
    /// 0-150 g.
    Light,
    /// 150-300 g.
    Medium,
    /// More than 300 g.
    Heavy,
}

impl WeightClass {
    /// The class's mass range `[low, high)` in kg (heavy: up to 5 kg here).
    pub fn range_kg(self) -> (f64, f64) {
        match self {
            WeightClass::Light => (0.0, 0.150),
            WeightClass::Medium => (0.150, 0.300),
            WeightClass::Heavy => (0.300, 5.0),
        }
    }

    /// `light`, `medium` or `heavy`.
    pub fn name(self) -> &'static str {
        match self {
            WeightClass::Light => "light",
            WeightClass::Medium => "medium",
            WeightClass::Heavy => "heavy",
        }
    }
}

/// An object's collision shape, standing on the table with its base at
/// `z = 0` in the object frame's xy plane and its axis along z.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObjectShape {
    /// A box with these full side lengths `[x, y, z]`, m.
    Box {
        /// Full side lengths, m.
        size_m: [f64; 3],
    },
    /// An upright cylinder.
    Cylinder {
        /// Radius, m.
        radius_m: f64,
        /// Height, m.
        height_m: f64,
    },
    /// A ball resting on the table.
    Sphere {
        /// Radius, m.
        radius_m: f64,
    },
    /// The convex hull of a truncated cone (bowls, cups, bottles that taper),
    /// approximated by 16 points per rim.
    Frustum {
        /// Radius at the base, m.
        bottom_radius_m: f64,
        /// Radius at the top, m.
        top_radius_m: f64,
        /// Height, m.
        height_m: f64,
    },
}

impl ObjectShape {
    /// Height of the object's top above its base, m.
    pub fn height_m(&self) -> f64 {
        match self {
            ObjectShape::Box { size_m } => size_m[2],
            ObjectShape::Cylinder { height_m, .. } | ObjectShape::Frustum { height_m, .. } => {
                *height_m
            }
            ObjectShape::Sphere { radius_m } => 2.0 * radius_m,
        }
    }

    fn dimensions(&self) -> Vec<(&'static str, f64)> {
        match self {
            ObjectShape::Box { size_m } => vec![
                ("size_m[0]", size_m[0]),
                ("size_m[1]", size_m[1]),
                ("size_m[2]", size_m[2]),
            ],
            ObjectShape::Cylinder { radius_m, height_m } => {
                vec![("radius_m", *radius_m), ("height_m", *height_m)]
            }
            ObjectShape::Sphere { radius_m } => vec![("radius_m", *radius_m)],
            ObjectShape::Frustum {
                bottom_radius_m,
                top_radius_m,
                height_m,
            } => vec![
                ("bottom_radius_m", *bottom_radius_m),
                ("top_radius_m", *top_radius_m),
                ("height_m", *height_m),
            ],
        }
    }
}

/// One weight variant of an object.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WeightVariant {
    /// Its class.
    pub class: WeightClass,
    /// Its mass, kg (inside the class's range).
    pub mass_kg: f64,
}

/// One catalogue entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// The class name, e.g. `tomato_soup_can`.
    pub name: String,
    /// Where the dimensions come from (YCB id, or "paper addition, measured").
    pub source: String,
    /// The collision shape; `None` only for the `negative` class, which
    /// stands for pushes that meet no catalogue object and is never spawned.
    pub shape: Option<ObjectShape>,
    /// Friction coefficient of its surface.
    pub friction: f64,
    /// Its weight variants (one to three, distinct classes).
    pub weights: Vec<WeightVariant>,
}

impl ObjectSpec {
    /// The variant of `class`, if the object has one.
    pub fn variant(&self, class: WeightClass) -> Option<&WeightVariant> {
        self.weights.iter().find(|w| w.class == class)
    }
}

/// The catalogue file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalogue {
    /// The entries, in class order (the classifier's class indices).
    pub object: Vec<ObjectSpec>,
}

impl Catalogue {
    /// Reads and validates a catalogue file.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Io {
            path: p.clone(),
            message: e.to_string(),
        })?;
        Self::parse(&text, &p)
    }

    /// Parses and validates catalogue text; `path` names it in messages.
    pub fn parse(text: &str, path: &str) -> Result<Self, SimError> {
        let c: Catalogue = toml::from_str(text).map_err(|e| SimError::Parse {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        c.validate(path)?;
        Ok(c)
    }

    /// The entry called `name`.
    pub fn get(&self, name: &str) -> Option<&ObjectSpec> {
        self.object.iter().find(|o| o.name == name)
    }

    /// Number of object-weight categories (the negative class counts one).
    pub fn category_count(&self) -> usize {
        self.object.iter().map(|o| o.weights.len().max(1)).sum()
    }

    /// All names, comma separated, for error messages.
    pub fn names(&self) -> String {
        self.object
            .iter()
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Checks names unique, dimensions in `(0, 0.5] m`, friction in `[0, 2]`,
    /// one to three weight variants of distinct classes with masses inside
    /// their class; only `negative` may lack a shape.
    pub fn validate(&self, path: &str) -> Result<(), SimError> {
        for (i, o) in self.object.iter().enumerate() {
            let f = |field: &str| format!("object[{i}] ({}).{field}", o.name);
            if self.object[..i].iter().any(|p| p.name == o.name) {
                return Err(SimError::invalid(path, f("name"), &o.name, "unique"));
            }
            if !(o.friction.is_finite() && (0.0..=2.0).contains(&o.friction)) {
                return Err(SimError::invalid(path, f("friction"), o.friction, "[0, 2]"));
            }
            match &o.shape {
                None if o.name == "negative" => {
                    if !o.weights.is_empty() {
                        return Err(SimError::invalid(
                            path,
                            f("weights"),
                            o.weights.len(),
                            "none for the negative class",
                        ));
                    }
                    continue;
                }
                None => {
                    return Err(SimError::invalid(
                        path,
                        f("shape"),
                        "none",
                        "a shape (only `negative` has none)",
                    ))
                }
                Some(shape) => {
                    for (name, v) in shape.dimensions() {
                        if !(v.is_finite() && v > 0.0 && v <= 0.5) {
                            return Err(SimError::invalid(
                                path,
                                f(&format!("shape.{name}")),
                                v,
                                "(0, 0.5] m",
                            ));
                        }
                    }
                }
            }
            if o.weights.is_empty() || o.weights.len() > 3 {
                return Err(SimError::invalid(
                    path,
                    f("weights"),
                    o.weights.len(),
                    "1 to 3 variants",
                ));
            }
            for (k, w) in o.weights.iter().enumerate() {
                let (lo, hi) = w.class.range_kg();
                if !(w.mass_kg.is_finite() && w.mass_kg > lo.max(1e-3) - 1e-12 && w.mass_kg < hi) {
                    return Err(SimError::invalid(
                        path,
                        f(&format!("weights[{k}].mass_kg")),
                        w.mass_kg,
                        format!("[{}, {}) kg for class {}", lo.max(1e-3), hi, w.class.name()),
                    ));
                }
                if o.weights[..k].iter().any(|v| v.class == w.class) {
                    return Err(SimError::invalid(
                        path,
                        f(&format!("weights[{k}].class")),
                        w.class.name(),
                        "each class once",
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mass_outside_its_class_is_named() {
        let text = r#"
[[object]]
name = "can"
source = "test"
shape = { kind = "cylinder", radius_m = 0.03, height_m = 0.1 }
friction = 0.4
weights = [{ class = "light", mass_kg = 0.2 }]
"#;
        let e = Catalogue::parse(text, "objects.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("object[0] (can).weights[0].mass_kg") && e.contains("light"),
            "{e}"
        );
        let bad_kind = text.replace("cylinder", "torus");
        let e = Catalogue::parse(&bad_kind, "objects.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line"), "{e}");
    }
}
