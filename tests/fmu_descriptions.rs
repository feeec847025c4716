//! The checked-in modelDescription/ files are the ones the Rust declarations generate. Regenerate with
//! `biped-cosim fmu --write-descriptions` (or run this test with UPDATE_DESCRIPTIONS=1).
use biped_cosim::cosim::{package, xml, FmiVersion, ModelKind};
use std::path::Path;

#[test]
fn checked_in_model_descriptions_match_the_declarations() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if std::env::var_os("UPDATE_DESCRIPTIONS").is_some() {
        package::write_descriptions(root).unwrap();
    }
    let mut drift = Vec::new();
    for kind in ModelKind::ALL {
        let info = kind.info();
        for v in FmiVersion::ALL {
            let path = root.join(package::description_path(kind, v));
            let generated = xml::model_description_at(&info, v, xml::RELEASE_DATE).unwrap();
            match std::fs::read_to_string(&path) {
                Ok(on_disk) if on_disk == generated => {}
                Ok(_) => drift.push(format!("{} differs from the declarations", path.display())),
                Err(e) => drift.push(format!("{}: {e}", path.display())),
            }
        }
    }
    assert!(
        drift.is_empty(),
        "{}\nregenerate with `target/release/biped-cosim fmu --write-descriptions` or UPDATE_DESCRIPTIONS=1",
        drift.join("\n")
    );
}

#[test]
fn descriptions_carry_license_copyright_author_and_a_date_outside_the_token() {
    assert_eq!(xml::iso8601_utc(0), "1970-01-01T00:00:00Z");
    assert_eq!(xml::iso8601_utc(1_000_000_000), "2001-09-09T01:46:40Z");
    assert_eq!(xml::iso8601_utc(951_825_599), "2000-02-29T11:59:59Z");
    for kind in ModelKind::ALL {
        let info = kind.info();
        for v in FmiVersion::ALL {
            let at = |date| xml::model_description_at(&info, v, date).unwrap();
            let (a, b) = (at(xml::RELEASE_DATE), at("2001-09-09T01:46:40Z"));
            for attr in [
                "license=\"MIT OR Apache-2.0\"".to_string(),
                format!("copyright=\"{}\"", xml::COPYRIGHT),
                "author=\"biped-cosim contributors\"".to_string(),
                format!("generationDateAndTime=\"{}\"", xml::RELEASE_DATE),
            ] {
                assert!(a.contains(&attr), "{kind:?} {v:?}: no {attr}");
            }
            assert_eq!(
                a.replace(xml::RELEASE_DATE, "2001-09-09T01:46:40Z"),
                b,
                "the date changes nothing else, the token in particular"
            );
        }
    }
}

#[test]
fn descriptions_and_documentation_cite_the_papers_by_authors_and_title() {
    let titles = [
        (ModelKind::BipedGait, "A study on the motion trajectory planning and dynamic simulation of biped walking robot"),
        (ModelKind::KubirArm, "Two Arms Design and Dynamic Analysis of Biped Walking Robot"),
    ];
    for (kind, title) in titles {
        let info = kind.info();
        for v in FmiVersion::ALL {
            let texts = [
                xml::model_description(&info, v).unwrap(),
                package::documentation(kind, &info, v),
            ];
            for text in texts {
                assert!(
                    text.contains(title),
                    "{kind:?} {v:?} does not cite {title:?}"
                );
                for internal in ["seed 0", "spec ", "§"] {
                    assert!(!text.contains(internal), "{kind:?} {v:?} says {internal:?}");
                }
            }
        }
    }
}

#[test]
fn tokens_differ_between_models_and_standards_and_follow_the_content() {
    let mut tokens = std::collections::HashSet::new();
    for kind in ModelKind::ALL {
        for v in FmiVersion::ALL {
            assert!(tokens.insert(xml::token(&kind.info(), v).unwrap()));
        }
    }
    let mut info = ModelKind::KubirArm.info();
    let before = xml::token(&info, FmiVersion::Fmi2).unwrap();
    info.variables[1].description.push('.');
    assert_ne!(
        xml::token(&info, FmiVersion::Fmi2).unwrap(),
        before,
        "any change of a declaration changes the GUID"
    );
}

