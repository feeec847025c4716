//! 6-DOF leg inverse kinematics (Kim & Kim, eq. (2.3), "algebraic [6]"): closed form for the paper's leg, in which
//! joints 4–6 meet at the hip-joint centre (o4 = o5 = o6).
//!
//! 1. The hip-joint centre p (in {L0}) fixes q1: (p − o1)·z1 = 0 gives q1 = atan2(p_y, p_x) (the 1 mm offset a1
//!    lies along x1 ⟂ z1 and drops out).
//! 2. In {L1} the ankle-pitch / knee pair is a planar two-link arm of lengths a2 and d4; the knee bends forward.
//! 3. The hip rotation R36 = R03ᵀ R06 is split as Rz(q4)Rx(π/2)Rz(q5)Rx(π/2)Rz(q6)Rx(π/2): the third column of
//!    R36·Rx(π/2)ᵀ is (cos q4 sin q5, sin q4 sin q5, −cos q5), the branch with sin q5 > 0 is the one of the home pose.
//!
//! Rates and accelerations come from the 6×6 geometric Jacobian of {L6}: with the foot (base) and the hip
//! frame moving, $J\dot q = V_{L6} - V_{L6}^{\text{base}}$ and $J\ddot q = A_{L6} - A_{L6}(\ddot q = 0)$.

use super::error::{GaitError, Result};
use super::plan::FrameState;
use super::robot::{Leg, Side};
use crate::dynamics::{BodyMotion, ChainMotion};
use crate::kinematics::Pose;
use nalgebra::{Matrix3, Point3, Rotation3, SMatrix, SVector, Vector3, Vector6};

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

fn rz(q: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), q).matrix()
}

const RX90: Matrix3<f64> = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);

/// Joint angles placing {L6} at `target` (pose of {L6} in {L0}). `time` labels errors.
pub fn leg_ik(leg: &Leg, target: &Pose, side: Side, time: f64) -> Result<SVector<f64, 6>> {
    let j = &leg.dynamics.chain.joints;
    let p = target.translation.vector;
    let q1 = p.y.atan2(p.x) - j[0].theta_offset;
    let f1 = j[0].transform(q1);
    let p1 = f1.inverse_transform_point(&Point3::from(p));
    let (l1, l2) = (j[1].a, j[3].d);
    let r2 = p1.x * p1.x + p1.y * p1.y;
    let dist = r2.sqrt();
    let cos_knee = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    if !(-1.0..=1.0).contains(&cos_knee) || !p.iter().all(|v| v.is_finite()) {
        return Err(GaitError::Unreachable {
            leg: side.name(),
            time,
            distance: dist,
            reach: l1 + l2,
        });
    }
    // o4 = l1 (c2, s2) + l2 (cos φ, sin φ), φ = q2 + q3 − π/2; knee forward: φ − q2 = −acos
    let bend = -cos_knee.acos();
    let q3 = std::f64::consts::FRAC_PI_2 + bend - j[2].theta_offset;
    let q2 = p1.y.atan2(p1.x) - (l2 * bend.sin()).atan2(l1 + l2 * bend.cos()) - j[1].theta_offset;
    let r03 = *(j[0].transform(q1) * j[1].transform(q2) * j[2].transform(q3))
        .rotation
        .matrix();
    let r36 = r03.transpose() * target.rotation.matrix();
    let m = r36 * RX90.transpose();
    let c = m.column(2);
    let q5 = (c.x * c.x + c.y * c.y).sqrt().atan2(-c.z);
    let q4 = c.y.atan2(c.x);
    let k = (rz(q4) * RX90 * rz(q5) * RX90).transpose() * m;
    let q6 = k[(1, 0)].atan2(k[(0, 0)]);
    let mut q = SVector::<f64, 6>::new(
        q1,
        q2,
        q3,
        q4 - j[3].theta_offset,
        q5 - j[4].theta_offset,
        q6 - j[5].theta_offset,
    );
    // keep the branch continuous with the home pose (angles within π of it)
    for i in 0..6 {
        let d = q[i] - leg.home[i];
        q[i] -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
    }
    Ok(q)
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
    let l0 = foot.then(&leg.foot_to_l0);
    let l6 = hip.then(&leg.hip_to_l6);
    let target = l0.pose.inverse() * l6.pose;
    let q = leg_ik(leg, &target, side, time)?;
    let d = &leg.dynamics;
    let base = l0.base_motion();
    let frames = d.chain.forward_from(&l0.pose, &q);
    let o6 = Point3::from(frames[5].translation.vector);
    let jac: SMatrix<f64, 6, 6> = d.chain.jacobian_from(&l0.pose, &frames, 6, &o6);
    let lu = jac.lu();
    let det = lu.determinant();
    if det.abs() < 1e-8 {
        return Err(GaitError::Singular {
            leg: side.name(),
            time,
            det,
        });
    }
    let r = o6 - Point3::from(l0.pose.translation.vector);
    let v_base = l0.v + l0.w.cross(&r);
    let rhs_v = Vector6::new(
        l6.v.x - v_base.x,
        l6.v.y - v_base.y,
        l6.v.z - v_base.z,
        l6.w.x - l0.w.x,
        l6.w.y - l0.w.y,
        l6.w.z - l0.w.z,
    );
    let qd = lu.solve(&rhs_v).expect("non-singular leg Jacobian");
    // {L6}'s acceleration at q̈ = 0: the recursion of `ChainDynamics::motion_with_frames` (the same operations
    // in the same order, so the same bits) for the last frame only, without the bodies' motions
    let (mut w, mut dw, mut a_o) = (base.w, base.dw, base.a);
    let mut prev = l0.pose.translation.vector;
    let mut z = l0.pose.rotation * Vector3::z();
    for i in 0..6 {
        let wz = z * qd[i];
        let w_new = w + wz;
        dw += z * 0.0 + w.cross(&wz);
        w = w_new;
        let o = frames[i].translation.vector;
        let r = o - prev;
        a_o += dw.cross(&r) + w.cross(&w.cross(&r));
        prev = o;
        z = frames[i].rotation * Vector3::z();
    }
    let da = l6.a - a_o;
    let ddw = l6.dw - dw;
    let qdd = lu
        .solve(&Vector6::new(da.x, da.y, da.z, ddw.x, ddw.y, ddw.z))
        .expect("non-singular leg Jacobian");
    out.q = q;
    out.qd = qd;
    out.qdd = qdd;
    out.motion = d.motion_with_frames(&l0.pose, frames, &qd, &qdd, &base);
    Ok(())
}
