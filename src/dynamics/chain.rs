use super::{Body, Wrench};
use crate::kinematics::{Chain, Pose};
use nalgebra::{Matrix3, Point3, SMatrix, SVector, Vector3};

/// Motion of the chain's base (frame 0), world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BaseMotion {
    /// Linear velocity of the frame-0 origin (m/s).
    pub v: Vector3<f64>,
    /// Linear acceleration of the frame-0 origin (m/s²).
    pub a: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub w: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub dw: Vector3<f64>,
}

/// Motion of one body, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// Orientation of the body frame.
    pub rotation: Matrix3<f64>,
    /// Origin of the body frame (m).
    pub origin: Point3<f64>,
    /// Velocity of the body-frame origin (m/s).
    pub v_origin: Vector3<f64>,
    /// Acceleration of the body-frame origin (m/s²).
    pub a_origin: Vector3<f64>,
    /// Centre of mass (m).
    pub com: Point3<f64>,
    /// Velocity of the centre of mass (m/s).
    pub v_com: Vector3<f64>,
    /// Acceleration of the centre of mass (m/s²).
    pub a_com: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub w: Vector3<f64>,
    /// Angular acceleration (rad/s²).
    pub dw: Vector3<f64>,
}

/// Result of the forward pass: every frame and the motion of every body (base = body 0).
#[derive(Clone, Copy, Debug)]
pub struct ChainMotion<const N: usize> {
    /// World poses of frames 1..N.
    pub frames: [Pose; N],
    /// Base body (frame 0).
    pub base: BodyMotion,
    /// Links 1..N (index `i-1` holds link `i`).
    pub links: [BodyMotion; N],
}

impl<const N: usize> ChainMotion<N> {
    /// Motion of body `k` (0 = base).
    #[inline]
    pub fn body(&self, k: usize) -> &BodyMotion {
        if k == 0 {
            &self.base
        } else {
            &self.links[k - 1]
        }
    }
}

/// A DH chain with mass properties: a base body on frame 0 and one body per link frame 1..N.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainDynamics<const N: usize> {
    /// Kinematics.
    pub chain: Chain<N>,
    /// Body rigidly attached to frame 0 (e.g. the foot of a leg); [`Body::ZERO`] for a fixed base.
    pub base_body: Body,
    /// Body of link `i` attached to frame `i` (index `i-1`).
    pub bodies: [Body; N],
}

/// Motion of a single body at `pose` moving with `base` (world frame).
pub fn chain_body_motion(body: &Body, pose: &Pose, base: &BaseMotion) -> BodyMotion {
    body_motion(body, pose, &base.v, &base.a, &base.w, &base.dw)
}

fn body_motion(
    body: &Body,
    pose: &Pose,
    v_o: &Vector3<f64>,
    a_o: &Vector3<f64>,
    w: &Vector3<f64>,
    dw: &Vector3<f64>,
) -> BodyMotion {
    let rotation = *pose.rotation.matrix();
    let origin = Point3::from(pose.translation.vector);
    let rc = rotation * body.com;
    BodyMotion {
        rotation,
        origin,
        v_origin: *v_o,
        a_origin: *a_o,
        com: origin + rc,
        v_com: v_o + w.cross(&rc),
        a_com: a_o + dw.cross(&rc) + w.cross(&w.cross(&rc)),
        w: *w,
        dw: *dw,
    }
}

/// Inertial wrench minus weight of one body: $(m(\ddot c - g),\ c\times m(\ddot c-g) + I\dot\omega + \omega\times I\omega)$.
#[inline]
pub fn body_inertial_wrench(body: &Body, m: &BodyMotion, gravity: &Vector3<f64>) -> Wrench {
    let f = body.mass * (m.a_com - gravity);
    let iw = m.rotation * body.inertia * m.rotation.transpose();
    let n = iw * m.dw + m.w.cross(&(iw * m.w));
    Wrench {
        force: f,
        moment: m.com.coords.cross(&f) + n,
    }
}

