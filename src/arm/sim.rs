//! The servo-driven arm, stepped in time: the model the `KubirArm` co-simulation unit wraps.
//!
//! Each screw joint is a motor position loop on the encoder: the set-point angle `q_set` becomes a stroke
//! `d(q_set)` and a motor angle `2π A d / l_b`; the error in counts `e = (d_set − d) A N / l_b` drives the motor
//! torque `τ_m = k_p e − b_m ω_m`; the screw force is `F = 2π η A τ_m / l_b` (eq. (4.5) inverted) and the joint
//! torque `τ = F ∂d/∂q` (or the thesis's constant arm). `k_p` is the Table 5.5 gain; `b_m` gives the configured
//! damping ratio about the load-test posture with the current payload. Motor rotor inertia and friction are not
//! modelled (not given by the thesis). The yaw and roll joints are joint-space PD loops.
//!
//! The state `(q, q̇)` follows `M(q) q̈ = τ_drive(q, q̇) − c(q, q̇) − g(q)` (core RNEA for the bias, CRBA for
//! `M`, moving base). The identified servo loops make it stiff (real eigenvalues to about −2·10⁴ 1/s with
//! 10 kg, against oscillating modes below 120 1/s), so the default integrator
//! ([`IntegratorKind::Ros34pw2`], `servo.integrator` of the arm data) is the L-stable Rosenbrock-W method
//! ROS34PW2 of order 3 that treats the drives' stiffness and damping linearly implicitly, with an embedded
//! order-2 error estimate and steps of up to `servo.max_step` (1 ms: one internal step per 1 ms communication
//! step when nothing changes fast). [`IntegratorKind::Rk4`] (explicit RK4 at a fixed step) is the reference
//! `tests/arm_sim_accuracy.rs` compares against at 5 µs. Base motion (linear acceleration, angular velocity and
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

use super::error::ArmError;
use super::error::{finite, ArmResult};
use super::model::Matrix5;
use super::model::{ArmModel, Vector5, N, SCREW_DOFS};
use super::params::IntegratorKind;
use super::slider_crank::JointStroke;
use crate::dynamics::{BaseMotion, ChainDynamics, ChainKernel, Wrench};
use nalgebra::{SMatrix, SVector, Vector3};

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

/// Smallest internal step of the adaptive integration, as a fraction of the communication step.
pub const MIN_STEP_FRACTION: f64 = 1.0 / 4096.0;

/// Most internal steps of `max_step` one call of [`ArmSim::step`] takes (10⁶: 1000 s of arm time at 1 ms, a few
/// seconds of computing); a longer step is refused instead of running for hours.
pub const MAX_INTERNAL_STEPS: usize = 1_000_000;

/// Relative slack of `dt / max_step` before a further internal step is taken: a communication step a few ulp
/// over 1 ms (as masters that accumulate their time produce) takes one 1 ms step, not two.
const STEP_COUNT_SLACK: f64 = 1e-9;

/// The number of fixed internal steps of at most `max_step` (within [`STEP_COUNT_SLACK`]) that cover `dt`.
fn internal_steps(dt: f64, max_step: f64) -> ArmResult<usize> {
    let steps = dt / max_step;
    if steps > MAX_INTERNAL_STEPS as f64 * (1.0 + STEP_COUNT_SLACK) {
        return Err(ArmError::StepTooLong {
            dt,
            steps,
            max_step,
            limit: MAX_INTERNAL_STEPS,
            longest: MAX_INTERNAL_STEPS as f64 * max_step,
        });
    }
    Ok((steps - STEP_COUNT_SLACK * steps.max(1.0)).ceil().max(1.0) as usize)
}

/// The length of each of the `n` internal steps ([`internal_steps`]) over `dt`: `max_step` itself when `dt` is `n`
/// of them within [`STEP_COUNT_SLACK`], so a communication step a few ulp off a multiple of `max_step` integrates
/// exactly like the multiple (the time still advances by `dt`; the difference is below 1e-9 of the step), else
/// `dt / n`.
fn internal_step(dt: f64, n: usize, max_step: f64) -> f64 {
    let whole = n as f64 * max_step;
    if (dt - whole).abs() <= STEP_COUNT_SLACK * whole {
        max_step
    } else {
        dt / n as f64
    }
}

