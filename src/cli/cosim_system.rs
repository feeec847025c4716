//! `biped-cosim cosim system --out DIR [--experiment N] [--master ecospy|libcosim]`: the walking system
//! ([`biped_cosim::studies::system`]: BipedGait + two KubirArm holding a payload, as SSP, in an existing
//! master, with the payload and without it).
//!
//! The master's driver runs with the Python of `--python`, of `$BIPED_COSIM_PYTHON`, or the repository's
//! `.venv`. Everything is written to a staging directory beside DIR and moved into DIR only when both runs
//! succeeded: `system.csv`, `outputs_payload.csv`, `outputs_no_payload.csv`, `zmp_margin`,
//! `leg_torques`, `trunk_torques`, `arm_torque_ratio` (each `.svg` and `.png`), `summary.json` and the `.ssp` that ran.
use super::{CliResult, ScenarioArgs};
use biped_cosim::cosim::FmiVersion;
use biped_cosim::io::Staging;
use biped_cosim::studies::system::{self, SystemRun};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Co-simulation master: ecospy or libcosim.
    #[arg(long, default_value = "ecospy", value_parser = ["ecospy", "libcosim"])]
    pub master: String,
    /// FMI standard of the FMUs in the SSP: 2 (3 is refused: no master here reads the FMI 3 arrays the summary
    /// records; ecospy 0.7.2 gets an array with nValues = 1, libcosim 0.0.6 runs FMI 2 only).
    #[arg(long, default_value = "2", value_parser = ["2", "3"])]
    pub fmi: String,
    /// Python interpreter with the master installed (default: $BIPED_COSIM_PYTHON, then the repository's .venv).
    #[arg(long)]
    pub python: Option<PathBuf>,
    /// The FMI shared library to package (default: the glibc 2.28 build
    /// ../x86_64-unknown-linux-gnu/release/libbiped_cosim_fmu.so when it is current, else libbiped_cosim_fmu.so
    /// next to this executable; README, "Portability").
    #[arg(long)]
    pub lib: Option<PathBuf>,
    /// Re-plan the trunk against the arms first, in up to N whole-system runs in this process coupled as the
    /// master couples them (the ZMP target corrected by the actual ZMP's error, Anderson-accelerated; shipped in
    /// the SSP's BipedGait as resources/zmp_correction.csv), until the error is below 0.5 mm or stalls.
    #[arg(long, default_value_t = 0)]
    pub replan: usize,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

pub fn run(a: Args) -> CliResult {
    let version = if a.fmi == "3" {
        FmiVersion::Fmi3
    } else {
        FmiVersion::Fmi2
    };
    let mut req = SystemRun {
        scenario: a.scenario.scenario()?,
        master: a.master,
        version,
        python: PathBuf::new(),
        lib: PathBuf::new(),
        replan: a.replan,
    };
    // Bad values are reported before looking for the library and the Python.
    req.check()?;
    req.lib = system::fmi_library(a.lib.as_deref())?;
    req.python = system::find_python(a.python.as_deref())?;
    let stage = Staging::new(&a.out)?;
    let study = system::run(&req, stage.dir())?;
    let mut names = Vec::new();
    for (name, bytes) in study.files()? {
        stage.write(&name, &bytes)?;
        names.push(name);
    }
    // system.csv, the master's tables, the plots and the summary, the SSP
    let (tables, ssp) = study.staged.split_at(study.staged.len() - 1);
    names.splice(1..1, tables.iter().cloned());
    names.extend(ssp.iter().cloned());
    let s = &study.summary;
    println!(
        "cosim system: ZMP margin min {:.1} mm with {} kg, {:.1} mm without (during the walk: {:.1} / {:.1} mm); \
         largest arm torque ratio {:.3} (left) / {:.3} (right); {} run {:.1} s + {:.1} s wall",
        s.zmp_margin_min_m.payload * 1e3,
        s.payload_kg,
        s.zmp_margin_min_m.no_payload * 1e3,
        s.zmp_margin_min_walk_m.payload * 1e3,
        s.zmp_margin_min_walk_m.no_payload * 1e3,
        s.max_ratio("left"),
        s.max_ratio("right"),
        s.master,
        s.wall_time_s.payload,
        s.wall_time_s.no_payload
    );
    if let Some(replan) = &s.replan {
        for (what, r) in ["with the payload", "without"].iter().zip(replan) {
            let mm: Vec<String> = r
                .zmp_error_max_m
                .iter()
                .map(|e| format!("{:.3}", e * 1e3))
                .collect();
            let verdict = if r.converged {
                "converged".to_string()
            } else {
                format!("not converged to {} mm", r.tolerance_m * 1e3)
            };
            let master = r.master_zmp_error_max_m.map_or(String::new(), |e| {
                format!("; in {}: {:.3} mm", s.master, e * 1e3)
            });
            eprintln!(
                "cosim system: re-planning {what}: actual ZMP from plan per in-process run {} mm ({verdict}){master}",
                mm.join(" -> ")
            );
        }
    }
    if s.flags.is_empty() {
        println!("cosim system: the system stands: {}", s.contact.message());
    }
    for f in &s.flags {
        eprintln!("cosim system: warning: {f}");
    }
    for p in stage.publish(&names)? {
        println!("wrote {}", p.display());
    }
    Ok(())
}
