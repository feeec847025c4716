//! Screw-space dynamics (spec IN-A6): H = GᵀDG etc. reproduce joint-space torques, and a simulation driven by
//! the same screw forces in screw space and in joint space gives the same motion.

mod arm_common;
use arm_common::{model, Rng};
use biped_cosim::arm::lagrange::lagrange_terms;
use biped_cosim::arm::screw_space::{
    joint_coords, screw_coords, screw_forward_dynamics, screw_space_terms, transmission,
};
use biped_cosim::arm::{ArmModel, Vector5};

fn mid_state(m: &ArmModel, rng: &mut Rng) -> (Vector5, Vector5, Vector5) {
    // keep away from the range ends so finite differences stay inside
    let q = Vector5::from_fn(|i, _| {
        let [lo, hi] = m.q_range[i];
        let c = 0.5 * (lo + hi);
        c + 0.8 * 0.5 * (hi - lo) * rng.range(-1.0, 1.0)
    });
    let qd = Vector5::from_fn(|_, _| rng.range(-1.5, 1.5));
    let qdd = Vector5::from_fn(|_, _| rng.range(-4.0, 4.0));
    (q, qd, qdd)
}

#[test]
fn screw_space_equation_equals_joint_space_mapped_by_g_transpose() {
    let m = model();
    let links = m.links_with_payload(m.nominal_payload);
    let mut rng = Rng::new(11);
    for _ in 0..100 {
        let (q, qd, qdd) = mid_state(&m, &mut rng);
        let el = lagrange_terms(&m, &links, &q, &qd);
        let tau = el.torque(&qd, &qdd);
        let (g, gd) = transmission(&m, &q, &qd).unwrap();
        // ṡ = G⁻¹ q̇, s̈ from q̈ = G s̈ + Ġ ṡ
        let sd = qd.component_div(&g);
        let sdd = (qdd - gd.component_mul(&sd)).component_div(&g);
        let t = screw_space_terms(&m, &links, &q, &qd).unwrap();
        let f = t.h * sdd + t.q * sd + t.hf;
        let f_expect = g.component_mul(&tau);
        assert!(
            (f - f_expect).abs().max() < 1e-8 * f_expect.abs().max().max(1.0),
            "{f} vs {f_expect}"
        );
        // ṡ, s̈ agree with finite differences of s(q(t)) along q(t) = q + q̇ t + q̈ t²/2
        let h = 1e-5;
        let s_at = |t: f64| screw_coords(&m, &(q + qd * t + qdd * (0.5 * t * t))).unwrap();
        let (sp, s0, sm) = (s_at(h), s_at(0.0), s_at(-h));
        assert!(((sp - sm) / (2.0 * h) - sd).abs().max() < 1e-8);
        assert!(((sp - 2.0 * s0 + sm) / (h * h) - sdd).abs().max() < 1e-4);
        // coordinates round-trip
        assert!((joint_coords(&m, &s0).unwrap() - q).abs().max() < 1e-12);
    }
}

fn rk4<F: Fn(&Vector5, &Vector5, f64) -> Vector5>(
    x: &mut Vector5,
    v: &mut Vector5,
    t: f64,
    dt: f64,
    acc: F,
) {
    let a1 = acc(x, v, t);
    let (x2, v2) = (*x + *v * (0.5 * dt), *v + a1 * (0.5 * dt));
    let a2 = acc(&x2, &v2, t + 0.5 * dt);
    let (x3, v3) = (*x + v2 * (0.5 * dt), *v + a2 * (0.5 * dt));
    let a3 = acc(&x3, &v3, t + 0.5 * dt);
    let (x4, v4) = (*x + v3 * dt, *v + a3 * dt);
    let a4 = acc(&x4, &v4, t + dt);
    *x += (*v + 2.0 * v2 + 2.0 * v3 + v4) * (dt / 6.0);
    *v += (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (dt / 6.0);
}

#[test]
fn screw_space_and_joint_space_simulations_of_the_same_forces_agree() {
    let m = model();
    let payload = 5.0;
    let links = m.links_with_payload(payload);
    let dynm = m.dynamics(payload);
    let q0 = Vector5::new(0.2, 0.1, 0.3, 1.4, 0.5);
    // Screw forces: hold the initial posture against gravity, a spring-damper on every screw coordinate (the
    // same physical law on both sides) and a smooth excitation (N, N m for joints 1, 5).
    let t0 = screw_space_terms(&m, &links, &q0, &Vector5::zeros()).unwrap();
    let hold = t0.hf;
    let s0 = screw_coords(&m, &q0).unwrap();
    let k = Vector5::new(200.0, 2e5, 1e5, 5e4, 20.0);
    let c = Vector5::new(5.0, 2e3, 1e3, 300.0, 0.2);
    let force = move |t: f64, s: &Vector5, sd: &Vector5| {
        let w = 2.0 * std::f64::consts::PI;
        hold - k.component_mul(&(s - s0)) - c.component_mul(sd)
            + Vector5::new(
                1.5 * (w * t).sin(),
                80.0 * (1.3 * w * t).sin(),
                40.0 * (0.7 * w * t).cos() - 40.0,
                25.0 * (1.1 * w * t).sin(),
                0.2 * (w * t).sin(),
            )
    };
    let (dt, steps) = (5e-4, 2000);
    // joint space: τ = Gᵀ⁻¹ F, i.e. τ_k = J_k F_k
    let (mut q, mut qd) = (q0, Vector5::zeros());
    // screw space
    let (mut s, mut sd) = (screw_coords(&m, &q0).unwrap(), Vector5::zeros());
    let mut worst: f64 = 0.0;
    let mut travel: f64 = 0.0;
    for n in 0..steps {
        let t = n as f64 * dt;
        rk4(&mut q, &mut qd, t, dt, |x, v, tt| {
            let (g, _) = transmission(&m, x, v).unwrap();
            let sx = screw_coords(&m, x).unwrap();
            let tau = force(tt, &sx, &v.component_div(&g)).component_div(&g);
            m.forward_dynamics(&dynm, x, v, &tau)
        });
        rk4(&mut s, &mut sd, t, dt, |x, v, tt| {
            screw_forward_dynamics(&m, &links, x, v, &force(tt, x, v)).unwrap()
        });
        let q_s = joint_coords(&m, &s).unwrap();
        worst = worst.max((q_s - q).abs().max());
        travel = travel.max((q - q0).abs().max());
    }
    println!("screw vs joint simulation over 1 s: max |dq| = {worst:.3e} rad (max excursion {travel:.3} rad)");
    assert!(travel > 0.02, "the excitation must move the arm");
    assert!(worst < 1e-8, "{worst}");
}
