//! The one error type of the co-simulation layer: every message carries the numbers the user needs, and where a
//! lower layer failed (gait, arm, finite elements, TOML, zip, XML, files) its error is the `#[source]`.
use std::path::PathBuf;

/// Everything that can go wrong behind an FMI call, in packaging, in a saved state, or in an SSP scenario.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CosimError {
    /// A value reference the model does not declare.
    #[error("unknown value reference {vr} (the model declares 0..={max})")]
    UnknownValueReference { vr: u32, max: u32 },
    /// A value reference of another type than the accessor.
    #[error("value reference {vr} ({name}) is of type {actual}, not {requested}")]
    WrongType {
        vr: u32,
        name: String,
        actual: &'static str,
        requested: &'static str,
    },
    /// A variable that cannot be set now (causality, variability or phase).
    #[error("variable {name} (vr {vr}) cannot be set {when}: causality {causality}, variability {variability}")]
    NotSettable {
        vr: u32,
        name: String,
        causality: &'static str,
        variability: &'static str,
        when: &'static str,
    },
    /// NaN or infinite value passed for a real variable.
    #[error("variable {name} (vr {vr}) set to non-finite value {value}")]
    NonFinite { vr: u32, name: String, value: f64 },
    /// A value outside the declared min/max.
    #[error("variable {name} (vr {vr}) set to {value}, outside [{min}, {max}]")]
    OutOfRange {
        vr: u32,
        name: String,
        value: f64,
        min: f64,
        max: f64,
    },
    /// A name that the model does not declare.
    #[error("{model} has no variable {name:?}")]
    UnknownVariable { model: &'static str, name: String },
    /// A communication step size that is not > 0 and finite.
    #[error("communication step size h = {h} s must be > 0 and finite")]
    StepSize { h: f64 },
    /// A communication point that is not finite.
    #[error("communication point {t} s is not finite")]
    NonFiniteTime { t: f64 },
    /// A communication point away from the model time.
    #[error("communication point {t} s differs from the FMU time {time} s by {:e} s (tolerance {tolerance:e} s)", .t - .time)]
    TimeMismatch { t: f64, time: f64, tolerance: f64 },
    /// A data file in `resources/` is missing.
    #[error("robot data {path} not found in the FMU resources ({source})")]
    ResourceMissing {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A data file in `resources/` cannot be parsed or makes no consistent model.
    #[error("robot data {path} is invalid: {source}")]
    ResourceInvalid {
        path: PathBuf,
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The compliance file holds a value that is not finite.
    #[error("robot data {path} is invalid: non-finite compliance {value} m/N at row {row}, column {column}")]
    NonFiniteCompliance {
        path: PathBuf,
        row: usize,
        column: usize,
        value: f64,
    },
    /// The gait model rejected the parameters or inputs (plan, trunk solve, evaluation).
    #[error("invalid parameters: {source}")]
    Gait {
        #[from]
        source: crate::gait::GaitError,
    },
    /// The arm model rejected the parameters, inputs or state.
    #[error("invalid parameters: {source}")]
    Arm {
        #[from]
        source: crate::arm::ArmError,
    },
    /// The arm data of the repository (what the SSP scenario's arm load is computed from) is invalid.
    #[error("invalid parameters: arm data: {source}")]
    ArmData {
        #[source]
        source: crate::arm::ArmError,
    },
    /// The structural model of the arm could not be read or solved for its compliance.
    #[error("invalid parameters: fea compliance of data/kubir2_structure.toml: {source}")]
    Compliance {
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A parameter value outside what the model or the scenario accepts.
    #[error("invalid parameters: {name} = {value}: {limit}")]
    InvalidValue {
        name: String,
        value: f64,
        limit: String,
    },
    /// An output was asked for before initialisation solved the model.
    #[error("invalid parameters: the walk is not solved before initialisation")]
    NotInitialized,
    /// A shoulder wrench input that is not finite.
    #[error("invalid parameters: shoulder wrench input of the {side} arm is not finite: force {force:?} N, moment {moment:?} N·m")]
    NonFiniteWrench {
        side: &'static str,
        force: [f64; 3],
        moment: [f64; 3],
    },
    /// An SSP scenario names a component the system does not have.
    #[error(
        "invalid parameters: unknown component {component:?}{context}: the system has {known}"
    )]
    UnknownComponent {
        component: String,
        /// Where it was named (` in left.q0[1]`), or empty.
        context: String,
        known: String,
    },
    /// A gait configuration file's walk that the BipedGait FMU cannot walk as given.
    #[error("invalid parameters: the walk {walk:?} cannot be run as an SSP: {what}")]
    WalkNotExpressible { walk: String, what: String },
    /// An SSP scenario gives a value to a variable of a component's model that it does not declare.
    #[error("invalid parameters: {component}.{name}: {model} declares no variable {name:?}")]
    UndeclaredParameter {
        component: String,
        model: &'static str,
        name: String,
    },
    /// An SSP scenario gives a value to an output or another variable that takes none.
    #[error("invalid parameters: {component}.{name} is an {causality} of {model}: only parameters and inputs take values")]
    NotAParameter {
        component: String,
        model: &'static str,
        name: String,
        causality: &'static str,
    },
    /// A connection of the system whose end is not a variable of that causality.
    #[error(
        "invalid parameters: connection {start} -> {end}: {model} declares no {causality} {name:?}"
    )]
    BadConnection {
        start: String,
        end: String,
        model: &'static str,
        causality: &'static str,
        name: String,
    },
    /// A step could not complete; the model stopped at `last_successful_time`.
    #[error("step from {t} s with h = {h} s could not complete after {last_successful_time} s: {reason}")]
    StepFailed {
        t: f64,
        h: f64,
        last_successful_time: f64,
        #[source]
        reason: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A saved state that does not belong to this model or version.
    #[error("saved FMU state rejected: {0}")]
    BadState(String),
    /// A saved state whose content the model rejects.
    #[error("saved FMU state rejected: {source}")]
    StateRejected {
        #[source]
        source: crate::arm::ArmError,
    },
    /// Writing or reading files while packaging.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Zip archive failure while packaging.
    #[error("zip {path}: {source}")]
    Zip {
        path: PathBuf,
        source: zip::result::ZipError,
    },
    /// XML serialisation failure.
    #[error("modelDescription.xml serialisation: {0}")]
    Xml(#[source] quick_xml::SeError),
}
