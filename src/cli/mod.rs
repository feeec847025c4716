//! Command-line front end. Every subcommand owns one file here and returns a `CliResult`; nothing is
//! written to the output directory before the computation has succeeded.

use clap::{Parser, Subcommand};

pub mod arm;
pub mod cosim;
pub mod cosim_payload;
pub mod cosim_system;
pub mod fea;
pub mod fmu;
pub mod gait;
pub mod ssp;
pub mod urdf;

/// Error type of the CLI: every library error converts into it.
pub type CliError = Box<dyn std::error::Error + Send + Sync + 'static>;
/// Result of a subcommand.
pub type CliResult = Result<(), CliError>;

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
    /// Gait, trunk motion and joint torques of seed 000 (Table 4 experiment or a TOML config).
    Gait(gait::Args),
    /// Print a URDF of the biped or the arm.
    Urdf(urdf::Args),
    /// KUBIR-2 arm studies of seed 001.
    Arm(arm::Args),
    /// Run a finite-element model (TOML).
    Fea(fea::FeaArgs),
    /// The KUBIR-2 deflection-versus-payload study (seed 001 ch. 5).
    Deflection(fea::DeflectionArgs),
    /// Package the FMI 2 and FMI 3 Co-Simulation FMUs.
    Fmu(fmu::Args),
    /// Co-simulations through the packaged FMUs (payload study, walking system).
    Cosim(cosim::Args),
    /// Write the SSP 1.0 system of the walking biped carrying a payload with two arms.
    Ssp(ssp::Args),
}

pub fn run(cli: Cli) -> CliResult {
    match cli.command {
        Command::Gait(a) => gait::run(a),
        Command::Urdf(a) => urdf::run(a),
        Command::Arm(a) => arm::run(a),
        Command::Fea(a) => fea::run_fea(a),
        Command::Deflection(a) => fea::run_deflection(a),
        Command::Fmu(a) => fmu::run(a),
        Command::Cosim(a) => cosim::run(a),
        Command::Ssp(a) => ssp::run(a),
    }
}
