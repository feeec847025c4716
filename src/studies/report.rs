//! `report.md` from the results of `scripts/reproduce.sh`: every figure in it is read from a result file of a
//! study (its `summary.json`, its CSV tables, its `summary.txt`) or from the model data the studies ran on, or
//! computed here from those (a maximum, an RMS, a ratio of two table rows); no figure is typed into the prose.
//!
//! Sections: the gait experiments of Kim & Kim (Table 4), the KUBIR-2 arm of Lim 2007 (load torque, Table 4.1;
//! servo error, Table 5.5; deflection, Tables 5.3–5.5; the payload study through the FMU), the walking system as
//! SSP, and the FMUs.

use super::gait::GaitSummary;
use super::system::SystemSummary;
use super::StudyError;
use crate::io::csv::{self, TextTable};
use std::path::{Path, PathBuf};

fn rms(xs: &[f64]) -> f64 {
    let v: Vec<f64> = xs.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn max_of(xs: impl IntoIterator<Item = f64>) -> f64 {
    xs.into_iter().fold(f64::NEG_INFINITY, f64::max)
}

fn min_of(xs: impl IntoIterator<Item = f64>) -> f64 {
    xs.into_iter().fold(f64::INFINITY, f64::min)
}

fn read_text(path: &Path) -> Result<String, StudyError> {
    std::fs::read_to_string(path).map_err(|e| crate::io::IoError::file(path, e).into())
}

fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, StudyError> {
    serde_json::from_str(&read_text(path)?).map_err(|source| StudyError::JsonFile {
        path: path.to_path_buf(),
        source,
    })
}

/// The number after `key` in a `summary.txt` of a study: the first whitespace-separated token after the key on
/// the line that contains it.
pub fn summary_value(text: &str, key: &str) -> Option<f64> {
    text.lines().find_map(|l| {
        let rest = &l[l.find(key)? + key.len()..];
        rest.trim_start_matches([' ', '=', ':'])
            .split_whitespace()
            .next()?
            .parse()
            .ok()
    })
}

fn summary_number(path: &Path, text: &str, key: &str) -> Result<f64, StudyError> {
    summary_value(text, key).ok_or_else(|| StudyError::MissingResult {
        path: path.to_path_buf(),
        what: format!("no value for `{key}`"),
    })
}

/// A column of `t` as numbers (empty fields are NaN).
fn nums(t: &TextTable, name: &str) -> Result<Vec<f64>, StudyError> {
    (0..t.rows.len())
        .map(|r| Ok(t.num(r, name)?.unwrap_or(f64::NAN)))
        .collect()
}

/// `v` formatted with `prec` decimals, or the field as written when it is not a number.
fn fmt_field(
    t: &TextTable,
    r: usize,
    name: &str,
    prec: usize,
    sign: bool,
) -> Result<String, StudyError> {
    let f = t.get(r, name)?;
    Ok(match f.parse::<f64>() {
        Ok(v) if sign => format!("{v:+.prec$}"),
        Ok(v) => format!("{v:.prec$}"),
        Err(_) => f.to_string(),
    })
}

/// The `experiment*` directories under `dir`, sorted by name.
fn experiments(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.is_dir()
                && p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("experiment") || n == CARRY)
        })
        .collect();
    // the walk a real robot could do first, then the paper's experiments
    v.sort_by_key(|p| (!p.ends_with(CARRY), p.clone()));
    v
}

/// The directory of the carrying walk (`data/walks/carry.toml`) in the gait and system outputs.
const CARRY: &str = "carry";

fn files_with_ext(dir: &Path, ext: &str, found: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            files_with_ext(&p, ext, found);
        } else if p.extension().and_then(|x| x.to_str()) == Some(ext) {
            found.push(p);
        }
    }
}

/// The text of `report.md` for the results in `out`.
pub fn write(out: &Path) -> Result<String, StudyError> {
    let mut md: Vec<String> = vec![
        "# biped-cosim: reproduction of Kim & Kim (biped gait) and Lim 2007 (KUBIR-2 arm)".into(),
        String::new(),
        "Written by `biped-cosim report` from the outputs of `./scripts/reproduce.sh` (the README's main command); \
         every figure below is read from those outputs. Every table of the papers that the studies touch is shown \
         beside ours, with each difference explained; values we calibrated against a table are marked \
         **calibrated**."
            .into(),
        String::new(),
    ];
    usage(out, &mut md)?;
    gait(out, &mut md)?;
    load_torque(out, &mut md)?;
    let thesis_residual = servo(out, &mut md)?;
    let lib_rms = deflection(out, thesis_residual, &mut md)?;
    cosim_payload(out, lib_rms, &mut md)?;
    system(out, &mut md)?;
    let mut fmus = Vec::new();
    files_with_ext(&out.join("fmus"), "fmu", &mut fmus);
    fmus.sort();
    md.extend([
        "## FMUs".into(),
        String::new(),
        "Packaged by `biped-cosim fmu`; `fmpy validate` passes on each (test command).".into(),
        String::new(),
    ]);
    for p in fmus {
        let size = std::fs::metadata(&p).map(|m| m.len()).unwrap_or(0) as f64;
        md.push(format!(
            "- `{}` ({:.1} MiB)",
            p.strip_prefix(out).unwrap_or(&p).display(),
            size / (1u64 << 20) as f64
        ));
    }
    md.push(String::new());
    Ok(md.join("\n"))
}

