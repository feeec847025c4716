//! KubirArm: one KUBIR-2 arm of seed 001 as a co-simulation unit (instantiate twice for two arms).
//!
//! The adapter wraps the servo-driven arm of [`crate::arm::sim::ArmSim`] (position loops through motor,
//! reduction, ball screw and slider-crank; rigid-body dynamics on a moving base, integrated inside each
//! communication step by the method of `servo.integrator`, by default the exponential ETD2 with one internal
//! step per 1 ms; shoulder reaction wrench by Newton–Euler). The robot data is
//! the repository's `data/kubir2.toml`, shipped as `resources/kubir2.toml` (edit it there to change the arm
//! without rebuilding).
//!
//! Structural deflection of the gripper: `δ = C · m_payload (g − a_base)` with the translational gripper
//! compliance `C` (3×3, m/N) that the `fea` crate computes for the arm of `data/kubir2_structure.toml` in the
//! ch. 5 load-test posture (calibrated to Table 5.3); packaging writes it to `resources/kubir2_compliance.toml`.
//! It is posture-independent here (the FE model is solved once, in the load-test posture). Frames: the arm base
//! frame is the shoulder frame 0 of Table 3.1, taken aligned with the trunk frame TB (z up).
use super::error::CosimError;
use super::model::{CosimModel, StepOutcome, Values};
use super::state::{fnv1a, StateReader, StateWriter};
use super::vars::{Declare, DefaultExperiment, ModelInfo};
use crate::arm::sim::{ArmInputs, ArmOutputs, ArmSim, LinearizationPoint};
use crate::arm::{io as arm_io, ArmModel, Vector5};
use crate::dynamics::BaseMotion;
use nalgebra::Vector3;
use std::path::Path;
use std::sync::Arc;

/// Default robot data copied into `resources/` at packaging: the repository's arm data.
pub const DEFAULT_RESOURCE: &str = arm_io::BUILTIN_TOML;
const N: usize = 5;
/// DH joints (0-based) of the ball-screw drives: shoulder, elbow, wrist (Table 4.1).
const SCREW_JOINTS: [usize; 3] = [1, 2, 3];
const SCREW_NAMES: [&str; 3] = ["shoulder", "elbow", "wrist"];
const XYZ: [&str; 3] = ["x", "y", "z"];
/// Start posture: the ch. 5 load-test posture of data/kubir2.toml (arm stretched forward), in rad.
const Q_START: [f64; N] = [0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0];
/// The structural model the compliance is computed from (shipped only through its result).
pub const STRUCTURE_DATA: &str = include_str!("../../data/kubir2_structure.toml");
/// Layout of the arm's part of a saved FMU state (2: with the integrator's linearisation point).
const ARM_STATE_LAYOUT: u32 = 2;
/// Name of the compliance file in `resources/`.
pub const COMPLIANCE_FILE: &str = "kubir2_compliance.toml";

