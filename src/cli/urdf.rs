//! `biped-cosim urdf biped|arm`.
use super::CliResult;
use biped_cosim::gait::BipedRobot;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which robot: `biped`, `leg` (one leg, fixed at the foot) or `arm`.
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
        "leg" => {
            // one leg as a fixed-base chain from the foot ({L0} = root), joints L1..L6 in DH order: the
            // model of the RNEA / mass-matrix benchmarks against Pinocchio
            let robot = BipedRobot::default_robot();
            let tree = biped_cosim::dynamics::tree::Tree::from_chain(&robot.left.dynamics, "L");
            print!(
                "{}",
                biped_cosim::io::urdf::to_urdf(
                    &tree,
                    "seed000_leg",
                    2.0 * std::f64::consts::PI,
                    2000.0,
                    50.0
                )
            );
            Ok(())
        }
        "arm" => super::arm::print_urdf(),
        other => Err(format!("unknown robot `{other}`: expected `biped`, `leg` or `arm`").into()),
    }
}
