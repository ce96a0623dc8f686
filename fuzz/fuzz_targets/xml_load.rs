//! Fuzzes the tree loader: any text must load or give diagnostics, never
//! panic; a tree that loads must tick and halt without panicking.
#![no_main]

use std::path::Path;
use std::time::Duration;

use handsight_behaviors::tree::{Blackboard, Registry, TreeDocument};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let registry = Registry::with_builtins();
    // Includes resolve to a directory that does not exist: no file is read.
    let doc = TreeDocument::from_str(text, "fuzz.xml", Path::new("/nonexistent"));
    let _ = registry.check(&doc);
    if let Ok(mut tree) = registry.create_tree(&doc, None, Blackboard::new_root()) {
        for k in 0..8 {
            tree.set_time(Duration::from_millis(10 * k));
            if tree.tick_once().is_err() {
                break;
            }
        }
        let _ = tree.halt();
    }
});
