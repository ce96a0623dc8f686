//! Turning a [`TreeDocument`] into running nodes, checking every node
//! against the registry: IDs, ports, literals, scripts, children, subtrees.

use std::sync::Arc;

use super::diagnostic::Diagnostic;
use super::document::{TreeDocument, XmlAttr, XmlElement};
use super::suggest::close_matches;
use crate::tree::blackboard::Blackboard;
use crate::tree::builtins::SCRIPT_ERROR;
use crate::tree::decorators::SubTreeNode;
use crate::tree::node::{Binding, Conditions, Node, NodeCore, NodeKind, PortBinding};
use crate::tree::ports::{remapped_key, PortDirection};
use crate::tree::registry::{BuildCtx, NodeManifest, Registry};
use crate::tree::script::Script;
use crate::tree::status::NodeStatus;
use crate::tree::value::Value;

/// The attributes BT.CPP reads as pre- and post-condition scripts.
const CONDITION_ATTRS: [&str; 8] = [
    "_failureIf",
    "_successIf",
    "_skipIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_onHalted",
    "_post",
];

/// Attributes Groot2 writes that carry no meaning for execution.
const IGNORED_ATTRS: [&str; 3] = ["_description", "_uid", "_fullpath"];

pub(crate) struct Builder<'a> {
    doc: &'a TreeDocument,
    registry: &'a Registry,
    pub diagnostics: Vec<Diagnostic>,
    next_uid: u32,
    subtree_stack: Vec<String>,
}

impl<'a> Builder<'a> {
    pub fn new(doc: &'a TreeDocument, registry: &'a Registry) -> Self {
        Self {
            doc,
            registry,
            diagnostics: Vec::new(),
            next_uid: 1,
            subtree_stack: Vec::new(),
        }
    }

    fn diag(&mut self, el: &XmlElement, node: Option<&str>, message: impl Into<String>) {
        let d = self.doc.diag_at(el.file, el.start, node, message);
        self.diagnostics.push(d);
    }

    fn diag_attr(
        &mut self,
        el: &XmlElement,
        attr: &XmlAttr,
        node: &str,
        message: impl Into<String>,
    ) {
        let d = self.doc.diag_at(el.file, attr.start, Some(node), message);
        self.diagnostics.push(d);
    }

    /// Builds the tree `id` as the main tree, with `blackboard` as its root scope.
    pub fn build_main(&mut self, id: &str, blackboard: &Blackboard) -> Option<Node> {
        let tree = self.doc.tree(id)?;
        self.subtree_stack.push(id.to_string());
        let root = self.build_tree_body(&tree.element, id, blackboard, id);
        self.subtree_stack.pop();
        root
    }

    fn build_tree_body(
        &mut self,
        element: &XmlElement,
        id: &str,
        blackboard: &Blackboard,
        path: &str,
    ) -> Option<Node> {
        match element.children.as_slice() {
            [only] => self.build_element(only, blackboard, path),
            children => {
                self.diag(
                    element,
                    Some(id),
                    format!(
                        "a <BehaviorTree> must have exactly one child element, this one has {}",
                        children.len()
                    ),
                );
                None
            }
        }
    }

