//! A wrong tree gets an error naming the file, line and column, the node,
//! and what was expected (BT.CPP `gtest_factory.cpp` "WrongNode",
//! "SubTreeNotFound", "Recursive", and the "Error at line N" messages).

mod common;

use std::path::Path;

use common::*;
use handsight_behaviors::tree::{Diagnostic, PortSpec, Registry, TreeDocument};

fn problems(reg: &Registry, xml: &str) -> Vec<Diagnostic> {
    let doc = TreeDocument::from_str(xml, "test.xml", Path::new("."));
    reg.check(&doc)
}

fn one(reg: &Registry, xml: &str) -> Diagnostic {
    let p = problems(reg, xml);
    assert_eq!(p.len(), 1, "{p:#?}");
    p.into_iter().next().unwrap()
}

#[test]
fn unknown_node_lists_close_matches_with_line_and_column() {
    let reg = Registry::with_builtins();
    let xml = "<root BTCPP_format=\"4\">\n  <BehaviorTree ID=\"Main\">\n    <Sequnce>\n      <AlwaysSuccess/>\n    </Sequnce>\n  </BehaviorTree>\n</root>";
    let d = one(&reg, xml);
    assert_eq!((d.line, d.column), (3, 5));
    assert_eq!(d.node.as_deref(), Some("Sequnce"));
    assert!(
        d.message.contains("did you mean 'Sequence'"),
        "{}",
        d.message
    );
    assert!(d
        .to_string()
        .starts_with("test.xml:3:5: node 'Sequnce': unknown node ID"));
}

