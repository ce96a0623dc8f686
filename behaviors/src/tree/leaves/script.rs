//! `Script` and `ScriptCondition`: run BT.CPP script code from a port.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::script::Script;
use crate::tree::status::NodeStatus;

/// Runs `code` and returns SUCCESS (a runtime error in the script is an
/// error of the tree, as in BT.CPP).
///
/// Ports: `code` (input, string): the script, parsed when the tree loads.
///
/// ```xml
/// <Script code=" attempts := attempts + 1; ready := true "/>
/// ```
#[derive(Debug)]
pub struct ScriptNode {
    script: Script,
}

impl ScriptNode {
    /// A node that runs `script`.
    pub fn new(script: Script) -> Self {
        Self { script }
    }
}

impl Behavior for ScriptNode {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut env = ctx.script_env();
        self.script
            .eval(&mut env)
            .map_err(|e| NodeError::new(format!("script: {}", e.message)))?;
        Ok(NodeStatus::Success)
    }
}

/// Evaluates `code` as a condition: SUCCESS when true, FAILURE when false.
///
/// Ports: `code` (input, string): a boolean expression.
///
/// ```xml
/// <ScriptCondition code="battery_level > 0.2 && !emergency"/>
/// ```
#[derive(Debug)]
pub struct ScriptCondition {
    script: Script,
}

impl ScriptCondition {
    /// A condition that evaluates `script`.
    pub fn new(script: Script) -> Self {
        Self { script }
    }
}

impl Behavior for ScriptCondition {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut env = ctx.script_env();
        let value = self
            .script
            .eval(&mut env)
            .map_err(|e| NodeError::new(format!("script: {}", e.message)))?;
        let truth = value
            .to_bool()
            .map_err(|why| NodeError::new(format!("the condition is not a boolean: {why}")))?;
        Ok(if truth {
            NodeStatus::Success
        } else {
            NodeStatus::Failure
        })
    }
}
