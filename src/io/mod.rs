//! File formats: TOML configs, CSV, URDF, SVG plots. Numerics never see these.

pub mod csv;
pub mod gait_output;
pub mod svg;
pub mod urdf;

use std::path::{Path, PathBuf};

/// Writes `files` (name, contents) into directory `dir`, creating it, each through a temporary file and a
/// rename so that no half-written file is ever left behind. Called only after every result is computed.
pub fn write_outputs(dir: &Path, files: &[(String, Vec<u8>)]) -> std::io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::with_capacity(files.len());
    for (name, bytes) in files {
        let path = dir.join(name);
        let tmp = dir.join(format!(".{name}.tmp"));
        std::fs::write(&tmp, bytes)?;
        std::fs::rename(&tmp, &path)?;
        written.push(path);
    }
    Ok(written)
}