    fn build_element(
        &mut self,
        el: &XmlElement,
        bb: &Blackboard,
        parent_path: &str,
    ) -> Option<Node> {
        let (type_id, explicit) = match el.tag.as_str() {
            "Action" | "Condition" | "Control" | "Decorator" => match el.attr_value("ID") {
                Some(id) => (id.to_string(), true),
                None => {
                    self.diag(
                        el,
                        None,
                        format!("<{}> needs an ID attribute naming the node type", el.tag),
                    );
                    return None;
                }
            },
            "SubTree" => return self.build_subtree(el, bb, parent_path),
            "SubTreePlus" => {
                self.diag(
                    el,
                    Some("SubTreePlus"),
                    "SubTreePlus is BehaviorTree.CPP v3; in format 4 write <SubTree ID=\"...\" _autoremap=\"true\"/>",
                );
                return None;
            }
            tag => (tag.to_string(), false),
        };
        let Some(registered) = self.registry.get(&type_id) else {
            self.unknown_node(el, &type_id);
            return None;
        };
        let manifest = registered.manifest.clone();
        let build = registered.build.clone();
        if explicit {
            let kind_tag = el.tag.as_str();
            if manifest.kind.as_str() != kind_tag {
                self.diag(
                    el,
                    Some(&type_id),
                    format!(
                        "'{type_id}' is a {}, not a {kind_tag}",
                        manifest.kind.as_str()
                    ),
                );
            }
        }
        let name = el
            .attr_value("name")
            .filter(|n| !n.is_empty())
            .unwrap_or(&type_id)
            .to_string();
        let path = format!("{parent_path}/{name}");
        let uid = self.take_uid(el, &type_id)?;
        let before = self.diagnostics.len();
        let conditions = self.read_conditions(el, &type_id);
        let ports = self.bind_ports(el, &manifest, &type_id, bb, explicit);

        let children: Vec<Node> = el
            .children
            .iter()
            .filter_map(|c| self.build_element(c, bb, &path))
            .collect();
        if !manifest.arity.allows(el.children.len()) {
            self.diag(
                el,
                Some(&type_id),
                format!(
                    "'{type_id}' takes {}, it has {}",
                    manifest.arity.describe(),
                    el.children.len()
                ),
            );
        }
        if self.diagnostics.len() > before || children.len() != el.children.len() {
            return None;
        }
        let ctx = BuildCtx {
            name: &name,
            children: children.len(),
            ports: &ports,
            blackboard: bb,
        };
        let behavior = match build(&ctx) {
            Ok(b) => b,
            Err(message) => {
                self.builder_error(el, &type_id, &message);
                return None;
            }
        };
        Some(Node {
            core: NodeCore {
                status: NodeStatus::Idle,
                uid,
                name: Arc::from(name.as_str()),
                id: Arc::from(type_id.as_str()),
                path: Arc::from(path.as_str()),
                kind: manifest.kind,
                ports,
                blackboard: bb.clone(),
                conditions,
            },
            behavior,
            children,
        })
    }

    fn take_uid(&mut self, el: &XmlElement, id: &str) -> Option<u16> {
        match u16::try_from(self.next_uid) {
            Ok(uid) => {
                self.next_uid += 1;
                Some(uid)
            }
            Err(_) => {
                self.diag(el, Some(id), "the tree has more than 65535 nodes");
                None
            }
        }
    }

    fn unknown_node(&mut self, el: &XmlElement, id: &str) {
        let declared = self
            .doc
            .models
            .iter()
            .any(|m| m.attr_value("ID") == Some(id));
        let mut message = if declared {
            format!("unknown node ID '{id}': the TreeNodesModel declares it, but no implementation is registered")
        } else {
            format!("unknown node ID '{id}'")
        };
        let matches = self.registry.similar_ids(id);
        if !matches.is_empty() {
            message.push_str(&format!("; did you mean {}?", quoted_list(&matches)));
        }
        self.diag(el, Some(id), message);
    }

    fn builder_error(&mut self, el: &XmlElement, id: &str, message: &str) {
        if let Some(rest) = message.strip_prefix(SCRIPT_ERROR) {
            let (offset, msg) = rest.split_once('\u{0}').unwrap_or(("0", rest));
            let offset: usize = offset.parse().unwrap_or(0);
            if let Some(attr) = el.attr("code") {
                self.script_diag(el, attr, id, offset, msg);
                return;
            }
            self.diag(el, Some(id), format!("script syntax error: {msg}"));
            return;
        }
        self.diag(el, Some(id), message.to_string());
    }

    fn script_diag(&mut self, el: &XmlElement, attr: &XmlAttr, id: &str, offset: usize, msg: &str) {
        let byte = if attr.verbatim {
            attr.value_start + offset.min(attr.value.len())
        } else {
            attr.value_start
        };
        let d = self.doc.diag_at(
            el.file,
            byte,
            Some(id),
            format!(
                "script syntax error in {}=\"{}\": {msg}",
                attr.name, attr.value
            ),
        );
        self.diagnostics.push(d);
    }

