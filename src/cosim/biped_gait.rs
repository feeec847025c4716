//! BipedGait: the gait of seed 000 as a co-simulation unit, computed by the model of [`crate::gait`].
//!
//! At initialisation the walk is planned from the parameters and solved once ([`SolvedGait::solve`]: foot and
//! hip trajectories, leg IK, the trunk equation (3.5) with (3.6) for `continuous` walking — one two-step cycle,
//! repeated with its displacement, so turning walks go round — or rest to rest for `n_steps` steps between two
//! standing phases of `T_stand`), on a 1 ms sample grid, with the trunk planned for `payload_expected` hanging at
//! the shoulders. Every output at a communication point then comes from [`SolvedGait::at`] at that time with the
//! shoulder wrench inputs acting on the trunk: legs and hip exactly from the plan, the trunk state interpolated
//! (quintic Hermite, exact on the grid) with its accelerations from (3.5), ground reaction = inertial wrench −
//! shoulder wrenches, actual ZMP, distribution (4.2), joint torques (4.3)–(4.4).
//!
//! The model is a function of time and the current inputs (no integrator state), so a step only evaluates the
//! end point; outputs that depend on the shoulder wrench inputs at the same instant (torques, ground reactions,
//! actual ZMP, margin) declare it, the planned motion — in particular the shoulder motion fed to the arms — does
//! not, so a gait–arm loop has no algebraic loop.
//!
//! Shoulder outputs are in the shoulder frame (axes of the trunk's upright pose: x forward, y left, z up; the
//! arm's base frame). `acc` folds the tilt of gravity in: $R^T(\ddot r - g) + (0, 0, -|g|)$, so an arm model that
//! applies $|g|$ along its own −z (KubirArm does) sees the exact specific force of a tilting, accelerating trunk;
//! it equals the plain acceleration while the trunk is upright on level ground.
use super::error::CosimError;
use super::model::{CosimModel, StepOutcome, Values};
use super::state::{fnv1a, StateReader, StateWriter};
use super::vars::{Declare, DefaultExperiment, ModelInfo};
use crate::gait::eval::{ShoulderLoad, Snapshot, SolvedGait};
use crate::gait::plan::Phase;
use crate::gait::{BipedRobot, GaitPlan, Side, WalkingParams, ZmpDesign};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

/// Default robot data copied into `resources/` at packaging: the repository's `data/biped.toml`.
pub const DEFAULT_RESOURCE: &str = crate::gait::robot::DEFAULT_ROBOT_TOML;
/// Sample spacing of the solved gait (s).
pub const SOLVE_DT: f64 = 1e-3;

/// Value references of BipedGait.
#[derive(Debug, Clone, Copy)]
pub struct GaitVrs {
    /// S_x, S_θ, H_a, H_b, H_θ, H_h, α_d, α_p, g_θ, S_h, T_d, T_s, T_p.
    pub walk: [u32; 13],
    pub n_steps: u32,
    pub continuous: u32,
    pub t_stand: u32,
    pub payload: u32,
    /// Centre of the expected mass from each shoulder, x y z in the shoulder frame.
    pub payload_offset: [u32; 3],
    /// Shoulder wrench inputs [left, right] × [fx fy fz mx my mz], shoulder frame.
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
    /// Shoulder motion [left, right] × acc xyz, ω xyz, α xyz, shoulder frame.
    pub shoulder: [[u32; 9]; 2],
}

