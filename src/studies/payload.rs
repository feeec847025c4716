//! The payload study of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis, Korea
//! Maritime University, 2007, ch. 5 (Tables 5.3–5.5) as a co-simulation: the packaged KubirArm FMU, loaded from
//! disk by the FMI 2 importer [`fmi_importer`] (not by calling the model directly), holds the load-test pose
//! (arm stretched forward, Table 5.5's posture) with a payload at the gripper centre until it is at rest; the
//! gripper drop is what the payload adds to the drop of the unloaded arm:
//!
//! ```text
//! drop(m)       = z_total(0) − z_total(m)   = servo sag + structural deflection
//! servo sag(m)  = z_rigid(0) − z_rigid(m)   (the position loops yield: encoder error → joint droop, FK)
//! structural(m) = −δ_z(m)                   (δ = C · m (g − a_base), the fea compliance in the FMU)
//! ```
//!
//! The unloaded arm also droops under its own weight; subtracting it is what the thesis's tables do (they are
//! zero at 0 kg). Steady state (see [`Settle`]): over the last `window` seconds every coordinate of the gripper
//! centre stays within `position_tol` and every servo error within `pulse_tol`.
//!
//! [`library_case`] is the library's own computation of the same case, without the FMU: the static forward
//! model of [`crate::arm::servo::payload_sag`] (payload torque → counts through the identified gains → joint
//! droop → gripper through the forward kinematics) plus `C_zz m g` from the same compliance file.
//!
//! [`run`] does the whole study (packaging the FMU if none is given) and returns a [`PayloadRun`]: the
//! co-simulated table, the library's, Tables 5.3–5.5 (from `data/`) and its files `payload.csv`, `payload.svg` (and `.png`),
//! `summary.txt` and, when it packaged the FMU, `fmu/KubirArm.fmu`.
use super::system::fmi_library;
use super::{Files, StudyError};
use crate::arm::io::{self as arm_io, DisplacementTables};
use crate::arm::{servo, ArmModel, Vector5};
use crate::cosim::{package, FmiVersion, ModelKind};
use crate::io::csv::{Cell, Table};
use crate::io::plot::{Chart, Figure, Legend, Series};
use crate::io::IoError;
use fmi_importer::{Fmu, HostError, Instance};
use nalgebra::Matrix3;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The payloads of Tables 5.3–5.5 (kg).
pub const TABLE_PAYLOADS_KG: [f64; 10] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
/// The screw motors in the order of the FMU's `ballscrew.*` variables.
pub const SCREWS: [&str; 3] = ["shoulder", "elbow", "wrist"];

/// Errors of the study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PayloadError {
    /// Loading or driving the FMU failed (carries the FMU's log).
    #[error(transparent)]
    Host(#[from] HostError),
    /// The arm was still moving at the time limit.
    #[error(
        "payload {payload} kg: the arm did not settle within {max_time} s: over the last {window} s the gripper \
         centre moved {moved:.3e} m (tolerance {position_tol:e} m) and the servo errors changed by {pulses:.3e} \
         pulse (tolerance {pulse_tol:e} pulse); raise --max-time or the tolerances"
    )]
    NotSettled {
        payload: f64,
        max_time: f64,
        window: f64,
        moved: f64,
        position_tol: f64,
        pulses: f64,
        pulse_tol: f64,
    },
    /// Options out of range.
    #[error("{0}")]
    Options(String),
    /// The library-side computation failed (robot data of the FMU, arm model).
    #[error("library computation: {0}")]
    Library(String),
}

/// When the arm counts as at rest, and how it is stepped.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Settle {
    /// Communication step (s).
    pub step: f64,
    /// Length of the window the motion is judged over (s).
    pub window: f64,
    /// Largest change of any gripper-centre coordinate within the window (m).
    pub position_tol: f64,
    /// Largest change of any servo error within the window (encoder pulses).
    pub pulse_tol: f64,
    /// Time limit (s): past it the study fails with [`PayloadError::NotSettled`].
    pub max_time: f64,
}

impl Default for Settle {
    /// 1 ms steps; at rest when the gripper moved less than 0.1 µm and each servo error less than 0.01 pulse
    /// over the last 50 ms (the drops are 1–30 mm, so the settling error is below 1e-5 of the result); 10 s
    /// limit (the loops settle in well under 1 s).
    fn default() -> Self {
        Settle {
            step: 1e-3,
            window: 0.05,
            position_tol: 1e-7,
            pulse_tol: 1e-2,
            max_time: 10.0,
        }
    }
}

