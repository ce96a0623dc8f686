//! Fuzzes the scripting language: any UTF-8 text must parse or fail with an
//! error, never panic or overflow the stack; what parses must run (or fail)
//! against a blackboard that starts empty.
#![no_main]

use std::collections::HashMap;

use handsight_behaviors::tree::script::{Script, ScriptEnv};
use handsight_behaviors::tree::value::Value;
use libfuzzer_sys::fuzz_target;

/// A blackboard that starts empty and follows `ScriptEnv`'s rules.
#[derive(Default)]
struct Blackboard {
    entries: HashMap<String, Value>,
}

impl ScriptEnv for Blackboard {
    fn get(&self, name: &str) -> Option<Value> {
        self.entries.get(name).cloned()
    }

    fn set(&mut self, name: &str, value: Value, create: bool) -> Result<(), String> {
        match self.entries.get_mut(name) {
            Some(slot) => *slot = value,
            None if create => {
                self.entries.insert(name.to_string(), value);
            }
            None => return Err(format!("no entry [{name}]")),
        }
        Ok(())
    }

    fn enum_value(&self, _name: &str) -> Option<i64> {
        None
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(source) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(script) = Script::parse(source) {
        let mut blackboard = Blackboard::default();
        let _ = script.eval(&mut blackboard);
        let _ = script.eval_bool(&mut blackboard);
    }
});
