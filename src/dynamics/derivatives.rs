//! Derivatives of the Newton–Euler pass: the wrench that a chain's links need from its base, linearised in the
//! joint accelerations, with its exact partial derivatives in the joint positions and velocities — the
//! base-wrench rows of Pinocchio's `computeRNEADerivatives` (Carpentier & Mansard, "Analytical derivatives of
//! rigid body dynamics algorithms", RSS 2018), kept beside the algorithm they differentiate.
//!
//! Everything is in spatial (Plücker) vectors in world coordinates at the world origin (Featherstone, *Rigid
//! Body Dynamics Algorithms*, ch. 2): a motion is the angular velocity and the velocity of the body point at
//! the origin; a force is a [`Wrench`] (force, moment about the origin). Gravity enters as the base's spatial
//! acceleration $-g$. For link $k$ with joint axes $S_i$ (revolute: $S_i = (z_{i-1},\ o_{i-1}\times z_{i-1})$),
//!
//! $$v_k = v_0 + \sum_{i\le k} S_i\dot q_i,\qquad a_k = a_0 + \sum_{i\le k}\big(S_i\ddot q_i + (v_{i-1}\times S_i)\dot q_i\big),
//! \qquad f_k = I_k a_k + v_k\times^* I_k v_k,$$
//!
//! and the links need $W = \sum_k f_k$ from the base. A change of $q_j$ turns the subtree $k\ge j$ rigidly about
//! $S_j$, so every distal quantity moves covariantly ($\partial X = S_j\times X$) except where it involves the
//! proximal motion $v_{j-1}, a_{j-1}$, which does not turn:
//!
//! $$\partial_{q_j} v_k = S_j\times(v_k - v_{j-1}),\qquad
//! \partial_{q_j} a_k = S_j\times(a_k - a_{j-1}) - (S_j\times v_{j-1})\times(v_k - v_{j-1}),$$
//! $$\partial_{\dot q_j} v_k = S_j,\qquad \partial_{\dot q_j} a_k = S_j\times v_k - 2\,S_j\times v_{j-1},\qquad
//! \partial_{\ddot q_j} a_k = S_j\qquad (k\ge j).$$
//!
//! $W$ is affine in $\ddot q$: $\partial W/\partial\ddot q_j = I^C_j S_j$ with the composite inertia
//! $I^C_j = \sum_{k\ge j} I_k$ (the columns of the composite-rigid-body algorithm, here for the base).

use super::{Body, ChainDynamics, FrameState, Wrench};
use crate::kinematics::Pose;
use nalgebra::{Matrix3, SVector, Vector3};

/// A spatial motion vector in world coordinates at the world origin: angular velocity (rad/s) or acceleration
/// (rad/s²), and the velocity (m/s) or spatial acceleration (m/s²) of the body point passing through the origin.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part.
    pub angular: Vector3<f64>,
    /// Linear part at the world origin.
    pub linear: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    pub const ZERO: Motion = Motion {
        angular: Vector3::new(0.0, 0.0, 0.0),
        linear: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Spatial velocity of a frame moving as `f` (classical velocity `f.v` of its origin).
    pub fn velocity_of(f: &FrameState) -> Motion {
        let p = f.pose.translation.vector;
        Motion {
            angular: f.w,
            linear: f.v - f.w.cross(&p),
        }
    }

    /// Spatial acceleration of a frame moving as `f`, minus gravity `g` (the base acceleration that makes the
    /// Newton–Euler forces include the weights): $(\dot\omega,\ a_p - \dot\omega\times p - \omega\times v_p - g)$.
    pub fn acceleration_of(f: &FrameState, g: &Vector3<f64>) -> Motion {
        let p = f.pose.translation.vector;
        Motion {
            angular: f.dw,
            linear: f.a - f.dw.cross(&p) - f.w.cross(&f.v) - g,
        }
    }

    /// Axis of a revolute joint turning about unit vector `z` through point `o`.
    #[inline]
    pub fn revolute_axis(z: &Vector3<f64>, o: &Vector3<f64>) -> Motion {
        Motion {
            angular: *z,
            linear: o.cross(z),
        }
    }

    /// Motion cross product $self\times m$.
    #[inline]
    pub fn cross(&self, m: &Motion) -> Motion {
        Motion {
            angular: self.angular.cross(&m.angular),
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        }
    }

    /// Force cross product $self\times^* f$.
    #[inline]
    pub fn cross_force(&self, f: &Wrench) -> Wrench {
        Wrench {
            force: self.angular.cross(&f.force),
            moment: self.angular.cross(&f.moment) + self.linear.cross(&f.force),
        }
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion {
            angular: self.angular + o.angular,
            linear: self.linear + o.linear,
        }
    }
}

