//! Linear solvers for the assembled stiffness: sparse direct Cholesky (faer, AMD fill-reducing ordering,
//! symbolic and numeric phases separate) and a Jacobi-preconditioned conjugate gradient (parallel SpMV),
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
    /// Direct up to 50,000 equations, two-level CG above.
    #[default]
    Auto,
    Direct,
    /// CG with the two-level (rigid-body-mode aggregation) preconditioner.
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

    /// Numeric phase and solve for one or more right-hand sides (columns of `rhs`, in place).
    pub fn solve(&self, k: &CsMatI<f64, u32>, dofs: &DofMap, rhs: &mut [Vec<f64>]) -> Result<()> {
        let n = k.rows();
        let mat = SparseColMatRef::new(sym_ref(k), k.data());
        let llt = faer::sparse::linalg::solvers::Llt::try_new_with_symbolic(
            self.symbolic.clone(),
            mat,
            Side::Lower,
        )
        .map_err(|e| match e {
            LltError::Numeric(
                faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index },
            ) => {
                let (node, dof) = if index < n {
                    dofs.describe(index)
                } else {
                    (usize::MAX, "?")
                };
                FeaError::Singular {
                    equation: index,
                    n_eq: n,
                    node,
                    dof,
                }
            }
            LltError::Generic(g) => FeaError::Factor(format!("{g:?}")),
        })?;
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

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.par_iter()
        .zip(b)
        .with_min_len(4096)
        .map(|(x, y)| x * y)
        .sum()
}

