//! One recording: a seeded scene driven the way the mission drives it, with
//! the mission's own skills, so that the classifier trains on what the
//! mission will show it. The hand keeps the mission's lane orientation
//! (palm forward) and sweeps at the sweep height, palm or back of the hand
//! leading, until contact detection fires; it pushes about 5 cm along the
//! contact normal (planning `plan_push`, the mission's `PushSkill`),
//! re-pushes from new sides round the estimated object centre
//! (`RepushPlanner`), and both hands squeeze the object (the mission's
//! `VerificationSqueeze`, placed from the simulator's truth). A negative
//! recording has no object: pushes into empty space and a push pressing the
//! table. The skin forces and the wrist wrench are corrected by the
//! mission's sensor baselines (`SensorBaseline`: per-cell skin offsets, the
//! wrist F/T bias tared in free space, with the mission runtime's default
//! settings) before anything reads them, and recorded corrected.
//! A segment's span is its skill's recorded trajectory (the frames the
//! mission would classify); every segment's frames are written to MCAP.

use std::path::Path;

use anyhow::Context;
use handsight_behaviors::mission::{BaselineSettings, RuntimeConfig, SensorBaseline};
use handsight_behaviors::skills::{PushSkill, SkillStatus, SkillsConfig, VerificationSqueeze};
use handsight_perception::{detect_contacts, ObjectCentreEstimator, NEGATIVE_OBJECT};
use handsight_planning::{
    estimate_object_centre, plan_push, HandShape, RepushOutcome, RepushPlanner,
};
use handsight_robot::{
    Command, EePose, Hand, HandCommand, HandObservation, Observation, PerHand, Robot, Twist,
};
use handsight_sim::{palm_forward, Scene, SimConfig, SimRobot};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::recording::{
    segment_time_ns, RecordingSource, RecordingSummary, RecordingWriter, Segment, SegmentKind,
};
use super::scenario::{Category, Configs, Scenario};

/// Control period, s (the mission's 100 Hz).
const DT_S: f64 = 0.01;
/// Height of the parked hand's origin, m (above every catalogue object).
const PARKED_Z_M: f64 = 0.45;
/// Frames with contact a segment needs to count as touching the object
/// (fewer: the windows would be mostly empty space under an object label).
pub const MIN_TOUCH_FRAMES: usize = 30;

struct Driver<'a> {
    robot: SimRobot,
    /// The robot's raw observation.
    raw: Observation,
    /// `raw` with the skin baseline subtracted: what everything reads.
    obs: Observation,
    baseline: SensorBaseline,
    /// The mission runtime's default skill parameters.
    skills: SkillsConfig,
    writer: RecordingWriter,
    configs: &'a Configs,
    recording: Option<PerHand<bool>>,
    segment_start_s: f64,
    segments: Vec<Segment>,
    category: &'a Category,
    /// Contact points seen on the object so far, world frame.
    cloud: Vec<Point3<f64>>,
    centre: ObjectCentreEstimator,
    dropped: usize,
    /// When the current segment's hands first all touched the object
    /// (simulator truth), s.
    first_touch_s: Option<f64>,
    /// Frames of the current segment in which all its hands touched the
    /// object (simulator truth).
    touch_frames: usize,
}

fn sim_orientation(planning_rotation: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    // Planning's hand frame has x along the palm normal and z up; the
    // simulated hand's palm is its z axis with the fingers (x) down.
    planning_rotation * palm_forward()
}

impl<'a> Driver<'a> {
    fn hand(&self, hand: Hand) -> &HandObservation {
        &self.obs.hands[hand]
    }

    fn position(&self, hand: Hand) -> Vector3<f64> {
        self.obs.hands[hand].pose.position_m
    }

    fn step(&mut self, command: PerHand<HandCommand>) -> anyhow::Result<()> {
        self.robot.command(&Command {
            hands: command,
            gripper_width_m: None,
        })?;
        self.robot.step(DT_S)?;
        self.observe()?;
        if let Some(active) = self.recording {
            // Labelling uses the simulator's truth: did each active hand
            // really touch the object this frame?
            let truth = self.robot.ground_truth();
            let touching = Hand::BOTH
                .iter()
                .filter(|h| active[**h])
                .all(|h| !truth.hand_contacts_n[*h].is_empty());
            if touching {
                self.first_touch_s.get_or_insert(self.obs.time_s);
                self.touch_frames += 1;
            }
            let t = self.obs.time_s;
            for hand in Hand::BOTH {
                if active[hand] {
                    self.writer.write_hand(t, hand, &self.obs.hands[hand])?;
                }
            }
        }
        Ok(())
    }