impl<const N: usize> ChainDynamics<N> {
    /// Total mass (kg), base body included.
    pub fn total_mass(&self) -> f64 {
        self.base_body.mass + self.bodies.iter().map(|b| b.mass).sum::<f64>()
    }

    /// Forward pass: poses, velocities and accelerations of every body for joint state `(q, qd, qdd)` and
    /// base motion `base`.
    pub fn motion(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
    ) -> ChainMotion<N> {
        self.motion_from(&self.chain.base, q, qd, qdd, base)
    }

    /// [`ChainDynamics::motion`] with frame 0 at `base_pose` (a moving base such as a foot or the hip) instead
    /// of [`Chain::base`]; the returned frames are those of this base pose.
    pub fn motion_from(
        &self,
        base_pose: &Pose,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
    ) -> ChainMotion<N> {
        let frames = self.chain.forward_from(base_pose, q);
        self.motion_with_frames(base_pose, frames, qd, qdd, base)
    }

    /// [`ChainMotion`] from frames already computed by [`Chain::forward_from`] for `base_pose` (saves the joint
    /// transforms when several motions of the same configuration are needed).
    pub fn motion_with_frames(
        &self,
        base_pose: &Pose,
        frames: [Pose; N],
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
    ) -> ChainMotion<N> {
        let base_m = body_motion(
            &self.base_body,
            base_pose,
            &base.v,
            &base.a,
            &base.w,
            &base.dw,
        );
        let mut links = [base_m; N];
        let (mut w, mut dw, mut v_o, mut a_o) = (base.w, base.dw, base.v, base.a);
        let mut prev = *base_pose;
        for i in 0..N {
            let z = prev.rotation * Vector3::z();
            let wz = z * qd[i];
            let w_new = w + wz;
            dw += z * qdd[i] + w.cross(&wz);
            w = w_new;
            let r = frames[i].translation.vector - prev.translation.vector;
            v_o += w.cross(&r);
            a_o += dw.cross(&r) + w.cross(&w.cross(&r));
            links[i] = body_motion(&self.bodies[i], &frames[i], &v_o, &a_o, &w, &dw);
            prev = frames[i];
        }
        ChainMotion {
            frames,
            base: base_m,
            links,
        }
    }

    /// Inertial wrenches minus weights of the base body and the links (index 0 = base), about the world origin.
    fn inertial_wrenches(
        &self,
        m: &ChainMotion<N>,
        gravity: &Vector3<f64>,
    ) -> (Wrench, [Wrench; N]) {
        let base = body_inertial_wrench(&self.base_body, &m.base, gravity);
        let links =
            std::array::from_fn(|i| body_inertial_wrench(&self.bodies[i], &m.links[i], gravity));
        (base, links)
    }

    /// Sum of the inertial wrenches minus weights of all bodies (base included), about the world origin: the
    /// wrench the chain needs from outside to perform the motion `m`.
    pub fn total_inertial_wrench(&self, m: &ChainMotion<N>, gravity: &Vector3<f64>) -> Wrench {
        let (base, links) = self.inertial_wrenches(m, gravity);
        links.iter().fold(base, |acc, w| acc + *w)
    }

    /// Torque about joint `i` (1-based) of a wrench acting on link `i`.
    #[inline]
    fn axis_torque(&self, m: &ChainMotion<N>, i: usize, w: &Wrench) -> f64 {
        // frame i-1 as moved by the motion's own base pose (not necessarily `chain.base`)
        let f = m.body(i - 1);
        let z = f.rotation * Vector3::z();
        z.dot(&w.moment_about(&f.origin))
    }

