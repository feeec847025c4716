//! Errors of the gait model.

/// Data and physics failures of the gait model (contract violations panic instead).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// A parameter outside its admissible range.
    #[error("invalid parameter {name} = {value}: {limit}")]
    Parameter {
        /// Parameter name.
        name: String,
        /// Given value.
        value: f64,
        /// The violated limit, in words with numbers.
        limit: String,
    },
    /// A configuration file that cannot be parsed.
    #[error("malformed configuration {path}: {message}")]
    Config {
        /// File (or `<built-in>`).
        path: String,
        /// Parser message.
        message: String,
    },
    /// A leg pose the leg cannot reach.
    #[error("IK unreachable for the {leg} leg at t = {time:.4} s: hip–ankle distance {distance:.4} m > leg length {reach:.4} m")]
    Unreachable {
        /// `left` or `right`.
        leg: &'static str,
        /// Time of the pose (s).
        time: f64,
        /// Required distance from the ankle axis to the hip-joint centre (m).
        distance: f64,
        /// Largest reachable distance (m).
        reach: f64,
    },
    /// A leg configuration whose Jacobian is singular (straight knee or aligned hip axes).
    #[error(
        "singular {leg} leg at t = {time:.4} s (|det J| = {det:.3e}): rates cannot be resolved"
    )]
    Singular {
        /// `left` or `right`.
        leg: &'static str,
        /// Time (s).
        time: f64,
        /// Determinant of the 6×6 leg Jacobian.
        det: f64,
    },
    /// The trunk equation (3.5) cannot be solved for the trunk accelerations.
    #[error("trunk equation (3.5) singular at t = {time:.4} s: det K1 = {det:.3e}")]
    TrunkSingular {
        /// Time (s).
        time: f64,
        /// Determinant of K1.
        det: f64,
    },
    /// The periodic / rest-to-rest boundary-value problem of the trunk did not converge.
    #[error("trunk boundary-value problem (3.6) did not converge: residual {residual:.3e} after {iterations} Newton iterations")]
    TrunkNoConvergence {
        /// Final residual norm.
        residual: f64,
        /// Iterations made.
        iterations: usize,
    },
    /// The trunk solution leaves its admissible range.
    #[error("trunk angle {angle:.3} rad at t = {time:.4} s exceeds the limit {limit:.3} rad: the planned ZMP cannot be followed")]
    TrunkRange {
        /// Angle (rad).
        angle: f64,
        /// Time (s).
        time: f64,
        /// Limit (rad).
        limit: f64,
    },
}

/// Result of the gait model.
pub type Result<T> = std::result::Result<T, GaitError>;

/// Checks that `value` is finite and inside `[lo, hi]`.
pub(crate) fn check_range(name: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(GaitError::Parameter {
            name: name.into(),
            value,
            limit: "must be a finite number".into(),
        });
    }
    if value < lo || value > hi {
        return Err(GaitError::Parameter {
            name: name.into(),
            value,
            limit: format!("must lie in [{lo}, {hi}]"),
        });
    }
    Ok(())
}

/// Checks that `value` is finite and strictly positive, at most `hi`.
pub(crate) fn check_positive(name: &str, value: f64, hi: f64) -> Result<()> {
    if !value.is_finite() || value <= 0.0 || value > hi {
        return Err(GaitError::Parameter {
            name: name.into(),
            value,
            limit: format!("must be > 0 and ≤ {hi}"),
        });
    }
    Ok(())
}
