//! The immutable KUBIR-2 arm model: DH chain (Table 3.1 with chosen lengths), link mass properties, payload,
//! ball-screw drives and servo data; forward kinematics, Jacobians of every centre of mass and of the gripper.

use super::error::{finite, ArmError, ArmResult};
use super::params::{ArmParams, IntegratorKind};
use super::slider_crank::{ForceMapping, JointStroke, ScrewJoint, SliderCrank};
use crate::dynamics::{BaseMotion, Body, ChainDynamics, Wrench};
use crate::kinematics::{Chain, DhParam, Pose};
use nalgebra::{Matrix3, Point3, SMatrix, SVector, Vector3};

/// Joint vector of the 5-DOF arm (rad, rad/s, ...), DH order q1..q5.
pub type Vector5 = SVector<f64, 5>;
/// 5 × 5 matrix in joint space.
pub type Matrix5 = SMatrix<f64, 5, 5>;
/// 3 × 5 linear- or angular-velocity Jacobian (world frame).
pub type Jacobian3 = SMatrix<f64, 3, 5>;

/// Number of joints.
pub const N: usize = 5;
/// Indices (0-based) of the screw-driven joints q2, q3, q4.
pub const SCREW_DOFS: [usize; 3] = [1, 2, 3];

/// Mass properties of one rigid link, in its DH frame (the core's [`Body`]).
pub type LinkInertia = Body;

/// `body` with a point mass `m` (kg) rigidly added at `p` (link frame, m): combined centre of mass and
/// parallel-axis inertia.
pub fn add_point_mass(body: &Body, m: f64, p: &Vector3<f64>) -> Body {
    if m == 0.0 {
        return *body;
    }
    let mt = body.mass + m;
    let c = (body.com * body.mass + p * m) / mt;
    let shift =
        |mass: f64, r: Vector3<f64>| mass * (Matrix3::identity() * r.dot(&r) - r * r.transpose());
    let inertia = body.inertia + shift(body.mass, body.com - c) + shift(m, p - c);
    Body {
        mass: mt,
        com: c,
        inertia,
    }
}

/// A ball-screw drive: slider-crank joint, screw, reduction, motor and its servo loop (Table 4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewDrive {
    /// Linkage, screw travel and joint range.
    pub joint: ScrewJoint,
    /// Screw lead (m per screw revolution).
    pub lead: f64,
    /// Screw efficiency η (-).
    pub efficiency: f64,
    /// Reduction ratio A (motor revolutions per screw revolution).
    pub reduction: f64,
    /// Motor maximum continuous torque (N·m).
    pub rated_torque: f64,
    /// Servo gain: motor torque per encoder count of error (N·m/count).
    pub servo_gain: f64,
    /// Damping ratio of the servo loop (-).
    pub damping_ratio: f64,
}

impl ScrewDrive {
    /// Motor angle per unit stroke (rad/m): `2π A / l_b`.
    #[inline]
    pub fn motor_rad_per_m(&self) -> f64 {
        std::f64::consts::TAU * self.reduction / self.lead
    }

    /// Motor torque (N·m) that holds axial screw load `f` (N): eq. (4.5), `τ = F l_b / (2π η A)`.
    #[inline]
    pub fn motor_torque_of_force(&self, f: f64) -> f64 {
        f * self.lead / (std::f64::consts::TAU * self.efficiency * self.reduction)
    }

    /// Axial screw force (N) produced by motor torque `tau_m` (N·m): inverse of eq. (4.5).
    #[inline]
    pub fn force_of_motor_torque(&self, tau_m: f64) -> f64 {
        tau_m * std::f64::consts::TAU * self.efficiency * self.reduction / self.lead
    }
}

