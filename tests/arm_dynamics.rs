//! Kinematics and dynamics of the KUBIR-2 arm: FK against the thesis's closed form (r13 corrected), the printed
//! angular-velocity Jacobians, Euler–Lagrange (through the link Jacobians) against recursive Newton–Euler,
//! D symmetric positive definite, Ḋ − 2C skew-symmetric, forward dynamics inverting inverse dynamics.

mod arm_common;
use arm_common::{model, random_state, Rng};
use biped_cosim::arm::lagrange::lagrange_terms;
use biped_cosim::arm::{Matrix5, Vector5};
use nalgebra::{Matrix3, Vector3};

/// Seed 001 §3.1 compact form of T_0^5 (spec, symbolically checked; r13 = c1 s234, not the printed r13).
fn closed_form(q: &Vector5, a1: f64, a2: f64, a3: f64, d5: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let (s1, c1) = q[0].sin_cos();
    let (s5, c5) = q[4].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let (s23, c23) = (q[1] + q[2]).sin_cos();
    let (s234, c234) = (q[1] + q[2] + q[3]).sin_cos();
    let r = Matrix3::new(
        c1 * c5 * c234 + s1 * s5,
        -c1 * s5 * c234 + s1 * c5,
        c1 * s234,
        s1 * c5 * c234 - c1 * s5,
        -s1 * s5 * c234 - c1 * c5,
        s1 * s234,
        c5 * s234,
        -s5 * s234,
        -c234,
    );
    let reach = a1 + a2 * c2 + a3 * c23 + d5 * s234;
    let p = Vector3::new(c1 * reach, s1 * reach, a2 * s2 + a3 * s23 - d5 * c234);
    (r, p)
}

/// The printed long form of r13 (misprint A-08) — differs from the true r13.
fn r13_printed(q: &Vector5) -> f64 {
    let (s2, c2) = q[1].sin_cos();
    let (s3, c3) = q[2].sin_cos();
    let (s4, c4) = q[3].sin_cos();
    let c1 = q[0].cos();
    c1 * s4 * (c2 * c3 - s2 * s3) + c1 * c4 * (c2 * c3 - s2 * s3)
}

#[test]
fn forward_kinematics_equals_the_thesis_closed_form() {
    let m = model();
    let j = &m.chain.joints;
    let (a1, a2, a3, d5) = (j[0].a, j[1].a, j[2].a, j[4].d);
    let mut rng = Rng::new(1);
    let mut printed_differs = false;
    for _ in 0..200 {
        let (q, _, _) = random_state(&m, &mut rng);
        let f = m.frames(&q);
        let (r, p) = closed_form(&q, a1, a2, a3, d5);
        assert!((f[4].rotation.matrix() - r).abs().max() < 1e-13);
        assert!((f[4].translation.vector - p).abs().max() < 1e-13);
        assert!(
            (m.gripper_position(&q) - p).abs().max() < 1e-13,
            "gripper centre = origin of frame 5"
        );
        printed_differs |= (r13_printed(&q) - r[(0, 2)]).abs() > 1e-3;
    }
    assert!(
        printed_differs,
        "the printed r13 (A-08) should differ from the FK"
    );
    // The stretched posture of the load test reaches the 0.76 m arm length.
    let p = m.gripper_position(&m.test_posture);
    assert!((p - Vector3::new(0.76, 0.0, 0.0)).norm() < 1e-12, "{p}");
}

#[test]
fn angular_jacobians_are_the_printed_ones() {
    // Seed 001 §3.2: J_ω5 columns z0..z4 = (0,0,1), (s1,−c1,0) ×3, (c1 s234, s1 s234, −c234).
    let m = model();
    let mut rng = Rng::new(2);
    for _ in 0..50 {
        let (q, _, _) = random_state(&m, &mut rng);
        let (s1, c1) = q[0].sin_cos();
        let (s234, c234) = (q[1] + q[2] + q[3]).sin_cos();
        let printed = nalgebra::SMatrix::<f64, 3, 5>::from_columns(&[
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(s1, -c1, 0.0),
            Vector3::new(s1, -c1, 0.0),
            Vector3::new(s1, -c1, 0.0),
            Vector3::new(c1 * s234, s1 * s234, -c234),
        ]);
        for i in 1..=5 {
            let jw = m.com_jacobian(&q, i).fixed_view::<3, 5>(3, 0).into_owned();
            for k in 0..5 {
                let want = if k < i {
                    printed.column(k).into_owned()
                } else {
                    Vector3::zeros()
                };
                assert!(
                    (jw.column(k) - want).abs().max() < 1e-14,
                    "J_w{i} column {k}"
                );
            }
        }
    }
}

#[test]
fn com_jacobians_equal_finite_differences() {
    let m = model();
    let mut rng = Rng::new(3);
    let h = 1e-6;
    for _ in 0..20 {
        let (q, _, _) = random_state(&m, &mut rng);
        for i in 1..=5 {
            let jv = m.com_jacobian(&q, i);
            for k in 0..5 {
                let mut qp = q;
                qp[k] += h;
                let mut qm = q;
                qm[k] -= h;
                let c = |qq: &Vector5| m.com_world(&m.frames(qq), &m.links, i).coords;
                let fd = (c(&qp) - c(&qm)) / (2.0 * h);
                assert!((jv.fixed_view::<3, 1>(0, k) - fd).abs().max() < 1e-9);
            }
        }
    }
}

