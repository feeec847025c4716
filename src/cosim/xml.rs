//! modelDescription.xml of FMI 2.0 and FMI 3.0 Co-Simulation, generated from a [`ModelInfo`] with quick-xml +
//! serde. The GUID (FMI 2) / instantiationToken (FMI 3) is a SHA-256 hash of the description written with an
//! empty token, so any change of a declaration changes the token and an FMU binary refuses a stale XML. The
//! generationDateAndTime is left out of that hash: it comes from `SOURCE_DATE_EPOCH` when packaging (see
//! [`generation_date`]), and the binary, which computes the token at instantiation, cannot know it.
use super::error::CosimError;
use super::vars::{Causality, Initial, ModelInfo, VarType, Variable};
use super::FmiVersion;
use serde::Serialize;
use sha2::{Digest, Sha256};

/// Name and version of the generating tool, as written into every description.
pub const GENERATION_TOOL: &str = concat!("biped-cosim ", env!("CARGO_PKG_VERSION"));
/// The `author` of every description.
pub const AUTHOR: &str = "biped-cosim contributors";
/// The `copyright` of every description.
pub const COPYRIGHT: &str = "Copyright (c) 2026 biped-cosim contributors";
/// The `license` of every description (SPDX); the texts ship in `documentation/licenses/`.
pub const LICENSE: &str = "MIT OR Apache-2.0";
/// The generationDateAndTime without `SOURCE_DATE_EPOCH`: the release date of this version, fixed so that
/// packaging twice gives the same files (and the checked-in `modelDescription/` files carry it).
pub const RELEASE_DATE: &str = "2026-12-21T00:00:00Z";

/// generationDateAndTime: `SOURCE_DATE_EPOCH` (seconds since 1970, UTC) when it is set to an integer, else
/// [`RELEASE_DATE`].
pub fn generation_date() -> String {
    std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok())
        .map_or_else(|| RELEASE_DATE.to_string(), iso8601_utc)
}

/// `secs` since 1970-01-01T00:00:00Z as `YYYY-MM-DDThh:mm:ssZ` (proleptic Gregorian calendar).
pub fn iso8601_utc(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since the epoch (H. Hinnant's algorithm, eras of 400 years).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

// ---------------------------------------------------------------- common parts

/// SI exponents of a unit, as both FMI's `BaseUnit` and SSP's `ssc:BaseUnit` write them (zeros omitted).
#[derive(Serialize)]
pub(crate) struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    pub(crate) kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    pub(crate) m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    pub(crate) s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    pub(crate) rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct XDisplayUnit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: f64,
}

#[derive(Serialize)]
struct XUnit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base: BaseUnit,
    #[serde(rename = "DisplayUnit", skip_serializing_if = "Vec::is_empty")]
    display: Vec<XDisplayUnit>,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<XUnit>,
}

#[derive(Serialize)]
struct XCategory {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<XCategory>,
}

#[derive(Serialize)]
struct XDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@tolerance")]
    tolerance: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

fn units(info: &ModelInfo) -> UnitDefinitions {
    let used: std::collections::HashSet<&str> =
        info.variables.iter().filter_map(|v| v.unit).collect();
    UnitDefinitions {
        units: info
            .units
            .iter()
            .filter(|u| used.contains(u.name))
            .map(|u| XUnit {
                name: u.name,
                base: BaseUnit {
                    kg: u.kg,
                    m: u.m,
                    s: u.s,
                    rad: u.rad,
                },
                display: u
                    .display
                    .iter()
                    .filter(|d| {
                        info.variables
                            .iter()
                            .any(|v| v.unit == Some(u.name) && v.display_unit == Some(d.name))
                    })
                    .map(|d| XDisplayUnit {
                        name: d.name,
                        factor: d.factor,
                    })
                    .collect(),
            })
            .collect(),
    }
}

fn log_categories(info: &ModelInfo) -> LogCategories {
    LogCategories {
        categories: info
            .log_categories
            .iter()
            .map(|c| XCategory {
                name: c.name,
                description: c.description,
            })
            .collect(),
    }
}

fn default_experiment(info: &ModelInfo) -> XDefaultExperiment {
    let d = &info.default_experiment;
    XDefaultExperiment {
        start_time: d.start_time,
        stop_time: d.stop_time,
        tolerance: d.tolerance,
        step_size: d.step_size,
    }
}

