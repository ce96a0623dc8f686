//! The mission runtime: owns the robot, the classifier, the shared world
//! and the tree, and runs one 100 Hz cycle per [`Mission::step`]: observe,
//! check the limits, perceive, integrate the map, tick the tree, step the
//! skills, command, and fill the [`CycleRecord`].

use std::sync::{Arc, Mutex};

use handsight_perception::{skin_wrenches, tactile_point_cloud, ContactSet, TactilePointCloud};
use handsight_planning::{BimanualSearch, MapSnapshot, VoxelMap};
use handsight_robot::{Command, Hand, Observation, PerHand, Robot, CELLS_PER_HAND};
use nalgebra::{Isometry3, Vector3};

use super::perceive::{hand_contacts, tactile_frame, without_other_hand};
use super::safety::{check_limits, Peaks};
use super::stepping::step_skills;
use super::world::{MissionHandle, MissionWorld, MISSION_HANDLE_KEY};
use super::{
    CycleRecord, MissionClassifier, MissionError, MissionOutcome, MissionPhase, MissionReport,
    MissionSpec, SensorBaseline,
};

use crate::skills::{planner_pose, safe_stop};
use crate::tasks::register_task_nodes;
use crate::tree::value::CustomValue;
use crate::tree::{Blackboard, NodeStatus, Registry, TransitionLog, Tree, TreeDocument, Value};

/// One mission on one robot.
pub struct Mission<R: Robot> {
    pub(super) spec: MissionSpec,
    robot: R,
    pub(super) classifier: MissionClassifier<R>,
    pub(super) world: MissionHandle,
    tree: Tree,
    transitions: Arc<Mutex<TransitionLog>>,
    pub(super) record: CycleRecord,
    previous_poses: PerHand<Option<Isometry3<f64>>>,
    start_time_s: Option<f64>,
    last_time_s: Option<f64>,
    pub(super) peaks: Peaks,
    interrupt: Option<String>,
    pub(super) finished: Option<(MissionOutcome, String)>,
    pub(super) paths: PerHand<Vec<[f64; 2]>>,
    pub(super) path_length_m: PerHand<f64>,
    last_position: PerHand<Option<Vector3<f64>>>,
    baseline: SensorBaseline,
    corrected: Observation,
}

fn config_error(e: impl ToString) -> MissionError {
    let text = e.to_string();
    match text.split_once(" = ") {
        Some((field, rest)) => MissionError::config(field, rest, "see the message"),
        None => MissionError::config("mission", text, "a valid configuration"),
    }
}

fn empty_cloud() -> TactilePointCloud {
    TactilePointCloud {
        points: [[0.0; handsight_perception::POINT_FEATURES]; handsight_perception::CELLS],
        mask: [false; handsight_perception::CELLS],
    }
}

