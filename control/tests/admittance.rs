//! The admittance law against closed-form responses, and its three uses:
//! free motion, the force-limited push, and grasp closing.

use handsight_control::{
    Admittance, AdmittanceConfig, AdmittanceInput, ClosingPhase, ControlError, ForceLimitedPush,
    GraspClosing, GraspClosingConfig, HandMeasurement, PushConfig, ToolGravity, WrenchSource,
};
use handsight_robot::{Twist, Wrench};
use nalgebra::{UnitQuaternion, Vector3, Vector6};

/// Closed-form step response `e(t)` of `M e'' + D e' + K e = u` from rest.
fn closed_form(mass: f64, damping: f64, stiffness: f64, u: f64, t: f64) -> f64 {
    if stiffness == 0.0 {
        let tau = mass / damping;
        return u / damping * (t - tau * (1.0 - (-t / tau).exp()));
    }
    let w0 = (stiffness / mass).sqrt();
    let zeta = damping / (2.0 * (mass * stiffness).sqrt());
    let static_e = u / stiffness;
    if (zeta - 1.0).abs() < 1e-12 {
        static_e * (1.0 - (-w0 * t).exp() * (1.0 + w0 * t))
    } else if zeta < 1.0 {
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        static_e
            * (1.0 - (-zeta * w0 * t).exp() * ((wd * t).cos() + zeta * w0 / wd * (wd * t).sin()))
    } else {
        let root = w0 * (zeta * zeta - 1.0).sqrt();
        let (r1, r2) = (-zeta * w0 + root, -zeta * w0 - root);
        static_e * (1.0 + (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r1 - r2))
    }
}

/// Six differently tuned axes, limits out of the way, no filter.
fn step_test_config() -> AdmittanceConfig {
    AdmittanceConfig {
        mass_kg: [2.0, 1.0, 3.0],
        inertia_kg_m2: [0.05, 0.02, 0.1],
        stiffness_n_per_m: [200.0, 50.0, 300.0],
        stiffness_nm_per_rad: [0.0, 2.0, 1.0],
        // under-, critically and over-damped; rx has no spring at all.
        damping_ratio: [0.3, 1.0, 2.0, 0.0, 0.5, 1.0],
        min_damping_n_s_per_m: [1e-3; 3],
        min_damping_nm_s_per_rad: [0.4, 1e-3, 1e-3],
        max_linear_speed_m_per_s: 1e3,
        max_angular_speed_rad_per_s: 1e3,
        max_linear_acceleration_m_per_s2: 1e6,
        max_angular_acceleration_rad_per_s2: 1e6,
        wrench_source: WrenchSource::Skin,
        filter_cutoff_hz: f64::INFINITY,
        ..Default::default()
    }
}

/// The largest error against the closed form over 2 s, per axis, as a
/// fraction of the response's scale.
fn step_errors(dt_s: f64) -> [f64; 6] {
    let config = step_test_config();
    let coefficients = config.axis_coefficients();
    let steps = (2.0 / dt_s).round() as usize;
    std::array::from_fn(|axis| {
        let mut admittance = Admittance::new(config.clone()).unwrap();
        let mut w = Vector6::zeros();
        w[axis] = if axis < 3 { 2.0 } else { 0.1 };
        let mut input = AdmittanceInput::at_rest(dt_s);
        input.skin_wrench = Some(Wrench::from_vector(&w));
        let (mass, damping, stiffness) = coefficients[axis];
        let scale = closed_form(mass, damping, stiffness, w[axis], 2.0).abs();
        let mut worst = 0.0_f64;
        for k in 1..=steps {
            admittance.step(&input).unwrap();
            let expected = closed_form(mass, damping, stiffness, w[axis], k as f64 * dt_s);
            worst = worst.max((admittance.deviation()[axis] - expected).abs() / scale);
            // Other axes do not move.
            for other in (0..6).filter(|o| *o != axis) {
                assert_eq!(admittance.deviation()[other], 0.0);
            }
        }
        worst
    })
}

#[test]
fn step_response_of_every_axis_matches_the_closed_form() {
    let coarse = step_errors(0.01);
    let fine = step_errors(0.001);
    for axis in 0..6 {
        assert!(
            coarse[axis] < 2e-3,
            "axis {axis} at 100 Hz: error {}",
            coarse[axis]
        );
        assert!(
            fine[axis] < 2e-5,
            "axis {axis} at 1 kHz: error {}",
            fine[axis]
        );
        // Second order: ten times the rate, about a hundred times less error.
        assert!(
            fine[axis] < coarse[axis] / 50.0,
            "axis {axis}: {} then {}",
            coarse[axis],
            fine[axis]
        );
    }
}

