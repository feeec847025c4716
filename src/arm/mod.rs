//! The KUBIR-2 arm of G.-W. Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis,
//! Korea Maritime University, 2007 — a 5-DOF arm whose three pitch joints are ball-screw slider-cranks.
//!
//! What this module owns:
//! - [`model`]: the immutable [`ArmModel`] (DH Table 3.1 with chosen lengths, link masses consistent with sec. 4.1,
//!   payload, ball-screw drives of Table 4.1, servo data), forward kinematics and Jacobians;
//! - [`lagrange`]: `D(q)`, `C(q, q̇)`, `Φ(q)` by Euler–Lagrange through the link Jacobians (eqs. (3.6)–(3.7));
//! - [`slider_crank`]: stroke `d(θ)`, `∂d/∂θ`, `∂²d/∂θ²`, the inverse, `q = 90° − α − θ`, force ↔ torque
//!   (eqs. (3.8)–(3.27));
//! - [`screw_space`]: the dynamics in screw coordinates `H(d) d̈ + Q ḋ + h = F` (eq. (3.28));
//! - [`load_torque`]: motor load torque of the screw joints, static, dynamic and the thesis's lumped form
//!   (eqs. (4.1)–(4.5), Table 4.1);
//! - [`servo`]: encoder counts → joint error → gripper displacement, the Table 5.5 identification of the encoder
//!   resolution and the servo gains, the payload → sag forward model;
//! - [`sim`]: the servo-driven arm stepped in time ([`sim::ArmSim`]), the model behind the `KubirArm` FMU;
//! - [`structure`]: the arm's structure as a finite-element model of the `fea` crate (ch. 5), and the gripper
//!   compliance the FMU ships;
//! - [`io`]: TOML arm data, the tables of Lim (2007) in `data/`, CSV, URDF, SVG.
//!
//! Public API for a host (the `KubirArm` co-simulation unit):
//!
//! ```text
//! let model = arm::io::load_model(path)?;            // or arm::io::builtin_model(); ArmModel::from_params(&p)
//! let mut sim = arm::sim::ArmSim::new(model, q0)?;    // at rest at q0 (rad)
//! let out = sim.step(dt, &ArmInputs { q_set, base: BaseMotion { a, w, dw, .. }, payload })?;
//! // out.q, out.qd, out.stroke, out.screw_force, out.motor_torque, out.torque_ratio, out.servo_error_counts,
//! // out.gripper (rigid, base frame), out.shoulder_wrench (arm on trunk, about the frame-0 origin)
//! sim.state(); sim.set_state(t, q, qd)?;               // for FMU get/set state
//! ```
//!
//! Lower level: [`ArmModel::dynamics`] (the core's `ChainDynamics` with a payload), [`ArmModel::rnea`],
//! [`ArmModel::forward_dynamics`], [`ArmModel::strokes`], [`lagrange::lagrange_terms`],
//! [`screw_space::screw_space_terms`], [`load_torque::trajectory_loads`], [`servo::fit_encoder_resolution`],
//! [`servo::fit_servo_gain`], [`servo::payload_sag`]. Data problems return [`ArmError`]; contract violations
//! (negative step size) panic.
//!
//! Units are SI inside; mm, kgf, N·mm and encoder pulses appear only in [`io`] and the CLI.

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
pub mod structure;

pub use error::{ArmError, ArmResult};
pub use model::{add_point_mass, ArmModel, LinkInertia, Matrix5, ScrewDrive, Vector5};
pub use slider_crank::{ForceMapping, JointStroke, ScrewJoint, SliderCrank};
