//! Linear solvers for the assembled stiffness: sparse direct Cholesky (faer, AMD fill-reducing ordering,
//! symbolic and numeric phases separate) and the preconditioned conjugate gradient (parallel SpMV; Jacobi here,
//! smoothed-aggregation multigrid in [`crate::amg`]),
//! plus the rigid-body-mode check that names free modes of an under-constrained model.
use crate::assembly::DofMap;
use crate::error::{FeaError, Result};
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::LltError;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};
use nalgebra::{DMatrix, SymmetricEigen, Vector3};
use rayon::prelude::*;
use sprs::CsMatI;

/// Choice of solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverKind {
    /// The cheaper of the two by an estimate of time and memory (see `analysis::choose_solver`).
    #[default]
    Auto,
    Direct,
    /// CG preconditioned by smoothed-aggregation algebraic multigrid ([`crate::amg`]).
    Cg,
    /// CG with the diagonal (Jacobi) preconditioner only.
    JacobiCg,
}

/// Symbolic Cholesky of a pattern (reusable across refills).
pub struct DirectSolver {
    symbolic: faer::sparse::linalg::solvers::SymbolicLlt<u32>,
}

fn sym_ref(k: &CsMatI<f64, u32>) -> SymbolicSparseColMatRef<'_, u32> {
    let n = k.rows();
    // CSR of a symmetric matrix is its CSC.
    SymbolicSparseColMatRef::new_checked(n, n, k.indptr().into_raw_storage(), None, k.indices())
}

impl DirectSolver {
    /// Symbolic phase: AMD ordering and elimination tree of the pattern of `k`.
    pub fn symbolic(k: &CsMatI<f64, u32>) -> Result<Self> {
        let symbolic = faer::sparse::linalg::solvers::SymbolicLlt::try_new(sym_ref(k), Side::Lower)
            .map_err(|e| FeaError::Factor(format!("{e:?}")))?;
        Ok(DirectSolver { symbolic })
    }

    /// Numeric phase: the factor of `k` (pattern as in [`DirectSolver::symbolic`]); `dofs` names the node of
    /// a non-positive pivot.
    pub fn factor(
        &self,
        k: &CsMatI<f64, u32>,
        dofs: Option<&DofMap>,
    ) -> Result<faer::sparse::linalg::solvers::Llt<u32, f64>> {
        let n = k.rows();
        let mat = SparseColMatRef::new(sym_ref(k), k.data());
        faer::sparse::linalg::solvers::Llt::try_new_with_symbolic(
            self.symbolic.clone(),
            mat,
            Side::Lower,
        )
        .map_err(|e| match e {
            LltError::Numeric(
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index },
            ) => {
                let (node, dof) = match dofs {
                    Some(d) if index < n => d.describe(index),
                    _ => (usize::MAX, "?"),
                };
                FeaError::Singular {
                    equation: index,
                    n_eq: n,
                    node,
                    dof,
                }
            }
            LltError::Generic(g) => FeaError::Factor(format!("{g:?}")),
        })
    }

    /// Numeric phase and solve for one or more right-hand sides (columns of `rhs`, in place).
    pub fn solve(&self, k: &CsMatI<f64, u32>, dofs: &DofMap, rhs: &mut [Vec<f64>]) -> Result<()> {
        let n = k.rows();
        let llt = self.factor(k, Some(dofs))?;
        for col in rhs.iter_mut() {
            assert_eq!(col.len(), n, "rhs length: expected {n}, got {}", col.len());
            let m = MatMut::from_column_major_slice_mut(col.as_mut_slice(), n, 1);
            llt.solve_in_place_with_conj(Conj::No, m);
        }
        Ok(())
    }
}

/// y = K x, parallel over rows.
pub fn spmv(k: &CsMatI<f64, u32>, x: &[f64], y: &mut [f64]) {
    let ip = k.indptr();
    let ip = ip.raw_storage();
    let (ind, val) = (k.indices(), k.data());
    y.par_iter_mut()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(i, yi)| {
            let (s, e) = (ip[i] as usize, ip[i + 1] as usize);
            let mut acc = 0.0;
            for p in s..e {
                acc += val[p] * x[ind[p] as usize];
            }
            *yi = acc;
        });
}

