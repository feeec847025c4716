//! biped-cosim: the models of Kim & Kim (biped gait, ZMP trunk motion, joint torques) and Lim (2007) (KUBIR-2
//! arm, ball-screw slider-crank joints, load torque, servo error), cited in full in [`papers`], in SI units,
//! with no FMI types and no `unsafe`
//! (the FMI 2 importer that loads FMU binaries is its own crate, `importer/`).
//!
//! Module map (see `../shared/design.md`):
//! - [`kinematics`]: DH links and chains, forward kinematics, Jacobians;
//! - [`dynamics`]: recursive Newton–Euler, mass matrix, gravity, forward dynamics;
//! - [`gait`]: the biped gait of Kim & Kim;
//! - [`arm`]: the KUBIR-2 arm of Lim (2007);
//! - [`io`]: TOML configs, CSV, URDF, figures (SVG and PNG), atomic output;
//! - [`studies`]: each study and system run as a function returning a serialisable result, and the report.
#![forbid(unsafe_code)]

pub mod arm;
pub mod cosim;
pub mod dynamics;
pub mod gait;
pub mod io;
pub mod kinematics;
pub mod papers;
pub mod studies;
