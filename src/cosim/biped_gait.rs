//! BipedGait: the gait of Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped
//! walking robot", as a co-simulation unit, computed by the model of [`crate::gait`].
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
use super::model::{read_resource, CosimModel, Model, Resource, StepOutcome, Values};
use super::state::{fnv1a, StateReader, StateWriter};
use super::vars::{Array, Bool, DefaultExperiment, Int, ModelInfo, Real, Reals, VarSet};
use crate::gait::contact::{violation, violation_message};
use crate::gait::eval::{ShoulderLoad, Snapshot, SolvedGait};
use crate::gait::plan::Phase;
use crate::gait::{experiment, BipedRobot, GaitPlan, Side, WalkingParams, ZmpDesign};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

/// Default robot data copied into `resources/` at packaging: the repository's `data/biped.toml`.
pub const DEFAULT_RESOURCE: &str = crate::gait::robot::DEFAULT_ROBOT_TOML;
/// Sample spacing of the solved gait (s).
pub const SOLVE_DT: f64 = 1e-3;

/// One walking parameter of Kim & Kim Table 1 as an FMU parameter: name, unit, range (those of
/// [`WalkingParams::validate`]), description, and the field of [`WalkingParams`] it is. Its start value is
/// experiment 1 of Table 4.
pub struct WalkParam {
    pub name: &'static str,
    pub unit: &'static str,
    pub min: f64,
    pub max: f64,
    pub description: &'static str,
    /// The value of the field.
    pub get: fn(&WalkingParams) -> f64,
    /// Sets the field.
    pub set: fn(&mut WalkingParams, f64),
}

/// One [`WalkParam`] per row: FMU name, unit, min, max, description, field of [`WalkingParams`].
macro_rules! walk_table {
    ($($name:literal $unit:literal [$min:expr, $max:expr] $desc:literal $field:ident;)*) => {
        [$(WalkParam {
            name: $name,
            unit: $unit,
            min: $min,
            max: $max,
            description: $desc,
            get: |p| p.$field,
            set: |p, x| p.$field = x,
        },)*]
    };
}

/// The walking parameters in FMU order: S_x, S_θ, H_a, H_b, H_θ, H_h, α_d, α_p, g_θ, S_h, T_d, T_s, T_p.
pub const WALK: [WalkParam; 13] = walk_table! {
    "S_x" "m" [-2.0, 2.0] "Step length" s_x;
    "S_theta" "rad" [-PI / 2.0, PI / 2.0]
        "Walking rotation angle per two-step cycle (turning; not on a slope)" s_theta;
    "H_a" "m" [-1.0, 1.0] "Hip lag displacement" h_a;
    "H_b" "m" [-1.0, 1.0] "Hip lateral displacement at mid-step (positive: toward the supporting foot, Table 1)" h_b;
    "H_theta" "rad" [-0.5, 0.5] "Hip rotation angle" h_theta;
    "H_h" "m" [1e-3, 5.0] "Hip (trunk base TB) height" h_h;
    "alpha_d" "rad" [-1.2, 1.2] "Departure angle of the foot" alpha_d;
    "alpha_p" "rad" [-1.2, 1.2] "Contact angle of the foot" alpha_p;
    "g_theta" "rad" [-0.6, 0.6] "Slope angle of the ground (walked uphill)" g_theta;
    "S_h" "m" [0.0, 1.0] "Maximum height of the swinging foot" s_h;
    "T_d" "s" [1e-3, 100.0] "Duration of the depart phase" t_d;
    "T_s" "s" [1e-3, 100.0] "Duration of the swing phase" t_s;
    "T_p" "s" [1e-3, 100.0] "Duration of the place phase" t_p;
};

/// Experiment 1 of Table 4: the start values of the walking parameters.
fn default_walk() -> WalkingParams {
    experiment(1)
        .expect("data/gait_experiments.toml has experiment 1 (tests/gait.rs reads it)")
        .params
}

