//! The two papers the models follow, cited by authors and title wherever a user reads about them (FMU
//! descriptions and documentation, SSP, plots, report). The macros give the citations to `concat!` (the FMU
//! descriptions are constants).

/// The citation of [`KIM_KIM`] as a literal.
macro_rules! kim_kim {
    () => {
        "C.-B. Kim and W.-T. Kim, \"A study on the motion trajectory planning and dynamic simulation of biped \
         walking robot\", Inha University"
    };
}
/// The citation of [`LIM_2007`] as a literal.
macro_rules! lim_2007 {
    () => {
        "G.-W. Lim, \"Two Arms Design and Dynamic Analysis of Biped Walking Robot\", M.S. thesis, Korea Maritime \
         University, 2007"
    };
}
pub(crate) use {kim_kim, lim_2007};

/// The biped gait: trunk motion from the ZMP equation, leg inverse kinematics, joint torques.
pub const KIM_KIM: &str = kim_kim!();

/// The KUBIR-2 arm: DH data, ball-screw slider-crank joints, load torque, servo error, gripper deflection.
pub const LIM_2007: &str = lim_2007!();
