//! The servo-error study of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis,
//! Korea Maritime University, 2007, ch. 5, Table 5.5: from the encoder counts the thesis recorded under 1–10 kg at
//! the load-test posture, the identification of the encoder resolution (the counts through the kinematics
//! reproduce Table 5.5's gripper displacement) and of one servo gain per screw motor; the forward model
//! (payload → counts → joint droop → gripper sag, 0–12 kg); and the thesis's own bookkeeping, Table 5.4 − 5.5 −
//! 5.3, as printed.
//!
//! [`run`] returns a [`ServoStudy`]: the identified figures ([`ServoFit`]) and its files
//! (`servo_table5_5_fit.csv`, `servo_fit.csv`, `table5_4_minus_5_5_minus_5_3.csv`, `servo_sag_vs_payload.csv`,
//! `servo_displacement.svg` and `.png`, cf. Fig. 5.3). Tables 5.3–5.5 are read from `data/`
//! ([`crate::arm::io::FEM_DEFLECTION`], [`crate::arm::io::MEASURED_DEFLECTION`],
//! [`crate::arm::io::SERVO_CORRECTION`]).

use super::load_torque::JOINTS;
use super::{names, Files, StudyError};
use crate::arm::io::{self as aio, FEM_DEFLECTION, MEASURED_DEFLECTION, SERVO_CORRECTION};
use crate::arm::servo::{fit_encoder_resolution, fit_servo_gain, payload_sag};
use crate::arm::ArmModel;
use crate::io::plot::{Chart, Legend, Rgb, Series};
use serde::Serialize;

/// The servo gain identified for one screw motor.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotorFit {
    pub joint: &'static str,
    pub servo_gain_Nmm_per_count: f64,
    pub joint_stiffness_Nm_per_rad: f64,
    /// RMS of the model's counts against Table 5.5's.
    pub count_fit_rms: f64,
    /// The same, relative to the RMS of Table 5.5's counts.
    pub count_fit_rel_rms: f64,
}

/// The identified figures (`servo_fit.csv`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ServoFit {
    pub encoder_counts_per_rev: f64,
    pub encoder_counts_per_rev_linear_estimate: f64,
    pub displacement_fit_rms_mm: f64,
    pub displacement_fit_max_abs_mm: f64,
    pub motors: Vec<MotorFit>,
}

/// The study's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ServoStudy {
    pub fit: ServoFit,
    /// The files (name in the output directory, contents).
    #[serde(skip)]
    pub files: Files,
}

