//! Ball-screw slider-crank joints of the KUBIR-2 arm (Lim (2007) sec. 3.4, eqs. (3.8)–(3.27)).
//!
//! In a plane fixed to the proximal link, with the joint centre `O` at the origin, the crank pin sits at
//! `(e1 cos θ, e1 sin θ)` and a coupler of length `e2` joins it to the ball nut, which slides on the screw line
//! `X = e3` at height `Y = d`. Solving `(e3 − e1 cos θ)² + (d − e1 sin θ)² = e2²` for the branch with the nut
//! above the pin gives eq. (3.8):
//!
//! ```text
//! S(θ) = e2² − e3² − e1² cos²θ + 2 e1 e3 cos θ = e2² − (e1 cos θ − e3)²
//! d(θ) = e1 sin θ + √S
//! R1 = ∂d/∂θ  = e1 (cos θ + sin θ (e1 cos θ − e3)/√S)                                   (3.9)
//! R2 = ∂²d/∂θ² = e1 (−sin θ − e1 sin²θ (e1 cos θ − e3)²/S^{3/2} − e1 sin²θ/√S
//!                    + cos θ (e1 cos θ − e3)/√S)                         (3.10, corrected A-20)
//! ```
//!
//! The joint angle is `q = 90° − α − θ` (the thesis's fixed angle `α`), so `dθ/dq = −1` (the printed
//! `θ̇ = q̇`, eq. (3.11), contradicts this) and
//! `∂d/∂q = −R1`, `∂²d/∂q² = R2`, `ḋ = (∂d/∂q) q̇`, `d̈ = (∂d/∂q) q̈ + (∂²d/∂q²) q̇²` (A-19 corrected).
//!
//! Force ↔ torque: by default by power balance, `τ = F ∂d/∂q` ([`ForceMapping::PowerBalance`]); the thesis's
//! tangent-length form (3.26)–(3.27), `τ = F p sin φ` with `p = √(d² + a²)`, `φ = arccos(d/p)`, which is
//! identically `τ = a F` with `a = e3`, is [`ForceMapping::ThesisConstantArm`].
//!
//! The symbols `e1, e2, e3` stand for the thesis's `(a1, a2, a3)`, `(b1, b2, b3)` and `(c1, c2, c3)` of the
//! shoulder, elbow and wrist; they are renamed because they clash with the DH symbols.

use super::error::{finite, ArmError, ArmResult};
use std::f64::consts::FRAC_PI_2;

/// Planar slider-crank geometry (m). Immutable; evaluation allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderCrank {
    /// Crank radius `e1` (m): joint centre to crank pin.
    pub crank: f64,
    /// Coupler length `e2` (m): crank pin to ball nut.
    pub coupler: f64,
    /// Offset `e3` (m) of the screw line `X = e3` from the joint centre.
    pub offset: f64,
}

/// Stroke and its first two derivatives with respect to the crank angle θ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankEval {
    /// Stroke `d` (m), eq. (3.8).
    pub d: f64,
    /// `R1 = ∂d/∂θ` (m/rad), eq. (3.9).
    pub r1: f64,
    /// `R2 = ∂²d/∂θ²` (m/rad²), eq. (3.10) corrected.
    pub r2: f64,
}

impl SliderCrank {
    /// Square-root argument `S(θ)` of eq. (3.8) (m²); negative where the linkage cannot be assembled.
    #[inline]
    pub fn sqrt_arg(&self, theta: f64) -> f64 {
        let u = self.crank * theta.cos() - self.offset;
        self.coupler * self.coupler - u * u
    }

    /// `d`, `R1`, `R2` at crank angle `theta`, or `None` if `S(θ) ≤ 0` (no assembly, or the coupler is
    /// perpendicular to the screw, where `R1` is unbounded).
    #[inline]
    pub fn eval(&self, theta: f64) -> Option<CrankEval> {
        let (s_th, c_th) = theta.sin_cos();
        let e1 = self.crank;
        let u = e1 * c_th - self.offset;
        let s = self.coupler * self.coupler - u * u;
        if s.is_nan() || s <= 0.0 {
            return None;
        }
        let rs = s.sqrt();
        let d = e1 * s_th + rs;
        let r1 = e1 * (c_th + s_th * u / rs);
        let r2 = e1
            * (-s_th - e1 * s_th * s_th * u * u / (s * rs) - e1 * s_th * s_th / rs + c_th * u / rs);
        Some(CrankEval { d, r1, r2 })
    }