impl std::ops::Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, o: Motion) -> Motion {
        Motion {
            angular: self.angular - o.angular,
            linear: self.linear - o.linear,
        }
    }
}

impl std::ops::Mul<f64> for Motion {
    type Output = Motion;
    #[inline]
    fn mul(self, s: f64) -> Motion {
        Motion {
            angular: self.angular * s,
            linear: self.linear * s,
        }
    }
}

impl std::ops::Mul<f64> for Wrench {
    type Output = Wrench;
    #[inline]
    fn mul(self, s: f64) -> Wrench {
        Wrench {
            force: self.force * s,
            moment: self.moment * s,
        }
    }
}

/// Spatial inertia of a body about the world origin, world axes: mass, first moment $h = m\,c$ and the
/// rotational inertia about the origin $I_O = I_c + m(|c|^2 E - c\,c^T)$.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpatialInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment about the origin (kg·m).
    pub h: Vector3<f64>,
    /// Rotational inertia about the origin (kg·m²).
    pub i_o: Matrix3<f64>,
}

impl SpatialInertia {
    /// Inertia of `body` attached to a frame at `pose`.
    pub fn of(body: &Body, pose: &Pose) -> Self {
        Self::of_frame(body, pose.rotation.matrix(), &pose.translation.vector)
    }

    /// Inertia of `body` attached to a frame with rotation `r` and origin `o` (world).
    #[inline]
    pub fn of_frame(body: &Body, r: &Matrix3<f64>, o: &Vector3<f64>) -> Self {
        let c = o + r * body.com;
        let ic = r * body.inertia * r.transpose();
        Self {
            mass: body.mass,
            h: body.mass * c,
            i_o: ic
                + body.mass
                    * (Matrix3::from_diagonal_element(c.norm_squared()) - c * c.transpose()),
        }
    }

    /// Momentum $I\,v$: $(m v_O - h\times\omega,\ I_O\omega + h\times v_O)$.
    #[inline]
    pub fn apply(&self, v: &Motion) -> Wrench {
        Wrench {
            force: self.mass * v.linear - self.h.cross(&v.angular),
            moment: self.i_o * v.angular + self.h.cross(&v.linear),
        }
    }
}

impl std::ops::Add for SpatialInertia {
    type Output = SpatialInertia;
    #[inline]
    fn add(self, o: SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i_o: self.i_o + o.i_o,
        }
    }
}

/// The links' Newton–Euler pass at one configuration and joint velocity, with the joint accelerations left
/// open: the wrench $W$ the links need from the base is [`LinkWrench::bias`] plus
/// [`LinkWrench::qdd_columns`] times $\ddot q$, and [`LinkWrench::state_derivatives`] gives
/// $\partial W/\partial q$, $\partial W/\partial\dot q$ at any $\ddot q$. The base body is not included.
#[derive(Clone, Copy, Debug)]
pub struct LinkWrench<const N: usize> {
    /// Joint axes $S_j$.
    axes: [Motion; N],
    /// Velocity of link k, and of the base.
    v: [Motion; N],
    base_v: Motion,
    /// Acceleration of link k at $\ddot q = 0$, and of the base.
    a0: [Motion; N],
    base_a: Motion,
    /// Inertias of the links and composite inertias $I^C_j = \sum_{k\ge j} I_k$.
    inertia: [SpatialInertia; N],
    composite: [SpatialInertia; N],
    /// Momenta $I_k v_k$.
    momentum: [Wrench; N],
    /// Whether link k carries mass or inertia (a massless link adds no force and is skipped).
    massive: [bool; N],
}

