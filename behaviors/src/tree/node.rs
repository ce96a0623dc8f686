//! A node of a running tree: the BT.CPP `executeTick` / `haltNode` protocol
//! (pre-conditions, tick, post-conditions, status changes reported to
//! observers), and the context a node's own logic ([`Behavior`]) sees.

use std::sync::Arc;
use std::time::Duration;

use super::blackboard::{Blackboard, Entry};
use super::clock::WakeUp;
use super::node_error::{Fault, NodeErrorRepr};
use super::observer::{Observer, Transition};
use super::script::Script;
use super::status::NodeStatus;
use super::tick_ctx::BlackboardEnv;
use super::value::Value;
use crate::error::Error;

pub use super::node_error::NodeError;
pub use super::tick_ctx::TickCtx;

/// The family a node type belongs to (BT.CPP's `NodeType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// A leaf that does something.
    Action,
    /// A leaf that checks something and never returns `Running`.
    Condition,
    /// A node with one or more children that routes ticks between them.
    Control,
    /// A node with exactly one child that changes its result.
    Decorator,
    /// A reference to another `<BehaviorTree>`, with its own blackboard scope.
    SubTree,
}

impl NodeKind {
    /// The element name BT.CPP and Groot2 use: `Action`, `Condition`, ...
    pub fn as_str(self) -> &'static str {
        match self {
            NodeKind::Action => "Action",
            NodeKind::Condition => "Condition",
            NodeKind::Control => "Control",
            NodeKind::Decorator => "Decorator",
            NodeKind::SubTree => "SubTree",
        }
    }

    /// Parses an element name of a `TreeNodesModel`.
    pub fn from_tag(tag: &str) -> Option<Self> {
        match tag {
            "Action" => Some(NodeKind::Action),
            "Condition" => Some(NodeKind::Condition),
            "Control" => Some(NodeKind::Control),
            "Decorator" => Some(NodeKind::Decorator),
            "SubTree" => Some(NodeKind::SubTree),
            _ => None,
        }
    }
}

/// What a node type does when it is ticked or halted.
///
/// Task code usually implements [`SyncAction`](super::leaves::SyncAction),
/// [`ConditionCheck`](super::leaves::ConditionCheck) or
/// [`StatefulAction`](super::leaves::StatefulAction) instead; this is the
/// general form that control nodes and decorators implement.
pub trait Behavior: Send {
    /// One tick. Returns the node's new status; never `Idle`.
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError>;

    /// The node's own clean-up when halted (clear counters, stop a skill).
    /// Children are halted and reset by the engine right after this.
    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {}
}

/// A parameter read from a port: fixed at load when the XML gave a literal,
/// read at every tick when it names a blackboard entry.
#[derive(Clone, Debug)]
pub enum Param<T> {
    /// The literal from the XML, converted once.
    Const(T),
    /// Read from the port at each tick.
    FromPort,
}

/// How a port is bound in one node instance.
#[derive(Clone, Debug)]
pub(crate) enum Binding {
    /// A literal, converted to the port's type when the tree loaded.
    Literal(Value),
    /// A blackboard entry.
    Entry { key: Arc<str>, entry: Arc<Entry> },
    /// An optional port the XML left out.
    Unset,
}

/// One port of one node instance.
#[derive(Clone, Debug)]
pub(crate) struct PortBinding {
    pub name: Arc<str>,
    pub binding: Binding,
    /// The XML text (or default) the binding came from.
    pub raw: Arc<str>,
}

/// The scripts attached to a node through its `_xxx` attributes.
#[derive(Debug, Default)]
pub(crate) struct Conditions {
    pub failure_if: Option<Script>,
    pub success_if: Option<Script>,
    pub skip_if: Option<Script>,
    pub while_true: Option<Script>,
    pub on_success: Option<Script>,
    pub on_failure: Option<Script>,
    pub on_halted: Option<Script>,
    pub post: Option<Script>,
}

/// The parts of a node the engine manages.
pub(crate) struct NodeCore {
    pub status: NodeStatus,
    pub uid: u16,
    pub name: Arc<str>,
    pub id: Arc<str>,
    pub path: Arc<str>,
    pub kind: NodeKind,
    pub ports: Vec<PortBinding>,
    pub blackboard: Blackboard,
    pub conditions: Option<Box<Conditions>>,
}

