use super::{Body, Wrench};
use crate::kinematics::{twist_sin_cos, Chain, Pose};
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

/// Velocities, and accelerations at $\ddot q = 0$, of every link ([`ChainDynamics::rate_pass`]); index `i-1`
/// holds link `i`, world frame.
#[derive(Clone, Copy, Debug)]
pub struct RatePass<const N: usize> {
    /// Angular velocity (rad/s).
    pub w: [Vector3<f64>; N],
    /// Velocity of the frame origin (m/s).
    pub v: [Vector3<f64>; N],
    /// Angular acceleration at $\ddot q = 0$ (rad/s²).
    pub dw: [Vector3<f64>; N],
    /// Acceleration of the frame origin at $\ddot q = 0$ (m/s²).
    pub a: [Vector3<f64>; N],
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
    // a massless body (a leg's link that only carries the next joint) needs nothing
    if body.mass == 0.0 && body.inertia == Matrix3::zeros() {
        return Wrench::ZERO;
    }
    let f = body.mass * (m.a_com - gravity);
    // I_w = R I R^T applied in the body's axes: R (I R^T dw + R^T w × I R^T w), four matrix-vector products
    // instead of two matrix products and two matrix-vector products
    let r = &m.rotation;
    let (wb, dwb) = (r.tr_mul(&m.w), r.tr_mul(&m.dw));
    let i = &body.inertia;
    let n = if i.m12 == 0.0
        && i.m13 == 0.0
        && i.m21 == 0.0
        && i.m23 == 0.0
        && i.m31 == 0.0
        && i.m32 == 0.0
    {
        // principal axes (every body of the biped's data): the products with the zeros dropped, which add
        // nothing to a nonzero sum
        let d = i.diagonal();
        r * (d.component_mul(&dwb) + wb.cross(&d.component_mul(&wb)))
    } else {
        r * (i * dwb + wb.cross(&(i * wb)))
    };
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
        let base_m = chain_body_motion(&self.base_body, base_pose, base);
        let mut links = [base_m; N];
        let (mut w, mut dw, mut v_o, mut a_o) = (base.w, base.dw, base.v, base.a);
        let mut prev = base_pose;
        for i in 0..N {
            let z = prev.rotation.matrix().column(2).into_owned();
            let wz = z * qd[i];
            let w_new = w + wz;
            dw += z * qdd[i] + w.cross(&wz);
            w = w_new;
            let r = frames[i].translation.vector - prev.translation.vector;
            v_o += w.cross(&r);
            a_o += dw.cross(&r) + w.cross(&w.cross(&r));
            links[i] = body_motion(&self.bodies[i], &frames[i], &v_o, &a_o, &w, &dw);
            prev = &frames[i];
        }
        ChainMotion {
            frames,
            base: base_m,
            links,
        }
    }

    /// The part of [`ChainDynamics::motion_with_frames`] that does not depend on $\ddot q$: every link's angular
    /// velocity and origin velocity, and its angular and origin acceleration at $\ddot q = 0$ (the velocity-product
    /// terms $J\dot{}\,\dot q$). Both accelerations are affine in $\ddot q$, so
    /// [`ChainDynamics::motion_with_rate_pass_into`] adds the $\ddot q$ terms to them in a pass without cross
    /// products of $\omega$: a caller that first needs the accelerations at $\ddot q = 0$ to find $\ddot q$ (a
    /// leg's inverse kinematics) runs the velocity terms once.
    pub fn rate_pass(
        &self,
        base_pose: &Pose,
        frames: &[Pose; N],
        qd: &SVector<f64, N>,
        base: &BaseMotion,
    ) -> RatePass<N> {
        let mut out = RatePass {
            w: [Vector3::zeros(); N],
            v: [Vector3::zeros(); N],
            dw: [Vector3::zeros(); N],
            a: [Vector3::zeros(); N],
        };
        let (mut w, mut dw, mut v_o, mut a_o) = (base.w, base.dw, base.v, base.a);
        let mut prev = base_pose;
        for i in 0..N {
            let z = prev.rotation.matrix().column(2).into_owned();
            let wz = z * qd[i];
            let w_new = w + wz;
            dw += w.cross(&wz);
            w = w_new;
            let r = frames[i].translation.vector - prev.translation.vector;
            v_o += w.cross(&r);
            a_o += dw.cross(&r) + w.cross(&w.cross(&r));
            (out.w[i], out.v[i], out.dw[i], out.a[i]) = (w, v_o, dw, a_o);
            prev = &frames[i];
        }
        out
    }

    /// [`ChainDynamics::motion_with_frames`], written into `out` (2.2 kB for a 6-joint chain), from the
    /// [`ChainDynamics::rate_pass`] of the same frames, rates and base motion: $\dot\omega_i = \dot\omega_i^0 + \sum_{k\le i} z_{k-1}\ddot q_k$ and
    /// $a_i = a_i^0 + \sum_{k \le i} (\sum_{m\le k} z_{m-1}\ddot q_m)\times(o_k - o_{k-1})$ (the same motion up to
    /// round-off: the sums are taken in another order).
    pub fn motion_with_rate_pass_into(
        &self,
        base_pose: &Pose,
        frames: &[Pose; N],
        pass: &RatePass<N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
        out: &mut ChainMotion<N>,
    ) {
        out.base = chain_body_motion(&self.base_body, base_pose, base);
        let (mut e, mut f) = (Vector3::zeros(), Vector3::zeros());
        let mut prev = base_pose;
        for i in 0..N {
            e += prev.rotation.matrix().column(2) * qdd[i];
            f += e.cross(&(frames[i].translation.vector - prev.translation.vector));
            out.links[i] = body_motion(
                &self.bodies[i],
                &frames[i],
                &pass.v[i],
                &(pass.a[i] + f),
                &pass.w[i],
                &(pass.dw[i] + e),
            );
            prev = &frames[i];
        }
        out.frames = *frames;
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
        let (tau, support, _) = self.rnea_motion_with_total(m, gravity, ext);
        (tau, support)
    }

    /// [`ChainDynamics::rnea_motion`] and [`ChainDynamics::total_inertial_wrench`] of the same motion, the
    /// bodies' inertial wrenches computed once for both: (torques, support wrench, total inertial wrench).
    pub fn rnea_motion_with_total(
        &self,
        m: &ChainMotion<N>,
        gravity: &Vector3<f64>,
        ext: &[Wrench; N],
    ) -> (SVector<f64, N>, Wrench, Wrench) {
        let (base_in, links_in) = self.inertial_wrenches(m, gravity);
        let total = links_in.iter().fold(base_in, |acc, w| acc + *w);
        let mut tau = SVector::<f64, N>::zeros();
        let mut acc = Wrench::ZERO;
        for i in (1..=N).rev() {
            acc += links_in[i - 1] - ext[i - 1];
            tau[i - 1] = self.axis_torque(m, i, &acc);
        }
        (tau, acc + base_in, total)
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

    /// This chain prepared for repeated [`ChainKernel::rnea`] and [`ChainKernel::mass_matrix`] calls (the
    /// methods of the same names here build it at every call).
    pub fn kernel(&self) -> ChainKernel<N> {
        ChainKernel::new(self)
    }

    /// Inverse dynamics $\tau = M(q)\ddot q + c(q,\dot q) + g(q) - \sum J^T f_{ext}$ with base motion `base`
    /// (by [`ChainKernel::rnea`]; [`ChainDynamics::rnea_motion`] is the same from a stored [`ChainMotion`]).
    pub fn rnea(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
        gravity: &Vector3<f64>,
        ext: &[Wrench; N],
    ) -> SVector<f64, N> {
        self.kernel().rnea(q, qd, qdd, base, gravity, ext)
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

    /// Joint-space mass matrix $M(q)$ by the composite-rigid-body algorithm ([`ChainKernel::mass_matrix`]).
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.kernel().mass_matrix(q)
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
        self.kernel()
            .forward_dynamics(q, qd, tau, base, gravity, ext)
    }
}

