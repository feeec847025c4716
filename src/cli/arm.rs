//! `biped-cosim arm ...` (seed 001): dynamics of given states, load-torque study, servo-error study; and the
//! arm's URDF for `biped-cosim urdf arm`. Numerics live in `biped_cosim::arm`; this file only parses arguments
//! and writes files.
use super::CliResult;
use biped_cosim::arm::io as aio;
use biped_cosim::arm::ArmModel;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arm data (TOML); default: the built-in `data/kubir2.toml`.
    #[arg(long, global = true)]
    pub data: Option<PathBuf>,
    #[command(subcommand)]
    pub study: Study,
}

#[derive(clap::Subcommand, Debug)]
pub enum Study {
    /// Inverse dynamics, mass matrix and gravity vector of each state of a CSV file
    /// (columns q1..q5, qd1..qd5, qdd1..qdd5; rad, rad/s, rad/s²).
    Dynamics {
        /// Input states (CSV).
        #[arg(long)]
        states: PathBuf,
        /// Output (CSV): tau1..tau5 (N m), m11..m55 (kg m², row-major), g1..g5 (N m).
        #[arg(long)]
        out: PathBuf,
        /// Payload at the gripper centre (kg); the URDF of `biped-cosim urdf arm` has none.
        #[arg(long, default_value_t = 0.0)]
        payload: f64,
    },
    /// Motor load torque of the shoulder, elbow and wrist (seed 001 ch. 4) against the rated torque.
    LoadTorque {
        /// Output directory (CSV tables and SVG plots).
        #[arg(long)]
        out: PathBuf,
    },
    /// Servo error of Table 5.5: identification of encoder resolution and servo stiffness, forward model.
    Servo {
        /// Output directory (CSV tables and SVG plots).
        #[arg(long)]
        out: PathBuf,
    },
}

fn model(data: &Option<PathBuf>) -> Result<ArmModel, biped_cosim::arm::ArmError> {
    match data {
        Some(p) => aio::load_model(p),
        None => aio::builtin_model(),
    }
}

pub fn run(a: Args) -> CliResult {
    let m = model(&a.data)?;
    match a.study {
        Study::Dynamics {
            states,
            out,
            payload,
        } => run_dynamics(&m, &states, &out, payload),
        Study::LoadTorque { out } => run_load_torque(&m, &out),
        Study::Servo { out } => run_servo(&m, &out),
    }
}

fn run_dynamics(m: &ArmModel, states: &Path, out: &Path, payload: f64) -> CliResult {
    let table = aio::read_csv(states)?;
    let st = aio::states_from_table(&table, &states.display().to_string())?;
    let res = m.evaluate_states(payload, &st)?;
    let rows: Vec<Vec<f64>> = res
        .iter()
        .map(|(tau, mm, g)| {
            let mut r = Vec::with_capacity(35);
            r.extend(tau.iter());
            for i in 0..5 {
                for j in 0..5 {
                    r.push(mm[(i, j)]);
                }
            }
            r.extend(g.iter());
            r
        })
        .collect();
    aio::write_text(out, &aio::csv_text(&aio::dynamics_columns(), &rows))?;
    eprintln!("arm dynamics: {} states -> {}", rows.len(), out.display());
    Ok(())
}

