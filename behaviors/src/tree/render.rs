//! Text renderings of a tree: its structure with the current statuses.

use std::fmt::Write as _;

use super::node::Node;

/// Draws the tree with box-drawing characters, one node a line:
/// `├── approach (MoveTo) [RUNNING] goal="{target}"`.
pub fn render(root: &Node, with_ports: bool) -> String {
    let mut out = String::new();
    line(&mut out, root, with_ports);
    draw_children(&mut out, root, "", with_ports);
    out
}

fn line(out: &mut String, node: &Node, with_ports: bool) {
    out.push_str(node.name());
    if node.name() != node.id() {
        let _ = write!(out, " ({})", node.id());
    }
    let _ = write!(out, " [{}]", node.status());
    if with_ports {
        for (name, text) in node.port_texts() {
            if !text.is_empty() {
                let _ = write!(out, " {name}=\"{text}\"");
            }
        }
    }
    out.push('\n');
}

fn draw_children(out: &mut String, node: &Node, prefix: &str, with_ports: bool) {
    let n = node.children().len();
    for (i, child) in node.children().iter().enumerate() {
        let last = i + 1 == n;
        out.push_str(prefix);
        out.push_str(if last { "└── " } else { "├── " });
        line(out, child, with_ports);
        let deeper = format!("{prefix}{}", if last { "    " } else { "│   " });
        draw_children(out, child, &deeper, with_ports);
    }
}
