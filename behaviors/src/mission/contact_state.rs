//! What the mission knows about one object candidate: where it was met,
//! the contact points gathered on it, its pushes and their beliefs, and
//! the verdicts.

use handsight_perception::{
    fuse, max_confidence, FusedEstimate, FusionConfig, FusionRule, Label, Posterior, Vote,
    WeightClass,
};
use handsight_planning::{CollisionRegion, ObjectId, PushPlan, RepushPlanner};
use handsight_robot::Hand;
use nalgebra::{Point3, Unit, Vector3};

use super::MissionError;

/// One classified push (or the verification squeeze).
#[derive(Clone, Debug)]
pub struct PushRecord {
    /// The hand that pushed; `None` for the verification squeeze (both).
    pub hand: Option<Hand>,
    /// Hand position when the push began, m.
    pub start_m: Vector3<f64>,
    /// Push direction (unit, world; zero for verification).
    pub direction: Vector3<f64>,
    /// Into the object from the skin that touched it last in the push
    /// (the push ends backed off 1 cm): the mean outward normal of the
    /// hand's contacting cells, in the table plane (unit, world; `None`
    /// when no cell touched, and for verification). A hand pushing with its palm at an angle
    /// to the push direction meets the object along this normal, not
    /// along the push.
    pub surface_normal: Option<Vector3<f64>>,
    /// The windows' posteriors.
    pub posteriors: Vec<Posterior>,
    /// The majority vote.
    pub vote: Vote,
}

impl PushRecord {
    /// Into the object, for estimating where its centre lies from the
    /// push's contact points: the touching skin's normal when the push
    /// recorded one, else the push direction; `None` for a squeeze.
    pub fn into_object(&self) -> Option<Unit<Vector3<f64>>> {
        self.surface_normal
            .or(Some(self.direction))
            .and_then(|v| Unit::try_new(v, 1e-9))
    }
}

/// One side of an object as a hand felt it: contact points and the
/// direction into the object from them.
#[derive(Clone, Copy, Debug)]
pub struct FeltSide<'a> {
    /// The contact points, world, m.
    pub points_m: &'a [Point3<f64>],
    /// Into the object (unit, world, table plane).
    pub into: Unit<Vector3<f64>>,
}

/// Contact points a push keeps of its own (the newest).
pub const PUSH_TOUCH_POINTS: usize = 300;

/// What the skin felt during the push under way: the newest touching
/// normal and points, taken into the push's record when it is classified.
#[derive(Clone, Debug, Default)]
pub struct PushTouch {
    /// The touching skin's normal at the last cycle a cell touched.
    pub normal: Option<Vector3<f64>>,
    /// The newest [`PUSH_TOUCH_POINTS`] contact points.
    pub points_m: Vec<Point3<f64>>,
}

impl PushTouch {
    /// Adds one cycle's contact of the pushing hand.
    pub fn feel(&mut self, normal: Option<Vector3<f64>>, points: &[Point3<f64>]) {
        if normal.is_some() {
            self.normal = normal;
        }
        self.points_m.extend_from_slice(points);
        if self.points_m.len() > PUSH_TOUCH_POINTS {
            let excess = self.points_m.len() - PUSH_TOUCH_POINTS;
            self.points_m.drain(..excess);
        }
    }
}

/// A belief about a contact: a label with its confidences.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Belief {
    /// The decision.
    pub label: Label,
    /// Object confidence.
    pub object_confidence: f64,
    /// Weight confidence.
    pub weight_confidence: f64,
}

impl Belief {
    /// The belief of one vote.
    pub fn of_vote(v: &Vote) -> Result<Self, MissionError> {
        Ok(Self {
            label: Label::new(v.object.class, WeightClass::from_index(v.weight.class)?)?,
            object_confidence: v.object.confidence,
            weight_confidence: v.weight.confidence,
        })
    }
}

