//! Accuracy of the servo-driven arm's default integrator (ETD2, exponential, one 1 ms step per communication
//! step) against the explicit RK4 reference at a 5 µs fixed step, at a 1 ms communication step with inputs held over each step (as
//! an FMI host drives the `KubirArm` FMU): the ch. 5 payload cases (the arm picks up 1–10 kg at the load-test
//! posture and droops onto its servo loops) and a moving-base case (walking-like shoulder motion, a set-point
//! trajectory with a jump, a payload change); the same case with the optional ROS34PW2; the reference's own
//! convergence; a restored sim continuing bit for bit.
//!
//! Errors are the largest differences over every communication point of the run. The reference's own error is
//! far below the differences measured here (RK4 at 5 µs against 2.5 µs: see
//! `rk4_reference_is_converged`).

mod arm_common;
use arm_common::model;
use biped_cosim::arm::params::IntegratorKind;
use biped_cosim::arm::sim::{ArmInputs, ArmOutputs, ArmSim};
use biped_cosim::arm::{ArmModel, Vector5};
use biped_cosim::dynamics::BaseMotion;
use nalgebra::Vector3;

const DT: f64 = 1e-3;
const RK4_STEP: f64 = 5e-6;

fn rk4(m: &ArmModel, step: f64) -> ArmModel {
    let mut m = m.clone();
    m.integration.method = IntegratorKind::Rk4;
    m.integration.max_step = step;
    m
}

/// Runs `n` communication steps of `DT` from rest at `q0`; `inputs(k)` are held over step k.
fn run(
    m: &ArmModel,
    q0: Vector5,
    n: usize,
    inputs: &dyn Fn(usize) -> ArmInputs,
) -> Vec<ArmOutputs> {
    let mut sim = ArmSim::new(m.clone(), q0).unwrap();
    let out = (0..n).map(|k| sim.step(DT, &inputs(k)).unwrap()).collect();
    if m.integration.method != IntegratorKind::Rk4 {
        let s = sim.stats();
        println!(
            "    {:?}: {} accepted, {} rejected, {} retried internal steps, {} linearisations over {n} communication steps",
            m.integration.method, s.accepted, s.rejected, s.failed, s.relinearized
        );
    }
    out
}

/// Largest differences between two runs, per output group.
#[derive(Debug, Default, Clone, Copy)]
struct Diff {
    q: f64,
    qd: f64,
    counts: f64,
    gripper: f64,
    motor_torque: f64,
    force: f64,
    moment: f64,
}

impl Diff {
    fn of(a: &[ArmOutputs], b: &[ArmOutputs]) -> Diff {
        let mut d = Diff::default();
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x.t, y.t);
            d.q = d.q.max((x.q - y.q).amax());
            d.qd = d.qd.max((x.qd - y.qd).amax());
            for k in 0..3 {
                d.counts = d
                    .counts
                    .max((x.servo_error_counts[k] - y.servo_error_counts[k]).abs());
                d.motor_torque = d
                    .motor_torque
                    .max((x.motor_torque[k] - y.motor_torque[k]).abs());
            }
            d.gripper = d.gripper.max((x.gripper - y.gripper).norm());
            d.force = d
                .force
                .max((x.shoulder_wrench.force - y.shoulder_wrench.force).norm());
            d.moment = d
                .moment
                .max((x.shoulder_wrench.moment - y.shoulder_wrench.moment).norm());
        }
        d
    }

    fn print(&self, what: &str) {
        println!(
            "{what}: q {:.2e} rad, qd {:.2e} rad/s, servo error {:.2e} counts, gripper {:.2e} m, motor torque \
             {:.2e} N m, shoulder force {:.2e} N, moment {:.2e} N m",
            self.q, self.qd, self.counts, self.gripper, self.motor_torque, self.force, self.moment
        );
    }

    fn max(self, o: Diff) -> Diff {
        Diff {
            q: self.q.max(o.q),
            qd: self.qd.max(o.qd),
            counts: self.counts.max(o.counts),
            gripper: self.gripper.max(o.gripper),
            motor_torque: self.motor_torque.max(o.motor_torque),
            force: self.force.max(o.force),
            moment: self.moment.max(o.moment),
        }
    }
}

/// The ch. 5 load test: at rest at the test posture, the payload `m` appears at t = 0 and the arm droops.
fn payload_case(m: &ArmModel, payload: f64, n: usize) -> (Vec<ArmOutputs>, Vec<ArmOutputs>) {
    let q0 = m.test_posture;
    let inp = move |_k: usize| ArmInputs {
        q_set: q0,
        payload,
        ..Default::default()
    };
    (run(m, q0, n, &inp), run(&rk4(m, RK4_STEP), q0, n, &inp))
}

