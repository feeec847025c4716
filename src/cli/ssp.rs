//! `biped-cosim ssp --out DIR`: writes the walking system (BipedGait + two KubirArm carrying a payload) as SSP 1.0
//! files, `DIR/CarryPayload.ssp` (FMI 2.0 FMUs) and `DIR/CarryPayload_fmi3.ssp` (FMI 3.0 FMUs); see
//! `biped_cosim::cosim::ssp` for the layout.
use super::CliResult;
use biped_cosim::cosim::ssp::{self, Scenario};
use biped_cosim::cosim::FmiVersion;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// Walking experiment of seed 000 Table 4: 1 flat, 2 slope, 3 turning.
    #[arg(long, default_value_t = 1)]
    pub experiment: u32,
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
    #[arg(long, default_value_t = ssp::DEFAULT_STEP)]
    pub step: f64,
    /// Further parameter value COMPONENT.VARIABLE=VALUE (components gait, left, right), e.g. gait.S_x=0.35.
    #[arg(long = "set", value_parser = parse_set)]
    pub sets: Vec<(String, String, f64)>,
}

impl ScenarioArgs {
    pub fn scenario(&self) -> Scenario {
        Scenario {
            experiment: self.experiment,
            payload: self.payload,
            payload_expected: self.payload_expected,
            t_stand: self.t_stand,
            n_steps: self.n_steps,
            step: self.step,
            overrides: self.sets.clone(),
        }
    }
}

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

fn parse_set(s: &str) -> Result<(String, String, f64), String> {
    let (lhs, v) = s
        .split_once('=')
        .ok_or_else(|| format!("expected COMPONENT.VARIABLE=VALUE, got {s:?}"))?;
    let (c, n) = lhs
        .trim()
        .split_once('.')
        .ok_or_else(|| format!("expected COMPONENT.VARIABLE=VALUE, got {s:?}"))?;
    let v = match v.trim() {
        "true" => 1.0,
        "false" => 0.0,
        x => x.parse::<f64>().map_err(|e| format!("{s:?}: {e}"))?,
    };
    Ok((c.to_string(), n.to_string(), v))
}

/// Writes the requested variants into `out`; returns the paths written.
pub fn write(
    scenario: &Scenario,
    versions: &[FmiVersion],
    lib: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, super::CliError> {
    let spec = scenario.check()?;
    let bytes = std::fs::read(lib).map_err(|e| format!("{}: {e}", lib.display()))?;
    let mut written = Vec::new();
    for &v in versions {
        let path = out.join(ssp::ssp_file_name(v));
        spec.write_ssp(v, &bytes, &path)?;
        written.push(path);
    }
    Ok(written)
}

pub fn run(a: Args) -> CliResult {
    let versions: &[FmiVersion] = match a.fmi.as_str() {
        "2" => &[FmiVersion::Fmi2],
        "3" => &[FmiVersion::Fmi3],
        _ => &FmiVersion::ALL,
    };
    // Check the scenario before looking for the library, so a bad value is reported first.
    let spec = a.scenario.scenario().check()?;
    let lib = super::fmu::find_lib(a.lib.as_deref())?;
    for p in write(&a.scenario.scenario(), versions, &lib, &a.out)? {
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
