//! Smoothed-aggregation algebraic multigrid for elasticity (Vaněk, Mandel & Brezina, "Algebraic multigrid by
//! smoothed aggregation for second and fourth order elliptic problems", Computing 56, 1996), used as the
//! preconditioner of CG:
//!
//! - near-null space: the six rigid-body modes of the nodes (translations and rotations about the centroid;
//!   a rotation DOF of a beam node carries its rotation mode);
//! - strength of connection on nodal blocks: $s_{IJ} = \lVert K_{IJ}\rVert_F$, strong if
//!   $s_{IJ}^2 \ge \theta^2 s_{II} s_{JJ}$;
//! - aggregation in three passes (root nodes with their whole strong neighbourhood, the rest joined to the
//!   strongest neighbouring aggregate, leftovers grouped among themselves);
//! - tentative prolongator by a thin QR of each aggregate's rows of the near-null space (the $R$ factors are
//!   the coarse near-null space; rank-deficient aggregates keep only their independent modes);
//! - prolongator smoothed by one damped-Jacobi step, $P = (I - \tfrac{4}{3\lambda} D^{-1} A) T$;
//! - Galerkin coarse operators $A_c = P^T A P$ (row-parallel sparse products);
//! - Chebyshev smoothing on $D^{-1}A$ (same polynomial before and after the coarse correction, so the
//!   V-cycle is a symmetric positive definite operator and CG stays valid);
//! - sparse Cholesky (faer) on the coarsest level.
use crate::assembly::DofMap;
use crate::error::{FeaError, Result};
use crate::solver::{dot, inverse_diagonal, spmv, DirectSolver};
use faer::linalg::solvers::SolveCore;
use faer::{Conj, MatMut};
use nalgebra::Vector3;
use rayon::prelude::*;
use sprs::CsMatI;
use std::time::Instant;

type Csr = CsMatI<f64, u32>;

/// Parameters of the hierarchy.
#[derive(Debug, Clone, Copy)]
pub struct AmgParams {
    /// Strength threshold θ on nodal blocks.
    pub theta: f64,
    /// Stop coarsening at or below this many equations (solved directly).
    pub coarse_size: usize,
    /// Maximum number of levels.
    pub max_levels: usize,
    /// Degree of the Chebyshev smoother (sweeps before and after the coarse correction).
    pub degree: usize,
    /// Lower end of the Chebyshev interval as a fraction of the estimated λmax(D⁻¹A).
    pub cheb_ratio: f64,
    /// Safety factor on the power-iteration estimate of λmax(D⁻¹A).
    pub lmax_safety: f64,
    /// Strong neighbours kept per block for the aggregation (the strongest ones, graph symmetrised): the
    /// wide stencils of quadratic elements (a hex20 corner node couples to 80 nodes) would otherwise make
    /// aggregates of 50+ nodes, too coarse a coarse space. 0 keeps all.
    pub max_neighbours: usize,
}

impl Default for AmgParams {
    fn default() -> Self {
        AmgParams {
            theta: 0.08,
            coarse_size: 3000,
            max_levels: 8,
            degree: 2,
            cheb_ratio: 1.0 / 30.0,
            lmax_safety: 1.1,
            max_neighbours: 8,
        }
    }
}

struct Level {
    /// Operator of this level; `None` on level 0 (the caller's matrix).
    a: Option<Csr>,
    dinv: Vec<f64>,
    lmax: f64,
    /// Prolongator from the next level (n_this × n_next) and its transpose.
    p: Csr,
    pt: Csr,
}

/// Size and timing of one level, for `verbose`.
#[derive(Debug, Clone)]
pub struct LevelInfo {
    pub equations: usize,
    pub nonzeros: usize,
    pub blocks: usize,
    /// Seconds spent building this level's coarse operator (or factoring, on the coarsest).
    pub setup_s: f64,
    /// Estimated λmax(D⁻¹A) of this level (with the safety factor; 0 on the coarsest).
    pub lmax: f64,
    /// Seconds spent in this level during the solve (smoothing, transfers; the factor solve on the coarsest).
    pub apply_s: std::cell::Cell<f64>,
}

