//! `biped-cosim urdf biped|leg|arm`: prints a URDF ([`biped_cosim::io::urdf`]).
use super::CliResult;
use biped_cosim::arm::io::builtin_model;
use biped_cosim::dynamics::tree::Tree;
use biped_cosim::gait::BipedRobot;
use biped_cosim::io::urdf::{arm_urdf, to_urdf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Which robot: `biped`, `leg` (one leg, fixed at the foot) or `arm`.
    pub robot: String,
}

/// Joint limits written for the biped (rad, N·m, rad/s): URDF requires them; they do not enter the dynamics.
const BIPED_LIMITS: (f64, f64, f64) = (2.0 * std::f64::consts::PI, 2000.0, 50.0);

pub fn run(a: Args) -> CliResult {
    let (limit, effort, velocity) = BIPED_LIMITS;
    let text = match a.robot.as_str() {
        // root link = hip (TB), joints L1..L6, R1..R6, T1, T2 with the model's angles, world = inertial frame
        "biped" => to_urdf(
            &BipedRobot::default_robot().tree(),
            "kim_kim_biped",
            limit,
            effort,
            velocity,
        ),
        // one leg as a fixed-base chain from the foot ({L0} = root), joints L1..L6 in DH order: the model of
        // the RNEA / mass-matrix benchmarks against Pinocchio
        "leg" => to_urdf(
            &Tree::from_chain(&BipedRobot::default_robot().left.dynamics, "L"),
            "kim_kim_leg",
            limit,
            effort,
            velocity,
        ),
        // the arm as built in (payload 0)
        "arm" => arm_urdf(&builtin_model()?, 0.0),
        other => {
            return Err(format!("unknown robot `{other}`: expected `biped`, `leg` or `arm`").into())
        }
    };
    print!("{text}");
    Ok(())
}
