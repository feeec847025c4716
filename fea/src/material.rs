//! Isotropic linear elastic material (Hooke's law in Voigt form).
use crate::error::{FeaError, Result};
use nalgebra::SMatrix;
use serde::Deserialize;

/// Isotropic linear elastic material, SI units.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Young's modulus E, Pa.
    pub e: f64,
    /// Poisson's ratio nu.
    pub nu: f64,
    /// Density, kg/m³.
    #[serde(default)]
    pub density: f64,
}

impl Material {
    /// AL6061 as in Lim (2007) Table 5.1: E = 68.9 GPa, nu = 0.35 (as printed, A-28), rho = 2710 kg/m³.
    pub fn al6061() -> Self {
        Material {
            e: 68.9e9,
            nu: 0.35,
            density: 2710.0,
        }
    }

    /// Shear modulus G = E / (2 (1 + nu)), Pa.
    pub fn g(&self) -> f64 {
        self.e / (2.0 * (1.0 + self.nu))
    }

    /// Checks 0 < E, -1 < nu < 0.5, density >= 0.
    pub fn validate(&self, name: &str) -> Result<()> {
        let bad = |m: &str| FeaError::BadMaterial {
            name: name.to_string(),
            e: self.e,
            nu: self.nu,
            message: m.to_string(),
        };
        if !(self.e.is_finite() && self.e > 0.0) {
            return Err(bad("elastic modulus must be positive"));
        }
        if !(self.nu > -1.0 && self.nu < 0.5) {
            return Err(bad("Poisson's ratio must lie in (-1, 0.5)"));
        }
        if !(self.density.is_finite() && self.density >= 0.0) {
            return Err(bad(&format!("density {} kg/m³ must be >= 0", self.density)));
        }
        Ok(())
    }

    /// Elasticity matrix D (6x6) for Voigt strain [xx, yy, zz, 2xy, 2yz, 2zx].
    pub fn d_matrix(&self) -> SMatrix<f64, 6, 6> {
        let (e, nu) = (self.e, self.nu);
        let lam = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        let mu = self.g();
        let mut d = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..3 {
            for j in 0..3 {
                d[(i, j)] = lam;
            }
            d[(i, i)] = lam + 2.0 * mu;
            d[(i + 3, i + 3)] = mu;
        }
        d
    }
}

/// Von Mises equivalent stress of a Voigt stress vector [xx, yy, zz, xy, yz, zx], Pa.
pub fn von_mises(s: &[f64; 6]) -> f64 {
    let [xx, yy, zz, xy, yz, zx] = *s;
    (0.5 * ((xx - yy).powi(2) + (yy - zz).powi(2) + (zz - xx).powi(2))
        + 3.0 * (xy * xy + yz * yz + zx * zx))
        .sqrt()
}
