//! Errors of the co-simulation layer: every message carries the numbers the user needs.
use std::path::PathBuf;

/// Everything that can go wrong behind an FMI call, in packaging, or in a saved state.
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
    /// The robot data file in `resources/` is missing.
    #[error("robot data {path} not found in the FMU resources ({source})")]
    ResourceMissing {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The robot data file cannot be parsed.
    #[error("robot data {path} is invalid: {message}")]
    ResourceInvalid { path: PathBuf, message: String },
    /// The parameters at initialisation do not make a consistent model.
    #[error("invalid parameters: {0}")]
    InvalidParameters(String),
    /// A step could not complete; the model stopped at `last_successful_time`.
    #[error("step from {t} s with h = {h} s could not complete after {last_successful_time} s: {reason}")]
    StepFailed {
        t: f64,
        h: f64,
        last_successful_time: f64,
        reason: String,
    },
    /// A saved state that does not belong to this model or version.
    #[error("saved FMU state rejected: {0}")]
    BadState(String),
    /// Writing or reading files while packaging.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Zip archive failure while packaging.
    #[error("zip {path}: {message}")]
    Zip { path: PathBuf, message: String },
    /// XML serialisation failure.
    #[error("modelDescription.xml serialisation: {0}")]
    Xml(String),
}
