//! The registry of node types: what task code registers, with its ports, so
//! that trees can be loaded and checked against it.

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::sync::Arc;

use super::blackboard::Blackboard;
use super::leaves::{Condition, ConditionCheck, Stateful, StatefulAction, Sync, SyncAction};
use super::node::{Behavior, Binding, NodeKind, Param, PortBinding};
use super::ports::PortSpec;
use super::value::PortValue;
use crate::error::Error;

/// How many children a node type takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arity {
    /// None (a leaf).
    Leaf,
    /// Exactly one (a decorator, a subtree).
    One,
    /// One or more (most control nodes).
    AtLeastOne,
    /// Between `min` and `max`, inclusive.
    Range(usize, usize),
}

impl Arity {
    /// Whether `n` children are allowed.
    pub fn allows(self, n: usize) -> bool {
        match self {
            Arity::Leaf => n == 0,
            Arity::One => n == 1,
            Arity::AtLeastOne => n >= 1,
            Arity::Range(lo, hi) => (lo..=hi).contains(&n),
        }
    }

    /// "no children", "exactly 1 child", ...
    pub fn describe(self) -> String {
        match self {
            Arity::Leaf => "no children".to_string(),
            Arity::One => "exactly 1 child".to_string(),
            Arity::AtLeastOne => "at least 1 child".to_string(),
            Arity::Range(lo, hi) if lo == hi => format!("exactly {lo} children"),
            Arity::Range(lo, hi) => format!("{lo} to {hi} children"),
        }
    }

    /// The usual arity of a kind.
    pub fn of_kind(kind: NodeKind) -> Self {
        match kind {
            NodeKind::Action | NodeKind::Condition => Arity::Leaf,
            NodeKind::Decorator | NodeKind::SubTree => Arity::One,
            NodeKind::Control => Arity::AtLeastOne,
        }
    }
}

/// Everything the loader and Groot2 need to know about a node type.
#[derive(Clone, Debug)]
pub struct NodeManifest {
    /// The registration ID, the XML element name.
    pub id: Arc<str>,
    /// Its kind.
    pub kind: NodeKind,
    /// Its ports.
    pub ports: Vec<PortSpec>,
    /// How many children it takes.
    pub arity: Arity,
    /// What it does, in one line.
    pub description: Arc<str>,
    /// Whether it is one of BT.CPP's built-in nodes.
    pub builtin: bool,
}

impl NodeManifest {
    /// A manifest with the kind's usual arity.
    pub fn new(id: &str, kind: NodeKind, ports: Vec<PortSpec>, description: &str) -> Self {
        Self {
            id: Arc::from(id),
            kind,
            ports,
            arity: Arity::of_kind(kind),
            description: Arc::from(description),
            builtin: false,
        }
    }

    /// Overrides the number of children.
    pub fn with_arity(mut self, arity: Arity) -> Self {
        self.arity = arity;
        self
    }

    /// The declared port called `name`.
    pub fn port(&self, name: &str) -> Option<&PortSpec> {
        self.ports.iter().find(|p| &*p.name == name)
    }
}

/// What a builder sees when it makes one node instance.
pub struct BuildCtx<'a> {
    pub(crate) name: &'a str,
    pub(crate) children: usize,
    pub(crate) ports: &'a [PortBinding],
    pub(crate) blackboard: &'a Blackboard,
}

impl BuildCtx<'_> {
    /// The instance name.
    pub fn name(&self) -> &str {
        self.name
    }

    /// The number of children the XML gave.
    pub fn children(&self) -> usize {
        self.children
    }

    /// The node's blackboard scope.
    pub fn blackboard(&self) -> &Blackboard {
        self.blackboard
    }

    /// The XML text a port was given (or its default).
    pub fn port_text(&self, name: &str) -> Option<&str> {
        self.ports
            .iter()
            .find(|p| &*p.name == name)
            .map(|p| &*p.raw)
    }

    /// A port as a [`Param`]: converted now when the XML gave a literal,
    /// read at each tick when it names an entry.
    pub fn param<T: PortValue>(&self, name: &str) -> Result<Param<T>, String> {
        let port = self
            .ports
            .iter()
            .find(|p| &*p.name == name)
            .ok_or_else(|| format!("the node has no port [{name}]"))?;
        match &port.binding {
            Binding::Literal(v) => T::from_value(v)
                .map(Param::Const)
                .map_err(|why| format!("port [{name}]: {why}")),
            Binding::Entry { .. } | Binding::Unset => Ok(Param::FromPort),
        }
    }
}

