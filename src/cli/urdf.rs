//! `biped-cosim urdf biped|arm`.
use super::{not_yet, CliResult};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which robot: `biped` or `arm`.
    pub robot: String,
}

pub fn run(a: Args) -> CliResult {
    match a.robot.as_str() {
        "biped" => Err(not_yet("urdf biped")),
        "arm" => super::arm::print_urdf(),
        other => Err(format!("unknown robot `{other}`: expected `biped` or `arm`").into()),
    }
}
