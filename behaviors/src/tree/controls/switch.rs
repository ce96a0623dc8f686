//! `Switch2` to `Switch6`: pick a child by the value of a variable.

use std::sync::Arc;

use crate::tree::node::{Behavior, NodeError, TickCtx};
use crate::tree::status::NodeStatus;

/// `SwitchN` has N cases and N + 1 children: the child of the first case
/// whose `case_i` equals `variable` runs, or the last child (the default)
/// when none matches. Values are equal as strings, as integers (enum names
/// count), or as reals within `f32::EPSILON`, as in BT.CPP.
///
/// - the chosen child RUNNING: RUNNING (a previously running other child is
///   halted first);
/// - the chosen child done: reset the children, return its status;
/// - the chosen child SKIPPED: SKIPPED.
///
/// Ports: `variable` (string), `case_1` .. `case_N` (string).
///
/// ```xml
/// <Switch2 variable="{grasp_state}" case_1="sliding" case_2="extreme">
///   <CloseGripper/>
///   <OpenGripper/>
///   <HoldWidth/>
/// </Switch2>
/// ```
#[derive(Debug)]
pub struct Switch {
    cases: usize,
    case_keys: Vec<String>,
    running_child: Option<usize>,
}

impl Switch {
    /// A switch with `cases` cases.
    pub fn new(cases: usize) -> Self {
        Self {
            cases,
            case_keys: (1..=cases).map(|i| format!("case_{i}")).collect(),
            running_child: None,
        }
    }
}

/// BT.CPP's `CheckStringEquality`.
pub(crate) fn values_equal(
    a: &str,
    b: &str,
    enums: &std::collections::HashMap<String, i64>,
) -> bool {
    if a == b {
        return true;
    }
    let to_int = |s: &str| {
        enums
            .get(s)
            .copied()
            .or_else(|| s.trim().parse::<i64>().ok())
    };
    if let (Some(x), Some(y)) = (to_int(a), to_int(b)) {
        if x == y {
            return true;
        }
    }
    match (a.trim().parse::<f64>(), b.trim().parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= f64::from(f32::EPSILON),
        _ => false,
    }
}

impl Behavior for Switch {
    fn tick(&mut self, ctx: &mut TickCtx<'_>) -> Result<NodeStatus, NodeError> {
        let mut matched = self.cases;
        if let Some(variable) = ctx.input_opt::<Arc<str>>("variable")? {
            let env = ctx.script_env();
            for (i, key) in self.case_keys.iter().enumerate() {
                if let Some(value) = ctx.input_opt::<Arc<str>>(key)? {
                    if values_equal(&variable, &value, env.enums) {
                        matched = i;
                        break;
                    }
                }
            }
        }
        if let Some(r) = self.running_child {
            if r != matched {
                ctx.halt_child(r)?;
            }
        }
        let status = ctx.tick_child(matched)?;
        match status {
            NodeStatus::Skipped => self.running_child = None,
            NodeStatus::Running => self.running_child = Some(matched),
            _ => {
                ctx.reset_children()?;
                self.running_child = None;
            }
        }
        Ok(status)
    }

    fn halt(&mut self, _ctx: &mut TickCtx<'_>) {
        self.running_child = None;
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    #[test]
    fn equality_as_strings_integers_and_reals() {
        let mut enums = HashMap::new();
        enums.insert("RED".to_string(), 1);
        assert!(super::values_equal("abc", "abc", &enums));
        assert!(super::values_equal("RED", "1", &enums));
        assert!(super::values_equal("1.0", "1", &enums));
        assert!(!super::values_equal("2", "1", &enums));
    }
}
