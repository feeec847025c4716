//! File formats: the TOML model, Gmsh `.msh` 4.1 input, CSV / VTU / CalculiX `.inp` / Matrix Market output.
//! (Figures are drawn by the root crate's `io::plot`; this crate keeps only the data.)
//! Every writer writes to a temporary file beside the target and renames it, so a failure leaves no partial file.
use crate::error::{FeaError, Result};
use std::path::Path;

pub mod csv;
pub mod inp;
pub mod msh;
pub mod mtx;
pub mod toml_model;
pub mod vtu;

/// Writes `contents` atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    std::fs::write(&tmp, contents).map_err(|e| FeaError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| FeaError::io(path, e))
}
