//! Block compressed sparse rows with one fixed block shape (r × c, dense row-major blocks), the storage of the
//! multigrid set-up and coarse levels ([`crate::amg`]): the stiffness of solids is made of 3 × 3 nodal blocks and
//! the coarse operators of 6 × 6 aggregate blocks, so one column index serves r·c values and the products run
//! on small dense blocks (the value types of AMGCL's `static_matrix` serve the same purpose).
use rayon::prelude::*;
use sprs::CsMatI;

/// A block sparse matrix: `nbr` × `nbc` blocks of `r` × `c` scalars; block row `i` holds the blocks
/// `ptr[i]..ptr[i+1]` with block columns `ind` (sorted) and values `val[k·r·c ..][..r·c]` (row-major).
#[derive(Debug, Clone)]
pub struct Bsr {
    pub nbr: usize,
    pub nbc: usize,
    pub r: usize,
    pub c: usize,
    pub ptr: Vec<usize>,
    pub ind: Vec<u32>,
    pub val: Vec<f64>,
    /// The values rounded to f32 for [`Bsr::spmv_f32`] (empty until [`Bsr::make_f32`]).
    pub val32: Vec<f32>,
}

/// out += a · b for dense row-major a (r × m) and b (m × c).
#[inline(always)]
fn gemm_fixed<const R: usize, const M: usize, const C: usize>(
    a: &[f64],
    b: &[f64],
    out: &mut [f64],
) {
    let (a, b, out) = (&a[..R * M], &b[..M * C], &mut out[..R * C]);
    for i in 0..R {
        for k in 0..M {
            let aik = a[i * M + k];
            for j in 0..C {
                out[i * C + j] += aik * b[k * C + j];
            }
        }
    }
}

/// out += a · b (r × m times m × c), with the shapes of elasticity unrolled.
#[inline]
fn gemm_acc(r: usize, m: usize, c: usize, a: &[f64], b: &[f64], out: &mut [f64]) {
    match (r, m, c) {
        (3, 3, 3) => gemm_fixed::<3, 3, 3>(a, b, out),
        (3, 3, 6) => gemm_fixed::<3, 3, 6>(a, b, out),
        (6, 3, 6) => gemm_fixed::<6, 3, 6>(a, b, out),
        (6, 6, 6) => gemm_fixed::<6, 6, 6>(a, b, out),
        _ => {
            for i in 0..r {
                for k in 0..m {
                    let aik = a[i * m + k];
                    for j in 0..c {
                        out[i * c + j] += aik * b[k * c + j];
                    }
                }
            }
        }
    }
}