impl<R: Robot> Mission<R> {
    /// Loads the tree (`spec.tree_path`) with the task nodes registered,
    /// checks it, builds the map, the searches and the shared world.
    /// A learned model's saved training prior becomes the fused rule's
    /// prior where `spec.perception.fusion` configures none.
    pub fn new(
        mut spec: MissionSpec,
        mut robot: R,
        classifier: MissionClassifier<R>,
    ) -> Result<Self, MissionError> {
        if let MissionClassifier::Learned { classifier, .. } = &classifier {
            if let Some(prior) = classifier.training_prior() {
                spec.perception.fusion.adopt_training_prior(prior);
            }
        }
        spec.limits.validate().map_err(config_error)?;
        spec.runtime.validate().map_err(config_error)?;
        let skills = &spec.runtime.skills;
        for (field, guard, limit_field, limit) in [
            (
                "runtime.skills.guard_skin_cell_force_n",
                skills.guard_skin_cell_force_n,
                "limits.max_skin_cell_force_n",
                spec.limits.max_skin_cell_force_n,
            ),
            (
                "runtime.skills.guard_wrist_force_n",
                skills.guard_wrist_force_n,
                "limits.max_wrist_force_n",
                spec.limits.max_wrist_force_n,
            ),
        ] {
            if guard >= limit {
                return Err(MissionError::config(
                    field,
                    guard,
                    format!("below {limit_field} = {limit} N (the skills stop before the safety layer aborts)"),
                ));
            }
        }
        spec.planning.validate()?;
        spec.control.validate()?;
        spec.perception.validate()?;
        let map = VoxelMap::new(&spec.planning.map, &spec.planning.hand)?;
        let search = BimanualSearch::new(&map, &spec.planning)?;
        let observation = robot.observe()?;
        let world = MissionHandle(Arc::new(Mutex::new(MissionWorld {
            spec: spec.clone(),
            observation: observation.clone(),
            contact_sets: PerHand::default(),
            map,
            search,
            arms: PerHand::default(),
            bimanual: None,
            encounters: PerHand::default(),
            fresh_contact_s: PerHand::default(),
            near_surface_s: PerHand::default(),
            riding: PerHand::default(),
            drag: PerHand::default(),
            wrist_free_n: PerHand::new(None, None),
            blocked: PerHand::new(false, false),
            backing_off: PerHand::new(None, None),
            block_noted_s: PerHand::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            sweep_progress: PerHand::new((f64::INFINITY, 0.0), (f64::INFINITY, 0.0)),
            last_pass_over_s: PerHand::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            last_press_m: PerHand::new(None, None),
            other_hand_near: PerHand::new(false, false),
            contacts: Vec::new(),
            outcome: None,
            beliefs: Vec::new(),
            grasps_started: Vec::new(),
            grip_force_n: PerHand::default(),
            identified: None,
            lift: (0.0, 0.0),
            carried_load_n: None,
            notes: Vec::new(),
        })));
        let blackboard = Blackboard::new_root();
        let set = |k: &str, v: Value| {
            blackboard
                .set(k, v)
                .map_err(|e| MissionError::config(format!("blackboard {k}"), e, "settable"))
        };
        set(
            MISSION_HANDLE_KEY,
            Value::Custom(CustomValue::new("MissionHandle", world.clone())),
        )?;
        set(
            "evidence_policy",
            Value::str(super::policy_name(spec.evidence_policy)),
        )?;
        set(
            "confidence_threshold",
            Value::Double(spec.runtime.confidence_threshold),
        )?;
        set(
            "verification_threshold",
            Value::Double(spec.runtime.verification_threshold),
        )?;
        set("max_repushes", Value::Int(spec.runtime.max_repushes as i64))?;
        let mut registry = Registry::with_builtins();
        register_task_nodes(&mut registry);
        let path = spec.tree_path.display().to_string();
        let doc = TreeDocument::from_file(&spec.tree_path);
        let mut tree = registry
            .create_tree(&doc, spec.tree_id.as_deref(), blackboard)
            .map_err(|source| MissionError::Tree {
                path: path.clone(),
                source,
            })?;
        let transitions = TransitionLog::shared();
        tree.add_observer(transitions.clone());
        let record = CycleRecord {
            cycle: 0,
            observation,
            command: Command::hold(),
            point_cloud: empty_cloud(),
            skin_wrenches: PerHand::default(),
            transitions: Vec::new(),
            beliefs: Vec::new(),
            grasps_started: Vec::new(),
            map: None,
            phase: MissionPhase::Exploring,
            coverage: PerHand::default(),
            pushes: 0,
        };
        let baseline = SensorBaseline::from_runtime(&spec.runtime);
        Ok(Self {
            spec,
            robot,
            classifier,
            world,
            tree,
            transitions,
            record,
            previous_poses: PerHand::default(),
            start_time_s: None,
            last_time_s: None,
            peaks: Peaks::default(),
            interrupt: None,
            finished: None,
            paths: PerHand::default(),
            path_length_m: PerHand::default(),
            last_position: PerHand::default(),
            baseline,
            corrected: Observation::default(),
        })
    }

