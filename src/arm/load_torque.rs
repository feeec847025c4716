//! Load torque of the ball-screw joints (Lim (2007) ch. 4, eqs. (4.1)–(4.5), Table 4.1).
//!
//! For each pitch joint `k` (shoulder, elbow, wrist) at a state `(q, q̇, q̈)` with payload:
//! joint torque `τ_k` (gravity only, or full inverse dynamics), axial screw force `F_k = τ_k / (∂d_k/∂q_k)`
//! (power balance; the thesis's constant arm `e3` as [`ForceMapping::ThesisConstantArm`]), motor torque
//! `τ_m = |F| l_b / (2π η A)` (4.5), ratio to the rated continuous torque of Table 4.1.
//!
//! The thesis's own moment (4.1)–(4.3), `F_i = M_i L_i2 cos θ_i2 / (L_i1 cos θ_i1)`, lumps the load `M_i`
//! (payload + self weight distal to the joint: 16.7 / 13.2 / 11.7 kgf) at the gripper centre, so the moment is
//! `M_i g` times the horizontal distance from the joint axis to the gripper centre; `L_i1 cos θ_i1` is the
//! moment arm of the screw force, i.e. `∂d/∂q` here. [`thesis_lumped_torque`] computes that moment.
//!
//! The trajectory: the thesis starts from the posture of largest load and drives all joints together (ch. 4). The
//! default path starts stretched horizontally (the load-test posture) and ends with the load drawn in
//! (upper arm 50° down, forearm 10° up, hand kept horizontal), on a quintic time law.

use super::error::ArmResult;
use super::model::{ArmModel, Vector5, N, SCREW_DOFS};
use super::slider_crank::ForceMapping;
use nalgebra::Point3;

/// Motor load of the three screw joints at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewLoad {
    /// Joint torques of q2, q3, q4 (N·m).
    pub joint_torque: [f64; 3],
    /// Strokes (m).
    pub stroke: [f64; 3],
    /// Axial screw forces (N).
    pub force: [f64; 3],
    /// Motor torques (N·m), eq. (4.5), magnitude.
    pub motor_torque: [f64; 3],
    /// Motor torque / rated continuous torque.
    pub ratio: [f64; 3],
}

/// Screw loads for joint torques `tau` at posture `q`.
pub fn screw_load(
    model: &ArmModel,
    mapping: ForceMapping,
    q: &Vector5,
    tau: &Vector5,
) -> ArmResult<ScrewLoad> {
    let st = model.strokes(q)?;
    let mut out = ScrewLoad {
        joint_torque: [0.0; 3],
        stroke: [0.0; 3],
        force: [0.0; 3],
        motor_torque: [0.0; 3],
        ratio: [0.0; 3],
    };
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        let drive = &model.screws[k];
        let f = drive.joint.force_of_torque(mapping, &st[k], tau[i]);
        let tm = drive.motor_torque_of_force(f.abs());
        out.joint_torque[k] = tau[i];
        out.stroke[k] = st[k].d;
        out.force[k] = f;
        out.motor_torque[k] = tm;
        out.ratio[k] = tm / drive.rated_torque;
    }
    Ok(out)
}

/// Static gravity torque of the arm with `payload` at `q` (N·m).
pub fn static_torque(model: &ArmModel, payload: f64, q: &Vector5) -> Vector5 {
    model
        .dynamics(payload)
        .gravity_torque(q, &model.gravity_vector())
}

/// The thesis's lumped moment (4.1)–(4.3): `M_k g × horizontal distance` from the axis of joint `k` to the
/// gripper centre, with `M_k` = payload + the masses of links `k..5` (N·m, signed like the gravity torque).
pub fn thesis_lumped_torque(model: &ArmModel, payload: f64, q: &Vector5) -> Vector5 {
    let frames = model.frames(q);
    let grip = frames[4] * Point3::from(model.gripper_point);
    let g = model.gravity_vector();
    let mut tau = Vector5::zeros();
    for i in 1..=N {
        let m_i: f64 = payload + model.links[i - 1..].iter().map(|l| l.mass).sum::<f64>();
        let (z, o) = model.chain.joint_axis(&frames, i);
        // Φ_i = −z·((p − o) × m g)
        tau[i - 1] = -z.dot(&(grip - o).cross(&(g * m_i)));
    }
    tau
}

