//! The state the runtime and the task nodes share: the latest observation
//! and percepts, the voxel map and the searches, what each arm (or both)
//! is doing, the contacts and the mission's verdict. The runtime owns it
//! behind a [`MissionHandle`]; task nodes lock it only inside their ticks,
//! start or stop skills in it and read how they stand.

use std::sync::{Arc, Mutex, MutexGuard};

use handsight_perception::ContactSet;
use handsight_planning::{Arm, BimanualSearch, VoxelMap};
use handsight_robot::{Hand, Observation, PerHand};
use nalgebra::{Point3, Vector3};

use super::{
    BeliefEvent, ContactState, DragWatch, GraspStart, MissionOutcome, MissionSpec, RidingWatch,
};
use crate::skills::{GraspLiftHold, PathFollower, PushSkill, VerificationSqueeze};

/// What one arm's task is.
#[derive(Debug)]
pub enum ArmTaskKind {
    /// Pushing (and recording).
    Push(Box<PushSkill>),
    /// Going round the object to the next push's start, then pushing along
    /// `direction`.
    Reposition {
        /// The way round.
        path: PathFollower,
        /// The push that follows (world, unit).
        direction: Vector3<f64>,
        /// Time spent so far, s.
        elapsed_s: f64,
        /// Time allowed, s.
        timeout_s: f64,
        /// How far the push goes, m, when not the classification push's
        /// `control.push.push_distance_m` (a singulating push's
        /// `planning.push.singulation_push_m`).
        push_distance_m: Option<f64>,
    },
    /// Moving out of the other hand's way along `path` (e.g. up to transit
    /// height while it singulates), then holding there; the outcome is
    /// `Ok` once there.
    Clear {
        /// The way.
        path: PathFollower,
        /// Time spent so far, s.
        elapsed_s: f64,
        /// Time allowed, s.
        timeout_s: f64,
    },
}

/// A single-arm task at a contact, with its outcome once finished: `Ok`
/// once the push is classified, `Err` with the reason when it failed.
#[derive(Debug)]
pub struct ArmTask {
    /// The contact.
    pub contact: u32,
    /// The skill.
    pub kind: ArmTaskKind,
    /// Set by the runtime when the task is over.
    pub outcome: Option<Result<(), String>>,
}

/// What one arm is doing.
#[derive(Debug, Default)]
pub enum ArmSlot {
    /// Nothing: the hand holds still (zero twist).
    #[default]
    Idle,
    /// Sweeping its search lanes until it meets an object; `lift_first`
    /// is a move up out of a marked region's margin to where the lanes'
    /// re-plan starts.
    Sweep {
        /// Followed before the lanes, when set.
        lift_first: Option<PathFollower>,
    },
    /// Working at a contact.
    Task(ArmTask),
}

/// What both hands do together.
#[derive(Debug)]
pub enum BimanualKind {
    /// The verification squeeze.
    Squeeze(Box<VerificationSqueeze>),
    /// Grasp, lift and hold.
    GraspLift(Box<GraspLiftHold>),
}

/// A two-hand task at a contact, with its outcome once finished.
#[derive(Debug)]
pub struct BimanualTask {
    /// The contact.
    pub contact: u32,
    /// The skill.
    pub kind: BimanualKind,
    /// Set by the runtime when the task is over (the squeeze: once
    /// classified).
    pub outcome: Option<Result<(), String>>,
    /// How often this verification's grasp was re-planned around what a
    /// hand touched on its way (`runtime.max_grasp_replans`).
    pub replans: u32,
}