/// Inverse of the diagonal of `k`; 1 where the diagonal entry is missing or not positive.
fn inverse_diagonal(k: &CsMatI<f64, u32>) -> Vec<f64> {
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

/// Preconditioned conjugate gradient from x = 0, shared by [`pcg`] and [`pcg_two_level`]:
/// `precondition(r, z)` sets z = M⁻¹ r; `progress` gets (iteration, relative residual) every
/// `progress_every` steps. Returns the solution and the number of iterations.
fn pcg_core(
    k: &CsMatI<f64, u32>,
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
        spmv(k, &p, &mut q);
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
    pcg_core(k, b, tol, max_iter, 100, progress, jacobi).map(|(x, _)| x)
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

/// Two-level preconditioner for CG: damped-Jacobi smoothing and a coarse correction on the rigid-body modes
/// of geometric node aggregates (unsmoothed aggregation with six modes per aggregate, the coarse space of
/// smoothed-aggregation AMG without the prolongator smoothing), coarse matrix $P^T K P$ factored by Cholesky.
/// Symmetric V(ν,ν) cycle, so CG stays valid.
pub struct TwoLevel {
    diag_inv: Vec<f64>,
    omega: f64,
    sweeps: usize,
    p: CsMatI<f64, u32>,
    pt: CsMatI<f64, u32>,
    ac: CsMatI<f64, u32>,
    coarse: DirectSolver,
    coarse_dofs: DofMap,
}

impl TwoLevel {
    /// Builds the preconditioner; `nodes_per_aggregate` sets the coarsening (about 100 is good for hex20).
    pub fn new(
        k: &CsMatI<f64, u32>,
        dofs: &DofMap,
        nodes: &[Vector3<f64>],
        nodes_per_aggregate: usize,
    ) -> Result<Self> {
        let n = k.rows();
        let diag_inv = inverse_diagonal(k);
        // Geometric aggregates: cubic cells of the bounding box with about `nodes_per_aggregate` nodes each.
        let act: Vec<usize> = {
            let mut v: Vec<usize> = dofs.eq_owner.iter().map(|e| e.0).collect();
            v.dedup();
            v.sort_unstable();
            v.dedup();
            v
        };
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for &i in &act {
            lo = lo.inf(&nodes[i]);
            hi = hi.sup(&nodes[i]);
        }
        let ext = (hi - lo).map(|v| v.max(1e-12));
        let n_agg = (act.len() / nodes_per_aggregate.max(1)).max(1) as f64;
        let mut cell = (ext.x * ext.y * ext.z / n_agg).cbrt();
        // Thin directions: never more cells than the extent allows.
        cell = cell.max(1e-12);
        let dims = ext.map(|e| ((e / cell).ceil() as usize).max(1));
        let cell_of = |p: &Vector3<f64>| -> usize {
            let c = (p - lo).component_div(&ext);
            let ix = ((c.x * dims.x as f64) as usize).min(dims.x - 1);
            let iy = ((c.y * dims.y as f64) as usize).min(dims.y - 1);
            let iz = ((c.z * dims.z as f64) as usize).min(dims.z - 1);
            (ix * dims.y + iy) * dims.z + iz
        };
        let mut agg_nodes: std::collections::HashMap<usize, Vec<usize>> =
            std::collections::HashMap::new();
        for &i in &act {
            agg_nodes.entry(cell_of(&nodes[i])).or_default().push(i);
        }
        let mut node_col: Vec<(usize, bool)> = vec![(usize::MAX, false); nodes.len()];
        let mut centres: Vec<Vector3<f64>> = Vec::new();
        let mut keys: Vec<usize> = agg_nodes.keys().copied().collect();
        keys.sort_unstable();
        for key in keys {
            let ns = &agg_nodes[&key];
            let a = centres.len();
            centres.push(ns.iter().map(|&i| nodes[i]).sum::<Vector3<f64>>() / ns.len() as f64);
            for &i in ns {
                node_col[i] = (a, ns.len() >= 4);
            }
        }
        let scale = cell;
        let mut tri = sprs::TriMatI::<f64, u32>::new((n, 6 * centres.len()));
        for (e, &(node, d)) in dofs.eq_owner.iter().enumerate() {
            let (a, rot) = node_col[node];
            if d < 3 {
                tri.add_triplet(e, 6 * a + d, 1.0);
                if rot {
                    let x = (nodes[node] - centres[a]) / scale;
                    for (j, v) in rotation_components(&x, d).into_iter().enumerate() {
                        if v != 0.0 {
                            tri.add_triplet(e, 6 * a + 3 + j, v);
                        }
                    }
                }
            } else if rot {
                tri.add_triplet(e, 6 * a + d, 1.0 / scale);
            }
        }
        let p_full: CsMatI<f64, u32> = tri.to_csc();
        // Drop empty columns (modes an aggregate cannot carry).
        let keep: Vec<usize> = (0..p_full.cols())
            .filter(|&c| p_full.outer_view(c).map(|v| v.nnz() > 0).unwrap_or(false))
            .collect();
        let mut tri2 = sprs::TriMatI::<f64, u32>::new((n, keep.len()));
        for (newc, &c) in keep.iter().enumerate() {
            if let Some(col) = p_full.outer_view(c) {
                for (r, v) in col.iter() {
                    tri2.add_triplet(r, newc, *v);
                }
            }
        }
        let p: CsMatI<f64, u32> = tri2.to_csr();
        let pt: CsMatI<f64, u32> = p.transpose_view().to_csr();
        let kp: CsMatI<f64, u32> = (k * &p).to_csr();
        let ac: CsMatI<f64, u32> = (&pt * &kp).to_csr();
        let nc = ac.rows();
        // Pseudo DOF map for error messages of the coarse factorisation.
        let coarse_dofs = DofMap {
            node: Vec::new(),
            eq_owner: (0..nc).map(|i| (i / 6, i % 6)).collect(),
            active: Vec::new(),
        };
        let coarse = DirectSolver::symbolic(&ac)?;
        // Damping from a power-iteration estimate of λmax(D⁻¹K).
        let mut v: Vec<f64> = (0..n)
            .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
            .collect();
        let mut w = vec![0.0; n];
        let mut lam = 1.0;
        for _ in 0..20 {
            spmv(k, &v, &mut w);
            for i in 0..n {
                w[i] *= diag_inv[i];
            }
            let nw = dot(&w, &w).sqrt();
            let nv = dot(&v, &v).sqrt();
            lam = nw / nv;
            for i in 0..n {
                v[i] = w[i] / nw;
            }
        }
        let omega = 1.0 / (1.1 * lam);
        Ok(TwoLevel {
            diag_inv,
            omega,
            sweeps: 1,
            p,
            pt,
            ac,
            coarse,
            coarse_dofs,
        })
    }

    /// Coarse size.
    pub fn coarse_size(&self) -> usize {
        self.ac.rows()
    }

    /// `sweeps` damped-Jacobi sweeps z ← z + ω D⁻¹ (r − K z); `tmp` is scratch of the same length.
    fn smooth(&self, k: &CsMatI<f64, u32>, r: &[f64], z: &mut [f64], tmp: &mut [f64]) {
        for _ in 0..self.sweeps {
            spmv(k, z, tmp);
            z.par_iter_mut()
                .zip(&*tmp)
                .zip(r)
                .zip(&self.diag_inv)
                .for_each(|(((zi, ti), ri), di)| *zi += self.omega * di * (ri - ti));
        }
    }

    fn factor(&self) -> Result<faer::sparse::linalg::solvers::Llt<u32, f64>> {
        let mat = SparseColMatRef::new(sym_ref(&self.ac), self.ac.data());
        faer::sparse::linalg::solvers::Llt::try_new_with_symbolic(
            self.coarse.symbolic.clone(),
            mat,
            Side::Lower,
        )
        .map_err(|e| {
            FeaError::Factor(format!(
                "coarse level of the two-level preconditioner: {e:?}"
            ))
        })
    }
}

/// CG preconditioned by [`TwoLevel`]. Falls back to an error if the coarse matrix cannot be factored.
pub fn pcg_two_level(
    k: &CsMatI<f64, u32>,
    b: &[f64],
    pre: &TwoLevel,
    tol: f64,
    max_iter: usize,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<(Vec<f64>, usize)> {
    let _ = &pre.coarse_dofs;
    let n = b.len();
    let llt = pre.factor()?;
    let nc = pre.ac.rows();
    let mut tmp = vec![0.0; n];
    let mut rc = vec![0.0; nc];
    let apply = |r: &[f64], z: &mut [f64]| {
        // Pre-smoothing from z = 0.
        z.iter_mut().for_each(|v| *v = 0.0);
        pre.smooth(k, r, z, &mut tmp);
        // Coarse correction.
        spmv(k, z, &mut tmp);
        let res: Vec<f64> = r.iter().zip(&tmp).map(|(a, b)| a - b).collect();
        spmv(&pre.pt, &res, &mut rc);
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rc.as_mut_slice(), nc, 1),
        );
        spmv(&pre.p, &rc, &mut tmp);
        z.par_iter_mut().zip(&tmp).for_each(|(zi, ti)| *zi += ti);
        // Post-smoothing.
        pre.smooth(k, r, z, &mut tmp);
    };
    pcg_core(k, b, tol, max_iter, 10, progress, apply)
}
