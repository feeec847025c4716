//! 6-DOF leg inverse kinematics (Kim & Kim, eq. (2.3), "algebraic [6]"): closed form for the paper's leg, in which
//! joints 4–6 meet at the hip-joint centre (o4 = o5 = o6).
//!
//! 1. The hip-joint centre p (in {L0}) fixes q1: (p − o1)·z1 = 0 gives q1 = atan2(p_y, p_x) (the 1 mm offset a1
//!    lies along x1 ⟂ z1 and drops out).
//! 2. In {L1} the ankle-pitch / knee pair is a planar two-link arm of lengths a2 and d4; the knee bends forward.
//! 3. The hip rotation R36 = R03ᵀ R06 is split as Rz(q4)Rx(π/2)Rz(q5)Rx(π/2)Rz(q6)Rx(π/2): the second column of
//!    R36 is (cos q4 sin q5, sin q4 sin q5, −cos q5), the branch with sin q5 > 0 is the one of the home pose; q6
//!    is read off frame 5.
//!
//! Each joint's sine and cosine come from the vectors the closed form takes its atan2 of, so the link frames
//! cost no `sin_cos` call. Rates and accelerations come from the 6×6 geometric Jacobian of {L6}: with the foot
//! (base) and the hip frame moving, $J\dot q = V_{L6} - V_{L6}^{\text{base}}$ and
//! $J\ddot q = A_{L6} - A_{L6}(\ddot q = 0)$. The axes of joints 4–6 pass through o6, so J is block lower
//! triangular and both solves are two 3×3 solves with one inverse each (`LegJacobian`).

use super::error::{GaitError, Result};
use super::plan::FrameState;
use super::robot::{Leg, Side};
use crate::dynamics::{BodyMotion, ChainMotion};
use crate::kinematics::Pose;
use nalgebra::{Matrix3, Point3, SMatrix, SVector, Vector3, Vector6};

/// Joint state of one leg.
#[derive(Clone, Copy, Debug)]
pub struct LegState {
    /// Angles (rad).
    pub q: SVector<f64, 6>,
    /// Rates (rad/s).
    pub qd: SVector<f64, 6>,
    /// Accelerations (rad/s²).
    pub qdd: SVector<f64, 6>,
    /// Full motion of the leg's bodies (foot = base body).
    pub motion: ChainMotion<6>,
}

/// $(\sin\theta, \cos\theta)$ of $\theta = \operatorname{atan2}(y, x)$ from the point itself (no `sin_cos` call);
/// the library's for the origin, where atan2 decides the angle by the signs of the zeros.
#[inline]
fn unit_angle(y: f64, x: f64) -> (f64, f64) {
    let n = (x * x + y * y).sqrt();
    if n > 0.0 && n.is_finite() {
        let inv = 1.0 / n;
        (y * inv, x * inv)
    } else {
        y.atan2(x).sin_cos()
    }
}

/// Joint angles placing {L6} at `target` (pose of {L6} in {L0}). `time` labels errors.
pub fn leg_ik(leg: &Leg, target: &Pose, side: Side, time: f64) -> Result<SVector<f64, 6>> {
    let mut frames = [Pose::identity(); 6];
    ik_frames(
        leg,
        &Pose::identity(),
        target,
        side,
        time,
        &mut frames,
        FULL,
    )
}

/// What [`ik_frames`] computes beyond the frames 1–5 and the origin of frame 6.
#[derive(Clone, Copy)]
struct Want {
    /// The joint angles (else NaN: the frames need only their sines and cosines, not the `atan2`s).
    angles: bool,
    /// The rotation of frame 6 (else that of frame 5: the Jacobian, the axes and the massive links need
    /// frames 0–5 and the origin of frame 6 only).
    last_rotation: bool,
}

const FULL: Want = Want {
    angles: true,
    last_rotation: true,
};

