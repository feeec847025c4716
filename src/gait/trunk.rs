//! The trunk motion of Kim & Kim sec. 3: the ZMP equation (3.1) written for the two trunk joints (3.2)–(3.5) and
//! the boundary-value problem with the periodic condition (3.6), solved without linearisation.
//!
//! At each instant the prescribed motion of the legs and the hip gives a known wrench
//! $W_k = \sum_{\text{legs, hip}}\big(m(\ddot r - g),\ r\times m(\ddot r-g) + \dot{(I\omega)}\big)$; the trunk adds
//! $W_T(q_T,\dot q_T,\ddot q_T)$, affine in $\ddot q_T$. The ZMP condition — zero horizontal moment of
//! $W_k+W_T$ about the desired ZMP $p(t)$ — is the pair of equations $K_1(q_T)\ddot q_T + K_2(q_T,\dot q_T) = \phi$
//! of (3.5). The trunk is a two-joint chain on the moving frame {T0}; $K_1$ and $K_2$ come from a classical
//! Newton–Euler recursion of its two links reduced to that horizontal moment (`zmp_terms`), keeping every
//! nonlinear term; the shared spatial pass of [`crate::dynamics`]
//! ([`crate::dynamics::PreparedChain::link_wrench`], the links' wrench with the joint accelerations left open)
//! gives the same terms (tested) and the derivatives, and [`trunk_motion`] and the chain's classical
//! Newton–Euler code are the independent route the tests compare both with.
//!
//! The ODE is integrated by classical RK4 on the sampling grid; the boundary-value problem is solved by multiple
//! shooting (one shooting segment per walking segment, split to at most 0.1 s, since the trunk equation is
//! unstable forward in time) with a damped Newton method, started from the same problem solved on a grid about
//! fifteen times coarser that steps to every kink of the known terms (where a phase of the plan ends), and
//! finished by chord steps with that grid's factorised Jacobian ([`solve_bvp`]); the shooting Jacobian of a walk from standing to standing is factorised as the band matrix it is. The Jacobian of each segment's flow is the exact
//! derivative of the discrete RK4 map: the variational equation $\dot\Phi = A\Phi$ is stepped with the same
//! stages as the state, with $A = \partial f/\partial x$ at every stage state. $A$'s lower rows
//! $\partial\ddot q_T/\partial x = -K_1^{-1}\,\partial(\text{residual})/\partial x$ come from the exact
//! derivatives of that pass ([`crate::dynamics::LinkWrench::state_derivatives`], kept beside it in `dynamics::derivatives` as
//! Pinocchio keeps its RNEA derivatives).

use super::error::{GaitError, Result};
use super::par;
use super::reuse::Pool;
use crate::dynamics::{
    body_inertial_wrench, chain_body_motion, Body, ChainDynamics, ChainMotion, Motion,
    PreparedChain, Wrench,
};
use crate::gait::plan::FrameState;
use crate::kinematics::Pose;
use nalgebra::{
    DMatrix, DVector, Matrix2, Matrix2x3, Matrix2x4, Matrix3, Matrix4, Point3, Vector2, Vector3,
    Vector4,
};

/// What the trunk equation needs at one instant.
#[derive(Clone, Copy, Debug)]
pub struct TrunkContext {
    /// Time (s).
    pub t: f64,
    /// Hip frame (TB) motion.
    pub hip: FrameState,
    /// Known wrench of legs and hip (about the world origin) under the gravity it was computed with.
    pub known: Wrench,
    /// Mass of legs and hip (kg) and its first moment Σ m c (kg·m), to re-weigh `known` under another
    /// gravity ([`TrunkContext::with_gravity`]).
    pub mass: (f64, Vector3<f64>),
    /// Desired ZMP on the ground (m).
    pub zmp: (f64, f64),
}

impl TrunkContext {
    /// The same instant with the known wrench under gravity `to` instead of `from`: the weight wrench
    /// $(-m g,\ -\sum m c \times g)$ is linear in $g$.
    pub fn with_gravity(&self, from: &Vector3<f64>, to: &Vector3<f64>) -> TrunkContext {
        let dg = to - from;
        let (m, h) = self.mass;
        let mut c = *self;
        c.known.force -= m * dg;
        c.known.moment -= h.cross(&dg);
        c
    }
}

/// Horizontal moment about the ZMP point.
#[inline]
fn zmp_residual(w: &Wrench, zmp: (f64, f64)) -> Vector2<f64> {
    let m = w.moment_about(&Point3::new(zmp.0, zmp.1, 0.0));
    Vector2::new(m.x, m.y)
}

/// Motion of the trunk part carried by the hip frame `hip` (TB); the chain's base pose is {T0} in TB.
pub fn trunk_motion(
    trunk: &ChainDynamics<2>,
    hip: &FrameState,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    qdd: &Vector2<f64>,
) -> ChainMotion<2> {
    let t0 = hip.then(&trunk.chain.base);
    trunk.motion_from(&t0.pose, q, qd, qdd, &t0.base_motion())
}

/// The trunk chain the trunk equation integrates (constant over a solve).
#[derive(Clone, Debug)]
struct TrunkModel {
    /// {T0} in TB.
    base: Pose,
    /// The chain's base body (on {T0}); it moves with the hip.
    base_body: Body,
    /// The two links, prepared for the Newton–Euler pass (the derivatives of the trunk equation).
    links: PreparedChain<2>,
    /// The two links' DH constants `(a, d, sin α, cos α, θ₀)` (the ZMP residual, [`zmp_terms`]).
    joints: [(f64, f64, f64, f64, f64); 2],
    /// The two links' bodies.
    bodies: [Body; 2],
    /// $I_k R_k^T z_{k-1}$: link k's inertia (own axes) applied to its joint axis, which is
    /// $(0, \sin\alpha_k, \cos\alpha_k)$ in link k's frame.
    inertia_axis: [Vector3<f64>; 2],
    /// Whether the first link has a mass or an inertia ([`zmp_terms`] skips it otherwise).
    first_link_massive: bool,
}

impl TrunkModel {
    fn new(trunk: &ChainDynamics<2>) -> Self {
        let joints = std::array::from_fn(|k| {
            let j = &trunk.chain.joints[k];
            let (sa, ca) = j.alpha.sin_cos();
            (j.a, j.d, sa, ca, j.theta_offset)
        });
        let bodies = trunk.bodies;
        let inertia_axis = std::array::from_fn(|k| {
            let (_, _, sa, ca, _) = joints[k];
            bodies[k].inertia * Vector3::new(0.0, sa, ca)
        });
        Self {
            base: trunk.chain.base,
            base_body: trunk.base_body,
            links: trunk.prepare(),
            joints,
            bodies,
            inertia_axis,
            first_link_massive: bodies[0].mass != 0.0 || bodies[0].inertia != Matrix3::zeros(),
        }
    }

    /// Sine and cosine of the two DH angles $\theta_k = q_k + \theta_{0,k}$ at state `x`.
    #[inline(always)]
    fn angles(&self, x: &TrunkState) -> Angles {
        [
            (x[0] + self.joints[0].4).sin_cos(),
            (x[1] + self.joints[1].4).sin_cos(),
        ]
    }

    /// [`TrunkModel::angles`] at `y`, from those at a nearby state `x`: $\theta + \delta$ by the addition
    /// theorem with the Taylor series of $\sin\delta$ and $\cos\delta - 1$ to $\delta^7$ and $\delta^8$
    /// (the remainder below 1e-16 relative for $|\delta| \le$ [`SHIFT_LIMIT`]; farther, `sin_cos` of the sum).
    /// An RK4 step's stages differ from its start by $h/2\,\dot q$ or $h\,\dot q$, a few mrad: one `sin_cos`
    /// per joint and step instead of four.
    #[inline(always)]
    fn angles_near(&self, at_x: &Angles, x: &TrunkState, y: &TrunkState) -> Angles {
        std::array::from_fn(|k| {
            let d = y[k] - x[k];
            if d.abs() > SHIFT_LIMIT {
                return (y[k] + self.joints[k].4).sin_cos();
            }
            let (s, c) = at_x[k];
            let d2 = d * d;
            let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
            let cm1 = -0.5 * d2 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
            (s + (s * cm1 + c * sd), c + (c * cm1 - s * sd))
        })
    }

    /// Rotation and translation of link k's DH transform at the DH angle with sine and cosine `(st, ct)`.
    #[inline(always)]
    fn joint(&self, k: usize, (st, ct): (f64, f64)) -> (Matrix3<f64>, Vector3<f64>) {
        let (a, d, sa, ca, _) = self.joints[k];
        (
            Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            Vector3::new(a * ct, a * st, d),
        )
    }
}

/// Sine and cosine of the trunk's two DH angles.
type Angles = [(f64, f64); 2];

/// Largest angle step (rad) taken by the series of [`TrunkModel::angles_near`].
const SHIFT_LIMIT: f64 = 0.05;

/// The trunk-independent part of the trunk equation at one instant that the state derivative reads
/// ([`zmp_terms`]), in {T0}'s own axes: 168 bytes, which the RK4 passes stream ([`Frames`]).
#[derive(Clone, Copy, Debug)]
struct ZmpFrame {
    /// Time (s), for error messages.
    t: f64,
    /// Angular velocity and acceleration of {T0}, and the acceleration of its origin minus gravity, in {T0}'s
    /// axes.
    w: Vector3<f64>,
    dw: Vector3<f64>,
    a: Vector3<f64>,
    /// {T0}'s origin seen from the desired ZMP, in {T0}'s axes.
    r: Vector3<f64>,
    /// The first two rows of {T0}'s rotation: the world x and y components of a vector in {T0}'s axes.
    horizontal: Matrix2x3<f64>,
    /// Horizontal moment about the desired ZMP of the known wrench and of the chain's base body (N·m).
    rk: Vector2<f64>,
}

