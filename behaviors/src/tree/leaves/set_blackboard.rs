//! `SetBlackboard`: copies a value (a literal or another entry) into an entry.

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::ports::remapped_key;
use crate::tree::status::NodeStatus;
use crate::tree::value::{PortType, Value};

/// Writes `value` into the entry named by `output_key` and returns SUCCESS.
/// `value` may be a literal (stored as a string, converted when read by a
/// typed port) or `{other_key}` (its value is copied, with its type).
/// Returns FAILURE when the source entry is empty.
///
/// Ports: `value` (input, any), `output_key` (inout, string: the key name).
///
/// ```xml
/// <SetBlackboard value="42" output_key="the_answer"/>
/// ```
#[derive(Debug, Default)]
pub struct SetBlackboard;

impl Behavior for SetBlackboard {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let raw_key = ctx.port_text("output_key").unwrap_or("").to_string();
        let key = remapped_key("output_key", &raw_key)
            .unwrap_or(raw_key.trim())
            .to_string();
        let raw_value = ctx.port_text("value").unwrap_or("").to_string();
        let bb = ctx.blackboard().clone();
        let value = match remapped_key("value", &raw_value) {
            Some(src) => {
                let entry = bb.entry(src).ok_or_else(|| {
                    NodeError::new(format!(
                        "[value] names the entry [{src}], which does not exist"
                    ))
                })?;
                if bb.entry(&key).is_none() {
                    bb.create_entry(&key, entry.port_type())
                        .map_err(NodeError::new)?;
                }
                entry.value()
            }
            None => Value::str(&raw_value),
        };
        if value.is_empty() {
            return Ok(NodeStatus::Failure);
        }
        let dst = match bb.entry(&key) {
            Some(e) => e,
            None => bb
                .create_entry(&key, PortType::Any)
                .map_err(NodeError::new)?,
        };
        dst.set(value)
            .map_err(|why| NodeError::new(format!("blackboard entry [{key}]: {why}")))?;
        Ok(NodeStatus::Success)
    }
}