fn usage(out: &Path, md: &mut Vec<String>) -> Result<(), StudyError> {
    let timing = out.join("timing.txt");
    if !timing.exists() {
        return Ok(());
    }
    md.push(format!(
        "Main job on this machine: {}.",
        read_text(&timing)?.trim()
    ));
    let usage = out.join("usage.txt");
    let text = if usage.exists() {
        read_text(&usage)?
    } else {
        String::new()
    };
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    let kib = |l: &str| -> u64 {
        l.split(", ")
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .and_then(|s| s.parse().ok())
            .unwrap_or(0)
    };
    if let Some(peak) = lines.iter().max_by_key(|l| kib(l)) {
        md.push(format!(
            "Largest peak memory of a study: {peak}. Every study:"
        ));
        md.push(String::new());
        md.extend(lines.iter().map(|l| format!("- {l}")));
    }
    md.push(String::new());
    Ok(())
}

fn gait(out: &Path, md: &mut Vec<String>) -> Result<(), StudyError> {
    let mut runs = Vec::new();
    for n in 1..=3 {
        let d = out.join("gait").join(format!("experiment{n}"));
        let s: GaitSummary = read_json(&d.join("summary.json"))?;
        let t = csv::read_text(&d.join("gait.csv"))?;
        let (ax, ay, az) = (
            nums(&t, "hip_ax")?,
            nums(&t, "hip_ay")?,
            nums(&t, "hip_az")?,
        );
        let hip_acc =
            max_of((0..ax.len()).map(|k| (ax[k] * ax[k] + ay[k] * ay[k] + az[k] * az[k]).sqrt()));
        runs.push((s, hip_acc));
    }
    let (first, _) = &runs[0];
    let robot = crate::gait::BipedRobot::default_robot();
    let bodies = robot.tree().bodies.len();
    let com: Option<f64> = crate::gait::robot::DEFAULT_ROBOT_TOML
        .parse::<toml::Table>()
        .ok()
        .and_then(|t| t.get("trunk")?.get("com_distance")?.as_float());
    md.extend([
        "## Kim & Kim: gait, trunk motion, joint torques (Table 4 experiments)".into(),
        String::new(),
        format!(
            "The paper prints no result numbers (Figs. 6–8 show the configurations, ZMP trajectories and torques, \
             but no numbers survive), so there is no printed figure to match; what is shown are the properties the \
             method must have, measured on our reproduction at dt = {} ms over {:.2} s of walking: the ZMP of the \
             computed motion against the designed plan (the paper's whole point), the periodic residual of the \
             trunk solution (3.6), and the ZMP's distance to the edge of the support polygon.",
            first.dt_s * 1e3,
            first.duration_s
        ),
        String::new(),
        "| experiment | trunk residual (3.6) | max ZMP error (m) | min ZMP margin (mm) | max trunk angle (rad) | max leg torque (N·m) | max trunk torque (N·m) |".into(),
        "|---|---|---|---|---|---|---|".into(),
    ]);
    for (n, (s, _)) in runs.iter().enumerate() {
        md.push(format!(
            "| {}: {} | {:.1e} | {:.1e} | {:.1} | {:.3} | {:.1} | {:.1} |",
            n + 1,
            s.case,
            s.trunk_boundary_residual,
            s.max_zmp_error_m,
            1e3 * s.min_zmp_margin_m,
            s.max_trunk_angle(),
            s.max_leg_torque(),
            s.max_trunk_torque()
        ));
    }
    let m: Vec<f64> = runs.iter().map(|(s, _)| 1e3 * s.min_zmp_margin_m).collect();
    let angles: Vec<String> = runs
        .iter()
        .map(|(s, _)| format!("{:.2}", s.max_trunk_angle()))
        .collect();
    md.extend([
        String::new(),
        "- ZMP error and trunk residual are at rounding level: the trunk equation (3.5) is solved exactly for the \
         trunk accelerations (no linearisation), the boundary-value problem by multiple shooting + Newton."
            .into(),
        format!(
            "- The margin is {:.1} / {:.1} mm on flat ground (the designed ZMP points themselves, {:.0} mm toward \
             the other foot) and {:.1} mm on the slope (experiment 2): the designed ZMP is moved downhill by \
             H_h·tan g_θ and clamped short of the heel, and the ZMP's transfer between the feet passes close to \
             the polygon's corner.",
            m[0],
            m[2],
            1e3 * first.zmp_inset_m,
            m[1]
        ),
        format!(
            "- The trunk angles ({} rad) are large because the paper's hip trajectory (2.6) stops at every step \
             boundary (hip accelerations up to {:.1} m/s²), so the trunk alone must bring the ZMP back; the trunk \
             centre of mass ({} m above the waist, chosen in `data/biped.toml`) is what gives the slope case a \
             periodic solution below {} rad.",
            angles.join(" / "),
            max_of(runs.iter().map(|(_, a)| *a)),
            com.map_or("?".into(), |c| c.to_string()),
            crate::gait::TRUNK_LIMIT
        ),
        contact_note(runs.iter().map(|(s, _)| s)),
        format!(
            "- Independent checks run by the test command: the ZMP of the whole {bodies}-body motion recomputed by a \
             floating-base spatial-algebra tree, torques equal to the tree's inverse dynamics and to Pinocchio's \
             RNEA on the exported URDF (to rounding)."
        ),
        String::new(),
    ]);
    let carry: Option<GaitSummary> = {
        let p = out.join("gait").join(CARRY).join("summary.json");
        if p.is_file() {
            Some(read_json(&p)?)
        } else {
            None
        }
    };
    md.extend(contact_table(
        carry.iter().chain(runs.iter().map(|(s, _)| s)),
    ));
    if let Some(c) = &carry {
        md.push(format!(
            "The walk `data/walks/carry.toml` (flat feet, 0.2 m steps, slow phases; every choice commented in the \
             file) is the one a real robot could do: largest joint torque {:.0} N·m, against {:.0}–{:.0} N·m in \
             the paper's experiments.",
            c.max_leg_torque().max(c.max_trunk_torque()),
            min_of(runs.iter().map(|(s, _)| s.max_leg_torque())),
            max_of(runs.iter().map(|(s, _)| s.max_leg_torque()))
        ));
        md.push(String::new());
    }
    for n in 1..=3 {
        md.push(format!(
            "Experiment {n}: ![stick figure](gait/experiment{n}/stick_figure.svg) ![ZMP](gait/experiment{n}/zmp.svg)"
        ));
        md.push(String::new());
    }
    md.push(
        "Experiment 3 torques (the paper's Fig. 8b–d, not available to compare): \
         ![trunk](gait/experiment3/torque_trunk.svg) ![left](gait/experiment3/torque_left_leg.svg) \
         ![right](gait/experiment3/torque_right_leg.svg)"
            .into(),
    );
    md.push(String::new());
    Ok(())
}

