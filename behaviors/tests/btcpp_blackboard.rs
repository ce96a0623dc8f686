//! Blackboard and subtree cases from BehaviorTree.CPP's
//! `tests/gtest_blackboard.cpp` and `tests/gtest_subtree.cpp`.

mod common;

use std::path::Path;

use common::*;
use handsight_behaviors::tree::{NodeStatus, PortSpec, PortType, Registry, Value};

use NodeStatus::Success;

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(name)
}

/// BT.CPP `SubTree.SubtreePlusA/B` and `BlackboardTest.RootBlackboard`:
/// explicit remapping, literals, `_autoremap`, private `_keys`, `@root`,
/// isolation of an unmapped subtree, and `<include>`.
#[test]
fn subtree_remapping_autoremap_and_isolation() {
    let reg = Registry::with_builtins();
    let mut tree = reg
        .create_tree_from_file(&fixture("subtrees.xml"), None)
        .unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    let bb = tree.blackboard();
    assert_eq!(bb.get("answer"), Some(Value::str("cup-3")));
    assert_eq!(
        bb.get("speed"),
        Some(Value::Int(20)),
        "autoremap writes the parent's entry"
    );
    assert_eq!(bb.get("_local"), None, "private keys stay in the subtree");
    assert_eq!(bb.get("root_seen"), Some(Value::Bool(true)));
    assert_eq!(bb.get("object"), None);
}

/// BT.CPP `recursivelyCreateSubtree` sets a SubTree's literal attributes
/// with autoremapping off: under `_autoremap="true"` a literal `hand="left"`
/// stays in the subtree (two subtrees with different literals see their own)
/// and never overwrites the parent's entry of the same name.
#[test]
fn subtree_literals_stay_local_under_autoremap() {
    let xml = r#"
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Script code=" hand:='parent' "/>
      <SubTree ID="ArmA" _autoremap="true" hand="left"/>
      <SubTree ID="ArmB" hand="right" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="ArmA">
    <Script code=" a_seen:=hand "/>
  </BehaviorTree>
  <BehaviorTree ID="ArmB">
    <Script code=" b_seen:=hand "/>
  </BehaviorTree>
</root>"#;
    let reg = Registry::with_builtins();
    let mut tree = reg.create_tree_from_text(xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    let bb = tree.blackboard();
    assert_eq!(
        bb.get("hand"),
        Some(Value::str("parent")),
        "a literal must not leak into the parent"
    );
    // `a_seen` and `b_seen` are autoremapped into the parent's scope.
    assert_eq!(bb.get("a_seen"), Some(Value::str("left")));
    assert_eq!(bb.get("b_seen"), Some(Value::str("right")));
}

fn typed_registry() -> Registry {
    let mut reg = Registry::with_builtins();
    reg.register_sync_action(
        "SetInt",
        vec![PortSpec::output::<i64>("out", "an integer")],
        "writes 42",
        |_| {
            Ok(|ctx: &mut handsight_behaviors::tree::TickCtx<'_>| {
                ctx.set_output("out", 42i64)?;
                Ok(true)
            })
        },
    )
    .unwrap();
    reg.register_sync_action(
        "ReadBool",
        vec![PortSpec::input::<bool>("flag", "a boolean")],
        "reads a bool",
        |_| Ok(|ctx: &mut handsight_behaviors::tree::TickCtx<'_>| ctx.input::<bool>("flag")),
    )
    .unwrap();
    reg.register_sync_action(
        "ReadDouble",
        vec![PortSpec::input::<f64>("value", "a real number, m")],
        "reads a real",
        |_| {
            Ok(|ctx: &mut handsight_behaviors::tree::TickCtx<'_>| {
                Ok(ctx.input::<f64>("value")? > 1.0)
            })
        },
    )
    .unwrap();
    reg
}

/// BT.CPP `BlackboardTest.CheckTypeSafety` / `MismatchingTypes`: two ports of
/// different types on one entry are refused when the tree loads.
#[test]
fn ports_of_different_types_on_one_entry_fail_to_load() {
    let reg = typed_registry();
    let xml = doc(r#"<Sequence><SetInt out="{k}"/><ReadBool flag="{k}"/></Sequence>"#);
    let err = reg
        .create_tree_from_text(&xml, None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("[k]") && err.contains("int") && err.contains("bool"),
        "{err}"
    );
}

/// BT.CPP `BlackboardTest.SetOutputFromText`: a string converts to the
/// declared type when read; a typed write locks the entry.
#[test]
fn strings_convert_to_declared_types_and_types_lock() {
    let reg = typed_registry();
    let xml = doc(r#"<Sequence>
             <SetBlackboard value="2.5" output_key="v"/>
             <ReadDouble value="{v}"/>
             <SetInt out="{n}"/>
             <Script code="n = '7'"/>
           </Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    assert_eq!(
        tree.blackboard().get("n"),
        Some(Value::Int(7)),
        "'7' converted to the locked int"
    );
    let entry = tree.blackboard().entry("n").unwrap();
    assert_eq!(entry.port_type(), PortType::Int);
    assert!(tree.blackboard().set("n", "seven").is_err());
}

/// BT.CPP `BlackboardTest.IssueSetBlackboard`: SetBlackboard copies another
/// entry with its type.
#[test]
fn set_blackboard_copies_entries() {
    let reg = typed_registry();
    let xml = doc(r#"<Sequence>
             <SetInt out="{a}"/>
             <SetBlackboard value="{a}" output_key="b"/>
           </Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    assert_eq!(tree.blackboard().get("b"), Some(Value::Int(42)));
}

/// BT.CPP `BlackboardTest.GetInputsFromText`: literals are converted when the
/// tree loads, and a bad literal is a load error naming the port.
#[test]
fn bad_literal_is_a_load_error() {
    let reg = typed_registry();
    let err = reg
        .create_tree_from_text(&doc(r#"<ReadDouble value="fast"/>"#), None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("port 'value'") && err.contains("real number"),
        "{err}"
    );
}

/// BT.CPP `BlackboardTest.DefaultPortRemapping` (`{=}`).
#[test]
fn equals_remaps_to_the_port_name() {
    let reg = typed_registry();
    let xml = doc(r#"<Sequence><SetInt out="{=}"/><Script code="ok := out == 42"/></Sequence>"#);
    let mut tree = reg.create_tree_from_text(&xml, None).unwrap();
    assert_eq!(tick_at(&mut tree, 0), Success);
    assert_eq!(tree.blackboard().get("ok"), Some(Value::Bool(true)));
}
