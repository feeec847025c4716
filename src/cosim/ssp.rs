//! The walking system as an SSP 1.0 file (System Structure and Parameterization, Modelica Association 2019):
//! BipedGait with two KubirArm instances (`left`, `right`) carrying a payload while walking an experiment of
//! Kim & Kim, Table 4.
//!
//! `CarryPayload.ssp` is a zip with
//! - `SystemStructure.ssd`: one system `CarryPayload` with the components `gait` (`resources/BipedGait.fmu`),
//!   `left` and `right` (both `resources/KubirArm.fmu`); every component lists all inputs, outputs and
//!   parameters of its FMU as connectors (names, kinds, types and units from the one declaration of
//!   [`super::vars`]); the component-to-component connections (gait shoulder motion → arm base motion, arm
//!   shoulder wrench → gait wrench input, both in the gait's shoulder frame = the arm's base frame, so no transformation);
//!   the units used; `DefaultExperiment` with the walk's duration and, as an OSP annotation, the fixed step
//!   that libcosim reads;
//! - `resources/{gait,left,right}.ssv`: the parameter values, one ParameterSet (one name, e.g.
//!   `experiment1`) over the three components. Each component binds its own `.ssv`: both masters that read
//!   SSP (ecos, libcosim) take parameter bindings only from components and ignore the binding's `prefix`, so a
//!   single system-level `.ssv` with hierarchical names would be silently dropped by them.
//! - `resources/BipedGait.fmu`, `resources/KubirArm.fmu`: the FMUs of [`super::package`], FMI 2.0 (or FMI 3.0
//!   for the `_fmi3` variant).
//!
//! The XML is generated with quick-xml + serde from the model declarations, and every variable the system names
//! (connections, parameters) is named by its handle ([`super::biped_gait::vars`], [`super::kubir_arm::vars`]),
//! so a renamed variable changes the SSD with it; [`Scenario::check`] rejects connections or parameters the FMUs
//! do not declare.
use super::error::CosimError;
use super::registry::ModelKind;
use super::vars::{Causality, ModelInfo, Reals, VarType, Variable};
use super::{biped_gait, kubir_arm, package, xml, FmiVersion};
use crate::gait::config::{GaitConfig, Mode};
use crate::gait::params::{experiment, WalkingParams};
use crate::gait::plan::{Distribution, ZmpCorrection};
use crate::gait::{BipedRobot, ZmpDesign};
use serde::Serialize;
use std::io::Write;
use std::path::Path;

/// Name of the system and of the `.ssp` file (FMI 3 variant: `CarryPayload_fmi3.ssp`).
pub const SYSTEM_NAME: &str = "CarryPayload";
/// Component name of the gait.
pub const GAIT: &str = "gait";
/// Component names of the arms, [left, right].
pub const ARMS: [&str; 2] = ["left", "right"];
/// Default communication step of the system (s): the FMUs' default experiment step.
pub const DEFAULT_STEP: f64 = 1e-3;

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

/// A parameter value of the ParameterSet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl Value {
    fn as_f64(self) -> f64 {
        match self {
            Value::Real(x) => x,
            Value::Integer(i) => i as f64,
            Value::Boolean(b) => b as i32 as f64,
        }
    }
}

/// What the SSP describes: the experiment, the payload and any further parameter values.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Experiment of Kim & Kim, Table 4 (1 flat, 2 slope, 3 turning); 0 for a walk of a configuration file
    /// ([`Scenario::walk`]).
    pub experiment: u32,
    /// Total payload carried by the two arms (kg), split equally (`payload.mass` of each arm).
    pub payload: f64,
    /// Mass the gait's trunk plan compensates at the shoulders (`payload_expected`, kg, both sides together);
    /// `None`: what the arms actually hang there, both arms plus the payload (see [`arm_load`]), with
    /// `payload_offset` at their centre of mass.
    pub payload_expected: Option<f64>,
    /// Standing time before and after the walk (`T_stand`, s); `None`: the FMU's default.
    pub t_stand: Option<f64>,
    /// Number of steps of the walk (`n_steps`).
    pub n_steps: i32,
    /// Communication step written into the SSD's DefaultExperiment annotation (s).
    pub step: f64,
    /// Further values `(component, variable, value)`, applied last (they override the above).
    pub overrides: Vec<(String, String, f64)>,
    /// A walk of a gait configuration file instead of the experiment: its name (the ParameterSet's) and its
    /// walking parameters ([`Scenario::from_gait_config`]).
    pub walk: Option<(String, WalkingParams)>,
    /// A ZMP correction of the gait's trunk plan, shipped in BipedGait's `resources/` of the SSP (learned by
    /// `cosim system --replan`).
    pub zmp_correction: Option<ZmpCorrection>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            experiment: 1,
            payload: 10.0,
            payload_expected: None,
            t_stand: None,
            n_steps: 4,
            step: DEFAULT_STEP,
            overrides: Vec::new(),
            walk: None,
            zmp_correction: None,
        }
    }
}

