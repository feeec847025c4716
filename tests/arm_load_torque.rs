//! Load torque (Lim 2007, ch. 4): power balance of the screw force, eq. (4.5) round trip, the thesis's lumped
//! moment against the rigid-body gravity torque, and the thesis's conclusion (motor torque below the Table 4.1
//! rating) for the chosen data along the lifting path and over each joint range.

mod arm_common;
use arm_common::{model, random_state, Rng};
use biped_cosim::arm::lagrange::lagrange_terms;
use biped_cosim::arm::load_torque::{
    default_lift, max_ratios, quintic, range_sweep, screw_load, static_torque,
    thesis_lumped_torque, trajectory_loads,
};
use biped_cosim::arm::model::SCREW_DOFS;
use biped_cosim::arm::{ForceMapping, Vector5};

#[test]
fn screw_force_satisfies_power_balance_and_eq_4_5_round_trips() {
    let m = model();
    let mut rng = Rng::new(21);
    for _ in 0..50 {
        let (q, qd, _) = random_state(&m, &mut rng);
        let tau = static_torque(&m, 10.0, &q);
        let load = screw_load(&m, ForceMapping::PowerBalance, &q, &tau).unwrap();
        let st = m.strokes(&q).unwrap();
        for (k, &i) in SCREW_DOFS.iter().enumerate() {
            // τ q̇ = F ḋ with ḋ = (∂d/∂q) q̇
            assert!((tau[i] * qd[i] - load.force[k] * st[k].dd_dq * qd[i]).abs() < 1e-9);
            let d = &m.screws[k];
            assert!(
                (d.force_of_motor_torque(load.motor_torque[k]) - load.force[k].abs()).abs() < 1e-9
            );
            // (4.5) in the thesis's units: τ [N mm] = F [N] l_b [mm] / (2π η A)
            let lead_mm = d.lead * 1e3;
            let tm_nmm = load.force[k].abs() * lead_mm
                / (2.0 * std::f64::consts::PI * d.efficiency * d.reduction);
            assert!((tm_nmm - load.motor_torque[k] * 1e3).abs() < 1e-9);
        }
    }
}

#[test]
fn static_torque_is_the_lagrange_gravity_vector_and_lumping_only_moves_the_self_weight() {
    let m = model();
    let mut rng = Rng::new(22);
    for _ in 0..50 {
        let (q, _, _) = random_state(&m, &mut rng);
        let el = lagrange_terms(&m, &m.links_with_payload(10.0), &q, &Vector5::zeros());
        assert!((static_torque(&m, 10.0, &q) - el.phi).abs().max() < 1e-10);
        // the payload sits at the gripper centre in both: the payload part of the two moments is identical
        let d_lumped = thesis_lumped_torque(&m, 10.0, &q) - thesis_lumped_torque(&m, 0.0, &q);
        let d_static = static_torque(&m, 10.0, &q) - static_torque(&m, 0.0, &q);
        assert!((d_lumped - d_static).abs().max() < 1e-10);
    }
    // At the stretched posture every centre of mass lies nearer the joint than the gripper: lumping is
    // conservative, |lumped| ≥ |static| for the pitch joints.
    let q = m.test_posture;
    let (l, s) = (
        thesis_lumped_torque(&m, 10.0, &q),
        static_torque(&m, 10.0, &q),
    );
    for i in SCREW_DOFS {
        assert!(
            l[i].abs() >= s[i].abs(),
            "joint {}: {} < {}",
            i + 1,
            l[i],
            s[i]
        );
    }
}

#[test]
fn quintic_time_law_is_consistent() {
    let (a, b) = (
        Vector5::new(0.0, 0.1, 0.2, 1.5, 0.0),
        Vector5::new(0.3, -0.5, 1.0, 1.2, 0.4),
    );
    let t = 1.5;
    let (q0, v0, a0) = quintic(&a, &b, t, 0.0);
    let (q1, v1, a1) = quintic(&a, &b, t, t);
    assert!((q0 - a).norm() < 1e-15 && (q1 - b).norm() < 1e-15);
    assert!(v0.norm() + v1.norm() + a0.norm() + a1.norm() < 1e-12);
    let h = 1e-6;
    for tt in [0.2, 0.7, 1.1] {
        let (_, v, acc) = quintic(&a, &b, t, tt);
        let (qp, vp, _) = quintic(&a, &b, t, tt + h);
        let (qm, vm, _) = quintic(&a, &b, t, tt - h);
        assert!(((qp - qm) / (2.0 * h) - v).norm() < 1e-8);
        assert!(((vp - vm) / (2.0 * h) - acc).norm() < 1e-6);
    }
}

#[test]
fn motor_torque_stays_below_the_rating_as_the_thesis_concludes() {
    // Design check of the chosen data (the thesis's conclusion, §4): static and dynamic motor torque with the
    // 10 kg payload below the Table 4.1 rating along the lifting path and over each joint range.
    let m = model();
    let (qa, qb, t) = default_lift(&m);
    let traj = trajectory_loads(&m, 10.0, &qa, &qb, t, 100).unwrap();
    let r = max_ratios(&traj);
    for k in 0..3 {
        assert!(
            r[0][k] < 1.0 && r[1][k] < 1.0,
            "lift, joint {k}: static {} dynamic {}",
            r[0][k],
            r[1][k]
        );
        // inertia adds load during the lift
        assert!(r[1][k] >= r[0][k] - 0.05);
        let sw = range_sweep(&m, 10.0, k, &m.test_posture, 60).unwrap();
        let rs = max_ratios(&sw);
        assert!(rs[0][k] < 1.0, "range sweep, joint {k}: {}", rs[0][k]);
    }
    println!("max ratios (static, dynamic, lumped) along the lift: {r:?}");
}