/// The closed form of the module docs in world coordinates: the angles placing {L6} at `l6` when {L0} is at
/// `l0`, and in `frames` the world poses of frames 1..6 at those angles. Every joint's $(\sin\theta_i,
/// \cos\theta_i)$ comes from the quantities the closed form takes its atan2 of, so the frames cost no `sin_cos`
/// call, and joint 6 is read off frame 5: $R_5^T R_6 = R_z(\theta_6)R_x(\alpha_6)$, whose first column is
/// $(\cos\theta_6, \sin\theta_6, 0)$.
fn ik_frames(
    leg: &Leg,
    l0: &Pose,
    l6: &Pose,
    side: Side,
    time: f64,
    frames: &mut [Pose; 6],
    want: Want,
) -> Result<SVector<f64, 6>> {
    let j = &leg.dynamics.chain.joints;
    // the hip-joint centre in {L0}
    let p = l0
        .rotation
        .inverse_transform_vector(&(l6.translation.vector - l0.translation.vector));
    let (s1, c1) = unit_angle(p.y, p.x);
    // in {L1}: A_1^{-1} p = R_x(α_1)^T (R_z(θ_1)^T p − (a_1, 0, d_1)), of which the x-y plane holds the two links
    let (sa1, ca1) = crate::kinematics::twist_sin_cos(j[0].alpha);
    let p1x = c1 * p.x + s1 * p.y - j[0].a;
    let p1y = ca1 * (c1 * p.y - s1 * p.x) + sa1 * (p.z - j[0].d);
    let (l1, l2) = (j[1].a, j[3].d);
    let r2 = p1x * p1x + p1y * p1y;
    let cos_knee = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if !(-1.0..=1.0).contains(&cos_knee) || !p.iter().all(|v| v.is_finite()) {
        return Err(GaitError::Unreachable {
            leg: side.name(),
            time,
            distance: r2.sqrt(),
            reach: l1 + l2,
        });
    }
    // o4 = l1 (c2, s2) + l2 (cos φ, sin φ), φ = θ2 + θ3 − π/2; knee forward: φ − θ2 = bend = −acos
    let sin_bend = -(1.0 - cos_knee * cos_knee).sqrt();
    let (s3, c3) = (cos_knee, -sin_bend);
    // θ2 = atan2(p1y, p1x) − atan2(l2 sin bend, l1 + l2 cos bend), as the angle of one vector
    let (u, v) = (l1 + l2 * cos_knee, l2 * sin_bend);
    let (y2, x2) = (p1y * u - p1x * v, p1x * u + p1y * v);
    let (s2, c2) = unit_angle(y2, x2);
    frames[0] = l0 * j[0].transform_sin_cos(s1, c1);
    frames[1] = frames[0] * j[1].transform_sin_cos(s2, c2);
    frames[2] = frames[1] * j[2].transform_sin_cos(s3, c3);
    // the hip: R36 = R3^T R6 = Rz(θ4)Rx(π/2)Rz(θ5)Rx(π/2)Rz(θ6)Rx(π/2); R36 e_y = (cos θ4 sin θ5, sin θ4 sin θ5, −cos θ5)
    let (r3, r6) = (frames[2].rotation.matrix(), l6.rotation.matrix());
    let c = r3.tr_mul(&r6.column(1));
    let rho = (c.x * c.x + c.y * c.y).sqrt();
    let (s4, c4) = unit_angle(c.y, c.x);
    let (s5, c5) = unit_angle(rho, -c.z);
    frames[3] = frames[2] * j[3].transform_sin_cos(s4, c4);
    frames[4] = frames[3] * j[4].transform_sin_cos(s5, c5);
    let (r5, x6) = (frames[4].rotation.matrix(), r6.column(0));
    let (y6, x6) = (r5.column(1).dot(&x6), r5.column(0).dot(&x6));
    let (s6, c6) = unit_angle(y6, x6);
    let a6 = j[5].transform_sin_cos(s6, c6);
    frames[5] = if want.last_rotation {
        frames[4] * a6
    } else {
        // the translation of the product `frames[4] * a6`, the same operations
        let t = frames[4].translation.vector + frames[4].rotation * a6.translation.vector;
        Pose::from_parts(t.into(), frames[4].rotation)
    };
    if !want.angles {
        return Ok(SVector::repeat(f64::NAN));
    }
    // the angles of the sines and cosines above
    let bend = -cos_knee.acos();
    let theta = [
        p.y.atan2(p.x),
        y2.atan2(x2),
        std::f64::consts::FRAC_PI_2 + bend,
        c.y.atan2(c.x),
        rho.atan2(-c.z),
        y6.atan2(x6),
    ];
    let mut q = SVector::<f64, 6>::from_fn(|i, _| theta[i] - j[i].theta_offset);
    // keep the branch continuous with the home pose (angles within π of it)
    for i in 0..6 {
        let d = q[i] - leg.home[i];
        // |d| < 3 rounds to 0 turns: skip the (library) round
        if d.abs() >= 3.0 {
            q[i] -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
        }
    }
    Ok(q)
}

