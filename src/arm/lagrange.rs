//! Euler–Lagrange dynamics of the arm through the link Jacobians (Lim (2007) sec. 3.3, eqs. (3.6)–(3.7), done
//! consistently; the printed closed forms of Appendix A are not used):
//!
//! ```text
//! D(q)   = Σ_i m_i J_vci^T J_vci + J_ωi^T R_i I_i R_i^T J_ωi
//! c_ijk  = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k),   C_kj = Σ_i c_ijk q̇_i
//! Φ_k    = ∂V/∂q_k = −Σ_i m_i J_vci[:,k] · g
//! ```
//!
//! `∂D/∂q_k` is analytic, from the derivatives of the geometric Jacobian columns of a revolute chain
//! (column `j` of the point Jacobian is `z_{j−1} × (p − o_{j−1})`):
//! - `k < j`: the whole column turns about `z_{k−1}`: `∂col_j/∂q_k = z_{k−1} × col_j` (linear and angular);
//! - `j ≤ k ≤ i`: only the point moves: `∂col_j/∂q_k = z_{j−1} × (z_{k−1} × (p − o_{k−1}))`, angular part 0;
//! - `k > i`: 0; and `∂(R I Rᵀ)/∂q_k = [z_{k−1}]× R I Rᵀ − R I Rᵀ [z_{k−1}]×` for `k ≤ i`.
//!
//! This is the second, independent route that checks the recursive Newton–Euler of [`crate::dynamics`].

use super::model::{ArmModel, LinkInertia, Matrix5, Vector5, N};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// `D`, `C`, `Φ` (and `∂D/∂q_k`) at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct LagrangeTerms {
    /// Inertia matrix `D(q)` (kg·m²).
    pub d: Matrix5,
    /// Coriolis/centrifugal matrix `C(q, q̇)` from the Christoffel symbols (kg·m²/s).
    pub c: Matrix5,
    /// Gravity vector `Φ(q)` (N·m).
    pub phi: Vector5,
    /// `∂D/∂q_k`, k = 0..5.
    pub dd_dq: [Matrix5; N],
}

impl LagrangeTerms {
    /// `Ḋ = Σ_k ∂D/∂q_k q̇_k`.
    pub fn d_dot(&self, qd: &Vector5) -> Matrix5 {
        let mut m = Matrix5::zeros();
        for k in 0..N {
            m += self.dd_dq[k] * qd[k];
        }
        m
    }

    /// Joint torque `D q̈ + C q̇ + Φ`.
    pub fn torque(&self, qd: &Vector5, qdd: &Vector5) -> Vector5 {
        self.d * qdd + self.c * qd + self.phi
    }
}

#[inline]
fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Euler–Lagrange terms of the arm with the given links (use [`ArmModel::links_with_payload`] for a payload).
pub fn lagrange_terms(
    model: &ArmModel,
    links: &[LinkInertia; N],
    q: &Vector5,
    qd: &Vector5,
) -> LagrangeTerms {
    let frames = model.frames(q);
    let g = model.gravity_vector();
    // Joint axes z_{j-1} and origins o_{j-1}, j = 1..5.
    let mut z = [Vector3::zeros(); N];
    let mut o = [Vector3::zeros(); N];
    for j in 1..=N {
        let (zz, oo) = model.chain.joint_axis(&frames, j);
        z[j - 1] = zz;
        o[j - 1] = oo.coords;
    }
    let mut d = Matrix5::zeros();
    let mut dd = [Matrix5::zeros(); N];
    let mut phi = Vector5::zeros();
    for i in 1..=N {
        let li = &links[i - 1];
        let r = frames[i - 1].rotation.matrix();
        let p = (frames[i - 1] * nalgebra::Point3::from(li.com)).coords;
        let iw = r * li.inertia * r.transpose();
        let mut jv = SMatrix::<f64, 3, N>::zeros();
        let mut jw = SMatrix::<f64, 3, N>::zeros();
        for j in 1..=i {
            jv.set_column(j - 1, &z[j - 1].cross(&(p - o[j - 1])));
            jw.set_column(j - 1, &z[j - 1]);
        }
        d += li.mass * jv.transpose() * jv + jw.transpose() * iw * jw;
        phi -= li.mass * jv.transpose() * g;
        for k in 1..=i {
            let zk = z[k - 1];
            let mut djv = SMatrix::<f64, 3, N>::zeros();
            let mut djw = SMatrix::<f64, 3, N>::zeros();
            let pk = zk.cross(&(p - o[k - 1]));
            for j in 1..=i {
                if k < j {
                    djv.set_column(j - 1, &zk.cross(&jv.column(j - 1).into_owned()));
                    djw.set_column(j - 1, &zk.cross(&z[j - 1]));
                } else {
                    djv.set_column(j - 1, &z[j - 1].cross(&pk));
                }
            }
            let sk = skew(&zk);
            let diw = sk * iw - iw * sk;
            let lin = djv.transpose() * jv;
            let ang = djw.transpose() * iw * jw;
            dd[k - 1] += li.mass * (lin + lin.transpose())
                + ang
                + ang.transpose()
                + jw.transpose() * diw * jw;
        }
    }
    let mut c = Matrix5::zeros();
    for k in 0..N {
        for j in 0..N {
            let mut s = 0.0;
            for i in 0..N {
                s += 0.5 * (dd[i][(k, j)] + dd[j][(k, i)] - dd[k][(i, j)]) * qd[i];
            }
            c[(k, j)] = s;
        }
    }
    LagrangeTerms {
        d,
        c,
        phi,
        dd_dq: dd,
    }
}
