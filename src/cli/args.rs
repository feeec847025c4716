//! What several subcommands parse alike: `NAME=VALUE` and `COMPONENT.VARIABLE=VALUE` assignments, and the
//! walking system's scenario of `ssp` and `cosim system`. (Moved out of `mod.rs`, which only dispatches.)

use super::CliError;
use biped_cosim::cosim::ssp::{Scenario, DEFAULT_STEP};
use biped_cosim::gait::config::GaitConfig;
use biped_cosim::gait::BipedRobot;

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
    /// data/walks/carry.toml; format: docs/formats.md, "Gait configuration"): its walking parameters, steps and
    /// standing time.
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