/// One object candidate.
#[derive(Clone, Debug)]
pub struct ContactState {
    /// Its id (belief events, report, map labels).
    pub id: u32,
    /// The hand that met it.
    pub hand: Hand,
    /// Contact points gathered on it (encounter, pushes, squeeze), world.
    pub points_m: Vec<Point3<f64>>,
    /// The direction the hand was moving when it met the object.
    pub approach_direction: Option<Vector3<f64>>,
    /// The first push's plan (re-pushes go round from it).
    pub first_push: Option<PushPlan>,
    /// Re-push planning state.
    pub repush: Option<RepushPlanner>,
    /// Every single-hand push, in order.
    pub pushes: Vec<PushRecord>,
    /// The verification squeeze's classification.
    pub verification: Option<PushRecord>,
    /// Whether the single-hand stage took it for the target.
    pub taken_as_target: bool,
    /// Its label in the voxel map once marked (the newest of `marks`).
    pub map_object: Option<ObjectId>,
    /// Every map object marked for it and still standing.
    pub marks: Vec<ObjectId>,
    /// The contact points of the latest encounter (the first, or a sweep
    /// meeting the object again): the next first push is planned from them.
    pub encounter_m: Vec<Point3<f64>>,
    /// How often the bimanual verification was started on it.
    pub verification_attempts: u32,
    /// The centre of each verification grasp planned for it, in order
    /// (world, m).
    pub grasp_centres_m: Vec<Point3<f64>>,
    /// What the skin felt during the push under way.
    pub push_touch: PushTouch,
    /// What it felt in the latest push that touched it, classified or not
    /// (a push whose contact was too short for a window gives no record
    /// but still moved the object): the side the centre is estimated from.
    /// The contact's older points lie on the sides pushed before, where
    /// the object no longer stands. Set with [`ContactState::set_felt`].
    pub felt: PushTouch,
    /// How many times contact points were added to it (additions of at
    /// least one point).
    pub point_additions: u64,
    /// `point_additions` when `felt` was set: while the two are equal,
    /// nothing has touched the contact since.
    pub felt_at_addition: u64,
    /// How often the end-of-search revisit has taken it up.
    pub revisits: u32,
    /// How often a sweep met it again and took it up (undecided).
    pub taken_up: u32,
    /// What a hand touched on its way to one of its verification grasps
    /// (the pressed cells' box, grown by the map's collision margin, from
    /// the table up): obstacles to its grasps from then on, which the map
    /// did not hold (nothing marked them).
    pub approach_obstacles: Vec<CollisionRegion>,
    /// Whether its last verification found no feasible grasp (its
    /// neighbours leave no room for a hand): a singulating push may then
    /// move it to where one fits (`Singulate`).
    pub grasp_infeasible: bool,
    /// How many singulating pushes it has had.
    pub singulations: u32,
    /// Where its last singulating push is expected to have left it: the
    /// grasp cloud it was planned from, moved with the push (the grasp the
    /// planner found feasible there is planned from it), and
    /// `point_additions` when the push ended; taken while nothing has
    /// touched it since.
    pub singulated_cloud: Option<(Vec<Point3<f64>>, u64)>,
    /// The load the wrists carried when it was lifted and weighed outside
    /// what the target weighs, N ([`crate::skills::LoadWindow`]): it is not
    /// the target, whatever the classifier said.
    pub weighed_out_n: Option<f64>,
}

/// Contact points a centre estimate is made from (the newest).
pub const CENTRE_POINTS: usize = 200;

/// Contact points kept per contact (the newest; older ones are dropped).
pub const MAX_CONTACT_POINTS: usize = 4000;

impl ContactState {
    /// A contact met by `hand` at `points_m`.
    pub fn new(id: u32, hand: Hand, points_m: Vec<Point3<f64>>) -> Self {
        Self {
            id,
            hand,
            encounter_m: points_m.clone(),
            points_m,
            approach_direction: None,
            first_push: None,
            repush: None,
            pushes: Vec::new(),
            verification: None,
            taken_as_target: false,
            map_object: None,
            marks: Vec::new(),
            verification_attempts: 0,
            grasp_centres_m: Vec::new(),
            push_touch: PushTouch::default(),
            felt: PushTouch::default(),
            point_additions: 0,
            felt_at_addition: 0,
            revisits: 0,
            taken_up: 0,
            approach_obstacles: Vec::new(),
            grasp_infeasible: false,
            singulations: 0,
            singulated_cloud: None,
            weighed_out_n: None,
        }
    }