    /// Adds a hand's contacts this frame to the object's cloud; true when
    /// the hand is touching (more than `encounter_cells` cells).
    fn observe_contacts(&mut self, hand: Hand) -> anyhow::Result<bool> {
        let p = &self.configs.perception;
        let set = detect_contacts(self.hand(hand), &p.contact, &p.representation)?;
        let encountered = set.object_encountered(&p.contact);
        if encountered && self.category.object_class != NEGATIVE_OBJECT {
            self.centre.add(&set);
            self.cloud
                .extend(set.points_m.iter().map(|v| Point3::from(*v)));
        }
        Ok(encountered)
    }

    /// Reads the robot and corrects the skin as the mission does.
    fn observe(&mut self) -> anyhow::Result<()> {
        self.robot.observe_into(&mut self.raw)?;
        self.baseline.correct(&self.raw, DT_S, &mut self.obs);
        Ok(())
    }

    /// Starts recording `hands`, from the current frame on (a skill
    /// records the frame it is stepped with).
    fn begin(&mut self, hands: PerHand<bool>) -> anyhow::Result<()> {
        self.recording = Some(hands);
        self.segment_start_s = self.obs.time_s;
        self.first_touch_s = None;
        self.touch_frames = 0;
        for hand in Hand::BOTH {
            if hands[hand] {
                self.writer
                    .write_hand(self.obs.time_s, hand, &self.obs.hands[hand])?;
            }
        }
        Ok(())
    }

    /// Ends the segment, spanning `span_s` (first and last frame, s; the
    /// skill's trajectory), or nothing when the skill recorded no frame.
    /// It is kept only if `keep`.
    fn end(&mut self, kind: SegmentKind, keep: bool, span_s: Option<(f64, f64)>) {
        let Some(active) = self.recording.take() else {
            return;
        };
        // A negative is kept whatever the skin felt (the table, or nothing):
        // its truth is that no object was there.
        if !keep && kind != SegmentKind::Negative {
            self.dropped += 1;
            return;
        }
        let hands = Hand::BOTH
            .iter()
            .filter(|h| active[**h])
            .map(|h| h.name().to_string())
            .collect();
        let Some((start_s, end_s)) = span_s else {
            self.dropped += 1;
            return;
        };
        self.segments.push(Segment {
            start_ns: segment_time_ns(start_s.max(self.segment_start_s)),
            end_ns: segment_time_ns(end_s),
            hands,
            kind,
            object_class: self.category.object_class,
            object_name: self.category.name.clone(),
            weight_class: self.category.weight,
        });
    }

    fn hold_all() -> PerHand<HandCommand> {
        PerHand::new(HandCommand::Hold, HandCommand::Hold)
    }

    /// Drives hands to poses (`None`: hold) until each is within 4 mm and
    /// 0.05 rad, or `timeout_s`.
    fn move_to(&mut self, targets: PerHand<Option<EePose>>, timeout_s: f64) -> anyhow::Result<()> {
        let steps = (timeout_s / DT_S).ceil() as usize;
        for _ in 0..steps {
            let arrived = Hand::BOTH.iter().all(|h| {
                targets[*h].is_none_or(|t| {
                    let o = &self.obs.hands[*h].pose;
                    (o.position_m - t.position_m).norm() < 0.004
                        && o.orientation.angle_to(&t.orientation) < 0.05
                })
            });
            if arrived {
                break;
            }
            let command = PerHand::from_fn(|h| match targets[h] {
                Some(t) => HandCommand::Pose(t),
                None => HandCommand::Hold,
            });
            self.step(command)?;
        }
        Ok(())
    }