/// One component of the system.
pub struct ComponentSpec {
    /// Instance name in the SSD.
    pub name: &'static str,
    /// The model.
    pub kind: ModelKind,
    /// Its declarations.
    pub info: ModelInfo,
    /// Its ParameterSet entries (FMU variable name, value), in file order.
    pub parameters: Vec<(String, Value)>,
}

/// One connection `start_element.start_connector → end_element.end_connector`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConnectionSpec {
    pub start_element: &'static str,
    pub start_connector: String,
    pub end_element: &'static str,
    pub end_connector: String,
}

/// The system: components with their parameter values, connections, duration.
pub struct SystemSpec {
    pub components: Vec<ComponentSpec>,
    pub connections: Vec<ConnectionSpec>,
    /// ParameterSet name (`experimentN`).
    pub parameter_set: String,
    /// Stop time of the DefaultExperiment (s): standing before, `n_steps` steps, standing after.
    pub stop_time: f64,
    /// Communication step (s).
    pub step: f64,
    /// Description of the system (experiment and payload).
    pub description: String,
    /// Files added to BipedGait's `resources/` in this SSP (name, contents): the learned ZMP correction of
    /// the trunk plan, if any.
    pub gait_resources: Vec<(String, String)>,
}

/// The connections of the walking system: for each side S (L, R) and arm A (left, right)
/// `gait.shoulder_S.{acc,omega,alpha}.{x,y,z} → A.base.{acc,omega,alpha}.{x,y,z}` and
/// `A.shoulder.{force,moment}.{x,y,z} → gait.wrench_S.{force,moment}.{x,y,z}`.
pub fn connections() -> Vec<ConnectionSpec> {
    let (gait, arm) = (biped_gait::vars(), kubir_arm::vars());
    let base: [&Reals<3>; 3] = [&arm.base_acc, &arm.base_omega, &arm.base_alpha];
    let reaction: [&Reals<3>; 2] = [&arm.reaction_force, &arm.reaction_moment];
    let mut c = Vec::new();
    for (side, arm_name) in ARMS.into_iter().enumerate() {
        for k in 0..9 {
            c.push(ConnectionSpec {
                start_element: GAIT,
                start_connector: gait.shoulder[side].name(k).to_string(),
                end_element: arm_name,
                end_connector: base[k / 3].name(k % 3).to_string(),
            });
        }
        for k in 0..6 {
            c.push(ConnectionSpec {
                start_element: arm_name,
                start_connector: reaction[k / 3].name(k % 3).to_string(),
                end_element: GAIT,
                end_connector: gait.wrench[side].name(k).to_string(),
            });
        }
    }
    c
}

/// What one arm hangs at its shoulder in its start posture (`q0[*]` of KubirArm, the ch. 5 load-test posture),
/// holding `payload` kg at the gripper centre: total mass (kg) and centre of mass (m, shoulder = arm base frame),
/// from the arm data the FMU ships (`data/kubir2.toml`). This is what BipedGait's trunk plan should balance
/// (`payload_expected`, `payload_offset`); the actual load reaches the gait through the wrench inputs.
pub fn arm_load(arm_info: &ModelInfo, payload: f64) -> Result<(f64, [f64; 3]), CosimError> {
    let (m, c, _) = arm_body(arm_info, payload)?;
    Ok((m, c))
}

