//! Gait configuration files (`biped-cosim gait --config FILE.toml`): walking parameters, the walk (cyclic or
//! a sequence of steps with start and stop), the ZMP design, sampling and an optional robot data file.
//!
//! The format is documented in `docs/formats.md` ("Gait configuration"), with the examples
//! `data/examples/gait_cyclic.toml` and `data/examples/gait_sequence.toml` that `tests/readme.rs` runs.

use super::error::{GaitError, Result};
use super::params::WalkingParams;
use super::plan::{Distribution, GaitPlan, ZmpDesign};
use super::robot::{BipedRobot, Side};
use serde::Deserialize;

/// The walk.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Mode {
    /// Periodic cycles.
    Cyclic {
        /// Number of two-step cycles.
        cycles: usize,
    },
    /// Steps from standing to standing.
    Sequence {
        /// Supporting foot of the first step (`left` or `right`).
        first_support: String,
        /// Standing time before and after (s).
        stand: f64,
        /// `[forward, lateral, turn]` of each landing relative to the supporting foot (m, m, rad).
        steps: Vec<[f64; 3]>,
    },
}

/// A gait configuration file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitConfig {
    /// Sample spacing (s).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Robot data file, relative to the configuration file.
    pub robot: Option<String>,
    /// Walking parameters.
    pub walk: WalkingParams,
    /// The walk.
    pub mode: Mode,
    /// ZMP design.
    #[serde(default)]
    pub zmp: ZmpDesign,
    /// How the feet share the ground reaction: `"paper"` ((4.2), the default) or `"friction-aware"`.
    #[serde(default)]
    pub distribution: Distribution,
}

fn default_dt() -> f64 {
    1e-3
}

impl GaitConfig {
    /// Parses TOML text; `origin` names the source in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| GaitError::Config {
            path: origin.into(),
            message: e.to_string(),
        })
    }

    /// The plan of this configuration on `robot`.
    pub fn plan(&self, robot: &BipedRobot) -> Result<GaitPlan> {
        let mut plan = self.plan_paper(robot)?;
        plan.distribution = self.distribution;
        Ok(plan)
    }

    fn plan_paper(&self, robot: &BipedRobot) -> Result<GaitPlan> {
        match &self.mode {
            Mode::Cyclic { cycles } => GaitPlan::cyclic(robot, &self.walk, *cycles, self.zmp),
            Mode::Sequence {
                first_support,
                stand,
                steps,
            } => {
                let side = match first_support.as_str() {
                    "left" => Side::Left,
                    "right" => Side::Right,
                    other => {
                        return Err(GaitError::Config {
                            path: "mode.first_support".into(),
                            message: format!("`{other}`: expected `left` or `right`"),
                        })
                    }
                };
                let st: Vec<(f64, f64, f64)> = steps.iter().map(|s| (s[0], s[1], s[2])).collect();
                GaitPlan::sequence(robot, &self.walk, &st, side, *stand, self.zmp)
            }
        }
    }
}
