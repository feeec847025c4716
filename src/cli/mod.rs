//! Command-line front end. Every subcommand owns one file here that parses its arguments, calls a study or the
//! library and publishes the result; nothing is written to the output directory before the computation has
//! succeeded. This file holds what several subcommands parse alike.

use biped_cosim::cosim::ssp::{Scenario, DEFAULT_STEP};
use biped_cosim::gait::config::GaitConfig;
use biped_cosim::gait::BipedRobot;
use clap::{Parser, Subcommand};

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
    }
}

/// A number as given on the command line; `true` / `false` stand for 1 / 0 (Boolean FMU variables).
pub fn parse_value(whole: &str, v: &str) -> Result<f64, String> {
    match v.trim() {
        "true" => Ok(1.0),
        "false" => Ok(0.0),
        x => x.parse::<f64>().map_err(|e| format!("{whole:?}: {e}")),
    }
}

/// `NAME=VALUE`.
pub fn parse_assignment(s: &str, form: &str) -> Result<(String, f64), String> {
    let (n, v) = s
        .split_once('=')
        .ok_or_else(|| format!("expected {form}, got {s:?}"))?;
    Ok((n.trim().to_string(), parse_value(s, v)?))
}

/// `COMPONENT.VARIABLE=VALUE`.
fn parse_set(s: &str) -> Result<(String, String, f64), String> {
    let form = "COMPONENT.VARIABLE=VALUE";
    let (lhs, v) = parse_assignment(s, form)?;
    let (c, n) = lhs
        .split_once('.')
        .ok_or_else(|| format!("expected {form}, got {s:?}"))?;
    Ok((c.to_string(), n.to_string(), v))
}

/// The walking system's scenario, as `ssp` and `cosim system` take it.
#[derive(clap::Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// Walking experiment of Kim & Kim, Table 4: 1 flat, 2 slope, 3 turning.
    #[arg(long, default_value_t = 1)]
    pub experiment: u32,
    /// A walk of a gait configuration file instead (a `sequence` of the FMU's step pattern, e.g.
    /// data/walks/carry.toml): its walking parameters, steps and standing time.
    #[arg(long, conflicts_with_all = ["n_steps", "t_stand"])]
    pub config: Option<std::path::PathBuf>,
    /// Total payload held by the two arms (kg), split equally between them.
    #[arg(long, default_value_t = 10.0)]
    pub payload: f64,
    /// Mass the gait's trunk plan balances at the shoulders (kg, both sides); default: both arms plus the
    /// payload, at their centre of mass in the arms' start posture.
    #[arg(long)]
    pub payload_expected: Option<f64>,
    /// Standing time before and after the walk (s); default: the BipedGait FMU's.
    #[arg(long)]
    pub t_stand: Option<f64>,
    /// Number of steps of the walk.
    #[arg(long, default_value_t = 4)]
    pub n_steps: i32,
    /// Communication step of the system (s).
    #[arg(long, default_value_t = DEFAULT_STEP)]
    pub step: f64,
    /// Further parameter value COMPONENT.VARIABLE=VALUE (components gait, left, right), e.g. gait.S_x=0.35.
    #[arg(long = "set", value_parser = parse_set)]
    pub sets: Vec<(String, String, f64)>,
}

impl ScenarioArgs {
    pub fn scenario(&self) -> Result<Scenario, CliError> {
        let base = match &self.config {
            None => Scenario {
                experiment: self.experiment,
                t_stand: self.t_stand,
                n_steps: self.n_steps,
                ..Scenario::default()
            },
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| biped_cosim::io::IoError::file(path, e))?;
                let cfg = GaitConfig::from_toml(&text, &path.display().to_string())?;
                let name = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "walk".into());
                Scenario::from_gait_config(&cfg, &name, &BipedRobot::default_robot(), self.payload)?
            }
        };
        Ok(Scenario {
            payload: self.payload,
            payload_expected: self.payload_expected,
            step: self.step,
            overrides: self.sets.clone(),
            ..base
        })
    }
}