/// Dot product, on both cores for long vectors.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.par_iter()
        .zip(b)
        .with_min_len(4096)
        .map(|(x, y)| x * y)
        .sum()
}

/// Inverse of the diagonal of `k`; 1 where the diagonal entry is missing or not positive.
pub(crate) fn inverse_diagonal(k: &CsMatI<f64, u32>) -> Vec<f64> {
    let mut diag = vec![1.0; k.rows()];
    for (i, row) in k.outer_iterator().enumerate() {
        if let Some(d) = row.get(i) {
            if *d > 0.0 {
                diag[i] = 1.0 / d;
            }
        }
    }
    diag
}

/// Preconditioned conjugate gradient from x = 0, shared by [`pcg`] and [`crate::amg`]: `op(x, y)` sets
/// y = K x, `precondition(r, z)` sets z = M⁻¹ r; `progress` gets (iteration, relative residual) every
/// `progress_every` steps. Returns the solution and the number of iterations.
pub(crate) fn pcg_core(
    op: impl Fn(&[f64], &mut [f64]),
    b: &[f64],
    tol: f64,
    max_iter: usize,
    progress_every: usize,
    progress: &mut dyn FnMut(usize, f64),
    mut precondition: impl FnMut(&[f64], &mut [f64]),
) -> Result<(Vec<f64>, usize)> {
    let n = b.len();
    let bn = dot(b, b).sqrt();
    let mut x = vec![0.0; n];
    if bn == 0.0 {
        return Ok((x, 0));
    }
    let mut r = b.to_vec();
    let mut z = vec![0.0; n];
    precondition(&r, &mut z);
    let mut p = z.clone();
    let mut q = vec![0.0; n];
    let mut rz = dot(&r, &z);
    let mut res = 1.0;
    for it in 0..max_iter {
        op(&p, &mut q);
        let pq = dot(&p, &q);
        if !(pq > 0.0) {
            return Err(FeaError::NoConvergence {
                iterations: it,
                residual: res,
                tolerance: tol,
            });
        }
        let alpha = rz / pq;
        x.par_iter_mut()
            .zip(&p)
            .for_each(|(xi, pi)| *xi += alpha * pi);
        r.par_iter_mut()
            .zip(&q)
            .for_each(|(ri, qi)| *ri -= alpha * qi);
        res = dot(&r, &r).sqrt() / bn;
        if it.is_multiple_of(progress_every) {
            progress(it, res);
        }
        if res < tol {
            return Ok((x, it + 1));
        }
        precondition(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        p.par_iter_mut()
            .zip(&z)
            .for_each(|(pi, zi)| *pi = zi + beta * *pi);
    }
    Err(FeaError::NoConvergence {
        iterations: max_iter,
        residual: res,
        tolerance: tol,
    })
}

/// Jacobi-preconditioned conjugate gradient. `progress` gets (iteration, relative residual) every 100 steps.
pub fn pcg(
    k: &CsMatI<f64, u32>,
    b: &[f64],
    tol: f64,
    max_iter: usize,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Vec<f64>> {
    let diag = inverse_diagonal(k);
    let jacobi = |r: &[f64], z: &mut [f64]| {
        z.par_iter_mut()
            .zip(r)
            .zip(&diag)
            .for_each(|((zi, ri), di)| *zi = ri * di);
    };
    pcg_core(
        |x, y| spmv(k, x, y),
        b,
        tol,
        max_iter,
        100,
        progress,
        jacobi,
    )
    .map(|(x, _)| x)
}

/// Component `d` (0..3) of the displacement θ × x of a point at `x` under a unit rotation θ about global
/// x, y and z: the translational rows of the three rigid rotation modes.
fn rotation_components(x: &Vector3<f64>, d: usize) -> [f64; 3] {
    [Vector3::x(), Vector3::y(), Vector3::z()].map(|axis| axis.cross(x)[d])
}

const MODE_NAMES: [&str; 6] = [
    "translation x",
    "translation y",
    "translation z",
    "rotation x",
    "rotation y",
    "rotation z",
];

/// Checks that no rigid-body motion of the whole model is left free by the supports. The six rigid modes
/// (about the centroid of the active nodes) are restricted to the equations; a combination with
/// energy $r^T K r$ below $10^{-9}$ of the mean stiffness times $r^T r$ is a free mode.
pub fn check_rigid_modes(
    k: &CsMatI<f64, u32>,
    dofs: &DofMap,
    nodes: &[Vector3<f64>],
) -> Result<()> {
    let n = dofs.n_eq();
    let act: Vec<usize> = (0..nodes.len()).filter(|&i| dofs.active[i] > 0).collect();
    let c = act.iter().map(|&i| nodes[i]).sum::<Vector3<f64>>() / act.len().max(1) as f64;
    let mut size = 0.0f64;
    for &i in &act {
        size = size.max((nodes[i] - c).norm());
    }
    let size = size.max(1e-12);
    let mut r = vec![vec![0.0; n]; 6];
    for (e, &(node, d)) in dofs.eq_owner.iter().enumerate() {
        let x = (nodes[node] - c) / size;
        if d < 3 {
            r[d][e] = 1.0;
            for (j, v) in rotation_components(&x, d).into_iter().enumerate() {
                r[3 + j][e] = v;
            }
        } else {
            // Rotation DOF: scaled so that rotation modes are dimensionless like translations.
            r[d][e] = 1.0 / size;
        }
    }
    let kr: Vec<Vec<f64>> = r
        .iter()
        .map(|v| {
            let mut y = vec![0.0; n];
            spmv(k, v, &mut y);
            y
        })
        .collect();
    let mut m = DMatrix::<f64>::zeros(6, 6);
    let mut g = DMatrix::<f64>::zeros(6, 6);
    for a in 0..6 {
        for b in 0..6 {
            m[(a, b)] = dot(&r[a], &kr[b]);
            g[(a, b)] = dot(&r[a], &r[b]);
        }
    }
    let kscale = {
        let mut s = 0.0;
        let mut cnt = 0usize;
        for (i, row) in k.outer_iterator().enumerate() {
            if dofs.eq_owner[i].1 < 3 {
                s += row.get(i).copied().unwrap_or(0.0);
                cnt += 1;
            }
        }
        s / cnt.max(1) as f64
    };
    let ge = SymmetricEigen::new(g);
    let gmax = ge.eigenvalues.max();
    let keep: Vec<usize> = (0..6)
        .filter(|&i| ge.eigenvalues[i] > 1e-12 * gmax)
        .collect();
    if keep.is_empty() {
        return Ok(());
    }
    let mut q = DMatrix::<f64>::zeros(6, keep.len());
    for (j, &i) in keep.iter().enumerate() {
        q.set_column(j, &(ge.eigenvectors.column(i) / ge.eigenvalues[i].sqrt()));
    }
    let mr = q.transpose() * m * &q;
    let me = SymmetricEigen::new(mr);
    // Null space of the reduced energy, in the original six-mode coordinates.
    let null: Vec<nalgebra::DVector<f64>> = (0..me.eigenvalues.len())
        .filter(|&i| me.eigenvalues[i] < 1e-9 * kscale)
        .map(|i| &q * me.eigenvectors.column(i))
        .collect();
    // Canonical basis (reduced row echelon form), so that e.g. {ty, tz, rx} prints as those three.
    let mut rows = DMatrix::<f64>::zeros(null.len(), 6);
    for (i, v) in null.iter().enumerate() {
        rows.set_row(i, &v.transpose());
    }
    let mut lead = 0;
    for r in 0..rows.nrows() {
        while lead < 6 {
            let piv = (r..rows.nrows())
                .max_by(|&a, &b| {
                    rows[(a, lead)]
                        .abs()
                        .partial_cmp(&rows[(b, lead)].abs())
                        .unwrap()
                })
                .unwrap();
            if rows[(piv, lead)].abs() > 1e-6 * rows.amax() {
                rows.swap_rows(r, piv);
                break;
            }
            lead += 1;
        }
        if lead == 6 {
            break;
        }
        let p = rows[(r, lead)];
        for c in 0..6 {
            rows[(r, c)] /= p;
        }
        for o in 0..rows.nrows() {
            if o != r {
                let f = rows[(o, lead)];
                for c in 0..6 {
                    rows[(o, c)] -= f * rows[(r, c)];
                }
            }
        }
        lead += 1;
    }
    let mut free = Vec::new();
    for r in 0..rows.nrows() {
        let parts: Vec<String> = (0..6)
            .filter(|&j| rows[(r, j)].abs() > 0.05)
            .map(|j| {
                if (rows[(r, j)] - 1.0).abs() < 1e-6 {
                    MODE_NAMES[j].to_string()
                } else {
                    format!("{:.2}·{}", rows[(r, j)], MODE_NAMES[j])
                }
            })
            .collect();
        free.push(parts.join(" + "));
    }
    if free.is_empty() {
        Ok(())
    } else {
        Err(FeaError::Unconstrained {
            modes: format!(
                "{} ({} of 6 rigid-body modes free; add supports)",
                free.join("; "),
                free.len()
            ),
        })
    }
}

/// Estimated cost of the sparse Cholesky of `k`: (floating-point operations, non-zeros of the factor),
/// from the symbolic analysis of the nodal block graph (the equations of a node as one vertex, a ninth of the
/// scalar pattern), scaled by the mean block size b (flops by b³, factor entries by b²).
pub fn direct_cost_estimate(k: &CsMatI<f64, u32>, dofs: &DofMap) -> Result<(f64, f64)> {
    let n = k.rows();
    if n == 0 {
        return Ok((0.0, 0.0));
    }
    let mut eq_block = vec![0u32; n];
    let mut nb = 0u32;
    for e in 0..n {
        if e > 0 && dofs.eq_owner[e].0 != dofs.eq_owner[e - 1].0 {
            nb += 1;
        }
        eq_block[e] = nb;
    }
    let nb = nb as usize + 1;
    let mut first = vec![0usize; nb + 1];
    for e in (0..n).rev() {
        first[eq_block[e] as usize] = e;
    }
    first[nb] = n;
    let rows: Vec<Vec<u32>> = (0..nb)
        .into_par_iter()
        .with_min_len(512)
        .map(|b| {
            let mut c: Vec<u32> = (first[b]..first[b + 1])
                .flat_map(|e| k.outer_view(e).unwrap().indices().to_vec())
                .map(|j| eq_block[j as usize])
                .collect();
            c.sort_unstable();
            c.dedup();
            c
        })
        .collect();
    let mut ptr = vec![0u32];
    let mut ind = Vec::new();
    for r in &rows {
        ind.extend_from_slice(r);
        ptr.push(ind.len() as u32);
    }
    drop(rows);
    let pat = SymbolicSparseColMatRef::new_checked(nb, nb, &ptr, None, &ind);
    let sym = faer::sparse::linalg::cholesky::factorize_symbolic_cholesky(
        pat,
        Side::Lower,
        Default::default(),
        Default::default(),
    )
    .map_err(|e| FeaError::Factor(format!("{e:?}")))?;
    let bs = n as f64 / nb as f64;
    let nnz_l = sym.len_val() as f64;
    let flops = match sym.raw() {
        faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(s) => {
            let (b, e) = (s.supernode_begin(), s.supernode_end());
            (0..s.n_supernodes())
                .map(|i| {
                    let c = (e[i] - b[i]) as f64;
                    let r = s.supernode(i).pattern().len() as f64;
                    c * c * c / 3.0 + c * c * r + c * r * r
                })
                .sum::<f64>()
        }
        faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Simplicial(_) => {
            nnz_l * nnz_l / nb as f64
        }
    };
    Ok((flops * bs * bs * bs, nnz_l * bs * bs))
}