    /// One cycle. `Ok(Some(outcome))` once the mission has ended
    /// (`Retrieved`, `NotFound` or `Aborted`: a safety limit, the time
    /// limit, stale or invalid sensor data and interrupts are `Aborted` with
    /// a reason, not errors); `Ok(None)` while running. `Err` only for bugs
    /// and I/O (a robot refusing a command, a node error).
    pub fn step(&mut self) -> Result<Option<MissionOutcome>, MissionError> {
        if let Some((o, _)) = &self.finished {
            return Ok(Some(*o));
        }
        self.record.transitions.clear();
        self.record.beliefs.clear();
        self.record.grasps_started.clear();
        self.record.map = None;
        if let Some(reason) = self.interrupt.take() {
            return self.abort(reason);
        }
        let dt_s = 1.0 / self.spec.runtime.rate_hz;
        let mut obs = std::mem::take(&mut self.record.observation);
        let observed = self.robot.observe_into(&mut obs);
        self.record.observation = obs;
        if let Err(e) = observed {
            return self.abort(format!("sensor data: {e}"));
        }
        let obs = &self.record.observation;
        if let Err(e) = obs.validate(CELLS_PER_HAND) {
            return self.abort(format!("invalid sensor data: {e}"));
        }
        if let Some(t) = self.last_time_s {
            if obs.time_s <= t {
                return self.abort(format!(
                    "stale sensor data: observation time {} s did not advance past {t} s",
                    obs.time_s
                ));
            }
        }
        self.last_time_s = Some(obs.time_s);
        let t0 = *self.start_time_s.get_or_insert(obs.time_s);
        if let Some(reason) = check_limits(obs, &self.spec.limits, obs.time_s - t0, &mut self.peaks)
        {
            let doing = activity(&self.world.lock());
            return self.abort(format!("{reason}, while {doing}"));
        }
        let crowded = too_many_contacts(&self.world.lock());
        if let Some(reason) = crowded {
            return self.abort(reason);
        }
        self.baseline
            .correct(&self.record.observation, dt_s, &mut self.corrected);
        self.perceive()?;
        let status = self.tree.tick_once().map_err(MissionError::Tick)?;
        self.record.transitions = std::mem::take(
            &mut self
                .transitions
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .records,
        );
        let handle = self.world.clone();
        let mut w = handle.lock();
        let command = step_skills(&mut w, dt_s, &self.robot, &mut self.classifier)?;
        self.record.beliefs = std::mem::take(&mut w.beliefs);
        self.record.grasps_started = std::mem::take(&mut w.grasps_started);
        self.record.pushes = w.contacts.iter().map(|c| c.pushes.len() as u32).sum();
        self.record.phase = phase_of(&w);
        let map_due = self
            .record
            .cycle
            .is_multiple_of(self.spec.runtime.map_period_cycles as u64);
        if map_due {
            self.record.coverage = PerHand::new(
                w.search.left.coverage(&w.map).fraction(),
                w.search.right.coverage(&w.map).fraction(),
            );
            self.record.map = Some(w.map.snapshot());
        }
        let verdict = w.outcome.clone();
        drop(w);
        self.robot.command(&command)?;
        self.record.command = command;
        self.robot.step(dt_s)?;
        self.track_paths();
        self.record.cycle += 1;
        if status.is_completed() || verdict.is_some() {
            let (outcome, reason) = verdict.unwrap_or((
                MissionOutcome::Aborted,
                format!("the tree ended {status:?} without an outcome node"),
            ));
            if status == NodeStatus::Running {
                self.tree.halt().map_err(MissionError::Tick)?;
            }
            self.finish(outcome, reason)?;
        }
        Ok(self.finished.as_ref().map(|(o, _)| *o))
    }

    /// Contacts, map and the world's observation use the baseline-corrected
    /// skin and the tared wrist; the record and the point cloud keep the robot's readings.
    fn perceive(&mut self) -> Result<(), MissionError> {
        let obs = &self.corrected;
        let handle = self.world.clone();
        let mut w = handle.lock();
        let table_z = w.table_z_m();
        let band = self.spec.runtime.table_contact_band_m;
        let mut sets = PerHand::new(ContactSet::default(), ContactSet::default());
        let mut frames = Vec::with_capacity(2);
        let half = self.spec.planning.hand.half_extents_m;
        let margin = self.spec.runtime.other_hand_margin_m;
        let mut near = PerHand::new(false, false);
        // A moving hand (sweeping its lanes or working at a contact) is not
        // an object; a parked one is a fixed obstacle, met and marked as
        // any other.
        let moving = PerHand::from_fn(|h| {
            use super::world::ArmSlot;
            let lanes_left = match h {
                Hand::Left => w.search.left.next_pose().is_some(),
                Hand::Right => w.search.right.next_pose().is_some(),
            };
            match &w.arms[h] {
                ArmSlot::Task(_) => true,
                ArmSlot::Sweep { .. } => lanes_left,
                ArmSlot::Idle => false,
            }
        });
        for hand in Hand::BOTH {
            let h = &obs.hands[hand];
            let all = hand_contacts(h, &self.spec.perception, table_z, band)?;
            if !moving[hand.other()] {
                sets[hand] = all;
            } else {
                let n = all.cells.len();
                sets[hand] = without_other_hand(all, &obs.hands[hand.other()], half, margin);
                near[hand] = sets[hand].cells.len() < n;
            }
            frames.push(tactile_frame(
                h,
                &sets[hand],
                self.previous_poses[hand].as_ref(),
            ));
            self.previous_poses[hand] = Some(planner_pose(&h.pose.to_isometry()));
        }
        w.map.integrate(&frames)?;
        w.contact_sets = sets;
        if near.left && near.right {
            near = one_hand_yields(&w, obs);
        }
        w.other_hand_near = near;
        w.observation.clone_from(obs);
        let obs = &self.record.observation;
        let repr = &self.spec.perception.representation;
        self.record.point_cloud = tactile_point_cloud(
            PerHand::new(Some(&obs.hands.left), Some(&obs.hands.right)),
            repr,
        )?;
        self.record.skin_wrenches = PerHand::new(
            skin_wrenches(&obs.hands.left, repr)?,
            skin_wrenches(&obs.hands.right, repr)?,
        );
        Ok(())
    }

