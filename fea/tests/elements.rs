//! Element-level identities: Timoshenko cantilever (exact), zero-energy modes, symmetry, patch test.
use approx::assert_relative_eq;
use fea::analysis::{solve, Options};
use fea::assembly::Assembly;
use fea::beam::{local_frame, Section};
use fea::generate::{add_solid, GenElement, Generate};
use fea::material::Material;
use fea::model::{Element, Model, PointLoad, Support};
use fea::solid::{self, SolidKind};
use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3};

fn mat() -> Material {
    Material {
        e: 70e9,
        nu: 0.3,
        density: 2700.0,
    }
}

/// Cantilever of `n` beam elements along a skew axis, clamped at node 0; returns (model, local frame, tip node).
fn skew_cantilever(n: usize, section: Section, l: f64) -> (Model, Matrix3<f64>, usize) {
    let dir = Vector3::new(1.0, 2.0, 3.0).normalize();
    let up = Some(Vector3::new(0.0, 0.0, 1.0));
    let mut m = Model::default();
    m.materials.push(("m".into(), mat()));
    m.sections.push(("s".into(), section));
    for i in 0..=n {
        m.nodes
            .push(Vector3::new(0.1, -0.2, 0.3) + dir * (l * i as f64 / n as f64));
    }
    for i in 0..n {
        m.elements.push(Element::Beam {
            nodes: [i, i + 1],
            material: 0,
            section: 0,
            up,
        });
    }
    m.supports.push(Support {
        nodes: vec![0],
        dofs: [true; 6],
    });
    let r = local_frame(&m.nodes[0], &m.nodes[n], up);
    (m, r, n)
}

fn tip(
    m: &mut Model,
    node: usize,
    force: Vector3<f64>,
    moment: Vector3<f64>,
) -> ([f64; 3], [f64; 3], Matrix3<f64>) {
    m.loads = vec![PointLoad {
        node,
        force,
        moment,
    }];
    let s = solve(m, &Options::default()).unwrap();
    let u = s.u[node];
    ([u[0], u[1], u[2]], [u[3], u[4], u[5]], Matrix3::identity())
}

#[test]
fn timoshenko_cantilever_bending_shear_torsion_axial_exact() {
    // A stocky rectangle (L/h = 2) so that shear deflection is a large share and any error in it shows.
    let (b, h, l) = (0.04, 0.06, 0.12);
    let sec = Section::Rectangle { b, h };
    let p = sec.props("s", mat().nu).unwrap();
    let (e, g) = (mat().e, mat().g());
    for n in [1usize, 3, 10] {
        let (mut m, r, t) = skew_cantilever(n, sec.clone(), l);
        let (ex, ey, ez) = (
            r.row(0).transpose(),
            r.row(1).transpose(),
            r.row(2).transpose(),
        );
        let loc = |v: [f64; 3]| r * Vector3::new(v[0], v[1], v[2]);
        let pf = 1234.5;
        // Bending + shear in the local x–y plane.
        let (u, th, _) = tip(&mut m, t, ey * pf, Vector3::zeros());
        let (ul, tl) = (loc(u), loc(th));
        let v_exact = pf * l.powi(3) / (3.0 * e * p.iz) + pf * l / (g * p.asy);
        assert_relative_eq!(ul.y, v_exact, max_relative = 1e-9);
        assert_relative_eq!(tl.z, pf * l * l / (2.0 * e * p.iz), max_relative = 1e-9);
        assert!(ul.x.abs() < 1e-12 * v_exact && ul.z.abs() < 1e-12 * v_exact);
        // Shear part is material: it must be > 5 % of the total here.
        assert!(pf * l / (g * p.asy) > 0.05 * v_exact);
        // Bending + shear in the local x–z plane.
        let (u, th, _) = tip(&mut m, t, ez * pf, Vector3::zeros());
        let (ul, tl) = (loc(u), loc(th));
        assert_relative_eq!(
            ul.z,
            pf * l.powi(3) / (3.0 * e * p.iy) + pf * l / (g * p.asz),
            max_relative = 1e-9
        );
        assert_relative_eq!(tl.y, -pf * l * l / (2.0 * e * p.iy), max_relative = 1e-9);
        // Torsion.
        let tq = 56.7;
        let (_, th, _) = tip(&mut m, t, Vector3::zeros(), ex * tq);
        assert_relative_eq!(loc(th).x, tq * l / (g * p.j), max_relative = 1e-9);
        // Axial.
        let (u, _, _) = tip(&mut m, t, ex * pf, Vector3::zeros());
        assert_relative_eq!(loc(u).x, pf * l / (e * p.a), max_relative = 1e-9);
        // Pure end moment: uniform curvature, v = M L² / (2 E I).
        let mz = 78.9;
        let (u, th, _) = tip(&mut m, t, Vector3::zeros(), ez * mz);
        assert_relative_eq!(loc(u).y, mz * l * l / (2.0 * e * p.iz), max_relative = 1e-9);
        assert_relative_eq!(loc(th).z, mz * l / (e * p.iz), max_relative = 1e-9);
    }
}

