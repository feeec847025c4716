//! Criterion benchmarks of the KUBIR-2 arm: inverse dynamics (RNEA), mass matrix (CRBA), forward dynamics of
//! the rigid-body core on the arm, the Euler–Lagrange terms, one slider-crank evaluation with both derivatives,
//! and one 1 ms servo step. Pinocchio's figures on the same URDF: see the README section "KUBIR-2 arm".
use biped_cosim::arm::io::builtin_model;
use biped_cosim::arm::lagrange::lagrange_terms;
use biped_cosim::arm::sim::{ArmInputs, ArmSim};
use biped_cosim::arm::Vector5;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn arm(c: &mut Criterion) {
    let m = builtin_model().unwrap();
    let dynm = m.dynamics(0.0);
    let q = Vector5::new(0.3, -0.4, 0.5, 1.2, 0.7);
    let qd = Vector5::new(0.5, -1.0, 0.8, 0.3, -0.6);
    let qdd = Vector5::new(1.0, 2.0, -1.5, 0.5, 3.0);
    let tau = m.rnea(&dynm, &q, &qd, &qdd);
    c.bench_function("arm_rnea", |b| {
        b.iter(|| m.rnea(&dynm, black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    c.bench_function("arm_mass_matrix", |b| {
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
    let mut sim = ArmSim::new(m.clone(), m.test_posture).unwrap();
    let inp = ArmInputs {
        q_set: m.test_posture,
        payload: 10.0,
        ..Default::default()
    };
    c.bench_function("arm_servo_step_1ms", |b| {
        b.iter(|| sim.step(black_box(1e-3), &inp).unwrap())
    });
}

criterion_group!(benches, arm);
criterion_main!(benches);
