//! Criterion benchmarks of the gait of Kim & Kim, "A study on the motion trajectory planning and dynamic
//! simulation of biped walking robot": one full two-step cycle at 1 ms sampling (plan, IK, trunk BVP,
//! torques); the plan and leg IK alone on the same half-sample grid (the part of stages 1–2 that the trunk
//! solve does not touch; the public `ik::leg_state`, every frame's full motion), and the whole of stages 1–2
//! there as the solve runs them (`KnownWrenches`: plan, legs' loads, the bodies' inertial wrenches); one
//! evaluation of the trunk equation (3.5) with and without its state derivative (the right side of the RK4
//! flow and of its variational equation); and the RNEA and mass matrix of one 6-DOF leg (compare with
//! Pinocchio's `rnea`/`crba` on the exported URDF); the solve of BipedGait's default walk (4 steps from
//! standing to standing, what its ExitInitializationMode runs) and one evaluation of a solved walk (what its
//! doStep runs).
use biped_cosim::dynamics::{BaseMotion, Wrench};
use biped_cosim::gait::trunk::{trunk_qdd, trunk_qdd_jacobian, TrunkContext};
use biped_cosim::gait::{
    experiment, ik, simulate, BipedRobot, GaitPlan, KnownWrenches, Side, ZmpDesign,
};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{SVector, Vector2, Vector3};
use std::hint::black_box;

fn cycle(c: &mut Criterion) {
    let robot = BipedRobot::default_robot();
    let e = experiment(1).expect("Table 4");
    let mut g = c.benchmark_group("gait");
    g.sample_size(20);
    g.bench_function("two_step_cycle_1ms_experiment1", |b| {
        b.iter(|| {
            let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).expect("plan");
            black_box(simulate(&robot, plan, 1e-3).expect("simulate"))
        })
    });
    let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).expect("plan");
    let n = (plan.duration() / 1e-3).round() as usize;
    let h = plan.duration() / n as f64;
    g.bench_function("plan_and_leg_ik_on_2n+1_points_experiment1", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for k in 0..=2 * n {
                let t = 0.5 * h * k as f64;
                let inst = plan.at(t);
                let l = ik::leg_state(&robot.left, &inst.left, &inst.hip, Side::Left, t).unwrap();
                let r =
                    ik::leg_state(&robot.right, &inst.right, &inst.hip, Side::Right, t).unwrap();
                acc += l.qdd[2] + r.qdd[2];
            }
            black_box(acc)
        })
    });
    // the whole of stages 1-2 per point as the trunk solve runs it: the plan's instant, both legs' loads (with
    // the joint angles and the loads kept for stage 4 on the samples only), the inertial wrenches minus weights
    // of the legs' 14 bodies and the hip
    let gravity = Vector3::new(0.0, 0.0, -9.81);
    let mut known = KnownWrenches::new(&robot, &plan, gravity);
    g.bench_function("stages_1_2_on_2n+1_points_experiment1", |b| {
        b.iter(|| {
            let mut acc = Wrench::ZERO;
            for k in 0..=2 * n {
                acc += known.at(0.5 * h * k as f64, k % 2 == 0).unwrap();
            }
            black_box(acc)
        })
    });
    g.finish();
}

fn trunk_equation(c: &mut Criterion) {
    let robot = BipedRobot::default_robot();
    let e = experiment(3).expect("Table 4");
    let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).expect("plan");
    let inst = plan.at(0.37);
    // a known wrench of the size of the robot's weight, off the ZMP
    let ctx = TrunkContext {
        t: inst.t,
        hip: inst.hip,
        known: Wrench {
            force: Vector3::new(20.0, -10.0, 600.0),
            moment: Vector3::new(-30.0, 150.0, 2.0),
        },
        mass: (60.0, Vector3::zeros()),
        zmp: (inst.zmp.0.v, inst.zmp.1.v),
    };
    let g = Vector3::new(0.0, 0.0, -9.81);
    let (q, qd) = (Vector2::new(0.2, -0.1), Vector2::new(0.5, 0.3));
    c.bench_function("trunk_qdd", |b| {
        b.iter(|| trunk_qdd(&robot.trunk, black_box(&ctx), &g, black_box(&q), &qd))
    });
    c.bench_function("trunk_qdd_jacobian", |b| {
        b.iter(|| trunk_qdd_jacobian(&robot.trunk, black_box(&ctx), &g, black_box(&q), &qd))
    });
}

fn leg(c: &mut Criterion) {
    let robot = BipedRobot::default_robot();
    // prepared once, as Pinocchio's Model (ChainDynamics::rnea and mass_matrix prepare at every call)
    let d = robot.left.dynamics.kernel();
    let q = SVector::<f64, 6>::new(1.55, 0.2, 1.1, 0.01, 1.3, -0.02);
    let qd = SVector::<f64, 6>::new(0.3, -1.0, 2.0, 0.1, -0.5, 0.2);
    let qdd = SVector::<f64, 6>::new(-3.0, 5.0, 1.0, 0.4, 2.0, -1.0);
    let g = Vector3::new(0.0, 0.0, -9.81);
    // the values at the bench state, for benches/pinocchio/compare.sh's agreement check
    let tau = d.rnea(
        &q,
        &qd,
        &qdd,
        &BaseMotion::default(),
        &g,
        &[Wrench::ZERO; 6],
    );
    let show = |v: &[f64]| v.iter().map(|x| format!(" {x:e}")).collect::<String>();
    eprintln!("leg_tau{}", show(tau.as_slice()));
    eprintln!(
        "leg_mass_matrix{}",
        show(d.mass_matrix(&q).transpose().as_slice())
    );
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

/// One evaluation of a solved walk at a new time with shoulder loads (what a BipedGait doStep computes).
fn solved_walk_evaluation(c: &mut Criterion) {
    use biped_cosim::gait::eval::{ShoulderLoad, SolvedGait};
    let robot = BipedRobot::default_robot();
    let e = experiment(1).unwrap();
    let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).unwrap();
    let sg = SolvedGait::solve(&robot, plan, 1e-3, 10.0, Vector3::zeros()).unwrap();
    let load = [ShoulderLoad {
        force: Vector3::new(0.0, 0.0, -50.0),
        moment: Vector3::new(0.0, 14.0, 0.0),
    }; 2];
    let mut t = 0.0;
    // what BipedGait's ExitInitializationMode runs for its default walk: 4 steps of experiment 1 from standing
    // to standing (0.5 s each side), no payload
    let steps =
        biped_cosim::cosim::biped_gait::step_pattern(&e.params, robot.geometry.hip_width, 4);
    let walk = GaitPlan::sequence(
        &robot,
        &e.params,
        &steps,
        Side::Left,
        0.5,
        ZmpDesign::default(),
    )
    .unwrap();
    c.bench_function("solve_default_walk_4_steps", |b| {
        b.iter(|| {
            black_box(
                SolvedGait::solve(&robot, walk.clone(), 1e-3, 0.0, Vector3::zeros())
                    .unwrap()
                    .trunk_residual,
            )
        })
    });
    c.bench_function("solved_walk_at", |b| {
        b.iter(|| {
            t += 1e-3;
            black_box(sg.at(t, &load).unwrap().sample.tau[4])
        })
    });
}

criterion_group!(benches, cycle, trunk_equation, leg, solved_walk_evaluation);
criterion_main!(benches);