fn bool_start(v: &Variable) -> Option<&'static str> {
    v.start.map(|s| if s != 0.0 { "true" } else { "false" })
}

/// Whether the standard allows/needs a start value for this variable.
fn has_start(v: &Variable) -> bool {
    v.start.is_some()
        && v.causality != Causality::Independent
        && v.initial != Some(Initial::Calculated)
}

fn initial_unknowns(info: &ModelInfo) -> impl Iterator<Item = &Variable> {
    info.variables.iter().filter(|v| {
        (v.causality == Causality::Output
            && matches!(v.initial, Some(Initial::Calculated) | Some(Initial::Approx)))
            || v.causality == Causality::CalculatedParameter
    })
}

fn deps(v: &Variable, index_of: impl Fn(u32) -> u32) -> (Option<String>, Option<String>) {
    match &v.depends_on {
        None => (None, None),
        Some(d) => (
            Some(
                d.iter()
                    .map(|vr| index_of(*vr).to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
            Some(d.iter().map(|_| "dependent").collect::<Vec<_>>().join(" ")),
        ),
    }
}

// ---------------------------------------------------------------- FMI 2.0

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Fmi2Description {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@copyright")]
    copyright: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(
        rename = "@generationDateAndTime",
        skip_serializing_if = "Option::is_none"
    )]
    date: Option<String>,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    n_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: Fmi2CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: XDefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: Fmi2ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: Fmi2ModelStructure,
}

#[derive(Serialize)]
struct Fmi2CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    async_: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct Fmi2ModelVariables {
    #[serde(rename = "ScalarVariable")]
    vars: Vec<Fmi2ScalarVariable>,
}

#[derive(Serialize)]
struct Fmi2ScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "$value")]
    ty: Fmi2Type,
}

#[derive(Serialize)]
enum Fmi2Type {
    Real(XReal),
    Integer(XInteger),
    Boolean(XBoolean),
}

#[derive(Serialize)]
struct XReal {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<f64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<f64>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<f64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<f64>,
}

#[derive(Serialize)]
struct XInteger {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i64>,
}

#[derive(Serialize)]
struct XBoolean {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<&'static str>,
}

#[derive(Serialize)]
struct Fmi2ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Fmi2Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Fmi2Unknowns,
}

#[derive(Serialize)]
struct Fmi2Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Fmi2Unknown>,
}

#[derive(Serialize)]
struct Fmi2Unknown {
    #[serde(rename = "@index")]
    index: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

fn real_attrs(v: &Variable) -> XReal {
    XReal {
        unit: v.unit,
        display_unit: v.display_unit,
        min: v.min,
        max: v.max,
        nominal: v.nominal,
        start: if has_start(v) { v.start } else { None },
    }
}

fn int_attrs(v: &Variable) -> XInteger {
    XInteger {
        min: v.min.map(|x| x as i64),
        max: v.max.map(|x| x as i64),
        start: if has_start(v) {
            v.start.map(|x| x as i64)
        } else {
            None
        },
    }
}

fn fmi2(info: &ModelInfo, guid: String, date: Option<String>) -> Fmi2Description {
    // FMI 2 indices are 1-based positions in ModelVariables; value references are dense from 0 in order.
    let index_of = |vr: u32| vr + 1;
    let vars = info
        .variables
        .iter()
        .map(|v| Fmi2ScalarVariable {
            name: v.name.clone(),
            vr: v.vr,
            description: v.description.clone(),
            causality: v.causality.as_str(),
            variability: v.variability.as_str(),
            initial: v.initial.map(Initial::as_str),
            ty: match v.ty {
                VarType::Real => Fmi2Type::Real(real_attrs(v)),
                VarType::Integer => Fmi2Type::Integer(int_attrs(v)),
                VarType::Boolean => Fmi2Type::Boolean(XBoolean {
                    start: if has_start(v) { bool_start(v) } else { None },
                }),
            },
        })
        .collect();
    let outputs = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let (dependencies, dependencies_kind) = deps(v, index_of);
            Fmi2Unknown {
                index: index_of(v.vr),
                dependencies,
                dependencies_kind,
            }
        })
        .collect();
    let initial = initial_unknowns(info)
        .map(|v| Fmi2Unknown {
            index: index_of(v.vr),
            dependencies: None,
            dependencies_kind: None,
        })
        .collect();
    Fmi2Description {
        fmi_version: "2.0",
        model_name: info.model_name,
        guid,
        description: info.description,
        author: AUTHOR,
        version: info.version,
        copyright: COPYRIGHT,
        license: LICENSE,
        generation_tool: GENERATION_TOOL,
        date,
        naming: "structured",
        n_event_indicators: 0,
        co_simulation: Fmi2CoSimulation {
            model_identifier: info.model_name,
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: false,
            max_output_derivative_order: 0,
            async_: false,
            once_per_process: false,
            no_memory_functions: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: false,
        },
        unit_definitions: units(info),
        log_categories: log_categories(info),
        default_experiment: default_experiment(info),
        model_variables: Fmi2ModelVariables { vars },
        model_structure: Fmi2ModelStructure {
            outputs: Fmi2Unknowns { unknowns: outputs },
            initial_unknowns: Fmi2Unknowns { unknowns: initial },
        },
    }
}

