//! File formats of the arm: the TOML arm data, CSV tables (states in, results out, the seed's tables), the
//! URDF export and small SVG line plots. Numerics never see these; everything here converts to plain types.

use super::error::{ArmError, ArmResult};
use super::model::ArmModel;
use super::params::ArmParams;
use std::fmt::Write as _;
use std::path::Path;

/// Default data file of the arm, relative to the repository root.
pub const DEFAULT_DATA: &str = "data/kubir2.toml";

/// The arm data as shipped in the repository, compiled in (so the CLI and the FMU need no file).
pub const BUILTIN_TOML: &str = include_str!("../../data/kubir2.toml");

/// Parses arm data from TOML text (`file` names it in errors).
pub fn params_from_toml(text: &str, file: &str) -> ArmResult<ArmParams> {
    toml::from_str(text).map_err(|source| ArmError::Toml {
        file: file.to_string(),
        source,
    })
}

/// Reads and validates an arm data file.
pub fn load_model(path: &Path) -> ArmResult<ArmModel> {
    let text = std::fs::read_to_string(path).map_err(|source| ArmError::Io {
        path: path.display().to_string(),
        source,
    })?;
    ArmModel::from_params(&params_from_toml(&text, &path.display().to_string())?)
}

/// The built-in arm ([`BUILTIN_TOML`]).
pub fn builtin_model() -> ArmResult<ArmModel> {
    ArmModel::from_params(&params_from_toml(BUILTIN_TOML, DEFAULT_DATA)?)
}

/// A numeric CSV table: header and rows of `f64`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Index of column `name`.
    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// All values of column `name`.
    pub fn column(&self, name: &str, file: &str) -> ArmResult<Vec<f64>> {
        let c = self.col(name).ok_or_else(|| ArmError::BadHeader {
            file: file.to_string(),
            reason: format!("missing column `{name}` (have: {})", self.header.join(",")),
        })?;
        Ok(self.rows.iter().map(|r| r[c]).collect())
    }
}

/// Parses a numeric CSV (comma-separated, one header row, `#` comment lines and blank lines skipped).
pub fn parse_csv(text: &str, file: &str) -> ArmResult<Table> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#')
    });
    let (_, head) = lines.next().ok_or_else(|| ArmError::BadHeader {
        file: file.to_string(),
        reason: "empty file".into(),
    })?;
    let header: Vec<String> = head.split(',').map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (ln, l) in lines {
        let fields: Vec<&str> = l.split(',').map(|s| s.trim()).collect();
        if fields.len() != header.len() {
            return Err(ArmError::BadRow {
                file: file.to_string(),
                line: ln + 1,
                reason: format!("{} fields, header has {}", fields.len(), header.len()),
            });
        }
        let mut row = Vec::with_capacity(fields.len());
        for (f, h) in fields.iter().zip(&header) {
            let v: f64 = f.parse().map_err(|_| ArmError::BadRow {
                file: file.to_string(),
                line: ln + 1,
                reason: format!("column `{h}`: `{f}` is not a number"),
            })?;
            row.push(v);
        }
        rows.push(row);
    }
    Ok(Table { header, rows })
}

/// Reads a numeric CSV file.
pub fn read_csv(path: &Path) -> ArmResult<Table> {
    let text = std::fs::read_to_string(path).map_err(|source| ArmError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_csv(&text, &path.display().to_string())
}

/// Writes a table as CSV text; numbers in Rust's shortest round-trip form (full precision).
pub fn csv_text(header: &[String], rows: &[Vec<f64>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        for (i, v) in r.iter().enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v}");
        }
        s.push('\n');
    }
    s
}

/// Writes `text` to `path`, creating parent directories.
pub fn write_text(path: &Path, text: &str) -> ArmResult<()> {
    if let Some(parent) = path.parent() {
        if !parent.as_os_str().is_empty() {
            std::fs::create_dir_all(parent).map_err(|source| ArmError::Io {
                path: parent.display().to_string(),
                source,
            })?;
        }
    }
    std::fs::write(path, text).map_err(|source| ArmError::Io {
        path: path.display().to_string(),
        source,
    })
}
