//! `MISSION.toml`: what `handsight run` and `handsight campaign` are given.
//!
//! ```toml
//! name = "retrieve_demo"                 # optional, default: the file stem
//! tree = "../trees/retrieve.xml"         # BehaviorTree.CPP v4 XML
//! tree_id = "Retrieve"                   # optional, default main_tree_to_execute
//! seed = 1                               # one seed, one run
//! output_dir = "../../runs/demo"         # optional, default runs/<name>
//! evidence_policy = "max_confidence"     # or "fused"
//!
//! [target]
//! object = "tomato_soup_can"             # a name from configs/objects.toml
//! weight = "light"                       # one of that object's weight classes
//!
//! [scene]                                # exactly one of `file` and `random`
//! file = "../scenes/retrieval_demo.toml"
//! # random = { objects = 4, target = "present", seed = 9 }
//!
//! [classifier]                           # default: kind = "learned"
//! kind = "learned"
//! model = "../../models/classifier"      # default models/classifier
//! # kind = "calibrated" with [classifier.single_hand] and
//! # [classifier.verification] error models (perception's CalibratedConfig)
//!
//! [limits]                               # SafetyLimits
//! [runtime]                              # RuntimeConfig
//! [configs]                              # planning, control, perception, sim, catalogue
//! [campaign]                             # objects = [2, 6], target_absent_share = 0.25
//! [ros2]                                 # the ROS 2 robot's table (--robot ros2)
//! ```
//!
//! Paths written in the file resolve against the file's directory; the
//! defaults (`configs/*.toml`, `models/classifier`, `runs/<name>`) against
//! the working directory, the project root.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context};
use handsight_behaviors::mission::{MissionSpec, RuntimeConfig, SafetyLimits};
use handsight_bridge::ros2::Ros2Config;
use handsight_control::ControlConfig;
use handsight_perception::{
    CalibratedConfig, ClassifierKind, FusionRule, PerceptionConfig, NEGATIVE_OBJECT, OBJECT_CLASSES,
};
use handsight_planning::PlanningConfig;
use handsight_sim::{Catalogue, Scene, SimConfig};
use serde::Deserialize;

use crate::mission_target::{resolve_target, TargetEntry};
use crate::random_scene::random_scene;

/// Objects a random scene may hold (issue 8: 2 to 6).
const RANDOM_OBJECTS: std::ops::RangeInclusive<usize> = 2..=6;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MissionFile {
    name: Option<String>,
    tree: PathBuf,
    tree_id: Option<String>,
    seed: u64,
    output_dir: Option<PathBuf>,
    #[serde(default = "max_confidence")]
    evidence_policy: FusionRule,
    target: TargetEntry,
    scene: SceneEntry,
    #[serde(default)]
    classifier: ClassifierEntry,
    #[serde(default)]
    limits: SafetyLimits,
    #[serde(default)]
    runtime: RuntimeConfig,
    #[serde(default)]
    configs: ConfigPaths,
    #[serde(default)]
    campaign: CampaignSettings,
    ros2: Option<Ros2Config>,
}

fn max_confidence() -> FusionRule {
    FusionRule::MaxConfidence
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneEntry {
    file: Option<PathBuf>,
    random: Option<RandomScene>,
}

/// A seeded random scatter with the target present or absent.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomScene {
    /// Objects in the scene, 2 to 6 (the target counts when present).
    pub objects: usize,
    /// Whether the target is in the scene.
    pub target: TargetPresence,
    /// The scatter's seed; default the mission's seed.
    pub seed: Option<u64>,
}

/// Whether a random scene holds the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TargetPresence {
    /// One object is the target (object and weight).
    Present,
    /// No object has the target's object class.
    Absent,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClassifierEntry {
    kind: Option<ClassifierKind>,
    model: Option<PathBuf>,
    single_hand: Option<CalibratedConfig>,
    verification: Option<CalibratedConfig>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfigPaths {
    planning: Option<PathBuf>,
    control: Option<PathBuf>,
    perception: Option<PathBuf>,
    sim: Option<PathBuf>,
    catalogue: Option<PathBuf>,
}

/// How `handsight campaign` draws its scenes (the `[campaign]` table).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CampaignSettings {
    /// Fewest and most objects per scene, within 2..=6.
    pub objects: [usize; 2],
    /// Share of scenes without the target, [0, 1].
    pub target_absent_share: f64,
}