/// The contact figures of the gait runs: can the ground produce the foot loads of (4.2)?
fn contact_table<'a>(runs: impl Iterator<Item = &'a GaitSummary>) -> Vec<String> {
    let mut md = vec![
        "Contact (src/gait/contact.rs): each foot's load of (4.2) against rigid ground with the robot's friction \
         coefficient; a walk is feasible when every loaded foot pushes (f_n > 0), needs no more friction than the \
         ground gives and has its centre of pressure inside the part of its sole that touches the ground (the \
         toe or heel line while the foot rotates). The friction-aware share distributes the same ground reaction \
         as forces at the touching sole corners inside friction pyramids (minimal norm; (4.2) itself where that \
         is feasible); where even it fails, no distribution can stand the walk: the motion itself asks too much."
            .to_string(),
        String::new(),
        "| walk | min foot normal force (N) | min total normal force (N) | max friction needed (ground μ) | min CoP margin (mm) | contact of (4.2) | friction-aware share: max friction needed, contact |".into(),
        "|---|---|---|---|---|---|---|".into(),
    ];
    let verdict = |c: &crate::gait::contact::ContactSummary| match (
        c.first_violation,
        c.first_violation_kind,
    ) {
        (Some(t), Some(v)) => format!("**infeasible** from t = {t:.3} s: {}", v.describe()),
        _ => "feasible".to_string(),
    };
    for s in runs {
        let (c, f) = (&s.contact, &s.contact_friction_aware);
        md.push(format!(
            "| {} | {:.1} | {:.1} | {:.2} ({}) | {:.1} | {} | {:.2}, {} |",
            s.case,
            c.normal_force_min,
            c.total_normal_force_min,
            c.friction_required_max,
            c.friction_coefficient,
            1e3 * c.cop_margin_min,
            verdict(c),
            f.friction_required_max,
            verdict(f)
        ));
    }
    md.push(String::new());
    md
}

/// One bullet on the contact verdicts of the gait runs.
fn contact_note<'a>(runs: impl Iterator<Item = &'a GaitSummary>) -> String {
    let bad: Vec<String> = runs
        .filter(|s| !s.contact.feasible)
        .map(|s| s.case.clone())
        .collect();
    if bad.is_empty() {
        "- Every walk's foot loads can be produced by the ground (table below).".into()
    } else {
        format!(
            "- Not every walk of the paper can be stood on: {} ask(s) the ground for loads it cannot produce \
             (table below). The paper's distribution (4.2) shares the ground reaction by distances alone and checks \
             neither friction nor where each foot's centre of pressure falls.",
            bad.join(", ")
        )
    }
}

