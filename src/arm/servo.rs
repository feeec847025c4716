//! Servo error of the screw joints (Lim (2007) sec. 5.4, Table 5.5): encoder counts → motor angle → reduction →
//! screw stroke → joint angle → gripper displacement through the arm's kinematics; the identification of the
//! encoder resolution and of the servo gains from Table 5.5; the forward model payload → counts → sag.
//!
//! Chain for screw joint `k` (shoulder, elbow, wrist) with `N` counts per motor revolution:
//!
//! ```text
//! Δθ_motor = 2π n/N,   Δd = l_b n / (A N),   Δq = Δd / |∂d/∂q|   (sign: the joint droops under gravity)
//! gripper displacement = |p(q0 + Δq) − p(q0)|   (full forward kinematics, not a linearisation)
//! ```
//!
//! **Identification 1 (encoder resolution).** Table 5.5 gives, per payload, the counts of the three motors and
//! the gripper displacement the thesis derived from them — but not how. With the arm data and the load-test
//! posture fixed, the only free scale is `N`; [`fit_encoder_resolution`] finds it by least squares on the
//! displacement column (Gauss–Newton on `u = 1/N`, started from the linearised closed form).
//!
//! **Identification 2 (servo gain).** A position loop with proportional gain `k_p` (motor torque per count of
//! error) holds the payload's static motor torque `τ_m` (eq. (4.5)) with `n = τ_m / k_p` counts.
//! [`fit_servo_gain`] fits one `k_p` per joint (least squares through the origin over the ten loads). The
//! equivalent joint stiffness at the posture is `k_q = 2π η A² N k_p (∂d/∂q)² / l_b²`.
//!
//! The data points are loaded from the seed's CSV by the caller; nothing here returns table values.

use super::error::{ArmError, ArmResult};
use super::load_torque::static_torque;
use super::model::{ArmModel, Vector5, SCREW_DOFS};

/// One row of Table 5.5 (SI): payload (kg), counts of the shoulder, elbow and wrist motors, gripper
/// displacement (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoRow {
    /// Payload (kg).
    pub load: f64,
    /// Encoder counts of the shoulder, elbow, wrist motors (q2, q3, q4).
    pub counts: [f64; 3],
    /// Gripper displacement (m).
    pub displacement: f64,
}

/// Direction in which each screw joint droops under the gravity of the arm with `payload` at `q0`: `−sign(Φ_k)`.
pub fn droop_signs(model: &ArmModel, q0: &Vector5, payload: f64) -> [f64; 3] {
    let phi = static_torque(model, payload, q0);
    let mut s = [0.0; 3];
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        s[k] = if phi[i] > 0.0 { -1.0 } else { 1.0 };
    }
    s
}

/// Joint-angle error (rad) of encoder counts `counts` (shoulder, elbow, wrist) at posture `q0`, drooping along
/// `signs`.
pub fn joint_error_of_counts(
    model: &ArmModel,
    q0: &Vector5,
    counts: &[f64; 3],
    counts_per_rev: f64,
    signs: &[f64; 3],
) -> ArmResult<Vector5> {
    let st = model.strokes(q0)?;
    let mut dq = Vector5::zeros();
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        let d = &model.screws[k];
        let dd = d.lead * counts[k] / (d.reduction * counts_per_rev);
        dq[i] = signs[k] * dd / st[k].dd_dq.abs();
    }
    Ok(dq)
}

/// Gripper displacement (m) of joint error `dq` at `q0`, through the full forward kinematics.
pub fn gripper_displacement(model: &ArmModel, q0: &Vector5, dq: &Vector5) -> f64 {
    (model.gripper_position(&(q0 + dq)) - model.gripper_position(q0)).norm()
}

/// Result of the encoder-resolution fit.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolutionFit {
    /// Identified encoder counts per motor revolution.
    pub counts_per_rev: f64,
    /// Start value of the iteration (linearised closed form).
    pub linear_estimate: f64,
    /// Model displacement per row (m).
    pub predicted: Vec<f64>,
    /// Model − table per row (m).
    pub residual: Vec<f64>,
    /// Root mean square of the residuals (m).
    pub rms: f64,
    /// Largest |residual| (m).
    pub max_abs: f64,
}

/// Identifies the encoder resolution from the rows of Table 5.5 at posture `q0` (see the module docs).
pub fn fit_encoder_resolution(
    model: &ArmModel,
    q0: &Vector5,
    rows: &[ServoRow],
) -> ArmResult<ResolutionFit> {
    if rows.is_empty() {
        return Err(ArmError::Fit {
            what: "encoder resolution",
            reason: "no data rows".into(),
        });
    }
    let signs = droop_signs(model, q0, model.nominal_payload);
    let jac = model
        .gripper_jacobian(q0)
        .fixed_view::<3, 5>(0, 0)
        .into_owned();
    // y_i(u) with u = 1/N
    let disp = |u: f64, r: &ServoRow| -> ArmResult<f64> {
        Ok(gripper_displacement(
            model,
            q0,
            &joint_error_of_counts(model, q0, &r.counts, 1.0 / u, &signs)?,
        ))
    };
    // linearised: y_i ≈ u x_i, x_i = |J Δq_i(N = 1)|
    let mut sxy = 0.0;
    let mut sxx = 0.0;
    for r in rows {
        let x = (jac * joint_error_of_counts(model, q0, &r.counts, 1.0, &signs)?).norm();
        sxy += x * r.displacement;
        sxx += x * x;
    }
    if sxx <= 0.0 {
        return Err(ArmError::Fit {
            what: "encoder resolution",
            reason: "all counts are zero".into(),
        });
    }
    let mut u = sxy / sxx;
    let linear_estimate = 1.0 / u;
    for _ in 0..20 {
        let h = 1e-6 * u;
        let (mut num, mut den) = (0.0, 0.0);
        for r in rows {
            let y = disp(u, r)?;
            let dy = (disp(u + h, r)? - disp(u - h, r)?) / (2.0 * h);
            num += dy * (r.displacement - y);
            den += dy * dy;
        }
        let step = num / den;
        u += step;
        if step.abs() < 1e-14 * u {
            break;
        }
    }
    let mut predicted = Vec::with_capacity(rows.len());
    let mut residual = Vec::with_capacity(rows.len());
    for r in rows {
        let y = disp(u, r)?;
        predicted.push(y);
        residual.push(y - r.displacement);
    }
    let rms = (residual.iter().map(|e| e * e).sum::<f64>() / rows.len() as f64).sqrt();
    let max_abs = residual.iter().fold(0.0f64, |a, e| a.max(e.abs()));
    Ok(ResolutionFit {
        counts_per_rev: 1.0 / u,
        linear_estimate,
        predicted,
        residual,
        rms,
        max_abs,
    })
}

