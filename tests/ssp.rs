//! The walking system as SSP 1.0 (`biped_cosim::cosim::ssp`, `biped-cosim ssp`): the structure of
//! SystemStructure.ssd and of the .ssv files read back with an independent XML reader (quick-xml events, not the
//! serde types that wrote them) and checked against the FMUs' declarations and Kim & Kim Table 4; the .ssp zip
//! written by the CLI; bad scenarios. Validation against the SSP 1.0 XSDs and the runs in the masters are in
//! tests/python/test_ssp_masters.py.
use biped_cosim::cosim::ssp::{self, Scenario};
use biped_cosim::cosim::vars::Causality;
use biped_cosim::cosim::{FmiVersion, ModelKind};
use biped_cosim::gait::params::experiment;
use quick_xml::events::Event;
use std::collections::{BTreeMap, BTreeSet};
use std::io::Read;
use std::path::PathBuf;

/// A parsed XML element: qualified name, attributes, children.
#[derive(Debug)]
struct El {
    name: String,
    attrs: BTreeMap<String, String>,
    children: Vec<El>,
}

impl El {
    fn attr(&self, k: &str) -> &str {
        self.attrs
            .get(k)
            .map(String::as_str)
            .unwrap_or_else(|| panic!("<{}> has no attribute {k}", self.name))
    }
    fn child(&self, name: &str) -> &El {
        self.children
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("<{}> has no child <{name}>", self.name))
    }
    fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a El> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