#[test]
fn tube_sections_and_gravity_on_beams() {
    // Round tube cantilever under self weight: tip deflection q L^4 / (8 E I) + q L^2 / (2 G As).
    let sec = Section::RoundTube { d: 0.03, t: 0.002 };
    let p = sec.props("s", mat().nu).unwrap();
    let mut m = Model::default();
    m.materials.push(("m".into(), mat()));
    m.sections.push(("s".into(), sec));
    let (l, n) = (0.8, 8);
    for i in 0..=n {
        m.nodes
            .push(Vector3::new(l * i as f64 / n as f64, 0.0, 0.0));
    }
    for i in 0..n {
        m.elements.push(Element::Beam {
            nodes: [i, i + 1],
            material: 0,
            section: 0,
            up: None,
        });
    }
    m.supports.push(Support {
        nodes: vec![0],
        dofs: [true; 6],
    });
    m.gravity = Some(Vector3::new(0.0, 0.0, -9.81));
    let s = solve(&m, &Options::default()).unwrap();
    let q = 9.81 * mat().density * p.a;
    let exact = q * l.powi(4) / (8.0 * mat().e * p.iy) + q * l * l / (2.0 * mat().g() * p.asz);
    assert_relative_eq!(-s.u[n][2], exact, max_relative = 1e-9);
    // Reaction balances the weight.
    assert_relative_eq!(s.reactions[0][2], q * l, max_relative = 1e-9);
    // Rectangular tube: thin-walled J and I.
    let rt = Section::RectTube {
        b: 0.04,
        h: 0.06,
        t: 0.003,
    }
    .props("rt", 0.3)
    .unwrap();
    assert_relative_eq!(
        rt.iy,
        (0.04 * 0.06f64.powi(3) - 0.034 * 0.054f64.powi(3)) / 12.0,
        max_relative = 1e-12
    );
    assert!(Section::RectTube {
        b: 0.04,
        h: 0.06,
        t: 0.03
    }
    .props("bad", 0.3)
    .is_err());
    assert!(Section::Rectangle { b: 0.0, h: 0.06 }
        .props("bad", 0.3)
        .is_err());
}

fn zero_modes(k: &DMatrix<f64>) -> (usize, f64) {
    let ev = SymmetricEigen::new(k.clone()).eigenvalues;
    let max = ev.amax();
    let mut v: Vec<f64> = ev.iter().map(|x| x / max).collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (v.iter().filter(|x| x.abs() < 1e-10).count(), v[6])
}

fn distorted(kind: SolidKind) -> Vec<Vector3<f64>> {
    let corners: Vec<Vector3<f64>> = match kind {
        SolidKind::Tet10 => vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.1, 0.1, -0.05),
            Vector3::new(0.2, 0.9, 0.1),
            Vector3::new(0.1, 0.2, 1.2),
        ],
        SolidKind::Hex20 => vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.2, 0.1, 0.0),
            Vector3::new(1.1, 0.9, 0.1),
            Vector3::new(-0.1, 1.0, 0.0),
            Vector3::new(0.1, 0.0, 1.0),
            Vector3::new(1.0, -0.1, 1.1),
            Vector3::new(1.2, 1.1, 0.9),
            Vector3::new(0.0, 0.9, 1.0),
        ],
    };
    let edges: &[[usize; 2]] = match kind {
        SolidKind::Tet10 => &solid::TET10_EDGES,
        SolidKind::Hex20 => &solid::HEX20_EDGES,
    };
    let mut c = corners.clone();
    for (i, [a, b]) in edges.iter().enumerate() {
        // Slightly curved edges: midside nodes off the chord.
        let off = Vector3::new(0.01, -0.02, 0.015) * ((i % 3) as f64 - 1.0);
        c.push((corners[*a] + corners[*b]) / 2.0 + off);
    }
    c
}