/// The multigrid hierarchy.
pub struct Amg {
    levels: Vec<Level>,
    coarse_a: Csr,
    coarse: faer::sparse::linalg::solvers::Llt<u32, f64>,
    pub info: Vec<LevelInfo>,
    params: AmgParams,
}

/// Row-parallel Gustavson product C = A B (CSR × CSR).
pub fn spgemm(a: &Csr, b: &Csr) -> Csr {
    assert_eq!(a.cols(), b.rows(), "spgemm: inner dimensions");
    let (n, m) = (a.rows(), b.cols());
    let aip = a.indptr();
    let aip = aip.raw_storage();
    let bip = b.indptr();
    let bip = bip.raw_storage();
    let (aind, aval, bind, bval) = (a.indices(), a.data(), b.indices(), b.data());
    let chunk = (n / (8 * rayon::current_num_threads().max(1))).clamp(64, 1 << 16);
    let parts: Vec<(Vec<u32>, Vec<u32>, Vec<f64>)> = (0..n.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let (r0, r1) = (c * chunk, ((c + 1) * chunk).min(n));
            let mut acc = vec![0.0f64; m];
            let mut mark = vec![u32::MAX; m];
            let mut cols: Vec<u32> = Vec::new();
            let mut cnt = Vec::with_capacity(r1 - r0);
            let (mut ind, mut val) = (Vec::new(), Vec::new());
            for i in r0..r1 {
                cols.clear();
                for p in aip[i] as usize..aip[i + 1] as usize {
                    let (k, av) = (aind[p] as usize, aval[p]);
                    for q in bip[k] as usize..bip[k + 1] as usize {
                        let j = bind[q] as usize;
                        if mark[j] != i as u32 {
                            mark[j] = i as u32;
                            acc[j] = 0.0;
                            cols.push(j as u32);
                        }
                        acc[j] += av * bval[q];
                    }
                }
                cols.sort_unstable();
                for &j in &cols {
                    ind.push(j);
                    val.push(acc[j as usize]);
                }
                cnt.push(cols.len() as u32);
            }
            (cnt, ind, val)
        })
        .collect();
    let nnz: usize = parts.iter().map(|p| p.1.len()).sum();
    let mut indptr = Vec::with_capacity(n + 1);
    indptr.push(0u32);
    let (mut ind, mut val) = (Vec::with_capacity(nnz), Vec::with_capacity(nnz));
    for (cnt, pi, pv) in parts {
        for c in cnt {
            indptr.push(indptr.last().unwrap() + c);
        }
        ind.extend_from_slice(&pi);
        val.extend_from_slice(&pv);
    }
    assert!(
        nnz < u32::MAX as usize,
        "spgemm: {nnz} non-zeros exceed u32"
    );
    CsMatI::new((n, m), indptr, ind, val)
}

fn transpose(a: &Csr) -> Csr {
    a.transpose_view().to_csr()
}

/// Power-iteration estimate of λmax(D⁻¹A) (15 steps; Rayleigh quotient, a lower bound).
fn lambda_max(a: &Csr, dinv: &[f64]) -> f64 {
    let n = a.rows();
    let mut v: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let mut w = vec![0.0; n];
    let mut lam = 1.0;
    for _ in 0..15 {
        spmv(a, &v, &mut w);
        w.par_iter_mut().zip(dinv).for_each(|(x, d)| *x *= d);
        // Rayleigh quotient in the D-inner product: (v, D⁻¹Av)_D / (v, v)_D.
        let num: f64 = v
            .par_iter()
            .zip(&w)
            .zip(dinv)
            .map(|((a, b), d)| a * b / d)
            .sum();
        let den: f64 = v.par_iter().zip(dinv).map(|(a, d)| a * a / d).sum();
        lam = num / den;
        let nw = dot(&w, &w).sqrt();
        if !(nw > 0.0) {
            break;
        }
        v.par_iter_mut().zip(&w).for_each(|(a, b)| *a = b / nw);
    }
    lam
}