#[test]
fn unknown_and_missing_ports() {
    let reg = Registry::with_builtins();
    let p = problems(&reg, &doc(r#"<Sleep msecs="10"/>"#));
    assert_eq!(p.len(), 2, "{p:#?}");
    assert!(
        p.iter().any(|d| d.message.contains("unknown port 'msecs'")
            && d.message.contains("did you mean 'msec'")),
        "{p:#?}"
    );
    assert!(
        p.iter().any(
            |d| d.message.contains("missing port 'msec'") && d.message.contains("milliseconds")
        ),
        "{p:#?}"
    );
    let d = one(
        &reg,
        &doc(r#"<RetryUntilSuccessful><AlwaysSuccess/></RetryUntilSuccessful>"#),
    );
    assert!(d.message.contains("missing port 'num_attempts'"), "{d}");
}

#[test]
fn bad_literals_name_port_type_and_range() {
    let reg = Registry::with_builtins();
    let d = one(&reg, &doc(r#"<Sleep msec="-5"/>"#));
    assert!(
        d.message.contains("port 'msec'") && d.message.contains("negative"),
        "{d}"
    );
    let d = one(
        &reg,
        &doc(r#"<RunOnce then_skip="maybe"><AlwaysSuccess/></RunOnce>"#),
    );
    assert!(d.message.contains("boolean"), "{d}");
}

#[test]
fn wrong_number_of_children() {
    let reg = Registry::with_builtins();
    let d = one(
        &reg,
        &doc("<Inverter><AlwaysSuccess/><AlwaysFailure/></Inverter>"),
    );
    assert!(d.message.contains("exactly 1 child, it has 2"), "{d}");
    let d = one(&reg, &doc("<IfThenElse><AlwaysSuccess/></IfThenElse>"));
    assert!(d.message.contains("2 to 3 children"), "{d}");
    let d = one(
        &reg,
        &doc("<AlwaysSuccess><AlwaysFailure/></AlwaysSuccess>"),
    );
    assert!(d.message.contains("no children"), "{d}");
}

#[test]
fn recursive_and_missing_subtrees() {
    let reg = Registry::with_builtins();
    let xml = r#"<root BTCPP_format="4">
      <BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>
      <BehaviorTree ID="B"><Sequence><SubTree ID="A"/></Sequence></BehaviorTree>
    </root>"#;
    let p = problems(&reg, xml);
    assert!(!p.is_empty());
    assert!(
        p.iter().all(|d| d.message.contains("recursive subtree")),
        "{p:#?}"
    );
    let d = one(
        &reg,
        &doc(r#"<SubTree ID="Serch"/>"#).replace(
            "</root>",
            r#"<BehaviorTree ID="Search"><AlwaysSuccess/></BehaviorTree></root>"#,
        ),
    );
    assert!(d.message.contains("did you mean 'Search'"), "{d}");
}

#[test]
fn script_syntax_error_points_into_the_attribute() {
    let reg = Registry::with_builtins();
    let xml = "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n<Script code=\"a := (1 + \"/>\n</BehaviorTree>\n</root>";
    let d = one(&reg, xml);
    assert_eq!(d.line, 3);
    assert!(
        d.column > 14,
        "the column is inside the code, got {}",
        d.column
    );
    assert!(d.message.contains("script syntax error"), "{d}");
    let d = one(&reg, &doc(r#"<AlwaysSuccess _skipIf="x =="/>"#));
    assert!(d.message.contains("_skipIf"), "{d}");
}

#[test]
fn malformed_xml_and_wrong_format() {
    let reg = Registry::with_builtins();
    let d = one(
        &reg,
        "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n<Sequence>\n</BehaviorTree></root>",
    );
    assert!(d.message.contains("malformed"), "{d}");
    assert!(d.line >= 3);
    let d = one(
        &reg,
        r#"<root BTCPP_format="3"><BehaviorTree ID="M"><AlwaysSuccess/></BehaviorTree></root>"#,
    );
    assert!(d.message.contains("format 4"), "{d}");
}

#[test]
fn check_reports_every_problem_at_once() {
    let reg = Registry::with_builtins();
    let xml =
        doc(r#"<Sequence><Sleep/><Foo/><Timeout msec="x"><AlwaysSuccess/></Timeout></Sequence>"#);
    let p = problems(&reg, &xml);
    assert_eq!(p.len(), 3, "{p:#?}");
}

#[test]
fn tree_nodes_model_is_checked_against_the_registry() {
    let mut reg = Registry::with_builtins();
    reg.register_sync_action(
        "Push",
        vec![PortSpec::input::<f64>("distance_m", "push distance, m")],
        "pushes",
        |_| Ok(|_: &mut handsight_behaviors::tree::TickCtx<'_>| Ok(true)),
    )
    .unwrap();
    let good = r#"<root BTCPP_format="4">
      <BehaviorTree ID="M"><Push distance_m="0.05"/></BehaviorTree>
      <TreeNodesModel>
        <Action ID="Push"><input_port name="distance_m" type="double">push distance</input_port></Action>
      </TreeNodesModel></root>"#;
    assert!(problems(&reg, good).is_empty());
    let bad = good
        .replace("<input_port name", "<output_port name")
        .replace("</input_port>", "</output_port>")
        .replace("<Action ID=\"Push\">", "<Condition ID=\"Push\">")
        .replace("</Action>", "</Condition><Action ID=\"Grasp\"/>");
    let p = problems(&reg, &bad);
    let text: Vec<String> = p.iter().map(|d| d.message.clone()).collect();
    assert_eq!(p.len(), 3, "{text:#?}");
    assert!(text.iter().any(|m| m.contains("registered as a Action")));
    assert!(text.iter().any(|m| m.contains("output_port")));
    assert!(text.iter().any(|m| m.contains("'Grasp'")));
}

#[test]
fn groot_explicit_syntax_loads() {
    let reg = Registry::with_builtins();
    let xml = doc(
        r#"<Control ID="Sequence" name="seq"><Action ID="Sleep" msec="0"/><Condition ID="ScriptCondition" code="true"/></Control>"#,
    );
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(
        tick_at(&mut tree, 0),
        handsight_behaviors::tree::NodeStatus::Success
    );
    let p = problems(
        &reg,
        &doc(r#"<Decorator ID="Sequence"><AlwaysSuccess/></Decorator>"#),
    );
    assert!(
        p[0].message.contains("is a Control, not a Decorator"),
        "{p:#?}"
    );
}

#[test]
fn unreadable_file_is_named() {
    let reg = Registry::with_builtins();
    let err = reg
        .create_tree_from_file(Path::new("/nonexistent/tree.xml"), None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("/nonexistent/tree.xml") && err.contains("cannot read"),
        "{err}"
    );
}
