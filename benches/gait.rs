//! Criterion benchmarks of the seed 000 gait: one full two-step cycle at 1 ms sampling (plan, IK, trunk BVP,
//! torques), and the RNEA and mass matrix of one 6-DOF leg (compare with Pinocchio's `rnea`/`crba` on the
//! exported URDF).
use biped_cosim::dynamics::{BaseMotion, Wrench};
use biped_cosim::gait::{experiment, simulate, BipedRobot, GaitPlan, ZmpDesign};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{SVector, Vector3};
use std::hint::black_box;

fn cycle(c: &mut Criterion) {
    let robot = BipedRobot::default_robot();
    let e = experiment(1).expect("Table 4");
    let mut g = c.benchmark_group("gait");
    g.sample_size(10);
    g.bench_function("two_step_cycle_1ms_experiment1", |b| {
        b.iter(|| {
            let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).expect("plan");
            black_box(simulate(&robot, plan, 1e-3).expect("simulate"))
        })
    });
    g.finish();
}

fn leg(c: &mut Criterion) {
    let robot = BipedRobot::default_robot();
    let d = &robot.left.dynamics;
    let q = SVector::<f64, 6>::new(1.55, 0.2, 1.1, 0.01, 1.3, -0.02);
    let qd = SVector::<f64, 6>::new(0.3, -1.0, 2.0, 0.1, -0.5, 0.2);
    let qdd = SVector::<f64, 6>::new(-3.0, 5.0, 1.0, 0.4, 2.0, -1.0);
    let g = Vector3::new(0.0, 0.0, -9.81);
    c.bench_function("leg_rnea", |b| {
        b.iter(|| {
            d.rnea(
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
                &BaseMotion::default(),
                &g,
                &[Wrench::ZERO; 6],
            )
        })
    });
    c.bench_function("leg_mass_matrix", |b| {
        b.iter(|| d.mass_matrix(black_box(&q)))
    });
}

criterion_group!(benches, cycle, leg);
criterion_main!(benches);
