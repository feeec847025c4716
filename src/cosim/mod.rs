//! The safe co-simulation layer: what an FMU is, independent of the FMI C ABI (which lives in the `fmu/` crate,
//! the only code of the workspace outside safe Rust).
//!
//! Owned here:
//! - [`model`]: the [`model::CosimModel`] trait a model adapter fills (variables declared once, start values,
//!   get/set by value reference, `do_step` with internal sub-steps, state to versioned pointer-free bytes);
//! - [`vars`]: the variable declarations (name, value reference, type, causality, variability, initial, unit,
//!   display unit, min/max/nominal, description, start, direct dependencies) and the units;
//! - [`xml`]: modelDescription.xml of FMI 2.0 and FMI 3.0 generated from those declarations (quick-xml + serde),
//!   with the GUID / instantiationToken as a hash of the description;
//! - [`package`]: the `.fmu` zip files (binaries, resources with the robot TOML, documentation);
//! - [`state`]: the versioned byte format of a saved FMU state;
//! - [`biped_gait`], [`kubir_arm`]: the two model adapters (BipedGait of seed 000, KubirArm of seed 001);
//! - [`host`]: the other side of the ABI, a small FMI 2.0 Co-Simulation *importer* that loads any packaged
//!   `.fmu` from disk (the crate's only `unsafe` code, allowed for that module alone);
//! - [`payload`]: the payload study of seed 001 ch. 5 run through the packaged KubirArm FMU with [`host`].
//!
//! No FMI type appears in the models: the FMI layer maps the standard's calls onto [`model::CosimModel`].

// Index loops mirror the component equations; `!(x > 0.0)` is meant to reject NaN as well.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod biped_gait;
pub mod error;
// Loads and calls foreign FMU binaries: cannot be safe Rust. Every block says why it holds.
#[allow(unsafe_code)]
pub mod host;
pub mod kubir_arm;
pub mod model;
pub mod package;
pub mod payload;
pub mod reference;
pub mod ssp;
pub mod state;
pub mod vars;
pub mod xml;

pub use error::CosimError;
pub use model::{CosimModel, ModelKind, StepOutcome};
pub use vars::{Causality, Initial, ModelInfo, VarType, Variability, Variable};

/// The FMI standard a description, token or package is made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    /// FMI 2.0 Co-Simulation.
    Fmi2,
    /// FMI 3.0 Co-Simulation.
    Fmi3,
}

impl FmiVersion {
    /// Both standards, in packaging order.
    pub const ALL: [FmiVersion; 2] = [FmiVersion::Fmi2, FmiVersion::Fmi3];

    /// Folder name used under `modelDescription/` and the packaging output.
    pub fn dir_name(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "fmi2",
            FmiVersion::Fmi3 => "fmi3",
        }
    }

    /// Platform folder of the Linux x86-64 binary inside the `.fmu`.
    pub fn platform_dir(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "linux64",
            FmiVersion::Fmi3 => "x86_64-linux",
        }
    }
}
