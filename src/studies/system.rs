//! The walking system run: BipedGait (Kim & Kim, Table 4 experiments) with two KubirArm arms (Lim 2007)
//! holding a payload, written as an SSP 1.0 system (`crate::cosim::ssp`) and run by an existing co-simulation
//! master (ecospy or libcosim, through the driver `scripts/cosim_system.py`, embedded here), twice: with the
//! payload (compensated by the trunk plan) and without it (the trunk plan balancing the empty arms).
//! FMI 2 only: [`SystemRun::check`] refuses FMI 3 before anything runs, because the summary records the joint
//! torques and arm torque ratios that FMI 3 declares as arrays, and neither master reads them (ecospy 0.7.2 gets
//! an array with nValues = 1, which the FMU refuses; libcosim 0.0.6 runs FMI 2 only).
//!
//! [`run`] works in a directory the caller provides and returns a [`SystemStudy`]: the figures
//! ([`SystemSummary`], `summary.json`: ZMP margins overall, during the walk and standing after it, the largest
//! joint torques, the largest arm motor-torque ratios) and the files ([`SystemStudy::files`]: `system.csv` and
//! the four plots); the master's own result tables and the SSP that ran stay in the work directory under
//! [`SystemStudy::staged`].

use super::gait;
use super::load_torque::ARM_JOINTS;
use super::replan::{self, Replan};
use super::StudyError;
use crate::cosim::package;
use crate::cosim::registry::ModelKind;
use crate::cosim::ssp::{self, Scenario, SystemSpec};
use crate::cosim::system::Scheme;
use crate::cosim::vars::ModelInfo;
use crate::cosim::{biped_gait, kubir_arm, FmiVersion};
use crate::gait::contact::{ContactSummary, FootContact};
use crate::io::csv::{self, Cell, NumTable, Table};
use crate::io::plot::{Chart, Figure, Legend, Series};
use crate::io::IoError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The master driver, shipped inside the binary.
pub const DRIVER: &str = include_str!("../../scripts/cosim_system.py");
/// Environment variable naming the Python interpreter that has the masters installed.
pub const PYTHON_ENV: &str = "BIPED_COSIM_PYTHON";

/// The leg joints of BipedGait.
pub const LEG_JOINTS: [&str; 12] = [
    "L1", "L2", "L3", "L4", "L5", "L6", "R1", "R2", "R3", "R4", "R5", "R6",
];
/// The trunk joints of BipedGait.
pub const TRUNK_JOINTS: [&str; 2] = ["T1", "T2"];

/// The master's result tables, as named in the output directory.
pub const MASTER_OUTPUTS: [&str; 2] = ["outputs_payload.csv", "outputs_no_payload.csv"];

/// The FMI cdylib to package: `explicit`, or the library of this build, [`package::default_cdylib`] of the
/// running executable's directory (the glibc 2.28 build when it is current, else the host build beside the
/// executable).
pub fn fmi_library(explicit: Option<&Path>) -> Result<PathBuf, StudyError> {
    let lib = match explicit {
        Some(l) => l.to_path_buf(),
        None => std::env::current_exe()
            .map_err(|e| StudyError::NoExecutableDir { source: Some(e) })?
            .parent()
            .map(package::default_cdylib)
            .ok_or(StudyError::NoExecutableDir { source: None })?,
    };
    if !lib.is_file() {
        return Err(StudyError::LibraryNotFound { path: lib });
    }
    Ok(lib)
}

/// Writes `scenario` as one SSP per FMI version into `out`, with the cdylib `lib`; returns the paths.
pub fn write_ssp(
    scenario: &Scenario,
    versions: &[FmiVersion],
    lib: &Path,
    out: &Path,
) -> Result<Vec<PathBuf>, StudyError> {
    let spec = scenario.check()?;
    let bytes = std::fs::read(lib).map_err(|e| IoError::file(lib, e))?;
    let mut written = Vec::new();
    for &v in versions {
        let path = out.join(ssp::ssp_file_name(v));
        spec.write_ssp(v, &bytes, &path)?;
        written.push(path);
    }
    Ok(written)
}

