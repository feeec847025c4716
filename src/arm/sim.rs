//! The servo-driven arm, stepped in time: the model the `KubirArm` co-simulation unit wraps.
//!
//! Each screw joint is a motor position loop on the encoder: the set-point angle `q_set` becomes a stroke
//! `d(q_set)` and a motor angle `2π A d / l_b`; the error in counts `e = (d_set − d) A N / l_b` drives the motor
//! torque `τ_m = k_p e − b_m ω_m`; the screw force is `F = 2π η A τ_m / l_b` (eq. (4.5) inverted) and the joint
//! torque `τ = F ∂d/∂q` (or the thesis's constant arm). `k_p` is the Table 5.5 gain; `b_m` gives the configured
//! damping ratio about the load-test posture with the current payload. Motor rotor inertia and friction are not
//! modelled (not given by the thesis). The yaw and roll joints are joint-space PD loops.
//!
//! The rigid-body dynamics (core, moving base) are integrated with RK4 sub-steps of at most
//! [`ArmModel::substep`] inside each [`ArmSim::step`]. Base motion (linear acceleration, angular velocity and
//! acceleration of the shoulder frame) and vectors are in the arm's base frame (frame 0, z up); gravity is along
//! −z of that frame (an upright trunk).
//!
//! ```
//! use biped_cosim::arm::{io::builtin_model, sim::{ArmInputs, ArmSim}};
//! let model = builtin_model().unwrap();
//! let q0 = model.test_posture;
//! let mut sim = ArmSim::new(model, q0).unwrap();
//! let out = sim.step(0.01, &ArmInputs { q_set: q0, payload: 10.0, ..Default::default() }).unwrap();
//! assert!(out.torque_ratio.iter().all(|r| *r < 1.0));
//! ```

use super::error::{finite, ArmResult};
use super::model::{ArmModel, Vector5, N, SCREW_DOFS};
use super::slider_crank::JointStroke;
use crate::dynamics::{BaseMotion, ChainDynamics, Wrench};
use nalgebra::Vector3;

/// Inputs of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArmInputs {
    /// Joint set-points (rad).
    pub q_set: Vector5,
    /// Motion of the shoulder (frame 0), base frame; `v` is not used by the dynamics.
    pub base: BaseMotion,
    /// Payload at the gripper centre (kg).
    pub payload: f64,
}

/// Outputs after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmOutputs {
    /// Time (s).
    pub t: f64,
    /// Joint angles (rad).
    pub q: Vector5,
    /// Joint rates (rad/s).
    pub qd: Vector5,
    /// Joint torques applied by the drives (N·m).
    pub joint_torque: Vector5,
    /// Ball-screw strokes of the shoulder, elbow, wrist (m).
    pub stroke: [f64; 3],
    /// Axial screw forces (N).
    pub screw_force: [f64; 3],
    /// Motor torques (N·m, signed).
    pub motor_torque: [f64; 3],
    /// |motor torque| / rated continuous torque (screw joints: Table 4.1; then yaw, roll: configured).
    pub torque_ratio: [f64; 5],
    /// Servo error of the screw motors in encoder counts (set-point − actual).
    pub servo_error_counts: [f64; 3],
    /// Gripper centre, rigid arm, base frame (m).
    pub gripper: Vector3<f64>,
    /// Wrench that the arm exerts on the trunk at the shoulder: force (N) and moment about the frame-0 origin
    /// (N·m), base frame.
    pub shoulder_wrench: Wrench,
}

/// Motor-side damping `b_m` (N·m·s/rad) that gives each screw joint's loop its damping ratio about the
/// load-test posture with `payload`: `c_q = 2ζ√(k_q D_kk)`, `b_m = c_q / (η (2πA/l_b)² (∂d/∂q)²)`.
fn motor_damping(model: &ArmModel, payload: f64) -> ArmResult<[f64; 3]> {
    let qt = model.test_posture;
    let st = model.strokes(&qt)?;
    let dm = model.dynamics(payload).mass_matrix(&qt);
    let mut b = [0.0; 3];
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        let d = &model.screws[k];
        let j = st[k].dd_dq;
        let kq = super::servo::joint_stiffness(
            model,
            &qt,
            k,
            d.servo_gain,
            model.encoder_counts_per_rev,
        )?;
        let cq = 2.0 * d.damping_ratio * (kq * dm[(i, i)]).sqrt();
        let c = std::f64::consts::TAU * d.reduction / d.lead;
        b[k] = cq / (d.efficiency * c * c * j * j);
    }
    Ok(b)
}

