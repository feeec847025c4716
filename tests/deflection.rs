//! The KUBIR-2 deflection study of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S.
//! thesis, Korea Maritime University, 2007, ch. 5, against Tables 5.3–5.5 (read from `data/`), the gripper
//! compliance, the structural model through the `fea` crate's multigrid CG, and the solid model of Table 5.2 on a
//! coarse Gmsh mesh.
use biped_cosim::arm::io::{read_csv, Table};
use biped_cosim::arm::structure::{self, Geometry};
use biped_cosim::studies::deflection::{self, Servo};
use fea::analysis::{solve, Options};
use fea::solver::SolverKind;
use nalgebra::Vector3;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A table of the thesis from `data/`, read through the crate's CSV reader.
fn data(name: &str) -> Table {
    read_csv(&root().join("data").join(name)).unwrap()
}

fn column(name: &str, col: &str) -> Vec<f64> {
    data(name).column(col, name).unwrap()
}

fn geometry() -> Geometry {
    Geometry::read(&root().join("data/kubir2_structure.toml")).unwrap()
}

fn fixture() -> Servo {
    Servo {
        source: "table5_5_fixture".into(),
        mm: column(
            "lim2007_table5_5_servo_correction.csv",
            "gripper_displacement_mm",
        ),
    }
}

/// The tables in data/ equal their origin, ../shared/spec/arm_table5_*.csv (checked when ../shared is present, as in CI).
#[test]
fn data_tables_equal_the_spec_csv() {
    let spec = root().join("../shared/spec");
    if !spec.exists() {
        eprintln!("skipped: {} not present", spec.display());
        return;
    }
    let col = |f: &str, c: usize| -> Vec<f64> {
        std::fs::read_to_string(spec.join(f))
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(c).unwrap().trim().parse().unwrap())
            .collect()
    };
    assert_eq!(
        col("arm_table5_3_fem_deflection.csv", 1),
        column("lim2007_table5_3_fem_deflection.csv", "displacement_mm")
    );
    assert_eq!(
        col("arm_table5_4_measured_deflection.csv", 1),
        column(
            "lim2007_table5_4_measured_deflection.csv",
            "displacement_mm"
        )
    );
    assert_eq!(
        col("arm_table5_5_servo_correction.csv", 4),
        column(
            "lim2007_table5_5_servo_correction.csv",
            "gripper_displacement_mm"
        )
    );
}

#[test]
fn slope_within_two_percent_of_table5_3_on_every_row() {
    let s = deflection::study(&geometry(), &fixture()).unwrap();
    println!("{}", s.summary());
    let table5_3 = column("lim2007_table5_3_fem_deflection.csv", "displacement_mm");
    for (i, (f, t)) in s.fem_mm.iter().zip(table5_3).enumerate() {
        assert!(
            (f / t - 1.0).abs() < 0.02,
            "{} kg: fem {f:.3} mm vs Table 5.3 {t} mm",
            i + 1
        );
    }
    assert!((s.slope() / deflection::table5_3_slope().unwrap() - 1.0).abs() < 1e-4);
    // The thesis's own closure (Table 5.4 − 5.5 vs 5.3) has RMS 0.234 mm and max 0.63 mm; the
    // FEM + servo fixture against the measurement must be within that spread.
    let rms = s.rms_vs_table5_4();
    println!("RMS (fem + servo) - Table 5.4 = {rms:.4} mm");
    assert!(rms < 0.63, "rms {rms}");
    // The self weight is reported separately and is of the order of the 1 kg case.
    assert!(s.self_weight_mm > 0.1 && s.self_weight_mm < 10.0);
}

#[test]
fn calibration_is_reproducible() {
    let g = geometry();
    let t = deflection::calibrate_link_wall(&g).unwrap();
    println!(
        "re-identified link_wall = {:.6} mm, stored {:.6} mm",
        t * 1e3,
        g.link_wall * 1e3
    );
    assert!(
        (t / g.link_wall - 1.0).abs() < 1e-4,
        "stored {} vs identified {t}",
        g.link_wall
    );
}

#[test]
fn gripper_compliance_is_symmetric_positive_definite_and_matches_the_study() {
    let g = geometry();
    let c = structure::gripper_compliance(&g).unwrap();
    let asym = (c - c.transpose()).amax() / c.amax();
    assert!(asym < 1e-8, "Maxwell–Betti reciprocity violated: {asym:e}");
    assert!(c.symmetric_eigenvalues().min() > 0.0);
    let s = deflection::study(&g, &fixture()).unwrap();
    // 10 kg downward = 10 g N along -z.
    assert!((c[(2, 2)] * 10.0 * g.g * 1e3 / s.fem_mm[9] - 1.0).abs() < 1e-9);
}

#[test]
fn geometry_that_does_not_add_up_is_rejected() {
    let mut g = geometry();
    g.total_length = 0.8;
    let e = g.build().err().expect("must fail").to_string();
    assert!(e.contains("0.7600") && e.contains("0.8000"), "{e}");
}