    /// Sweeps `hand` along `direction` at the sweep speed until contact
    /// detection fires; returns whether it did.
    fn sweep(&mut self, hand: Hand, direction: Vector3<f64>) -> anyhow::Result<bool> {
        let steps = (self.configs.dataset.sweep_timeout_s / DT_S).ceil() as usize;
        let v = direction.normalize() * self.configs.dataset.sweep_speed_m_per_s;
        for _ in 0..steps {
            let mut command = Self::hold_all();
            command[hand] = HandCommand::Twist(Twist::new(v, Vector3::zeros()));
            self.step(command)?;
            if self.observe_contacts(hand)? {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The mission's push of `distance_m` along `direction`, recorded as
    /// one segment of `kind` (the push phase's frames, as the mission
    /// classifies them); returns whether the hand touched anything.
    fn push(
        &mut self,
        hand: Hand,
        direction: Vector3<f64>,
        distance_m: f64,
        kind: SegmentKind,
        expect_contact: bool,
    ) -> anyhow::Result<bool> {
        let mut config = self.configs.control.push.clone();
        config.push_distance_m = distance_m;
        let mut push = PushSkill::new(hand, direction, &config, &self.skills)?;
        // The skill times itself out; this only bounds the loop.
        let limit = (120.0 / DT_S) as usize;
        let mut touched = false;
        self.begin(PerHand::from_fn(|h| h == hand))?;
        for _ in 0..limit {
            let c = push.step(&self.obs, DT_S, &self.configs.perception.representation)?;
            if *push.status() != SkillStatus::Running {
                break;
            }
            let mut command = Self::hold_all();
            command[hand] = c;
            self.step(command)?;
            touched |= self.observe_contacts(hand)?;
        }
        let t = push.trajectory();
        let span = (!t.frames().is_empty()).then(|| (t.start_time_s(), t.end_time_s()));
        self.end(
            kind,
            (self.touch_frames >= MIN_TOUCH_FRAMES) == expect_contact,
            span,
        );
        Ok(touched)
    }

    /// The mission's verification squeeze: both hands follow `paths`
    /// (robot poses), close along `directions` until both regulate their
    /// contact force, and record for the skill's recording time; one
    /// bimanual segment of those frames. A squeeze that fails (a hand
    /// found nothing) is dropped.
    fn squeeze(
        &mut self,
        paths: PerHand<Vec<EePose>>,
        directions: PerHand<Vector3<f64>>,
    ) -> anyhow::Result<()> {
        let start = PerHand::from_fn(|h| self.obs.hands[h].pose);
        let paths = paths.map(|_, p| p.iter().map(EePose::to_isometry).collect());
        let mut squeeze = VerificationSqueeze::new(
            paths,
            directions,
            &self.configs.control.grasp_closing,
            &self.skills,
            start,
        )?;
        let limit = (120.0 / DT_S) as usize;
        self.begin(PerHand::new(true, true))?;
        for _ in 0..limit {
            let command = squeeze.step(&self.obs, DT_S, &self.configs.perception.representation)?;
            if *squeeze.status() != SkillStatus::Running {
                break;
            }
            self.step(command)?;
            for hand in Hand::BOTH {
                self.observe_contacts(hand)?;
            }
        }
        let ok = *squeeze.status() == SkillStatus::Succeeded;
        let t = squeeze.trajectory();
        let span = (!t.frames().is_empty()).then(|| (t.start_time_s(), t.end_time_s()));
        let both = self.touch_frames >= MIN_TOUCH_FRAMES;
        self.end(SegmentKind::Squeeze, ok && both, span);
        Ok(())
    }
}

fn pose_at(position: Vector3<f64>, orientation: UnitQuaternion<f64>) -> EePose {
    EePose::new(position, orientation)
}

/// Runs the recording of `scenario` and writes it to `path`.
pub fn run_episode(
    scenario: &Scenario,
    configs: &Configs,
    path: &Path,
) -> anyhow::Result<RecordingSummary> {
    let mut sim: SimConfig = configs.sim.clone();
    sim.seed = scenario.seed;
    let sweep_z = sweep_z(configs);
    let [lx, ly] = scenario.pusher_start_xy_m;
    for hand in Hand::BOTH {
        let k = hand.index();
        sim.hands.start_positions_m[k] = if hand == scenario.pusher {
            [lx, ly, sweep_z]
        } else {
            let y = if hand == Hand::Left { 0.25 } else { -0.25 };
            [0.05, y, PARKED_Z_M]
        };
    }
    let scene = Scene {
        placements: scenario.placement.iter().cloned().collect(),
    };
    let robot = SimRobot::new(sim, &scene).with_context(|| format!("seed {}", scenario.seed))?;
    let writer = RecordingWriter::create(path)?;
    let mut d = Driver {
        raw: Observation::new(0.0, PerHand::default()),
        obs: Observation::new(0.0, PerHand::default()),
        baseline: SensorBaseline::new(BaselineSettings::defaults_with_tau(
            configs.dataset.skin_baseline_tau_s,
        )),
        skills: RuntimeConfig::default().skills,
        robot,
        writer,
        configs,
        recording: None,
        segment_start_s: 0.0,
        segments: Vec::new(),
        category: &scenario.category,
        cloud: Vec::new(),
        centre: ObjectCentreEstimator::new(),
        dropped: 0,
        first_touch_s: None,
        touch_frames: 0,
    };
    d.observe()?;
    // Let the object settle on the table.
    for _ in 0..20 {
        d.step(Driver::hold_all())?;
    }
    if scenario.category.object_class == NEGATIVE_OBJECT {
        negative_episode(&mut d, scenario)?;
    } else {
        object_episode(&mut d, scenario)?;
    }
    // Motions dropped: they never touched the object (a sweep that missed,
    // a re-push with no free side, a squeeze a hand did not close).
    d.writer.finish_segments(
        scenario.seed,
        scenario.split,
        RecordingSource::Generated,
        d.segments,
        d.dropped,
    )
}

fn sweep_z(configs: &Configs) -> f64 {
    // Hand origin above the table at the zig-zag's lane height, as the
    // mission's planner puts it: the planning hand box's vertical half
    // extent plus the sweep clearance (the planner's box is taller than
    // the simulated hand, so the hand's bottom is higher than the
    // clearance; the data must see the hand where the mission holds it).
    HandShape::from_config(&configs.planning.hand)
        .half_extents_m
        .z
        + configs.planning.zigzag.sweep_clearance_m
}

fn object_episode(d: &mut Driver<'_>, scenario: &Scenario) -> anyhow::Result<()> {
    let hand = scenario.pusher;
    let u = scenario.sweep_direction;
    if !d.sweep(hand, u)? {
        d.dropped += 1;
        return Ok(());
    }
    let hand_p = Point3::from(d.position(hand));
    let contacts: Vec<Point3<f64>> = d.cloud.clone();
    // A plan that fails (a degenerate normal) is the mission's outcome
    // too: the recording ends without the motion.
    let Ok(plan) = plan_push(&hand_p, &contacts, Some(&u), &d.configs.planning.push) else {
        d.dropped += 1;
        return Ok(());
    };
    d.push(
        hand,
        plan.direction().into_inner(),
        d.configs.control.push.push_distance_m,
        SegmentKind::Push,
        true,
    )?;
    let shape = HandShape::from_config(&d.configs.planning.hand);
    let mut planner = RepushPlanner::new(
        &plan,
        shape,
        UnitQuaternion::identity(),
        &d.configs.planning.push,
    )?;
    let rotation = d.hand(hand).pose.orientation;
    for _ in 0..d.configs.dataset.repushes {
        if d.cloud.is_empty() {
            break;
        }
        // The mission's estimate: the contacts' mean, an assumed radius
        // behind the first push's contact patch.
        let Ok(centre) = estimate_object_centre(&d.cloud, &plan.normal, &d.configs.planning.push)
        else {
            break;
        };
        let here = Point3::from(d.position(hand));
        let Ok(next) = planner.next(&here, &centre, &[], None) else {
            d.dropped += 1;
            break;
        };
        let RepushOutcome::Planned(repush) = next else {
            d.dropped += 1;
            break;
        };
        for p in &repush.reposition_m {
            let mut targets = PerHand::new(None, None);
            targets[hand] = Some(pose_at(p.coords, rotation));
            d.move_to(targets, 3.0)?;
        }
        let distance = (repush.push.end_m - repush.push.start_m).norm();
        d.push(
            hand,
            repush.push.direction().into_inner(),
            distance,
            SegmentKind::Repush,
            true,
        )?;
    }
    if d.configs.dataset.squeeze {
        bimanual_squeeze(d, scenario)?;
    }
    Ok(())
}

fn bimanual_squeeze(d: &mut Driver<'_>, scenario: &Scenario) -> anyhow::Result<()> {
    let Some(placement) = scenario.placement.as_ref() else {
        return Ok(());
    };
    // Where the object really is now (it has been pushed): the squeeze is
    // set up from the simulator's truth, so that every recording gets its
    // bimanual windows; the closing itself is the mission's GraspClosing.
    let truth = d.robot.ground_truth();
    let Some(object) = truth.objects.first() else {
        return Ok(());
    };
    let centre = object.pose.translation.vector;
    let mut moved = placement.clone();
    moved.position_m = [centre.x, centre.y];
    moved.yaw_rad = object.pose.rotation.euler_angles().2;
    let [_, _, y0, y1] = moved.footprint_m();
    let height = placement.shape.height_m();
    let gap = d.configs.dataset.squeeze_gap_m;
    let half_thickness = handsight_robot::SkinLayout::tomm_hand()
        .hand_half_extents_m
        .z;
    // The height the mission's grasp synthesis gives: the object's middle,
    // raised so the planner's hand box clears the table.
    let planning = &d.configs.planning;
    let z = (0.5 * height).max(
        HandShape::from_config(&planning.hand).half_extents_m.z + planning.grasp.table_clearance_m,
    );
    let high_z = height + sweep_z(d.configs) + 0.05;
    let targets = PerHand::from_fn(|h| {
        let s = if h == Hand::Left { 1.0 } else { -1.0 };
        let edge = if h == Hand::Left {
            y1 - centre.y
        } else {
            centre.y - y0
        };
        let normal = Vector3::new(0.0, -s, 0.0);
        let rot =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -s * std::f64::consts::FRAC_PI_2);
        let p = Vector3::new(centre.x, centre.y + s * (edge + half_thickness + gap), z);
        (pose_at(p, sim_orientation(&rot)), normal)
    });
    // Up, over the object's side, down to the gap: the skill's approach.
    let paths = PerHand::from_fn(|h| {
        let p = d.position(h);
        let t = targets[h].0;
        vec![
            pose_at(
                Vector3::new(p.x, p.y, high_z.max(p.z)),
                d.hand(h).pose.orientation,
            ),
            pose_at(
                Vector3::new(t.position_m.x, t.position_m.y, high_z),
                t.orientation,
            ),
            t,
        ]
    });
    d.squeeze(paths, PerHand::from_fn(|h| targets[h].1))
}

fn negative_episode(d: &mut Driver<'_>, scenario: &Scenario) -> anyhow::Result<()> {
    let hand = scenario.pusher;
    let mut rng = ChaCha8Rng::seed_from_u64(scenario.seed ^ 0x0e9a_7172_5eed);
    let u = scenario.sweep_direction;
    // Sweep a little, then push into empty space.
    let sweep_frames = rng.random_range(20..100);
    for _ in 0..sweep_frames {
        let mut command = Driver::hold_all();
        command[hand] = HandCommand::Twist(Twist::new(
            u * d.configs.dataset.sweep_speed_m_per_s,
            Vector3::zeros(),
        ));
        d.step(command)?;
    }
    let distance = d.configs.control.push.push_distance_m;
    d.push(hand, u, distance, SegmentKind::Negative, false)?;
    // A re-push-like motion: translate sideways, push along a new direction.
    for _ in 0..d.configs.dataset.repushes {
        let turn: f64 = rng.random_range(-1.6..1.6);
        let dir = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn) * u;
        let here = d.position(hand);
        let side = Vector3::new(-dir.y, dir.x, 0.0) * rng.random_range(-0.06..0.06);
        let target = here - dir * 0.02 + side;
        let mut targets = PerHand::new(None, None);
        targets[hand] = Some(pose_at(target, d.hand(hand).pose.orientation));
        d.move_to(targets, 3.0)?;
        d.push(hand, dir, distance + 0.02, SegmentKind::Negative, false)?;
    }
    // A push that presses the table: down and forward.
    let down = (u + Vector3::new(0.0, 0.0, -0.5)).normalize();
    d.push(hand, down, distance, SegmentKind::Negative, false)?;
    // No squeeze of nothing: the mission's squeeze fails without a frame
    // when a hand closes on empty space, so it never classifies one.
    Ok(())
}