/// $(\sin x, \cos x)$ together, inlined, for the joint angles of the kernels: $x = k\pi/2 + r$ with
/// $|r| \le \pi/4$ (Cody & Waite's reduction with $\pi/2$ split in a 33-bit head, exact times $k$, and a tail),
/// then the Taylor series of $\sin r$ to $r^{17}$ and of $\cos r$ to $r^{18}$ (truncation below $10^{-19}$).
/// Within $3\cdot10^{-16}$ of `f64::sin_cos` (test `kernel_sin_cos_is_within_round_off_of_the_library`); inlining
/// lets the angles of all joints be evaluated side by side instead of one library call after another.
/// $|x| > 10^5$, infinities and NaN go to `f64::sin_cos`.
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    // π/2 = P1 + P1T: P1 the first 33 bits, so k·P1 is exact for |k| < 2^20
    const P1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
    const P1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);
    // adding and subtracting 1.5·2^52 rounds to the nearest integer (no SSE4.1 `round` on baseline x86-64)
    const ROUND: f64 = 6_755_399_441_055_744.0;
    const S: [f64; 8] = {
        let mut c = [0.0; 8];
        let (mut f, mut n, mut sign) = (6.0, 3.0, -1.0);
        let mut i = 0;
        while i < 8 {
            c[i] = sign / f;
            f *= (n + 1.0) * (n + 2.0);
            n += 2.0;
            sign = -sign;
            i += 1;
        }
        c
    };
    const C: [f64; 8] = {
        let mut c = [0.0; 8];
        let (mut f, mut n, mut sign) = (24.0, 4.0, 1.0);
        let mut i = 0;
        while i < 8 {
            c[i] = sign / f;
            f *= (n + 1.0) * (n + 2.0);
            n += 2.0;
            sign = -sign;
            i += 1;
        }
        c
    };
    if x.is_nan() || x.abs() > 1e5 {
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = (x - k * P1) - k * P1T;
    let z = r * r;
    let ps = S[0]
        + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * (S[5] + z * (S[6] + z * S[7]))))));
    let pc = C[0]
        + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * (C[5] + z * (C[6] + z * C[7]))))));
    let (sr, cr) = (r + r * z * ps, 1.0 - 0.5 * z + z * z * pc);
    match (k as i64) & 3 {
        0 => (sr, cr),
        1 => (cr, -sr),
        2 => (-sr, -cr),
        _ => (-cr, sr),
    }
}