#[test]
fn zero_wrench_means_zero_drift_even_with_tool_gravity_and_rotation() {
    let config = AdmittanceConfig {
        stiffness_n_per_m: [0.0; 3],
        stiffness_nm_per_rad: [0.0; 3],
        ..Default::default()
    };
    let tool = config.tool_gravity.clone();
    let mut admittance = Admittance::new(config).unwrap();
    for k in 0..1000 {
        let t = k as f64 * 0.01;
        let orientation = UnitQuaternion::from_euler_angles(0.8 * t, -0.3 * t, 1.1 * t);
        let mut input = AdmittanceInput::at_rest(0.01);
        input.world_from_hand = orientation;
        // The sensor reads only the tool's weight.
        input.wrist_wrench = Some(tool.wrench_in_sensor(&orientation));
        let twist = admittance.step(&input).unwrap();
        assert!(
            twist.linear.norm() < 1e-12 && twist.angular.norm() < 1e-12,
            "step {k}: {twist:?}"
        );
    }
    assert!(admittance.deviation().norm() < 1e-12);
}

#[test]
fn free_motion_follows_the_path_and_yields_to_contact() {
    let config = AdmittanceConfig::default();
    let mut admittance = Admittance::new(config.clone()).unwrap();
    let path = Twist::new(Vector3::new(0.05, 0.0, 0.0), Vector3::zeros());
    let mut input = AdmittanceInput::at_rest(0.01);
    input.reference_twist = path;
    input.wrist_wrench = Some(ToolGravity::default().wrench_in_sensor(&input.world_from_hand));
    // Reaches the path speed within the acceleration limit, then tracks it.
    let mut previous = Twist::zero();
    for _ in 0..800 {
        let twist = admittance.step(&input).unwrap();
        assert!(
            (twist.linear - previous.linear).norm()
                <= config.max_linear_acceleration_m_per_s2 * 0.01 + 1e-12
        );
        previous = twist;
    }
    assert!((previous.linear - path.linear).norm() < 1e-6);
    // An unexpected 2 N push along -y: the hand yields 2 / 100 = 2 cm.
    input.wrist_wrench = Some(
        input.wrist_wrench.unwrap() + Wrench::new(Vector3::new(0.0, -2.0, 0.0), Vector3::zeros()),
    );
    for _ in 0..1000 {
        admittance.step(&input).unwrap();
    }
    assert!(
        (admittance.deviation()[1] + 0.02).abs() < 1e-4,
        "{}",
        admittance.deviation()[1]
    );
}

#[test]
fn unselected_axes_ignore_the_wrench_and_the_blend_weights_the_sources() {
    let config = AdmittanceConfig {
        selected_axes: [true, false, true, true, true, true],
        wrench_source: WrenchSource::Blend { skin_weight: 0.25 },
        tool_gravity: ToolGravity {
            mass_kg: 0.0,
            ..Default::default()
        },
        filter_cutoff_hz: f64::INFINITY,
        ..Default::default()
    };
    let mut admittance = Admittance::new(config).unwrap();
    let mut input = AdmittanceInput::at_rest(0.01);
    input.wrist_wrench = Some(Wrench::new(Vector3::new(4.0, 4.0, 0.0), Vector3::zeros()));
    input.skin_wrench = Some(Wrench::new(Vector3::new(0.0, 0.0, 8.0), Vector3::zeros()));
    for _ in 0..1000 {
        admittance.step(&input).unwrap();
    }
    let e = admittance.deviation();
    assert!(
        (e[0] - 3.0 / 100.0).abs() < 1e-4,
        "x: 0.75 * 4 N on 100 N/m, got {}",
        e[0]
    );
    assert_eq!(e[1], 0.0);
    assert!(
        (e[2] - 2.0 / 100.0).abs() < 1e-4,
        "z: 0.25 * 8 N on 100 N/m, got {}",
        e[2]
    );
}