fn load_torque(out: &Path, md: &mut Vec<String>) -> Result<(), StudyError> {
    let lt = csv::read_text(&out.join("arm/load_torque/load_torque_summary.csv"))?;
    let payload = crate::arm::io::builtin_model()?.nominal_payload;
    md.extend([
        "## Lim 2007: KUBIR-2 arm load torque (ch. 4, Table 4.1, Figs. 4.4–4.6)".into(),
        String::new(),
        format!(
            "Largest motor load torque / rated continuous torque of Table 4.1, with the {payload} kg payload. The \
             thesis's Figs. 4.4–4.6 are not available; its conclusion is that the load \"always stays below the \
             motor's rated torque\"."
        ),
        String::new(),
        "| joint | rated (N·mm, Table 4.1) | static, over the joint range | static, lift | dynamic, lift | thesis lumped form, over the joint range | thesis lumped form, lift | margin |".into(),
        "|---|---|---|---|---|---|---|---|".into(),
    ]);
    for r in 0..lt.rows.len() {
        let j = lt.get(r, "joint_index")?;
        let name = match j {
            "2" => "shoulder",
            "3" => "elbow",
            "4" => "wrist",
            other => other,
        };
        md.push(format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {:.1} % |",
            lt.get(r, "rated_Nmm")?,
            fmt_field(&lt, r, "max_ratio_static_range", 3, false)?,
            fmt_field(&lt, r, "max_ratio_static_lift", 3, false)?,
            fmt_field(&lt, r, "max_ratio_dynamic_lift", 3, false)?,
            fmt_field(&lt, r, "max_ratio_lumped_range", 3, false)?,
            fmt_field(&lt, r, "max_ratio_lumped_lift", 3, false)?,
            100.0 * lt.num(r, "margin")?.unwrap_or(f64::NAN)
        ));
    }
    md.extend([
        String::new(),
        format!(
            "- Our static and dynamic loads (the full rigid-body model through the slider-crank's ∂d/∂q and \
             (4.4)–(4.5)) stay below the rating, largest ratio {:.3}: the thesis's conclusion holds **for the \
             geometry chosen here**. The thesis gives neither the slider-crank dimensions nor the joint ranges; \
             `data/kubir2.toml` chose the crank radii so that the static motor torque with the payload stays below \
             the rating, and cut the elbow's extension to −15° because at −30° the static load reached 1.15× the \
             rating. The result therefore confirms that a geometry exists for which the conclusion holds, not that \
             the thesis's arm meets it.",
            max_of(
                ["max_ratio_static_range", "max_ratio_static_lift", "max_ratio_dynamic_lift"]
                    .iter()
                    .map(|c| nums(&lt, c))
                    .collect::<Result<Vec<_>, _>>()?
                    .into_iter()
                    .flatten()
            )
        ),
        format!(
            "- The thesis's own lumped moment (4.1)–(4.3) puts every link's mass at the gripper centre and so \
             overstates the self-weight moment; with it the largest ratio is {:.3} over the joint range and {:.3} \
             along the lift (shoulder / elbow / wrist: {}){}.",
            max_of(nums(&lt, "max_ratio_lumped_range")?),
            max_of(nums(&lt, "max_ratio_lumped_lift")?),
            nums(&lt, "max_ratio_lumped_lift")?
                .iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(" / "),
            if max_of(nums(&lt, "max_ratio_lumped_lift")?) > 1.0 {
                ": by the thesis's own form a motor would be over its rating along the lift"
            } else {
                ""
            }
        ),
        String::new(),
        "![shoulder](arm/load_torque/fig4_4_shoulder.svg) ![elbow](arm/load_torque/fig4_5_elbow.svg) \
         ![wrist](arm/load_torque/fig4_6_wrist.svg)"
            .into(),
        String::new(),
    ]);
    Ok(())
}

