//! `biped-cosim arm ...` (seed 001): dynamics of given states, load-torque study, servo-error study; and the
//! arm's URDF for `biped-cosim urdf arm`. Numerics live in `biped_cosim::arm`; this file only parses arguments
//! and writes files.
use super::{not_yet, CliResult};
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

/// `biped-cosim urdf arm`: the URDF of the built-in arm (no payload) on stdout.
pub fn print_urdf() -> CliResult {
    let m = aio::builtin_model()?;
    print!("{}", aio::urdf(&m, 0.0));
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

fn run_servo(_m: &ArmModel, _out: &Path) -> CliResult {
    Err(not_yet("arm servo"))
}
