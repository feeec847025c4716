//! KubirArm: one KUBIR-2 arm of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot" (2007), as a
//! co-simulation unit (instantiate twice for two arms).
//!
//! The model wraps the servo-driven arm of [`crate::arm::sim::ArmSim`] (position loops through motor,
//! reduction, ball screw and slider-crank; rigid-body dynamics on a moving base, integrated inside each
//! communication step by the method of `servo.integrator`, by default the exponential ETD2 with one internal
//! step per 1 ms; shoulder reaction wrench by Newton–Euler). The robot data is
//! the repository's `data/kubir2.toml`, shipped as `resources/kubir2.toml` (edit it there to change the arm
//! without rebuilding).
//!
//! Structural deflection of the gripper: `δ = C · m_payload (g − a_base)` with the translational gripper
//! compliance `C` (3×3, m/N) that the `fea` crate computes for the arm of `data/kubir2_structure.toml` in the
//! load-test posture of Lim (2007) ch. 5 (calibrated to Table 5.3); packaging writes it to
//! `resources/kubir2_compliance.toml`. It is posture-independent here (the FE model is solved once, in the
//! load-test posture). Frames: the arm base frame is the shoulder frame 0 of Table 3.1, taken aligned with the
//! trunk frame TB (z up).
use super::error::CosimError;
use super::model::{read_resource, CosimModel, Model, Resource, StepOutcome, Values};
use super::state::{fnv1a, StateReader, StateWriter};
use super::vars::{Array, Bool, DefaultExperiment, ModelInfo, Real, Reals, VarSet};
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
/// The repository's arm data (data/kubir2.toml, built in), parsed once: the declared ranges come from it.
fn builtin_params() -> &'static crate::arm::params::ArmParams {
    static P: std::sync::OnceLock<crate::arm::params::ArmParams> = std::sync::OnceLock::new();
    P.get_or_init(|| {
        arm_io::params_from_toml(DEFAULT_RESOURCE, "data/kubir2.toml")
            .expect("the built-in arm data is valid (tests/arm_io.rs loads it)")
    })
}

/// Joint range (deg) of joint `i` (0-based): `link[i].q_range_deg` of data/kubir2.toml (chosen there: the thesis
/// sets its ranges empirically, sec. 4), declared as the min/max of `q0` and `q_set`.
fn q_range_deg(i: usize) -> [f64; 2] {
    builtin_params().link[i].q_range_deg
}

/// Screw travel (m) of ball screw `k` (shoulder, elbow, wrist): `screw[k].screw_range` of data/kubir2.toml
/// (chosen there), declared as the min/max of the stroke outputs.
fn screw_range(k: usize) -> [f64; 2] {
    builtin_params().screw[k].screw_range
}

/// `-90 .. 90 deg (data/kubir2.toml link[1].q_range_deg)` of joint `i` (0-based).
fn range_text(i: usize) -> String {
    let [lo, hi] = q_range_deg(i);
    format!(
        "{lo} .. {hi} deg (data/kubir2.toml link[{}].q_range_deg)",
        i + 1
    )
}

/// The ranges of all joints, for the description of an array.
fn all_ranges_text() -> String {
    let r: Vec<String> = (0..N)
        .map(|i| {
            let [lo, hi] = q_range_deg(i);
            format!("[{lo}, {hi}]")
        })
        .collect();
    format!(
        "{} deg (data/kubir2.toml link[*].q_range_deg)",
        r.join(", ")
    )
}

/// Start posture: the load-test posture of Lim (2007) ch. 5 (data/kubir2.toml) (arm stretched forward), in rad.
const Q_START: [f64; N] = [0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0];
/// The structural model the compliance is computed from (shipped only through its result).
pub const STRUCTURE_DATA: &str = include_str!("../../data/kubir2_structure.toml");
/// Layout of the arm's part of a saved FMU state (2: with the integrator's linearisation point; 3: with the
/// pending start-at-rest settle).
const ARM_STATE_LAYOUT: u32 = 3;
/// Name of the arm data file in `resources/`.
pub const DATA_FILE: &str = "kubir2.toml";
/// Name of the compliance file in `resources/`.
pub const COMPLIANCE_FILE: &str = "kubir2_compliance.toml";

