//! A loaded tree: its nodes, its root blackboard, its observers, and the
//! BT.CPP tick protocol (`tickOnce`, `tickExactlyOnce`, `haltTree`).

use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use super::blackboard::Blackboard;
use super::clock::{Clock, WakeUp};
use super::node::{Node, TickEnv};
use super::observer::Observer;
use super::registry::Registry;
use super::status::NodeStatus;
use super::xml::{check_models, Builder, Diagnostic, TreeDocument};
use crate::error::Error;

/// How many immediate re-ticks one `tick_once` may do on wake-up requests.
/// BT.CPP has no limit and hangs on a synchronous `RetryUntilSuccessful
/// num_attempts="-1"` over a child that always fails; past this many the
/// tick returns RUNNING and the next period goes on.
pub const MAX_WAKE_UP_RETICKS: usize = 100_000;

/// A tree ready to tick.
pub struct Tree {
    root: Node,
    env: TickEnv,
    blackboard: Blackboard,
    id: String,
    node_count: usize,
}

impl Tree {
    /// Ticks the root; while it stays RUNNING and a node asked for a
    /// wake-up, ticks it again at once (BT.CPP's `tickOnce`). A finished
    /// root is reset to IDLE, so the next call starts the tree again.
    pub fn tick_once(&mut self) -> Result<NodeStatus, Error> {
        self.tick_root(true)
    }

    /// Ticks the root exactly once, ignoring wake-ups (BT.CPP's `tickExactlyOnce`).
    pub fn tick_exactly_once(&mut self) -> Result<NodeStatus, Error> {
        self.tick_root(false)
    }

    fn tick_root(&mut self, follow_wake_ups: bool) -> Result<NodeStatus, Error> {
        let mut status = self.root.execute_tick(&mut self.env).map_err(|e| *e)?;
        let mut reticks = 0;
        while follow_wake_ups
            && status == NodeStatus::Running
            && reticks < MAX_WAKE_UP_RETICKS
            && self.env.wake_up.take()
        {
            status = self.root.execute_tick(&mut self.env).map_err(|e| *e)?;
            reticks += 1;
        }
        if status.is_completed() {
            self.root.reset_status(&mut self.env);
        }
        Ok(status)
    }

    /// Ticks at a fixed period of `clock` time until the root finishes or
    /// `max_ticks` periods have passed. Returns the last status and the
    /// number of periods ticked.
    pub fn tick_while_running(
        &mut self,
        clock: &mut dyn Clock,
        period: Duration,
        max_ticks: Option<u64>,
    ) -> Result<(NodeStatus, u64), Error> {
        let mut ticks = 0;
        let mut next = clock.now();
        loop {
            self.set_time(clock.now());
            let status = self.tick_once()?;
            ticks += 1;
            if status != NodeStatus::Running || max_ticks.is_some_and(|m| ticks >= m) {
                return Ok((status, ticks));
            }
            let now = clock.now();
            while next <= now {
                next += period;
            }
            let wake_up = self.env.wake_up.clone();
            clock.sleep_until(next, &wake_up);
        }
    }

    /// Halts every running node (their `on_halted` and `_onHalted` run) and
    /// resets every node to IDLE (BT.CPP's `haltTree`).
    pub fn halt(&mut self) -> Result<(), Error> {
        self.root.halt_node(&mut self.env).map_err(|e| *e)?;
        reset_all(&mut self.root, &mut self.env);
        Ok(())
    }

    /// Sets the time the next ticks see (the executor does this from its clock).
    pub fn set_time(&mut self, now: Duration) {
        self.env.now = now;
    }

    /// The time the tree last saw.
    pub fn time(&self) -> Duration {
        self.env.now
    }

    /// The root node's status.
    pub fn status(&self) -> NodeStatus {
        self.root.status()
    }

    /// The root node.
    pub fn root(&self) -> &Node {
        &self.root
    }

    /// The ID of the `<BehaviorTree>` this tree was built from.
    pub fn id(&self) -> &str {
        &self.id
    }

    /// How many node ticks (visits) the tree has executed since it was built.
    pub fn node_ticks(&self) -> u64 {
        self.env.node_ticks
    }

    /// The number of nodes.
    pub fn node_count(&self) -> usize {
        self.node_count
    }

    /// The root blackboard scope.
    pub fn blackboard(&self) -> &Blackboard {
        &self.blackboard
    }

    /// Adds an observer of every status transition.
    pub fn add_observer(&mut self, observer: impl Observer + 'static) {
        self.env.observers.push(Box::new(observer));
    }

    /// The wake-up signal the tree's nodes raise.
    pub fn wake_up(&self) -> WakeUp {
        self.env.wake_up.clone()
    }

    /// Replaces the wake-up signal (an executor shares one among its trees).
    pub fn set_wake_up(&mut self, wake_up: WakeUp) {
        self.env.wake_up = wake_up;
    }

    /// The tree drawn as text.
    pub fn render(&self, options: super::render::RenderOptions) -> String {
        super::render::render(&self.root, options)
    }
}

