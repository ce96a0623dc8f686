//! Planning speed: a zig-zag path over one arm's region past three
//! collision regions (lift profile, gap passes, sampling and the parry
//! check), the same without gap passes, and a bimanual grasp synthesis.
//!
//! `cargo bench -p handsight-planning --bench zigzag -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use handsight_planning::{
    plan_zigzag, synthesize_bimanual_grasp, Arm, CollisionRegion, PlanningConfig, VoxelMap,
};
use nalgebra::Point3;

fn bench(c: &mut Criterion) {
    let cfg = PlanningConfig::default();
    let map = VoxelMap::new(&cfg.map, &cfg.hand).unwrap();
    let region = map.arm_region(Arm::Right);
    let boxes = [
        ([0.45, -0.30], 0.08),
        ([0.60, -0.15], 0.12),
        ([0.75, -0.32], 0.05),
    ];
    let regions: Vec<CollisionRegion> = boxes
        .iter()
        .map(|(xy, h)| CollisionRegion {
            min_m: Point3::new(xy[0] - 0.05, xy[1] - 0.04, 0.0),
            max_m: Point3::new(xy[0] + 0.05, xy[1] + 0.04, *h),
            object: None,
        })
        .collect();
    c.bench_function("zigzag_plan_3_regions", |b| {
        b.iter(|| black_box(plan_zigzag(&region, &cfg, black_box(&regions)).unwrap()))
    });
    let mut no_gaps = cfg.clone();
    no_gaps.zigzag.gap_pass_rounds = 0;
    c.bench_function("zigzag_plan_3_regions_no_gap_passes", |b| {
        b.iter(|| black_box(plan_zigzag(&region, &no_gaps, black_box(&regions)).unwrap()))
    });
    c.bench_function("zigzag_plan_empty", |b| {
        b.iter(|| black_box(plan_zigzag(&region, &cfg, &[]).unwrap()))
    });
    let cloud: Vec<Point3<f64>> = (0..36)
        .flat_map(|i| {
            let a = i as f64 * std::f64::consts::PI / 18.0;
            (0..6)
                .map(move |k| Point3::new(0.6 + 0.035 * a.cos(), 0.035 * a.sin(), 0.02 * k as f64))
        })
        .collect();
    c.bench_function("grasp_synthesis_cylinder_216_points", |b| {
        b.iter(|| {
            black_box(synthesize_bimanual_grasp(black_box(&cloud), &regions, 0.0, &cfg).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