/// What every node of a tree shares while ticking: the time, the observers,
/// the wake-up signal and the enum names.
pub(crate) struct TickEnv {
    pub now: Duration,
    pub observers: Vec<Box<dyn Observer>>,
    pub wake_up: WakeUp,
    pub enums: Arc<std::collections::HashMap<String, i64>>,
    /// Nodes ticked so far (for profiling: ns per visited node).
    pub node_ticks: u64,
}

impl NodeCore {
    pub(crate) fn set_status(&mut self, new: NodeStatus, env: &mut TickEnv) {
        let previous = self.status;
        if previous == new {
            return;
        }
        self.status = new;
        if env.observers.is_empty() {
            return;
        }
        let t = Transition {
            time: env.now,
            uid: self.uid,
            path: &self.path,
            id: &self.id,
            previous,
            new,
        };
        for o in env.observers.iter_mut() {
            o.on_transition(&t);
        }
    }

    pub(crate) fn runtime_error(&self, message: impl Into<String>) -> Fault {
        Box::new(Error::Runtime {
            path: self.path.to_string(),
            id: self.id.to_string(),
            message: message.into(),
        })
    }

    pub(crate) fn port(&self, name: &str) -> Option<&PortBinding> {
        self.ports.iter().find(|p| &*p.name == name)
    }

    pub(crate) fn run_script(&self, script: &Script, env: &TickEnv) -> Result<Value, Fault> {
        let mut senv = BlackboardEnv {
            blackboard: &self.blackboard,
            enums: &env.enums,
        };
        script.eval(&mut senv).map_err(|e| {
            self.runtime_error(format!("script \"{}\": {}", script.source(), e.message))
        })
    }

    pub(crate) fn script_is_true(&self, script: &Script, env: &TickEnv) -> Result<bool, Fault> {
        let v = self.run_script(script, env)?;
        v.to_bool().map_err(|why| {
            self.runtime_error(format!(
                "condition \"{}\" did not give a boolean: {why}",
                script.source()
            ))
        })
    }
}

/// A node of a running tree.
pub struct Node {
    pub(crate) core: NodeCore,
    pub(crate) behavior: Box<dyn Behavior>,
    pub(crate) children: Vec<Node>,
}

impl Node {
    /// BT.CPP's `executeTick`: pre-conditions, the node's tick, the
    /// post-conditions, and the status change.
    pub(crate) fn execute_tick(&mut self, env: &mut TickEnv) -> Result<NodeStatus, Fault> {
        env.node_ticks += 1;
        let pre = if self.core.conditions.is_some() {
            self.check_pre_conditions(env)?
        } else {
            None
        };
        let new = match pre {
            Some(status) => status,
            None => {
                let mut ctx = TickCtx {
                    env,
                    core: &mut self.core,
                    children: &mut self.children,
                };
                let status = match self.behavior.tick(&mut ctx) {
                    Ok(s) => s,
                    Err(NodeError(NodeErrorRepr::Message(m))) => {
                        return Err(self.core.runtime_error(m))
                    }
                    Err(NodeError(NodeErrorRepr::Descendant(e))) => return Err(e),
                };
                if status == NodeStatus::Idle {
                    return Err(self.core.runtime_error("a node must never return IDLE"));
                }
                if status == NodeStatus::Running && self.core.kind == NodeKind::Condition {
                    return Err(self
                        .core
                        .runtime_error("a condition must never return RUNNING"));
                }
                status
            }
        };
        if new.is_completed() && self.core.conditions.is_some() {
            self.check_post_conditions(new, env)?;
        }
        // BT.CPP: a skipped node keeps its status (Idle) but reports SKIPPED.
        if new != NodeStatus::Skipped {
            self.core.set_status(new, env);
        }
        Ok(new)
    }