#[test]
fn angles_display_in_degrees_deflections_in_millimetres_and_every_variable_is_described() {
    for kind in ModelKind::ALL {
        let info = kind.info();
        for v in &info.variables {
            assert!(!v.description.is_empty(), "{} has no description", v.name);
            if v.ty == biped_cosim::cosim::VarType::Real {
                assert!(v.unit.is_some(), "{} has no unit", v.name);
            }
            if v.unit == Some("rad") {
                assert_eq!(v.display_unit, Some("deg"), "{}", v.name);
            }
            if v.name.contains("deflection") || v.name.contains("stroke") {
                assert_eq!(v.display_unit, Some("mm"), "{}", v.name);
            }
        }
    }
}

#[test]
fn every_registered_model_describes_itself_with_its_own_token() {
    let mut tokens = std::collections::HashSet::new();
    for kind in ModelKind::registered() {
        let info = kind.info();
        assert_eq!(info.model_name, kind.identifier());
        for v in FmiVersion::ALL {
            let xml = xml::model_description(&info, v).unwrap();
            assert!(xml.contains(&format!("modelName=\"{}\"", kind.identifier())));
            assert!(tokens.insert(xml::token(&info, v).unwrap()));
        }
    }
    assert!(ModelKind::EXAMPLES
        .iter()
        .all(|k| !ModelKind::ALL.contains(k)));
}

#[test]
fn handles_name_and_address_the_declared_variables() {
    use biped_cosim::cosim::model::Values;
    use biped_cosim::cosim::{biped_gait, kubir_arm};
    let info = ModelKind::KubirArm.info();
    let values = Values::from_starts(&info);
    let v = kubir_arm::vars();
    for i in 0..5 {
        let var = info.var(v.q0.vr(i)).unwrap();
        assert_eq!(var.name, v.q0.name(i));
        assert_eq!(v.q0[i].get(&values), var.start.unwrap());
        assert_eq!(
            info.vr_of(v.torque_ratio.name(i)),
            Some(v.torque_ratio.vr(i))
        );
    }
    assert_eq!(v.torque_ratio.name(0), "torque_ratio[1]");
    let info = ModelKind::BipedGait.info();
    let mut values = Values::from_starts(&info);
    let g = biped_gait::vars();
    let exp1 = biped_cosim::gait::experiment(1).unwrap().params;
    assert_eq!(g.walking_params(|h| h.get(&values)), exp1);
    g.walk[0].set(&mut values, 0.25);
    assert_eq!(values.reals[info.var(g.walk.vr(0)).unwrap().index], 0.25);
    assert_eq!(g.walking_params(|h| h.get(&values)).s_x, 0.25);
    assert_eq!(g.n_steps.get(&values), 4);
    assert!(!g.continuous.get(&values));
}

/// The `<Float64 …>` element (with its children) of FMI 3 variable `name` in `xml`.
fn fmi3_element<'a>(xml: &'a str, name: &str) -> &'a str {
    let at = xml
        .find(&format!("<Float64 name=\"{name}\""))
        .unwrap_or_else(|| panic!("no Float64 {name}"));
    let rest = &xml[at..];
    let end = rest
        .find("</Float64>")
        .map(|e| e + "</Float64>".len())
        .filter(|e| rest[..*e].matches("<Float64").count() == 1)
        .unwrap_or_else(|| rest.find("/>").unwrap() + 2);
    &rest[..end]
}

