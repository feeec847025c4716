//! The KUBIR-2 deflection study (seed 001 ch. 5) against Tables 5.3–5.5, and the gripper compliance.
use fea::kubir2::{self, Geometry, Servo, TABLE5_3_MM, TABLE5_4_MM, TABLE5_5_GRIPPER_MM};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn geometry() -> Geometry {
    Geometry::read(&root().join("data/kubir2_structure.toml")).unwrap()
}

fn fixture() -> Servo {
    Servo {
        source: "table5_5_fixture".into(),
        mm: TABLE5_5_GRIPPER_MM.to_vec(),
    }
}

/// The constants in fea::kubir2 are the spec's CSV tables (checked when ../shared is present, as in CI).
#[test]
fn table_constants_equal_the_spec_csv() {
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
        TABLE5_3_MM.to_vec()
    );
    assert_eq!(
        col("arm_table5_4_measured_deflection.csv", 1),
        TABLE5_4_MM.to_vec()
    );
    assert_eq!(
        col("arm_table5_5_servo_correction.csv", 4),
        TABLE5_5_GRIPPER_MM.to_vec()
    );
}

#[test]
fn slope_within_two_percent_of_table5_3_on_every_row() {
    let s = kubir2::study(&geometry(), &fixture()).unwrap();
    println!("{}", s.summary());
    for (i, (f, t)) in s.fem_mm.iter().zip(TABLE5_3_MM).enumerate() {
        assert!(
            (f / t - 1.0).abs() < 0.02,
            "{} kg: fem {f:.3} mm vs Table 5.3 {t} mm",
            i + 1
        );
    }
    assert!((s.slope() / kubir2::table5_3_slope() - 1.0).abs() < 1e-4);
    // The thesis's own closure (Table 5.4 − 5.5 vs 5.3) has RMS 0.234 mm and max 0.63 mm (spec §10.3); the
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
    let t = kubir2::calibrate_link_wall(&g).unwrap();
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
    let c = kubir2::gripper_compliance(&g).unwrap();
    let asym = (c - c.transpose()).amax() / c.amax();
    assert!(asym < 1e-8, "Maxwell–Betti reciprocity violated: {asym:e}");
    assert!(c.symmetric_eigenvalues().min() > 0.0);
    let s = kubir2::study(&g, &fixture()).unwrap();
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
