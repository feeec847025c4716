//! Quadratic solid elements: 10-node tetrahedron and 20-node serendipity hexahedron, node order as VTK and
//! CalculiX (C3D10, C3D20). Stiffness $K_e = \int B^T D B\,dV$ by Gauss quadrature (tet10: 4 points, exact for
//! straight sides; hex20: 3×3×3, full integration, so no hourglass modes).
use crate::error::{FeaError, Result};
use crate::material::Material;
use nalgebra::{DMatrix, Matrix3, SMatrix, Vector3};

/// Kind of solid element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolidKind {
    Tet10,
    Hex20,
}

impl SolidKind {
    /// Number of nodes.
    pub fn n_nodes(self) -> usize {
        match self {
            SolidKind::Tet10 => 10,
            SolidKind::Hex20 => 20,
        }
    }
    /// Name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            SolidKind::Tet10 => "tet10",
            SolidKind::Hex20 => "hex20",
        }
    }
    /// Corner count.
    pub fn n_corners(self) -> usize {
        match self {
            SolidKind::Tet10 => 4,
            SolidKind::Hex20 => 8,
        }
    }
}

/// Edges (corner pairs) of the midside nodes, in node order after the corners.
pub const TET10_EDGES: [[usize; 2]; 6] = [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];
/// Edges of the hex20 midside nodes 8..19 (VTK / CalculiX order).
pub const HEX20_EDGES: [[usize; 2]; 12] = [
    [0, 1],
    [1, 2],
    [2, 3],
    [3, 0],
    [4, 5],
    [5, 6],
    [6, 7],
    [7, 4],
    [0, 4],
    [1, 5],
    [2, 6],
    [3, 7],
];
const HEX_CORNERS: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// Natural coordinates of node `i`.
pub fn node_natural(kind: SolidKind, i: usize) -> [f64; 3] {
    match kind {
        SolidKind::Tet10 => {
            const C: [[f64; 3]; 4] = [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ];
            if i < 4 {
                C[i]
            } else {
                let [a, b] = TET10_EDGES[i - 4];
                [
                    (C[a][0] + C[b][0]) / 2.0,
                    (C[a][1] + C[b][1]) / 2.0,
                    (C[a][2] + C[b][2]) / 2.0,
                ]
            }
        }
        SolidKind::Hex20 => {
            if i < 8 {
                HEX_CORNERS[i]
            } else {
                let [a, b] = HEX20_EDGES[i - 8];
                let (p, q) = (HEX_CORNERS[a], HEX_CORNERS[b]);
                [
                    (p[0] + q[0]) / 2.0,
                    (p[1] + q[1]) / 2.0,
                    (p[2] + q[2]) / 2.0,
                ]
            }
        }
    }
}

