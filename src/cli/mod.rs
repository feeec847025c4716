//! Command-line front end. Every subcommand owns one file here that parses its arguments, calls a study or the
//! library and publishes the result; nothing is written to the output directory before the computation has
//! succeeded. This file dispatches; [`args`] holds what several subcommands parse alike.

use clap::{Parser, Subcommand};

pub mod args;
pub mod arm;
pub mod cosim;
pub mod cosim_payload;
pub mod cosim_system;
pub mod deflection;
pub mod fea;
pub mod fmu;
pub mod gait;
pub mod report;
pub mod ssp;
pub mod urdf;
pub mod view;

/// Error type of the CLI: every library error converts into it.
pub type CliError = Box<dyn std::error::Error + Send + Sync + 'static>;
/// Result of a subcommand.
pub type CliResult = Result<(), CliError>;

/// The FMI library `command` packages into FMUs that may leave this machine: `explicit`, or this build's
/// ([`biped_cosim::studies::system::fmi_library`]); a note on stderr when that is the host build rather than the
/// glibc 2.28 one.
fn shipped_library(
    command: &str,
    explicit: Option<&std::path::Path>,
) -> Result<std::path::PathBuf, CliError> {
    let lib = biped_cosim::studies::system::fmi_library(explicit)?;
    if explicit.is_none() && !biped_cosim::cosim::package::is_portable_build(&lib) {
        eprintln!(
            "{command}: note: packaging the host build {}, which needs this machine's glibc or newer; scripts/build_fmu.sh builds the glibc 2.28 library the shipped FMUs carry (README, Portability)",
            lib.display()
        );
    }
    Ok(lib)
}

#[derive(Parser, Debug)]
#[command(
    name = "biped-cosim",
    version,
    about = "Biped gait and KUBIR-2 arm models, FMUs and structural check"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Gait, trunk motion and joint torques of Kim & Kim (Table 4 experiment or a TOML config).
    Gait(gait::Args),
    /// Print a URDF of the biped or the arm.
    Urdf(urdf::Args),
    /// KUBIR-2 arm studies of Lim 2007.
    Arm(arm::Args),
    /// Run a finite-element model (TOML).
    Fea(fea::FeaArgs),
    /// The KUBIR-2 deflection-versus-payload study (Lim 2007, ch. 5).
    Deflection(deflection::Args),
    /// Package the FMI 2 and FMI 3 Co-Simulation FMUs.
    Fmu(fmu::Args),
    /// Co-simulations through the packaged FMUs (payload study, walking system).
    Cosim(cosim::Args),
    /// Write the SSP 1.0 system of the walking biped carrying a payload with two arms.
    Ssp(ssp::Args),
    /// Write OUT/report.md from the results of scripts/reproduce.sh in OUT.
    Report(report::Args),
    /// Write OUT/walk.html: the walk in a browser (robot from its URDF, ZMP, support polygon).
    View(view::Args),
}

pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Gait(a) => gait::run(a),
        Command::Urdf(a) => urdf::run(a),
        Command::Arm(a) => arm::run(a),
        Command::Fea(a) => fea::run_fea(a),
        Command::Deflection(a) => deflection::run(a),
        Command::Fmu(a) => fmu::run(a),
        Command::Cosim(a) => cosim::run(a),
        Command::Ssp(a) => ssp::run(a),
        Command::Report(a) => report::run(a),
        Command::View(a) => view::run(a),
    }
}

pub use args::{parse_assignment, ScenarioArgs};