#[test]
fn free_elements_have_exactly_six_zero_energy_modes_and_are_symmetric() {
    for kind in [SolidKind::Tet10, SolidKind::Hex20] {
        let c = distorted(kind);
        solid::check_geometry(kind, &c, 0).unwrap();
        let k = solid::stiffness(kind, &mat(), &c);
        // The isotropic closed form equals the explicit B^T D B.
        let kr = solid::stiffness_btdb(kind, &mat(), &c);
        assert!(
            (&k - &kr).amax() / kr.amax() < 1e-13,
            "{kind:?}: closed form differs from B^T D B"
        );
        let asym_ref = (&kr - kr.transpose()).amax() / kr.amax();
        assert!(asym_ref < 1e-13, "{kind:?}: B^T D B asymmetry {asym_ref:e}");
        let asym = (&k - k.transpose()).amax() / k.amax();
        assert!(asym < 1e-13, "{kind:?}: asymmetry {asym:e}");
        let (zero, seventh) = zero_modes(&k);
        assert_eq!(zero, 6, "{kind:?}");
        assert!(
            seventh > 1e-4,
            "{kind:?}: smallest deformation mode {seventh:e}"
        );
    }
    // Beam element: six rigid modes too (skew axis).
    let sec = Section::Rectangle { b: 0.02, h: 0.05 };
    let p = sec.props("s", 0.3).unwrap();
    let kb = fea::beam::stiffness(
        &mat(),
        &p,
        &Vector3::new(0.0, 0.1, 0.2),
        &Vector3::new(0.5, 0.4, 0.1),
        None,
    );
    let kb = DMatrix::from_column_slice(12, 12, kb.as_slice());
    assert!((&kb - kb.transpose()).amax() / kb.amax() < 1e-14);
    // Rotational and translational entries differ by L² in scale; scale rotation DOFs by a length.
    let s = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(12, |i, _| {
        if (i % 6) < 3 {
            1.0
        } else {
            0.1
        }
    }));
    assert_eq!(zero_modes(&(&s * kb * &s)).0, 6);
}

#[test]
fn assembled_stiffness_is_symmetric_with_couplings() {
    let mut m = Model::default();
    m.materials.push(("m".into(), mat()));
    m.sections
        .push(("s".into(), Section::RoundTube { d: 0.02, t: 0.002 }));
    let g = Generate::bar(0.1, 0.04, 0.04, GenElement::Hex20, [2, 2, 2]);
    add_solid(&mut m, &g, 0, "");
    let master = m.nodes.len();
    m.nodes.push(Vector3::new(0.1, 0.0, 0.0));
    m.nodes.push(Vector3::new(0.4, 0.0, 0.0));
    m.elements.push(Element::Beam {
        nodes: [master, master + 1],
        material: 0,
        section: 0,
        up: None,
    });
    let tip = m.group("tip").unwrap().to_vec();
    m.couplings.push(fea::model::RigidCoupling {
        master,
        slaves: tip,
    });
    let root = m.group("root").unwrap().to_vec();
    m.supports.push(Support {
        nodes: root,
        dofs: [true; 6],
    });
    let a = Assembly::new(&m).unwrap();
    let d = a.k.to_dense();
    let mx = d.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let t = d.t().to_owned();
    let asym = (&d - &t).iter().fold(0.0f64, |s, v| s.max(v.abs()));
    assert!(asym / mx < 1e-13, "asymmetry {}", asym / mx);
}