/// The Python to run the driver with: `explicit`, `$BIPED_COSIM_PYTHON`, `./.venv/bin/python`, or the `.venv`
/// of the checkout the executable was built in (`target/release/..`).
pub fn find_python(explicit: Option<&Path>) -> Result<PathBuf, StudyError> {
    let exists = |given: String, p: PathBuf| {
        if p.is_file() {
            Ok(p)
        } else {
            Err(StudyError::PythonMissing { given, path: p })
        }
    };
    if let Some(p) = explicit {
        return exists("--python".into(), p.to_path_buf());
    }
    if let Some(p) = std::env::var_os(PYTHON_ENV) {
        return exists(format!("${PYTHON_ENV} ="), PathBuf::from(p));
    }
    let mut tried = vec![PathBuf::from(".venv/bin/python")];
    if let Some(root) = std::env::current_exe()
        .ok()
        .as_deref()
        .and_then(Path::parent)
        .and_then(Path::parent)
        .and_then(Path::parent)
    {
        tried.push(root.join(".venv/bin/python"));
    }
    tried
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| StudyError::NoPython {
            tried: tried
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            env: PYTHON_ENV,
        })
}

/// A system run to do.
#[derive(Clone, Debug)]
pub struct SystemRun {
    /// The scenario with the payload; the second run sets the payload to zero.
    pub scenario: Scenario,
    /// `ecospy` or `libcosim`.
    pub master: String,
    pub version: FmiVersion,
    /// Python with the master installed.
    pub python: PathBuf,
    /// The FMI cdylib packaged into the SSP.
    pub lib: PathBuf,
    /// Re-plans of the trunk against the arms before the master runs (0: the plan of the SSP as written): up to
    /// this many system runs in this process, coupled as the master couples them ([`super::replan`]); the best
    /// correction goes into the SSP the master runs.
    pub replan: usize,
}

impl SystemRun {
    /// Checks what can be checked before anything runs: the master/FMI pair (FMI 2: see the module doc) and both
    /// scenarios.
    pub fn check(&self) -> Result<SystemSpec, StudyError> {
        if self.master == "libcosim" && self.version == FmiVersion::Fmi3 {
            return Err(StudyError::MasterRefusesFmi3);
        }
        if self.version == FmiVersion::Fmi3 {
            return Err(StudyError::MasterCannotReadFmi3Arrays {
                arrays: fmi3_recorded_arrays(),
            });
        }
        self.without().check()?;
        Ok(self.scenario.check()?)
    }

    /// The scenario without the payload (the trunk plan balances the empty arms, unless the user fixed
    /// `payload_expected`).
    pub fn without(&self) -> Scenario {
        Scenario {
            payload: 0.0,
            ..self.scenario.clone()
        }
    }

    /// How the master couples the components (what the in-process re-planning copies).
    pub fn scheme(&self) -> Scheme {
        if self.master == "libcosim" {
            Scheme::Jacobi
        } else {
            Scheme::Sequential
        }
    }

    /// The FMI version as the CLI and the summary spell it.
    pub fn fmi(&self) -> &'static str {
        match self.version {
            FmiVersion::Fmi3 => "3",
            _ => "2",
        }
    }
}

/// A pair of figures of the runs with and without the payload.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WithWithout {
    pub payload: f64,
    pub no_payload: f64,
}

/// The figures of a system run (`summary.json`; its keys are written in sorted order).
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SystemSummary {
    pub master: String,
    pub fmi: String,
    /// Experiment of Table 4, or 0 for a walk of a configuration file.
    pub experiment: u32,
    /// The walk's name: `experimentN` or the configuration file's stem (the SSP's ParameterSet).
    pub walk: String,
    pub description: String,
    pub payload_kg: f64,
    pub step_s: f64,
    pub stop_time_s: f64,
    pub samples: usize,
    /// Smallest ZMP margin over the whole run after the first recorded row (m; < 0: outside the support
    /// polygon; that row precedes the master's first transfer of the arms' wrenches to the gait).
    pub zmp_margin_min_m: WithWithout,
    /// Smallest ZMP margin during the walk, between the standing phases (m).
    pub zmp_margin_min_walk_m: WithWithout,
    /// Smallest ZMP margin standing after the walk (m).
    pub zmp_margin_min_standing_after_m: WithWithout,
    /// Start and end of the walk (s).
    pub walk_s: [f64; 2],
    /// Largest |torque| of each gait joint (N·m).
    pub tau_max_abs_Nm: BTreeMap<String, WithWithout>,
    /// Largest |motor torque / rated torque| of the five drives of each arm, with the payload.
    pub arm_torque_ratio_max: BTreeMap<String, Vec<f64>>,
    /// Wall time of the two master runs (s; the last run of each when re-planned).
    pub wall_time_s: WithWithout,
    /// The re-planning of the runs with and without the payload (`--replan`), if any.
    pub replan: Option<[Replan; 2]>,
    /// Whether the ground can produce the foot loads of the run with the payload, recomputed from BipedGait's
    /// contact outputs ([`crate::gait::contact`]).
    pub contact: ContactSummary,
    /// Every result of the run with the payload that no real robot could produce, in words with the figure and
    /// the time: the ZMP outside the support polygon, an infeasible contact, an arm motor over its rating. Empty
    /// when the system stands.
    pub flags: Vec<String>,
}

