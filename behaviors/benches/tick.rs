//! Ticking a 1,000-node tree, and loading a 10,000-node XML file.
//!
//! `cargo bench -p handsight-behaviors --bench tick`
//!
//! The tick bench reports throughput in visited nodes: criterion's
//! "elements/s" is node visits per second, so ns per visited node is its
//! inverse.

use std::time::Duration;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use handsight_behaviors::tree::Registry;

mod support;

fn registry() -> Registry {
    let mut reg = Registry::with_builtins();
    support::register(&mut reg);
    reg
}

fn tick_1000_nodes(c: &mut Criterion) {
    let reg = registry();
    let mut tree = reg
        .create_tree_from_text(&support::tree_xml(77), None)
        .unwrap();
    // Average visits per tick over a long run (visits vary from tick to tick).
    let mut t = 0u64;
    let start = tree.node_ticks();
    for _ in 0..10_000 {
        t += 10;
        tree.set_time(Duration::from_millis(t));
        tree.tick_once().unwrap();
    }
    let visits_per_tick = (tree.node_ticks() - start) / 10_000;
    println!(
        "tree: {} nodes, {visits_per_tick} node visits per tick on average",
        tree.node_count()
    );
    let mut group = c.benchmark_group("tick");
    group.throughput(Throughput::Elements(visits_per_tick));
    group.bench_function("1000_nodes", |b| {
        b.iter(|| {
            t += 10;
            tree.set_time(Duration::from_millis(t));
            black_box(tree.tick_once().unwrap())
        })
    });
    group.finish();
}

fn load_10000_nodes(c: &mut Criterion) {
    let reg = registry();
    let xml = support::tree_xml(770);
    let nodes = reg.create_tree_from_text(&xml, None).unwrap().node_count();
    println!("xml: {} bytes, {nodes} nodes", xml.len());
    let mut group = c.benchmark_group("load");
    group.sample_size(20);
    group.bench_function("10000_nodes", |b| {
        b.iter(|| black_box(reg.create_tree_from_text(&xml, None).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, tick_1000_nodes, load_10000_nodes);
criterion_main!(benches);