/// Walking parameters of seed 000 Table 1/4 with experiment 1 as default: (name, unit, start, min, max,
/// description); the limits are those of [`WalkingParams::validate`].
const WALK: [(&str, &str, f64, f64, f64, &str); 13] = [
    ("S_x", "m", 0.4, -2.0, 2.0, "Step length"),
    (
        "S_theta",
        "rad",
        0.0,
        -PI / 2.0,
        PI / 2.0,
        "Walking rotation angle per two-step cycle (turning; not on a slope)",
    ),
    ("H_a", "m", 0.0, -1.0, 1.0, "Hip lag displacement"),
    (
        "H_b",
        "m",
        -0.03,
        -1.0,
        1.0,
        "Hip lateral displacement (negative: toward the supporting foot)",
    ),
    ("H_theta", "rad", 0.0, -0.5, 0.5, "Hip rotation angle"),
    ("H_h", "m", 1.0, 1e-3, 5.0, "Hip (trunk base TB) height"),
    (
        "alpha_d",
        "rad",
        0.34907,
        -1.2,
        1.2,
        "Departure angle of the foot",
    ),
    (
        "alpha_p",
        "rad",
        -0.17453,
        -1.2,
        1.2,
        "Contact angle of the foot",
    ),
    (
        "g_theta",
        "rad",
        0.0,
        -0.6,
        0.6,
        "Slope angle of the ground (walked uphill)",
    ),
    (
        "S_h",
        "m",
        0.05,
        0.0,
        1.0,
        "Maximum height of the swinging foot",
    ),
    ("T_d", "s", 0.2, 1e-3, 100.0, "Duration of the depart phase"),
    ("T_s", "s", 0.2, 1e-3, 100.0, "Duration of the swing phase"),
    ("T_p", "s", 0.2, 1e-3, 100.0, "Duration of the place phase"),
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
        let (name, unit, start, min, max, desc) = WALK[i];
        d.param(
            name,
            unit,
            start,
            (Some(min), Some(max)),
            &format!("{desc} (seed 000 Table 1); default: Table 4, experiment 1"),
        )
    });
    let n_steps = d.param_int(
        "n_steps",
        4,
        (Some(1.0), Some(2000.0)),
        "Number of steps of a walk from standing to standing, left support first (ignored when continuous)",
    );
    let continuous = d.param_bool(
        "continuous",
        false,
        "Walk continuously (the periodic two-step cycle of (3.6), repeated) instead of n_steps steps",
    );
    let t_stand = d.param(
        "T_stand",
        "s",
        0.5,
        (Some(1e-3), Some(100.0)),
        "Standing time before and after a walk of n_steps steps (ignored when continuous)",
    );
    let payload = d.param(
        "payload_expected",
        "kg",
        0.0,
        (Some(0.0), Some(100.0)),
        "Expected mass carried at the shoulders (half on each), which the trunk motion is planned to balance; the actual load comes from the wrench inputs",
    );
    let payload_offset = std::array::from_fn(|k| {
        d.param(
            &format!("payload_offset.{}", XYZ[k]),
            "m",
            0.0,
            (Some(-5.0), Some(5.0)),
            &format!("Centre of the expected mass of each side relative to its shoulder, {} in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose", XYZ[k]),
        )
    });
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
                &format!("{} the {} arm exerts on the trunk at its shoulder{}, {} in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)", if k < 3 { "Force" } else { "Moment" }, if s == 0 { "left" } else { "right" }, if k < 3 { "" } else { " (about the shoulder point)" }, XYZ[k % 3]),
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
            &format!(
                "Torque of joint {} (on link i from link i-1 about its axis)",
                names[i]
            ),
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
                0 => "Linear acceleration with the tilt of gravity folded in, R^T(a - g) + (0, 0, -|g|),",
                1 => "Angular velocity",
                _ => "Angular acceleration",
            };
            d.output(
                &format!("shoulder_{}.{what}.{}", SIDES[s], XYZ[k % 3]),
                unit,
                &[],
                &format!(
                    "{long} of the {} shoulder, {} in the shoulder frame (for KubirArm's base inputs)",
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
        t_stand,
        payload,
        payload_offset,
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
        "Biped gait of seed 000 (Kim & Kim) from ten walking parameters: trunk motion that keeps the ZMP on plan, leg and trunk joint motion and torques under the arms' shoulder wrenches, actual ZMP and margin, ground reactions, shoulder motion for the arms.",
        env!("CARGO_PKG_VERSION"),
        d.vars,
        DefaultExperiment { start_time: 0.0, stop_time: 3.4, tolerance: 1e-6, step_size: 1e-3 },
        "BipedGait.toml",
    )
}

/// Value references of BipedGait, for hosts written in Rust (tests, benchmarks).
pub fn vrs() -> GaitVrs {
    declare().1
}

/// The gait model instance.
pub struct BipedGait {
    info: Arc<ModelInfo>,
    vrs: GaitVrs,
    robot: BipedRobot,
    resource_hash: u64,
    values: Values,
    /// The solved walk and the parameter values it was solved for.
    solved: Option<(Vec<u64>, Arc<SolvedGait>)>,
    /// Start time of the walk (s).
    t0: f64,
}

fn phase_code(p: Phase) -> i32 {
    match p {
        Phase::Stand => 0,
        Phase::Depart => 1,
        Phase::Swing => 2,
        Phase::Place => 3,
    }
}