impl SystemSummary {
    /// Largest |torque| of the leg joints with the payload (N·m).
    pub fn max_leg_torque(&self) -> f64 {
        max_over(&self.tau_max_abs_Nm, &LEG_JOINTS)
    }

    /// Largest |torque| of the trunk joints with the payload (N·m).
    pub fn max_trunk_torque(&self) -> f64 {
        max_over(&self.tau_max_abs_Nm, &TRUNK_JOINTS)
    }

    /// Largest motor-torque ratio of `arm` (`left` or `right`).
    pub fn max_ratio(&self, arm: &str) -> f64 {
        self.arm_torque_ratio_max
            .get(arm)
            .map_or(f64::NAN, |v| v.iter().fold(0.0, |m, x| m.max(*x)))
    }
}

fn max_over(tau: &BTreeMap<String, WithWithout>, joints: &[&str]) -> f64 {
    joints
        .iter()
        .filter_map(|j| tau.get(*j))
        .fold(0.0, |m, v| m.max(v.payload))
}

/// A finished system run.
#[derive(Clone, Debug, Serialize)]
pub struct SystemStudy {
    /// The figures.
    pub summary: SystemSummary,
    /// Every output of every component as the master saw it, with and without the payload (published as
    /// the master wrote them, not as JSON).
    #[serde(skip)]
    pub with: NumTable,
    #[serde(skip)]
    pub without: NumTable,
    /// The files the master run left in the work directory that belong to the result: the two result tables
    /// and the SSP that ran (with the payload); names relative to the work directory.
    pub staged: Vec<String>,
}

fn run_master(
    python: &Path,
    driver: &Path,
    master: &str,
    ssp: &Path,
    csv: &Path,
) -> Result<(), StudyError> {
    // A temporary directory of its own for the master: ecos extracts each FMU to $TMPDIR/ecos_<model>_<guid> and
    // reuses an extraction of the same GUID, which would hide a changed resource (a re-planned correction); the
    // extractions then go with the work directory instead of piling up in /tmp.
    // (absolute: ecos builds the FMUs' resource URIs from it)
    let tmp = csv.with_extension("tmp");
    std::fs::create_dir_all(&tmp).map_err(|e| IoError::file(&tmp, e))?;
    let tmp = std::fs::canonicalize(&tmp).map_err(|e| IoError::file(&tmp, e))?;
    let status = Command::new(python)
        .env("TMPDIR", &tmp)
        .arg(driver)
        .args(["run", "--master", master, "--ssp"])
        .arg(ssp)
        .arg("--out")
        .arg(csv)
        .arg("--log")
        .arg(csv.with_extension("log"))
        .status()
        .map_err(|source| StudyError::MasterStart {
            python: python.to_path_buf(),
            source,
        })?;
    if !status.success() {
        return Err(StudyError::MasterFailed {
            master: master.to_string(),
            ssp: ssp
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            status: match status.code() {
                Some(c) => format!("exit code {c}"),
                None => "killed by a signal".into(),
            },
        });
    }
    Ok(())
}

