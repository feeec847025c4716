//! Seed 000 end to end: the three experiments of Table 4 and the identities the issue asks for.
#![allow(clippy::needless_range_loop)] // joint loops index several parallel arrays
use approx::assert_relative_eq;
use biped_cosim::dynamics::Wrench;
use biped_cosim::gait::ik::leg_ik;
use biped_cosim::gait::{
    experiment, simulate, zmp_of, BipedRobot, GaitError, GaitPlan, GaitResult, Side, ZmpDesign,
};
use nalgebra::{Point3, SVector};

fn run(n: u32) -> (BipedRobot, GaitResult) {
    let robot = BipedRobot::default_robot();
    let e = experiment(n).unwrap();
    let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).unwrap();
    let r = simulate(&robot, plan, 1e-3).unwrap();
    (robot, r)
}

/// Foot wrenches as tree external forces (on the foot bodies), world frame about the origin.
fn foot_ext(robot: &BipedRobot, s: &biped_cosim::gait::GaitSample) -> Vec<Wrench> {
    let tree = robot.tree();
    let mut ext = vec![Wrench::ZERO; tree.bodies.len()];
    for (name, foot, w) in [
        ("Lfoot", &s.left_foot, &s.left_wrench),
        ("Rfoot", &s.right_foot, &s.right_wrench),
    ] {
        let p = Point3::from(foot.pose.translation.vector);
        ext[tree.body_index(name).unwrap()] = Wrench::at_point(w.0, &p, w.1);
    }
    ext
}

#[test]
fn experiments_follow_the_planned_zmp_with_a_periodic_trunk_inside_the_support_polygon() {
    for n in 1..=3 {
        let (robot, r) = run(n);
        assert!(
            r.trunk_residual < 1e-8,
            "exp {n}: trunk periodic residual {:.2e}",
            r.trunk_residual
        );
        let s = &r.samples;
        // periodic condition (3.6) on the samples themselves
        let (a, b) = (&s[0], &s[s.len() - 1]);
        for j in 12..14 {
            assert!(
                (a.q[j] - b.q[j]).abs() < 1e-8 && (a.qd[j] - b.qd[j]).abs() < 1e-8,
                "exp {n}: joint {j} not periodic"
            );
        }
        // ZMP recomputed independently of the chain code: the floating-base spatial-algebra tree with no external
        // force gives the wrench the ground must supply for the complete motion of all 29 bodies.
        let tree = robot.tree();
        let g = r.gravity;
        let mut worst: f64 = 0.0;
        let mut worst_fd: f64 = 0.0;
        for i in 1..s.len() - 1 {
            let qdd_arr = s[i].qdd;
            // the sampled trunk rates are the integral of these accelerations: central differences agree to
            // O(dt²) except at the phase boundaries, where the leg jerk (and so the trunk's third derivative)
            // jumps and differences are only O(dt)
            let pp = &r.plan.params;
            let near_boundary = r.plan.times.iter().any(|t0| {
                [0.0, pp.t_d, pp.t_d + 0.5 * pp.t_s, pp.t_d + pp.t_s]
                    .iter()
                    .any(|dt| (s[i].t - t0 - dt).abs() < 1.5 * r.dt)
            });
            if !near_boundary {
                for j in 12..14 {
                    worst_fd = worst_fd
                        .max(((s[i + 1].qd[j] - s[i - 1].qd[j]) / (2.0 * r.dt) - qdd_arr[j]).abs());
                }
            }
            let f = tree.inverse_dynamics(
                &s[i].hip,
                &BipedRobot::tree_q(&s[i].q),
                &BipedRobot::tree_q(&s[i].qd),
                &BipedRobot::tree_q(&qdd_arr),
                &g,
                &vec![Wrench::ZERO; tree.bodies.len()],
            );
            let z = zmp_of(&f.root);
            worst = worst.max((z.0 - s[i].zmp_plan.0).hypot(z.1 - s[i].zmp_plan.1));
        }
        assert!(
            worst < 1e-3,
            "exp {n}: ZMP of the motion {worst:.2e} m from plan"
        );
        // O(dt²·q⁗) with q⁗ up to ~1e5 rad/s⁴ in the swing: relative to the peak trunk acceleration
        let peak = s
            .iter()
            .map(|x| x.qdd[12].abs().max(x.qdd[13].abs()))
            .fold(0.0, f64::max);
        assert!(worst_fd < 5e-3 * peak, "exp {n}: trunk accelerations differ from differences of the rates by {worst_fd:.2e} (peak {peak:.1})");
        let margin = s.iter().map(|x| x.zmp_margin).fold(f64::INFINITY, f64::min);
        assert!(
            margin > 0.0,
            "exp {n}: ZMP leaves the support polygon by {:.4} m",
            -margin
        );
        println!(
            "exp {n}: ZMP error {worst:.2e} m, min margin {margin:.4} m, trunk residual {:.1e}",
            r.trunk_residual
        );
    }
}