/// `resources/kubir2_compliance.toml`: the translational block of the fea gripper compliance (m/N).
pub fn compliance_resource() -> Result<String, CosimError> {
    let geo: crate::arm::structure::Geometry =
        toml::from_str(STRUCTURE_DATA).map_err(|e| CosimError::Compliance {
            source: Box::new(e),
        })?;
    let c =
        crate::arm::structure::gripper_compliance(&geo).map_err(|e| CosimError::Compliance {
            source: Box::new(e),
        })?;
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

/// The inputs a drive of joint `i` (0-based) reacts to at once: its set-point; the screw loops also the payload
/// (the motor damping is tuned to the current payload).
fn drive_deps(q_set: &Reals<N>, payload: &Real, i: usize) -> Vec<u32> {
    if SCREW_JOINTS.contains(&i) {
        vec![q_set.vr(i), payload.vr()]
    } else {
        vec![q_set.vr(i)]
    }
}

crate::declare_variables! {
    /// The variables of KubirArm, in value-reference order.
    pub struct ArmVars / ArmVrs (d) {
        /// Initial joint angles (DH θ of Table 3.1).
        q0: Reals<N> = {
            let a = Array::from_fn(|i| {
                let [lo, hi] = q_range_deg(i);
                d.param(
                    &format!("q0[{}]", i + 1),
                    "rad",
                    Q_START[i],
                    (Some(lo.to_radians()), Some(hi.to_radians())),
                    &format!("Initial angle of joint {} (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); range {}", i + 1, range_text(i)),
                )
            });
            d.array("q0", &format!("Initial joint angles (DH θ of Lim (2007), Table 3.1; default: the load-test posture of its ch. 5); per joint ranges {}", all_ranges_text()), a)
        },
        /// Joint set-points.
        q_set: Reals<N> = {
            let a = Array::from_fn(|i| {
                let [lo, hi] = q_range_deg(i);
                let h = d.input(
                    &format!("q_set[{}]", i + 1),
                    "rad",
                    Q_START[i],
                    (None, None),
                    &format!("Set-point of joint {}; range {} (a doStep with a set-point beyond it is discarded)", i + 1, range_text(i)),
                );
                d.range_at_step(h, lo.to_radians(), hi.to_radians())
            });
            d.array("q_set", &format!("Joint set-points; per joint ranges {} (a doStep with a set-point beyond its range is discarded, the message names value and limit)", all_ranges_text()), a)
        },
        /// Linear acceleration of the arm base (without gravity), arm base frame.
        base_acc: Reals<3> = Array::from_fn(|i| {
            d.input(
                &format!("base.acc.{}", XYZ[i]),
                "m/s2",
                0.0,
                (None, None),
                &format!("Linear acceleration of the shoulder (arm base, without gravity), {} in the arm base frame (from BipedGait)", XYZ[i]),
            )
        }),
        /// Angular velocity of the arm base, arm base frame.
        base_omega: Reals<3> = Array::from_fn(|i| {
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
        }),
        /// Angular acceleration of the arm base, arm base frame.
        base_alpha: Reals<3> = Array::from_fn(|i| {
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
        }),
        /// Payload mass at the gripper centre.
        payload: Real = d.input(
            "payload.mass",
            "kg",
            0.0,
            (Some(0.0), Some(50.0)),
            "Payload mass held at the gripper centre",
        ),
        /// Joint angles.
        q: Reals<N> = {
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("q[{}]", i + 1),
                    "rad",
                    &[],
                    &format!("Angle of joint {}", i + 1),
                )
            });
            d.array("q", &format!("Joint angles (DH θ of Lim (2007), Table 3.1); no declared range: the servo error can carry a joint a little past a set-point at the end of its range {}", all_ranges_text()), a)
        },
        /// Joint rates.
        qd: Reals<N> = {
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("qd[{}]", i + 1),
                    "rad/s",
                    &[],
                    &format!("Rate of joint {}", i + 1),
                )
            });
            d.array("qd", "Joint rates", a)
        },
        /// Torque each drive applies at its joint.
        joint_torque: Reals<N> = {
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("joint_torque[{}]", i + 1),
                    "N.m",
                    &drive_deps(&q_set, &payload, i),
                    &format!("Torque the drive applies at joint {}", i + 1),
                )
            });
            d.array("joint_torque", "Torques the drives apply at the joints; no declared range: a drive may exceed its rated continuous torque (torque_ratio > 1 is an overload, not an error)", a)
        },
        /// Motor torque of each joint over its rated continuous torque.
        torque_ratio: Reals<N> = {
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("torque_ratio[{}]", i + 1),
                    "1",
                    &drive_deps(&q_set, &payload, i),
                    &format!("Motor torque of joint {} over its rated continuous torque (screw joints: Table 4.1)", i + 1),
                )
            });
            d.array("torque_ratio", "Motor torque of each joint over its rated continuous torque (screw joints: Table 4.1; direct drives: data/kubir2.toml, chosen)", a)
        },
        /// Ball-screw strokes [shoulder, elbow, wrist].
        stroke: Reals<3> = Array::from_fn(|k| {
            let [lo, hi] = screw_range(k);
            let h = d.output(
                &format!("ballscrew.{}.stroke", SCREW_NAMES[k]),
                "m",
                &[],
                &format!(
                    "Ball-screw stroke of the {} slider-crank (eq. 3.8); range: the screw travel {lo} .. {hi} m of data/kubir2.toml (chosen; a step that would leave it is discarded)",
                    SCREW_NAMES[k]
                ),
            );
            let h = d.range(h, lo, hi);
            d.display(h, "mm")
        }),
        /// Axial ball-screw forces.
        force: Reals<3> = Array::from_fn(|k| {
            d.output(
                &format!("ballscrew.{}.force", SCREW_NAMES[k]),
                "N",
                &drive_deps(&q_set, &payload, SCREW_JOINTS[k]),
                &format!("Axial force of the {} ball screw", SCREW_NAMES[k]),
            )
        }),
        /// Motor torques of the ball screws.
        motor_torque: Reals<3> = Array::from_fn(|k| {
            let h = d.output(
                &format!("ballscrew.{}.motor_torque", SCREW_NAMES[k]),
                "N.m",
                &drive_deps(&q_set, &payload, SCREW_JOINTS[k]),
                &format!(
                    "Motor torque driving the {} ball screw (eq. 4.5)",
                    SCREW_NAMES[k]
                ),
            );
            d.display(h, "N.mm")
        }),
        /// Servo errors of the screw motors in encoder pulses.
        servo_error: Reals<3> = Array::from_fn(|k| {
            d.output(
                &format!("ballscrew.{}.servo_error", SCREW_NAMES[k]),
                "pulse",
                &[q_set.vr(SCREW_JOINTS[k])],
                &format!(
                    "Servo error of the {} motor in encoder pulses (set-point minus actual, Table 5.5)",
                    SCREW_NAMES[k]
                ),
            )
        }),
        /// Gripper centre of the rigid arm, arm base frame.
        grip_rigid: Reals<3> = Array::from_fn(|i| {
            d.output(
                &format!("gripper.rigid.{}", XYZ[i]),
                "m",
                &[],
                &format!(
                    "Gripper centre of the rigid arm, {} in the arm base frame",
                    XYZ[i]
                ),
            )
        }),
        /// Structural deflection of the gripper centre, arm base frame.
        grip_deflection: Reals<3> = Array::from_fn(|i| {
            let h = d.output(
                &format!("gripper.deflection.{}", XYZ[i]),
                "m",
                &load_deps(&base_acc, &payload),
                &format!(
                    "Structural deflection of the gripper centre, {} in the arm base frame",
                    XYZ[i]
                ),
            );
            d.display(h, "mm")
        }),
        /// Gripper centre with the structural deflection, arm base frame.
        grip_total: Reals<3> = Array::from_fn(|i| {
            d.output(
                &format!("gripper.total.{}", XYZ[i]),
                "m",
                &load_deps(&base_acc, &payload),
                &format!(
                    "Gripper centre with structural deflection, {} in the arm base frame",
                    XYZ[i]
                ),
            )
        }),
        /// Force the arm exerts on the trunk at the shoulder, arm base frame.
        reaction_force: Reals<3> = Array::from_fn(|i| {
            d.output(
                &format!("shoulder.force.{}", XYZ[i]),
                "N",
                &all_inputs(&q_set, [&base_acc, &base_omega, &base_alpha], &payload),
                &format!("Force the arm exerts on the trunk at the shoulder, {} in the arm base frame (for BipedGait)", XYZ[i]),
            )
        }),
        /// Moment the arm exerts on the trunk about the shoulder, arm base frame.
        reaction_moment: Reals<3> = Array::from_fn(|i| {
            d.output(
                &format!("shoulder.moment.{}", XYZ[i]),
                "N.m",
                &all_inputs(&q_set, [&base_acc, &base_omega, &base_alpha], &payload),
                &format!("Moment the arm exerts on the trunk about the shoulder, {} in the arm base frame (for BipedGait)", XYZ[i]),
            )
        }),
        /// Start in static equilibrium instead of at q0 with zero servo error.
        start_at_rest: Bool = d.param_bool(
            "start_at_rest",
            true,
            "Start at rest in static equilibrium: the joint angles at which the servo loops hold the set-points q_set against gravity, the payload and the base acceleration (q0 is Newton's first guess), found when initialisation ends and again at the start of the first doStep with the inputs the master has connected by then, so a system starts without a transient. false: start at q0 with zero servo error (the arm then sags into its load)",
        ),
    }
}

