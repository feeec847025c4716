//! File formats of the arm: the TOML arm data, and the arm's views of CSV tables (states in, results out, the
//! tables of Lim 2007). Reading and writing CSV and URDF is done once, in [`crate::io`] (which draws the figures too); the functions
//! here convert to and from the arm's types. Numerics never see these.

use super::error::{ArmError, ArmResult};
use super::model::{ArmModel, Vector5};
use super::params::ArmParams;
use crate::io::IoError;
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

/// A numeric CSV table (the crate's one CSV reader, [`crate::io::csv`]).
pub use crate::io::csv::NumTable as Table;

impl From<IoError> for ArmError {
    fn from(e: IoError) -> Self {
        match e {
            IoError::File { path, source } => ArmError::Io {
                path: path.display().to_string(),
                source,
            },
            IoError::EmptyCsv { file } => ArmError::BadHeader {
                file,
                reason: "empty file".into(),
            },
            IoError::FieldCount {
                file,
                line,
                fields,
                header,
            } => ArmError::BadRow {
                file,
                line,
                reason: format!("{fields} fields, header has {header}"),
            },
            IoError::NotANumber {
                file,
                line,
                column,
                text,
            } => ArmError::BadRow {
                file,
                line,
                reason: format!("column `{column}`: `{text}` is not a number"),
            },
            IoError::MissingColumn { file, name, have } => ArmError::BadHeader {
                file,
                reason: format!("missing column `{name}` (have: {have})"),
            },
            IoError::Plot { figure, reason } => ArmError::Io {
                path: figure,
                source: std::io::Error::other(reason),
            },
        }
    }
}

impl Table {
    /// All values of column `name`, as an arm error naming `file`.
    pub fn column(&self, name: &str, file: &str) -> ArmResult<Vec<f64>> {
        self.values(name).map_err(|e| match ArmError::from(e) {
            ArmError::BadHeader { reason, .. } => ArmError::BadHeader {
                file: file.to_string(),
                reason,
            },
            other => other,
        })
    }
}

/// Parses a numeric CSV ([`crate::io::csv::parse`]: one header row, `#` comment lines and blank lines skipped).
pub fn parse_csv(text: &str, file: &str) -> ArmResult<Table> {
    Ok(crate::io::csv::parse(text, file)?)
}

/// Reads a numeric CSV file.
pub fn read_csv(path: &Path) -> ArmResult<Table> {
    Ok(crate::io::csv::read(path)?)
}

/// Writes a table as CSV text; numbers in Rust's shortest round-trip form (full precision).
pub fn csv_text(header: &[String], rows: &[Vec<f64>]) -> String {
    crate::io::csv::numeric_csv(header, rows)
}

/// Writes `text` to `path` atomically, creating parent directories.
pub fn write_text(path: &Path, text: &str) -> ArmResult<()> {
    Ok(crate::io::write_atomic(path, text.as_bytes())?)
}

/// One row of a states file: `(q, q̇, q̈)`.
pub type State = (Vector5, Vector5, Vector5);

/// Column names of a states file, in the documented order: `q1..q5, qd1..qd5, qdd1..qdd5`.
pub fn state_columns() -> Vec<String> {
    let mut v = Vec::with_capacity(15);
    for p in ["q", "qd", "qdd"] {
        for i in 1..=5 {
            v.push(format!("{p}{i}"));
        }
    }
    v
}

/// Reads the states of a table with exactly the columns `q1..q5, qd1..qd5, qdd1..qdd5` (any order); every
/// value finite.
pub fn states_from_table(t: &Table, file: &str) -> ArmResult<Vec<State>> {
    let want = state_columns();
    let bad = |reason: String| ArmError::BadHeader {
        file: file.to_string(),
        reason,
    };
    if t.header.len() != want.len() {
        return Err(bad(format!(
            "{} columns, expected {} ({})",
            t.header.len(),
            want.len(),
            want.join(",")
        )));
    }
    let mut idx = [0usize; 15];
    for (k, name) in want.iter().enumerate() {
        let hits: Vec<usize> = t
            .header
            .iter()
            .enumerate()
            .filter(|(_, h)| *h == name)
            .map(|(i, _)| i)
            .collect();
        match hits.len() {
            1 => idx[k] = hits[0],
            0 => {
                let unknown: Vec<&str> = t
                    .header
                    .iter()
                    .filter(|h| !want.contains(h))
                    .map(|s| s.as_str())
                    .collect();
                return Err(bad(format!(
                    "missing column `{name}` (unexpected: {})",
                    unknown.join(",")
                )));
            }
            _ => return Err(bad(format!("column `{name}` appears {} times", hits.len()))),
        }
    }
    let mut out = Vec::with_capacity(t.rows.len());
    for (r, row) in t.rows.iter().enumerate() {
        let mut v = [0.0; 15];
        for k in 0..15 {
            v[k] = row[idx[k]];
            if !v[k].is_finite() {
                return Err(ArmError::NonFinite {
                    what: format!("{file}: data row {}, {}", r + 1, want[k]),
                    value: v[k],
                });
            }
        }
        out.push((
            Vector5::from_column_slice(&v[0..5]),
            Vector5::from_column_slice(&v[5..10]),
            Vector5::from_column_slice(&v[10..15]),
        ));
    }
    Ok(out)
}

