//! What really is in the simulated world, for the calibrated classifier
//! (the true label of the object being touched) and for scoring a finished
//! mission against the simulator (which object rose, what each contact
//! really was). Only the command line over the simulator reads it.

use std::collections::BTreeMap;

use handsight_behaviors::mission::{
    ClassName, GraspCentreError, GraspStart, GroundTruthScore, MissionOutcome, MissionReport,
    TruthSource,
};
use handsight_perception::{Label, WeightClass, NEGATIVE_OBJECT};
use handsight_sim::{Catalogue, GroundTruth, ObjectShape, SimRobot};
use nalgebra::{Point3, Vector3};

use crate::mission_target::weight_of_sim;

/// Rise above its start that counts an object as lifted, m (the lift is
/// 10 cm; a push may tip an object by a few centimetres).
pub const LIFTED_RISE_M: f64 = 0.05;
/// How far from a contact's estimated centre the true object's surface may
/// be for the contact to be that object, m.
pub const CONTACT_MATCH_RADIUS_M: f64 = 0.06;
/// How far from where a contact's first push began (the hand origin, the
/// palm touching the object) the object's surface may be, m.
pub const PUSH_MATCH_RADIUS_M: f64 = 0.08;

/// Ground truth over a [`SimRobot`]: class indices by catalogue order.
#[derive(Clone, Debug)]
pub struct SimTruth {
    class_names: Vec<String>,
    shapes: Vec<ObjectShape>,
}

impl SimTruth {
    /// Ground truth for `robot`'s objects, named by `catalogue` order.
    pub fn new(catalogue: &Catalogue, robot: &SimRobot) -> Self {
        Self {
            class_names: catalogue.object.iter().map(|o| o.name.clone()).collect(),
            shapes: robot.placements().map(|p| p.shape.clone()).collect(),
        }
    }

    /// The label of object `i` of `truth` (the negative class for an
    /// object outside the catalogue).
    pub fn label_of(&self, truth: &GroundTruth, i: usize) -> Label {
        let o = &truth.objects[i];
        let object = self
            .class_names
            .iter()
            .position(|n| *n == o.name)
            .unwrap_or(NEGATIVE_OBJECT);
        Label {
            object,
            weight: weight_of_sim(o.weight),
        }
    }

    /// The true label of the object whose surface is nearest `point_m`, if
    /// within `radius_m`; the negative class with weight none otherwise.
    pub fn label_near_truth(&self, truth: &GroundTruth, point_m: [f64; 3], radius_m: f64) -> Label {
        let p = Point3::from(Vector3::from(point_m));
        let mut best: Option<(usize, f64)> = None;
        for (i, o) in truth.objects.iter().enumerate() {
            let Some(shape) = self.shapes.get(i) else {
                continue;
            };
            let local = o.pose.inverse_transform_point(&p);
            let d = distance_outside(shape, local.coords);
            if d <= radius_m && best.is_none_or(|(_, b)| d < b) {
                best = Some((i, d));
            }
        }
        match best {
            Some((i, _)) => self.label_of(truth, i),
            None => Label {
                object: NEGATIVE_OBJECT,
                weight: WeightClass::None,
            },
        }
    }

    /// [`label_near_truth`](Self::label_near_truth) at the robot's current frame.
    pub fn label_near(&self, robot: &SimRobot, point_m: [f64; 3], radius_m: f64) -> Label {
        self.label_near_truth(&robot.ground_truth(), point_m, radius_m)
    }

    /// The catalogue name of object class `object` (`negative` past the
    /// catalogue).
    pub fn object_name(&self, object: usize) -> &str {
        self.class_names
            .get(object)
            .map_or("negative", |n| n.as_str())
    }

    /// A label as the report writes it.
    pub fn class_name(&self, label: Label) -> ClassName {
        ClassName {
            object: self
                .class_names
                .get(label.object)
                .cloned()
                .unwrap_or_else(|| "negative".to_string()),
            weight: label.weight.name().to_string(),
        }
    }