impl std::fmt::Debug for Tree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Tree")
            .field("id", &self.id)
            .field("nodes", &self.node_count)
            .field("status", &self.status())
            .finish()
    }
}

fn reset_all(node: &mut Node, env: &mut TickEnv) {
    node.reset_status(env);
    for child in node.children.iter_mut() {
        reset_all(child, env);
    }
}

impl Registry {
    /// Reads a tree file (with its includes) and builds the tree `tree_id`,
    /// or the file's `main_tree_to_execute`, or its only tree.
    pub fn create_tree_from_file(&self, path: &Path, tree_id: Option<&str>) -> Result<Tree, Error> {
        let doc = TreeDocument::from_file(path);
        self.create_tree(&doc, tree_id, Blackboard::new_root())
    }

    /// Builds a tree from XML text (includes resolve relative to the working directory).
    pub fn create_tree_from_text(&self, xml: &str, tree_id: Option<&str>) -> Result<Tree, Error> {
        let doc = TreeDocument::from_str(xml, "<string>", Path::new("."));
        self.create_tree(&doc, tree_id, Blackboard::new_root())
    }

    /// Builds the tree `tree_id` of a document on the root scope `blackboard`.
    pub fn create_tree(
        &self,
        doc: &TreeDocument,
        tree_id: Option<&str>,
        blackboard: Blackboard,
    ) -> Result<Tree, Error> {
        if !doc.diagnostics().is_empty() {
            return Err(Error::Load {
                diagnostics: doc.diagnostics().to_vec(),
            });
        }
        let models = check_models(doc, self);
        if !models.is_empty() {
            return Err(Error::Load {
                diagnostics: models,
            });
        }
        let id = select_tree(doc, tree_id)?;
        let mut builder = Builder::new(doc, self);
        let root = builder.build_main(&id, &blackboard);
        let mut diagnostics = builder.diagnostics;
        diagnostics.sort();
        diagnostics.dedup();
        match root {
            Some(root) if diagnostics.is_empty() => {
                let mut node_count = 0;
                root.visit(0, &mut |_, _| node_count += 1);
                Ok(Tree {
                    root,
                    env: TickEnv {
                        now: Duration::ZERO,
                        observers: Vec::new(),
                        wake_up: WakeUp::new(),
                        enums: Arc::clone(&self.enums),
                        node_ticks: 0,
                    },
                    blackboard,
                    id,
                    node_count,
                })
            }
            _ => Err(Error::Load { diagnostics }),
        }
    }

    /// Every problem in a document: reading errors, the `TreeNodesModel`,
    /// and each `<BehaviorTree>` built on its own. Empty when it is sound.
    pub fn check(&self, doc: &TreeDocument) -> Vec<Diagnostic> {
        let mut all = doc.diagnostics().to_vec();
        all.extend(check_models(doc, self));
        for id in doc.tree_ids() {
            let mut builder = Builder::new(doc, self);
            builder.build_main(id, &Blackboard::new_root());
            all.extend(builder.diagnostics);
        }
        if let Some(main) = doc.main_tree() {
            if doc.tree(main).is_none() && doc.diagnostics().is_empty() {
                all.push(missing_main(doc, main));
            }
        }
        all.sort();
        all.dedup();
        all
    }
}

fn missing_main(doc: &TreeDocument, main: &str) -> Diagnostic {
    let ids: Vec<&str> = doc.tree_ids().collect();
    let mut d = doc.diag_at(
        0,
        0,
        None,
        format!(
            "main_tree_to_execute=\"{main}\" names no <BehaviorTree>; the trees are {}",
            super::xml::suggest::close_matches(main, ids.iter().copied())
                .first()
                .map(|m| format!("'{m}' (closest) among {}", ids.join(", ")))
                .unwrap_or_else(|| ids.join(", "))
        ),
    );
    d.node = None;
    d
}

fn select_tree(doc: &TreeDocument, requested: Option<&str>) -> Result<String, Error> {
    let ids: Vec<&str> = doc.tree_ids().collect();
    let fail = |message: String| Error::Load {
        diagnostics: vec![doc.diag_at(0, 0, None, message)],
    };
    let wanted = match requested.or(doc.main_tree()) {
        Some(id) => id,
        None => match ids.as_slice() {
            [only] => only,
            [] => return Err(fail("the file has no <BehaviorTree>".to_string())),
            _ => {
                return Err(fail(format!(
                    "the file has several trees ({}) and no main_tree_to_execute; choose one with --tree",
                    ids.join(", ")
                )))
            }
        },
    };
    if doc.tree(wanted).is_none() {
        if requested.is_none() {
            return Err(Error::Load {
                diagnostics: vec![missing_main(doc, wanted)],
            });
        }
        return Err(fail(format!(
            "there is no tree '{wanted}'; the trees are {}",
            ids.join(", ")
        )));
    }
    Ok(wanted.to_string())
}
