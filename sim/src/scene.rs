//! Scene files: which objects stand where on the table.
//!
//! ```toml
//! [[object]]                    # placed by pose
//! name = "tomato_soup_can"
//! weight = "heavy"              # light | medium | heavy
//! position_m = [0.30, 0.10]     # x, y on the table
//! yaw_rad = 0.0                 # optional
//!
//! [scatter]                     # optional: more objects at random poses
//! seed = 3
//! count = 4
//! names = ["mug", "bowl"]       # optional, default every spawnable object
//! min_gap_m = 0.02              # optional
//! ```
//!
//! Objects stand inside the workspace and, loaded against a
//! [`SceneArea`] that keeps them (`SimConfig::scene_area`), clear of the
//! hands' footprints at their start poses: a placed object there is an
//! error, and the scatter keeps `min_gap_m` from them. A hand that started
//! inside an object would throw it, off the table as often as not.

use std::path::Path;

use parry3d::query::intersection_test;
use rapier3d::prelude::{Isometry, Real, SharedShape, Vector};
use serde::Deserialize;
use toml::Spanned;

use crate::error::line_of;
use crate::object_shape::{collision_shape, rest_height_m};
use crate::{Catalogue, Noise, ObjectShape, SimError, WeightClass};

/// Seed stream of scene scattering (independent of the sensor noise).
const SCATTER_STREAM: u64 = 11;
/// Tries per scattered object before giving up.
const SCATTER_ATTEMPTS_PER_OBJECT: usize = 200;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    #[serde(default)]
    object: Vec<PlacementEntry>,
    scatter: Option<ScatterEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlacementEntry {
    name: Spanned<String>,
    weight: Spanned<String>,
    position_m: [f64; 2],
    #[serde(default)]
    yaw_rad: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScatterEntry {
    seed: u64,
    count: usize,
    #[serde(default)]
    names: Vec<Spanned<String>>,
    #[serde(default = "default_gap")]
    min_gap_m: f64,
}

fn default_gap() -> f64 {
    0.02
}

/// One object standing on the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    /// Catalogue name.
    pub name: String,
    /// Weight class.
    pub weight: WeightClass,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Shape.
    pub shape: ObjectShape,
    /// Surface friction.
    pub friction: f64,
    /// Position on the table `[x, y]`, m.
    pub position_m: [f64; 2],
    /// Rotation about the vertical, rad.
    pub yaw_rad: f64,
}

impl Placement {
    /// The object frame's pose (at the shape's centre), world frame.
    pub fn isometry(&self) -> Isometry<Real> {
        Isometry::new(
            Vector::new(
                self.position_m[0] as Real,
                self.position_m[1] as Real,
                rest_height_m(&self.shape) as Real,
            ),
            Vector::z() * self.yaw_rad as Real,
        )
    }

    /// Footprint `[x_min, x_max, y_min, y_max]`, m.
    pub fn footprint_m(&self) -> [f64; 4] {
        let aabb = collision_shape(&self.shape).compute_aabb(&self.isometry());
        [
            aabb.mins.x as f64,
            aabb.maxs.x as f64,
            aabb.mins.y as f64,
            aabb.maxs.y as f64,
        ]
    }
}

/// Where a scene's objects may stand: inside the workspace, and clear of
/// the footprints in `keep_clear` (the hands' at their start poses, see
/// [`crate::SimConfig::scene_area`]). A bare workspace converts into an
/// area with nothing kept clear.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneArea {
    /// The workspace `[x_min, x_max, y_min, y_max]`, m.
    pub workspace_m: [f64; 4],
    /// Footprints `[x_min, x_max, y_min, y_max]` (m) no object may reach
    /// into, each with what it is (for messages).
    pub keep_clear: Vec<([f64; 4], String)>,
}

impl From<[f64; 4]> for SceneArea {
    fn from(workspace_m: [f64; 4]) -> Self {
        Self {
            workspace_m,
            keep_clear: Vec::new(),
        }
    }
}

