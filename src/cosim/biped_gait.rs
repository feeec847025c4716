//! BipedGait: the gait of seed 000 as a co-simulation unit.
//!
//! **INTERIM KINEMATICS AND LOADS.** Until the gait model of `src/gait` lands, this adapter computes through a
//! small documented stand-in, so the FMI layer can be proven end to end with the final variable list of design.md:
//!
//! - steps of `T1 = T_d + T_s + T_p`, left support first; the supporting foot stays fixed for the step; the
//!   swinging foot travels from `max(0, (n−1) S_x)` to `(n+1) S_x` during the swing phase on a cycloid
//!   `c(σ) = σ − sin(2πσ)/(2π)` and rises `S_h sin(πσ)`; its pitch goes 0 → α_d (depart), α_d → α_p (swing),
//!   α_p → 0 (place); turning (`S_θ`) and the slope (`g_θ`) are not modelled yet;
//! - the hip (trunk base TB) follows the midpoint of the feet on the cycloid `c(t/T1)` minus `H_a`, sways
//!   `H_b sin(π t/T1)` and yaws `H_θ sin(π t/T1)` toward the supporting foot, at height `H_h`;
//! - leg joints from a geometric IK of the two-link leg (thigh `a2`, shank `d4`, Table 2) in the hip-yaw frame;
//!   the interim joint order per leg is q1 ankle roll, q2 ankle pitch, q3 knee, q4 hip pitch, q5 hip roll,
//!   q6 hip yaw; the two trunk joints stay at 0 (no ZMP trunk solve yet);
//! - all mass (Table 3 plus the expected payload) lumped at TB; actual ZMP from the moment balance of that mass
//!   and the shoulder wrenches, ground reaction `F = M (a_c − g) − Σ f`, on the supporting foot;
//! - joint torques quasi-static: the moment of the ground reaction (applied at the ZMP) about each joint of the
//!   supporting leg, the weight of foot and shank for the swinging leg, the shoulder wrenches for the trunk;
//! - rates and accelerations by central differences (δ = [`FD_STEP`]) of the plan, which is a function of time.
//!
//! Outputs that depend on the shoulder wrench inputs at the same instant (torques, ground reactions, actual ZMP,
//! margin) declare it; the planned motion, in particular the shoulder motion fed to the arms, does not.
use super::error::CosimError;
use super::model::{CosimModel, StepOutcome, Values};
use super::state::{fnv1a, StateReader, StateWriter};
use super::vars::{Declare, DefaultExperiment, ModelInfo};
use serde::Deserialize;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

/// Default robot data copied into `resources/` at packaging.
pub const DEFAULT_RESOURCE: &str = include_str!("resources/BipedGait.toml");
/// Step of the central differences of the plan (s).
pub const FD_STEP: f64 = 1e-4;
/// Largest internal step at which reachability is checked inside a communication step (s).
pub const MAX_SUBSTEP: f64 = 1e-3;

