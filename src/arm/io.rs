//! File formats of the arm: the TOML arm data, CSV tables (states in, results out, the seed's tables), the
//! URDF export and small SVG line plots. Numerics never see these; everything here converts to plain types.

use super::error::{ArmError, ArmResult};
use super::model::{ArmModel, Vector5, N};
use super::params::ArmParams;
use crate::kinematics::Pose;
use nalgebra::Vector3;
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

fn fmt_xyz(v: &Vector3<f64>) -> String {
    format!("{} {} {}", v.x, v.y, v.z)
}

fn fmt_origin(iso: &Pose) -> String {
    let (r, p, y) = iso.rotation.euler_angles();
    format!(
        "<origin xyz=\"{}\" rpy=\"{} {} {}\"/>",
        fmt_xyz(&iso.translation.vector),
        r,
        p,
        y
    )
}

/// URDF of the arm with `payload` (kg) lumped into link 5 at the gripper centre.
///
/// World = frame 0 of the model (gravity along −z). Joint `qi` turns about `z_{i−1}`; the URDF frame of
/// `link{i}` is `frame_{i−1} · Rz(q_i)`, so the joint angles equal the model's `q` and the next joint sits at the
/// constant DH transform `Rz(θ0) Tz(d) Tx(a) Rx(α)`. Inertias are expressed in these frames. A massless
/// `gripper_centre` link marks the load point.
pub fn urdf(model: &ArmModel, payload: f64) -> String {
    let links = model.links_with_payload(payload);
    let names = [
        "shoulder_yaw",
        "shoulder_pitch",
        "elbow_pitch",
        "wrist_pitch",
        "wrist_roll",
    ];
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    let _ = writeln!(
        s,
        "<!-- KUBIR-2 arm (seed 001), generated by biped-cosim from the arm data; payload {payload} kg at the gripper centre. -->"
    );
    s.push_str("<robot name=\"kubir2_arm\">\n  <link name=\"world\"/>\n");
    let mut parent = "world".to_string();
    let mut origin = model.chain.base;
    for i in 0..N {
        let child = format!("link{}", i + 1);
        let [lo, hi] = model.q_range[i];
        let _ = writeln!(
            s,
            "  <joint name=\"q{}\" type=\"revolute\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    {}\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"{lo}\" upper=\"{hi}\" effort=\"1000\" velocity=\"10\"/>\n  </joint>",
            i + 1,
            fmt_origin(&origin)
        );
        // Frame i relative to the URDF frame of link i.
        let x = model.chain.joints[i].transform(0.0);
        let b = &links[i];
        let com = x * nalgebra::Point3::from(b.com);
        let rm = x.rotation.matrix();
        let inertia = rm * b.inertia * rm.transpose();
        let _ = writeln!(
            s,
            "  <link name=\"{child}\">\n    <!-- {} -->\n    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n  </link>",
            names[i],
            fmt_xyz(&com.coords),
            b.mass,
            inertia[(0, 0)],
            inertia[(0, 1)],
            inertia[(0, 2)],
            inertia[(1, 1)],
            inertia[(1, 2)],
            inertia[(2, 2)]
        );
        parent = child;
        origin = x;
    }
    let grip = origin
        * Pose::translation(
            model.gripper_point.x,
            model.gripper_point.y,
            model.gripper_point.z,
        );
    let _ = writeln!(
        s,
        "  <joint name=\"gripper\" type=\"fixed\">\n    <parent link=\"{parent}\"/>\n    <child link=\"gripper_centre\"/>\n    {}\n  </joint>\n  <link name=\"gripper_centre\"/>",
        fmt_origin(&grip)
    );
    s.push_str("</robot>\n");
    s
}

/// One curve of an SVG plot.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// Points (x, y).
    pub points: &'a [(f64, f64)],
    /// CSS colour.
    pub color: &'a str,
    /// Dashed line.
    pub dashed: bool,
}

fn tick_label(t: f64, ticks: &[f64]) -> String {
    let step = if ticks.len() > 1 {
        ticks[1] - ticks[0]
    } else {
        1.0
    };
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{:.*}", decimals, t + 0.0)
}

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-12);
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut v = Vec::new();
    while t <= hi + 1e-9 * span {
        v.push(t);
        t += step;
    }
    v
}

/// A small self-contained SVG line plot (axes, ticks, legend), for the study outputs.
pub fn svg_line_plot(title: &str, xlabel: &str, ylabel: &str, series: &[Series]) -> String {
    let (w, h, ml, mr, mt, mb) = (720.0, 440.0, 70.0, 20.0, 40.0, 55.0);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in series {
        for &(x, y) in s.points {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    y0 = y0.min(0.0);
    // headroom for the legend above the curves
    let pad = (0.12 + 0.07 * series.len() as f64) * (y1 - y0).max(1e-12);
    y1 += pad;
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let px = |x: f64| ml + (x - x0) / (x1 - x0) * (w - ml - mr);
    let py = |y: f64| h - mb - (y - y0) / (y1 - y0) * (h - mt - mb);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">"
    );
    let _ = writeln!(s, "<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">{title}</text>",
        w / 2.0
    );
    let _ = writeln!(
        s,
        "<rect x=\"{ml}\" y=\"{mt}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
        w - ml - mr,
        h - mt - mb
    );
    let xt = nice_ticks(x0, x1);
    for &t in &xt {
        let x = px(t);
        let _ = writeln!(
            s,
            "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{mt}\" stroke=\"#ddd\"/><text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            h - mb,
            h - mb + 16.0,
            tick_label(t, &xt)
        );
    }
    let yt = nice_ticks(y0, y1);
    for &t in &yt {
        let y = py(t);
        let _ = writeln!(
            s,
            "<line x1=\"{ml}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            w - mr,
            ml - 6.0,
            y + 4.0,
            tick_label(t, &yt)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{xlabel}</text>",
        (ml + w - mr) / 2.0,
        h - 15.0
    );
    let _ = writeln!(
        s,
        "<text x=\"18\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">{ylabel}</text>",
        (mt + h - mb) / 2.0,
        (mt + h - mb) / 2.0
    );
    for (k, ser) in series.iter().enumerate() {
        let pts: Vec<String> = ser
            .points
            .iter()
            .map(|&(x, y)| format!("{:.2},{:.2}", px(x), py(y)))
            .collect();
        let dash = if ser.dashed {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{dash} points=\"{}\"/>",
            ser.color,
            pts.join(" ")
        );
        let ly = mt + 16.0 + 16.0 * k as f64;
        let _ = writeln!(
            s,
            "<line x1=\"{:.1}\" y1=\"{ly:.1}\" x2=\"{:.1}\" y2=\"{ly:.1}\" stroke=\"{}\" stroke-width=\"2\"{dash}/><text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            ml + 10.0,
            ml + 34.0,
            ser.color,
            ml + 40.0,
            ly + 4.0,
            ser.label
        );
    }
    s.push_str("</svg>\n");
    s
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