#[test]
fn ground_reactions_balance_momentum_and_torques_equal_floating_base_inverse_dynamics() {
    for n in 1..=3 {
        let (robot, r) = run(n);
        let tree = robot.tree();
        let weight = robot.total_mass() * r.gravity.norm();
        let mut max_tau: f64 = 0.0;
        let mut max_diff: f64 = 0.0;
        for s in r.samples.iter().step_by(7) {
            let mut qdd = [0.0; 14];
            qdd.copy_from_slice(&s.qdd);
            let f = tree.inverse_dynamics(
                &s.hip,
                &BipedRobot::tree_q(&s.q),
                &BipedRobot::tree_q(&s.qd),
                &BipedRobot::tree_q(&qdd),
                &r.gravity,
                &foot_ext(&robot, s),
            );
            // Newton–Euler on the whole robot: feet supply exactly the rate of momentum plus the weight
            assert!(
                f.root.force.norm() < 1e-9 * weight,
                "exp {n} t={}: residual force {:.2e} N",
                s.t,
                f.root.force.norm()
            );
            assert!(
                f.root
                    .moment_about(&Point3::from(s.hip.pose.translation.vector))
                    .norm()
                    < 1e-9 * weight,
                "exp {n}: residual moment"
            );
            let tau = BipedRobot::from_tree_q(&f.tau);
            for j in 0..14 {
                max_tau = max_tau.max(s.tau[j].abs());
                max_diff = max_diff.max((tau[j] - s.tau[j]).abs());
            }
        }
        assert!(
            max_diff < 1e-6 * max_tau,
            "exp {n}: torques differ by {max_diff:.2e} N·m (max {max_tau:.1})"
        );
        println!("exp {n}: max |tau| {max_tau:.1} N·m, tree vs model {max_diff:.2e} N·m");
    }
}

#[test]
fn trajectory_rates_equal_finite_differences_of_positions() {
    let robot = BipedRobot::default_robot();
    for n in [1, 3] {
        let e = experiment(n).unwrap();
        let plan = GaitPlan::cyclic(&robot, &e.params, 2, ZmpDesign::default()).unwrap();
        let h = 1e-6;
        for k in 1..240 {
            let t = 0.01 * k as f64 + 0.0013;
            let (c, p, m) = (plan.at(t), plan.at(t + h), plan.at(t - h));
            for (f0, fp, fm) in [
                (&c.left, &p.left, &m.left),
                (&c.right, &p.right, &m.right),
                (&c.hip, &p.hip, &m.hip),
            ] {
                let v = (fp.pose.translation.vector - fm.pose.translation.vector) / (2.0 * h);
                assert_relative_eq!(v, f0.v, epsilon = 1e-6);
                assert_relative_eq!((fp.v - fm.v) / (2.0 * h), f0.a, epsilon = 1e-4);
                let dr = (fp.pose.rotation * fm.pose.rotation.inverse()).into_inner();
                let w = nalgebra::Vector3::new(
                    dr[(2, 1)] - dr[(1, 2)],
                    dr[(0, 2)] - dr[(2, 0)],
                    dr[(1, 0)] - dr[(0, 1)],
                ) / (4.0 * h);
                assert_relative_eq!(w, f0.w, epsilon = 1e-6);
                assert_relative_eq!((fp.w - fm.w) / (2.0 * h), f0.dw, epsilon = 1e-4);
            }
            assert_relative_eq!(
                (p.zmp.0.v - m.zmp.0.v) / (2.0 * h),
                c.zmp.0.d,
                epsilon = 1e-6
            );
        }
        // the cycle closes: after two cycles the hip is 4 S_x ahead (straight) and yawed by 2 S_theta
        let end = plan.at(plan.duration());
        let (_, _, yaw) = end.hip.pose.rotation.euler_angles();
        assert_relative_eq!(yaw, 2.0 * e.params.s_theta, epsilon = 1e-12);
    }
}