/// The inverse of a 3×3 matrix of columns `a`, `b`, `c` as its adjugate's rows $(b\times c, c\times a,
/// a\times b)$ and its determinant $a\cdot(b\times c)$ (with its reciprocal: one division for both solves).
struct Inverse3 {
    rows: [Vector3<f64>; 3],
    det: f64,
    inv_det: f64,
}

impl Inverse3 {
    fn of(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> Self {
        let rows = [b.cross(c), c.cross(a), a.cross(b)];
        let det = a.dot(&rows[0]);
        Inverse3 {
            det,
            inv_det: 1.0 / det,
            rows,
        }
    }

    #[inline]
    fn solve(&self, r: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.rows[0].dot(r),
            self.rows[1].dot(r),
            self.rows[2].dot(r),
        ) * self.inv_det
    }
}

/// The leg's Jacobian of {L6}, prepared for solves. For the paper's leg ($a_4 = 0$, $a_5 = d_5 = a_6 = d_6 = 0$),
/// the axes of joints 4–6 pass through $o_6$, so their columns move $o_6$ not at all and
/// $J = \begin{pmatrix} A & 0 \\ B & C \end{pmatrix}$ with $A = (z_{i-1}\times(o_6 - o_{i-1}))_{i=1..3}$,
/// $B = (z_0, z_1, z_2)$, $C = (z_3, z_4, z_5)$: two 3×3 solves, $A\dot q_{1..3} = v$, then
/// $C\dot q_{4..6} = \omega - B\dot q_{1..3}$, and $\det J = \det A\det C$. Other legs: the 6×6 LU.
// the large variant is the common one (kept on the stack); only the general legs' LU is boxed
#[allow(clippy::large_enum_variant)]
enum LegJacobian {
    Blocks {
        a: Inverse3,
        b: [Vector3<f64>; 3],
        c: Inverse3,
    },
    Full(Box<nalgebra::LU<f64, nalgebra::U6, nalgebra::U6>>),
}

impl LegJacobian {
    fn new(leg: &Leg, l0: &Pose, frames: &[Pose; 6]) -> Self {
        let j = &leg.dynamics.chain.joints;
        let o6 = Point3::from(frames[5].translation.vector);
        if j[3].a == 0.0 && j[4].a == 0.0 && j[4].d == 0.0 && j[5].a == 0.0 && j[5].d == 0.0 {
            let axis = |i: usize| {
                let f = if i == 0 { l0 } else { &frames[i - 1] };
                (
                    f.rotation.matrix().column(2).into_owned(),
                    f.translation.vector,
                )
            };
            let z: [Vector3<f64>; 6] = std::array::from_fn(|i| axis(i).0);
            let lin = |i: usize| {
                let (z, o) = axis(i);
                z.cross(&(o6.coords - o))
            };
            LegJacobian::Blocks {
                a: Inverse3::of(&lin(0), &lin(1), &lin(2)),
                b: [z[0], z[1], z[2]],
                c: Inverse3::of(&z[3], &z[4], &z[5]),
            }
        } else {
            let jac: SMatrix<f64, 6, 6> = leg.dynamics.chain.jacobian_from(l0, frames, 6, &o6);
            LegJacobian::Full(Box::new(jac.lu()))
        }
    }

    fn determinant(&self) -> f64 {
        match self {
            LegJacobian::Blocks { a, c, .. } => a.det * c.det,
            LegJacobian::Full(lu) => lu.determinant(),
        }
    }

