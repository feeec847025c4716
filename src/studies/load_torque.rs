//! The load-torque study of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis,
//! Korea Maritime University, 2007, ch. 4: the motor load torque of the three ball-screw joints (shoulder,
//! elbow, wrist), static, dynamic and the thesis's lumped form (eqs. (4.1)–(4.5)), against the rated torque of
//! Table 4.1 — over each joint's range with the other joints at the test posture, and along the lifting path
//! (a 1.5 s quintic with the nominal payload).
//!
//! [`run`] returns a [`LoadTorqueStudy`]: the largest load ratios per joint ([`JointLoad`]) and its files
//! (`load_torque_lift.csv`, `load_torque_sweep_{joint}.csv`, `load_torque_summary.csv` and the plots
//! `fig4_{4,5,6}_{joint}.svg` and `.png` of Figs. 4.4–4.6).

use super::{names, Files, StudyError};
use crate::arm::io as aio;
use crate::arm::load_torque::{
    default_lift, max_ratios, range_sweep, trajectory_loads, LoadSample,
};
use crate::arm::model::SCREW_DOFS;
use crate::arm::ArmModel;
use crate::io::plot::{Chart, Figure, Legend, Rgb, Series};
use serde::Serialize;

/// The arm's joints in the order of the model's q (Lim 2007, §2.2 and Table 3.1: q1 shoulder yaw, q2 shoulder
/// pitch, q3 elbow pitch, q4 wrist pitch, q5 wrist roll), as the figures name them.
pub const ARM_JOINTS: [&str; 5] = [
    "shoulder yaw",
    "shoulder pitch",
    "elbow pitch",
    "wrist pitch",
    "wrist roll",
];

/// The screw joints, in the order of the model's screws.
pub const JOINTS: [&str; 3] = ["shoulder", "elbow", "wrist"];

/// The largest ratios of load torque to rated torque of one screw joint (`load_torque_summary.csv`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointLoad {
    pub joint: &'static str,
    /// Rated continuous motor torque (N·mm, Table 4.1).
    pub rated_nmm: f64,
    pub max_ratio_static_range: f64,
    pub max_ratio_lumped_range: f64,
    pub max_ratio_static_lift: f64,
    pub max_ratio_dynamic_lift: f64,
    pub max_ratio_lumped_lift: f64,
    /// 1 − the largest of the static range, static lift and dynamic lift ratios.
    pub margin: f64,
}

/// The study's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LoadTorqueStudy {
    /// Payload at the gripper (kg, the model's nominal payload).
    pub payload_kg: f64,
    pub joints: Vec<JointLoad>,
    /// The files (name in the output directory, contents).
    #[serde(skip)]
    pub files: Files,
}

/// Columns of the lift and sweep tables after the first: `q1..q5` (deg), then per joint its stroke, forces,
/// torques and ratios.
fn header() -> Vec<String> {
    let mut header: Vec<String> = vec!["t_s".into()];
    header.extend((1..=5).map(|i| format!("q{i}_deg")));
    for n in JOINTS {
        for c in [
            "stroke_mm",
            "force_static_N",
            "motor_static_Nmm",
            "motor_dynamic_Nmm",
            "motor_lumped_Nmm",
            "ratio_static",
            "ratio_dynamic",
        ] {
            header.push(format!("{n}_{c}"));
        }
    }
    header
}

fn row(s: &LoadSample) -> Vec<f64> {
    let mut r = vec![s.t];
    r.extend(s.q.iter().map(|x| x.to_degrees()));
    for k in 0..3 {
        r.extend([
            s.stat.stroke[k] * 1e3,
            s.stat.force[k],
            s.stat.motor_torque[k] * 1e3,
            s.dynamic.motor_torque[k] * 1e3,
            s.lumped.motor_torque[k] * 1e3,
            s.stat.ratio[k],
            s.dynamic.ratio[k],
        ]);
    }
    r
}

