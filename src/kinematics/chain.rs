use super::{DhParam, Pose};
use nalgebra::{Point3, SMatrix, SVector, Vector3};

/// A serial chain of `N` revolute DH joints on a base pose. Immutable; evaluation allocates nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain<const N: usize> {
    /// Pose of frame 0 in the world frame.
    pub base: Pose,
    /// Joint 1..N.
    pub joints: [DhParam; N],
}

impl<const N: usize> Chain<N> {
    /// Chain with frame 0 at the world origin.
    pub fn new(joints: [DhParam; N]) -> Self {
        Self {
            base: Pose::identity(),
            joints,
        }
    }

    /// World poses of frames 1..N (index `i-1` holds frame `i`).
    pub fn forward(&self, q: &SVector<f64, N>) -> [Pose; N] {
        self.forward_from(&self.base, q)
    }

    /// World poses of frames 1..N when frame 0 is at `base` instead of [`Chain::base`] (a moving base).
    pub fn forward_from(&self, base: &Pose, q: &SVector<f64, N>) -> [Pose; N] {
        let mut frames = [Pose::identity(); N];
        let mut t = *base;
        for i in 0..N {
            t *= self.joints[i].transform(q[i]);
            frames[i] = t;
        }
        frames
    }

    /// World pose of frame `i` (0 = base) from the output of [`Chain::forward`].
    #[inline]
    pub fn frame(&self, frames: &[Pose; N], i: usize) -> Pose {
        if i == 0 {
            self.base
        } else {
            frames[i - 1]
        }
    }

    /// Axis $z_{i-1}$ and a point $o_{i-1}$ on it of joint `i` (1-based), world frame.
    #[inline]
    pub fn joint_axis(&self, frames: &[Pose; N], i: usize) -> (Vector3<f64>, Point3<f64>) {
        let f = self.frame(frames, i - 1);
        (
            f.rotation * Vector3::z(),
            Point3::from(f.translation.vector),
        )
    }

    /// Geometric Jacobian (rows 0..3 linear velocity, 3..6 angular velocity, world frame) of `point`
    /// (world coordinates) rigidly attached to frame `link` (0 = base, N = last link).
    pub fn jacobian(
        &self,
        frames: &[Pose; N],
        link: usize,
        point: &Point3<f64>,
    ) -> SMatrix<f64, 6, N> {
        self.jacobian_from(&self.base, frames, link, point)
    }

    /// [`Chain::jacobian`] for frames computed by [`Chain::forward_from`] on base pose `base`.
    pub fn jacobian_from(
        &self,
        base: &Pose,
        frames: &[Pose; N],
        link: usize,
        point: &Point3<f64>,
    ) -> SMatrix<f64, 6, N> {
        assert!(link <= N, "link index {link} out of range 0..={N}");
        let mut j = SMatrix::<f64, 6, N>::zeros();
        for i in 1..=link {
            let f = if i == 1 { *base } else { frames[i - 2] };
            let (z, o) = (
                f.rotation * Vector3::z(),
                Point3::from(f.translation.vector),
            );
            let v = z.cross(&(point - o));
            j.fixed_view_mut::<3, 1>(0, i - 1).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i - 1).copy_from(&z);
        }
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn chain() -> Chain<4> {
        let mut c = Chain::new([
            DhParam::new(0.1, 1.2, 0.05),
            DhParam::new(0.4, -0.3, 0.0),
            DhParam::new(0.0, std::f64::consts::FRAC_PI_2, 0.2),
            DhParam {
                a: 0.3,
                alpha: 0.4,
                d: 0.1,
                theta_offset: 0.7,
            },
        ]);
        c.base = Pose::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.2, -0.1, 0.4));
        c
    }

    #[test]
    fn jacobian_equals_finite_differences_of_forward_kinematics() {
        let c = chain();
        let q = SVector::<f64, 4>::new(0.3, -0.8, 1.1, 0.2);
        let frames = c.forward(&q);
        let local = Point3::new(0.05, -0.02, 0.11);
        for link in 0..=4 {
            let p = c.frame(&frames, link) * local;
            let jac = c.jacobian(&frames, link, &p);
            let h = 1e-6;
            for k in 0..4 {
                let mut qp = q;
                qp[k] += h;
                let mut qm = q;
                qm[k] -= h;
                let (fp, fm) = (c.forward(&qp), c.forward(&qm));
                let (tp, tm) = (c.frame(&fp, link), c.frame(&fm, link));
                let dv = (tp * local - tm * local) / (2.0 * h);
                assert_relative_eq!(
                    jac.fixed_view::<3, 1>(0, k).into_owned(),
                    dv,
                    epsilon = 1e-8
                );
                // angular: R+ R-^T ≈ I + [w]·2h; read w off the skew part (acos of the trace loses digits)
                let dr = (tp.rotation * tm.rotation.inverse()).into_inner();
                let w = Vector3::new(
                    dr[(2, 1)] - dr[(1, 2)],
                    dr[(0, 2)] - dr[(2, 0)],
                    dr[(1, 0)] - dr[(0, 1)],
                ) / (4.0 * h);
                assert_relative_eq!(jac.fixed_view::<3, 1>(3, k).into_owned(), w, epsilon = 1e-8);
            }
        }
    }
}