/// One revolute DH joint with its twist's sine and cosine computed once.
#[derive(Clone, Copy, Debug)]
struct PreparedJoint {
    a: f64,
    d: f64,
    sa: f64,
    ca: f64,
    offset: f64,
}

impl PreparedJoint {
    /// Rotation and origin of ${}^{i-1}A_i(q)$, the same matrix as [`crate::kinematics::DhParam::transform`].
    #[inline]
    fn transform(&self, q: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let (st, ct) = (q + self.offset).sin_cos();
        let (sa, ca) = (self.sa, self.ca);
        (
            Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            Vector3::new(self.a * ct, self.a * st, self.d),
        )
    }
}

/// A chain prepared for many passes (Pinocchio's model/data split): the DH twists' sines and cosines and which
/// links carry mass, computed once. [`ChainDynamics::prepare`] makes it.
#[derive(Clone, Debug)]
pub struct PreparedChain<const N: usize> {
    joints: [PreparedJoint; N],
    bodies: [Body; N],
    massive: [bool; N],
}

impl<const N: usize> ChainDynamics<N> {
    /// This chain prepared for repeated [`PreparedChain::link_wrench`] passes.
    pub fn prepare(&self) -> PreparedChain<N> {
        PreparedChain {
            joints: std::array::from_fn(|i| {
                let j = &self.chain.joints[i];
                let (sa, ca) = j.alpha.sin_cos();
                PreparedJoint {
                    a: j.a,
                    d: j.d,
                    sa,
                    ca,
                    offset: j.theta_offset,
                }
            }),
            bodies: self.bodies,
            massive: std::array::from_fn(|k| {
                let b = &self.bodies[k];
                b.mass != 0.0 || b.inertia != Matrix3::zeros()
            }),
        }
    }
}

impl<const N: usize> PreparedChain<N> {
    /// The links' Newton–Euler pass for frame 0 at `base_pose` moving with spatial velocity `base_v` and
    /// spatial acceleration `base_a` (gravity included as $-g$, see [`Motion::acceleration_of`]).
    #[inline]
    pub fn link_wrench(
        &self,
        base_pose: &Pose,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        base_v: &Motion,
        base_a: &Motion,
    ) -> LinkWrench<N> {
        let mut lw = LinkWrench {
            axes: [Motion::ZERO; N],
            v: [Motion::ZERO; N],
            base_v: *base_v,
            a0: [Motion::ZERO; N],
            base_a: *base_a,
            inertia: [SpatialInertia::default(); N],
            composite: [SpatialInertia::default(); N],
            momentum: [Wrench::ZERO; N],
            massive: self.massive,
        };
        let (mut vk, mut ak) = (*base_v, *base_a);
        let mut r = *base_pose.rotation.matrix();
        let mut o = base_pose.translation.vector;
        for j in 0..N {
            let s = Motion::revolute_axis(&r.column(2).into_owned(), &o);
            ak = ak + vk.cross(&s) * qd[j];
            vk = vk + s * qd[j];
            lw.axes[j] = s;
            lw.v[j] = vk;
            lw.a0[j] = ak;
            let (rj, tj) = self.joints[j].transform(q[j]);
            o += r * tj;
            r *= rj;
            if self.massive[j] {
                let i = SpatialInertia::of_frame(&self.bodies[j], &r, &o);
                lw.momentum[j] = i.apply(&vk);
                lw.inertia[j] = i;
            }
        }
        lw.composite = lw.inertia;
        for j in (0..N.saturating_sub(1)).rev() {
            lw.composite[j] = lw.composite[j] + lw.composite[j + 1];
        }
        lw
    }
}

impl<const N: usize> LinkWrench<N> {
    /// Velocity of the parent of joint j ($v_{j-1}$; the base for j = 1, index 0).
    #[inline]
    fn v_parent(&self, j: usize) -> &Motion {
        if j == 0 {
            &self.base_v
        } else {
            &self.v[j - 1]
        }
    }

