//! The executor: several trees (tasks) ticked from one loop at a fixed
//! period, against one explicit clock.

use std::time::Duration;

use super::clock::{Clock, WakeUp};
use super::status::NodeStatus;
use super::tree::Tree;
use crate::error::Error;

/// One task: a named tree and how it ended.
pub struct Task {
    /// The task's name.
    pub name: String,
    /// Its tree.
    pub tree: Tree,
    /// Its last status; `Success` or `Failure` once it finished.
    pub status: NodeStatus,
    /// Executor ticks it took to finish.
    pub ticks: u64,
}

impl Task {
    /// Whether the task has finished.
    pub fn is_done(&self) -> bool {
        self.status.is_completed()
    }
}

/// Ticks every unfinished task once per period. A wake-up from any node
/// (or another thread, through [`Executor::wake_up`]) ticks again at once.
pub struct Executor {
    tasks: Vec<Task>,
    clock: Box<dyn Clock>,
    period: Duration,
    wake_up: WakeUp,
    next_deadline: Duration,
    ticks: u64,
}

impl Executor {
    /// An executor ticking every `period` of `clock` time.
    pub fn new(clock: Box<dyn Clock>, period: Duration) -> Self {
        let next_deadline = clock.now();
        Self {
            tasks: Vec::new(),
            clock,
            period,
            wake_up: WakeUp::new(),
            next_deadline,
            ticks: 0,
        }
    }

    /// Adds a task; it is ticked from the next step on.
    pub fn add(&mut self, name: &str, mut tree: Tree) -> usize {
        tree.set_wake_up(self.wake_up.clone());
        self.tasks.push(Task {
            name: name.to_string(),
            tree,
            status: NodeStatus::Idle,
            ticks: 0,
        });
        self.tasks.len() - 1
    }

    /// The tasks.
    pub fn tasks(&self) -> &[Task] {
        &self.tasks
    }

    /// A task's tree, to read its blackboard or add observers.
    pub fn tree_mut(&mut self, index: usize) -> &mut Tree {
        &mut self.tasks[index].tree
    }

    /// The signal that makes the executor tick again at once.
    pub fn wake_up(&self) -> WakeUp {
        self.wake_up.clone()
    }

    /// Steps taken so far.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The clock's time.
    pub fn now(&self) -> Duration {
        self.clock.now()
    }

    /// Whether every task has finished.
    pub fn all_done(&self) -> bool {
        self.tasks.iter().all(Task::is_done)
    }

    /// Ticks every unfinished task once, at the clock's current time.
    pub fn step(&mut self) -> Result<(), Error> {
        let now = self.clock.now();
        self.ticks += 1;
        for task in self.tasks.iter_mut().filter(|t| !t.is_done()) {
            task.tree.set_time(now);
            task.status = task.tree.tick_once()?;
            task.ticks += 1;
        }
        Ok(())
    }

    /// Waits for the next period (or a wake-up).
    pub fn wait(&mut self) {
        let now = self.clock.now();
        while self.next_deadline <= now {
            self.next_deadline += self.period;
        }
        let deadline = self.next_deadline;
        self.clock.sleep_until(deadline, &self.wake_up);
    }

    /// Steps until every task has finished or `max_ticks` steps were taken.
    pub fn run(&mut self, max_ticks: Option<u64>) -> Result<(), Error> {
        loop {
            self.step()?;
            if self.all_done() || max_ticks.is_some_and(|m| self.ticks >= m) {
                return Ok(());
            }
            self.wait();
        }
    }

    /// Halts every unfinished task.
    pub fn halt_all(&mut self) -> Result<(), Error> {
        for task in self.tasks.iter_mut().filter(|t| !t.is_done()) {
            task.tree.halt()?;
        }
        Ok(())
    }
}