// ---------------------------------------------------------------- FMI 3.0

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Fmi3Description {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    token: String,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@copyright")]
    copyright: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: &'static str,
    #[serde(
        rename = "@generationDateAndTime",
        skip_serializing_if = "Option::is_none"
    )]
    date: Option<String>,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "CoSimulation")]
    co_simulation: Fmi3CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: XDefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: Fmi3ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: Fmi3ModelStructure,
}

#[derive(Serialize)]
struct Fmi3CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    adjoint_derivatives: bool,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: bool,
    #[serde(rename = "@providesIntermediateUpdate")]
    intermediate_update: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    return_early: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
}

#[derive(Serialize)]
struct Fmi3ModelVariables {
    #[serde(rename = "$value")]
    vars: Vec<Fmi3Variable>,
}

#[derive(Serialize)]
enum Fmi3Variable {
    Float64(Fmi3Var),
    Int32(Fmi3Var),
    Boolean(Fmi3Var),
}

/// One FMI 3 variable element (the element name is the enum variant); attributes that do not apply are None.
#[derive(Serialize)]
struct Fmi3Var {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<f64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<f64>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<f64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    /// The length of an array variable (`<Dimension start="N"/>`).
    #[serde(rename = "Dimension", skip_serializing_if = "Option::is_none")]
    dimension: Option<XDimension>,
}

#[derive(Serialize)]
struct XDimension {
    #[serde(rename = "@start")]
    start: usize,
}

#[derive(Serialize)]
struct Fmi3ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<Fmi3Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Fmi3Unknown>,
}

#[derive(Serialize)]
struct Fmi3Unknown {
    #[serde(rename = "@valueReference")]
    vr: u32,
    #[serde(rename = "@dependencies", skip_serializing_if = "Option::is_none")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    dependencies_kind: Option<String>,
}

/// The start value of a variable as FMI 3 writes it (`None`: no start attribute).
fn fmi3_start(v: &Variable) -> Option<String> {
    if !has_start(v) {
        return None;
    }
    match v.ty {
        VarType::Real => v.start.map(|x| x.to_string()),
        VarType::Integer => v.start.map(|x| (x as i64).to_string()),
        VarType::Boolean => bool_start(v).map(str::to_string),
    }
}

/// The FMI 3 variables: the scalars, and each array (its elements, consecutive from its value reference) as one
/// variable with a `Dimension`, the elements' start values as a list and the envelope of their ranges (FMI 3
/// declares one min/max for all elements; the description gives each element's).
fn fmi3_vars(info: &ModelInfo) -> impl Iterator<Item = (&Variable, &[Variable])> {
    info.variables.iter().filter_map(|v| {
        let n = info.fmi3_len(v.vr)?;
        Some((v, &info.variables[v.vr as usize..v.vr as usize + n]))
    })
}