/// Runs `req` with the payload and without it in `work` (a fresh directory the caller removes).
pub fn run(req: &SystemRun, work: &Path) -> Result<SystemStudy, StudyError> {
    let spec = req.check()?;
    let without = req.without();
    let driver = work.join("cosim_system.py");
    std::fs::write(&driver, DRIVER).map_err(|e| IoError::file(&driver, e))?;
    eprintln!(
        "cosim system: {} in {} (FMI {}), with {} kg and without payload",
        req.scenario.parameter_set_name(),
        req.master,
        req.fmi(),
        req.scenario.payload
    );
    let [csv_with, csv_without] = MASTER_OUTPUTS.map(|n| work.join(n));
    let (with, wall_with, replan_with) =
        run_scenario(req, &req.scenario, &driver, work, &csv_with, "payload")?;
    let (without, wall_without, replan_without) = run_scenario(
        req,
        &without,
        &driver,
        &work.join("no_payload"),
        &csv_without,
        "no payload",
    )?;
    if with.rows.len() != without.rows.len() {
        return Err(StudyError::SampleCounts {
            with: with.rows.len(),
            without: without.rows.len(),
        });
    }
    let mut summary = summary(req, &spec, &with, &without, [wall_with, wall_without])?;
    if let (Some(a), Some(b)) = (replan_with, replan_without) {
        summary.replan = Some([a, b]);
    }
    let mut staged: Vec<String> = MASTER_OUTPUTS.iter().map(|s| s.to_string()).collect();
    staged.push(ssp::ssp_file_name(req.version));
    Ok(SystemStudy {
        summary,
        with,
        without,
        staged,
    })
}

/// The actual ZMP's offset from the desired one at every recorded row after the first (time, dx, dy).
fn zmp_errors(table: &NumTable) -> Result<Vec<(f64, f64, f64)>, StudyError> {
    let v = biped_gait::vars();
    let col = |h: &crate::cosim::vars::Real| table.values(&format!("{}.{}", ssp::GAIT, h.name()));
    let t = table.values("time")?;
    let (ax, ay) = (col(&v.zmp_actual[0])?, col(&v.zmp_actual[1])?);
    let (px, py) = (col(&v.zmp_planned[0])?, col(&v.zmp_planned[1])?);
    Ok((1..t.len())
        .map(|i| (t[i], ax[i] - px[i], ay[i] - py[i]))
        .collect())
}

/// Re-plans `scenario` in this process (`req.replan` times at most, see [`super::replan`]), writes its SSP into
/// `dir` and runs it in the master into `csv`: returns the master's table, its wall time and the convergence.
fn run_scenario(
    req: &SystemRun,
    scenario: &Scenario,
    driver: &Path,
    dir: &Path,
    csv: &Path,
    what: &str,
) -> Result<(NumTable, f64, Option<Replan>), StudyError> {
    let mut sc = scenario.clone();
    let mut plan = None;
    if req.replan > 0 {
        let scheme = req.scheme();
        let (s, r) = replan::replan(&sc, scheme, req.replan + 1, replan::TOLERANCE, |k, e| {
            eprintln!(
                "cosim system: {what}, in-process run {k} ({scheme:?} as {}): actual ZMP up to {:.3} mm from plan",
                req.master,
                1e3 * e
            )
        })?;
        (sc, plan) = (s, Some(r));
    }
    let ssp_path = write_ssp(&sc, &[req.version], &req.lib, dir)?.remove(0);
    let t0 = std::time::Instant::now();
    run_master(&req.python, driver, &req.master, &ssp_path, csv)?;
    let wall = t0.elapsed().as_secs_f64();
    let table = csv::read(csv)?;
    if let Some(r) = &mut plan {
        let worst = replan::zmp_error_max(&zmp_errors(&table)?);
        eprintln!(
            "cosim system: {what}, {} run of the re-planned SSP: actual ZMP up to {:.3} mm from plan",
            req.master,
            1e3 * worst
        );
        r.master_zmp_error_max_m = Some(worst);
    }
    Ok((table, wall, plan))
}

