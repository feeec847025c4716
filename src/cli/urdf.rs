//! `biped-cosim urdf biped|arm`.
use super::CliResult;
use biped_cosim::gait::BipedRobot;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which robot: `biped` or `arm`.
    pub robot: String,
}

pub fn run(a: Args) -> CliResult {
    match a.robot.as_str() {
        "biped" => {
            // root link = hip (TB), joints L1..L6, R1..R6, T1, T2 with the model's angles, world = inertial frame
            let tree = BipedRobot::default_robot().tree();
            print!(
                "{}",
                biped_cosim::io::urdf::to_urdf(
                    &tree,
                    "seed000_biped",
                    2.0 * std::f64::consts::PI,
                    2000.0,
                    50.0
                )
            );
            Ok(())
        }
        "arm" => super::arm::print_urdf(),
        other => Err(format!("unknown robot `{other}`: expected `biped` or `arm`").into()),
    }
}
