//! Slider-crank ball-screw joints (Lim 2007, eqs. (3.8)–(3.27)): derivatives against finite differences, the
//! inverse, the printed misprint of R2 (spec A-20), the thesis tangent length, and the range errors.

use biped_cosim::arm::slider_crank::{
    thesis_tangent_length, ForceMapping, ScrewJoint, SliderCrank,
};
use biped_cosim::arm::ArmError;

/// Geometries: the spec's sample point of A-20 and two others with and without offset.
fn cranks() -> [SliderCrank; 3] {
    [
        SliderCrank {
            crank: 0.03,
            coupler: 0.1,
            offset: 0.02,
        },
        SliderCrank {
            crank: 0.06,
            coupler: 0.2,
            offset: 0.03,
        },
        SliderCrank {
            crank: 0.05,
            coupler: 0.12,
            offset: -0.01,
        },
    ]
}

fn joint() -> ScrewJoint {
    ScrewJoint {
        name: "shoulder",
        dof: 2,
        crank: SliderCrank {
            crank: 0.06,
            coupler: 0.2,
            offset: 0.03,
        },
        alpha: 90f64.to_radians(),
        screw_range: [0.14, 0.26],
        q_range: [-60f64.to_radians(), 60f64.to_radians()],
    }
}

#[test]
fn derivatives_equal_central_finite_differences_to_1e_7() {
    let h = 1e-5;
    let mut worst: f64 = 0.0;
    for c in cranks() {
        for i in 0..=60 {
            let th = -1.2 + 2.4 * i as f64 / 60.0;
            let e = c.eval(th).expect("assemblable");
            let (ep, em) = (c.eval(th + h).unwrap(), c.eval(th - h).unwrap());
            let r1_fd = (ep.d - em.d) / (2.0 * h);
            let r2_fd = (ep.r1 - em.r1) / (2.0 * h);
            let r2_fd2 = (ep.d - 2.0 * e.d + em.d) / (h * h);
            let err = (e.r1 - r1_fd).abs().max((e.r2 - r2_fd).abs());
            worst = worst.max(err);
            assert!(
                err < 1e-7,
                "theta {th}: R1 {} vs {r1_fd}, R2 {} vs {r2_fd}",
                e.r1,
                e.r2
            );
            // second difference of d: looser, it loses half the digits
            assert!(
                (e.r2 - r2_fd2).abs() < 1e-4,
                "theta {th}: R2 {} vs {r2_fd2}",
                e.r2
            );
        }
    }
    println!("slider-crank: worst |R - FD| = {worst:.2e}");
}

#[test]
fn joint_level_derivatives_follow_q_equals_90_minus_alpha_minus_theta() {
    let j = joint();
    let h = 1e-5;
    for i in 0..=40 {
        let q = -1.0 + 2.0 * i as f64 / 40.0;
        let s = j.stroke(q).unwrap();
        let (sp, sm) = (j.stroke(q + h).unwrap(), j.stroke(q - h).unwrap());
        assert!((s.dd_dq - (sp.d - sm.d) / (2.0 * h)).abs() < 1e-7);
        assert!((s.d2d_dq2 - (sp.dd_dq - sm.dd_dq) / (2.0 * h)).abs() < 1e-7);
        // chain rule: d̈ = (∂d/∂q) q̈ + (∂²d/∂q²) q̇² along q(t) = q + v t + a t²/2
        let (v, a, dt) = (0.8, -2.0, 1e-4);
        let d_at = |t: f64| j.stroke(q + v * t + 0.5 * a * t * t).unwrap().d;
        let ddd_fd = (d_at(dt) - 2.0 * d_at(0.0) + d_at(-dt)) / (dt * dt);
        assert!((s.dd_dq * a + s.d2d_dq2 * v * v - ddd_fd).abs() < 1e-5);
    }
}