    fn track_paths(&mut self) {
        for hand in Hand::BOTH {
            let p = self.record.observation.hands[hand].pose.position_m;
            match self.last_position[hand] {
                Some(q) => {
                    let d = (p - q).norm();
                    self.path_length_m[hand] += d;
                    let last = self.paths[hand].last().copied();
                    if last.is_none_or(|l| {
                        ((l[0] - p.x).powi(2) + (l[1] - p.y).powi(2)).sqrt() >= 0.005
                    }) {
                        self.paths[hand].push([p.x, p.y]);
                    }
                }
                None => self.paths[hand].push([p.x, p.y]),
            }
            self.last_position[hand] = Some(p);
        }
    }

    fn abort(&mut self, reason: String) -> Result<Option<MissionOutcome>, MissionError> {
        self.tree.halt().map_err(MissionError::Tick)?;
        self.finish(MissionOutcome::Aborted, reason)?;
        Ok(Some(MissionOutcome::Aborted))
    }

    /// Ends the mission: every skill dropped, both hands stopped.
    fn finish(&mut self, outcome: MissionOutcome, reason: String) -> Result<(), MissionError> {
        {
            let mut w = self.world.lock();
            w.arms = PerHand::default();
            w.bimanual = None;
            if w.outcome.is_none() {
                w.outcome = Some((outcome, reason.clone()));
            }
            self.record.map = Some(w.map.snapshot());
        }
        let stop = safe_stop();
        self.robot.command(&stop)?;
        self.record.command = stop;
        self.record.phase = MissionPhase::Done;
        self.finished = Some((outcome, reason));
        Ok(())
    }

    /// The last cycle's record.
    pub fn cycle(&self) -> &CycleRecord {
        &self.record
    }

    /// The last cycle's observation after the sensor baselines (skin
    /// offsets, wrist tare): what perception and the classifier read. The
    /// cycle record holds the raw one.
    pub fn corrected_observation(&self) -> &Observation {
        &self.corrected
    }

    /// Interrupt (Ctrl-C): at the next step the tree is halted, both hands
    /// get zero twist (they stop where they are; a grip is held, not
    /// opened, since the hands do not move apart) and the mission ends
    /// `Aborted` with `reason`.
    pub fn interrupt(&mut self, reason: &str) {
        if self.finished.is_none() {
            self.interrupt = Some(reason.to_string());
        }
    }

    /// The report so far (`ground_truth: None`: the caller scores it against
    /// the simulator); `wall_time_s` is given by the caller, the runtime
    /// never reads the wall clock.
    pub fn report(&self, wall_time_s: f64) -> MissionReport {
        super::report_builder::build(self, wall_time_s)
    }

    /// The current voxel map.
    pub fn map_snapshot(&self) -> MapSnapshot {
        self.world.lock().map.snapshot()
    }

    /// The world shared with the task nodes (for inspection; lock it only
    /// between steps).
    pub fn world(&self) -> &MissionHandle {
        &self.world
    }

    /// The robot.
    pub fn robot(&self) -> &R {
        &self.robot
    }

    /// The robot, mutable.
    pub fn robot_mut(&mut self) -> &mut R {
        &mut self.robot
    }