/// Strength graph on the nodal blocks of a level (equations `ptr[b]..ptr[b+1]`): CSR (ptr, neighbours,
/// relative strengths), at most `keep` strongest neighbours per block before symmetrisation (0: all).
fn strength_graph(
    a: &Csr,
    ptr: &[usize],
    theta: f64,
    keep: usize,
) -> (Vec<usize>, Vec<u32>, Vec<f32>) {
    let nb = ptr.len() - 1;
    let mut eq_block = vec![0u32; a.rows()];
    for b in 0..nb {
        for e in ptr[b]..ptr[b + 1] {
            eq_block[e] = b as u32;
        }
    }
    // Squared Frobenius norms of the blocks of each block row.
    let rows: Vec<(Vec<u32>, Vec<f64>)> = (0..nb)
        .into_par_iter()
        .with_min_len(256)
        .map_init(
            || (vec![u32::MAX; nb], vec![0.0f64; nb], Vec::<u32>::new()),
            |(mark, acc, cols), b| {
                cols.clear();
                for e in ptr[b]..ptr[b + 1] {
                    let row = a.outer_view(e).unwrap();
                    for (j, v) in row.iter() {
                        let bj = eq_block[j] as usize;
                        if mark[bj] != b as u32 {
                            mark[bj] = b as u32;
                            acc[bj] = 0.0;
                            cols.push(bj as u32);
                        }
                        acc[bj] += v * v;
                    }
                }
                cols.sort_unstable();
                let vals = cols.iter().map(|&j| acc[j as usize]).collect();
                (cols.clone(), vals)
            },
        )
        .collect();
    let diag: Vec<f64> = rows
        .iter()
        .enumerate()
        .map(|(b, (c, v))| {
            c.iter()
                .position(|&j| j as usize == b)
                .map(|p| v[p])
                .unwrap_or(0.0)
        })
        .collect();
    let t2 = theta * theta;
    let strong: Vec<Vec<(u32, f32)>> = rows
        .par_iter()
        .enumerate()
        .map(|(b, (c, v))| {
            let mut out: Vec<(u32, f32)> = Vec::new();
            for (&j, &s) in c.iter().zip(v) {
                let j = j as usize;
                // ‖K_IJ‖² ≥ θ² ‖K_II‖ ‖K_JJ‖ on the squared norms.
                let scale = (diag[b] * diag[j]).sqrt();
                if j != b && s > 0.0 && s >= t2 * scale {
                    out.push((j as u32, (s / scale.max(f64::MIN_POSITIVE)) as f32));
                }
            }
            if keep > 0 && out.len() > keep {
                out.sort_unstable_by(|x, y| y.1.total_cmp(&x.1));
                out.truncate(keep);
            }
            out
        })
        .collect();
    drop(rows);
    // Symmetrise: i–j strong if either keeps the other.
    let mut sym: Vec<Vec<(u32, f32)>> = strong.clone();
    for (b, row) in strong.iter().enumerate() {
        for &(j, s) in row {
            sym[j as usize].push((b as u32, s));
        }
    }
    let mut gptr = vec![0usize];
    let (mut gind, mut gval) = (Vec::new(), Vec::new());
    for mut row in sym {
        row.sort_unstable_by_key(|e| e.0);
        row.dedup_by_key(|e| e.0);
        for (j, s) in row {
            gind.push(j);
            gval.push(s);
        }
        gptr.push(gind.len());
    }
    (gptr, gind, gval)
}

