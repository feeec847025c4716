//! `biped-cosim cosim payload --out DIR` (issue 6, item 1): the KUBIR-2 payload study of seed 001 ch. 5 run
//! through the packaged KubirArm FMU, loaded from disk by the FMI 2 importer (`fmi_importer`), not by calling
//! the model directly. See `biped_cosim::cosim::payload` for what is computed.
//!
//! Writes `DIR/payload.csv`, `DIR/payload.svg`, `DIR/summary.txt` and (unless `--fmu` is given) the FMU it ran,
//! `DIR/fmu/KubirArm.fmu`; nothing is written before every case has settled.
use super::CliResult;
use biped_cosim::arm::io as aio;
use biped_cosim::cosim::payload::{self, LibraryCase, PayloadStudy, Settle};
use biped_cosim::cosim::{package, FmiVersion, ModelKind};
use biped_cosim::io::csv::{Cell, Table};
use biped_cosim::io::svg::{Plot, Series};
use fmi_importer::Fmu;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// The FMI 2 KubirArm FMU to run (default: package one from the FMI library next to this executable into
    /// DIR/fmu/KubirArm.fmu).
    #[arg(long)]
    pub fmu: Option<PathBuf>,
    /// The FMI shared library to package when --fmu is not given (default: libbiped_cosim_fmu.so next to this
    /// executable).
    #[arg(long)]
    pub lib: Option<PathBuf>,
    /// Payloads (kg), comma-separated; the FMU checks them.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true,
          default_values_t = payload::TABLE_PAYLOADS_KG.to_vec())]
    pub payloads: Vec<f64>,
    /// Communication step (s).
    #[arg(long, default_value_t = Settle::default().step)]
    pub step: f64,
    /// Time limit per case (s).
    #[arg(long, default_value_t = Settle::default().max_time)]
    pub max_time: f64,
    /// At rest when, over this window (s), ...
    #[arg(long, default_value_t = Settle::default().window)]
    pub window: f64,
    /// ... no gripper-centre coordinate changed by more than this (m) ...
    #[arg(long, default_value_t = Settle::default().position_tol)]
    pub position_tol: f64,
    /// ... and no servo error by more than this (encoder pulses).
    #[arg(long, default_value_t = Settle::default().pulse_tol)]
    pub pulse_tol: f64,
}

/// The seed's tables (fixture copies of spec/arm_table5_*.csv): payload (kg) → value (mm).
struct Tables {
    fem: Vec<(f64, f64)>,
    measured: Vec<(f64, f64)>,
    servo: Vec<(f64, f64)>,
}

const TABLE5_3: &str = include_str!("../../tests/fixtures/arm_table5_3_fem_deflection.csv");
const TABLE5_4: &str = include_str!("../../tests/fixtures/arm_table5_4_measured_deflection.csv");
const TABLE5_5: &str = include_str!("../../tests/fixtures/arm_table5_5_servo_correction.csv");

fn tables() -> Result<Tables, super::CliError> {
    let pairs = |text: &str, file: &str, col: &str| -> Result<Vec<(f64, f64)>, super::CliError> {
        let t = aio::parse_csv(text, file)?;
        let x = t.column("load_kg", file)?;
        let y = t.column(col, file)?;
        Ok(x.into_iter().zip(y).collect())
    };
    Ok(Tables {
        fem: pairs(TABLE5_3, "Table 5.3", "displacement_mm")?,
        measured: pairs(TABLE5_4, "Table 5.4", "displacement_mm")?,
        servo: pairs(TABLE5_5, "Table 5.5", "gripper_displacement_mm")?,
    })
}

fn lookup(t: &[(f64, f64)], kg: f64) -> Option<f64> {
    t.iter().find(|(x, _)| *x == kg).map(|(_, y)| *y)
}

/// RMS of (ours, table) over the payloads the table has; `None` when it has none of them.
fn rms_vs(ours: &[(f64, f64)], table: &[(f64, f64)]) -> Option<(f64, usize)> {
    let (a, b): (Vec<f64>, Vec<f64>) = ours
        .iter()
        .filter_map(|(kg, v)| lookup(table, *kg).map(|t| (*v, t)))
        .unzip();
    (!a.is_empty()).then(|| (payload::rms(&a, &b), a.len()))
}

fn locate_lib(lib: Option<PathBuf>) -> Result<PathBuf, super::CliError> {
    let lib = match lib {
        Some(l) => l,
        None => std::env::current_exe()?
            .parent()
            .map(|d| d.join(package::CDYLIB_NAME))
            .ok_or("cannot locate the directory of this executable")?,
    };
    if !lib.is_file() {
        return Err(format!(
            "FMI library {} not found: build it with `cargo build --release --workspace` (the cdylib is built only \
             when the biped-cosim-fmu package is built), or pass --lib PATH or --fmu FILE",
            lib.display()
        )
        .into());
    }
    Ok(lib)
}

/// Writes `files` (relative name, bytes) under `out`, each through a temporary file and a rename.
fn publish(out: &Path, files: &[(String, Vec<u8>)]) -> CliResult {
    for (name, bytes) in files {
        let path = out.join(name);
        let dir = path.parent().unwrap_or(out);
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let file = path.file_name().and_then(|s| s.to_str()).unwrap_or("out");
        let tmp = dir.join(format!(".{file}.tmp-{}", std::process::id()));
        std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, &path).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}

fn fmt_opt(x: Option<f64>) -> Cell {
    match x {
        Some(v) => Cell::Num(v),
        None => Cell::Text(String::new()),
    }
}