/// A direct (harmonic-drive) joint servo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectDrive {
    /// 0-based joint index (0 = q1 or 4 = q5).
    pub index: usize,
    /// Joint stiffness (N·m/rad).
    pub stiffness: f64,
    /// Joint damping (N·m·s/rad).
    pub damping: f64,
    /// Rated continuous joint torque (N·m).
    pub rated_torque: f64,
}

/// The KUBIR-2 arm. Immutable after construction; every evaluation is allocation-free.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmModel {
    /// DH chain; `chain.base` is frame 0 in the world frame (identity: world = shoulder-yaw frame).
    pub chain: Chain<N>,
    /// Links 1..5 without payload.
    pub links: [LinkInertia; N],
    /// Gravitational acceleration (m/s²), along −z of the world frame.
    pub gravity: f64,
    /// Joint ranges [min, max] (rad).
    pub q_range: [[f64; 2]; N],
    /// Gripper centre (load point) in the link-5 frame (m).
    pub gripper_point: Vector3<f64>,
    /// Nominal payload (kg).
    pub nominal_payload: f64,
    /// Screw drives of q2, q3, q4 (shoulder, elbow, wrist).
    pub screws: [ScrewDrive; 3],
    /// Direct drives of q1 and q5.
    pub direct: [DirectDrive; 2],
    /// Force ↔ torque mapping of the screw joints.
    pub force_mapping: ForceMapping,
    /// Encoder counts per motor revolution.
    pub encoder_counts_per_rev: f64,
    /// Posture of the ch. 5 load test (rad).
    pub test_posture: Vector5,
    /// Integration of the servo simulation ([`crate::arm::sim`]).
    pub integration: Integration,
}

/// Integration of the servo-driven arm: method, step cap and local error tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integration {
    /// Method.
    pub method: IntegratorKind,
    /// Largest internal step (s): step cap of [`IntegratorKind::Ros34pw2`], fixed sub-step of
    /// [`IntegratorKind::Rk4`].
    pub max_step: f64,
    /// Local error tolerance per internal step on the joint angles (rad).
    pub tol_q: f64,
    /// Local error tolerance per internal step on the joint rates (rad/s).
    pub tol_qd: f64,
    /// Joint-angle distance (rad) from the linearisation point that triggers a new linearisation
    /// ([`IntegratorKind::Etd2`]).
    pub relinearize_q: f64,
    /// Payload change (kg) from the linearisation that triggers a new one ([`IntegratorKind::Etd2`]).
    pub relinearize_payload: f64,
}

fn positive(name: &str, v: f64) -> ArmResult<f64> {
    finite(name, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(ArmError::InvalidParameter {
            name: name.to_string(),
            value: v,
            reason: "must be > 0",
        })
    }
}

fn non_negative(name: &str, v: f64) -> ArmResult<f64> {
    finite(name, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(ArmError::InvalidParameter {
            name: name.to_string(),
            value: v,
            reason: "must be >= 0",
        })
    }
}

const SCREW_NAMES: [&str; 3] = ["shoulder", "elbow", "wrist"];

