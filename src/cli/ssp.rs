//! `biped-cosim ssp --out DIR`: writes the walking system (BipedGait + two KubirArm carrying a payload) as SSP 1.0
//! files, `DIR/CarryPayload.ssp` (FMI 2.0 FMUs) and `DIR/CarryPayload_fmi3.ssp` (FMI 3.0 FMUs); see
//! `biped_cosim::cosim::ssp` for the layout.
use super::{CliResult, ScenarioArgs};
use biped_cosim::cosim::ssp;
use biped_cosim::cosim::system::Scheme;
use biped_cosim::cosim::FmiVersion;
use biped_cosim::studies::{replan, system};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory: writes DIR/CarryPayload.ssp and DIR/CarryPayload_fmi3.ssp.
    #[arg(long)]
    pub out: PathBuf,
    /// Which variants: 2 (FMI 2 only), 3 (FMI 3 only) or both.
    #[arg(long, default_value = "both", value_parser = ["2", "3", "both"])]
    pub fmi: String,
    /// The FMI shared library to package (default: the glibc 2.28 build
    /// ../x86_64-unknown-linux-gnu/release/libbiped_cosim_fmu.so when it is current, else libbiped_cosim_fmu.so
    /// next to this executable; README, "Portability").
    #[arg(long)]
    pub lib: Option<PathBuf>,
    /// Re-plan the trunk against the arms before writing, in up to N whole-system runs in this process (see
    /// `cosim system --replan`); the SSP then carries the best ZMP correction in BipedGait's resources.
    #[arg(long, default_value_t = 0)]
    pub replan: usize,
    /// How the master that will run the SSP couples the components, for --replan: sequential (as Ecos) or jacobi
    /// (as libcosim).
    #[arg(long, default_value = "sequential", value_parser = ["sequential", "jacobi"])]
    pub coupling: String,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

pub fn run(a: Args) -> CliResult {
    let versions: &[FmiVersion] = match a.fmi.as_str() {
        "2" => &[FmiVersion::Fmi2],
        "3" => &[FmiVersion::Fmi3],
        _ => &FmiVersion::ALL,
    };
    // Check the scenario before looking for the library, so a bad value is reported first.
    let mut scenario = a.scenario.scenario()?;
    let spec = scenario.check()?;
    let lib = super::shipped_library("ssp", a.lib.as_deref())?;
    if a.replan > 0 {
        let scheme = if a.coupling == "jacobi" {
            Scheme::Jacobi
        } else {
            Scheme::Sequential
        };
        let (s, r) = replan::replan(
            &scenario,
            scheme,
            a.replan + 1,
            replan::TOLERANCE,
            |k, e| eprintln!("ssp: run {k}: actual ZMP up to {:.3} mm from plan", 1e3 * e),
        )?;
        scenario = s;
        let verdict = if r.converged {
            "converged"
        } else {
            "not converged"
        };
        println!(
            "ssp: re-planned against the arms: {:.3} mm -> {:.3} mm ({verdict} to {} mm)",
            1e3 * r.zmp_error_max_m[0],
            1e3 * r.best(),
            1e3 * r.tolerance_m
        );
    }
    for p in system::write_ssp(&scenario, versions, &lib, &a.out)? {
        println!("wrote {}", p.display());
    }
    println!(
        "system {}: {}; ParameterSet {:?}, stop time {} s, step {} s",
        ssp::SYSTEM_NAME,
        spec.description,
        spec.parameter_set,
        spec.stop_time,
        spec.step
    );
    Ok(())
}
