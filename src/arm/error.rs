//! The arm's error type: data and physics problems (unreachable angles, strokes outside a screw, non-finite
//! input, malformed files). Contract violations (wrong slice lengths, indices out of range) panic instead.

use thiserror::Error;

/// Everything in [`crate::arm`] that can fail on data returns this.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ArmError {
    /// The slider-crank cannot be assembled at this crank angle: the coupler is shorter than the distance from
    /// the crank pin to the screw line (negative square-root argument of Lim (2007) eq. (3.8)).
    #[error(
        "slider-crank {joint}: cannot assemble at crank angle {theta_deg:.3} deg (joint angle {q_deg:.3} deg): \
         square-root argument {s:.6e} m^2 < 0"
    )]
    CannotAssemble {
        joint: &'static str,
        theta_deg: f64,
        q_deg: f64,
        s: f64,
    },

    /// A step so long that its internal steps would not end in reasonable time.
    #[error(
        "step of {dt} s would take {steps:.3e} internal steps of at most {max_step} s; at most {limit} are \
         taken in one step: split it into steps of at most {longest} s"
    )]
    StepTooLong {
        dt: f64,
        steps: f64,
        max_step: f64,
        limit: usize,
        longest: f64,
    },

    /// A stroke lies outside the travel of its ball screw.
    #[error(
        "slider-crank {joint}: stroke {stroke:.4} m outside screw range [{min:.3}, {max:.3}] m"
    )]
    StrokeOutsideScrew {
        joint: &'static str,
        stroke: f64,
        min: f64,
        max: f64,
    },

    /// No crank angle produces this stroke (|cos| > 1 in the inverse of eq. (3.8)).
    #[error("slider-crank {joint}: stroke {stroke:.4} m unreachable by the linkage (cosine argument {arg:.4})")]
    StrokeUnreachable {
        joint: &'static str,
        stroke: f64,
        arg: f64,
    },

    /// A joint angle lies outside the joint's range.
    #[error("joint {joint} ({name}): angle {q_deg:.3} deg outside range [{min_deg:.3}, {max_deg:.3}] deg")]
    JointOutOfRange {
        joint: usize,
        name: &'static str,
        q_deg: f64,
        min_deg: f64,
        max_deg: f64,
    },

    /// The linkage passes a dead centre (zero transmission ratio dd/dq) inside the joint range.
    #[error("slider-crank {joint}: dead centre (dd/dq = {ratio:.3e} m/rad) at joint angle {q_deg:.3} deg inside the range")]
    DeadCentre {
        joint: &'static str,
        q_deg: f64,
        ratio: f64,
    },

    /// A NaN or infinite number in the input.
    #[error("non-finite input: {what} = {value}")]
    NonFinite { what: String, value: f64 },

    /// A parameter outside its physical domain (negative mass, non-positive length, ...).
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        name: String,
        value: f64,
        reason: &'static str,
    },

    /// A CSV file whose header is not what is expected.
    #[error("{file}: bad header: {reason}")]
    BadHeader { file: String, reason: String },

    /// A CSV row with the wrong number of fields or an unparsable number.
    #[error("{file}: line {line}: {reason}")]
    BadRow {
        file: String,
        line: usize,
        reason: String,
    },

    /// The TOML arm data does not parse.
    #[error("arm data {file}: {source}")]
    Toml {
        file: String,
        #[source]
        source: toml::de::Error,
    },

    /// A fit that cannot be performed (no data, singular normal equations).
    #[error("fit {what}: {reason}")]
    Fit { what: &'static str, reason: String },

    /// The time integration cannot meet its tolerances even at its smallest internal step.
    #[error("arm integration failed at t = {t} s with internal step {h:.3e} s: {reason}")]
    StepFailed { t: f64, h: f64, reason: String },

    /// File-system error with the path.
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: std::io::Error,
    },
}

/// Shorthand result.
pub type ArmResult<T> = Result<T, ArmError>;

/// `Ok(x)` if `x` is finite, else [`ArmError::NonFinite`] naming it.
pub fn finite(what: &str, x: f64) -> ArmResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ArmError::NonFinite {
            what: what.to_string(),
            value: x,
        })
    }
}