#[test]
fn leg_ik_round_trip_is_exact() {
    let robot = BipedRobot::default_robot();
    let (_, r) = run(3);
    for s in r.samples.iter().step_by(37) {
        for (side, off) in [(Side::Left, 0), (Side::Right, 6)] {
            let leg = robot.leg(side);
            let q = SVector::<f64, 6>::from_fn(|i, _| s.q[off + i]);
            let target = leg.dynamics.chain.forward(&q)[5];
            let q2 = leg_ik(leg, &target, side, s.t).unwrap();
            let back = leg.dynamics.chain.forward(&q2)[5];
            assert_relative_eq!(
                back.to_homogeneous(),
                target.to_homogeneous(),
                epsilon = 1e-10
            );
            assert_relative_eq!(q2, q, epsilon = 1e-9);
        }
    }
}

#[test]
fn a_walk_with_start_and_stop_runs_from_rest_to_rest() {
    let robot = BipedRobot::default_robot();
    let e = experiment(1).unwrap();
    let hw = robot.geometry.hip_width;
    let steps = [
        (0.2, -hw, 0.0),
        (0.4, hw, 0.0),
        (0.4, -hw, 0.1),
        (0.4, hw, 0.0),
        (0.2, -hw, 0.0),
        (0.0, hw, 0.0),
    ];
    let plan = GaitPlan::sequence(
        &robot,
        &e.params,
        &steps,
        Side::Left,
        0.6,
        ZmpDesign::default(),
    )
    .unwrap();
    let r = simulate(&robot, plan, 2e-3).unwrap();
    assert!(
        r.trunk_residual < 1e-8,
        "rest-to-rest residual {:.2e}",
        r.trunk_residual
    );
    let err = r
        .samples
        .iter()
        .map(|s| (s.zmp.0 - s.zmp_plan.0).hypot(s.zmp.1 - s.zmp_plan.1))
        .fold(0.0, f64::max);
    assert!(err < 1e-6);
    assert!(
        r.samples.iter().all(|s| s.zmp_margin > 0.0),
        "ZMP leaves the support polygon"
    );
    let last = r.samples.last().unwrap();
    assert!(last.qd.iter().all(|v| v.abs() < 1e-8));
}

