//! `biped-cosim fea MODEL.toml` and `biped-cosim deflection`.
use super::CliResult;
use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct FeaArgs {
    /// Model file (TOML).
    pub model: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args, Debug)]
pub struct DeflectionArgs {
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Arm geometry file (TOML); default data/kubir2_structure.toml.
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Re-run the calibration of the link wall thickness against Table 5.3 and print the value.
    #[arg(long)]
    pub calibrate: bool,
}

/// Writes `files` into a fresh temporary directory beside `out`, then moves them into `out`
/// (created only now), so a failed run leaves no partial output.
fn publish(out: &Path, files: &[(&str, Vec<u8>)]) -> CliResult {
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    let tmp = parent.join(format!(
        ".{}.tmp-{}",
        out.file_name().and_then(|s| s.to_str()).unwrap_or("out"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp)?;
    for (name, data) in files {
        std::fs::write(tmp.join(name), data)?;
    }
    std::fs::create_dir_all(out)?;
    for (name, _) in files {
        std::fs::rename(tmp.join(name), out.join(name))?;
    }
    std::fs::remove_dir_all(&tmp)?;
    Ok(())
}

pub fn run_fea(a: FeaArgs) -> CliResult {
    let mf = fea::io::toml_model::read(&a.model)?;
    let s = fea::analysis::solve(&mf.model, &mf.options)?;
    let m = &mf.model;
    let mut files: Vec<(&str, Vec<u8>)> = vec![
        (
            "displacements.csv",
            fea::io::csv::displacements(m, &s).into_bytes(),
        ),
        ("reactions.csv", fea::io::csv::reactions(&s).into_bytes()),
        ("groups.csv", fea::io::csv::groups(m, &s).into_bytes()),
    ];
    if mf.output.vtu {
        files.push(("model.vtu", fea::io::vtu::vtu(m, Some(&s)).into_bytes()));
    }
    if mf.output.calculix {
        files.push(("model.inp", fea::io::inp::inp(m)?.into_bytes()));
    }
    let umax =
        s.u.iter()
            .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
            .fold(0.0, f64::max);
    let vm = s.von_mises.iter().flatten().fold(0.0f64, |a, b| a.max(*b));
    let summary = format!(
        "nodes {}\nelements {}\nequations {}\nnonzeros {}\nsolver {:?}\nassembly_s {:.3}\nsolve_s {:.3}\nmax_displacement_m {:.9e}\nmax_von_mises_pa {:.6e}\n",
        m.nodes.len(),
        m.elements.len(),
        s.n_eq,
        s.nnz,
        s.solver,
        s.t_assembly,
        s.t_solve,
        umax,
        vm
    );
    files.push(("summary.txt", summary.clone().into_bytes()));
    publish(&a.out, &files)?;
    print!("{summary}");
    Ok(())
}

pub fn run_deflection(a: DeflectionArgs) -> CliResult {
    let path = a.geometry.clone().unwrap_or_else(|| {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/data/kubir2_structure.toml"
        ))
    });
    let mut geo = fea::kubir2::Geometry::read(&path)?;
    if a.calibrate {
        let t = fea::kubir2::calibrate_link_wall(&geo)?;
        println!(
            "calibrated link_wall = {:.6} mm (was {:.6} mm in {})",
            t * 1e3,
            geo.link_wall * 1e3,
            path.display()
        );
        geo.link_wall = t;
    }
    let servo = servo_mm()?;
    let study = fea::kubir2::study(&geo, &servo)?;
    let files: Vec<(&str, Vec<u8>)> = vec![
        ("deflection.csv", study.csv().into_bytes()),
        ("fig5_3.svg", study.svg().into_bytes()),
        (
            "kubir2_10kg.vtu",
            fea::io::vtu::vtu(&study.model, Some(&study.solution_10kg)).into_bytes(),
        ),
        ("summary.txt", study.summary().into_bytes()),
    ];
    publish(&a.out, &files)?;
    print!("{}", study.summary());
    Ok(())
}

/// Servo-induced gripper displacement per payload 1..10 kg, mm, from the arm model's servo-error chain
/// (`biped_cosim::arm::servo`): Table 5.5's recorded encoder counts of the shoulder, elbow and wrist motors →
/// ball-screw strokes → joint errors → gripper displacement through the arm's forward kinematics, with the
/// encoder resolution identified by the arm model from Table 5.5 (`fit_encoder_resolution`). Labelled in
/// deflection.csv (`servo_source`).
fn servo_mm() -> Result<fea::kubir2::Servo, super::CliError> {
    use biped_cosim::arm::{io as aio, servo};
    let m = aio::builtin_model()?;
    let rows = aio::servo_rows_from_table(&aio::parse_csv(TABLE5_5, "Table 5.5")?, "Table 5.5")?;
    if rows.len() != 10 {
        return Err(format!("Table 5.5 has {} rows, expected 10 (1..10 kg)", rows.len()).into());
    }
    let q0 = m.test_posture;
    let fit = servo::fit_encoder_resolution(&m, &q0, &rows)?;
    Ok(fea::kubir2::Servo {
        source: format!("arm_servo_chain_table5_5_counts_N{:.1}", fit.counts_per_rev),
        mm: fit.predicted.iter().map(|d| d * 1e3).collect(),
    })
}

/// Seed 001 Table 5.5 (the arm's fixture copy of spec/arm_table5_5_servo_correction.csv).
const TABLE5_5: &str = include_str!("../../tests/fixtures/arm_table5_5_servo_correction.csv");
