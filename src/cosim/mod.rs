//! The safe co-simulation layer: what an FMU is, independent of the FMI C ABI (which lives in the `fmu/` crate,
//! the only code of the workspace outside safe Rust).
//!
//! Owned here:
//! - [`model`]: the [`model::Model`] trait a model type implements (identifier, description, resources,
//!   constructor, variables as typed handles declared once) and the [`model::CosimModel`] calls an instance
//!   answers (start values, get/set by value reference, `do_step` with internal sub-steps, state to versioned
//!   pointer-free bytes), with the [`model::Session`] around an instance;
//! - [`registry`]: the models that exist ([`ModelKind`]): the shipped ones and the examples;
//! - [`vars`]: the variable declarations (name, value reference, type, causality, variability, initial, unit,
//!   display unit, min/max/nominal, description, start, direct dependencies), the typed handles and
//!   [`declare_variables!`](crate::declare_variables), and the units;
//! - [`xml`]: modelDescription.xml of FMI 2.0 and FMI 3.0 generated from those declarations (quick-xml + serde),
//!   with the GUID / instantiationToken as a hash of the description;
//! - [`package`]: the `.fmu` zip files (binaries, resources with the robot TOML, documentation);
//! - [`ssp`]: the walking system as an SSP 1.0 file, its connectors and connections named by the handles;
//! - [`reference`]: the library's own run of a case, what host tests compare an FMU against;
//! - [`system`]: the walking system of an SSP run in this process by a fixed-step Jacobi master, as Ecos runs it;
//! - [`state`]: the versioned byte format of a saved FMU state;
//! - the models: [`biped_gait`] (Kim & Kim), [`kubir_arm`] (Lim 2007), and the example [`oscillator`].
//!
//! The payload study through the packaged KubirArm FMU is a study: `crate::studies::payload`.
//!
//! No FMI type appears in the models: the FMI layer maps the standard's calls onto [`model::CosimModel`].

// Index loops mirror the component equations; `!(x > 0.0)` is meant to reject NaN as well.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod biped_gait;
pub mod error;
pub mod kubir_arm;
pub mod model;
pub mod oscillator;
pub mod package;
pub mod reference;
pub mod registry;
pub mod ssp;
pub mod state;
pub mod system;
pub mod vars;
pub mod xml;

pub use error::CosimError;
pub use model::{CosimModel, Model, StepOutcome};
pub use registry::ModelKind;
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