impl Bsr {
    /// Scalar rows and columns.
    pub fn rows(&self) -> usize {
        self.nbr * self.r
    }
    pub fn cols(&self) -> usize {
        self.nbc * self.c
    }
    /// Stored scalars (explicit zeros of the blocks included).
    pub fn nnz(&self) -> usize {
        self.ind.len() * self.r * self.c
    }
    /// Most blocks in one block row.
    pub fn max_row_blocks(&self) -> usize {
        self.ptr.windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0)
    }

    /// Values of block `k` (storage index).
    pub fn block(&self, k: usize) -> &[f64] {
        let bs = self.r * self.c;
        &self.val[k * bs..(k + 1) * bs]
    }

    /// The scalar CSR matrix from a scalar CSR `a` grouped into blocks: scalar row/column `i` goes to padded
    /// position `pos[i]` (block `pos[i] / r`, entry `pos[i] % r`); padded rows that no scalar maps to get a
    /// unit diagonal (they stay decoupled). Square blocks (r × r).
    pub fn from_csr(a: &CsMatI<f64, u32>, pos: &[u32], nb: usize, r: usize) -> Bsr {
        assert_eq!(a.rows(), pos.len(), "from_csr: one position per row");
        // Scalar rows of each block row.
        let mut rows_of: Vec<Vec<u32>> = vec![Vec::new(); nb];
        for (i, &p) in pos.iter().enumerate() {
            rows_of[p as usize / r].push(i as u32);
        }
        let bs = r * r;
        let parts: Vec<(Vec<u32>, Vec<f64>)> = (0..nb)
            .into_par_iter()
            .with_min_len(256)
            .map_init(
                || (vec![u32::MAX; nb], Vec::<u32>::new(), vec![0u32; nb]),
                |(mark, cols, slot), ib| {
                    cols.clear();
                    for &i in &rows_of[ib] {
                        for &j in a.outer_view(i as usize).unwrap().indices() {
                            let jb = pos[j as usize] / r as u32;
                            if mark[jb as usize] != ib as u32 {
                                mark[jb as usize] = ib as u32;
                                cols.push(jb);
                            }
                        }
                    }
                    if mark[ib] != ib as u32 {
                        cols.push(ib as u32);
                    }
                    cols.sort_unstable();
                    for (k, &jb) in cols.iter().enumerate() {
                        slot[jb as usize] = k as u32;
                    }
                    let mut val = vec![0.0; cols.len() * bs];
                    for &i in &rows_of[ib] {
                        let li = pos[i as usize] as usize % r;
                        let row = a.outer_view(i as usize).unwrap();
                        for (j, &v) in row.indices().iter().zip(row.data()) {
                            let pj = pos[*j as usize] as usize;
                            let k = slot[pj / r] as usize;
                            val[k * bs + li * r + pj % r] += v;
                        }
                    }
                    // Unit diagonal on padding.
                    let kd = slot[ib] as usize;
                    let mut used = vec![false; r];
                    for &i in &rows_of[ib] {
                        used[pos[i as usize] as usize % r] = true;
                    }
                    for (l, u) in used.iter().enumerate() {
                        if !u {
                            val[kd * bs + l * r + l] = 1.0;
                        }
                    }
                    (cols.clone(), val)
                },
            )
            .collect();
        Self::from_rows(nb, nb, r, r, parts)
    }

    /// Assembles block rows (sorted columns, values) into one matrix, copying the rows on all threads.
    pub fn from_rows(
        nbr: usize,
        nbc: usize,
        r: usize,
        c: usize,
        rows: Vec<(Vec<u32>, Vec<f64>)>,
    ) -> Bsr {
        assert_eq!(rows.len(), nbr, "from_rows: one entry per block row");
        let bs = r * c;
        let mut ptr = Vec::with_capacity(nbr + 1);
        ptr.push(0);
        for (i, _) in &rows {
            ptr.push(ptr.last().unwrap() + i.len());
        }
        let nnz = ptr[nbr];
        let (mut ind, mut val) = (vec![0u32; nnz], vec![0.0f64; nnz * bs]);
        // Disjoint output slices, one per row, filled in parallel.
        let mut dst: Vec<(&mut [u32], &mut [f64])> = Vec::with_capacity(nbr);
        let (mut ri, mut rv) = (ind.as_mut_slice(), val.as_mut_slice());
        for (i, _) in &rows {
            let (a, b) = std::mem::take(&mut ri).split_at_mut(i.len());
            let (x, y) = std::mem::take(&mut rv).split_at_mut(i.len() * bs);
            dst.push((a, x));
            ri = b;
            rv = y;
        }
        rows.into_par_iter()
            .zip(dst.into_par_iter())
            .with_min_len(1024)
            .for_each(|((i, v), (di, dv))| {
                di.copy_from_slice(&i);
                dv.copy_from_slice(&v);
            });
        Bsr {
            nbr,
            nbc,
            r,
            c,
            ptr,
            ind,
            val,
            val32: Vec::new(),
        }
    }

    /// y = A x, parallel over block rows.
    pub fn spmv(&self, x: &[f64], y: &mut [f64]) {
        self.spmv_vals(&self.val, x, y)
    }

    /// Stores the values rounded to f32 (half the memory traffic of [`Bsr::spmv`] for [`Bsr::spmv_f32`]).
    pub fn make_f32(&mut self) {
        self.val32 = self.val.iter().map(|&v| v as f32).collect();
    }

    /// Rounds the values to f32 and frees the f64 ones: afterwards only [`Bsr::spmv_f32`] may be used
    /// (the products and [`Bsr::spmv`] need the f64 values).
    pub fn into_f32_only(&mut self) {
        self.make_f32();
        self.val = Vec::new();
    }

    /// y = A x with the f32 values (accumulated in f64); the f64 ones if [`Bsr::make_f32`] was not called.
    pub fn spmv_f32(&self, x: &[f64], y: &mut [f64]) {
        if self.val32.is_empty() {
            self.spmv(x, y)
        } else {
            self.spmv_vals(&self.val32, x, y)
        }
    }

    fn spmv_vals<V: Copy + Into<f64> + Sync>(&self, val: &[V], x: &[f64], y: &mut [f64]) {
        match (self.r, self.c) {
            (3, 3) => self.spmv_fixed::<V, 3, 3>(val, x, y),
            (6, 6) => self.spmv_fixed::<V, 6, 6>(val, x, y),
            (3, 6) => self.spmv_fixed::<V, 3, 6>(val, x, y),
            (6, 3) => self.spmv_fixed::<V, 6, 3>(val, x, y),
            _ => self.spmv_any(val, x, y),
        }
    }

    fn spmv_fixed<V: Copy + Into<f64> + Sync, const R: usize, const C: usize>(
        &self,
        val: &[V],
        x: &[f64],
        y: &mut [f64],
    ) {
        assert_eq!(
            (x.len(), y.len()),
            (self.cols(), self.rows()),
            "spmv: lengths"
        );
        y.par_chunks_mut(R)
            .enumerate()
            .with_min_len(256)
            .for_each(|(ib, yb)| {
                let mut acc = [0.0f64; R];
                for k in self.ptr[ib]..self.ptr[ib + 1] {
                    let j = self.ind[k] as usize;
                    let blk = &val[k * R * C..(k + 1) * R * C];
                    let xb = &x[j * C..(j + 1) * C];
                    for li in 0..R {
                        let mut s = 0.0;
                        for lj in 0..C {
                            s += blk[li * C + lj].into() * xb[lj];
                        }
                        acc[li] += s;
                    }
                }
                yb.copy_from_slice(&acc);
            });
    }

    fn spmv_any<V: Copy + Into<f64> + Sync>(&self, val: &[V], x: &[f64], y: &mut [f64]) {
        let (r, c) = (self.r, self.c);
        let bs = r * c;
        y.par_chunks_mut(r)
            .enumerate()
            .with_min_len(128)
            .for_each(|(ib, yb)| {
                yb.iter_mut().for_each(|v| *v = 0.0);
                for k in self.ptr[ib]..self.ptr[ib + 1] {
                    let j = self.ind[k] as usize;
                    let blk = &val[k * bs..(k + 1) * bs];
                    let xb = &x[j * c..(j + 1) * c];
                    for (li, yv) in yb.iter_mut().enumerate() {
                        let row = &blk[li * c..(li + 1) * c];
                        *yv += row
                            .iter()
                            .zip(xb)
                            .map(|(a, b)| (*a).into() * b)
                            .sum::<f64>();
                    }
                }
            });
    }

    /// The transpose (c × r blocks), its block rows filled on all threads (each thread scans the whole
    /// matrix and moves the blocks of its own range of columns).
    pub fn transpose(&self) -> Bsr {
        let (r, c) = (self.r, self.c);
        let bs = r * c;
        let mut cnt = vec![0usize; self.nbc + 1];
        for &j in &self.ind {
            cnt[j as usize + 1] += 1;
        }
        for j in 0..self.nbc {
            cnt[j + 1] += cnt[j];
        }
        let ptr = cnt;
        let nnz = self.ind.len();
        let mut ind = vec![0u32; nnz];
        let mut val = vec![0.0; self.val.len()];
        // Column ranges of about equal numbers of blocks.
        let parts = (2 * rayon::current_num_threads()).clamp(1, self.nbc.max(1));
        let mut bounds = vec![0usize];
        for p in 1..parts {
            let target = nnz * p / parts;
            let j = ptr.partition_point(|&x| x < target).min(self.nbc);
            bounds.push(j.max(*bounds.last().unwrap()));
        }
        bounds.push(self.nbc);
        let mut pieces: Vec<(usize, usize, &mut [u32], &mut [f64])> = Vec::new();
        let (mut ri, mut rv) = (ind.as_mut_slice(), val.as_mut_slice());
        for w in bounds.windows(2) {
            let len = ptr[w[1]] - ptr[w[0]];
            let (a, b) = std::mem::take(&mut ri).split_at_mut(len);
            let (x, y) = std::mem::take(&mut rv).split_at_mut(len * bs);
            pieces.push((w[0], w[1], a, x));
            ri = b;
            rv = y;
        }
        pieces.into_par_iter().for_each(|(j0, j1, ind, val)| {
            let base = ptr[j0];
            let mut next: Vec<usize> = ptr[j0..j1].iter().map(|&x| x - base).collect();
            for i in 0..self.nbr {
                for k in self.ptr[i]..self.ptr[i + 1] {
                    let j = self.ind[k] as usize;
                    if j < j0 || j >= j1 {
                        continue;
                    }
                    let dst = next[j - j0];
                    next[j - j0] += 1;
                    ind[dst] = i as u32;
                    let (src, out) = (
                        &self.val[k * bs..(k + 1) * bs],
                        &mut val[dst * bs..(dst + 1) * bs],
                    );
                    for a in 0..r {
                        for b in 0..c {
                            out[b * r + a] = src[a * c + b];
                        }
                    }
                }
            }
        });
        Bsr {
            nbr: self.nbc,
            nbc: self.nbr,
            r: c,
            c: r,
            ptr,
            ind,
            val,
            val32: Vec::new(),
        }
    }

    /// The scalar diagonal (square blocks).
    pub fn diagonal(&self) -> Vec<f64> {
        assert_eq!(self.r, self.c, "diagonal of non-square blocks");
        let r = self.r;
        let mut d = vec![0.0; self.rows()];
        for i in 0..self.nbr {
            if let Ok(p) = self.ind[self.ptr[i]..self.ptr[i + 1]].binary_search(&(i as u32)) {
                let blk = self.block(self.ptr[i] + p);
                for l in 0..r {
                    d[i * r + l] = blk[l * r + l];
                }
            }
        }
        d
    }

    /// The scalar CSR matrix (every stored block entry, zeros included, so the pattern is blockwise).
    pub fn to_csr(&self) -> CsMatI<f64, u32> {
        let (r, c) = (self.r, self.c);
        let bs = r * c;
        let mut indptr = Vec::with_capacity(self.rows() + 1);
        indptr.push(0u32);
        let mut ind = Vec::with_capacity(self.nnz());
        let mut val = Vec::with_capacity(self.nnz());
        for i in 0..self.nbr {
            for li in 0..r {
                for k in self.ptr[i]..self.ptr[i + 1] {
                    let j = self.ind[k] as usize;
                    for lj in 0..c {
                        ind.push((j * c + lj) as u32);
                        val.push(self.val[k * bs + li * c + lj]);
                    }
                }
                indptr.push(ind.len() as u32);
            }
        }
        CsMatI::new((self.rows(), self.cols()), indptr, ind, val)
    }
}