    /// Recursive Newton–Euler from the tip: joint torques for the given motion, gravity `gravity`
    /// (gravitational acceleration, world frame, e.g. (0, 0, −9.81)) and external wrenches `ext[i-1]` acting on
    /// link `i`. Returns the torques and the wrench that the base body receives from its support.
    pub fn rnea_motion(
        &self,
        m: &ChainMotion<N>,
        gravity: &Vector3<f64>,
        ext: &[Wrench; N],
    ) -> (SVector<f64, N>, Wrench) {
        let (base_in, links_in) = self.inertial_wrenches(m, gravity);
        let mut tau = SVector::<f64, N>::zeros();
        let mut acc = Wrench::ZERO;
        for i in (1..=N).rev() {
            acc += links_in[i - 1] - ext[i - 1];
            tau[i - 1] = self.axis_torque(m, i, &acc);
        }
        (tau, acc + base_in)
    }

    /// Joint torques from the **base side**: the base body receives the known external wrench `base_ext`
    /// (e.g. the ground reaction on a foot), links receive `ext`; the wrench across joint `i` is what the bodies
    /// `0..i-1` need beyond their external loads. Also returns the wrench that the last link exerts on whatever
    /// it carries (e.g. the leg on the hip).
    pub fn joint_torques_from_base(
        &self,
        m: &ChainMotion<N>,
        gravity: &Vector3<f64>,
        base_ext: &Wrench,
        ext: &[Wrench; N],
    ) -> (SVector<f64, N>, Wrench) {
        let (base_in, links_in) = self.inertial_wrenches(m, gravity);
        let mut tau = SVector::<f64, N>::zeros();
        let mut acc = *base_ext - base_in;
        for i in 1..=N {
            tau[i - 1] = self.axis_torque(m, i, &acc);
            acc += ext[i - 1] - links_in[i - 1];
        }
        (tau, acc)
    }

    /// Inverse dynamics $\tau = M(q)\ddot q + c(q,\dot q) + g(q) - \sum J^T f_{ext}$ with base motion `base`.
    pub fn rnea(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
        gravity: &Vector3<f64>,
        ext: &[Wrench; N],
    ) -> SVector<f64, N> {
        self.rnea_motion(&self.motion(q, qd, qdd, base), gravity, ext)
            .0
    }

    /// Gravity torque vector $g(q)$ on a fixed base.
    pub fn gravity_torque(&self, q: &SVector<f64, N>, gravity: &Vector3<f64>) -> SVector<f64, N> {
        let z = SVector::<f64, N>::zeros();
        self.rnea(
            q,
            &z,
            &z,
            &BaseMotion::default(),
            gravity,
            &[Wrench::ZERO; N],
        )
    }