/// The rest of the trunk-independent values at one instant, in world axes: what the spatial pass of the
/// derivatives ([`accel_jacobian`]) and the search for kinks ([`kinks`]) read.
#[derive(Clone, Copy, Debug)]
struct SpatialFrame {
    /// World pose of {T0}.
    pose: Pose,
    /// Spatial velocity and acceleration of {T0}, gravity included ([`Motion::acceleration_of`]).
    v0: Motion,
    a0: Motion,
    /// Acceleration of {T0}'s origin minus gravity.
    ao0: Vector3<f64>,
    /// Desired ZMP on the ground (m).
    zmp: (f64, f64),
}

/// Both parts of the trunk-independent values at the instant of `ctx`.
fn frame(m: &TrunkModel, ctx: &TrunkContext, g: &Vector3<f64>) -> (ZmpFrame, SpatialFrame) {
    let t0 = ctx.hip.then(&m.base);
    let mut known = ctx.known;
    let base_body = &m.base_body;
    if base_body.mass != 0.0 || base_body.inertia != Matrix3::zeros() {
        let bm = chain_body_motion(base_body, &t0.pose, &t0.base_motion());
        known += body_inertial_wrench(base_body, &bm, g);
    }
    let r0 = t0.pose.rotation.matrix();
    let o0 = t0.pose.translation.vector;
    let ao0 = t0.a - g;
    let p = Vector3::new(ctx.zmp.0, ctx.zmp.1, 0.0);
    let z = ZmpFrame {
        t: ctx.t,
        w: r0.tr_mul(&t0.w),
        dw: r0.tr_mul(&t0.dw),
        a: r0.tr_mul(&ao0),
        r: r0.tr_mul(&(o0 - p)),
        horizontal: r0.fixed_rows::<2>(0).into_owned(),
        rk: zmp_residual(&known, ctx.zmp),
    };
    let s = SpatialFrame {
        pose: t0.pose,
        v0: Motion::velocity_of(&t0),
        a0: Motion::acceleration_of(&t0, g),
        ao0,
        zmp: ctx.zmp,
    };
    (z, s)
}

/// The trunk-independent values on a grid of instants, each point's [`ZmpFrame`] first: the RK4 passes without
/// the derivative read only that (168 of the point's 400 bytes). Its buffer comes from and goes back to
/// [`FRAMES`], for the next solve ([`super::reuse`]).
#[derive(Clone, Debug, Default)]
struct Frames(Vec<(ZmpFrame, SpatialFrame)>);

/// The buffers of [`Frames`] kept between solves.
static FRAMES: Pool<(ZmpFrame, SpatialFrame)> = Pool::new();

impl Drop for Frames {
    fn drop(&mut self) {
        FRAMES.give(std::mem::take(&mut self.0));
    }
}

impl Frames {
    fn with_capacity(capacity: usize) -> Self {
        Self(FRAMES.take_empty(capacity))
    }

    /// `len` points whose values are to be set before they are read (a kept buffer's are left in place, a new
    /// one's are `fill`).
    fn with_len(len: usize, fill: (ZmpFrame, SpatialFrame)) -> Self {
        Self(FRAMES.take(len, fill))
    }

    fn len(&self) -> usize {
        self.0.len()
    }

    /// The state derivative's part of point `i`.
    #[inline(always)]
    fn zmp(&self, i: usize) -> &ZmpFrame {
        &self.0[i].0
    }

    /// The spatial part of point `i`.
    #[inline(always)]
    fn spatial(&self, i: usize) -> &SpatialFrame {
        &self.0[i].1
    }

    /// Appends the instant of `ctx`.
    fn push(&mut self, m: &TrunkModel, ctx: &TrunkContext, g: &Vector3<f64>) {
        self.0.push(frame(m, ctx, g));
    }
}

impl FromIterator<(ZmpFrame, SpatialFrame)> for Frames {
    fn from_iter<I: IntoIterator<Item = (ZmpFrame, SpatialFrame)>>(iter: I) -> Self {
        Self(iter.into_iter().collect())
    }
}

/// The trunk links' inertial wrench (minus weight) as the horizontal moment about the desired ZMP,
/// $K_1\ddot q_T + K_2$ of (3.5): returns $(K_1, K_2)$.
///
/// Only what that moment needs, by the classical Newton–Euler recursion of the two links in {T0}'s axes (where
/// the first joint's axis is $z_0 = e_z$ and its origin $o_0 = 0$): the links' angular velocities and
/// accelerations, the accelerations of their centres of mass (through the joint origins $o_0$ and $o_1$, which
/// lie on the joint axes), and each link's moment about its centre of mass
/// $R(I R^T\dot\omega) + \omega\times R(I R^T\omega)$ with the inertia in the link's own axes. The
/// $\ddot q_T$ columns are $\partial\dot\omega/\partial\ddot q_j = z_{j-1}$ and
/// $\partial a_c/\partial\ddot q_j = z_{j-1}\times(c - o_{j-1})$; $R_k^T z_{k-1}$ is a constant of the
/// link ([`TrunkModel::inertia_axis`]). The moment about the desired ZMP $p$ of the links' wrench
/// $(F, M_c)$ is $R_0\big(\sum (c + r)\times F + M_c\big)$ with $r = R_0^T(o_0 - p)$
/// ([`ZmpFrame::r`]); its horizontal part takes the first two rows of $R_0$ only. A link without mass and
/// inertia (the biped's first trunk link) is skipped. The same quantity as the spatial pass
/// [`PreparedChain::link_wrench`] (tested against it) with fewer operations: no spatial inertias
/// $R I R^T$, no momenta, no world axes.
#[inline(always)]
fn zmp_terms(
    m: &TrunkModel,
    f: &ZmpFrame,
    x: &TrunkState,
    angles: &Angles,
) -> (Matrix2<f64>, Vector2<f64>) {
    let (r1, o1) = m.joint(0, angles[0]);
    let (rj2, tj2) = m.joint(1, angles[1]);
    let o2 = o1 + r1 * tj2;
    let r2 = r1 * rj2;
    let z1 = r1.column(2).into_owned();
    let [b1, b2] = &m.bodies;
    let c2 = o2 + r2 * b2.com;
    let (qd1, qd2) = (x[2], x[3]);
    // angular velocities, and angular accelerations at zero joint accelerations (ω₀ × e_z = (ω_y, −ω_x, 0))
    let w1 = Vector3::new(f.w.x, f.w.y, f.w.z + qd1);
    let dw1 = Vector3::new(f.dw.x + f.w.y * qd1, f.dw.y - f.w.x * qd1, f.dw.z);
    let w2 = w1 + z1 * qd2;
    let dw2 = dw1 + w1.cross(&z1) * qd2;
    // accelerations (minus gravity) of o1 and of the centres of mass at zero joint accelerations
    let ao1 = f.a + dw1.cross(&o1) + w1.cross(&w1.cross(&o1));
    let d2 = c2 - o1;
    let a2 = ao1 + dw2.cross(&d2) + w2.cross(&w2.cross(&d2));
    // moments about the centres of mass, in the links' own axes then turned to {T0}'s
    let about_com = |r: &Matrix3<f64>, b: &Body, w: &Vector3<f64>, dw: &Vector3<f64>| {
        let (lw, ldw) = (r.tr_mul(w), r.tr_mul(dw));
        r * (b.inertia * ldw + lw.cross(&(b.inertia * lw)))
    };
    // e_z × v = (−v_y, v_x, 0); R₂ᵀ e_z is R₂'s last row
    let ez_cross = |v: &Vector3<f64>| Vector3::new(-v.y, v.x, 0.0);
    let p2 = c2 + f.r;
    let r2t_ez = Vector3::new(r2[(2, 0)], r2[(2, 1)], r2[(2, 2)]);
    let mut bias = about_com(&r2, b2, &w2, &dw2) + p2.cross(&(b2.mass * a2));
    let mut col1 = r2 * (b2.inertia * r2t_ez) + p2.cross(&(b2.mass * ez_cross(&c2)));
    let col2 = r2 * m.inertia_axis[1] + p2.cross(&(b2.mass * z1.cross(&d2)));
    if m.first_link_massive {
        let c1 = o1 + r1 * b1.com;
        let a1 = f.a + dw1.cross(&c1) + w1.cross(&w1.cross(&c1));
        let p1 = c1 + f.r;
        bias += about_com(&r1, b1, &w1, &dw1) + p1.cross(&(b1.mass * a1));
        col1 += r1 * m.inertia_axis[0] + p1.cross(&(b1.mass * ez_cross(&c1)));
    }
    let hz = &f.horizontal;
    let (k1c1, k1c2) = (hz * col1, hz * col2);
    (Matrix2::new(k1c1.x, k1c2.x, k1c1.y, k1c2.y), hz * bias)
}

/// Trunk accelerations from (3.5) at state `x`, and $K_1^{-1}$.
///
/// The horizontal moment about the desired ZMP of the trunk links' wrench is $K_1\ddot q_T + K_2$
/// ([`zmp_terms`]), so (3.5) is the 2×2 solve $\ddot q_T = -K_1^{-1}(K_2 + r_k)$.
#[inline(always)]
fn accel(
    m: &TrunkModel,
    f: &ZmpFrame,
    x: &TrunkState,
    angles: &Angles,
) -> Result<(Vector2<f64>, Matrix2<f64>)> {
    let (k1, bias) = zmp_terms(m, f, x, angles);
    let r0 = f.rk + bias;
    let det = k1.determinant();
    let scale = k1.norm_squared();
    if det.is_nan() || det.abs() <= 1e-10 * scale || !det.is_finite() {
        return Err(GaitError::TrunkSingular { time: f.t, det });
    }
    let k1inv = Matrix2::new(k1[(1, 1)], -k1[(0, 1)], -k1[(1, 0)], k1[(0, 0)]) / det;
    Ok((-(k1inv * r0), k1inv))
}