impl ArmModel {
    /// Builds and validates the model: counts, finite and positive values, assembly and screw travel over every
    /// screw joint's range (no dead centre).
    pub fn from_params(p: &ArmParams) -> ArmResult<Self> {
        if p.link.len() != N {
            return Err(ArmError::InvalidParameter {
                name: "link (count)".into(),
                value: p.link.len() as f64,
                reason: "expected 5 links",
            });
        }
        if p.screw.len() != 3 {
            return Err(ArmError::InvalidParameter {
                name: "screw (count)".into(),
                value: p.screw.len() as f64,
                reason: "expected 3 screw joints (shoulder, elbow, wrist)",
            });
        }
        if p.direct.len() != 2 {
            return Err(ArmError::InvalidParameter {
                name: "direct (count)".into(),
                value: p.direct.len() as f64,
                reason: "expected 2 direct drives (joints 1 and 5)",
            });
        }
        let gravity = positive("gravity", p.gravity)?;
        let mut joints = [DhParam::new(0.0, 0.0, 0.0); N];
        let mut links = [LinkInertia {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }; N];
        let mut q_range = [[0.0; 2]; N];
        for (i, l) in p.link.iter().enumerate() {
            for (k, v) in [l.a, l.alpha_deg, l.d, l.theta_offset_deg]
                .iter()
                .enumerate()
            {
                finite(&format!("link[{i}].dh[{k}]"), *v)?;
            }
            joints[i] = DhParam {
                a: l.a,
                alpha: l.alpha_deg.to_radians(),
                d: l.d,
                theta_offset: l.theta_offset_deg.to_radians(),
            };
            let mass = positive(&format!("link[{i}].mass"), l.mass)?;
            for (k, v) in l.com.iter().chain(l.inertia.iter()).enumerate() {
                finite(&format!("link[{i}].com/inertia[{k}]"), *v)?;
            }
            let [ixx, iyy, izz, ixy, ixz, iyz] = l.inertia;
            let inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
            let eig = inertia.symmetric_eigenvalues();
            if eig.min() <= 0.0 {
                return Err(ArmError::InvalidParameter {
                    name: format!("link[{i}].inertia"),
                    value: eig.min(),
                    reason: "inertia tensor must be positive definite",
                });
            }
            links[i] = LinkInertia {
                mass,
                com: Vector3::from(l.com),
                inertia,
            };
            let [lo, hi] = l.q_range_deg;
            finite(&format!("link[{i}].q_range_deg"), lo)?;
            finite(&format!("link[{i}].q_range_deg"), hi)?;
            if lo >= hi {
                return Err(ArmError::InvalidParameter {
                    name: format!("link[{i}].q_range_deg"),
                    value: lo,
                    reason: "min must be below max",
                });
            }
            q_range[i] = [lo.to_radians(), hi.to_radians()];
        }
        let mut screws = Vec::with_capacity(3);
        for (k, s) in p.screw.iter().enumerate() {
            let dof = SCREW_DOFS[k] + 1;
            if s.dof != dof || s.name != SCREW_NAMES[k] {
                return Err(ArmError::InvalidParameter {
                    name: format!("screw[{k}].dof"),
                    value: s.dof as f64,
                    reason: "screws must be shoulder (2), elbow (3), wrist (4), in that order",
                });
            }
            let crank = SliderCrank {
                crank: positive(&format!("screw[{k}].crank"), s.crank)?,
                coupler: positive(&format!("screw[{k}].coupler"), s.coupler)?,
                offset: finite(&format!("screw[{k}].offset"), s.offset)?,
            };
            let joint = ScrewJoint {
                name: SCREW_NAMES[k],
                dof,
                crank,
                alpha: finite(&format!("screw[{k}].alpha_deg"), s.alpha_deg)?.to_radians(),
                screw_range: [
                    finite(&format!("screw[{k}].screw_range"), s.screw_range[0])?,
                    finite(&format!("screw[{k}].screw_range"), s.screw_range[1])?,
                ],
                q_range: q_range[dof - 1],
            };
            joint.validate_range()?;
            screws.push(ScrewDrive {
                joint,
                lead: positive(&format!("screw[{k}].lead_mm"), s.lead_mm)? * 1e-3,
                efficiency: positive(&format!("screw[{k}].efficiency"), s.efficiency)?,
                reduction: positive(&format!("screw[{k}].reduction"), s.reduction)?,
                rated_torque: positive(
                    &format!("screw[{k}].rated_torque_nmm"),
                    s.rated_torque_nmm,
                )? * 1e-3,
                // a position loop needs a gain (the exponential integrator divides by the loop stiffness)
                servo_gain: positive(
                    &format!("screw[{k}].servo_gain_nmm_per_count"),
                    s.servo_gain_nmm_per_count,
                )? * 1e-3,
                damping_ratio: non_negative(
                    &format!("screw[{k}].servo_damping_ratio"),
                    s.servo_damping_ratio,
                )?,
            });
        }
        let mut direct = Vec::with_capacity(2);
        for (k, d) in p.direct.iter().enumerate() {
            let want = [1usize, 5][k];
            if d.dof != want {
                return Err(ArmError::InvalidParameter {
                    name: format!("direct[{k}].dof"),
                    value: d.dof as f64,
                    reason: "direct drives must be joint 1 then joint 5",
                });
            }
            direct.push(DirectDrive {
                index: want - 1,
                stiffness: positive(&format!("direct[{k}].stiffness"), d.stiffness)?,
                damping: non_negative(&format!("direct[{k}].damping"), d.damping)?,
                rated_torque: positive(&format!("direct[{k}].rated_torque"), d.rated_torque)?,
            });
        }
        for (k, v) in p.payload.point.iter().enumerate() {
            finite(&format!("payload.point[{k}]"), *v)?;
        }
        let mut test_posture = Vector5::zeros();
        for (k, v) in p.servo.test_posture_deg.iter().enumerate() {
            test_posture[k] = finite(&format!("servo.test_posture_deg[{k}]"), *v)?.to_radians();
        }
        Ok(ArmModel {
            chain: Chain::new(joints),
            links,
            gravity,
            q_range,
            gripper_point: Vector3::from(p.payload.point),
            nominal_payload: non_negative("payload.mass", p.payload.mass)?,
            screws: [screws[0], screws[1], screws[2]],
            direct: [direct[0], direct[1]],
            force_mapping: p.force_mapping,
            encoder_counts_per_rev: positive(
                "servo.encoder_counts_per_rev",
                p.servo.encoder_counts_per_rev,
            )?,
            test_posture,
            integration: Integration {
                method: p.servo.integrator,
                max_step: positive("servo.max_step", p.servo.max_step)?,
                tol_q: positive("servo.tol_q", p.servo.tol_q)?,
                tol_qd: positive("servo.tol_qd", p.servo.tol_qd)?,
                relinearize_q: positive("servo.relinearize_q", p.servo.relinearize_q)?,
                relinearize_payload: non_negative(
                    "servo.relinearize_payload",
                    p.servo.relinearize_payload,
                )?,
            },
        })
    }