    /// $\dot q$ with $J\dot q = (v, \omega)$ (non-singular $J$).
    #[inline]
    fn solve(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> SVector<f64, 6> {
        match self {
            LegJacobian::Blocks { a, b, c } => {
                let top = a.solve(v);
                let bottom = c.solve(&(w - (b[0] * top.x + b[1] * top.y + b[2] * top.z)));
                SVector::<f64, 6>::new(top.x, top.y, top.z, bottom.x, bottom.y, bottom.z)
            }
            LegJacobian::Full(lu) => lu
                .solve(&Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z))
                .expect("non-singular leg Jacobian"),
        }
    }
}

/// Full joint state of a leg whose foot base frame moves as `foot` and whose hip frame moves as `hip`.
pub fn leg_state(
    leg: &Leg,
    foot: &FrameState,
    hip: &FrameState,
    side: Side,
    time: f64,
) -> Result<LegState> {
    let mut out = LegState::placeholder();
    leg_state_into(leg, foot, hip, side, time, &mut out)?;
    Ok(out)
}

impl LegState {
    /// A state to be overwritten by [`leg_state_into`] (zero joint state, every frame at the origin).
    pub fn placeholder() -> Self {
        let body = BodyMotion {
            rotation: Matrix3::identity(),
            origin: Point3::origin(),
            v_origin: Vector3::zeros(),
            a_origin: Vector3::zeros(),
            com: Point3::origin(),
            v_com: Vector3::zeros(),
            a_com: Vector3::zeros(),
            w: Vector3::zeros(),
            dw: Vector3::zeros(),
        };
        LegState {
            q: SVector::zeros(),
            qd: SVector::zeros(),
            qdd: SVector::zeros(),
            motion: ChainMotion {
                frames: [Pose::identity(); 6],
                base: body,
                links: [body; 6],
            },
        }
    }
}

/// A leg's closed-form IK and joint rates: its base frame {L0} and hip frame {L6} as they move, the link frames,
/// the joint angles (as `want` asks), the prepared Jacobian and $\dot q$. What [`leg_state_into`] and
/// [`leg_loads_into`] share, so their numbers agree bit for bit.
struct LegRates {
    l0: FrameState,
    l6: FrameState,
    frames: [Pose; 6],
    q: SVector<f64, 6>,
    jac: LegJacobian,
    qd: SVector<f64, 6>,
}

/// [`LegRates`] of a leg whose foot base frame moves as `foot` and whose hip frame moves as `hip`; a singular
/// Jacobian ($|\det J| < 10^{-8}$) is an error.
#[inline(always)]
fn leg_rates(
    leg: &Leg,
    foot: &FrameState,
    hip: &FrameState,
    side: Side,
    time: f64,
    want: Want,
) -> Result<LegRates> {
    let l0 = foot.then(&leg.foot_to_l0);
    let l6 = hip.then(&leg.hip_to_l6);
    let mut frames = [Pose::identity(); 6];
    let q = ik_frames(leg, &l0.pose, &l6.pose, side, time, &mut frames, want)?;
    let o6 = Point3::from(frames[5].translation.vector);
    let jac = LegJacobian::new(leg, &l0.pose, &frames);
    let det = jac.determinant();
    if det.abs() < 1e-8 {
        return Err(GaitError::Singular {
            leg: side.name(),
            time,
            det,
        });
    }
    let r = o6 - Point3::from(l0.pose.translation.vector);
    let v_base = l0.v + l0.w.cross(&r);
    let qd = jac.solve(&(l6.v - v_base), &(l6.w - l0.w));
    Ok(LegRates {
        l0,
        l6,
        frames,
        q,
        jac,
        qd,
    })
}

