//! Checking a `<TreeNodesModel>` against the registered node types.

use super::builder::quoted_list;
use super::diagnostic::Diagnostic;
use super::document::TreeDocument;
use crate::tree::node::NodeKind;
use crate::tree::ports::PortDirection;
use crate::tree::registry::Registry;

/// Every problem with the document's `TreeNodesModel` entries: an ID that is
/// not registered, a kind or a port that differs from the registration.
pub(crate) fn check_models(doc: &TreeDocument, registry: &Registry) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for model in &doc.models {
        let mut diag = |byte: usize, node: Option<&str>, msg: String| {
            out.push(doc.diag_at(model.file, byte, node, msg));
        };
        let Some(kind) = NodeKind::from_tag(&model.tag) else {
            diag(
                model.start,
                None,
                format!(
                    "<{}> in TreeNodesModel; expected Action, Condition, Control, Decorator or SubTree",
                    model.tag
                ),
            );
            continue;
        };
        let Some(id) = model.attr_value("ID") else {
            diag(
                model.start,
                None,
                format!("a TreeNodesModel <{}> needs an ID", model.tag),
            );
            continue;
        };
        if kind == NodeKind::SubTree {
            if doc.tree(id).is_none() {
                diag(
                    model.start,
                    Some(id),
                    format!("the TreeNodesModel declares the subtree '{id}', but there is no <BehaviorTree ID=\"{id}\">"),
                );
            }
            continue;
        }
        let Some(manifest) = registry.manifest(id) else {
            let close = registry.similar_ids(id);
            let hint = if close.is_empty() {
                String::new()
            } else {
                format!("; did you mean {}?", quoted_list(&close))
            };
            diag(
                model.start,
                Some(id),
                format!("the TreeNodesModel declares '{id}', but no node type '{id}' is registered{hint}"),
            );
            continue;
        };
        if manifest.kind != kind {
            diag(
                model.start,
                Some(id),
                format!(
                    "the TreeNodesModel declares '{id}' as a {}, but it is registered as a {}",
                    kind.as_str(),
                    manifest.kind.as_str()
                ),
            );
        }
        for port in &model.children {
            let Some(direction) = PortDirection::from_model_tag(&port.tag) else {
                diag(
                    port.start,
                    Some(id),
                    format!(
                        "<{}> in a model; expected input_port, output_port or inout_port",
                        port.tag
                    ),
                );
                continue;
            };
            let Some(name) = port.attr_value("name") else {
                diag(
                    port.start,
                    Some(id),
                    format!("a <{}> needs a name", port.tag),
                );
                continue;
            };
            match manifest.port(name) {
                None => {
                    let names: Vec<&str> = manifest.ports.iter().map(|p| &*p.name).collect();
                    diag(
                        port.start,
                        Some(id),
                        format!(
                            "the model declares port '{name}', which '{id}' does not have (it has {})",
                            if names.is_empty() { "none".to_string() } else { quoted_list(&names) }
                        ),
                    );
                }
                Some(spec) if spec.direction != direction => diag(
                    port.start,
                    Some(id),
                    format!(
                        "the model declares '{name}' as {}, but it is registered as {}",
                        direction.model_tag(),
                        spec.direction.model_tag()
                    ),
                ),
                Some(_) => {}
            }
        }
    }
    out
}