impl Default for CampaignSettings {
    fn default() -> Self {
        Self {
            objects: [2, 6],
            target_absent_share: 0.25,
        }
    }
}

/// Where the scene comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneChoice {
    /// A scene file (sim/src/scene.rs format).
    File(PathBuf),
    /// A seeded random scatter.
    Random(RandomScene),
}

/// Which classifier, with what it needs.
#[derive(Clone, Debug, PartialEq)]
pub enum ClassifierChoice {
    /// The trained network saved in this folder.
    Learned {
        /// The model folder.
        model_dir: PathBuf,
    },
    /// The ground-truth sampler (simulation only).
    Calibrated {
        /// Error model of single-hand pushes.
        single_hand: CalibratedConfig,
        /// Error model of bimanual verification.
        verification: CalibratedConfig,
    },
}

impl ClassifierChoice {
    /// The name used in reports: `learned:<model dir>` or `calibrated`.
    pub fn report_name(&self) -> String {
        match self {
            ClassifierChoice::Learned { model_dir } => format!("learned:{}", model_dir.display()),
            ClassifierChoice::Calibrated { .. } => "calibrated".to_string(),
        }
    }
}

/// A read, checked mission file.
#[derive(Clone, Debug)]
pub struct LoadedMission {
    /// The file.
    pub path: PathBuf,
    /// Its text (recorded beside the run).
    pub text: String,
    /// What the runtime is given.
    pub spec: MissionSpec,
    /// The object catalogue (class order = classifier order).
    pub catalogue: Catalogue,
    /// The simulator's parameters, seeded with the mission seed.
    pub sim: SimConfig,
    /// The scene.
    pub scene: SceneChoice,
    /// The classifier.
    pub classifier: ClassifierChoice,
    /// The run directory.
    pub output_dir: PathBuf,
    /// Campaign scene drawing.
    pub campaign: CampaignSettings,
    /// The `[ros2]` table, for the ROS 2 robot (`--robot ros2`).
    pub ros2: Option<Ros2Config>,
}

/// 1-based line of byte `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// `path` with `.` dropped and `dir/..` folded (no file system access), so
/// reports and messages name `models/classifier`, not
/// `configs/missions/../../models/classifier`.
pub fn lexically_normal(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                let last = out.components().next_back();
                if matches!(last, Some(Component::Normal(_))) {
                    out.pop();
                } else if !matches!(last, Some(Component::RootDir)) {
                    out.push("..");
                }
            }
            other => out.push(other),
        }
    }
    if out.as_os_str().is_empty() {
        out.push(".");
    }
    out
}

