//! A small FMI 2.0 Co-Simulation importer (host) for any FMI 2 CS FMU on Linux x86-64: unzip the `.fmu` into a
//! temporary directory, read `modelDescription.xml`, load `binaries/linux64/<modelIdentifier>.so`, and drive
//! instances through the standard's C functions.
//!
//! Modules:
//! - [`description`]: what the importer reads of `modelDescription.xml` (quick-xml + serde);
//! - `ffi` (private): the FMI 2 C types, the function table resolved from the binary, the logger callback and
//!   its C shim `host_logger.c` (compiled by `build.rs` with `cc`: the FMI 2 logger is C-variadic, which stable
//!   Rust cannot define), and the safe mirrors [`Status`] and [`LogMessage`];
//! - [`instance`]: the safe API, [`Fmu`] (unzip, description, binary) and [`Instance`];
//! - [`error`]: [`HostError`], the crate's one error type.
//!
//! **Unsafe code.** Loading a foreign library and calling it cannot be checked by the compiler, so this crate
//! and the FMI export layer `fmu/` are the workspace's only homes of `unsafe` (the model crate says
//! `#![forbid(unsafe_code)]`). Here it sits in `ffi` and `instance` only, and every `unsafe` block carries a
//! `// SAFETY:` line saying why it holds (`clippy::undocumented_unsafe_blocks` is denied below). The crate
//! depends on nothing of the workspace: the model crate depends on it, not the other way round.
//!
//! The Rust `fmi` crate would do the same job, but it generates its bindings with bindgen and needs libclang at
//! build time, so the workspace keeps it a dev-dependency (an independent host in the model crate's
//! `tests/fmu_fmi_crate.rs`); the CLI needs a host that builds everywhere the workspace builds.
//!
//! ```no_run
//! use fmi_importer::Fmu;
//! let fmu = Fmu::load("KubirArm.fmu".as_ref()).unwrap();
//! let payload = fmu.real_vr("payload.mass").unwrap();
//! let z = fmu.real_vr("gripper.total.z").unwrap();
//! let mut arm = fmu.instantiate("arm", false).unwrap();
//! arm.set_real(&[payload], &[5.0]).unwrap();
//! arm.setup_experiment(None, 0.0, None).unwrap();
//! arm.enter_initialization_mode().unwrap();
//! arm.exit_initialization_mode().unwrap();
//! for k in 0..1000 {
//!     arm.do_step(k as f64 * 1e-3, 1e-3).unwrap();
//! }
//! println!("gripper z = {} m", arm.get_real(&[z]).unwrap()[0]);
//! arm.terminate().unwrap();
//! ```
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]

pub mod description;
pub mod error;
mod ffi;
pub mod instance;

pub use description::{ModelDescription, ScalarVariable};
pub use error::HostError;
pub use ffi::{LogMessage, Status};
pub use instance::{Fmu, Instance, PLATFORM};