fn max_abs(y: &[f64]) -> f64 {
    y.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// The smallest value of `y` at the times `t` for which `keep` holds.
fn min_where(t: &[f64], y: &[f64], keep: impl Fn(f64) -> bool) -> f64 {
    t.iter()
        .zip(y)
        .filter(|(ti, _)| keep(**ti))
        .fold(f64::INFINITY, |m, (_, v)| m.min(*v))
}

/// Columns of the master's output are `component.variable`, the variable named by its handle.
fn margin_col() -> String {
    format!("{}.{}", ssp::GAIT, biped_gait::vars().zmp_margin.name())
}

/// Column of the k-th gait torque (legs, then trunk, in the order of [`LEG_JOINTS`], [`TRUNK_JOINTS`]).
fn tau_col(k: usize) -> String {
    format!("{}.{}", ssp::GAIT, biped_gait::vars().tau.name(k))
}

/// The FMI 3 arrays the summary records (`gait.tau[14]`, `left.torque_ratio[5]`, ...), named as the FMI 3
/// modelDescription names them (the array its element handle belongs to).
fn fmi3_recorded_arrays() -> String {
    let array = |info: &ModelInfo, vr: u32| {
        info.variables[vr as usize]
            .array
            .as_ref()
            .map(|a| format!("{}[{}]", a.name, a.len))
            .unwrap_or_else(|| info.variables[vr as usize].name.to_string())
    };
    let (gait, arm) = (ModelKind::BipedGait.info(), ModelKind::KubirArm.info());
    let mut out = vec![format!(
        "{}.{}",
        ssp::GAIT,
        array(&gait, biped_gait::vars().tau.vr(0))
    )];
    for side in ssp::ARMS {
        out.push(format!(
            "{side}.{}",
            array(&arm, kubir_arm::vars().torque_ratio.vr(0))
        ));
    }
    out.join(", ")
}

/// Column of the motor-torque ratio of joint `i` (1-based) of `arm`.
fn ratio_col(arm: &str, i: usize) -> String {
    format!("{arm}.{}", kubir_arm::vars().torque_ratio.name(i - 1))
}

fn summary(
    req: &SystemRun,
    spec: &SystemSpec,
    ow: &NumTable,
    on: &NumTable,
    wall: [f64; 2],
) -> Result<SystemSummary, StudyError> {
    let t = ow.values("time")?;
    let (mw, mn) = (ow.values(&margin_col())?, on.values(&margin_col())?);
    // The walk proper: between the standing phases (the arms catch their load while standing).
    let t_stand = spec
        .value(ssp::GAIT, biped_gait::vars().t_stand.name())
        .unwrap_or(0.0);
    let end = spec.stop_time - t_stand;
    let pair = |keep: &dyn Fn(f64) -> bool| WithWithout {
        payload: min_where(&t, &mw, keep),
        no_payload: min_where(&t, &mn, keep),
    };
    let mut tau_max = BTreeMap::new();
    for (k, j) in LEG_JOINTS.iter().chain(TRUNK_JOINTS.iter()).enumerate() {
        let name = tau_col(k);
        tau_max.insert(
            j.to_string(),
            WithWithout {
                payload: max_abs(&ow.values(&name)?),
                no_payload: max_abs(&on.values(&name)?),
            },
        );
    }
    let mut ratio_max = BTreeMap::new();
    for arm in ssp::ARMS {
        let v = (1..=5)
            .map(|i| ow.values(&ratio_col(arm, i)).map(|c| max_abs(&c)))
            .collect::<Result<Vec<f64>, _>>()?;
        ratio_max.insert(arm.to_string(), v);
    }
    let mu = spec
        .value(ssp::GAIT, biped_gait::vars().friction.name())
        .unwrap_or(crate::gait::contact::DEFAULT_FRICTION);
    // The first recorded row of either master precedes its first transfer of the arms' wrenches to the gait:
    // ecos records the start time before any transfer, libcosim's observer reads the gait's direct-feedthrough
    // outputs of its first step before the transfer (one step of lag). The gait has walked that row without
    // arms; the flags judge the connected system from the next row on.
    let first = usize::from(t.len() > 1);
    let contact = contact_of(ow, &t, mu, first)?;
    let mut flags = Vec::new();
    if let Some(k) = (first..t.len()).min_by(|a, b| mw[*a].total_cmp(&mw[*b])) {
        if mw[k] < 0.0 {
            flags.push(format!(
                "the actual ZMP leaves the support polygon: by up to {:.1} mm, at t = {:.3} s (first at t = {:.3} s)",
                -1e3 * mw[k],
                t[k],
                t[(first..t.len()).find(|&i| mw[i] < 0.0).unwrap_or(k)]
            ));
        }
    }
    if !contact.feasible {
        flags.push(contact.message());
    }
    for (arm, ratios) in &ratio_max {
        for (i, r) in ratios.iter().enumerate() {
            if *r > 1.0 {
                flags.push(format!(
                    "the {arm} arm's joint {} motor runs at up to {r:.3} times its rated torque",
                    i + 1
                ));
            }
        }
    }
    Ok(SystemSummary {
        master: req.master.clone(),
        fmi: req.fmi().to_string(),
        experiment: req.scenario.experiment,
        walk: req.scenario.parameter_set_name(),
        description: spec.description.clone(),
        payload_kg: req.scenario.payload,
        step_s: spec.step,
        stop_time_s: spec.stop_time,
        samples: t.len(),
        zmp_margin_min_m: pair(&|ti| first == 0 || ti > t[0]),
        zmp_margin_min_walk_m: pair(&|ti| ti >= t_stand - 1e-9 && ti <= end + 1e-9),
        zmp_margin_min_standing_after_m: pair(&|ti| ti > end + 1e-9),
        walk_s: [t_stand, end],
        tau_max_abs_Nm: tau_max,
        arm_torque_ratio_max: ratio_max,
        wall_time_s: WithWithout {
            payload: wall[0],
            no_payload: wall[1],
        },
        contact,
        flags,
        replan: None,
    })
}

/// Column of contact output `k` (normal force, friction needed, CoP x, CoP y, CoP margin) of foot `s`.
fn contact_col(s: usize, k: usize) -> String {
    format!("{}.{}", ssp::GAIT, biped_gait::vars().contact[s].name(k))
}

/// The contact figures of a master's result table from row `first` on, from BipedGait's contact outputs (a
/// foot whose normal force output is exactly 0 carries no load).
fn contact_of(
    table: &NumTable,
    t: &[f64],
    mu: f64,
    first: usize,
) -> Result<ContactSummary, StudyError> {
    let cols: Vec<Vec<Vec<f64>>> = (0..2)
        .map(|s| (0..5).map(|k| table.values(&contact_col(s, k))).collect())
        .collect::<Result<_, _>>()?;
    let mut summary = ContactSummary::new(mu);
    for (i, ti) in t.iter().enumerate().skip(first) {
        let feet: [FootContact; 2] = std::array::from_fn(|s| {
            let c = |k: usize| cols[s][k][i];
            let normal = c(0);
            if normal == 0.0 {
                FootContact::UNLOADED
            } else if normal < 0.0 {
                FootContact {
                    loaded: true,
                    normal,
                    tangential: f64::NAN,
                    friction_required: f64::INFINITY,
                    cop: (f64::NAN, f64::NAN),
                    cop_margin: f64::NEG_INFINITY,
                }
            } else {
                FootContact {
                    loaded: true,
                    normal,
                    tangential: c(1) * normal,
                    friction_required: c(1),
                    cop: (c(2), c(3)),
                    cop_margin: c(4),
                }
            }
        });
        summary.add(*ti, &feet, feet[0].normal + feet[1].normal);
    }
    Ok(summary)
}

fn series(t: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    t.iter().zip(y).map(|(a, b)| (*a, b * scale)).collect()
}

impl SystemStudy {
    /// The files computed from the two runs (name, bytes): `system.csv` (time, ZMP margins, leg and trunk
    /// torques with and without the payload, the arms' motor-torque ratios), the figures `zmp_margin`,
    /// `leg_torques` (one panel per joint), `trunk_torques`, `arm_torque_ratio` (one panel per arm joint), each
    /// as `.svg` and `.png`, and `summary.json`.
    pub fn files(&self) -> Result<Vec<(String, Vec<u8>)>, StudyError> {
        let (ow, on, s) = (&self.with, &self.without, &self.summary);
        let t = ow.values("time")?;
        let mut header = vec!["time [s]".to_string()];
        let mut cols: Vec<Vec<f64>> = vec![t.clone()];
        let mut add = |name: String, v: Vec<f64>| {
            header.push(name);
            cols.push(v);
        };
        add("zmp_margin_payload [m]".into(), ow.values(&margin_col())?);
        add(
            "zmp_margin_no_payload [m]".into(),
            on.values(&margin_col())?,
        );
        for (k, j) in LEG_JOINTS.iter().chain(TRUNK_JOINTS.iter()).enumerate() {
            add(format!("tau_{j}_payload [N.m]"), ow.values(&tau_col(k))?);
            add(format!("tau_{j}_no_payload [N.m]"), on.values(&tau_col(k))?);
        }
        for arm in ssp::ARMS {
            for i in 1..=5 {
                add(
                    format!("{arm}_torque_ratio{i}_payload [1]"),
                    ow.values(&ratio_col(arm, i))?,
                );
            }
        }
        let mut table = Table::new(header);
        for k in 0..t.len() {
            table.push(cols.iter().map(|c| Cell::Num(c[k])).collect());
        }

        let label = match s.experiment {
            0 => format!("walk {} ({})", s.walk, s.master),
            n => format!("experiment {n} ({})", s.master),
        };
        let (mw, mn) = (ow.values(&margin_col())?, on.values(&margin_col())?);
        let (t0, t1) = (t[0], t[t.len() - 1]);
        let zmp = Chart::new(
            &format!("ZMP stability margin, {label}"),
            "time [s]",
            "ZMP margin [mm] (> 0: inside the support polygon)",
        )
        .legend(Legend::LowerRight)
        .with(Series::new(
            &format!("{} kg payload", s.payload_kg),
            series(&t, &mw, 1e3),
            0,
        ))
        .with(Series::new("no payload", series(&t, &mn, 1e3), 1).dashed())
        .with(
            Series::new("", vec![(t0, 0.0), (t1, 0.0)], 6)
                .width(1)
                .dashed(),
        )
        .figure(900, 420);

        // joint torques, one panel per joint: left and right legs (colour), with (solid) and without (dashed)
        // the payload
        let mut legs = Vec::new();
        for (j, name) in gait::LEG_JOINT_NAMES.iter().enumerate() {
            let mut c = Chart::new(name, "time [s]", "torque [N·m]");
            for (side, first) in [("left", 0), ("right", 6)] {
                let col = tau_col(first + j);
                let k = first / 6;
                c = c
                    .with(Series::new(
                        &format!("{side} ({}), payload", LEG_JOINTS[first + j]),
                        series(&t, &ow.values(&col)?, 1.0),
                        k,
                    ))
                    .with(
                        Series::new("no payload", series(&t, &on.values(&col)?, 1.0), k).dashed(),
                    );
            }
            c.legend = if j == 0 {
                Legend::UpperRight
            } else {
                Legend::None
            };
            legs.push(c);
        }
        let legs = Figure::grid(
            &format!("Leg joint torques, {label} (blue: left, orange: right; solid: payload, dashed: none)"),
            legs,
            3,
            1200,
            700,
        );
        let mut trunk = Chart::new(
            &format!("Trunk joint torques, {label} (solid: payload, dashed: none)"),
            "time [s]",
            "torque [N·m]",
        );
        for (k, j) in TRUNK_JOINTS.iter().enumerate() {
            let col = tau_col(LEG_JOINTS.len() + k);
            trunk = trunk
                .with(Series::new(
                    &format!("{} ({j}), payload", gait::TRUNK_JOINT_NAMES[k]),
                    series(&t, &ow.values(&col)?, 1.0),
                    k,
                ))
                .with(
                    Series::new(
                        &format!("{} ({j}), no payload", gait::TRUNK_JOINT_NAMES[k]),
                        series(&t, &on.values(&col)?, 1.0),
                        k,
                    )
                    .dashed(),
                );
        }
        let trunk = trunk.figure(900, 420);

        // the arms' motor torque over the rating, one panel per arm joint
        let mut arms = Vec::new();
        for (i, name) in ARM_JOINTS.iter().enumerate() {
            let [l, r] = ssp::ARMS.map(|arm| ow.values(&ratio_col(arm, i + 1)));
            arms.push(
                Chart::new(
                    &format!("q{} {name}", i + 1),
                    "time [s]",
                    "motor torque / rated [1]",
                )
                .legend(if i == 0 {
                    Legend::UpperRight
                } else {
                    Legend::None
                })
                .with(Series::new("left arm", series(&t, &l?, 1.0), 0))
                .with(Series::new("right arm", series(&t, &r?, 1.0), 1).dashed())
                .with(
                    Series::new("rating", vec![(t0, 1.0), (t1, 1.0)], 6)
                        .width(1)
                        .dashed(),
                ),
            );
        }
        let ratio = Figure::grid(
            &format!(
                "Arm motor torque / rating, {} kg payload, {label}",
                s.payload_kg
            ),
            arms,
            3,
            1200,
            640,
        );

        let json = crate::io::json_sorted_pretty(s)
            .map_err(|e| StudyError::json("the system summary", e))?;
        let mut files = vec![("system.csv".to_string(), table.to_csv().into_bytes())];
        files.extend(zmp.files("zmp_margin")?);
        files.extend(legs.files("leg_torques")?);
        files.extend(trunk.files("trunk_torques")?);
        files.extend(ratio.files("arm_torque_ratio")?);
        files.push(("summary.json".into(), (json + "\n").into_bytes()));
        Ok(files)
    }
}
