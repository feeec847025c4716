//! The crate's one error type. Contract violations (wrong dimensions, indices out of range inside the numerics)
//! panic; data and I/O problems return [`FeaError`].
use std::path::PathBuf;

/// Errors from building, solving or writing a finite-element model.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum FeaError {
    /// An I/O operation on `path` failed.
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The model file could not be parsed.
    #[error("cannot parse model {path}: {message}")]
    Parse { path: PathBuf, message: String },
    /// A Gmsh file could not be read.
    #[error("Gmsh file {path}, line {line}: {message}")]
    Msh {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// A material has non-physical constants.
    #[error("material `{name}`: {message} (E = {e} Pa, nu = {nu})")]
    BadMaterial {
        name: String,
        e: f64,
        nu: f64,
        message: String,
    },
    /// A beam section has non-physical properties.
    #[error("section `{name}`: {message}")]
    BadSection { name: String, message: String },
    /// An element has zero or negative volume (or Jacobian) somewhere. `element` is the model's index;
    /// `origin` names the element in its source file (Gmsh tag and line) when it came from one.
    #[error(
        "{} ({kind}) is degenerate or inverted: det J = {det_j:.3e} at {where_}",
        element_label(.element, .origin)
    )]
    BadElement {
        element: usize,
        kind: &'static str,
        det_j: f64,
        where_: String,
        origin: Option<String>,
    },
    /// A beam has zero length.
    #[error("beam element {element} has length {length:.3e} m")]
    ZeroLengthBeam { element: usize, length: f64 },
    /// A name (node group, material, section) was referenced but is not defined.
    #[error("unknown {what} `{name}` (known: {known})")]
    UnknownName {
        what: &'static str,
        name: String,
        known: String,
    },
    /// A node index is out of range in the model data.
    #[error("{context}: node {node} does not exist (model has {n_nodes} nodes)")]
    BadNode {
        context: String,
        node: usize,
        n_nodes: usize,
    },
    /// The model data is inconsistent in some other way.
    #[error("invalid model: {0}")]
    Invalid(String),
    /// The supports leave rigid-body modes free.
    #[error("model is under-constrained: free rigid-body mode(s): {modes}")]
    Unconstrained { modes: String },
    /// The stiffness matrix is singular or not positive definite (e.g. a loose part).
    #[error("stiffness matrix is singular or indefinite: non-positive pivot at equation {equation} of {n_eq} (node {node}, dof {dof})")]
    Singular {
        equation: usize,
        n_eq: usize,
        node: usize,
        dof: &'static str,
    },
    /// The iterative solver did not reach the tolerance.
    #[error("conjugate gradient did not converge: relative residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})")]
    NoConvergence {
        iterations: usize,
        residual: f64,
        tolerance: f64,
    },
    /// The sparse direct solver failed for a non-numeric reason (memory).
    #[error("sparse factorisation failed: {0}")]
    Factor(String),
}

impl FeaError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        FeaError::Io {
            path: path.into(),
            source,
        }
    }
}

fn element_label(element: &usize, origin: &Option<String>) -> String {
    match origin {
        Some(o) => o.clone(),
        None => format!("element {element}"),
    }
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, FeaError>;