    /// The side the last push felt: the latest touching push's own
    /// contact points and skin normal ([`ContactState::felt`]), while
    /// nothing touched the contact since (a squeeze, a sweep meeting it
    /// again); else the contact's newest `recent` and the last push's
    /// [`PushRecord::into_object`]. `None` before the first push.
    pub fn last_side(&self, recent: usize) -> Option<FeltSide<'_>> {
        let last = self.pushes.last()?;
        let into = last.into_object()?;
        if self.felt_side_is_fresh() {
            let into = self
                .felt
                .normal
                .and_then(|n| Unit::try_new(n, 1e-9))
                .unwrap_or(into);
            return Some(FeltSide {
                points_m: &self.felt.points_m,
                into,
            });
        }
        let k = self.points_m.len().min(recent);
        if k == 0 {
            return None;
        }
        Some(FeltSide {
            points_m: &self.points_m[self.points_m.len() - k..],
            into,
        })
    }

    /// Whether the side the latest touching push felt is the contact as it
    /// stands: nothing (a squeeze, a sweep meeting it again) has touched it
    /// since.
    pub fn felt_side_is_fresh(&self) -> bool {
        !self.felt.points_m.is_empty() && self.felt_at_addition == self.point_additions
    }

    /// Whether a verification squeeze classified it and no push felt it
    /// since: its newest points are then both hands' (both sides), to be
    /// taken as they are, not as one side.
    pub fn squeezed_since_last_push(&self) -> bool {
        self.verification.is_some() && !self.felt_side_is_fresh()
    }

    /// [`estimate_object_centre`](handsight_planning::estimate_object_centre)
    /// of the side the last push felt ([`ContactState::last_side`]).
    pub fn last_side_centre_m(
        &self,
        recent: usize,
        push: &handsight_planning::PushConfig,
    ) -> Option<Point3<f64>> {
        let side = self.last_side(recent)?;
        handsight_planning::estimate_object_centre(side.points_m, &-side.into, push).ok()
    }

    /// Where the object's centre is estimated to be now (world, m): the
    /// mean of the side the last push felt ([`ContactState::last_side`]),
    /// moved `assumed_object_radius_m` into the object (one hand feels one
    /// side), or the plain mean of the newest [`CENTRE_POINTS`] once the
    /// verification squeeze touched both sides; clamped into the map's
    /// `[min, max]` in the table plane (an object never stands off the
    /// table).
    pub fn centre_estimate_m(
        &self,
        push: &handsight_planning::PushConfig,
        bounds_xy_m: [[f64; 2]; 2],
    ) -> Option<Point3<f64>> {
        let mean = self.recent_mean_m(CENTRE_POINTS)?;
        let mut c = match &self.verification {
            None => self.last_side_centre_m(CENTRE_POINTS, push).unwrap_or(mean),
            Some(_) => mean,
        };
        let [lo, hi] = bounds_xy_m;
        c.x = c.x.clamp(lo[0], hi[0]);
        c.y = c.y.clamp(lo[1], hi[1]);
        Some(c)
    }

    /// The probability the single-hand pushes (and the verification, if it
    /// ran) give `target` (object and weight): their posteriors (each its
    /// windows' mean) fused as [`ContactState::belief`]'s `fused` rule
    /// does, whatever the mission's policy, object times weight. 0 before
    /// the first push, or if `fusion` is invalid (the mission checked it).
    pub fn target_probability(&self, target: &Label, fusion: &FusionConfig) -> f64 {
        match fused_records(self.pushes.iter().chain(self.verification.iter()), fusion) {
            Ok(Some(f)) => {
                f.posterior
                    .object
                    .get(target.object)
                    .copied()
                    .unwrap_or(0.0)
                    * f.posterior
                        .weight
                        .get(target.weight.index())
                        .copied()
                        .unwrap_or(0.0)
            }
            _ => 0.0,
        }
    }

    /// Adds contact points, keeping at most [`MAX_CONTACT_POINTS`].
    pub fn add_points(&mut self, points: impl IntoIterator<Item = Point3<f64>>) {
        let before = self.points_m.len();
        self.points_m.extend(points);
        if self.points_m.len() > before {
            self.point_additions += 1;
        }
        if self.points_m.len() > MAX_CONTACT_POINTS {
            let excess = self.points_m.len() - MAX_CONTACT_POINTS;
            self.points_m.drain(..excess);
        }
    }

    /// Sets what the latest touching push felt, as of the points added so
    /// far (the push's own last points are added first).
    pub fn set_felt(&mut self, touch: PushTouch) {
        self.felt = touch;
        self.felt_at_addition = self.point_additions;
    }

    /// The single-hand belief under `policy`: `max_confidence` keeps the
    /// most confident push (paper 003); `fused` multiplies the pushes'
    /// posteriors (each its windows' mean) with `fusion`'s prior (uniform
    /// when empty) and floor. `None` before the first push.
    pub fn belief(
        &self,
        policy: FusionRule,
        fusion: &FusionConfig,
    ) -> Result<Option<Belief>, MissionError> {
        match policy {
            FusionRule::MaxConfidence => {
                let votes: Vec<Vote> = self.pushes.iter().map(|p| p.vote).collect();
                max_confidence(&votes)
                    .map(|v| Belief::of_vote(&v))
                    .transpose()
            }
            FusionRule::Fused => fused_belief(self.pushes.iter(), fusion),
        }
    }

    /// What verification decides under `policy`, if it ran:
    /// `max_confidence` takes the squeeze's own vote (paper 003: the
    /// bimanual classification confirms or rejects); `fused` multiplies
    /// the squeeze's posterior with every push's, as
    /// [`ContactState::belief`] does for the pushes. A squeeze of an object
    /// standing on the table says little about its weight (the held-out
    /// squeeze windows' weight accuracy is about half the pushes'), so
    /// the fused rule lets the pushes' weight evidence count.
    pub fn verified_belief(
        &self,
        policy: FusionRule,
        fusion: &FusionConfig,
    ) -> Result<Option<Belief>, MissionError> {
        let Some(v) = &self.verification else {
            return Ok(None);
        };
        match policy {
            FusionRule::MaxConfidence => Belief::of_vote(&v.vote).map(Some),
            FusionRule::Fused => fused_belief(self.pushes.iter().chain(std::iter::once(v)), fusion),
        }
    }

    /// The mean of the last `n` contact points.
    pub fn recent_mean_m(&self, n: usize) -> Option<Point3<f64>> {
        let k = self.points_m.len().min(n);
        if k == 0 {
            return None;
        }
        let sum: Vector3<f64> = self.points_m[self.points_m.len() - k..]
            .iter()
            .map(|p| p.coords)
            .sum();
        Some(Point3::from(sum / k as f64))
    }
}

