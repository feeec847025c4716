//! Bad input gets a clear error (with the numbers / ids / names in the message), never a panic.
use fea::analysis::{solve, Options};
use fea::generate::{cantilever, GenElement, Generate};
use fea::io::toml_model;
use fea::material::Material;
use fea::model::{Element, Model};
use fea::FeaError;
use nalgebra::Vector3;
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("fea-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bar(el: GenElement) -> Model {
    let g = Generate::bar(0.5, 0.05, 0.05, el, [4, 1, 1]);
    cantilever(&g, "al", Material::al6061(), Vector3::new(0.0, 0.0, -100.0))
}

/// Materials, supports and loads of a generated bar; the cases add a `[mesh]` table and break one thing.
const BASE: &str = include_str!("data/bar_base.toml");

fn toml_err(name: &str, text: &str) -> String {
    let d = dir(name);
    let p = d.join("m.toml");
    std::fs::write(&p, text).unwrap();
    let r = toml_model::read(&p).and_then(|mf| solve(&mf.model, &mf.options).map(|_| ()));
    let e = r.expect_err("bad input must fail");
    let msg = e.to_string();
    println!("{name}: {msg}");
    msg
}

#[test]
fn missing_mesh_file_names_the_path() {
    let msg = toml_err(
        "missing",
        &format!("[mesh]\nfile = \"nope.msh\"\nmaterial = \"al\"\n{BASE}"),
    );
    assert!(
        msg.contains("nope.msh") && msg.contains("I/O error"),
        "{msg}"
    );
}

#[test]
fn unknown_group_and_material_names_are_listed() {
    let gen = "[mesh]\ngenerate = { shape = \"bar\", element = \"hex20\", length = 1.0, width = 0.1, height = 0.1, divisions = [2, 1, 1] }\nmaterial = \"al\"\n";
    let msg = toml_err(
        "group",
        &format!(
            "{gen}{}",
            BASE.replace("group = \"tip\"", "group = \"tipp\"")
        ),
    );
    assert!(
        msg.contains("unknown node group `tipp`") && msg.contains("root, tip"),
        "{msg}"
    );
    let msg = toml_err(
        "material",
        &format!(
            "{}{BASE}",
            gen.replace("material = \"al\"", "material = \"steel\"")
        ),
    );
    assert!(msg.contains("unknown material `steel`"), "{msg}");
}

#[test]
fn zero_or_negative_modulus_is_rejected() {
    let gen = "[mesh]\ngenerate = { shape = \"bar\", element = \"tet10\", length = 1.0, width = 0.1, height = 0.1, divisions = [2, 1, 1] }\nmaterial = \"al\"\n";
    for e in ["0.0", "-68.9e9"] {
        let msg = toml_err(
            "modulus",
            &format!("{gen}{}", BASE.replace("e = 68.9e9", &format!("e = {e}"))),
        );
        assert!(
            msg.contains("elastic modulus must be positive") && msg.contains("E = "),
            "{msg}"
        );
    }
    let msg = toml_err(
        "nu",
        &format!("{gen}{}", BASE.replace("nu = 0.35", "nu = 0.5")),
    );
    assert!(msg.contains("Poisson"), "{msg}");
}

#[test]
fn inverted_and_degenerate_elements_are_named_by_id() {
    for el in [GenElement::Hex20, GenElement::Tet10] {
        let mut m = bar(el);
        // Invert element 2: swap two corners (and nothing else).
        if let Element::Solid { nodes, .. } = &mut m.elements[2] {
            nodes.swap(0, 1);
        }
        let e = solve(&m, &Options::default()).unwrap_err();
        println!("{e}");
        assert!(matches!(e, FeaError::BadElement { element: 2, .. }), "{e}");
        assert!(e.to_string().contains("element 2"));
        let mut m = bar(el);
        // Collapse element 3 onto the plane x = 0.3, on private copies of its nodes so that no neighbour moves.
        let nodes = m.elements[3].nodes().to_vec();
        let mut fresh = Vec::new();
        for n in nodes {
            let mut p = m.nodes[n];
            p.x = 0.3;
            m.nodes.push(p);
            fresh.push(m.nodes.len() - 1);
        }
        if let Element::Solid { nodes, .. } = &mut m.elements[3] {
            *nodes = fresh;
        }
        let e = solve(&m, &Options::default()).unwrap_err();
        assert!(matches!(e, FeaError::BadElement { element: 3, .. }), "{e}");
    }
}