/// Symmetric 3×3 matrix stored as (xx, yy, zz, xy, xz, yz): the rotational inertia of a body or a composite.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Sym3 {
    xx: f64,
    yy: f64,
    zz: f64,
    xy: f64,
    xz: f64,
    yz: f64,
}

impl Sym3 {
    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.xx * v.x + self.xy * v.y + self.xz * v.z,
            self.xy * v.x + self.yy * v.y + self.yz * v.z,
            self.xz * v.x + self.yz * v.y + self.zz * v.z,
        )
    }

    #[inline(always)]
    fn add(&self, o: &Sym3) -> Sym3 {
        Sym3 {
            xx: self.xx + o.xx,
            yy: self.yy + o.yy,
            zz: self.zz + o.zz,
            xy: self.xy + o.xy,
            xz: self.xz + o.xz,
            yz: self.yz + o.yz,
        }
    }

    /// $R_z(\theta)\,S\,R_z(\theta)^T$ for $(\cos\theta, \sin\theta) = (c, s)$.
    #[inline(always)]
    fn rot_z(&self, c: f64, s: f64) -> Sym3 {
        // rows, then columns, of the x-y block
        let (xx, xy, yx, yy) = (
            c * self.xx - s * self.xy,
            c * self.xy - s * self.yy,
            s * self.xx + c * self.xy,
            s * self.xy + c * self.yy,
        );
        Sym3 {
            xx: c * xx - s * xy,
            yy: s * yx + c * yy,
            zz: self.zz,
            xy: s * xx + c * xy,
            xz: c * self.xz - s * self.yz,
            yz: s * self.xz + c * self.yz,
        }
    }

    /// $R_x(\alpha)\,S\,R_x(\alpha)^T$ for $(\cos\alpha, \sin\alpha) = (c, s)$.
    #[inline(always)]
    fn rot_x(&self, c: f64, s: f64) -> Sym3 {
        let (yy, yz, zy, zz) = (
            c * self.yy - s * self.yz,
            c * self.yz - s * self.zz,
            s * self.yy + c * self.yz,
            s * self.yz + c * self.zz,
        );
        Sym3 {
            xx: self.xx,
            yy: c * yy - s * yz,
            zz: s * zy + c * zz,
            xy: c * self.xy - s * self.xz,
            xz: s * self.xy + c * self.xz,
            yz: s * yy + c * yz,
        }
    }
}

/// Mass, first moment $h = m c$ and rotational inertia about the frame origin of a body or of a composite of
/// bodies, in one frame's axes (the ten parameters of a spatial inertia, Featherstone sec. 2.13).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct OriginInertia {
    m: f64,
    h: Vector3<f64>,
    i: Sym3,
}

impl OriginInertia {
    /// `body` (inertia about its centre of mass) as seen from its frame's origin: $I_o = I_c + m(|c|^2 1 - c c^T)$.
    fn of(body: &Body) -> Self {
        let (m, c, ic) = (body.mass, body.com, &body.inertia);
        let sym = |r: usize, k: usize| 0.5 * (ic[(r, k)] + ic[(k, r)]);
        let (mx, my, mz) = (m * c.x, m * c.y, m * c.z);
        Self {
            m,
            h: Vector3::new(mx, my, mz),
            i: Sym3 {
                xx: sym(0, 0) + my * c.y + mz * c.z,
                yy: sym(1, 1) + mx * c.x + mz * c.z,
                zz: sym(2, 2) + mx * c.x + my * c.y,
                xy: sym(0, 1) - mx * c.y,
                xz: sym(0, 2) - mx * c.z,
                yz: sym(1, 2) - my * c.z,
            },
        }
    }

    #[inline(always)]
    fn add(&self, o: &OriginInertia) -> OriginInertia {
        OriginInertia {
            m: self.m + o.m,
            h: self.h + o.h,
            i: self.i.add(&o.i),
        }
    }

    /// The same bodies about a new origin from which the old one lies at `p` (same axes):
    /// $h' = h + m p$, $I' = I - m[p]^2 - [p][h] - [h][p] = I + 2(p\cdot k)1 - (p k^T + k p^T)$ with $k = h + m p/2$.
    #[inline(always)]
    fn shifted(&self, p: &Vector3<f64>) -> OriginInertia {
        let mp = self.m * p;
        let k = self.h + 0.5 * mp;
        let pk2 = 2.0 * p.dot(&k);
        OriginInertia {
            m: self.m,
            h: self.h + mp,
            i: Sym3 {
                xx: self.i.xx + pk2 - 2.0 * p.x * k.x,
                yy: self.i.yy + pk2 - 2.0 * p.y * k.y,
                zz: self.i.zz + pk2 - 2.0 * p.z * k.z,
                xy: self.i.xy - (p.x * k.y + k.x * p.y),
                xz: self.i.xz - (p.x * k.z + k.x * p.z),
                yz: self.i.yz - (p.y * k.z + k.y * p.z),
            },
        }
    }
}

