//! `biped-cosim fea MODEL.toml` and `biped-cosim deflection`.
use super::{not_yet, CliResult};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct FeaArgs {
    /// Model file (TOML).
    pub model: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct DeflectionArgs {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run_fea(_a: FeaArgs) -> CliResult {
    Err(not_yet("fea"))
}

pub fn run_deflection(_a: DeflectionArgs) -> CliResult {
    Err(not_yet("deflection"))
}