/// Patch test: a distorted 2×2×2 mesh, boundary nodes displaced by a linear field; interior nodes must follow
/// it and the stress must be the constant D ε everywhere.
#[test]
fn patch_test_exact_hex20_and_tet10() {
    for el in [GenElement::Hex20, GenElement::Tet10] {
        let mut m = Model::default();
        m.materials.push(("m".into(), mat()));
        add_solid(&mut m, &Generate::bar(1.0, 1.0, 1.0, el, [2, 2, 2]), 0, "");
        // Move the central corner node and re-centre every midside node on its (straight) edge.
        let centre = m
            .nodes
            .iter()
            .position(|p| (p - Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-12)
            .unwrap();
        m.nodes[centre] += Vector3::new(0.08, -0.06, 0.05);
        let elems = m.elements.clone();
        for e in &elems {
            if let Element::Solid { kind, nodes, .. } = e {
                let edges: &[[usize; 2]] = if *kind == SolidKind::Hex20 {
                    &solid::HEX20_EDGES
                } else {
                    &solid::TET10_EDGES
                };
                let nc = kind.n_corners();
                for (i, [a, b]) in edges.iter().enumerate() {
                    m.nodes[nodes[nc + i]] = (m.nodes[nodes[*a]] + m.nodes[nodes[*b]]) / 2.0;
                }
            }
        }
        let asm = Assembly::new(&m).unwrap();
        let k = asm.k.to_dense();
        let a = Matrix3::new(1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, -4e-4, 3e-4, 1.5e-3);
        let field = |p: &Vector3<f64>| a * p + Vector3::new(1e-4, -2e-4, 3e-4);
        let on_boundary = |p: &Vector3<f64>| {
            let q = Vector3::new(p.x, p.y + 0.5, p.z + 0.5);
            q.iter().any(|c| c.abs() < 1e-12 || (c - 1.0).abs() < 1e-12)
        };
        let n = asm.dofs.n_eq();
        let mut ub = nalgebra::DVector::zeros(n);
        let mut interior = Vec::new();
        for (e, &(node, d)) in asm.dofs.eq_owner.iter().enumerate() {
            if on_boundary(&m.nodes[node]) {
                ub[e] = field(&m.nodes[node])[d];
            } else {
                interior.push(e);
            }
        }
        assert!(!interior.is_empty());
        let ni = interior.len();
        let kii = DMatrix::from_fn(ni, ni, |i, j| k[[interior[i], interior[j]]]);
        let kd = DMatrix::from_fn(n, n, |i, j| k[[i, j]]);
        let rhs = -(&kd * &ub);
        let bi = nalgebra::DVector::from_fn(ni, |i, _| rhs[interior[i]]);
        let ui = kii.cholesky().unwrap().solve(&bi);
        let mut err = 0.0f64;
        for (i, &e) in interior.iter().enumerate() {
            let (node, d) = asm.dofs.eq_owner[e];
            err = err.max((ui[i] - field(&m.nodes[node])[d]).abs());
        }
        assert!(err < 1e-14, "{el:?}: interior error {err:e} m");
        // Constant stress.
        let eps = 0.5 * (a + a.transpose());
        let ev = nalgebra::SVector::<f64, 6>::from([
            eps[(0, 0)],
            eps[(1, 1)],
            eps[(2, 2)],
            2.0 * eps[(0, 1)],
            2.0 * eps[(1, 2)],
            2.0 * eps[(0, 2)],
        ]);
        let sig = mat().d_matrix() * ev;
        for e in &m.elements {
            if let Element::Solid {
                kind,
                nodes,
                material: _,
            } = e
            {
                let c: Vec<_> = nodes.iter().map(|&i| m.nodes[i]).collect();
                let u: Vec<f64> = nodes
                    .iter()
                    .flat_map(|&i| field(&m.nodes[i]).as_slice().to_vec())
                    .collect();
                for s in solid::nodal_stress(*kind, &mat(), &c, &u) {
                    for r in 0..6 {
                        assert!(
                            (s[r] - sig[r]).abs() < 1e-6 * sig.amax(),
                            "{el:?}: stress {r}: {} vs {}",
                            s[r],
                            sig[r]
                        );
                    }
                }
            }
        }
    }
}