const XYZ: [&str; 3] = ["x", "y", "z"];
const SIDES: [&str; 2] = ["L", "R"];
const SIDE_WORDS: [&str; 2] = ["left", "right"];
/// Prefix of the expected payload's centre parameters (`payload_offset.x`, ...).
const PAYLOAD_OFFSET: &str = "payload_offset";
/// Components of a wrench: force then moment.
const WRENCH: [&str; 6] = [
    "force.x", "force.y", "force.z", "moment.x", "moment.y", "moment.z",
];
/// The contact outputs of each foot: name, unit, description.
const CONTACT: [(&str, &str, &str); 5] = [
    ("normal_force", "N", "Normal force (along the ground normal; > 0 when the ground pushes)"),
    ("friction_needed", "1", "Friction coefficient the load needs, |f_t| / f_n"),
    ("cop.x", "m", "Centre of pressure, x in the inertial frame,"),
    ("cop.y", "m", "Centre of pressure, y in the inertial frame,"),
    (
        "cop_margin",
        "m",
        "Signed distance of the centre of pressure inside the contact area (> 0 inside; at best 0 on a toe or heel line)",
    ),
];
/// Components of an inertia tensor.
pub const INERTIA: [&str; 6] = ["xx", "yy", "zz", "xy", "xz", "yz"];
/// Components of a pose: position, then yaw and pitch.
const POSE: [&str; 5] = ["x", "y", "z", "yaw", "pitch"];

/// Names of the joints in output order: L1..L6, R1..R6, T1, T2.
pub fn joint_names() -> [String; 14] {
    std::array::from_fn(|i| match i {
        0..=5 => format!("L{}", i + 1),
        6..=11 => format!("R{}", i - 5),
        _ => format!("T{}", i - 11),
    })
}

fn all_wrench(wrench: &Array<Reals<6>, 2>) -> Vec<u32> {
    wrench.iter().flat_map(|w| w.vrs()).collect()
}