/// `resources/kubir2_compliance.toml`: the translational block of the fea gripper compliance (m/N).
pub fn compliance_resource() -> Result<String, CosimError> {
    let fe = |m: String| {
        CosimError::InvalidParameters(format!("fea compliance of data/kubir2_structure.toml: {m}"))
    };
    let geo: fea::kubir2::Geometry =
        toml::from_str(STRUCTURE_DATA).map_err(|e| fe(e.to_string()))?;
    let c = fea::kubir2::gripper_compliance(&geo).map_err(|e| fe(e.to_string()))?;
    let row = |i: usize| format!("[{:e}, {:e}, {:e}]", c[(i, 0)], c[(i, 1)], c[(i, 2)]);
    Ok(format!(
        "# Translational gripper compliance of the KUBIR-2 arm (m/N), arm base frame, rows ux uy uz per Fx Fy Fz:\n\
         # computed by the fea crate from data/kubir2_structure.toml (ch. 5 load-test posture, link wall calibrated\n\
         # to Table 5.3) when the FMU was packaged. Edit to change the structure without rebuilding.\n\
         translational = [{}, {}, {}]\n",
        row(0),
        row(1),
        row(2)
    ))
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ComplianceFile {
    translational: [[f64; 3]; 3],
}

/// Value references of the arm (dense, in declaration order).
#[derive(Debug, Clone, Copy)]
pub struct ArmVrs {
    pub q0: [u32; N],
    pub q_set: [u32; N],
    pub base_acc: [u32; 3],
    pub base_omega: [u32; 3],
    pub base_alpha: [u32; 3],
    pub payload: u32,
    pub q: [u32; N],
    pub qd: [u32; N],
    pub joint_torque: [u32; N],
    pub torque_ratio: [u32; N],
    pub stroke: [u32; 3],
    pub force: [u32; 3],
    pub motor_torque: [u32; 3],
    pub servo_error: [u32; 3],
    pub grip_rigid: [u32; 3],
    pub grip_deflection: [u32; 3],
    pub grip_total: [u32; 3],
    pub reaction_force: [u32; 3],
    pub reaction_moment: [u32; 3],
}

fn declare() -> (Declare, ArmVrs) {
    let mut d = Declare::new();
    let pi = std::f64::consts::PI;
    let q0 = std::array::from_fn(|i| {
        d.param(
            &format!("q0[{}]", i + 1),
            "rad",
            Q_START[i],
            (Some(-pi), Some(pi)),
            &format!("Initial angle of joint {} (DH θ of seed 001 Table 3.1; default: the ch. 5 load-test posture)", i + 1),
        )
    });
    let q_set = std::array::from_fn(|i| {
        d.input(
            &format!("q_set[{}]", i + 1),
            "rad",
            Q_START[i],
            (None, None),
            &format!("Set-point of joint {}", i + 1),
        )
    });
    let base_acc = std::array::from_fn(|i| {
        d.input(
            &format!("base.acc.{}", XYZ[i]),
            "m/s2",
            0.0,
            (None, None),
            &format!("Linear acceleration of the shoulder (arm base, without gravity), {} in the arm base frame (from BipedGait)", XYZ[i]),
        )
    });
    let base_omega = std::array::from_fn(|i| {
        d.input(
            &format!("base.omega.{}", XYZ[i]),
            "rad/s",
            0.0,
            (None, None),
            &format!(
                "Angular velocity of the arm base, {} in the arm base frame (from BipedGait)",
                XYZ[i]
            ),
        )
    });
    let base_alpha = std::array::from_fn(|i| {
        d.input(
            &format!("base.alpha.{}", XYZ[i]),
            "rad/s2",
            0.0,
            (None, None),
            &format!(
                "Angular acceleration of the arm base, {} in the arm base frame (from BipedGait)",
                XYZ[i]
            ),
        )
    });
    let payload = d.input(
        "payload.mass",
        "kg",
        0.0,
        (Some(0.0), Some(50.0)),
        "Payload mass held at the gripper centre",
    );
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
    // The drive of joint i reacts at once to its set-point; the screw loops also to the payload (the motor
    // damping is tuned to the current payload).
    let drive_deps = |i: usize| -> Vec<u32> {
        if SCREW_JOINTS.contains(&i) {
            vec![q_set[i], payload]
        } else {
            vec![q_set[i]]
        }
    };
    let joint_torque = std::array::from_fn(|i| {
        d.output(
            &format!("joint_torque[{}]", i + 1),
            "N.m",
            &drive_deps(i),
            &format!("Torque the drive applies at joint {}", i + 1),
        )
    });
    let torque_ratio = std::array::from_fn(|i| {
        d.output(
            &format!("torque_ratio[{}]", i + 1),
            "1",
            &drive_deps(i),
            &format!("Motor torque of joint {} over its rated continuous torque (screw joints: Table 4.1)", i + 1),
        )
    });
    let stroke = std::array::from_fn(|k| {
        let vr = d.output(
            &format!("ballscrew.{}.stroke", SCREW_NAMES[k]),
            "m",
            &[],
            &format!(
                "Ball-screw stroke of the {} slider-crank (eq. 3.8)",
                SCREW_NAMES[k]
            ),
        );
        d.display(vr, "mm");
        vr
    });
    let force = std::array::from_fn(|k| {
        d.output(
            &format!("ballscrew.{}.force", SCREW_NAMES[k]),
            "N",
            &drive_deps(SCREW_JOINTS[k]),
            &format!("Axial force of the {} ball screw", SCREW_NAMES[k]),
        )
    });
    let motor_torque = std::array::from_fn(|k| {
        let vr = d.output(
            &format!("ballscrew.{}.motor_torque", SCREW_NAMES[k]),
            "N.m",
            &drive_deps(SCREW_JOINTS[k]),
            &format!(
                "Motor torque driving the {} ball screw (eq. 4.5)",
                SCREW_NAMES[k]
            ),
        );
        d.display(vr, "N.mm");
        vr
    });
    let servo_error = std::array::from_fn(|k| {
        d.output(
            &format!("ballscrew.{}.servo_error", SCREW_NAMES[k]),
            "pulse",
            &[q_set[SCREW_JOINTS[k]]],
            &format!(
                "Servo error of the {} motor in encoder pulses (set-point minus actual, Table 5.5)",
                SCREW_NAMES[k]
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
    // The reaction includes the inertial forces of the links, which respond at once to every input.
    let mut all: Vec<u32> = q_set.to_vec();
    all.extend(base_acc);
    all.extend(base_omega);
    all.extend(base_alpha);
    all.push(payload);
    let reaction_force = std::array::from_fn(|i| {
        d.output(
            &format!("shoulder.force.{}", XYZ[i]),
            "N",
            &all,
            &format!("Force the arm exerts on the trunk at the shoulder, {} in the arm base frame (for BipedGait)", XYZ[i]),
        )
    });
    let reaction_moment = std::array::from_fn(|i| {
        d.output(
            &format!("shoulder.moment.{}", XYZ[i]),
            "N.m",
            &all,
            &format!("Moment the arm exerts on the trunk about the shoulder, {} in the arm base frame (for BipedGait)", XYZ[i]),
        )
    });
    let vrs = ArmVrs {
        q0,
        q_set,
        base_acc,
        base_omega,
        base_alpha,
        payload,
        q,
        qd,
        joint_torque,
        torque_ratio,
        stroke,
        force,
        motor_torque,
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
        "One KUBIR-2 arm (seed 001): position servos through motor, reduction, ball screw and slider-crank, rigid-body dynamics on the moving shoulder, load torque, servo error, gripper deflection, shoulder reaction wrench.",
        env!("CARGO_PKG_VERSION"),
        d.vars,
        DefaultExperiment { start_time: 0.0, stop_time: 2.0, tolerance: 1e-6, step_size: 1e-3 },
        "kubir2.toml",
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
    model: ArmModel,
    sim: Option<ArmSim>,
    /// Translational gripper compliance (m/N), base frame.
    compliance: nalgebra::Matrix3<f64>,
    resource_hash: u64,
    values: Values,
}

fn arm_err(e: crate::arm::ArmError) -> CosimError {
    CosimError::InvalidParameters(e.to_string())
}

impl KubirArm {
    /// A new arm with the robot data `text` (read from `path`, named in errors).
    pub fn new(info: Arc<ModelInfo>, text: &str, path: &Path) -> Result<Self, CosimError> {
        let invalid = |message: String| CosimError::ResourceInvalid {
            path: path.into(),
            message,
        };
        let params = arm_io::params_from_toml(text, &path.display().to_string())
            .map_err(|e| invalid(e.to_string()))?;
        let model = ArmModel::from_params(&params).map_err(|e| invalid(e.to_string()))?;
        let cpath = path.with_file_name(COMPLIANCE_FILE);
        let ctext =
            std::fs::read_to_string(&cpath).map_err(|source| CosimError::ResourceMissing {
                path: cpath.clone(),
                source,
            })?;
        let cf: ComplianceFile =
            toml::from_str(&ctext).map_err(|e| CosimError::ResourceInvalid {
                path: cpath.clone(),
                message: e.to_string(),
            })?;
        if cf.translational.iter().flatten().any(|x| !x.is_finite()) {
            return Err(CosimError::ResourceInvalid {
                path: cpath,
                message: "non-finite compliance".into(),
            });
        }
        let compliance = nalgebra::Matrix3::from_fn(|i, j| cf.translational[i][j]);
        let values = Values::from_starts(&info);
        let mut hashed = text.as_bytes().to_vec();
        hashed.extend_from_slice(ctext.as_bytes());
        Ok(KubirArm {
            vrs: vrs(),
            info,
            model,
            sim: None,
            compliance,
            resource_hash: fnv1a(&hashed),
            values,
        })
    }

    fn r(&self, vr: u32) -> f64 {
        self.values.reals[self.info.variables[vr as usize].index]
    }
    fn set(&mut self, vr: u32, x: f64) {
        let i = self.info.variables[vr as usize].index;
        self.values.reals[i] = x;
    }

    fn inputs(&self) -> ArmInputs {
        let v = &self.vrs;
        let vec3 = |a: [u32; 3]| Vector3::new(self.r(a[0]), self.r(a[1]), self.r(a[2]));
        ArmInputs {
            q_set: Vector5::from_fn(|i, _| self.r(v.q_set[i])),
            base: BaseMotion {
                v: Vector3::zeros(),
                a: vec3(v.base_acc),
                w: vec3(v.base_omega),
                dw: vec3(v.base_alpha),
            },
            payload: self.r(v.payload),
        }
    }

    fn write_outputs(&mut self, o: &ArmOutputs, inp: &ArmInputs) {
        let v = self.vrs;
        for i in 0..N {
            self.set(v.q[i], o.q[i]);
            self.set(v.qd[i], o.qd[i]);
            self.set(v.joint_torque[i], o.joint_torque[i]);
        }
        // ArmOutputs orders the ratios screws (joints 2, 3, 4) then yaw (1) and roll (5).
        let joint_of_ratio = [1usize, 2, 3, 0, 4];
        for (k, j) in joint_of_ratio.iter().enumerate() {
            self.set(v.torque_ratio[*j], o.torque_ratio[k]);
        }
        for k in 0..3 {
            self.set(v.stroke[k], o.stroke[k]);
            self.set(v.force[k], o.screw_force[k]);
            self.set(v.motor_torque[k], o.motor_torque[k]);
            self.set(v.servo_error[k], o.servo_error_counts[k]);
        }
        let g_eff = Vector3::new(0.0, 0.0, -self.model.gravity) - inp.base.a;
        let deflection = self.compliance * (g_eff * inp.payload);
        for a in 0..3 {
            let defl = deflection[a];
            self.set(v.grip_rigid[a], o.gripper[a]);
            self.set(v.grip_deflection[a], defl);
            self.set(v.grip_total[a], o.gripper[a] + defl);
            self.set(v.reaction_force[a], o.shoulder_wrench.force[a]);
            self.set(v.reaction_moment[a], o.shoulder_wrench.moment[a]);
        }
    }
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
    fn initialize(&mut self, t0: f64) -> Result<(), CosimError> {
        let q0 = Vector5::from_fn(|i, _| self.r(self.vrs.q0[i]));
        let mut sim = ArmSim::new(self.model.clone(), q0).map_err(arm_err)?;
        sim.set_state(t0, q0, Vector5::zeros()).map_err(arm_err)?;
        let inp = self.inputs();
        let o = sim.outputs(&inp).map_err(arm_err)?;
        self.write_outputs(&o, &inp);
        self.sim = Some(sim);
        Ok(())
    }
    fn update_outputs(&mut self, _t: f64) {
        let inp = self.inputs();
        let Some(sim) = self.sim.as_mut() else { return };
        // An input the arm rejects (set-point out of range) keeps the previous outputs; the next doStep
        // reports it.
        if let Ok(o) = sim.outputs(&inp) {
            self.write_outputs(&o, &inp);
        }
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, CosimError> {
        let inp = self.inputs();
        let sim = self
            .sim
            .as_mut()
            .expect("do_step after initialize (the FMI state machine guarantees it)");
        let (t_saved, q, qd) = sim.state();
        let lin_saved = sim.linearization_point();
        match sim.step(h, &inp) {
            Ok(o) => {
                self.write_outputs(&o, &inp);
                Ok(StepOutcome::Completed)
            }
            Err(e) => {
                // Back to the start of the step: nothing of it is kept.
                sim.set_state(t_saved, q, qd)
                    .expect("the saved state was valid");
                sim.set_linearization_point(lin_saved)
                    .expect("the saved linearisation was valid");
                Err(CosimError::StepFailed {
                    t,
                    h,
                    last_successful_time: t,
                    reason: e.to_string(),
                })
            }
        }
    }
    // Layout: has-sim flag; then t, q, q̇, and the integrator's linearisation point (flag; q, h, payload), which
    // the exponential integrator's next steps depend on (`ARM_STATE_LAYOUT` tags this layout).
    fn save_internal(&self, w: &mut StateWriter) {
        match &self.sim {
            None => w.bool(false),
            Some(sim) => {
                let (t, q, qd) = sim.state();
                w.bool(true);
                w.u32(ARM_STATE_LAYOUT);
                w.f64(t);
                w.f64s(q.as_slice());
                w.f64s(qd.as_slice());
                match sim.linearization_point() {
                    None => w.bool(false),
                    Some(p) => {
                        w.bool(true);
                        w.f64s(p.q.as_slice());
                        w.f64(p.h);
                        w.f64(p.payload);
                    }
                }
            }
        }
    }
    fn load_internal(&mut self, r: &mut StateReader) -> Result<(), CosimError> {
        if !r.bool()? {
            self.sim = None;
            return Ok(());
        }
        let layout = r.u32()?;
        if layout != ARM_STATE_LAYOUT {
            return Err(CosimError::BadState(format!(
                "KubirArm state layout {layout}, this build reads layout {ARM_STATE_LAYOUT}"
            )));
        }
        let t = r.f64()?;
        let q = Vector5::from_vec(r.f64s(N)?);
        let qd = Vector5::from_vec(r.f64s(N)?);
        let lin = if r.bool()? {
            let q = Vector5::from_vec(r.f64s(N)?);
            let h = r.f64()?;
            let payload = r.f64()?;
            Some(LinearizationPoint { q, h, payload })
        } else {
            None
        };
        let mut sim = match self.sim.take() {
            Some(s) => s,
            None => ArmSim::new(self.model.clone(), q)
                .map_err(|e| CosimError::BadState(e.to_string()))?,
        };
        sim.set_state(t, q, qd)
            .and_then(|_| sim.set_linearization_point(lin))
            .map_err(|e| CosimError::BadState(e.to_string()))?;
        self.sim = Some(sim);
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        self.resource_hash
    }
}