/// The twists that make $R_x(\alpha)$ trivial, recognised once so the kernels skip its products.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Twist {
    /// $\alpha = 0$ (parallel axes): $R_x = 1$.
    None,
    /// $\alpha = \pm\pi/2$ (perpendicular axes): $\cos\alpha = 0$, $\sin\alpha = \pm 1$, so $R_x$ permutes and
    /// flips components. `sin_cos` of the rounded $\pi/2$ gives $\cos\alpha = 6.1\cdot10^{-17}$; the exact 0 is used.
    Quarter,
    /// Any other angle.
    General,
}

/// Which components of a joint's offset $p^*$ are non-zero (most DH joints have $a$ or $d$ zero, or both).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Offset {
    /// $p^* = 0$: frames $i-1$ and $i$ share their origin.
    Zero,
    /// $p^* = (a, 0, 0)$.
    X,
    /// Any other.
    General,
}

/// Constants of one DH joint for the kernels: twist $(\cos\alpha, \sin\alpha)$, offset, and the origin of frame
/// $i$ seen from frame $i-1$'s origin in frame $i$'s axes, $p^* = (a, d\sin\alpha, d\cos\alpha)$ (constant).
#[derive(Clone, Copy, Debug, PartialEq)]
struct KernelJoint {
    ca: f64,
    sa: f64,
    twist: Twist,
    offset_kind: Offset,
    offset: f64,
    d: f64,
    p: Vector3<f64>,
}

impl KernelJoint {
    /// ${}^{i-1}R_i\,v = R_z(\theta)R_x(\alpha)\,v$.
    #[inline(always)]
    fn rot(&self, c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
        let (y, z) = match self.twist {
            Twist::None => (v.y, v.z),
            Twist::Quarter => (-self.sa * v.z, self.sa * v.y),
            Twist::General => (self.ca * v.y - self.sa * v.z, self.sa * v.y + self.ca * v.z),
        };
        Vector3::new(c * v.x - s * y, s * v.x + c * y, z)
    }

    /// ${}^{i-1}R_i^T\,v = R_x(\alpha)^T R_z(\theta)^T v$.
    #[inline(always)]
    fn rot_t(&self, c: f64, s: f64, v: &Vector3<f64>) -> Vector3<f64> {
        let (x, y) = (c * v.x + s * v.y, c * v.y - s * v.x);
        match self.twist {
            Twist::None => Vector3::new(x, y, v.z),
            Twist::Quarter => Vector3::new(x, self.sa * v.z, -self.sa * y),
            Twist::General => {
                Vector3::new(x, self.ca * y + self.sa * v.z, self.ca * v.z - self.sa * y)
            }
        }
    }

    /// $p^*\times v$ (not called for [`Offset::Zero`]).
    #[inline(always)]
    fn p_cross(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self.offset_kind {
            Offset::X => Vector3::new(0.0, -self.p.x * v.z, self.p.x * v.y),
            _ => self.p.cross(v),
        }
    }

    /// $n + p^*\times f$: a moment about frame $i$'s origin moved to frame $i-1$'s.
    #[inline(always)]
    fn moment_to_parent(&self, n: Vector3<f64>, f: &Vector3<f64>) -> Vector3<f64> {
        match self.offset_kind {
            Offset::Zero => n,
            _ => n + self.p_cross(f),
        }
    }

    /// $a + \dot\omega\times p^* + \omega\times(\omega\times p^*)$: the acceleration of frame $i$'s origin from that
    /// of frame $i-1$'s (all in frame $i$ axes).
    #[inline(always)]
    fn origin_acceleration(
        &self,
        a: Vector3<f64>,
        w: &Vector3<f64>,
        dw: &Vector3<f64>,
    ) -> Vector3<f64> {
        match self.offset_kind {
            Offset::Zero => a,
            _ => a - self.p_cross(dw) + self.p_cross(w).cross(w),
        }
    }

    /// The composite `c` about frame $i-1$'s origin instead of frame $i$'s ([`OriginInertia::shifted`] by $p^*$).
    #[inline(always)]
    fn shift(&self, c: &OriginInertia) -> OriginInertia {
        match self.offset_kind {
            Offset::Zero => *c,
            Offset::X => {
                // p = (a, 0, 0): k = h + m p / 2, I' = I + 2 a k_x (1 - e_x e_x^T) - a (e_x k^T + k e_x^T)
                let a = self.p.x;
                let ma = c.m * a;
                let pk2 = 2.0 * a * (c.h.x + 0.5 * ma);
                OriginInertia {
                    m: c.m,
                    h: Vector3::new(c.h.x + ma, c.h.y, c.h.z),
                    i: Sym3 {
                        xx: c.i.xx,
                        yy: c.i.yy + pk2,
                        zz: c.i.zz + pk2,
                        xy: c.i.xy - a * c.h.y,
                        xz: c.i.xz - a * c.h.z,
                        yz: c.i.yz,
                    },
                }
            }
            Offset::General => c.shifted(&self.p),
        }
    }