crate::declare_variables! {
    /// The variables of BipedGait, in value-reference order.
    pub struct GaitVars / GaitVrs (d) {
        /// The walking parameters of [`WALK`].
        walk: Reals<13> = {
            let start = default_walk();
            Array::from_fn(|i| {
                let w = &WALK[i];
                d.param(
                    w.name,
                    w.unit,
                    (w.get)(&start),
                    (Some(w.min), Some(w.max)),
                    &format!("{} (Kim & Kim, Table 1); default: Table 4, experiment 1", w.description),
                )
            })
        },
        /// Steps of a walk from standing to standing.
        n_steps: Int = d.param_int(
            "n_steps",
            4,
            (Some(1.0), Some(2000.0)),
            "Number of steps of a walk from standing to standing, left support first (ignored when continuous)",
        ),
        /// Continuous walking instead of `n_steps` steps.
        continuous: Bool = d.param_bool(
            "continuous",
            false,
            "Walk continuously (the periodic two-step cycle of (3.6), repeated) instead of n_steps steps",
        ),
        /// Standing time before and after a walk.
        t_stand: Real = d.param(
            "T_stand",
            "s",
            0.5,
            (Some(1e-3), Some(100.0)),
            "Standing time before and after a walk of n_steps steps (ignored when continuous)",
        ),
        /// Expected mass at the shoulders, which the trunk plan balances.
        payload: Real = d.param(
            "payload_expected",
            "kg",
            0.0,
            (Some(0.0), Some(100.0)),
            "Expected mass carried at the shoulders (half on each), which the trunk motion is planned to balance; the actual load comes from the wrench inputs",
        ),
        /// Centre of the expected mass from each shoulder, x y z in the shoulder frame.
        payload_offset: Reals<3> = Array::from_fn(|k| {
            d.param(
                &format!("{PAYLOAD_OFFSET}.{}", XYZ[k]),
                "m",
                0.0,
                (Some(-5.0), Some(5.0)),
                &format!("Centre of the expected mass of each side relative to its shoulder, {} in the shoulder frame (mirrored in y for the right side); e.g. the centre of mass of arm and payload in the working pose", XYZ[k]),
            )
        }),
        /// Inertia of each side's expected load about its centre, shoulder frame: xx yy zz xy xz yz.
        payload_inertia: Reals<6> = Array::from_fn(|k| {
            d.param(
                &format!("payload_inertia.{}", INERTIA[k]),
                "kg.m2",
                0.0,
                (Some(-100.0), Some(100.0)),
                &format!("Inertia tensor of each side's expected load about its centre (payload_offset), component {} in the shoulder frame (mirrored in y for the right side); 0: point masses. E.g. arm and payload frozen in the working pose", INERTIA[k]),
            )
        }),
        /// Coulomb friction coefficient of sole and ground.
        friction: Real = d.param(
            "friction_coefficient",
            "1",
            crate::gait::contact::DEFAULT_FRICTION,
            (Some(1e-3), Some(10.0)),
            "Coulomb friction coefficient of sole and ground, against which every foot load is judged (contact_L/R outputs, contact_feasible, logStatusWarning); rubber on a dry floor is 0.6-0.8",
        ),
        /// Shoulder wrench inputs [left, right] × [fx fy fz mx my mz], shoulder frame.
        wrench: Array<Reals<6>, 2> = Array::from_fn(|s| {
            Array::from_fn(|k| {
                let unit = if k < 3 { "N" } else { "N.m" };
                d.input(
                    &format!("wrench_{}.{}", SIDES[s], WRENCH[k]),
                    unit,
                    0.0,
                    (None, None),
                    &format!("{} the {} arm exerts on the trunk at its shoulder{}, {} in the shoulder frame (arm base frame: x forward, y left, z up with the trunk upright)", if k < 3 { "Force" } else { "Moment" }, SIDE_WORDS[s], if k < 3 { "" } else { " (about the shoulder point)" }, XYZ[k % 3]),
                )
            })
        }),
        /// Joint angles [L1..L6, R1..R6, T1, T2].
        q: Reals<14> = {
            let names = joint_names();
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("q_{}", names[i]),
                    "rad",
                    &[],
                    &format!("Angle of joint {} (DH numbering of Kim & Kim, Table 2)", names[i]),
                )
            });
            d.array("q", "Joint angles L1..L6, R1..R6, T1, T2 (DH numbering of Kim & Kim, Table 2); no declared range: neither the paper nor data/biped.toml gives joint ranges (the trunk plan is refused beyond |T1|, |T2| = 1.2 rad on its 1 ms grid)", a)
        },
        /// Joint rates.
        qd: Reals<14> = {
            let names = joint_names();
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("qd_{}", names[i]),
                    "rad/s",
                    &[],
                    &format!("Rate of joint {}", names[i]),
                )
            });
            d.array("qd", "Joint rates L1..L6, R1..R6, T1, T2", a)
        },
        /// Joint torques.
        tau: Reals<14> = {
            let names = joint_names();
            let a = Array::from_fn(|i| {
                d.output(
                    &format!("tau_{}", names[i]),
                    "N.m",
                    &all_wrench(&wrench),
                    &format!(
                        "Torque of joint {} (on link i from link i-1 about its axis)",
                        names[i]
                    ),
                )
            });
            d.array("tau", "Joint torques L1..L6, R1..R6, T1, T2 (eqs. 4.3-4.4; on link i from link i-1 about its axis); no declared range: data/biped.toml gives no actuator ratings", a)
        },
        /// Planned ZMP x y, inertial frame.
        zmp_planned: Reals<2> = Array::from_fn(|i| {
            d.output(
                &format!("zmp.planned.{}", XYZ[i]),
                "m",
                &[],
                &format!("Planned ZMP, {} in the inertial frame", XYZ[i]),
            )
        }),
        /// Actual ZMP x y with the shoulder wrenches, inertial frame.
        zmp_actual: Reals<2> = Array::from_fn(|i| {
            d.output(
                &format!("zmp.actual.{}", XYZ[i]),
                "m",
                &all_wrench(&wrench),
                &format!(
                    "Actual ZMP with the shoulder wrenches, {} in the inertial frame",
                    XYZ[i]
                ),
            )
        }),
        /// ZMP stability margin.
        zmp_margin: Real = d.output("zmp.margin", "m", &all_wrench(&wrench), "ZMP stability margin: signed distance of the actual ZMP to the support polygon edge (> 0 inside)"),
        /// Supporting foot: 1 left, 2 right, 0 both.
        support: Int = d.output_int(
            "support_phase",
            &[],
            "Supporting foot: 1 left, 2 right, 0 both (standing)",
        ),
        /// Phase of the swinging foot.
        step_phase: Int = d.output_int(
            "step_phase",
            &[],
            "Phase of the swinging foot: 1 depart, 2 swing, 3 place, 0 standing",
        ),
        /// Foot poses [left, right] × [x y z yaw pitch], inertial frame.
        foot: Array<Reals<5>, 2> = Array::from_fn(|s| {
            Array::from_fn(|k| {
                let unit = if k < 3 { "m" } else { "rad" };
                d.output(
                    &format!("foot_{}.{}", SIDES[s], POSE[k]),
                    unit,
                    &[],
                    &format!(
                        "Pose of the {} foot base frame: {} in the inertial frame",
                        SIDE_WORDS[s],
                        POSE[k]
                    ),
                )
            })
        }),
        /// Hip (TB) pose x y z yaw, inertial frame.
        hip: Reals<4> = Array::from_fn(|k| {
            let unit = if k < 3 { "m" } else { "rad" };
            d.output(
                &format!("hip.{}", POSE[k]),
                unit,
                &[],
                &format!(
                    "Pose of the trunk base frame TB (hip): {} in the inertial frame",
                    POSE[k]
                ),
            )
        }),
        /// Ground reaction [left, right] × [x y z], inertial frame.
        grf: Array<Reals<3>, 2> = Array::from_fn(|s| {
            Array::from_fn(|k| {
                d.output(
                    &format!("grf_{}.{}", SIDES[s], XYZ[k]),
                    "N",
                    &all_wrench(&wrench),
                    &format!(
                        "Ground reaction on the {} foot, {} in the inertial frame",
                        SIDE_WORDS[s],
                        XYZ[k]
                    ),
                )
            })
        }),
        /// Contact figures [left, right] × [normal force, friction needed, CoP x, CoP y, CoP margin].
        contact: Array<Reals<5>, 2> = Array::from_fn(|s| {
            Array::from_fn(|k| {
                let (what, unit, long) = CONTACT[k];
                d.output(
                    &format!("contact_{}.{what}", SIDES[s]),
                    unit,
                    &all_wrench(&wrench),
                    &format!("{long} of the {} foot (0 while it carries no load)", SIDE_WORDS[s]),
                )
            })
        }),
        /// The contact of this instant is feasible.
        contact_feasible: Bool = d.output_bool(
            "contact_feasible",
            &all_wrench(&wrench),
            "The ground can produce both foot loads at this instant: total and each loaded foot's normal force > 0, friction needed <= friction_coefficient, each centre of pressure inside its foot's contact area (whole sole, or toe/heel line while the foot rotates). The first instant of a run where it is false is logged (logStatusWarning)",
        ),
        /// Shoulder motion [left, right] × acc xyz, ω xyz, α xyz, shoulder frame.
        shoulder: Array<Reals<9>, 2> = Array::from_fn(|s| {
            Array::from_fn(|k| {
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
                        SIDE_WORDS[s],
                        XYZ[k % 3]
                    ),
                )
            })
        }),
    }
}