/// Yaw and pitch of $R = R_z(\psi) R_y(\theta) \dots$.
fn yaw_pitch(r: &nalgebra::Rotation3<f64>) -> (f64, f64) {
    let m = r.matrix();
    (
        m[(1, 0)].atan2(m[(0, 0)]),
        (-m[(2, 0)]).atan2(m[(0, 0)].hypot(m[(1, 0)])),
    )
}

impl BipedGait {
    /// A new gait with the robot data `text` (read from `path`, named in errors).
    pub fn new(info: Arc<ModelInfo>, text: &str, path: &Path) -> Result<Self, CosimError> {
        let robot = BipedRobot::from_toml(text, &path.display().to_string()).map_err(|e| {
            CosimError::ResourceInvalid {
                path: path.into(),
                message: e.to_string(),
            }
        })?;
        let values = Values::from_starts(&info);
        Ok(BipedGait {
            vrs: vrs(),
            info,
            robot,
            resource_hash: fnv1a(text.as_bytes()),
            values,
            solved: None,
            t0: 0.0,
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
    fn int(&self, vr: u32) -> i32 {
        self.values.ints[self.info.variables[vr as usize].index]
    }
    fn boolean(&self, vr: u32) -> bool {
        self.values.bools[self.info.variables[vr as usize].index]
    }

    /// The parameter values, as bits (the key of the solved walk).
    fn parameter_key(&self) -> Vec<u64> {
        let v = &self.vrs;
        let mut k: Vec<u64> = v.walk.iter().map(|&x| self.r(x).to_bits()).collect();
        k.push(self.r(v.t_stand).to_bits());
        k.push(self.r(v.payload).to_bits());
        k.extend(v.payload_offset.iter().map(|&x| self.r(x).to_bits()));
        k.push(self.int(v.n_steps) as u64);
        k.push(self.boolean(v.continuous) as u64);
        k
    }

    /// Plans and solves the walk of the current parameters (kept when they have not changed).
    fn solve(&mut self) -> Result<Arc<SolvedGait>, CosimError> {
        let key = self.parameter_key();
        if let Some((k, s)) = &self.solved {
            if *k == key {
                return Ok(s.clone());
            }
        }
        let v = self.vrs;
        let w = v.walk.map(|x| self.r(x));
        let params = WalkingParams {
            s_x: w[0],
            s_theta: w[1],
            h_a: w[2],
            h_b: w[3],
            h_theta: w[4],
            h_h: w[5],
            alpha_d: w[6],
            alpha_p: w[7],
            g_theta: w[8],
            s_h: w[9],
            t_d: w[10],
            t_s: w[11],
            t_p: w[12],
        };
        let bad = |e: crate::gait::GaitError| CosimError::InvalidParameters(e.to_string());
        let zmp = ZmpDesign::default();
        let plan = if self.boolean(v.continuous) {
            GaitPlan::cyclic(&self.robot, &params, 1, zmp)
        } else {
            let n = self.int(v.n_steps);
            if !(1..=2000).contains(&n) {
                return Err(CosimError::InvalidParameters(format!(
                    "n_steps = {n}: must lie in 1..=2000 (or set continuous = true)"
                )));
            }
            // left support first: the right foot lands S_x ahead of the left one (turned by S_theta, as in the
            // cyclic gait), then the left S_x ahead of the right one, ...
            let hw = self.robot.geometry.hip_width;
            let sy = params.s_x * params.s_theta.tan();
            let steps: Vec<(f64, f64, f64)> = (0..n)
                .map(|k| {
                    if k % 2 == 0 {
                        (params.s_x, sy - hw, params.s_theta)
                    } else {
                        (params.s_x, hw, 0.0)
                    }
                })
                .collect();
            GaitPlan::sequence(
                &self.robot,
                &params,
                &steps,
                Side::Left,
                self.r(v.t_stand),
                zmp,
            )
        }
        .map_err(bad)?;
        let solved = Arc::new(
            SolvedGait::solve(
                &self.robot,
                plan,
                SOLVE_DT,
                self.r(v.payload),
                Vector3::from(v.payload_offset.map(|x| self.r(x))),
            )
            .map_err(bad)?,
        );
        self.solved = Some((key, solved.clone()));
        Ok(solved)
    }

    fn loads(&self) -> [ShoulderLoad; 2] {
        let w = self.vrs.wrench;
        std::array::from_fn(|s| ShoulderLoad {
            force: Vector3::new(self.r(w[s][0]), self.r(w[s][1]), self.r(w[s][2])),
            moment: Vector3::new(self.r(w[s][3]), self.r(w[s][4]), self.r(w[s][5])),
        })
    }

    fn snapshot(&self, t: f64) -> Result<Snapshot, CosimError> {
        let Some((_, solved)) = &self.solved else {
            return Err(CosimError::InvalidParameters(
                "the walk is not solved before initialisation".into(),
            ));
        };
        for (s, l) in self.loads().iter().enumerate() {
            if !(l.force.iter().chain(l.moment.iter()).all(|x| x.is_finite())) {
                return Err(CosimError::InvalidParameters(format!(
                    "shoulder wrench input of the {} arm is not finite: force {:?} N, moment {:?} N·m",
                    if s == 0 { "left" } else { "right" },
                    l.force.as_slice(),
                    l.moment.as_slice()
                )));
            }
        }
        solved
            .at(t - self.t0, &self.loads())
            .map_err(|e| CosimError::InvalidParameters(e.to_string()))
    }

    fn write_outputs(&mut self, snap: &Snapshot) {
        let v = self.vrs;
        let s = &snap.sample;
        for i in 0..14 {
            self.set(v.q[i], s.q[i]);
            self.set(v.qd[i], s.qd[i]);
            self.set(v.tau[i], s.tau[i]);
        }
        self.set(v.zmp_planned[0], s.zmp_plan.0);
        self.set(v.zmp_planned[1], s.zmp_plan.1);
        self.set(v.zmp_actual[0], s.zmp.0);
        self.set(v.zmp_actual[1], s.zmp.1);
        self.set(v.zmp_margin, snap.actual_margin);
        self.set_int(
            v.support,
            match s.support {
                Some(Side::Left) => 1,
                Some(Side::Right) => 2,
                None => 0,
            },
        );
        self.set_int(v.step_phase, phase_code(s.phase));
        for (k, f) in [&s.left_foot, &s.right_foot].into_iter().enumerate() {
            let p = f.pose.translation.vector;
            let (yaw, pitch) = yaw_pitch(&f.pose.rotation);
            for (j, x) in [p.x, p.y, p.z, yaw, pitch].into_iter().enumerate() {
                self.set(v.foot[k][j], x);
            }
        }
        let p = s.hip.pose.translation.vector;
        let (yaw, _) = yaw_pitch(&s.hip.pose.rotation);
        for (j, x) in [p.x, p.y, p.z, yaw].into_iter().enumerate() {
            self.set(v.hip[j], x);
        }
        for (k, w) in [&s.left_wrench, &s.right_wrench].into_iter().enumerate() {
            for j in 0..3 {
                self.set(v.grf[k][j], w.0[j]);
            }
        }
        let g0 = Vector3::new(0.0, 0.0, -self.robot.gravity);
        for k in 0..2 {
            let f = &snap.shoulders[k];
            let rt = f.pose.rotation.inverse();
            let acc = snap.specific_force(k) + g0;
            let (w, dw) = (rt * f.w, rt * f.dw);
            for j in 0..3 {
                self.set(v.shoulder[k][j], acc[j]);
                self.set(v.shoulder[k][3 + j], w[j]);
                self.set(v.shoulder[k][6 + j], dw[j]);
            }
        }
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
        self.t0 = t0;
        self.solve()?;
        let snap = self.snapshot(t0)?;
        self.write_outputs(&snap);
        Ok(())
    }
    fn update_outputs(&mut self, t: f64) {
        // Non-finite inputs are reported by the next step; keep the last outputs until then.
        if let Ok(snap) = self.snapshot(t) {
            self.write_outputs(&snap);
        }
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, CosimError> {
        // A function of time and the inputs: the end point is all there is to compute.
        match self.snapshot(t + h) {
            Ok(snap) => {
                self.write_outputs(&snap);
                Ok(StepOutcome::Completed)
            }
            Err(e) => Err(CosimError::StepFailed {
                t,
                h,
                last_successful_time: t,
                reason: e.to_string(),
            }),
        }
    }
    fn save_internal(&self, w: &mut StateWriter) {
        // The walk is re-solved from the parameters (deterministic) when a state is restored.
        w.f64(self.t0);
    }
    fn load_internal(&mut self, r: &mut StateReader) -> Result<(), CosimError> {
        self.t0 = r.f64()?;
        self.solve()?;
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        self.resource_hash
    }
}
