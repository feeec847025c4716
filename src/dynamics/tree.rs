//! Floating-base rigid-body trees in spatial (Plücker) algebra, world coordinates about the world origin
//! (Featherstone, *Rigid Body Dynamics Algorithms*, ch. 2 and sec. 5.3; angular part first).
//!
//! This is deliberately a second, independent formulation of inverse dynamics: [`super::ChainDynamics`] works
//! with point accelerations of DH chains, this module with spatial velocities, spatial inertias and the
//! spatial cross products of a general tree whose joints are described as in URDF (fixed placement, then a
//! rotation about an axis). It checks the chain code, gives whole-robot dynamics (the residual wrench on a
//! floating root) and is the single source of the URDF exports.

use super::{Body, Wrench};
use crate::kinematics::Pose;
use nalgebra::{Matrix3, Matrix6, Rotation3, Unit, Vector3, Vector6};

/// Joint of a tree body to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TreeJoint {
    /// Rigid attachment.
    Fixed,
    /// Rotation by the joint variable about `axis` (unit vector in the joint frame).
    Revolute {
        /// Rotation axis in the joint frame.
        axis: Unit<Vector3<f64>>,
    },
}

/// One body of a tree: its frame is `parent frame · placement · Rot(axis, q)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeBody {
    /// Link name (URDF link).
    pub name: String,
    /// Joint name (URDF joint); unused for the root.
    pub joint_name: String,
    /// Parent body index; `None` for the root (index 0 only).
    pub parent: Option<usize>,
    /// Pose of the joint frame in the parent body frame.
    pub placement: Pose,
    /// Joint type.
    pub joint: TreeJoint,
    /// Mass properties in this body's frame.
    pub body: Body,
}

/// A rigid-body tree with a floating root (body 0); bodies are stored parents first.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tree {
    /// Bodies, topologically ordered.
    pub bodies: Vec<TreeBody>,
}

/// Classical motion of the floating root frame (pose, origin velocity and acceleration, angular velocity and
/// acceleration), world frame.
pub type RootState = super::FrameState;

/// Result of [`Tree::inverse_dynamics`].
#[derive(Clone, Debug, PartialEq)]
pub struct TreeForces {
    /// Generalised force of every revolute joint, in the order of [`Tree::joint_bodies`].
    pub tau: Vec<f64>,
    /// Wrench the root would need from outside beyond the given external wrenches (zero for a motion that the
    /// external wrenches sustain); world frame, about the world origin.
    pub root: Wrench,
}

#[inline]
fn cross_motion(v: &Vector6<f64>, m: &Vector6<f64>) -> Vector6<f64> {
    let (w, vo) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
    let (mw, mv) = (m.fixed_rows::<3>(0), m.fixed_rows::<3>(3));
    let a = w.cross(&mw);
    let b = w.cross(&mv) + vo.cross(&mw);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

#[inline]
fn cross_force(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, vo) = (v.fixed_rows::<3>(0), v.fixed_rows::<3>(3));
    let (n, fl) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
    let a = w.cross(&n) + vo.cross(&fl);
    let b = w.cross(&fl);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// Spatial inertia about the world origin of a body at world pose `pose`.
fn spatial_inertia(b: &Body, pose: &Pose) -> Matrix6<f64> {
    let r = pose.rotation.matrix();
    let c = pose * nalgebra::Point3::from(b.com);
    let cx = c.coords.cross_matrix();
    let ic = r * b.inertia * r.transpose();
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(ic + b.mass * cx * cx.transpose()));
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(b.mass * cx));
    m.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(b.mass * cx.transpose()));
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(b.mass * Matrix3::identity()));
    m
}

impl Tree {
    /// A tree with only its root body.
    pub fn new(root_name: &str, root: Body) -> Self {
        Self {
            bodies: vec![TreeBody {
                name: root_name.into(),
                joint_name: String::new(),
                parent: None,
                placement: Pose::identity(),
                joint: TreeJoint::Fixed,
                body: root,
            }],
        }
    }

    /// A serial DH chain as a tree whose root is the base body on frame 0 (give `chain.base` as the root
    /// pose; bodies `{prefix}link{i}`, joints `{prefix}{i}`); see [`Tree::add_chain`].
    pub fn from_chain<const N: usize>(c: &super::ChainDynamics<N>, prefix: &str) -> Tree {
        let mut t = Tree::new(&format!("{prefix}base"), c.base_body);
        t.add_chain(0, &Pose::identity(), c, &format!("{prefix}link"), prefix);
        t
    }

