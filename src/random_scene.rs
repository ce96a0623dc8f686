//! Random mission scenes (issue 8's campaigns, `[scene] random = ...`):
//! the target at a seeded random pose, the rest from the simulator's
//! scatter, every object clear of the workspace's edges and of where the
//! hands start.

use anyhow::anyhow;
use handsight_perception::Label;
use handsight_sim::{Catalogue, Noise, Placement, Scene, SceneArea};

use crate::mission_file::TargetPresence;
use crate::mission_target::weight_of_sim;

/// Seed stream of the random scene's target placement (the sim's scatter
/// uses its own).
const TARGET_PLACEMENT_STREAM: u64 = 101;
/// Tries to place the target in a random scene.
const TARGET_PLACEMENT_ATTEMPTS: usize = 500;

/// A seeded random scene of `objects` objects: with the target placed at a
/// random pose and the rest scattered by the simulator's scene scatter
/// (never the target's object class), or, when absent, all scattered from
/// every other class. Every object stands 3 cm or more inside the area's
/// workspace and from what it keeps clear (the hands' start footprints).
pub fn random_scene(
    catalogue: &Catalogue,
    area: &SceneArea,
    target: Label,
    objects: usize,
    presence: TargetPresence,
    seed: u64,
) -> anyhow::Result<Scene> {
    let bounds_m = area.workspace_m;
    let target_spec = &catalogue.object[target.object];
    let others: Vec<String> = catalogue
        .object
        .iter()
        .filter(|o| o.shape.is_some() && o.name != target_spec.name)
        .map(|o| format!("\"{}\"", o.name))
        .collect();
    let mut text = String::new();
    let mut scattered = objects;
    if presence == TargetPresence::Present {
        let variant = target_spec
            .weights
            .iter()
            .find(|w| weight_of_sim(w.class) == target.weight)
            .ok_or_else(|| {
                anyhow!(
                    "target {} has no {} variant",
                    target_spec.name,
                    target.weight.name()
                )
            })?;
        let shape = target_spec
            .shape
            .clone()
            .ok_or_else(|| anyhow!("target {} has no shape", target_spec.name))?;
        let mut noise = Noise::new(seed, TARGET_PLACEMENT_STREAM);
        let margin_m = 0.03;
        let mut placed = None;
        for _ in 0..TARGET_PLACEMENT_ATTEMPTS {
            let candidate = Placement {
                name: target_spec.name.clone(),
                weight: variant.class,
                mass_kg: variant.mass_kg,
                shape: shape.clone(),
                friction: target_spec.friction,
                position_m: [
                    noise.uniform_in(bounds_m[0], bounds_m[1]),
                    noise.uniform_in(bounds_m[2], bounds_m[3]),
                ],
                yaw_rad: noise.uniform_in(-std::f64::consts::PI, std::f64::consts::PI),
            };
            let fp = candidate.footprint_m();
            if fp[0] >= bounds_m[0] + margin_m
                && fp[1] <= bounds_m[1] - margin_m
                && fp[2] >= bounds_m[2] + margin_m
                && fp[3] <= bounds_m[3] - margin_m
                && area.blocked_by(&fp, margin_m).is_none()
            {
                placed = Some(candidate);
                break;
            }
        }
        let t = placed.ok_or_else(|| {
            anyhow!(
                "could not place {} inside the workspace in {TARGET_PLACEMENT_ATTEMPTS} tries",
                target_spec.name
            )
        })?;
        text.push_str(&format!(
            "[[object]]\nname = \"{}\"\nweight = \"{}\"\nposition_m = [{:?}, {:?}]\nyaw_rad = {:?}\n\n",
            t.name,
            t.weight.name(),
            t.position_m[0],
            t.position_m[1],
            t.yaw_rad
        ));
        scattered -= 1;
    }
    // TOML integers are i64: the scatter gets the seed's low 63 bits.
    let scatter_seed = seed & i64::MAX as u64;
    text.push_str(&format!(
        "[scatter]\nseed = {scatter_seed}\ncount = {scattered}\nnames = [{}]\nmin_gap_m = 0.03\n",
        others.join(", ")
    ));
    Scene::parse(
        &text,
        &format!("random scene (seed {seed})"),
        catalogue,
        area.clone(),
    )
    .map_err(|e| anyhow!("{e}"))
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use handsight_perception::WeightClass;

    use super::*;
    use crate::mission_file::LoadedMission;

    /// A mission file in the project root (so the default config paths
    /// resolve) with a light tomato soup can as its target.
    fn mission() -> LoadedMission {
        let text = "tree = \"configs/trees/demo.xml\"\nseed = 3\n\
                    [target]\nobject = \"tomato_soup_can\"\nweight = \"light\"\n\
                    [scene]\nrandom = { objects = 4, target = \"present\" }\n";
        LoadedMission::parse(text, Path::new("mission.toml")).unwrap()
    }

    #[test]
    fn random_scenes_hold_or_lack_the_target_and_repeat_by_seed() {
        let m = mission();
        let bounds = m.sim.scene_area();
        for objects in 2..=6 {
            for seed in 0..4 {
                let present = random_scene(
                    &m.catalogue,
                    &bounds,
                    m.spec.target,
                    objects,
                    TargetPresence::Present,
                    seed,
                )
                .unwrap();
                assert_eq!(present.placements.len(), objects);
                let targets = present
                    .placements
                    .iter()
                    .filter(|p| p.name == "tomato_soup_can")
                    .count();
                assert_eq!(targets, 1);
                assert_eq!(
                    weight_of_sim(present.placements[0].weight),
                    WeightClass::Light
                );
                let absent = random_scene(
                    &m.catalogue,
                    &bounds,
                    m.spec.target,
                    objects,
                    TargetPresence::Absent,
                    seed,
                )
                .unwrap();
                assert_eq!(absent.placements.len(), objects);
                assert!(absent
                    .placements
                    .iter()
                    .all(|p| p.name != "tomato_soup_can"));
                let again = random_scene(
                    &m.catalogue,
                    &bounds,
                    m.spec.target,
                    objects,
                    TargetPresence::Absent,
                    seed,
                )
                .unwrap();
                assert_eq!(again, absent);
            }
        }
        // Campaign seeds use all 64 bits (TOML integers do not).
        let big = random_scene(
            &m.catalogue,
            &bounds,
            m.spec.target,
            3,
            TargetPresence::Present,
            u64::MAX - 5,
        )
        .unwrap();
        assert_eq!(big.placements.len(), 3);
    }

    #[test]
    fn random_scenes_keep_the_hands_start_clear() {
        // A hand that starts inside an object throws it, often off the
        // map: the search then covers everything and never meets it.
        let m = mission();
        let area = m.sim.scene_area();
        assert_eq!(area.keep_clear.len(), 2);
        let bare = SceneArea::from(area.workspace_m);
        let mut in_the_way_without = 0;
        for seed in 0..300 {
            let presence = if seed % 4 == 0 {
                TargetPresence::Absent
            } else {
                TargetPresence::Present
            };
            let scene =
                random_scene(&m.catalogue, &area, m.spec.target, 6, presence, seed).unwrap();
            for p in &scene.placements {
                let fp = p.footprint_m();
                assert!(area.blocked_by(&fp, 0.0).is_none(), "seed {seed}: {p:?}");
            }
            let unkept =
                random_scene(&m.catalogue, &bare, m.spec.target, 6, presence, seed).unwrap();
            in_the_way_without += unkept
                .placements
                .iter()
                .any(|p| area.blocked_by(&p.footprint_m(), 0.0).is_some())
                as usize;
        }
        // Without the hands kept clear some scenes put an object there
        // (the check above is not vacuous).
        eprintln!("scenes with an object in a hand's start without the keep-clear: {in_the_way_without} of 300");
        assert!(in_the_way_without > 0);
    }
}
