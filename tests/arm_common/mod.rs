//! Shared helpers of the arm tests: the built-in model, a deterministic random generator, random states.
#![allow(dead_code)]

use biped_cosim::arm::io::builtin_model;
use biped_cosim::arm::{ArmModel, Vector5};

/// The arm of `data/kubir2.toml`.
pub fn model() -> ArmModel {
    builtin_model().expect("data/kubir2.toml is valid")
}

/// xorshift64* — deterministic, no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// A random state inside the joint ranges: q uniform in range, q̇ in ±2 rad/s, q̈ in ±5 rad/s².
pub fn random_state(m: &ArmModel, rng: &mut Rng) -> (Vector5, Vector5, Vector5) {
    let q = Vector5::from_fn(|i, _| rng.range(m.q_range[i][0], m.q_range[i][1]));
    let qd = Vector5::from_fn(|_, _| rng.range(-2.0, 2.0));
    let qdd = Vector5::from_fn(|_, _| rng.range(-5.0, 5.0));
    (q, qd, qdd)
}
