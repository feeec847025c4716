//! Second-order jets $(f, \dot f, \ddot f)$ of scalar functions of time: every trajectory of the gait planner is
//! built from them, so velocities and accelerations are exact and can be checked against finite
//! differences of the positions.

use std::ops::{Add, Mul, Neg, Sub};

/// Value, first and second time derivative.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jet {
    /// $f$.
    pub v: f64,
    /// $\dot f$.
    pub d: f64,
    /// $\ddot f$.
    pub dd: f64,
}

impl Jet {
    /// A constant.
    pub const fn c(v: f64) -> Self {
        Self { v, d: 0.0, dd: 0.0 }
    }

    /// $(\sin f, \cos f)$ on one evaluation of the sine and cosine of $f$ (the same bits as [`Jet::sin`] and
    /// [`Jet::cos`]).
    pub fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.v.sin_cos();
        (
            Self {
                v: s,
                d: c * self.d,
                dd: c * self.dd - s * self.d * self.d,
            },
            Self {
                v: c,
                d: -s * self.d,
                dd: -s * self.dd - c * self.d * self.d,
            },
        )
    }

    /// $\sin f$.
    pub fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Self {
            v: s,
            d: c * self.d,
            dd: c * self.dd - s * self.d * self.d,
        }
    }

    /// $\cos f$.
    pub fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        Self {
            v: c,
            d: -s * self.d,
            dd: -s * self.dd - c * self.d * self.d,
        }
    }

    /// The cycloidal profile of Kim & Kim, $K\,\mathcal C(t/T)$ with $\mathcal C(x)=x-\sin(2\pi x)/2\pi$, at
    /// local time `t` (s) over duration `T` (s). Constant 0 before and `k` after the interval.
    pub fn cycloid(k: f64, t: f64, period: f64) -> Self {
        CycloidAt::new(t, period).scaled(k)
    }
}

/// The cycloid $\mathcal C(t/T)$ of [`Jet::cycloid`] at one local time, its sine and cosine evaluated once for
/// any number of heights $K$ ([`CycloidAt::scaled`]; the same bits as [`Jet::cycloid`]).
#[derive(Clone, Copy, Debug)]
pub struct CycloidAt {
    /// `None` before the interval; `Some(false)` after it.
    inside: Option<bool>,
    x: f64,
    w: f64,
    period: f64,
    sin: f64,
    cos: f64,
}

impl CycloidAt {
    /// At local time `t` (s) over duration `period` (s).
    #[inline]
    pub fn new(t: f64, period: f64) -> Self {
        let mut c = CycloidAt {
            inside: None,
            x: 0.0,
            w: 0.0,
            period,
            sin: 0.0,
            cos: 1.0,
        };
        if t <= 0.0 {
            return c;
        }
        if t >= period {
            c.inside = Some(false);
            return c;
        }
        let w = std::f64::consts::TAU / period;
        let (sin, cos) = (w * t).sin_cos();
        c.inside = Some(true);
        c.x = t / period;
        c.w = w;
        c.sin = sin;
        c.cos = cos;
        c
    }

    /// $K\,\mathcal C$ with its two derivatives.
    #[inline]
    pub fn scaled(&self, k: f64) -> Jet {
        match self.inside {
            None => Jet::c(0.0),
            Some(false) => Jet::c(k),
            Some(true) => Jet {
                v: k * (self.x - self.sin / std::f64::consts::TAU),
                d: k / self.period * (1.0 - self.cos),
                dd: k * self.w / self.period * self.sin,
            },
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
            dd: self.dd - o.dd,
        }
    }
}

impl Mul for Jet {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        }
    }
}

impl Mul<Jet> for f64 {
    type Output = Jet;
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self * o.v,
            d: self * o.d,
            dd: self * o.dd,
        }
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet {
            v: -self.v,
            d: -self.d,
            dd: -self.dd,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn cycloid_derivatives_equal_finite_differences_and_boundary_values() {
        let (k, t_end) = (0.4, 0.6);
        let h = 1e-5;
        for i in 1..60 {
            let t = t_end * i as f64 / 60.0;
            let j = Jet::cycloid(k, t, t_end);
            let (p, m) = (Jet::cycloid(k, t + h, t_end), Jet::cycloid(k, t - h, t_end));
            assert_relative_eq!((p.v - m.v) / (2.0 * h), j.d, epsilon = 1e-8);
            assert_relative_eq!((p.d - m.d) / (2.0 * h), j.dd, epsilon = 1e-6);
        }
        assert_eq!(Jet::cycloid(k, 0.0, t_end), Jet::c(0.0));
        assert_eq!(Jet::cycloid(k, t_end, t_end), Jet::c(k));
    }

    #[test]
    fn chain_rule_through_sin_and_products() {
        let f = |t: f64| Jet {
            v: t * t,
            d: 2.0 * t,
            dd: 2.0,
        };
        let g = |t: f64| {
            (f(t).sin()
                * Jet {
                    v: t,
                    d: 1.0,
                    dd: 0.0,
                })
            .cos()
        };
        let (t, h) = (0.7, 1e-5);
        let j = g(t);
        assert_relative_eq!((g(t + h).v - g(t - h).v) / (2.0 * h), j.d, epsilon = 1e-8);
        assert_relative_eq!(
            (g(t + h).v - 2.0 * j.v + g(t - h).v) / (h * h),
            j.dd,
            epsilon = 1e-4
        );
    }
}