/// [`arm_load`] with the inertia tensor of arm and payload about their common centre, frozen in the start
/// posture, in the arm base (shoulder) frame: xx yy zz xy xz yz (kg·m²). Each link's own inertia rotated into
/// the base frame plus the parallel-axis terms; the payload is a point mass at the gripper centre.
pub fn arm_body(
    arm_info: &ModelInfo,
    payload: f64,
) -> Result<(f64, [f64; 3], [f64; 6]), CosimError> {
    let model = crate::arm::io::builtin_model().map_err(|source| CosimError::ArmData { source })?;
    let q0 = &kubir_arm::vars().q0;
    let q = crate::arm::Vector5::from_fn(|i, _| {
        arm_info.var(q0.vr(i)).and_then(|v| v.start).unwrap_or(0.0)
    });
    let frames = model.frames(&q);
    // (mass, centre, own inertia in base axes) of every part
    let mut parts = vec![(
        payload,
        model.gripper_position(&q),
        nalgebra::Matrix3::zeros(),
    )];
    for i in 1..=model.links.len() {
        let l = &model.links[i - 1];
        let r = frames[i - 1].rotation;
        parts.push((
            l.mass,
            model.com_world(&frames, &model.links, i).coords,
            r.matrix() * l.inertia * r.matrix().transpose(),
        ));
    }
    let m: f64 = parts.iter().map(|p| p.0).sum();
    let mc = parts
        .iter()
        .fold(nalgebra::Vector3::zeros(), |a, p| a + p.1 * p.0);
    let c = if m > 0.0 { mc / m } else { mc };
    let mut j = nalgebra::Matrix3::zeros();
    for (mi, ci, own) in &parts {
        let d = ci - c;
        j += own + (nalgebra::Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *mi;
    }
    Ok((
        m,
        [c.x, c.y, c.z],
        [
            j[(0, 0)],
            j[(1, 1)],
            j[(2, 2)],
            j[(0, 1)],
            j[(0, 2)],
            j[(1, 2)],
        ],
    ))
}

fn bad(name: &str, value: f64, limit: String) -> CosimError {
    CosimError::InvalidValue {
        name: name.to_string(),
        value,
        limit,
    }
}

fn value_for(v: &Variable, x: f64) -> Value {
    match v.ty {
        VarType::Real => Value::Real(x),
        VarType::Integer => Value::Integer(x as i32),
        VarType::Boolean => Value::Boolean(x != 0.0),
    }
}

fn check_value(component: &str, v: &Variable, x: f64) -> Result<(), CosimError> {
    let name = format!("{component}.{}", v.name);
    if !x.is_finite() {
        return Err(bad(&name, x, "must be finite".into()));
    }
    if v.ty != VarType::Real && x.fract() != 0.0 {
        return Err(bad(
            &name,
            x,
            format!("{} must be a whole number", v.ty.name()),
        ));
    }
    let (lo, hi) = (
        v.min.unwrap_or(f64::NEG_INFINITY),
        v.max.unwrap_or(f64::INFINITY),
    );
    if x < lo || x > hi {
        return Err(bad(
            &name,
            x,
            format!("outside the range [{lo}, {hi}] the FMU declares"),
        ));
    }
    Ok(())
}

impl Scenario {
    /// The ParameterSet name: `experimentN`, or the walk's name.
    pub fn parameter_set_name(&self) -> String {
        match &self.walk {
            Some((name, _)) => name.clone(),
            None => format!("experiment{}", self.experiment),
        }
    }

    /// The scenario of a gait configuration file named `name` (e.g. `data/walks/carry.toml`): its walking
    /// parameters, its number of steps and its standing time, carrying `payload` kg. BipedGait walks `n_steps`
    /// steps of one pattern (left support first, the right foot S_x ahead and S_x·tan S_θ − H_w aside turned by
    /// S_θ, then the left foot S_x ahead and H_w aside) on the robot and ZMP design it ships, so the file must
    /// be a `sequence` of that pattern with no robot file and the default ZMP design; anything else is refused
    /// with the step or the field that differs.
    pub fn from_gait_config(
        cfg: &GaitConfig,
        name: &str,
        robot: &BipedRobot,
        payload: f64,
    ) -> Result<Scenario, CosimError> {
        let refuse = |what: String| CosimError::WalkNotExpressible {
            walk: name.to_string(),
            what,
        };
        if let Some(r) = &cfg.robot {
            return Err(refuse(format!(
                "it names the robot file `{r}`; the BipedGait FMU walks the robot of its resources/BipedGait.toml (edit that file in the FMU instead)"
            )));
        }
        if cfg.distribution != Distribution::Paper {
            return Err(refuse(format!(
                "its distribution is {:?}; the BipedGait FMU shares the ground reaction by (4.2)",
                cfg.distribution
            )));
        }
        if cfg.zmp != ZmpDesign::default() {
            return Err(refuse(format!(
                "its [zmp] design {:?} differs from the FMU's {:?}",
                cfg.zmp,
                ZmpDesign::default()
            )));
        }
        let Mode::Sequence {
            first_support,
            stand,
            steps,
        } = &cfg.mode
        else {
            return Err(refuse(
                "it is `cyclic`; the SSP walks from standing to standing (mode.kind = \"sequence\")".into(),
            ));
        };
        if first_support != "left" {
            return Err(refuse(format!(
                "its first support is `{first_support}`; the FMU starts on the left foot"
            )));
        }
        let p = &cfg.walk;
        let pattern = biped_gait::step_pattern(p, robot.geometry.hip_width, steps.len());
        for (k, (st, w)) in steps.iter().zip(pattern).enumerate() {
            let want = [w.0, w.1, w.2];
            if st.iter().zip(&want).any(|(a, b)| (a - b).abs() > 1e-9) {
                return Err(refuse(format!(
                    "step {} is {st:?}; the FMU's pattern gives {want:?} there",
                    k + 1
                )));
            }
        }
        Ok(Scenario {
            // not an experiment of Table 4
            experiment: 0,
            payload,
            t_stand: Some(*stand),
            n_steps: steps.len() as i32,
            walk: Some((name.to_string(), *p)),
            ..Scenario::default()
        })
    }

    /// Checks the scenario and builds the system: parameter values, connections, duration. Values are checked
    /// against the ranges the FMUs declare; what only the models can judge (a step the legs cannot reach) is
    /// left to the FMUs, which report it through the master's log.
    pub fn check(&self) -> Result<SystemSpec, CosimError> {
        let (walk, what) = match &self.walk {
            Some((name, p)) => {
                p.validate().map_err(|e| CosimError::WalkNotExpressible {
                    walk: name.clone(),
                    what: e.to_string(),
                })?;
                (*p, format!("the walk `{name}`"))
            }
            None => {
                let exp = experiment(self.experiment)?;
                (
                    exp.params,
                    format!(
                        "Kim & Kim Table 4 experiment {} ({})",
                        self.experiment, exp.description
                    ),
                )
            }
        };
        if !(self.payload >= 0.0) || !self.payload.is_finite() {
            return Err(bad(
                "payload",
                self.payload,
                "total payload must be >= 0 kg and finite".into(),
            ));
        }
        if !(self.step > 0.0) || !self.step.is_finite() {
            return Err(bad("step", self.step, "must be > 0 s and finite".into()));
        }
        if self.n_steps < 0 {
            return Err(bad("n_steps", self.n_steps as f64, "must be >= 0".into()));
        }
        let (gv, av) = (biped_gait::vars(), kubir_arm::vars());
        let gait_info = ModelKind::BipedGait.info();
        let arm_info = ModelKind::KubirArm.info();
        let (side_mass, side_com, side_inertia) = arm_body(&arm_info, self.payload / 2.0)?;
        // the arms as they hang, or a user's mass as point masses at their centre
        let (expected, offset, inertia) = match self.payload_expected {
            Some(m) => (m, side_com, [0.0; 6]),
            None => (2.0 * side_mass, side_com, side_inertia),
        };
        let name = |h: &super::vars::Real| h.name().to_string();
        let mut gait_params: Vec<(String, f64)> = gv
            .walk
            .iter()
            .zip(&biped_gait::WALK)
            .map(|(h, w)| (name(h), (w.get)(&walk)))
            .collect();
        gait_params.push((gv.n_steps.name().into(), self.n_steps as f64));
        let t_stand = match self.t_stand {
            Some(t) => t,
            None => gait_info
                .var(gv.t_stand.vr())
                .and_then(|v| v.start)
                .unwrap_or(0.0),
        };
        gait_params.push((name(&gv.t_stand), t_stand));
        gait_params.push((name(&gv.payload), expected));
        for (k, h) in gv.payload_offset.iter().enumerate() {
            gait_params.push((name(h), offset[k]));
        }
        for (k, h) in gv.payload_inertia.iter().enumerate() {
            gait_params.push((name(h), inertia[k]));
        }
        let arm_params = vec![(name(&av.payload), self.payload / 2.0)];

        let mut components = vec![(GAIT, ModelKind::BipedGait, gait_info, gait_params)];
        for arm in ARMS {
            components.push((
                arm,
                ModelKind::KubirArm,
                arm_info.clone(),
                arm_params.clone(),
            ));
        }
        for (comp, var, x) in &self.overrides {
            let Some(c) = components.iter_mut().find(|c| c.0 == comp.as_str()) else {
                return Err(CosimError::UnknownComponent {
                    component: comp.clone(),
                    context: format!(" in {comp}.{var}"),
                    known: format!("{GAIT}, {}, {}", ARMS[0], ARMS[1]),
                });
            };
            match c.3.iter_mut().find(|p| p.0 == *var) {
                Some(p) => p.1 = *x,
                None => c.3.push((var.clone(), *x)),
            }
        }

        let mut specs = Vec::new();
        for (name, kind, info, params) in components {
            let mut parameters = Vec::new();
            for (var, x) in params {
                let v = info
                    .variables
                    .iter()
                    .find(|v| v.name == var)
                    .ok_or_else(|| CosimError::UndeclaredParameter {
                        component: name.to_string(),
                        model: kind.identifier(),
                        name: var.clone(),
                    })?;
                if !matches!(v.causality, Causality::Parameter | Causality::Input) {
                    return Err(CosimError::NotAParameter {
                        component: name.to_string(),
                        model: kind.identifier(),
                        name: var.clone(),
                        causality: v.causality.as_str(),
                    });
                }
                check_value(name, v, x)?;
                parameters.push((var, value_for(v, x)));
            }
            specs.push(ComponentSpec {
                name,
                kind,
                info,
                parameters,
            });
        }

        let connections = connections();
        for c in &connections {
            for (elem, conn, want) in [
                (c.start_element, &c.start_connector, Causality::Output),
                (c.end_element, &c.end_connector, Causality::Input),
            ] {
                let comp = specs.iter().find(|s| s.name == elem).expect("own names");
                let ok = comp
                    .info
                    .variables
                    .iter()
                    .any(|v| v.name == *conn && v.causality == want);
                if !ok {
                    return Err(CosimError::BadConnection {
                        start: format!("{}.{}", c.start_element, c.start_connector),
                        end: format!("{}.{}", c.end_element, c.end_connector),
                        model: comp.kind.identifier(),
                        causality: want.as_str(),
                        name: conn.clone(),
                    });
                }
            }
        }

        // Duration: the gait's standing time before and after the walk (parameter `T_stand` where the gait
        // declares it), n_steps steps of T_d + T_s + T_p.
        let gait = &specs[0];
        let gval = |n: &str| -> Option<f64> {
            gait.parameters
                .iter()
                .find(|p| p.0 == n)
                .map(|p| p.1.as_f64())
                .or_else(|| {
                    gait.info
                        .variables
                        .iter()
                        .find(|v| v.name == n)
                        .and_then(|v| v.start)
                })
        };
        let t_step = gv
            .walking_params(|h| gval(h.name()).unwrap_or(0.0))
            .step_time();
        let n = gval(gv.n_steps.name()).unwrap_or(self.n_steps as f64);
        let t_stand = gval(gv.t_stand.name()).unwrap_or(0.0);
        // Rounded to the ns, so `t += h` hosts and integer-time hosts (libcosim) agree on the last step.
        let mut stop_time = ((n * t_step + 2.0 * t_stand) * 1e9).round() / 1e9;
        if !(stop_time > 0.0) {
            stop_time = t_step.max(self.step);
        }
        let arm_mass = specs[1]
            .parameters
            .iter()
            .chain(specs[2].parameters.iter())
            .filter(|p| p.0 == av.payload.name())
            .map(|p| p.1.as_f64())
            .sum::<f64>();
        let description = format!(
            "BipedGait walking {what}, {n} steps between {t_stand} s of standing, with two KubirArm arms \
             holding {arm_mass} kg in their start posture; the trunk plan balances {} kg at the shoulders",
            gval(gv.payload.name()).unwrap_or(expected)
        );
        Ok(SystemSpec {
            components: specs,
            connections,
            parameter_set: self.parameter_set_name(),
            stop_time,
            step: self.step,
            description,
            gait_resources: self
                .zmp_correction
                .iter()
                .map(|c| (biped_gait::CORRECTION_FILE.to_string(), c.to_csv()))
                .collect(),
        })
    }
}

// ---------------------------------------------------------------- XML: SystemStructure.ssd

#[derive(Serialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
struct XSsd {
    #[serde(rename = "@xmlns:ssd")]
    ns_ssd: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    ns_ssc: &'static str,
    #[serde(rename = "@xmlns:ssv")]
    ns_ssv: &'static str,
    #[serde(rename = "@xmlns:osp")]
    ns_osp: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(rename = "ssd:System")]
    system: XSystem,
    #[serde(rename = "ssd:Units")]
    units: XUnits,
    #[serde(rename = "ssd:DefaultExperiment")]
    default_experiment: XDefaultExperiment,
}

