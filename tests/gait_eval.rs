//! The solved gait evaluated at any instant with the arms' loads (what the BipedGait FMU runs), checked against
//! the simulation it comes from and against the independent floating-base tree.
#![allow(clippy::needless_range_loop)] // joint loops index several parallel arrays
use biped_cosim::dynamics::Wrench;
use biped_cosim::gait::eval::{ShoulderLoad, Snapshot, SolvedGait};
use biped_cosim::gait::{experiment, simulate, BipedRobot, GaitPlan, Side, ZmpDesign};
use nalgebra::{Point3, Vector3};

const NO_LOAD: [ShoulderLoad; 2] = [ShoulderLoad {
    force: Vector3::new(0.0, 0.0, 0.0),
    moment: Vector3::new(0.0, 0.0, 0.0),
}; 2];

fn cyclic(n: u32, mass: f64, offset: Vector3<f64>) -> (BipedRobot, GaitPlan, SolvedGait) {
    let robot = BipedRobot::default_robot();
    let e = experiment(n).unwrap();
    let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).unwrap();
    let sg = SolvedGait::solve(&robot, plan.clone(), 1e-3, mass, offset).unwrap();
    (robot, plan, sg)
}

/// Loads that change with time, as arms moving a payload would exert.
fn loads(t: f64) -> [ShoulderLoad; 2] {
    let (s, c) = (7.0 * t).sin_cos();
    [
        ShoulderLoad {
            force: Vector3::new(5.0 * s, -3.0, -80.0 + 20.0 * c),
            moment: Vector3::new(2.0, -6.0 * c, 0.7),
        },
        ShoulderLoad {
            force: Vector3::new(-2.0, 4.0 * c, -60.0 - 15.0 * s),
            moment: Vector3::new(-1.5 * s, -4.0, -0.3),
        },
    ]
}

/// The shoulder loads as world wrenches about the origin.
fn world_loads(snap: &Snapshot, l: &[ShoulderLoad; 2]) -> Wrench {
    let mut w = Wrench::ZERO;
    for (f, l) in snap.shoulders.iter().zip(l) {
        let r = f.pose.rotation;
        w += Wrench::at_point(
            r * l.force,
            &Point3::from(f.pose.translation.vector),
            r * l.moment,
        );
    }
    w
}

#[test]
fn on_the_grid_it_is_the_simulation_and_between_it_the_zmp_stays_on_plan() {
    for n in 1..=3 {
        let (robot, plan, sg) = cyclic(n, 0.0, Vector3::zeros());
        let r = simulate(&robot, plan, 1e-3).unwrap();
        for s in r.samples.iter().step_by(37) {
            let snap = sg.at(s.t, &NO_LOAD).unwrap();
            for j in 0..14 {
                assert!(
                    (snap.sample.q[j] - s.q[j]).abs() < 1e-12,
                    "exp {n} t={}",
                    s.t
                );
                assert!(
                    (snap.sample.qd[j] - s.qd[j]).abs() < 1e-9,
                    "exp {n} t={}",
                    s.t
                );
                assert!(
                    (snap.sample.tau[j] - s.tau[j]).abs() < 1e-8,
                    "exp {n} t={} joint {j}: {} vs {}",
                    s.t,
                    snap.sample.tau[j],
                    s.tau[j]
                );
            }
        }
        let mut worst: f64 = 0.0;
        for k in 0..300 {
            let t = (k as f64 + 0.37) * 4e-3;
            let s = sg.at(t, &NO_LOAD).unwrap().sample;
            worst = worst.max((s.zmp.0 - s.zmp_plan.0).hypot(s.zmp.1 - s.zmp_plan.1));
        }
        assert!(
            worst < 1e-9,
            "exp {n}: off-grid ZMP {worst:.2e} m from plan"
        );
    }
}

#[test]
fn shoulder_loads_give_the_ground_reaction_and_torques_of_the_floating_base_tree() {
    for n in 1..=3 {
        let (robot, _, sg) = cyclic(n, 0.0, Vector3::zeros());
        let tree = robot.tree();
        let trunk2 = tree.body_index("trunk2").unwrap();
        let weight = robot.total_mass() * 9.80665;
        for k in 0..40 {
            let t = 0.0123 + k as f64 * 0.0291;
            let l = loads(t);
            let snap = sg.at(t, &l).unwrap();
            let s = &snap.sample;
            let on_trunk = world_loads(&snap, &l);
            // with only the arms' loads as external forces, the tree's root wrench is the ground reaction
            let mut ext = vec![Wrench::ZERO; tree.bodies.len()];
            ext[trunk2] = on_trunk;
            let q = BipedRobot::tree_q(&s.q);
            let qd = BipedRobot::tree_q(&s.qd);
            let qdd = BipedRobot::tree_q(&s.qdd);
            let free = tree.inverse_dynamics(&s.hip, &q, &qd, &qdd, &snap.gravity, &ext);
            let z = biped_cosim::gait::zmp_of(&free.root);
            assert!(
                (z.0 - s.zmp.0).hypot(z.1 - s.zmp.1) < 1e-9,
                "exp {n} t={t}: actual ZMP {:?} vs tree {z:?}",
                s.zmp
            );
            // with the feet's shares as well, nothing is left at the root and the joint torques agree
            for (name, foot, w) in [
                ("Lfoot", &s.left_foot, &s.left_wrench),
                ("Rfoot", &s.right_foot, &s.right_wrench),
            ] {
                let p = Point3::from(foot.pose.translation.vector);
                ext[tree.body_index(name).unwrap()] = Wrench::at_point(w.0, &p, w.1);
            }
            let f = tree.inverse_dynamics(&s.hip, &q, &qd, &qdd, &snap.gravity, &ext);
            assert!(
                f.root.force.norm() < 1e-9 * weight,
                "exp {n} t={t}: residual {:.2e} N",
                f.root.force.norm()
            );
            let tau = BipedRobot::from_tree_q(&f.tau);
            for j in 0..14 {
                assert!(
                    (tau[j] - s.tau[j]).abs() < 1e-8 * weight,
                    "exp {n} t={t} joint {j}: {} vs tree {}",
                    s.tau[j],
                    tau[j]
                );
            }
        }
    }
}