/// Quintic (minimum-jerk) interpolation from `qa` to `qb` in time `t_total`: `(q, q̇, q̈)` at `t`.
pub fn quintic(qa: &Vector5, qb: &Vector5, t_total: f64, t: f64) -> (Vector5, Vector5, Vector5) {
    let u = (t / t_total).clamp(0.0, 1.0);
    let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    let sd = 30.0 * u * u * (1.0 - u) * (1.0 - u) / t_total;
    let sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (t_total * t_total);
    let dq = qb - qa;
    (qa + dq * s, dq * sd, dq * sdd)
}

/// The default lifting path: start (stretched, largest load) and end postures (rad), and its duration (s).
pub fn default_lift(model: &ArmModel) -> (Vector5, Vector5, f64) {
    let start = model.test_posture;
    let end = Vector5::new(
        0.0,
        (-50f64).to_radians(),
        60f64.to_radians(),
        80f64.to_radians(),
        0.0,
    );
    (start, end, 1.5)
}

/// One sample of a load-torque study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadSample {
    /// Time (s) along the trajectory, or the sweep parameter.
    pub t: f64,
    /// Joint angles (rad).
    pub q: Vector5,
    /// Static (gravity) screw loads.
    pub stat: ScrewLoad,
    /// Screw loads of the full inverse dynamics (inertia included).
    pub dynamic: ScrewLoad,
    /// Screw loads of the thesis's lumped moment (4.1)–(4.3).
    pub lumped: ScrewLoad,
}

/// Load along the trajectory `qa → qb` in `t_total`, `n + 1` samples, with `payload` (kg).
pub fn trajectory_loads(
    model: &ArmModel,
    payload: f64,
    qa: &Vector5,
    qb: &Vector5,
    t_total: f64,
    n: usize,
) -> ArmResult<Vec<LoadSample>> {
    let dynm = model.dynamics(payload);
    let mut out = Vec::with_capacity(n + 1);
    for j in 0..=n {
        let t = t_total * j as f64 / n as f64;
        let (q, qd, qdd) = quintic(qa, qb, t_total, t);
        model.check_q(&q)?;
        let tau_s = static_torque(model, payload, &q);
        let tau_d = model.rnea(&dynm, &q, &qd, &qdd);
        let tau_l = thesis_lumped_torque(model, payload, &q);
        out.push(LoadSample {
            t,
            q,
            stat: screw_load(model, model.force_mapping, &q, &tau_s)?,
            dynamic: screw_load(model, model.force_mapping, &q, &tau_d)?,
            lumped: screw_load(model, model.force_mapping, &q, &tau_l)?,
        });
    }
    Ok(out)
}

/// Static load over the whole range of screw joint `k` (0 = shoulder, 1 = elbow, 2 = wrist), the other joints
/// at `base` (the load-test posture by default), `n + 1` samples; `dynamic` equals `stat` here.
pub fn range_sweep(
    model: &ArmModel,
    payload: f64,
    k: usize,
    base: &Vector5,
    n: usize,
) -> ArmResult<Vec<LoadSample>> {
    let i = SCREW_DOFS[k];
    let [lo, hi] = model.q_range[i];
    let mut out = Vec::with_capacity(n + 1);
    for j in 0..=n {
        let mut q = *base;
        q[i] = lo + (hi - lo) * j as f64 / n as f64;
        let tau_s = static_torque(model, payload, &q);
        let tau_l = thesis_lumped_torque(model, payload, &q);
        let stat = screw_load(model, model.force_mapping, &q, &tau_s)?;
        out.push(LoadSample {
            t: q[i],
            q,
            stat,
            dynamic: stat,
            lumped: screw_load(model, model.force_mapping, &q, &tau_l)?,
        });
    }
    Ok(out)
}

/// Largest ratio to the rated torque of each screw joint over `samples`: (static, dynamic, lumped).
#[allow(clippy::needless_range_loop)]
pub fn max_ratios(samples: &[LoadSample]) -> [[f64; 3]; 3] {
    let mut r = [[0.0f64; 3]; 3];
    for s in samples {
        for k in 0..3 {
            r[0][k] = r[0][k].max(s.stat.ratio[k]);
            r[1][k] = r[1][k].max(s.dynamic.ratio[k]);
            r[2][k] = r[2][k].max(s.lumped.ratio[k]);
        }
    }
    r
}