fn fmi3(info: &ModelInfo, token: String, date: Option<String>) -> Fmi3Description {
    let vars = fmi3_vars(info)
        .map(|(v, elements)| {
            let (name, description, dimension) = match &v.array {
                None => (v.name.clone(), v.description.clone(), None),
                Some(a) => (
                    a.name.clone(),
                    a.description.clone(),
                    Some(XDimension { start: a.len }),
                ),
            };
            let starts: Option<Vec<String>> = elements.iter().map(fmi3_start).collect();
            let envelope = |f: fn(&Variable) -> Option<f64>, pick: fn(f64, f64) -> f64| {
                elements
                    .iter()
                    .map(f)
                    .collect::<Option<Vec<f64>>>()
                    .and_then(|x| x.into_iter().reduce(pick))
            };
            let real = v.ty == VarType::Real;
            let ranged = v.ty != VarType::Boolean;
            let var = Fmi3Var {
                name,
                vr: v.vr,
                description,
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                initial: v.initial.map(Initial::as_str),
                unit: if real { v.unit } else { None },
                display_unit: if real { v.display_unit } else { None },
                min: if ranged {
                    envelope(|e| e.min, f64::min)
                } else {
                    None
                },
                max: if ranged {
                    envelope(|e| e.max, f64::max)
                } else {
                    None
                },
                nominal: if real { v.nominal } else { None },
                start: starts.map(|s| s.join(" ")),
                dimension,
            };
            match v.ty {
                VarType::Real => Fmi3Variable::Float64(var),
                VarType::Integer => Fmi3Variable::Int32(var),
                VarType::Boolean => Fmi3Variable::Boolean(var),
            }
        })
        .collect();
    let outputs = fmi3_vars(info)
        .filter(|(v, _)| v.causality == Causality::Output)
        .map(|(v, _)| {
            // The dependencies of every element, on whole variables (an array once).
            let (dependencies, dependencies_kind) = match info.fmi3_dependencies(v.vr) {
                None => (None, None),
                Some(d) => {
                    let mut on: Vec<u32> = d.iter().map(|(_, ind, _)| *ind).collect();
                    on.sort_unstable();
                    on.dedup();
                    (
                        Some(on.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")),
                        Some(on.iter().map(|_| "dependent").collect::<Vec<_>>().join(" ")),
                    )
                }
            };
            Fmi3Unknown {
                vr: v.vr,
                dependencies,
                dependencies_kind,
            }
        })
        .collect();
    let initial = initial_unknowns(info)
        .filter(|v| info.fmi3_len(v.vr).is_some())
        .map(|v| Fmi3Unknown {
            vr: v.vr,
            dependencies: None,
            dependencies_kind: None,
        })
        .collect();
    Fmi3Description {
        fmi_version: "3.0",
        model_name: info.model_name,
        token,
        description: info.description,
        author: AUTHOR,
        version: info.version,
        copyright: COPYRIGHT,
        license: LICENSE,
        generation_tool: GENERATION_TOOL,
        date,
        naming: "structured",
        co_simulation: Fmi3CoSimulation {
            model_identifier: info.model_name,
            variable_step: true,
            once_per_process: false,
            get_set_state: true,
            serialize_state: true,
            directional_derivatives: false,
            adjoint_derivatives: false,
            has_event_mode: false,
            intermediate_update: false,
            return_early: false,
            max_output_derivative_order: 0,
        },
        unit_definitions: units(info),
        log_categories: log_categories(info),
        default_experiment: default_experiment(info),
        model_variables: Fmi3ModelVariables { vars },
        model_structure: Fmi3ModelStructure {
            outputs,
            initial_unknowns: initial,
        },
    }
}

// ---------------------------------------------------------------- output

fn to_xml<T: Serialize>(doc: &T) -> Result<String, CosimError> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    doc.serialize(ser).map_err(CosimError::Xml)?;
    Ok(format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"
    ))
}

fn render(
    info: &ModelInfo,
    version: FmiVersion,
    token: String,
    date: Option<String>,
) -> Result<String, CosimError> {
    match version {
        FmiVersion::Fmi2 => to_xml(&fmi2(info, token, date)),
        FmiVersion::Fmi3 => to_xml(&fmi3(info, token, date)),
    }
}

/// The GUID / instantiationToken: SHA-256 of the description rendered with an empty token and without
/// generationDateAndTime, as `{8-4-4-4-12}`.
pub fn token(info: &ModelInfo, version: FmiVersion) -> Result<String, CosimError> {
    let xml = render(info, version, String::new(), None)?;
    let d = Sha256::digest(xml.as_bytes());
    let h: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    Ok(format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    ))
}

/// The complete modelDescription.xml with its token, generated at [`generation_date`] (what the FMUs ship).
pub fn model_description(info: &ModelInfo, version: FmiVersion) -> Result<String, CosimError> {
    model_description_at(info, version, &generation_date())
}

/// [`model_description`] generated at `date` (ISO 8601); the checked-in `modelDescription/` files use
/// [`RELEASE_DATE`] whatever the environment.
pub fn model_description_at(
    info: &ModelInfo,
    version: FmiVersion,
    date: &str,
) -> Result<String, CosimError> {
    render(info, version, token(info, version)?, Some(date.to_string()))
}
