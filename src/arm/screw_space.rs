//! Dynamics in ball-screw space (Lim (2007) sec. 3.4.5, eq. (3.28), done consistently).
//!
//! Generalised coordinates `s = (q1, d2, d3, d4, q5)`: the yaw and roll stay revolute, the three pitch joints
//! are replaced by their screw strokes. With `J_k = ∂d_k/∂q_k`, `K_k = ∂²d_k/∂q_k²`:
//!
//! ```text
//! q̇ = G ḋ,  G = diag(1, 1/J2, 1/J3, 1/J4, 1),  Ġ_kk = −K_k q̇_k / J_k²,  q̈ = G s̈ + Ġ ṡ
//! H(s) s̈ + Q(s, ṡ) ṡ + h(s) = F,   H = GᵀDG,  Q = Gᵀ(D Ġ + C G),  h = GᵀΦ,  F = Gᵀτ
//! ```
//!
//! `F_k = τ_k / J_k` is the axial screw force of the power-balance mapping (`τ q̇ = F ḋ`). The printed
//! `H_ij = D_ij R_3i`, `Q_ij = C + H R_1j ḋ_j` (A-25) is not implementable and is not used.

use super::error::ArmResult;
use super::lagrange::lagrange_terms;
use super::model::{ArmModel, LinkInertia, Matrix5, Vector5, N, SCREW_DOFS};

/// The screw-space terms at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct ScrewSpaceTerms {
    /// `H(s)` (kg for stroke rows/columns, kg·m² for the revolute ones, mixed kg·m between).
    pub h: Matrix5,
    /// `Q(s, ṡ)`.
    pub q: Matrix5,
    /// `h(s) = GᵀΦ` (N for strokes, N·m for the revolute joints).
    pub hf: Vector5,
    /// Diagonal of `G` (`q̇ = G ṡ`).
    pub g: Vector5,
    /// Diagonal of `Ġ`.
    pub g_dot: Vector5,
}

/// Screw coordinates `s` of joint angles `q` (checked: ranges and screw travel).
pub fn screw_coords(model: &ArmModel, q: &Vector5) -> ArmResult<Vector5> {
    model.check_q(q)?;
    let st = model.strokes(q)?;
    let mut s = *q;
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        s[i] = st[k].d;
    }
    Ok(s)
}

/// Joint angles of screw coordinates `s` (inverse slider-crank, checked).
pub fn joint_coords(model: &ArmModel, s: &Vector5) -> ArmResult<Vector5> {
    let mut q = *s;
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        q[i] = model.screws[k].joint.q_of_stroke(s[i])?;
    }
    model.check_q(&q)?;
    Ok(q)
}

/// `G` and `Ġ` (diagonals) at joint state `(q, q̇)`.
pub fn transmission(model: &ArmModel, q: &Vector5, qd: &Vector5) -> ArmResult<(Vector5, Vector5)> {
    let st = model.strokes(q)?;
    let mut g = Vector5::repeat(1.0);
    let mut gd = Vector5::zeros();
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        g[i] = 1.0 / st[k].dd_dq;
        gd[i] = -st[k].d2d_dq2 * qd[i] / (st[k].dd_dq * st[k].dd_dq);
    }
    Ok((g, gd))
}

/// Screw-space terms at joint state `(q, q̇)` with the given links.
pub fn screw_space_terms(
    model: &ArmModel,
    links: &[LinkInertia; N],
    q: &Vector5,
    qd: &Vector5,
) -> ArmResult<ScrewSpaceTerms> {
    let (g, g_dot) = transmission(model, q, qd)?;
    let el = lagrange_terms(model, links, q, qd);
    let gm = Matrix5::from_diagonal(&g);
    let gdm = Matrix5::from_diagonal(&g_dot);
    Ok(ScrewSpaceTerms {
        h: gm * el.d * gm,
        q: gm * (el.d * gdm + el.c * gm),
        hf: gm * el.phi,
        g,
        g_dot,
    })
}

/// Screw-space forward dynamics: `s̈ = H⁻¹ (F − Q ṡ − h)` at `(s, ṡ)`.
pub fn screw_forward_dynamics(
    model: &ArmModel,
    links: &[LinkInertia; N],
    s: &Vector5,
    sd: &Vector5,
    f: &Vector5,
) -> ArmResult<Vector5> {
    let q = joint_coords(model, s)?;
    let st = model.strokes(&q)?;
    let mut qd = *sd;
    for (k, &i) in SCREW_DOFS.iter().enumerate() {
        qd[i] = sd[i] / st[k].dd_dq;
    }
    let t = screw_space_terms(model, links, &q, &qd)?;
    let chol = nalgebra::Cholesky::new(t.h).expect("H = GᵀDG is positive definite");
    Ok(chol.solve(&(f - t.q * sd - t.hf)))
}