/// Drive torques, strokes, servo errors (counts), motor torques (N·m), screw forces (N).
type DriveOut = (Vector5, [JointStroke; 3], [f64; 3], [f64; 3], [f64; 3]);

/// The servo-driven arm. Owns its model; no allocation per step.
#[derive(Debug, Clone)]
pub struct ArmSim {
    model: ArmModel,
    dynamics: ChainDynamics<N>,
    payload: f64,
    motor_damping: [f64; 3],
    q: Vector5,
    qd: Vector5,
    t: f64,
}

impl ArmSim {
    /// A sim at rest at `q0` (checked).
    pub fn new(model: ArmModel, q0: Vector5) -> ArmResult<Self> {
        model.check_q(&q0)?;
        model.strokes(&q0)?;
        let motor_damping = motor_damping(&model, model.nominal_payload)?;
        let dynamics = model.dynamics(model.nominal_payload);
        Ok(ArmSim {
            payload: model.nominal_payload,
            model,
            dynamics,
            motor_damping,
            q: q0,
            qd: Vector5::zeros(),
            t: 0.0,
        })
    }

    /// The model.
    pub fn model(&self) -> &ArmModel {
        &self.model
    }

    /// Time (s), joint angles and rates.
    pub fn state(&self) -> (f64, Vector5, Vector5) {
        (self.t, self.q, self.qd)
    }

    /// Sets the state (checked).
    pub fn set_state(&mut self, t: f64, q: Vector5, qd: Vector5) -> ArmResult<()> {
        self.model.check_q(&q)?;
        self.model.strokes(&q)?;
        for i in 0..N {
            finite("qd", qd[i])?;
        }
        self.t = t;
        self.q = q;
        self.qd = qd;
        Ok(())
    }

    fn set_payload(&mut self, payload: f64) -> ArmResult<()> {
        finite("payload", payload)?;
        if payload != self.payload {
            if payload < 0.0 {
                return Err(super::ArmError::InvalidParameter {
                    name: "payload".into(),
                    value: payload,
                    reason: "must be >= 0",
                });
            }
            self.dynamics = self.model.dynamics(payload);
            self.motor_damping = motor_damping(&self.model, payload)?;
            self.payload = payload;
        }
        Ok(())
    }

    fn strokes_in_screw(&self, q: &Vector5) -> ArmResult<[JointStroke; 3]> {
        let s = &self.model.screws;
        Ok([
            s[0].joint.stroke_in_screw(q[1])?,
            s[1].joint.stroke_in_screw(q[2])?,
            s[2].joint.stroke_in_screw(q[3])?,
        ])
    }

    /// Drive torques at `(q, q̇)` for set-points `set_strokes` / `q_set`; also the servo details.
    fn drive(
        &self,
        q: &Vector5,
        qd: &Vector5,
        q_set: &Vector5,
        set_strokes: &[f64; 3],
    ) -> ArmResult<DriveOut> {
        let st = self.strokes_in_screw(q)?;
        let mut tau = Vector5::zeros();
        let (mut err, mut tm, mut force) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for (k, &i) in SCREW_DOFS.iter().enumerate() {
            let d = &self.model.screws[k];
            let counts_per_m = d.reduction * self.model.encoder_counts_per_rev / d.lead;
            err[k] = (set_strokes[k] - st[k].d) * counts_per_m;
            let omega_m = st[k].dd_dq * qd[i] * d.motor_rad_per_m();
            tm[k] = d.servo_gain * err[k] - self.motor_damping[k] * omega_m;
            force[k] = d.force_of_motor_torque(tm[k]);
            tau[i] = d
                .joint
                .torque_of_force(self.model.force_mapping, &st[k], force[k]);
        }
        for dd in &self.model.direct {
            let i = dd.index;
            tau[i] = dd.stiffness * (q_set[i] - q[i]) - dd.damping * qd[i];
        }
        Ok((tau, st, err, tm, force))
    }