impl Settle {
    fn check(&self) -> Result<(), PayloadError> {
        let pos = |x: f64| x.is_finite() && x > 0.0;
        if !pos(self.step) || !pos(self.window) || !pos(self.max_time) {
            return Err(PayloadError::Options(format!(
                "step {} s, window {} s and max time {} s must be > 0 and finite",
                self.step, self.window, self.max_time
            )));
        }
        if self.window < 2.0 * self.step || self.max_time < self.window {
            return Err(PayloadError::Options(format!(
                "need step {} s <= window/2 and window {} s <= max time {} s",
                self.step, self.window, self.max_time
            )));
        }
        if !pos(self.position_tol) || !pos(self.pulse_tol) {
            return Err(PayloadError::Options(format!(
                "tolerances {} m and {} pulse must be > 0 and finite",
                self.position_tol, self.pulse_tol
            )));
        }
        Ok(())
    }
}

/// The arm at rest with one payload: what the FMU reports (SI, arm base frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyState {
    /// Payload (kg).
    pub payload_kg: f64,
    /// Time at which the settling test passed (s).
    pub time_s: f64,
    /// Gripper centre of the rigid arm (m).
    pub rigid: [f64; 3],
    /// Structural deflection of the gripper centre (m).
    pub deflection: [f64; 3],
    /// Gripper centre with deflection (m).
    pub total: [f64; 3],
    /// Servo errors of the shoulder, elbow, wrist motors (pulses, set-point minus actual).
    pub servo_error: [f64; 3],
    /// Joint angles (rad).
    pub q: [f64; 5],
}

/// Value references of the study's variables, looked up by name in the FMU's description.
struct Vrs {
    q0: [u32; 5],
    q_set: [u32; 5],
    payload: u32,
    outputs: Vec<u32>,
}

impl Vrs {
    fn of(fmu: &Fmu) -> Result<Vrs, HostError> {
        let arr5 = |f: &dyn Fn(usize) -> String| -> Result<[u32; 5], HostError> {
            let mut a = [0; 5];
            for (i, x) in a.iter_mut().enumerate() {
                *x = fmu.real_vr(&f(i + 1))?;
            }
            Ok(a)
        };
        let mut outputs = Vec::new();
        for group in ["gripper.rigid", "gripper.deflection", "gripper.total"] {
            for a in ["x", "y", "z"] {
                outputs.push(fmu.real_vr(&format!("{group}.{a}"))?);
            }
        }
        for s in SCREWS {
            outputs.push(fmu.real_vr(&format!("ballscrew.{s}.servo_error"))?);
        }
        for i in 1..=5 {
            outputs.push(fmu.real_vr(&format!("q[{i}]"))?);
        }
        Ok(Vrs {
            q0: arr5(&|i| format!("q0[{i}]"))?,
            q_set: arr5(&|i| format!("q_set[{i}]"))?,
            payload: fmu.real_vr("payload.mass")?,
            outputs,
        })
    }
}

fn unpack(t: f64, payload: f64, o: &[f64]) -> SteadyState {
    let a3 = |k: usize| [o[k], o[k + 1], o[k + 2]];
    SteadyState {
        payload_kg: payload,
        time_s: t,
        rigid: a3(0),
        deflection: a3(3),
        total: a3(6),
        servo_error: a3(9),
        q: [o[12], o[13], o[14], o[15], o[16]],
    }
}

