use super::Pose;
use nalgebra::{Matrix3, Rotation3, Translation3};
use serde::{Deserialize, Serialize};

/// One revolute joint in standard DH form: $A = R_z(q+\theta_0)\,T_z(d)\,T_x(a)\,R_x(\alpha)$. Lengths in m,
/// angles in rad.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhParam {
    /// Link length along $x_i$ (m).
    pub a: f64,
    /// Link twist about $x_i$ (rad).
    pub alpha: f64,
    /// Link offset along $z_{i-1}$ (m).
    pub d: f64,
    /// Constant added to the joint variable: $\theta = q + \theta_0$ (rad).
    #[serde(default)]
    pub theta_offset: f64,
}

impl DhParam {
    /// A revolute DH joint with no joint offset.
    pub const fn new(a: f64, alpha: f64, d: f64) -> Self {
        Self {
            a,
            alpha,
            d,
            theta_offset: 0.0,
        }
    }

    /// The joint-independent part $T_z(d)\,T_x(a)\,R_x(\alpha)$ of $A$ (so $A = R_z(q+\theta_0)\cdot$ this).
    pub fn fixed_part(&self) -> Pose {
        let (sa, ca) = self.alpha.sin_cos();
        Pose::from_parts(
            Translation3::new(self.a, 0.0, self.d),
            Rotation3::from_matrix_unchecked(Matrix3::new(
                1.0, 0.0, 0.0, 0.0, ca, -sa, 0.0, sa, ca,
            )),
        )
    }

    /// ${}^{i-1}A_i(q)$: pose of frame $i$ in frame $i-1$.
    #[inline]
    pub fn transform(&self, q: f64) -> Pose {
        let (st, ct) = (q + self.theta_offset).sin_cos();
        self.transform_sin_cos(st, ct)
    }

    /// ${}^{i-1}A_i$ from the sine and cosine of $\theta = q + \theta_0$ (for a caller that has them without a
    /// `sin_cos` call, such as the closed-form leg IK); [`DhParam::transform`] is this of `(q + θ₀).sin_cos()`.
    #[inline]
    pub fn transform_sin_cos(&self, st: f64, ct: f64) -> Pose {
        let (sa, ca) = twist_sin_cos(self.alpha);
        let r = Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca);
        Pose::from_parts(
            Translation3::new(self.a * ct, self.a * st, self.d),
            Rotation3::from_matrix_unchecked(r),
        )
    }
}

/// `alpha.sin_cos()`, with the twists of every shipped robot (0 and ±π/2, Kim & Kim's Table 2 and Lim's arm) answered
/// from constants: the same bits as the library's (tested), one `sin_cos` call less per transform (and per joint
/// when the dynamics kernels are prepared).
#[inline]
pub(crate) fn twist_sin_cos(alpha: f64) -> (f64, f64) {
    // cos(fl(π/2)) is fl(π/2)'s distance from π/2, correctly rounded
    const COS_HALF_PI: f64 = 6.123_233_995_736_766e-17;
    if alpha == 0.0 {
        (alpha, 1.0)
    } else if alpha == std::f64::consts::FRAC_PI_2 {
        (1.0, COS_HALF_PI)
    } else if alpha == -std::f64::consts::FRAC_PI_2 {
        (-1.0, COS_HALF_PI)
    } else {
        alpha.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn common_twists_give_the_library_bits() {
        use std::f64::consts::FRAC_PI_2;
        for a in [0.0, -0.0, FRAC_PI_2, -FRAC_PI_2, 0.7] {
            let (s, c) = twist_sin_cos(a);
            let (s0, c0) = a.sin_cos();
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (s0.to_bits(), c0.to_bits()),
                "alpha = {a}"
            );
        }
    }

    #[test]
    fn transform_equals_product_of_elementary_motions() {
        let p = DhParam {
            a: 0.3,
            alpha: 0.7,
            d: -0.2,
            theta_offset: 0.1,
        };
        let q = 0.45;
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q + 0.1);
        let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.7);
        let expect = nalgebra::Isometry3::from_parts(Translation3::identity(), rz)
            * nalgebra::Isometry3::translation(0.0, 0.0, -0.2)
            * nalgebra::Isometry3::translation(0.3, 0.0, 0.0)
            * nalgebra::Isometry3::from_parts(Translation3::identity(), rx);
        let got = p.transform(q);
        assert_relative_eq!(
            got.to_homogeneous(),
            expect.to_homogeneous(),
            epsilon = 1e-14
        );
    }
}