/// The fused rule's belief over `records`: one observation per push (its
/// windows' mean posterior, [`belief_posterior`]) multiplied across pushes;
/// `None` when none has a window. The windows of one push overlap (T = 100,
/// S = 40) and feel the same side of the same object: multiplied as if
/// independent, three windows of 0.7 made 0.99, a confident decision from
/// one push (measured in the 30-mission campaigns: 1.21 pushes and three
/// times as many contacts per mission as the paper's rule).
fn fused_belief<'a>(
    records: impl Iterator<Item = &'a PushRecord>,
    fusion: &FusionConfig,
) -> Result<Option<Belief>, MissionError> {
    let Some(f) = fused_records(records, fusion)? else {
        return Ok(None);
    };
    Ok(Some(Belief {
        label: Label::new(f.object.class, WeightClass::from_index(f.weight.class)?)?,
        object_confidence: f.object.confidence,
        weight_confidence: f.weight.confidence,
    }))
}

/// `records` fused, one observation each (its windows' mean, records
/// without windows left out); `None` when none has a window.
fn fused_records<'a>(
    records: impl Iterator<Item = &'a PushRecord>,
    fusion: &FusionConfig,
) -> Result<Option<FusedEstimate>, handsight_perception::PerceptionError> {
    let pushes: Vec<Posterior> = records
        .filter(|r| !r.posteriors.is_empty())
        .map(belief_posterior)
        .collect();
    fuse(&pushes, fusion)
}