#[derive(Serialize)]
struct XSystem {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "ssd:Elements")]
    elements: XElements,
    #[serde(rename = "ssd:Connections")]
    connections: XConnections,
}

#[derive(Serialize)]
struct XElements {
    #[serde(rename = "ssd:Component")]
    components: Vec<XComponent>,
}

#[derive(Serialize)]
struct XComponent {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@type")]
    ty: &'static str,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "ssd:Connectors")]
    connectors: XConnectors,
    #[serde(rename = "ssd:ParameterBindings")]
    bindings: XParameterBindings,
}

#[derive(Serialize)]
struct XConnectors {
    #[serde(rename = "ssd:Connector")]
    connectors: Vec<XConnector>,
}

#[derive(Serialize)]
struct XConnector {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind")]
    kind: &'static str,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "$value")]
    ty: XConnectorType,
}

#[derive(Serialize)]
struct XUnitRef {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
}

#[derive(Serialize)]
struct XEmpty {}

#[derive(Serialize)]
enum XConnectorType {
    #[serde(rename = "ssc:Real")]
    Real(XUnitRef),
    #[serde(rename = "ssc:Integer")]
    Integer(XEmpty),
    #[serde(rename = "ssc:Boolean")]
    Boolean(XEmpty),
}

#[derive(Serialize)]
struct XParameterBindings {
    #[serde(rename = "ssd:ParameterBinding")]
    bindings: Vec<XParameterBinding>,
}

