//! Rigid-body dynamics of serial DH chains: recursive Newton–Euler inverse dynamics with a moving base and
//! external wrenches, composite-rigid-body mass matrix, gravity vector, forward dynamics
//! (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 5–6; Spong, Hutchinson & Vidyasagar ch. 7).
//!
//! [`ChainDynamics::motion`] and the recursions built on it work in the world frame: the forward pass propagates
//! angular velocity and acceleration and the linear acceleration of each frame origin; the backward pass sums
//! inertial wrenches about the world origin. The same per-body motion also serves the *base-side* recursion
//! ([`ChainDynamics::joint_torques_from_base`]) used for a leg whose foot wrench is known and whose hip wrench is
//! not (Kim & Kim sec. 4).
//!
//! [`ChainKernel`] (what [`ChainDynamics::rnea`], [`ChainDynamics::mass_matrix`] and
//! [`ChainDynamics::forward_dynamics`] run) computes the torques and the mass matrix in the links' own DH frames
//! instead, with the twist and offset of every joint classified once; prepared once, it is what
//! `benches/pinocchio/compare.sh` times against Pinocchio's `rnea` and `crba`.
//!
//! [`derivatives`] differentiates the pass: the wrench the links need from the base, affine in $\ddot q$, with
//! its exact derivatives in $q$ and $\dot q$ (the trunk equation of Kim & Kim (3.5) and its Jacobian use it).
//!
//! [`tree`] is an independent floating-base implementation in spatial algebra (body coordinates), used to check
//! this one and to compute whole-robot dynamics.

mod chain;
pub mod derivatives;
pub mod tree;

pub use chain::{
    body_inertial_wrench, chain_body_motion, BaseMotion, BodyMotion, ChainDynamics, ChainKernel,
    ChainMotion, RatePass,
};
pub use derivatives::{LinkWrench, Motion, PreparedChain, SpatialInertia};

use crate::kinematics::Pose;
use nalgebra::{Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};

/// Mass properties of one rigid body.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body's own frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in the axes of the body's frame (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Body {
    /// A massless body.
    pub const ZERO: Body = Body {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Body with principal moments `j` along the frame's axes.
    pub fn new(mass: f64, com: Vector3<f64>, j: Vector3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia: Matrix3::from_diagonal(&j),
        }
    }
}

/// A force and a moment **about the world origin**, both in world coordinates (N, N·m).
///
/// Keeping every wrench about one point makes sums trivial; [`Wrench::moment_about`] moves it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Moment about the world origin (N·m).
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// The zero wrench.
    pub const ZERO: Wrench = Wrench {
        force: Vector3::new(0.0, 0.0, 0.0),
        moment: Vector3::new(0.0, 0.0, 0.0),
    };

    /// A force `force` acting at `point` plus a free moment `couple` (world frame).
    pub fn at_point(force: Vector3<f64>, point: &Point3<f64>, couple: Vector3<f64>) -> Self {
        Self {
            force,
            moment: point.coords.cross(&force) + couple,
        }
    }

    /// Moment of this wrench about `p` (world frame).
    #[inline]
    pub fn moment_about(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.moment - p.coords.cross(&self.force)
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    #[inline]
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            moment: self.moment + o.moment,
        }
    }
}

impl std::ops::Sub for Wrench {
    type Output = Wrench;
    #[inline]
    fn sub(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force - o.force,
            moment: self.moment - o.moment,
        }
    }
}

impl std::ops::AddAssign for Wrench {
    #[inline]
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.moment += o.moment;
    }
}

impl std::ops::Neg for Wrench {
    type Output = Wrench;
    #[inline]
    fn neg(self) -> Wrench {
        Wrench {
            force: -self.force,
            moment: -self.moment,
        }
    }
}

/// Position, orientation and their first two derivatives of a frame, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameState {
    /// Pose.
    pub pose: Pose,
    /// Origin velocity (m/s).
    pub v: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub w: Vector3<f64>,
    /// Origin acceleration (m/s²).
    pub a: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub dw: Vector3<f64>,
}

impl FrameState {
    /// A frame at rest at `pose`.
    pub fn at_rest(pose: Pose) -> Self {
        Self {
            pose,
            v: Vector3::zeros(),
            w: Vector3::zeros(),
            a: Vector3::zeros(),
            dw: Vector3::zeros(),
        }
    }

    /// Motion of the frame `self · offset` (rigidly attached).
    pub fn then(&self, offset: &Pose) -> FrameState {
        let r = self.pose.rotation * offset.translation.vector;
        FrameState {
            // `self.pose * offset`, whose translation is `t + r`: r once for the pose and the motion
            pose: Pose::from_parts(
                (self.pose.translation.vector + r).into(),
                self.pose.rotation * offset.rotation,
            ),
            v: self.v + self.w.cross(&r),
            w: self.w,
            a: self.a + self.dw.cross(&r) + self.w.cross(&self.w.cross(&r)),
            dw: self.dw,
        }
    }

    /// As a chain base motion.
    pub fn base_motion(&self) -> BaseMotion {
        BaseMotion {
            v: self.v,
            a: self.a,
            w: self.w,
            dw: self.dw,
        }
    }
}