/// The voted posterior of a push: the mean of its windows' posteriors.
pub fn belief_posterior(record: &PushRecord) -> Posterior {
    let n = record.posteriors.len().max(1) as f64;
    let mut out = Posterior {
        object: [0.0; handsight_perception::OBJECT_CLASSES],
        weight: [0.0; handsight_perception::WEIGHT_CLASSES],
    };
    for p in &record.posteriors {
        for (o, v) in out.object.iter_mut().zip(&p.object) {
            *o += v / n;
        }
        for (o, v) in out.weight.iter_mut().zip(&p.weight) {
            *o += v / n;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use handsight_perception::{majority_vote, OBJECT_CLASSES, WEIGHT_CLASSES};

    /// A record of `n` windows, each `object` at 0.6 and weight `weight`
    /// at `weight_p` (the rest spread evenly).
    fn record(n: usize, object: usize, weight: usize, weight_p: f64) -> PushRecord {
        let mut p = Posterior {
            object: [0.4 / (OBJECT_CLASSES - 1) as f64; OBJECT_CLASSES],
            weight: [(1.0 - weight_p) / (WEIGHT_CLASSES - 1) as f64; WEIGHT_CLASSES],
        };
        p.object[object] = 0.6;
        p.weight[weight] = weight_p;
        let posteriors = vec![p; n];
        let vote = *majority_vote(&posteriors).vote().expect("windows");
        PushRecord {
            hand: Some(Hand::Left),
            start_m: Vector3::zeros(),
            direction: Vector3::x(),
            surface_normal: None,
            posteriors,
            vote,
        }
    }

    #[test]
    fn the_centre_lies_along_the_touching_skin_normal_not_along_an_oblique_push() {
        // The palm (facing +x) pushed along (0.6, 0.8): the object touches
        // it at x = 0.30, so its centre is 4 cm further along +x.
        let points: Vec<_> = (0..10)
            .map(|k| Point3::new(0.30, 0.01 * k as f64 / 9.0, 0.05))
            .collect();
        let mut c = ContactState::new(0, Hand::Right, points);
        let mut push = record(3, 0, 0, 0.6);
        push.direction = Vector3::new(0.6, 0.8, 0.0);
        c.pushes.push(push.clone());
        let cfg = handsight_planning::PushConfig::default();
        let bounds = [[0.0, -1.0], [1.0, 1.0]];
        let along_push = c.centre_estimate_m(&cfg, bounds).unwrap();
        assert!((along_push - Point3::new(0.324, 0.037, 0.05)).norm() < 1e-9);
        push.surface_normal = Some(Vector3::x());
        c.pushes[0] = push;
        let along_normal = c.centre_estimate_m(&cfg, bounds).unwrap();
        assert!((along_normal - Point3::new(0.34, 0.005, 0.05)).norm() < 1e-9);
        // A squeeze has neither: its records give no direction.
        let mut squeeze = record(3, 0, 0, 0.6);
        squeeze.direction = Vector3::zeros();
        assert_eq!(squeeze.into_object(), None);
    }

    #[test]
    fn the_last_push_side_holds_until_anything_touches_the_contact_again() {
        let side: Vec<_> = (0..5)
            .map(|k| Point3::new(0.3, 0.01 * k as f64, 0.05))
            .collect();
        let mut c = ContactState::new(0, Hand::Right, vec![Point3::new(0.5, 0.5, 0.05)]);
        let mut push = record(3, 0, 0, 0.6);
        push.surface_normal = Some(Vector3::x());
        c.pushes.push(push);
        c.add_points(side.clone());
        c.set_felt(PushTouch {
            normal: Some(-Vector3::y()),
            points_m: side.clone(),
        });
        let s = c.last_side(100).expect("a side");
        assert_eq!(s.points_m, &side[..]);
        assert!(
            (s.into.into_inner() + Vector3::y()).norm() < 1e-12,
            "the felt normal"
        );
        // Nothing added: still the felt side.
        c.add_points(Vec::new());
        assert_eq!(c.last_side(100).unwrap().points_m, &side[..]);
        // A squeeze or a sweep touches it: the newest points and the
        // push record's direction into the object.
        assert!(c.felt_side_is_fresh() && !c.squeezed_since_last_push());
        c.add_points([Point3::new(0.3, 0.04, 0.05)]);
        let s = c.last_side(3).unwrap();
        assert_eq!(s.points_m.len(), 3);
        assert!((s.into.into_inner() - Vector3::x()).norm() < 1e-12);
        assert!(!c.felt_side_is_fresh() && !c.squeezed_since_last_push());
        // A squeeze classified it: both sides, until a push feels it again.
        c.verification = Some(record(3, 0, 0, 0.6));
        assert!(c.squeezed_since_last_push());
        c.set_felt(PushTouch {
            normal: Some(-Vector3::y()),
            points_m: side.clone(),
        });
        assert!(!c.squeezed_since_last_push());
    }

    #[test]
    fn fused_verification_lets_the_pushes_weight_evidence_count() {
        let heavy = WeightClass::Heavy.index();
        let medium = WeightClass::Medium.index();
        let mut c = ContactState::new(0, Hand::Left, Vec::new());
        let fusion = FusionConfig::default();
        assert!(c
            .verified_belief(FusionRule::Fused, &fusion)
            .unwrap()
            .is_none());
        // Three push windows say heavy at 0.9; the squeeze's two say medium
        // at 0.4 (and heavy at 0.2).
        c.pushes.push(record(3, 0, heavy, 0.9));
        c.verification = Some(record(2, 0, medium, 0.4));
        let paper = c
            .verified_belief(FusionRule::MaxConfidence, &fusion)
            .unwrap()
            .unwrap();
        assert_eq!(paper.label.weight, WeightClass::Medium, "the squeeze alone");
        let fused = c
            .verified_belief(FusionRule::Fused, &fusion)
            .unwrap()
            .unwrap();
        assert_eq!(fused.label.object, 0);
        assert_eq!(fused.label.weight, WeightClass::Heavy, "pushes and squeeze");
        // 0.9 x 0.2 against 0.033 x 0.4 and 0.033 x 0.2 twice: 0.87.
        assert!(
            (fused.weight_confidence - 0.18 / (0.18 + 2.0 * 0.2 / 30.0 + 0.4 / 30.0)).abs() < 1e-3
        );
    }

    #[test]
    fn fused_pushes_count_once_each_however_many_windows_they_have() {
        let fusion = FusionConfig::default();
        let mut c = ContactState::new(0, Hand::Left, Vec::new());
        // One push of five windows at 0.6: one observation, still 0.6.
        c.pushes.push(record(5, 3, 1, 0.5));
        let one = c.belief(FusionRule::Fused, &fusion).unwrap().unwrap();
        assert_eq!(one.label.object, 3);
        assert!((one.object_confidence - 0.6).abs() < 1e-9, "{one:?}");
        // A second push agreeing: two observations, 0.36 against the
        // others' (0.4 / 33)^2 each.
        c.pushes.push(record(2, 3, 1, 0.5));
        let two = c.belief(FusionRule::Fused, &fusion).unwrap().unwrap();
        let rest = (0.4_f64 / 33.0).powi(2);
        assert!((two.object_confidence - 0.36 / (0.36 + 33.0 * rest)).abs() < 1e-9);
        // A push without a window adds nothing.
        c.pushes.push(record(1, 3, 1, 0.5));
        c.pushes.last_mut().unwrap().posteriors.clear();
        let same = c.belief(FusionRule::Fused, &fusion).unwrap().unwrap();
        assert_eq!(same, two);
    }
}
