//! The servo-driven arm (`ArmSim`): static holding reproduces the servo forward model, the shoulder wrench
//! balances the weight (and base acceleration), set-point tracking, bad inputs.

mod arm_common;
use arm_common::model;
use biped_cosim::arm::servo::payload_sag;
use biped_cosim::arm::sim::{ArmInputs, ArmSim};
use biped_cosim::arm::ArmError;
use biped_cosim::dynamics::BaseMotion;
use nalgebra::Vector3;

fn settle(sim: &mut ArmSim, inp: &ArmInputs, t: f64) -> biped_cosim::arm::sim::ArmOutputs {
    let mut out = sim.outputs(inp).unwrap();
    for _ in 0..(t / 0.01) as usize {
        out = sim.step(0.01, inp).unwrap();
    }
    out
}

#[test]
fn holding_the_payload_droops_like_the_identified_servo_model() {
    let m = model();
    let q0 = m.test_posture;
    let held = |payload: f64| {
        let mut sim = ArmSim::new(m.clone(), q0).unwrap();
        settle(
            &mut sim,
            &ArmInputs {
                q_set: q0,
                payload,
                ..Default::default()
            },
            3.0,
        )
    };
    let (o0, o10) = (held(0.0), held(10.0));
    assert!(o10.qd.abs().max() < 1e-4, "settled: {}", o10.qd);
    let (counts, _, sag) = payload_sag(
        &m,
        &q0,
        10.0,
        &[
            m.screws[0].servo_gain,
            m.screws[1].servo_gain,
            m.screws[2].servo_gain,
        ],
        m.encoder_counts_per_rev,
    )
    .unwrap();
    let sim_sag = (o10.gripper - o0.gripper).norm();
    println!(
        "sim sag {:.3} mm vs servo model {:.3} mm; counts {:?} vs {:?}",
        sim_sag * 1e3,
        sag * 1e3,
        o10.servo_error_counts,
        counts
    );
    // linear model vs the nonlinear equilibrium (stiffness and gravity at the drooped posture): a few per cent
    assert!((sim_sag / sag - 1.0).abs() < 0.05);
    for (k, c) in counts.iter().enumerate() {
        let dc = (o10.servo_error_counts[k] - o0.servo_error_counts[k]).abs();
        assert!((dc / c - 1.0).abs() < 0.05, "joint {k}: {dc} vs {c}");
    }
    assert!(o10.torque_ratio[..3].iter().all(|r| *r < 1.0));
}

#[test]
fn shoulder_wrench_balances_the_weight_and_the_base_acceleration() {
    let m = model();
    let q0 = m.test_posture;
    let total = m.links.iter().map(|l| l.mass).sum::<f64>() + 10.0;
    for az in [0.0, 2.0] {
        let mut sim = ArmSim::new(m.clone(), q0).unwrap();
        let base = BaseMotion {
            a: Vector3::new(0.0, 0.0, az),
            ..Default::default()
        };
        let out = settle(
            &mut sim,
            &ArmInputs {
                q_set: q0,
                payload: 10.0,
                base,
            },
            3.0,
        );
        let f = out.shoulder_wrench.force;
        let want = -total * (m.gravity + az);
        assert!(
            (f - Vector3::new(0.0, 0.0, want)).norm() < 1e-3 * want.abs(),
            "{f} vs {want}"
        );
        // at rest the moment is the weight's: Σ c × F, around −y for an arm stretched along +x
        assert!(out.shoulder_wrench.moment.y > 0.0 && out.shoulder_wrench.moment.x.abs() < 1e-6);
    }
}

#[test]
fn a_set_point_step_is_tracked() {
    let m = model();
    let q0 = m.test_posture;
    let mut sim = ArmSim::new(m.clone(), q0).unwrap();
    let mut q_set = q0;
    q_set[0] += 0.2;
    q_set[1] += 0.3;
    q_set[2] += 0.4;
    q_set[3] -= 0.2;
    q_set[4] += 0.5;
    let out = settle(
        &mut sim,
        &ArmInputs {
            q_set,
            payload: 2.0,
            ..Default::default()
        },
        4.0,
    );
    assert!((out.q - q_set).abs().max() < 0.02, "{} vs {q_set}", out.q);
}

#[test]
fn bad_inputs_are_errors() {
    let m = model();
    let q0 = m.test_posture;
    let mut sim = ArmSim::new(m.clone(), q0).unwrap();
    let mut q_set = q0;
    q_set[1] = 1.5;
    let e = sim
        .step(
            0.01,
            &ArmInputs {
                q_set,
                ..Default::default()
            },
        )
        .unwrap_err();
    assert!(
        matches!(e, ArmError::JointOutOfRange { joint: 2, .. }),
        "{e}"
    );
    let e = sim
        .step(
            0.01,
            &ArmInputs {
                q_set: q0,
                payload: f64::NAN,
                ..Default::default()
            },
        )
        .unwrap_err();
    assert!(matches!(e, ArmError::NonFinite { .. }), "{e}");
    let mut bad = q0;
    bad[3] = 3.0;
    assert!(ArmSim::new(m, bad).is_err());
}

/// A communication step of 10⁹ s is refused at once with the limit in the message (it used to run 10¹² internal
/// steps), and nothing of it is kept; a step a few ulp over 1 ms, as a master that accumulates its time sends,
/// gives what an exact 1 ms step gives (it used to take a second, sliver step: 2.4e-6 relative in qd).
#[test]
fn long_steps_are_refused_and_a_step_an_ulp_off_changes_nothing() {
    let m = model();
    let q0 = m.test_posture;
    let inp = ArmInputs {
        q_set: q0,
        payload: 5.0,
        ..Default::default()
    };
    let mut sim = ArmSim::new(m.clone(), q0).unwrap();
    settle(&mut sim, &inp, 0.05);
    let before = sim.state();
    let t0 = std::time::Instant::now();
    let e = sim.step(1e9, &inp).unwrap_err();
    assert!(t0.elapsed().as_secs_f64() < 1.0);
    assert!(matches!(e, ArmError::StepTooLong { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("1000000000") && msg.contains("1000000"),
        "{msg}"
    );
    let after = sim.state();
    assert_eq!(before.0, after.0);
    assert_eq!(before.1, after.1);
    let mut exact = sim.clone();
    let mut off = sim.clone();
    let h: f64 = 1e-3;
    let h_up = f64::from_bits(h.to_bits() + 3);
    let (a, b) = (exact.step(h, &inp).unwrap(), off.step(h_up, &inp).unwrap());
    let rel = (a.qd - b.qd).abs().max() / a.qd.abs().max().max(1e-9);
    assert!(rel < 1e-9, "qd differs by {rel:e} relative");
}