/// Walking-like shoulder motion (vertical bounce and lateral sway at the step and stride frequencies, trunk
/// pitch/roll oscillation), a smooth set-point trajectory on every joint with a jump at 0.15 s, and the payload
/// changing from 2 to 6 kg at 0.3 s.
fn moving_base_inputs(m: &ArmModel, k: usize) -> ArmInputs {
    let t = k as f64 * DT;
    let tau = std::f64::consts::TAU;
    let (fs, fw) = (1.8, 0.9); // step and stride frequencies (Hz)
    let (ws, ww) = (tau * fs, tau * fw);
    let base = BaseMotion {
        v: Vector3::zeros(),
        a: Vector3::new(
            0.6 * (ws * t).sin(),
            0.8 * (ww * t).sin(),
            2.0 * (ws * t + 0.3).sin(),
        ),
        w: Vector3::new(
            0.15 * (ww * t).sin(),
            0.10 * (ws * t).sin(),
            0.05 * (ww * t).cos(),
        ),
        dw: Vector3::new(
            0.15 * ww * (ww * t).cos(),
            0.10 * ws * (ws * t).cos(),
            -0.05 * ww * (ww * t).sin(),
        ),
    };
    let s = (tau * 0.7 * t).sin();
    let jump = if t >= 0.15 { 1.0 } else { 0.0 };
    let q_set = m.test_posture
        + Vector5::new(0.3 * s, 0.2 * s, 0.25 * s, -0.2 * s, 0.5 * s)
        + Vector5::new(0.05, -0.05, 0.1, 0.05, 0.2) * jump;
    ArmInputs {
        q_set,
        base,
        payload: if t >= 0.3 { 6.0 } else { 2.0 },
    }
}

#[test]
fn payload_cases_match_the_rk4_reference() {
    let m = model();
    assert_eq!(m.integration.method, IntegratorKind::Etd2);
    let mut worst = Diff::default();
    for payload in 1..=10 {
        let (a, b) = payload_case(&m, payload as f64, 400);
        let d = Diff::of(&a, &b);
        let sag = (a.last().unwrap().gripper - a[0].gripper).norm();
        d.print(&format!(
            "payload {payload:2} kg, 0.4 s (gripper droops {:.3} mm)",
            sag * 1e3
        ));
        worst = worst.max(d);
    }
    worst.print("worst payload case");
    // measured: 1.6e-9 rad, 4.7e-4 counts, 1.4e-9 m, 6.6e-5 N (0.4 s, 1 ms steps)
    assert!(worst.q < 1e-8, "{worst:?}");
    assert!(worst.counts < 5e-3, "{worst:?}");
    assert!(worst.gripper < 1e-8, "{worst:?}");
    assert!(worst.force < 1e-3 && worst.moment < 1e-3, "{worst:?}");
}

#[test]
fn moving_base_case_matches_the_rk4_reference() {
    let m = model();
    let n = 500;
    let inp = |k| moving_base_inputs(&m, k);
    let b = run(&rk4(&m, RK4_STEP), m.test_posture, n, &inp);
    let a = run(&m, m.test_posture, n, &inp);
    let d = Diff::of(&a, &b);
    d.print("moving base, etd2, 0.5 s");
    // measured: 8.9e-6 rad (the slow modes under the rigid-body terms, integrated explicitly at order 2),
    // 1.1 counts, 7.1e-6 m, shoulder force 1.6 N at the set-point jump (forces up to 1.2 kN there), 0.02 N
    // elsewhere
    assert!(d.q < 2e-5, "{d:?}");
    assert!(d.counts < 2.5, "{d:?}");
    assert!(d.gripper < 2e-5, "{d:?}");
    assert!(d.force < 4.0 && d.moment < 0.3, "{d:?}");
    // the optional Rosenbrock-W method meets its tolerances (1e-8 rad per step) on the same case
    let mut ros = m.clone();
    ros.integration.method = IntegratorKind::Ros34pw2;
    let c = run(&ros, m.test_posture, n, &inp);
    let d = Diff::of(&c, &b);
    d.print("moving base, ros34pw2, 0.5 s");
    assert!(d.q < 2e-8 && d.counts < 5e-3, "{d:?}");
}

#[test]
fn rk4_reference_is_converged() {
    let m = model();
    let n = 200;
    let inp = |k| moving_base_inputs(&m, k);
    let a = run(&rk4(&m, RK4_STEP), m.test_posture, n, &inp);
    let b = run(&rk4(&m, RK4_STEP / 2.0), m.test_posture, n, &inp);
    let d = Diff::of(&a, &b);
    d.print("rk4 5 us against 2.5 us, moving base, 0.2 s");
    assert!(d.q < 1e-11 && d.force < 1e-5, "{d:?}");
}

#[test]
fn a_restored_sim_continues_bit_for_bit() {
    let m = model();
    let inp = |k| moving_base_inputs(&m, k);
    let mut sim = ArmSim::new(m.clone(), m.test_posture).unwrap();
    for k in 0..120 {
        sim.step(DT, &inp(k)).unwrap();
    }
    let (t, q, qd) = sim.state();
    let lin = sim.linearization_point();
    assert!(lin.is_some());
    let mut other = ArmSim::new(m.clone(), m.test_posture).unwrap();
    other.set_state(t, q, qd).unwrap();
    other.set_linearization_point(lin).unwrap();
    for k in 120..240 {
        let (x, y) = (
            sim.step(DT, &inp(k)).unwrap(),
            other.step(DT, &inp(k)).unwrap(),
        );
        assert_eq!(x, y, "step {k}");
    }
}