/// Three-pass aggregation of the strength graph; returns the aggregate of each block and their number.
fn aggregate(gptr: &[usize], gind: &[u32], gval: &[f32]) -> (Vec<u32>, usize) {
    const NONE: u32 = u32::MAX;
    let nb = gptr.len() - 1;
    let mut agg = vec![NONE; nb];
    let mut na = 0u32;
    let nbrs = |i: usize| &gind[gptr[i]..gptr[i + 1]];
    // Pass 1: roots whose whole neighbourhood is free.
    for i in 0..nb {
        if agg[i] != NONE || nbrs(i).is_empty() {
            continue;
        }
        if nbrs(i).iter().all(|&j| agg[j as usize] == NONE) {
            agg[i] = na;
            for &j in nbrs(i) {
                agg[j as usize] = na;
            }
            na += 1;
        }
    }
    // Pass 2: join the strongest neighbouring aggregate of pass 1.
    let pass1 = agg.clone();
    for i in 0..nb {
        if agg[i] != NONE {
            continue;
        }
        let mut best = (NONE, -1.0f32);
        for p in gptr[i]..gptr[i + 1] {
            let a = pass1[gind[p] as usize];
            if a != NONE && gval[p] > best.1 {
                best = (a, gval[p]);
            }
        }
        agg[i] = best.0;
    }
    // Pass 3: leftovers (and isolated blocks) grouped with their free neighbours.
    for i in 0..nb {
        if agg[i] != NONE {
            continue;
        }
        agg[i] = na;
        for &j in nbrs(i) {
            if agg[j as usize] == NONE {
                agg[j as usize] = na;
            }
        }
        na += 1;
    }
    (agg, na as usize)
}

/// One aggregate's thin QR: orthonormal columns (values on its equations) and the rows of R.
type AggregateQr = (Vec<Vec<f64>>, Vec<[f64; 6]>);

/// Tentative prolongator of the aggregation and the coarse near-null space (rows: coarse equations, 6 columns),
/// and the coarse block pointer (one block per aggregate).
fn tentative(
    ptr: &[usize],
    agg: &[u32],
    n_agg: usize,
    b: &[[f64; 6]],
) -> (Csr, Vec<[f64; 6]>, Vec<usize>) {
    let n = b.len();
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n_agg];
    for (blk, &a) in agg.iter().enumerate() {
        members[a as usize].extend(ptr[blk]..ptr[blk + 1]);
    }
    // Per aggregate: orthonormal columns (values on its equations) and R (k × 6).
    let qr: Vec<AggregateQr> = members
        .par_iter()
        .map(|eqs| {
            let mut qs: Vec<Vec<f64>> = Vec::new();
            let mut rs: Vec<[f64; 6]> = Vec::new();
            let mut coef = vec![[0.0f64; 6]; 6]; // coef[q][mode]
            for m in 0..6 {
                let mut v: Vec<f64> = eqs.iter().map(|&e| b[e][m]).collect();
                let norm0 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm0 == 0.0 {
                    continue;
                }
                for _ in 0..2 {
                    for (qi, q) in qs.iter().enumerate() {
                        let c: f64 = q.iter().zip(&v).map(|(a, b)| a * b).sum();
                        coef[qi][m] += c;
                        v.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
                    }
                }
                let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if nv > 1e-8 * norm0 {
                    v.iter_mut().for_each(|x| *x /= nv);
                    coef[qs.len()][m] = nv;
                    qs.push(v);
                }
            }
            for qi in 0..qs.len() {
                rs.push(coef[qi]);
            }
            (qs, rs)
        })
        .collect();
    let mut cptr = vec![0usize];
    let mut bc = Vec::new();
    let mut col0 = Vec::with_capacity(n_agg);
    for (_, rs) in &qr {
        col0.push(bc.len());
        bc.extend_from_slice(rs);
        cptr.push(bc.len());
    }
    let mut tri = sprs::TriMatI::<f64, u32>::with_capacity((n, bc.len()), n * 6);
    for (a, eqs) in members.iter().enumerate() {
        for (k, q) in qr[a].0.iter().enumerate() {
            for (&e, &v) in eqs.iter().zip(q) {
                if v != 0.0 {
                    tri.add_triplet(e, col0[a] + k, v);
                }
            }
        }
    }
    (tri.to_csr(), bc, cptr)
}