    fn accel(&self, q: &Vector5, qd: &Vector5, tau: &Vector5, base: &BaseMotion) -> Vector5 {
        self.dynamics
            .forward_dynamics(
                q,
                qd,
                tau,
                base,
                &self.model.gravity_vector(),
                &[Wrench::ZERO; N],
            )
            .expect("arm mass matrix is positive definite")
    }

    /// Advances by `dt` (s) with RK4 sub-steps and returns the outputs at the end of the step.
    pub fn step(&mut self, dt: f64, inp: &ArmInputs) -> ArmResult<ArmOutputs> {
        finite("dt", dt)?;
        assert!(dt >= 0.0, "step size must be >= 0, got {dt}");
        self.set_payload(inp.payload)?;
        self.model.check_q(&inp.q_set)?;
        let sset = self.model.strokes(&inp.q_set)?;
        let set_strokes = [sset[0].d, sset[1].d, sset[2].d];
        let n = (dt / self.model.substep).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        if dt > 0.0 {
            for _ in 0..n {
                let f = |q: &Vector5, qd: &Vector5| -> ArmResult<Vector5> {
                    let (tau, ..) = self.drive(q, qd, &inp.q_set, &set_strokes)?;
                    Ok(self.accel(q, qd, &tau, &inp.base))
                };
                let (q, qd) = (self.q, self.qd);
                let a1 = f(&q, &qd)?;
                let (q2, v2) = (q + qd * (0.5 * h), qd + a1 * (0.5 * h));
                let a2 = f(&q2, &v2)?;
                let (q3, v3) = (q + v2 * (0.5 * h), qd + a2 * (0.5 * h));
                let a3 = f(&q3, &v3)?;
                let (q4, v4) = (q + v3 * h, qd + a3 * h);
                let a4 = f(&q4, &v4)?;
                self.q = q + (qd + 2.0 * v2 + 2.0 * v3 + v4) * (h / 6.0);
                self.qd = qd + (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (h / 6.0);
            }
            self.t += dt;
        }
        self.outputs_with(inp, &set_strokes)
    }

    /// Outputs at the current state for inputs `inp` (no time advance).
    pub fn outputs(&mut self, inp: &ArmInputs) -> ArmResult<ArmOutputs> {
        self.set_payload(inp.payload)?;
        self.model.check_q(&inp.q_set)?;
        let s = self.model.strokes(&inp.q_set)?;
        self.outputs_with(inp, &[s[0].d, s[1].d, s[2].d])
    }

    fn outputs_with(&self, inp: &ArmInputs, set_strokes: &[f64; 3]) -> ArmResult<ArmOutputs> {
        let (q, qd) = (self.q, self.qd);
        let (tau, st, err, tm, force) = self.drive(&q, &qd, &inp.q_set, set_strokes)?;
        let qdd = self.accel(&q, &qd, &tau, &inp.base);
        let motion = self.dynamics.motion(&q, &qd, &qdd, &inp.base);
        let (_, support) =
            self.dynamics
                .rnea_motion(&motion, &self.model.gravity_vector(), &[Wrench::ZERO; N]);
        let mut ratio = [0.0; 5];
        for k in 0..3 {
            ratio[k] = tm[k].abs() / self.model.screws[k].rated_torque;
        }
        for (n, dd) in self.model.direct.iter().enumerate() {
            ratio[3 + n] = tau[dd.index].abs() / dd.rated_torque;
        }
        Ok(ArmOutputs {
            t: self.t,
            q,
            qd,
            joint_torque: tau,
            stroke: [st[0].d, st[1].d, st[2].d],
            screw_force: force,
            motor_torque: tm,
            torque_ratio: ratio,
            servo_error_counts: err,
            gripper: self.model.gripper_position(&q),
            shoulder_wrench: -support,
        })
    }
}
