//! `biped-cosim fmu --out DIR`.
use super::{not_yet, CliResult};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(_a: Args) -> CliResult {
    Err(not_yet("fmu"))
}
