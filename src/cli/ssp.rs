//! `biped-cosim ssp --out DIR`: writes the walking system (BipedGait + two KubirArm carrying a payload) as SSP 1.0
//! files, `DIR/CarryPayload.ssp` (FMI 2.0 FMUs) and `DIR/CarryPayload_fmi3.ssp` (FMI 3.0 FMUs); see
//! `biped_cosim::cosim::ssp` for the layout.
use super::{CliResult, ScenarioArgs};
use biped_cosim::cosim::ssp;
use biped_cosim::cosim::FmiVersion;
use biped_cosim::studies::system;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory: writes DIR/CarryPayload.ssp and DIR/CarryPayload_fmi3.ssp.
    #[arg(long)]
    pub out: PathBuf,
    /// Which variants: 2 (FMI 2 only), 3 (FMI 3 only) or both.
    #[arg(long, default_value = "both", value_parser = ["2", "3", "both"])]
    pub fmi: String,
    /// The FMI shared library to package (default: libbiped_cosim_fmu.so next to this executable).
    #[arg(long)]
    pub lib: Option<PathBuf>,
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
    let scenario = a.scenario.scenario()?;
    let spec = scenario.check()?;
    let lib = system::fmi_library(a.lib.as_deref())?;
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
