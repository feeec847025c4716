//! Recursive Newton–Euler, mass matrix, gravity, forward dynamics.