#[test]
fn bad_input_gets_a_clear_error() {
    let robot = BipedRobot::default_robot();
    let mut p = experiment(1).unwrap().params;
    p.s_x = 1.5;
    let plan = GaitPlan::cyclic(&robot, &p, 1, ZmpDesign::default()).unwrap();
    let err = simulate(&robot, plan, 1e-3).unwrap_err();
    assert!(matches!(err, GaitError::Unreachable { .. }), "{err}");
    assert!(err.to_string().contains("leg length 0.8600 m"), "{err}");
    for (name, v) in [("t_d", 0.0), ("t_s", -0.2), ("h_h", f64::NAN)] {
        let mut p = experiment(1).unwrap().params;
        match name {
            "t_d" => p.t_d = v,
            "t_s" => p.t_s = v,
            _ => p.h_h = v,
        }
        let e = GaitPlan::cyclic(&robot, &p, 1, ZmpDesign::default()).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    assert!(experiment(4).unwrap_err().to_string().contains("1..=3"));
    let bad = BipedRobot::from_toml("gravity = [", "bad.toml").unwrap_err();
    assert!(bad.to_string().contains("bad.toml"), "{bad}");
}

#[test]
fn cli_writes_nothing_on_bad_input() {
    let bin = env!("CARGO_BIN_EXE_biped-cosim");
    // A temporary directory removed when the test ends, passed or not.
    let tmp = tempfile::Builder::new()
        .prefix("biped-gait-bad-")
        .tempdir()
        .unwrap();
    let dir = tmp.path().join("out");
    let cfg = tmp.path().join("walk.toml");
    std::fs::write(&cfg, "dt = 0.001\n[walk]\ns_x = 1.5\ns_theta = 0.0\nh_a = 0.0\nh_b = -0.03\nh_theta = 0.0\nh_h = 1.0\nalpha_d = 0.34907\nalpha_p = -0.17453\ng_theta = 0.0\ns_h = 0.05\nt_d = 0.2\nt_s = 0.2\nt_p = 0.2\n[mode]\nkind = \"cyclic\"\ncycles = 1\n").unwrap();
    for args in [
        vec!["gait", "--experiment", "9"],
        vec!["gait", "--config", cfg.to_str().unwrap()],
    ] {
        let out = std::process::Command::new(bin)
            .args(&args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(!out.status.success());
        let msg = String::from_utf8_lossy(&out.stderr);
        assert!(
            msg.contains("experiment = 9") || msg.contains("IK unreachable"),
            "{msg}"
        );
        assert!(!dir.exists(), "output directory created on error");
    }
    std::fs::write(&cfg, "[walk\n").unwrap();
    let out = std::process::Command::new(bin)
        .args(["gait", "--config", cfg.to_str().unwrap(), "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&out.stderr).contains("malformed configuration"));
    assert!(!dir.exists());
}

#[test]
fn experiment_data_equals_table_4_of_the_spec() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/spec/gait_table4_experiments.csv"
    );
    let text = std::fs::read_to_string(path).expect("shared/spec beside the project");
    for (k, line) in text.lines().skip(1).enumerate() {
        let c: Vec<f64> = line
            .split(',')
            .skip(2)
            .map(|v| v.parse().unwrap())
            .collect();
        let p = experiment(k as u32 + 1).unwrap().params;
        let mine = [
            p.s_x, p.s_theta, p.h_a, p.h_b, p.h_theta, p.h_h, p.alpha_d, p.alpha_p, p.g_theta,
            p.s_h, p.t_d, p.t_s, p.t_p,
        ];
        assert_eq!(c.as_slice(), mine.as_slice(), "experiment {}", k + 1);
    }
}

/// The labels of `data/biped.toml`: with the foot flat (l0 = foot_to_l0) and the leg at home, the joint axes
/// z0..z5 point forward, left, left, up, right, forward: ankle roll, ankle pitch, knee, hip yaw, hip pitch, hip
/// roll.
#[test]
fn hip_joint_axes_are_yaw_pitch_roll() {
    let robot = BipedRobot::default_robot();
    let leg = &robot.left;
    let base = leg.foot_to_l0;
    let frames = leg.dynamics.chain.forward_from(&base, &leg.home);
    let expect = [
        ("ankle roll", [1.0, 0.0, 0.0]),
        ("ankle pitch", [0.0, 1.0, 0.0]),
        ("knee pitch", [0.0, 1.0, 0.0]),
        ("hip yaw", [0.0, 0.0, 1.0]),
        ("hip pitch", [0.0, -1.0, 0.0]),
        ("hip roll", [1.0, 0.0, 0.0]),
    ];
    for (i, (name, axis)) in expect.iter().enumerate() {
        let z = if i == 0 {
            base.rotation * nalgebra::Vector3::z()
        } else {
            frames[i - 1].rotation * nalgebra::Vector3::z()
        };
        for k in 0..3 {
            assert!(
                (z[k] - axis[k]).abs() < 1e-12,
                "joint {} ({name}): axis {z:?}, expected {axis:?}",
                i + 1
            );
        }
    }
}