    /// Grafts the links of a DH chain (not its base body) onto body `parent`, with frame 0 at `frame0` in the
    /// parent's frame; bodies `{link}{i}`, joints `{joint}{i}`, i = 1..N. Body `i` has the frame
    /// `{i-1}·R_z(q+θ₀)`; the DH constant part `T_z(d)T_x(a)R_x(α)` moves into the next placement and into the
    /// body's inertia, so the joint angles equal the chain's q. Returns the index of the last body.
    pub fn add_chain<const N: usize>(
        &mut self,
        parent: usize,
        frame0: &Pose,
        c: &super::ChainDynamics<N>,
        link: &str,
        joint: &str,
    ) -> usize {
        let mut parent = parent;
        let mut placement = *frame0;
        for (i, j) in c.chain.joints.iter().enumerate() {
            let cst = j.fixed_part();
            let b = c.bodies[i];
            let r = cst.rotation.matrix();
            let body = Body {
                mass: b.mass,
                com: (cst * nalgebra::Point3::from(b.com)).coords,
                inertia: r * b.inertia * r.transpose(),
            };
            let offs = Pose::from_parts(
                nalgebra::Translation3::identity(),
                Rotation3::from_axis_angle(&Vector3::z_axis(), j.theta_offset),
            );
            parent = self.add(
                &format!("{link}{}", i + 1),
                &format!("{joint}{}", i + 1),
                parent,
                placement * offs,
                TreeJoint::Revolute {
                    axis: Vector3::z_axis(),
                },
                body,
            );
            placement = cst;
        }
        parent
    }

    /// Appends a body and returns its index.
    pub fn add(
        &mut self,
        name: &str,
        joint_name: &str,
        parent: usize,
        placement: Pose,
        joint: TreeJoint,
        body: Body,
    ) -> usize {
        assert!(
            parent < self.bodies.len(),
            "parent {parent} of {name} not yet in the tree"
        );
        self.bodies.push(TreeBody {
            name: name.into(),
            joint_name: joint_name.into(),
            parent: Some(parent),
            placement,
            joint,
            body,
        });
        self.bodies.len() - 1
    }

