//! The studies layer: each study of the papers (Kim & Kim's gait experiments; the arm studies of Lim, "Two Arms
//! Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis, Korea Maritime University, 2007) and each
//! system run is a function returning a serialisable result with its files; the CLI parses, calls a study and
//! publishes its files; the report is written from the results.
//!
//! - [`gait`]: the walking experiments of Kim & Kim, Table 4 (or a gait configuration file);
//! - [`load_torque`]: Lim ch. 4, the motor load torque of the ball-screw joints against Table 4.1's rating
//!   (eqs. (4.1)–(4.5), Figs. 4.4–4.6);
//! - [`servo`]: Lim Table 5.5, the encoder resolution and servo gains identified, the forward sag model, and
//!   Table 5.4 − 5.5 − 5.3;
//! - [`deflection`]: Lim ch. 5, the gripper deflection of the arm's finite-element model against Tables 5.3 and
//!   5.4 (Fig. 5.3);
//! - [`payload`]: Lim ch. 5, Tables 5.3–5.5 as a co-simulation through the packaged KubirArm FMU;
//! - [`system`]: BipedGait with two KubirArm arms carrying a payload, as SSP, in an existing master;
//! - [`replan`]: the trunk re-planned against the arms, by whole system runs in this process;
//! - [`report`]: `report.md` from the results the other studies wrote;
//! - [`view`]: the walk as the browser page `walk.html` shows it (robots, trajectories, ZMP, support polygon).

pub mod deflection;
pub mod error;
pub mod gait;
pub mod load_torque;
pub mod payload;
pub mod replan;
pub mod report;
pub mod servo;
pub mod system;
pub mod view;

pub use error::StudyError;

/// A study's files: name in the output directory (may contain `/`), contents.
pub type Files = Vec<(String, Vec<u8>)>;

/// Column names from string literals.
pub(crate) fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}