    /// Newton–Euler force of link k at acceleration `a`.
    #[inline(always)]
    fn force(&self, k: usize, a: &Motion) -> Wrench {
        if !self.massive[k] {
            return Wrench::ZERO;
        }
        self.inertia[k].apply(a) + self.v[k].cross_force(&self.momentum[k])
    }

    /// $W$ at $\ddot q = 0$: the velocity-product and gravity part.
    pub fn bias(&self) -> Wrench {
        (0..N).fold(Wrench::ZERO, |acc, k| acc + self.force(k, &self.a0[k]))
    }

    /// $\partial W/\partial\ddot q_j = I^C_j S_j$ (independent of $\ddot q$).
    pub fn qdd_columns(&self) -> [Wrench; N] {
        std::array::from_fn(|j| self.composite[j].apply(&self.axes[j]))
    }

    /// $W$ at joint accelerations `qdd`.
    pub fn wrench(&self, qdd: &SVector<f64, N>) -> Wrench {
        let cols = self.qdd_columns();
        (0..N).fold(self.bias(), |acc, j| acc + cols[j] * qdd[j])
    }

    /// $\partial W/\partial q_j$ and $\partial W/\partial\dot q_j$ (j = 1..N at index j−1) at joint
    /// accelerations `qdd`.
    pub fn state_derivatives(&self, qdd: &SVector<f64, N>) -> ([Wrench; N], [Wrench; N]) {
        // accelerations of the links at q̈ (a joint's parent: the link before it, or the base)
        let mut a = self.a0;
        let mut acc = Motion::ZERO;
        for j in 0..N {
            acc = acc + self.axes[j] * qdd[j];
            a[j] = a[j] + acc;
        }
        let a_parent = |j: usize| if j == 0 { self.base_a } else { a[j - 1] };
        // composite forces F_j = Σ_{k≥j} f_k and momenta Σ_{k≥j} I_k v_k
        let mut f_comp = [Wrench::ZERO; N];
        let mut p_comp = [Wrench::ZERO; N];
        let (mut fs, mut ps) = (Wrench::ZERO, Wrench::ZERO);
        for k in (0..N).rev() {
            fs += self.force(k, &a[k]);
            ps += self.momentum[k];
            f_comp[k] = fs;
            p_comp[k] = ps;
        }
        let mut d_q = [Wrench::ZERO; N];
        let mut d_qd = [Wrench::ZERO; N];
        for j in 0..N {
            let s = &self.axes[j];
            let vp = self.v_parent(j);
            let u = s.cross(vp);
            let ic = &self.composite[j];
            // covariant turn of the subtree, minus the parts tied to the proximal motion
            let mut dq = s.cross_force(&f_comp[j]) - ic.apply(&s.cross(&a_parent(j)));
            let mut dqd = s.cross_force(&p_comp[j]) - ic.apply(&(u * 2.0));
            for k in (j..N).filter(|&k| self.massive[k]) {
                let ik = &self.inertia[k];
                let vk = &self.v[k];
                dq = dq
                    - ik.apply(&u.cross(&(*vk - *vp)))
                    - u.cross_force(&self.momentum[k])
                    - vk.cross_force(&ik.apply(&u));
                dqd = dqd + ik.apply(&s.cross(vk)) + vk.cross_force(&ik.apply(s));
            }
            d_q[j] = dq;
            d_qd[j] = dqd;
        }
        (d_q, d_qd)
    }
}

#[cfg(test)]
mod tests {
    use super::super::chain::tests::sample_chain;
    use super::super::{BaseMotion, Body, FrameState};
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::SVector;

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    fn base() -> FrameState {
        FrameState {
            pose: Pose::new(Vector3::new(0.4, -0.3, 0.8), Vector3::new(0.2, 0.1, -0.3)),
            v: Vector3::new(0.3, 0.1, -0.2),
            w: Vector3::new(0.2, -0.4, 0.6),
            a: Vector3::new(1.0, -0.5, 2.0),
            dw: Vector3::new(-1.0, 0.5, 0.3),
        }
    }