#[derive(Serialize)]
struct XParameterBinding {
    #[serde(rename = "@type")]
    ty: &'static str,
    #[serde(rename = "@source")]
    source: String,
}

#[derive(Serialize)]
struct XConnections {
    #[serde(rename = "ssd:Connection")]
    connections: Vec<XConnection>,
}

#[derive(Serialize)]
struct XConnection {
    #[serde(rename = "@startElement")]
    start_element: &'static str,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(rename = "@endElement")]
    end_element: &'static str,
    #[serde(rename = "@endConnector")]
    end_connector: String,
}

#[derive(Serialize)]
struct XUnits {
    #[serde(rename = "ssc:Unit")]
    units: Vec<XUnit>,
}

#[derive(Serialize)]
struct XUnit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "ssc:BaseUnit")]
    base: super::xml::BaseUnit,
}

#[derive(Serialize)]
struct XDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "ssd:Annotations")]
    annotations: XAnnotations,
}

#[derive(Serialize)]
struct XAnnotations {
    #[serde(rename = "ssc:Annotation")]
    annotation: XOspAnnotation,
}

/// libcosim's fixed-step annotation (`com.opensimulationplatform`), the step every master is told to use.
#[derive(Serialize)]
struct XOspAnnotation {
    #[serde(rename = "@type")]
    ty: &'static str,
    #[serde(rename = "osp:Algorithm")]
    algorithm: XOspAlgorithm,
}