impl SceneArea {
    /// The first kept-clear footprint that `footprint_m` comes within
    /// `gap_m` of (boxes that touch count).
    pub fn blocked_by(&self, footprint_m: &[f64; 4], gap_m: f64) -> Option<&([f64; 4], String)> {
        let f = footprint_m;
        self.keep_clear.iter().find(|(k, _)| {
            f[0] <= k[1] + gap_m
                && k[0] <= f[1] + gap_m
                && f[2] <= k[3] + gap_m
                && k[2] <= f[3] + gap_m
        })
    }
}

/// A loaded, checked scene.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Scene {
    /// Every object, placed ones first, then scattered ones.
    pub placements: Vec<Placement>,
}

fn overlaps(a: &Placement, b: &Placement, gap_m: f64) -> bool {
    let sa: SharedShape = collision_shape(&a.shape);
    let sb: SharedShape = collision_shape(&b.shape);
    let ia = a.isometry();
    let ib = b.isometry();
    if gap_m <= 0.0 {
        return intersection_test(&ia, sa.as_ref(), &ib, sb.as_ref()).unwrap_or(true);
    }
    parry3d::query::distance(&ia, sa.as_ref(), &ib, sb.as_ref())
        .map_or(true, |d| (d as f64) < gap_m)
}

impl Scene {
    /// Reads and checks a scene file against the catalogue and the area
    /// (a workspace `[x_min, x_max, y_min, y_max]` in m, or a
    /// [`SceneArea`] that also keeps the hands' start clear).
    pub fn load(
        path: &Path,
        catalogue: &Catalogue,
        area: impl Into<SceneArea>,
    ) -> Result<Self, SimError> {
        let p = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Io {
            path: p.clone(),
            message: e.to_string(),
        })?;
        Self::parse(&text, &p, catalogue, area)
    }

    /// Parses and checks scene text; `path` names it in messages.
    pub fn parse(
        text: &str,
        path: &str,
        catalogue: &Catalogue,
        area: impl Into<SceneArea>,
    ) -> Result<Self, SimError> {
        let area = area.into();
        let workspace_m = area.workspace_m;
        let file: SceneFile = toml::from_str(text).map_err(|e| SimError::Parse {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        let mut scene = Scene::default();
        let resolve = |field: String, name: &Spanned<String>| {
            let spec = catalogue.get(name.get_ref()).filter(|o| o.shape.is_some());
            spec.ok_or_else(|| SimError::Unknown {
                path: path.to_string(),
                line: line_of(text, name.span().start),
                field,
                what: "object",
                name: name.get_ref().clone(),
                known: catalogue
                    .object
                    .iter()
                    .filter(|o| o.shape.is_some())
                    .map(|o| o.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
        };
        for (i, e) in file.object.iter().enumerate() {
            let spec = resolve(format!("object[{i}].name"), &e.name)?;
            let variant = spec
                .weights
                .iter()
                .find(|w| w.class.name() == e.weight.get_ref())
                .ok_or_else(|| SimError::Unknown {
                    path: path.to_string(),
                    line: line_of(text, e.weight.span().start),
                    field: format!("object[{i}].weight"),
                    what: "weight",
                    name: e.weight.get_ref().clone(),
                    known: spec
                        .weights
                        .iter()
                        .map(|w| w.class.name())
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
            for (k, v) in e.position_m.iter().chain([&e.yaw_rad]).enumerate() {
                if !v.is_finite() {
                    let field = if k < 2 {
                        format!("object[{i}].position_m[{k}]")
                    } else {
                        format!("object[{i}].yaw_rad")
                    };
                    return Err(SimError::invalid(path, field, v, "finite"));
                }
            }
            let placement = Placement {
                name: spec.name.clone(),
                weight: variant.class,
                mass_kg: variant.mass_kg,
                shape: spec.shape.clone().expect("resolve keeps shaped objects"),
                friction: spec.friction,
                position_m: e.position_m,
                yaw_rad: e.yaw_rad,
            };
            let fp = placement.footprint_m();
            if fp[0] < workspace_m[0]
                || fp[1] > workspace_m[1]
                || fp[2] < workspace_m[2]
                || fp[3] > workspace_m[3]
            {
                return Err(SimError::OutsideWorkspace {
                    path: path.to_string(),
                    field: format!("object[{i}].position_m"),
                    name: placement.name,
                    extent_m: Box::new(fp),
                    workspace_m: Box::new(workspace_m),
                });
            }
            if let Some((keep, what)) = area.blocked_by(&fp, 0.0) {
                return Err(SimError::InHandsWay {
                    path: path.to_string(),
                    field: format!("object[{i}].position_m"),
                    name: placement.name,
                    extent_m: Box::new(fp),
                    what: what.clone(),
                    keep_m: Box::new(*keep),
                });
            }
            if let Some(j) = scene
                .placements
                .iter()
                .position(|q| overlaps(q, &placement, 0.0))
            {
                return Err(SimError::Overlap {
                    path: path.to_string(),
                    first: format!("object[{j}] ({})", scene.placements[j].name),
                    second: format!("object[{i}] ({})", placement.name),
                });
            }
            scene.placements.push(placement);
        }
        if let Some(s) = &file.scatter {
            if !(s.min_gap_m.is_finite() && (0.0..=0.2).contains(&s.min_gap_m)) {
                return Err(SimError::invalid(
                    path,
                    "scatter.min_gap_m",
                    s.min_gap_m,
                    "[0, 0.2] m",
                ));
            }
            if s.count > 50 {
                return Err(SimError::invalid(path, "scatter.count", s.count, "[0, 50]"));
            }
            let mut pool = Vec::new();
            for (k, n) in s.names.iter().enumerate() {
                pool.push(resolve(format!("scatter.names[{k}]"), n)?);
            }
            if pool.is_empty() {
                pool = catalogue
                    .object
                    .iter()
                    .filter(|o| o.shape.is_some())
                    .collect();
            }
            let mut noise = Noise::new(s.seed, SCATTER_STREAM);
            let wanted = s.count;
            let attempts = wanted * SCATTER_ATTEMPTS_PER_OBJECT;
            let mut placed = 0;
            let mut tries = 0;
            while placed < wanted && tries < attempts {
                tries += 1;
                let spec = pool[(noise.uniform() * pool.len() as f64) as usize % pool.len()];
                let variant = spec.weights
                    [(noise.uniform() * spec.weights.len() as f64) as usize % spec.weights.len()];
                let candidate = Placement {
                    name: spec.name.clone(),
                    weight: variant.class,
                    mass_kg: variant.mass_kg,
                    shape: spec.shape.clone().expect("resolve keeps shaped objects"),
                    friction: spec.friction,
                    position_m: [
                        noise.uniform_in(workspace_m[0], workspace_m[1]),
                        noise.uniform_in(workspace_m[2], workspace_m[3]),
                    ],
                    yaw_rad: noise.uniform_in(-std::f64::consts::PI, std::f64::consts::PI),
                };
                let fp = candidate.footprint_m();
                let inside = fp[0] >= workspace_m[0] + s.min_gap_m
                    && fp[1] <= workspace_m[1] - s.min_gap_m
                    && fp[2] >= workspace_m[2] + s.min_gap_m
                    && fp[3] <= workspace_m[3] - s.min_gap_m;
                if inside
                    && area.blocked_by(&fp, s.min_gap_m).is_none()
                    && !scene
                        .placements
                        .iter()
                        .any(|q| overlaps(q, &candidate, s.min_gap_m))
                {
                    scene.placements.push(candidate);
                    placed += 1;
                }
            }
            if placed < wanted {
                return Err(SimError::ScatterFailed {
                    path: path.to_string(),
                    placed,
                    wanted,
                    attempts,
                });
            }
        }
        Ok(scene)
    }
}
