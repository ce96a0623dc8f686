//! Map integration speed: one time step of both hands (2 x 44 skin cells,
//! every cell's proximity ray with no detection, so each frees the full
//! d_max, a few contact points, and both hands' swept boxes) into the
//! default 60 x 80 x 15 cm map at 2 cm.
//!
//! `cargo bench -p handsight-planning --bench voxel_map -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use handsight_planning::{HandSweep, PlanningConfig, ProximityRay, TactileFrame, VoxelMap};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// 44 cells on the hand box: 16 on the palm (+x), 16 on the back (-x),
/// 6 on each side (+-y), as (position, outward normal) in the hand frame.
fn cells(h: [f64; 3]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let mut out = Vec::new();
    for sx in [1.0, -1.0] {
        for i in 0..4 {
            for k in 0..4 {
                let y = h[1] * (-0.75 + 0.5 * i as f64);
                let z = h[2] * (-0.75 + 0.5 * k as f64);
                out.push((Vector3::new(sx * h[0], y, z), Vector3::new(sx, 0.0, 0.0)));
            }
        }
    }
    for sy in [1.0, -1.0] {
        for i in 0..2 {
            for k in 0..3 {
                let x = h[0] * (-0.5 + i as f64);
                let z = h[2] * (-0.66 + 0.66 * k as f64);
                out.push((Vector3::new(x, sy * h[1], z), Vector3::new(0.0, sy, 0.0)));
            }
        }
    }
    assert_eq!(out.len(), 44);
    out
}

/// A hand frame at `pose`, having moved `step` since the last frame.
fn hand_frame(
    pose: &Isometry3<f64>,
    step: &Vector3<f64>,
    cells: &[(Vector3<f64>, Vector3<f64>)],
) -> TactileFrame {
    let rays = cells
        .iter()
        .map(|(p, n)| ProximityRay {
            origin: pose * Point3::from(*p),
            direction: pose.rotation * n,
            hit_distance_m: None,
        })
        .collect();
    let from = Isometry3::from_parts(
        Translation3::from(pose.translation.vector - step),
        pose.rotation,
    );
    TactileFrame {
        // Four cells touching something ahead of the palm.
        contacts: cells[..4]
            .iter()
            .map(|(p, _)| pose * Point3::from(*p) + Vector3::new(0.001, 0.0, 0.0))
            .collect(),
        rays,
        sweep: Some(HandSweep { from, to: *pose }),
    }
}

/// A second of both hands sweeping their lanes at 2.5 cm/s, 100 frames.
fn frames(cfg: &PlanningConfig) -> Vec<[TactileFrame; 2]> {
    let c = cells(cfg.hand.half_extents_m);
    let step = Vector3::new(0.00025, 0.0, 0.0);
    (0..100)
        .map(|k| {
            let x = 0.40 + k as f64 * step.x;
            let left =
                Isometry3::from_parts(Translation3::new(x, 0.2, 0.085), UnitQuaternion::identity());
            let right = Isometry3::from_parts(
                Translation3::new(x, -0.2, 0.085),
                UnitQuaternion::identity(),
            );
            [hand_frame(&left, &step, &c), hand_frame(&right, &step, &c)]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let cfg = PlanningConfig::default();
    let frames = frames(&cfg);
    let mut map = VoxelMap::new(&cfg.map, &cfg.hand).unwrap();
    let updates: usize = frames
        .iter()
        .map(|f| map.integrate(f).unwrap().voxel_updates)
        .sum();
    let per_frame = updates as f64 / frames.len() as f64;
    eprintln!("voxel updates per frame (2 x 44 cells): {per_frame:.1}");

    // The machine is shared, so wall time includes waiting for a core.
    // Linux's per-thread scheduler statistics give the CPU time actually
    // spent, which is what "frames per second on one core" asks for.
    let on_cpu_ns = || {
        std::fs::read_to_string("/proc/thread-self/schedstat")
            .ok()
            .and_then(|s| s.split_whitespace().next()?.parse::<u64>().ok())
    };
    let n = 200_000;
    let (cpu0, wall0) = (on_cpu_ns(), std::time::Instant::now());
    for k in 0..n {
        black_box(map.integrate(black_box(&frames[k % frames.len()])).unwrap());
    }
    let wall_ns = wall0.elapsed().as_nanos() as f64 / n as f64;
    if let (Some(a), Some(b)) = (cpu0, on_cpu_ns()) {
        let cpu_ns = (b - a) as f64 / n as f64;
        eprintln!(
            "{n} frames: {cpu_ns:.0} ns on-CPU per frame ({:.0} frames/s, {:.1} M voxel updates/s per core), {wall_ns:.0} ns wall",
            1e9 / cpu_ns,
            per_frame * 1e3 / cpu_ns
        );
    }

    let mut g = c.benchmark_group("map_integrate");
    g.throughput(Throughput::Elements(1));
    let mut i = 0;
    g.bench_function("frames_2x44_cells", |b| {
        b.iter(|| {
            i = (i + 1) % frames.len();
            black_box(map.integrate(black_box(&frames[i])).unwrap())
        })
    });
    g.finish();

    let mut g = c.benchmark_group("map_integrate_voxel_updates");
    g.throughput(Throughput::Elements(per_frame.round() as u64));
    g.bench_function("frames_2x44_cells", |b| {
        b.iter(|| {
            i = (i + 1) % frames.len();
            black_box(map.integrate(black_box(&frames[i])).unwrap())
        })
    });
    g.finish();

    // The two parts on their own: 88 rays, and two swept hand boxes.
    let rays_only: Vec<[TactileFrame; 2]> = frames
        .iter()
        .map(|f| f.clone().map(|h| TactileFrame { sweep: None, ..h }))
        .collect();
    let sweeps_only: Vec<[TactileFrame; 2]> = frames
        .iter()
        .map(|f| {
            f.clone().map(|h| TactileFrame {
                rays: Vec::new(),
                contacts: Vec::new(),
                ..h
            })
        })
        .collect();
    let mut g = c.benchmark_group("map_integrate_parts");
    g.throughput(Throughput::Elements(1));
    g.bench_function("rays_88", |b| {
        b.iter(|| {
            i = (i + 1) % frames.len();
            black_box(map.integrate(black_box(&rays_only[i])).unwrap())
        })
    });
    g.bench_function("sweeps_2", |b| {
        b.iter(|| {
            i = (i + 1) % frames.len();
            black_box(map.integrate(black_box(&sweeps_only[i])).unwrap())
        })
    });
    g.finish();

    // A fresh map each time: every voxel the frame touches is still unknown.
    let mut g = c.benchmark_group("map_integrate_fresh");
    g.throughput(Throughput::Elements(1));
    g.bench_function("first_frame_2x44_cells", |b| {
        b.iter_batched_ref(
            || VoxelMap::new(&cfg.map, &cfg.hand).unwrap(),
            |m| black_box(m.integrate(&frames[0]).unwrap()),
            criterion::BatchSize::SmallInput,
        )
    });
    g.finish();

    let mut g = c.benchmark_group("map_queries");
    g.bench_function("coverage_one_arm", |b| {
        b.iter(|| black_box(map.coverage(handsight_planning::Arm::Left)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