fn run_load_torque(m: &ArmModel, out: &Path) -> CliResult {
    use biped_cosim::arm::load_torque::{
        default_lift, max_ratios, range_sweep, trajectory_loads, LoadSample,
    };
    let payload = m.nominal_payload;
    let (qa, qb, t_total) = default_lift(m);
    let traj = trajectory_loads(m, payload, &qa, &qb, t_total, 150)?;
    let names = ["shoulder", "elbow", "wrist"];
    let mut sweeps = Vec::new();
    for k in 0..3 {
        sweeps.push(range_sweep(m, payload, k, &m.test_posture, 120)?);
    }
    // Tables first (nothing is written before every computation has succeeded).
    let mut header: Vec<String> = vec!["t_s".into()];
    header.extend((1..=5).map(|i| format!("q{i}_deg")));
    for n in names {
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
    let row = |s: &LoadSample| {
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
    };
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    files.push((
        out.join("load_torque_lift.csv"),
        aio::csv_text(&header, &traj.iter().map(row).collect::<Vec<_>>()),
    ));
    let rt = max_ratios(&traj);
    let mut summary = Vec::new();
    for k in 0..3 {
        let sw = &sweeps[k];
        let mut h = header.clone();
        h[0] = format!("{}_deg", names[k]);
        let rows: Vec<Vec<f64>> = sw
            .iter()
            .map(|s| {
                let mut r = row(s);
                r[0] = s.t.to_degrees();
                r
            })
            .collect();
        files.push((
            out.join(format!("load_torque_sweep_{}.csv", names[k])),
            aio::csv_text(&h, &rows),
        ));
        let rs = max_ratios(sw);
        let rated = m.screws[k].rated_torque * 1e3;
        let worst = rs[0][k].max(rt[0][k]).max(rt[1][k]);
        summary.push(vec![
            rated,
            rs[0][k],
            rs[2][k],
            rt[0][k],
            rt[1][k],
            rt[2][k],
            1.0 - worst,
        ]);
        // plot like Figs. 4.4–4.6: motor torque against the joint angle, with the rating line
        let i = biped_cosim::arm::model::SCREW_DOFS[k];
        let sweep_pts: Vec<(f64, f64)> = sw
            .iter()
            .map(|s| (s.q[i].to_degrees(), s.stat.motor_torque[k] * 1e3))
            .collect();
        let lumped_pts: Vec<(f64, f64)> = sw
            .iter()
            .map(|s| (s.q[i].to_degrees(), s.lumped.motor_torque[k] * 1e3))
            .collect();
        let ts: Vec<(f64, f64)> = traj
            .iter()
            .map(|s| (s.q[i].to_degrees(), s.stat.motor_torque[k] * 1e3))
            .collect();
        let td: Vec<(f64, f64)> = traj
            .iter()
            .map(|s| (s.q[i].to_degrees(), s.dynamic.motor_torque[k] * 1e3))
            .collect();
        let (xlo, xhi) = (m.q_range[i][0].to_degrees(), m.q_range[i][1].to_degrees());
        let rating = [(xlo, rated), (xhi, rated)];
        let title = format!(
            "{} motor load torque, {payload} kg payload (cf. seed 001 Fig. 4.{})",
            names[k],
            4 + k
        );
        let svg = aio::svg_line_plot(
            &title,
            &format!("q{} (deg)", i + 1),
            "motor torque (N mm)",
            &[
                aio::Series {
                    label: "static, joint range (others at test posture)",
                    points: &sweep_pts,
                    color: "#1f77b4",
                    dashed: false,
                },
                aio::Series {
                    label: "thesis lumped load (4.1)-(4.3), joint range",
                    points: &lumped_pts,
                    color: "#9467bd",
                    dashed: true,
                },
                aio::Series {
                    label: "static, lifting path",
                    points: &ts,
                    color: "#2ca02c",
                    dashed: false,
                },
                aio::Series {
                    label: "dynamic, lifting path (1.5 s quintic)",
                    points: &td,
                    color: "#ff7f0e",
                    dashed: false,
                },
                aio::Series {
                    label: "rated continuous torque (Table 4.1)",
                    points: &rating,
                    color: "#d62728",
                    dashed: true,
                },
            ],
        );
        files.push((out.join(format!("fig4_{}_{}.svg", 4 + k, names[k])), svg));
    }
    let sh: Vec<String> = [
        "joint_index",
        "rated_Nmm",
        "max_ratio_static_range",
        "max_ratio_lumped_range",
        "max_ratio_static_lift",
        "max_ratio_dynamic_lift",
        "max_ratio_lumped_lift",
        "margin",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let srows: Vec<Vec<f64>> = summary
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let mut v = vec![(k + 2) as f64];
            v.extend(r);
            v
        })
        .collect();
    files.push((
        out.join("load_torque_summary.csv"),
        aio::csv_text(&sh, &srows),
    ));
    for (p, t) in &files {
        aio::write_text(p, t)?;
    }
    for (k, r) in summary.iter().enumerate() {
        eprintln!(
            "{:8}: rated {:6.1} N mm; max ratio static range {:.3}, lift static {:.3}, lift dynamic {:.3}, thesis lumped {:.3}; margin {:.1} %",
            names[k], r[0], r[1], r[3], r[4], r[2].max(r[5]), 100.0 * r[6]
        );
    }
    eprintln!(
        "arm load-torque: {} files in {}",
        files.len(),
        out.display()
    );
    Ok(())
}

/// Seed 001 Tables 5.3–5.5 as printed (copies of `../shared/spec/arm_table5_*.csv`, origin in their first line).
const TABLE5_3: &str = include_str!("../../tests/fixtures/arm_table5_3_fem_deflection.csv");
const TABLE5_4: &str = include_str!("../../tests/fixtures/arm_table5_4_measured_deflection.csv");
const TABLE5_5: &str = include_str!("../../tests/fixtures/arm_table5_5_servo_correction.csv");