    /// Each verification grasp's centre against the world as the grasp was
    /// planned: the distance in the table plane to the nearest object's
    /// centre (objects fallen below the table left out). None without an
    /// object on the table.
    pub fn grasp_centre_errors(
        &self,
        grasps: &[(GraspStart, GroundTruth)],
    ) -> Vec<GraspCentreError> {
        grasps
            .iter()
            .filter_map(|(g, world)| {
                let [x, y, _] = g.centre_m;
                let (i, d) = world
                    .objects
                    .iter()
                    .enumerate()
                    .filter(|(_, o)| o.pose.translation.z >= 0.0)
                    .map(|(i, o)| {
                        let t = o.pose.translation.vector;
                        (i, (t.x - x).hypot(t.y - y))
                    })
                    .min_by(|a, b| a.1.total_cmp(&b.1))?;
                Some(GraspCentreError {
                    contact_id: g.contact_id,
                    centre_m: g.centre_m,
                    distance_m: d,
                    nearest: self.class_name(self.label_of(world, i)),
                })
            })
            .collect()
    }

    /// The object counted as lifted between `start` and `end` (risen at
    /// least [`LIFTED_RISE_M`]), and whether the target rose too: any
    /// other object that rose (one carried up beside the target, or
    /// instead of it) before the target, the highest risen first; `None`
    /// when nothing rose.
    fn lifted(
        &self,
        start: &GroundTruth,
        end: &GroundTruth,
        target: Label,
    ) -> Option<(Label, bool)> {
        let mut risen: Vec<(f64, Label)> = (0..end.objects.len().min(start.objects.len()))
            .map(|i| {
                let rise = end.objects[i].pose.translation.z - start.objects[i].pose.translation.z;
                (rise, self.label_of(end, i))
            })
            .filter(|&(rise, _)| rise >= LIFTED_RISE_M)
            .collect();
        risen.sort_by(|a, b| b.0.total_cmp(&a.0));
        let with_target = risen.iter().any(|&(_, l)| l == target);
        let counted = risen
            .iter()
            .find(|&&(_, l)| l != target)
            .or(risen.first())
            .map(|&(_, l)| l)?;
        Some((counted, with_target))
    }

    /// Fills `report.ground_truth` from the world at the start, when each
    /// contact was first classified (`contact_worlds`), as each
    /// verification grasp was planned (`grasps`) and now, and
    /// turns a `retrieved` that lifted any object but the target (instead
    /// of it or along with it) into `wrong_object` (and one where nothing
    /// rose into `aborted`, saying so).
    pub fn score(
        &self,
        report: &mut MissionReport,
        start: &GroundTruth,
        end: &GroundTruth,
        contact_worlds: &BTreeMap<u32, GroundTruth>,
        grasps: &[(GraspStart, GroundTruth)],
        target: Label,
    ) {
        let target_present = (0..start.objects.len()).any(|i| self.label_of(start, i) == target);
        let lifted = self.lifted(start, end, target);
        let lifted_with_target = lifted.is_some_and(|(l, with_target)| l != target && with_target);
        let lifted = lifted.map(|(l, _)| l);
        // A contact is the object near its estimated centre, or near where
        // its first push began (the hand touching it), in the world as it
        // was when the contact was first classified (pushes move objects),
        // else at the start.
        let contacts: Vec<(u32, ClassName)> = report
            .contacts
            .iter()
            .map(|c| {
                let mut worlds: Vec<&GroundTruth> = Vec::new();
                worlds.extend(contact_worlds.get(&c.id));
                worlds.push(start);
                let mut probes = vec![(c.centre_m, CONTACT_MATCH_RADIUS_M)];
                probes.extend(c.pushes.first().map(|p| (p.start_m, PUSH_MATCH_RADIUS_M)));
                let label = worlds
                    .iter()
                    .flat_map(|w| {
                        probes
                            .iter()
                            .map(move |(p, r)| self.label_near_truth(w, *p, *r))
                    })
                    .find(|l| l.object != NEGATIVE_OBJECT)
                    .unwrap_or(Label {
                        object: NEGATIVE_OBJECT,
                        weight: WeightClass::None,
                    });
                (c.id, self.class_name(label))
            })
            .collect();
        let truth_of = |id: u32| contacts.iter().find(|(c, _)| *c == id).map(|(_, n)| n);
        let correct = |decision: &ClassName, truth: &ClassName| {
            [
                decision.object == truth.object,
                decision.weight == truth.weight,
            ]
        };
        let (single_hand_correct, verification_correct) = match &report.identified {
            Some(id) => match truth_of(id.contact_id) {
                Some(t) => (
                    Some(correct(&id.single_hand.label, t)),
                    id.verification.as_ref().map(|v| correct(&v.label, t)),
                ),
                None => (None, None),
            },
            None => (None, None),
        };
        if report.outcome == MissionOutcome::Retrieved {
            match lifted {
                Some(l) if l == target => {}
                Some(l) => {
                    let n = self.class_name(l);
                    report.outcome = MissionOutcome::WrongObject;
                    let how = if lifted_with_target {
                        " along with the target"
                    } else {
                        ", not the target"
                    };
                    report.reason =
                        format!("lifted a {} {} (ground truth){how}", n.weight, n.object);
                }
                None => {
                    report.outcome = MissionOutcome::Aborted;
                    report.reason = format!(
                        "{} (the runtime reported retrieved, but no object rose {LIFTED_RISE_M} m \
                         by ground truth)",
                        report.reason
                    );
                }
            }
        }
        report.ground_truth = Some(GroundTruthScore {
            target_present,
            lifted: lifted.map(|l| self.class_name(l)),
            contacts,
            single_hand_correct,
            verification_correct,
            grasp_centre_errors: self.grasp_centre_errors(grasps),
        });
    }
}