/// The derivative $\partial\ddot q_T/\partial(q_T,\dot q_T)$ (2×4) of [`accel`]'s accelerations `qdd` at
/// state `x` ($K_1^{-1}$ = `k1inv`), from the exact state derivatives of the spatial Newton–Euler pass
/// ([`crate::dynamics::LinkWrench`]): $-K_1^{-1}\,\partial(\text{residual})/\partial x$ at the solution.
fn accel_jacobian(
    m: &TrunkModel,
    f: &SpatialFrame,
    x: &TrunkState,
    qdd: &Vector2<f64>,
    k1inv: &Matrix2<f64>,
) -> Matrix2x4<f64> {
    let lw = m.links.link_wrench(
        &f.pose,
        &Vector2::new(x[0], x[1]),
        &Vector2::new(x[2], x[3]),
        &f.v0,
        &f.a0,
    );
    let horizontal = |w: &Wrench| zmp_residual(w, f.zmp);
    let (d_q, d_qd) = lw.state_derivatives(qdd);
    let d = Matrix2x4::from_columns(&[
        horizontal(&d_q[0]),
        horizontal(&d_q[1]),
        horizontal(&d_qd[0]),
        horizontal(&d_qd[1]),
    ]);
    -(k1inv * d)
}

/// Trunk accelerations that keep the ZMP on plan, from (3.5).
pub fn trunk_qdd(
    trunk: &ChainDynamics<2>,
    ctx: &TrunkContext,
    gravity: &Vector3<f64>,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
) -> Result<Vector2<f64>> {
    let m = TrunkModel::new(trunk);
    let x = TrunkState::new(q.x, q.y, qd.x, qd.y);
    Ok(accel(&m, &frame(&m, ctx, gravity).0, &x, &m.angles(&x))?.0)
}

/// [`trunk_qdd`] and its derivative $\partial\ddot q_T/\partial(q_T,\dot q_T)$ (2×4, columns q1, q2, q̇1, q̇2).
pub fn trunk_qdd_jacobian(
    trunk: &ChainDynamics<2>,
    ctx: &TrunkContext,
    gravity: &Vector3<f64>,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
) -> Result<(Vector2<f64>, Matrix2x4<f64>)> {
    let m = TrunkModel::new(trunk);
    let x = TrunkState::new(q.x, q.y, qd.x, qd.y);
    let (z, s) = frame(&m, ctx, gravity);
    let (qdd, k1inv) = accel(&m, &z, &x, &m.angles(&x))?;
    Ok((qdd, accel_jacobian(&m, &s, &x, &qdd, &k1inv)))
}

/// Trunk state (q1, q2, q̇1, q̇2).
pub type TrunkState = Vector4<f64>;

/// State derivative at `x` (DH angles' sines and cosines `angles`).
#[inline(always)]
fn rate(m: &TrunkModel, f: &ZmpFrame, x: &TrunkState, angles: &Angles) -> Result<TrunkState> {
    let (qdd, _) = accel(m, f, x, angles)?;
    Ok(TrunkState::new(x[2], x[3], qdd.x, qdd.y))
}

/// State derivative at `x` and $A\,M$ for $A = \partial f/\partial x$ (upper rows: the rate rows of `mm`).
#[inline]
fn rate_and_variation(
    m: &TrunkModel,
    (z, s): (&ZmpFrame, &SpatialFrame),
    x: &TrunkState,
    angles: &Angles,
    mm: &Matrix4<f64>,
) -> Result<(TrunkState, Matrix4<f64>)> {
    let (qdd, k1inv) = accel(m, z, x, angles)?;
    let lower = accel_jacobian(m, s, x, &qdd, &k1inv) * mm;
    let mut am = Matrix4::zeros();
    am.fixed_rows_mut::<2>(0).copy_from(&mm.fixed_rows::<2>(2));
    am.fixed_rows_mut::<2>(2).copy_from(&lower);
    Ok((TrunkState::new(x[2], x[3], qdd.x, qdd.y), am))
}

fn runaway() -> GaitError {
    GaitError::TrunkNoConvergence {
        residual: f64::INFINITY,
        iterations: 0,
    }
}

/// Where a flow writes the state and the accelerations of every sample it passes.
struct Record<'a> {
    states: &'a mut [TrunkState],
    qdd: &'a mut [Vector2<f64>],
}

/// RK4 flow over samples `i0..i1` on the half-sample grid `frames` (`frames[2i]` at sample i, `frames[2i+1]`
/// halfway). With `phi`, also the flow's derivative ∂x(i1)/∂x(i0) of the discrete map (stepped with the same
/// stages). With `rec`, stores x and q̈ at samples `i0..i1` into `rec[..i1-i0]` and x(i1) into
/// `rec.states[i1-i0]` when `rec.states` is that long.
#[allow(clippy::too_many_arguments)]
fn flow(
    m: &TrunkModel,
    frames: &Frames,
    h: f64,
    i0: usize,
    i1: usize,
    x0: TrunkState,
    phi: Option<&mut Matrix4<f64>>,
    rec: Option<Record<'_>>,
) -> Result<TrunkState> {
    flow_with(m, frames, |_| h, |j| j, i0, i1, x0, phi, rec)
}

/// [`flow`] with step `i` of length `step(i)` (s) and the points of `frames` at `point(2i)` (its start),
/// `point(2i + 1)` (its middle) and `point(2i + 2)` (its end).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn flow_with(
    m: &TrunkModel,
    frames: &Frames,
    step: impl Fn(usize) -> f64,
    point: impl Fn(usize) -> usize,
    i0: usize,
    i1: usize,
    x0: TrunkState,
    mut phi: Option<&mut Matrix4<f64>>,
    mut rec: Option<Record<'_>>,
) -> Result<TrunkState> {
    let mut x = x0;
    let finite =
        |x: &TrunkState| x.iter().all(|v| v.is_finite()) && x[0].abs() <= 1e3 && x[1].abs() <= 1e3;
    for i in i0..i1 {
        let h = step(i);
        let (p0, pm, p1) = (point(2 * i), point(2 * i + 1), point(2 * i + 2));
        let (f0, fm, f1) = (frames.zmp(p0), frames.zmp(pm), frames.zmp(p1));
        // the stages' angles from those at the step's start ([`TrunkModel::angles_near`])
        let a1 = m.angles(&x);
        let y2 = |k1: &TrunkState| x + 0.5 * h * k1;
        match phi.as_deref_mut() {
            None => {
                let k1 = rate(m, f0, &x, &a1)?;
                if let Some(r) = rec.as_mut() {
                    r.states[i - i0] = x;
                    r.qdd[i - i0] = Vector2::new(k1[2], k1[3]);
                }
                let x2 = y2(&k1);
                let k2 = rate(m, fm, &x2, &m.angles_near(&a1, &x, &x2))?;
                let x3 = x + 0.5 * h * k2;
                let k3 = rate(m, fm, &x3, &m.angles_near(&a1, &x, &x3))?;
                let x4 = x + h * k3;
                let k4 = rate(m, f1, &x4, &m.angles_near(&a1, &x, &x4))?;
                x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            }
            Some(p) => {
                let (s0, sm, s1) = (frames.spatial(p0), frames.spatial(pm), frames.spatial(p1));
                let (k1, v1) = rate_and_variation(m, (f0, s0), &x, &a1, p)?;
                if let Some(r) = rec.as_mut() {
                    r.states[i - i0] = x;
                    r.qdd[i - i0] = Vector2::new(k1[2], k1[3]);
                }
                let x2 = y2(&k1);
                let a2 = m.angles_near(&a1, &x, &x2);
                let (k2, v2) = rate_and_variation(m, (fm, sm), &x2, &a2, &(*p + 0.5 * h * v1))?;
                let x3 = x + 0.5 * h * k2;
                let a3 = m.angles_near(&a1, &x, &x3);
                let (k3, v3) = rate_and_variation(m, (fm, sm), &x3, &a3, &(*p + 0.5 * h * v2))?;
                let x4 = x + h * k3;
                let a4 = m.angles_near(&a1, &x, &x4);
                let (k4, v4) = rate_and_variation(m, (f1, s1), &x4, &a4, &(*p + h * v3))?;
                x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                *p += h / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
            }
        }
        if !finite(&x) {
            return Err(runaway());
        }
    }
    if let Some(r) = rec.as_mut().filter(|r| r.states.len() > i1 - i0) {
        r.states[i1 - i0] = x;
    }
    Ok(x)
}

#[allow(clippy::too_many_arguments)]
/// Integrates the trunk ODE by RK4 from sample `i0` to `i1` on a grid of contexts at half-sample spacing
/// (`ctx[2i]` at sample i, `ctx[2i+1]` halfway), storing every sample's state in `out` when given.
pub fn integrate(
    trunk: &ChainDynamics<2>,
    ctx: &[TrunkContext],
    g: &Vector3<f64>,
    h: f64,
    i0: usize,
    i1: usize,
    x0: TrunkState,
    out: Option<&mut Vec<TrunkState>>,
) -> Result<TrunkState> {
    let m = TrunkModel::new(trunk);
    let frames: Frames = ctx[2 * i0..=2 * i1]
        .iter()
        .map(|c| frame(&m, c, g))
        .collect();
    let steps = i1 - i0;
    match out {
        None => flow(&m, &frames, h, 0, steps, x0, None, None),
        Some(o) => {
            let mut states = vec![TrunkState::zeros(); steps + 1];
            let mut qdd = vec![Vector2::zeros(); steps];
            let rec = Record {
                states: &mut states,
                qdd: &mut qdd,
            };
            let x = flow(&m, &frames, h, 0, steps, x0, None, Some(rec))?;
            o.extend(states);
            Ok(x)
        }
    }
}

/// Boundary conditions of the trunk BVP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrunkBoundary {
    /// x(T) = x(0).
    Periodic,
    /// q̇(0) = q̇(T) = 0.
    RestToRest,
}