#[test]
fn printed_jv_c1_applies_and_is_reproduced() {
    // Seed 001 Appendix A.1: J_vc1 = [(−s1 lc1, c1 lc1, 0), 0, 0, 0, 0], a point at radius lc1 about z0 — the only
    // printed linear Jacobian that agrees with Table 3.1 (spec A-13). Here lc1 = a1 + com1.x (frame 1 x-axis is
    // radial).
    let m = model();
    let lc1 = m.chain.joints[0].a + m.links[0].com.x;
    let mut rng = Rng::new(8);
    for _ in 0..20 {
        let (q, _, _) = random_state(&m, &mut rng);
        let (s1, c1) = q[0].sin_cos();
        let jv = m.com_jacobian(&q, 1).fixed_view::<3, 5>(0, 0).into_owned();
        let mut printed = nalgebra::SMatrix::<f64, 3, 5>::zeros();
        printed.set_column(0, &Vector3::new(-s1 * lc1, c1 * lc1, 0.0));
        assert!((jv - printed).abs().max() < 1e-15);
    }
}

#[test]
fn gripper_jacobian_equals_finite_differences() {
    let m = model();
    let mut rng = Rng::new(7);
    let h = 1e-6;
    for _ in 0..20 {
        let (q, _, _) = random_state(&m, &mut rng);
        let j = m.gripper_jacobian(&q);
        for k in 0..5 {
            let mut qp = q;
            qp[k] += h;
            let mut qm = q;
            qm[k] -= h;
            let fd = (m.gripper_position(&qp) - m.gripper_position(&qm)) / (2.0 * h);
            assert!((j.fixed_view::<3, 1>(0, k) - fd).abs().max() < 1e-9);
        }
    }
}

#[test]
fn euler_lagrange_equals_newton_euler_and_d_is_spd() {
    let m = model();
    let mut rng = Rng::new(4);
    let mut worst_tau: f64 = 0.0;
    let mut worst_d: f64 = 0.0;
    for n in 0..200 {
        let payload = [0.0, m.nominal_payload, 3.7][n % 3];
        let links = m.links_with_payload(payload);
        let dynm = m.dynamics(payload);
        let (q, qd, qdd) = random_state(&m, &mut rng);
        let el = lagrange_terms(&m, &links, &q, &qd);
        // D symmetric positive definite
        assert!((el.d - el.d.transpose()).abs().max() < 1e-15);
        let eig = el.d.symmetric_eigenvalues();
        assert!(eig.min() > 0.0, "D not positive definite: {eig}");
        // D = CRBA, Φ = gravity torque (core)
        worst_d = worst_d.max((el.d - dynm.mass_matrix(&q)).abs().max());
        assert!(
            (el.phi - dynm.gravity_torque(&q, &m.gravity_vector()))
                .abs()
                .max()
                < 1e-10
        );
        // RNEA = D q̈ + C q̇ + Φ
        let tau_rnea = m.rnea(&dynm, &q, &qd, &qdd);
        let err = (tau_rnea - el.torque(&qd, &qdd)).abs().max();
        worst_tau = worst_tau.max(err);
        assert!(
            err < 1e-10,
            "RNEA {tau_rnea} vs EL {}",
            el.torque(&qd, &qdd)
        );
        // Yaw axis vertical: gravity cannot load joint 1 (spec A-17).
        assert!(el.phi[0].abs() < 1e-12);
    }
    assert!(worst_d < 1e-12, "D vs CRBA {worst_d:e}");
    println!("EL vs RNEA: max |tau| error {worst_tau:.3e} N m; max |D_EL - M_CRBA| {worst_d:.3e}");
}

#[test]
fn d_dot_minus_two_c_is_skew_symmetric_with_finite_difference_d_dot() {
    let m = model();
    let links = m.links_with_payload(m.nominal_payload);
    let mut rng = Rng::new(5);
    let h = 1e-6;
    for _ in 0..50 {
        let (q, qd, _) = random_state(&m, &mut rng);
        let el = lagrange_terms(&m, &links, &q, &qd);
        let dp = lagrange_terms(&m, &links, &(q + qd * h), &qd).d;
        let dm = lagrange_terms(&m, &links, &(q - qd * h), &qd).d;
        let d_dot_fd: Matrix5 = (dp - dm) / (2.0 * h);
        // analytic ∂D/∂q agrees with the finite difference
        assert!((el.d_dot(&qd) - d_dot_fd).abs().max() < 1e-7);
        let n = d_dot_fd - 2.0 * el.c;
        assert!(
            (n + n.transpose()).abs().max() < 1e-7,
            "N + Nᵀ = {}",
            n + n.transpose()
        );
        // and the power identity qdᵀ (Ḋ − 2C) qd = 0
        assert!((qd.transpose() * n * qd)[0].abs() < 1e-7);
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    let m = model();
    let dynm = m.dynamics(m.nominal_payload);
    let mut rng = Rng::new(6);
    for _ in 0..50 {
        let (q, qd, qdd) = random_state(&m, &mut rng);
        let tau = m.rnea(&dynm, &q, &qd, &qdd);
        let qdd2 = m.forward_dynamics(&dynm, &q, &qd, &tau);
        assert!((qdd2 - qdd).abs().max() < 1e-9);
    }
}

#[test]
fn link_loads_match_the_thesis_section_4_1() {
    // §4.1: 16.7 / 13.2 / 11.7 kgf carried by the shoulder, elbow and wrist pitch, 10 kg payload included;
    // §2.3: 9 kg per arm. The data are chosen to satisfy these; this guards the file against edits.
    let m = model();
    let masses: Vec<f64> = m.links.iter().map(|l| l.mass).collect();
    let total: f64 = masses.iter().sum();
    assert!((total - 9.0).abs() < 1e-12);
    let distal = |from: usize| masses[from..].iter().sum::<f64>() + m.nominal_payload;
    assert!((distal(1) - 16.7).abs() < 1e-12);
    assert!((distal(2) - 13.2).abs() < 1e-12);
    assert!((distal(3) - 11.7).abs() < 1e-12);
}