    /// $z_{i-1}\cdot v$ for `v` in frame $i$'s axes ($z_{i-1} = (0, \sin\alpha, \cos\alpha)$ there).
    #[inline(always)]
    fn axis_dot(&self, v: &Vector3<f64>) -> f64 {
        match self.twist {
            Twist::None => v.z,
            Twist::Quarter => self.sa * v.y,
            Twist::General => self.sa * v.y + self.ca * v.z,
        }
    }

    /// The wrench $(z_{i-1}\times h,\ I z_{i-1})$ that the composite `c` (frame $i$ axes, about frame $i-1$'s
    /// origin) needs for a unit angular acceleration about $z_{i-1}$.
    #[inline(always)]
    fn unit_wrench(&self, c: &OriginInertia) -> (Vector3<f64>, Vector3<f64>) {
        let (h, i) = (&c.h, &c.i);
        match self.twist {
            Twist::None => (Vector3::new(-h.y, h.x, 0.0), Vector3::new(i.xz, i.yz, i.zz)),
            Twist::Quarter => (
                Vector3::new(self.sa * h.z, 0.0, -self.sa * h.x),
                self.sa * Vector3::new(i.xy, i.yy, i.yz),
            ),
            Twist::General => {
                let u = Vector3::new(0.0, self.sa, self.ca);
                (u.cross(h), i.mul(&u))
            }
        }
    }

    /// ${}^{i-1}R_i\,S\,{}^{i-1}R_i^T$.
    #[inline(always)]
    fn rot_sym(&self, c: f64, s: f64, i: &Sym3) -> Sym3 {
        match self.twist {
            Twist::None => i.rot_z(c, s),
            Twist::Quarter => {
                let sa = self.sa;
                Sym3 {
                    xx: i.xx,
                    yy: i.zz,
                    zz: i.yy,
                    xy: -sa * i.xz,
                    xz: sa * i.xy,
                    yz: -i.yz,
                }
                .rot_z(c, s)
            }
            Twist::General => i.rot_x(self.ca, self.sa).rot_z(c, s),
        }
    }
}

/// [`ChainDynamics`] prepared for fast repeated inverse dynamics and mass matrices: the twists' sines and cosines
/// and every body's inertia about its frame origin computed once (as Pinocchio's `Model` holds its joint placements
/// and spatial inertias). Both kernels work in the links' own DH frames, where the joint axis is
/// $z_{i-1} = (0, \sin\alpha_i, \cos\alpha_i)$ and frame $i$'s origin is the constant $p^*_i$ from frame $i-1$'s,
/// so a joint's rotation is two plane rotations and no 4×4 or 6×6 product appears (Luh, Walker & Paul's
/// recursive Newton–Euler, Craig ch. 6; the composite-rigid-body algorithm, Featherstone ch. 6). Nothing is
/// allocated. Build it with [`ChainDynamics::kernel`].
#[derive(Clone, Debug, PartialEq)]
pub struct ChainKernel<const N: usize> {
    base_rotation: Matrix3<f64>,
    base_origin: Vector3<f64>,
    joints: [KernelJoint; N],
    bodies: [OriginInertia; N],
    /// Links `active..N` have neither mass nor inertia (e.g. a leg fixed at the foot carries nothing above the
    /// hip): without external wrenches their torques and their rows of $M$ are zero, and the passes stop before.
    active: usize,
}

impl<const N: usize> ChainKernel<N> {
    /// The kernel of `d`.
    pub fn new(d: &ChainDynamics<N>) -> Self {
        Self {
            base_rotation: *d.chain.base.rotation.matrix(),
            base_origin: d.chain.base.translation.vector,
            joints: std::array::from_fn(|i| {
                let j = &d.chain.joints[i];
                // classified from the twist's sine and cosine; the common twists cost no sin_cos call (what
                // makes preparing cheap enough to do at every ChainDynamics::rnea)
                let (sa, ca) = twist_sin_cos(j.alpha);
                let (twist, sa, ca) = if sa.abs() <= 1e-15 && ca > 0.0 {
                    (Twist::None, 0.0, 1.0)
                } else if ca.abs() <= 1e-15 {
                    (Twist::Quarter, sa.signum(), 0.0)
                } else {
                    (Twist::General, sa, ca)
                };
                KernelJoint {
                    ca,
                    sa,
                    twist,
                    offset: j.theta_offset,
                    d: j.d,
                    p: Vector3::new(j.a, j.d * sa, j.d * ca),
                    offset_kind: match (j.a == 0.0, j.d * sa == 0.0 && j.d * ca == 0.0) {
                        (true, true) => Offset::Zero,
                        (false, true) => Offset::X,
                        _ => Offset::General,
                    },
                }
            }),
            bodies: std::array::from_fn(|i| OriginInertia::of(&d.bodies[i])),
            active: d
                .bodies
                .iter()
                .rposition(|b| b.mass != 0.0 || b.inertia != Matrix3::zeros())
                .map_or(0, |k| k + 1),
        }
    }

