//! `biped-cosim cosim system --out DIR [--experiment N] [--master ecospy|libcosim]`: the walking system of
//! `biped-cosim ssp` (BipedGait + two KubirArm holding a payload) run through an existing co-simulation master,
//! twice: with the payload (compensated by the trunk plan) and without it.
//!
//! The master is driven by `scripts/cosim_system.py` (embedded in this binary and written next to the
//! temporary SSP files), run with the Python of `--python`, of `$BIPED_COSIM_PYTHON`, or the repository's
//! `.venv` (`./.venv/bin/python`, or `.venv` two levels above this executable, i.e. the checkout of
//! `target/release/biped-cosim`). Outputs (all written to a temporary directory first, moved into DIR only
//! when both runs succeeded):
//! - `system.csv`: time, ZMP margin with and without the payload, leg and trunk torques with and without,
//!   the arm motor-torque ratios (`torque_ratio[*]`: motor torque over its rating) of both arms;
//! - `outputs_payload.csv`, `outputs_no_payload.csv`: every output of every component, as the master saw it;
//! - `zmp_margin.svg`, `leg_torques.svg`, `trunk_torques.svg`, `arm_torque_ratio.svg`, `summary.json`;
//! - `CarryPayload.ssp`: the system that was run (with the payload).
use super::fmu::find_lib;
use super::ssp::ScenarioArgs;
use super::CliResult;
use biped_cosim::cosim::ssp::{self, Scenario};
use biped_cosim::cosim::FmiVersion;
use biped_cosim::io::csv::{Cell, Table};
use biped_cosim::io::svg::{Plot, Series};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The master driver, shipped inside the binary.
pub const DRIVER: &str = include_str!("../../scripts/cosim_system.py");
/// Environment variable naming the Python interpreter that has the masters installed.
pub const PYTHON_ENV: &str = "BIPED_COSIM_PYTHON";

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Co-simulation master: ecospy (FMI 2 and 3) or libcosim (FMI 2).
    #[arg(long, default_value = "ecospy", value_parser = ["ecospy", "libcosim"])]
    pub master: String,
    /// FMI standard of the FMUs in the SSP: 2 or 3 (libcosim: 2 only).
    #[arg(long, default_value = "2", value_parser = ["2", "3"])]
    pub fmi: String,
    /// Python interpreter with the master installed (default: $BIPED_COSIM_PYTHON, then the repository's .venv).
    #[arg(long)]
    pub python: Option<PathBuf>,
    /// The FMI shared library to package (default: libbiped_cosim_fmu.so next to this executable).
    #[arg(long)]
    pub lib: Option<PathBuf>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

/// The Python to run the driver with.
pub fn find_python(explicit: Option<&Path>) -> Result<PathBuf, super::CliError> {
    if let Some(p) = explicit {
        return if p.is_file() {
            Ok(p.to_path_buf())
        } else {
            Err(format!("--python {}: no such file", p.display()).into())
        };
    }
    if let Some(p) = std::env::var_os(PYTHON_ENV) {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!("${PYTHON_ENV} = {}: no such file", p.display()).into())
        };
    }
    let mut tried = vec![PathBuf::from(".venv/bin/python")];
    if let Some(root) = std::env::current_exe()?
        .parent()
        .and_then(|d| d.parent())
        .and_then(|d| d.parent())
    {
        tried.push(root.join(".venv/bin/python"));
    }
    tried
        .iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| {
            format!(
                "no Python with the co-simulation masters found (tried {}): run ./scripts/setup.sh, or pass \
                 --python PATH / set ${PYTHON_ENV}",
                tried
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
            .into()
        })
}

/// A result CSV of the driver: header names (units stripped) and rows.
pub struct Outputs {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Outputs {
    pub fn parse(text: &str, path: &Path) -> Result<Self, super::CliError> {
        let mut lines = text.lines();
        let header = lines
            .next()
            .ok_or_else(|| format!("{}: empty result", path.display()))?;
        let names: Vec<String> = header
            .split(',')
            .map(|h| h.split(" [").next().unwrap_or(h).trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, l) in lines.enumerate() {
            let row = l
                .split(',')
                .map(|c| match c.trim() {
                    "True" => Ok(1.0),
                    "False" => Ok(0.0),
                    x => x.parse::<f64>(),
                })
                .collect::<Result<Vec<f64>, _>>()
                .map_err(|e| format!("{} line {}: {e}", path.display(), i + 2))?;
            if row.len() != names.len() {
                return Err(format!(
                    "{} line {}: {} values for {} columns",
                    path.display(),
                    i + 2,
                    row.len(),
                    names.len()
                )
                .into());
            }
            rows.push(row);
        }
        Ok(Outputs { names, rows })
    }