    /// Gravity vector in the world frame (m/s²).
    #[inline]
    pub fn gravity_vector(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, -self.gravity)
    }

    /// Links with `payload` (kg) merged into link 5 at the gripper centre.
    pub fn links_with_payload(&self, payload: f64) -> [LinkInertia; N] {
        let mut l = self.links;
        l[4] = add_point_mass(&l[4], payload, &self.gripper_point);
        l
    }

    /// World poses of frames 1..5.
    #[inline]
    pub fn frames(&self, q: &Vector5) -> [Pose; N] {
        self.chain.forward(q)
    }

    /// Gripper centre in the world frame (m).
    #[inline]
    pub fn gripper_position(&self, q: &Vector5) -> Vector3<f64> {
        let f = self.frames(q);
        (f[4] * Point3::from(self.gripper_point)).coords
    }

    /// Centre of mass of link `i` (1-based) in the world frame, from precomputed frames.
    #[inline]
    pub fn com_world(&self, frames: &[Pose; N], links: &[LinkInertia; N], i: usize) -> Point3<f64> {
        frames[i - 1] * Point3::from(links[i - 1].com)
    }

    /// Linear (rows 0..3) and angular (rows 3..6) Jacobian of the centre of mass of link `i` (1-based), world
    /// frame.
    pub fn com_jacobian(&self, q: &Vector5, i: usize) -> SMatrix<f64, 6, N> {
        let f = self.frames(q);
        let p = self.com_world(&f, &self.links, i);
        self.chain.jacobian(&f, i, &p)
    }

    /// Linear and angular Jacobian of the gripper centre, world frame.
    pub fn gripper_jacobian(&self, q: &Vector5) -> SMatrix<f64, 6, N> {
        let f = self.frames(q);
        let p = f[4] * Point3::from(self.gripper_point);
        self.chain.jacobian(&f, N, &p)
    }

    /// Checks that every joint angle is finite and inside its range.
    pub fn check_q(&self, q: &Vector5) -> ArmResult<()> {
        for i in 0..N {
            finite(&format!("q{}", i + 1), q[i])?;
            let [lo, hi] = self.q_range[i];
            if q[i] < lo - 1e-12 || q[i] > hi + 1e-12 {
                return Err(ArmError::JointOutOfRange {
                    joint: i + 1,
                    name: [
                        "shoulder yaw",
                        "shoulder pitch",
                        "elbow pitch",
                        "wrist pitch",
                        "wrist roll",
                    ][i],
                    q_deg: q[i].to_degrees(),
                    min_deg: lo.to_degrees(),
                    max_deg: hi.to_degrees(),
                });
            }
        }
        Ok(())
    }

    /// Strokes and derivatives of the three screw joints at `q` (checked).
    pub fn strokes(&self, q: &Vector5) -> ArmResult<[JointStroke; 3]> {
        let s0 = self.screws[0].joint.stroke(q[1])?;
        let s1 = self.screws[1].joint.stroke(q[2])?;
        let s2 = self.screws[2].joint.stroke(q[3])?;
        Ok([s0, s1, s2])
    }

    /// The rigid-body core's dynamics of the arm with `payload` (kg) at the gripper centre.
    pub fn dynamics(&self, payload: f64) -> ChainDynamics<N> {
        ChainDynamics {
            chain: self.chain.clone(),
            base_body: Body::ZERO,
            bodies: self.links_with_payload(payload),
        }
    }

    /// Inverse dynamics by recursive Newton–Euler (core), fixed base, no external wrench: τ (N·m).
    pub fn rnea(
        &self,
        dynamics: &ChainDynamics<N>,
        q: &Vector5,
        qd: &Vector5,
        qdd: &Vector5,
    ) -> Vector5 {
        dynamics.rnea(
            q,
            qd,
            qdd,
            &BaseMotion::default(),
            &self.gravity_vector(),
            &[Wrench::ZERO; N],
        )
    }

    /// Forward dynamics (core), fixed base: q̈ for torques `tau`.
    pub fn forward_dynamics(
        &self,
        dynamics: &ChainDynamics<N>,
        q: &Vector5,
        qd: &Vector5,
        tau: &Vector5,
    ) -> Vector5 {
        dynamics
            .forward_dynamics(
                q,
                qd,
                tau,
                &BaseMotion::default(),
                &self.gravity_vector(),
                &[Wrench::ZERO; N],
            )
            .expect("arm mass matrix is positive definite (every link has mass and inertia)")
    }

    /// Inverse dynamics, mass matrix and gravity vector at each state `(q, q̇, q̈)` with `payload` (kg); every
    /// state is checked (finite, inside the joint ranges, strokes inside the screws).
    pub fn evaluate_states(
        &self,
        payload: f64,
        states: &[(Vector5, Vector5, Vector5)],
    ) -> ArmResult<Vec<(Vector5, Matrix5, Vector5)>> {
        let dynm = self.dynamics(payload);
        let g = self.gravity_vector();
        let mut out = Vec::with_capacity(states.len());
        for (q, qd, qdd) in states {
            self.check_q(q)?;
            self.strokes(q)?;
            for i in 0..N {
                finite(&format!("qd{}", i + 1), qd[i])?;
                finite(&format!("qdd{}", i + 1), qdd[i])?;
            }
            out.push((
                self.rnea(&dynm, q, qd, qdd),
                dynm.mass_matrix(q),
                dynm.gravity_torque(q, &g),
            ));
        }
        Ok(out)
    }
}