/// Runs one instance of `fmu` (a KubirArm) from `pose` (rad; initial angles and set-points) with `payload`
/// (kg, passed to the FMU as is: the FMU checks it) until it is at rest.
pub fn steady_state(
    fmu: &Fmu,
    pose: &[f64; 5],
    payload: f64,
    s: &Settle,
) -> Result<SteadyState, PayloadError> {
    s.check()?;
    let v = Vrs::of(fmu)?;
    let mut inst: Instance<'_> = fmu.instantiate(&format!("arm_{payload}kg"), false)?;
    inst.set_real(&v.q0, pose)?;
    inst.set_real(&v.q_set, pose)?;
    inst.set_real(&[v.payload], &[payload])?;
    inst.setup_experiment(None, 0.0, None)?;
    inst.enter_initialization_mode()?;
    inst.exit_initialization_mode()?;
    let n_window = (s.window / s.step).round() as usize;
    let n_max = (s.max_time / s.step).ceil() as usize;
    let mut out = vec![0.0; v.outputs.len()];
    // Ring of the last n_window + 1 samples of the gripper total (3) and servo errors (3).
    let mut ring: Vec<[f64; 6]> = Vec::with_capacity(n_window + 1);
    let (mut moved, mut pulses) = (f64::INFINITY, f64::INFINITY);
    for k in 0..n_max {
        let t = k as f64 * s.step;
        inst.do_step(t, s.step)?;
        inst.get_real_into(&v.outputs, &mut out)?;
        let sample = [out[6], out[7], out[8], out[9], out[10], out[11]];
        if ring.len() == n_window + 1 {
            ring.remove(0);
        }
        ring.push(sample);
        if ring.len() == n_window + 1 {
            let range = |j: usize| {
                let (lo, hi) = ring
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                        (lo.min(r[j]), hi.max(r[j]))
                    });
                hi - lo
            };
            moved = (0..3).map(range).fold(0.0, f64::max);
            pulses = (3..6).map(range).fold(0.0, f64::max);
            if moved < s.position_tol && pulses < s.pulse_tol {
                inst.terminate()?;
                return Ok(unpack((k + 1) as f64 * s.step, payload, &out));
            }
        }
    }
    Err(PayloadError::NotSettled {
        payload,
        max_time: s.max_time,
        window: s.window,
        moved,
        position_tol: s.position_tol,
        pulses,
        pulse_tol: s.pulse_tol,
    })
}

/// One row of the co-simulated table (mm, pulses).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PayloadRow {
    /// Payload (kg).
    pub payload_kg: f64,
    /// Gripper drop caused by the payload (mm): `servo_sag_mm + structural_mm`.
    pub drop_mm: f64,
    /// Drop of the rigid arm's gripper centre: the servo loops yielding (mm).
    pub servo_sag_mm: f64,
    /// Structural deflection, downward (mm).
    pub structural_mm: f64,
    /// Change of the servo errors of the shoulder, elbow, wrist motors caused by the payload (pulses).
    pub servo_error_pulse: [f64; 3],
    /// Simulated time until at rest (s).
    pub settle_time_s: f64,
}

/// The co-simulated study: the unloaded arm and one row per payload.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadStudy {
    /// The arm at rest without payload (the reference the drops are measured from).
    pub unloaded: SteadyState,
    /// Every loaded case at rest.
    pub loaded: Vec<SteadyState>,
    /// The table.
    pub rows: Vec<PayloadRow>,
}

/// The row of `loaded` against the unloaded arm `unloaded`.
pub fn row(unloaded: &SteadyState, loaded: &SteadyState) -> PayloadRow {
    let servo_sag_mm = (unloaded.rigid[2] - loaded.rigid[2]) * 1e3;
    let structural_mm = (unloaded.deflection[2] - loaded.deflection[2]) * 1e3;
    PayloadRow {
        payload_kg: loaded.payload_kg,
        drop_mm: (unloaded.total[2] - loaded.total[2]) * 1e3,
        servo_sag_mm,
        structural_mm,
        servo_error_pulse: std::array::from_fn(|k| {
            (loaded.servo_error[k] - unloaded.servo_error[k]).abs()
        }),
        settle_time_s: loaded.time_s,
    }
}

/// Runs the unloaded arm and every payload of `payloads` (kg) through `fmu`; `progress` sees each case at rest.
pub fn study(
    fmu: &Fmu,
    pose: &[f64; 5],
    payloads: &[f64],
    s: &Settle,
    progress: &mut dyn FnMut(&SteadyState),
) -> Result<PayloadStudy, PayloadError> {
    if payloads.is_empty() {
        return Err(PayloadError::Options("no payload given".into()));
    }
    s.check()?;
    // Fail fast: every payload goes to a fresh instance first, so a value the FMU rejects is reported before
    // any case runs (the FMU's message, through the host).
    let vr = fmu.real_vr("payload.mass")?;
    for &m in payloads {
        let mut inst = fmu.instantiate(&format!("check_{m}kg"), false)?;
        inst.set_real(&[vr], &[m])?;
    }
    let unloaded = steady_state(fmu, pose, 0.0, s)?;
    progress(&unloaded);
    let mut loaded = Vec::with_capacity(payloads.len());
    for &m in payloads {
        let st = steady_state(fmu, pose, m, s)?;
        progress(&st);
        loaded.push(st);
    }
    let rows = loaded.iter().map(|l| row(&unloaded, l)).collect();
    Ok(PayloadStudy {
        unloaded,
        loaded,
        rows,
    })
}