/// Solution of the trunk BVP.
#[derive(Clone, Debug)]
pub struct TrunkSolution {
    /// State at every sample.
    pub states: Vec<TrunkState>,
    /// Trunk accelerations q̈_T at every sample (rad/s²), from (3.5) at `states`.
    pub accelerations: Vec<Vector2<f64>>,
    /// Newton iterations.
    pub iterations: usize,
    /// Norm of the boundary residual: |x(T) − x(0)| (periodic) or |(q̇(0), q̇(T))| (rest to rest).
    pub boundary_residual: f64,
    /// Converged shooting-node states (an initial guess for a neighbouring problem).
    pub nodes: DVector<f64>,
}

/// Below this residual norm a Newton trial point is evaluated without the Jacobian, and the step from it is
/// first tried as a chord step with the Jacobian of the point before ([`Shooting::newton`]). Newton converges
/// quadratically here (measured |r₊|/|r|² ≤ 0.06 on the three experiments), so that Jacobian is off by
/// ≲ 0.06·3e-3 relative: the chord step still gains three or more digits, and as the coarse grid's last
/// factorisation it serves the chord on the sample grid as well as the Jacobian at the solution would (the two
/// grids' Jacobians differ by ≈ 3e-4 relative).
const PLAIN_TRIAL_BELOW: f64 = 3e-3;

/// Fewest RK4 steps of shooting segments given to a part of their own in one residual evaluation ([`par`]):
/// about 15 µs of work without the Jacobian, what handing a part to another thread costs. (400 left the
/// coarse grid's evaluations on one thread and made the default walk's solve 1.5–2.5 ms slower.)
const MIN_STEPS_PER_THREAD: usize = 32;

/// Newton tolerance on the norm of the shooting residual.
const TOLERANCE: f64 = 1e-11;

/// Largest number of Newton iterations.
const MAX_ITERATIONS: usize = 30;

/// Residual, optional Jacobian and the sample states of one evaluation of the shooting equations.
struct Shot {
    r: DVector<f64>,
    jac: Option<DMatrix<f64>>,
    states: Vec<TrunkState>,
    qdd: Vec<Vector2<f64>>,
}

/// The buffers of [`Shot`]s and of the shooting Jacobians and their band factors, kept between solves
/// ([`super::reuse`]).
static STATES: Pool<TrunkState> = Pool::new();
static ACCELERATIONS: Pool<Vector2<f64>> = Pool::new();
static MATRICES: Pool<f64> = Pool::new();

/// A `rows` × `cols` matrix on a kept buffer, to be written before it is read.
fn kept_matrix(rows: usize, cols: usize) -> DMatrix<f64> {
    DMatrix::from_vec(rows, cols, MATRICES.take(rows * cols, 0.0))
}

/// Frees the buffers this module keeps ([`super::release_buffers`]).
pub(crate) fn release_buffers() {
    FRAMES.release();
    STATES.release();
    ACCELERATIONS.release();
    MATRICES.release();
}

impl Drop for Shot {
    fn drop(&mut self) {
        STATES.give(std::mem::take(&mut self.states));
        ACCELERATIONS.give(std::mem::take(&mut self.qdd));
        if let Some(j) = self.jac.take() {
            MATRICES.give(j.data.into());
        }
    }
}

impl TrunkSolution {
    /// Gives the solution's buffers back for the next solve ([`super::reuse`]) once they are no longer needed.
    pub(crate) fn recycle(self) {
        STATES.give(self.states);
        ACCELERATIONS.give(self.accelerations);
    }
}

/// The multiple-shooting equations of one trunk BVP.
struct Shooting<'a> {
    model: TrunkModel,
    /// The sample grid's points.
    frames: &'a Frames,
    h: f64,
    /// A grid of whole samples, its sample indices; `None`: the sample grid itself.
    on: Option<&'a [usize]>,
    starts: &'a [usize],
    ends: Vec<usize>,
    n: usize,
    boundary: TrunkBoundary,
    dim: usize,
}

impl Shooting<'_> {
    fn block(&self, x: &DVector<f64>, k: usize) -> TrunkState {
        let k = match self.boundary {
            TrunkBoundary::Periodic => k % self.starts.len(),
            TrunkBoundary::RestToRest => k,
        };
        TrunkState::new(x[4 * k], x[4 * k + 1], x[4 * k + 2], x[4 * k + 3])
    }

    fn new_shot(&self) -> Shot {
        Shot {
            r: DVector::zeros(self.dim),
            jac: None,
            // every sample is written by each evaluation
            states: STATES.take(self.n + 1, TrunkState::zeros()),
            qdd: ACCELERATIONS.take(self.n + 1, Vector2::zeros()),
        }
    }

    /// The flow of segment `k` from node state `x0`: its end state and, `with_jac`, its derivative
    /// ∂x(end)/∂x0. Writes the segment's samples into `rec` (states from its start, the end state too when
    /// `rec.states` reaches it).
    fn segment(
        &self,
        k: usize,
        x0: TrunkState,
        with_jac: bool,
        rec: Record<'_>,
    ) -> Result<(TrunkState, Matrix4<f64>)> {
        let (i0, i1) = (self.starts[k], self.ends[k]);
        let mut phi = Matrix4::identity();
        let phi_arg = with_jac.then_some(&mut phi);
        let end = match &self.on {
            None => flow(
                &self.model,
                self.frames,
                self.h,
                i0,
                i1,
                x0,
                phi_arg,
                Some(rec),
            ),
            // step i from sample grid[i] to grid[i + 1], its middle at half-sample grid[i] + grid[i + 1]
            Some(grid) => flow_with(
                &self.model,
                self.frames,
                |i| (grid[i + 1] - grid[i]) as f64 * self.h,
                |j| grid[j / 2] + grid[j.div_ceil(2)],
                i0,
                i1,
                x0,
                phi_arg,
                Some(rec),
            ),
        }?;
        Ok((end, phi))
    }

    /// Evaluates the residual at the nodes `x` into `out` (and its Jacobian when `with_jac`).
    ///
    /// The segments' flows are independent: they run over threads in contiguous groups of about equal numbers
    /// of steps ([`par`]), each group writing its own run of samples; segment k writes samples i0..=i1 and the
    /// next one overwrites i1 with its node, within a group and across groups alike.
    fn eval(&self, x: &DVector<f64>, with_jac: bool, out: &mut Shot) -> Result<()> {
        let s = self.starts.len();
        let dim = self.dim;
        let mut jac = if with_jac {
            let mut j = out.jac.take().unwrap_or_else(|| kept_matrix(dim, dim));
            j.fill(0.0);
            Some(j)
        } else {
            None
        };
        let steps: Vec<usize> = (0..s).map(|k| self.ends[k] - self.starts[k]).collect();
        let groups = par::split_weighted(&steps, par::threads(), MIN_STEPS_PER_THREAD);
        // each group's run of samples: from its first segment's start to the next group's (to the end, n
        // included, for the last)
        let mut work = Vec::with_capacity(groups.len());
        let (mut states, mut qdd) = (&mut out.states[..], &mut out.qdd[..]);
        for (g, segs) in groups.iter().enumerate() {
            let len = match groups.get(g + 1) {
                Some(next) => self.starts[next.start] - self.starts[segs.start],
                None => states.len(),
            };
            let (st, rest_st) = std::mem::take(&mut states).split_at_mut(len);
            let (qd, rest_qd) = std::mem::take(&mut qdd).split_at_mut(len);
            (states, qdd) = (rest_st, rest_qd);
            work.push((segs.clone(), st, qd));
        }
        let ends = par::map(work, |(segs, st, qd)| -> Result<Vec<_>> {
            let base = self.starts[segs.start];
            segs.map(|k| {
                let (a, b) = (self.starts[k] - base, self.ends[k] - base);
                let last = (b + 1).min(st.len());
                let rec = Record {
                    states: &mut st[a..last],
                    qdd: &mut qd[a..b],
                };
                self.segment(k, self.block(x, k), with_jac, rec)
            })
            .collect()
        });
        let mut k = 0;
        for group in ends {
            for (end, phi) in group? {
                let next = self.block(x, k + 1);
                for c in 0..4 {
                    out.r[4 * k + c] = end[c] - next[c];
                }
                if let Some(jm) = jac.as_mut() {
                    let next_col = match self.boundary {
                        TrunkBoundary::Periodic => 4 * ((k + 1) % s),
                        TrunkBoundary::RestToRest => 4 * (k + 1),
                    };
                    let mut blk = jm.fixed_view_mut::<4, 4>(4 * k, 4 * k);
                    blk += phi;
                    for c in 0..4 {
                        jm[(4 * k + c, next_col + c)] -= 1.0;
                    }
                }
                k += 1;
            }
        }
        if self.boundary == TrunkBoundary::RestToRest {
            let (a, b) = (self.block(x, 0), self.block(x, s));
            out.r[4 * s] = a[2];
            out.r[4 * s + 1] = a[3];
            out.r[4 * s + 2] = b[2];
            out.r[4 * s + 3] = b[3];
            if let Some(jm) = jac.as_mut() {
                jm[(4 * s, 2)] = 1.0;
                jm[(4 * s + 1, 3)] = 1.0;
                jm[(4 * s + 2, 4 * s + 2)] = 1.0;
                jm[(4 * s + 3, 4 * s + 3)] = 1.0;
            }
        }
        out.jac = jac;
        Ok(())
    }
}

/// Longest step of the coarse grid for the initial guess of the trunk BVP, in samples (see [`solve_bvp`]). With
/// the grid stepping to the kinks, 15 left the chord three residual evaluations on the 1 ms grid of every
/// experiment and walk in `data/` (10 and 12 need as many, 20 four or five on some).
const COARSE_STEP: usize = 15;

/// Longest step of the medium grid, in samples (see [`solve_bvp`]): one chord step there from the coarse
/// solution leaves the sample grid's chord a residual about (2/15)⁴ of the coarse solution's, which one chord
/// step brings below the tolerance. Measured at 1 ms: 6.3e-8 on experiment 1 (1.6e-4 from the coarse solution)
/// and 6.6e-8 on the default walk of BipedGait (7.5e-5); 3 leaves the walk 3.6e-7, which needs two steps again.
const MEDIUM_STEP: usize = 2;