#[test]
fn joint_ranges_come_from_the_arm_data_and_fmi3_declares_joint_vectors_as_arrays() {
    use biped_cosim::cosim::{biped_gait, kubir_arm};
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("data/kubir2.toml"))
            .unwrap();
    let data: toml::Value = toml::from_str(&text).unwrap();
    let info = ModelKind::KubirArm.info();
    let v = kubir_arm::vars();
    for (i, link) in data["link"].as_array().unwrap().iter().enumerate() {
        let r = link["q_range_deg"].as_array().unwrap();
        let (lo, hi) = (
            r[0].as_float().unwrap().to_radians(),
            r[1].as_float().unwrap().to_radians(),
        );
        for h in [&v.q0, &v.q_set] {
            let var = info.var(h.vr(i)).unwrap();
            assert_eq!((var.min, var.max), (Some(lo), Some(hi)), "{}", var.name);
        }
        assert!(info.var(v.q_set.vr(i)).unwrap().range_checked_at_step);
    }
    for (k, screw) in data["screw"].as_array().unwrap().iter().enumerate() {
        let r = screw["screw_range"].as_array().unwrap();
        let var = info.var(v.stroke.vr(k)).unwrap();
        assert_eq!(
            (var.min, var.max),
            (r[0].as_float(), r[1].as_float()),
            "{}",
            var.name
        );
    }
    // FMI 2: the flat names with each joint's range.
    let x2 = xml::model_description(&info, FmiVersion::Fmi2).unwrap();
    assert!(
        x2.contains("name=\"q_set[2]\""),
        "FMI 2 keeps the flat names"
    );
    assert!(!x2.contains("<Dimension"));
    let q2 = info.var(v.q_set.vr(1)).unwrap();
    assert!(x2.contains(&format!(
        "min=\"{}\" max=\"{}\"",
        q2.min.unwrap(),
        q2.max.unwrap()
    )));
    // FMI 3: one array per joint vector, addressed by its first element's value reference.
    let x3 = xml::model_description(&info, FmiVersion::Fmi3).unwrap();
    assert!(!x3.contains("name=\"q_set[2]\"") && !x3.contains("name=\"q[1]\""));
    for (name, first) in [
        ("q0", v.q0.vr(0)),
        ("q_set", v.q_set.vr(0)),
        ("q", v.q.vr(0)),
        ("qd", v.qd.vr(0)),
        ("joint_torque", v.joint_torque.vr(0)),
        ("torque_ratio", v.torque_ratio.vr(0)),
    ] {
        let e = fmi3_element(&x3, name);
        assert!(e.contains(&format!("valueReference=\"{first}\"")), "{e}");
        assert!(e.contains("<Dimension start=\"5\"/>"), "{e}");
        assert_eq!(info.fmi3_len(first), Some(5));
        assert_eq!(
            info.fmi3_len(first + 1),
            None,
            "an element is no FMI 3 variable"
        );
    }
    // the envelope of the joint ranges, and every element's start value
    let q_set = fmi3_element(&x3, "q_set");
    let lo = (0..5)
        .map(|i| info.var(v.q_set.vr(i)).unwrap().min.unwrap())
        .fold(f64::INFINITY, f64::min);
    let hi = (0..5)
        .map(|i| info.var(v.q_set.vr(i)).unwrap().max.unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        q_set.contains(&format!("min=\"{lo}\" max=\"{hi}\"")),
        "{q_set}"
    );
    let starts: Vec<String> = (0..5)
        .map(|i| info.var(v.q_set.vr(i)).unwrap().start.unwrap().to_string())
        .collect();
    assert!(
        q_set.contains(&format!("start=\"{}\"", starts.join(" "))),
        "{q_set}"
    );
    // the gait's joint vectors
    let info = ModelKind::BipedGait.info();
    let g = biped_gait::vars();
    let x3 = xml::model_description(&info, FmiVersion::Fmi3).unwrap();
    for (name, first) in [("q", g.q.vr(0)), ("qd", g.qd.vr(0)), ("tau", g.tau.vr(0))] {
        let e = fmi3_element(&x3, name);
        assert!(
            e.contains(&format!("valueReference=\"{first}\""))
                && e.contains("<Dimension start=\"14\"/>"),
            "{e}"
        );
    }
    let x2 = xml::model_description(&info, FmiVersion::Fmi2).unwrap();
    assert!(x2.contains("name=\"q_L1\"") && x2.contains("name=\"tau_T2\""));
    // every FMI 3 output is listed once in ModelStructure, arrays by their value reference
    let outputs = x3.matches("<Output ").count();
    let fmi3_outputs = info
        .variables
        .iter()
        .filter(|x| {
            x.causality == biped_cosim::cosim::vars::Causality::Output
                && info.fmi3_len(x.vr).is_some()
        })
        .count();
    assert_eq!(outputs, fmi3_outputs);
}
