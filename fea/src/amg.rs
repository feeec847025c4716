//! Smoothed-aggregation algebraic multigrid for elasticity (Vaněk, Mandel & Brezina, "Algebraic multigrid by
//! smoothed aggregation for second and fourth order elliptic problems", Computing 56, 1996), used as the
//! preconditioner of CG:
//!
//! - block storage ([`crate::bsr`]): the fine stiffness grouped into 3 × 3 blocks (a node's translations; a beam
//!   node's rotations as a second block; constrained DOFs padded with a decoupled unit diagonal), the coarse
//!   levels in 6 × 6 aggregate blocks, so that the set-up products run on small dense blocks;
//! - near-null space: the six rigid-body modes of the nodes (translations and rotations about the centroid;
//!   a rotation DOF of a beam node carries its rotation mode);
//! - strength of connection on nodal blocks: $s_{IJ} = \lVert K_{IJ}\rVert_F$, strong if
//!   $s_{IJ}^2 \ge \theta^2 s_{II} s_{JJ}$;
//! - dense block rows (more than [`AmgParams::dense_row_factor`] × the mean blocks a row: the masters of rigid
//!   couplings, tied by the eliminated slaves to every neighbour of their face) kept out of the strength graph
//!   (an aggregate of their own) and out of the prolongator smoothing (tentative rows, as ML and MueLu keep
//!   Dirichlet rows), so that they do not make the Galerkin products dense;
//! - aggregation in three passes (root nodes with their whole strong neighbourhood, the rest joined to the
//!   strongest neighbouring aggregate, leftovers grouped among themselves); a coarse level whose aggregates
//!   average fewer than [`AmgParams::min_mean_aggregate`] blocks is aggregated again with θ halved;
//! - tentative prolongator by a thin QR of each aggregate's rows of the near-null space (the $R$ factors are
//!   the coarse near-null space; rank-deficient aggregates keep only their independent modes, the others'
//!   columns are zero and their coarse equations decoupled);
//! - prolongator smoothed by one damped-Jacobi step on the filtered matrix $A_F$ (weak blocks dropped and added
//!   to the diagonal block, as AMGCL's smoothed aggregation does), $P = (I - \tfrac{4}{3\lambda} D_F^{-1} A_F) T$,
//!   which keeps $P$ and the coarse operators sparse;
//! - Galerkin coarse operators $A_c = P^T A P$ (row-parallel block products);
//! - Chebyshev smoothing on $D^{-1}A$ (Adams, Brezina, Hu & Tuminaro, "Parallel multigrid smoothing: polynomial
//!   versus Gauss–Seidel", J. Comput. Phys. 188, 2003; $D$ the diagonal, or optionally the diagonal blocks)
//!   (same polynomial before and after the coarse correction, so the
//!   V-cycle is a symmetric positive definite operator and CG stays valid);
//! - mixed precision, as AMGCL offers it: the cycle's level matrices, prolongators and restrictions are
//!   stored in f32 (the SpMV is memory-bound, so this halves the cycle's traffic; the f64 values of the
//!   transfers and coarse operators are freed once the next level is built), the vectors and sums stay f64,
//!   and CG's own products with the fine matrix and its residuals stay f64 (the fine level keeps both);
//! - the fine blocks renumbered by reverse Cuthill–McKee inside the hierarchy where that shortens the mean
//!   distance between coupled blocks (so the products gather locally; each level is still aggregated in
//!   the original order, and aggregates are numbered by their least block, so coarse levels are banded too);
//! - sparse Cholesky (faer) on the coarsest level.
use crate::assembly::DofMap;
use crate::bsr::{spgemm, spgemm_skip, Bsr};
use crate::error::{FeaError, Result};
use crate::solver::{dot, spmv, DirectSolver};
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
    /// On a coarse level whose aggregates average fewer blocks than this, θ is halved (up to three times)
    /// and the level aggregated again: the smoothed coarse stencils spread a block's coupling over many
    /// weaker neighbours, and a fixed θ can leave most coarse blocks without a strong one, in aggregates of
    /// one or two (AMGCL halves its `eps_strong` on every level; halving it only where coarsening stalls
    /// leaves the levels that coarsen well as they are). 0: off.
    pub min_mean_aggregate: f64,
    /// Smooth the prolongator with the filtered matrix (strong blocks only, weak ones lumped on the diagonal
    /// block) rather than the full one.
    pub filter: bool,
    /// Chebyshev on the block-Jacobi matrix (nodal 3 × 3 / aggregate 6 × 6 diagonal blocks) rather than the
    /// point diagonal. Off by default: on the 225,200-node tet10 tube it took 52 CG iterations against 36 with
    /// the point diagonal (129 against 139 on a 7,800-node tube with four levels).
    pub block_jacobi: bool,
    /// Run the cycle (smoother, λmax estimates, transfers) on the level matrices, prolongators and
    /// restrictions rounded to f32 (half the memory traffic; the vectors and CG's residuals stay f64).
    pub f32_smoother: bool,
    /// A block row with more than this many times the level's mean blocks per row is dense (the master of a
    /// rigid coupling, whose eliminated slaves tie it to every neighbour of the coupled face): it is kept out
    /// of the strength graph (its own aggregate) and its prolongator row stays tentative, unsmoothed, as ML
    /// and MueLu keep Dirichlet rows out of the prolongator smoothing. Smoothing it would make its
    /// prolongator row dense and, through every row next to the face, the Galerkin product dense. 0: off.
    pub dense_row_factor: f64,
    /// Number the fine blocks by reverse Cuthill–McKee on their graph inside the hierarchy (the caller's
    /// equations are mapped in and out): a mesh generator's numbering can put a tet10's corner and mid-edge
    /// nodes 100,000 nodes apart, so the products gather from all over memory; a banded numbering keeps the
    /// gathers and the aggregates (numbered as they are made) local on every level.
    pub reorder: bool,
}