/// Everything the runtime and the task nodes share.
#[derive(Debug)]
pub struct MissionWorld {
    /// The mission.
    pub spec: MissionSpec,
    /// The observation of this cycle.
    pub observation: Observation,
    /// Each hand's contacts this cycle, table contacts left out.
    pub contact_sets: PerHand<ContactSet>,
    /// The tactile voxel map.
    pub map: VoxelMap,
    /// Both arms' searches.
    pub search: BimanualSearch,
    /// What each arm does (ignored while `bimanual` is set).
    pub arms: PerHand<ArmSlot>,
    /// A two-hand task, which commands both hands.
    pub bimanual: Option<BimanualTask>,
    /// A sweep that met an object leaves the new contact here.
    pub encounters: PerHand<Option<u32>>,
    /// Each sweeping hand's closest approach to its current waypoint, m,
    /// and how long it has not got closer, s.
    pub sweep_progress: PerHand<(f64, f64)>,
    /// How long each sweeping hand has felt fresh contact without a pause, s.
    pub fresh_contact_s: PerHand<f64>,
    /// How long each sweeping hand has seen an unmarked surface near
    /// (`runtime.near_proximity_raw`) without a pause, s.
    pub near_surface_s: PerHand<f64>,
    /// Each sweeping hand's watch for a surface riding ahead of it.
    pub riding: PerHand<RidingWatch>,
    /// Each sweeping hand's watch for drag no cell sees.
    pub drag: PerHand<DragWatch>,
    /// Each hand's wrist force (world frame) while sweeping without skin
    /// contact, low-passed with `runtime.skin_baseline_tau_s`: its weight
    /// and the sensor's bias, against which a blocked hand shows.
    pub wrist_free_n: PerHand<Option<Vector3<f64>>>,
    /// Whether each sweeping hand is blocked now (for the note's edge).
    pub blocked: PerHand<bool>,
    /// Each sweeping hand's back-off from a block under way: the unit
    /// direction (world) and the distance still to go, m.
    pub backing_off: PerHand<Option<(Vector3<f64>, f64)>>,
    /// When each hand's last block was noted, s.
    pub block_noted_s: PerHand<f64>,
    /// When each sweeping hand last re-planned over a marked object it
    /// pressed (observation time, s).
    pub last_pass_over_s: PerHand<f64>,
    /// Where each hand last pressed a marked object (a re-plan's cause).
    pub last_press_m: PerHand<Option<Point3<f64>>>,
    /// Whether each hand's skin felt the other hand this cycle (those
    /// points are left out of its contacts).
    pub other_hand_near: PerHand<bool>,
    /// Every contact, in the order met.
    pub contacts: Vec<ContactState>,
    /// The mission's verdict, once a node or the runtime gave it.
    pub outcome: Option<(MissionOutcome, String)>,
    /// Classifications finished this cycle.
    pub beliefs: Vec<BeliefEvent>,
    /// Verification grasps planned this cycle.
    pub grasps_started: Vec<GraspStart>,
    /// Allocated grip force per hand, N.
    pub grip_force_n: PerHand<f64>,
    /// The contact taken for the target, once verification began.
    pub identified: Option<u32>,
    /// Height the object was lifted to, m, and how long it was held, s.
    pub lift: (f64, f64),
    /// The weight the last finished hold carried, N.
    pub carried_load_n: Option<f64>,
    /// What went wrong on the way (skill failures, re-plans that found no
    /// way on), time-stamped, for the report.
    pub notes: Vec<String>,
}

/// A shared handle to the [`MissionWorld`], as the task nodes hold it.
#[derive(Clone, Debug)]
pub struct MissionHandle(pub Arc<Mutex<MissionWorld>>);

/// The blackboard key under which the runtime leaves the handle for the
/// task nodes to find when they are built.
pub const MISSION_HANDLE_KEY: &str = "__mission";

impl MissionHandle {
    /// Locks the world (a poisoned lock is taken over: the world holds no
    /// invariant a panicking node could have broken half-way).
    pub fn lock(&self) -> MutexGuard<'_, MissionWorld> {
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The planner's arm for a hand.
pub fn arm_of(hand: Hand) -> Arm {
    match hand {
        Hand::Left => Arm::Left,
        Hand::Right => Arm::Right,
    }
}

/// The hand of a planner's arm.
pub fn hand_of(arm: Arm) -> Hand {
    match arm {
        Arm::Left => Hand::Left,
        Arm::Right => Hand::Right,
    }
}

impl MissionWorld {
    /// A contact by id.
    pub fn contact(&self, id: u32) -> Option<&ContactState> {
        // Ids are handed out as indices; the search is the fallback.
        match self.contacts.get(id as usize) {
            Some(c) if c.id == id => Some(c),
            _ => self.contacts.iter().find(|c| c.id == id),
        }
    }

    /// A contact by id, mutable.
    pub fn contact_mut(&mut self, id: u32) -> Option<&mut ContactState> {
        if self.contacts.get(id as usize).is_some_and(|c| c.id == id) {
            return self.contacts.get_mut(id as usize);
        }
        self.contacts.iter_mut().find(|c| c.id == id)
    }

    /// The hand's position now, as a point.
    pub fn hand_point(&self, hand: Hand) -> Point3<f64> {
        Point3::from(self.observation.hands[hand].pose.position_m)
    }

    /// Adds a time-stamped note, unless it repeats the last one word for
    /// word at the same time (a node the tree retries at once, such as a
    /// re-push with no free side, would write it once per attempt).
    pub fn note(&mut self, text: impl std::fmt::Display) {
        let t = self.observation.time_s;
        let note = format!("[{t:.2} s] {text}");
        if self.notes.last() != Some(&note) {
            self.notes.push(note);
        }
    }

    /// The table height (the map's floor), m.
    pub fn table_z_m(&self) -> f64 {
        self.map.grid().origin_m().z
    }
}