impl GaitVars {
    /// The walking parameters whose FMU values `value` gives (e.g. the values of an instance, or of an SSP
    /// parameter set).
    pub fn walking_params(&self, value: impl Fn(&Real) -> f64) -> WalkingParams {
        let mut p = default_walk();
        for (h, w) in self.walk.iter().zip(&WALK) {
            (w.set)(&mut p, value(h));
        }
        p
    }
}

/// The handles of BipedGait's variables.
pub fn vars() -> &'static GaitVars {
    BipedGait::vars()
}

/// Value references of BipedGait, for hosts written in Rust (tests, benchmarks).
pub fn vrs() -> GaitVrs {
    vars().vrs()
}

/// The gait model instance.
pub struct BipedGait {
    info: Arc<ModelInfo>,
    vars: &'static GaitVars,
    robot: BipedRobot,
    /// The ZMP correction of the trunk plan from `resources/`, if any.
    correction: Option<Arc<crate::gait::plan::ZmpCorrection>>,
    resource_hash: u64,
    values: Values,
    /// The solved walk and the parameter values it was solved for.
    solved: Option<(Vec<u64>, Arc<SolvedGait>)>,
    /// Start time of the walk (s).
    t0: f64,
    /// Time of the run's first infeasible contact, once warned about.
    first_violation: Option<f64>,
    /// Warnings for the FMU log.
    warnings: Vec<String>,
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

/// The `n` steps BipedGait walks from standing to standing, as `(forward, lateral, turn)` of each landing
/// relative to the supporting foot: left support first, the right foot lands S_x ahead of the left one (turned
/// by S_theta, as in the cyclic gait), then the left S_x ahead of the right one, and so on; `hip_width` = H_w.
pub fn step_pattern(params: &WalkingParams, hip_width: f64, n: usize) -> Vec<(f64, f64, f64)> {
    let sy = params.s_x * params.s_theta.tan();
    (0..n)
        .map(|k| {
            if k % 2 == 0 {
                (params.s_x, sy - hip_width, params.s_theta)
            } else {
                (params.s_x, hip_width, 0.0)
            }
        })
        .collect()
}

/// Name of the robot data file in `resources/`.
pub const DATA_FILE: &str = "BipedGait.toml";
/// Name of the optional ZMP correction of the trunk plan in `resources/` (`time [s],dx [m],dy [m]`), learned
/// by `biped-cosim cosim system --replan` from co-simulations with the arms.
pub const CORRECTION_FILE: &str = "zmp_correction.csv";

/// The ZMP correction of `resources/zmp_correction.csv`, if the file is there: columns time, dx, dy.
fn read_correction(
    resource_dir: &Path,
) -> Result<Option<(String, crate::gait::plan::ZmpCorrection)>, CosimError> {
    let path = resource_dir.join(CORRECTION_FILE);
    if !path.is_file() {
        return Ok(None);
    }
    let (path, text) = read_resource(resource_dir, CORRECTION_FILE)?;
    let bad = |e: Box<dyn std::error::Error + Send + Sync>| CosimError::ResourceInvalid {
        path: path.clone(),
        source: e,
    };
    let table =
        crate::io::csv::parse(&text, &path.display().to_string()).map_err(|e| bad(Box::new(e)))?;
    let col = |n: &str| table.values(n).map_err(|e| bad(Box::new(e)));
    let (t, dx, dy) = (col("time")?, col("dx")?, col("dy")?);
    if t.windows(2).any(|w| !(w[1] > w[0])) || dx.iter().chain(&dy).any(|x| !x.is_finite()) {
        return Err(bad(
            "times must increase and offsets be finite numbers".into()
        ));
    }
    let offset = dx.into_iter().zip(dy).collect();
    Ok(Some((text, crate::gait::plan::ZmpCorrection { t, offset })))
}

impl Model for BipedGait {
    const IDENTIFIER: &'static str = "BipedGait";
    const DESCRIPTION: &'static str = concat!(
        "Biped gait of ",
        crate::papers::kim_kim!(),
        ", from the ten walking parameters of its Table 1: trunk motion that keeps the ZMP on plan (eq. 3.5), leg and trunk joint motion and torques (eqs. 4.3-4.4) under the arms' shoulder wrenches, actual ZMP and margin, ground reactions, shoulder motion for the arms."
    );
    const REFERENCES: &'static [&'static str] = &[crate::papers::KIM_KIM];
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start_time: 0.0,
        stop_time: 3.4,
        tolerance: 1e-6,
        step_size: 1e-3,
    };
    const RESOURCE: Option<Resource> = Some(Resource {
        file: DATA_FILE,
        default: DEFAULT_RESOURCE,
    });
    type Vars = GaitVars;

    /// A new gait with the robot data of `resource_dir`.
    fn new(info: Arc<ModelInfo>, resource_dir: &Path) -> Result<Self, CosimError> {
        let (path, text) = read_resource(resource_dir, DATA_FILE)?;
        let robot = BipedRobot::from_toml(&text, &path.display().to_string()).map_err(|e| {
            CosimError::ResourceInvalid {
                path: path.clone(),
                source: Box::new(e),
            }
        })?;
        let values = Values::from_starts(&info);
        let correction = read_correction(resource_dir)?;
        let mut hashed = text.clone();
        if let Some((c, _)) = &correction {
            hashed.push_str(c);
        }
        Ok(BipedGait {
            vars: Self::vars(),
            info,
            robot,
            correction: correction.map(|(_, c)| Arc::new(c)),
            resource_hash: fnv1a(hashed.as_bytes()),
            values,
            solved: None,
            t0: 0.0,
            first_violation: None,
            warnings: Vec::new(),
        })
    }

    fn equations() -> String {
        let v = Self::vars();
        let [t_d, t_s, t_p] = [10, 11, 12].map(|i| v.walk.name(i));
        format!("<p>The gait model of <code>biped_cosim::gait</code> after Kim &amp; Kim (reference 1; equation and table
numbers are theirs), solved once when
initialisation ends and evaluated at every communication point:</p>
<ul>
<li>Plan: foot and hip trajectories of eqs. (2.4)&ndash;(2.10) from the ten walking parameters and {t_d}, {t_s}, {t_p};
<code>{continuous}</code>: the periodic two-step cycle (3.6), repeated with its displacement (turning walks go
round); otherwise <code>{n_steps}</code> steps (left support first) between two standing phases of {t_stand}, trunk at
rest at both ends, then standing still. Desired ZMP 25 mm ahead of and 40 mm inward of each foot base origin,
moved by a C&sup2; cycloid between the feet.</li>
<li>Legs: closed-form 6-DOF IK of Table 2 with rates and accelerations from the geometric Jacobian.</li>
<li>Trunk: the ZMP equation (3.5), K<sub>1</sub>(q<sub>T</sub>) q&#776;<sub>T</sub> + K<sub>2</sub> = &phi;,
solved without linearisation by RK4 + multiple shooting + Newton on a 1 ms grid, for the robot carrying
<code>{payload}</code> (half at each shoulder, a rigid body centred at <code>{PAYLOAD_OFFSET}</code> with the
inertia <code>payload_inertia</code>); between grid points the angles
and rates are quintic Hermite interpolants and the accelerations come from (3.5) itself.</li>
<li>Loads: the shoulder wrench inputs act on the trunk; ground reaction = &Sigma; m (r&#776; &minus; g) (+ the
rate of angular momentum) &minus; shoulder wrenches; actual ZMP where its horizontal moment vanishes; shared by the
feet by (4.2); joint torques by Newton&ndash;Euler (4.3)&ndash;(4.4); ZMP margin = signed distance of the actual
ZMP to the support polygon.</li>
<li>Contact (not checked by the paper): each loaded foot's normal force (must be &gt; 0), the friction coefficient
its load needs, |f<sub>t</sub>|/f<sub>n</sub> (at most <code>{friction}</code>), its centre of pressure and that
point's distance inside the sole area touching the ground (toe or heel line while the foot rotates);
<code>{feasible}</code> is false at any instant that breaks one of them, and the run's first such instant is logged
as <code>logStatusWarning</code> with its figures (the call still returns OK).</li>
<li>Shoulder outputs, shoulder frame: acc = R<sup>T</sup>(r&#776; &minus; g) + (0, 0, &minus;|g|) (gravity tilt
folded in for an arm that applies |g| along its own &minus;z), &omega;, &alpha;.</li>
<li>Step length: any communication step size is accepted and costs the same: a doStep evaluates the solved walk at
its end point (the model has no integrator state), so even h = 10<sup>9</sup> s returns at once (the robot then
stands after a walk of <code>{n_steps}</code> steps, or walks on when continuous).</li>
</ul>",
            continuous = v.continuous.name(),
            n_steps = v.n_steps.name(),
            t_stand = v.t_stand.name(),
            payload = v.payload.name(),
            friction = v.friction.name(),
            feasible = v.contact_feasible.name(),
        )
    }

    fn example(version: super::FmiVersion) -> String {
        let v = Self::vars();
        // FMI 3: the joint torques are the array tau (14 values, L1..L6, R1..R6, T1, T2)
        let (tau, tau_last) = match version {
            super::FmiVersion::Fmi2 => (
                v.tau.name(2).to_string(),
                format!("res['{}'][-1]", v.tau.name(2)),
            ),
            super::FmiVersion::Fmi3 => ("tau".to_string(), "res['tau'][-1, 2]".to_string()),
        };
        format!(
            "import numpy as np\nfrom fmpy import simulate_fmu\nres = simulate_fmu('BipedGait.fmu', stop_time=3.4, output_interval=1e-3,\n                   start_values={{'{s_x}': 0.3, '{n_steps}': 4, '{payload}': 10.0}},\n                   output=['{hip_x}', '{zmp_x}', '{tau}', '{acc}'])\nprint(res['{zmp_x}'][-1], {tau_last})",
            s_x = v.walk.name(0),
            n_steps = v.n_steps.name(),
            payload = v.payload.name(),
            hip_x = v.hip.name(0),
            zmp_x = v.zmp_actual.name(0),
            acc = v.shoulder[0].name(0),
        )
    }
}

