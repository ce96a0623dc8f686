//! Observation of a running tree: every status transition of every node is
//! reported to the tree's observers.

use std::io::Write;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use super::status::NodeStatus;

/// One status change of one node.
#[derive(Clone, Copy, Debug)]
pub struct Transition<'a> {
    /// The tree's clock when it happened.
    pub time: Duration,
    /// The node's unique id within its tree (BT.CPP's `UID()`).
    pub uid: u16,
    /// The node's full path, from the main tree through subtrees.
    pub path: &'a str,
    /// The node's registration ID (`Sequence`, `Sleep`, a task node...).
    pub id: &'a str,
    /// The status before.
    pub previous: NodeStatus,
    /// The status after.
    pub new: NodeStatus,
}

/// An owned copy of a [`Transition`], for logs and recordings.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TransitionRecord {
    /// The tree's clock when it happened, in nanoseconds.
    pub time_ns: u64,
    /// The node's unique id.
    pub uid: u16,
    /// The node's full path.
    pub path: String,
    /// The node's registration ID.
    pub id: String,
    /// The status before.
    pub previous: NodeStatus,
    /// The status after.
    pub new: NodeStatus,
}

impl From<&Transition<'_>> for TransitionRecord {
    fn from(t: &Transition<'_>) -> Self {
        Self {
            time_ns: t.time.as_nanos().min(u64::MAX as u128) as u64,
            uid: t.uid,
            path: t.path.to_string(),
            id: t.id.to_string(),
            previous: t.previous,
            new: t.new,
        }
    }
}

/// Receives every transition of a tree, in order.
pub trait Observer: Send {
    /// Called once per status change. Must not block.
    fn on_transition(&mut self, transition: &Transition<'_>);
}

/// Shares an observer between the tree and the code that reads it.
impl<T: Observer> Observer for Arc<Mutex<T>> {
    fn on_transition(&mut self, transition: &Transition<'_>) {
        self.lock()
            .unwrap_or_else(|e| e.into_inner())
            .on_transition(transition);
    }
}

/// Keeps every transition in memory.
#[derive(Debug, Default)]
pub struct TransitionLog {
    /// The transitions so far, oldest first.
    pub records: Vec<TransitionRecord>,
}

impl TransitionLog {
    /// A log behind a shared handle: give one clone to the tree, keep the other.
    pub fn shared() -> Arc<Mutex<TransitionLog>> {
        Arc::new(Mutex::new(TransitionLog::default()))
    }
}

impl Observer for TransitionLog {
    fn on_transition(&mut self, t: &Transition<'_>) {
        self.records.push(t.into());
    }
}

/// Prints transitions as readable lines, like BT.CPP's `StdCoutLogger`:
/// `[  0.120 s] Sequence/approach          IDLE -> RUNNING`.
pub struct ConsolePrinter<W: Write + Send> {
    out: W,
}

impl<W: Write + Send> ConsolePrinter<W> {
    /// Prints to `out` (e.g. `std::io::stdout()` or `std::io::stderr()`).
    pub fn new(out: W) -> Self {
        Self { out }
    }
}

impl<W: Write + Send> Observer for ConsolePrinter<W> {
    fn on_transition(&mut self, t: &Transition<'_>) {
        // A console that went away must not stop the robot.
        let _ = writeln!(
            self.out,
            "[{:>9.3} s] {:<40} {:>7} -> {}",
            t.time.as_secs_f64(),
            t.path,
            t.previous.as_str(),
            t.new.as_str()
        );
    }
}