/// The robot data the FMU instances read: the arm model of `resources/kubir2.toml` and the translational
/// gripper compliance of `resources/kubir2_compliance.toml` (m/N), from the unpacked FMU.
pub fn resources_of(fmu: &Fmu) -> Result<(ArmModel, Matrix3<f64>), PayloadError> {
    resources_in(&fmu.unpacked_dir().join("resources"))
}

/// The same two files from a directory (an FMU's `resources/`, or what `ModelKind::write_resources` writes).
pub fn resources_in(dir: &Path) -> Result<(ArmModel, Matrix3<f64>), PayloadError> {
    let model = arm_io::load_model(&dir.join("kubir2.toml"))
        .map_err(|e| PayloadError::Library(e.to_string()))?;
    let p = dir.join(crate::cosim::kubir_arm::COMPLIANCE_FILE);
    let text = std::fs::read_to_string(&p)
        .map_err(|e| PayloadError::Library(format!("{}: {e}", p.display())))?;
    let v: toml::Value = toml::from_str(&text)
        .map_err(|e| PayloadError::Library(format!("{}: {e}", p.display())))?;
    let rows = v
        .get("translational")
        .and_then(|r| r.as_array())
        .filter(|r| r.len() == 3)
        .ok_or_else(|| PayloadError::Library(format!("{}: no 3x3 `translational`", p.display())))?;
    let mut c = Matrix3::zeros();
    for (i, r) in rows.iter().enumerate() {
        let r = r.as_array().filter(|r| r.len() == 3).ok_or_else(|| {
            PayloadError::Library(format!("{}: row {} is not 3 numbers", p.display(), i + 1))
        })?;
        for (j, x) in r.iter().enumerate() {
            c[(i, j)] = x.as_float().ok_or_else(|| {
                PayloadError::Library(format!(
                    "{}: entry ({}, {}) not a number",
                    p.display(),
                    i + 1,
                    j + 1
                ))
            })?;
        }
    }
    Ok((model, c))
}

/// The library's computation of one case (mm, pulses), static: see the module docs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LibraryCase {
    pub payload_kg: f64,
    pub drop_mm: f64,
    pub servo_sag_mm: f64,
    pub structural_mm: f64,
    pub servo_error_pulse: [f64; 3],
}

/// The library-side computation of `payload` at `pose` with `model` and compliance `c` (m/N).
pub fn library_case(
    model: &ArmModel,
    c: &Matrix3<f64>,
    pose: &Vector5,
    payload: f64,
) -> Result<LibraryCase, PayloadError> {
    let gains = [
        model.screws[0].servo_gain,
        model.screws[1].servo_gain,
        model.screws[2].servo_gain,
    ];
    let (counts, dq, _) =
        servo::payload_sag(model, pose, payload, &gains, model.encoder_counts_per_rev)
            .map_err(|e| PayloadError::Library(e.to_string()))?;
    let servo_sag_mm =
        (model.gripper_position(pose)[2] - model.gripper_position(&(pose + dq))[2]) * 1e3;
    // δ = C · m g with g along −z: downward drop = C_zz m g.
    let structural_mm = c[(2, 2)] * payload * model.gravity * 1e3;
    Ok(LibraryCase {
        payload_kg: payload,
        drop_mm: servo_sag_mm + structural_mm,
        servo_sag_mm,
        structural_mm,
        servo_error_pulse: counts,
    })
}

/// Root mean square of `a − b`.
pub fn rms(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(
        a.len(),
        b.len(),
        "rms of {} and {} values",
        a.len(),
        b.len()
    );
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}

/// What [`run`] runs.
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadInput {
    /// The FMI 2 KubirArm FMU to run; `None`: package one from the FMI library `lib` (default: the one next to
    /// the running executable), which then is one of the files.
    pub fmu: Option<PathBuf>,
    /// The FMI shared library to package when `fmu` is `None`.
    pub lib: Option<PathBuf>,
    /// Payloads (kg); the FMU checks them.
    pub payloads: Vec<f64>,
    pub settle: Settle,
    /// The output directory the files go to (named in the summary).
    pub out: PathBuf,
}