    /// Index of a body by name.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Indices of the bodies with a revolute joint, in the order of the generalised coordinates.
    pub fn joint_bodies(&self) -> Vec<usize> {
        (0..self.bodies.len())
            .filter(|&i| matches!(self.bodies[i].joint, TreeJoint::Revolute { .. }))
            .collect()
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.body.mass).sum()
    }

    /// World pose of every body for root pose `root` and joint positions `q` (order of [`Tree::joint_bodies`]).
    pub fn forward_kinematics(&self, root: &Pose, q: &[f64]) -> Vec<Pose> {
        let mut poses = Vec::with_capacity(self.bodies.len());
        let mut k = 0;
        for b in &self.bodies {
            let pose = match b.parent {
                None => *root,
                Some(p) => {
                    let jr = match b.joint {
                        TreeJoint::Fixed => Pose::identity(),
                        TreeJoint::Revolute { axis } => {
                            let qi = q[k];
                            k += 1;
                            Pose::from_parts(
                                nalgebra::Translation3::identity(),
                                Rotation3::from_axis_angle(&axis, qi),
                            )
                        }
                    };
                    poses[p] * b.placement * jr
                }
            };
            poses.push(pose);
        }
        assert_eq!(
            k,
            q.len(),
            "expected {} joint positions, got {}",
            k,
            q.len()
        );
        poses
    }

    /// Floating-base recursive Newton–Euler: given the root's classical motion, joint positions, rates and
    /// accelerations, gravitational acceleration `gravity` and external wrenches `ext` (one per body, world
    /// frame about the world origin), returns the joint torques and the residual root wrench.
    pub fn inverse_dynamics(
        &self,
        root: &RootState,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: &Vector3<f64>,
        ext: &[Wrench],
    ) -> TreeForces {
        let n = self.bodies.len();
        assert_eq!(
            ext.len(),
            n,
            "expected {n} external wrenches, got {}",
            ext.len()
        );
        let poses = self.forward_kinematics(&root.pose, q);
        let p = root.pose.translation.vector;
        // spatial velocity and acceleration of the root about the world origin; uniform gravity as a fictitious
        // upward acceleration of the root
        let vo = root.v - root.w.cross(&p);
        let ao = root.a - root.dw.cross(&p) - root.w.cross(&root.v) - gravity;
        let mut v = vec![Vector6::zeros(); n];
        let mut a = vec![Vector6::zeros(); n];
        let mut s = vec![Vector6::zeros(); n];
        let mut f = vec![Vector6::zeros(); n];
        v[0] = Vector6::new(root.w.x, root.w.y, root.w.z, vo.x, vo.y, vo.z);
        a[0] = Vector6::new(root.dw.x, root.dw.y, root.dw.z, ao.x, ao.y, ao.z);
        let mut k = 0;
        let mut joint_of = vec![usize::MAX; n];
        for i in 0..n {
            if let Some(par) = self.bodies[i].parent {
                let (vp, ap) = (v[par], a[par]);
                match self.bodies[i].joint {
                    TreeJoint::Fixed => {
                        v[i] = vp;
                        a[i] = ap;
                    }
                    TreeJoint::Revolute { axis } => {
                        let u = poses[i].rotation * axis.into_inner();
                        let o = poses[i].translation.vector;
                        let lin = o.cross(&u);
                        s[i] = Vector6::new(u.x, u.y, u.z, lin.x, lin.y, lin.z);
                        v[i] = vp + s[i] * qd[k];
                        a[i] = ap + s[i] * qdd[k] + cross_motion(&v[i], &(s[i] * qd[k]));
                        joint_of[i] = k;
                        k += 1;
                    }
                }
            }
            let inertia = spatial_inertia(&self.bodies[i].body, &poses[i]);
            let e = Vector6::new(
                ext[i].moment.x,
                ext[i].moment.y,
                ext[i].moment.z,
                ext[i].force.x,
                ext[i].force.y,
                ext[i].force.z,
            );
            f[i] = inertia * a[i] + cross_force(&v[i], &(inertia * v[i])) - e;
        }
        let mut tau = vec![0.0; k];
        for i in (1..n).rev() {
            if joint_of[i] != usize::MAX {
                tau[joint_of[i]] = s[i].dot(&f[i]);
            }
            let par = self.bodies[i].parent.expect("non-root body has a parent");
            let fi = f[i];
            f[par] += fi;
        }
        let root_w = Wrench {
            force: Vector3::new(f[0][3], f[0][4], f[0][5]),
            moment: Vector3::new(f[0][0], f[0][1], f[0][2]),
        };
        TreeForces { tau, root: root_w }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::chain::tests::sample_chain;
    use crate::dynamics::BaseMotion;
    use approx::assert_relative_eq;
    use nalgebra::SVector;

    /// The DH sample chain rebuilt as a tree: body i's frame is `frame(i-1)·Rz(q)`, the DH constant part
    /// `Tz(d)Tx(a)Rx(α)` moves into the next placement and into the body's inertia.
    fn tree_of_sample() -> (Tree, Vec<Pose>) {
        let c = sample_chain();
        let consts = c.chain.joints.iter().map(|j| j.fixed_part()).collect();
        (Tree::from_chain(&c, ""), consts)
    }

    #[test]
    fn tree_fk_matches_dh_frames() {
        let c = sample_chain();
        let (t, consts) = tree_of_sample();
        let q = SVector::<f64, 5>::new(0.3, -0.5, 1.2, 0.1, -0.9);
        let frames = c.chain.forward(&q);
        let poses = t.forward_kinematics(&c.chain.base, q.as_slice());
        for i in 0..5 {
            let p = poses[i + 1] * consts[i];
            assert_relative_eq!(
                p.to_homogeneous(),
                frames[i].to_homogeneous(),
                epsilon = 1e-12
            );
        }
    }

    #[test]
    fn tree_inverse_dynamics_equals_chain_rnea_on_a_moving_base() {
        let c = sample_chain();
        let (t, _) = tree_of_sample();
        let q = SVector::<f64, 5>::new(0.3, -0.5, 1.2, 0.1, -0.9);
        let qd = SVector::<f64, 5>::new(1.0, -0.4, 0.3, 2.0, -1.1);
        let qdd = SVector::<f64, 5>::new(-2.0, 1.5, 0.7, -0.3, 3.0);
        let bm = BaseMotion {
            v: Vector3::new(0.2, -0.1, 0.3),
            a: Vector3::new(1.0, 2.0, -0.5),
            w: Vector3::new(0.3, 0.2, -0.6),
            dw: Vector3::new(-0.4, 1.0, 0.5),
        };
        let g = Vector3::new(0.5, -0.2, -9.81);
        let m = c.motion(&q, &qd, &qdd, &bm);
        let mut ext = [Wrench::ZERO; 5];
        ext[2] = Wrench::at_point(
            Vector3::new(4.0, -3.0, 10.0),
            &m.links[2].com,
            Vector3::new(0.2, 0.1, 0.0),
        );
        let (tau, support) = c.rnea_motion(&m, &g, &ext);
        let mut ext_t = vec![Wrench::ZERO; 6];
        ext_t[3] = ext[2];
        let root = RootState {
            pose: c.chain.base,
            v: bm.v,
            w: bm.w,
            a: bm.a,
            dw: bm.dw,
        };
        let r = t.inverse_dynamics(
            &root,
            q.as_slice(),
            qd.as_slice(),
            qdd.as_slice(),
            &g,
            &ext_t,
        );
        for k in 0..5 {
            assert_relative_eq!(r.tau[k], tau[k], epsilon = 1e-10, max_relative = 1e-12);
        }
        assert_relative_eq!(r.root.force, support.force, epsilon = 1e-10);
        assert_relative_eq!(r.root.moment, support.moment, epsilon = 1e-10);
    }
}
