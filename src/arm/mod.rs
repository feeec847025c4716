//! Seed 001: the KUBIR-2 arm (Lim 2007) — a 5-DOF arm whose three pitch joints are ball-screw slider-cranks.
//!
//! What this module owns:
//! - [`model`]: the immutable [`ArmModel`] (DH Table 3.1 with chosen lengths, link masses consistent with §4.1,
//!   payload, ball-screw drives of Table 4.1, servo data), forward kinematics and Jacobians;
//! - [`lagrange`]: `D(q)`, `C(q, q̇)`, `Φ(q)` by Euler–Lagrange through the link Jacobians (eqs. (3.6)–(3.7));
//! - [`slider_crank`]: stroke `d(θ)`, `∂d/∂θ`, `∂²d/∂θ²`, the inverse, `q = 90° − α − θ`, force ↔ torque
//!   (eqs. (3.8)–(3.27));
//! - [`screw_space`]: the dynamics in screw coordinates `H(d) d̈ + Q ḋ + h = F` (eq. (3.28), spec IN-A6);
//! - [`load_torque`]: motor load torque of the screw joints, static, dynamic and the thesis's lumped form
//!   (eqs. (4.1)–(4.5), Table 4.1);
//! - [`servo`]: encoder counts → joint error → gripper displacement, the Table 5.5 identification of the encoder
//!   resolution and the servo gains, the payload → sag forward model;
//! - [`sim`]: the servo-driven arm stepped in time ([`sim::ArmSim`]), the model behind the `KubirArm` FMU;
//! - [`io`]: TOML arm data, CSV, URDF, SVG.
//!
//! Units are SI inside; mm, kgf, N·mm and encoder pulses appear only in [`io`] and the CLI.
#![doc = "\n"]

pub mod error;
pub mod io;
pub mod lagrange;
pub mod load_torque;
pub mod model;
pub mod params;
pub mod screw_space;
pub mod servo;
pub mod sim;
pub mod slider_crank;

pub use error::{ArmError, ArmResult};
pub use model::{add_point_mass, ArmModel, LinkInertia, Matrix5, ScrewDrive, Vector5};
pub use slider_crank::{ForceMapping, JointStroke, ScrewJoint, SliderCrank};