/// Chebyshev smoothing of `z` for A z = r on D⁻¹A over [λmax·ratio, λmax]; `zero` says z = 0 on entry.
#[allow(clippy::too_many_arguments)]
fn chebyshev(
    a: &Csr,
    dinv: &[f64],
    lmax: f64,
    ratio: f64,
    degree: usize,
    r: &[f64],
    z: &mut [f64],
    zero: bool,
    res: &mut [f64],
    d: &mut [f64],
) {
    let (hi, lo) = (lmax, lmax * ratio);
    let (theta, delta) = ((hi + lo) / 2.0, (hi - lo) / 2.0);
    let sigma = theta / delta;
    let mut rho = 1.0 / sigma;
    let residual = |z: &[f64], res: &mut [f64]| {
        spmv(a, z, res);
        res.par_iter_mut()
            .zip(r)
            .zip(dinv)
            .for_each(|((x, ri), di)| *x = di * (ri - *x));
    };
    if zero {
        res.par_iter_mut()
            .zip(r)
            .zip(dinv)
            .for_each(|((x, ri), di)| *x = di * ri);
    } else {
        residual(z, res);
    }
    d.par_iter_mut()
        .zip(&*res)
        .for_each(|(di, ri)| *di = ri / theta);
    for k in 0..degree {
        z.par_iter_mut().zip(&*d).for_each(|(zi, di)| *zi += di);
        if k + 1 == degree {
            break;
        }
        residual(z, res);
        let rho_new = 1.0 / (2.0 * sigma - rho);
        let (c1, c2) = (rho_new * rho, 2.0 * rho_new / delta);
        d.par_iter_mut()
            .zip(&*res)
            .for_each(|(di, ri)| *di = c1 * *di + c2 * ri);
        rho = rho_new;
    }
}

impl Amg {
    /// Builds the hierarchy for the stiffness `k` with the DOF map and node coordinates of its model.
    pub fn new(k: &Csr, dofs: &DofMap, nodes: &[Vector3<f64>], params: AmgParams) -> Result<Self> {
        Self::new_with_progress(k, dofs, nodes, params, &mut |_| {})
    }

    /// [`Amg::new`], telling `phase` what it builds (level, step) as it goes.
    pub fn new_with_progress(
        k: &Csr,
        dofs: &DofMap,
        nodes: &[Vector3<f64>],
        params: AmgParams,
        phase: &mut dyn FnMut(&str),
    ) -> Result<Self> {
        let n = k.rows();
        // Fine nodal blocks (equations of a node are consecutive) and the rigid-body modes.
        let mut ptr = vec![0usize];
        for e in 1..n {
            if dofs.eq_owner[e].0 != dofs.eq_owner[e - 1].0 {
                ptr.push(e);
            }
        }
        if n > 0 {
            ptr.push(n);
        }
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for &(node, _) in &dofs.eq_owner {
            lo = lo.inf(&nodes[node]);
            hi = hi.sup(&nodes[node]);
        }
        let c = (lo + hi) / 2.0;
        let size = ((hi - lo).norm() / 2.0).max(1e-12);
        let mut b: Vec<[f64; 6]> = dofs
            .eq_owner
            .iter()
            .map(|&(node, d)| {
                let x = (nodes[node] - c) / size;
                let mut row = [0.0; 6];
                if d < 3 {
                    row[d] = 1.0;
                    for (j, axis) in [Vector3::x(), Vector3::y(), Vector3::z()]
                        .iter()
                        .enumerate()
                    {
                        row[3 + j] = axis.cross(&x)[d];
                    }
                } else {
                    row[d] = 1.0 / size;
                }
                row
            })
            .collect();
        let mut levels: Vec<Level> = Vec::new();
        let mut info: Vec<LevelInfo> = Vec::new();
        let mut cur: Option<Csr> = None;
        loop {
            let t = Instant::now();
            let a = cur.as_ref().unwrap_or(k);
            let na = a.rows();
            if na <= params.coarse_size || levels.len() + 1 >= params.max_levels {
                break;
            }
            let lv = levels.len();
            phase(&format!(
                "multigrid level {lv}: {na} equations, aggregation"
            ));
            let dinv = inverse_diagonal(a);
            let lmax = params.lmax_safety * lambda_max(a, &dinv);
            let (gptr, gind, gval) = strength_graph(a, &ptr, params.theta, params.max_neighbours);
            let (agg, n_agg) = aggregate(&gptr, &gind, &gval);
            let (t_p, bc, cptr) = tentative(&ptr, &agg, n_agg, &b);
            if t_p.cols() as f64 > 0.8 * na as f64 {
                // Coarsening has stalled: solve this level directly.
                break;
            }
            // P = T − ω D⁻¹ A T.
            let omega = 4.0 / 3.0 / lmax * params.lmax_safety;
            phase(&format!(
                "multigrid level {lv}: smoothed prolongator and Galerkin product ({} coarse equations)",
                t_p.cols()
            ));
            let at = spgemm(a, &t_p);
            let p = smooth_prolongator(&t_p, &at, &dinv, omega);
            drop(at);
            let pt = transpose(&p);
            let ap = spgemm(a, &p);
            let ac = spgemm(&pt, &ap);
            drop(ap);
            info.push(LevelInfo {
                equations: na,
                nonzeros: a.nnz(),
                blocks: ptr.len() - 1,
                setup_s: t.elapsed().as_secs_f64(),
                lmax,
                apply_s: 0.0.into(),
            });
            levels.push(Level {
                a: cur.take(),
                dinv,
                lmax,
                p,
                pt,
            });
            cur = Some(ac);
            b = bc;
            ptr = cptr;
        }
        let t = Instant::now();
        let coarse_a = match cur.take() {
            Some(a) => a,
            None => k.clone(),
        };
        phase(&format!(
            "multigrid coarsest level: Cholesky of {} equations",
            coarse_a.rows()
        ));
        let coarse = factor(&coarse_a)?;
        info.push(LevelInfo {
            equations: coarse_a.rows(),
            nonzeros: coarse_a.nnz(),
            blocks: ptr.len() - 1,
            setup_s: t.elapsed().as_secs_f64(),
            lmax: 0.0,
            apply_s: 0.0.into(),
        });
        Ok(Amg {
            levels,
            coarse_a,
            coarse,
            info,
            params,
        })
    }