    pub fn column(&self, name: &str) -> Result<Vec<f64>, super::CliError> {
        let i = self
            .names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| format!("the master's result has no column {name}"))?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }
}

fn run_master(
    python: &Path,
    driver: &Path,
    master: &str,
    ssp: &Path,
    csv: &Path,
) -> Result<(), super::CliError> {
    let status = Command::new(python)
        .arg(driver)
        .args(["run", "--master", master, "--ssp"])
        .arg(ssp)
        .arg("--out")
        .arg(csv)
        .arg("--log")
        .arg(csv.with_extension("log"))
        .status()
        .map_err(|e| format!("cannot start {}: {e}", python.display()))?;
    if !status.success() {
        return Err(format!(
            "the {master} run of {} failed ({}); the driver's messages are above",
            ssp.file_name()
                .map(|n| n.to_string_lossy())
                .unwrap_or_default(),
            match status.code() {
                Some(c) => format!("exit code {c}"),
                None => "killed by a signal".into(),
            }
        )
        .into());
    }
    Ok(())
}

fn series(t: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    t.iter().zip(y).map(|(a, b)| (*a, b * scale)).collect()
}

fn max_abs(y: &[f64]) -> f64 {
    y.iter().fold(0.0, |m, v| m.max(v.abs()))
}

fn min_of(y: &[f64]) -> f64 {
    y.iter().fold(f64::INFINITY, |m, v| m.min(*v))
}

const LEG_JOINTS: [&str; 12] = [
    "L1", "L2", "L3", "L4", "L5", "L6", "R1", "R2", "R3", "R4", "R5", "R6",
];
const TRUNK_JOINTS: [&str; 2] = ["T1", "T2"];

