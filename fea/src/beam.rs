//! Two-node 3D Timoshenko beam (axial, torsion, bending and transverse shear in both principal planes).
//!
//! Local frame: x along the axis from node 1 to node 2; local y = normalize(up × x), z = x × y, where `up`
//! defaults to global Z (global X for a vertical beam). For a beam along global X this gives local y = Y, z = Z.
//!
//! The bending stiffness is the exact (interdependent-interpolation) Timoshenko element (Przemieniecki,
//! *Theory of Matrix Structural Analysis*, sec. 5.6) with the shear parameter
//! $\Phi_y = 12 E I_z / (G A_{sy} L^2)$ for bending in the x–y plane and $\Phi_z = 12 E I_y / (G A_{sz} L^2)$
//! in the x–z plane. Under end loads it reproduces the Timoshenko cantilever solution
//! $v = PL^3/(3EI) + PL/(G A_s)$ exactly.
use crate::error::{FeaError, Result};
use crate::material::Material;
use nalgebra::{Matrix3, SMatrix, Vector3};
use serde::Deserialize;

/// Beam cross-section. Dimensions in m. Local y is the "width" direction, local z the "height".
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Section {
    /// Solid rectangle, width `b` (along local y) × height `h` (along local z).
    Rectangle { b: f64, h: f64 },
    /// Rectangular tube, outer width `b` × outer height `h`, uniform wall `t`.
    RectTube { b: f64, h: f64, t: f64 },
    /// Round tube (or solid round bar with `t` = radius), outer diameter `d`, wall `t`.
    RoundTube { d: f64, t: f64 },
    /// General section. Shear areas absent (or zero) mean shear-rigid (Euler–Bernoulli) in that plane.
    General {
        a: f64,
        iy: f64,
        iz: f64,
        j: f64,
        #[serde(default)]
        asy: f64,
        #[serde(default)]
        asz: f64,
    },
}

/// Section properties derived from a [`Section`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionProps {
    /// Area, m².
    pub a: f64,
    /// Second moment about local y (bending in the x–z plane), m⁴.
    pub iy: f64,
    /// Second moment about local z (bending in the x–y plane), m⁴.
    pub iz: f64,
    /// Torsion constant, m⁴.
    pub j: f64,
    /// Shear area for shear along local y, m² (0 = shear-rigid).
    pub asy: f64,
    /// Shear area for shear along local z, m² (0 = shear-rigid).
    pub asz: f64,
}