#[test]
fn inverse_round_trips_d_of_theta_of_d() {
    for c in cranks() {
        for i in 0..=50 {
            let th = -1.0 + 2.0 * i as f64 / 50.0;
            let d = c.eval(th).unwrap().d;
            let th2 = c.theta_of_stroke(d, 0.0).unwrap();
            assert!(
                (th2 - th).abs() < 1e-10,
                "theta {th} -> d {d} -> theta {th2}"
            );
            assert!((c.eval(th2).unwrap().d - d).abs() < 1e-12);
        }
    }
    let j = joint();
    for i in 0..=30 {
        let d = 0.15 + 0.1 * i as f64 / 30.0;
        let q = j.q_of_stroke(d).unwrap();
        assert!((j.stroke(q).unwrap().d - d).abs() < 1e-12, "d {d}");
    }
}

#[test]
fn printed_r2_is_the_misprint_a20_and_the_corrected_one_is_the_derivative() {
    // Spec A-20: at (a1, a2, a3, θ) = (0.03, 0.1, 0.02, 0.7) the printed form is about 9 % off.
    let c = cranks()[0];
    let th = 0.7;
    let e = c.eval(th).unwrap();
    let printed = c.r2_as_printed(th);
    let rel = ((printed - e.r2) / e.r2).abs();
    assert!(rel > 0.05 && rel < 0.15, "printed R2 off by {rel}");
}

#[test]
fn thesis_tangent_length_is_the_constant_arm() {
    // (3.26)–(3.27): p sin(arccos(d/p)) with p = sqrt(d² + a²) equals a for every d > 0.
    for d in [0.05, 0.1, 0.2, 0.3] {
        assert!((thesis_tangent_length(d, 0.03) - 0.03).abs() < 1e-15);
    }
    let j = joint();
    let s = j.stroke(0.3).unwrap();
    let tau = j.torque_of_force(ForceMapping::ThesisConstantArm, &s, 1000.0);
    assert!((tau.abs() - 30.0).abs() < 1e-9);
    // power balance: τ q̇ = F ḋ
    let tau_pb = j.torque_of_force(ForceMapping::PowerBalance, &s, 1000.0);
    assert!((tau_pb - 1000.0 * s.dd_dq).abs() < 1e-12);
    let f = j.force_of_torque(ForceMapping::PowerBalance, &s, tau_pb);
    assert!((f - 1000.0).abs() < 1e-9);
}

#[test]
fn bad_input_gives_errors_with_the_numbers() {
    let j = joint();
    let e = j.stroke(70f64.to_radians()).unwrap_err();
    assert!(
        matches!(e, ArmError::JointOutOfRange { joint: 2, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("70.000"), "{e}");
    let e = j.stroke(f64::NAN).unwrap_err();
    assert!(matches!(e, ArmError::NonFinite { .. }), "{e}");
    let e = j.q_of_stroke(0.27).unwrap_err();
    assert!(matches!(e, ArmError::StrokeOutsideScrew { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("0.2700 m outside screw range [0.140, 0.260] m"),
        "{e}"
    );
    // narrow screw: the stroke at the range end falls outside
    let mut narrow = j;
    narrow.screw_range = [0.16, 0.24];
    let e = narrow.stroke(-1.0).unwrap_err();
    assert!(matches!(e, ArmError::StrokeOutsideScrew { .. }), "{e}");
    assert!(narrow.validate_range().is_err());
    // coupler shorter than the pin-to-screw distance: negative square-root argument
    let mut short = j;
    short.crank.coupler = 0.02;
    short.screw_range = [-1.0, 1.0];
    let e = short.stroke(0.0).unwrap_err();
    assert!(matches!(e, ArmError::CannotAssemble { .. }), "{e}");
    // unreachable stroke for the linkage (inside a wide screw)
    let mut wide = j;
    wide.screw_range = [0.0, 1.0];
    let e = wide.q_of_stroke(0.5).unwrap_err();
    assert!(matches!(e, ArmError::StrokeUnreachable { .. }), "{e}");
    // a range that crosses the dead centre (θ = 90° at q = −90°)
    let mut dead = wide;
    dead.q_range = [-100f64.to_radians(), 0.0];
    assert!(matches!(
        dead.validate_range(),
        Err(ArmError::DeadCentre { .. }) | Err(ArmError::CannotAssemble { .. })
    ));
    assert!(j.validate_range().is_ok());
}