    fn check_pre_conditions(&mut self, env: &mut TickEnv) -> Result<Option<NodeStatus>, Fault> {
        let Some(c) = self.core.conditions.as_deref() else {
            return Ok(None);
        };
        let status = self.core.status;
        if status == NodeStatus::Idle || status == NodeStatus::Skipped {
            // The order BT.CPP checks them in: _failureIf, _successIf, _skipIf, _while.
            let checks = [
                (&c.failure_if, NodeStatus::Failure),
                (&c.success_if, NodeStatus::Success),
                (&c.skip_if, NodeStatus::Skipped),
            ];
            for (script, outcome) in checks {
                if let Some(s) = script {
                    if self.core.script_is_true(s, env)? {
                        return Ok(Some(outcome));
                    }
                }
            }
            if let Some(s) = &c.while_true {
                if !self.core.script_is_true(s, env)? {
                    return Ok(Some(NodeStatus::Skipped));
                }
            }
        } else if status == NodeStatus::Running {
            if let Some(s) = &c.while_true {
                if !self.core.script_is_true(s, env)? {
                    self.halt_node(env)?;
                    return Ok(Some(NodeStatus::Skipped));
                }
            }
        }
        Ok(None)
    }

    fn check_post_conditions(
        &mut self,
        status: NodeStatus,
        env: &mut TickEnv,
    ) -> Result<(), Fault> {
        let Some(c) = self.core.conditions.as_deref() else {
            return Ok(());
        };
        let on_status = match status {
            NodeStatus::Success => &c.on_success,
            NodeStatus::Failure => &c.on_failure,
            _ => &None,
        };
        if let Some(s) = on_status {
            self.core.run_script(s, env)?;
        }
        if let Some(s) = &c.post {
            self.core.run_script(s, env)?;
        }
        Ok(())
    }

    /// BT.CPP's `haltNode`: the node's own clean-up, its children halted and
    /// reset, its status back to `Idle`, then its `_onHalted` script.
    pub(crate) fn halt_node(&mut self, env: &mut TickEnv) -> Result<(), Fault> {
        {
            let mut ctx = TickCtx {
                env,
                core: &mut self.core,
                children: &mut self.children,
            };
            self.behavior.halt(&mut ctx);
        }
        for child in self.children.iter_mut() {
            child.halt_and_reset(env)?;
        }
        self.core.set_status(NodeStatus::Idle, env);
        if let Some(s) = self
            .core
            .conditions
            .as_deref()
            .and_then(|c| c.on_halted.as_ref())
        {
            self.core.run_script(s, env)?;
        }
        Ok(())
    }

    /// BT.CPP's `haltChild`: halt if running, then reset to `Idle`.
    pub(crate) fn halt_and_reset(&mut self, env: &mut TickEnv) -> Result<(), Fault> {
        if self.core.status == NodeStatus::Running {
            self.halt_node(env)?;
        }
        self.core.set_status(NodeStatus::Idle, env);
        Ok(())
    }

    /// Resets the status to `Idle` without halting (BT.CPP's `resetStatus`).
    pub(crate) fn reset_status(&mut self, env: &mut TickEnv) {
        self.core.set_status(NodeStatus::Idle, env);
    }

    /// The node's current status.
    pub fn status(&self) -> NodeStatus {
        self.core.status
    }

    /// The node's instance name (the `name` attribute, or its ID).
    pub fn name(&self) -> &str {
        &self.core.name
    }

    /// The node's registration ID.
    pub fn id(&self) -> &str {
        &self.core.id
    }

    /// The node's full path in the tree.
    pub fn path(&self) -> &str {
        &self.core.path
    }

    /// The node's unique id in its tree.
    pub fn uid(&self) -> u16 {
        self.core.uid
    }

    /// The node's kind.
    pub fn kind(&self) -> NodeKind {
        self.core.kind
    }

    /// The node's children.
    pub fn children(&self) -> &[Node] {
        &self.children
    }

    /// The ports as the XML bound them: (name, text).
    pub fn port_texts(&self) -> impl Iterator<Item = (&str, &str)> {
        self.core.ports.iter().map(|p| (&*p.name, &*p.raw))
    }

    /// Visits this node and its descendants, depth first, with their depth.
    pub fn visit(&self, depth: usize, f: &mut dyn FnMut(&Node, usize)) {
        f(self, depth);
        for c in &self.children {
            c.visit(depth + 1, f);
        }
    }
}