/// The study's result.
#[derive(Debug, Clone, Serialize)]
pub struct PayloadRun {
    /// The co-simulated table.
    pub study: PayloadStudy,
    /// The library's computation of the same cases.
    pub library: Vec<LibraryCase>,
    /// Tables 5.3–5.5 (payload kg, mm).
    #[serde(skip)]
    pub tables: DisplacementTables,
    /// `summary.txt`.
    pub summary: String,
    /// The files (name in the output directory, contents).
    #[serde(skip)]
    pub files: Files,
}

/// The value of `t` at payload `kg`, if the table has that row.
pub fn lookup(t: &[(f64, f64)], kg: f64) -> Option<f64> {
    t.iter().find(|(x, _)| *x == kg).map(|(_, y)| *y)
}

/// RMS of (ours, table) over the payloads the table has; `None` when it has none of them.
fn rms_vs(ours: &[(f64, f64)], table: &[(f64, f64)]) -> Option<(f64, usize)> {
    let (a, b): (Vec<f64>, Vec<f64>) = ours
        .iter()
        .filter_map(|(kg, v)| lookup(table, *kg).map(|t| (*v, t)))
        .unzip();
    (!a.is_empty()).then(|| (rms(&a, &b), a.len()))
}

/// Runs the study: packages the FMU (unless `input.fmu` names one), runs the unloaded arm and every payload
/// through it, computes the library's cases; `log` sees the progress lines.
pub fn run(input: &PayloadInput, log: &mut dyn FnMut(String)) -> Result<PayloadRun, StudyError> {
    let tables = arm_io::displacement_tables()?;
    let staging = tempfile::Builder::new()
        .prefix("biped-cosim-payload-")
        .tempdir()
        .map_err(|e| IoError::file(std::env::temp_dir(), e))?;
    let fmu_path = match &input.fmu {
        Some(p) => p.clone(),
        None => {
            let lib = fmi_library(input.lib.as_deref())?;
            let bytes = std::fs::read(&lib).map_err(|e| IoError::file(&lib, e))?;
            let p = staging.path().join("KubirArm.fmu");
            package::write_fmu(ModelKind::KubirArm, FmiVersion::Fmi2, &bytes, &p)?;
            log(format!(
                "cosim payload: packaged KubirArm.fmu from {}",
                lib.display()
            ));
            p
        }
    };
    let fmu = Fmu::load(&fmu_path).map_err(PayloadError::from)?;
    let (model, compliance) = resources_of(&fmu)?;
    let pose: [f64; 5] = std::array::from_fn(|i| model.test_posture[i]);
    log(format!(
        "cosim payload: {} ({}), load-test pose {:?} deg, {} payloads",
        fmu.description().model_name,
        fmu_path.display(),
        pose.map(|q| (q.to_degrees() * 1e6).round() / 1e6),
        input.payloads.len()
    ));
    let s = &input.settle;
    let study = study(&fmu, &pose, &input.payloads, s, &mut |st| {
        log(format!(
            "cosim payload: {:>5} kg at rest after {:.3} s (gripper z {:.4} mm)",
            st.payload_kg,
            st.time_s,
            st.total[2] * 1e3
        ))
    })?;
    let library: Vec<LibraryCase> = input
        .payloads
        .iter()
        .map(|&m| library_case(&model, &compliance, &model.test_posture, m))
        .collect::<Result<_, _>>()?;
    let fmu_shown = match &input.fmu {
        Some(p) => p.clone(),
        None => input.out.join("fmu").join("KubirArm.fmu"),
    };
    let summary = summary(&study, &library, &tables, &fmu_shown, s);
    let mut files: Files = vec![(
        "payload.csv".into(),
        csv(&study, &library, &tables).into_bytes(),
    )];
    files.extend(figure(&study, &tables).files("payload")?);
    files.push(("summary.txt".into(), summary.clone().into_bytes()));
    if input.fmu.is_none() {
        let bytes = std::fs::read(&fmu_path).map_err(|e| IoError::file(&fmu_path, e))?;
        files.push(("fmu/KubirArm.fmu".into(), bytes));
    }
    drop(fmu);
    Ok(PayloadRun {
        study,
        library,
        tables,
        summary,
        files,
    })
}

fn fmt_opt(x: Option<f64>) -> Cell {
    match x {
        Some(v) => Cell::Num(v),
        None => Cell::Text(String::new()),
    }
}