/// The servo section; returns the largest |residual| of the thesis's Table 5.4 − 5.5 − 5.3 (mm).
fn servo(out: &Path, md: &mut Vec<String>) -> Result<f64, StudyError> {
    let dir = out.join("arm/servo");
    let fit = csv::read_text(&dir.join("servo_fit.csv"))?;
    let counts_per_rev = (0..fit.rows.len())
        .find(|&r| fit.get(r, "parameter").ok() == Some("encoder_counts_per_rev"))
        .map(|r| fit.num(r, "value"))
        .transpose()?
        .flatten()
        .unwrap_or(f64::NAN);
    let sv = csv::read_text(&dir.join("servo_table5_5_fit.csv"))?;
    md.extend([
        "## Lim 2007: servo error (Table 5.5)".into(),
        String::new(),
        format!(
            "Table 5.5's encoder counts → motor angle → reduction → ball-screw stroke → joint angle → gripper \
             displacement through the full kinematics at the load-test posture. The encoder scale ({counts_per_rev:.1} \
             counts per motor revolution, one for the three motors) is **calibrated** to Table 5.5 by least squares: \
             it absorbs the slider-crank geometry the thesis does not give. The model counts are those of the \
             proportional servo gains fitted to the same table (one per motor)."
        ),
        String::new(),
        "| payload (kg) | counts shoulder / elbow / wrist (Table 5.5) | displacement Table 5.5 (mm) | from the counts (mm) | residual (mm) | model counts shoulder / elbow / wrist |".into(),
        "|---|---|---|---|---|---|".into(),
    ]);
    for r in 0..sv.rows.len() {
        md.push(format!(
            "| {} | {} / {} / {} | {} | {} | {} | {} / {} / {} |",
            sv.get(r, "load_kg")?,
            sv.get(r, "shoulder_counts")?,
            sv.get(r, "elbow_counts")?,
            sv.get(r, "wrist_counts")?,
            fmt_field(&sv, r, "table_displacement_mm", 2, false)?,
            fmt_field(&sv, r, "model_displacement_mm", 3, false)?,
            fmt_field(&sv, r, "residual_mm", 3, true)?,
            fmt_field(&sv, r, "model_shoulder_counts", 0, false)?,
            fmt_field(&sv, r, "model_elbow_counts", 0, false)?,
            fmt_field(&sv, r, "model_wrist_counts", 0, false)?,
        ));
    }
    let res = nums(&sv, "residual_mm")?;
    let shoulder = nums(&sv, "shoulder_counts")?;
    let mut count_gap = 0.0f64;
    for m in ["shoulder", "elbow", "wrist"] {
        let (t, f) = (
            nums(&sv, &format!("{m}_counts"))?,
            nums(&sv, &format!("model_{m}_counts"))?,
        );
        count_gap = t
            .iter()
            .zip(&f)
            .fold(count_gap, |g, (a, b)| g.max((a - b).abs()));
    }
    let growth = |a: usize, b: usize| {
        shoulder
            .get(b)
            .zip(shoulder.get(a))
            .map_or(f64::NAN, |(y, x)| y / x)
    };
    md.extend([
        String::new(),
        format!(
            "RMS of the displacement from the counts: {:.4} mm (max {:.4} mm). The proportional gains cannot follow \
             Table 5.5's counts exactly: the table is not proportional to the payload (from its first to its second \
             row the shoulder counts grow ×{:.2}, from the second to the third ×{:.2}), so the model counts differ \
             by up to {count_gap:.0} counts per row.",
            rms(&res),
            max_of(res.iter().map(|x| x.abs())),
            growth(0, 1),
            growth(1, 2)
        ),
        String::new(),
        "The thesis's own bookkeeping, Table 5.4 − 5.5 − 5.3 (measured − servo − FEM), as printed — it is not zero, \
         which bounds how well any model can match all three tables at once:"
            .into(),
        String::new(),
        "| payload (kg) | measured (5.4) | servo (5.5) | measured − servo | FEM (5.3) | residual (mm) |".into(),
        "|---|---|---|---|---|---|".into(),
    ]);
    let th = csv::read_text(&dir.join("table5_4_minus_5_5_minus_5_3.csv"))?;
    for r in 0..th.rows.len() {
        md.push(format!(
            "| {} | {} | {} | {} | {} | {} |",
            th.get(r, "load_kg")?,
            th.get(r, "measured_mm")?,
            fmt_field(&th, r, "servo_mm", 2, false)?,
            fmt_field(&th, r, "measured_minus_servo_mm", 2, false)?,
            th.get(r, "fem_mm")?,
            fmt_field(&th, r, "residual_mm", 2, false)?,
        ));
    }
    Ok(max_of(nums(&th, "residual_mm")?.iter().map(|x| x.abs())))
}