#[test]
fn a_parameter_change_never_makes_the_output_jump() {
    let soft = AdmittanceConfig {
        stiffness_n_per_m: [0.0; 3],
        ..Default::default()
    };
    let stiff = AdmittanceConfig {
        stiffness_n_per_m: [5000.0; 3],
        mass_kg: [0.5; 3],
        min_damping_n_s_per_m: [5.0; 3],
        max_linear_speed_m_per_s: 0.02,
        ..Default::default()
    };
    let limit = soft.max_linear_acceleration_m_per_s2 * 0.01 + 1e-12;
    let mut admittance = Admittance::new(soft.clone()).unwrap();
    let mut input = AdmittanceInput::at_rest(0.01);
    input.wrist_wrench = Some(
        ToolGravity::default().wrench_in_sensor(&input.world_from_hand)
            + Wrench::new(Vector3::new(3.0, 0.0, 0.0), Vector3::zeros()),
    );
    let mut previous = Twist::zero();
    for k in 0..400 {
        match k {
            100 => admittance.set_config(stiff.clone()).unwrap(),
            200 => admittance.set_config(soft.clone()).unwrap(),
            300 => {
                input.wrist_wrench =
                    Some(ToolGravity::default().wrench_in_sensor(&input.world_from_hand))
            }
            _ => {}
        }
        let twist = admittance.step(&input).unwrap();
        assert!(
            (twist.linear - previous.linear).norm() <= limit,
            "step {k}: jump {}",
            (twist.linear - previous.linear).norm()
        );
        previous = twist;
    }
    assert!(admittance
        .set_config(AdmittanceConfig {
            mass_kg: [0.0; 3],
            ..soft
        })
        .is_err());
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut admittance = Admittance::new(AdmittanceConfig::default()).unwrap();
    let mut input = AdmittanceInput::at_rest(0.0);
    input.wrist_wrench = Some(Wrench::zero());
    assert!(matches!(
        admittance.step(&input),
        Err(ControlError::InvalidField { .. })
    ));
    input.dt_s = 0.01;
    input.wrist_wrench = None;
    let err = admittance.step(&input).unwrap_err().to_string();
    assert!(err.contains("wrist_wrench"), "{err}");
    input.wrist_wrench = Some(Wrench::new(
        Vector3::new(f64::NAN, 0.0, 0.0),
        Vector3::zeros(),
    ));
    assert!(admittance.step(&input).is_err());
}

/// A rigid wall as a stiff spring at `wall_m` along +x; the hand tracks its
/// command exactly. Returns the contact wrench on the hand.
fn wall_reading(position_m: f64, wall_m: f64, stiffness_n_per_m: f64) -> Wrench {
    let force = stiffness_n_per_m * (position_m - wall_m).max(0.0);
    Wrench::new(Vector3::new(-force, 0.0, 0.0), Vector3::zeros())
}

/// What the skin and the wrist F/T (with the tool's weight) read for a
/// contact wrench on a world-aligned hand.
fn measurement(contact: Wrench) -> HandMeasurement {
    HandMeasurement {
        dt_s: 0.01,
        wrist_wrench: Some(
            ToolGravity::default().wrench_in_sensor(&UnitQuaternion::identity()) + contact,
        ),
        skin_wrench: Some(contact),
        world_from_hand: UnitQuaternion::identity(),
    }
}

#[test]
fn the_push_never_exceeds_its_force_limit_against_a_rigid_wall() {
    let config = PushConfig {
        push_distance_m: 1.0, // long enough to stall against the wall
        ..Default::default()
    };
    for wall_stiffness in [200.0, 1000.0, config.max_contact_stiffness_n_per_m] {
        let mut push = ForceLimitedPush::new(config.clone(), Vector3::x()).unwrap();
        let mut x = 0.0;
        let mut peak_n = 0.0_f64;
        let mut free_speed = 0.0;
        for k in 0..1500 {
            let step = push
                .step(&measurement(wall_reading(x, 0.05, wall_stiffness)))
                .unwrap();
            if k == 100 {
                free_speed = step.twist.linear.x;
            }
            x += step.twist.linear.x * 0.01;
            peak_n = peak_n.max(wall_stiffness * (x - 0.05).max(0.0));
        }
        assert!(
            peak_n <= config.force_limit_n + 1e-9,
            "wall {wall_stiffness} N/m: peak {peak_n} N"
        );
        assert!(
            (free_speed - config.push_speed_m_per_s).abs() < 1e-6,
            "free speed {free_speed}"
        );
        // Blocked, it settles at D_x * push speed.
        let settled_n = wall_stiffness * (x - 0.05);
        let expected_n = config.admittance.axis_coefficients()[0].1 * config.push_speed_m_per_s;
        assert!(
            (settled_n - expected_n).abs() < 1e-3,
            "wall {wall_stiffness}: settled {settled_n} N, expected {expected_n}"
        );
    }
}

