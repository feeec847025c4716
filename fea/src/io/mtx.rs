//! Matrix Market export of the assembled system: the stiffness as `coordinate real symmetric` (lower
//! triangle, 1-based) and a load vector as `array real general`, for comparisons with other solvers
//! (CHOLMOD through scikit-sparse, SciPy).
use sprs::CsMatI;
use std::fmt::Write;

/// The lower triangle of the symmetric matrix `k` in Matrix Market coordinate format.
pub fn symmetric(k: &CsMatI<f64, u32>) -> String {
    let n = k.rows();
    let lower: usize = k
        .outer_iterator()
        .enumerate()
        .map(|(i, r)| r.indices().iter().filter(|&&j| (j as usize) <= i).count())
        .sum();
    let mut s = String::with_capacity(lower * 40 + 200);
    s.push_str("%%MatrixMarket matrix coordinate real symmetric\n");
    s.push_str(
        "% stiffness matrix assembled by the fea crate of biped-cosim (supports eliminated)\n",
    );
    let _ = writeln!(s, "{n} {n} {lower}");
    for (i, r) in k.outer_iterator().enumerate() {
        for (j, v) in r.iter() {
            if j <= i {
                let _ = writeln!(s, "{} {} {:.17e}", i + 1, j + 1, v);
            }
        }
    }
    s
}

/// A dense column vector in Matrix Market array format.
pub fn vector(b: &[f64]) -> String {
    let mut s = String::with_capacity(b.len() * 26 + 100);
    s.push_str("%%MatrixMarket matrix array real general\n");
    let _ = writeln!(s, "{} 1", b.len());
    for v in b {
        let _ = writeln!(s, "{v:.17e}");
    }
    s
}