fn parse(xml: &str) -> El {
    let mut r = quick_xml::Reader::from_str(xml);
    let mut stack: Vec<El> = vec![El {
        name: "#doc".into(),
        attrs: BTreeMap::new(),
        children: vec![],
    }];
    let el = |e: &quick_xml::events::BytesStart| El {
        name: String::from_utf8(e.name().as_ref().to_vec()).unwrap(),
        attrs: e
            .attributes()
            .map(|a| {
                let a = a.unwrap();
                (
                    String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                    a.unescape_value().unwrap().into_owned(),
                )
            })
            .collect(),
        children: vec![],
    };
    loop {
        match r.read_event().unwrap() {
            Event::Start(e) => stack.push(el(&e)),
            Event::Empty(e) => {
                let x = el(&e);
                stack.last_mut().unwrap().children.push(x);
            }
            Event::End(_) => {
                let x = stack.pop().unwrap();
                stack.last_mut().unwrap().children.push(x);
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(stack.len(), 1, "unbalanced XML");
    stack.pop().unwrap().children.pop().expect("a root element")
}

fn kind_of(component: &str) -> ModelKind {
    if component == ssp::GAIT {
        ModelKind::BipedGait
    } else {
        ModelKind::KubirArm
    }
}

#[test]
fn ssd_connectors_connections_units_match_the_fmu_declarations() {
    let spec = Scenario::default().check().unwrap();
    for version in FmiVersion::ALL {
        let root = parse(&spec.ssd(version).unwrap());
        assert_eq!(root.name, "ssd:SystemStructureDescription");
        assert_eq!(root.attr("version"), "1.0");
        assert_eq!(
            root.attr("xmlns:ssd"),
            "http://ssp-standard.org/SSP1/SystemStructureDescription"
        );
        let system = root.child("ssd:System");
        let comps: Vec<&El> = system.child("ssd:Elements").all("ssd:Component").collect();
        let names: Vec<&str> = comps.iter().map(|c| c.attr("name")).collect();
        assert_eq!(names, ["gait", "left", "right"]);

        // connectors = every input, output and parameter of the FMU, with kind, type and unit; FMI 3: not the
        // elements of its arrays (SSP 1.0 connectors are scalars; no connection uses them)
        let mut connectors: BTreeMap<(String, String), (String, String, Option<String>)> =
            BTreeMap::new();
        for c in &comps {
            let kind = kind_of(c.attr("name"));
            assert_eq!(
                c.attr("source"),
                format!("resources/{}.fmu", kind.identifier())
            );
            assert_eq!(
                c.child("ssd:ParameterBindings")
                    .child("ssd:ParameterBinding")
                    .attr("source"),
                format!("resources/{}.ssv", c.attr("name"))
            );
            let info = kind.info();
            let expected: BTreeSet<(String, &str)> = info
                .variables
                .iter()
                .filter(|v| {
                    matches!(
                        v.causality,
                        Causality::Input | Causality::Output | Causality::Parameter
                    ) && !(version == FmiVersion::Fmi3 && v.array.is_some())
                })
                .map(|v| (v.name.clone(), v.causality.as_str()))
                .collect();
            let mut got = BTreeSet::new();
            for k in c.child("ssd:Connectors").all("ssd:Connector") {
                let ty = &k.children[0];
                let v = info
                    .variables
                    .iter()
                    .find(|v| v.name == k.attr("name"))
                    .unwrap_or_else(|| panic!("connector {} is no FMU variable", k.attr("name")));
                assert_eq!(ty.name, format!("ssc:{}", v.ty.name()), "{}", v.name);
                assert_eq!(
                    ty.attrs.get("unit").map(String::as_str),
                    if ty.name == "ssc:Real" { v.unit } else { None }
                );
                got.insert((k.attr("name").to_string(), v.causality.as_str()));
                assert_eq!(k.attr("kind"), v.causality.as_str());
                connectors.insert(
                    (c.attr("name").into(), k.attr("name").into()),
                    (
                        k.attr("kind").into(),
                        ty.name.clone(),
                        ty.attrs.get("unit").cloned(),
                    ),
                );
            }
            assert_eq!(got, expected, "connectors of {}", c.attr("name"));
        }

        // connections: output -> input, same type and unit, every coupling input fed exactly once
        let conns: Vec<&El> = system
            .child("ssd:Connections")
            .all("ssd:Connection")
            .collect();
        assert_eq!(conns.len(), 2 * (9 + 6));
        let mut fed: BTreeMap<(String, String), usize> = BTreeMap::new();
        for c in &conns {
            let s = &connectors[&(
                c.attr("startElement").into(),
                c.attr("startConnector").into(),
            )];
            let e = &connectors[&(c.attr("endElement").into(), c.attr("endConnector").into())];
            assert_eq!(s.0, "output");
            assert_eq!(e.0, "input");
            assert_eq!((&s.1, &s.2), (&e.1, &e.2), "type/unit of {c:?}");
            *fed.entry((c.attr("endElement").into(), c.attr("endConnector").into()))
                .or_default() += 1;
        }
        for (side, arm) in [("L", "left"), ("R", "right")] {
            for w in ["acc", "omega", "alpha"] {
                for a in ["x", "y", "z"] {
                    assert_eq!(fed[&(arm.into(), format!("base.{w}.{a}"))], 1);
                }
            }
            for w in ["force", "moment"] {
                for a in ["x", "y", "z"] {
                    assert_eq!(fed[&("gait".into(), format!("wrench_{side}.{w}.{a}"))], 1);
                }
            }
        }
        assert!(fed.values().all(|&n| n == 1));
        // the left arm hangs on the left shoulder
        assert!(conns
            .iter()
            .any(|c| c.attr("startConnector") == "shoulder_L.acc.x"
                && c.attr("endElement") == "left"));

        // units: every unit referenced is defined, once
        let defined: Vec<&str> = root
            .child("ssd:Units")
            .all("ssc:Unit")
            .map(|u| u.attr("name"))
            .collect();
        let set: BTreeSet<&str> = defined.iter().copied().collect();
        assert_eq!(set.len(), defined.len(), "duplicate unit definitions");
        for (_, _, u) in connectors.values() {
            if let Some(u) = u {
                assert!(set.contains(u.as_str()), "unit {u} not defined");
            }
        }
        let m_s2 = root
            .child("ssd:Units")
            .all("ssc:Unit")
            .find(|u| u.attr("name") == "m/s2")
            .unwrap();
        assert_eq!(m_s2.child("ssc:BaseUnit").attr("m"), "1");
        assert_eq!(m_s2.child("ssc:BaseUnit").attr("s"), "-2");

        // DefaultExperiment: the walk's duration and the step for libcosim
        let de = root.child("ssd:DefaultExperiment");
        let p = experiment(1).unwrap().params;
        let gait_info = ModelKind::BipedGait.info();
        let t_stand = gait_info
            .variables
            .iter()
            .find(|v| v.name == "T_stand")
            .and_then(|v| v.start)
            .unwrap_or(0.0);
        let stop: f64 = de.attr("stopTime").parse().unwrap();
        approx::assert_abs_diff_eq!(
            stop,
            4.0 * (p.t_d + p.t_s + p.t_p) + 2.0 * t_stand,
            epsilon = 1e-9
        );
        let fixed = de
            .child("ssd:Annotations")
            .child("ssc:Annotation")
            .child("osp:Algorithm")
            .child("osp:FixedStepAlgorithm");
        assert_eq!(fixed.attr("baseStepSize"), "0.001");
    }
}

#[test]
fn ssv_values_are_table4_and_the_payload() {
    for n in 1..=3 {
        let sc = Scenario {
            experiment: n,
            ..Scenario::default()
        };
        let spec = sc.check().unwrap();
        let p = experiment(n).unwrap().params;
        let table4 = [
            ("S_x", p.s_x),
            ("S_theta", p.s_theta),
            ("H_a", p.h_a),
            ("H_b", p.h_b),
            ("H_theta", p.h_theta),
            ("H_h", p.h_h),
            ("alpha_d", p.alpha_d),
            ("alpha_p", p.alpha_p),
            ("g_theta", p.g_theta),
            ("S_h", p.s_h),
            ("T_d", p.t_d),
            ("T_s", p.t_s),
            ("T_p", p.t_p),
        ];
        // the trunk plan balances both arms and the payload, at their centre of mass in the start posture
        let arm = biped_cosim::arm::io::builtin_model().unwrap();
        let arm_mass: f64 = arm.links.iter().map(|l| l.mass).sum();
        let mut set_names = BTreeSet::new();
        for comp in ["gait", "left", "right"] {
            let root = parse(&spec.ssv(comp).unwrap());
            assert_eq!(root.name, "ssv:ParameterSet");
            assert_eq!(root.attr("version"), "1.0");
            set_names.insert(root.attr("name").to_string());
            let info = kind_of(comp).info();
            let units: BTreeSet<String> = root
                .children
                .iter()
                .filter(|c| c.name == "ssv:Units")
                .flat_map(|u| u.all("ssc:Unit"))
                .map(|u| u.attr("name").to_string())
                .collect();
            let values: BTreeMap<String, f64> = root
                .child("ssv:Parameters")
                .all("ssv:Parameter")
                .map(|q| {
                    let v = &q.children[0];
                    let var = info
                        .variables
                        .iter()
                        .find(|x| x.name == q.attr("name"))
                        .unwrap();
                    assert_eq!(v.name, format!("ssv:{}", var.ty.name()));
                    if let Some(u) = v.attrs.get("unit") {
                        assert_eq!(Some(u.as_str()), var.unit);
                        assert!(units.contains(u), "unit {u} not defined in the .ssv");
                    }
                    let x = match v.attr("value") {
                        "true" => 1.0,
                        "false" => 0.0,
                        s => s.parse().unwrap(),
                    };
                    (q.attr("name").to_string(), x)
                })
                .collect();
            if comp == "gait" {
                for (name, x) in table4 {
                    assert_eq!(values[name], x, "experiment {n}: {name}");
                }
                assert_eq!(values["n_steps"], 4.0);
                approx::assert_relative_eq!(
                    values["payload_expected"],
                    2.0 * arm_mass + 10.0,
                    max_relative = 1e-12
                );
                // stretched forward (load-test posture): the centre lies between shoulder and gripper, and the
                // payload at the gripper moves it forward
                let q0 =
                    biped_cosim::arm::Vector5::new(0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0);
                let grip = arm.gripper_position(&q0);
                let x = values["payload_offset.x"];
                assert!(
                    x > 0.0 && x < grip.x,
                    "payload_offset.x {x} outside (0, {})",
                    grip.x
                );
                let (_, empty) = ssp::arm_load(&ModelKind::KubirArm.info(), 0.0).unwrap();
                assert!(
                    x > empty[0],
                    "payload does not move the centre forward: {x} <= {}",
                    empty[0]
                );
                assert!(values.contains_key("T_stand"));
            } else {
                assert_eq!(values["payload.mass"], 5.0);
            }
        }
        assert_eq!(
            set_names.into_iter().collect::<Vec<_>>(),
            [format!("experiment{n}")]
        );
    }
}

#[test]
fn overrides_reach_the_parameter_set() {
    let sc = Scenario {
        payload: 4.0,
        payload_expected: Some(0.0),
        overrides: vec![
            ("gait".into(), "S_x".into(), 0.3),
            ("right".into(), "payload.mass".into(), 3.0),
            ("left".into(), "q_set[2]".into(), 0.1),
        ],
        ..Scenario::default()
    };
    let spec = sc.check().unwrap();
    let gait = spec.ssv("gait").unwrap();
    assert!(gait.contains(r#"name="S_x""#));
    assert!(gait.contains(r#"<ssv:Real value="0.3" unit="m"/>"#));
    assert!(gait.contains(r#"name="payload_expected""#));
    assert!(gait.contains(r#"<ssv:Real value="0" unit="kg"/>"#));
    let right = spec.ssv("right").unwrap();
    assert!(right.contains(r#"<ssv:Real value="3" unit="kg"/>"#));
    let left = spec.ssv("left").unwrap();
    assert!(left.contains(r#"<ssv:Real value="2" unit="kg"/>"#));
    assert!(left.contains(r#"name="q_set[2]""#));
}

#[test]
fn bad_scenarios_are_rejected_with_the_value_and_the_limit() {
    let err = |sc: Scenario| sc.check().err().expect("must fail").to_string();
    let e = err(Scenario {
        payload: -1.0,
        ..Scenario::default()
    });
    assert!(e.contains("payload = -1") && e.contains(">= 0"), "{e}");
    let e = err(Scenario {
        experiment: 4,
        ..Scenario::default()
    });
    assert!(e.contains("1..=3"), "{e}");
    let e = err(Scenario {
        n_steps: -2,
        ..Scenario::default()
    });
    assert!(e.contains("n_steps = -2"), "{e}");
    let e = err(Scenario {
        step: 0.0,
        ..Scenario::default()
    });
    assert!(e.contains("step = 0"), "{e}");
    let with = |c: &str, v: &str, x: f64| Scenario {
        overrides: vec![(c.into(), v.into(), x)],
        ..Scenario::default()
    };
    let e = err(with("left", "payload.mass", 60.0));
    assert!(
        e.contains("left.payload.mass = 60") && e.contains("[0, 50]"),
        "{e}"
    );
    let e = err(with("torso", "S_x", 0.3));
    assert!(e.contains("unknown component \"torso\""), "{e}");
    let e = err(with("gait", "S_y", 0.3));
    assert!(e.contains("no variable \"S_y\""), "{e}");
    let e = err(with("gait", "zmp.margin", 0.0));
    assert!(e.contains("output"), "{e}");
    let e = err(with("gait", "n_steps", 2.5));
    assert!(e.contains("whole number"), "{e}");
}

fn cli() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_biped-cosim"))
}

fn read_zip(path: &std::path::Path) -> BTreeMap<String, Vec<u8>> {
    let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    (0..z.len())
        .map(|i| {
            let mut f = z.by_index(i).unwrap();
            let mut b = Vec::new();
            f.read_to_end(&mut b).unwrap();
            (f.name().to_string(), b)
        })
        .collect()
}

#[test]
fn cli_writes_both_variants_with_their_fmus() {
    // A temporary directory removed when the test ends, passed or not.
    let tmp = tempfile::Builder::new()
        .prefix("biped-cosim-ssp-")
        .tempdir()
        .unwrap();
    let out = tmp.path().join("out");
    let o = std::process::Command::new(cli())
        .args(["ssp", "--experiment", "3", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(files, ["CarryPayload.ssp", "CarryPayload_fmi3.ssp"]);
    for (file, fmi) in [
        ("CarryPayload.ssp", "2.0"),
        ("CarryPayload_fmi3.ssp", "3.0"),
    ] {
        let z = read_zip(&out.join(file));
        let names: BTreeSet<&str> = z.keys().map(String::as_str).collect();
        assert_eq!(
            names,
            BTreeSet::from([
                "SystemStructure.ssd",
                "resources/gait.ssv",
                "resources/left.ssv",
                "resources/right.ssv",
                "resources/BipedGait.fmu",
                "resources/KubirArm.fmu",
            ])
        );
        assert!(std::str::from_utf8(&z["resources/gait.ssv"])
            .unwrap()
            .contains(r#"name="experiment3""#));
        for model in ["BipedGait", "KubirArm"] {
            let fmu_path = out.join(format!("{model}-{fmi}.fmu"));
            std::fs::write(&fmu_path, &z[&format!("resources/{model}.fmu")]).unwrap();
            let inner = read_zip(&fmu_path);
            let md = parse(std::str::from_utf8(&inner["modelDescription.xml"]).unwrap());
            assert_eq!(md.attr("fmiVersion"), fmi);
            assert_eq!(md.attr("modelName"), model);
        }
    }
}

#[test]
fn cli_bad_input_writes_nothing() {
    let tmp = tempfile::Builder::new()
        .prefix("biped-cosim-ssp-bad-")
        .tempdir()
        .unwrap();
    let out = tmp.path().join("out");
    for args in [
        vec!["--payload", "-3"],
        vec!["--experiment", "0"],
        vec!["--set", "left.payload.mass=51"],
        vec!["--set", "gait.S_x"],
    ] {
        let o = std::process::Command::new(cli())
            .arg("ssp")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_ne!(o.status.code(), Some(0), "{args:?}");
        assert!(o.status.code().is_some(), "{args:?}: killed by a signal");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!err.trim().is_empty(), "{args:?}: no message");
        assert!(!out.exists(), "{args:?} left {}", out.display());
    }
}