impl Section {
    /// Properties; `nu` enters Cowper's shear coefficients.
    pub fn props(&self, name: &str, nu: f64) -> Result<SectionProps> {
        let bad = |m: String| FeaError::BadSection {
            name: name.to_string(),
            message: m,
        };
        let pos = |v: f64, what: &str| -> Result<()> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(bad(format!("{what} = {v} must be positive")))
            }
        };
        match *self {
            Section::Rectangle { b, h } => {
                pos(b, "b")?;
                pos(h, "h")?;
                let (long, short) = if b >= h { (b, h) } else { (h, b) };
                // Saint-Venant torsion constant, series approximation (error < 0.5 %).
                let j = long
                    * short.powi(3)
                    * (1.0 / 3.0
                        - 0.21 * short / long * (1.0 - short.powi(4) / (12.0 * long.powi(4))));
                // Cowper's shear coefficient of a rectangle.
                let k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
                Ok(SectionProps {
                    a: b * h,
                    iy: b * h.powi(3) / 12.0,
                    iz: h * b.powi(3) / 12.0,
                    j,
                    asy: k * b * h,
                    asz: k * b * h,
                })
            }
            Section::RectTube { b, h, t } => {
                pos(b, "b")?;
                pos(h, "h")?;
                pos(t, "t")?;
                if 2.0 * t >= b.min(h) {
                    return Err(bad(format!(
                        "wall t = {t} m must be below half of min(b, h) = {} m",
                        b.min(h) / 2.0
                    )));
                }
                let (bi, hi) = (b - 2.0 * t, h - 2.0 * t);
                // Bredt's thin-walled torsion constant on the wall mid-line.
                let (bm, hm) = (b - t, h - t);
                let j = 4.0 * (bm * hm).powi(2) * t / (2.0 * (bm + hm));
                // Shear carried by the walls parallel to the shear force.
                Ok(SectionProps {
                    a: b * h - bi * hi,
                    iy: (b * h.powi(3) - bi * hi.powi(3)) / 12.0,
                    iz: (h * b.powi(3) - hi * bi.powi(3)) / 12.0,
                    j,
                    asy: 2.0 * t * b,
                    asz: 2.0 * t * h,
                })
            }
            Section::RoundTube { d, t } => {
                pos(d, "d")?;
                pos(t, "t")?;
                if 2.0 * t > d {
                    return Err(bad(format!(
                        "wall t = {t} m exceeds the radius {} m",
                        d / 2.0
                    )));
                }
                let ro = d / 2.0;
                let ri = ro - t;
                let a = std::f64::consts::PI * (ro * ro - ri * ri);
                let i = std::f64::consts::PI / 4.0 * (ro.powi(4) - ri.powi(4));
                // Cowper's shear coefficient of a hollow circle.
                let m = ri / ro;
                let m2 = (1.0 + m * m).powi(2);
                let k =
                    6.0 * (1.0 + nu) * m2 / ((7.0 + 6.0 * nu) * m2 + (20.0 + 12.0 * nu) * m * m);
                Ok(SectionProps {
                    a,
                    iy: i,
                    iz: i,
                    j: 2.0 * i,
                    asy: k * a,
                    asz: k * a,
                })
            }
            Section::General {
                a,
                iy,
                iz,
                j,
                asy,
                asz,
            } => {
                pos(a, "A")?;
                pos(iy, "Iy")?;
                pos(iz, "Iz")?;
                pos(j, "J")?;
                if !(asy >= 0.0 && asz >= 0.0) {
                    return Err(bad(format!(
                        "shear areas asy = {asy}, asz = {asz} must be >= 0"
                    )));
                }
                Ok(SectionProps {
                    a,
                    iy,
                    iz,
                    j,
                    asy,
                    asz,
                })
            }
        }
    }
}

/// Rotation matrix whose rows are the local x, y, z axes (global components).
pub fn local_frame(x1: &Vector3<f64>, x2: &Vector3<f64>, up: Option<Vector3<f64>>) -> Matrix3<f64> {
    let ex = (x2 - x1).normalize();
    let up = up.unwrap_or_else(|| {
        if ex.z.abs() < 0.999 {
            Vector3::z()
        } else {
            Vector3::x()
        }
    });
    let ey = up.cross(&ex);
    assert!(
        ey.norm() > 1e-9,
        "beam `up` vector is parallel to the beam axis"
    );
    let ey = ey.normalize();
    let ez = ex.cross(&ey);
    Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()])
}

