//! Plain data of the arm as read from `data/kubir2.toml` (the file format itself is handled in
//! [`super::io`]). Units in the file: SI except where a field name says otherwise (`_deg`, `_mm`, `_nmm`);
//! [`super::ArmModel::from_params`] converts once, validates, and builds the immutable model.

use super::slider_crank::ForceMapping;
use serde::{Deserialize, Serialize};

/// The whole arm data file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ArmParams {
    /// Gravitational acceleration (m/s²); gravity acts along −z of the base frame.
    pub gravity: f64,
    /// Links 1..5 in DH order (shoulder yaw, shoulder pitch, elbow pitch, wrist pitch, wrist roll).
    pub link: Vec<LinkParams>,
    /// Payload at the gripper centre.
    pub payload: PayloadParams,
    /// Ball-screw slider-crank joints (shoulder, elbow, wrist pitch = DH joints 2, 3, 4).
    pub screw: Vec<ScrewParams>,
    /// Direct drives (harmonic drive: shoulder yaw = joint 1, wrist roll = joint 5).
    pub direct: Vec<DirectDriveParams>,
    /// Encoder and servo-loop data shared by the screw drives.
    pub servo: ServoParams,
    /// Force → torque mapping of the screw joints.
    #[serde(default)]
    pub force_mapping: ForceMapping,
}

/// One link: DH row, mass properties, joint range.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LinkParams {
    /// Name of the joint that moves this link.
    pub name: String,
    /// DH length a (m).
    pub a: f64,
    /// DH twist α (deg).
    pub alpha_deg: f64,
    /// DH offset d (m).
    pub d: f64,
    /// Constant DH angle offset (deg): θ = q + offset.
    #[serde(default)]
    pub theta_offset_deg: f64,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link's DH frame (m).
    pub com: [f64; 3],
    /// Inertia about the centre of mass, link-frame axes: [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (kg·m²).
    pub inertia: [f64; 6],
    /// Joint range [min, max] (deg).
    pub q_range_deg: [f64; 2],
}

/// Payload (point mass) rigidly held by the gripper.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadParams {
    /// Nominal payload mass (kg); the simulator takes the actual mass as an input.
    pub mass: f64,
    /// Gripper centre (the load point) in the link-5 frame (m).
    pub point: [f64; 3],
}

/// One ball-screw slider-crank joint with its drive (Lim (2007) sec. 3.4 and Table 4.1).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ScrewParams {
    /// `shoulder`, `elbow` or `wrist`.
    pub name: String,
    /// DH joint it drives (2, 3 or 4).
    pub dof: usize,
    /// Crank radius e1 (m).
    pub crank: f64,
    /// Coupler length e2 (m).
    pub coupler: f64,
    /// Screw-line offset e3 (m).
    pub offset: f64,
    /// Fixed angle α of q = 90° − α − θ (deg).
    pub alpha_deg: f64,
    /// Ball-screw travel [min, max] (m).
    pub screw_range: [f64; 2],
    /// Ball-screw lead l_b (mm), Table 4.1.
    pub lead_mm: f64,
    /// Ball-screw efficiency η (-), Table 4.1.
    pub efficiency: f64,
    /// Reduction ratio A (motor turns per screw turn), Table 4.1.
    pub reduction: f64,
    /// Motor maximum continuous torque (N·mm), Table 4.1.
    pub rated_torque_nmm: f64,
    /// Servo gain: motor torque per encoder count of position error (N·mm/count); identified from Table 5.5.
    pub servo_gain_nmm_per_count: f64,
    /// Damping ratio of the joint servo about the nominal posture (-), chosen.
    pub servo_damping_ratio: f64,
}

/// Direct-drive joint servo (joint-space PD).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DirectDriveParams {
    /// `shoulder_yaw` or `wrist_roll`.
    pub name: String,
    /// DH joint (1 or 5).
    pub dof: usize,
    /// Joint stiffness (N·m/rad).
    pub stiffness: f64,
    /// Joint damping (N·m·s/rad).
    pub damping: f64,
    /// Rated continuous joint torque (N·m), used for the ratio output.
    pub rated_torque: f64,
}

/// Encoder and integration data.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ServoParams {
    /// Encoder counts per motor revolution (after quadrature); identified from Table 5.5.
    pub encoder_counts_per_rev: f64,
    /// Posture of the load test of Lim (2007) ch. 5 (deg), used by the servo identification.
    pub test_posture_deg: [f64; 5],
    /// Integration method of the servo-driven simulation ([`crate::arm::sim`]).
    pub integrator: IntegratorKind,
    /// Largest internal step (s): the step cap of `ros34pw2`, the fixed sub-step of `rk4`.
    pub max_step: f64,
    /// Local error tolerance per internal step on the joint angles (rad), `ros34pw2` only.
    pub tol_q: f64,
    /// Local error tolerance per internal step on the joint rates (rad/s), `ros34pw2` only.
    pub tol_qd: f64,
    /// `etd2`: joint-angle distance (rad, max norm) from the linearisation point beyond which the servo part is
    /// linearised again.
    pub relinearize_q: f64,
    /// `etd2`: payload change (kg) from the linearisation beyond which the servo part is linearised again.
    pub relinearize_payload: f64,
}

/// Integration method of the servo-driven arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// L-stable Rosenbrock-W method of order 3 with an embedded order-2 error estimate (Rang & Angermann 2005,
    /// ROS34PW2), the servo stiffness and damping treated linearly implicitly, adaptive steps up to `max_step`.
    Ros34pw2,
    /// Classical explicit Runge–Kutta of order 4 at the fixed sub-step `max_step` (the accurate reference at a
    /// tiny step; needs `max_step` ≤ 1e-4 s for the identified servo loops).
    Rk4,
    /// Exponential integrator of order 2 (ETD2RK, Cox & Matthews 2002) at the fixed step
    /// `dt / ceil(dt / max_step)`: the linearised servo part (drive stiffness and damping with the mass matrix
    /// of a reference posture) solved exactly through `exp(hA)`, the remaining terms explicitly.
    Etd2,
}