    /// The printed `R2` of Lim (2007) (third term `e1 sin θ/√S` instead of `e1 sin²θ/√S`). Kept only to
    /// show the misprint in a test; never used by the model.
    pub fn r2_as_printed(&self, theta: f64) -> f64 {
        let (s_th, c_th) = theta.sin_cos();
        let e1 = self.crank;
        let u = e1 * c_th - self.offset;
        let s = self.sqrt_arg(theta);
        let rs = s.sqrt();
        e1 * (-s_th - e1 * s_th * s_th * u * u / (s * rs) - e1 * s_th / rs + c_th * u / rs)
    }

    /// Crank angle(s) giving stroke `d`: `e3 cos θ + d sin θ = K` with `K = (e3² + d² + e1² − e2²)/(2 e1)`,
    /// i.e. `θ = atan2(d, e3) ± arccos(K/ρ)`, `ρ = √(e3² + d²)`. Returns the solution on the branch of eq. (3.8)
    /// (`d − e1 sin θ ≥ 0`) that lies nearest to `theta_hint`; `Err(arg)` with the cosine argument if none exists.
    pub fn theta_of_stroke(&self, d: f64, theta_hint: f64) -> Result<f64, f64> {
        let e1 = self.crank;
        let k = (self.offset * self.offset + d * d + e1 * e1 - self.coupler * self.coupler)
            / (2.0 * e1);
        let rho = (self.offset * self.offset + d * d).sqrt();
        let arg = k / rho;
        if arg.is_nan() || arg.abs() > 1.0 {
            return Err(arg);
        }
        let phi = d.atan2(self.offset);
        let delta = arg.acos();
        let mut best: Option<f64> = None;
        for cand in [phi + delta, phi - delta] {
            if d - e1 * cand.sin() < -1e-12 {
                continue;
            }
            // Bring the candidate to the 2π-period nearest to the hint.
            let two_pi = std::f64::consts::TAU;
            let c = cand + ((theta_hint - cand) / two_pi).round() * two_pi;
            best = match best {
                Some(b) if (b - theta_hint).abs() <= (c - theta_hint).abs() => Some(b),
                _ => Some(c),
            };
        }
        best.ok_or(arg)
    }
}

/// How a screw force becomes a joint torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceMapping {
    /// `τ = F ∂d/∂q` (virtual work / power balance, `τ q̇ = F ḋ`); the default for new work.
    #[default]
    PowerBalance,
    /// The thesis's eqs. (3.26)–(3.27): `τ = F p sin φ = e3 F`, a constant moment arm. No sign is defined there;
    /// the sign of `∂d/∂q` is used so that both mappings push the same way. For reproduction only.
    ThesisConstantArm,
}

/// Eq. (3.26)–(3.27) literally: tangent length `p sin φ` for stroke `d` and arm `a` (equal to `a` for `d ≥ 0`).
pub fn thesis_tangent_length(d: f64, a: f64) -> f64 {
    let p = (d * d + a * a).sqrt();
    let phi = (d / p).acos();
    p * phi.sin()
}

/// Joint-level stroke and its derivatives with respect to the joint angle `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointStroke {
    /// Stroke `d` (m).
    pub d: f64,
    /// `∂d/∂q` (m/rad).
    pub dd_dq: f64,
    /// `∂²d/∂q²` (m/rad²).
    pub d2d_dq2: f64,
}

/// One ball-screw joint: linkage, fixed angle, screw travel and joint range. Immutable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScrewJoint {
    /// Name used in messages (`shoulder`, `elbow`, `wrist`).
    pub name: &'static str,
    /// DH joint number (1-based: 2, 3, 4) that this linkage drives.
    pub dof: usize,
    /// The linkage.
    pub crank: SliderCrank,
    /// Fixed angle `α` (rad) of `q = 90° − α − θ`.
    pub alpha: f64,
    /// Ball-screw travel `[min, max]` (m).
    pub screw_range: [f64; 2],
    /// Joint range `[min, max]` (rad) of the DH joint angle `q`.
    pub q_range: [f64; 2],
}

impl ScrewJoint {
    /// Crank angle of joint angle `q`: `θ = 90° − α − q`.
    #[inline]
    pub fn theta_of_q(&self, q: f64) -> f64 {
        FRAC_PI_2 - self.alpha - q
    }

    /// Joint angle of crank angle `θ`: `q = 90° − α − θ`.
    #[inline]
    pub fn q_of_theta(&self, theta: f64) -> f64 {
        FRAC_PI_2 - self.alpha - theta
    }