fn csv(study: &PayloadStudy, lib: &[LibraryCase], t: &Tables) -> String {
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

fn svg(study: &PayloadStudy, t: &Tables) -> String {
    let pts = |f: &dyn Fn(&payload::PayloadRow) -> f64| -> Vec<(f64, f64)> {
        let mut p = vec![(0.0, 0.0)];
        p.extend(study.rows.iter().map(|r| (r.payload_kg, f(r))));
        p
    };
    let with0 = |t: &[(f64, f64)]| {
        let mut p = vec![(0.0, 0.0)];
        p.extend_from_slice(t);
        p
    };
    Plot::new(
        "KUBIR-2 gripper drop vs payload (KubirArm FMU, seed 001 Tables 5.3-5.5)",
        "payload (kg)",
        "gripper drop (mm)",
    )
    .with(Series::new("co-sim drop", pts(&|r| r.drop_mm), 0).wide())
    .with(Series::new("co-sim servo sag", pts(&|r| r.servo_sag_mm), 2))
    .with(Series::new(
        "co-sim structural",
        pts(&|r| r.structural_mm),
        3,
    ))
    .with(Series::new("Table 5.4 (measured)", with0(&t.measured), 6).dashed())
    .with(Series::new("Table 5.3 (FEM)", with0(&t.fem), 3).dashed())
    .with(Series::new("Table 5.5 (servo)", with0(&t.servo), 2).dashed())
    .to_svg(800.0, 520.0)
}

trait Wide {
    fn wide(self) -> Self;
}
impl Wide for Series {
    fn wide(mut self) -> Self {
        self.width = 2.5;
        self
    }
}

fn summary(
    study: &PayloadStudy,
    lib: &[LibraryCase],
    t: &Tables,
    fmu: &Path,
    s: &Settle,
) -> String {
    let drop: Vec<(f64, f64)> = study
        .rows
        .iter()
        .map(|r| (r.payload_kg, r.drop_mm))
        .collect();
    let sag: Vec<(f64, f64)> = study
        .rows
        .iter()
        .map(|r| (r.payload_kg, r.servo_sag_mm))
        .collect();
    let structural: Vec<(f64, f64)> = study
        .rows
        .iter()
        .map(|r| (r.payload_kg, r.structural_mm))
        .collect();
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
        rms_vs(&drop, &t.measured),
    );
    s_out += &line(
        "RMS structural vs Table 5.3 (FEM)",
        rms_vs(&structural, &t.fem),
    );
    s_out += &line("RMS servo sag vs Table 5.5 (servo)", rms_vs(&sag, &t.servo));
    s_out += &format!(
        "largest |co-simulated drop - library static computation|: {:.2e} mm\n",
        dev
    );
    s_out
}

pub fn run(a: Args) -> CliResult {
    let settle = Settle {
        step: a.step,
        window: a.window,
        position_tol: a.position_tol,
        pulse_tol: a.pulse_tol,
        max_time: a.max_time,
    };
    let tables = tables()?;
    let staging = tempfile::Builder::new()
        .prefix("biped-cosim-payload-")
        .tempdir()?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let fmu_path = match &a.fmu {
        Some(p) => p.clone(),
        None => {
            let lib = locate_lib(a.lib.clone())?;
            let bytes = std::fs::read(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
            let p = staging.path().join("KubirArm.fmu");
            package::write_fmu(ModelKind::KubirArm, FmiVersion::Fmi2, &bytes, &p)?;
            eprintln!(
                "cosim payload: packaged KubirArm.fmu from {}",
                lib.display()
            );
            p
        }
    };
    let fmu = Fmu::load(&fmu_path)?;
    let (model, compliance) = payload::resources_of(&fmu)?;
    let pose: [f64; 5] = std::array::from_fn(|i| model.test_posture[i]);
    eprintln!(
        "cosim payload: {} ({}), load-test pose {:?} deg, {} payloads",
        fmu.description().model_name,
        fmu_path.display(),
        pose.map(|q| (q.to_degrees() * 1e6).round() / 1e6),
        a.payloads.len()
    );
    let study = payload::study(&fmu, &pose, &a.payloads, &settle, &mut |st| {
        eprintln!(
            "cosim payload: {:>5} kg at rest after {:.3} s (gripper z {:.4} mm)",
            st.payload_kg,
            st.time_s,
            st.total[2] * 1e3
        )
    })?;
    let lib: Vec<LibraryCase> = a
        .payloads
        .iter()
        .map(|&m| payload::library_case(&model, &compliance, &model.test_posture, m))
        .collect::<Result<_, _>>()?;
    let fmu_shown = if a.fmu.is_some() {
        fmu_path.clone()
    } else {
        a.out.join("fmu").join("KubirArm.fmu")
    };
    let text = summary(&study, &lib, &tables, &fmu_shown, &settle);
    files.push((
        "payload.csv".into(),
        csv(&study, &lib, &tables).into_bytes(),
    ));
    files.push(("payload.svg".into(), svg(&study, &tables).into_bytes()));
    files.push(("summary.txt".into(), text.clone().into_bytes()));
    if a.fmu.is_none() {
        let bytes = std::fs::read(&fmu_path).map_err(|e| format!("{}: {e}", fmu_path.display()))?;
        files.push(("fmu/KubirArm.fmu".into(), bytes));
    }
    drop(fmu);
    publish(&a.out, &files)?;
    println!("payload  drop_mm  servo_sag_mm  structural_mm  table5_4_mm");
    for r in &study.rows {
        let m =
            lookup(&tables.measured, r.payload_kg).map_or(String::from("-"), |v| format!("{v:.2}"));
        println!(
            "{:>7}  {:>7.3}  {:>12.3}  {:>13.3}  {:>11}",
            r.payload_kg, r.drop_mm, r.servo_sag_mm, r.structural_mm, m
        );
    }
    print!("{text}");
    println!(
        "wrote {}/payload.csv, payload.svg, summary.txt",
        a.out.display()
    );
    Ok(())
}
