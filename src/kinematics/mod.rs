//! DH links and chains, forward kinematics, Jacobians.
