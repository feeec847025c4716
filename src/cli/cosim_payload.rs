//! `biped-cosim cosim payload --out DIR`: the payload study of Lim, "Two Arms Design and Dynamic Analysis of
//! Biped Walking Robot", M.S. thesis, Korea Maritime University, 2007, ch. 5 (Tables 5.3–5.5), run through the
//! packaged KubirArm FMU loaded from disk by the FMI 2 importer ([`biped_cosim::studies::payload`]).
//!
//! Writes `DIR/payload.csv`, `DIR/payload.svg`, `DIR/payload.png`, `DIR/summary.txt` and (unless `--fmu` is given) the FMU it ran,
//! `DIR/fmu/KubirArm.fmu`; nothing is written before every case has settled.
use super::CliResult;
use biped_cosim::io::write_outputs;
use biped_cosim::studies::payload::{self, PayloadInput, Settle};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// The FMI 2 KubirArm FMU to run (default: package one from the FMI library of this build, see --lib, into
    /// DIR/fmu/KubirArm.fmu).
    #[arg(long)]
    pub fmu: Option<PathBuf>,
    /// The FMI shared library to package when --fmu is not given (default: the glibc 2.28 build
    /// ../x86_64-unknown-linux-gnu/release/libbiped_cosim_fmu.so when it is current, else libbiped_cosim_fmu.so
    /// next to this executable; README, "Portability").
    #[arg(long)]
    pub lib: Option<PathBuf>,
    /// Payloads (kg), comma-separated; the FMU checks them.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true,
          default_values_t = payload::TABLE_PAYLOADS_KG.to_vec())]
    pub payloads: Vec<f64>,
    /// Communication step (s).
    #[arg(long, default_value_t = Settle::default().step)]
    pub step: f64,
    /// Time limit per case (s).
    #[arg(long, default_value_t = Settle::default().max_time)]
    pub max_time: f64,
    /// At rest when, over this window (s), ...
    #[arg(long, default_value_t = Settle::default().window)]
    pub window: f64,
    /// ... no gripper-centre coordinate changed by more than this (m) ...
    #[arg(long, default_value_t = Settle::default().position_tol)]
    pub position_tol: f64,
    /// ... and no servo error by more than this (encoder pulses).
    #[arg(long, default_value_t = Settle::default().pulse_tol)]
    pub pulse_tol: f64,
}

pub fn run(a: Args) -> CliResult {
    let input = PayloadInput {
        settle: Settle {
            step: a.step,
            window: a.window,
            position_tol: a.position_tol,
            pulse_tol: a.pulse_tol,
            max_time: a.max_time,
        },
        fmu: a.fmu,
        lib: a.lib,
        payloads: a.payloads,
        out: a.out.clone(),
    };
    let run = payload::run(&input, &mut |line| eprintln!("{line}"))?;
    write_outputs(&a.out, &run.files)?;
    println!("payload  drop_mm  servo_sag_mm  structural_mm  table5_4_mm");
    for r in &run.study.rows {
        let m = payload::lookup(&run.tables.measured, r.payload_kg)
            .map_or(String::from("-"), |v| format!("{v:.2}"));
        println!(
            "{:>7}  {:>7.3}  {:>12.3}  {:>13.3}  {:>11}",
            r.payload_kg, r.drop_mm, r.servo_sag_mm, r.structural_mm, m
        );
    }
    print!("{}", run.summary);
    println!(
        "wrote {}/payload.csv, payload.svg, payload.png, summary.txt",
        a.out.display()
    );
    Ok(())
}
