//! The gait solve split over threads (`biped_cosim::gait::par`) gives the same results, bit for bit, whatever
//! the number of threads: stages 1–2, the shooting segments of the trunk's boundary-value problem and stage 4
//! run in contiguous parts computed as one thread computes them.
//!
//! This file is its own test binary: the thread count it sets is process-wide.
use biped_cosim::cosim::biped_gait::step_pattern;
use biped_cosim::gait::eval::{ShoulderLoad, SolvedGait};
use biped_cosim::gait::{experiment, par, simulate, BipedRobot, GaitPlan, Side, ZmpDesign};
use nalgebra::Vector3;

/// Every output of a simulation, printed exactly (Rust's `{:?}` of an `f64` round-trips).
fn fingerprint(robot: &BipedRobot, plan: &GaitPlan, dt: f64) -> (String, usize) {
    let r = simulate(robot, plan.clone(), dt).unwrap();
    let s = format!(
        "{:?} {:?} {} {:?}",
        r.samples, r.trunk_residual, r.trunk_iterations, r.dt
    );
    (s, r.samples.len())
}

/// One cycle of experiment 2, and a walk of three of its steps from standing to standing (0.4 s each side).
fn cycle_and_walk(robot: &BipedRobot) -> (GaitPlan, GaitPlan) {
    let e = experiment(2).unwrap();
    let cyclic = GaitPlan::cyclic(robot, &e.params, 1, ZmpDesign::default()).unwrap();
    let steps = step_pattern(&e.params, robot.geometry.hip_width, 3);
    let walk = GaitPlan::sequence(
        robot,
        &e.params,
        &steps,
        Side::Left,
        0.4,
        ZmpDesign::default(),
    )
    .unwrap();
    (cyclic, walk)
}

#[test]
fn a_cycle_and_a_walk_are_the_same_on_one_two_and_three_threads() {
    let robot = BipedRobot::default_robot();
    let (cyclic, walk) = cycle_and_walk(&robot);
    // 1 ms keeps stages 1-2 of the samples for stage 4; 0.1 ms (over 10,000 samples) computes them again there
    for (plan, dt) in [(&cyclic, 1e-3), (&walk, 1e-3), (&cyclic, 1e-4)] {
        par::set_threads(1);
        let (one, len) = fingerprint(&robot, plan, dt);
        assert!(len > 1000);
        for t in [2, 3] {
            par::set_threads(t);
            let (many, _) = fingerprint(&robot, plan, dt);
            assert!(one == many, "{t} threads differ from one (dt = {dt})");
        }
    }
    par::set_threads(0);
}

#[test]
fn a_solved_walk_is_the_same_on_one_and_two_threads() {
    let robot = BipedRobot::default_robot();
    let e = experiment(1).unwrap();
    let steps = step_pattern(&e.params, robot.geometry.hip_width, 4);
    let walk = GaitPlan::sequence(
        &robot,
        &e.params,
        &steps,
        Side::Left,
        0.5,
        ZmpDesign::default(),
    )
    .unwrap();
    let load = [ShoulderLoad {
        force: Vector3::new(0.0, 0.0, -30.0),
        moment: Vector3::new(0.0, 8.0, 0.0),
    }; 2];
    let at = |threads: usize| {
        par::set_threads(threads);
        let sg = SolvedGait::solve(&robot, walk.clone(), 1e-3, 6.0, Vector3::zeros()).unwrap();
        let snaps: Vec<String> = (0..40)
            .map(|k| format!("{:?}", sg.at(0.0937 * k as f64, &load).unwrap().sample))
            .collect();
        (snaps, sg.trunk_residual, sg.trunk_iterations)
    };
    let one = at(1);
    let two = at(2);
    par::set_threads(0);
    assert!(one == two, "two threads differ from one");
}

/// A solve after others reuses their buffers (`gait::reuse`: the trunk equation's points, the shooting states
/// and Jacobians, stages 1–2 of the samples), holding the values those solves left: its results are those of a
/// solve on new buffers, bit for bit, as it writes every value it reads. A cycle on the buffers of a longer
/// walk, and of a gait with as many samples; a walk on those of the same walk at 0.5 ms.
#[test]
fn a_solve_on_the_buffers_of_other_solves_gives_the_same_results() {
    use biped_cosim::gait::release_buffers;
    let robot = BipedRobot::default_robot();
    let (cyclic, walk) = cycle_and_walk(&robot);
    // as many samples, other values: shorter steps, a lower hip
    let mut shorter = experiment(2).unwrap().params;
    shorter.s_x *= 0.8;
    shorter.h_h -= 0.02;
    let other = GaitPlan::cyclic(&robot, &shorter, 1, ZmpDesign::default()).unwrap();
    for threads in [1, 2] {
        par::set_threads(threads);
        release_buffers();
        let (cycle_new, len) = fingerprint(&robot, &cyclic, 1e-3);
        release_buffers();
        let (walk_new, walk_len) = fingerprint(&robot, &walk, 1e-3);
        assert!(walk_len > len);
        let on_walk = fingerprint(&robot, &cyclic, 1e-3).0;
        assert!(
            on_walk == cycle_new,
            "cycle on a walk's buffers, {threads} threads"
        );
        release_buffers();
        let (different, other_len) = fingerprint(&robot, &other, 1e-3);
        assert!(other_len == len && different != cycle_new);
        let on_other = fingerprint(&robot, &cyclic, 1e-3).0;
        assert!(
            on_other == cycle_new,
            "cycle on another cycle's buffers, {threads} threads"
        );
        release_buffers();
        fingerprint(&robot, &walk, 5e-4);
        let on_finer = fingerprint(&robot, &walk, 1e-3).0;
        assert!(
            on_finer == walk_new,
            "walk on a finer walk's buffers, {threads} threads"
        );
    }
    par::set_threads(0);
}