/// [`leg_state`] written into `out` (the state is 2.4 kB: built in place rather than moved through
/// `Result`s; `out` is unchanged on error).
pub fn leg_state_into(
    leg: &Leg,
    foot: &FrameState,
    hip: &FrameState,
    side: Side,
    time: f64,
    out: &mut LegState,
) -> Result<()> {
    let LegRates {
        l0,
        l6,
        frames,
        q,
        jac,
        qd,
    } = leg_rates(leg, foot, hip, side, time, FULL)?;
    let d = &leg.dynamics;
    let base = l0.base_motion();
    // {L6}'s acceleration at q̈ = 0 from the velocity pass, which the motion then completes with the q̈ terms
    let pass = d.rate_pass(&l0.pose, &frames, &qd, &base);
    let qdd = jac.solve(&(l6.a - pass.a[5]), &(l6.dw - pass.dw[5]));
    out.q = q;
    out.qd = qd;
    out.qdd = qdd;
    d.motion_with_rate_pass_into(&l0.pose, &frames, &pass, &qdd, &base, &mut out.motion);
    Ok(())
}

/// A body that needs no wrench ([`crate::dynamics::body_inertial_wrench`] gives it none).
#[inline]
fn massless(b: &crate::dynamics::Body) -> bool {
    b.mass == 0.0 && b.inertia == Matrix3::zeros()
}