    /// Number of levels (the coarsest, solved directly, included).
    pub fn n_levels(&self) -> usize {
        self.levels.len() + 1
    }

    /// Operator complexity: total non-zeros of all levels over those of the fine matrix.
    pub fn operator_complexity(&self) -> f64 {
        let total: usize = self.info.iter().map(|l| l.nonzeros).sum();
        total as f64 / self.info[0].nonzeros.max(1) as f64
    }

    /// One V-cycle z = M⁻¹ r from level `l` (`k` is the fine matrix).
    fn vcycle(&self, k: &Csr, l: usize, r: &[f64], z: &mut [f64]) {
        let t = Instant::now();
        if l == self.levels.len() {
            z.copy_from_slice(r);
            let n = z.len();
            self.coarse
                .solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(z, n, 1));
            let c = &self.info[l].apply_s;
            c.set(c.get() + t.elapsed().as_secs_f64());
            return;
        }
        let lev = &self.levels[l];
        let a = lev.a.as_ref().unwrap_or(k);
        let n = a.rows();
        let (mut res, mut d) = (vec![0.0; n], vec![0.0; n]);
        let pr = &self.params;
        chebyshev(
            a,
            &lev.dinv,
            lev.lmax,
            pr.cheb_ratio,
            pr.degree,
            r,
            z,
            true,
            &mut res,
            &mut d,
        );
        spmv(a, z, &mut res);
        res.par_iter_mut().zip(r).for_each(|(x, ri)| *x = ri - *x);
        let nc = lev.p.cols();
        let mut rc = vec![0.0; nc];
        spmv(&lev.pt, &res, &mut rc);
        let mut zc = vec![0.0; nc];
        let own = t.elapsed().as_secs_f64();
        self.vcycle(k, l + 1, &rc, &mut zc);
        let t = Instant::now();
        spmv(&lev.p, &zc, &mut res);
        z.par_iter_mut().zip(&res).for_each(|(zi, ci)| *zi += ci);
        chebyshev(
            a,
            &lev.dinv,
            lev.lmax,
            pr.cheb_ratio,
            pr.degree,
            r,
            z,
            false,
            &mut res,
            &mut d,
        );
        let c = &self.info[l].apply_s;
        c.set(c.get() + own + t.elapsed().as_secs_f64());
    }

    /// Applies the preconditioner: z = M⁻¹ r.
    pub fn apply(&self, k: &Csr, r: &[f64], z: &mut [f64]) {
        z.iter_mut().for_each(|v| *v = 0.0);
        self.vcycle(k, 0, r, z);
    }

    /// One line per level: equations, non-zeros, blocks, setup and solve time.
    pub fn report(&self) -> String {
        let mut s = format!(
            "smoothed-aggregation AMG: {} levels, operator complexity {:.2}\n",
            self.n_levels(),
            self.operator_complexity()
        );
        for (i, l) in self.info.iter().enumerate() {
            s += &format!(
                "  level {i}: {} equations, {} non-zeros, {} blocks, λmax(D⁻¹A) {:.3}, setup {:.2} s, solve {:.2} s{}\n",
                l.equations,
                l.nonzeros,
                l.blocks,
                l.lmax,
                l.setup_s,
                l.apply_s.get(),
                if i == self.levels.len() { " (direct)" } else { "" }
            );
        }
        s
    }

    /// The coarsest operator (for tests).
    pub fn coarsest(&self) -> &Csr {
        &self.coarse_a
    }
}

