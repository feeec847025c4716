//! `biped-cosim view --experiment N|--config FILE|--system DIR --out DIR`: writes `DIR/walk.html`, the walk in a
//! browser ([`biped_cosim::studies::view`], [`biped_cosim::io::view`]): the robot built from its URDF and
//! animated with the computed joint trajectories, the ZMP and the support polygon on the ground, play/pause, a
//! time slider, and `walk.html#t=SECONDS` to open it paused at a moment.
use super::CliResult;
use biped_cosim::io::view::walk_html;
use biped_cosim::io::write_outputs;
use biped_cosim::studies::gait::{self, GaitInput};
use biped_cosim::studies::view::{self, DEFAULT_FPS};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Walking experiment of Kim & Kim, Table 4 (1, 2 or 3), simulated here by the gait study.
    #[arg(long, required_unless_present_any = ["config", "system"], conflicts_with_all = ["config", "system"])]
    pub experiment: Option<u32>,
    /// A gait configuration file (TOML; format: docs/formats.md, "Gait configuration"), simulated here.
    #[arg(long, conflicts_with = "system")]
    pub config: Option<PathBuf>,
    /// The output directory of a `biped-cosim cosim system` run: the walk with the two arms and the payload as
    /// the master ran it (its summary.json, outputs_payload.csv and the .ssp).
    #[arg(long)]
    pub system: Option<PathBuf>,
    /// Number of two-step cycles for --experiment.
    #[arg(long, default_value_t = 2)]
    pub cycles: usize,
    /// Sample spacing of the gait study for --experiment (s).
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Frames per second of the trajectories embedded in the page (the page interpolates between them).
    #[arg(long, default_value_t = DEFAULT_FPS, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub fps: u32,
    /// Output directory for walk.html (written only when the whole computation succeeded).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(a: Args) -> CliResult {
    let data = if let Some(dir) = &a.system {
        view::from_system_dir(dir, a.fps)?
    } else {
        let input = match (a.experiment, a.config) {
            (Some(n), _) => GaitInput::Experiment {
                n,
                cycles: a.cycles,
                dt: a.dt,
            },
            (None, Some(path)) => GaitInput::Config(path),
            (None, None) => return Err("give --experiment N, --config FILE or --system DIR".into()),
        };
        let study = gait::run(gait::prepare(&input)?)?;
        view::from_gait(&study, a.fps)
    };
    let html = walk_html(&data.title, &data.subtitle, &data, true)?;
    let written = write_outputs(&a.out, &[("walk.html".to_string(), html.into_bytes())])?;
    for p in written {
        println!(
            "view: {} frames over {:.2} s -> {} (open it in a browser; #t=SECONDS opens a moment)",
            data.t.len(),
            data.t.last().copied().unwrap_or(0.0) - data.t.first().copied().unwrap_or(0.0),
            p.display()
        );
    }
    Ok(())
}