    /// Stroke and derivatives at `q` without range checks (`None` if the linkage cannot be assembled).
    #[inline]
    pub fn eval_unchecked(&self, q: f64) -> Option<JointStroke> {
        let e = self.crank.eval(self.theta_of_q(q))?;
        // dθ/dq = −1.
        Some(JointStroke {
            d: e.d,
            dd_dq: -e.r1,
            d2d_dq2: e.r2,
        })
    }

    /// Stroke and derivatives at `q`, with every check: finite, inside the joint range, assemblable, inside the
    /// screw travel.
    pub fn stroke(&self, q: f64) -> ArmResult<JointStroke> {
        finite(self.name, q)?;
        self.check_range(q, 1e-12)?;
        self.stroke_in_screw(q)
    }

    /// `Ok` if `q` lies inside the joint range, widened by `tol` (rad) on both sides.
    fn check_range(&self, q: f64, tol: f64) -> ArmResult<()> {
        let [lo, hi] = self.q_range;
        if q < lo - tol || q > hi + tol {
            return Err(ArmError::JointOutOfRange {
                joint: self.dof,
                name: self.name,
                q_deg: q.to_degrees(),
                min_deg: lo.to_degrees(),
                max_deg: hi.to_degrees(),
            });
        }
        Ok(())
    }

    /// As [`Self::stroke`] but without the joint-range check (used to validate the range itself).
    pub fn stroke_in_screw(&self, q: f64) -> ArmResult<JointStroke> {
        let theta = self.theta_of_q(q);
        let js = self.eval_unchecked(q).ok_or(ArmError::CannotAssemble {
            joint: self.name,
            theta_deg: theta.to_degrees(),
            q_deg: q.to_degrees(),
            s: self.crank.sqrt_arg(theta),
        })?;
        self.check_screw(js.d)?;
        Ok(js)
    }

    /// `Ok` if the stroke `d` lies inside the screw travel.
    pub fn check_screw(&self, d: f64) -> ArmResult<()> {
        let [min, max] = self.screw_range;
        if d < min - 1e-12 || d > max + 1e-12 {
            return Err(ArmError::StrokeOutsideScrew {
                joint: self.name,
                stroke: d,
                min,
                max,
            });
        }
        Ok(())
    }

    /// Inverse: joint angle of stroke `d` (checked against screw travel and joint range).
    pub fn q_of_stroke(&self, d: f64) -> ArmResult<f64> {
        finite(self.name, d)?;
        self.check_screw(d)?;
        let q_mid = 0.5 * (self.q_range[0] + self.q_range[1]);
        let theta = self
            .crank
            .theta_of_stroke(d, self.theta_of_q(q_mid))
            .map_err(|arg| ArmError::StrokeUnreachable {
                joint: self.name,
                stroke: d,
                arg,
            })?;
        let q = self.q_of_theta(theta);
        self.check_range(q, 1e-9)?;
        Ok(q)
    }

    /// Joint torque from screw force `f` (N) at joint angle `q` (N·m).
    pub fn torque_of_force(&self, mapping: ForceMapping, js: &JointStroke, f: f64) -> f64 {
        match mapping {
            ForceMapping::PowerBalance => f * js.dd_dq,
            ForceMapping::ThesisConstantArm => {
                f * thesis_tangent_length(js.d, self.crank.offset) * js.dd_dq.signum()
            }
        }
    }

    /// Screw force (N) that produces joint torque `tau` (N·m).
    pub fn force_of_torque(&self, mapping: ForceMapping, js: &JointStroke, tau: f64) -> f64 {
        match mapping {
            ForceMapping::PowerBalance => tau / js.dd_dq,
            ForceMapping::ThesisConstantArm => {
                tau / (thesis_tangent_length(js.d, self.crank.offset) * js.dd_dq.signum())
            }
        }
    }

    /// Checks the whole joint range on a fine grid: assemblable, inside the screw, no dead centre (the sign of
    /// `∂d/∂q` never changes and it never comes near zero).
    pub fn validate_range(&self) -> ArmResult<()> {
        let [lo, hi] = self.q_range;
        const N: usize = 400;
        let mut sign = 0.0;
        for i in 0..=N {
            let q = lo + (hi - lo) * i as f64 / N as f64;
            let js = self.stroke_in_screw(q)?;
            let s = js.dd_dq.signum();
            if js.dd_dq.abs() < 1e-3 * self.crank.crank || (sign != 0.0 && s != sign) {
                return Err(ArmError::DeadCentre {
                    joint: self.name,
                    q_deg: q.to_degrees(),
                    ratio: js.dd_dq,
                });
            }
            sign = s;
        }
        Ok(())
    }
}
