//! Text renderings of a tree: its structure with the current statuses.

use std::fmt::Write as _;

use super::node::Node;

/// What a rendering shows besides the names.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderOptions {
    /// Each node's current status, `[RUNNING]`.
    pub statuses: bool,
    /// Each port's XML text, `goal="{target}"`.
    pub ports: bool,
}

/// Draws the tree with box-drawing characters, one node a line:
/// `├── approach (MoveTo) [RUNNING] goal="{target}"`.
pub fn render(root: &Node, options: RenderOptions) -> String {
    let mut out = String::new();
    line(&mut out, root, options);
    draw_children(&mut out, root, "", options);
    out
}

fn line(out: &mut String, node: &Node, options: RenderOptions) {
    out.push_str(node.name());
    if node.name() != node.id() {
        let _ = write!(out, " ({})", node.id());
    }
    if options.statuses {
        let _ = write!(out, " [{}]", node.status());
    }
    if options.ports {
        for (name, text) in node.port_texts() {
            if !text.is_empty() {
                let _ = write!(out, " {name}=\"{text}\"");
            }
        }
    }
    out.push('\n');
}

fn draw_children(out: &mut String, node: &Node, prefix: &str, options: RenderOptions) {
    let n = node.children().len();
    for (i, child) in node.children().iter().enumerate() {
        let last = i + 1 == n;
        out.push_str(prefix);
        out.push_str(if last { "└── " } else { "├── " });
        line(out, child, options);
        let deeper = format!("{prefix}{}", if last { "    " } else { "│   " });
        draw_children(out, child, &deeper, options);
    }
}