fn factor(a: &Csr) -> Result<faer::sparse::linalg::solvers::Llt<u32, f64>> {
    let ds = DirectSolver::symbolic(a)?;
    ds.factor(a, None).map_err(|e| {
        FeaError::Factor(format!(
            "coarsest multigrid level ({} equations): {e}",
            a.rows()
        ))
    })
}

/// P = T − ω D⁻¹ (A T), merged row by row (both CSR with sorted columns).
fn smooth_prolongator(t: &Csr, at: &Csr, dinv: &[f64], omega: f64) -> Csr {
    let n = t.rows();
    let rows: Vec<(Vec<u32>, Vec<f64>)> = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .map(|i| {
            let (tr, ar) = (t.outer_view(i).unwrap(), at.outer_view(i).unwrap());
            let (ti, tv, ai, av) = (tr.indices(), tr.data(), ar.indices(), ar.data());
            let (mut ind, mut val) = (Vec::new(), Vec::new());
            let (mut p, mut q) = (0, 0);
            let w = omega * dinv[i];
            while p < ti.len() || q < ai.len() {
                let cp = ti.get(p).copied().unwrap_or(u32::MAX);
                let cq = ai.get(q).copied().unwrap_or(u32::MAX);
                let (c, v) = if cp < cq {
                    p += 1;
                    (cp, tv[p - 1])
                } else if cq < cp {
                    q += 1;
                    (cq, -w * av[q - 1])
                } else {
                    p += 1;
                    q += 1;
                    (cp, tv[p - 1] - w * av[q - 1])
                };
                if v != 0.0 {
                    ind.push(c);
                    val.push(v);
                }
            }
            (ind, val)
        })
        .collect();
    let mut indptr = vec![0u32];
    let (mut ind, mut val) = (Vec::new(), Vec::new());
    for (i, v) in rows {
        ind.extend_from_slice(&i);
        val.extend_from_slice(&v);
        indptr.push(ind.len() as u32);
    }
    CsMatI::new((n, t.cols()), indptr, ind, val)
}

/// CG on `k x = b` preconditioned by the hierarchy `amg` (from x = 0, relative residual `tol`);
/// `progress` gets (iteration, relative residual) every iteration. Returns the solution and the iterations.
pub fn pcg_amg(
    k: &Csr,
    b: &[f64],
    amg: &Amg,
    tol: f64,
    max_iter: usize,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<(Vec<f64>, usize)> {
    crate::solver::pcg_core(k, b, tol, max_iter, 1, progress, |r, z| amg.apply(k, r, z))
}