/// A chord step (the coarse grid's factorised Jacobian reused on the sample grid) is kept while it divides
/// the residual norm by at least this; otherwise Newton with the sample grid's own Jacobian takes over.
const CHORD_CONTRACTION: f64 = 0.1;

/// Above this predicted residual on the sample grid from the coarse solution ([`predicted_residual`]) the
/// medium grid's chord step is taken (see [`MEDIUM_STEP`]). Below, one chord step on the sample grid reaches the
/// tolerance from the coarse solution itself and the medium step would cost half a residual evaluation there
/// for nothing: the walks of `data/examples/gait_sequence.toml` and `data/walks/carry.toml`, predicted 3.0e-7
/// and 4.5e-7 (5.0e-7 and 7.4e-7 measured), against 1.1e-4 to 1.1e-3 for the experiments' cycles and BipedGait's
/// default walk (7.5e-5 to 1.7e-4 measured). The prediction is only a choice of path, never of the solution.
const MEDIUM_ABOVE: f64 = 1e-5;

/// The shooting residual on the sample grid at the coarse grid's solution `x`, predicted from the residual on a
/// grid twice as coarse: RK4's error goes as the fourth power of the step, so the coarse grid's flow is off the
/// sample grid's by about 1/(2⁴ − 1) of the difference between the two coarse grids, which is that residual.
/// One residual evaluation on a grid of about 1/30 of the samples.
#[allow(clippy::too_many_arguments)]
fn predicted_residual(
    model: &TrunkModel,
    frames: &Frames,
    h: f64,
    seg_starts: &[usize],
    n: usize,
    kinks: &[usize],
    boundary: TrunkBoundary,
    x: &DVector<f64>,
) -> f64 {
    let (grid, starts) = coarse_grid(seg_starts, n, kinks, 2 * COARSE_STEP);
    let sh = Shooting::on_samples(model, frames, h, &grid, &starts, boundary);
    let mut shot = sh.new_shot();
    match sh.eval(x, false, &mut shot) {
        Ok(()) => shot.r.norm() / 15.0,
        // a flow that fails there: take the medium step, which costs time only
        Err(_) => f64::INFINITY,
    }
}

/// A grid of whole samples stepping to the kinks: every shooting segment `[a, b)` (samples) cut at the kinks
/// inside it (`kinks`, sorted; [`kinks`]) and each piece into ⌈length/`step`⌉ steps. Returns the grid's
/// sample indices (last `n`) and the indices of the segment starts in it.
fn coarse_grid(
    starts: &[usize],
    n: usize,
    kinks: &[usize],
    step: usize,
) -> (Vec<usize>, Vec<usize>) {
    let mut grid = Vec::new();
    let mut coarse_starts = Vec::with_capacity(starts.len());
    let mut next_kink = 0;
    for (k, &a) in starts.iter().enumerate() {
        let b = starts.get(k + 1).copied().unwrap_or(n);
        coarse_starts.push(grid.len());
        while next_kink < kinks.len() && kinks[next_kink] <= a {
            next_kink += 1;
        }
        let mut u = a;
        loop {
            let v = match kinks.get(next_kink) {
                Some(&c) if c < b => {
                    next_kink += 1;
                    c
                }
                _ => b,
            };
            let m = (v - u).div_ceil(step);
            grid.extend((0..m).map(|p| u + (v - u) * p / m));
            if v == b {
                break;
            }
            u = v;
        }
    }
    grid.push(n);
    (grid, coarse_starts)
}

/// Samples at which the trunk equation's known terms have a kink (a jump of their time derivative): where a
/// phase of the plan ends, the legs' and the hip's jerk jumps. RK4's error over a step that contains a kink is
/// O(h²) instead of O(h⁵), so the coarse grid steps to every kink ([`coarse_grid`]) and its flow stays close to
/// the sample grid's. Found from the half-sample grid's values alone (the known moment about the desired ZMP,
/// {T0}'s angular acceleration and the acceleration of its origin): a second difference at least
/// [`KINK_RATIO`] times those two points away on either side, and above rounding. Only the coarse grid
/// depends on them, so a kink missed or a point taken for one costs time, never accuracy.
fn kinks(frames: &Frames) -> Vec<usize> {
    let len = frames.len();
    let mut found = Vec::new();
    if len < 9 {
        return found;
    }
    // the eight values watched at a point (two passes over the frames, a few hundred bytes each, and no copy
    // of them)
    let value = |i: usize| {
        let (z, s) = &frames.0[i];
        let (a, dw) = (&s.ao0, &s.a0.angular);
        [z.rk.x, z.rk.y, a.x, a.y, a.z, dw.x, dw.y, dw.z]
    };
    let mut floor = [0.0f64; 8];
    for i in 0..len {
        let v = value(i);
        for c in 0..8 {
            floor[c] = floor[c].max(v[c].abs());
        }
    }
    for f in &mut floor {
        // a quantity that is zero (or not finite) throughout has no kink
        *f = if *f > 0.0 && f.is_finite() {
            KINK_FLOOR * *f
        } else {
            f64::INFINITY
        };
    }
    // the second differences at points p - 4 ..= p (at p % 5), from the values at p - 1, p, p + 1
    let mut d = [[0.0f64; 8]; 5];
    let (mut before, mut here) = (value(0), value(1));
    for p in 1..len - 1 {
        let after = value(p + 1);
        d[p % 5] = std::array::from_fn(|c| (before[c] - 2.0 * here[c] + after[c]).abs());
        (before, here) = (here, after);
        // half-sample point j = p - 2, against the points two away on either side
        let Some(j) = p.checked_sub(2).filter(|&j| j >= 3) else {
            continue;
        };
        let (dj, dl, dr) = (&d[j % 5], &d[(j - 2) % 5], &d[p % 5]);
        if (0..8).any(|c| dj[c] > floor[c] && dj[c] > KINK_RATIO * dl[c].max(dr[c])) {
            // half-sample point j is sample j/2, or lies between two samples
            found.push(j.div_ceil(2));
        }
    }
    found.dedup();
    found
}

/// A second difference this many times those of its neighbours two points away marks a kink ([`kinks`]).
const KINK_RATIO: f64 = 4.0;

/// Second differences below this share of a quantity's largest value are rounding ([`kinks`]).
const KINK_FLOOR: f64 = 1e-7;

/// Band widths above which the shooting Jacobian is factorised as a dense matrix.
const MAX_BAND: usize = 24;

/// LU factorisation with partial pivoting of a shooting Jacobian. With its rows ordered by their first
/// non-zero column, the Jacobian of a walk from standing to standing is a band matrix (each segment's rows
/// touch its own node and the next, the boundary rows the first and the last node), factorised in
/// O(n·b²) as LINPACK's `dgbfa` does (Dongarra et al., *LINPACK Users' Guide*, SIAM 1979, ch. 2); a periodic
/// walk's corner block makes it dense, factorised by nalgebra's LU.
enum Factor {
    Dense(nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>),
    Band(BandLu),
}

/// A band LU: the row-ordered matrix with L's multipliers below the diagonal and U on and above it.
struct BandLu {
    /// L and U, row by row (row p at p·n for order n; on a buffer of [`MATRICES`]).
    a: Vec<f64>,
    /// Row p of the band matrix is row `order[p]` of the Jacobian.
    order: Vec<usize>,
    /// Row exchanged with row k at elimination step k.
    pivots: Vec<usize>,
    /// Lower band width, and upper band width of U (the matrix's plus the lower one, from the exchanges).
    lower: usize,
    upper: usize,
}

impl Drop for BandLu {
    fn drop(&mut self) {
        MATRICES.give(std::mem::take(&mut self.a));
    }
}

impl Factor {
    /// Factorises `j`; `None` when a pivot is exactly zero (singular).
    fn new(j: DMatrix<f64>) -> Option<Factor> {
        let n = j.nrows();
        let first: Vec<usize> = (0..n)
            .map(|i| (0..n).find(|&c| j[(i, c)] != 0.0).unwrap_or(n))
            .collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| first[i]);
        let (mut lower, mut upper) = (0, 0);
        for (p, &i) in order.iter().enumerate() {
            if first[i] == n {
                return None;
            }
            lower = lower.max(p.saturating_sub(first[i]));
            let last = (0..n).rev().find(|&c| j[(i, c)] != 0.0).unwrap_or(0);
            upper = upper.max(last.saturating_sub(p));
        }
        if lower + upper > MAX_BAND {
            let lu = j.lu();
            return lu.is_invertible().then_some(Factor::Dense(lu));
        }
        // the rows in band order, each contiguous (row p at p·n): the elimination then runs along rows
        let mut a = MATRICES.take(n * n, 0.0);
        for (p, &i) in order.iter().enumerate() {
            for (c, v) in a[p * n..(p + 1) * n].iter_mut().enumerate() {
                *v = j[(i, c)];
            }
        }
        MATRICES.give(j.data.into());
        let upper = upper + lower;
        let mut pivots = vec![0; n];
        for k in 0..n {
            let last_row = (k + lower).min(n - 1);
            let last_col = (k + upper).min(n - 1);
            let p = (k..=last_row)
                .max_by(|&x, &y| a[x * n + k].abs().total_cmp(&a[y * n + k].abs()))
                .expect("non-empty pivot range");
            let d = a[p * n + k];
            if d == 0.0 || !d.is_finite() {
                return None;
            }
            pivots[k] = p;
            if p != k {
                for c in k..=last_col {
                    a.swap(p * n + c, k * n + c);
                }
            }
            for i in k + 1..=last_row {
                let l = a[i * n + k] / d;
                a[i * n + k] = l;
                if l != 0.0 {
                    let (above, from_i) = a.split_at_mut(i * n);
                    let (rk, ri) = (&above[k * n..(k + 1) * n], &mut from_i[..n]);
                    for c in k + 1..=last_col {
                        ri[c] -= l * rk[c];
                    }
                }
            }
        }
        Some(Factor::Band(BandLu {
            a,
            order,
            pivots,
            lower,
            upper,
        }))
    }

    /// The solution of `J x = b`.
    fn solve(&self, b: &DVector<f64>) -> Option<DVector<f64>> {
        let f = match self {
            Factor::Dense(lu) => return lu.solve(b),
            Factor::Band(f) => f,
        };
        let n = b.len();
        let a = &f.a;
        debug_assert_eq!(a.len(), n * n);
        let mut y = DVector::from_iterator(n, f.order.iter().map(|&i| b[i]));
        for k in 0..n {
            y.swap_rows(k, f.pivots[k]);
            let yk = y[k];
            for i in k + 1..=(k + f.lower).min(n - 1) {
                y[i] -= a[i * n + k] * yk;
            }
        }
        for k in (0..n).rev() {
            let mut v = y[k];
            for c in k + 1..=(k + f.upper).min(n - 1) {
                v -= a[k * n + c] * y[c];
            }
            y[k] = v / a[k * n + k];
        }
        Some(y)
    }
}