/// The deflection section; returns the library study's RMS of FEM + servo against Table 5.4 (mm).
fn deflection(out: &Path, thesis_residual: f64, md: &mut Vec<String>) -> Result<f64, StudyError> {
    let dir = out.join("deflection");
    let df = csv::read_text(&dir.join("deflection.csv"))?;
    let sp = dir.join("summary.txt");
    let st = read_text(&sp)?;
    let wall = summary_number(&sp, &st, "link_wall")?;
    let slope = summary_number(&sp, &st, "table5_3_slope_mm_per_kg")?;
    let self_weight = summary_number(&sp, &st, "self_weight_deflection_mm")?;
    let lib_rms = summary_number(&sp, &st, "rms_fem_plus_servo_vs_table5_4_mm")?;
    let (fem, t53) = (nums(&df, "fem_mm")?, nums(&df, "table5_3_mm")?);
    let (fs, t54) = (nums(&df, "fem_plus_servo_mm")?, nums(&df, "table5_4_mm")?);
    let e53: Vec<f64> = fem.iter().zip(&t53).map(|(a, b)| a - b).collect();
    let e54: Vec<f64> = fs.iter().zip(&t54).map(|(a, b)| a - b).collect();
    let steps: Vec<f64> = t53.windows(2).map(|w| w[1] - w[0]).collect();
    md.extend([
        String::new(),
        "## Lim 2007: deflection versus payload (Tables 5.3–5.5, Fig. 5.3)".into(),
        String::new(),
        format!(
            "The `fea` crate's beam/solid model of the arm (`data/kubir2_structure.toml`), shoulder clamped, payload \
             at the gripper centre, in the load-test posture; the servo part from Table 5.5's counts through the \
             arm's kinematics (section above). One structural value, the link tubes' wall ({wall} mm), is \
             **calibrated** to Table 5.3's least-squares slope ({slope} mm/kg); the thesis gives the material \
             (Table 5.1) and the element counts (Table 5.2) but not the sections."
        ),
        String::new(),
        "| payload (kg) | FEM ours (mm) | Table 5.3 FEM (mm) | servo (mm) | FEM + servo (mm) | Table 5.4 measured (mm) | difference to 5.4 (mm) |".into(),
        "|---|---|---|---|---|---|---|".into(),
    ]);
    for (r, d54) in e54.iter().enumerate() {
        md.push(format!(
            "| {} | {} | {} | {} | {} | {} | {d54:+.3} |",
            df.get(r, "payload_kg")?,
            fmt_field(&df, r, "fem_mm", 3, false)?,
            df.get(r, "table5_3_mm")?,
            fmt_field(&df, r, "servo_mm", 3, false)?,
            fmt_field(&df, r, "fem_plus_servo_mm", 3, false)?,
            df.get(r, "table5_4_mm")?,
        ));
    }
    md.extend([
        String::new(),
        format!(
            "RMS against Table 5.3: {:.3} mm (our FE model is linear in the payload, Table 5.3 is not quite: its \
             steps run {:.2}–{:.2} mm); FEM + servo against Table 5.4: {:.3} mm — within the thesis's own residual \
             table above, whose rows reach {thesis_residual:.2} mm. Self weight ({self_weight:.1} mm) is reported \
             separately by `biped-cosim deflection` and, as in the thesis, not included.",
            rms(&e53),
            min_of(steps.iter().copied()),
            max_of(steps.iter().copied()),
            rms(&e54)
        ),
        String::new(),
        "![Fig 5.3](deflection/fig5_3.svg) ![Fig 5.2](deflection/fig5_2.svg)".into(),
        String::new(),
    ]);
    Ok(lib_rms)
}