impl BipedGait {
    /// The parameter values, as bits (the key of the solved walk).
    fn parameter_key(&self) -> Vec<u64> {
        let (v, x) = (self.vars, &self.values);
        let mut k: Vec<u64> = v.walk.get(x).iter().map(|w| w.to_bits()).collect();
        k.push(v.t_stand.get(x).to_bits());
        k.push(v.payload.get(x).to_bits());
        k.extend(v.payload_offset.get(x).iter().map(|w| w.to_bits()));
        k.extend(v.payload_inertia.get(x).iter().map(|w| w.to_bits()));
        k.push(v.n_steps.get(x) as u64);
        k.push(v.continuous.get(x) as u64);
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
        let (v, x) = (self.vars, &self.values);
        let params = v.walking_params(|h| h.get(x));
        let zmp = ZmpDesign::default();
        let plan = if v.continuous.get(x) {
            GaitPlan::cyclic(&self.robot, &params, 1, zmp)
        } else {
            let n = v.n_steps.get(x);
            if !(1..=2000).contains(&n) {
                return Err(CosimError::InvalidValue {
                    name: v.n_steps.name().into(),
                    value: n as f64,
                    limit: format!(
                        "must lie in 1..=2000 (or set {} = true)",
                        v.continuous.name()
                    ),
                });
            }
            let steps = step_pattern(&params, self.robot.geometry.hip_width, n as usize);
            GaitPlan::sequence(
                &self.robot,
                &params,
                &steps,
                Side::Left,
                v.t_stand.get(x),
                zmp,
            )
        }?;
        let mut plan = plan;
        plan.zmp_correction = self.correction.clone();
        let [xx, yy, zz, xy, xz, yz] = v.payload_inertia.get(x);
        let inertia = nalgebra::Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        let solved = Arc::new(SolvedGait::solve_with_inertia(
            &self.robot,
            plan,
            SOLVE_DT,
            v.payload.get(x),
            Vector3::from(v.payload_offset.get(x)),
            &inertia,
        )?);
        self.solved = Some((key, solved.clone()));
        Ok(solved)
    }