/// What the structural deflection responds to at once: the base acceleration and the payload.
fn load_deps(base_acc: &Reals<3>, payload: &Real) -> Vec<u32> {
    let mut deps: Vec<u32> = base_acc.vrs().to_vec();
    deps.push(payload.vr());
    deps
}

/// The reaction includes the inertial forces of the links, which respond at once to every input.
fn all_inputs(q_set: &Reals<N>, base: [&Reals<3>; 3], payload: &Real) -> Vec<u32> {
    let mut deps: Vec<u32> = q_set.vrs().to_vec();
    for b in base {
        deps.extend(b.vrs());
    }
    deps.push(payload.vr());
    deps
}

/// The handles of KubirArm's variables.
pub fn vars() -> &'static ArmVars {
    KubirArm::vars()
}

/// Value references of KubirArm, for hosts written in Rust (tests, benchmarks).
pub fn vrs() -> ArmVrs {
    vars().vrs()
}

/// The arm model instance.
pub struct KubirArm {
    info: Arc<ModelInfo>,
    vars: &'static ArmVars,
    model: ArmModel,
    sim: Option<ArmSim>,
    /// Translational gripper compliance (m/N), base frame.
    compliance: nalgebra::Matrix3<f64>,
    resource_hash: u64,
    values: Values,
    /// Internal steps of the last successful doStep and their length (for logEvents).
    last_step: (u64, f64),
    /// `start_at_rest`: the equilibrium is found again at the first doStep with the inputs the master has
    /// transferred by then (masters such as ecos and libcosim connect values only after initialisation).
    settle_at_first_step: bool,
}

