//! Criterion benchmarks of the KUBIR-2 arm: inverse dynamics (RNEA), mass matrix (CRBA), forward dynamics of
//! the rigid-body core on the arm, the Euler–Lagrange terms, one slider-crank evaluation with both derivatives,
//! and one 1 ms servo step with each integrator. Pinocchio's figures on the same URDF: see the README section "KUBIR-2 arm".
use biped_cosim::arm::io::builtin_model;
use biped_cosim::arm::lagrange::lagrange_terms;
use biped_cosim::arm::params::IntegratorKind;
use biped_cosim::arm::sim::{ArmInputs, ArmSim};
use biped_cosim::arm::Vector5;
use biped_cosim::dynamics::{BaseMotion, Wrench};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;

fn arm(c: &mut Criterion) {
    let m = builtin_model().unwrap();
    let dynm = m.dynamics(0.0);
    let q = Vector5::new(0.3, -0.4, 0.5, 1.2, 0.7);
    let qd = Vector5::new(0.5, -1.0, 0.8, 0.3, -0.6);
    let qdd = Vector5::new(1.0, 2.0, -1.5, 0.5, 3.0);
    let tau = m.rnea(&dynm, &q, &qd, &qdd);
    // the values at the bench state, for benches/pinocchio/compare.sh's agreement check
    let show = |v: &[f64]| v.iter().map(|x| format!(" {x:e}")).collect::<String>();
    eprintln!("arm_tau{}", show(tau.as_slice()));
    eprintln!(
        "arm_mass_matrix{}",
        show(dynm.mass_matrix(&q).transpose().as_slice())
    );
    // the kernels prepared once, as Pinocchio's Model; `ArmModel::rnea` and `ChainDynamics::mass_matrix` (the
    // `_unprepared` benches) prepare them at every call
    let kernel = dynm.kernel();
    let (g, no_ext) = (m.gravity_vector(), [Wrench::ZERO; 5]);
    let base = BaseMotion::default();
    c.bench_function("arm_rnea", |b| {
        b.iter(|| {
            kernel.rnea(
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &base,
                &g,
                &no_ext,
            )
        })
    });
    c.bench_function("arm_mass_matrix", |b| {
        b.iter(|| kernel.mass_matrix(black_box(&q)))
    });
    c.bench_function("arm_rnea_unprepared", |b| {
        b.iter(|| m.rnea(&dynm, black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    c.bench_function("arm_mass_matrix_unprepared", |b| {
        b.iter(|| dynm.mass_matrix(black_box(&q)))
    });
    c.bench_function("arm_forward_dynamics", |b| {
        b.iter(|| m.forward_dynamics(&dynm, black_box(&q), black_box(&qd), black_box(&tau)))
    });
    c.bench_function("arm_lagrange_terms", |b| {
        b.iter(|| lagrange_terms(&m, &m.links, black_box(&q), black_box(&qd)))
    });
    let crank = m.screws[0].joint.crank;
    c.bench_function("arm_slider_crank_eval", |b| {
        b.iter(|| crank.eval(black_box(0.3)))
    });
    // One 1 ms servo step (what the KubirArm doStep wraps): holding 10 kg at the load-test posture with each
    // integrator, and, with the default one, a moving base and a moving set-point whose inputs change at every
    // step (each change starts a fast servo transient inside the step). "rk4_50us" is the integration before the
    // exponential one (explicit RK4 at the 50 µs sub-step it needed).
    let hold = ArmInputs {
        q_set: m.test_posture,
        payload: 10.0,
        ..Default::default()
    };
    let with = |kind: IntegratorKind, max_step: f64| {
        let mut mm = m.clone();
        mm.integration.method = kind;
        mm.integration.max_step = max_step;
        ArmSim::new(mm, m.test_posture).unwrap()
    };
    let default = m.integration;
    for (name, kind, max_step) in [
        ("arm_servo_step_1ms", default.method, default.max_step),
        (
            "arm_servo_step_1ms_ros34pw2",
            IntegratorKind::Ros34pw2,
            1e-3,
        ),
        ("arm_servo_step_1ms_rk4_50us", IntegratorKind::Rk4, 5e-5),
    ] {
        let mut sim = with(kind, max_step);
        c.bench_function(name, |b| {
            b.iter(|| sim.step(black_box(1e-3), &hold).unwrap())
        });
    }
    let mut sim = with(default.method, default.max_step);
    let mut k = 0u64;
    c.bench_function("arm_servo_step_1ms_moving", |b| {
        b.iter(|| {
            // 2 s cycle: walking-like base motion and a set-point sweep on every joint, new values every step
            let t = (k % 2000) as f64 * 1e-3;
            k += 1;
            let (ws, s) = (
                std::f64::consts::TAU * 1.8,
                (std::f64::consts::TAU * 0.5 * t).sin(),
            );
            let inp = ArmInputs {
                q_set: m.test_posture + Vector5::new(0.3 * s, 0.2 * s, 0.25 * s, -0.2 * s, 0.5 * s),
                base: BaseMotion {
                    a: Vector3::new(
                        0.6 * (ws * t).sin(),
                        0.8 * (0.5 * ws * t).sin(),
                        2.0 * (ws * t).sin(),
                    ),
                    w: Vector3::new(0.15 * (0.5 * ws * t).sin(), 0.1 * (ws * t).sin(), 0.0),
                    dw: Vector3::new(
                        0.075 * ws * (0.5 * ws * t).cos(),
                        0.1 * ws * (ws * t).cos(),
                        0.0,
                    ),
                    ..Default::default()
                },
                payload: 5.0,
            };
            sim.step(black_box(1e-3), &inp).unwrap()
        })
    });
    let s = sim.stats();
    eprintln!(
        "arm_servo_step_1ms_moving: {:.2} accepted and {:.2} rejected internal steps per 1 ms step",
        s.accepted as f64 / k as f64,
        s.rejected as f64 / k as f64
    );
}

criterion_group!(benches, arm);
criterion_main!(benches);