#[derive(Serialize)]
struct XOspAlgorithm {
    #[serde(rename = "osp:FixedStepAlgorithm")]
    fixed: XOspFixedStep,
}

#[derive(Serialize)]
struct XOspFixedStep {
    #[serde(rename = "@baseStepSize")]
    base_step_size: f64,
}

// ---------------------------------------------------------------- XML: .ssv

#[derive(Serialize)]
#[serde(rename = "ssv:ParameterSet")]
struct XParameterSet {
    #[serde(rename = "@xmlns:ssv")]
    ns_ssv: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    ns_ssc: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "ssv:Parameters")]
    parameters: XParameters,
    #[serde(rename = "ssv:Units", skip_serializing_if = "Option::is_none")]
    units: Option<XUnits>,
}

#[derive(Serialize)]
struct XParameters {
    #[serde(rename = "ssv:Parameter")]
    parameters: Vec<XParameter>,
}

#[derive(Serialize)]
struct XParameter {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "$value")]
    value: XParameterValue,
}

#[derive(Serialize)]
struct XRealValue {
    #[serde(rename = "@value")]
    value: f64,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
}

#[derive(Serialize)]
struct XIntValue {
    #[serde(rename = "@value")]
    value: i32,
}

#[derive(Serialize)]
struct XBoolValue {
    #[serde(rename = "@value")]
    value: bool,
}

#[derive(Serialize)]
enum XParameterValue {
    #[serde(rename = "ssv:Real")]
    Real(XRealValue),
    #[serde(rename = "ssv:Integer")]
    Integer(XIntValue),
    #[serde(rename = "ssv:Boolean")]
    Boolean(XBoolValue),
}

fn to_xml<T: Serialize>(doc: &T) -> Result<String, CosimError> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    doc.serialize(ser).map_err(CosimError::Xml)?;
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
    ))
}

/// The variables of a component that become connectors: everything but the independent time.
/// The connectors of a component: its inputs, outputs and parameters. SSP 1.0 connectors are scalars (arrays
/// came with SSP 2.0, which none of the masters we test with reads), so the FMI 3 variant leaves out the elements
/// of the FMI 3 arrays (joint angles, rates, torques, set-points), which have no FMI 3 name of their own; no
/// connection or parameter of the system uses them.
fn connector_vars(info: &ModelInfo, version: FmiVersion) -> impl Iterator<Item = &Variable> {
    info.variables.iter().filter(move |v| {
        matches!(
            v.causality,
            Causality::Input | Causality::Output | Causality::Parameter
        ) && !(version == FmiVersion::Fmi3 && v.array.is_some())
    })
}