impl Default for AmgParams {
    fn default() -> Self {
        AmgParams {
            theta: 0.08,
            coarse_size: 3000,
            max_levels: 8,
            degree: 3,
            cheb_ratio: 1.0 / 30.0,
            lmax_safety: 1.1,
            max_neighbours: 16,
            min_mean_aggregate: 4.0,
            filter: false,
            block_jacobi: false,
            f32_smoother: true,
            dense_row_factor: 10.0,
            reorder: true,
        }
    }
}

struct Level {
    /// Operator of this level (on level 0 the caller's matrix in padded nodal blocks).
    a: Bsr,
    jac: Jacobi,
    lmax: f64,
    /// Prolongator from the next level (padded rows of this level × coarse equations) and its transpose.
    p: Bsr,
    pt: Bsr,
}

/// Size and timing of one level, for `verbose`.
#[derive(Debug, Clone)]
pub struct LevelInfo {
    /// Equations (padded ones included on coarse levels).
    pub equations: usize,
    /// Stored non-zeros of the operator.
    pub nonzeros: usize,
    /// Nodal blocks (fine level) or aggregates (coarse levels).
    pub blocks: usize,
    /// Seconds spent building this level's coarse operator (or factoring, on the coarsest).
    pub setup_s: f64,
    /// Estimated λmax(D⁻¹A) of this level (with the safety factor; 0 on the coarsest).
    pub lmax: f64,
    /// Seconds spent in this level during the solve (smoothing, transfers; the factor solve on the coarsest).
    pub apply_s: std::cell::Cell<f64>,
    /// Times this level was visited by a V-cycle.
    pub visits: std::cell::Cell<usize>,
    /// Set-up time by step (name, seconds).
    pub steps: Vec<(&'static str, f64)>,
    /// Most blocks in one block row of the operator.
    pub max_row_blocks: usize,
    /// Largest and mean aggregate (blocks of this level per coarse aggregate; 0 on the coarsest).
    pub max_aggregate: usize,
    pub mean_aggregate: f64,
    /// Stored non-zeros of the prolongator to the next level (0 on the coarsest).
    pub p_nonzeros: usize,
    /// Strength threshold θ the aggregation used (0 on the coarsest).
    pub theta: f64,
}

/// The multigrid hierarchy.
pub struct Amg {
    /// Padded position of each fine equation (block `pos / r0`, entry `pos % r0`) and the padded length.
    pad0: Vec<u32>,
    n_pad0: usize,
    levels: Vec<Level>,
    coarse_a: Csr,
    coarse: faer::sparse::linalg::solvers::Llt<u32, f64>,
    pub info: Vec<LevelInfo>,
    params: AmgParams,
    /// Vectors of the V-cycle on each level (not coarsest), allocated once: fresh ones in every cycle cost
    /// a page fault per 4 KiB when the allocator returns them to the system between cycles.
    work: Vec<std::cell::RefCell<Work>>,
}

/// The V-cycle's vectors on one level: residual, Chebyshev direction and scratch (this level's padded
/// equations), restricted residual and coarse correction (the next level's).
struct Work {
    res: Vec<f64>,
    d: Vec<f64>,
    tmp: Vec<f64>,
    rc: Vec<f64>,
    zc: Vec<f64>,
}

/// The Jacobi part of the smoother: the diagonal (r = 1) or the r × r diagonal blocks of a level and their
/// inverses (row-major blocks).
struct Jacobi {
    r: usize,
    d: Vec<f64>,
    inv: Vec<f64>,
}

impl Jacobi {
    /// Point Jacobi on the scalar diagonal of `a`.
    fn point(a: &Bsr) -> Self {
        let d = a.diagonal();
        Jacobi {
            r: 1,
            inv: invert(&d),
            d,
        }
    }

    /// Block Jacobi on the diagonal blocks of `a` (Cholesky-inverted; a block that is not positive definite
    /// falls back to its diagonal).
    fn block(a: &Bsr) -> Self {
        let r = a.r;
        let bs = r * r;
        let mut d = vec![0.0; a.nbr * bs];
        let mut inv = vec![0.0; a.nbr * bs];
        d.par_chunks_mut(bs)
            .zip(inv.par_chunks_mut(bs))
            .enumerate()
            .for_each(|(i, (db, ib))| {
                if let Ok(p) = a.ind[a.ptr[i]..a.ptr[i + 1]].binary_search(&(i as u32)) {
                    db.copy_from_slice(a.block(a.ptr[i] + p));
                }
                let m = nalgebra::DMatrix::from_row_slice(r, r, db);
                match m.clone().cholesky() {
                    Some(c) => ib.copy_from_slice(c.inverse().transpose().as_slice()),
                    None => {
                        for l in 0..r {
                            let x = m[(l, l)];
                            ib[l * r + l] = if x > 0.0 { 1.0 / x } else { 1.0 };
                        }
                    }
                }
            });
        Jacobi { r, d, inv }
    }

    fn apply(blocks: &[f64], r: usize, x: &[f64], y: &mut [f64]) {
        if r == 1 {
            y.par_iter_mut()
                .zip(x)
                .zip(blocks)
                .with_min_len(4096)
                .for_each(|((yi, xi), di)| *yi = di * xi);
            return;
        }
        y.par_chunks_mut(r)
            .zip(x.par_chunks(r))
            .zip(blocks.par_chunks(r * r))
            .with_min_len(512)
            .for_each(|((yb, xb), m)| {
                for (li, yv) in yb.iter_mut().enumerate() {
                    *yv = m[li * r..(li + 1) * r]
                        .iter()
                        .zip(xb)
                        .map(|(a, b)| a * b)
                        .sum();
                }
            });
    }

    /// y = D⁻¹ x.
    fn solve(&self, x: &[f64], y: &mut [f64]) {
        Self::apply(&self.inv, self.r, x, y)
    }