impl TruthSource<SimRobot> for SimTruth {
    fn label_near(&self, robot: &SimRobot, point_m: [f64; 3], radius_m: f64) -> Label {
        SimTruth::label_near(self, robot, point_m, radius_m)
    }
}

/// Distance from `p` (object frame, origin at the shape's centre) to the
/// shape, 0 inside. Frustums: the radial distance at the nearest height, an
/// upper bound of the true distance that is exact on the rims' planes.
fn distance_outside(shape: &ObjectShape, p: Vector3<f64>) -> f64 {
    match shape {
        ObjectShape::Box { size_m } => {
            let d = Vector3::new(
                (p.x.abs() - size_m[0] / 2.0).max(0.0),
                (p.y.abs() - size_m[1] / 2.0).max(0.0),
                (p.z.abs() - size_m[2] / 2.0).max(0.0),
            );
            d.norm()
        }
        ObjectShape::Cylinder { radius_m, height_m } => {
            let dr = (p.xy().norm() - radius_m).max(0.0);
            let dz = (p.z.abs() - height_m / 2.0).max(0.0);
            dr.hypot(dz)
        }
        ObjectShape::Sphere { radius_m } => (p.norm() - radius_m).max(0.0),
        ObjectShape::Frustum {
            bottom_radius_m,
            top_radius_m,
            height_m,
        } => {
            let h = height_m / 2.0;
            let z = p.z.clamp(-h, h);
            let t = (z + h) / height_m;
            let r = bottom_radius_m + t * (top_radius_m - bottom_radius_m);
            let dr = (p.xy().norm() - r).max(0.0);
            dr.hypot((p.z.abs() - h).max(0.0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grasp_centres_are_scored_against_the_nearest_object_on_the_table() {
        use handsight_sim::{ObjectTruth, WeightClass as SimWeight};
        use nalgebra::Isometry3;
        let truth = SimTruth {
            class_names: vec!["tomato_soup_can".into(), "mug".into()],
            shapes: vec![ObjectShape::Sphere { radius_m: 0.03 }; 3],
        };
        let object = |name: &str, x: f64, y: f64, z: f64| ObjectTruth {
            name: name.into(),
            weight: SimWeight::Light,
            mass_kg: 0.1,
            pose: Isometry3::translation(x, y, z),
        };
        let world = GroundTruth {
            objects: vec![
                object("tomato_soup_can", 0.30, 0.10, 0.05),
                object("mug", 0.40, 0.00, 0.04),
                // Fallen off the table, below the grasp in the plane.
                object("mug", 0.30, 0.00, -5.0),
            ],
            ..GroundTruth::default()
        };
        let grasp = |x: f64, y: f64| GraspStart {
            contact_id: 3,
            centre_m: [x, y, 0.09],
        };
        let errors = truth.grasp_centre_errors(&[
            (grasp(0.30, 0.02), world.clone()),
            (grasp(0.37, 0.04), world.clone()),
            (grasp(0.30, 0.0), GroundTruth::default()),
        ]);
        assert_eq!(errors.len(), 2, "no object, no error: {errors:?}");
        assert!((errors[0].distance_m - 0.08).abs() < 1e-12);
        assert_eq!(errors[0].nearest.object, "tomato_soup_can");
        assert_eq!(errors[0].contact_id, 3);
        assert!((errors[1].distance_m - 0.05).abs() < 1e-12);
        assert_eq!(errors[1].nearest.object, "mug");
        assert_eq!(errors[1].nearest.weight, "light");
    }

    #[test]
    fn any_other_object_risen_counts_as_the_lift_even_beside_the_target() {
        use handsight_sim::{ObjectTruth, WeightClass as SimWeight};
        use nalgebra::Isometry3;
        let truth = SimTruth {
            class_names: vec!["tomato_soup_can".into(), "pudding_box".into()],
            shapes: vec![ObjectShape::Sphere { radius_m: 0.03 }; 2],
        };
        let world = |can_z: f64, box_z: f64| GroundTruth {
            objects: vec![
                ObjectTruth {
                    name: "tomato_soup_can".into(),
                    weight: SimWeight::Light,
                    mass_kg: 0.07,
                    pose: Isometry3::translation(0.3, 0.0, can_z),
                },
                ObjectTruth {
                    name: "pudding_box".into(),
                    weight: SimWeight::Medium,
                    mass_kg: 0.25,
                    pose: Isometry3::translation(0.3, 0.07, box_z),
                },
            ],
            ..GroundTruth::default()
        };
        let can = truth.label_of(&world(0.05, 0.04), 0);
        let boxed = truth.label_of(&world(0.05, 0.04), 1);
        let start = world(0.05, 0.04);
        assert_eq!(truth.lifted(&start, &start, can), None);
        assert_eq!(
            truth.lifted(&start, &world(0.15, 0.04), can),
            Some((can, true))
        );
        // Carried up beside the target, and higher than it or not.
        assert_eq!(
            truth.lifted(&start, &world(0.15, 0.12), can),
            Some((boxed, true))
        );
        assert_eq!(
            truth.lifted(&start, &world(0.12, 0.14), can),
            Some((boxed, true))
        );
        assert_eq!(
            truth.lifted(&start, &world(0.06, 0.14), can),
            Some((boxed, false))
        );
        // A rise under 5 cm (tipped by a push) is no lift.
        assert_eq!(
            truth.lifted(&start, &world(0.15, 0.08), can),
            Some((can, true))
        );
    }

    #[test]
    fn distances_to_shapes() {
        let b = ObjectShape::Box {
            size_m: [0.2, 0.1, 0.1],
        };
        assert_eq!(distance_outside(&b, Vector3::new(0.0, 0.0, 0.0)), 0.0);
        assert!((distance_outside(&b, Vector3::new(0.15, 0.0, 0.0)) - 0.05).abs() < 1e-12);
        let c = ObjectShape::Cylinder {
            radius_m: 0.05,
            height_m: 0.1,
        };
        assert!((distance_outside(&c, Vector3::new(0.0, 0.08, 0.0)) - 0.03).abs() < 1e-12);
        assert!((distance_outside(&c, Vector3::new(0.0, 0.0, 0.09)) - 0.04).abs() < 1e-12);
        let s = ObjectShape::Sphere { radius_m: 0.03 };
        assert!((distance_outside(&s, Vector3::new(0.0, 0.0, 0.05)) - 0.02).abs() < 1e-12);
        let f = ObjectShape::Frustum {
            bottom_radius_m: 0.04,
            top_radius_m: 0.06,
            height_m: 0.1,
        };
        assert!((distance_outside(&f, Vector3::new(0.07, 0.0, 0.05)) - 0.01).abs() < 1e-12);
        assert!((distance_outside(&f, Vector3::new(0.07, 0.0, -0.05)) - 0.03).abs() < 1e-12);
        assert_eq!(distance_outside(&f, Vector3::new(0.0, 0.0, 0.0)), 0.0);
    }
}