/// Row-parallel block Gustavson product C = A B (dense block accumulator per thread).
pub fn spgemm(a: &Bsr, b: &Bsr) -> Bsr {
    spgemm_skip(a, b, &[])
}

/// [`spgemm`] with the block rows `i` where `skip[i]` left empty (`skip` may be shorter than the rows).
pub fn spgemm_skip(a: &Bsr, b: &Bsr, skip: &[bool]) -> Bsr {
    assert_eq!(a.c, b.r, "spgemm: block shapes");
    assert_eq!(a.nbc, b.nbr, "spgemm: inner dimensions");
    let (r, m, c) = (a.r, a.c, b.c);
    let (abs, bbs, cbs) = (r * m, m * c, r * c);
    let (n, nc) = (a.nbr, b.nbc);
    let chunk = (n / (8 * rayon::current_num_threads().max(1))).clamp(16, 1 << 14);
    let parts: Vec<Vec<(Vec<u32>, Vec<f64>)>> = (0..n.div_ceil(chunk))
        .into_par_iter()
        .map(|ch| {
            let (r0, r1) = (ch * chunk, ((ch + 1) * chunk).min(n));
            let mut acc = vec![0.0f64; nc * cbs];
            let mut mark = vec![u32::MAX; nc];
            let mut cols: Vec<u32> = Vec::new();
            let mut out = Vec::with_capacity(r1 - r0);
            for i in r0..r1 {
                cols.clear();
                if skip.get(i).copied().unwrap_or(false) {
                    out.push((Vec::new(), Vec::new()));
                    continue;
                }
                for p in a.ptr[i]..a.ptr[i + 1] {
                    let k = a.ind[p] as usize;
                    let ab = &a.val[p * abs..(p + 1) * abs];
                    for q in b.ptr[k]..b.ptr[k + 1] {
                        let j = b.ind[q] as usize;
                        let dst = &mut acc[j * cbs..(j + 1) * cbs];
                        if mark[j] != i as u32 {
                            mark[j] = i as u32;
                            dst.iter_mut().for_each(|v| *v = 0.0);
                            cols.push(j as u32);
                        }
                        gemm_acc(r, m, c, ab, &b.val[q * bbs..(q + 1) * bbs], dst);
                    }
                }
                cols.sort_unstable();
                let mut val = Vec::with_capacity(cols.len() * cbs);
                for &j in &cols {
                    val.extend_from_slice(&acc[j as usize * cbs..(j as usize + 1) * cbs]);
                }
                out.push((cols.clone(), val));
            }
            out
        })
        .collect();
    Bsr::from_rows(n, nc, r, c, parts.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scalar CSR with a pseudo-random pattern and values (n × m).
    fn random_csr(n: usize, m: usize, seed: usize) -> CsMatI<f64, u32> {
        let mut tri = sprs::TriMatI::<f64, u32>::new((n, m));
        for i in 0..n {
            for k in 0..5 {
                let j = (i * 7 + k * 13 + seed * 31 + (i * k) % 11) % m;
                tri.add_triplet(i, j, ((i + 3 * j + seed) % 17) as f64 - 8.0);
            }
        }
        tri.to_csr()
    }

    fn dense(a: &CsMatI<f64, u32>) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; a.cols()]; a.rows()];
        for (i, row) in a.outer_iterator().enumerate() {
            for (j, v) in row.iter() {
                d[i][j] += v;
            }
        }
        d
    }

    #[test]
    fn block_products_transpose_and_spmv_match_scalar_ones() {
        // 12 × 18 scalars as 4 × 3 blocks of 3 × 6, times 18 × 12 as 3 × 2 blocks of 6 × 6.
        let (a, b) = (random_csr(12, 18, 1), random_csr(18, 12, 2));
        let to_bsr = |m: &CsMatI<f64, u32>, r: usize, c: usize| {
            let dm = dense(m);
            let rows = (0..m.rows() / r)
                .map(|ib| {
                    let (mut ind, mut val) = (Vec::new(), Vec::new());
                    for jb in 0..m.cols() / c {
                        let blk: Vec<f64> = (0..r)
                            .flat_map(|li| (0..c).map(move |lj| (li, lj)))
                            .map(|(li, lj)| dm[ib * r + li][jb * c + lj])
                            .collect();
                        if blk.iter().any(|&v| v != 0.0) {
                            ind.push(jb as u32);
                            val.extend(blk);
                        }
                    }
                    (ind, val)
                })
                .collect();
            Bsr::from_rows(m.rows() / r, m.cols() / c, r, c, rows)
        };
        let (ab, bb) = (to_bsr(&a, 3, 6), to_bsr(&b, 6, 6));
        let want = dense(&(&a * &b));
        let got = dense(&spgemm(&ab, &bb).to_csr());
        assert_eq!(got.len(), 12);
        for i in 0..12 {
            for j in 0..12 {
                assert!((got[i][j] - want[i][j]).abs() < 1e-12, "({i}, {j})");
            }
        }
        let t = dense(&ab.transpose().to_csr());
        let da = dense(&a);
        for i in 0..12 {
            for j in 0..18 {
                assert_eq!(t[j][i], da[i][j]);
            }
        }
        let x: Vec<f64> = (0..18).map(|i| i as f64 * 0.25 - 1.0).collect();
        let mut y = vec![0.0; 12];
        ab.spmv(&x, &mut y);
        for i in 0..12 {
            let w: f64 = (0..18).map(|j| da[i][j] * x[j]).sum();
            assert!((y[i] - w).abs() < 1e-12);
        }
        let mut ab32 = ab.clone();
        ab32.make_f32();
        let mut y32 = vec![0.0; 12];
        ab32.spmv_f32(&x, &mut y32);
        // Small integers are exact in f32.
        assert_eq!(y32, y);
    }

    #[test]
    fn from_csr_groups_by_position_and_pads_with_a_unit_diagonal() {
        // 5 scalar equations in 2 blocks of 3: block 0 holds equations 0, 1, 2, block 1 equations 3, 4 at
        // entries 0 and 2 (entry 1 padded).
        let a = random_csr(5, 5, 3);
        let pos = [0u32, 1, 2, 3, 5];
        let b = Bsr::from_csr(&a, &pos, 2, 3);
        let (da, db) = (dense(&a), dense(&b.to_csr()));
        for i in 0..5 {
            for j in 0..5 {
                assert_eq!(db[pos[i] as usize][pos[j] as usize], da[i][j]);
            }
        }
        assert_eq!(db[4][4], 1.0);
        assert!((0..6)
            .filter(|&j| j != 4)
            .all(|j| db[4][j] == 0.0 && db[j][4] == 0.0));
    }
}