/// Runs the study on `m` at its test posture.
pub fn run(m: &ArmModel) -> Result<ServoStudy, StudyError> {
    let rows = aio::servo_rows_from_table(&SERVO_CORRECTION.table()?, SERVO_CORRECTION.path)?;
    let (l3, fem) = aio::deflection_from_table(&FEM_DEFLECTION.table()?, FEM_DEFLECTION.path)?;
    let (l4, meas) =
        aio::deflection_from_table(&MEASURED_DEFLECTION.table()?, MEASURED_DEFLECTION.path)?;
    let q0 = m.test_posture;
    let res = fit_encoder_resolution(m, &q0, &rows)?;
    let gains = fit_servo_gain(m, &q0, &rows, res.counts_per_rev)?;
    let mut files = Files::new();
    // 1. identification table
    let h = names(&[
        "load_kg",
        "shoulder_counts",
        "elbow_counts",
        "wrist_counts",
        "table_displacement_mm",
        "model_displacement_mm",
        "residual_mm",
        "model_shoulder_counts",
        "model_elbow_counts",
        "model_wrist_counts",
        "forward_sag_mm",
    ]);
    let mut r = Vec::new();
    for (n, row) in rows.iter().enumerate() {
        let (_, _, sag) = payload_sag(m, &q0, row.load, &gains.gain, res.counts_per_rev)?;
        r.push(vec![
            row.load,
            row.counts[0],
            row.counts[1],
            row.counts[2],
            row.displacement * 1e3,
            res.predicted[n] * 1e3,
            res.residual[n] * 1e3,
            gains.predicted[n][0],
            gains.predicted[n][1],
            gains.predicted[n][2],
            sag * 1e3,
        ]);
    }
    files.push((
        "servo_table5_5_fit.csv".into(),
        aio::csv_text(&h, &r).into_bytes(),
    ));
    // 2. identified parameters
    let fit = ServoFit {
        encoder_counts_per_rev: res.counts_per_rev,
        encoder_counts_per_rev_linear_estimate: res.linear_estimate,
        displacement_fit_rms_mm: res.rms * 1e3,
        displacement_fit_max_abs_mm: res.max_abs * 1e3,
        motors: (0..3)
            .map(|k| MotorFit {
                joint: JOINTS[k],
                servo_gain_Nmm_per_count: gains.gain[k] * 1e3,
                joint_stiffness_Nm_per_rad: gains.joint_stiffness[k],
                count_fit_rms: gains.rms[k],
                count_fit_rel_rms: gains.rel_rms[k],
            })
            .collect(),
    };
    files.push(("servo_fit.csv".into(), fit_csv(&fit).into_bytes()));
    // 3. Table 5.4 − 5.5 − 5.3 residuals as printed
    let rh = names(&[
        "load_kg",
        "measured_mm",
        "servo_mm",
        "measured_minus_servo_mm",
        "fem_mm",
        "residual_mm",
    ]);
    let mut rr = Vec::new();
    for (n, row) in rows.iter().enumerate() {
        if l3.get(n) != Some(&row.load) || l4.get(n) != Some(&row.load) {
            return Err(StudyError::LoadColumns { row: n + 1 });
        }
        let s = row.displacement * 1e3;
        rr.push(vec![
            row.load,
            meas[n],
            s,
            meas[n] - s,
            fem[n],
            meas[n] - s - fem[n],
        ]);
    }
    files.push((
        "table5_4_minus_5_5_minus_5_3.csv".into(),
        aio::csv_text(&rh, &rr).into_bytes(),
    ));
    // 4. forward model: sag versus payload 0..12 kg
    let fh = names(&[
        "load_kg",
        "shoulder_counts",
        "elbow_counts",
        "wrist_counts",
        "dq2_deg",
        "dq3_deg",
        "dq4_deg",
        "sag_mm",
    ]);
    let mut fr = Vec::new();
    let mut sag_pts = Vec::new();
    for j in 0..=24 {
        let load = 0.5 * j as f64;
        let (c, dq, sag) = payload_sag(m, &q0, load, &gains.gain, res.counts_per_rev)?;
        fr.push(vec![
            load,
            c[0],
            c[1],
            c[2],
            dq[1].to_degrees(),
            dq[2].to_degrees(),
            dq[3].to_degrees(),
            sag * 1e3,
        ]);
        sag_pts.push((load, sag * 1e3));
    }
    files.push((
        "servo_sag_vs_payload.csv".into(),
        aio::csv_text(&fh, &fr).into_bytes(),
    ));
    let table_pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r.load, r.displacement * 1e3))
        .collect();
    let fit_pts: Vec<(f64, f64)> = rows
        .iter()
        .zip(&res.predicted)
        .map(|(r, p)| (r.load, p * 1e3))
        .collect();
    let meas_pts: Vec<(f64, f64)> = l4.iter().zip(&meas).map(|(a, b)| (*a, *b)).collect();
    let fem_pts: Vec<(f64, f64)> = l3.iter().zip(&fem).map(|(a, b)| (*a, *b)).collect();
    let corr_pts: Vec<(f64, f64)> = rr.iter().map(|r| (r[0], r[3])).collect();
    // The title is part of the published figure and is kept as it has been written.
    let line = |label: &str, pts: &[(f64, f64)], c: Rgb| Series::rgb(label, pts.to_vec(), c);
    let chart = Chart::new(
        "gripper displacement vs payload (Lim 2007, Tables 5.3-5.5, cf. Fig. 5.3)",
        "payload [kg]",
        "gripper displacement [mm]",
    )
    .from_zero()
    .legend(Legend::UpperLeft)
    .with(line("Table 5.4 measured", &meas_pts, (0xd6, 0x27, 0x28)))
    .with(line("Table 5.3 FEM", &fem_pts, (0x1f, 0x77, 0xb4)))
    .with(line("Table 5.4 - Table 5.5", &corr_pts, (0x17, 0xbe, 0xcf)).dashed())
    .with(line("Table 5.5 servo part", &table_pts, (0x2c, 0xa0, 0x2c)))
    .with(
        line(
            "model: Table 5.5 counts through the kinematics",
            &fit_pts,
            (0, 0, 0),
        )
        .dashed(),
    )
    .with(
        line(
            "model: forward sag (identified servo gains)",
            &sag_pts,
            (0xff, 0x7f, 0x0e),
        )
        .dashed(),
    );
    files.extend(chart.figure(760, 480).files("servo_displacement")?);
    Ok(ServoStudy { fit, files })
}

/// `servo_fit.csv`: `parameter,value,unit`.
fn fit_csv(f: &ServoFit) -> String {
    let mut txt = String::from("parameter,value,unit\n");
    txt += &format!(
        "encoder_counts_per_rev,{},counts/rev\n",
        f.encoder_counts_per_rev
    );
    txt += &format!(
        "encoder_counts_per_rev_linear_estimate,{},counts/rev\n",
        f.encoder_counts_per_rev_linear_estimate
    );
    txt += &format!("displacement_fit_rms,{},mm\n", f.displacement_fit_rms_mm);
    txt += &format!(
        "displacement_fit_max_abs,{},mm\n",
        f.displacement_fit_max_abs_mm
    );
    for m in &f.motors {
        let n = m.joint;
        txt += &format!("{n}_servo_gain,{},N mm/count\n", m.servo_gain_Nmm_per_count);
        txt += &format!(
            "{n}_joint_stiffness,{},N m/rad\n",
            m.joint_stiffness_Nm_per_rad
        );
        txt += &format!("{n}_count_fit_rms,{},counts\n", m.count_fit_rms);
        txt += &format!("{n}_count_fit_rel_rms,{},-\n", m.count_fit_rel_rms);
    }
    txt
}