/// Step-size factor after a step with local error `err` (in tolerances) for an error estimate of order 3 in
/// `h`: `0.9 err^(−1/3)`, kept within [0.2, 5].
fn step_factor(err: f64) -> f64 {
    if err <= 0.0 {
        5.0
    } else {
        (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 5.0)
    }
}

/// Coefficients of ROS34PW2 (Rang & Angermann, BIT 45 (2005) 761–787, Table 4.1, in the α/γ form of Hairer &
/// Wanner IV.7): `α_ij` (`A`), `γ_ij` (`G`), `γ`, weights `b` (order 3) and `b̂` (embedded order 2). Stiffly
/// accurate (`b_i = α_4i + γ_4i`, `b_4 = γ`) and L-stable.
mod ros34pw2 {
    pub const GAMMA: f64 = 4.358_665_215_084_59e-1;
    pub const A: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [8.717_330_430_169_18e-1, 0.0, 0.0],
        [8.445_706_001_536_942e-1, -1.129_906_423_648_418_5e-1, 0.0],
        [0.0, 0.0, 1.0],
    ];
    pub const G: [[f64; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [-8.717_330_430_169_18e-1, 0.0, 0.0],
        [-9.033_805_701_304_408e-1, 5.418_067_238_809_533e-2, 0.0],
        [
            2.421_238_070_609_534_6e-1,
            -1.223_250_583_904_514_7,
            5.452_602_553_351_021e-1,
        ],
    ];
    pub const B: [f64; 4] = [
        2.421_238_070_609_534_6e-1,
        -1.223_250_583_904_514_7,
        1.545_260_255_335_102,
        4.358_665_215_084_59e-1,
    ];
    pub const B_HAT: [f64; 4] = [
        3.781_090_314_581_937e-1,
        -9.604_229_221_242_318e-2,
        0.5,
        2.179_332_607_542_295e-1,
    ];
}

/// Drive torques, strokes, servo errors (counts), motor torques (N·m), screw forces (N).
type DriveOut = (Vector5, [JointStroke; 3], [f64; 3], [f64; 3], [f64; 3]);

/// The servo-driven arm. Owns its model; no allocation per step.
#[derive(Debug, Clone)]
pub struct ArmSim {
    model: ArmModel,
    dynamics: ChainDynamics<N>,
    /// `dynamics` prepared once per payload for the inverse dynamics and mass matrix of every internal step.
    kernel: ChainKernel<N>,
    payload: f64,
    motor_damping: [f64; 3],
    q: Vector5,
    qd: Vector5,
    t: f64,
    stats: StepStats,
    /// Linearised servo part of the exponential integrator, kept while the arm stays near its reference.
    lin: Option<Linearization>,
}

/// Where the exponential integrator linearised the servo part: joint angles (rad), internal step (s) and
/// payload (kg). Part of the state that continues bit for bit ([`ArmSim::linearization_point`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearizationPoint {
    /// Joint angles of the reference (rad).
    pub q: Vector5,
    /// Internal step the exponential was taken for (s).
    pub h: f64,
    /// Payload of the reference (kg).
    pub payload: f64,
}

/// The servo part linearised at a [`LinearizationPoint`]: mass matrix, drive stiffness and damping, and
/// `e^{hA}` of `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`.
#[derive(Debug, Clone)]
struct Linearization {
    at: LinearizationPoint,
    m: Matrix5,
    minv: Matrix5,
    k: Vector5,
    c: Vector5,
    ez: SMatrix<f64, 10, 10>,
}