/// The outcome of Newton's method on one set of shooting equations.
struct Converged {
    x: DVector<f64>,
    shot: Shot,
    iterations: usize,
    /// The last factorised Jacobian (`None` if the start point already met the tolerance).
    lu: Option<Factor>,
}

impl Shooting<'_> {
    /// The shooting equations of the sample grid whose points are `frames` (spacing `h`) on a grid of whole
    /// samples `grid` (the last one n) whose segments start at `starts` (indices into `grid`): sample j of the
    /// grid is sample `grid[j]`, the middle of its step half-sample `grid[j] + grid[j+1]`.
    /// Read from `frames` in place (no copy of the grid's points).
    fn on_samples<'a>(
        model: &TrunkModel,
        frames: &'a Frames,
        h: f64,
        grid: &'a [usize],
        starts: &'a [usize],
        boundary: TrunkBoundary,
    ) -> Shooting<'a> {
        let mut sh = Shooting::new(model.clone(), frames, h, starts, grid.len() - 1, boundary);
        sh.on = Some(grid);
        sh
    }

    #[allow(clippy::too_many_arguments)]
    fn new<'a>(
        model: TrunkModel,
        frames: &'a Frames,
        h: f64,
        starts: &'a [usize],
        n: usize,
        boundary: TrunkBoundary,
    ) -> Shooting<'a> {
        let mut ends: Vec<usize> = starts[1..].to_vec();
        ends.push(n);
        let blocks = match boundary {
            TrunkBoundary::Periodic => starts.len(),
            TrunkBoundary::RestToRest => starts.len() + 1,
        };
        Shooting {
            model,
            frames,
            h,
            on: None,
            starts,
            ends,
            n,
            boundary,
            dim: 4 * blocks,
        }
    }

    /// Damped Newton from `x`. Far from the solution every iterate gets its Jacobian; below
    /// [`PLAIN_TRIAL_BELOW`] the trial points are evaluated without it and the next step is first tried as a
    /// chord step with the last factorisation (kept if it divides the residual by [`CHORD_CONTRACTION`]; the
    /// Jacobian is computed otherwise): Newton with the Jacobian held over steps, Shamanskii's method (Kelley,
    /// *Iterative Methods for Linear and Nonlinear Equations*, SIAM 1995, sec. 5.4.3).
    fn newton(&self, mut x: DVector<f64>) -> Result<Converged> {
        let mut cur = self.new_shot();
        let mut trial = self.new_shot();
        self.eval(&x, true, &mut cur)?;
        let mut iterations = 0;
        let mut lu: Option<Factor> = None;
        while cur.r.norm() > TOLERANCE {
            let rn = cur.r.norm();
            if iterations == MAX_ITERATIONS {
                return Err(GaitError::TrunkNoConvergence {
                    residual: rn,
                    iterations,
                });
            }
            iterations += 1;
            let singular = || GaitError::TrunkNoConvergence {
                residual: rn,
                iterations,
            };
            if cur.jac.is_none() {
                // a chord step with the factorisation of an earlier iterate
                if let Some(dx) = lu.as_ref().and_then(|f| f.solve(&(-&cur.r))) {
                    let xt = &x + dx;
                    let kept = self.eval(&xt, false, &mut trial).is_ok()
                        && trial.r.norm().partial_cmp(&(CHORD_CONTRACTION * rn))
                            == Some(std::cmp::Ordering::Less);
                    if kept {
                        x = xt;
                        std::mem::swap(&mut cur, &mut trial);
                        continue;
                    }
                }
                self.eval(&x, true, &mut cur)?;
            }
            let f =
                Factor::new(cur.jac.take().expect("Jacobian evaluated")).ok_or_else(singular)?;
            let dx = f.solve(&(-&cur.r)).ok_or_else(singular)?;
            lu = Some(f);
            // damped Newton: halve the step until the residual decreases
            let mut lambda = 1.0;
            loop {
                let xt = &x + lambda * &dx;
                match self.eval(&xt, rn >= PLAIN_TRIAL_BELOW, &mut trial) {
                    Ok(()) if trial.r.norm() < rn => {
                        x = xt;
                        std::mem::swap(&mut cur, &mut trial);
                        break;
                    }
                    _ if lambda > 1e-4 => lambda *= 0.5,
                    _ => {
                        return Err(GaitError::TrunkNoConvergence {
                            residual: rn,
                            iterations,
                        })
                    }
                }
            }
        }
        Ok(Converged {
            x,
            shot: cur,
            iterations,
            lu,
        })
    }

    /// Chord iterations from `x` with the factorised Jacobian `lu` of a neighbouring problem: residuals only,
    /// while each step divides the residual by [`CHORD_CONTRACTION`]. `None` when the chord does not converge
    /// so (the caller then runs [`Shooting::newton`]).
    fn chord(&self, mut x: DVector<f64>, lu: &Factor) -> Option<Converged> {
        let mut cur = self.new_shot();
        let mut trial = self.new_shot();
        self.eval(&x, false, &mut cur).ok()?;
        let mut iterations = 0;
        while cur.r.norm() > TOLERANCE {
            let rn = cur.r.norm();
            if iterations == MAX_ITERATIONS {
                return None;
            }
            iterations += 1;
            let xt = &x + lu.solve(&(-&cur.r))?;
            self.eval(&xt, false, &mut trial).ok()?;
            // a NaN residual fails the test too
            if trial.r.norm().partial_cmp(&(CHORD_CONTRACTION * rn))
                != Some(std::cmp::Ordering::Less)
            {
                return None;
            }
            x = xt;
            std::mem::swap(&mut cur, &mut trial);
        }
        Some(Converged {
            x,
            shot: cur,
            iterations,
            lu: None,
        })
    }
}

#[allow(clippy::too_many_arguments)]
/// Solves the trunk BVP on the sample grid with shooting segments starting at `seg_starts` (sample indices,
/// first 0) and the last sample `n`.
///
/// Without an initial guess, the same shooting equations are first solved by Newton from rest on a coarse
/// grid of whole samples: each segment cut at the kinks of the known terms ([`kinks`]: where a phase of the
/// plan ends, the legs' jerk jumps and RK4 across it loses its order) and the pieces into steps of at most
/// [`COARSE_STEP`] samples ([`coarse_grid`]; at 1 ms, 84 steps instead of 1,200 for a cycle of the
/// experiments). Its nodes are the initial guess on the sample grid and its last factorised Jacobian serves
/// the chord method there (Newton's iteration with a fixed matrix: Kelley, *Iterative Methods for Linear and
/// Nonlinear Equations*, SIAM 1995, ch. 5): the two grids' flows differ by the RK4 error only, so each chord
/// step gains about four digits with residual evaluations alone (measured on experiment 1: 1.6e-4 → 1.0e-8 →
/// 9.7e-13, three residual evaluations on the sample grid). When the residual the coarse solution leaves the
/// sample grid is predicted above [`MEDIUM_ABOVE`] ([`predicted_residual`]), the first chord step is taken on a
/// medium grid of steps of at most [`MEDIUM_STEP`] samples instead, at half the cost: its flow is within
/// (2/15)⁴ of the sample grid's error of the coarse one, so the sample grid's chord starts at 6.3e-8 instead of
/// 1.6e-4 on experiment 1 and one step there reaches the tolerance (two residual evaluations on the sample
/// grid, one on the medium grid). If the coarse solve fails or the chord stops contracting, Newton runs on the
/// sample grid from rest, as without the coarse grid. Either way the iteration stops at the same tolerance on
/// the sample grid's residual, so the solution is that of the sample grid.
pub fn solve_bvp(
    trunk: &ChainDynamics<2>,
    ctx: &[TrunkContext],
    g: &Vector3<f64>,
    h: f64,
    seg_starts: &[usize],
    n: usize,
    boundary: TrunkBoundary,
    initial: Option<&DVector<f64>>,
) -> Result<TrunkSolution> {
    assert!(
        ctx.len() > 2 * n,
        "shooting needs 2n+1 contexts (got {}, n = {n})",
        ctx.len()
    );
    let mut grid = TrunkGrid::new(trunk, g, 2 * n + 1);
    for c in &ctx[..=2 * n] {
        grid.push(c);
    }
    solve_bvp_on(grid, h, seg_starts, n, boundary, initial)
}

/// The trunk equation's values that do not depend on the trunk's state ({T0}'s motion, the known wrench's
/// moment about the desired ZMP), point by point on the half-sample grid: built while stages 1–2 run, so that
/// no grid of [`TrunkContext`]s is kept ([`solve_bvp_on`]).
pub(crate) struct TrunkGrid {
    model: TrunkModel,
    g: Vector3<f64>,
    frames: Frames,
}

impl TrunkGrid {
    /// An empty grid for `trunk` under gravity `g`, room for `capacity` points.
    pub(crate) fn new(trunk: &ChainDynamics<2>, g: &Vector3<f64>, capacity: usize) -> Self {
        Self {
            model: TrunkModel::new(trunk),
            g: *g,
            frames: Frames::with_capacity(capacity),
        }
    }