#[test]
fn the_force_guard_holds_where_the_admittance_alone_would_overshoot() {
    // A heavy, barely damped push hits a stiff wall hard: without the guard
    // the spring-mass bounce would overshoot the limit.
    let config = PushConfig {
        admittance: AdmittanceConfig {
            mass_kg: [20.0; 3],
            stiffness_n_per_m: [0.0, 100.0, 100.0],
            min_damping_n_s_per_m: [10.0; 3],
            max_linear_acceleration_m_per_s2: 10.0,
            ..Default::default()
        },
        push_speed_m_per_s: 0.1,
        push_distance_m: 1.0,
        force_limit_n: 2.0,
        max_contact_stiffness_n_per_m: 5000.0,
    };
    let mut push = ForceLimitedPush::new(config.clone(), Vector3::x()).unwrap();
    let mut x = 0.0;
    let mut guarded_peak_n = 0.0_f64;
    for _ in 0..600 {
        let step = push
            .step(&measurement(wall_reading(x, 0.05, 5000.0)))
            .unwrap();
        x += step.twist.linear.x * 0.01;
        guarded_peak_n = guarded_peak_n.max(5000.0 * (x - 0.05).max(0.0));
    }
    assert!(guarded_peak_n <= 2.0 + 1e-9, "peak {guarded_peak_n}");
    // The same law without the guard, for contrast.
    let mut admittance = Admittance::new(config.admittance.clone()).unwrap();
    let mut x = 0.0;
    let mut free_peak_n = 0.0_f64;
    for _ in 0..600 {
        let mut input = AdmittanceInput::at_rest(0.01);
        input.skin_wrench = Some(wall_reading(x, 0.05, 5000.0));
        input.wrist_wrench = measurement(wall_reading(x, 0.05, 5000.0)).wrist_wrench;
        input.reference_twist = Twist::new(Vector3::new(0.1, 0.0, 0.0), Vector3::zeros());
        x += admittance.step(&input).unwrap().linear.x * 0.01;
        free_peak_n = free_peak_n.max(5000.0 * (x - 0.05).max(0.0));
    }
    assert!(
        free_peak_n > 2.0,
        "the scenario does not test the guard: {free_peak_n}"
    );
}

#[test]
fn the_push_ends_after_its_distance_and_comes_to_rest() {
    let config = PushConfig::default();
    let mut push = ForceLimitedPush::new(config.clone(), Vector3::new(0.0, 2.0, 0.0)).unwrap();
    let free = Wrench::zero();
    let mut done_at = None;
    let mut last = None;
    for k in 0..600 {
        let step = push.step(&measurement(free)).unwrap();
        if step.done && done_at.is_none() {
            done_at = Some(k);
        }
        last = Some(step);
    }
    let last = last.unwrap();
    // 5 cm at 2.5 cm/s: about 2 s (paper 003).
    let done_at = done_at.unwrap() as f64 * 0.01;
    assert!((done_at - 2.0).abs() < 0.1, "done after {done_at} s");
    assert!(last.twist.linear.norm() < 1e-6);
    assert!(
        last.travelled_m >= 0.05 && last.travelled_m < 0.052,
        "{}",
        last.travelled_m
    );
    assert!(ForceLimitedPush::new(config, Vector3::zeros()).is_err());
}

/// A soft object as a spring at `surface_m` along +x.
fn object_force(position_m: f64, surface_m: f64, stiffness_n_per_m: f64) -> f64 {
    stiffness_n_per_m * (position_m - surface_m).max(0.0)
}

