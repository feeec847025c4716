//! The library's own computation of a co-simulation case, without any FMI call: the same [`Session`] the FMUs
//! run, driven the way FMPy's `simulate_fmu` drives a Co-Simulation FMU (communication points
//! `t_n = t0 + n·Δ`, step `h = t_{n+1} − t_n`, inputs interpolated linearly and applied at `t_n` before each
//! step, outputs sampled after initialisation and after every step). Host tests compare an FMU run in a real
//! host against this.
use super::error::CosimError;
use super::model::{Session, SetPhase};
use super::registry::ModelKind;
use super::vars::{Causality, VarType};
use std::path::Path;
use std::sync::Arc;

/// Piecewise-linear input signals: `time` column and one column per input (held outside the time range).
#[derive(Debug, Clone, Default)]
pub struct Signals {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    /// `values[k][i]`: signal k at `time[i]`.
    pub values: Vec<Vec<f64>>,
}

impl Signals {
    /// Parses a CSV with a `time` column first.
    pub fn parse_csv(text: &str) -> Result<Self, String> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<String> = lines
            .next()
            .ok_or("empty input CSV")?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        if header.first().map(String::as_str) != Some("time") {
            return Err(format!(
                "input CSV must start with a time column, found {:?}",
                header.first()
            ));
        }
        let mut s = Signals {
            names: header[1..].to_vec(),
            time: Vec::new(),
            values: vec![Vec::new(); header.len() - 1],
        };
        for (n, line) in lines.enumerate() {
            let cells: Vec<f64> = line
                .split(',')
                .map(|c| {
                    c.trim()
                        .parse::<f64>()
                        .map_err(|e| format!("input CSV row {}: {c:?}: {e}", n + 2))
                })
                .collect::<Result<_, _>>()?;
            if cells.len() != header.len() {
                return Err(format!(
                    "input CSV row {} has {} cells, the header {}",
                    n + 2,
                    cells.len(),
                    header.len()
                ));
            }
            if let Some(last) = s.time.last() {
                if cells[0] <= *last {
                    return Err(format!(
                        "input CSV row {}: time {} not after {last}",
                        n + 2,
                        cells[0]
                    ));
                }
            }
            s.time.push(cells[0]);
            for (k, v) in cells[1..].iter().enumerate() {
                s.values[k].push(*v);
            }
        }
        Ok(s)
    }

    /// Value of signal `k` at `t`, linear between samples with FMPy's formula (`searchsorted` left index,
    /// `w0 = (t1 − t)/(t1 − t0)`, `w0·v0 + (1 − w0)·v1`), held outside the time range.
    pub fn at(&self, k: usize, t: f64) -> f64 {
        let (x, y) = (&self.time, &self.values[k]);
        let i0 = x.partition_point(|xi| *xi < t);
        if i0 == 0 {
            return y[0];
        }
        if i0 == x.len() {
            return y[y.len() - 1];
        }
        let (t0, t1) = (x[i0 - 1], x[i0]);
        let w0 = (t1 - t) / (t1 - t0);
        let w1 = 1.0 - w0;
        w0 * y[i0 - 1] + w1 * y[i0]
    }
}

/// The result: output names and one row per sample (time first).
#[derive(Debug, Clone)]
pub struct Trajectory {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Trajectory {
    /// CSV text with full (round-trip) precision.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("time");
        for n in &self.names {
            s.push(',');
            s.push_str(n);
        }
        s.push('\n');
        for r in &self.rows {
            let cells: Vec<String> = r.iter().map(|x| format!("{x:e}")).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }
}

/// Runs `kind` with robot data from `resource_dir`, parameters/start values `starts` (name, value), input
/// signals, from 0 to `stop` with communication interval `interval`; samples every Real and Integer output.
pub fn run(
    kind: ModelKind,
    resource_dir: &Path,
    starts: &[(String, f64)],
    signals: &Signals,
    stop: f64,
    interval: f64,
) -> Result<Trajectory, CosimError> {
    let info = Arc::new(kind.info());
    let mut s = Session::new(kind.instantiate(info.clone(), resource_dir)?);
    let vr = |name: &str| {
        info.vr_of(name).ok_or_else(|| CosimError::UnknownVariable {
            model: kind.identifier(),
            name: name.to_string(),
        })
    };
    s.set_start_time(0.0);
    for (name, value) in starts {
        let v = vr(name)?;
        match info.variables[v as usize].ty {
            VarType::Real => s.set_real(&[v], &[*value], SetPhase::Instantiated)?,
            VarType::Integer => s.set_integer(&[v], &[*value as i32], SetPhase::Instantiated)?,
            VarType::Boolean => s.set_boolean(&[v], &[*value != 0.0], SetPhase::Instantiated)?,
        }
    }
    let input_vrs: Vec<u32> = signals
        .names
        .iter()
        .map(|n| vr(n))
        .collect::<Result<_, _>>()?;
    let apply = |s: &mut Session, t: f64, phase: SetPhase| -> Result<(), CosimError> {
        if input_vrs.is_empty() {
            return Ok(());
        }
        let vals: Vec<f64> = (0..input_vrs.len()).map(|k| signals.at(k, t)).collect();
        s.set_real(&input_vrs, &vals, phase)
    };
    apply(&mut s, 0.0, SetPhase::Initialization)?;
    s.initialize()?;
    let outputs: Vec<_> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty != VarType::Boolean)
        .collect();
    let sample = |s: &mut Session, t: f64| -> Result<Vec<f64>, CosimError> {
        let mut row = vec![t];
        for v in &outputs {
            match v.ty {
                VarType::Real => {
                    let mut x = [0.0];
                    s.get_real(&[v.vr], &mut x)?;
                    row.push(x[0]);
                }
                _ => {
                    let mut x = [0];
                    s.get_integer(&[v.vr], &mut x)?;
                    row.push(x[0] as f64);
                }
            }
        }
        Ok(row)
    };
    let mut rows = vec![sample(&mut s, 0.0)?];
    let mut t = 0.0;
    let mut n = 0usize;
    // FMPy's loop: stop when t > stop or t is close to stop; next point t0 + (n+1)·interval.
    while !(t > stop || (t - stop).abs() <= 1e-9 * t.abs().max(stop.abs()).max(1e-300)) {
        let next = (n + 1) as f64 * interval;
        let h = next - t;
        apply(&mut s, t, SetPhase::Stepping)?;
        s.check_communication_point(t, h)?;
        s.do_step(t, h)?;
        t = next;
        n += 1;
        rows.push(sample(&mut s, t)?);
    }
    Ok(Trajectory {
        names: outputs.iter().map(|v| v.name.clone()).collect(),
        rows,
    })
}