/// Makes one node instance.
pub type BuildFn =
    dyn Fn(&BuildCtx<'_>) -> Result<Box<dyn Behavior>, String> + Send + std::marker::Sync;

#[derive(Clone)]
pub(crate) struct Registered {
    pub manifest: NodeManifest,
    pub build: Arc<BuildFn>,
}

/// The node types a tree may use, and the enum names its scripts may use.
#[derive(Clone, Default)]
pub struct Registry {
    nodes: BTreeMap<String, Registered>,
    pub(crate) enums: Arc<HashMap<String, i64>>,
}

impl Registry {
    /// A registry with no node types at all.
    pub fn empty() -> Self {
        Self::default()
    }

    /// A registry with BT.CPP's built-in node types.
    pub fn with_builtins() -> Self {
        let mut r = Self::default();
        super::builtins::register_builtins(&mut r);
        r
    }

    /// Registers a node type. Fails if the ID is taken.
    pub fn register(
        &mut self,
        manifest: NodeManifest,
        build: impl Fn(&BuildCtx<'_>) -> Result<Box<dyn Behavior>, String>
            + Send
            + std::marker::Sync
            + 'static,
    ) -> Result<(), Error> {
        let id = manifest.id.to_string();
        if id.is_empty() || id.contains(|c: char| c.is_whitespace() || c == '/') {
            return Err(Error::Registration(format!(
                "'{id}' is not a valid node ID (no spaces or '/')"
            )));
        }
        if self.nodes.contains_key(&id) {
            return Err(Error::Registration(format!(
                "a node type with ID '{id}' is already registered"
            )));
        }
        self.nodes.insert(
            id,
            Registered {
                manifest,
                build: Arc::new(build),
            },
        );
        Ok(())
    }

    /// Registers a built-in (marks the manifest as such). Used by the engine.
    pub(crate) fn register_builtin(
        &mut self,
        mut manifest: NodeManifest,
        build: impl Fn(&BuildCtx<'_>) -> Result<Box<dyn Behavior>, String>
            + Send
            + std::marker::Sync
            + 'static,
    ) {
        manifest.builtin = true;
        let id = manifest.id.to_string();
        self.nodes.insert(
            id,
            Registered {
                manifest,
                build: Arc::new(build),
            },
        );
    }

    /// Registers a synchronous action made by `make` for each instance.
    pub fn register_sync_action<A: SyncAction + 'static>(
        &mut self,
        id: &str,
        ports: Vec<PortSpec>,
        description: &str,
        make: impl Fn(&BuildCtx<'_>) -> Result<A, String> + Send + std::marker::Sync + 'static,
    ) -> Result<(), Error> {
        let manifest = NodeManifest::new(id, NodeKind::Action, ports, description);
        self.register(manifest, move |ctx| Ok(Box::new(Sync(make(ctx)?))))
    }

    /// Registers a condition made by `make` for each instance.
    pub fn register_condition<C: ConditionCheck + 'static>(
        &mut self,
        id: &str,
        ports: Vec<PortSpec>,
        description: &str,
        make: impl Fn(&BuildCtx<'_>) -> Result<C, String> + Send + std::marker::Sync + 'static,
    ) -> Result<(), Error> {
        let manifest = NodeManifest::new(id, NodeKind::Condition, ports, description);
        self.register(manifest, move |ctx| Ok(Box::new(Condition(make(ctx)?))))
    }

    /// Registers a stateful action made by `make` for each instance.
    pub fn register_stateful_action<A: StatefulAction + 'static>(
        &mut self,
        id: &str,
        ports: Vec<PortSpec>,
        description: &str,
        make: impl Fn(&BuildCtx<'_>) -> Result<A, String> + Send + std::marker::Sync + 'static,
    ) -> Result<(), Error> {
        let manifest = NodeManifest::new(id, NodeKind::Action, ports, description);
        self.register(manifest, move |ctx| Ok(Box::new(Stateful(make(ctx)?))))
    }

    /// Makes `name` usable in scripts as the integer `value`.
    pub fn register_enum(&mut self, name: &str, value: i64) {
        Arc::make_mut(&mut self.enums).insert(name.to_string(), value);
    }

    /// The manifest of a registered ID.
    pub fn manifest(&self, id: &str) -> Option<&NodeManifest> {
        self.nodes.get(id).map(|r| &r.manifest)
    }

    pub(crate) fn get(&self, id: &str) -> Option<&Registered> {
        self.nodes.get(id)
    }

    /// Every registered manifest, sorted by ID.
    pub fn manifests(&self) -> impl Iterator<Item = &NodeManifest> {
        self.nodes.values().map(|r| &r.manifest)
    }

    /// Registered IDs close to `id` (for "did you mean").
    pub fn similar_ids(&self, id: &str) -> Vec<String> {
        super::xml::suggest::close_matches(id, self.nodes.keys().map(String::as_str))
    }

    /// A `<TreeNodesModel>` element for every non-built-in node type, as
    /// Groot2 reads it.
    pub fn tree_nodes_model_xml(&self) -> String {
        let mut out = String::from("<TreeNodesModel>\n");
        for m in self.manifests().filter(|m| !m.builtin) {
            let _ = writeln!(out, "  <{} ID=\"{}\">", m.kind.as_str(), xml_escape(&m.id));
            for p in &m.ports {
                let default = p
                    .default
                    .as_deref()
                    .map(|d| format!(" default=\"{}\"", xml_escape(d)))
                    .unwrap_or_default();
                let _ = writeln!(
                    out,
                    "    <{tag} name=\"{}\" type=\"{}\"{default}>{}</{tag}>",
                    xml_escape(&p.name),
                    xml_escape(p.ty.name()),
                    xml_escape(&p.description),
                    tag = p.direction.model_tag(),
                );
            }
            let _ = writeln!(out, "  </{}>", m.kind.as_str());
        }
        out.push_str("</TreeNodesModel>\n");
        out
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