    /// $(\cos\theta_i, \sin\theta_i)$ of joints `from..n`.
    #[inline(always)]
    fn cos_sin(&self, q: &SVector<f64, N>, from: usize, n: usize) -> [(f64, f64); N] {
        let mut cs = [(1.0, 0.0); N];
        for i in from..n {
            let (s, c) = sin_cos(q[i] + self.joints[i].offset);
            cs[i] = (c, s);
        }
        cs
    }

    /// [`ChainDynamics::rnea`]: joint torques for `(q, q̇, q̈)` on base motion `base` (world frame) under
    /// `gravity`, with external wrenches `ext[i-1]` on link `i` (about the world origin, world frame).
    pub fn rnea(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base: &BaseMotion,
        gravity: &Vector3<f64>,
        ext: &[Wrench; N],
    ) -> SVector<f64, N> {
        let any_ext = ext.iter().any(|e| *e != Wrench::ZERO);
        let n_act = if any_ext { N } else { self.active };
        let cs = self.cos_sin(q, 0, n_act);
        // base motion in frame-0 axes; gravity enters as an upward acceleration of the base
        let r0t = self.base_rotation.transpose();
        let (mut w, mut dw, mut a) = (r0t * base.w, r0t * base.dw, r0t * (base.a - gravity));
        // forward: angular velocity and acceleration of link i and acceleration of frame i's origin, frame i axes;
        // then the wrench (force, moment about frame i's origin) that body i needs
        let mut f = [Vector3::zeros(); N];
        let mut n = [Vector3::zeros(); N];
        for i in 0..n_act {
            let (j, (c, s), b) = (&self.joints[i], cs[i], &self.bodies[i]);
            // in frame i-1: ω' = ω + z q̇, ω̇' = ω̇ + z q̈ + ω × z q̇
            let dw1 = Vector3::new(dw.x + w.y * qd[i], dw.y - w.x * qd[i], dw.z + qdd[i]);
            let w1 = Vector3::new(w.x, w.y, w.z + qd[i]);
            w = j.rot_t(c, s, &w1);
            dw = j.rot_t(c, s, &dw1);
            // a_i = R^T a_{i-1} + ω̇ × p* + ω × (ω × p*)
            a = j.origin_acceleration(j.rot_t(c, s, &a), &w, &dw);
            let iw = b.i.mul(&w);
            f[i] = b.m * a + dw.cross(&b.h) + w.cross(&w.cross(&b.h));
            n[i] = b.i.mul(&dw) + w.cross(&iw) + b.h.cross(&a);
        }
        if any_ext {
            self.subtract_external(&cs, ext, &mut f, &mut n);
        }
        // backward: the wrench across joint i, moved to frame i-1's origin, projected on z_{i-1}
        let mut tau = SVector::<f64, N>::zeros();
        let (mut fc, mut nc) = (Vector3::zeros(), Vector3::zeros());
        for i in (0..n_act).rev() {
            let (j, (c, s)) = (&self.joints[i], cs[i]);
            let fi = f[i] + fc;
            let ni = j.moment_to_parent(n[i] + nc, &fi);
            tau[i] = j.axis_dot(&ni);
            fc = j.rot(c, s, &fi);
            nc = j.rot(c, s, &ni);
        }
        tau
    }