fn units_of<'a>(infos: impl Iterator<Item = &'a ModelInfo>, used: &[&str]) -> XUnits {
    let mut out: Vec<XUnit> = Vec::new();
    for info in infos {
        for u in &info.units {
            if used.contains(&u.name) && !out.iter().any(|x| x.name == u.name) {
                out.push(XUnit {
                    name: u.name,
                    base: super::xml::BaseUnit {
                        kg: u.kg,
                        m: u.m,
                        s: u.s,
                        rad: u.rad,
                    },
                });
            }
        }
    }
    XUnits { units: out }
}

/// The `.ssv` path of a component inside the `.ssp`.
pub fn ssv_path(component: &str) -> String {
    format!("resources/{component}.ssv")
}

/// The `.fmu` path of a model inside the `.ssp`.
pub fn fmu_path(kind: ModelKind) -> String {
    format!("resources/{}.fmu", kind.identifier())
}

impl SystemSpec {
    /// The value a component's ParameterSet gives `name`, else the FMU's start value.
    pub fn value(&self, component: &str, name: &str) -> Option<f64> {
        let c = self.components.iter().find(|c| c.name == component)?;
        c.parameters
            .iter()
            .find(|p| p.0 == name)
            .map(|p| p.1.as_f64())
            .or_else(|| {
                c.info
                    .variables
                    .iter()
                    .find(|v| v.name == name)
                    .and_then(|v| v.start)
            })
    }

    /// `SystemStructure.ssd`.
    pub fn ssd(&self, version: FmiVersion) -> Result<String, CosimError> {
        let mut used: Vec<&str> = Vec::new();
        let components = self
            .components
            .iter()
            .map(|c| XComponent {
                name: c.name,
                ty: "application/x-fmu-sharedlibrary",
                source: fmu_path(c.kind),
                description: format!(
                    "{} ({}): {}",
                    c.kind.identifier(),
                    match version {
                        FmiVersion::Fmi2 => "FMI 2.0 Co-Simulation",
                        FmiVersion::Fmi3 => "FMI 3.0 Co-Simulation",
                    },
                    c.info.description
                ),
                connectors: XConnectors {
                    connectors: connector_vars(&c.info, version)
                        .map(|v| {
                            if let Some(u) = v.unit {
                                if v.ty == VarType::Real && !used.contains(&u) {
                                    used.push(u);
                                }
                            }
                            XConnector {
                                name: v.name.clone(),
                                kind: v.causality.as_str(),
                                description: v.description.clone(),
                                ty: match v.ty {
                                    VarType::Real => {
                                        XConnectorType::Real(XUnitRef { unit: v.unit })
                                    }
                                    VarType::Integer => XConnectorType::Integer(XEmpty {}),
                                    VarType::Boolean => XConnectorType::Boolean(XEmpty {}),
                                },
                            }
                        })
                        .collect(),
                },
                bindings: XParameterBindings {
                    bindings: vec![XParameterBinding {
                        ty: "application/x-ssp-parameter-set",
                        source: ssv_path(c.name),
                    }],
                },
            })
            .collect();
        let doc = XSsd {
            ns_ssd: NS_SSD,
            ns_ssc: NS_SSC,
            ns_ssv: NS_SSV,
            ns_osp: NS_OSP,
            version: "1.0",
            name: SYSTEM_NAME,
            description: self.description.clone(),
            generation_tool: xml::GENERATION_TOOL,
            system: XSystem {
                name: SYSTEM_NAME,
                description: self.description.clone(),
                elements: XElements { components },
                connections: XConnections {
                    connections: self
                        .connections
                        .iter()
                        .map(|c| XConnection {
                            start_element: c.start_element,
                            start_connector: c.start_connector.clone(),
                            end_element: c.end_element,
                            end_connector: c.end_connector.clone(),
                        })
                        .collect(),
                },
            },
            units: units_of(self.components.iter().map(|c| &c.info), &used),
            default_experiment: XDefaultExperiment {
                start_time: 0.0,
                stop_time: self.stop_time,
                annotations: XAnnotations {
                    annotation: XOspAnnotation {
                        ty: "com.opensimulationplatform",
                        algorithm: XOspAlgorithm {
                            fixed: XOspFixedStep {
                                base_step_size: self.step,
                            },
                        },
                    },
                },
            },
        };
        to_xml(&doc)
    }

