//! The retrieval tree loads with the task nodes, carries a TreeNodesModel
//! for every one of them (what Groot2 reads), and a task node ticked
//! outside a mission says so instead of panicking.

use std::path::PathBuf;

use handsight_behaviors::tasks::register_task_nodes;
use handsight_behaviors::tree::{Registry, TreeDocument};

fn retrieve_xml() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../configs/trees/retrieve.xml")
}

fn registry() -> Registry {
    let mut r = Registry::with_builtins();
    register_task_nodes(&mut r);
    r
}

#[test]
fn the_retrieval_tree_checks_clean_and_models_every_task_node() {
    let r = registry();
    let doc = TreeDocument::from_file(&retrieve_xml());
    let problems = r.check(&doc);
    assert!(problems.is_empty(), "{problems:?}");
    let text = std::fs::read_to_string(retrieve_xml()).unwrap();
    let model = r.tree_nodes_model_xml();
    if std::env::var_os("PRINT_MODELS").is_some() {
        println!("{model}");
    }
    for line in model.lines() {
        assert!(
            text.contains(line.trim()),
            "retrieve.xml's TreeNodesModel lacks: {line}"
        );
    }
    let ids: Vec<_> = r
        .manifests()
        .filter(|m| !m.builtin)
        .map(|m| m.id.to_string())
        .collect();
    assert_eq!(ids, handsight_behaviors::tasks::TASK_NODE_IDS);
}

#[test]
fn a_task_node_outside_a_mission_is_an_error_naming_it() {
    let r = registry();
    let mut tree = r
        .create_tree_from_text(
            r#"<root BTCPP_format="4"><BehaviorTree ID="T"><SearchComplete/></BehaviorTree></root>"#,
            None,
        )
        .unwrap();
    let e = tree.tick_once().unwrap_err().to_string();
    assert!(e.contains("SearchComplete is a mission task node"), "{e}");
}