/// Shape functions N (n) and their natural derivatives dN (n × 3) at natural point `x`.
pub fn shape(kind: SolidKind, x: [f64; 3], n: &mut [f64], dn: &mut [[f64; 3]]) {
    match kind {
        SolidKind::Tet10 => {
            let l = [1.0 - x[0] - x[1] - x[2], x[0], x[1], x[2]];
            // dL_k/dξ_j
            let dl = [
                [-1.0, -1.0, -1.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ];
            for k in 0..4 {
                n[k] = l[k] * (2.0 * l[k] - 1.0);
                for j in 0..3 {
                    dn[k][j] = (4.0 * l[k] - 1.0) * dl[k][j];
                }
            }
            for (m, [a, b]) in TET10_EDGES.iter().enumerate() {
                n[4 + m] = 4.0 * l[*a] * l[*b];
                for j in 0..3 {
                    dn[4 + m][j] = 4.0 * (dl[*a][j] * l[*b] + l[*a] * dl[*b][j]);
                }
            }
        }
        SolidKind::Hex20 => {
            for i in 0..20 {
                let c = node_natural(kind, i);
                let (a, b, g) = (1.0 + c[0] * x[0], 1.0 + c[1] * x[1], 1.0 + c[2] * x[2]);
                if i < 8 {
                    let s = c[0] * x[0] + c[1] * x[1] + c[2] * x[2] - 2.0;
                    n[i] = 0.125 * a * b * g * s;
                    dn[i][0] = 0.125 * c[0] * b * g * (s + a);
                    dn[i][1] = 0.125 * c[1] * a * g * (s + b);
                    dn[i][2] = 0.125 * c[2] * a * b * (s + g);
                } else {
                    // One natural coordinate is zero at a midside node.
                    let z = (0..3).find(|&k| c[k] == 0.0).expect("midside node");
                    let q = 1.0 - x[z] * x[z];
                    let f = [a, b, g];
                    let mut prod = 0.25 * q;
                    for k in 0..3 {
                        if k != z {
                            prod *= f[k];
                        }
                    }
                    n[i] = prod;
                    for j in 0..3 {
                        dn[i][j] = if j == z {
                            let mut p = 0.25 * (-2.0 * x[z]);
                            for k in 0..3 {
                                if k != z {
                                    p *= f[k];
                                }
                            }
                            p
                        } else {
                            let mut p = 0.25 * q * c[j];
                            for k in 0..3 {
                                if k != z && k != j {
                                    p *= f[k];
                                }
                            }
                            p
                        };
                    }
                }
            }
        }
    }
}

/// Quadrature points (natural coordinates) and weights.
pub fn quadrature(kind: SolidKind) -> Vec<([f64; 3], f64)> {
    match kind {
        SolidKind::Tet10 => {
            let a = 0.585_410_196_624_968_5;
            let b = 0.138_196_601_125_010_5;
            let w = 1.0 / 24.0;
            vec![
                ([b, b, b], w),
                ([a, b, b], w),
                ([b, a, b], w),
                ([b, b, a], w),
            ]
        }
        SolidKind::Hex20 => {
            let p = (0.6f64).sqrt();
            let g = [(-p, 5.0 / 9.0), (0.0, 8.0 / 9.0), (p, 5.0 / 9.0)];
            let mut q = Vec::with_capacity(27);
            for &(x, wx) in &g {
                for &(y, wy) in &g {
                    for &(z, wz) in &g {
                        q.push(([x, y, z], wx * wy * wz));
                    }
                }
            }
            q
        }
    }
}

/// Jacobian determinant and global shape derivatives at natural point `x`.
fn global_derivs(
    kind: SolidKind,
    coords: &[Vector3<f64>],
    x: [f64; 3],
    n: &mut [f64],
    dn: &mut [[f64; 3]],
    dg: &mut [[f64; 3]],
) -> f64 {
    shape(kind, x, n, dn);
    let mut j = Matrix3::zeros();
    for (c, d) in coords.iter().zip(dn.iter()) {
        for r in 0..3 {
            for s in 0..3 {
                j[(r, s)] += d[r] * c[s];
            }
        }
    }
    let det = j.determinant();
    let ji = j.try_inverse().unwrap_or_else(Matrix3::zeros);
    for (d, g) in dn.iter().zip(dg.iter_mut()) {
        let v = ji * Vector3::new(d[0], d[1], d[2]);
        *g = [v.x, v.y, v.z];
    }
    det
}

/// Checks that det J > 0 at the quadrature points and the corners (catches inverted and collapsed elements).
pub fn check_geometry(kind: SolidKind, coords: &[Vector3<f64>], element: usize) -> Result<()> {
    let nn = kind.n_nodes();
    let (mut n, mut dn, mut dg) = (vec![0.0; nn], vec![[0.0; 3]; nn], vec![[0.0; 3]; nn]);
    let mut scale = 0.0f64;
    for c in coords {
        scale = scale.max((c - coords[0]).norm());
    }
    let tol = 1e-12 * scale.powi(3).max(f64::MIN_POSITIVE);
    // (natural point, whether a corner, index); the message is formatted only for a bad element.
    let pts = quadrature(kind)
        .into_iter()
        .enumerate()
        .map(|(i, (p, _))| (p, false, i))
        .chain((0..kind.n_corners()).map(|i| (node_natural(kind, i), true, i)));
    for (p, corner, i) in pts {
        let det = global_derivs(kind, coords, p, &mut n, &mut dn, &mut dg);
        if !(det > tol) {
            return Err(FeaError::BadElement {
                element,
                kind: kind.name(),
                det_j: det,
                where_: if corner {
                    format!("corner node {i}")
                } else {
                    format!("quadrature point {i}")
                },
                origin: None,
            });
        }
    }
    Ok(())
}

/// Element stiffness (3n × 3n, DOF order x1 y1 z1 x2 ...). Geometry must have been checked.
///
/// Isotropic closed form of $B^T D B$ per node pair (no zero-heavy B product):
/// $K_{ab,ij} = \int \lambda\,N_{a,i}N_{b,j} + \mu\,N_{a,j}N_{b,i} + \mu\,\delta_{ij}\,\nabla N_a\cdot\nabla N_b\,dV$.
pub fn stiffness(kind: SolidKind, mat: &Material, coords: &[Vector3<f64>]) -> DMatrix<f64> {
    let nn = kind.n_nodes();
    assert_eq!(
        coords.len(),
        nn,
        "expected {nn} nodes, got {}",
        coords.len()
    );
    let (e, nu) = (mat.e, mat.nu);
    let lam = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = mat.g();
    let mut k = DMatrix::<f64>::zeros(3 * nn, 3 * nn);
    let (mut n, mut dn, mut dg) = (vec![0.0; nn], vec![[0.0; 3]; nn], vec![[0.0; 3]; nn]);
    for (p, w) in quadrature(kind) {
        let det = global_derivs(kind, coords, p, &mut n, &mut dn, &mut dg);
        let f = det * w;
        let (l, m) = (lam * f, mu * f);
        for a in 0..nn {
            let ga = dg[a];
            for b in 0..nn {
                let gb = dg[b];
                let dot = ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
                for i in 0..3 {
                    for j in 0..3 {
                        let mut v = l * ga[i] * gb[j] + m * ga[j] * gb[i];
                        if i == j {
                            v += m * dot;
                        }
                        k[(3 * a + i, 3 * b + j)] += v;
                    }
                }
            }
        }
    }
    k
}

/// Element stiffness by the explicit $\int B^T D B\,dV$ (reference for [`stiffness`] in tests).
pub fn stiffness_btdb(kind: SolidKind, mat: &Material, coords: &[Vector3<f64>]) -> DMatrix<f64> {
    let nn = kind.n_nodes();
    let d = mat.d_matrix();
    let mut k = DMatrix::<f64>::zeros(3 * nn, 3 * nn);
    let (mut n, mut dn, mut dg) = (vec![0.0; nn], vec![[0.0; 3]; nn], vec![[0.0; 3]; nn]);
    let mut b = DMatrix::<f64>::zeros(6, 3 * nn);
    for (p, w) in quadrature(kind) {
        let det = global_derivs(kind, coords, p, &mut n, &mut dn, &mut dg);
        fill_b(&dg, &mut b);
        let db = d * &b * (det * w);
        k.gemm_tr(1.0, &b, &db, 1.0);
    }
    k
}

fn fill_b(dg: &[[f64; 3]], b: &mut DMatrix<f64>) {
    for (a, g) in dg.iter().enumerate() {
        let c = 3 * a;
        b[(0, c)] = g[0];
        b[(1, c + 1)] = g[1];
        b[(2, c + 2)] = g[2];
        b[(3, c)] = g[1];
        b[(3, c + 1)] = g[0];
        b[(4, c + 1)] = g[2];
        b[(4, c + 2)] = g[1];
        b[(5, c)] = g[2];
        b[(5, c + 2)] = g[0];
    }
}

/// Consistent nodal forces (3n) of a uniform body force `f` (N/m³).
pub fn body_load(kind: SolidKind, coords: &[Vector3<f64>], f: &Vector3<f64>) -> Vec<f64> {
    let nn = kind.n_nodes();
    let (mut n, mut dn, mut dg) = (vec![0.0; nn], vec![[0.0; 3]; nn], vec![[0.0; 3]; nn]);
    let mut out = vec![0.0; 3 * nn];
    for (p, w) in quadrature(kind) {
        let det = global_derivs(kind, coords, p, &mut n, &mut dn, &mut dg);
        for a in 0..nn {
            for r in 0..3 {
                out[3 * a + r] += n[a] * f[r] * det * w;
            }
        }
    }
    out
}

/// Volume by quadrature, m³.
pub fn volume(kind: SolidKind, coords: &[Vector3<f64>]) -> f64 {
    let nn = kind.n_nodes();
    let (mut n, mut dn, mut dg) = (vec![0.0; nn], vec![[0.0; 3]; nn], vec![[0.0; 3]; nn]);
    quadrature(kind)
        .into_iter()
        .map(|(p, w)| global_derivs(kind, coords, p, &mut n, &mut dn, &mut dg) * w)
        .sum()
}

/// Stress (Voigt, Pa) at each node of the element from its nodal displacements `u` (3n).
pub fn nodal_stress(
    kind: SolidKind,
    mat: &Material,
    coords: &[Vector3<f64>],
    u: &[f64],
) -> Vec<[f64; 6]> {
    let nn = kind.n_nodes();
    let d: SMatrix<f64, 6, 6> = mat.d_matrix();
    let (mut n, mut dn, mut dg) = (vec![0.0; nn], vec![[0.0; 3]; nn], vec![[0.0; 3]; nn]);
    let mut b = DMatrix::<f64>::zeros(6, 3 * nn);
    let uv = nalgebra::DVector::from_column_slice(u);
    (0..nn)
        .map(|i| {
            global_derivs(
                kind,
                coords,
                node_natural(kind, i),
                &mut n,
                &mut dn,
                &mut dg,
            );
            fill_b(&dg, &mut b);
            let eps = &b * &uv;
            let s = d * SMatrix::<f64, 6, 1>::from_column_slice(eps.as_slice());
            [s[0], s[1], s[2], s[3], s[4], s[5]]
        })
        .collect()
}