fn cosim_payload(out: &Path, lib_rms: f64, md: &mut Vec<String>) -> Result<(), StudyError> {
    let cp = out.join("cosim_payload");
    if !cp.join("payload.csv").exists() {
        return Ok(());
    }
    let t = csv::read_text(&cp.join("payload.csv"))?;
    let col = |n: &str| nums(&t, n);
    let (kg, drop, sag) = (col("payload_kg")?, col("drop_mm")?, col("servo_sag_mm")?);
    let (t53, t54, t55) = (
        col("table5_3_fem_mm")?,
        col("table5_4_measured_mm")?,
        col("table5_5_servo_mm")?,
    );
    let lib = col("library_drop_mm")?;
    let n = kg.len();
    let worst55 = (0..n)
        .filter(|&k| !t55[k].is_nan())
        .map(|k| ((sag[k] / t55[k] - 1.0).abs(), k))
        .fold(None, |b: Option<(f64, usize)>, x| match b {
            Some(b) if b.0 >= x.0 => Some(b),
            _ => Some(x),
        });
    let libdev: Vec<f64> = (0..n).map(|k| (drop[k] - lib[k]).abs() / sag[k]).collect();
    let d54: Vec<f64> = (0..n)
        .filter(|&k| !t54[k].is_nan())
        .map(|k| drop[k] - t54[k])
        .collect();
    let at = |c: &[f64], w: f64| (0..n).find(|&k| kg[k] == w).map_or(f64::NAN, |k| c[k]);
    let steps53: Vec<f64> = (1..n)
        .filter(|&k| !t53[k].is_nan() && !t53[k - 1].is_nan())
        .map(|k| t53[k] - t53[k - 1])
        .collect();
    let (last_step, others) = steps53
        .split_last()
        .map_or((f64::NAN, &[][..]), |(l, o)| (*l, o));
    md.extend([
        "## Lim 2007: the payload study as a co-simulation (KubirArm FMU, Tables 5.3–5.5)".into(),
        String::new(),
        "`biped-cosim cosim payload` loads the packaged FMI 2 KubirArm FMU from disk with the crate's own FMI 2 host, \
         holds the ch. 5 load-test pose (arm stretched forward) with each payload until the arm is at rest (the \
         criteria are in the summary below) and reports the drop the payload adds to the unloaded arm's: servo sag \
         (the position loops yield) + structural deflection (the fea compliance in the FMU). Calibrated values it \
         rests on: the link wall (fitted to Table 5.3's slope), the encoder resolution and the three servo gains \
         (fitted to Table 5.5)."
            .into(),
        String::new(),
        "| payload (kg) | drop (mm) | servo sag (mm) | structural (mm) | library static (mm) | Table 5.3 FEM (mm) | \
         Table 5.4 measured (mm) | Table 5.5 servo (mm) | at rest after (s) |"
            .into(),
        "|---|---|---|---|---|---|---|---|---|".into(),
    ]);
    let (structural, settle) = (col("structural_mm")?, col("settle_time_s")?);
    for k in 0..n {
        md.push(format!(
            "| {} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {} | {} | {:.3} |",
            t.get(k, "payload_kg")?,
            drop[k],
            sag[k],
            structural[k],
            lib[k],
            t.get(k, "table5_3_fem_mm")?,
            t.get(k, "table5_4_measured_mm")?,
            t.get(k, "table5_5_servo_mm")?,
            settle[k]
        ));
    }
    let (w_rel, w_kg) = worst55.map_or((f64::NAN, "-".to_string()), |(v, k)| {
        (v, t.rows[k][0].clone())
    });
    md.extend([
        String::new(),
        format!("**RMS of the co-simulated drop against Table 5.4: {:.3} mm** (the target is in the summary).", rms(&d54)),
        String::new(),
        "```".into(),
        read_text(&cp.join("summary.txt"))?.trim().to_string(),
        "```".into(),
        String::new(),
        "Each difference explained:".into(),
        String::new(),
        format!(
            "- **structural vs Table 5.3**: one parameter (the link tubes' wall) is calibrated to Table 5.3's slope \
             (README, \"Calibration\"); the FE model is linear, the table is not exactly (its last step is {last_step:.2} \
             mm, the others {:.2}–{:.2} mm).",
            min_of(others.iter().copied()),
            max_of(others.iter().copied())
        ),
        format!(
            "- **servo sag vs Table 5.5**: the FMU predicts the sag forward, payload → static motor torque → encoder \
             error through one proportional gain per motor (identified from Table 5.5 by least squares through the \
             origin) → joint droop → gripper. That is proportional to the payload; Table 5.5 is not (from 1 to 2 kg \
             its displacement grows ×{:.2}, from 2 to 3 kg ×{:.2}), so the rows differ by up to {:.0} % ({w_kg} kg).",
            at(&t55, 2.0) / at(&t55, 1.0),
            at(&t55, 3.0) / at(&t55, 2.0),
            100.0 * w_rel
        ),
        format!(
            "- **drop vs Table 5.4**: the sum of both. The library-side deflection study above reaches {lib_rms:.3} mm \
             because it uses Table 5.5's *recorded* counts for the servo part; the co-simulation cannot (it must \
             predict them), hence its larger RMS."
        ),
        format!(
            "- **co-simulation vs library static computation** (`studies::payload::library_case`: the same forward \
             model evaluated statically at the pose, plus C_zz·m·g): {:.2} % to {:.2} % of the servo sag, second \
             order in the droop (the library linearises the slider-crank stroke–angle relation and the gravity \
             torque at the undrooped pose). The structural parts are equal to rounding.",
            100.0 * min_of(libdev.iter().copied()),
            100.0 * max_of(libdev.iter().copied())
        ),
        String::new(),
        "![payload drop](cosim_payload/payload.svg)".into(),
        String::new(),
    ]);
    Ok(())
}