impl LoadedMission {
    /// Reads and checks a mission file and every file it names.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("reading mission file {}", path.display()))?;
        Self::parse(&text, path)
    }

    /// Parses and checks mission text; `path` names it and anchors its
    /// relative paths.
    pub fn parse(text: &str, path: &Path) -> anyhow::Result<Self> {
        let p = path.display();
        let file: MissionFile =
            toml::from_str(text).map_err(|e| anyhow!("{p}: {}", e.to_string().trim_end()))?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        let given = |q: &Path| {
            if q.is_absolute() {
                q.to_path_buf()
            } else {
                lexically_normal(&base.join(q))
            }
        };
        let or_default = |q: &Option<PathBuf>, default: &str| match q {
            Some(q) => given(q),
            None => PathBuf::from(default),
        };
        let name = match &file.name {
            Some(n) if n.trim().is_empty() => bail!("{p}: name is empty: give a name or omit it"),
            Some(n) => n.clone(),
            None => path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "mission".to_string()),
        };

        let catalogue_path = or_default(&file.configs.catalogue, "configs/objects.toml");
        let catalogue = Catalogue::load(&catalogue_path)
            .with_context(|| format!("{p}: configs.catalogue = {}", catalogue_path.display()))?;
        if catalogue.object.len() != OBJECT_CLASSES
            || catalogue.object[NEGATIVE_OBJECT].name != "negative"
        {
            bail!(
                "{p}: configs.catalogue = {}: has {} classes, the classifier needs {OBJECT_CLASSES} \
                 with `negative` last",
                catalogue_path.display(),
                catalogue.object.len()
            );
        }
        let target = resolve_target(text, &p.to_string(), &file.target, &catalogue)?;

        let tree_path = given(&file.tree);
        if !tree_path.is_file() {
            bail!(
                "{p}: tree = {}: no such file ({})",
                file.tree.display(),
                tree_path.display()
            );
        }
        if let Some(id) = &file.tree_id {
            if id.trim().is_empty() {
                bail!("{p}: tree_id is empty: name a tree in the file or omit it");
            }
        }

        let scene = match (&file.scene.file, &file.scene.random) {
            (Some(f), None) => SceneChoice::File(given(f)),
            (None, Some(r)) => {
                if !RANDOM_OBJECTS.contains(&r.objects) {
                    bail!("{p}: scene.random.objects = {}: allowed 2..=6", r.objects);
                }
                SceneChoice::Random(r.clone())
            }
            _ => bail!("{p}: [scene] needs exactly one of `file` and `random`"),
        };

        let kind = file.classifier.kind.unwrap_or(ClassifierKind::Learned);
        let classifier = match kind {
            ClassifierKind::Learned => {
                if file.classifier.single_hand.is_some() || file.classifier.verification.is_some() {
                    bail!(
                        "{p}: classifier.single_hand / classifier.verification belong to \
                         kind = \"calibrated\"; this classifier is \"learned\""
                    );
                }
                ClassifierChoice::Learned {
                    model_dir: or_default(&file.classifier.model, "models/classifier"),
                }
            }
            ClassifierKind::Calibrated => {
                if file.classifier.model.is_some() {
                    bail!("{p}: classifier.model belongs to kind = \"learned\"");
                }
                let check = |field: &str, c: &Option<CalibratedConfig>| {
                    let c = c.clone().ok_or_else(|| {
                        anyhow!(
                            "{p}: classifier.{field} is missing: kind = \"calibrated\" needs \
                             [classifier.single_hand] and [classifier.verification]"
                        )
                    })?;
                    c.validate()
                        .map_err(|e| anyhow!("{p}: classifier.{field}: {e}"))?;
                    Ok::<_, anyhow::Error>(c)
                };
                ClassifierChoice::Calibrated {
                    single_hand: check("single_hand", &file.classifier.single_hand)?,
                    verification: check("verification", &file.classifier.verification)?,
                }
            }
        };

        file.limits.validate().map_err(|e| anyhow!("{p}: {e}"))?;
        if let Some(r) = &file.ros2 {
            r.validate().map_err(|e| anyhow!("{p}: {e}"))?;
        }
        file.runtime.validate().map_err(|e| anyhow!("{p}: {e}"))?;
        let c = &file.campaign;
        if !(RANDOM_OBJECTS.contains(&c.objects[0])
            && RANDOM_OBJECTS.contains(&c.objects[1])
            && c.objects[0] <= c.objects[1])
        {
            bail!(
                "{p}: campaign.objects = [{}, {}]: allowed [min, max] with 2 <= min <= max <= 6",
                c.objects[0],
                c.objects[1]
            );
        }
        if !(0.0..=1.0).contains(&c.target_absent_share) {
            bail!(
                "{p}: campaign.target_absent_share = {}: allowed [0, 1]",
                c.target_absent_share
            );
        }

        let planning_path = or_default(&file.configs.planning, "configs/planning.toml");
        let planning = PlanningConfig::from_file(&planning_path)
            .map_err(|e| anyhow!("{p}: configs.planning = {}: {e}", planning_path.display()))?;
        check_transit_height(&p.to_string(), &file.runtime, &planning, &catalogue)?;
        let control_path = or_default(&file.configs.control, "configs/control.toml");
        let control_text = std::fs::read_to_string(&control_path)
            .with_context(|| format!("{p}: configs.control = {}", control_path.display()))?;
        let control = ControlConfig::from_toml(&control_text)
            .map_err(|e| anyhow!("{p}: configs.control = {}: {e}", control_path.display()))?;
        let perception_path = or_default(&file.configs.perception, "configs/perception.toml");
        let mut perception = PerceptionConfig::load(&perception_path).map_err(|e| {
            anyhow!(
                "{p}: configs.perception = {}: {e}",
                perception_path.display()
            )
        })?;
        perception.classifier = kind;
        perception.fusion.rule = file.evidence_policy;
        let sim_path = or_default(&file.configs.sim, "configs/sim.toml");
        let mut sim = SimConfig::load(&sim_path)
            .map_err(|e| anyhow!("{p}: configs.sim = {}: {e}", sim_path.display()))?;
        sim.seed = file.seed;

        let output_dir = match &file.output_dir {
            Some(o) => given(o),
            None => PathBuf::from("runs").join(&name),
        };
        let spec = MissionSpec {
            name,
            tree_path,
            tree_id: file.tree_id.clone(),
            target: target.label,
            target_mass_kg: Some(target.mass_kg),
            class_names: catalogue.object.iter().map(|o| o.name.clone()).collect(),
            evidence_policy: file.evidence_policy,
            limits: file.limits.clone(),
            planning,
            control,
            perception,
            runtime: file.runtime.clone(),
            seed: file.seed,
        };
        Ok(Self {
            path: path.to_path_buf(),
            text: text.to_string(),
            spec,
            catalogue,
            sim,
            scene,
            classifier,
            output_dir,
            campaign: file.campaign.clone(),
            ros2: file.ros2.clone(),
        })
    }

    /// Checks the planner's map covers the simulator's workspace (the same
    /// xy box, to a voxel): otherwise the search sweeps where no object can
    /// stand. The error names both files' fields.
    pub fn check_sim_frame(&self) -> anyhow::Result<()> {
        let [x0, x1, y0, y1] = self.sim.world.workspace_bounds_m();
        let map = &self.spec.planning.map;
        let (mx0, my0) = (map.origin_m[0], map.origin_m[1]);
        let (mx1, my1) = (mx0 + map.extent_m[0], my0 + map.extent_m[1]);
        let tol = map.voxel_size_m;
        let same = |a: f64, b: f64| (a - b).abs() <= tol;
        if !(same(mx0, x0) && same(mx1, x1) && same(my0, y0) && same(my1, y1)) {
            bail!(
                "{}: configs.planning map.origin_m/extent_m cover x [{mx0}, {mx1}] y [{my0}, {my1}] m \
                 but configs.sim world.workspace_size_m is x [{x0}, {x1}] y [{y0}, {y1}] m: the map \
                 must cover the simulated workspace (to {tol} m)",
                self.path.display()
            );
        }
        Ok(())
    }

    /// Builds the scene: reads the file, or draws the random scatter.
    pub fn build_scene(&self) -> anyhow::Result<Scene> {
        self.check_sim_frame()?;
        let area = self.sim.scene_area();
        match &self.scene {
            SceneChoice::File(f) => Scene::load(f, &self.catalogue, area)
                .with_context(|| format!("{}: scene.file", self.path.display())),
            SceneChoice::Random(r) => {
                let seed = r.seed.unwrap_or(self.spec.seed);
                random_scene(
                    &self.catalogue,
                    &area,
                    self.spec.target,
                    r.objects,
                    r.target,
                    seed,
                )
            }
        }
    }
}