    /// Appends the point of context `ctx`.
    pub(crate) fn push(&mut self, ctx: &TrunkContext) {
        self.frames.push(&self.model, ctx, &self.g);
    }

    /// A grid of `len` points for `trunk` under gravity `g`, every point to be set through [`TrunkGrid::runs`]
    /// before the grid is solved (until then, points of an earlier solve or a standing hip at the origin).
    pub(crate) fn with_len(trunk: &ChainDynamics<2>, g: &Vector3<f64>, len: usize) -> Self {
        let model = TrunkModel::new(trunk);
        let rest = TrunkContext {
            t: 0.0,
            hip: FrameState::at_rest(Pose::identity()),
            known: Wrench::ZERO,
            mass: (0.0, Vector3::zeros()),
            zmp: (0.0, 0.0),
        };
        let frames = Frames::with_len(len, frame(&model, &rest, g));
        Self {
            model,
            g: *g,
            frames,
        }
    }

    /// The grid cut into the contiguous runs of points `lens` long (in order), each to be written by
    /// [`GridRun::set`] on a thread of its own.
    pub(crate) fn runs(&mut self, lens: impl IntoIterator<Item = usize>) -> Vec<GridRun<'_>> {
        let (model, g) = (&self.model, &self.g);
        let mut rest = &mut self.frames.0[..];
        lens.into_iter()
            .map(|len| {
                let (frames, after) = std::mem::take(&mut rest).split_at_mut(len);
                rest = after;
                GridRun { model, g, frames }
            })
            .collect()
    }
}

/// A run of points of a [`TrunkGrid`] ([`TrunkGrid::runs`]).
pub(crate) struct GridRun<'a> {
    model: &'a TrunkModel,
    g: &'a Vector3<f64>,
    frames: &'a mut [(ZmpFrame, SpatialFrame)],
}

impl GridRun<'_> {
    /// Sets point `i` of the run to that of context `ctx`.
    pub(crate) fn set(&mut self, i: usize, ctx: &TrunkContext) {
        self.frames[i] = frame(self.model, ctx, self.g);
    }
}