#[test]
fn under_constrained_model_names_the_free_rigid_modes() {
    let mut m = bar(GenElement::Hex20);
    // Only the axial direction held at the root: y, z translations and rotation about x are free.
    m.supports[0].dofs = [true, false, false, false, false, false];
    let e = solve(&m, &Options::default()).unwrap_err();
    let msg = e.to_string();
    println!("{msg}");
    assert!(matches!(e, FeaError::Unconstrained { .. }), "{msg}");
    assert!(msg.contains("3 of 6"), "{msg}");
    assert!(
        msg.contains("translation y")
            && msg.contains("translation z")
            && msg.contains("rotation x"),
        "{msg}"
    );
    // No supports at all: six.
    m.supports.clear();
    let msg = solve(&m, &Options::default()).unwrap_err().to_string();
    assert!(msg.contains("6 of 6"), "{msg}");
}

#[test]
fn cg_matches_direct_and_reports_non_convergence() {
    use fea::solver::SolverKind;
    let m = bar(GenElement::Hex20);
    let d = solve(
        &m,
        &Options {
            solver: SolverKind::Direct,
            ..Options::default()
        },
    )
    .unwrap();
    let tip = m.group("tip").unwrap();
    for kind in [SolverKind::Cg, SolverKind::JacobiCg] {
        let c = solve(
            &m,
            &Options {
                solver: kind,
                cg_tol: 1e-12,
                ..Options::default()
            },
        )
        .unwrap();
        let (a, b) = (d.mean_translation(tip).z, c.mean_translation(tip).z);
        assert!((a / b - 1.0).abs() < 1e-8, "{kind:?}: direct {a} vs cg {b}");
        let e = solve(
            &m,
            &Options {
                solver: kind,
                cg_tol: 1e-12,
                cg_max_iter: 2,
                // Two levels at least, so that the multigrid is not an exact solve on this small bar.
                amg: fea::amg::AmgParams {
                    coarse_size: 20,
                    ..Default::default()
                },
                ..Options::default()
            },
        )
        .unwrap_err();
        assert!(
            matches!(e, FeaError::NoConvergence { iterations: 2, .. }),
            "{e}"
        );
    }
}

/// Writes a model's solids and groups as Gmsh 4.1 ASCII (groups as point elements), VTK → Gmsh node order.
fn to_msh(m: &Model) -> String {
    const HEX: [usize; 20] = [
        0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15,
    ];
    const TET: [usize; 10] = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8];
    let groups: Vec<(&String, &Vec<usize>)> = m.groups.iter().collect();
    let mut s = String::from("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n");
    s += &format!("{}\n", groups.len() + 1);
    for (i, (name, _)) in groups.iter().enumerate() {
        s += &format!("0 {} \"{}\"\n", i + 1, name);
    }
    s += &format!(
        "3 {} \"body\"\n$EndPhysicalNames\n$Entities\n{} 0 0 1\n",
        groups.len() + 1,
        groups.len()
    );
    for i in 0..groups.len() {
        s += &format!("{} 0 0 0 1 {}\n", i + 1, i + 1);
    }
    s += &format!("1 0 0 0 1 1 1 1 {} 0\n$EndEntities\n", groups.len() + 1);
    let n = m.nodes.len();
    s += &format!("$Nodes\n1 {n} 1 {n}\n3 1 0 {n}\n");
    for i in 0..n {
        s += &format!("{}\n", i + 1);
    }
    for p in &m.nodes {
        s += &format!("{} {} {}\n", p.x, p.y, p.z);
    }
    s += "$EndNodes\n$Elements\n";
    let ng: usize = groups.iter().map(|g| g.1.len()).sum();
    s += &format!(
        "{} {} 1 {}\n",
        groups.len() + 1,
        ng + m.elements.len(),
        ng + m.elements.len()
    );
    let mut tag = 1;
    for (i, (_, nodes)) in groups.iter().enumerate() {
        s += &format!("0 {} 15 {}\n", i + 1, nodes.len());
        for &nd in nodes.iter() {
            s += &format!("{tag} {}\n", nd + 1);
            tag += 1;
        }
    }
    let ty = if matches!(
        m.elements[0],
        Element::Solid {
            kind: fea::solid::SolidKind::Hex20,
            ..
        }
    ) {
        17
    } else {
        11
    };
    s += &format!("3 1 {ty} {}\n", m.elements.len());
    for e in &m.elements {
        let v = e.nodes();
        // VTK node i is Gmsh node map[i]: Gmsh node j = VTK node k with map[k] = j.
        let map: &[usize] = if ty == 17 { &HEX } else { &TET };
        let mut g = vec![0; v.len()];
        for (k, &j) in map.iter().enumerate() {
            g[j] = v[k] + 1;
        }
        s += &format!(
            "{tag} {}\n",
            g.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        );
        tag += 1;
    }
    s + "$EndElements\n"
}

