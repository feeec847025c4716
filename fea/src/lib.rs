//! The structural check tool: a compact linear-static finite-element module.
//!
//! - [`beam`]: 3D Timoshenko beam, sections;
//! - [`solid`]: tet10 and hex20 solids;
//! - [`model`]: nodes, elements, groups, supports, loads, rigid couplings, gravity;
//! - [`assembly`]: DOF numbering (exact elimination of supports and couplings), sparsity pattern once,
//!   parallel refill;
//! - [`solver`]: sparse direct Cholesky (faer) and preconditioned CG, rigid-body-mode check;
//! - [`amg`]: smoothed-aggregation algebraic multigrid for elasticity, the CG preconditioner;
//! - [`bsr`]: block sparse rows (fixed block shape), the storage of the multigrid's set-up and cycle;
//! - [`progress`]: the progress line of long solves on stderr;
//! - [`analysis`]: one linear-static solve with displacements, reactions and von Mises stress;
//! - [`generate`]: parametric meshes (bars, tubes);
//! - [`io`]: TOML model files, Gmsh `.msh` 4.1, CSV, VTU, CalculiX `.inp`, SVG.
//!
//! The crate is generic: the KUBIR-2 arm's structure and its deflection study live in the `biped-cosim` crate
//! (`arm::structure`, `studies::deflection`).
#![deny(unsafe_code)]
// Index loops mirror the element formulas (i, j, k over DOFs); `!(x > tol)` is deliberate: it also rejects NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod amg;
pub mod analysis;
pub mod assembly;
pub mod beam;
pub mod bsr;
pub mod error;
pub mod generate;
pub mod io;
pub mod material;
pub mod model;
pub mod progress;
pub mod solid;
pub mod solver;

pub use error::{FeaError, Result};
