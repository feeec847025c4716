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

fn run_load_torque(_m: &ArmModel, _out: &Path) -> CliResult {
    Err(not_yet("arm load-torque"))
}

fn run_servo(_m: &ArmModel, _out: &Path) -> CliResult {
    Err(not_yet("arm servo"))
}