/// [`solve_bvp`] on a grid of 2n+1 points built by [`TrunkGrid::push`].
pub(crate) fn solve_bvp_on(
    grid: TrunkGrid,
    h: f64,
    seg_starts: &[usize],
    n: usize,
    boundary: TrunkBoundary,
    initial: Option<&DVector<f64>>,
) -> Result<TrunkSolution> {
    let s = seg_starts.len();
    assert!(
        s > 0 && seg_starts[0] == 0 && grid.frames.len() == 2 * n + 1,
        "shooting needs segments from sample 0 and 2n+1 points (got {s} segments, {} points, n = {n})",
        grid.frames.len()
    );
    let TrunkGrid { model, frames, .. } = grid;
    let kinks = match initial {
        None => kinks(&frames),
        Some(_) => Vec::new(),
    };
    // Newton on the coarse grid (at least three times coarser than the sample grid)
    let coarse_at = initial
        .is_none()
        .then(|| coarse_grid(seg_starts, n, &kinks, COARSE_STEP))
        .filter(|(grid, _)| 3 * (grid.len() - 1) <= n);
    let coarse = coarse_at.as_ref().and_then(|(grid, starts)| {
        let sh = Shooting::on_samples(&model, &frames, h, grid, starts, boundary);
        sh.newton(DVector::zeros(sh.dim)).ok()
    });
    // one chord step on the medium grid (at least 1.5 times coarser) from the coarse solution, when the
    // residual it would leave the sample grid is predicted above MEDIUM_ABOVE
    let medium_at = coarse
        .as_ref()
        .map(|_| coarse_grid(seg_starts, n, &kinks, MEDIUM_STEP))
        .filter(|(grid, _)| 3 * (grid.len() - 1) <= 2 * n)
        .filter(|_| {
            coarse.as_ref().is_some_and(|c| {
                predicted_residual(&model, &frames, h, seg_starts, n, &kinks, boundary, &c.x)
                    > MEDIUM_ABOVE
            })
        });
    let medium = coarse
        .as_ref()
        .zip(medium_at.as_ref())
        .and_then(|(c, (grid, starts))| {
            let sh = Shooting::on_samples(&model, &frames, h, grid, starts, boundary);
            let mut shot = sh.new_shot();
            sh.eval(&c.x, false, &mut shot).ok()?;
            Some(&c.x + c.lu.as_ref()?.solve(&(-&shot.r))?)
        });
    let shooting = Shooting::new(model, &frames, h, seg_starts, n, boundary);
    let dim = shooting.dim;
    // chord steps on the sample grid with the coarse grid's Jacobian: from the medium grid's step, else (if
    // that did not contract) from the coarse solution
    let chord = coarse.and_then(|c| {
        let lu = c.lu.as_ref()?;
        let from = |x: &DVector<f64>, steps_before: usize| {
            let mut f = shooting.chord(x.clone(), lu)?;
            f.iterations += steps_before;
            Some(f)
        };
        medium
            .as_ref()
            .and_then(|xm| from(xm, c.iterations + 1))
            .or_else(|| from(&c.x, c.iterations))
    });
    let Converged {
        x,
        shot,
        iterations,
        ..
    } = match chord {
        Some(c) => c,
        None => {
            let x = match initial {
                Some(x0) => {
                    assert_eq!(
                        x0.len(),
                        dim,
                        "initial guess has {} values, expected {dim}",
                        x0.len()
                    );
                    x0.clone()
                }
                None => DVector::<f64>::zeros(dim),
            };
            shooting.newton(x)?
        }
    };
    let mut shot = shot;
    let (states, mut qdd) = (
        std::mem::take(&mut shot.states),
        std::mem::take(&mut shot.qdd),
    );
    let (model, xn) = (&shooting.model, &states[n]);
    qdd[n] = accel(model, shooting.frames.zmp(2 * n), xn, &model.angles(xn))?.0;
    let boundary_residual = match boundary {
        TrunkBoundary::Periodic => (states[n] - states[0]).norm(),
        TrunkBoundary::RestToRest => {
            Vector4::new(states[0][2], states[0][3], states[n][2], states[n][3]).norm()
        }
    };
    Ok(TrunkSolution {
        states,
        accelerations: qdd,
        iterations,
        boundary_residual,
        nodes: x,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Body;
    use crate::gait::BipedRobot;
    use crate::kinematics::Pose;
    use approx::assert_relative_eq;
    use nalgebra::{Rotation3, Translation3};

    /// A moving hip and a known wrench that are not special in any direction.
    fn context() -> TrunkContext {
        let pose = Pose::from_parts(
            Translation3::new(0.31, -0.07, 0.83),
            Rotation3::from_euler_angles(0.05, -0.08, 0.4),
        );
        TrunkContext {
            t: 0.3,
            hip: FrameState {
                pose,
                v: Vector3::new(0.4, 0.1, -0.05),
                w: Vector3::new(0.3, -0.6, 0.2),
                a: Vector3::new(1.5, -2.0, 0.7),
                dw: Vector3::new(-2.0, 1.0, 3.0),
            },
            known: Wrench {
                force: Vector3::new(15.0, -8.0, 520.0),
                moment: Vector3::new(-40.0, 170.0, 3.0),
            },
            mass: (55.0, Vector3::new(16.0, -3.0, 30.0)),
            zmp: (0.33, -0.02),
        }
    }

    /// The biped's trunk and a variant in which both links carry an off-axis mass with a full inertia tensor.
    fn trunks() -> Vec<ChainDynamics<2>> {
        let t = BipedRobot::default_robot().trunk;
        let mut heavy = t.clone();
        let full = |m: f64, c: [f64; 3]| Body {
            mass: m,
            com: Vector3::from(c),
            inertia: Matrix3::new(0.9, 0.05, -0.02, 0.05, 0.7, 0.03, -0.02, 0.03, 0.4),
        };
        heavy.bodies = [
            full(3.0, [0.02, -0.05, 0.04]),
            full(25.0, [-0.03, 0.06, 0.1]),
        ];
        heavy.base_body = full(1.5, [0.0, 0.01, -0.02]);
        heavy.chain.joints[0].theta_offset = 0.2;
        heavy.chain.joints[1].d = 0.03;
        vec![t, heavy]
    }

    /// Residual of the ZMP equation by the chain's own Newton–Euler forward pass (the independent route).
    fn zmp_moment(
        trunk: &ChainDynamics<2>,
        ctx: &TrunkContext,
        g: &Vector3<f64>,
        q: &Vector2<f64>,
        qd: &Vector2<f64>,
        qdd: &Vector2<f64>,
    ) -> Vector2<f64> {
        let m = trunk_motion(trunk, &ctx.hip, q, qd, qdd);
        zmp_residual(&(ctx.known + trunk.total_inertial_wrench(&m, g)), ctx.zmp)
    }

    #[test]
    fn trunk_accelerations_zero_the_horizontal_moment_of_the_newton_euler_wrench() {
        let g = Vector3::new(-1.7, 0.0, -9.66);
        let ctx = context();
        for trunk in trunks() {
            for (q, qd) in [
                (Vector2::new(0.0, 0.0), Vector2::new(0.0, 0.0)),
                (Vector2::new(0.4, -0.3), Vector2::new(1.2, -0.8)),
                (Vector2::new(-0.7, 0.5), Vector2::new(-2.0, 1.5)),
            ] {
                let qdd = trunk_qdd(&trunk, &ctx, &g, &q, &qd).unwrap();
                let r = zmp_moment(&trunk, &ctx, &g, &q, &qd, &qdd);
                // the moments are O(100 N·m): 1e-10 is rounding
                assert!(r.norm() < 1e-10, "residual {r:?} at q {q:?}, qd {qd:?}");
            }
        }
    }

    #[test]
    fn zmp_terms_equal_the_spatial_newton_euler_pass() {
        let g = Vector3::new(-1.7, 0.0, -9.66);
        let ctx = context();
        for trunk in trunks() {
            let m = TrunkModel::new(&trunk);
            let (z, f) = frame(&m, &ctx, &g);
            for x in [
                TrunkState::new(0.0, 0.0, 0.0, 0.0),
                TrunkState::new(0.4, -0.3, 1.2, -0.8),
                TrunkState::new(-0.7, 0.5, -2.0, 1.5),
            ] {
                let (k1, bias) = zmp_terms(&m, &z, &x, &m.angles(&x));
                let lw = m.links.link_wrench(
                    &f.pose,
                    &Vector2::new(x[0], x[1]),
                    &Vector2::new(x[2], x[3]),
                    &f.v0,
                    &f.a0,
                );
                let cols = lw.qdd_columns();
                let k1_spatial = Matrix2::from_columns(&[
                    zmp_residual(&cols[0], f.zmp),
                    zmp_residual(&cols[1], f.zmp),
                ]);
                // entries of O(1–100) N·m (per rad/s²): 1e-12 is rounding
                assert_relative_eq!(k1, k1_spatial, epsilon = 1e-12, max_relative = 1e-13);
                assert_relative_eq!(
                    bias,
                    zmp_residual(&lw.bias(), f.zmp),
                    epsilon = 1e-12,
                    max_relative = 1e-13
                );
            }
        }
    }

    #[test]
    fn trunk_acceleration_jacobian_equals_central_differences() {
        let g = Vector3::new(-1.7, 0.0, -9.66);
        let ctx = context();
        for trunk in trunks() {
            for x in [
                TrunkState::new(0.0, 0.0, 0.0, 0.0),
                TrunkState::new(0.4, -0.3, 1.2, -0.8),
                TrunkState::new(-0.7, 0.5, -2.0, 1.5),
            ] {
                let (q, qd) = (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]));
                let (qdd, jac) = trunk_qdd_jacobian(&trunk, &ctx, &g, &q, &qd).unwrap();
                assert_eq!(qdd, trunk_qdd(&trunk, &ctx, &g, &q, &qd).unwrap());
                let eps = 1e-6;
                for c in 0..4 {
                    let at = |s: f64| {
                        let mut y = x;
                        y[c] += s;
                        trunk_qdd(
                            &trunk,
                            &ctx,
                            &g,
                            &Vector2::new(y[0], y[1]),
                            &Vector2::new(y[2], y[3]),
                        )
                        .unwrap()
                    };
                    let fd = (at(eps) - at(-eps)) / (2.0 * eps);
                    // central differences are O(eps²) ≈ 1e-12 of second derivatives of O(10–100)
                    assert_relative_eq!(
                        fd,
                        jac.column(c).into_owned(),
                        epsilon = 1e-6,
                        max_relative = 1e-7
                    );
                }
            }
        }
    }

    #[test]
    fn trunk_solution_converges_at_fourth_order_under_refinement() {
        use crate::gait::{experiment, simulate, GaitPlan, ZmpDesign};
        let robot = BipedRobot::default_robot();
        let e = experiment(3).unwrap();
        let run = |dt: f64| {
            let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).unwrap();
            simulate(&robot, plan, dt).unwrap()
        };
        // dt = 1e-4 gives 12,000 samples: simulate then re-evaluates the legs in stage 4 instead of keeping them
        let fine = run(1e-4);
        let mut errors = Vec::new();
        for (dt, stride) in [(4e-3, 40), (2e-3, 20)] {
            let r = run(dt);
            let err = r
                .samples
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let f = &fine.samples[i * stride];
                    assert!((f.t - s.t).abs() < 1e-12);
                    (s.q[12] - f.q[12]).abs().max((s.q[13] - f.q[13]).abs())
                })
                .fold(0.0, f64::max);
            errors.push(err);
        }
        let rate = (errors[0] / errors[1]).log2();
        println!(
            "trunk angle errors {:.2e} and {:.2e} rad, observed order {rate:.2}",
            errors[0], errors[1]
        );
        assert!(
            rate > 3.5 && rate < 4.5,
            "order {rate:.2} (errors {errors:?})"
        );
    }

    #[test]
    fn shifted_angles_equal_sin_cos_to_rounding() {
        let m = TrunkModel::new(&trunks()[1]);
        let mut worst: f64 = 0.0;
        for q in [-2.9, -0.7, 0.0, 0.31, 1.6, 3.1] {
            let x = TrunkState::new(q, 0.4 - q, 0.0, 0.0);
            let at_x = m.angles(&x);
            for k in -60..=60 {
                let d = 1e-3 * k as f64;
                let y = TrunkState::new(q + d, 0.4 - q - 0.5 * d, 0.0, 0.0);
                let (near, exact) = (m.angles_near(&at_x, &x, &y), m.angles(&y));
                for j in 0..2 {
                    worst = worst
                        .max((near[j].0 - exact[j].0).abs())
                        .max((near[j].1 - exact[j].1).abs());
                }
            }
        }
        assert!(worst < 5e-16, "largest difference {worst:e}");
    }

    /// The band LU (rows reordered by their first non-zero column, partial pivoting within the band) solves a
    /// shooting-shaped system as nalgebra's dense LU does, and a zero pivot column is singular.
    #[test]
    fn band_lu_solves_as_the_dense_lu_does() {
        let n = 24;
        // blocks of 4 rows coupling node k with node k + 1 (as a walk's segments do), rows shuffled
        let mut j = DMatrix::<f64>::zeros(n, n);
        for r in 0..n {
            let k = r / 4;
            for c in 4 * k..(4 * k + 8).min(n) {
                j[(r, c)] =
                    ((r * 7 + c * 13) % 17) as f64 / 4.0 - 2.0 + if r == c { 5.0 } else { 0.0 };
            }
        }
        let shuffled = DMatrix::from_fn(n, n, |r, c| j[((r * 5) % n, c)]);
        let b = DVector::from_fn(n, |i, _| (i as f64 * 0.37).sin());
        let f = Factor::new(shuffled.clone()).expect("regular");
        assert!(matches!(f, Factor::Band(_)));
        let x = f.solve(&b).unwrap();
        let x_dense = shuffled.clone().lu().solve(&b).unwrap();
        assert!(
            (&x - &x_dense).norm() <= 1e-12 * x_dense.norm(),
            "{}",
            (&x - &x_dense).norm()
        );
        assert!((&shuffled * &x - &b).norm() <= 1e-12);
        let mut singular = j;
        singular.column_mut(3).fill(0.0);
        assert!(Factor::new(singular).is_none());
    }

    #[test]
    fn kinks_are_found_where_the_known_moment_changes_slope_and_nowhere_else() {
        let robot = BipedRobot::default_robot();
        let g = Vector3::new(0.0, 0.0, -9.81);
        let m = TrunkModel::new(&robot.trunk);
        let base = context();
        let (n, h) = (100, 1e-3);
        // smooth motion and moment, and a slope jump of 400 N·m/s at `kink` (s)
        let frames = |kink: Option<f64>| -> Frames {
            (0..=2 * n)
                .map(|k| {
                    let mut c = base;
                    c.t = 0.5 * h * k as f64;
                    c.hip.a.x += 2.0 * (7.0 * c.t).sin();
                    c.known.moment.x += 30.0 * (5.0 * c.t).cos();
                    if let Some(tk) = kink {
                        c.known.moment.y += 400.0 * (c.t - tk).max(0.0);
                    }
                    frame(&m, &c, &g)
                })
                .collect()
        };
        assert_eq!(kinks(&frames(None)), Vec::<usize>::new());
        assert_eq!(kinks(&frames(Some(0.037))), vec![37]);
        assert_eq!(kinks(&frames(Some(0.0615))), vec![62]);
        // the coarse grid steps to it
        let (grid, starts) = coarse_grid(&[0, 50], n, &[37], COARSE_STEP);
        assert_eq!(grid, vec![0, 12, 24, 37, 50, 62, 75, 87, 100]);
        assert_eq!(starts, vec![0, 4]);
        // and so does the medium grid, in steps of one or two samples
        let (grid, starts) = coarse_grid(&[0, 50], n, &[37], MEDIUM_STEP);
        assert_eq!(grid.len(), 19 + 7 + 25 + 1);
        assert!(grid.windows(2).all(|w| (1..=2).contains(&(w[1] - w[0]))));
        assert!(grid.contains(&37) && grid[starts[1]] == 50);
    }

    #[test]
    fn rk4_flow_derivative_equals_central_differences_of_the_flow() {
        let robot = BipedRobot::default_robot();
        let g = Vector3::new(0.0, 0.0, -9.81);
        let base = context();
        let n = 50;
        let h = 2e-3;
        let ctx: Vec<TrunkContext> = (0..=2 * n)
            .map(|k| {
                let mut c = base;
                c.t = 0.5 * h * k as f64;
                c.zmp.0 += 0.1 * c.t;
                c.hip.a.x += 2.0 * c.t;
                c
            })
            .collect();
        let m = TrunkModel::new(&robot.trunk);
        let frames: Frames = ctx.iter().map(|c| frame(&m, c, &g)).collect();
        let x0 = TrunkState::new(0.1, -0.05, 0.3, 0.2);
        let mut phi = Matrix4::identity();
        let end = flow(&m, &frames, h, 0, n, x0, Some(&mut phi), None).unwrap();
        assert_eq!(end, flow(&m, &frames, h, 0, n, x0, None, None).unwrap());
        assert_eq!(
            end,
            integrate(&robot.trunk, &ctx, &g, h, 0, n, x0, None).unwrap()
        );
        let eps = 1e-6;
        for c in 0..4 {
            let at = |s: f64| {
                let mut y = x0;
                y[c] += s;
                flow(&m, &frames, h, 0, n, y, None, None).unwrap()
            };
            let fd = (at(eps) - at(-eps)) / (2.0 * eps);
            assert_relative_eq!(
                fd,
                phi.column(c).into_owned(),
                epsilon = 1e-6,
                max_relative = 1e-6
            );
        }
    }
}