    fn read_conditions(&mut self, el: &XmlElement, id: &str) -> Option<Box<Conditions>> {
        let mut c = Conditions::default();
        let mut any = false;
        for attr in &el.attrs {
            // An empty condition attribute (Groot2 writes them) means none.
            if !CONDITION_ATTRS.contains(&attr.name.as_str()) || attr.value.trim().is_empty() {
                continue;
            }
            let script = match Script::parse(&attr.value) {
                Ok(s) => s,
                Err(e) => {
                    self.script_diag(el, attr, id, e.offset, &e.message);
                    continue;
                }
            };
            any = true;
            let slot = match attr.name.as_str() {
                "_failureIf" => &mut c.failure_if,
                "_successIf" => &mut c.success_if,
                "_skipIf" => &mut c.skip_if,
                "_while" => &mut c.while_true,
                "_onSuccess" => &mut c.on_success,
                "_onFailure" => &mut c.on_failure,
                "_onHalted" => &mut c.on_halted,
                _ => &mut c.post,
            };
            *slot = Some(script);
        }
        any.then(|| Box::new(c))
    }

    fn bind_ports(
        &mut self,
        el: &XmlElement,
        manifest: &NodeManifest,
        id: &str,
        bb: &Blackboard,
        explicit: bool,
    ) -> Vec<PortBinding> {
        for attr in &el.attrs {
            let name = attr.name.as_str();
            let special = name == "name"
                || (explicit && name == "ID")
                || CONDITION_ATTRS.contains(&name)
                || IGNORED_ATTRS.contains(&name);
            if special {
                continue;
            }
            if manifest.port(name).is_none() {
                let names: Vec<&str> = manifest.ports.iter().map(|p| &*p.name).collect();
                let message = if name.starts_with('_') {
                    format!(
                        "unknown special attribute '{name}'; expected one of {}",
                        quoted_list(&CONDITION_ATTRS)
                    )
                } else if names.is_empty() {
                    format!("'{id}' has no ports, but the XML gives '{name}'")
                } else {
                    let close = close_matches(name, names.iter().copied());
                    let hint = if close.is_empty() {
                        String::new()
                    } else {
                        format!("; did you mean {}?", quoted_list(&close))
                    };
                    format!(
                        "unknown port '{name}'; '{id}' has the ports {}{hint}",
                        quoted_list(&names)
                    )
                };
                self.diag_attr(el, attr, id, message);
            }
        }
        let mut bindings = Vec::with_capacity(manifest.ports.len());
        for spec in &manifest.ports {
            let given = el.attr(&spec.name);
            let raw: Arc<str> = match (given, &spec.default) {
                (Some(a), _) => Arc::from(a.value.as_str()),
                (None, Some(d)) => d.clone(),
                (None, None) => {
                    if spec.is_required() {
                        self.diag(
                            el,
                            Some(id),
                            format!(
                                "missing port '{}' ({} {}: {})",
                                spec.name,
                                direction_word(spec.direction),
                                spec.ty.name(),
                                spec.description
                            ),
                        );
                    }
                    bindings.push(PortBinding {
                        name: spec.name.clone(),
                        binding: Binding::Unset,
                        raw: Arc::from(""),
                    });
                    continue;
                }
            };
            let binding = match remapped_key(&spec.name, &raw) {
                Some(key) => match bb.create_entry(key, spec.ty) {
                    Ok(entry) => Binding::Entry {
                        key: Arc::from(key),
                        entry,
                    },
                    Err(why) => {
                        self.port_diag(el, given, id, format!("port '{}': {why}", spec.name));
                        continue;
                    }
                },
                None if spec.direction == PortDirection::Output => {
                    self.port_diag(
                        el,
                        given,
                        id,
                        format!(
                            "output port '{}' must name a blackboard entry, e.g. \"{{{}}}\"; it is \"{raw}\"",
                            spec.name, spec.name
                        ),
                    );
                    continue;
                }
                None => match spec.ty.parse(&raw) {
                    Ok(v) => Binding::Literal(v),
                    Err(why) => {
                        self.port_diag(
                            el,
                            given,
                            id,
                            format!(
                                "bad value for port '{}' ({}): {why}",
                                spec.name,
                                spec.ty.name()
                            ),
                        );
                        continue;
                    }
                },
            };
            bindings.push(PortBinding {
                name: spec.name.clone(),
                binding,
                raw,
            });
        }
        bindings
    }