fn run_servo(m: &ArmModel, out: &Path) -> CliResult {
    use biped_cosim::arm::servo::{fit_encoder_resolution, fit_servo_gain, payload_sag};
    let rows = aio::servo_rows_from_table(&aio::parse_csv(TABLE5_5, "Table 5.5")?, "Table 5.5")?;
    let (l3, fem) =
        aio::deflection_from_table(&aio::parse_csv(TABLE5_3, "Table 5.3")?, "Table 5.3")?;
    let (l4, meas) =
        aio::deflection_from_table(&aio::parse_csv(TABLE5_4, "Table 5.4")?, "Table 5.4")?;
    let q0 = m.test_posture;
    let res = fit_encoder_resolution(m, &q0, &rows)?;
    let gains = fit_servo_gain(m, &q0, &rows, res.counts_per_rev)?;
    // 1. identification table
    let mut files: Vec<(PathBuf, String)> = Vec::new();
    let h: Vec<String> = [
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
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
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
    files.push((out.join("servo_table5_5_fit.csv"), aio::csv_text(&h, &r)));
    // 2. identified parameters
    let mut txt = String::from("parameter,value,unit\n");
    txt += &format!("encoder_counts_per_rev,{},counts/rev\n", res.counts_per_rev);
    txt += &format!(
        "encoder_counts_per_rev_linear_estimate,{},counts/rev\n",
        res.linear_estimate
    );
    txt += &format!("displacement_fit_rms,{},mm\n", res.rms * 1e3);
    txt += &format!("displacement_fit_max_abs,{},mm\n", res.max_abs * 1e3);
    for (k, n) in ["shoulder", "elbow", "wrist"].iter().enumerate() {
        txt += &format!("{n}_servo_gain,{},N mm/count\n", gains.gain[k] * 1e3);
        txt += &format!("{n}_joint_stiffness,{},N m/rad\n", gains.joint_stiffness[k]);
        txt += &format!("{n}_count_fit_rms,{},counts\n", gains.rms[k]);
        txt += &format!("{n}_count_fit_rel_rms,{},-\n", gains.rel_rms[k]);
    }
    files.push((out.join("servo_fit.csv"), txt));
    // 3. Table 5.4 − 5.5 − 5.3 residuals as printed
    let rh: Vec<String> = [
        "load_kg",
        "measured_mm",
        "servo_mm",
        "measured_minus_servo_mm",
        "fem_mm",
        "residual_mm",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut rr = Vec::new();
    for (n, row) in rows.iter().enumerate() {
        if l3.get(n) != Some(&row.load) || l4.get(n) != Some(&row.load) {
            return Err(format!("Tables 5.3-5.5: load column mismatch at row {}", n + 1).into());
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
        out.join("table5_4_minus_5_5_minus_5_3.csv"),
        aio::csv_text(&rh, &rr),
    ));
    // 4. forward model: sag versus payload 0..12 kg
    let fh: Vec<String> = [
        "load_kg",
        "shoulder_counts",
        "elbow_counts",
        "wrist_counts",
        "dq2_deg",
        "dq3_deg",
        "dq4_deg",
        "sag_mm",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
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
        out.join("servo_sag_vs_payload.csv"),
        aio::csv_text(&fh, &fr),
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
    files.push((
        out.join("servo_displacement.svg"),
        aio::svg_line_plot(
            "gripper displacement vs payload (seed 001 Tables 5.3-5.5, cf. Fig. 5.3)",
            "payload (kg)",
            "displacement (mm)",
            &[
                aio::Series {
                    label: "Table 5.4 measured",
                    points: &meas_pts,
                    color: "#d62728",
                    dashed: false,
                },
                aio::Series {
                    label: "Table 5.3 FEM",
                    points: &fem_pts,
                    color: "#1f77b4",
                    dashed: false,
                },
                aio::Series {
                    label: "Table 5.4 - Table 5.5",
                    points: &corr_pts,
                    color: "#17becf",
                    dashed: true,
                },
                aio::Series {
                    label: "Table 5.5 servo part",
                    points: &table_pts,
                    color: "#2ca02c",
                    dashed: false,
                },
                aio::Series {
                    label: "model: Table 5.5 counts through the kinematics",
                    points: &fit_pts,
                    color: "#000000",
                    dashed: true,
                },
                aio::Series {
                    label: "model: forward sag (identified servo gains)",
                    points: &sag_pts,
                    color: "#ff7f0e",
                    dashed: true,
                },
            ],
        ),
    ));
    for (p, t) in &files {
        aio::write_text(p, t)?;
    }
    eprintln!(
        "encoder resolution {:.1} counts/rev (linear estimate {:.1}); Table 5.5 displacement fit RMS {:.4} mm, max {:.4} mm",
        res.counts_per_rev, res.linear_estimate, res.rms * 1e3, res.max_abs * 1e3
    );
    for (k, n) in ["shoulder", "elbow", "wrist"].iter().enumerate() {
        eprintln!(
            "{n:8}: servo gain {:.5} N mm/count, joint stiffness {:.0} N m/rad, count fit RMS {:.1} counts ({:.1} %)",
            gains.gain[k] * 1e3, gains.joint_stiffness[k], gains.rms[k], 100.0 * gains.rel_rms[k]
        );
    }
    eprintln!("arm servo: {} files in {}", files.len(), out.display());
    Ok(())
}
