//! Reading BehaviorTree.CPP v4 XML files (and the files they `<include>`)
//! into an owned document with source positions.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use super::diagnostic::Diagnostic;

/// One source file, kept to turn byte offsets into lines and columns.
#[derive(Debug)]
pub(crate) struct SourceFile {
    pub path: PathBuf,
    pub text: String,
}

impl SourceFile {
    /// 1-based line and character column of a byte offset.
    pub fn line_col(&self, byte: usize) -> (u32, u32) {
        let byte = byte.min(self.text.len());
        let before = &self.text[..floor_char_boundary(&self.text, byte)];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let col = before[line_start..].chars().count() + 1;
        (line as u32, col as u32)
    }
}

fn floor_char_boundary(s: &str, mut i: usize) -> usize {
    while i > 0 && !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// An attribute with where it stands.
#[derive(Debug, Clone)]
pub(crate) struct XmlAttr {
    pub name: String,
    pub value: String,
    /// Byte offset of the attribute in its file.
    pub start: usize,
    /// Byte offset of the value's first character.
    pub value_start: usize,
    /// Whether the raw text equals the value (no entities), so an offset in
    /// the value is an offset in the file.
    pub verbatim: bool,
}

/// An element with its attributes and child elements.
#[derive(Debug, Clone)]
pub(crate) struct XmlElement {
    pub tag: String,
    pub attrs: Vec<XmlAttr>,
    pub children: Vec<XmlElement>,
    pub file: usize,
    pub start: usize,
}

impl XmlElement {
    pub fn attr(&self, name: &str) -> Option<&XmlAttr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    pub fn attr_value(&self, name: &str) -> Option<&str> {
        self.attr(name).map(|a| a.value.as_str())
    }
}

/// One `<BehaviorTree ID="...">`.
#[derive(Debug)]
pub(crate) struct TreeDef {
    pub id: String,
    pub element: XmlElement,
}

/// Everything read from a tree file and its includes.
#[derive(Debug, Default)]
pub struct TreeDocument {
    pub(crate) sources: Vec<SourceFile>,
    pub(crate) trees: Vec<TreeDef>,
    pub(crate) models: Vec<XmlElement>,
    pub(crate) main_tree: Option<String>,
    /// Problems found while reading; the document is usable only without them.
    pub(crate) diagnostics: Vec<Diagnostic>,
}

impl TreeDocument {
    /// Reads a file and everything it includes.
    pub fn from_file(path: &Path) -> Self {
        let mut doc = TreeDocument::default();
        let mut seen = HashSet::new();
        doc.read_file(path, true, &mut seen, None);
        doc
    }

    /// Reads XML given as text; includes resolve relative to `base_dir`.
    pub fn from_str(xml: &str, name: &str, base_dir: &Path) -> Self {
        let mut doc = TreeDocument::default();
        let mut seen = HashSet::new();
        doc.read_text(
            PathBuf::from(name),
            xml.to_string(),
            base_dir,
            true,
            &mut seen,
        );
        doc
    }

    /// The IDs of every `<BehaviorTree>`, in file order.
    pub fn tree_ids(&self) -> impl Iterator<Item = &str> {
        self.trees.iter().map(|t| t.id.as_str())
    }

    /// The `main_tree_to_execute` of the top file, if it names one.
    pub fn main_tree(&self) -> Option<&str> {
        self.main_tree.as_deref()
    }

    /// Problems found while reading.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }

    pub(crate) fn tree(&self, id: &str) -> Option<&TreeDef> {
        self.trees.iter().find(|t| t.id == id)
    }

    pub(crate) fn diag_at(
        &self,
        file: usize,
        byte: usize,
        node: Option<&str>,
        message: impl Into<String>,
    ) -> Diagnostic {
        let (path, (line, column)) = match self.sources.get(file) {
            Some(s) => (s.path.clone(), s.line_col(byte)),
            None => (PathBuf::from("<unknown>"), (1, 1)),
        };
        Diagnostic {
            file: path,
            line,
            column,
            node: node.map(str::to_string),
            message: message.into(),
        }
    }

    fn push_file_error(&mut self, path: &Path, message: String) {
        self.diagnostics.push(Diagnostic {
            file: path.to_path_buf(),
            line: 1,
            column: 1,
            node: None,
            message,
        });
    }

    fn read_file(
        &mut self,
        path: &Path,
        top: bool,
        seen: &mut HashSet<PathBuf>,
        included_from: Option<(usize, usize)>,
    ) {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                let message = format!("cannot read {}: {e}", path.display());
                match included_from {
                    Some((file, byte)) => {
                        let d = self.diag_at(file, byte, Some("include"), message);
                        self.diagnostics.push(d);
                    }
                    None => self.push_file_error(path, message),
                }
                return;
            }
        };
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        self.read_text(path.to_path_buf(), text, &base, top, seen);
    }

    fn read_text(
        &mut self,
        path: PathBuf,
        text: String,
        base_dir: &Path,
        top: bool,
        seen: &mut HashSet<PathBuf>,
    ) {
        let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        seen.insert(key);
        let file = self.sources.len();
        self.sources.push(SourceFile { path, text });
        let parsed = {
            let source = &self.sources[file];
            roxmltree::Document::parse(&source.text)
                .map(|d| convert(d.root_element(), file))
                .map_err(|e| (e.pos(), e.to_string()))
        };
        let root_el = match parsed {
            Ok(el) => el,
            Err((pos, message)) => {
                let d = Diagnostic {
                    file: self.sources[file].path.clone(),
                    line: pos.row,
                    column: pos.col,
                    node: None,
                    message: format!("the XML is malformed: {message}"),
                };
                self.diagnostics.push(d);
                return;
            }
        };
        let mut includes = Vec::new();
        let mut diags = Vec::new();
        let diag = |el: &XmlElement, node: Option<&str>, msg: String| {
            (el.file, el.start, node.map(str::to_string), msg)
        };
        if root_el.tag != "root" {
            diags.push(diag(
                &root_el,
                None,
                format!(
                    "the top element is <{}>; expected <root BTCPP_format=\"4\">",
                    root_el.tag
                ),
            ));
        }
        if let Some(format) = root_el.attr_value("BTCPP_format") {
            if format.trim() != "4" {
                diags.push(diag(
                    &root_el,
                    None,
                    format!("BTCPP_format=\"{format}\" is not supported; handsight reads format 4"),
                ));
            }
        }
        for a in &root_el.attrs {
            if !matches!(a.name.as_str(), "BTCPP_format" | "main_tree_to_execute") {
                diags.push((
                    file,
                    a.start,
                    None,
                    format!(
                        "unknown attribute '{}' of <root>; expected BTCPP_format or main_tree_to_execute",
                        a.name
                    ),
                ));
            }
        }
        if top {
            self.main_tree = root_el
                .attr_value("main_tree_to_execute")
                .map(str::to_string);
        }
        for child in root_el.children {
            match child.tag.as_str() {
                "BehaviorTree" => match child.attr_value("ID").map(str::to_string) {
                    Some(id) if !id.trim().is_empty() => {
                        if self.trees.iter().any(|t| t.id == id) {
                            diags.push(diag(
                                &child,
                                Some(&id),
                                format!("a second <BehaviorTree ID=\"{id}\">; IDs must be unique"),
                            ));
                        } else {
                            self.trees.push(TreeDef { id, element: child });
                        }
                    }
                    _ => diags.push(diag(&child, None, "a <BehaviorTree> needs a non-empty ID".to_string())),
                },
                "TreeNodesModel" => self.models.extend(child.children),
                "include" => {
                    if child.attr("ros_pkg").is_some() {
                        diags.push(diag(
                            &child,
                            Some("include"),
                            "include ros_pkg=... needs ROS package lookup, which handsight does not do; use a path relative to this file".to_string(),
                        ));
                        continue;
                    }
                    match child.attr_value("path") {
                        Some(p) => includes.push((base_dir.join(p), child.file, child.start)),
                        None => diags.push(diag(&child, Some("include"), "an <include> needs a path".to_string())),
                    }
                }
                other => diags.push(diag(
                    &child,
                    None,
                    format!("unexpected <{other}> in <root>; expected <BehaviorTree>, <TreeNodesModel> or <include>"),
                )),
            }
        }
        for (f, b, node, msg) in diags {
            let d = self.diag_at(f, b, node.as_deref(), msg);
            self.diagnostics.push(d);
        }
        for (path, from_file, from_byte) in includes {
            let key = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
            if seen.contains(&key) {
                let d = self.diag_at(
                    from_file,
                    from_byte,
                    Some("include"),
                    format!("{} is included twice (or includes itself)", path.display()),
                );
                self.diagnostics.push(d);
                continue;
            }
            self.read_file(&path, false, seen, Some((from_file, from_byte)));
        }
    }
}

fn convert(node: roxmltree::Node<'_, '_>, file: usize) -> XmlElement {
    let text = node.document().input_text();
    XmlElement {
        tag: node.tag_name().name().to_string(),
        attrs: node
            .attributes()
            .map(|a| {
                let range = a.range_value();
                XmlAttr {
                    name: a.name().to_string(),
                    value: a.value().to_string(),
                    start: a.range().start,
                    value_start: range.start,
                    verbatim: text.get(range.clone()) == Some(a.value()),
                }
            })
            .collect(),
        children: node
            .children()
            .filter(|c| c.is_element())
            .map(|c| convert(c, file))
            .collect(),
        file,
        start: node.range().start,
    }
}
