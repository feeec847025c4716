//! The ten walking parameters of Kim & Kim (Table 1) and the three phase durations, and the experiments of
//! Table 4.

use super::error::{check_positive, check_range, GaitError, Result};
use serde::{Deserialize, Serialize};

/// Walking parameters (m, rad, s). Canonical symbols of Table 4.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WalkingParams {
    /// $S_x$: step length; the feet are $S_x$ apart along the walking direction at step boundaries (m).
    pub s_x: f64,
    /// $S_\theta$: turning angle per two-step cycle (rad).
    pub s_theta: f64,
    /// $H_a$: hip lag, along the heading from the feet midpoint at step boundaries (m).
    pub h_a: f64,
    /// $H_b$: lateral hip sway at mid-step, along $\mathbf n_{3/4}$ (m; positive = toward the supporting foot,
    /// Table 1; see [`super::plan`]).
    pub h_b: f64,
    /// $H_\theta$: hip roll toward the supporting foot at mid-step (rad).
    pub h_theta: f64,
    /// $H_h$: hip (TB) height (m).
    pub h_h: f64,
    /// $\alpha_d$: foot pitch when the foot leaves the ground (rad, toe down positive).
    pub alpha_d: f64,
    /// $\alpha_p$: foot pitch when the foot touches the ground (rad, negative = toe up).
    pub alpha_p: f64,
    /// $g_\theta$: slope angle (rad); walking uphill along +x.
    pub g_theta: f64,
    /// $S_h$: maximum swing-foot height (m).
    pub s_h: f64,
    /// $T_d$: depart phase (s).
    pub t_d: f64,
    /// $T_s$: swing phase (s).
    pub t_s: f64,
    /// $T_p$: place phase (s).
    pub t_p: f64,
}

/// One experiment of Table 4.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// As printed.
    pub description: String,
    /// Parameters.
    #[serde(flatten)]
    pub params: WalkingParams,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ExperimentFile {
    experiment: Vec<Experiment>,
}

/// Table 4 as shipped in `data/gait_experiments.toml`.
pub const EXPERIMENTS_TOML: &str = include_str!("../../data/gait_experiments.toml");

/// Experiment `n` (1, 2 or 3) of Table 4.
pub fn experiment(n: u32) -> Result<Experiment> {
    let file: ExperimentFile = toml::from_str(EXPERIMENTS_TOML).map_err(|e| GaitError::Config {
        path: "data/gait_experiments.toml".into(),
        message: e.to_string(),
    })?;
    let count = file.experiment.len();
    file.experiment
        .into_iter()
        .nth((n as usize).wrapping_sub(1))
        .ok_or_else(|| GaitError::Parameter {
            name: "experiment".into(),
            value: n as f64,
            limit: format!("Table 4 has experiments 1..={count}"),
        })
}

impl WalkingParams {
    /// Step duration $T_d+T_s+T_p$ (s).
    pub fn step_time(&self) -> f64 {
        self.t_d + self.t_s + self.t_p
    }

    /// Checks every value for finiteness and a plausible range; reachability is checked by the planner.
    pub fn validate(&self) -> Result<()> {
        use std::f64::consts::FRAC_PI_2;
        check_range("s_x", self.s_x, -2.0, 2.0)?;
        check_range("s_theta", self.s_theta, -FRAC_PI_2, FRAC_PI_2)?;
        check_range("h_a", self.h_a, -1.0, 1.0)?;
        check_range("h_b", self.h_b, -1.0, 1.0)?;
        check_range("h_theta", self.h_theta, -0.5, 0.5)?;
        check_positive("h_h", self.h_h, 5.0)?;
        check_range("alpha_d", self.alpha_d, -1.2, 1.2)?;
        check_range("alpha_p", self.alpha_p, -1.2, 1.2)?;
        check_range("g_theta", self.g_theta, -0.6, 0.6)?;
        check_range("s_h", self.s_h, 0.0, 1.0)?;
        check_positive("t_d", self.t_d, 100.0)?;
        check_positive("t_s", self.t_s, 100.0)?;
        check_positive("t_p", self.t_p, 100.0)?;
        Ok(())
    }
}
