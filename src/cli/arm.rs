//! `biped-cosim arm dynamics|load-torque|servo`: the arm of Lim, "Two Arms Design and Dynamic Analysis of Biped
//! Walking Robot", M.S. thesis, Korea Maritime University, 2007 — dynamics of given states
//! ([`biped_cosim::arm`]), the load-torque study ([`biped_cosim::studies::load_torque`], ch. 4) and the servo
//! study ([`biped_cosim::studies::servo`], Table 5.5). This file only parses, calls and publishes.
use super::CliResult;
use biped_cosim::arm::io as aio;
use biped_cosim::arm::ArmModel;
use biped_cosim::io::write_outputs;
use biped_cosim::studies::{load_torque, servo};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Arm data (TOML; format: docs/formats.md, "Arm data"); default: the built-in `data/kubir2.toml`.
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
        /// Input states (CSV; format: docs/formats.md, "Arm states CSV").
        #[arg(long)]
        states: PathBuf,
        /// Output (CSV): tau1..tau5 (N m), m11..m55 (kg m², row-major), g1..g5 (N m).
        #[arg(long)]
        out: PathBuf,
        /// Payload at the gripper centre (kg); the URDF of `biped-cosim urdf arm` has none.
        #[arg(long, default_value_t = 0.0)]
        payload: f64,
    },
    /// Motor load torque of the shoulder, elbow and wrist (Lim 2007, ch. 4) against the rated torque.
    LoadTorque {
        /// Output directory (CSV tables, figures as SVG and PNG).
        #[arg(long)]
        out: PathBuf,
    },
    /// Servo error of Table 5.5: identification of encoder resolution and servo stiffness, forward model.
    Servo {
        /// Output directory (CSV tables, figures as SVG and PNG).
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
    let study = load_torque::run(m)?;
    write_outputs(out, &study.files)?;
    for j in &study.joints {
        eprintln!(
            "{:8}: rated {:6.1} N mm; max ratio static range {:.3}, lift static {:.3}, lift dynamic {:.3}; thesis lumped range {:.3}, lift {:.3}; margin {:.1} %",
            j.joint,
            j.rated_nmm,
            j.max_ratio_static_range,
            j.max_ratio_static_lift,
            j.max_ratio_dynamic_lift,
            j.max_ratio_lumped_range,
            j.max_ratio_lumped_lift,
            100.0 * j.margin
        );
    }
    eprintln!(
        "arm load-torque: {} files in {}",
        study.files.len(),
        out.display()
    );
    Ok(())
}

fn run_servo(m: &ArmModel, out: &Path) -> CliResult {
    let study = servo::run(m)?;
    write_outputs(out, &study.files)?;
    let f = &study.fit;
    eprintln!(
        "encoder resolution {:.1} counts/rev (linear estimate {:.1}); Table 5.5 displacement fit RMS {:.4} mm, max {:.4} mm",
        f.encoder_counts_per_rev,
        f.encoder_counts_per_rev_linear_estimate,
        f.displacement_fit_rms_mm,
        f.displacement_fit_max_abs_mm
    );
    for m in &f.motors {
        eprintln!(
            "{:8}: servo gain {:.5} N mm/count, joint stiffness {:.0} N m/rad, count fit RMS {:.1} counts ({:.1} %)",
            m.joint,
            m.servo_gain_Nmm_per_count,
            m.joint_stiffness_Nm_per_rad,
            m.count_fit_rms,
            100.0 * m.count_fit_rel_rms
        );
    }
    eprintln!(
        "arm servo: {} files in {}",
        study.files.len(),
        out.display()
    );
    Ok(())
}
