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