/// Moved from the `fea` crate's `bad_input.rs` with the KUBIR-2 structure (its solver checks stay there): the
/// two-level CG agrees with the direct solve on the arm's beams, rotations and rigid couplings.
#[test]
fn cg_matches_direct_on_the_arm() {
    // Beams, rotations and rigid couplings (the KUBIR-2 arm) through the two-level CG.
    let g = geometry();
    let mut arm = g.build().unwrap();
    arm.model.loads.push(fea::model::PointLoad {
        node: arm.gripper,
        force: Vector3::new(0.0, 0.0, -98.0),
        moment: Vector3::zeros(),
    });
    let d = solve(
        &arm.model,
        &Options {
            solver: SolverKind::Direct,
            ..Options::default()
        },
    )
    .unwrap();
    let c = solve(
        &arm.model,
        &Options {
            solver: SolverKind::Cg,
            cg_tol: 1e-12,
            ..Options::default()
        },
    )
    .unwrap();
    let (a, b) = (d.u[arm.gripper][2], c.u[arm.gripper][2]);
    assert!(
        (a / b - 1.0).abs() < 1e-7,
        "arm: direct {a} vs multigrid cg {b}"
    );
}

/// The solid model of Table 5.2 on a coarse Gmsh mesh of the housings (3,000 tet10; the full 104,642-element
/// mesh is for `biped-cosim deflection --solid` and the benchmark): its gripper deflection agrees with the
/// beam/hex model within 2 %, the beams number 360, and a housing face off its place is refused.
#[test]
fn solid_model_of_table5_2_agrees_with_the_beam_hex_model() {
    let dir = std::env::temp_dir().join(format!("biped_cosim_solid_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let msh = dir.join("coarse.msh");
    let python = biped_cosim::studies::system::find_python(None).unwrap();
    let st = std::process::Command::new(python)
        .arg(root().join("scripts/mesh_kubir2.py"))
        .arg("--geometry")
        .arg(root().join("data/kubir2_structure.toml"))
        .args(["--elements", "3000", "--out"])
        .arg(&msh)
        .status()
        .unwrap();
    assert!(st.success(), "mesh_kubir2.py failed: {st}");
    let mesh = fea::io::msh::read(&msh).unwrap();
    let geo = geometry();
    let c = deflection::solid_comparison(&geo, &mesh, 360, &Options::default()).unwrap();
    assert_eq!(c.beam_elements, 360);
    assert!(
        (c.solid_elements as f64 / 3000.0 - 1.0).abs() < 0.1,
        "{} solids",
        c.solid_elements
    );
    assert!(c.rel_diff_vs_beam_hex().abs() < 0.02, "{}", c.summary());
    // The beam/hex side is the study's own model.
    let s = deflection::study(&geo, &fixture()).unwrap();
    assert!((c.beam_hex_mm[9] / s.fem_mm[9] - 1.0).abs() < 1e-9);
    // A mesh whose elbow sits 1 mm off the geometry is refused, naming the face.
    let mut off = mesh.clone();
    for &n in &mesh.groups["elbow_root"] {
        off.nodes[n].x += 1e-3;
    }
    let e = geo.build_solid(&off, 360).err().unwrap().to_string();
    assert!(e.contains("elbow_root"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn fig5_2_draws_the_outer_faces_coloured_up_to_the_largest_displacement() {
    let s = deflection::study(&geometry(), &fixture()).unwrap();
    let u = &s.solution_10kg.u;
    let fig = deflection::deformed_figure("t", &s.model, u);
    // the colour bar ends at the largest translation (mm), which is at least the gripper's deflection
    let umax = u
        .iter()
        .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    let (bar, _) = fig.colorbar.as_ref().unwrap();
    assert!(
        (bar.range.1 - 1e3 * umax).abs() <= 1e-9 * bar.range.1,
        "{bar:?} vs {umax} m"
    );
    assert!(bar.range.1 >= s.fem_mm[9] - 1e-9);
    // both views draw the same faces: every outer face of the hex housings (6 per isolated hex, fewer where
    // hexes share a face), each once
    let filled = |k: usize| {
        fig.panels[k]
            .0
            .series
            .iter()
            .filter(|x| x.fill.is_some())
            .count()
    };
    let hexes = s
        .model
        .elements
        .iter()
        .filter(|e| matches!(e, fea::model::Element::Solid { .. }))
        .count();
    assert_eq!(filled(0), filled(1));
    assert!(
        filled(0) > 0 && filled(0) <= 6 * hexes,
        "{} faces of {hexes} hexes",
        filled(0)
    );
    let names: Vec<String> = s.files().unwrap().into_iter().map(|(n, _)| n).collect();
    assert!(names.iter().any(|n| n == "fig5_2.png") && names.iter().any(|n| n == "fig5_2.svg"));
}