/// Counters of the internal steps since the sim was made (diagnostics; not part of the state).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Accepted internal steps.
    pub accepted: u64,
    /// Steps rejected by the error test.
    pub rejected: u64,
    /// Steps retried because a stage left the joint or screw ranges.
    pub failed: u64,
    /// Linearisations of the exponential integrator (each one matrix exponential).
    pub relinearized: u64,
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
            kernel: dynamics.kernel(),
            dynamics,
            motor_damping,
            q: q0,
            qd: Vector5::zeros(),
            t: 0.0,
            stats: StepStats::default(),
            lin: None,
        })
    }

    /// The model.
    pub fn model(&self) -> &ArmModel {
        &self.model
    }

    /// Internal step counters since construction.
    pub fn stats(&self) -> StepStats {
        self.stats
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

    /// Puts the arm at rest in its static equilibrium for the inputs `inp` (set-points, payload, base
    /// acceleration held): the joint angles where the drives' torques balance gravity and the base's specific
    /// force, `τ_drive(q, 0) = g(q) − …`, i.e. zero acceleration at zero rate. Newton's method from the
    /// set-points with a finite-difference Jacobian (the servo droop is small: a few encoder counts per
    /// kilogram); returns the number of iterations. The time is kept.
    pub fn settle(&mut self, inp: &ArmInputs) -> ArmResult<usize> {
        /// Largest residual joint acceleration accepted (rad/s²): about 1e-9 of gravity over a 1 m arm.
        const TOLERANCE: f64 = 1e-8;
        const MAX_ITERATIONS: usize = 30;
        self.set_payload(inp.payload)?;
        self.model.check_q(&inp.q_set)?;
        let s = self.model.strokes(&inp.q_set)?;
        let set = [s[0].d, s[1].d, s[2].d];
        let zero = Vector5::zeros();
        let residual = |q: &Vector5| -> ArmResult<Vector5> {
            let (tau, ..) = self.drive(q, &zero, &inp.q_set, &set)?;
            Ok(self.accel(q, &zero, &tau, &inp.base))
        };
        let mut q = self.q;
        let mut r = residual(&q)?;
        let mut iterations = 0;
        while r.amax() > TOLERANCE {
            if iterations == MAX_ITERATIONS {
                return Err(ArmError::InvalidParameter {
                    name: "static equilibrium residual (rad/s^2)".into(),
                    value: r.amax(),
                    reason:
                        "Newton did not reach 1e-8 rad/s^2 in 30 iterations from the set-points",
                });
            }
            let mut jac = Matrix5::zeros();
            for j in 0..N {
                let dq = 1e-7 * (1.0 + q[j].abs());
                let mut qp = q;
                qp[j] += dq;
                jac.set_column(j, &((residual(&qp)? - r) / dq));
            }
            let step = jac.lu().solve(&r).ok_or(ArmError::InvalidParameter {
                name: "static equilibrium".into(),
                value: r.amax(),
                reason:
                    "singular drive stiffness at the start posture (no equilibrium to start from)",
            })?;
            q -= step;
            r = residual(&q)?;
            iterations += 1;
        }
        self.model.check_q(&q)?;
        self.q = q;
        self.qd = zero;
        self.lin = None;
        Ok(iterations)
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
            self.kernel = self.dynamics.kernel();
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
        self.kernel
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

    /// Stiffness `K` (N·m/rad) and damping `C` (N·m·s/rad) of the drives about `(q, q̇)`: the diagonal of
    /// `−∂τ/∂q` and `−∂τ/∂q̇` of [`ArmSim::drive`] without the slowly varying terms (∂(∂d/∂q)/∂q times the force,
    /// ∂(∂d/∂q)/∂q times q̇ in the damping). Clamped at 0, so `M + γhC + γ²h²K` stays positive definite under
    /// any force mapping. These are what make the arm stiff; the rigid-body terms are not in the Jacobian.
    fn drive_stiffness(&self, st: &[JointStroke; 3]) -> (Vector5, Vector5) {
        let (mut k, mut c) = (Vector5::zeros(), Vector5::zeros());
        for (n, &i) in SCREW_DOFS.iter().enumerate() {
            let d = &self.model.screws[n];
            let counts_per_m = d.reduction * self.model.encoder_counts_per_rev / d.lead;
            // joint torque per unit motor torque and the motor torque per unit joint displacement/rate
            let t_per_tm = d.joint.torque_of_force(
                self.model.force_mapping,
                &st[n],
                d.force_of_motor_torque(1.0),
            );
            k[i] = (t_per_tm * d.servo_gain * counts_per_m * st[n].dd_dq).max(0.0);
            c[i] = (t_per_tm * self.motor_damping[n] * d.motor_rad_per_m() * st[n].dd_dq).max(0.0);
        }
        for dd in &self.model.direct {
            k[dd.index] = dd.stiffness.max(0.0);
            c[dd.index] = dd.damping.max(0.0);
        }
        (k, c)
    }

    /// Advances by `dt` (s) and returns the outputs at the end of the step. The inputs are held over the step.
    /// With [`IntegratorKind::Ros34pw2`] the internal steps adapt to the local error (the first try of every
    /// call is `min(dt, max_step)`, so the result depends only on the state, the inputs and `dt`); with
    /// [`IntegratorKind::Rk4`] and [`IntegratorKind::Etd2`] they are fixed at `dt / n`, `n = ceil(dt / max_step)`
    /// within a relative 1e-9 (so 1 ms + 1 ulp is one step of 1 ms). A step of more than
    /// [`MAX_INTERNAL_STEPS`] × `max_step` is refused ([`ArmError::StepTooLong`]).
    pub fn step(&mut self, dt: f64, inp: &ArmInputs) -> ArmResult<ArmOutputs> {
        finite("dt", dt)?;
        assert!(dt >= 0.0, "step size must be >= 0, got {dt}");
        self.set_payload(inp.payload)?;
        self.model.check_q(&inp.q_set)?;
        let sset = self.model.strokes(&inp.q_set)?;
        let set_strokes = [sset[0].d, sset[1].d, sset[2].d];
        if dt > 0.0 {
            let (q, qd) = match self.model.integration.method {
                IntegratorKind::Rk4 => self.rk4(dt, inp, &set_strokes)?,
                IntegratorKind::Ros34pw2 => self.rosenbrock(dt, inp, &set_strokes)?,
                IntegratorKind::Etd2 => self.etd2(dt, inp, &set_strokes)?,
            };
            self.q = q;
            self.qd = qd;
            self.t += dt;
        }
        self.outputs_with(inp, &set_strokes)
    }

    /// Fixed-step classical RK4 over `dt` from the current state; returns the end state.
    fn rk4(
        &self,
        dt: f64,
        inp: &ArmInputs,
        set_strokes: &[f64; 3],
    ) -> ArmResult<(Vector5, Vector5)> {
        let n = internal_steps(dt, self.model.integration.max_step)?;
        let h = internal_step(dt, n, self.model.integration.max_step);
        let f = |q: &Vector5, qd: &Vector5| -> ArmResult<Vector5> {
            let (tau, ..) = self.drive(q, qd, &inp.q_set, set_strokes)?;
            Ok(self.accel(q, qd, &tau, &inp.base))
        };
        let (mut q, mut qd) = (self.q, self.qd);
        for _ in 0..n {
            let a1 = f(&q, &qd)?;
            let (q2, v2) = (q + qd * (0.5 * h), qd + a1 * (0.5 * h));
            let a2 = f(&q2, &v2)?;
            let (q3, v3) = (q + v2 * (0.5 * h), qd + a2 * (0.5 * h));
            let a3 = f(&q3, &v3)?;
            let (q4, v4) = (q + v3 * h, qd + a3 * h);
            let a4 = f(&q4, &v4)?;
            q += (qd + 2.0 * v2 + 2.0 * v3 + v4) * (h / 6.0);
            qd += (a1 + 2.0 * a2 + 2.0 * a3 + a4) * (h / 6.0);
        }
        Ok((q, qd))
    }

    /// Adaptive ROS34PW2 over `dt` from the current state; returns the end state. A trial step whose stages
    /// leave the joint or screw ranges is retried 4× shorter; only a failure at the smallest step
    /// ([`MIN_STEP_FRACTION`] of `dt`) is returned.
    fn rosenbrock(
        &mut self,
        dt: f64,
        inp: &ArmInputs,
        set_strokes: &[f64; 3],
    ) -> ArmResult<(Vector5, Vector5)> {
        let integ = self.model.integration;
        internal_steps(dt, integ.max_step)?;
        let h_min = dt * MIN_STEP_FRACTION;
        let (mut q, mut qd) = (self.q, self.qd);
        let mut done = 0.0;
        let mut h = dt.min(integ.max_step);
        loop {
            let rest = dt - done;
            // take the rest whole when the proposal would leave a sliver of under 1 % of a step
            let last = h >= rest * 0.99;
            let h_try = if last { rest } else { h };
            let trial = self.ros34pw2_step(&q, &qd, h_try, inp, set_strokes);
            match trial {
                Ok((q1, qd1, err)) if err <= 1.0 => {
                    self.stats.accepted += 1;
                    q = q1;
                    qd = qd1;
                    if last {
                        return Ok((q, qd));
                    }
                    done += h_try;
                    h = (h_try * step_factor(err)).min(integ.max_step);
                }
                Ok((_, _, err)) => {
                    self.stats.rejected += 1;
                    if h_try <= h_min {
                        return Err(ArmError::StepFailed {
                            t: self.t + done,
                            h: h_try,
                            reason: format!(
                                "local error {err:.3e} x tolerance at the smallest step"
                            ),
                        });
                    }
                    h = (h_try * step_factor(err)).max(h_min);
                }
                Err(e) => {
                    self.stats.failed += 1;
                    if h_try <= h_min {
                        return Err(e);
                    }
                    h = (h_try * 0.25).max(h_min);
                }
            }
        }
    }

    /// One ROS34PW2 step of size `h` from `(q, q̇)`: the end state and the local error estimate in units of the
    /// tolerances (max norm; ≤ 1 accepts).
    ///
    /// With `x = (q, q̇)`, `f(x) = (q̇, q̈(q, q̇))` and the approximate Jacobian
    /// `J = [[0, I], [−M⁻¹K, −M⁻¹C]]` (`M` the mass matrix, `K`, `C` the drive stiffness and damping, all at the
    /// step start), each stage `(I − γhJ) k_i = h f(x + Σ α_ij k_j) + hJ Σ γ_ij k_j` reduces to the 5 × 5
    /// symmetric positive definite system `(M + γhC + γ²h²K) k_q̇ = M r_q̇ − γhK r_q` with `k_q = r_q + γh k_q̇`
    /// (`r` the right-hand side): one Cholesky factorisation per step, one forward-dynamics evaluation per
    /// stage. A W-method, so the order 3 does not depend on the Jacobian being exact.
    fn ros34pw2_step(
        &self,
        q: &Vector5,
        qd: &Vector5,
        h: f64,
        inp: &ArmInputs,
        set_strokes: &[f64; 3],
    ) -> ArmResult<(Vector5, Vector5, f64)> {
        use ros34pw2::{A, B, B_HAT, G, GAMMA};
        let gravity = self.model.gravity_vector();
        let no_ext = [Wrench::ZERO; N];
        let (tau, st, ..) = self.drive(q, qd, &inp.q_set, set_strokes)?;
        let (kk, cc) = self.drive_stiffness(&st);
        let m0 = self.kernel.mass_matrix(q);
        let bias = self
            .kernel
            .rnea(q, qd, &Vector5::zeros(), &inp.base, &gravity, &no_ext);
        // M a = τ − bias, so M f_q̇ is τ − bias itself at the first stage
        let mut m_a = tau - bias;
        let gh = GAMMA * h;
        let mut s = m0;
        for i in 0..N {
            s[(i, i)] += gh * cc[i] + gh * gh * kk[i];
        }
        let s = nalgebra::Cholesky::new(s).expect("M + γhC + γ²h²K is positive definite");
        let mut kq = [Vector5::zeros(); 4];
        let mut kv = [Vector5::zeros(); 4];
        for i in 0..4 {
            let (mut yq, mut yv) = (*q, *qd);
            let (mut gq, mut gv) = (Vector5::zeros(), Vector5::zeros());
            for j in 0..i {
                yq += kq[j] * A[i][j];
                yv += kv[j] * A[i][j];
                gq += kq[j] * G[i][j];
                gv += kv[j] * G[i][j];
            }
            if i > 0 {
                let (tau, ..) = self.drive(&yq, &yv, &inp.q_set, set_strokes)?;
                m_a = m0 * self.accel(&yq, &yv, &tau, &inp.base);
            }
            let rq = (yv + gv) * h;
            let rhs = m_a * h
                - (kk.component_mul(&gq) + cc.component_mul(&gv)) * h
                - kk.component_mul(&rq) * gh;
            kv[i] = s.solve(&rhs);
            kq[i] = rq + kv[i] * gh;
        }
        let (mut q1, mut qd1) = (*q, *qd);
        let (mut eq, mut ev) = (Vector5::zeros(), Vector5::zeros());
        for i in 0..4 {
            q1 += kq[i] * B[i];
            qd1 += kv[i] * B[i];
            eq += kq[i] * (B[i] - B_HAT[i]);
            ev += kv[i] * (B[i] - B_HAT[i]);
        }
        let integ = &self.model.integration;
        let err = (eq.amax() / integ.tol_q).max(ev.amax() / integ.tol_qd);
        if !err.is_finite() {
            return Err(ArmError::NonFinite {
                what: "local error estimate of the arm integration".into(),
                value: err,
            });
        }
        Ok((q1, qd1, err))
    }

    /// Fixed-step ETD2RK over `dt` from the current state: `n` steps of `dt / n` ([`internal_steps`],
    /// [`internal_step`]), the
    /// linearisation refreshed when the arm has moved more than `relinearize_q` from it, the payload more than
    /// `relinearize_payload`, or the step changed. Returns the end state.
    fn etd2(
        &mut self,
        dt: f64,
        inp: &ArmInputs,
        set_strokes: &[f64; 3],
    ) -> ArmResult<(Vector5, Vector5)> {
        let integ = self.model.integration;
        let n = internal_steps(dt, integ.max_step)?;
        let h = internal_step(dt, n, integ.max_step);
        let (mut q, mut qd) = (self.q, self.qd);
        for _ in 0..n {
            let stale = match &self.lin {
                None => true,
                Some(l) => {
                    (l.at.h - h).abs() > STEP_COUNT_SLACK * h
                        || (self.payload - l.at.payload).abs() > integ.relinearize_payload
                        || (q - l.at.q).amax() > integ.relinearize_q
                }
            };
            if stale {
                self.lin = Some(self.linearize(&q, h)?);
                self.stats.relinearized += 1;
            }
            let lin = self.lin.as_ref().expect("linearised above");
            (q, qd) = self.etd2_step(lin, &q, &qd, h, inp, set_strokes)?;
            self.stats.accepted += 1;
        }
        Ok((q, qd))
    }

    /// The servo part linearised at `q` for the step `h` (current payload).
    fn linearize(&self, q: &Vector5, h: f64) -> ArmResult<Linearization> {
        let st = self.strokes_in_screw(q)?;
        let (k, c) = self.drive_stiffness(&st);
        let m = self.kernel.mass_matrix(q);
        let minv = nalgebra::Cholesky::new(m)
            .expect("arm mass matrix is positive definite")
            .inverse();
        let mut z = SMatrix::<f64, 10, 10>::zeros();
        for i in 0..N {
            z[(i, N + i)] = h;
            for j in 0..N {
                z[(N + i, j)] = -h * minv[(i, j)] * k[j];
                z[(N + i, N + j)] = -h * minv[(i, j)] * c[j];
            }
        }
        Ok(Linearization {
            at: LinearizationPoint {
                q: *q,
                h,
                payload: self.payload,
            },
            m,
            minv,
            k,
            c,
            ez: z.exp(),
        })
    }

    /// Where the exponential integrator currently linearises (None before its first step). With
    /// [`ArmSim::state`] it is what a restored sim needs to continue bit for bit.
    pub fn linearization_point(&self) -> Option<LinearizationPoint> {
        self.lin.as_ref().map(|l| l.at)
    }

    /// Restores a [`ArmSim::linearization_point`] (recomputed from the point, so bit for bit the same).
    pub fn set_linearization_point(&mut self, p: Option<LinearizationPoint>) -> ArmResult<()> {
        let Some(p) = p else {
            self.lin = None;
            return Ok(());
        };
        self.model.check_q(&p.q)?;
        if !(p.h.is_finite() && p.h > 0.0) {
            return Err(ArmError::InvalidParameter {
                name: "linearization step".into(),
                value: p.h,
                reason: "must be finite and > 0",
            });
        }
        self.set_payload(p.payload)?;
        self.lin = Some(self.linearize(&p.q, p.h)?);
        Ok(())
    }

    /// One ETD2RK step (Cox & Matthews 2002, exponential time differencing of order 2) of size `h` from
    /// `x = (q, q̇)` with the linearisation `lin` (`A`, `Z = hA`):
    /// `U = x + φ1(Z) h f(x)`, `x₁ = U + φ2(Z) h D`, `D = f(U) − f(x) − A (U − x)`,
    /// `φ1(Z) = Z⁻¹(e^Z − I)`, `φ2(Z) = Z⁻¹(φ1(Z) − I)`. `f` is the full dynamics at every evaluation (current
    /// mass matrix, drives, rigid-body terms); `A` only has to carry the stiffness, so it may lag (the method is
    /// of order 2 for any `A` that leaves a non-stiff remainder). `Z⁻¹` is applied through the block structure,
    /// `A⁻¹ (w₁, w₂) = (−K⁻¹(M w₂ + C w₁), w₁)`, which needs every `K_i > 0`.
    fn etd2_step(
        &self,
        lin: &Linearization,
        q: &Vector5,
        qd: &Vector5,
        h: f64,
        inp: &ArmInputs,
        set_strokes: &[f64; 3],
    ) -> ArmResult<(Vector5, Vector5)> {
        type V10 = SVector<f64, 10>;
        let stack = |a: &Vector5, b: &Vector5| {
            let mut o = V10::zeros();
            o.fixed_rows_mut::<N>(0).copy_from(a);
            o.fixed_rows_mut::<N>(N).copy_from(b);
            o
        };
        let split = |w: &V10| {
            (
                w.fixed_rows::<N>(0).into_owned(),
                w.fixed_rows::<N>(N).into_owned(),
            )
        };
        let zinv = |w: &V10| {
            let (w1, w2) = split(w);
            stack(
                &(-(lin.m * w2 + lin.c.component_mul(&w1)).component_div(&lin.k) / h),
                &(w1 / h),
            )
        };
        let phi1 = |v: &V10| zinv(&(lin.ez * v - v));
        let (tau, ..) = self.drive(q, qd, &inp.q_set, set_strokes)?;
        let f0 = stack(qd, &self.accel(q, qd, &tau, &inp.base));
        let du = phi1(&(f0 * h));
        let (dq, dv) = split(&du);
        let (uq, uv) = (q + dq, qd + dv);
        let (tau_u, ..) = self.drive(&uq, &uv, &inp.q_set, set_strokes)?;
        let fu = stack(&uv, &self.accel(&uq, &uv, &tau_u, &inp.base));
        let a_du = stack(
            &dv,
            &(-(lin.minv * (lin.k.component_mul(&dq) + lin.c.component_mul(&dv)))),
        );
        let d = (fu - f0 - a_du) * h;
        let (cq, cv) = split(&zinv(&(phi1(&d) - d)));
        let (q1, qd1) = (uq + cq, uv + cv);
        for i in 0..N {
            finite("joint angle after an integration step", q1[i])?;
            finite("joint rate after an integration step", qd1[i])?;
        }
        Ok((q1, qd1))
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