    fn loads(&self) -> [ShoulderLoad; 2] {
        let (w, x) = (&self.vars.wrench, &self.values);
        std::array::from_fn(|s| {
            let c = w[s].get(x);
            ShoulderLoad {
                force: Vector3::new(c[0], c[1], c[2]),
                moment: Vector3::new(c[3], c[4], c[5]),
            }
        })
    }

    fn snapshot(&self, t: f64) -> Result<Snapshot, CosimError> {
        let Some((_, solved)) = &self.solved else {
            return Err(CosimError::NotInitialized);
        };
        for (s, l) in self.loads().iter().enumerate() {
            if !(l.force.iter().chain(l.moment.iter()).all(|x| x.is_finite())) {
                return Err(CosimError::NonFiniteWrench {
                    side: SIDE_WORDS[s],
                    force: l.force.into(),
                    moment: l.moment.into(),
                });
            }
        }
        Ok(solved.at(t - self.t0, &self.loads())?)
    }

    fn write_outputs(&mut self, snap: &Snapshot) {
        let (v, x) = (self.vars, &mut self.values);
        let s = &snap.sample;
        for i in 0..14 {
            v.q[i].set(x, s.q[i]);
            v.qd[i].set(x, s.qd[i]);
            v.tau[i].set(x, s.tau[i]);
        }
        v.zmp_planned[0].set(x, s.zmp_plan.0);
        v.zmp_planned[1].set(x, s.zmp_plan.1);
        v.zmp_actual[0].set(x, s.zmp.0);
        v.zmp_actual[1].set(x, s.zmp.1);
        v.zmp_margin.set(x, snap.actual_margin);
        v.support.set(
            x,
            match s.support {
                Some(Side::Left) => 1,
                Some(Side::Right) => 2,
                None => 0,
            },
        );
        v.step_phase.set(x, phase_code(s.phase));
        for (k, f) in [&s.left_foot, &s.right_foot].into_iter().enumerate() {
            let p = f.pose.translation.vector;
            let (yaw, pitch) = yaw_pitch(&f.pose.rotation);
            for (j, c) in [p.x, p.y, p.z, yaw, pitch].into_iter().enumerate() {
                v.foot[k][j].set(x, c);
            }
        }
        let p = s.hip.pose.translation.vector;
        let (yaw, _) = yaw_pitch(&s.hip.pose.rotation);
        for (j, c) in [p.x, p.y, p.z, yaw].into_iter().enumerate() {
            v.hip[j].set(x, c);
        }
        for (k, w) in [&s.left_wrench, &s.right_wrench].into_iter().enumerate() {
            for j in 0..3 {
                v.grf[k][j].set(x, w.0[j]);
            }
        }
        let mu = v.friction.get(x);
        for (k, c) in s.foot_contact.iter().enumerate() {
            let figures = if c.loaded && c.normal > 0.0 {
                [
                    c.normal,
                    c.friction_required,
                    c.cop.0,
                    c.cop.1,
                    c.cop_margin,
                ]
            } else {
                // unloaded, or pulling (f_n <= 0: no CoP, no friction ratio; contact_feasible is false)
                [c.normal, 0.0, 0.0, 0.0, 0.0]
            };
            for (j, f) in figures.into_iter().enumerate() {
                v.contact[k][j].set(x, f);
            }
        }
        let violation = violation(&s.foot_contact, s.ground.force.z, mu);
        v.contact_feasible.set(x, violation.is_none());
        if let (Some(kind), None) = (violation, self.first_violation) {
            self.first_violation = Some(s.t);
            self.warnings.push(format!(
                "{} (first in this run; contact_feasible reports every instant)",
                violation_message(s.t, kind, &s.foot_contact, s.ground.force.z, mu)
            ));
        }
        let g0 = Vector3::new(0.0, 0.0, -self.robot.gravity);
        for k in 0..2 {
            let f = &snap.shoulders[k];
            let rt = f.pose.rotation.inverse();
            let acc = snap.specific_force(k) + g0;
            let (w, dw) = (rt * f.w, rt * f.dw);
            for j in 0..3 {
                v.shoulder[k][j].set(x, acc[j]);
                v.shoulder[k][3 + j].set(x, w[j]);
                v.shoulder[k][6 + j].set(x, dw[j]);
            }
        }
    }
}

impl CosimModel for BipedGait {
    crate::model_storage!();
    fn initialize(&mut self, t0: f64) -> Result<(), CosimError> {
        self.t0 = t0;
        self.first_violation = None;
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
                reason: Box::new(e),
            }),
        }
    }
    fn save_internal(&self, w: &mut StateWriter) {
        // The walk is re-solved from the parameters (deterministic) when a state is restored.
        w.f64(self.t0);
        w.f64(self.first_violation.unwrap_or(f64::NAN));
    }
    fn load_internal(&mut self, r: &mut StateReader) -> Result<(), CosimError> {
        self.t0 = r.f64()?;
        self.first_violation = Some(r.f64()?).filter(|t| !t.is_nan());
        self.solve()?;
        Ok(())
    }
    fn resource_hash(&self) -> u64 {
        self.resource_hash
    }
    fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }
}
