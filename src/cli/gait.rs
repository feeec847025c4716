//! `biped-cosim gait`.
use super::{not_yet, CliResult};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Experiment number of seed 000 Table 4 (1, 2 or 3).
    #[arg(long, conflicts_with = "config")]
    pub experiment: Option<u32>,
    /// Gait configuration file (TOML).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(_a: Args) -> CliResult {
    Err(not_yet("gait"))
}