    /// Joint-space mass matrix $M(q)$ by the composite-rigid-body algorithm (world frame, composites about the
    /// world origin): $M_{ji} = z_j\cdot n_{C_i}(o_j)$ for $j\le i$, where $n_{C_i}$ is the wrench that the
    /// composite body $i..N$ needs for a unit acceleration of joint $i$ (transmitted by every joint $j \le i$).
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let frames = self.chain.forward(q);
        let mut axes = [(Vector3::zeros(), Point3::origin()); N];
        for (i, ax) in axes.iter_mut().enumerate() {
            *ax = self.chain.joint_axis(&frames, i + 1);
        }
        let mut m = SMatrix::<f64, N, N>::zeros();
        // composite: mass, first moment h = Σ m c, inertia about the world origin
        let (mut mc, mut h, mut jo) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for i in (0..N).rev() {
            let b = &self.bodies[i];
            let r = *frames[i].rotation.matrix();
            let c = frames[i].translation.vector + r * b.com;
            mc += b.mass;
            h += b.mass * c;
            jo += r * b.inertia * r.transpose()
                + b.mass * (Matrix3::identity() * c.norm_squared() - c * c.transpose());
            // wrench (force, moment about the world origin) that the composite i..N needs for a unit
            // acceleration of joint i; every joint j ≤ i transmits it, so M_ji = z_j · its moment about o_j
            let (zi, oi) = axes[i];
            let f = zi.cross(&(h - mc * oi.coords));
            let n_origin = jo * zi - h.cross(&zi.cross(&oi.coords));
            for j in 0..=i {
                let (zj, oj) = axes[j];
                let mji = zj.dot(&(n_origin - oj.coords.cross(&f)));
                m[(i, j)] = mji;
                m[(j, i)] = mji;
            }
        }
        m
    }

    /// Forward dynamics on base motion `base`: $\ddot q = M^{-1}(\tau - c - g + \sum J^T f_{ext})$. `None` when $M$ is
    /// not positive definite (a chain with massless distal links).
    pub fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        base: &BaseMotion,
        gravity: &Vector3<f64>,
        ext: &[Wrench; N],
    ) -> Option<SVector<f64, N>> {
        let bias = self.rnea(q, qd, &SVector::zeros(), base, gravity, ext);
        let chol = nalgebra::Cholesky::new(self.mass_matrix(q))?;
        Some(chol.solve(&(tau - bias)))
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::kinematics::DhParam;
    use approx::assert_relative_eq;

    /// A random-looking 5-DOF chain with full inertias on every body, base body included.
    pub(crate) fn sample_chain() -> ChainDynamics<5> {
        let mut chain = Chain::new([
            DhParam::new(0.05, 1.1, 0.2),
            DhParam::new(0.4, -0.4, 0.03),
            DhParam {
                a: 0.01,
                alpha: std::f64::consts::FRAC_PI_2,
                d: 0.3,
                theta_offset: 0.3,
            },
            DhParam::new(0.25, 0.7, -0.05),
            DhParam::new(0.0, -1.3, 0.1),
        ]);
        chain.base = Pose::new(Vector3::new(0.1, 0.2, 0.5), Vector3::new(0.3, -0.2, 0.1));
        let body = |m: f64, c: [f64; 3], d: [f64; 3], off: f64| Body {
            mass: m,
            com: Vector3::from(c),
            inertia: Matrix3::new(d[0], off, 0.5 * off, off, d[1], -off, 0.5 * off, -off, d[2]),
        };
        ChainDynamics {
            chain,
            base_body: body(1.2, [0.0, -0.05, 0.02], [0.01, 0.02, 0.015], 0.001),
            bodies: [
                body(2.0, [0.02, 0.0, -0.1], [0.02, 0.03, 0.01], 0.002),
                body(3.0, [-0.2, 0.01, 0.0], [0.01, 0.05, 0.05], -0.003),
                body(1.5, [0.0, 0.03, 0.1], [0.01, 0.01, 0.004], 0.001),
                body(0.8, [-0.1, 0.0, 0.02], [0.003, 0.006, 0.006], 0.0005),
                body(0.5, [0.0, 0.0, 0.05], [0.001, 0.001, 0.0008], 0.0001),
            ],
        }
    }

    fn state(k: f64) -> (SVector<f64, 5>, SVector<f64, 5>, SVector<f64, 5>) {
        let q = SVector::<f64, 5>::from_fn(|i, _| (1.3 * i as f64 + k).sin());
        let qd = SVector::<f64, 5>::from_fn(|i, _| (0.7 * i as f64 + 2.0 * k).cos() * 1.5);
        let qdd = SVector::<f64, 5>::from_fn(|i, _| (1.9 * i as f64 - k).sin() * 3.0);
        (q, qd, qdd)
    }

    const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

    #[test]
    fn rnea_equals_mass_matrix_times_qdd_plus_bias() {
        let d = sample_chain();
        for k in 0..5 {
            let (q, qd, qdd) = state(k as f64);
            let ext = [Wrench::ZERO; 5];
            let b = BaseMotion::default();
            let tau = d.rnea(&q, &qd, &qdd, &b, &G, &ext);
            let bias = d.rnea(&q, &qd, &SVector::zeros(), &b, &G, &ext);
            let m = d.mass_matrix(&q);
            assert_relative_eq!(tau, m * qdd + bias, epsilon = 1e-12, max_relative = 1e-12);
            // M symmetric positive definite
            assert_relative_eq!(m, m.transpose(), epsilon = 1e-15);
            assert!(nalgebra::Cholesky::new(m).is_some());
            // forward dynamics inverts inverse dynamics
            let qdd2 = d.forward_dynamics(&q, &qd, &tau, &b, &G, &ext).unwrap();
            assert_relative_eq!(qdd2, qdd, epsilon = 1e-9);
        }
    }

    #[test]
    fn external_wrench_enters_as_minus_jacobian_transpose() {
        let d = sample_chain();
        let (q, qd, qdd) = state(0.4);
        let b = BaseMotion::default();
        let m = d.motion(&q, &qd, &qdd, &b);
        let p = m.links[3].com + Vector3::new(0.01, 0.02, -0.03);
        let f = Vector3::new(3.0, -2.0, 5.0);
        let couple = Vector3::new(0.3, 0.1, -0.2);
        let mut ext = [Wrench::ZERO; 5];
        ext[3] = Wrench::at_point(f, &p, couple);
        let tau0 = d.rnea(&q, &qd, &qdd, &b, &G, &[Wrench::ZERO; 5]);
        let tau = d.rnea(&q, &qd, &qdd, &b, &G, &ext);
        let jac = d.chain.jacobian(&m.frames, 4, &p);
        let mut f6 = nalgebra::Vector6::zeros();
        f6.fixed_rows_mut::<3>(0).copy_from(&f);
        f6.fixed_rows_mut::<3>(3).copy_from(&couple);
        assert_relative_eq!(tau, tau0 - jac.transpose() * f6, epsilon = 1e-12);
    }

    #[test]
    fn base_side_recursion_matches_tip_side_when_the_base_wrench_is_consistent() {
        let d = sample_chain();
        let (q, qd, qdd) = state(1.1);
        let b = BaseMotion {
            v: Vector3::new(0.3, 0.1, -0.2),
            a: Vector3::new(1.0, -0.5, 2.0),
            w: Vector3::new(0.2, -0.4, 0.6),
            dw: Vector3::new(-1.0, 0.5, 0.3),
        };
        let m = d.motion(&q, &qd, &qdd, &b);
        let mut ext = [Wrench::ZERO; 5];
        ext[4] = Wrench::at_point(
            Vector3::new(1.0, 2.0, -30.0),
            &m.links[4].origin,
            Vector3::new(0.5, 0.0, 1.0),
        );
        let (tau_tip, support) = d.rnea_motion(&m, &G, &ext);
        // The support wrench is what the base receives from the world; feed it in on the base side.
        let (tau_base, tip) = d.joint_torques_from_base(&m, &G, &support, &ext);
        assert_relative_eq!(tau_tip, tau_base, epsilon = 1e-10);
        assert_relative_eq!(tip.force, Vector3::zeros(), epsilon = 1e-10);
        assert_relative_eq!(tip.moment, Vector3::zeros(), epsilon = 1e-10);
    }

    #[test]
    fn body_accelerations_equal_finite_differences_of_velocities() {
        let d = sample_chain();
        let (q, qd, qdd) = state(0.7);
        let b = BaseMotion::default();
        let h = 1e-6;
        let m0 = d.motion(&q, &qd, &qdd, &b);
        let mp = d.motion(&(q + qd * h), &(qd + qdd * h), &qdd, &b);
        let mm = d.motion(&(q - qd * h), &(qd - qdd * h), &qdd, &b);
        for k in 0..5 {
            let (p, mi, c) = (&mp.links[k], &mm.links[k], &m0.links[k]);
            assert_relative_eq!((p.v_com - mi.v_com) / (2.0 * h), c.a_com, epsilon = 1e-6);
            assert_relative_eq!((p.w - mi.w) / (2.0 * h), c.dw, epsilon = 1e-6);
            assert_relative_eq!((p.com - mi.com) / (2.0 * h), c.v_com, epsilon = 1e-6);
        }
    }
}