/// Runs the study on `m` with its nominal payload: the lifting path (150 samples) and each joint's range
/// (120 samples).
pub fn run(m: &ArmModel) -> Result<LoadTorqueStudy, StudyError> {
    let payload = m.nominal_payload;
    let (qa, qb, t_total) = default_lift(m);
    let traj = trajectory_loads(m, payload, &qa, &qb, t_total, 150)?;
    let mut sweeps = Vec::new();
    for k in 0..3 {
        sweeps.push(range_sweep(m, payload, k, &m.test_posture, 120)?);
    }
    let header = header();
    let mut files: Files = vec![(
        "load_torque_lift.csv".into(),
        aio::csv_text(&header, &traj.iter().map(row).collect::<Vec<_>>()).into_bytes(),
    )];
    let rt = max_ratios(&traj);
    let mut joints = Vec::new();
    for (k, sw) in sweeps.iter().enumerate() {
        let mut h = header.clone();
        h[0] = format!("{}_deg", JOINTS[k]);
        let rows: Vec<Vec<f64>> = sw
            .iter()
            .map(|s| {
                let mut r = row(s);
                r[0] = s.t.to_degrees();
                r
            })
            .collect();
        files.push((
            format!("load_torque_sweep_{}.csv", JOINTS[k]),
            aio::csv_text(&h, &rows).into_bytes(),
        ));
        let rs = max_ratios(sw);
        let rated = m.screws[k].rated_torque * 1e3;
        let worst = rs[0][k].max(rt[0][k]).max(rt[1][k]);
        joints.push(JointLoad {
            joint: JOINTS[k],
            rated_nmm: rated,
            max_ratio_static_range: rs[0][k],
            max_ratio_lumped_range: rs[2][k],
            max_ratio_static_lift: rt[0][k],
            max_ratio_dynamic_lift: rt[1][k],
            max_ratio_lumped_lift: rt[2][k],
            margin: 1.0 - worst,
        });
        files.extend(figure(m, payload, k, sw, &traj, rated).files(&format!(
            "fig4_{}_{}",
            4 + k,
            JOINTS[k]
        ))?);
    }
    let srows: Vec<Vec<f64>> = joints
        .iter()
        .enumerate()
        .map(|(k, j)| {
            vec![
                (k + 2) as f64,
                j.rated_nmm,
                j.max_ratio_static_range,
                j.max_ratio_lumped_range,
                j.max_ratio_static_lift,
                j.max_ratio_dynamic_lift,
                j.max_ratio_lumped_lift,
                j.margin,
            ]
        })
        .collect();
    let sh = names(&[
        "joint_index",
        "rated_Nmm",
        "max_ratio_static_range",
        "max_ratio_lumped_range",
        "max_ratio_static_lift",
        "max_ratio_dynamic_lift",
        "max_ratio_lumped_lift",
        "margin",
    ]);
    files.push((
        "load_torque_summary.csv".into(),
        aio::csv_text(&sh, &srows).into_bytes(),
    ));
    Ok(LoadTorqueStudy {
        payload_kg: payload,
        joints,
        files,
    })
}

/// Figs. 4.4–4.6 for screw `k`: motor torque against the joint angle over the range and along the lift, with
/// the rating line. (The title is part of the published figure and is kept as it has been written.)
fn figure(
    m: &ArmModel,
    payload: f64,
    k: usize,
    sweep: &[LoadSample],
    traj: &[LoadSample],
    rated: f64,
) -> Figure {
    let i = SCREW_DOFS[k];
    let pts = |samples: &[LoadSample], f: &dyn Fn(&LoadSample) -> f64| -> Vec<(f64, f64)> {
        samples
            .iter()
            .map(|s| (s.q[i].to_degrees(), f(s)))
            .collect()
    };
    let sweep_pts = pts(sweep, &|s| s.stat.motor_torque[k] * 1e3);
    let lumped_pts = pts(sweep, &|s| s.lumped.motor_torque[k] * 1e3);
    let ts = pts(traj, &|s| s.stat.motor_torque[k] * 1e3);
    let td = pts(traj, &|s| s.dynamic.motor_torque[k] * 1e3);
    let (xlo, xhi) = (m.q_range[i][0].to_degrees(), m.q_range[i][1].to_degrees());
    let rating = [(xlo, rated), (xhi, rated)];
    let title = format!(
        "{} motor load torque, {payload} kg payload (cf. Lim 2007, Fig. 4.{})",
        JOINTS[k],
        4 + k
    );
    let line = |label: &str, pts: &[(f64, f64)], c: Rgb| Series::rgb(label, pts.to_vec(), c);
    Chart::new(
        &title,
        &format!("q{} ({}) [deg]", i + 1, ARM_JOINTS[i]),
        "motor torque [N·mm]",
    )
    .y_from_zero()
    .legend(Legend::UpperLeft)
    .with(line(
        "static, joint range (others at test posture)",
        &sweep_pts,
        (0x1f, 0x77, 0xb4),
    ))
    .with(
        line(
            "thesis lumped load (4.1)-(4.3), joint range",
            &lumped_pts,
            (0x94, 0x67, 0xbd),
        )
        .dashed(),
    )
    .with(line("static, lifting path", &ts, (0x2c, 0xa0, 0x2c)))
    .with(line(
        "dynamic, lifting path (1.5 s quintic)",
        &td,
        (0xff, 0x7f, 0x0e),
    ))
    .with(
        line(
            "rated continuous torque (Table 4.1)",
            &rating,
            (0xd6, 0x27, 0x28),
        )
        .dashed(),
    )
    .figure(760, 480)
}
