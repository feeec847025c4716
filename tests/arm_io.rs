//! The arm's file edges: states CSV validation (names, counts, NaN, unreachable angles), TOML validation, URDF.

mod arm_common;
use arm_common::model;
use biped_cosim::arm::io::{params_from_toml, parse_csv, states_from_table, urdf, BUILTIN_TOML};
use biped_cosim::arm::{ArmError, ArmModel};

fn header() -> String {
    biped_cosim::arm::io::state_columns().join(",")
}

fn row(q2_deg: f64) -> String {
    let mut v = [0.0; 15];
    v[1] = q2_deg.to_radians();
    v[3] = 90f64.to_radians();
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn a_good_states_file_is_read_in_any_column_order() {
    let text = format!("{}\n{}\n{}\n", header(), row(10.0), row(-20.0));
    let st = states_from_table(&parse_csv(&text, "s.csv").unwrap(), "s.csv").unwrap();
    assert_eq!(st.len(), 2);
    assert!((st[1].0[1] - (-20f64).to_radians()).abs() < 1e-15);
    // reversed columns
    let h: Vec<String> = biped_cosim::arm::io::state_columns()
        .into_iter()
        .rev()
        .collect();
    let r: Vec<String> = row(10.0).split(',').rev().map(String::from).collect();
    let st2 = states_from_table(
        &parse_csv(&format!("{}\n{}\n", h.join(","), r.join(",")), "r.csv").unwrap(),
        "r.csv",
    )
    .unwrap();
    assert_eq!(st2[0], st[0]);
}

#[test]
fn wrong_column_names_and_counts_are_errors() {
    let bad_name = header().replace("qd3", "qdot3");
    let e = states_from_table(
        &parse_csv(&format!("{bad_name}\n{}\n", row(0.0)), "a.csv").unwrap(),
        "a.csv",
    )
    .unwrap_err();
    assert!(
        matches!(e, ArmError::BadHeader { .. }) && e.to_string().contains("missing column `qd3`"),
        "{e}"
    );
    assert!(e.to_string().contains("qdot3"), "{e}");
    let fewer = header().replace(",qdd5", "");
    let short_row = row(0.0).rsplit_once(',').unwrap().0.to_string();
    let e = states_from_table(
        &parse_csv(&format!("{fewer}\n{short_row}\n"), "b.csv").unwrap(),
        "b.csv",
    )
    .unwrap_err();
    assert!(e.to_string().contains("14 columns, expected 15"), "{e}");
    let dup = header().replace("q5,", "q4,");
    let e = states_from_table(
        &parse_csv(&format!("{dup}\n{}\n", row(0.0)), "c.csv").unwrap(),
        "c.csv",
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("missing column `q5`") || e.to_string().contains("appears 2 times"),
        "{e}"
    );
    // a row with the wrong number of fields
    let e = parse_csv(&format!("{}\n{},0\n", header(), row(0.0)), "d.csv").unwrap_err();
    assert!(
        matches!(e, ArmError::BadRow { line: 2, .. })
            && e.to_string().contains("16 fields, header has 15"),
        "{e}"
    );
    // not a number
    let e = parse_csv(
        &format!("{}\n{}\n", header(), row(0.0).replacen("0", "zero", 1)),
        "e.csv",
    )
    .unwrap_err();
    assert!(e.to_string().contains("`zero` is not a number"), "{e}");
}

#[test]
fn nan_and_unreachable_angles_are_errors() {
    let m = model();
    let text = format!("{}\n{}\n", header(), row(0.0).replacen("0", "NaN", 1));
    let e = states_from_table(&parse_csv(&text, "n.csv").unwrap(), "n.csv").unwrap_err();
    assert!(
        matches!(e, ArmError::NonFinite { .. }) && e.to_string().contains("q1"),
        "{e}"
    );
    let st = states_from_table(
        &parse_csv(&format!("{}\n{}\n", header(), row(75.0)), "u.csv").unwrap(),
        "u.csv",
    )
    .unwrap();
    let e = m.evaluate_states(0.0, &st).unwrap_err();
    assert!(
        matches!(e, ArmError::JointOutOfRange { joint: 2, .. }),
        "{e}"
    );
    assert!(
        e.to_string()
            .contains("75.000 deg outside range [-60.000, 60.000] deg"),
        "{e}"
    );
}

#[test]
fn bad_arm_data_is_rejected_with_the_numbers() {
    let p = params_from_toml(BUILTIN_TOML, "kubir2.toml").unwrap();
    let mut bad = p.clone();
    bad.link[2].mass = -1.0;
    assert!(matches!(
        ArmModel::from_params(&bad),
        Err(ArmError::InvalidParameter { .. })
    ));
    let mut narrow = p.clone();
    narrow.screw[0].screw_range = [0.16, 0.24];
    let e = ArmModel::from_params(&narrow).unwrap_err();
    assert!(
        matches!(
            e,
            ArmError::StrokeOutsideScrew {
                joint: "shoulder",
                ..
            }
        ),
        "{e}"
    );
    let mut nan = p.clone();
    nan.link[1].a = f64::NAN;
    assert!(matches!(
        ArmModel::from_params(&nan),
        Err(ArmError::NonFinite { .. })
    ));
    let e = params_from_toml("gravity = 9.8\n", "x.toml").unwrap_err();
    assert!(matches!(e, ArmError::Toml { .. }), "{e}");
}

#[test]
fn urdf_has_five_revolute_joints_in_order() {
    let m = model();
    let u = urdf(&m, 0.0);
    let joints: Vec<&str> = u
        .match_indices("<joint name=\"")
        .map(|(i, _)| &u[i + 13..i + 15])
        .collect();
    assert_eq!(joints, ["q1", "q2", "q3", "q4", "q5", "gr"]);
    assert_eq!(u.matches("type=\"revolute\"").count(), 5);
    let total: f64 = u
        .match_indices("<mass value=\"")
        .map(|(i, _)| {
            let rest = &u[i + 13..];
            rest[..rest.find('"').unwrap()].parse::<f64>().unwrap()
        })
        .sum();
    assert!((total - 9.0).abs() < 1e-12);
}