#[test]
fn gmsh_mesh_round_trip_gives_the_same_answer() {
    for el in [GenElement::Hex20, GenElement::Tet10] {
        let m = bar(el);
        let d = dir(&format!("msh{el:?}"));
        std::fs::write(d.join("bar.msh"), to_msh(&m)).unwrap();
        let toml = "[mesh]\nfile = \"bar.msh\"\nmaterial = \"al\"\n[materials.al]\ne = 68.9e9\nnu = 0.35\ndensity = 2710.0\n[[supports]]\ngroup = \"root\"\ndofs = \"all\"\n[[loads]]\ngroup = \"tip\"\nforce = [0.0, 0.0, -100.0]\n";
        std::fs::write(d.join("m.toml"), toml).unwrap();
        let mf = toml_model::read(&d.join("m.toml")).unwrap();
        assert_eq!(mf.model.elements, m.elements);
        let a = solve(&m, &Options::default()).unwrap();
        let b = solve(&mf.model, &mf.options).unwrap();
        let tip = m.group("tip").unwrap();
        assert!((a.mean_translation(tip) - b.mean_translation(tip)).norm() < 1e-15);
        // A linear tetrahedron mesh is refused with a hint.
        let bad = to_msh(&m).replace(
            &format!("3 1 {} ", if el == GenElement::Hex20 { 17 } else { 11 }),
            "3 1 4 ",
        );
        let e = fea::io::msh::parse(&bad, std::path::Path::new("x.msh"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.msh") && e.contains("line"), "{e}");
    }
}

#[test]
fn gmsh_errors_name_the_element_tag_and_its_line() {
    let mut m = bar(GenElement::Tet10);
    // Invert solid 2 (two corners swapped); in the .msh file its tag is offset by the point elements.
    if let Element::Solid { nodes, .. } = &mut m.elements[2] {
        nodes.swap(0, 1);
    }
    let text = to_msh(&m);
    let lines: Vec<&str> = text.lines().collect();
    let header = lines.iter().position(|l| l.starts_with("3 1 11 ")).unwrap();
    let (line, tag) = (header + 4, lines[header + 3].split(' ').next().unwrap());
    let d = dir("msh_tag");
    std::fs::write(d.join("bar.msh"), &text).unwrap();
    let toml = "[mesh]\nfile = \"bar.msh\"\nmaterial = \"al\"\n[materials.al]\ne = 68.9e9\nnu = 0.35\ndensity = 2710.0\n[[supports]]\ngroup = \"root\"\ndofs = \"all\"\n[[loads]]\ngroup = \"tip\"\nforce = [0.0, 0.0, -100.0]\n";
    std::fs::write(d.join("m.toml"), toml).unwrap();
    let mf = toml_model::read(&d.join("m.toml")).unwrap();
    let e = solve(&mf.model, &mf.options).unwrap_err().to_string();
    assert!(
        e.contains(&format!("Gmsh element {tag} (bar.msh line {line})")),
        "{e}"
    );
    assert_ne!(tag, "3", "the tag must differ from the internal index + 1");
    // An undefined node: the message gives the element's line and tag, not its block header's line.
    let bad: Vec<String> = lines
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                let mut f: Vec<&str> = l.split(' ').collect();
                f[1] = "999999";
                f.join(" ")
            } else {
                l.to_string()
            }
        })
        .collect();
    let e = fea::io::msh::parse(&bad.join("\n"), std::path::Path::new("x.msh"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!("line {line}"))
            && e.contains(&format!("element {tag} references undefined node 999999")),
        "{e}"
    );
}