/// Robot data of `resources/BipedGait.toml`.
#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct GaitData {
    pub geometry: GaitGeometry,
    pub mass: GaitMass,
    pub environment: GaitEnvironment,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct GaitGeometry {
    pub ankle_offset: f64,
    pub thigh_length: f64,
    pub shank_length: f64,
    pub hip_width: f64,
    pub foot_front: f64,
    pub foot_heel: f64,
    pub foot_width: f64,
    pub tb_above_hip: f64,
    pub shoulder: [f64; 3],
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct GaitMass {
    pub foot: f64,
    pub thigh: f64,
    pub shank: f64,
    pub hip: f64,
    pub trunk: f64,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
pub struct GaitEnvironment {
    pub g: f64,
}

impl GaitData {
    /// Parses and checks the robot data.
    pub fn parse(text: &str, path: &Path) -> Result<Self, CosimError> {
        let d: GaitData = toml::from_str(text).map_err(|e| CosimError::ResourceInvalid {
            path: path.into(),
            message: e.to_string(),
        })?;
        let g = &d.geometry;
        if !(g.thigh_length > 0.0 && g.shank_length > 0.0) {
            return Err(CosimError::ResourceInvalid {
                path: path.into(),
                message: format!(
                    "leg lengths must be > 0: thigh {} m, shank {} m",
                    g.thigh_length, g.shank_length
                ),
            });
        }
        Ok(d)
    }
}

/// Value references of BipedGait.
#[derive(Debug, Clone, Copy)]
pub struct GaitVrs {
    /// S_x, S_θ, H_a, H_b, H_θ, H_h, α_d, α_p, g_θ, S_h, T_d, T_s, T_p.
    pub walk: [u32; 13],
    pub n_steps: u32,
    pub continuous: u32,
    pub payload: u32,
    /// Shoulder wrench inputs [left, right] × [fx fy fz mx my mz], trunk frame.
    pub wrench: [[u32; 6]; 2],
    /// Joint outputs [L1..L6, R1..R6, T1, T2].
    pub q: [u32; 14],
    pub qd: [u32; 14],
    pub tau: [u32; 14],
    pub zmp_planned: [u32; 2],
    pub zmp_actual: [u32; 2],
    pub zmp_margin: u32,
    pub support: u32,
    pub step_phase: u32,
    /// Foot poses [left, right] × [x y z yaw pitch], inertial frame.
    pub foot: [[u32; 5]; 2],
    /// Hip (TB) pose x y z yaw, inertial frame.
    pub hip: [u32; 4],
    /// Ground reaction [left, right] × [x y z], inertial frame.
    pub grf: [[u32; 3]; 2],
    /// Shoulder motion [left, right] × acc xyz, ω xyz, α xyz, trunk frame.
    pub shoulder: [[u32; 9]; 2],
}

/// Walking parameters of seed 000 Table 4, experiment 1: (name, unit, start, min, description).
const WALK: [(&str, &str, f64, f64, &str); 13] = [
    ("S_x", "m", 0.4, 0.0, "Step length (Table 1/4)"),
    (
        "S_theta",
        "rad",
        0.0,
        -PI,
        "Walking rotation angle per two-step cycle (not modelled by the interim plan)",
    ),
    (
        "H_a",
        "m",
        0.0,
        -1.0,
        "Hip lag displacement behind the feet midpoint",
    ),
    (
        "H_b",
        "m",
        -0.03,
        -1.0,
        "Hip lateral displacement toward the supporting foot",
    ),
    (
        "H_theta",
        "rad",
        0.0,
        -PI,
        "Hip rotation angle toward the supporting foot",
    ),
    (
        "H_h",
        "m",
        1.0,
        0.0,
        "Hip (trunk base TB) height during walking",
    ),
    (
        "alpha_d",
        "rad",
        0.34907,
        -PI,
        "Departure angle of the foot",
    ),
    ("alpha_p", "rad", -0.17453, -PI, "Contact angle of the foot"),
    (
        "g_theta",
        "rad",
        0.0,
        -PI,
        "Slope angle of the ground (not modelled by the interim plan)",
    ),
    ("S_h", "m", 0.05, 0.0, "Maximum height of the swinging foot"),
    ("T_d", "s", 0.2, 1e-3, "Duration of the depart phase"),
    ("T_s", "s", 0.2, 1e-3, "Duration of the swing phase"),
    ("T_p", "s", 0.2, 1e-3, "Duration of the place phase"),
];

const XYZ: [&str; 3] = ["x", "y", "z"];
const SIDES: [&str; 2] = ["L", "R"];

fn joint_names() -> [String; 14] {
    std::array::from_fn(|i| match i {
        0..=5 => format!("L{}", i + 1),
        6..=11 => format!("R{}", i - 5),
        _ => format!("T{}", i - 11),
    })
}

fn declare() -> (Declare, GaitVrs) {
    let mut d = Declare::new();
    let walk = std::array::from_fn(|i| {
        let (name, unit, start, min, desc) = WALK[i];
        d.param(
            name,
            unit,
            start,
            (Some(min), None),
            &format!("{desc}; default: seed 000 Table 4, experiment 1"),
        )
    });
    let n_steps = d.param_int(
        "n_steps",
        4,
        (Some(0.0), None),
        "Number of steps before standing still (ignored when continuous)",
    );
    let continuous = d.param_bool(
        "continuous",
        false,
        "Walk continuously instead of n_steps steps",
    );
    let payload = d.param(
        "payload_expected",
        "kg",
        0.0,
        (Some(0.0), Some(100.0)),
        "Expected payload carried by the arms, added to the trunk mass",
    );
    let comp = [
        "force.x", "force.y", "force.z", "moment.x", "moment.y", "moment.z",
    ];
    let wrench = std::array::from_fn(|s| {
        std::array::from_fn(|k| {
            let unit = if k < 3 { "N" } else { "N.m" };
            d.input(
                &format!("wrench_{}.{}", SIDES[s], comp[k]),
                unit,
                0.0,
                (None, None),
                &format!("External {} on the trunk at the {} shoulder (what the arm exerts), {} in the trunk frame TB", if k < 3 { "force" } else { "moment" }, if s == 0 { "left" } else { "right" }, XYZ[k % 3]),
            )
        })
    });
    let all_wrench: Vec<u32> = wrench.iter().flatten().copied().collect();
    let names = joint_names();
    let q = std::array::from_fn(|i| {
        d.output(
            &format!("q_{}", names[i]),
            "rad",
            &[],
            &format!("Angle of joint {} (seed 000 DH numbering)", names[i]),
        )
    });
    let qd = std::array::from_fn(|i| {
        d.output(
            &format!("qd_{}", names[i]),
            "rad/s",
            &[],
            &format!("Rate of joint {}", names[i]),
        )
    });
    let tau = std::array::from_fn(|i| {
        d.output(
            &format!("tau_{}", names[i]),
            "N.m",
            &all_wrench,
            &format!("Torque of joint {}", names[i]),
        )
    });
    let zmp_planned = std::array::from_fn(|i| {
        d.output(
            &format!("zmp.planned.{}", XYZ[i]),
            "m",
            &[],
            &format!("Planned ZMP, {} in the inertial frame", XYZ[i]),
        )
    });
    let zmp_actual = std::array::from_fn(|i| {
        d.output(
            &format!("zmp.actual.{}", XYZ[i]),
            "m",
            &all_wrench,
            &format!(
                "Actual ZMP with the shoulder wrenches, {} in the inertial frame",
                XYZ[i]
            ),
        )
    });
    let zmp_margin = d.output("zmp.margin", "m", &all_wrench, "ZMP stability margin: signed distance of the actual ZMP to the support polygon edge (> 0 inside)");
    let support = d.output_int(
        "support_phase",
        &[],
        "Supporting foot: 1 left, 2 right, 0 both (standing)",
    );
    let step_phase = d.output_int(
        "step_phase",
        &[],
        "Phase of the swinging foot: 1 depart, 2 swing, 3 place, 0 standing",
    );
    let pose = ["x", "y", "z", "yaw", "pitch"];
    let foot = std::array::from_fn(|s| {
        std::array::from_fn(|k| {
            let unit = if k < 3 { "m" } else { "rad" };
            d.output(
                &format!("foot_{}.{}", SIDES[s], pose[k]),
                unit,
                &[],
                &format!(
                    "Pose of the {} foot base frame: {} in the inertial frame",
                    if s == 0 { "left" } else { "right" },
                    pose[k]
                ),
            )
        })
    });
    let hip = std::array::from_fn(|k| {
        let unit = if k < 3 { "m" } else { "rad" };
        d.output(
            &format!("hip.{}", pose[k]),
            unit,
            &[],
            &format!(
                "Pose of the trunk base frame TB (hip): {} in the inertial frame",
                pose[k]
            ),
        )
    });
    let grf = std::array::from_fn(|s| {
        std::array::from_fn(|k| {
            d.output(
                &format!("grf_{}.{}", SIDES[s], XYZ[k]),
                "N",
                &all_wrench,
                &format!(
                    "Ground reaction on the {} foot, {} in the inertial frame",
                    if s == 0 { "left" } else { "right" },
                    XYZ[k]
                ),
            )
        })
    });
    let shoulder = std::array::from_fn(|s| {
        std::array::from_fn(|k| {
            let (what, unit) = match k / 3 {
                0 => ("acc", "m/s2"),
                1 => ("omega", "rad/s"),
                _ => ("alpha", "rad/s2"),
            };
            let long = match k / 3 {
                0 => "Linear acceleration (without gravity)",
                1 => "Angular velocity",
                _ => "Angular acceleration",
            };
            d.output(
                &format!("shoulder_{}.{what}.{}", SIDES[s], XYZ[k % 3]),
                unit,
                &[],
                &format!(
                    "{long} of the {} shoulder, {} in the trunk frame TB (for KubirArm)",
                    if s == 0 { "left" } else { "right" },
                    XYZ[k % 3]
                ),
            )
        })
    });
    let vrs = GaitVrs {
        walk,
        n_steps,
        continuous,
        payload,
        wrench,
        q,
        qd,
        tau,
        zmp_planned,
        zmp_actual,
        zmp_margin,
        support,
        step_phase,
        foot,
        hip,
        grf,
        shoulder,
    };
    (d, vrs)
}

/// The declarations of BipedGait.
pub fn model_info() -> ModelInfo {
    let (d, _) = declare();
    ModelInfo::new(
        "BipedGait",
        "Biped gait of seed 000 from ten walking parameters: leg and trunk joint motion and torques, ZMP, ground reactions, shoulder motion for the arms. INTERIM kinematics until src/gait lands.",
        env!("CARGO_PKG_VERSION"),
        d.vars,
        DefaultExperiment { start_time: 0.0, stop_time: 2.4, tolerance: 1e-6, step_size: 1e-3 },
        "BipedGait.toml",
    )
}

/// Value references of BipedGait, for hosts written in Rust (tests, benchmarks).
pub fn vrs() -> GaitVrs {
    declare().1
}

/// Walking parameters as numbers.
#[derive(Debug, Clone, Copy, Default)]
struct Walk {
    s_x: f64,
    h_a: f64,
    h_b: f64,
    h_theta: f64,
    h_h: f64,
    alpha_d: f64,
    alpha_p: f64,
    s_h: f64,
    t_d: f64,
    t_s: f64,
    t_p: f64,
    n_steps: Option<u32>,
}

/// The planned motion at one instant (inertial frame).
#[derive(Debug, Clone, Copy, Default)]
struct Plan {
    hip: [f64; 4],
    foot: [[f64; 5]; 2],
    support: i32,
    step_phase: i32,
}

type V3 = [f64; 3];
fn rz(psi: f64, v: V3) -> V3 {
    let (s, c) = psi.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cyc(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s - (2.0 * PI * s).sin() / (2.0 * PI)
}

impl Walk {
    fn t1(&self) -> f64 {
        self.t_d + self.t_s + self.t_p
    }

    fn plan(&self, geom: &GaitGeometry, t: f64) -> Plan {
        let t1 = self.t1();
        let t_end = self.n_steps.map(|n| n as f64 * t1);
        let standing = t_end.is_some_and(|te| t >= te);
        let t = match t_end {
            Some(te) if t > te => te,
            _ => t.max(0.0),
        };
        let mut n = (t / t1).floor() as i64;
        if let Some(ns) = self.n_steps {
            if ns == 0 {
                let y = geom.hip_width / 2.0;
                return Plan {
                    hip: [0.0, 0.0, self.h_h, 0.0],
                    foot: [[0.0, y, 0.0, 0.0, 0.0], [0.0, -y, 0.0, 0.0, 0.0]],
                    support: 0,
                    step_phase: 0,
                };
            }
            n = n.min(ns as i64 - 1);
        }
        let tl = t - n as f64 * t1;
        let left_support = n % 2 == 0;
        let (sup, sw) = if left_support { (0, 1) } else { (1, 0) };
        let sx = self.s_x;
        let x_sup = n as f64 * sx;
        let x0 = ((n - 1) as f64 * sx).max(0.0);
        let x1 = (n + 1) as f64 * sx;
        let sigma = ((tl - self.t_d) / self.t_s).clamp(0.0, 1.0);
        let x_sw = x0 + (x1 - x0) * cyc(sigma);
        let z_sw = if tl > self.t_d && tl < self.t_d + self.t_s {
            self.s_h * (PI * sigma).sin()
        } else {
            0.0
        };
        let (pitch, phase) = if tl < self.t_d {
            (self.alpha_d * tl / self.t_d, 1)
        } else if tl < self.t_d + self.t_s {
            (self.alpha_d + (self.alpha_p - self.alpha_d) * sigma, 2)
        } else {
            (
                self.alpha_p * (1.0 - ((tl - self.t_d - self.t_s) / self.t_p).min(1.0)),
                3,
            )
        };
        let yl = geom.hip_width / 2.0;
        let y_of = |side: usize| if side == 0 { yl } else { -yl };
        let mut foot = [[0.0; 5]; 2];
        foot[sup] = [x_sup, y_of(sup), 0.0, 0.0, 0.0];
        foot[sw] = [x_sw, y_of(sw), z_sw, 0.0, pitch];
        let tau = tl / t1;
        let m0 = 0.5 * (x_sup + x0);
        let m1 = 0.5 * (x_sup + x1);
        let sign = if left_support { 1.0 } else { -1.0 };
        let sway = (PI * tau).sin();
        let hip = [
            m0 + (m1 - m0) * cyc(tau) - self.h_a,
            sign * self.h_b * sway,
            self.h_h,
            sign * self.h_theta * sway,
        ];
        if standing {
            Plan {
                hip,
                foot,
                support: 0,
                step_phase: 0,
            }
        } else {
            Plan {
                hip,
                foot,
                support: if left_support { 1 } else { 2 },
                step_phase: phase,
            }
        }
    }
}

/// Joint angles of one leg and the knee position (inertial frame), or the unreachable distance.
struct LegIk {
    q: [f64; 6],
    hip_joint: V3,
    knee: V3,
    ankle: V3,
}

fn leg_ik(geom: &GaitGeometry, plan: &Plan, side: usize) -> Result<LegIk, (f64, f64)> {
    let yaw = plan.hip[3];
    let y = if side == 0 {
        geom.hip_width / 2.0
    } else {
        -geom.hip_width / 2.0
    };
    let off = rz(yaw, [0.0, y, -geom.tb_above_hip]);
    let hip_joint = [
        plan.hip[0] + off[0],
        plan.hip[1] + off[1],
        plan.hip[2] + off[2],
    ];
    let f = plan.foot[side];
    let ankle = [f[0], f[1], f[2] + geom.ankle_offset];
    let d = rz(-yaw, sub(ankle, hip_joint));
    let (l1, l2) = (geom.thigh_length, geom.shank_length);
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if len > l1 + l2 || len < (l1 - l2).abs() {
        return Err((len, l1 + l2));
    }
    let h = (d[1] * d[1] + d[2] * d[2]).sqrt();
    let roll = d[1].atan2(-d[2]);
    let knee = PI
        - ((l1 * l1 + l2 * l2 - len * len) / (2.0 * l1 * l2))
            .clamp(-1.0, 1.0)
            .acos();
    let phi_t = d[0].atan2(h)
        + ((l1 * l1 + len * len - l2 * l2) / (2.0 * l1 * len))
            .clamp(-1.0, 1.0)
            .acos();
    let phi_s = phi_t - knee;
    let ankle_pitch = -phi_s + f[4];
    let e = if h > 0.0 {
        [0.0, d[1] / h, d[2] / h]
    } else {
        [0.0, 0.0, -1.0]
    };
    let dir = [phi_t.sin(), phi_t.cos() * e[1], phi_t.cos() * e[2]];
    let kw = rz(yaw, dir.map(|x| l1 * x));
    Ok(LegIk {
        q: [-roll, ankle_pitch, knee, phi_t, roll, f[3] - yaw],
        hip_joint,
        knee: [
            hip_joint[0] + kw[0],
            hip_joint[1] + kw[1],
            hip_joint[2] + kw[2],
        ],
        ankle,
    })
}

/// The gait model instance.
pub struct BipedGait {
    info: Arc<ModelInfo>,
    vrs: GaitVrs,
    data: GaitData,
    resource_hash: u64,
    values: Values,
    walk: Walk,
}

impl BipedGait {
    /// A new gait with the robot data `text` (read from `path`, named in errors).
    pub fn new(info: Arc<ModelInfo>, text: &str, path: &Path) -> Result<Self, CosimError> {
        let data = GaitData::parse(text, path)?;
        let values = Values::from_starts(&info);
        Ok(BipedGait {
            vrs: vrs(),
            info,
            data,
            resource_hash: fnv1a(text.as_bytes()),
            values,
            walk: Walk::default(),
        })
    }

    fn r(&self, vr: u32) -> f64 {
        self.values.reals[self.info.variables[vr as usize].index]
    }
    fn set(&mut self, vr: u32, x: f64) {
        let i = self.info.variables[vr as usize].index;
        self.values.reals[i] = x;
    }
    fn set_int(&mut self, vr: u32, x: i32) {
        let i = self.info.variables[vr as usize].index;
        self.values.ints[i] = x;
    }

    fn read_walk(&self) -> Walk {
        let w = self.vrs.walk.map(|v| self.r(v));
        let n = self.values.ints[self.info.variables[self.vrs.n_steps as usize].index];
        let cont = self.values.bools[self.info.variables[self.vrs.continuous as usize].index];
        Walk {
            s_x: w[0],
            h_a: w[2],
            h_b: w[3],
            h_theta: w[4],
            h_h: w[5],
            alpha_d: w[6],
            alpha_p: w[7],
            s_h: w[9],
            t_d: w[10],
            t_s: w[11],
            t_p: w[12],
            n_steps: if cont { None } else { Some(n.max(0) as u32) },
        }
    }

    fn joints(&self, plan: &Plan) -> Result<([f64; 14], [LegIk; 2]), (f64, f64)> {
        let l = leg_ik(&self.data.geometry, plan, 0)?;
        let r = leg_ik(&self.data.geometry, plan, 1)?;
        let mut q = [0.0; 14];
        q[..6].copy_from_slice(&l.q);
        q[6..12].copy_from_slice(&r.q);
        Ok((q, [l, r]))
    }

    fn total_mass(&self) -> f64 {
        let m = &self.data.mass;
        2.0 * (m.foot + m.thigh + m.shank) + m.hip + m.trunk + self.r(self.vrs.payload)
    }

    /// Checks reachability at `t`; Err carries the message.
    fn reachable(&self, t: f64) -> Result<(), String> {
        let plan = self.walk.plan(&self.data.geometry, t);
        self.joints(&plan).map(|_| ()).map_err(|(d, l)| format!("IK unreachable at t = {t} s: hip–ankle distance {d:.4} m > leg length {l:.4} m (or below the folded length)"))
    }

    fn shoulder_world(&self, plan: &Plan, side: usize) -> V3 {
        let s = self.data.geometry.shoulder;
        let local = if side == 0 { s } else { [s[0], -s[1], s[2]] };
        let o = rz(plan.hip[3], local);
        [plan.hip[0] + o[0], plan.hip[1] + o[1], plan.hip[2] + o[2]]
    }

    /// All outputs at `t` from the plan and the current wrench inputs.
    fn compute_outputs(&mut self, t: f64) {
        let v = self.vrs;
        let geom = self.data.geometry.clone();
        let dt = FD_STEP;
        let (p0, pm, pp) = (
            self.walk.plan(&geom, t),
            self.walk.plan(&geom, t - dt),
            self.walk.plan(&geom, t + dt),
        );
        let (Ok((q0, legs)), Ok((qm, _)), Ok((qp, _))) =
            (self.joints(&p0), self.joints(&pm), self.joints(&pp))
        else {
            // Unreachable poses are caught by initialize/do_step before outputs are computed; keep the last values.
            return;
        };
        for i in 0..14 {
            self.set(v.q[i], q0[i]);
            self.set(v.qd[i], (qp[i] - qm[i]) / (2.0 * dt));
        }
        for s in 0..2 {
            for k in 0..5 {
                self.set(v.foot[s][k], p0.foot[s][k]);
            }
        }
        for k in 0..4 {
            self.set(v.hip[k], p0.hip[k]);
        }
        self.set_int(v.support, p0.support);
        self.set_int(v.step_phase, p0.step_phase);
        // Shoulder motion (trunk frame).
        let yaw = p0.hip[3];
        let wz = (pp.hip[3] - pm.hip[3]) / (2.0 * dt);
        let az = (pp.hip[3] - 2.0 * p0.hip[3] + pm.hip[3]) / (dt * dt);
        let mut r_sh = [[0.0; 3]; 2];
        for s in 0..2 {
            let (x0, xm, xp) = (
                self.shoulder_world(&p0, s),
                self.shoulder_world(&pm, s),
                self.shoulder_world(&pp, s),
            );
            r_sh[s] = x0;
            let a: V3 = std::array::from_fn(|k| (xp[k] - 2.0 * x0[k] + xm[k]) / (dt * dt));
            let a_tb = rz(-yaw, a);
            let out = [a_tb[0], a_tb[1], a_tb[2], 0.0, 0.0, wz, 0.0, 0.0, az];
            for k in 0..9 {
                self.set(v.shoulder[s][k], out[k]);
            }
        }
        // Lumped mass at TB: W = M (g − a_c).
        let g = self.data.environment.g;
        let m = self.total_mass();
        let c = [p0.hip[0], p0.hip[1], p0.hip[2]];
        let acc: V3 =
            std::array::from_fn(|k| (pp.hip[k] - 2.0 * p0.hip[k] + pm.hip[k]) / (dt * dt));
        let w = [-m * acc[0], -m * acc[1], -m * (g + acc[2])];
        let mut fsum = [0.0; 3];
        let mut num_x = c[0] * w[2] - c[2] * w[0];
        let mut num_y = c[1] * w[2] - c[2] * w[1];
        let mut trunk_moment = [0.0; 3];
        for s in 0..2 {
            let f = rz(
                yaw,
                [
                    self.r(v.wrench[s][0]),
                    self.r(v.wrench[s][1]),
                    self.r(v.wrench[s][2]),
                ],
            );
            let mm = rz(
                yaw,
                [
                    self.r(v.wrench[s][3]),
                    self.r(v.wrench[s][4]),
                    self.r(v.wrench[s][5]),
                ],
            );
            let r = r_sh[s];
            num_x += r[0] * f[2] - r[2] * f[0] - mm[1];
            num_y += r[1] * f[2] - r[2] * f[1] + mm[0];
            let mc = cross(sub(r, c), f);
            for k in 0..3 {
                fsum[k] += f[k];
                trunk_moment[k] += mc[k] + mm[k];
            }
        }
        let den = w[2] + fsum[2];
        let zmp = [num_x / den, num_y / den];
        self.set(v.zmp_actual[0], zmp[0]);
        self.set(v.zmp_actual[1], zmp[1]);
        let ff = geom.foot_front;
        let fh = geom.foot_heel;
        let hw = geom.foot_width / 2.0;
        let centre = |s: usize| [p0.foot[s][0] + 0.5 * (ff - fh), p0.foot[s][1]];
        let (planned, bbox) = match p0.support {
            1 | 2 => {
                let s = (p0.support - 1) as usize;
                let f = p0.foot[s];
                (centre(s), [f[0] - fh, f[0] + ff, f[1] - hw, f[1] + hw])
            }
            _ => {
                let (a, b) = (p0.foot[0], p0.foot[1]);
                (
                    [
                        0.5 * (centre(0)[0] + centre(1)[0]),
                        0.5 * (centre(0)[1] + centre(1)[1]),
                    ],
                    [
                        a[0].min(b[0]) - fh,
                        a[0].max(b[0]) + ff,
                        a[1].min(b[1]) - hw,
                        a[1].max(b[1]) + hw,
                    ],
                )
            }
        };
        self.set(v.zmp_planned[0], planned[0]);
        self.set(v.zmp_planned[1], planned[1]);
        let margin = (zmp[0] - bbox[0])
            .min(bbox[1] - zmp[0])
            .min(zmp[1] - bbox[2])
            .min(bbox[3] - zmp[1]);
        self.set(v.zmp_margin, margin);
        // Ground reaction: F = −(W + Σ f), on the supporting foot (split when standing).
        let f_gr = [-(w[0] + fsum[0]), -(w[1] + fsum[1]), -(w[2] + fsum[2])];
        let share = match p0.support {
            1 => [1.0, 0.0],
            2 => [0.0, 1.0],
            _ => [0.5, 0.5],
        };
        for s in 0..2 {
            for k in 0..3 {
                self.set(v.grf[s][k], share[s] * f_gr[k]);
            }
        }
        // Quasi-static joint torques.
        let p_zmp = [zmp[0], zmp[1], 0.0];
        let m_sw = self.data.mass.foot + self.data.mass.shank;
        for (s, leg) in legs.iter().enumerate() {
            let (point, force) = if share[s] > 0.0 {
                (p_zmp, f_gr.map(|x| share[s] * x))
            } else {
                (leg.ankle, [0.0, 0.0, m_sw * g])
            };
            let joints = [
                leg.ankle,
                leg.ankle,
                leg.knee,
                leg.hip_joint,
                leg.hip_joint,
                leg.hip_joint,
            ];
            let axis = [0usize, 1, 1, 1, 0, 2];
            for j in 0..6 {
                let mo = rz(-yaw, cross(sub(point, joints[j]), force));
                self.set(v.tau[s * 6 + j], mo[axis[j]]);
            }
        }
        let tm = rz(-yaw, trunk_moment);
        self.set(v.tau[12], -tm[0]);
        self.set(v.tau[13], -tm[1]);
    }
}

impl CosimModel for BipedGait {
    fn info(&self) -> &Arc<ModelInfo> {
        &self.info
    }
    fn values(&self) -> &Values {
        &self.values
    }
    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }
    fn initialize(&mut self, t0: f64) -> Result<(), CosimError> {
        self.walk = self.read_walk();
        if !(self.walk.t1() > 0.0) {
            return Err(CosimError::InvalidParameters(format!(
                "T_d + T_s + T_p = {} s must be > 0",
                self.walk.t1()
            )));
        }
        self.reachable(t0).map_err(CosimError::InvalidParameters)?;
        self.compute_outputs(t0);
        Ok(())
    }
    fn update_outputs(&mut self, t: f64) {
        self.compute_outputs(t);
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, CosimError> {
        let n = (h / MAX_SUBSTEP).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        for s in 1..=n {
            let ts = if s == n { t + h } else { t + s as f64 * dt };
            // The rates use the plan at ts ± FD_STEP, so check those instants as well.
            for tc in [ts - FD_STEP, ts, ts + FD_STEP] {
                if let Err(reason) = self.reachable(tc) {
                    let last = t + (s - 1) as f64 * dt;
                    self.compute_outputs(last);
                    return Err(CosimError::StepFailed {
                        t,
                        h,
                        last_successful_time: last,
                        reason,
                    });
                }
            }
        }
        self.compute_outputs(t + h);
        Ok(StepOutcome::Completed)
    }
    fn save_internal(&self, _w: &mut StateWriter) {
        // The interim gait is a function of time and parameters: nothing beyond the variable values.
    }
    fn load_internal(&mut self, _r: &mut StateReader) -> Result<(), CosimError> {
        self.walk = self.read_walk();
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        self.resource_hash
    }
}
