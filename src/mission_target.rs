//! The mission file's `[target]`: an object class of the catalogue and one
//! of its weight variants, resolved to the classifier's label and the
//! variant's mass.

use anyhow::anyhow;
use handsight_perception::{Label, WeightClass};
use handsight_sim::Catalogue;
use serde::Deserialize;
use toml::Spanned;

use crate::mission_file::line_of;

/// `[target]` as written: `object` and `weight` names.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct TargetEntry {
    object: Spanned<String>,
    weight: Spanned<String>,
}

/// The target a mission file names, against its catalogue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionTarget {
    /// Object class index and weight class.
    pub label: Label,
    /// The catalogue's mass for that weight variant, kg.
    pub mass_kg: f64,
}

/// Parses a weight class name.
pub fn weight_from_name(name: &str) -> Option<WeightClass> {
    WeightClass::ALL.into_iter().find(|w| w.name() == name)
}

/// The perception weight class of a simulator weight class.
pub fn weight_of_sim(w: handsight_sim::WeightClass) -> WeightClass {
    match w {
        handsight_sim::WeightClass::Light => WeightClass::Light,
        handsight_sim::WeightClass::Medium => WeightClass::Medium,
        handsight_sim::WeightClass::Heavy => WeightClass::Heavy,
    }
}

pub(crate) fn resolve_target(
    text: &str,
    path: &str,
    target: &TargetEntry,
    catalogue: &Catalogue,
) -> anyhow::Result<MissionTarget> {
    let object_name = target.object.get_ref();
    let spawnable = || {
        catalogue
            .object
            .iter()
            .filter(|o| o.shape.is_some())
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let index = catalogue
        .object
        .iter()
        .position(|o| &o.name == object_name && o.shape.is_some())
        .ok_or_else(|| {
            anyhow!(
                "{path}:{}: target.object = \"{object_name}\": unknown object class; valid: {}",
                line_of(text, target.object.span().start),
                spawnable()
            )
        })?;
    let spec = &catalogue.object[index];
    let weight_name = target.weight.get_ref();
    let known = spec
        .weights
        .iter()
        .map(|w| w.class.name())
        .collect::<Vec<_>>();
    let variant = weight_from_name(weight_name)
        .and_then(|w| spec.weights.iter().find(|v| weight_of_sim(v.class) == w))
        .ok_or_else(|| {
            anyhow!(
                "{path}:{}: target.weight = \"{weight_name}\": {object_name} comes in {}",
                line_of(text, target.weight.span().start),
                known.join(", ")
            )
        })?;
    let label = Label::new(index, weight_of_sim(variant.class))
        .map_err(|e| anyhow!("{path}: target: {e}"))?;
    Ok(MissionTarget {
        label,
        mass_kg: variant.mass_kg,
    })
}
