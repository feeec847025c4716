//! `biped-cosim cosim payload|system`: the co-simulations of issue 6. Each scenario lives in its own file
//! (`cosim_payload.rs`, `cosim_system.rs`); this file only dispatches.
use super::{cosim_payload, cosim_system, CliResult};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(subcommand)]
    pub scenario: Scenario,
}

#[derive(clap::Subcommand, Debug)]
pub enum Scenario {
    /// KubirArm holding the test pose with payloads 1–10 kg, through the packaged FMU.
    Payload(cosim_payload::Args),
    /// BipedGait with two KubirArm instances carrying a payload, through an existing master.
    System(cosim_system::Args),
}

pub fn run(a: Args) -> CliResult {
    match a.scenario {
        Scenario::Payload(a) => cosim_payload::run(a),
        Scenario::System(a) => cosim_system::run(a),
    }
}