#[test]
fn an_expected_load_carried_rigidly_keeps_the_actual_zmp_on_plan() {
    // 2 × 7 kg planned 0.35 m ahead of and 0.1 m below each shoulder; the arms then exert exactly what such a
    // rigid mass would: −m (a_p − g) at its centre p.
    let offset = Vector3::new(0.35, 0.05, -0.1);
    let (_, _, sg) = cyclic(1, 14.0, offset);
    let (_, _, bare) = cyclic(1, 0.0, Vector3::zeros());
    let mut shift: f64 = 0.0;
    for k in 0..120 {
        let t = 0.004 + k as f64 * 0.00997;
        let snap = sg.at(t, &NO_LOAD).unwrap();
        let l: [ShoulderLoad; 2] = std::array::from_fn(|s| {
            let f = &snap.shoulders[s];
            let o = Vector3::new(
                offset.x,
                if s == 0 { offset.y } else { -offset.y },
                offset.z,
            );
            let r = f.pose.rotation * o;
            let a = f.a + f.dw.cross(&r) + f.w.cross(&f.w.cross(&r));
            let force = f.pose.rotation.inverse() * (-7.0 * (a - snap.gravity));
            ShoulderLoad {
                force,
                moment: o.cross(&force),
            }
        });
        let s = sg.at(t, &l).unwrap().sample;
        assert!(
            (s.zmp.0 - s.zmp_plan.0).hypot(s.zmp.1 - s.zmp_plan.1) < 1e-9,
            "t={t}: actual ZMP {:?}, planned {:?}",
            s.zmp,
            s.zmp_plan
        );
        // the trunk really moves differently from the unloaded plan
        shift = shift.max((s.q[12] - bare.at(t, &NO_LOAD).unwrap().sample.q[12]).abs());
    }
    assert!(
        shift > 0.01,
        "the expected load changed the trunk by {shift} rad only"
    );
}

#[test]
fn a_turning_walk_repeats_its_cycle_carried_by_the_cycle_displacement() {
    let e = experiment(3).unwrap();
    assert!(e.params.s_theta != 0.0, "experiment 3 turns");
    let (_, plan, sg) = cyclic(3, 0.0, Vector3::zeros());
    let period = plan.duration();
    for k in 0..20 {
        let t = 0.011 + k as f64 * 0.057;
        let a = sg.at(t, &loads(t)).unwrap();
        let b = sg.at(t + 3.0 * period, &loads(t)).unwrap();
        for j in 0..14 {
            assert!((a.sample.q[j] - b.sample.q[j]).abs() < 1e-9);
            assert!((a.sample.tau[j] - b.sample.tau[j]).abs() < 1e-8);
        }
        assert!((a.actual_margin - b.actual_margin).abs() < 1e-9);
        // three cycles turn the walk by 3·S_θ about the vertical and keep heights
        let (ra, rb) = (a.sample.hip.pose.rotation, b.sample.hip.pose.rotation);
        let turn = (rb * ra.inverse()).angle();
        assert!((turn - 3.0 * e.params.s_theta).abs() < 1e-9, "turn {turn}");
        assert!((a.sample.hip.pose.translation.z - b.sample.hip.pose.translation.z).abs() < 1e-12);
        // distances between hip and ZMP are invariant
        let d = |s: &biped_cosim::gait::GaitSample| {
            let p = s.hip.pose.translation.vector;
            (p.x - s.zmp.0).hypot(p.y - s.zmp.1)
        };
        assert!((d(&a.sample) - d(&b.sample)).abs() < 1e-9);
    }
}

#[test]
fn a_walk_of_steps_stands_still_after_its_end() {
    let robot = BipedRobot::default_robot();
    let p = experiment(1).unwrap().params;
    let hw = robot.geometry.hip_width;
    let plan = GaitPlan::sequence(
        &robot,
        &p,
        &[(p.s_x, -hw, 0.0), (p.s_x, hw, 0.0)],
        Side::Left,
        0.5,
        ZmpDesign::default(),
    )
    .unwrap();
    let end = plan.duration();
    let sg = SolvedGait::solve(&robot, plan, 1e-3, 0.0, Vector3::zeros()).unwrap();
    let a = sg.at(end + 0.2, &NO_LOAD).unwrap();
    let b = sg.at(end + 7.0, &NO_LOAD).unwrap();
    for j in 0..14 {
        assert!(a.sample.qd[j].abs() < 1e-9, "joint {j} moves after the end");
        assert_eq!(a.sample.q[j], b.sample.q[j]);
    }
    assert!(a.actual_margin > 0.0);
    assert!(a.sample.support.is_none());
}
