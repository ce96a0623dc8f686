//! One admittance step (6 axes, gravity compensation, filter, clamps).

use criterion::{criterion_group, criterion_main, Criterion};
use handsight_control::{Admittance, AdmittanceConfig, AdmittanceInput, ToolGravity, WrenchSource};
use handsight_robot::{Twist, Wrench};
use nalgebra::{UnitQuaternion, Vector3};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let config = AdmittanceConfig {
        wrench_source: WrenchSource::Blend { skin_weight: 0.5 },
        ..Default::default()
    };
    let mut admittance = Admittance::new(config).unwrap();
    let orientation = UnitQuaternion::from_euler_angles(0.1, -0.4, 0.3);
    let mut input = AdmittanceInput::at_rest(0.01);
    input.world_from_hand = orientation;
    input.wrist_wrench = Some(
        ToolGravity::default().wrench_in_sensor(&orientation)
            + Wrench::new(Vector3::new(0.5, -0.2, 1.0), Vector3::new(0.01, 0.0, -0.02)),
    );
    input.skin_wrench = Some(Wrench::new(Vector3::new(0.4, -0.1, 0.9), Vector3::zeros()));
    input.reference_twist = Twist::new(Vector3::new(0.02, 0.0, 0.0), Vector3::zeros());
    c.bench_function("admittance/step", |b| {
        b.iter(|| admittance.step(black_box(&input)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
