//! The FMI layer of biped-cosim: FMI 2.0 and FMI 3.0 Co-Simulation C ABI exports written once over the safe
//! model trait [`biped_cosim::cosim::CosimModel`]. With `importer/`, this crate holds the only `unsafe` code.
//!
//! One shared library serves every model and both standards: instantiate chooses the model by the GUID
//! (FMI 2) / instantiationToken (FMI 3), a hash of the model description, so packaging copies the same
//! `libbiped_cosim_fmu.so` into every `.fmu` as `binaries/<platform>/<modelIdentifier>.so`.
//!
//! Rules kept by every exported function:
//! - the state machine of the standard is checked first (a bitmask of allowed states per function); misuse logs
//!   "Illegal call sequence", returns Error and moves the instance to Terminated (as does every other Error);
//! - the body runs inside `catch_unwind`: a panic becomes Fatal with a log message, never an abort of the host;
//! - no global state: everything lives in the instance behind the host's pointer;
//! - each `unsafe` block states why it is sound in a `// SAFETY:` comment. The safety contract of the exported
//!   `unsafe extern "C"` functions is the FMI standard's contract for the importer (valid pointers and lengths,
//!   no concurrent calls on one instance).
#![allow(clippy::missing_safety_doc)]
#![deny(unsafe_op_in_unsafe_fn)]
// The model error travels only on the cold path (a refused call), boxed into a message for the host there.
#![allow(clippy::result_large_err)]

pub mod core;
pub mod fmi2;
pub mod fmi3;
