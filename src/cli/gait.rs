//! `biped-cosim gait --experiment N --out DIR` and `biped-cosim gait --config FILE.toml --out DIR`: the gait
//! study ([`biped_cosim::studies::gait`]).
use super::CliResult;
use biped_cosim::io::write_outputs;
use biped_cosim::studies::gait::{self, GaitInput};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Experiment number of Kim & Kim, Table 4 (1, 2 or 3): one periodic two-step cycle.
    #[arg(long, conflicts_with = "config", required_unless_present = "config")]
    pub experiment: Option<u32>,
    /// Gait configuration file (TOML; format: docs/formats.md, "Gait configuration").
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
    let input = match (a.experiment, a.config) {
        (Some(n), _) => GaitInput::Experiment {
            n,
            cycles: a.cycles,
            dt: a.dt,
        },
        (None, Some(path)) => GaitInput::Config(path),
        (None, None) => return Err("give --experiment N or --config FILE.toml".into()),
    };
    let case = gait::prepare(&input)?;
    let t0 = std::time::Instant::now();
    eprintln!(
        "gait: {}: {:.2} s of walking at dt = {} s ...",
        case.label,
        case.plan.duration(),
        case.dt
    );
    let study = gait::run(case)?;
    write_outputs(&a.out, &study.files()?)?;
    let s = &study.summary;
    eprintln!(
        "gait: {} samples in {:.0} ms; trunk residual {:.1e}, max ZMP error {:.1e} m, min ZMP margin {:.4} m -> {}",
        s.samples,
        t0.elapsed().as_secs_f64() * 1e3,
        s.trunk_boundary_residual,
        s.max_zmp_error_m,
        s.min_zmp_margin_m,
        a.out.display()
    );
    if s.contact.feasible {
        eprintln!("gait: {}", s.contact.message());
    } else {
        eprintln!(
            "gait: warning: {} (see the contact columns of gait.csv)",
            s.contact.message()
        );
    }
    Ok(())
}