#[test]
fn grasp_closing_stops_at_the_threshold_then_regulates_the_setpoint() {
    let config = GraspClosingConfig::default();
    let stiffness = config.max_contact_stiffness_n_per_m;
    let mut closing = GraspClosing::new(config.clone(), Vector3::x()).unwrap();
    let mut x = 0.0;
    let mut switched_at_n = None;
    let mut peak_n = 0.0_f64;
    for _ in 0..1000 {
        let force = object_force(x, 0.01, stiffness);
        let reading = Wrench::new(Vector3::new(-force, 0.0, 0.0), Vector3::zeros());
        let before = closing.phase();
        let step = closing.step(&measurement(reading)).unwrap();
        if before == ClosingPhase::Approaching {
            if force < config.contact_threshold_n {
                assert_eq!(
                    step.phase,
                    ClosingPhase::Approaching,
                    "switched early at {force} N"
                );
            } else {
                assert_eq!(
                    step.phase,
                    ClosingPhase::Regulating,
                    "missed the threshold at {force} N"
                );
                switched_at_n = Some(force);
            }
        }
        x += step.twist.linear.x * 0.01;
        peak_n = peak_n.max(object_force(x, 0.01, stiffness));
    }
    // It crossed within one approach step of the threshold.
    let crossing = switched_at_n.expect("never touched");
    assert!(
        crossing
            < config.contact_threshold_n + stiffness * config.approach_speed_m_per_s * 0.01 + 1e-12
    );
    // The setpoint starts at the threshold: the hand holds 0.3 N and stops.
    let settled_n = object_force(x, 0.01, stiffness);
    assert!((settled_n - 0.3).abs() < 1e-3, "settled at {settled_n} N");
    assert!(closing.admittance().output().linear.norm() < 1e-5);
    assert!(peak_n < 0.5, "overshoot to {peak_n} N");

    // A setpoint from the force allocation (the 300 g case): 4.41 N.
    closing.set_normal_force_setpoint_n(4.4145).unwrap();
    for _ in 0..1500 {
        let force = object_force(x, 0.01, stiffness);
        let reading = Wrench::new(Vector3::new(-force, 0.0, 0.0), Vector3::zeros());
        x += closing.step(&measurement(reading)).unwrap().twist.linear.x * 0.01;
    }
    let settled_n = object_force(x, 0.01, stiffness);
    assert!(
        (settled_n - 4.4145).abs() < 1e-3,
        "settled at {settled_n} N"
    );
    assert!(closing.set_normal_force_setpoint_n(30.0).is_err());

    // The object is taken away: the hand follows at no more than the
    // approach speed, not at F_set / D.
    for _ in 0..200 {
        let step = closing.step(&measurement(Wrench::zero())).unwrap();
        assert!(step.twist.linear.x <= config.approach_speed_m_per_s + 1e-12);
    }
}

#[test]
fn stable_for_any_step_even_a_stiff_axis_at_one_second() {
    // The explicit Euler step would blow up here (dt * sqrt(K / M) = 1000).
    let config = AdmittanceConfig {
        mass_kg: [0.1; 3],
        stiffness_n_per_m: [1e5; 3],
        min_damping_n_s_per_m: [1e-3; 3],
        damping_ratio: [0.0; 6],
        max_linear_speed_m_per_s: 1e9,
        max_linear_acceleration_m_per_s2: 1e12,
        wrench_source: WrenchSource::Skin,
        filter_cutoff_hz: f64::INFINITY,
        ..Default::default()
    };
    let mut admittance = Admittance::new(config).unwrap();
    let mut input = AdmittanceInput::at_rest(1.0);
    input.skin_wrench = Some(Wrench::new(Vector3::new(10.0, 0.0, 0.0), Vector3::zeros()));
    for _ in 0..1000 {
        admittance.step(&input).unwrap();
        let e = admittance.deviation()[0];
        assert!(e.is_finite() && e.abs() <= 2.0 * 10.0 / 1e5 + 1e-15, "{e}");
    }
}

#[test]
fn the_output_respects_the_speed_and_acceleration_limits() {
    let config = AdmittanceConfig {
        wrench_source: WrenchSource::Skin,
        stiffness_n_per_m: [0.0; 3],
        ..Default::default()
    };
    let mut admittance = Admittance::new(config.clone()).unwrap();
    let mut input = AdmittanceInput::at_rest(0.01);
    // 100 N would drive 2.5 m/s through the 40 N s/m damper.
    input.skin_wrench = Some(Wrench::new(
        Vector3::new(60.0, 80.0, 0.0),
        Vector3::new(0.0, 0.0, 5.0),
    ));
    let mut previous = Twist::zero();
    let mut reached = false;
    for _ in 0..500 {
        let twist = admittance.step(&input).unwrap();
        assert!(twist.linear.norm() <= config.max_linear_speed_m_per_s + 1e-12);
        assert!(twist.angular.norm() <= config.max_angular_speed_rad_per_s + 1e-12);
        assert!(
            (twist.linear - previous.linear).norm()
                <= config.max_linear_acceleration_m_per_s2 * 0.01 + 1e-12
        );
        assert!(
            (twist.angular - previous.angular).norm()
                <= config.max_angular_acceleration_rad_per_s2 * 0.01 + 1e-12
        );
        reached |= (twist.linear.norm() - config.max_linear_speed_m_per_s).abs() < 1e-12;
        previous = twist;
    }
    assert!(reached, "the speed limit never bound");
    // Along the wrench's direction.
    assert!((previous.linear.normalize() - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-9);
}