    fn state(k: f64) -> (SVector<f64, 5>, SVector<f64, 5>, SVector<f64, 5>) {
        let q = SVector::<f64, 5>::from_fn(|i, _| (1.3 * i as f64 + k).sin());
        let qd = SVector::<f64, 5>::from_fn(|i, _| (0.7 * i as f64 + 2.0 * k).cos() * 1.5);
        let qdd = SVector::<f64, 5>::from_fn(|i, _| (1.9 * i as f64 - k).sin() * 3.0);
        (q, qd, qdd)
    }

    fn link_wrench(
        d: &ChainDynamics<5>,
        b: &FrameState,
        q: &SVector<f64, 5>,
        qd: &SVector<f64, 5>,
    ) -> LinkWrench<5> {
        d.prepare().link_wrench(
            &b.pose,
            q,
            qd,
            &Motion::velocity_of(b),
            &Motion::acceleration_of(b, &G),
        )
    }

    #[test]
    fn link_wrench_equals_the_classical_newton_euler_sum() {
        let mut d = sample_chain();
        d.base_body = Body::ZERO;
        let b = base();
        for k in 0..4 {
            let (q, qd, qdd) = state(k as f64);
            let m = d.motion_from(&b.pose, &q, &qd, &qdd, &b.base_motion());
            let expect = d.total_inertial_wrench(&m, &G);
            let got = link_wrench(&d, &b, &q, &qd).wrench(&qdd);
            assert_relative_eq!(got.force, expect.force, epsilon = 1e-11);
            assert_relative_eq!(got.moment, expect.moment, epsilon = 1e-11);
        }
    }

    #[test]
    fn state_derivatives_equal_central_differences() {
        let d = sample_chain();
        let b = base();
        let h = 1e-6;
        for k in 0..3 {
            let (q, qd, qdd) = state(0.3 + k as f64);
            let (d_q, d_qd) = link_wrench(&d, &b, &q, &qd).state_derivatives(&qdd);
            for j in 0..5 {
                let e = SVector::<f64, 5>::from_fn(|i, _| if i == j { h } else { 0.0 });
                let fd = |w1: Wrench, w0: Wrench| (w1 - w0) * (0.5 / h);
                let dq = fd(
                    link_wrench(&d, &b, &(q + e), &qd).wrench(&qdd),
                    link_wrench(&d, &b, &(q - e), &qd).wrench(&qdd),
                );
                let dqd = fd(
                    link_wrench(&d, &b, &q, &(qd + e)).wrench(&qdd),
                    link_wrench(&d, &b, &q, &(qd - e)).wrench(&qdd),
                );
                assert_relative_eq!(d_q[j].force, dq.force, epsilon = 1e-6);
                assert_relative_eq!(d_q[j].moment, dq.moment, epsilon = 1e-6);
                assert_relative_eq!(d_qd[j].force, dqd.force, epsilon = 1e-6);
                assert_relative_eq!(d_qd[j].moment, dqd.moment, epsilon = 1e-6);
            }
        }
    }

    #[test]
    fn qdd_columns_are_the_unit_acceleration_wrenches() {
        let d = sample_chain();
        let b = FrameState::at_rest(base().pose);
        let (q, qd, _) = state(0.8);
        let lw = link_wrench(&d, &b, &q, &qd);
        let cols = lw.qdd_columns();
        for (j, col) in cols.iter().enumerate() {
            let e = SVector::<f64, 5>::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
            let diff = lw.wrench(&e) - lw.bias();
            assert_relative_eq!(col.force, diff.force, epsilon = 1e-12);
            // the same column from the classical pass: unit acceleration of joint j, no velocity, no gravity
            let m = d.motion_from(&b.pose, &q, &SVector::zeros(), &e, &BaseMotion::default());
            let mut dz = d.clone();
            dz.base_body = Body::ZERO;
            let w = dz.total_inertial_wrench(&m, &Vector3::zeros());
            assert_relative_eq!(col.moment, w.moment, epsilon = 1e-11);
        }
    }
}