    /// Subtract the external wrenches (world frame, about the world origin) from the links' wrenches (frame `i`
    /// axes, about frame `i`'s origin); needs the frames' world poses, computed here only.
    #[cold]
    fn subtract_external(
        &self,
        cs: &[(f64, f64); N],
        ext: &[Wrench; N],
        f: &mut [Vector3<f64>; N],
        n: &mut [Vector3<f64>; N],
    ) {
        let (mut r, mut o) = (self.base_rotation, self.base_origin);
        for i in 0..N {
            let (j, (c, s)) = (&self.joints[i], cs[i]);
            // o_i = o_{i-1} + R_{i-1} (a cθ, a sθ, d); R_i = R_{i-1} R_z(θ) R_x(α)
            let (a, d) = (j.p.x, j.d);
            o += r * Vector3::new(a * c, a * s, d);
            let rz = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
            let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, j.ca, -j.sa, 0.0, j.sa, j.ca);
            r = r * rz * rx;
            let e = &ext[i];
            f[i] -= r.tr_mul(&e.force);
            n[i] -= r.tr_mul(&(e.moment - o.cross(&e.force)));
        }
    }

    /// [`ChainDynamics::forward_dynamics`]: $\ddot q = M^{-1}(\tau - c - g + \sum J^T f_{ext})$ from the bias of
    /// [`ChainKernel::rnea`] at $\ddot q = 0$ and a Cholesky factorisation of [`ChainKernel::mass_matrix`]; `None`
    /// when $M$ is not positive definite.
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

    /// [`ChainDynamics::mass_matrix`]: the joint-space mass matrix $M(q)$ by the composite-rigid-body algorithm
    /// in the links' frames. The composite $i..N$ about frame $i-1$'s origin (frame $i$ axes) gives
    /// $M_{ii} = z_{i-1}^T I_{C_i} z_{i-1}$ and the wrench $(z_{i-1}\times h_{C_i},\ I_{C_i} z_{i-1})$ it needs for a
    /// unit acceleration of joint $i$; carried down the chain, its moment about each $o_{j-1}$ on $z_{j-1}$ is
    /// $M_{ji}$ ($j < i$).
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        // the same code twice: with the constant N (loops unrolled, no bounds checks) when every link has mass
        if self.active == N {
            self.crba(q, N)
        } else {
            self.crba(q, self.active.min(N))
        }
    }

    /// The mass matrix when links `active..N` are massless.
    #[inline(always)]
    fn crba(&self, q: &SVector<f64, N>, active: usize) -> SMatrix<f64, N, N> {
        // M does not depend on the first joint's angle (it turns the whole chain): θ_1 is not needed
        let cs = self.cos_sin(q, 1, active);
        let mut m = SMatrix::<f64, N, N>::zeros();
        let mut child = OriginInertia::default();
        for i in (0..active).rev() {
            let (j, (c, s)) = (&self.joints[i], cs[i]);
            // composite i..N about frame i-1's origin, frame i axes
            let comp = j.shift(&self.bodies[i].add(&child));
            let (mut fw, mut nw) = j.unit_wrench(&comp);
            m[(i, i)] = j.axis_dot(&nw);
            for k in (0..i).rev() {
                // into frame k+1's axes, then about frame k's origin
                let (jk, jn, (cn, sn)) = (&self.joints[k], &self.joints[k + 1], cs[k + 1]);
                fw = jn.rot(cn, sn, &fw);
                nw = jk.moment_to_parent(jn.rot(cn, sn, &nw), &fw);
                let v = jk.axis_dot(&nw);
                m[(k, i)] = v;
                m[(i, k)] = v;
            }
            if i == 0 {
                break;
            }
            // into frame i-1 axes for the parent
            child = OriginInertia {
                m: comp.m,
                h: j.rot(c, s, &comp.h),
                i: j.rot_sym(c, s, &comp.i),
            };
        }
        m
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::kinematics::DhParam;
    use approx::assert_relative_eq;
    use std::f64::consts::FRAC_PI_2;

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

    /// A 6-DOF chain with every twist and offset kind the kernels distinguish (α = 0, ±π/2 and other; p* = 0,
    /// (a, 0, 0) and other), a massless link in the middle and a massless last link.
    fn mixed_chain() -> ChainDynamics<6> {
        let mut chain = Chain::new([
            DhParam::new(0.3, 0.0, 0.0),
            DhParam::new(0.0, FRAC_PI_2, 0.0),
            DhParam::new(0.0, 0.0, 0.2),
            DhParam {
                a: 0.15,
                alpha: -FRAC_PI_2,
                d: 0.05,
                theta_offset: -0.4,
            },
            DhParam::new(0.1, 0.7, 0.0),
            DhParam::new(0.0, FRAC_PI_2, 0.12),
        ]);
        chain.base = Pose::new(Vector3::new(-0.1, 0.3, 0.8), Vector3::new(0.2, 0.4, -0.3));
        let body = |m: f64, c: [f64; 3], off: f64| Body {
            mass: m,
            com: Vector3::from(c),
            inertia: Matrix3::new(0.02, off, -off, off, 0.03, 0.5 * off, -off, 0.5 * off, 0.01),
        };
        ChainDynamics {
            chain,
            base_body: Body::ZERO,
            bodies: [
                body(2.0, [0.1, 0.02, -0.03], 0.002),
                Body::ZERO,
                body(1.5, [0.0, -0.05, 0.1], -0.001),
                body(0.8, [0.04, 0.0, 0.02], 0.0005),
                body(0.6, [-0.02, 0.03, 0.05], 0.0003),
                Body::ZERO,
            ],
        }
    }

    #[test]
    fn kernels_equal_the_world_frame_newton_euler_on_every_joint_kind() {
        let d = mixed_chain();
        let k = d.kernel();
        let b = BaseMotion {
            v: Vector3::new(0.1, -0.2, 0.3),
            a: Vector3::new(0.5, 1.0, -2.0),
            w: Vector3::new(-0.3, 0.2, 0.5),
            dw: Vector3::new(0.4, -0.6, 0.1),
        };
        for s in 0..4 {
            let q = SVector::<f64, 6>::from_fn(|i, _| (1.7 * i as f64 + s as f64).sin() * 2.0);
            let qd = SVector::<f64, 6>::from_fn(|i, _| (0.9 * i as f64 - s as f64).cos() * 1.5);
            let qdd =
                SVector::<f64, 6>::from_fn(|i, _| (2.3 * i as f64 + 0.5 * s as f64).sin() * 4.0);
            let m = d.motion(&q, &qd, &qdd, &b);
            // external wrenches on the massless middle link and on the massless tip (the kernel's tail)
            let mut ext = [Wrench::ZERO; 6];
            if s % 2 == 1 {
                ext[1] = Wrench::at_point(
                    Vector3::new(1.0, -2.0, 0.5),
                    &m.links[1].origin,
                    Vector3::zeros(),
                );
                ext[5] = Wrench::at_point(
                    Vector3::new(-3.0, 1.0, 4.0),
                    &(m.links[5].origin + Vector3::new(0.02, 0.0, 0.05)),
                    Vector3::new(0.2, -0.1, 0.3),
                );
            }
            let reference = d.rnea_motion(&m, &G, &ext).0;
            let tau = k.rnea(&q, &qd, &qdd, &b, &G, &ext);
            assert_relative_eq!(tau, reference, epsilon = 1e-12, max_relative = 1e-12);
            // M e_j = the torques of a unit acceleration of joint j from rest, without gravity
            let mass = k.mass_matrix(&q);
            let z = SVector::<f64, 6>::zeros();
            for j in 0..6 {
                let mj = d.motion(
                    &q,
                    &z,
                    &SVector::<f64, 6>::ith(j, 1.0),
                    &BaseMotion::default(),
                );
                let col = d.rnea_motion(&mj, &Vector3::zeros(), &[Wrench::ZERO; 6]).0;
                assert_relative_eq!(mass.column(j).into_owned(), col, epsilon = 1e-13);
            }
        }
    }

    #[test]
    fn rate_pass_and_its_completion_equal_the_motion() {
        let d = sample_chain();
        let base = BaseMotion {
            v: Vector3::new(0.3, -0.2, 0.1),
            a: Vector3::new(-1.0, 2.0, 0.5),
            w: Vector3::new(0.4, 0.1, -0.3),
            dw: Vector3::new(1.5, -0.7, 0.2),
        };
        for k in 0..5 {
            let (q, qd, qdd) = state(0.37 * k as f64);
            let pose = d.chain.base;
            let frames = d.chain.forward_from(&pose, &q);
            let reference = d.motion_with_frames(&pose, frames, &qd, &qdd, &base);
            // at q̈ = 0 the pass is the motion's
            let rest = d.motion_with_frames(&pose, frames, &qd, &SVector::zeros(), &base);
            let pass = d.rate_pass(&pose, &frames, &qd, &base);
            let mut got = rest;
            d.motion_with_rate_pass_into(&pose, &frames, &pass, &qdd, &base, &mut got);
            for i in 0..5 {
                let (r, g, z) = (&reference.links[i], &got.links[i], &rest.links[i]);
                assert_eq!((pass.w[i], pass.v[i]), (z.w, z.v_origin));
                assert_relative_eq!(pass.dw[i], z.dw, epsilon = 1e-13);
                assert_relative_eq!(pass.a[i], z.a_origin, epsilon = 1e-13);
                assert_eq!(
                    (g.rotation, g.origin, g.w, g.v_com),
                    (r.rotation, r.origin, r.w, r.v_com)
                );
                assert_relative_eq!(g.dw, r.dw, epsilon = 1e-13);
                assert_relative_eq!(g.a_origin, r.a_origin, epsilon = 1e-13);
                assert_relative_eq!(g.a_com, r.a_com, epsilon = 1e-13);
            }
            assert_eq!(got.base, reference.base);
            assert_eq!(got.frames, reference.frames);
        }
    }

    #[test]
    fn a_massless_body_needs_no_wrench() {
        let d = mixed_chain();
        let (q, qd, qdd) = (
            SVector::<f64, 6>::from_fn(|i, _| 0.3 * i as f64 - 0.5),
            SVector::<f64, 6>::from_fn(|i, _| 1.0 - 0.2 * i as f64),
            SVector::<f64, 6>::from_fn(|i, _| 0.7 * i as f64),
        );
        let m = d.motion(&q, &qd, &qdd, &BaseMotion::default());
        assert_eq!(
            body_inertial_wrench(&Body::ZERO, &m.links[1], &G),
            Wrench::ZERO
        );
        // a point mass or a massless body with inertia is not skipped
        let point = Body::new(0.5, Vector3::new(0.1, 0.0, 0.0), Vector3::zeros());
        let flywheel = Body::new(0.0, Vector3::zeros(), Vector3::new(0.1, 0.1, 0.2));
        for b in [point, flywheel] {
            assert_ne!(body_inertial_wrench(&b, &m.links[1], &G), Wrench::ZERO);
        }
    }

    #[test]
    fn kernel_sin_cos_is_within_round_off_of_the_library() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        };
        for i in -200_000..=200_000 {
            check(i as f64 * 2.5e-4); // ±50 rad, every quadrant boundary region
        }
        for k in -40..=40 {
            let x = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [0.0, 1e-12, -1e-12, 1e-6, -1e-6] {
                check(x + d);
            }
        }
        for x in [0.0, -0.0, 1e-300, 3.0e4, -9.9e4, 1e5, 2e5, 1e10] {
            check(x);
        }
        assert!(worst <= 3e-16, "largest difference {worst:e}");
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }
}