/// Header of the dynamics output: `tau1..tau5, m11..m55 (row-major), g1..g5`.
pub fn dynamics_columns() -> Vec<String> {
    let mut v = Vec::with_capacity(35);
    for i in 1..=5 {
        v.push(format!("tau{i}"));
    }
    for i in 1..=5 {
        for j in 1..=5 {
            v.push(format!("m{i}{j}"));
        }
    }
    for i in 1..=5 {
        v.push(format!("g{i}"));
    }
    v
}

/// URDF of the arm with `payload` (kg) lumped into link 5 at the gripper centre ([`crate::io::urdf::arm_urdf`]).
pub fn urdf(model: &ArmModel, payload: f64) -> String {
    crate::io::urdf::arm_urdf(model, payload)
}

/// Rows of Table 5.5 from its CSV (columns `load_kg, wrist_pulse, elbow_pulse, shoulder_pulse,
/// gripper_displacement_mm`); mm converted to m.
pub fn servo_rows_from_table(t: &Table, file: &str) -> ArmResult<Vec<super::servo::ServoRow>> {
    let load = t.column("load_kg", file)?;
    let w = t.column("wrist_pulse", file)?;
    let e = t.column("elbow_pulse", file)?;
    let s = t.column("shoulder_pulse", file)?;
    let d = t.column("gripper_displacement_mm", file)?;
    Ok((0..load.len())
        .map(|i| super::servo::ServoRow {
            load: load[i],
            counts: [s[i], e[i], w[i]],
            displacement: d[i] * 1e-3,
        })
        .collect())
}

/// `(load_kg, displacement_mm)` columns of Tables 5.3 / 5.4.
pub fn deflection_from_table(t: &Table, file: &str) -> ArmResult<(Vec<f64>, Vec<f64>)> {
    Ok((
        t.column("load_kg", file)?,
        t.column("displacement_mm", file)?,
    ))
}

/// A table of Lim (2007) shipped in `data/` and compiled in (so the studies need no file at run time): its
/// path from the repository root (also its name in errors) and its text, read through [`crate::io::csv`].
#[derive(Clone, Copy, Debug)]
pub struct ThesisTable {
    /// Path from the repository root.
    pub path: &'static str,
    /// The file's text.
    pub text: &'static str,
}

impl ThesisTable {
    /// The table ([`parse_csv`]).
    pub fn table(&self) -> ArmResult<Table> {
        parse_csv(self.text, self.path)
    }

    /// `(x, y)` pairs of the columns `x` and `y`.
    pub fn pairs(&self, x: &str, y: &str) -> ArmResult<Vec<(f64, f64)>> {
        let t = self.table()?;
        Ok(t.column(x, self.path)?
            .into_iter()
            .zip(t.column(y, self.path)?)
            .collect())
    }
}

/// Lim (2007) Table 5.3: the thesis's FEM displacement of the gripper per payload (`load_kg,
/// displacement_mm`).
pub const FEM_DEFLECTION: ThesisTable = ThesisTable {
    path: "data/lim2007_table5_3_fem_deflection.csv",
    text: include_str!("../../data/lim2007_table5_3_fem_deflection.csv"),
};

/// Lim (2007) Table 5.4: the measured displacement of the gripper per payload (`load_kg, displacement_mm`).
pub const MEASURED_DEFLECTION: ThesisTable = ThesisTable {
    path: "data/lim2007_table5_4_measured_deflection.csv",
    text: include_str!("../../data/lim2007_table5_4_measured_deflection.csv"),
};

/// Lim (2007) Table 5.5: the encoder counts of the wrist, elbow and shoulder motors per payload and the
/// gripper displacement they cause (`load_kg, wrist_pulse, elbow_pulse, shoulder_pulse,
/// gripper_displacement_mm`).
pub const SERVO_CORRECTION: ThesisTable = ThesisTable {
    path: "data/lim2007_table5_5_servo_correction.csv",
    text: include_str!("../../data/lim2007_table5_5_servo_correction.csv"),
};

/// The gripper displacements of Tables 5.3–5.5 as (payload kg, displacement mm) pairs, as printed.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplacementTables {
    /// Table 5.3, the thesis's FEM.
    pub fem: Vec<(f64, f64)>,
    /// Table 5.4, measured.
    pub measured: Vec<(f64, f64)>,
    /// Table 5.5, the servo part.
    pub servo: Vec<(f64, f64)>,
}

/// Tables 5.3–5.5 ([`FEM_DEFLECTION`], [`MEASURED_DEFLECTION`], [`SERVO_CORRECTION`]).
pub fn displacement_tables() -> ArmResult<DisplacementTables> {
    Ok(DisplacementTables {
        fem: FEM_DEFLECTION.pairs("load_kg", "displacement_mm")?,
        measured: MEASURED_DEFLECTION.pairs("load_kg", "displacement_mm")?,
        servo: SERVO_CORRECTION.pairs("load_kg", "gripper_displacement_mm")?,
    })
}
