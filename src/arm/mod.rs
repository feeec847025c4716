//! Seed 001: the KUBIR-2 arm (Lim 2007) — a 5-DOF arm whose three pitch joints are ball-screw slider-cranks.
//!
//! This first increment holds the slider-crank joints ([`slider_crank`], eqs. (3.8)–(3.27)) and the error type;
//! the arm model, dynamics, load torque and servo follow.

pub mod error;
pub mod slider_crank;

pub use error::{ArmError, ArmResult};
pub use slider_crank::{ForceMapping, JointStroke, ScrewJoint, SliderCrank};
