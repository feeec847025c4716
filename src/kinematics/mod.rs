//! DH links and chains, forward kinematics of every link frame and centre of mass, geometric Jacobians.
//!
//! Convention: the seeds' standard (distal) Denavit–Hartenberg form,
//! $A_i = R_z(\theta_i)\,T_z(d_i)\,T_x(a_i)\,R_x(\alpha_i)$ with $\theta_i = q_i + \theta_{0,i}$; joint $i$ turns
//! link $i$ about $z_{i-1}$ through $o_{i-1}$, and link $i$ carries frame $i$ (Spong, Craig).
//! Poses are [`Pose`] (rotation matrix + translation); every vector is in the chain's world frame unless said.

mod chain;
mod dh;

pub use chain::Chain;
pub(crate) use dh::twist_sin_cos;
pub use dh::DhParam;

/// Rigid transform with an explicit rotation matrix (cheaper than a quaternion for DH products).
pub type Pose = nalgebra::IsometryMatrix3<f64>;