    /// The mission.
    pub fn spec(&self) -> &MissionSpec {
        &self.spec
    }

    /// The time the mission has run, robot clock, s.
    pub fn elapsed_s(&self) -> f64 {
        match (self.start_time_s, self.last_time_s) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// What went wrong on the way (skill failures, searches stopped),
    /// time-stamped.
    pub fn notes(&self) -> Vec<String> {
        self.world.lock().notes.clone()
    }

    /// Why it ended, once it has.
    pub fn end_reason(&self) -> Option<&str> {
        self.finished.as_ref().map(|(_, r)| r.as_str())
    }
}

/// Which hand holds still when each is within the other's skin range: the
/// one whose next waypoint brings it closer to the other hand; the right
/// when both or neither do. Both holding still waited for each other for
/// the rest of a mission (seen in a campaign: 800 s of waypoints skipped
/// one per stall time, each hand, near where the arms' regions meet).
fn one_hand_yields(w: &MissionWorld, obs: &Observation) -> PerHand<bool> {
    let approaches = |hand: Hand| {
        let me = Vector3::from(obs.hands[hand].pose.position_m);
        let other = Vector3::from(obs.hands[hand.other()].pose.position_m);
        let next = match hand {
            Hand::Left => w.search.left.next_pose(),
            Hand::Right => w.search.right.next_pose(),
        };
        next.is_some_and(|n| (n.translation.vector - other).norm() < (me - other).norm())
    };
    let left_yields = approaches(Hand::Left) && !approaches(Hand::Right);
    PerHand::new(left_yields, !left_yields)
}

/// The abort reason once the mission has met more contacts than
/// `runtime.max_contacts`: a search that keeps meeting something it cannot
/// mark would otherwise run to its time limit, slower every cycle.
fn too_many_contacts(w: &MissionWorld) -> Option<String> {
    let limit = w.spec.runtime.max_contacts as usize;
    if w.contacts.len() <= limit {
        return None;
    }
    let last = w.contacts.last()?;
    let at = last
        .recent_mean_m(usize::MAX)
        .map_or_else(String::new, |p| {
            format!(" at [{:.3}, {:.3}, {:.3}] m", p.x, p.y, p.z)
        });
    Some(format!(
        "{} contacts met, over runtime.max_contacts = {limit} (the last by the {} hand{at}): \
         the search keeps meeting something it cannot mark",
        w.contacts.len(),
        last.hand.name()
    ))
}

/// What the hands were doing, for an abort's reason (which skill crossed
/// a limit): "verifying contact 3 with both hands", "left hand pushing
/// contact 2, right hand sweeping".
fn activity(w: &MissionWorld) -> String {
    use super::world::{ArmSlot, BimanualKind};
    if let Some(t) = &w.bimanual {
        return match &t.kind {
            BimanualKind::Squeeze(s) => format!(
                "verifying contact {} with both hands ({})",
                t.contact,
                s.phase_name()
            ),
            BimanualKind::GraspLift(_) => {
                format!("grasping and lifting contact {} with both hands", t.contact)
            }
        };
    }
    Hand::BOTH
        .iter()
        .map(|h| {
            let doing = match &w.arms[*h] {
                ArmSlot::Idle => "idle".to_string(),
                ArmSlot::Sweep { .. } => "sweeping".to_string(),
                ArmSlot::Task(t) => match t.kind {
                    super::world::ArmTaskKind::Push(_) => format!("pushing contact {}", t.contact),
                    super::world::ArmTaskKind::Reposition { .. } => {
                        format!("going round contact {}", t.contact)
                    }
                    super::world::ArmTaskKind::Clear { .. } => {
                        format!("clearing the way at contact {}", t.contact)
                    }
                },
            };
            format!("{} hand {doing}", h.name())
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn phase_of(w: &MissionWorld) -> MissionPhase {
    use super::world::{ArmSlot, BimanualKind};
    match &w.bimanual {
        Some(t) => match t.kind {
            BimanualKind::Squeeze(_) => MissionPhase::Verifying,
            BimanualKind::GraspLift(_) => MissionPhase::Lifting,
        },
        None if Hand::BOTH
            .iter()
            .any(|h| matches!(w.arms[*h], ArmSlot::Task(_))) =>
        {
            MissionPhase::Classifying
        }
        None => MissionPhase::Exploring,
    }
}