/// `payload.csv`.
fn csv(study: &PayloadStudy, lib: &[LibraryCase], t: &DisplacementTables) -> String {
    let mut tab = Table::new([
        "payload_kg",
        "drop_mm",
        "servo_sag_mm",
        "structural_mm",
        "servo_error_shoulder_pulse",
        "servo_error_elbow_pulse",
        "servo_error_wrist_pulse",
        "settle_time_s",
        "library_drop_mm",
        "table5_3_fem_mm",
        "table5_4_measured_mm",
        "table5_5_servo_mm",
    ]);
    for (r, l) in study.rows.iter().zip(lib) {
        let kg = r.payload_kg;
        tab.push(vec![
            kg.into(),
            r.drop_mm.into(),
            r.servo_sag_mm.into(),
            r.structural_mm.into(),
            r.servo_error_pulse[0].into(),
            r.servo_error_pulse[1].into(),
            r.servo_error_pulse[2].into(),
            r.settle_time_s.into(),
            l.drop_mm.into(),
            fmt_opt(lookup(&t.fem, kg)),
            fmt_opt(lookup(&t.measured, kg)),
            fmt_opt(lookup(&t.servo, kg)),
        ]);
    }
    tab.to_csv()
}

/// `payload.svg` and `payload.png` (the title is part of the published figure and is kept as it has been
/// written).
fn figure(study: &PayloadStudy, t: &DisplacementTables) -> Figure {
    let pts = |f: &dyn Fn(&PayloadRow) -> f64| -> Vec<(f64, f64)> {
        let mut p = vec![(0.0, 0.0)];
        p.extend(study.rows.iter().map(|r| (r.payload_kg, f(r))));
        p
    };
    let with0 = |t: &[(f64, f64)]| {
        let mut p = vec![(0.0, 0.0)];
        p.extend_from_slice(t);
        p
    };
    Chart::new(
        "KUBIR-2 gripper drop vs payload (KubirArm FMU, Lim 2007 Tables 5.3-5.5)",
        "payload [kg]",
        "gripper drop [mm]",
    )
    .legend(Legend::UpperLeft)
    .with(Series::new("co-sim drop", pts(&|r| r.drop_mm), 0).width(3))
    .with(Series::new("co-sim servo sag", pts(&|r| r.servo_sag_mm), 2))
    .with(Series::new(
        "co-sim structural",
        pts(&|r| r.structural_mm),
        3,
    ))
    .with(Series::new("Table 5.4 (measured)", with0(&t.measured), 6).dashed())
    .with(Series::new("Table 5.3 (FEM)", with0(&t.fem), 3).dashed())
    .with(Series::new("Table 5.5 (servo)", with0(&t.servo), 2).dashed())
    .figure(800, 520)
}

/// `summary.txt`.
fn summary(
    study: &PayloadStudy,
    lib: &[LibraryCase],
    t: &DisplacementTables,
    fmu: &Path,
    s: &Settle,
) -> String {
    let col = |f: &dyn Fn(&PayloadRow) -> f64| -> Vec<(f64, f64)> {
        study.rows.iter().map(|r| (r.payload_kg, f(r))).collect()
    };
    let line = |what: &str, r: Option<(f64, usize)>| match r {
        Some((v, n)) => format!("{what}: {v:.3} mm over {n} payloads\n"),
        None => format!("{what}: no table row for these payloads\n"),
    };
    let dev = study
        .rows
        .iter()
        .zip(lib)
        .map(|(r, l)| (r.drop_mm - l.drop_mm).abs())
        .fold(0.0, f64::max);
    let mut s_out = format!(
        "FMU: {}\nsettling: step {} s, at rest when over {} s the gripper moved < {:e} m and each servo error \
         changed < {:e} pulse (limit {} s); unloaded arm at rest after {:.3} s\n",
        fmu.display(),
        s.step,
        s.window,
        s.position_tol,
        s.pulse_tol,
        s.max_time,
        study.unloaded.time_s
    );
    s_out += &line(
        "RMS drop vs Table 5.4 (measured; target <= 1 mm)",
        rms_vs(&col(&|r| r.drop_mm), &t.measured),
    );
    s_out += &line(
        "RMS structural vs Table 5.3 (FEM)",
        rms_vs(&col(&|r| r.structural_mm), &t.fem),
    );
    s_out += &line(
        "RMS servo sag vs Table 5.5 (servo)",
        rms_vs(&col(&|r| r.servo_sag_mm), &t.servo),
    );
    s_out += &format!(
        "largest |co-simulated drop - library static computation|: {:.2e} mm\n",
        dev
    );
    s_out
}