impl Model for KubirArm {
    const IDENTIFIER: &'static str = "KubirArm";
    const DESCRIPTION: &'static str = concat!(
        "One KUBIR-2 arm of ",
        crate::papers::lim_2007!(),
        ": position servos through motor, reduction, ball screw and slider-crank (eq. 3.8), rigid-body dynamics on the moving shoulder, load torque (eq. 4.5), servo error (Table 5.5), gripper deflection (Table 5.3), shoulder reaction wrench."
    );
    const REFERENCES: &'static [&'static str] = &[crate::papers::LIM_2007];
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 2.0,
        tolerance: 1e-6,
        step_size: 1e-3,
    };
    const RESOURCE: Option<Resource> = Some(Resource {
        file: DATA_FILE,
        default: DEFAULT_RESOURCE,
    });
    type Vars = ArmVars;

    /// A new arm with the robot data and the compliance of `resource_dir`.
    fn new(info: Arc<ModelInfo>, resource_dir: &Path) -> Result<Self, CosimError> {
        let (path, text) = read_resource(resource_dir, DATA_FILE)?;
        let invalid = |e: crate::arm::ArmError| CosimError::ResourceInvalid {
            path: path.clone(),
            source: Box::new(e),
        };
        let params =
            arm_io::params_from_toml(&text, &path.display().to_string()).map_err(invalid)?;
        let model = ArmModel::from_params(&params).map_err(invalid)?;
        let (cpath, ctext) = read_resource(resource_dir, COMPLIANCE_FILE)?;
        let cf: ComplianceFile =
            toml::from_str(&ctext).map_err(|e| CosimError::ResourceInvalid {
                path: cpath.clone(),
                source: Box::new(e),
            })?;
        for (row, r) in cf.translational.iter().enumerate() {
            if let Some(column) = r.iter().position(|x| !x.is_finite()) {
                return Err(CosimError::NonFiniteCompliance {
                    path: cpath,
                    row: row + 1,
                    column: column + 1,
                    value: r[column],
                });
            }
        }
        let compliance = nalgebra::Matrix3::from_fn(|i, j| cf.translational[i][j]);
        let values = Values::from_starts(&info);
        let mut hashed = text.as_bytes().to_vec();
        hashed.extend_from_slice(ctext.as_bytes());
        Ok(KubirArm {
            vars: Self::vars(),
            info,
            model,
            sim: None,
            last_step: (0, 0.0),
            settle_at_first_step: false,
            compliance,
            resource_hash: fnv1a(&hashed),
            values,
        })
    }

    /// The packaged files: the arm data and the compliance the fea crate computes now.
    fn resources() -> Result<Vec<(String, String)>, CosimError> {
        Ok(vec![
            (DATA_FILE.to_string(), DEFAULT_RESOURCE.to_string()),
            (COMPLIANCE_FILE.to_string(), compliance_resource()?),
        ])
    }

    fn equations() -> String {
        let max_steps = crate::arm::sim::MAX_INTERNAL_STEPS;
        let longest = max_steps as f64 * 1e-3;
        format!("<p>The servo-driven arm of <code>biped_cosim::arm::sim</code> after Lim (2007) (reference 1; equation
and table numbers are the thesis's):</p>
<ul>
<li>Standard DH of Table 3.1, A = Rz(&theta;) Tz(d) Tx(a) Rx(&alpha;), lengths and masses from
<code>resources/{DATA_FILE}</code>.</li>
<li>Screw joints 2&ndash;4: stroke d(q) of the slider-crank (eq. 3.8); encoder error
e = (d<sub>set</sub> &minus; d) A N / l<sub>b</sub> counts; motor torque &tau;<sub>m</sub> = k<sub>p</sub> e &minus;
b<sub>m</sub> &omega;<sub>m</sub>; screw force F = 2&pi; &eta; A &tau;<sub>m</sub> / l<sub>b</sub> (eq. 4.5);
joint torque &tau; = F &part;d/&part;q. Joints 1 and 5: joint-space PD.</li>
<li>Rigid-body dynamics on the moving shoulder (base acceleration, angular velocity and acceleration),
integrated by the method of <code>servo.integrator</code> (default <code>etd2</code>: the linearised servo loops
solved exactly through a matrix exponential, the rest explicitly, one internal step per 1 ms); shoulder reaction
wrench by Newton&ndash;Euler.</li>
<li>Start (<code>start_at_rest</code>, default true): at rest in static equilibrium, the joint angles at which the
servo loops hold the set-points against gravity, the payload and the base acceleration (Newton from
<code>q0</code>), found when initialisation ends and again at the start of the first doStep with the inputs the
master has connected by then (most masters transfer connected values only after initialisation), so a system
starts without a catch transient; false: at <code>q0</code> with zero servo error.</li>
<li>Deflection &delta; = C m<sub>payload</sub> (g &minus; a<sub>base</sub>), C the translational gripper
compliance computed by the fea crate at packaging (<code>resources/{COMPLIANCE_FILE}</code>, load-test
posture, calibrated to Table 5.3).</li>
<li>Step length: a doStep is integrated in n = ceil(h / max_step) equal internal steps (<code>servo.max_step</code>
of <code>resources/{DATA_FILE}</code>, 1 ms as shipped), where h / max_step within a relative 10<sup>-9</sup> of a
whole number counts as that number, so a step a few ulp off 1 ms (as masters that accumulate their time send)
takes one internal step like an exact one. The limit: at most {max_steps} internal steps per doStep ({longest} s
at 1 ms); a longer step is discarded at once (Discard, the state left at the step's start) with a message naming
the limit, e.g. h = 10<sup>9</sup> s. With <code>logEvents</code> on, each doStep logs its internal step count.</li>
</ul>")
    }

    fn example(version: super::FmiVersion) -> String {
        let v = Self::vars();
        match version {
            super::FmiVersion::Fmi2 => format!(
                "import numpy as np\nfrom fmpy import simulate_fmu\nsig = np.array([(0.0, 0.0, 0.0), (2.0, 0.3, 2.0)],\n               dtype=[('time', float), ('{q_set}', float), ('{payload}', float)])\nres = simulate_fmu('KubirArm.fmu', stop_time=2.0, output_interval=1e-3, input=sig,\n                   output=['{q}', '{servo}', '{grip}', '{force}'])\nprint(res['{q}'][-1])",
                q_set = v.q_set.name(1),
                payload = v.payload.name(),
                q = v.q.name(1),
                servo = v.servo_error.name(0),
                grip = v.grip_total.name(2),
                force = v.reaction_force.name(2),
            ),
            // FMI 3: q_set and q are arrays of 5; FMPy's input table cannot mix an array input with scalar
            // inputs, so the set-points are start values here and the payload the input signal.
            super::FmiVersion::Fmi3 => format!(
                "import numpy as np\nfrom fmpy import simulate_fmu\nsig = np.array([(0.0, 0.0), (2.0, 2.0)], dtype=[('time', float), ('{payload}', float)])\nres = simulate_fmu('KubirArm.fmu', stop_time=2.0, output_interval=1e-3, input=sig,\n                   start_values={{'q_set': {q_set:?}}},\n                   output=['q', '{servo}', '{grip}', '{force}'])\nprint(res['q'][-1, 1])  # joint 2",
                q_set = {
                    let mut q = Q_START;
                    q[1] = 0.3;
                    q
                },
                payload = v.payload.name(),
                servo = v.servo_error.name(0),
                grip = v.grip_total.name(2),
                force = v.reaction_force.name(2),
            ),
        }
    }
}

impl KubirArm {
    fn inputs(&self) -> ArmInputs {
        let (v, x) = (self.vars, &self.values);
        ArmInputs {
            q_set: Vector5::from(v.q_set.get(x)),
            base: BaseMotion {
                v: Vector3::zeros(),
                a: Vector3::from(v.base_acc.get(x)),
                w: Vector3::from(v.base_omega.get(x)),
                dw: Vector3::from(v.base_alpha.get(x)),
            },
            payload: v.payload.get(x),
        }
    }

    fn write_outputs(&mut self, o: &ArmOutputs, inp: &ArmInputs) {
        let (v, x) = (self.vars, &mut self.values);
        for i in 0..N {
            v.q[i].set(x, o.q[i]);
            v.qd[i].set(x, o.qd[i]);
            v.joint_torque[i].set(x, o.joint_torque[i]);
        }
        // ArmOutputs orders the ratios screws (joints 2, 3, 4) then yaw (1) and roll (5).
        let joint_of_ratio = [1usize, 2, 3, 0, 4];
        for (k, j) in joint_of_ratio.iter().enumerate() {
            v.torque_ratio[*j].set(x, o.torque_ratio[k]);
        }
        for k in 0..3 {
            v.stroke[k].set(x, o.stroke[k]);
            v.force[k].set(x, o.screw_force[k]);
            v.motor_torque[k].set(x, o.motor_torque[k]);
            v.servo_error[k].set(x, o.servo_error_counts[k]);
        }
        let g_eff = Vector3::new(0.0, 0.0, -self.model.gravity) - inp.base.a;
        let deflection = self.compliance * (g_eff * inp.payload);
        for a in 0..3 {
            let defl = deflection[a];
            v.grip_rigid[a].set(x, o.gripper[a]);
            v.grip_deflection[a].set(x, defl);
            v.grip_total[a].set(x, o.gripper[a] + defl);
            v.reaction_force[a].set(x, o.shoulder_wrench.force[a]);
            v.reaction_moment[a].set(x, o.shoulder_wrench.moment[a]);
        }
    }
}

impl CosimModel for KubirArm {
    crate::model_storage!();
    fn initialize(&mut self, t0: f64) -> Result<(), CosimError> {
        let q0 = Vector5::from(self.vars.q0.get(&self.values));
        let mut sim = ArmSim::new(self.model.clone(), q0)?;
        sim.set_state(t0, q0, Vector5::zeros())?;
        let inp = self.inputs();
        let at_rest = self.vars.start_at_rest.get(&self.values);
        if at_rest {
            sim.settle(&inp)?;
        }
        self.settle_at_first_step = at_rest;
        let o = sim.outputs(&inp)?;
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
        if std::mem::take(&mut self.settle_at_first_step) {
            // the connected inputs (base acceleration, payload) are known only now in most masters
            sim.settle(&inp).map_err(|e| CosimError::StepFailed {
                t,
                h,
                last_successful_time: t,
                reason: Box::new(e),
            })?;
        }
        let accepted = sim.stats().accepted;
        match sim.step(h, &inp) {
            Ok(o) => {
                let n = sim.stats().accepted - accepted;
                self.last_step = (n, h / n.max(1) as f64);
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
                    reason: Box::new(e),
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
                w.bool(self.settle_at_first_step);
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
        let settle = r.bool()?;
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
                .map_err(|source| CosimError::StateRejected { source })?,
        };
        sim.set_state(t, q, qd)
            .and_then(|_| sim.set_linearization_point(lin))
            .map_err(|source| CosimError::StateRejected { source })?;
        self.sim = Some(sim);
        self.settle_at_first_step = settle;
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        self.resource_hash
    }
    fn step_diagnostics(&self) -> Option<String> {
        // (the fixed-step RK4 counts no accepted steps: nothing to report)
        let (n, dt) = self.last_step;
        (n > 0).then(|| format!("{n} internal steps of {dt} s"))
    }
}