/// Local 12x12 stiffness, DOF order [u1 v1 w1 θx1 θy1 θz1 u2 v2 w2 θx2 θy2 θz2].
pub fn local_stiffness(mat: &Material, p: &SectionProps, l: f64) -> SMatrix<f64, 12, 12> {
    let e = mat.e;
    let g = mat.g();
    let mut k = SMatrix::<f64, 12, 12>::zeros();
    let ea = e * p.a / l;
    k[(0, 0)] = ea;
    k[(6, 6)] = ea;
    k[(0, 6)] = -ea;
    k[(6, 0)] = -ea;
    let gj = g * p.j / l;
    k[(3, 3)] = gj;
    k[(9, 9)] = gj;
    k[(3, 9)] = -gj;
    k[(9, 3)] = -gj;
    let phi = |ei: f64, as_: f64| {
        if as_ > 0.0 {
            12.0 * ei / (g * as_ * l * l)
        } else {
            0.0
        }
    };
    // x–y plane: v, θz with s = +1; x–z plane: w, θy with s = -1.
    for (ei, as_, dv, dr, s) in [
        (e * p.iz, p.asy, 1usize, 5usize, 1.0),
        (e * p.iy, p.asz, 2, 4, -1.0),
    ] {
        let ph = phi(ei, as_);
        let c = ei / (l.powi(3) * (1.0 + ph));
        let idx = [dv, dr, dv + 6, dr + 6];
        let m = [
            [12.0, s * 6.0 * l, -12.0, s * 6.0 * l],
            [
                s * 6.0 * l,
                (4.0 + ph) * l * l,
                -s * 6.0 * l,
                (2.0 - ph) * l * l,
            ],
            [-12.0, -s * 6.0 * l, 12.0, -s * 6.0 * l],
            [
                s * 6.0 * l,
                (2.0 - ph) * l * l,
                -s * 6.0 * l,
                (4.0 + ph) * l * l,
            ],
        ];
        for a in 0..4 {
            for b in 0..4 {
                k[(idx[a], idx[b])] = c * m[a][b];
            }
        }
    }
    k
}

/// Global 12x12 stiffness of a beam from `x1` to `x2`.
pub fn stiffness(
    mat: &Material,
    p: &SectionProps,
    x1: &Vector3<f64>,
    x2: &Vector3<f64>,
    up: Option<Vector3<f64>>,
) -> SMatrix<f64, 12, 12> {
    let l = (x2 - x1).norm();
    let r = local_frame(x1, x2, up);
    let kl = local_stiffness(mat, p, l);
    let mut t = SMatrix::<f64, 12, 12>::zeros();
    for b in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(&r);
    }
    t.transpose() * kl * t
}

/// Consistent nodal load (global, 12) of a uniform line load `q` (N/m, global components) on the beam.
pub fn uniform_load(
    q: &Vector3<f64>,
    x1: &Vector3<f64>,
    x2: &Vector3<f64>,
    up: Option<Vector3<f64>>,
) -> [f64; 12] {
    let l = (x2 - x1).norm();
    let r = local_frame(x1, x2, up);
    let ql = r * q;
    // Fixed-end forces (independent of the shear parameter for a uniform load).
    let mut f = [0.0; 12];
    let loc = [
        ql.x * l / 2.0,
        ql.y * l / 2.0,
        ql.z * l / 2.0,
        0.0,
        -ql.z * l * l / 12.0,
        ql.y * l * l / 12.0,
        ql.x * l / 2.0,
        ql.y * l / 2.0,
        ql.z * l / 2.0,
        0.0,
        ql.z * l * l / 12.0,
        -ql.y * l * l / 12.0,
    ];
    let rt = r.transpose();
    for b in 0..4 {
        let v = rt * Vector3::new(loc[3 * b], loc[3 * b + 1], loc[3 * b + 2]);
        f[3 * b] = v.x;
        f[3 * b + 1] = v.y;
        f[3 * b + 2] = v.z;
    }
    f
}

/// Local end forces (12) of a beam from its global nodal displacements: internal forces for output.
pub fn end_forces(
    mat: &Material,
    p: &SectionProps,
    x1: &Vector3<f64>,
    x2: &Vector3<f64>,
    up: Option<Vector3<f64>>,
    u: &[f64; 12],
) -> [f64; 12] {
    let l = (x2 - x1).norm();
    let r = local_frame(x1, x2, up);
    let kl = local_stiffness(mat, p, l);
    let mut ul = SMatrix::<f64, 12, 1>::zeros();
    for b in 0..4 {
        let v = r * Vector3::new(u[3 * b], u[3 * b + 1], u[3 * b + 2]);
        ul[3 * b] = v.x;
        ul[3 * b + 1] = v.y;
        ul[3 * b + 2] = v.z;
    }
    let f = kl * ul;
    let mut out = [0.0; 12];
    out.copy_from_slice(f.as_slice());
    out
}
