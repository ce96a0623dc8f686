//! What one seed records: which category (object, weight variant, or
//! negative), where the object stands, which hand pushes and from where.
//! Categories go round by seed (`seed mod categories`), so every split of
//! consecutive seeds covers the catalogue evenly.

use std::f64::consts::PI;

use anyhow::{bail, Context};
use handsight_control::ControlConfig;
use handsight_perception::{PerceptionConfig, WeightClass, NEGATIVE_OBJECT};
use handsight_planning::PlanningConfig;
use handsight_robot::{Hand, SkinLayout};
use handsight_sim::{Catalogue, Placement, SimConfig, WeightClass as SimWeight};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::config::{DatasetConfig, Split};

/// Every configuration a recording needs, loaded once.
#[derive(Clone, Debug)]
pub struct Configs {
    /// The data set.
    pub dataset: DatasetConfig,
    /// The catalogue.
    pub catalogue: Catalogue,
    /// The simulator.
    pub sim: SimConfig,
    /// Perception.
    pub perception: PerceptionConfig,
    /// Planning.
    pub planning: PlanningConfig,
    /// Control.
    pub control: ControlConfig,
}

impl Configs {
    /// Loads every file `dataset` names.
    pub fn load(dataset: DatasetConfig) -> anyhow::Result<Self> {
        let catalogue = Catalogue::load(&dataset.catalogue)?;
        let sim = SimConfig::load(&dataset.sim)?;
        let perception = PerceptionConfig::load(&dataset.perception)?;
        let planning = PlanningConfig::from_file(&dataset.planning)?;
        let text = std::fs::read_to_string(&dataset.control)
            .with_context(|| format!("reading {}", dataset.control.display()))?;
        let control = ControlConfig::from_toml(&text)
            .with_context(|| format!("parsing {}", dataset.control.display()))?;
        for name in &dataset.objects {
            if catalogue.get(name).filter(|o| o.shape.is_some()).is_none() {
                bail!(
                    "{}: objects names `{name}`, which is not a spawnable object of {} (known: {})",
                    "dataset config",
                    dataset.catalogue.display(),
                    catalogue.names()
                );
            }
        }
        Ok(Self {
            dataset,
            catalogue,
            sim,
            perception,
            planning,
            control,
        })
    }

    /// Every category, in a fixed order: each chosen object's weight
    /// variants in catalogue order, then negative.
    pub fn categories(&self) -> Vec<Category> {
        let mut out = Vec::new();
        for (index, spec) in self.catalogue.object.iter().enumerate() {
            if spec.shape.is_none() {
                continue;
            }
            if !self.dataset.objects.is_empty() && !self.dataset.objects.contains(&spec.name) {
                continue;
            }
            for v in &spec.weights {
                out.push(Category {
                    object_class: index,
                    name: spec.name.clone(),
                    weight: match v.class {
                        SimWeight::Light => WeightClass::Light,
                        SimWeight::Medium => WeightClass::Medium,
                        SimWeight::Heavy => WeightClass::Heavy,
                    },
                    sim_weight: Some(v.class),
                });
            }
        }
        out.push(Category {
            object_class: NEGATIVE_OBJECT,
            name: "negative".into(),
            weight: WeightClass::None,
            sim_weight: None,
        });
        out
    }
}

/// One category of the data set.
#[derive(Clone, Debug, PartialEq)]
pub struct Category {
    /// Object class index (catalogue order; 33 is negative).
    pub object_class: usize,
    /// Object name.
    pub name: String,
    /// Weight class.
    pub weight: WeightClass,
    /// The simulator's weight variant (`None` for negative).
    pub sim_weight: Option<SimWeight>,
}

/// Everything random about one recording, drawn from its seed.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The seed.
    pub seed: u64,
    /// Its split.
    pub split: Split,
    /// What is on the table.
    pub category: Category,
    /// The object (none for negative).
    pub placement: Option<Placement>,
    /// The hand that sweeps and pushes.
    pub pusher: Hand,
    /// Where it starts, m.
    pub pusher_start_xy_m: [f64; 2],
    /// Which way it sweeps (unit, horizontal).
    pub sweep_direction: Vector3<f64>,
}

impl Scenario {
    /// The scenario of `seed`.
    pub fn new(
        configs: &Configs,
        categories: &[Category],
        seed: u64,
        split: Split,
    ) -> anyhow::Result<Self> {
        let category = categories[(seed % categories.len() as u64) as usize].clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ 0xda7a);
        let d = &configs.dataset;
        let [[x0, y0], [x1, y1]] = d.object_area_m;
        let x = if x1 > x0 {
            rng.random_range(x0..=x1)
        } else {
            x0
        };
        let y = if y1 > y0 {
            rng.random_range(y0..=y1)
        } else {
            y0
        };
        let yaw = rng.random_range(0.0..2.0 * PI);
        let pusher = if rng.random_bool(0.5) {
            Hand::Left
        } else {
            Hand::Right
        };
        let a = d.max_approach_angle_rad;
        let phi = if a > 0.0 {
            rng.random_range(-a..=a)
        } else {
            0.0
        };
        // A back sweep meets the object with the back of the hand, moving
        // towards the robot as on the mission's return lanes.
        let back_sweep = rng.random_bool(d.back_sweep_share);
        let heading = if back_sweep { PI + phi } else { phi };
        let sweep_direction = Vector3::new(heading.cos(), heading.sin(), 0.0);
        let placement = match category.sim_weight {
            None => None,
            Some(w) => {
                let spec = configs
                    .catalogue
                    .get(&category.name)
                    .context("category names a catalogue object")?;
                let shape = spec.shape.clone().context("spawnable object")?;
                let variant = spec.variant(w).context("weight variant")?;
                Some(Placement {
                    name: spec.name.clone(),
                    weight: w,
                    mass_kg: variant.mass_kg,
                    shape,
                    friction: spec.friction,
                    position_m: [x, y],
                    yaw_rad: yaw,
                })
            }
        };
        // Start far enough back that the hand is clear of the object.
        let radius = placement.as_ref().map_or(0.05, |p| {
            let [a0, a1, b0, b1] = p.footprint_m();
            0.5 * ((a1 - a0).powi(2) + (b1 - b0).powi(2)).sqrt()
        });
        let back = radius + 0.045 + rng.random_range(0.0..0.03);
        // A lane passes the object anywhere across the hand's width, out to
        // a graze of the hand's side edge (its side cells sense about 1 cm
        // off), as the mission's lanes do: lanes 8 cm apart often first meet
        // an object with the palm's edge or the side, and the push then
        // goes along the side's normal. The contact normal varies with
        // where the hand meets it. (Up to 80 % of the graze distance before
        // 2026-12-15: a lone can's first pushes in a mission were sideways,
        // which the data had hardly shown.)
        let reach = radius.min(0.06) + SkinLayout::tomm_hand().hand_half_extents_m.y + 0.01;
        let across = Vector3::new(-sweep_direction.y, sweep_direction.x, 0.0);
        let offset = rng.random_range(-reach..=reach);
        let start = Vector3::new(x, y, 0.0) - sweep_direction * back + across * offset;
        Ok(Self {
            seed,
            split,
            category,
            placement,
            pusher,
            pusher_start_xy_m: [start.x, start.y],
            sweep_direction,
        })
    }
}