/// Static motor torque (N·m, magnitude) of each screw motor that holds `payload` beyond the arm's own weight at
/// `q0` (eq. (4.5), power-balance screw force).
pub fn payload_motor_torque(model: &ArmModel, q0: &Vector5, payload: f64) -> ArmResult<[f64; 3]> {
    let dtau = static_torque(model, payload, q0) - static_torque(model, 0.0, q0);
    let st = model.strokes(q0)?;
    let mut out = [0.0; 3];
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        let f = model.screws[k]
            .joint
            .force_of_torque(model.force_mapping, &st[k], dtau[i]);
        out[k] = model.screws[k].motor_torque_of_force(f.abs());
    }
    Ok(out)
}

/// Result of the servo-gain fit.
#[derive(Debug, Clone, PartialEq)]
pub struct GainFit {
    /// Motor torque per count of error of the shoulder, elbow, wrist loops (N·m/count).
    pub gain: [f64; 3],
    /// Equivalent joint stiffness at the fit posture (N·m/rad).
    pub joint_stiffness: [f64; 3],
    /// Model counts per row.
    pub predicted: Vec<[f64; 3]>,
    /// RMS of the count residuals per joint (counts).
    pub rms: [f64; 3],
    /// RMS of the count residuals relative to the RMS of the counts.
    pub rel_rms: [f64; 3],
}

/// Equivalent joint stiffness (N·m/rad) of screw joint `k` with gain `kp` (N·m/count) at posture `q`.
pub fn joint_stiffness(
    model: &ArmModel,
    q: &Vector5,
    k: usize,
    kp: f64,
    counts_per_rev: f64,
) -> ArmResult<f64> {
    let st = model.strokes(q)?;
    let d = &model.screws[k];
    let j = st[k].dd_dq;
    Ok(std::f64::consts::TAU
        * d.efficiency
        * d.reduction
        * d.reduction
        * counts_per_rev
        * kp
        * j
        * j
        / (d.lead * d.lead))
}

/// Identifies the servo gains from the rows of Table 5.5 at posture `q0` (see the module docs).
pub fn fit_servo_gain(
    model: &ArmModel,
    q0: &Vector5,
    rows: &[ServoRow],
    counts_per_rev: f64,
) -> ArmResult<GainFit> {
    if rows.is_empty() {
        return Err(ArmError::Fit {
            what: "servo gain",
            reason: "no data rows".into(),
        });
    }
    let tm: Vec<[f64; 3]> = rows
        .iter()
        .map(|r| payload_motor_torque(model, q0, r.load))
        .collect::<ArmResult<_>>()?;
    let mut gain = [0.0; 3];
    let mut stiff = [0.0; 3];
    let mut rms = [0.0; 3];
    let mut rel = [0.0; 3];
    let mut predicted = vec![[0.0; 3]; rows.len()];
    for k in 0..3 {
        let stp: f64 = rows.iter().zip(&tm).map(|(r, t)| t[k] * r.counts[k]).sum();
        let stt: f64 = tm.iter().map(|t| t[k] * t[k]).sum();
        if stp <= 0.0 || stt <= 0.0 {
            return Err(ArmError::Fit {
                what: "servo gain",
                reason: format!("joint {}: no load or no counts", k + 2),
            });
        }
        gain[k] = stt / stp;
        stiff[k] = joint_stiffness(model, q0, k, gain[k], counts_per_rev)?;
        let mut se = 0.0;
        let mut sp = 0.0;
        for (n, r) in rows.iter().enumerate() {
            predicted[n][k] = tm[n][k] / gain[k];
            se += (predicted[n][k] - r.counts[k]).powi(2);
            sp += r.counts[k].powi(2);
        }
        rms[k] = (se / rows.len() as f64).sqrt();
        rel[k] = (se / sp).sqrt();
    }
    Ok(GainFit {
        gain,
        joint_stiffness: stiff,
        predicted,
        rms,
        rel_rms: rel,
    })
}

/// Forward model: counts, joint droop and gripper sag (m) of `payload` at `q0` with gains `gain` (N·m/count).
pub fn payload_sag(
    model: &ArmModel,
    q0: &Vector5,
    payload: f64,
    gain: &[f64; 3],
    counts_per_rev: f64,
) -> ArmResult<([f64; 3], Vector5, f64)> {
    let tm = payload_motor_torque(model, q0, payload)?;
    let counts = [tm[0] / gain[0], tm[1] / gain[1], tm[2] / gain[2]];
    let signs = droop_signs(model, q0, payload.max(model.nominal_payload));
    let dq = joint_error_of_counts(model, q0, &counts, counts_per_rev, &signs)?;
    Ok((counts, dq, gripper_displacement(model, q0, &dq)))
}