    /// y = D x.
    fn mul(&self, x: &[f64], y: &mut [f64]) {
        Self::apply(&self.d, self.r, x, y)
    }
}

/// Power-iteration estimate of λmax(D⁻¹A) for the operator `op` (15 steps; Rayleigh quotient in the D inner
/// product, a lower bound).
fn lambda_max(op: &dyn Fn(&[f64], &mut [f64]), jac: &Jacobi) -> f64 {
    let n = if jac.r == 1 {
        jac.d.len()
    } else {
        jac.d.len() / jac.r
    };
    let mut v: Vec<f64> = (0..n)
        .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
        .collect();
    let (mut av, mut w, mut dv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut lam = 1.0;
    for _ in 0..15 {
        op(&v, &mut av);
        jac.solve(&av, &mut w);
        // (v, D⁻¹Av)_D / (v, v)_D = vᵀAv / vᵀDv.
        jac.mul(&v, &mut dv);
        lam = dot(&v, &av) / dot(&v, &dv);
        let nw = dot(&w, &w).sqrt();
        if !(nw > 0.0) {
            break;
        }
        v.par_iter_mut().zip(&w).for_each(|(a, b)| *a = b / nw);
    }
    lam
}

/// Reverse Cuthill–McKee numbering of the blocks of `k`, whose equation `e` belongs to block `blk[e]`
/// (`nb` blocks, the equations of a block consecutive, from `first[b]`): `new[b]` is the new number of
/// block `b`. The graph of a block is the pattern of its first row (all rows of a node share it in a
/// solid; an ordering only, so a beam node's small differences do not matter). Each connected component
/// starts from a pseudo-peripheral block (the last one reached by a search from one of least degree).
fn rcm_blocks(k: &Csr, blk: &[u32], first: &[usize], nb: usize) -> Vec<u32> {
    let ip = k.indptr();
    let ip = ip.raw_storage();
    let ind = k.indices();
    let adj: Vec<Vec<u32>> = (0..nb)
        .into_par_iter()
        .with_min_len(1024)
        .map(|b| {
            let e = first[b];
            let mut v: Vec<u32> = ind[ip[e] as usize..ip[e + 1] as usize]
                .iter()
                .map(|&j| blk[j as usize])
                .filter(|&c| c as usize != b)
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        })
        .collect();
    let deg = |b: usize| adj[b].len();
    const NONE: u32 = u32::MAX;
    let mut order: Vec<u32> = Vec::with_capacity(nb);
    let mut seen = vec![false; nb];
    // Breadth-first search from `s` over unseen blocks, neighbours by increasing degree; appends to `out`
    // and returns the last block reached.
    let bfs = |s: usize, seen: &mut Vec<bool>, out: &mut Vec<u32>| -> usize {
        let start = out.len();
        seen[s] = true;
        out.push(s as u32);
        let mut head = start;
        let mut nbrs: Vec<u32> = Vec::new();
        while head < out.len() {
            let b = out[head] as usize;
            head += 1;
            nbrs.clear();
            nbrs.extend(adj[b].iter().copied().filter(|&c| !seen[c as usize]));
            nbrs.sort_unstable_by_key(|&c| deg(c as usize));
            for &c in &nbrs {
                seen[c as usize] = true;
                out.push(c);
            }
        }
        *out.last().unwrap() as usize
    };
    let mut by_degree: Vec<u32> = (0..nb as u32).collect();
    by_degree.sort_unstable_by_key(|&b| deg(b as usize));
    let mut scratch: Vec<u32> = Vec::new();
    for &s in &by_degree {
        if seen[s as usize] {
            continue;
        }
        // Pseudo-peripheral start: the far end of a search from the least-degree unseen block.
        scratch.clear();
        let far = bfs(s as usize, &mut seen, &mut scratch);
        for &b in &scratch {
            seen[b as usize] = false;
        }
        bfs(far, &mut seen, &mut order);
    }
    let mut new = vec![NONE; nb];
    for (i, &b) in order.iter().rev().enumerate() {
        new[b as usize] = i as u32;
    }
    // Keep the caller's numbering where it is as banded already (a structured mesh's): the mean distance
    // between coupled blocks decides.
    let spread = |f: &(dyn Fn(usize) -> u32 + Sync)| -> f64 {
        (0..nb)
            .into_par_iter()
            .map(|b| {
                adj[b]
                    .iter()
                    .map(|&c| f(b).abs_diff(f(c as usize)) as f64)
                    .sum::<f64>()
            })
            .sum()
    };
    if spread(&|b| new[b]) < spread(&|b| b as u32) {
        new
    } else {
        (0..nb as u32).collect()
    }
}

/// 1/d, or 1 where d is not positive.
fn invert(d: &[f64]) -> Vec<f64> {
    d.iter()
        .map(|&x| if x > 0.0 { 1.0 / x } else { 1.0 })
        .collect()
}

/// Strength graph on the blocks of `a`: CSR (ptr, neighbours, relative strengths), at most `keep` strongest
/// neighbours per block before symmetrisation (0: all); `dense` blocks have no neighbours.
fn strength_graph(
    a: &Bsr,
    theta: f64,
    keep: usize,
    dense: &[bool],
) -> (Vec<usize>, Vec<u32>, Vec<f32>) {
    let nb = a.nbr;
    let norm2 = |k: usize| a.block(k).iter().map(|v| v * v).sum::<f64>();
    let diag: Vec<f64> = (0..nb)
        .map(|i| {
            a.ind[a.ptr[i]..a.ptr[i + 1]]
                .binary_search(&(i as u32))
                .map(|p| norm2(a.ptr[i] + p))
                .unwrap_or(0.0)
        })
        .collect();
    let t2 = theta * theta;
    let strong: Vec<Vec<(u32, f32)>> = (0..nb)
        .into_par_iter()
        .with_min_len(256)
        .map(|b| {
            let mut out: Vec<(u32, f32)> = Vec::new();
            if dense[b] {
                return out;
            }
            for k in a.ptr[b]..a.ptr[b + 1] {
                let j = a.ind[k] as usize;
                if j == b || dense[j] {
                    continue;
                }
                let s = norm2(k);
                // ‖K_IJ‖² ≥ θ² ‖K_II‖ ‖K_JJ‖ on the squared norms.
                let scale = (diag[b] * diag[j]).sqrt();
                if s > 0.0 && s >= t2 * scale {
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

/// Three-pass aggregation of the strength graph, visiting the blocks in `order` (all of them; `None`: by
/// index); returns the aggregate of each block, their number and the order in which they were made (the
/// order the next level visits its blocks in), the aggregates numbered by their least block (so that a
/// banded block numbering gives a banded coarse one).
fn aggregate(
    gptr: &[usize],
    gind: &[u32],
    gval: &[f32],
    order: Option<&[u32]>,
) -> (Vec<u32>, usize, Vec<u32>) {
    const NONE: u32 = u32::MAX;
    let nb = gptr.len() - 1;
    let mut agg = vec![NONE; nb];
    let mut na = 0u32;
    let nbrs = |i: usize| &gind[gptr[i]..gptr[i + 1]];
    let natural: Vec<u32>;
    let order = match order {
        Some(o) => o,
        None => {
            natural = (0..nb as u32).collect();
            &natural
        }
    };
    // Pass 1: roots whose whole neighbourhood is free.
    for &i in order {
        let i = i as usize;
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
    for &i in order {
        let i = i as usize;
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
    for &i in order {
        let i = i as usize;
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
    // Renumber by least block.
    let mut label = vec![NONE; na as usize];
    let mut next = 0u32;
    for g in agg.iter_mut() {
        let l = &mut label[*g as usize];
        if *l == NONE {
            *l = next;
            next += 1;
        }
        *g = *l;
    }
    (agg, na as usize, label)
}

/// One aggregate's thin QR: orthonormal columns (values on its rows, member by member) and R (6 × 6).
type AggregateQr = (Vec<Vec<f64>>, [[f64; 6]; 6]);

/// Tentative prolongator of the aggregation (blocks r × 6, one per block row) and the coarse near-null space
/// (6 rows per aggregate; the rows of a rank-deficient aggregate's missing modes are zero). `b` holds the
/// near-null space on the padded rows of this level.
fn tentative(r: usize, agg: &[u32], n_agg: usize, b: &[[f64; 6]]) -> (Bsr, Vec<[f64; 6]>) {
    let nb = agg.len();
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n_agg];
    for (blk, &a) in agg.iter().enumerate() {
        members[a as usize].push(blk);
    }
    // Per aggregate: orthonormal columns (values on its rows, member by member) and R (6 × 6).
    let qr: Vec<AggregateQr> = members
        .par_iter()
        .map(|blks| {
            let rows: Vec<usize> = blks.iter().flat_map(|&i| i * r..(i + 1) * r).collect();
            let mut qs: Vec<Vec<f64>> = Vec::new();
            let mut coef = [[0.0f64; 6]; 6]; // coef[q][mode]
            for m in 0..6 {
                let mut v: Vec<f64> = rows.iter().map(|&e| b[e][m]).collect();
                let norm0 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if norm0 == 0.0 {
                    continue;
                }
                let mut c_m = [0.0f64; 6];
                for _ in 0..2 {
                    for (qi, q) in qs.iter().enumerate() {
                        let c: f64 = q.iter().zip(&v).map(|(a, b)| a * b).sum();
                        c_m[qi] += c;
                        v.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
                    }
                }
                let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                for (qi, c) in c_m.iter().enumerate().take(qs.len()) {
                    coef[qi][m] = *c;
                }
                if nv > 1e-8 * norm0 {
                    v.iter_mut().for_each(|x| *x /= nv);
                    coef[qs.len()][m] = nv;
                    qs.push(v);
                }
            }
            (qs, coef)
        })
        .collect();
    let mut bc = vec![[0.0f64; 6]; n_agg * 6];
    for (a, (_, coef)) in qr.iter().enumerate() {
        bc[a * 6..(a + 1) * 6].copy_from_slice(coef);
    }
    let mut rows: Vec<(Vec<u32>, Vec<f64>)> = vec![(Vec::new(), Vec::new()); nb];
    for (a, blks) in members.iter().enumerate() {
        let qs = &qr[a].0;
        for (mi, &blk) in blks.iter().enumerate() {
            let mut val = vec![0.0; r * 6];
            for li in 0..r {
                for (q, col) in qs.iter().enumerate() {
                    val[li * 6 + q] = col[mi * r + li];
                }
            }
            rows[blk] = (vec![a as u32], val);
        }
    }
    (Bsr::from_rows(nb, n_agg, r, 6, rows), bc)
}

/// The filtered matrix of `a` on the strength graph: strong blocks kept, weak off-diagonal blocks added to
/// the diagonal block (so the filtered matrix maps the translations as `a` does).
fn filtered(a: &Bsr, gptr: &[usize], gind: &[u32]) -> Bsr {
    let bs = a.r * a.c;
    let rows: Vec<(Vec<u32>, Vec<f64>)> = (0..a.nbr)
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let strong = &gind[gptr[i]..gptr[i + 1]];
            let (mut ind, mut val) = (Vec::new(), Vec::new());
            let mut lumped = vec![0.0; bs];
            let mut kd = usize::MAX;
            for k in a.ptr[i]..a.ptr[i + 1] {
                let j = a.ind[k];
                if j as usize == i {
                    kd = ind.len();
                    ind.push(j);
                    val.extend_from_slice(a.block(k));
                } else if strong.binary_search(&j).is_ok() {
                    ind.push(j);
                    val.extend_from_slice(a.block(k));
                } else {
                    lumped.iter_mut().zip(a.block(k)).for_each(|(x, y)| *x += y);
                }
            }
            if kd != usize::MAX {
                val[kd * bs..(kd + 1) * bs]
                    .iter_mut()
                    .zip(&lumped)
                    .for_each(|(x, y)| *x += y);
            }
            (ind, val)
        })
        .collect();
    Bsr::from_rows(a.nbr, a.nbc, a.r, a.c, rows)
}

/// Block rows of `a` with more than `factor` times the mean blocks per row (none if `factor` is 0).
fn dense_rows(a: &Bsr, factor: f64) -> Vec<bool> {
    let mean = a.ind.len() as f64 / a.nbr.max(1) as f64;
    (0..a.nbr)
        .map(|i| factor > 0.0 && (a.ptr[i + 1] - a.ptr[i]) as f64 > factor * mean)
        .collect()
}

/// P = T − ω D⁻¹ (A T): the pattern of A T with T's block merged into each row (a row that `at` leaves
/// empty, a dense one, is T's row: unsmoothed).
fn smooth_prolongator(t: &Bsr, at: Bsr, dinv: &[f64], omega: f64) -> Bsr {
    let (r, c) = (at.r, at.c);
    let bs = r * c;
    let rows: Vec<(Vec<u32>, Vec<f64>)> = (0..at.nbr)
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            let mut ind: Vec<u32> = at.ind[at.ptr[i]..at.ptr[i + 1]].to_vec();
            let mut val: Vec<f64> = at.val[at.ptr[i] * bs..at.ptr[i + 1] * bs].to_vec();
            for li in 0..r {
                let w = -omega * dinv[i * r + li];
                for blk in val.chunks_mut(bs) {
                    blk[li * c..(li + 1) * c].iter_mut().for_each(|v| *v *= w);
                }
            }
            for kt in t.ptr[i]..t.ptr[i + 1] {
                let j = t.ind[kt];
                let q = match ind.binary_search(&j) {
                    Ok(q) => q,
                    Err(q) => {
                        ind.insert(q, j);
                        val.splice(q * bs..q * bs, std::iter::repeat_n(0.0, bs));
                        q
                    }
                };
                val[q * bs..(q + 1) * bs]
                    .iter_mut()
                    .zip(t.block(kt))
                    .for_each(|(x, y)| *x += y);
            }
            (ind, val)
        })
        .collect();
    Bsr::from_rows(at.nbr, at.nbc, r, c, rows)
}

/// Chebyshev smoothing of `z` for A z = r on D⁻¹A over [λmax·ratio, λmax]; `zero` says z = 0 on entry.
#[allow(clippy::too_many_arguments)]
fn chebyshev(
    op: &dyn Fn(&[f64], &mut [f64]),
    jac: &Jacobi,
    lmax: f64,
    ratio: f64,
    degree: usize,
    r: &[f64],
    z: &mut [f64],
    zero: bool,
    res: &mut [f64],
    d: &mut [f64],
    tmp: &mut [f64],
) {
    let (hi, lo) = (lmax, lmax * ratio);
    let (theta, delta) = ((hi + lo) / 2.0, (hi - lo) / 2.0);
    let sigma = theta / delta;
    let mut rho = 1.0 / sigma;
    let mut residual = |z: &[f64], res: &mut [f64]| {
        op(z, tmp);
        tmp.par_iter_mut().zip(r).for_each(|(x, ri)| *x = ri - *x);
        jac.solve(tmp, res);
    };
    if zero {
        jac.solve(r, res);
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
        let t = Instant::now();
        // Fine blocks of 3 (equations of a node are consecutive): the translations of a node, and its
        // rotations as a second block (beam nodes), padded by DOF index where some are constrained.
        let r0 = 3;
        let mut blk = Vec::with_capacity(n);
        let mut first = Vec::new();
        let mut nb0 = 0usize;
        for e in 0..n {
            let (node, d) = dofs.eq_owner[e];
            if e > 0 {
                let (pn, pd) = dofs.eq_owner[e - 1];
                if node != pn || (d >= 3) != (pd >= 3) {
                    nb0 += 1;
                }
            }
            if first.len() == nb0 {
                first.push(e);
            }
            blk.push(nb0 as u32);
        }
        if n > 0 {
            nb0 += 1;
        }
        let t_rcm = Instant::now();
        let new = if params.reorder && n > params.coarse_size {
            rcm_blocks(k, &blk, &first, nb0)
        } else {
            (0..nb0 as u32).collect()
        };
        let t_rcm = t_rcm.elapsed().as_secs_f64();
        drop(first);
        // Each level is aggregated in the order of the caller's numbering (the fine level) or of the
        // making of its aggregates (coarse levels), as without the renumbering, so the hierarchy is the
        // same: visiting blocks along a Cuthill–McKee front makes smaller aggregates (~21 blocks instead
        // of ~26 on the 284k-node arm) and a 40 % larger coarse operator.
        let mut visit: Option<Vec<u32>> =
            (params.reorder && n > params.coarse_size).then(|| new.clone());
        let pad0: Vec<u32> = blk
            .iter()
            .zip(&dofs.eq_owner)
            .map(|(&b, &(_, d))| new[b as usize] * r0 as u32 + (d % 3) as u32)
            .collect();
        drop((blk, new));
        let n_pad0 = nb0 * r0;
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
        let mut b = vec![[0.0f64; 6]; n_pad0];
        for (e, &(node, d)) in dofs.eq_owner.iter().enumerate() {
            let x = (nodes[node] - c) / size;
            let row = &mut b[pad0[e] as usize];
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
        }
        let mut levels: Vec<Level> = Vec::new();
        let mut info: Vec<LevelInfo> = Vec::new();
        let mut cur: Option<Bsr> = None;
        let mut t_block = t.elapsed().as_secs_f64();
        loop {
            let t = Instant::now();
            let lv = levels.len();
            let na = if lv == 0 {
                n
            } else {
                cur.as_ref().unwrap().rows()
            };
            if na <= params.coarse_size || lv + 1 >= params.max_levels {
                break;
            }
            let mut steps = Vec::new();
            let mut ts = Instant::now();
            let mut lap = |name: &'static str, steps: &mut Vec<(&'static str, f64)>| {
                steps.push((name, ts.elapsed().as_secs_f64()));
                ts = Instant::now();
            };
            phase(&format!(
                "multigrid level {lv}: {na} equations, aggregation"
            ));
            if lv == 0 {
                cur = Some(Bsr::from_csr(k, &pad0, nb0, r0));
                lap("blocks", &mut steps);
                steps.push(("RCM numbering", t_rcm));
            }
            if params.f32_smoother {
                // The smoother's f32 values, made now so that the λmax estimates run on them too (half
                // the memory traffic; λmax carries a safety factor anyway) and made again at the end.
                cur.as_mut().unwrap().make_f32();
            }
            let a = cur.as_ref().unwrap();
            let jac = if params.block_jacobi {
                Jacobi::block(a)
            } else {
                Jacobi::point(a)
            };
            let lmax = params.lmax_safety * lambda_max(&|x, y| a.spmv_f32(x, y), &jac);
            let point = Jacobi::point(a);
            // λmax(D⁻¹A) of the point diagonal, for the prolongator smoothing.
            let lmax_point = if params.block_jacobi {
                params.lmax_safety * lambda_max(&|x, y| a.spmv_f32(x, y), &point)
            } else {
                lmax
            };
            let dinv = point.inv;
            // Freed until the level is stored: the f32 copy would otherwise add to the Galerkin product's
            // peak (rounding again costs ~0.1 s on the 284k arm).
            cur.as_mut().unwrap().val32 = Vec::new();
            let a = cur.as_ref().unwrap();
            lap("λmax", &mut steps);
            let dense = dense_rows(a, params.dense_row_factor);
            let keep = params.max_neighbours;
            let mut theta = params.theta;
            let mut halvings = 0;
            let (gptr, gind, agg, n_agg) = loop {
                let (gptr, gind, gval) = strength_graph(a, theta, keep, &dense);
                let (agg, n_agg, made) = aggregate(&gptr, &gind, &gval, visit.as_deref());
                let mean = a.nbr as f64 / n_agg.max(1) as f64;
                if lv == 0 || mean >= params.min_mean_aggregate || halvings == 3 {
                    visit = Some(made);
                    break (gptr, gind, agg, n_agg);
                }
                theta *= 0.5;
                halvings += 1;
            };
            lap("strength and aggregation", &mut steps);
            if (n_agg * 6) as f64 > 0.8 * na as f64 {
                // Coarsening has stalled: solve this level directly.
                break;
            }
            let (t_p, bc) = tentative(a.r, &agg, n_agg, &b);
            lap("tentative", &mut steps);
            phase(&format!(
                "multigrid level {lv}: smoothed prolongator and Galerkin product ({} coarse equations)",
                t_p.cols()
            ));
            // P = T − ω D_F⁻¹ A_F T with ω = 4 / (3 λmax(D_F⁻¹ A_F)).
            let af;
            let (af, dinv_f) = if params.filter {
                af = filtered(a, &gptr, &gind);
                let (d, dfull) = (af.diagonal(), a.diagonal());
                let dinv_f: Vec<f64> = d
                    .iter()
                    .zip(&dfull)
                    .map(|(&x, &y)| {
                        if x > 0.0 {
                            1.0 / x
                        } else {
                            1.0 / y.max(f64::MIN_POSITIVE)
                        }
                    })
                    .collect();
                (&af, dinv_f)
            } else {
                (a, dinv)
            };
            let lf = if params.filter {
                let jf = Jacobi {
                    r: 1,
                    d: dinv_f.iter().map(|x| 1.0 / x).collect(),
                    inv: dinv_f.clone(),
                };
                params.lmax_safety * lambda_max(&|x, y| af.spmv(x, y), &jf)
            } else {
                lmax_point
            };
            let omega = 4.0 / 3.0 / lf;
            lap("filter", &mut steps);
            let at = spgemm_skip(af, &t_p, &dense);
            let p = smooth_prolongator(&t_p, at, &dinv_f, omega);
            drop(t_p);
            lap("smoothing P", &mut steps);
            let mut pt = p.transpose();
            let mut p = p;
            let ap = spgemm(a, &p);
            if params.f32_smoother {
                // P's f64 values are not needed any more: free them before the Galerkin product's peak.
                p.into_f32_only();
            }
            lap("A·P", &mut steps);
            let mut ac = spgemm(&pt, &ap);
            drop(ap);
            // Coarse equations of missing modes (zero columns of P): unit diagonal, decoupled.
            let bs = ac.r * ac.c;
            for i in 0..ac.nbr {
                if let Ok(q) = ac.ind[ac.ptr[i]..ac.ptr[i + 1]].binary_search(&(i as u32)) {
                    let kd = ac.ptr[i] + q;
                    for l in 0..ac.r {
                        let v = &mut ac.val[kd * bs + l * ac.c + l];
                        if *v == 0.0 {
                            *v = 1.0;
                        }
                    }
                }
            }
            lap("Pᵀ·(AP)", &mut steps);
            if lv == 0 {
                steps[0].1 += t_block - t_rcm;
                t_block = 0.0;
            }
            let mut agg_size = vec![0usize; n_agg];
            for &g in &agg {
                agg_size[g as usize] += 1;
            }
            info.push(LevelInfo {
                equations: na,
                nonzeros: if lv == 0 { k.nnz() } else { a.nnz() },
                blocks: a.nbr,
                setup_s: t.elapsed().as_secs_f64() + t_block,
                lmax,
                apply_s: 0.0.into(),
                visits: 0.into(),
                steps,
                max_row_blocks: a.max_row_blocks(),
                max_aggregate: agg_size.iter().copied().max().unwrap_or(0),
                mean_aggregate: a.nbr as f64 / n_agg.max(1) as f64,
                p_nonzeros: p.nnz(),
                theta,
            });
            let mut a = cur.take().unwrap();
            if params.f32_smoother {
                // The cycle uses only the f32 values of the transfers and of the coarse operators; the
                // fine operator keeps its f64 values for CG's products.
                if lv > 0 {
                    a.into_f32_only();
                } else {
                    a.make_f32();
                }
                pt.into_f32_only();
            }
            levels.push(Level {
                a,
                jac,
                lmax,
                p,
                pt,
            });
            cur = Some(ac);
            b = bc;
        }
        let t = Instant::now();
        let (coarse_a, blocks) = match (levels.is_empty(), cur.take()) {
            (false, Some(a)) => (a.to_csr(), a.nbr),
            _ => (k.clone(), nb0),
        };
        phase(&format!(
            "multigrid coarsest level: Cholesky of {} equations",
            coarse_a.rows()
        ));
        let coarse = factor(&coarse_a)?;
        let max_row_blocks = match levels.last() {
            Some(_) => (0..coarse_a.rows())
                .map(|i| coarse_a.outer_view(i).map_or(0, |r| r.nnz()))
                .max()
                .unwrap_or(0)
                .div_ceil(6),
            None => 0,
        };
        info.push(LevelInfo {
            max_row_blocks,
            max_aggregate: 0,
            mean_aggregate: 0.0,
            p_nonzeros: 0,
            theta: 0.0,
            equations: coarse_a.rows(),
            nonzeros: coarse_a.nnz(),
            blocks,
            setup_s: t.elapsed().as_secs_f64(),
            lmax: 0.0,
            apply_s: 0.0.into(),
            visits: 0.into(),
            steps: vec![("Cholesky", t.elapsed().as_secs_f64())],
        });
        let work = levels
            .iter()
            .map(|lev| {
                let (n, nc) = (lev.a.rows(), lev.p.cols());
                std::cell::RefCell::new(Work {
                    res: vec![0.0; n],
                    d: vec![0.0; n],
                    tmp: vec![0.0; n],
                    rc: vec![0.0; nc],
                    zc: vec![0.0; nc],
                })
            })
            .collect();
        Ok(Amg {
            work,
            pad0,
            n_pad0,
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

    /// One V-cycle z = M⁻¹ r from level `l`, on the padded equations of that level (on the coarsest
    /// without levels above it, the caller's equations).
    fn vcycle(&self, l: usize, r: &[f64], z: &mut [f64]) {
        let t = Instant::now();
        let inf = &self.info[l];
        inf.visits.set(inf.visits.get() + 1);
        if l == self.levels.len() {
            z.copy_from_slice(r);
            let n = z.len();
            self.coarse
                .solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(z, n, 1));
            inf.apply_s
                .set(inf.apply_s.get() + t.elapsed().as_secs_f64());
            return;
        }
        let lev = &self.levels[l];
        let op = |x: &[f64], y: &mut [f64]| lev.a.spmv_f32(x, y);
        z.par_iter_mut().for_each(|v| *v = 0.0);
        let mut w = self.work[l].borrow_mut();
        let Work {
            res,
            d,
            tmp,
            rc,
            zc,
        } = &mut *w;
        let pr = &self.params;
        chebyshev(
            &op,
            &lev.jac,
            lev.lmax,
            pr.cheb_ratio,
            pr.degree,
            r,
            z,
            true,
            res,
            d,
            tmp,
        );
        op(z, res);
        res.par_iter_mut().zip(r).for_each(|(x, ri)| *x = ri - *x);
        lev.pt.spmv_f32(res, rc);
        let own = t.elapsed().as_secs_f64();
        self.vcycle(l + 1, rc, zc);
        let t = Instant::now();
        lev.p.spmv_f32(zc, res);
        z.par_iter_mut().zip(&*res).for_each(|(zi, ci)| *zi += ci);
        chebyshev(
            &op,
            &lev.jac,
            lev.lmax,
            pr.cheb_ratio,
            pr.degree,
            r,
            z,
            false,
            res,
            d,
            tmp,
        );
        inf.apply_s
            .set(inf.apply_s.get() + own + t.elapsed().as_secs_f64());
    }

    /// The fine equations' vector in the padded nodal blocks of level 0.
    fn pad(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.n_pad0];
        for (e, &p) in self.pad0.iter().enumerate() {
            y[p as usize] = x[e];
        }
        y
    }

    /// The fine equations of a padded vector.
    fn unpad(&self, y: &[f64], x: &mut [f64]) {
        x.par_iter_mut()
            .zip(&self.pad0)
            .for_each(|(xi, &p)| *xi = y[p as usize]);
    }

    /// Applies the preconditioner: z = M⁻¹ r (fine equations).
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        if self.levels.is_empty() {
            self.vcycle(0, r, z);
            return;
        }
        let rp = self.pad(r);
        let mut zp = vec![0.0; self.n_pad0];
        self.vcycle(0, &rp, &mut zp);
        self.unpad(&zp, z);
    }

    /// Set-up seconds of all levels.
    pub fn setup_seconds(&self) -> f64 {
        self.info.iter().map(|l| l.setup_s).sum()
    }

    /// One line per level: equations, non-zeros, blocks, coarsening ratio, set-up time (by step) and the time
    /// spent in the level during the solves.
    pub fn report(&self) -> String {
        let mut s = format!(
            "smoothed-aggregation AMG: {} levels, operator complexity {:.2}, set-up {:.2} s\n",
            self.n_levels(),
            self.operator_complexity(),
            self.setup_seconds()
        );
        for (i, l) in self.info.iter().enumerate() {
            let ratio = match self.info.get(i + 1) {
                Some(c) => format!(
                    ", coarsening {:.1}:1",
                    l.equations as f64 / c.equations.max(1) as f64
                ),
                None => String::new(),
            };
            let steps: Vec<String> = l.steps.iter().map(|(n, t)| format!("{n} {t:.2}")).collect();
            let aggs = if l.p_nonzeros > 0 {
                format!(
                    ", θ {}, aggregates of {:.1} blocks (largest {}), P {} non-zeros",
                    l.theta, l.mean_aggregate, l.max_aggregate, l.p_nonzeros
                )
            } else {
                String::new()
            };
            s += &format!(
                "  level {i}: {} equations, {} non-zeros ({:.0}/row), {} blocks ({:.1} per block row, at most {}){aggs}{ratio}, λmax(D⁻¹A) {:.3}, set-up {:.2} s [{}], solve {:.2} s in {} visits{}\n",
                l.equations,
                l.nonzeros,
                l.nonzeros as f64 / l.equations.max(1) as f64,
                l.blocks,
                l.nonzeros as f64 / l.equations.max(1) as f64 / if i == 0 { 3.0 } else { 6.0 },
                l.max_row_blocks,
                l.lmax,
                l.setup_s,
                steps.join(", "),
                l.apply_s.get(),
                l.visits.get(),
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

/// CG on `k x = b` preconditioned by the hierarchy `amg` (from x = 0, relative residual `tol`), run on the
/// padded nodal blocks of the hierarchy's fine level (the same matrix as `k`, stored blockwise);
/// `progress` gets (iteration, relative residual) every iteration. Returns the solution and the iterations.
pub fn pcg_amg(
    k: &Csr,
    b: &[f64],
    amg: &Amg,
    tol: f64,
    max_iter: usize,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<(Vec<f64>, usize)> {
    let Some(fine) = amg.levels.first() else {
        return crate::solver::pcg_core(
            |x, y| spmv(k, x, y),
            b,
            tol,
            max_iter,
            1,
            progress,
            |r, z| amg.apply(r, z),
        );
    };
    assert_eq!(b.len(), amg.pad0.len(), "pcg_amg: right-hand side length");
    let bp = amg.pad(b);
    let (xp, its) = crate::solver::pcg_core(
        |x, y| fine.a.spmv(x, y),
        &bp,
        tol,
        max_iter,
        1,
        progress,
        |r, z| amg.vcycle(0, r, z),
    )?;
    let mut x = vec![0.0; b.len()];
    amg.unpad(&xp, &mut x);
    Ok((x, its))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reverse Cuthill–McKee turns a scrambled numbering of a 30 × 20 grid (blocks of 3 equations, two
    /// components) into a banded one: every edge within 2 × 20 + 1 numbers, against thousands before.
    #[test]
    fn rcm_bands_a_scrambled_grid() {
        let (nx, ny) = (30usize, 20usize);
        let nb = nx * ny + 5; // 5 extra blocks: a separate path component
        let scramble = |b: usize| (b * 263) % nb; // 263 is prime to nb = 605
        let mut tri = sprs::TriMatI::<f64, u32>::new((3 * nb, 3 * nb));
        let mut edges = Vec::new();
        for y in 0..ny {
            for x in 0..nx {
                let b = y * nx + x;
                if x + 1 < nx {
                    edges.push((b, b + 1));
                }
                if y + 1 < ny {
                    edges.push((b, b + nx));
                }
            }
        }
        for i in 0..4 {
            edges.push((nx * ny + i, nx * ny + i + 1));
        }
        let edges: Vec<(usize, usize)> = edges
            .into_iter()
            .map(|(a, b)| (scramble(a), scramble(b)))
            .collect();
        for b in 0..nb {
            tri.add_triplet(3 * b, 3 * b, 1.0);
        }
        for &(a, b) in &edges {
            for (p, q) in [(a, b), (b, a)] {
                tri.add_triplet(3 * p, 3 * q, -0.1);
            }
        }
        // Every row of a block with the block's pattern.
        for b in 0..nb {
            for l in 1..3 {
                tri.add_triplet(3 * b + l, 3 * b + l, 1.0);
            }
        }
        let k: Csr = tri.to_csr();
        let blk: Vec<u32> = (0..3 * nb).map(|e| (e / 3) as u32).collect();
        let first: Vec<usize> = (0..nb).map(|b| 3 * b).collect();
        let new = rcm_blocks(&k, &blk, &first, nb);
        let mut sorted = new.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..nb as u32).collect::<Vec<_>>(), "a permutation");
        let band = |f: &dyn Fn(usize) -> i64| {
            edges
                .iter()
                .map(|&(a, b)| (f(a) - f(b)).unsigned_abs())
                .max()
                .unwrap()
        };
        let before = band(&|b| b as i64);
        let after = band(&|b| new[b] as i64);
        assert!(
            after <= 2 * ny as u64 + 1 && before > 200,
            "bandwidth {before} -> {after}"
        );
    }

    /// The tentative prolongator has orthonormal columns and reproduces the near-null space exactly:
    /// T · B_c = B (the coarse space holds the six rigid-body modes).
    #[test]
    fn tentative_prolongator_reproduces_the_rigid_body_modes() {
        // 12 nodes of 3 DOFs on a line and off it, in 3 aggregates (one of a single node: rank 3 of 6).
        let x: Vec<[f64; 3]> = (0..12)
            .map(|i| [i as f64 * 0.1, (i % 3) as f64 * 0.05, (i % 2) as f64 * 0.07])
            .collect();
        let mut b = vec![[0.0f64; 6]; 36];
        for (n, p) in x.iter().enumerate() {
            let p = Vector3::new(p[0], p[1], p[2]);
            for d in 0..3 {
                b[n * 3 + d][d] = 1.0;
                for (j, axis) in [Vector3::x(), Vector3::y(), Vector3::z()]
                    .iter()
                    .enumerate()
                {
                    b[n * 3 + d][3 + j] = axis.cross(&p)[d];
                }
            }
        }
        let agg: Vec<u32> = (0..12)
            .map(|i| if i == 11 { 2 } else { (i / 6) as u32 })
            .collect();
        let (t, bc) = tentative(3, &agg, 3, &b);
        assert_eq!((t.rows(), t.cols()), (36, 18));
        for m in 0..6 {
            let v: Vec<f64> = bc.iter().map(|row| row[m]).collect();
            let mut tv = vec![0.0; 36];
            t.spmv(&v, &mut tv);
            for e in 0..36 {
                assert!(
                    (tv[e] - b[e][m]).abs() < 1e-12,
                    "mode {m}, row {e}: {} vs {}",
                    tv[e],
                    b[e][m]
                );
            }
        }
        // Orthonormal columns: Tᵀ T is the identity on the kept modes, zero on the missing ones.
        let tt = spgemm(&t.transpose(), &t).to_csr();
        for i in 0..18 {
            for j in 0..18 {
                let v = tt.get(i, j).copied().unwrap_or(0.0);
                // Aggregate 2 (a single node) keeps 3 translations + 0 independent rotations beyond them.
                let kept = i < 12 || i % 6 < 3;
                let want = if i == j && kept { 1.0 } else { 0.0 };
                assert!((v - want).abs() < 1e-12, "TᵀT ({i}, {j}) = {v}");
            }
        }
    }
}