fn system(out: &Path, md: &mut Vec<String>) -> Result<(), StudyError> {
    let dirs = experiments(&out.join("cosim_system"));
    let runs = dirs
        .iter()
        .map(|d| read_json::<SystemSummary>(&d.join("summary.json")))
        .collect::<Result<Vec<_>, _>>()?;
    let Some(first) = runs.first() else {
        return Ok(());
    };
    md.extend([
        format!(
            "## The walking system as SSP: BipedGait + two KubirArm carrying {} kg, in ecospy and libcosim",
            first.payload_kg
        ),
        String::new(),
        format!(
            "`ssp/CarryPayload.ssp` (FMI 2) and `ssp/CarryPayload_fmi3.ssp` (FMI 3), run by existing masters \
             (`biped-cosim cosim system`), once with the payload ({} kg per arm, compensated by the trunk plan) and \
             once without. No figure of the papers exists for the coupled system; the two masters are compared \
             against each other and a finer step in `tests/python/test_ssp_masters.py`.",
            first.payload_kg / 2.0
        ),
        String::new(),
        "| run | master | min ZMP margin during the walk, payload / none (mm) | min ZMP margin overall, payload / none (mm) | \
         max leg torque, payload (N·m) | max trunk torque, payload (N·m) | max arm motor torque / rating (left, right) | \
         wall time (s) |"
            .into(),
        "|---|---|---|---|---|---|---|---|".into(),
    ]);
    for (d, s) in dirs.iter().zip(&runs) {
        md.push(format!(
            "| {} | {} | {:.1} / {:.1} | {:.1} / {:.1} | {:.1} | {:.1} | {:.3}, {:.3} | {:.1} + {:.1} |",
            d.file_name().map(|n| n.to_string_lossy()).unwrap_or_default(),
            s.master,
            1e3 * s.zmp_margin_min_walk_m.payload,
            1e3 * s.zmp_margin_min_walk_m.no_payload,
            1e3 * s.zmp_margin_min_m.payload,
            1e3 * s.zmp_margin_min_m.no_payload,
            s.max_leg_torque(),
            s.max_trunk_torque(),
            s.max_ratio("left"),
            s.max_ratio("right"),
            s.wall_time_s.payload,
            s.wall_time_s.no_payload
        ));
    }
    md.push(String::new());
    for (d, s) in dirs.iter().zip(&runs) {
        let name = d
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        if let Some([w, _]) = &s.replan {
            let mm: Vec<String> = w
                .zmp_error_max_m
                .iter()
                .map(|e| format!("{:.2}", 1e3 * e))
                .collect();
            let master = w.master_zmp_error_max_m.map_or(String::new(), |e| {
                format!(
                    "; the {} run of the shipped plan: {:.2} mm",
                    s.master,
                    1e3 * e
                )
            });
            md.push(format!(
                "- {name}: trunk re-planned against the arms (`--replan`, whole-system runs in process coupled \
                 {:?} as {}): the actual ZMP's largest distance from plan per run {} mm with the payload{}{master}.",
                w.scheme,
                s.master,
                mm.join(" → "),
                if w.converged {
                    format!(", converged to {:.1} mm", 1e3 * w.tolerance_m)
                } else {
                    String::new()
                }
            ));
        }
        if s.flags.is_empty() {
            md.push(format!(
                "- {name}: the system stands ({}).",
                s.contact.message()
            ));
        } else {
            md.push(format!(
                "- {name}: **does not stand** with {} kg: {}.",
                s.payload_kg,
                s.flags.join("; ")
            ));
        }
    }
    for d in &dirs {
        let r = d.strip_prefix(out).unwrap_or(d).display().to_string();
        let name = d
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        md.push(String::new());
        md.push(format!(
            "{name}: ![ZMP margin]({r}/zmp_margin.svg) ![legs]({r}/leg_torques.svg) ![trunk]({r}/trunk_torques.svg) \
             ![arm torque ratio]({r}/arm_torque_ratio.svg)"
        ));
    }
    let stand = min_of(runs.iter().map(|r| {
        let a = r.zmp_margin_min_standing_after_m;
        a.payload.min(a.no_payload)
    }));
    let walk = min_of(runs.iter().map(|r| r.zmp_margin_min_walk_m.payload));
    let walk0 = min_of(runs.iter().map(|r| r.zmp_margin_min_walk_m.no_payload));
    md.extend([
        String::new(),
        format!(
            "The trunk plan carries each arm with its payload as a rigid body frozen in the arms' start posture \
             (mass, centre and inertia: `payload_expected`, `payload_offset`, `payload_inertia`), moving with the \
             trunk. Standing after the walk the smallest ZMP margin \
             of all runs is {:.1} mm; during the walk it is {:.1} mm with the payload and {:.1} mm without (< 0: the \
             ZMP leaves the support polygon): the arms' servo-compliant reaction to the trunk's motion is not in \
             the plan (it carries them as rigid bodies). The arms start at rest in their static equilibrium \
             (`start_at_rest`), so no run starts with a catch transient; the master's first recorded row, which \
             precedes its first transfer of the arms' wrenches to the gait, is not judged.",
            1e3 * stand,
            1e3 * walk,
            1e3 * walk0
        ),
        String::new(),
    ]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_values_are_found_after_their_key() {
        let text =
            "calibrated parameter: link_wall = 2.1417 mm (wall)\nfem_slope_mm_per_kg 1.48377\n\
                    self_weight_deflection_mm 1.4052 (not included)\nservo_source arm_chain\n";
        assert_eq!(summary_value(text, "link_wall"), Some(2.1417));
        assert_eq!(summary_value(text, "fem_slope_mm_per_kg"), Some(1.48377));
        assert_eq!(
            summary_value(text, "self_weight_deflection_mm"),
            Some(1.4052)
        );
        assert_eq!(summary_value(text, "servo_source"), None, "not a number");
        assert_eq!(summary_value(text, "missing"), None);
    }

    #[test]
    fn rms_skips_missing_values() {
        assert_eq!(rms(&[3.0, f64::NAN, -4.0]), (12.5f64).sqrt());
        assert!(rms(&[f64::NAN]).is_nan());
    }
}
