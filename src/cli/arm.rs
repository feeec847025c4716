//! `biped-cosim arm ...`.
use super::{not_yet, CliResult};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sub-study: dynamics, load-torque, servo.
    pub study: String,
}

pub fn run(_a: Args) -> CliResult {
    Err(not_yet("arm"))
}

/// `biped-cosim urdf arm`.
pub fn print_urdf() -> CliResult {
    Err(not_yet("urdf arm"))
}
