//! The blackboard: typed entries shared by the nodes of one tree scope.
//!
//! Follows BehaviorTree.CPP v4: every `SubTree` gets its own scope whose
//! parent is the scope of the `SubTree` node; a key may be remapped to a key
//! of the parent scope explicitly (`port="{parent_key}"`) or, with
//! `_autoremap`, implicitly for every key that does not start with `_`. A key
//! beginning with `@` always names the root scope.
//!
//! An entry's type locks on its first typed write: writing a string to an
//! unlocked entry keeps it unlocked (the string may still be converted when
//! read), writing anything else locks it, and later writes must convert to
//! the locked type.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, MutexGuard};

use super::value::{PortType, Value};

/// One blackboard entry.
#[derive(Debug)]
pub struct Entry {
    data: Mutex<EntryData>,
}

#[derive(Debug)]
struct EntryData {
    value: Value,
    ty: PortType,
    sequence_id: u64,
}

impl Entry {
    fn new(ty: PortType) -> Self {
        Self {
            data: Mutex::new(EntryData {
                value: Value::Empty,
                ty,
                sequence_id: 0,
            }),
        }
    }

    fn lock(&self) -> MutexGuard<'_, EntryData> {
        // A poisoned entry still holds a whole value: writes replace it in one step.
        self.data.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The current value (cheap: strings and custom values are shared).
    pub fn value(&self) -> Value {
        self.lock().value.clone()
    }

    /// The type the entry is locked to ([`PortType::Any`] while unlocked).
    pub fn port_type(&self) -> PortType {
        self.lock().ty
    }

    /// How many times the entry has been written.
    pub fn sequence_id(&self) -> u64 {
        self.lock().sequence_id
    }

    /// Writes a value, following the type-lock rules of the module docs.
    pub fn set(&self, value: Value) -> Result<(), String> {
        let mut data = self.lock();
        let stored = if data.ty.is_strongly_typed() {
            data.ty.coerce(&value).map_err(|why| {
                format!(
                    "once declared, the type of an entry shall not change: it is {} and {why}",
                    data.ty.name()
                )
            })?
        } else {
            if let Some(ty) = locked_type_of(&value) {
                data.ty = ty;
            }
            value
        };
        data.value = stored;
        data.sequence_id += 1;
        Ok(())
    }
}

/// The type a typed write locks an unlocked entry to (strings do not lock).
fn locked_type_of(value: &Value) -> Option<PortType> {
    match value {
        Value::Empty | Value::Str(_) => None,
        Value::Bool(_) => Some(PortType::Bool),
        Value::Int(_) => Some(PortType::Int),
        Value::Double(_) => Some(PortType::Double),
        Value::Custom(c) => Some(PortType::Custom {
            name: c.type_name,
            id: (*c.value).type_id(),
        }),
    }
}

/// A shared handle to one blackboard scope.
#[derive(Clone, Debug)]
pub struct Blackboard {
    inner: Arc<Scope>,
}

#[derive(Debug)]
struct Scope {
    parent: Option<Blackboard>,
    state: Mutex<ScopeState>,
}

#[derive(Debug, Default)]
struct ScopeState {
    entries: HashMap<String, Arc<Entry>>,
    remapping: HashMap<String, String>,
    autoremap: bool,
}

impl Default for Blackboard {
    fn default() -> Self {
        Self::new_root()
    }
}

impl Blackboard {
    /// A new root scope.
    pub fn new_root() -> Self {
        Self {
            inner: Arc::new(Scope {
                parent: None,
                state: Mutex::new(ScopeState::default()),
            }),
        }
    }

    /// A new scope whose parent is `self` (what a `SubTree` gets).
    pub fn new_child(&self) -> Self {
        Self {
            inner: Arc::new(Scope {
                parent: Some(self.clone()),
                state: Mutex::new(ScopeState::default()),
            }),
        }
    }

    fn state(&self) -> MutexGuard<'_, ScopeState> {
        self.inner.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The root scope of this scope's chain.
    pub fn root(&self) -> Blackboard {
        let mut bb = self.clone();
        while let Some(parent) = bb.inner.parent.clone() {
            bb = parent;
        }
        bb
    }

    /// Whether two handles name the same scope.
    pub fn same_scope(&self, other: &Blackboard) -> bool {
        Arc::ptr_eq(&self.inner, &other.inner)
    }

    /// Maps `internal` (a key of this scope) to `external` (a key of the parent).
    pub fn add_remapping(&self, internal: &str, external: &str) {
        self.state()
            .remapping
            .insert(internal.to_string(), external.to_string());
    }

    /// Makes every key not starting with `_` resolve in the parent scope.
    pub fn set_autoremap(&self, on: bool) {
        self.state().autoremap = on;
    }

    /// The entry a key names, following `@`, remappings and autoremapping.
    pub fn entry(&self, key: &str) -> Option<Arc<Entry>> {
        if let Some(root_key) = key.strip_prefix('@') {
            return self.root().entry(root_key);
        }
        let state = self.state();
        if let Some(e) = state.entries.get(key) {
            return Some(e.clone());
        }
        let parent = self.inner.parent.as_ref()?;
        if let Some(external) = state.remapping.get(key) {
            let external = external.clone();
            drop(state);
            return parent.entry(&external);
        }
        if state.autoremap && !key.starts_with('_') {
            drop(state);
            return parent.entry(key);
        }
        None
    }

