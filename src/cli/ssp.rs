//! `biped-cosim ssp --out DIR` (issue 6, item 2). Not implemented yet.
use super::CliResult;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(_a: Args) -> CliResult {
    Err(super::not_yet("ssp"))
}