/// The hands cross the workspace at `runtime.skills.transit_height_m`
/// above the table, over objects they have not touched as well as marked
/// ones, so the hand's underside (the planner's hand box) must clear the
/// catalogue's tallest object standing.
fn check_transit_height(
    path: &str,
    runtime: &RuntimeConfig,
    planning: &PlanningConfig,
    catalogue: &Catalogue,
) -> anyhow::Result<()> {
    let tallest = catalogue
        .object
        .iter()
        .filter_map(|o| o.shape.as_ref().map(|s| (s.height_m(), o.name.as_str())))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    let Some((height_m, name)) = tallest else {
        return Ok(());
    };
    let half_z = planning.hand.half_extents_m[2];
    let transit = runtime.skills.transit_height_m;
    if transit < height_m + half_z {
        bail!(
            "{path}: runtime.skills.transit_height_m = {transit}: a hand crossing the workspace \
             there has its underside at {:.3} m, below the top of the catalogue's tallest object \
             ({name}, {height_m} m); allowed >= {:.3} (that height plus the planner hand's \
             half-height, {half_z} m)",
            transit - half_z,
            height_m + half_z
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_perception::WeightClass;

    /// A mission file in the project root (so the default config paths
    /// resolve), with `extra` appended.
    fn parse(extra: &str) -> anyhow::Result<LoadedMission> {
        let text = format!("tree = \"configs/trees/demo.xml\"\nseed = 3\n{extra}\n");
        LoadedMission::parse(&text, Path::new("mission.toml"))
    }

    const TARGET: &str = "[target]\nobject = \"tomato_soup_can\"\nweight = \"light\"\n";
    const RANDOM: &str = "[scene]\nrandom = { objects = 4, target = \"present\" }\n";

    #[test]
    fn defaults_and_target_indices() {
        let m = parse(&format!("{TARGET}{RANDOM}")).unwrap();
        assert_eq!(m.spec.name, "mission");
        assert_eq!(m.spec.target.object, 0);
        assert_eq!(m.spec.target.weight, WeightClass::Light);
        assert_eq!(m.spec.target_mass_kg, Some(0.07));
        assert_eq!(m.spec.class_names.len(), OBJECT_CLASSES);
        assert_eq!(m.spec.evidence_policy, FusionRule::MaxConfidence);
        assert_eq!(m.spec.seed, 3);
        assert_eq!(m.sim.seed, 3);
        assert_eq!(
            m.classifier,
            ClassifierChoice::Learned {
                model_dir: PathBuf::from("models/classifier")
            }
        );
        assert_eq!(m.output_dir, PathBuf::from("runs/mission"));
        assert_eq!(m.spec.limits, SafetyLimits::default());
        assert_eq!(m.spec.runtime, RuntimeConfig::default());
    }

    #[test]
    fn errors_name_the_key_and_the_allowed_values() {
        let e = parse(&format!("{TARGET}{RANDOM}colour = 3")).unwrap_err();
        assert!(format!("{e:#}").contains("unknown field `colour`"), "{e:#}");
        let e = parse(&format!(
            "{RANDOM}[target]\nobject = \"teapot\"\nweight = \"light\"\n"
        ))
        .unwrap_err();
        let msg = format!("{e:#}");
        assert!(msg.contains("target.object = \"teapot\""), "{msg}");
        assert!(
            msg.contains("tomato_soup_can") && msg.contains("mug"),
            "{msg}"
        );
        assert!(msg.contains("mission.toml:"), "{msg}");
        let e = parse(&format!(
            "{RANDOM}[target]\nobject = \"tomato_soup_can\"\nweight = \"huge\"\n"
        ))
        .unwrap_err();
        assert!(
            format!("{e:#}").contains(
                "target.weight = \"huge\": tomato_soup_can comes in light, medium, heavy"
            ),
            "{e:#}"
        );
        let e = parse(&format!(
            "{TARGET}[scene]\nrandom = {{ objects = 9, target = \"present\" }}\n"
        ))
        .unwrap_err();
        assert!(format!("{e:#}").contains("scene.random.objects = 9: allowed 2..=6"));
        let e = parse(&format!("{TARGET}[scene]\n")).unwrap_err();
        assert!(format!("{e:#}").contains("exactly one of `file` and `random`"));
        let e = parse(&format!("{TARGET}{RANDOM}[limits]\ntime_limit_s = -1.0\n")).unwrap_err();
        assert!(
            format!("{e:#}").contains("limits.time_limit_s = -1"),
            "{e:#}"
        );
        let e = parse(&format!(
            "{TARGET}{RANDOM}[runtime]\nconfidence_threshold = 2.0\n"
        ))
        .unwrap_err();
        assert!(format!("{e:#}").contains("runtime.confidence_threshold = 2"));
        // The cereal box stands 0.26 m, the planner's hand is 0.16 m tall.
        let e = parse(&format!(
            "{TARGET}{RANDOM}[runtime.skills]\ntransit_height_m = 0.3\n"
        ))
        .unwrap_err();
        let msg = format!("{e:#}");
        assert!(
            msg.contains("runtime.skills.transit_height_m = 0.3")
                && msg.contains("cereal_box, 0.26 m")
                && msg.contains("allowed >= 0.340"),
            "{msg}"
        );
        let e = parse(&format!(
            "{TARGET}{RANDOM}[classifier]\nkind = \"calibrated\"\n"
        ))
        .unwrap_err();
        assert!(format!("{e:#}").contains("classifier.single_hand is missing"));
        let e = parse(&format!("evidence_policy = \"vote\"\n{TARGET}{RANDOM}")).unwrap_err();
        assert!(format!("{e:#}").contains("max_confidence"), "{e:#}");
        let e = parse(&format!(
            "{TARGET}{RANDOM}[campaign]\ntarget_absent_share = 1.5\n"
        ))
        .unwrap_err();
        assert!(format!("{e:#}").contains("campaign.target_absent_share = 1.5: allowed [0, 1]"));
        let e = LoadedMission::parse(
            &format!("tree = \"nowhere.xml\"\nseed = 1\n{TARGET}{RANDOM}"),
            Path::new("m.toml"),
        )
        .unwrap_err();
        assert!(format!("{e:#}").contains("tree = nowhere.xml: no such file"));
        let e = parse(&format!("{TARGET}{RANDOM}[ros2]\ndomain_id = 500\n")).unwrap_err();
        assert!(format!("{e:#}").contains("ros2.domain_id"), "{e:#}");
        let e = parse(&format!("{TARGET}{RANDOM}[ros2]\nspeed = 1\n")).unwrap_err();
        assert!(format!("{e:#}").contains("unknown field `speed`"), "{e:#}");
        let m = parse(&format!("{TARGET}{RANDOM}[ros2]\ndomain_id = 7\n")).unwrap();
        assert_eq!(m.ros2.map(|r| r.domain_id), Some(Some(7)));
    }

    #[test]
    fn relative_paths_fold() {
        assert_eq!(
            lexically_normal(Path::new("configs/missions/../../models/classifier")),
            PathBuf::from("models/classifier")
        );
        assert_eq!(
            lexically_normal(Path::new("./a/../../b")),
            PathBuf::from("../b")
        );
        assert_eq!(
            lexically_normal(Path::new("/x/../../y")),
            PathBuf::from("/y")
        );
        assert_eq!(lexically_normal(Path::new("a/..")), PathBuf::from("."));
    }

    #[test]
    fn calibrated_rates_are_checked() {
        let m = parse(&format!(
            "evidence_policy = \"fused\"\n{TARGET}{RANDOM}[classifier]\nkind = \"calibrated\"\n\
             [classifier.single_hand]\nobject_accuracy = 0.786\nweight_accuracy = 0.757\n\
             joint_accuracy = 0.614\nlookalike_pairs = []\nlookalike_share = 0.5\n\
             confidence_right = [0.85, 1.0]\nconfidence_wrong = [0.5, 0.95]\n\
             [classifier.verification]\nobject_accuracy = 1.0\nweight_accuracy = 1.0\n\
             joint_accuracy = 1.0\nlookalike_pairs = []\nlookalike_share = 0.5\n\
             confidence_right = [0.95, 1.0]\nconfidence_wrong = [0.5, 0.95]\n"
        ))
        .unwrap();
        assert_eq!(m.spec.evidence_policy, FusionRule::Fused);
        assert_eq!(m.spec.perception.fusion.rule, FusionRule::Fused);
        assert_eq!(m.classifier.report_name(), "calibrated");
        let e = parse(&format!(
            "{TARGET}{RANDOM}[classifier]\nkind = \"calibrated\"\n\
             [classifier.single_hand]\nobject_accuracy = 0.5\nweight_accuracy = 0.5\n\
             joint_accuracy = 0.9\nlookalike_pairs = []\nlookalike_share = 0.5\n\
             confidence_right = [0.85, 1.0]\nconfidence_wrong = [0.5, 0.95]\n\
             [classifier.verification]\nobject_accuracy = 1.0\nweight_accuracy = 1.0\n\
             joint_accuracy = 1.0\nlookalike_pairs = []\nlookalike_share = 0.5\n\
             confidence_right = [0.95, 1.0]\nconfidence_wrong = [0.5, 0.95]\n"
        ))
        .unwrap_err();
        assert!(
            format!("{e:#}").contains("classifier.single_hand: ")
                && format!("{e:#}").contains("joint_accuracy"),
            "{e:#}"
        );
    }
}
