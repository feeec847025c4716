//! KubirArm: one KUBIR-2 arm of seed 001 as a co-simulation unit (instantiate twice for two arms).
//!
//! **INTERIM DYNAMICS.** Until the arm model of `src/arm` lands, this adapter computes through a small documented
//! stand-in, so the FMI layer can be proven end to end with the final variable list of design.md:
//!
//! - kinematics: standard DH of seed 001 Table 3.1, `A = Rz(θ) Tz(d) Tx(a) Rx(α)`, lengths from
//!   `resources/KubirArm.toml`;
//! - each joint i is a position servo with a second-order response, decoupled:
//!   `J_i q̈_i = kp_i (q_set,i − q_i) − kd_i q̇_i + τ_load,i`, with the load of lumped masses (each link's mass at
//!   its distal frame origin, the payload at the gripper, frame 5):
//!   `τ_load = Σ_k J_v,k(q)ᵀ m_k (g − a_base)`, `g = (0, 0, −g)` in the base (shoulder) frame, z up;
//! - RK4 sub-steps of at most [`MAX_SUBSTEP`] inside each communication step;
//! - ball-screw joints 2–4 (shoulder, elbow, wrist, Table 4.1): stroke `s = r q`, force `F = τ / r`, motor
//!   torque `τ_m = F l_b / (2π η A)` (seed 001 IN-A7), ratio `τ_m / τ_rated`;
//! - servo error in encoder pulses: `(q_set − q) · ppr · n_motor` with the motor revolutions per joint
//!   revolution `n_motor = 2π r A / l_b` (ball screws) or the harmonic ratio (joints 1 and 5);
//! - gripper deflection `δ = c · m_payload (g − a_base)` (isotropic compliance `c`, Table 5.3 slope);
//! - reaction wrench on the trunk at the shoulder, quasi-static: `F = Σ m_k (g − a_base)`,
//!   `M = Σ p_k × m_k (g − a_base)`. The base angular velocity and acceleration inputs are declared but not used
//!   by the interim dynamics, so nothing declares a dependency on them.
use super::error::CosimError;
use super::model::{CosimModel, StepOutcome, Values};
use super::state::{fnv1a, StateReader, StateWriter};
use super::vars::{Declare, DefaultExperiment, ModelInfo};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;

/// Default robot data copied into `resources/` at packaging.
pub const DEFAULT_RESOURCE: &str = include_str!("resources/KubirArm.toml");
/// Largest internal integration step (s).
pub const MAX_SUBSTEP: f64 = 2.5e-4;
const N: usize = 5;
const BALL_SCREW_JOINTS: [usize; 3] = [1, 2, 3];
const BALL_SCREW_NAMES: [&str; 3] = ["shoulder", "elbow", "wrist"];

