//! `biped-cosim gait --experiment N --out DIR` and `biped-cosim gait --config FILE.toml --out DIR`.
use super::CliResult;
use biped_cosim::gait::config::GaitConfig;
use biped_cosim::gait::{experiment, simulate, BipedRobot, GaitError, GaitPlan, ZmpDesign};
use biped_cosim::io::{gait_output, write_outputs};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Experiment number of seed 000 Table 4 (1, 2 or 3): one periodic two-step cycle.
    #[arg(long, conflicts_with = "config", required_unless_present = "config")]
    pub experiment: Option<u32>,
    /// Gait configuration file (TOML; see the README).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Number of two-step cycles for --experiment.
    #[arg(long, default_value_t = 1)]
    pub cycles: usize,
    /// Sample spacing for --experiment (s).
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Output directory (written only when the whole computation succeeded).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: Args) -> CliResult {
    let (robot, plan, dt, label) = match (&a.experiment, &a.config) {
        (Some(n), _) => {
            let e = experiment(*n)?;
            let robot = BipedRobot::default_robot();
            let plan = GaitPlan::cyclic(&robot, &e.params, a.cycles, ZmpDesign::default())?;
            (
                robot,
                plan,
                a.dt,
                format!("Experiment {n} ({})", e.description),
            )
        }
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            let cfg = GaitConfig::from_toml(&text, &path.display().to_string())?;
            let robot = match &cfg.robot {
                None => BipedRobot::default_robot(),
                Some(r) => {
                    let rp = path.parent().unwrap_or(std::path::Path::new(".")).join(r);
                    let t = std::fs::read_to_string(&rp).map_err(|e| GaitError::Config {
                        path: rp.display().to_string(),
                        message: e.to_string(),
                    })?;
                    BipedRobot::from_toml(&t, &rp.display().to_string())?
                }
            };
            let plan = cfg.plan(&robot)?;
            (
                robot,
                plan,
                cfg.dt,
                path.file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            )
        }
        (None, None) => return Err("give --experiment N or --config FILE.toml".into()),
    };
    let t0 = std::time::Instant::now();
    eprintln!(
        "gait: {label}: {:.2} s of walking at dt = {dt} s ...",
        plan.duration()
    );
    let result = simulate(&robot, plan, dt)?;
    let summary = gait_output::summary(&result, &robot, &label);
    let mut files = vec![
        (
            "gait.csv".to_string(),
            gait_output::csv(&result).into_bytes(),
        ),
        (
            "summary.json".to_string(),
            serde_json::to_vec_pretty(&summary)?,
        ),
    ];
    files.extend(
        gait_output::plots(&result, &robot, &label)
            .into_iter()
            .map(|(n, s)| (n, s.into_bytes())),
    );
    write_outputs(&a.out, &files)?;
    eprintln!(
        "gait: {} samples in {:.0} ms; trunk residual {:.1e}, max ZMP error {:.1e} m, min ZMP margin {:.4} m -> {}",
        result.samples.len(),
        t0.elapsed().as_secs_f64() * 1e3,
        result.trunk_residual,
        summary["max_zmp_error_m"].as_f64().unwrap_or(f64::NAN),
        summary["min_zmp_margin_m"].as_f64().unwrap_or(f64::NAN),
        a.out.display()
    );
    Ok(())
}
