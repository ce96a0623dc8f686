//! Grasp force allocation: cold (build and solve) and updated (update the
//! wrench and solve), exact cones against an inscribed 8-sided pyramid.

#[path = "../tests/common/mod.rs"]
mod common;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use handsight_control::{
    AllocationConfig, AllocationOutcome, ForceAllocator, FrictionModel, GraspProblem,
};
use handsight_robot::Wrench;
use nalgebra::Vector3;

const CONTACTS: [usize; 6] = [2, 4, 8, 16, 44, 88];

fn problem(contacts: usize, friction_model: FrictionModel) -> GraspProblem {
    // Two contacts on one line hold only a load with no moment about it.
    let mut problem = if contacts == 2 {
        common::antipodal(1.5 * 0.3 * 9.81, 0.5)
    } else {
        common::two_hand_box(contacts)
    };
    problem.friction_model = friction_model;
    problem
}

fn bench(c: &mut Criterion) {
    let config = AllocationConfig::default();
    for (name, model) in [
        ("cone", FrictionModel::Cone),
        ("pyramid8", FrictionModel::Pyramid { sides: 8 }),
    ] {
        let mut cold = c.benchmark_group(format!("force_allocation/{name}/cold"));
        for &n in &CONTACTS {
            let problem = problem(n, model);
            let check = ForceAllocator::solve_once(&problem, &config).unwrap();
            assert!(
                matches!(check.outcome, AllocationOutcome::Solved(_)),
                "{n}: {check:?}"
            );
            cold.bench_with_input(BenchmarkId::from_parameter(n), &problem, |b, problem| {
                b.iter(|| ForceAllocator::solve_once(problem, &config).unwrap())
            });
        }
        cold.finish();

        let mut updated = c.benchmark_group(format!("force_allocation/{name}/updated"));
        for &n in &CONTACTS {
            let problem = problem(n, model);
            let mut allocator = ForceAllocator::new(&problem, &config).unwrap();
            let wrenches = [
                problem.external_wrench,
                problem.external_wrench
                    + Wrench::new(Vector3::new(0.2, -0.1, -0.5), Vector3::zeros()),
            ];
            let mut k = 0;
            updated.bench_function(BenchmarkId::from_parameter(n), |b| {
                b.iter(|| {
                    k ^= 1;
                    allocator.update_wrench(&wrenches[k]).unwrap();
                    allocator.solve()
                })
            });
        }
        updated.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