pub fn run(a: Args) -> CliResult {
    let version = if a.fmi == "3" {
        FmiVersion::Fmi3
    } else {
        FmiVersion::Fmi2
    };
    if a.master == "libcosim" && version == FmiVersion::Fmi3 {
        return Err(
            "libcosim runs FMI 2 FMUs only (libcosim 0.0.6 crashes on FMI 3 FMUs): use --fmi 2 or \
                    --master ecospy"
                .into(),
        );
    }
    let with = a.scenario.scenario();
    // Without the payload the trunk plan balances the empty arms (unless the user fixed payload_expected).
    let without = Scenario {
        payload: 0.0,
        ..with.clone()
    };
    let spec_with = with.check()?;
    without.check()?;
    let lib = find_lib(a.lib.as_deref())?;
    let python = find_python(a.python.as_deref())?;

    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
    let tmp = a.out.join(format!(".cosim-system-{}", std::process::id()));
    let result = (|| -> CliResult {
        std::fs::create_dir_all(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        let driver = tmp.join("cosim_system.py");
        std::fs::write(&driver, DRIVER).map_err(|e| format!("{}: {e}", driver.display()))?;
        let ssp_with = super::ssp::write(&with, &[version], &lib, &tmp)?.remove(0);
        let empty_dir = tmp.join("no_payload");
        let ssp_without = super::ssp::write(&without, &[version], &lib, &empty_dir)?.remove(0);
        eprintln!(
            "cosim system: experiment {} in {} (FMI {}), with {} kg and without payload",
            with.experiment, a.master, a.fmi, with.payload
        );
        let csv_with = tmp.join("outputs_payload.csv");
        let csv_without = tmp.join("outputs_no_payload.csv");
        let t0 = std::time::Instant::now();
        run_master(&python, &driver, &a.master, &ssp_with, &csv_with)?;
        let wall_with = t0.elapsed().as_secs_f64();
        let t1 = std::time::Instant::now();
        run_master(&python, &driver, &a.master, &ssp_without, &csv_without)?;
        let wall_without = t1.elapsed().as_secs_f64();

        let read = |p: &Path| -> Result<Outputs, super::CliError> {
            Outputs::parse(
                &std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?,
                p,
            )
        };
        let ow = read(&csv_with)?;
        let on = read(&csv_without)?;
        if ow.rows.len() != on.rows.len() {
            return Err(format!(
                "the two runs have {} and {} samples",
                ow.rows.len(),
                on.rows.len()
            )
            .into());
        }
        let t = ow.column("time")?;
        let mut header = vec!["time [s]".to_string()];
        let mut cols: Vec<Vec<f64>> = vec![t.clone()];
        let mut add = |name: String, v: Vec<f64>| {
            header.push(name);
            cols.push(v);
        };
        add(
            "zmp_margin_payload [m]".into(),
            ow.column("gait.zmp.margin")?,
        );
        add(
            "zmp_margin_no_payload [m]".into(),
            on.column("gait.zmp.margin")?,
        );
        for j in LEG_JOINTS.iter().chain(TRUNK_JOINTS.iter()) {
            add(
                format!("tau_{j}_payload [N.m]"),
                ow.column(&format!("gait.tau_{j}"))?,
            );
            add(
                format!("tau_{j}_no_payload [N.m]"),
                on.column(&format!("gait.tau_{j}"))?,
            );
        }
        for arm in ssp::ARMS {
            for i in 1..=5 {
                add(
                    format!("{arm}_torque_ratio{i}_payload [1]"),
                    ow.column(&format!("{arm}.torque_ratio[{i}]"))?,
                );
            }
        }
        let mut table = Table::new(header.clone());
        for k in 0..t.len() {
            table.push(cols.iter().map(|c| Cell::Num(c[k])).collect());
        }
        let file = |n: &str| tmp.join(n);
        let write = |n: &str, text: String| -> CliResult {
            std::fs::write(file(n), text).map_err(|e| format!("{n}: {e}").into())
        };
        write("system.csv", table.to_csv())?;

        let label = format!("experiment {} ({})", with.experiment, a.master);
        let mw = ow.column("gait.zmp.margin")?;
        let mn = on.column("gait.zmp.margin")?;
        let zmp = Plot::new(
            &format!("ZMP stability margin, {label}"),
            "time [s]",
            "margin [mm] (> 0: inside the support polygon)",
        )
        .with(Series::new(
            &format!("{} kg payload", with.payload),
            series(&t, &mw, 1e3),
            0,
        ))
        .with(Series::new("no payload", series(&t, &mn, 1e3), 1).dashed())
        .with(Series::new("", vec![(t[0], 0.0), (t[t.len() - 1], 0.0)], 6).dashed());
        write("zmp_margin.svg", zmp.to_svg(900.0, 420.0))?;

        // joint torques with (solid) and without (dashed) the payload
        let torques = |what: &str, joints: &[&str]| -> Result<Plot, super::CliError> {
            let mut p = Plot::new(
                &format!("{what} joint torques, {label} (solid: payload, dashed: none)"),
                "time [s]",
                "torque [N·m]",
            );
            for (k, j) in joints.iter().enumerate() {
                let name = format!("gait.tau_{j}");
                p = p
                    .with(Series::new(
                        &format!("tau_{j}"),
                        series(&t, &ow.column(&name)?, 1.0),
                        k,
                    ))
                    .with(Series::new("", series(&t, &on.column(&name)?, 1.0), k).dashed());
            }
            Ok(p)
        };
        write(
            "leg_torques.svg",
            torques("Leg", &LEG_JOINTS)?.to_svg(900.0, 500.0),
        )?;
        write(
            "trunk_torques.svg",
            torques("Trunk", &TRUNK_JOINTS)?.to_svg(900.0, 420.0),
        )?;

        let mut ratio = Plot::new(
            &format!(
                "Arm motor torque / rating, {} kg payload, {label} (solid: left, dashed: right)",
                with.payload
            ),
            "time [s]",
            "motor torque / rated torque [1]",
        );
        for i in 1..=5 {
            ratio = ratio
                .with(Series::new(
                    &format!("joint {i}"),
                    series(&t, &ow.column(&format!("left.torque_ratio[{i}]"))?, 1.0),
                    i - 1,
                ))
                .with(
                    Series::new(
                        "",
                        series(&t, &ow.column(&format!("right.torque_ratio[{i}]"))?, 1.0),
                        i - 1,
                    )
                    .dashed(),
                );
        }
        ratio =
            ratio.with(Series::new("rating", vec![(t[0], 1.0), (t[t.len() - 1], 1.0)], 6).dashed());
        write("arm_torque_ratio.svg", ratio.to_svg(900.0, 420.0))?;

        // The walk proper: between the standing phases (the arms catch their load while standing).
        let t_stand = spec_with.value(ssp::GAIT, "T_stand").unwrap_or(0.0);
        let walk = |y: &[f64]| -> f64 {
            t.iter()
                .zip(y)
                .filter(|(ti, _)| {
                    **ti >= t_stand - 1e-9 && **ti <= spec_with.stop_time - t_stand + 1e-9
                })
                .fold(f64::INFINITY, |m, (_, v)| m.min(*v))
        };
        let after = |y: &[f64]| -> f64 {
            t.iter()
                .zip(y)
                .filter(|(ti, _)| **ti > spec_with.stop_time - t_stand + 1e-9)
                .fold(f64::INFINITY, |m, (_, v)| m.min(*v))
        };
        let mut tau_max = serde_json::Map::new();
        for j in LEG_JOINTS.iter().chain(TRUNK_JOINTS.iter()) {
            tau_max.insert(
                j.to_string(),
                serde_json::json!({
                    "payload": max_abs(&ow.column(&format!("gait.tau_{j}"))?),
                    "no_payload": max_abs(&on.column(&format!("gait.tau_{j}"))?),
                }),
            );
        }
        let mut ratio_max = serde_json::Map::new();
        for arm in ssp::ARMS {
            let v: Vec<f64> = (1..=5)
                .map(|i| {
                    ow.column(&format!("{arm}.torque_ratio[{i}]"))
                        .map(|c| max_abs(&c))
                })
                .collect::<Result<_, _>>()?;
            ratio_max.insert(arm.to_string(), serde_json::json!(v));
        }
        let summary = serde_json::json!({
            "master": a.master,
            "fmi": a.fmi,
            "experiment": with.experiment,
            "description": spec_with.description,
            "payload_kg": with.payload,
            "step_s": spec_with.step,
            "stop_time_s": spec_with.stop_time,
            "samples": t.len(),
            "zmp_margin_min_m": {"payload": min_of(&mw), "no_payload": min_of(&mn)},
            "zmp_margin_min_walk_m": {"payload": walk(&mw), "no_payload": walk(&mn)},
            "zmp_margin_min_standing_after_m": {"payload": after(&mw), "no_payload": after(&mn)},
            "walk_s": [t_stand, spec_with.stop_time - t_stand],
            "tau_max_abs_Nm": tau_max,
            "arm_torque_ratio_max": ratio_max,
            "wall_time_s": {"payload": wall_with, "no_payload": wall_without},
        });
        write(
            "summary.json",
            serde_json::to_string_pretty(&summary)? + "\n",
        )?;
        println!(
            "cosim system: ZMP margin min {:.1} mm with {} kg, {:.1} mm without (during the walk: {:.1} / {:.1} mm); \
             largest arm torque ratio {:.3} (left) / {:.3} (right); {} run {:.1} s + {:.1} s wall",
            min_of(&mw) * 1e3,
            with.payload,
            min_of(&mn) * 1e3,
            walk(&mw) * 1e3,
            walk(&mn) * 1e3,
            summary["arm_torque_ratio_max"]["left"]
                .as_array()
                .map(|v| v.iter().filter_map(|x| x.as_f64()).fold(0.0, f64::max))
                .unwrap_or(f64::NAN),
            summary["arm_torque_ratio_max"]["right"]
                .as_array()
                .map(|v| v.iter().filter_map(|x| x.as_f64()).fold(0.0, f64::max))
                .unwrap_or(f64::NAN),
            a.master,
            wall_with,
            wall_without
        );

        // Everything computed: move the results into place.
        let ssp_name = ssp::ssp_file_name(version);
        let moves = [
            ("system.csv", "system.csv".to_string()),
            ("outputs_payload.csv", "outputs_payload.csv".into()),
            ("outputs_no_payload.csv", "outputs_no_payload.csv".into()),
            ("zmp_margin.svg", "zmp_margin.svg".into()),
            ("leg_torques.svg", "leg_torques.svg".into()),
            ("trunk_torques.svg", "trunk_torques.svg".into()),
            ("arm_torque_ratio.svg", "arm_torque_ratio.svg".into()),
            ("summary.json", "summary.json".into()),
            (ssp_name.as_str(), ssp_name.clone()),
        ];
        for (from, to) in moves {
            let dst = a.out.join(&to);
            std::fs::rename(file(from), &dst).map_err(|e| format!("{}: {e}", dst.display()))?;
            println!("wrote {}", dst.display());
        }
        Ok(())
    })();
    let _ = std::fs::remove_dir_all(&tmp);
    result
}
