//! What a node's own logic sees while it is ticked or halted.

use std::time::Duration;

use super::blackboard::Blackboard;
use super::node::{Binding, Node, NodeCore, Param, TickEnv};
use super::node_error::{Fault, NodeError};
use super::script::ScriptEnv;
use super::status::NodeStatus;
use super::value::{PortType, PortValue, Value};

/// A script's view of a node's blackboard scope and the enum names.
pub(crate) struct BlackboardEnv<'a> {
    pub blackboard: &'a Blackboard,
    pub enums: &'a std::collections::HashMap<String, i64>,
}

impl ScriptEnv for BlackboardEnv<'_> {
    fn get(&self, name: &str) -> Option<Value> {
        self.blackboard.get(name)
    }

    fn set(&mut self, name: &str, value: Value, create: bool) -> Result<(), String> {
        let entry = match self.blackboard.entry(name) {
            Some(e) => e,
            None if create => self.blackboard.create_entry(name, PortType::Any)?,
            None => {
                return Err(format!(
                    "there is no blackboard entry [{name}]; use := to create it"
                ))
            }
        };
        entry
            .set(value)
            .map_err(|why| format!("blackboard entry [{name}]: {why}"))
    }

    fn enum_value(&self, name: &str) -> Option<i64> {
        self.enums.get(name).copied()
    }
}

/// What a node sees while it is ticked or halted: its ports, its
/// blackboard, the time, and (for control nodes and decorators) its children.
pub struct TickCtx<'a> {
    pub(crate) env: &'a mut TickEnv,
    pub(crate) core: &'a mut NodeCore,
    pub(crate) children: &'a mut [Node],
}

impl TickCtx<'_> {
    /// The node's status before this tick (BT.CPP's `status()` inside `tick`).
    pub fn status(&self) -> NodeStatus {
        self.core.status
    }

    /// Marks the node `Running` now, before its children are ticked, as
    /// BT.CPP control nodes do with `setStatus(RUNNING)`.
    pub fn set_running(&mut self) {
        self.core.set_status(NodeStatus::Running, self.env);
    }

    /// The tree's clock.
    pub fn now(&self) -> Duration {
        self.env.now
    }

    /// Asks the executor to tick the tree again at once.
    pub fn emit_wake_up(&self) {
        self.env.wake_up.emit();
    }

    /// The node's instance name.
    pub fn name(&self) -> &str {
        &self.core.name
    }

    /// The node's full path.
    pub fn path(&self) -> &str {
        &self.core.path
    }

    /// The node's blackboard scope.
    pub fn blackboard(&self) -> &Blackboard {
        &self.core.blackboard
    }

    /// The registered enum names (for the scripting language).
    pub(crate) fn script_env(&self) -> BlackboardEnv<'_> {
        BlackboardEnv {
            blackboard: &self.core.blackboard,
            enums: &self.env.enums,
        }
    }

    /// The raw XML text a port was given (or its default).
    pub fn port_text(&self, name: &str) -> Option<&str> {
        self.core.port(name).map(|p| &*p.raw)
    }

    /// Reads an input port, converted to `T`. Fails when the port is unset
    /// or its entry has no value.
    pub fn input<T: PortValue>(&self, name: &str) -> Result<T, NodeError> {
        match self.input_opt(name)? {
            Some(v) => Ok(v),
            None => Err(NodeError::new(
                match self.core.port(name).map(|p| &p.binding) {
                    Some(Binding::Entry { key, .. }) => format!(
                    "input port [{name}] reads blackboard entry [{key}], which has no value yet"
                ),
                    _ => format!("input port [{name}] has no value"),
                },
            )),
        }
    }

    /// Reads an input port if it has a value.
    pub fn input_opt<T: PortValue>(&self, name: &str) -> Result<Option<T>, NodeError> {
        let port = self
            .core
            .port(name)
            .ok_or_else(|| NodeError::new(format!("the node has no port [{name}]")))?;
        let converted = match &port.binding {
            Binding::Literal(v) => T::from_value(v),
            Binding::Entry { entry, .. } => {
                let v = entry.value();
                if v.is_empty() {
                    return Ok(None);
                }
                T::from_value(&v)
            }
            Binding::Unset => return Ok(None),
        };
        converted
            .map(Some)
            .map_err(|why| NodeError::new(format!("input port [{name}]: {why}")))
    }

    /// Reads a [`Param`] prepared at load time.
    pub fn param<T: PortValue + Clone>(
        &self,
        param: &Param<T>,
        name: &str,
    ) -> Result<T, NodeError> {
        match param {
            Param::Const(v) => Ok(v.clone()),
            Param::FromPort => self.input(name),
        }
    }

    /// Writes an output port.
    pub fn set_output<T: PortValue>(&self, name: &str, value: T) -> Result<(), NodeError> {
        let port = self
            .core
            .port(name)
            .ok_or_else(|| NodeError::new(format!("the node has no port [{name}]")))?;
        match &port.binding {
            Binding::Entry { key, entry } => entry
                .set(value.into_value())
                .map_err(|why| NodeError::new(format!("output port [{name}] -> [{key}]: {why}"))),
            _ => Err(NodeError::new(format!(
                "output port [{name}] is not bound to a blackboard entry (write it as {{key}})"
            ))),
        }
    }

    /// The number of children.
    pub fn child_count(&self) -> usize {
        self.children.len()
    }

    /// A child's status.
    pub fn child_status(&self, index: usize) -> NodeStatus {
        self.children[index].core.status
    }

    /// Ticks a child (BT.CPP's `executeTick`).
    pub fn tick_child(&mut self, index: usize) -> Result<NodeStatus, NodeError> {
        self.children[index].execute_tick(self.env).map_err(forward)
    }

    /// Halts a child if it is running and resets it (BT.CPP's `haltChild`).
    pub fn halt_child(&mut self, index: usize) -> Result<(), NodeError> {
        self.children[index]
            .halt_and_reset(self.env)
            .map_err(forward)
    }

    /// Halts and resets every child (BT.CPP's `resetChildren`).
    pub fn reset_children(&mut self) -> Result<(), NodeError> {
        self.halt_children_from(0)
    }

    /// Halts and resets the children from `first` on.
    pub fn halt_children_from(&mut self, first: usize) -> Result<(), NodeError> {
        for child in self.children[first..].iter_mut() {
            child.halt_and_reset(self.env).map_err(forward)?;
        }
        Ok(())
    }
}

fn forward(e: Fault) -> NodeError {
    NodeError::descendant(e)
}