    /// The `.ssv` of one component (its part of the ParameterSet).
    pub fn ssv(&self, component: &str) -> Result<String, CosimError> {
        let c = self
            .components
            .iter()
            .find(|c| c.name == component)
            .ok_or_else(|| CosimError::UnknownComponent {
                component: component.to_string(),
                context: String::new(),
                known: self
                    .components
                    .iter()
                    .map(|c| c.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let mut used: Vec<&str> = Vec::new();
        let parameters = c
            .parameters
            .iter()
            .map(|(name, value)| {
                let v = c
                    .info
                    .variables
                    .iter()
                    .find(|v| v.name == *name)
                    .expect("checked in Scenario::check");
                XParameter {
                    name: name.clone(),
                    description: v.description.clone(),
                    value: match *value {
                        Value::Real(x) => {
                            if let Some(u) = v.unit {
                                if !used.contains(&u) {
                                    used.push(u);
                                }
                            }
                            XParameterValue::Real(XRealValue {
                                value: x,
                                unit: v.unit,
                            })
                        }
                        Value::Integer(i) => XParameterValue::Integer(XIntValue { value: i }),
                        Value::Boolean(b) => XParameterValue::Boolean(XBoolValue { value: b }),
                    },
                }
            })
            .collect();
        let units = units_of(std::iter::once(&c.info), &used);
        to_xml(&XParameterSet {
            ns_ssv: NS_SSV,
            ns_ssc: NS_SSC,
            version: "1.0",
            name: self.parameter_set.clone(),
            description: format!(
                "Parameter values of component {} ({}) in {SYSTEM_NAME}: {}",
                c.name,
                c.kind.identifier(),
                self.description
            ),
            parameters: XParameters { parameters },
            units: (!units.units.is_empty()).then_some(units),
        })
    }

    /// Writes the `.ssp` zip to `path` (through a temporary file renamed at the end, so a failure leaves no
    /// partial file), with the FMUs built from the cdylib bytes `lib`.
    pub fn write_ssp(
        &self,
        version: FmiVersion,
        lib: &[u8],
        path: &Path,
    ) -> Result<(), CosimError> {
        let io = |p: &Path| {
            let p = p.to_path_buf();
            move |source: std::io::Error| CosimError::Io { path: p, source }
        };
        let dir = path.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let file_name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("system.ssp");
        let tmp = dir.join(format!(".{file_name}.tmp-{}", std::process::id()));
        let fmu_tmp = dir.join(format!(".{file_name}.fmus-{}", std::process::id()));
        let result = (|| {
            let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
            let mut z = zip::ZipWriter::new(file);
            let opts = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Deflated)
                .unix_permissions(0o644);
            let zerr = |source: zip::result::ZipError| CosimError::Zip {
                path: path.into(),
                source,
            };
            let mut add = |name: &str, bytes: &[u8]| -> Result<(), CosimError> {
                z.start_file(name, opts).map_err(zerr)?;
                z.write_all(bytes).map_err(io(path))
            };
            add("SystemStructure.ssd", self.ssd(version)?.as_bytes())?;
            for c in &self.components {
                add(&ssv_path(c.name), self.ssv(c.name)?.as_bytes())?;
            }
            let mut kinds: Vec<ModelKind> = Vec::new();
            for c in &self.components {
                if !kinds.contains(&c.kind) {
                    kinds.push(c.kind);
                }
            }
            for kind in kinds {
                let p = fmu_tmp.join(format!("{}.fmu", kind.identifier()));
                let extra: &[(String, String)] = if kind == ModelKind::BipedGait {
                    &self.gait_resources
                } else {
                    &[]
                };
                package::write_fmu_with(kind, version, lib, &p, extra)?;
                let bytes = std::fs::read(&p).map_err(io(&p))?;
                add(&fmu_path(kind), &bytes)?;
            }
            z.finish().map_err(zerr)?;
            std::fs::rename(&tmp, path).map_err(io(path))
        })();
        let _ = std::fs::remove_dir_all(&fmu_tmp);
        if result.is_err() {
            let _ = std::fs::remove_file(&tmp);
        }
        result
    }
}

/// File name of the `.ssp` of a standard: `CarryPayload.ssp` (FMI 2), `CarryPayload_fmi3.ssp` (FMI 3).
pub fn ssp_file_name(version: FmiVersion) -> String {
    match version {
        FmiVersion::Fmi2 => format!("{SYSTEM_NAME}.ssp"),
        FmiVersion::Fmi3 => format!("{SYSTEM_NAME}_fmi3.ssp"),
    }
}
