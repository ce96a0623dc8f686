//! Planning speed: a zig-zag path over one arm's region past three
//! collision regions (lift profile, gap passes, sampling and the parry
//! check), the same without gap passes, a bimanual grasp synthesis, and a
//! singulating push's planning for a can hemmed in by two boxes.
//!
//! `cargo bench -p handsight-planning --bench zigzag -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use handsight_planning::{
    plan_singulation, plan_zigzag, synthesize_bimanual_grasp, Arm, CollisionRegion, PlanningConfig,
    SingulationOutcome, SingulationScene, VoxelMap,
};
use nalgebra::{Point3, UnitQuaternion};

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
    // The can of planning/tests/singulate.rs, 2.5 cm from two boxes on its
    // +y side: every lateral grasp axis collides; 16 sides, each kept one
    // checked with a grasp synthesis of the moved cloud.
    let can: Vec<Point3<f64>> = cloud
        .iter()
        .map(|p| p + (Point3::new(-0.12, -0.18, 0.0) - Point3::origin()))
        .collect();
    let boxes = [
        CollisionRegion {
            min_m: Point3::new(0.47, -0.122, 0.0),
            max_m: Point3::new(0.54, -0.04, 0.12),
            object: None,
        },
        CollisionRegion {
            min_m: Point3::new(0.38, -0.122, 0.0),
            max_m: Point3::new(0.50, 0.08, 0.26),
            object: None,
        },
    ];
    let scene = SingulationScene {
        cloud: &can,
        grasp_obstacles: &boxes,
        hand_obstacles: [&boxes, &boxes],
        hands_m: [Point3::new(0.3, 0.25, 0.085), Point3::new(0.3, -0.3, 0.085)],
        hand_rotations: [UnitQuaternion::identity(); 2],
        table_z_m: 0.0,
        transit_z_m: 0.3,
        object_area_xy_m: [[0.04, -0.36], [0.58, 0.36]],
        push_distance_m: cfg.push.singulation_push_m,
    };
    assert!(matches!(
        plan_singulation(&scene, &cfg).unwrap(),
        SingulationOutcome::Planned(_)
    ));
    c.bench_function("singulation_hemmed_can_16_sides", |b| {
        b.iter(|| black_box(plan_singulation(black_box(&scene), &cfg).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