    /// The entry a key names, created (in the scope the key resolves to) if it
    /// does not exist. Fails when the entry exists with a different strong type.
    pub fn create_entry(&self, key: &str, ty: PortType) -> Result<Arc<Entry>, String> {
        if let Some(root_key) = key.strip_prefix('@') {
            if root_key.contains('@') {
                return Err(format!("the key '{key}' has more than one '@'"));
            }
            return self.root().create_entry(root_key, ty);
        }
        if key.is_empty() {
            return Err("an empty blackboard key".to_string());
        }
        let mut state = self.state();
        if let Some(e) = state.entries.get(key) {
            let e = e.clone();
            drop(state);
            let prev = e.port_type();
            if prev.is_strongly_typed()
                && ty.is_strongly_typed()
                && prev != ty
                && prev != PortType::String
                && ty != PortType::String
                && !(numeric(prev) && numeric(ty))
            {
                return Err(format!(
                    "the entry [{key}] was created with type [{}] and is now used as [{}]",
                    prev.name(),
                    ty.name()
                ));
            }
            return Ok(e);
        }
        if let Some(parent) = &self.inner.parent {
            if let Some(external) = state.remapping.get(key) {
                let external = external.clone();
                drop(state);
                return parent.create_entry(&external, ty);
            }
            if state.autoremap && !key.starts_with('_') {
                drop(state);
                return parent.create_entry(key, ty);
            }
        }
        let entry = Arc::new(Entry::new(ty));
        state.entries.insert(key.to_string(), entry.clone());
        Ok(entry)
    }

    /// Reads a value.
    pub fn get(&self, key: &str) -> Option<Value> {
        self.entry(key).map(|e| e.value())
    }

    /// Writes a value, creating the entry if needed.
    pub fn set(&self, key: &str, value: impl Into<Value>) -> Result<(), String> {
        let value = value.into();
        let entry = match self.entry(key) {
            Some(e) => e,
            None => self.create_entry(key, PortType::Any)?,
        };
        entry
            .set(value)
            .map_err(|why| format!("blackboard entry [{key}]: {why}"))
    }

    /// Writes a value into this scope itself, never through a remapping or
    /// autoremapping (a SubTree's literal port values).
    pub fn set_local(&self, key: &str, value: impl Into<Value>) -> Result<(), String> {
        let autoremap = std::mem::replace(&mut self.state().autoremap, false);
        let result = self.set(key, value);
        self.state().autoremap = autoremap;
        result
    }

    /// The keys stored in this scope itself (not its parent), sorted.
    pub fn keys(&self) -> Vec<String> {
        let mut keys: Vec<String> = self.state().entries.keys().cloned().collect();
        keys.sort();
        keys
    }
}

fn numeric(t: PortType) -> bool {
    matches!(t, PortType::Int | PortType::UInt | PortType::Double)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Mirrors BT.CPP gtest_blackboard "CheckTypeSafety": once typed, an entry
    // refuses values that do not convert.
    #[test]
    fn type_locks_after_first_typed_write() {
        let bb = Blackboard::new_root();
        bb.set("a", "hello").unwrap();
        assert_eq!(bb.entry("a").unwrap().port_type(), PortType::Any);
        bb.set("a", 42i64).unwrap();
        assert_eq!(bb.entry("a").unwrap().port_type(), PortType::Int);
        bb.set("a", "43").unwrap();
        assert_eq!(bb.get("a").unwrap(), Value::Int(43));
        assert!(bb.set("a", "not a number").is_err());
        assert!(bb.set("a", 1.5).is_err());
    }

    #[test]
    fn subtree_scopes_remap_and_autoremap() {
        let root = Blackboard::new_root();
        root.set("x", 1i64).unwrap();
        let child = root.new_child();
        assert!(child.get("x").is_none(), "a new scope is isolated");
        child.add_remapping("y", "x");
        assert_eq!(child.get("y").unwrap(), Value::Int(1));
        child.set("y", 2i64).unwrap();
        assert_eq!(root.get("x").unwrap(), Value::Int(2));
        let auto = root.new_child();
        auto.set_autoremap(true);
        auto.set("z", 3i64).unwrap();
        assert_eq!(root.get("z").unwrap(), Value::Int(3));
        auto.set("_private", 4i64).unwrap();
        assert!(root.get("_private").is_none());
        assert_eq!(child.get("@x").unwrap(), Value::Int(2));
    }

    #[test]
    fn port_declarations_conflict_on_type() {
        let bb = Blackboard::new_root();
        bb.create_entry("k", PortType::Bool).unwrap();
        assert!(bb.create_entry("k", PortType::Int).is_err());
        assert!(bb.create_entry("k", PortType::String).is_ok());
        assert!(bb.create_entry("k", PortType::Any).is_ok());
    }
}
