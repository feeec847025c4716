//! The importer's one error type: every failure of loading or driving an FMU, naming the file, the variable or
//! the call, with the underlying error as its `source` and the FMU's own log where there is one.
use crate::ffi::{LogMessage, Status};
use std::path::PathBuf;

/// What can go wrong while loading or driving an FMU.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HostError {
    /// The `.fmu` file cannot be read.
    #[error("cannot read FMU {path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is not a zip archive, or its directory cannot be read.
    #[error("{path} is not a valid FMU (zip archive): {source}")]
    Zip {
        path: PathBuf,
        #[source]
        source: zip::result::ZipError,
    },
    /// An entry of the archive cannot be decompressed.
    #[error("{path} is not a valid FMU (zip archive): entry {entry:?}: {source}")]
    ZipEntry {
        path: PathBuf,
        entry: String,
        #[source]
        source: std::io::Error,
    },
    /// Creating the temporary directory or writing into it failed.
    #[error("extracting {path}: {source}")]
    Extract {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The archive has no readable `modelDescription.xml` at its root.
    #[error("{path} is not a valid FMU: no readable modelDescription.xml at the archive root ({source})")]
    NoDescription {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A required part of the FMU is missing or malformed.
    #[error("{path} is not a valid FMU: {message}")]
    Invalid { path: PathBuf, message: String },
    /// `modelDescription.xml` cannot be parsed.
    #[error("modelDescription.xml of {path}: {source}")]
    Description {
        path: PathBuf,
        #[source]
        source: quick_xml::DeError,
    },
    /// A `ScalarVariable` without a Real, Integer, Boolean, String or Enumeration element.
    #[error("modelDescription.xml of {path}: variable {name:?} (valueReference {value_reference}) has no type element")]
    UntypedVariable {
        path: PathBuf,
        name: String,
        value_reference: u32,
    },
    /// The FMU is not an FMI 2.0 Co-Simulation FMU.
    #[error("{path}: {message} (this host runs FMI 2.0 Co-Simulation FMUs only)")]
    Unsupported { path: PathBuf, message: String },
    /// The shared library cannot be loaded.
    #[error("FMU binary {path}: {source}")]
    Library {
        path: PathBuf,
        #[source]
        source: libloading::Error,
    },
    /// The shared library lacks a function of the standard.
    #[error("FMU binary {path}: missing FMI 2 function {function}: {source}")]
    MissingFunction {
        path: PathBuf,
        function: &'static str,
        #[source]
        source: libloading::Error,
    },
    /// No variable of that name.
    #[error("model {model} has no variable {name:?}{hint}")]
    UnknownVariable {
        model: String,
        name: String,
        hint: String,
    },
    /// A variable of another type than requested.
    #[error("variable {name:?} of model {model} is of type {actual}, not {requested}")]
    WrongType {
        model: String,
        name: String,
        actual: String,
        requested: &'static str,
    },
    /// An argument the host rejects before calling the FMU.
    #[error("{function}: {message}")]
    Argument {
        function: &'static str,
        message: String,
    },
    /// A string handed to the FMU (instance name, GUID, category, resource path) contains a NUL byte.
    #[error("{function}: {what} contains NUL at byte {}", .source.nul_position())]
    Nul {
        function: &'static str,
        what: String,
        #[source]
        source: std::ffi::NulError,
    },
    /// `fmi2Instantiate` returned NULL.
    #[error("fmi2Instantiate of {model} (instance {instance:?}) failed{}", log_suffix(.log))]
    Instantiate {
        model: String,
        instance: String,
        log: Vec<LogMessage>,
    },
    /// An FMI function returned a status worse than Warning.
    #[error("{function} returned {} (instance {instance:?}){}", .status.name(), log_suffix(.log))]
    Call {
        function: &'static str,
        status: Status,
        instance: String,
        log: Vec<LogMessage>,
    },
}

impl HostError {
    /// The messages the FMU logged up to the failing call (empty for errors before instantiation).
    pub fn log(&self) -> &[LogMessage] {
        match self {
            HostError::Instantiate { log, .. } | HostError::Call { log, .. } => log,
            _ => &[],
        }
    }
}

fn log_suffix(log: &[LogMessage]) -> String {
    if log.is_empty() {
        return String::new();
    }
    let msgs: Vec<String> = log.iter().map(|m| m.to_string()).collect();
    format!(": {}", msgs.join("; "))
}
