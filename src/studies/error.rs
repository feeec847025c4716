//! The error of the studies layer: what a study run can fail on, with the cause as its source.
use super::payload::PayloadError;
use crate::arm::ArmError;
use crate::cosim::CosimError;
use crate::gait::GaitError;
use crate::io::IoError;
use std::path::PathBuf;

/// Why a study did not produce its result.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// The gait model rejected its input or did not converge.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// The arm model rejected its data.
    #[error(transparent)]
    Arm(#[from] ArmError),
    /// A co-simulation scenario, FMU or SSP could not be built (boxed: the cosim error is large, and every
    /// study returns this type).
    #[error(transparent)]
    Cosim(Box<CosimError>),
    /// Reading or writing a file, or a CSV that is not the expected table.
    #[error(transparent)]
    Io(#[from] IoError),
    /// The finite-element model of the arm's structure failed.
    #[error(transparent)]
    Fea(#[from] fea::FeaError),
    /// The payload co-simulation failed.
    #[error(transparent)]
    Payload(#[from] PayloadError),
    /// Tables 5.3–5.5 do not list the same payloads.
    #[error("Tables 5.3-5.5: load column mismatch at row {row}")]
    LoadColumns { row: usize },
    /// A table of the thesis without the rows 1, 2, …, N kg.
    #[error("{table}: {rows} rows, expected the payloads 1..{expected} kg")]
    TableLoads {
        table: String,
        rows: usize,
        expected: usize,
    },
    /// A result that cannot be written as JSON.
    #[error("JSON of {what}")]
    Json {
        what: String,
        #[source]
        source: serde_json::Error,
    },
    /// A JSON result file that cannot be read back.
    #[error("{path}: not the expected JSON")]
    JsonFile {
        path: PathBuf,
        #[source]
        source: serde_json::Error,
    },
    /// The FMI shared library to package is not where it was looked for.
    #[error(
        "FMI library {path} not found: build it with `cargo build --release --workspace` (the cdylib is built only \
         when the biped-cosim-fmu package is built), or pass --lib PATH"
    )]
    LibraryNotFound { path: PathBuf },
    /// The directory of the running executable is unknown.
    #[error("cannot locate the directory of this executable")]
    NoExecutableDir {
        #[source]
        source: Option<std::io::Error>,
    },
    /// No Python with the co-simulation masters.
    #[error(
        "no Python with the co-simulation masters found (tried {tried}): run ./scripts/setup.sh, or pass --python \
         PATH / set ${env}"
    )]
    NoPython { tried: String, env: &'static str },
    /// A Python interpreter named explicitly that does not exist.
    #[error("{given} {path}: no such file")]
    PythonMissing { given: String, path: PathBuf },
    /// A master that cannot run FMUs of this FMI version.
    #[error(
        "libcosim runs FMI 2 FMUs only (libcosim 0.0.6 crashes on FMI 3 FMUs): use --fmi 2 or --master ecospy"
    )]
    MasterRefusesFmi3,
    /// A master that cannot read the FMI 3 arrays the system summary records.
    #[error(
        "cosim system --fmi 3 needs the FMI 3 arrays {arrays}, which ecospy 0.7.2 cannot read: its getters and \
         CSV writer get an array by its value reference with nValues = 1, and FMI 3 counts nValues in elements \
         (the FMU refuses the call with an error); SSP 1.0 connectors are scalars, so no element can be named \
         either: use --fmi 2"
    )]
    MasterCannotReadFmi3Arrays { arrays: String },
    /// The master's driver could not be started.
    #[error("cannot start {python}")]
    MasterStart {
        python: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The master's run failed (its own messages went to stderr).
    #[error("the {master} run of {ssp} failed ({status}); the driver's messages are above")]
    MasterFailed {
        master: String,
        ssp: String,
        status: String,
    },
    /// The runs with and without the payload do not have the same time grid.
    #[error("the two runs have {with} and {without} samples")]
    SampleCounts { with: usize, without: usize },
    /// A result file of another study that the report needs is missing or incomplete.
    #[error("{path}: {what}")]
    MissingResult { path: PathBuf, what: String },
}

impl StudyError {
    /// The error of writing `what` as JSON.
    pub fn json(what: &str, source: serde_json::Error) -> Self {
        StudyError::Json {
            what: what.to_string(),
            source,
        }
    }
}

impl From<CosimError> for StudyError {
    fn from(e: CosimError) -> Self {
        StudyError::Cosim(Box::new(e))
    }
}