/// Robot data of `resources/KubirArm.toml`.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct ArmData {
    pub geometry: Geometry,
    pub mass: Mass,
    pub drive: Drive,
    pub structure: Structure,
    pub environment: Environment,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    pub d5: f64,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Mass {
    pub link: [f64; N],
    pub joint_inertia: [f64; N],
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Drive {
    pub lead_mm: [f64; 3],
    pub efficiency: [f64; 3],
    pub reduction: [f64; 3],
    #[serde(rename = "rated_torque_Nmm")]
    pub rated_torque_nmm: [f64; 3],
    pub crank_radius: [f64; 3],
    pub harmonic_ratio: [f64; 2],
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Structure {
    pub compliance: f64,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    pub g: f64,
}

impl ArmData {
    /// Parses and checks the robot data.
    pub fn parse(text: &str, path: &Path) -> Result<Self, CosimError> {
        let d: ArmData = toml::from_str(text).map_err(|e| CosimError::ResourceInvalid {
            path: path.into(),
            message: e.to_string(),
        })?;
        let bad = |m: String| {
            Err(CosimError::ResourceInvalid {
                path: path.into(),
                message: m,
            })
        };
        for (i, j) in d.mass.joint_inertia.iter().enumerate() {
            if !(*j > 0.0) {
                return bad(format!("mass.joint_inertia[{i}] = {j} kg m^2 must be > 0"));
            }
        }
        for (i, r) in d.drive.crank_radius.iter().enumerate() {
            if !(*r > 0.0) || !(d.drive.lead_mm[i] > 0.0) || !(d.drive.efficiency[i] > 0.0) {
                return bad(format!(
                    "drive entry {i}: crank radius {r} m, lead {} mm, efficiency {} must be > 0",
                    d.drive.lead_mm[i], d.drive.efficiency[i]
                ));
            }
        }
        Ok(d)
    }
}

/// Value references of the arm (dense, in declaration order).
#[derive(Debug, Clone, Copy)]
pub struct ArmVrs {
    pub kp: [u32; N],
    pub kd: [u32; N],
    pub q0: [u32; N],
    pub ppr: u32,
    pub q_set: [u32; N],
    pub base_acc: [u32; 3],
    pub base_omega: [u32; 3],
    pub base_alpha: [u32; 3],
    pub payload: u32,
    pub q: [u32; N],
    pub qd: [u32; N],
    pub stroke: [u32; 3],
    pub force: [u32; 3],
    pub motor_torque: [u32; 3],
    pub torque_ratio: [u32; 3],
    pub servo_error: [u32; N],
    pub grip_rigid: [u32; 3],
    pub grip_deflection: [u32; 3],
    pub grip_total: [u32; 3],
    pub reaction_force: [u32; 3],
    pub reaction_moment: [u32; 3],
}

const XYZ: [&str; 3] = ["x", "y", "z"];
/// Servo gains of the defaults: ω_n = 30 rad/s, ζ = 0.7 on the default joint inertias of the TOML.
const KP: [f64; N] = [45.0, 360.0, 108.0, 18.0, 4.5];
const KD: [f64; N] = [2.1, 16.8, 5.04, 0.84, 0.21];

fn declare() -> (Declare, ArmVrs) {
    let mut d = Declare::new();
    let none = (None, None);
    let pos = (Some(0.0), None);
    let kp = std::array::from_fn(|i| {
        d.param(
            &format!("servo.kp[{}]", i + 1),
            "N.m/rad",
            KP[i],
            pos,
            &format!("Position gain of the servo of joint {}", i + 1),
        )
    });
    let kd = std::array::from_fn(|i| {
        d.param(
            &format!("servo.kd[{}]", i + 1),
            "N.m.s/rad",
            KD[i],
            pos,
            &format!("Rate gain of the servo of joint {}", i + 1),
        )
    });
    let q0 = std::array::from_fn(|i| {
        d.param(
            &format!("q0[{}]", i + 1),
            "rad",
            0.0,
            (Some(-std::f64::consts::PI), Some(std::f64::consts::PI)),
            &format!(
                "Initial angle of joint {} (DH θ of seed 001 Table 3.1)",
                i + 1
            ),
        )
    });
    let ppr = d.param_int(
        "encoder.ppr",
        2000,
        (Some(1.0), None),
        "Encoder resolution, pulses per motor revolution (not given by seed 001: chosen)",
    );
    let q_set = std::array::from_fn(|i| {
        d.input(
            &format!("q_set[{}]", i + 1),
            "rad",
            0.0,
            none,
            &format!("Set-point of joint {}", i + 1),
        )
    });
    let base_acc = std::array::from_fn(|i| {
        d.input(&format!("base.acc.{}", XYZ[i]), "m/s2", 0.0, none, &format!("Linear acceleration of the shoulder (arm base), {} in the arm base frame (from BipedGait)", XYZ[i]))
    });
    let base_omega = std::array::from_fn(|i| {
        d.input(&format!("base.omega.{}", XYZ[i]), "rad/s", 0.0, none, &format!("Angular velocity of the arm base, {} in the arm base frame (from BipedGait; unused by the interim dynamics)", XYZ[i]))
    });
    let base_alpha = std::array::from_fn(|i| {
        d.input(&format!("base.alpha.{}", XYZ[i]), "rad/s2", 0.0, none, &format!("Angular acceleration of the arm base, {} in the arm base frame (from BipedGait; unused by the interim dynamics)", XYZ[i]))
    });
    let payload = d.input(
        "payload.mass",
        "kg",
        0.0,
        (Some(0.0), Some(50.0)),
        "Payload mass held at the gripper centre",
    );
    let deps_q: Vec<[u32; 1]> = q_set.iter().map(|v| [*v]).collect();
    let q = std::array::from_fn(|i| {
        d.output(
            &format!("q[{}]", i + 1),
            "rad",
            &[],
            &format!("Angle of joint {}", i + 1),
        )
    });
    let qd = std::array::from_fn(|i| {
        d.output(
            &format!("qd[{}]", i + 1),
            "rad/s",
            &[],
            &format!("Rate of joint {}", i + 1),
        )
    });
    let stroke = std::array::from_fn(|k| {
        let vr = d.output(
            &format!("ballscrew.{}.stroke", BALL_SCREW_NAMES[k]),
            "m",
            &[],
            &format!(
                "Ball-screw stroke of the {} slider-crank (from q = 0)",
                BALL_SCREW_NAMES[k]
            ),
        );
        d.display(vr, "mm");
        vr
    });
    let force = std::array::from_fn(|k| {
        d.output(
            &format!("ballscrew.{}.force", BALL_SCREW_NAMES[k]),
            "N",
            &deps_q[BALL_SCREW_JOINTS[k]],
            &format!("Axial force of the {} ball screw", BALL_SCREW_NAMES[k]),
        )
    });
    let motor_torque = std::array::from_fn(|k| {
        let vr = d.output(
            &format!("ballscrew.{}.motor_torque", BALL_SCREW_NAMES[k]),
            "N.m",
            &deps_q[BALL_SCREW_JOINTS[k]],
            &format!(
                "Motor torque driving the {} ball screw (seed 001 ch. 4)",
                BALL_SCREW_NAMES[k]
            ),
        );
        d.display(vr, "N.mm");
        vr
    });
    let torque_ratio = std::array::from_fn(|k| {
        d.output(
            &format!("ballscrew.{}.torque_ratio", BALL_SCREW_NAMES[k]),
            "1",
            &deps_q[BALL_SCREW_JOINTS[k]],
            &format!(
                "Motor torque of the {} joint over its rated continuous torque (Table 4.1)",
                BALL_SCREW_NAMES[k]
            ),
        )
    });
    let servo_error = std::array::from_fn(|i| {
        d.output(
            &format!("servo_error[{}]", i + 1),
            "pulse",
            &deps_q[i],
            &format!(
                "Servo error of joint {} in encoder pulses (set-point minus angle)",
                i + 1
            ),
        )
    });
    let grip_rigid = std::array::from_fn(|i| {
        d.output(
            &format!("gripper.rigid.{}", XYZ[i]),
            "m",
            &[],
            &format!(
                "Gripper centre of the rigid arm, {} in the arm base frame",
                XYZ[i]
            ),
        )
    });
    let mut load_deps: Vec<u32> = base_acc.to_vec();
    load_deps.push(payload);
    let grip_deflection = std::array::from_fn(|i| {
        let vr = d.output(
            &format!("gripper.deflection.{}", XYZ[i]),
            "m",
            &load_deps,
            &format!(
                "Structural deflection of the gripper centre, {} in the arm base frame",
                XYZ[i]
            ),
        );
        d.display(vr, "mm");
        vr
    });
    let grip_total = std::array::from_fn(|i| {
        d.output(
            &format!("gripper.total.{}", XYZ[i]),
            "m",
            &load_deps,
            &format!(
                "Gripper centre with structural deflection, {} in the arm base frame",
                XYZ[i]
            ),
        )
    });
    let reaction_force = std::array::from_fn(|i| {
        d.output(&format!("shoulder.force.{}", XYZ[i]), "N", &load_deps, &format!("Force the arm exerts on the trunk at the shoulder, {} in the arm base frame (for BipedGait)", XYZ[i]))
    });
    let reaction_moment = std::array::from_fn(|i| {
        d.output(&format!("shoulder.moment.{}", XYZ[i]), "N.m", &load_deps, &format!("Moment the arm exerts on the trunk about the shoulder, {} in the arm base frame (for BipedGait)", XYZ[i]))
    });
    let vrs = ArmVrs {
        kp,
        kd,
        q0,
        ppr,
        q_set,
        base_acc,
        base_omega,
        base_alpha,
        payload,
        q,
        qd,
        stroke,
        force,
        motor_torque,
        torque_ratio,
        servo_error,
        grip_rigid,
        grip_deflection,
        grip_total,
        reaction_force,
        reaction_moment,
    };
    (d, vrs)
}

/// The declarations of KubirArm.
pub fn model_info() -> ModelInfo {
    let (d, _) = declare();
    ModelInfo::new(
        "KubirArm",
        "One KUBIR-2 arm (seed 001): position servos through ball-screw slider-cranks, load torque, servo error, gripper deflection, shoulder reaction. INTERIM dynamics until src/arm lands.",
        env!("CARGO_PKG_VERSION"),
        d.vars,
        DefaultExperiment { start_time: 0.0, stop_time: 2.0, tolerance: 1e-6, step_size: 1e-3 },
        "KubirArm.toml",
    )
}

/// Value references of KubirArm, for hosts written in Rust (tests, benchmarks).
pub fn vrs() -> ArmVrs {
    declare().1
}

/// The arm model instance.
pub struct KubirArm {
    info: Arc<ModelInfo>,
    vrs: ArmVrs,
    data: ArmData,
    resource_hash: u64,
    values: Values,
    /// Integrator state: q (rad), q̇ (rad/s).
    q: [f64; N],
    qd: [f64; N],
}

type V3 = [f64; 3];
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Frame origins o_0..o_5 and joint axes z_0..z_4 in the base frame (standard DH, Table 3.1).
fn fk(g: &Geometry, q: &[f64; N]) -> ([V3; N + 1], [V3; N]) {
    use std::f64::consts::FRAC_PI_2;
    let dh = [
        (g.a1, FRAC_PI_2, 0.0),
        (g.a2, 0.0, 0.0),
        (g.a3, 0.0, 0.0),
        (0.0, FRAC_PI_2, 0.0),
        (0.0, 0.0, g.d5),
    ];
    // Rotation R (rows) and origin o of the current frame.
    let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut o = [0.0; 3];
    let mut origins = [[0.0; 3]; N + 1];
    let mut axes = [[0.0; 3]; N];
    for i in 0..N {
        axes[i] = [r[0][2], r[1][2], r[2][2]];
        let (a, alpha, d) = dh[i];
        let (st, ct) = q[i].sin_cos();
        let (sa, ca) = alpha.sin_cos();
        // A = Rz(θ) Tz(d) Tx(a) Rx(α): rotation columns and translation in the previous frame.
        let rot = [
            [ct, -st * ca, st * sa],
            [st, ct * ca, -ct * sa],
            [0.0, sa, ca],
        ];
        let p = [a * ct, a * st, d];
        let mut o_new = o;
        for (row, on) in o_new.iter_mut().enumerate() {
            *on += r[row][0] * p[0] + r[row][1] * p[1] + r[row][2] * p[2];
        }
        let mut r_new = [[0.0; 3]; 3];
        for (row, rn) in r_new.iter_mut().enumerate() {
            for (col, v) in rn.iter_mut().enumerate() {
                *v = r[row][0] * rot[0][col] + r[row][1] * rot[1][col] + r[row][2] * rot[2][col];
            }
        }
        r = r_new;
        o = o_new;
        origins[i + 1] = o;
    }
    (origins, axes)
}

impl KubirArm {
    /// A new arm with the robot data `text` (read from `path`, named in errors).
    pub fn new(info: Arc<ModelInfo>, text: &str, path: &Path) -> Result<Self, CosimError> {
        let data = ArmData::parse(text, path)?;
        let values = Values::from_starts(&info);
        Ok(KubirArm {
            vrs: vrs(),
            info,
            data,
            resource_hash: fnv1a(text.as_bytes()),
            values,
            q: [0.0; N],
            qd: [0.0; N],
        })
    }

    fn r(&self, vr: u32) -> f64 {
        self.values.reals[self.info.variables[vr as usize].index]
    }
    fn set(&mut self, vr: u32, x: f64) {
        let i = self.info.variables[vr as usize].index;
        self.values.reals[i] = x;
    }

    /// Effective gravity in the base frame, g − a_base (m/s²).
    fn g_eff(&self) -> V3 {
        let a = self.vrs.base_acc.map(|v| self.r(v));
        [-a[0], -a[1], -self.data.environment.g - a[2]]
    }

    /// Lumped masses (links at distal origins, payload at the gripper).
    fn masses(&self) -> [f64; N] {
        let mut m = self.data.mass.link;
        m[N - 1] += self.r(self.vrs.payload);
        m
    }

    /// Joint accelerations of the interim servo dynamics.
    fn qdd(&self, q: &[f64; N], qd: &[f64; N], u: &Held) -> [f64; N] {
        let tau_load = load_torque(&self.data.geometry, q, &u.m, u.g);
        std::array::from_fn(|i| {
            (u.kp[i] * (u.q_set[i] - q[i]) - u.kd[i] * qd[i] + tau_load[i])
                / self.data.mass.joint_inertia[i]
        })
    }

    fn compute_outputs(&mut self) {
        let v = self.vrs;
        let q = self.q;
        let qd = self.qd;
        let q_set = v.q_set.map(|x| self.r(x));
        let kp = v.kp.map(|x| self.r(x));
        let kd = v.kd.map(|x| self.r(x));
        let ppr = self.values.ints[self.info.variables[v.ppr as usize].index] as f64;
        let g = self.g_eff();
        let m = self.masses();
        let dr = self.data.drive.clone();
        for i in 0..N {
            self.set(v.q[i], q[i]);
            self.set(v.qd[i], qd[i]);
        }
        for k in 0..3 {
            let j = BALL_SCREW_JOINTS[k];
            let tau = kp[j] * (q_set[j] - q[j]) - kd[j] * qd[j];
            let r = dr.crank_radius[k];
            let f = tau / r;
            let lead = dr.lead_mm[k] * 1e-3;
            let tau_m =
                f * lead / (2.0 * std::f64::consts::PI * dr.efficiency[k] * dr.reduction[k]);
            self.set(v.stroke[k], r * q[j]);
            self.set(v.force[k], f);
            self.set(v.motor_torque[k], tau_m);
            self.set(v.torque_ratio[k], tau_m / (dr.rated_torque_nmm[k] * 1e-3));
        }
        for i in 0..N {
            let n_motor = match i {
                0 => dr.harmonic_ratio[0],
                4 => dr.harmonic_ratio[1],
                j => {
                    let k = j - 1;
                    2.0 * std::f64::consts::PI * dr.crank_radius[k] * dr.reduction[k]
                        / (dr.lead_mm[k] * 1e-3)
                }
            };
            self.set(
                v.servo_error[i],
                (q_set[i] - q[i]) / (2.0 * std::f64::consts::PI) * ppr * n_motor,
            );
        }
        let (origins, _) = fk(&self.data.geometry, &q);
        let grip = origins[N];
        let c = self.data.structure.compliance;
        let mp = self.r(v.payload);
        let mut force = [0.0; 3];
        let mut moment = [0.0; 3];
        for k in 0..N {
            let f = g.map(|x| m[k] * x);
            let mk = cross(origins[k + 1], f);
            for a in 0..3 {
                force[a] += f[a];
                moment[a] += mk[a];
            }
        }
        for a in 0..3 {
            let defl = c * mp * g[a];
            self.set(v.grip_rigid[a], grip[a]);
            self.set(v.grip_deflection[a], defl);
            self.set(v.grip_total[a], grip[a] + defl);
            self.set(v.reaction_force[a], force[a]);
            self.set(v.reaction_moment[a], moment[a]);
        }
    }
}

/// Inputs and parameters held constant over one communication step.
struct Held {
    q_set: [f64; N],
    kp: [f64; N],
    kd: [f64; N],
    m: [f64; N],
    g: V3,
}

/// Generalised load torques `Σ_k J_v,kᵀ m_k g` of lumped masses at the distal origins (N·m).
pub fn load_torque(geom: &Geometry, q: &[f64; N], m: &[f64; N], g: V3) -> [f64; N] {
    let (origins, axes) = fk(geom, q);
    let mut tau = [0.0; N];
    for k in 0..N {
        let f = g.map(|x| m[k] * x);
        let p = origins[k + 1];
        // Column j ≤ k of the linear Jacobian of point p: z_j × (p − o_j) (frames numbered from 0).
        for j in 0..=k {
            tau[j] += dot(cross(axes[j], sub(p, origins[j])), f);
        }
    }
    tau
}

impl CosimModel for KubirArm {
    fn info(&self) -> &Arc<ModelInfo> {
        &self.info
    }
    fn values(&self) -> &Values {
        &self.values
    }
    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }
    fn initialize(&mut self, _t0: f64) -> Result<(), CosimError> {
        let v = self.vrs;
        for i in 0..N {
            if self.r(v.kp[i]) < 0.0 || self.r(v.kd[i]) < 0.0 {
                return Err(CosimError::InvalidParameters(format!(
                    "servo gains of joint {} must be >= 0: kp = {}, kd = {}",
                    i + 1,
                    self.r(v.kp[i]),
                    self.r(v.kd[i])
                )));
            }
        }
        self.q = v.q0.map(|x| self.r(x));
        self.qd = [0.0; N];
        self.compute_outputs();
        Ok(())
    }
    fn update_outputs(&mut self, _t: f64) {
        self.compute_outputs();
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, CosimError> {
        let v = self.vrs;
        let held = Held {
            q_set: v.q_set.map(|x| self.r(x)),
            kp: v.kp.map(|x| self.r(x)),
            kd: v.kd.map(|x| self.r(x)),
            m: self.masses(),
            g: self.g_eff(),
        };
        let n = (h / MAX_SUBSTEP).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        for s in 0..n {
            let (q, qd) = (self.q, self.qd);
            let f = |q: &[f64; N], qd: &[f64; N]| self.qdd(q, qd, &held);
            let add = |x: &[f64; N], dx: &[f64; N], c: f64| -> [f64; N] {
                std::array::from_fn(|i| x[i] + c * dx[i])
            };
            let k1v = qd;
            let k1a = f(&q, &qd);
            let (q2, qd2) = (add(&q, &k1v, dt / 2.0), add(&qd, &k1a, dt / 2.0));
            let k2a = f(&q2, &qd2);
            let (q3, qd3) = (add(&q, &qd2, dt / 2.0), add(&qd, &k2a, dt / 2.0));
            let k3a = f(&q3, &qd3);
            let (q4, qd4) = (add(&q, &qd3, dt), add(&qd, &k3a, dt));
            let k4a = f(&q4, &qd4);
            let q_new: [f64; N] = std::array::from_fn(|i| {
                q[i] + dt / 6.0 * (k1v[i] + 2.0 * qd2[i] + 2.0 * qd3[i] + qd4[i])
            });
            let qd_new: [f64; N] = std::array::from_fn(|i| {
                qd[i] + dt / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i])
            });
            if q_new
                .iter()
                .chain(qd_new.iter())
                .any(|x| !x.is_finite() || x.abs() > 1e6)
            {
                let last = t + s as f64 * dt;
                self.compute_outputs();
                return Err(CosimError::StepFailed {
                    t,
                    h,
                    last_successful_time: last,
                    reason: format!(
                        "joint state diverged in sub-step {} of {n} (dt = {dt:e} s)",
                        s + 1
                    ),
                });
            }
            self.q = q_new;
            self.qd = qd_new;
        }
        self.compute_outputs();
        Ok(StepOutcome::Completed)
    }
    fn save_internal(&self, w: &mut StateWriter) {
        w.f64s(&self.q);
        w.f64s(&self.qd);
    }
    fn load_internal(&mut self, r: &mut StateReader) -> Result<(), CosimError> {
        let q = r.f64s(N)?;
        let qd = r.f64s(N)?;
        self.q.copy_from_slice(&q);
        self.qd.copy_from_slice(&qd);
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        self.resource_hash
    }
}