    fn port_diag(&mut self, el: &XmlElement, attr: Option<&XmlAttr>, id: &str, message: String) {
        match attr {
            Some(a) => self.diag_attr(el, a, id, message),
            None => self.diag(el, Some(id), message),
        }
    }

    fn build_subtree(
        &mut self,
        el: &XmlElement,
        bb: &Blackboard,
        parent_path: &str,
    ) -> Option<Node> {
        let Some(id) = el.attr_value("ID").map(str::to_string) else {
            self.diag(
                el,
                Some("SubTree"),
                "a <SubTree> needs an ID naming a <BehaviorTree>",
            );
            return None;
        };
        let Some(tree) = self.doc.tree(&id) else {
            let matches = close_matches(&id, self.doc.tree_ids());
            let hint = if matches.is_empty() {
                format!(
                    "; the trees are {}",
                    quoted_list(&self.doc.tree_ids().collect::<Vec<_>>())
                )
            } else {
                format!("; did you mean {}?", quoted_list(&matches))
            };
            self.diag(
                el,
                Some(&id),
                format!("no <BehaviorTree ID=\"{id}\"> for this SubTree{hint}"),
            );
            return None;
        };
        if self.subtree_stack.contains(&id) {
            let cycle = format!("{} -> {id}", self.subtree_stack.join(" -> "));
            self.diag(el, Some(&id), format!("recursive subtree: {cycle}"));
            return None;
        }
        let before = self.diagnostics.len();
        let name = el
            .attr_value("name")
            .filter(|n| !n.is_empty())
            .unwrap_or(&id)
            .to_string();
        let path = format!("{parent_path}/{name}");
        let uid = self.take_uid(el, &id)?;
        let conditions = self.read_conditions(el, &id);
        let child_bb = bb.new_child();
        for attr in &el.attrs {
            let n = attr.name.as_str();
            if matches!(n, "ID" | "name")
                || CONDITION_ATTRS.contains(&n)
                || IGNORED_ATTRS.contains(&n)
            {
                continue;
            }
            if n == "_autoremap" {
                match crate::tree::value::PortType::Bool.parse(&attr.value) {
                    Ok(v) => child_bb.set_autoremap(v.to_bool().unwrap_or(false)),
                    Err(why) => self.diag_attr(el, attr, &id, format!("_autoremap: {why}")),
                }
                continue;
            }
            if n.starts_with('_') {
                self.diag_attr(
                    el,
                    attr,
                    &id,
                    format!("unknown special attribute '{n}' of a SubTree"),
                );
                continue;
            }
            match remapped_key(n, &attr.value) {
                Some(parent_key) => child_bb.add_remapping(n, parent_key),
                None => {
                    // A literal belongs to the subtree's own scope even under
                    // `_autoremap`, as in BT.CPP (which turns autoremapping
                    // off while it sets the constant).
                    if let Err(why) = child_bb.set_local(n, Value::str(&attr.value)) {
                        self.diag_attr(el, attr, &id, why);
                    }
                }
            }
        }
        self.subtree_stack.push(id.clone());
        let root = self.build_tree_body(&tree.element, &id, &child_bb, &path);
        self.subtree_stack.pop();
        let root = root?;
        if self.diagnostics.len() > before {
            return None;
        }
        Some(Node {
            core: NodeCore {
                status: NodeStatus::Idle,
                uid,
                name: Arc::from(name.as_str()),
                id: Arc::from("SubTree"),
                path: Arc::from(path.as_str()),
                kind: NodeKind::SubTree,
                ports: Vec::new(),
                blackboard: bb.clone(),
                conditions,
            },
            behavior: Box::new(SubTreeNode),
            children: vec![root],
        })
    }
}

fn direction_word(d: PortDirection) -> &'static str {
    match d {
        PortDirection::Input => "input",
        PortDirection::Output => "output",
        PortDirection::InOut => "inout",
    }
}

pub(crate) fn quoted_list<S: AsRef<str>>(items: &[S]) -> String {
    items
        .iter()
        .map(|s| format!("'{}'", s.as_ref()))
        .collect::<Vec<_>>()
        .join(", ")
}