/// What stages 3 and 4 need of a leg whose foot base frame moves as `foot` and whose hip frame moves as `hip`,
/// written into `out` ([`super::LegLoads`]: the joint state, the bodies' inertial wrenches minus weights under
/// `gravity`, the joint axes) without the leg's full motion: the numbers of [`leg_state_into`] followed by
/// [`crate::dynamics::body_inertial_wrench`] on its bodies, operation for operation, with what neither needs
/// left out — the velocities of the frame origins (only the rates need them, at {L6}), the motion of the
/// massless links, the rotation of frame 6, and without `angles` the joint angles (`out.q` is then NaN; the
/// frames need only the sines and cosines of the closed form, not its `atan2`s). Adds the bodies' masses and
/// first moments $\sum m c$ to `mass`; returns the sum of the inertial wrenches, foot first.
#[allow(clippy::too_many_arguments)]
pub(crate) fn leg_loads_into(
    leg: &Leg,
    foot: &FrameState,
    hip: &FrameState,
    side: Side,
    time: f64,
    gravity: &Vector3<f64>,
    angles: bool,
    out: &mut super::LegLoads,
    mass: &mut (f64, Vector3<f64>),
) -> Result<crate::dynamics::Wrench> {
    use crate::dynamics::{body_inertial_wrench, chain_body_motion, Wrench};
    let want = Want {
        angles,
        last_rotation: false,
    };
    let LegRates {
        l0,
        l6,
        frames,
        q,
        jac,
        qd,
    } = leg_rates(leg, foot, hip, side, time, want)?;
    let d = &leg.dynamics;
    let base = l0.base_motion();
    // ChainDynamics::rate_pass without the origins' velocities: angular velocities, and accelerations at q̈ = 0
    let mut z = [Vector3::zeros(); 6];
    let mut link = [Vector3::zeros(); 6];
    let (mut w, mut dw, mut a_o) = (base.w, base.dw, base.a);
    let (mut pw, mut pdw, mut pa) = (
        [Vector3::zeros(); 6],
        [Vector3::zeros(); 6],
        [Vector3::zeros(); 6],
    );
    let mut prev = &l0.pose;
    for i in 0..6 {
        z[i] = prev.rotation.matrix().column(2).into_owned();
        let wz = z[i] * qd[i];
        let w_new = w + wz;
        dw += w.cross(&wz);
        w = w_new;
        link[i] = frames[i].translation.vector - prev.translation.vector;
        let r = &link[i];
        a_o += dw.cross(r) + w.cross(&w.cross(r));
        (pw[i], pdw[i], pa[i]) = (w, dw, a_o);
        prev = &frames[i];
    }
    let qdd = jac.solve(&(l6.a - pa[5]), &(l6.dw - pdw[5]));
    // ChainDynamics::motion_with_rate_pass_into and the wrenches, for the massive bodies only
    let base_m = chain_body_motion(&d.base_body, &l0.pose, &base);
    out.inertial = [Wrench::ZERO; 7];
    out.inertial[0] = body_inertial_wrench(&d.base_body, &base_m, gravity);
    mass.0 += d.base_body.mass;
    mass.1 += d.base_body.mass * base_m.com.coords;
    let last = d.bodies.iter().rposition(|b| !massless(b));
    let (mut e, mut f) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..last.map_or(0, |l| l + 1) {
        e += z[i] * qdd[i];
        f += e.cross(&link[i]);
        let b = &d.bodies[i];
        if massless(b) {
            continue;
        }
        let (rot, o) = (*frames[i].rotation.matrix(), frames[i].translation.vector);
        let rc = rot * b.com;
        let (w, dw) = (pw[i], pdw[i] + e);
        let m = BodyMotion {
            rotation: rot,
            origin: o.into(),
            v_origin: Vector3::zeros(),
            a_origin: Vector3::zeros(),
            com: Point3::from(o) + rc,
            v_com: Vector3::zeros(),
            a_com: (pa[i] + f) + dw.cross(&rc) + w.cross(&w.cross(&rc)),
            w,
            dw,
        };
        out.inertial[i + 1] = body_inertial_wrench(b, &m, gravity);
        mass.0 += b.mass;
        mass.1 += b.mass * m.com.coords;
    }
    out.q = q;
    out.qd = qd;
    out.qdd = qdd;
    out.axes[0] = (base_m.rotation * Vector3::z(), base_m.origin);
    for i in 1..6 {
        let f = &frames[i - 1];
        out.axes[i] = (
            f.rotation.matrix() * Vector3::z(),
            Point3::from(f.translation.vector),
        );
    }
    Ok(super::LegLoads::total_of(&out.inertial))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::body_inertial_wrench;
    use crate::gait::{experiment, BipedRobot, GaitPlan, ZmpDesign};

    /// `leg_loads_into` gives the numbers of the full motion of `leg_state_into`, bit for bit (the massless
    /// links' zero wrenches included), with and without the joint angles.
    #[test]
    fn leg_loads_equal_the_full_motion_bit_for_bit() {
        let robot = BipedRobot::default_robot();
        let g = Vector3::new(0.3, 0.0, -9.8);
        for e in 1..=3 {
            let p = experiment(e).unwrap().params;
            let plan = GaitPlan::cyclic(&robot, &p, 1, ZmpDesign::default()).unwrap();
            for k in 0..=40 {
                let t = plan.duration() * k as f64 / 40.0;
                let inst = plan.at(t);
                for (leg, foot, side) in [
                    (&robot.left, &inst.left, Side::Left),
                    (&robot.right, &inst.right, Side::Right),
                ] {
                    let full = leg_state(leg, foot, &inst.hip, side, t).unwrap();
                    let d = &leg.dynamics;
                    let m = &full.motion;
                    let inertial: [crate::dynamics::Wrench; 7] = std::array::from_fn(|i| {
                        if i == 0 {
                            body_inertial_wrench(&d.base_body, &m.base, &g)
                        } else {
                            body_inertial_wrench(&d.bodies[i - 1], &m.links[i - 1], &g)
                        }
                    });
                    for angles in [true, false] {
                        let mut out = crate::gait::LegLoads::ZERO;
                        let mut mass = (0.0, Vector3::zeros());
                        let total = leg_loads_into(
                            leg, foot, &inst.hip, side, t, &g, angles, &mut out, &mut mass,
                        )
                        .unwrap();
                        if angles {
                            assert_eq!(out.q, full.q);
                        } else {
                            assert!(out.q.iter().all(|q| q.is_nan()));
                        }
                        assert_eq!((out.qd, out.qdd), (full.qd, full.qdd));
                        assert_eq!(out.inertial, inertial);
                        assert_eq!(total, crate::gait::LegLoads::total_of(&inertial));
                        for i in 0..6 {
                            let b = m.body(i);
                            assert_eq!(out.axes[i], (b.rotation * Vector3::z(), b.origin));
                        }
                        // what Known::fill added before: every body, massless ones too
                        let mut sum = (0.0, Vector3::zeros());
                        for i in 0..7 {
                            let b = if i == 0 {
                                &d.base_body
                            } else {
                                &d.bodies[i - 1]
                            };
                            sum.0 += b.mass;
                            sum.1 += b.mass * m.body(i).com.coords;
                        }
                        assert_eq!(mass, sum);
                    }
                }
            }
        }
    }
}
