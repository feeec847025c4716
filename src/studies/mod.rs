//! The studies layer: each study of the papers (Kim & Kim's gait experiments; Lim 2007's arm studies) and each
//! system run is a function returning a serialisable result; the CLI parses, calls a study and publishes its
//! files; the report is written from the results.
//!
//! - [`gait`]: the walking experiments of Kim & Kim, Table 4 (or a gait configuration file);
//! - [`system`]: BipedGait with two KubirArm arms carrying a payload, as SSP, in an existing master;
//! - [`report`]: `report.md` from the results the other studies wrote.

pub mod error;
pub mod gait;
pub mod report;
pub mod system;

pub use error::StudyError;
