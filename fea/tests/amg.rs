//! Smoothed-aggregation multigrid CG: agreement with the direct solver, a symmetric preconditioner, and an
//! iteration count bounded under mesh refinement (small meshes; the large ones are in scripts/bench_fea.py).
use fea::amg::{pcg_amg, Amg, AmgParams};
use fea::analysis::{solve, Options};
use fea::assembly::Assembly;
use fea::generate::{cantilever, GenElement, Generate};
use fea::material::Material;
use fea::solver::SolverKind;
use nalgebra::Vector3;

fn tube(el: GenElement, div: [usize; 3]) -> fea::model::Model {
    let g = Generate::tube(0.8, 0.06, 0.006, el, div);
    cantilever(
        &g,
        "al",
        Material::al6061(),
        Vector3::new(0.0, -500.0, 200.0),
    )
}

fn small_coarse() -> AmgParams {
    AmgParams {
        coarse_size: 150,
        ..AmgParams::default()
    }
}

#[test]
fn amg_cg_agrees_with_the_direct_solver() {
    for (m, what) in [
        (tube(GenElement::Tet10, [24, 12, 2]), "tet10 tube"),
        (tube(GenElement::Hex20, [24, 12, 1]), "hex20 tube"),
        (
            cantilever(
                &Generate::bar(1.0, 0.1, 0.1, GenElement::Hex20, [20, 4, 4]),
                "al",
                Material::al6061(),
                Vector3::new(0.0, -1000.0, 0.0),
            ),
            "hex20 bar",
        ),
    ] {
        let run = |solver| {
            solve(
                &m,
                &Options {
                    solver,
                    cg_tol: 1e-12,
                    ..Options::default()
                },
            )
            .unwrap()
        };
        let (d, c) = (run(SolverKind::Direct), run(SolverKind::Cg));
        let tip = m.group("tip").unwrap();
        let (a, b) = (d.mean_translation(tip), c.mean_translation(tip));
        assert!(
            (a - b).norm() < 1e-9 * a.norm(),
            "{what}: direct {a:?} vs AMG-CG {b:?}"
        );
        let umax =
            d.u.iter()
                .map(|u| u[0].abs().max(u[1].abs()).max(u[2].abs()))
                .fold(0.0, f64::max);
        let dmax =
            d.u.iter()
                .zip(&c.u)
                .map(|(x, y)| (0..3).map(|i| (x[i] - y[i]).abs()).fold(0.0, f64::max))
                .fold(0.0, f64::max);
        assert!(
            dmax < 1e-8 * umax,
            "{what}: max difference {dmax:e} of {umax:e}"
        );
        assert!(
            c.cg_iterations.unwrap() < 400,
            "{what}: {:?}",
            c.cg_iterations
        );
    }
}

#[test]
fn v_cycle_is_symmetric_and_multilevel() {
    let m = tube(GenElement::Tet10, [32, 12, 2]);
    let asm = Assembly::new(&m).unwrap();
    let amg = Amg::new(&asm.k, &asm.dofs, &m.nodes, small_coarse()).unwrap();
    assert!(amg.n_levels() >= 3, "{}", amg.report());
    let n = asm.k.rows();
    let x: Vec<f64> = (0..n)
        .map(|i| ((i * 37) % 101) as f64 / 101.0 - 0.5)
        .collect();
    let y: Vec<f64> = (0..n)
        .map(|i| ((i * 53) % 97) as f64 / 97.0 - 0.5)
        .collect();
    let (mut mx, mut my) = (vec![0.0; n], vec![0.0; n]);
    amg.apply(&x, &mut mx);
    amg.apply(&y, &mut my);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
    let (a, b) = (dot(&mx, &y), dot(&x, &my));
    assert!((a - b).abs() < 1e-10 * a.abs().max(b.abs()), "{a} vs {b}");
    assert!(dot(&mx, &x) > 0.0);
}

#[test]
fn iterations_stay_bounded_under_refinement() {
    let mut its = Vec::new();
    for div in [[16, 8, 1], [32, 12, 2], [64, 16, 2]] {
        let m = tube(GenElement::Tet10, div);
        let asm = Assembly::new(&m).unwrap();
        let b = asm.load_vector(&asm.nodal_loads(&m).unwrap());
        let amg = Amg::new(&asm.k, &asm.dofs, &m.nodes, small_coarse()).unwrap();
        let (_, it) = pcg_amg(&asm.k, &b, &amg, 1e-10, 500, &mut |_, _| {}).unwrap();
        its.push((asm.k.rows(), amg.n_levels(), it));
    }
    let (first, last) = (its[0].2 as f64, its[2].2 as f64);
    assert!(
        last <= 1.5 * first,
        "iterations (equations, levels, iterations): {its:?}"
    );
    assert!(its.iter().all(|t| t.2 < 250), "{its:?}");
}

#[test]
fn matrix_market_export_round_trips() {
    let m = tube(GenElement::Tet10, [4, 6, 1]);
    let asm = Assembly::new(&m).unwrap();
    let text = fea::io::mtx::symmetric(&asm.k);
    let mut lines = text.lines().filter(|l| !l.starts_with('%'));
    let head: Vec<usize> = lines
        .next()
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let n = asm.k.rows();
    assert_eq!(head[..2], [n, n]);
    let mut count = 0;
    for l in lines {
        let f: Vec<&str> = l.split(' ').collect();
        let (i, j): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
        let v: f64 = f[2].parse().unwrap();
        assert!(j <= i, "upper-triangle entry ({i}, {j})");
        assert_eq!(v, *asm.k.get(i - 1, j - 1).unwrap());
        // The assembled matrix is symmetric to rounding (element matrices summed in different orders).
        let t = *asm.k.get(j - 1, i - 1).unwrap();
        let scale = (asm.k.get(i - 1, i - 1).unwrap() * asm.k.get(j - 1, j - 1).unwrap()).sqrt();
        assert!((v - t).abs() <= 1e-13 * scale, "({i}, {j}): {v} vs {t}");
        count += 1;
    }
    assert_eq!(count, head[2]);
    assert_eq!(
        2 * count - n,
        asm.k.nnz(),
        "full pattern = twice the lower triangle minus the diagonal"
    );
    let b = fea::io::mtx::vector(&[1.5, -2.0]);
    assert_eq!(b, "%%MatrixMarket matrix array real general\n2 1\n1.50000000000000000e0\n-2.00000000000000000e0\n");
}

#[test]
fn progress_line_shows_phase_iteration_residual_and_elapsed() {
    use fea::progress::Progress;
    // Residual 1e-5 of a 1e-10 tolerance: half way on the log scale.
    let l = Progress::line("AMG-CG load case 1/1", 17, 1e-5, 1e-10, 3.25);
    assert!(l.contains("AMG-CG load case 1/1"), "{l}");
    assert!(
        l.contains("iteration 17") && l.contains("1.00e-5") && l.contains("3.2 s"),
        "{l}"
    );
    assert!(
        l.contains(&format!("[{}{}]", "#".repeat(12), "-".repeat(12))),
        "{l}"
    );
    let done = Progress::line("x", 1, 1e-11, 1e-10, 0.0);
    assert!(done.contains(&"#".repeat(24)), "{done}");
}

#[test]
fn aggregation_coarsens_and_the_report_gives_every_level() {
    let m = tube(GenElement::Tet10, [32, 12, 2]);
    let asm = Assembly::new(&m).unwrap();
    let b = asm.load_vector(&asm.nodal_loads(&m).unwrap());
    let amg = Amg::new(&asm.k, &asm.dofs, &m.nodes, small_coarse()).unwrap();
    // Each coarsening divides the equations by at least 5 (aggregates of ≥ 10 tet10 nodes, 6 modes each).
    for w in amg.info.windows(2) {
        let ratio = w[0].equations as f64 / w[1].equations as f64;
        assert!(ratio >= 5.0, "coarsening {ratio:.1}:1\n{}", amg.report());
    }
    assert!(
        amg.operator_complexity() < 2.0,
        "{:.2}",
        amg.operator_complexity()
    );
    let (_, its) = pcg_amg(&asm.k, &b, &amg, 1e-10, 500, &mut |_, _| {}).unwrap();
    let report = amg.report();
    assert_eq!(report.lines().count(), amg.n_levels() + 1, "{report}");
    for (i, l) in amg.info.iter().enumerate() {
        // One V-cycle per CG iteration (the initial one, none after the last), each visiting every level once.
        assert_eq!(l.visits.get(), its, "level {i}\n{report}");
        assert!(l.setup_s > 0.0 && l.apply_s.get() > 0.0, "level {i}");
        let line = report.lines().nth(i + 1).unwrap();
        assert!(
            line.starts_with(&format!(
                "  level {i}: {} equations, {} non-zeros",
                l.equations, l.nonzeros
            )) && line.contains("set-up")
                && line.contains(&format!("in {its} visits")),
            "{line}"
        );
    }
}

#[test]
fn f32_smoothing_keeps_the_agreement_and_the_iterations() {
    let m = tube(GenElement::Hex20, [24, 12, 1]);
    let asm = Assembly::new(&m).unwrap();
    let b = asm.load_vector(&asm.nodal_loads(&m).unwrap());
    let run = |f32_smoother| {
        let p = AmgParams {
            f32_smoother,
            ..small_coarse()
        };
        let amg = Amg::new(&asm.k, &asm.dofs, &m.nodes, p).unwrap();
        pcg_amg(&asm.k, &b, &amg, 1e-11, 500, &mut |_, _| {}).unwrap()
    };
    let ((x64, i64), (x32, i32)) = (run(false), run(true));
    let scale = x64.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let diff = x64
        .iter()
        .zip(&x32)
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
    assert!(diff < 1e-9 * scale, "{diff:e} of {scale:e}");
    assert!(
        i32 <= i64 + 2,
        "f32 smoothing {i32} vs f64 {i64} iterations"
    );
}

#[test]
fn block_renumbering_keeps_the_hierarchy_and_the_solution() {
    let m = tube(GenElement::Tet10, [32, 12, 2]);
    let asm = Assembly::new(&m).unwrap();
    let b = asm.load_vector(&asm.nodal_loads(&m).unwrap());
    let run = |reorder| {
        let p = AmgParams {
            reorder,
            ..small_coarse()
        };
        let amg = Amg::new(&asm.k, &asm.dofs, &m.nodes, p).unwrap();
        let (x, its) = pcg_amg(&asm.k, &b, &amg, 1e-11, 500, &mut |_, _| {}).unwrap();
        (x, its, amg.info[1].equations, amg.n_levels())
    };
    let ((x0, i0, c0, l0), (x1, i1, c1, l1)) = (run(false), run(true));
    // The same aggregates on the fine level (visited in the caller's order either way).
    assert_eq!((c0, l0), (c1, l1), "coarse equations and levels");
    let scale = x0.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let diff = x0
        .iter()
        .zip(&x1)
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
    assert!(diff < 1e-9 * scale, "{diff:e} of {scale:e}");
    assert!(
        i1.abs_diff(i0) <= 2,
        "renumbered {i1} vs caller's numbering {i0} iterations"
    );
}

/// A tet10 bar whose tip face is rigidly coupled to the end node of a beam (as the arm's housings are to its
/// links), loaded at the beam's far end.
fn coupled_bar() -> fea::model::Model {
    use fea::beam::Section;
    use fea::model::{Element, PointLoad, RigidCoupling, Support};
    let mut m = fea::model::Model::default();
    m.materials.push(("al".into(), Material::al6061()));
    m.sections
        .push(("s".into(), Section::RoundTube { d: 0.04, t: 0.004 }));
    let g = Generate::bar(0.2, 0.1, 0.1, GenElement::Tet10, [6, 12, 12]);
    fea::generate::add_solid(&mut m, &g, 0, "");
    let master = m.nodes.len();
    m.nodes.push(Vector3::new(0.2, 0.0, 0.0));
    m.nodes.push(Vector3::new(0.5, 0.0, 0.0));
    m.elements.push(Element::Beam {
        nodes: [master, master + 1],
        material: 0,
        section: 0,
        up: None,
    });
    let tip = m.group("tip").unwrap().to_vec();
    m.couplings.push(RigidCoupling {
        master,
        slaves: tip,
    });
    let root = m.group("root").unwrap().to_vec();
    m.supports.push(Support {
        nodes: root,
        dofs: [true; 6],
    });
    m.loads.push(PointLoad {
        node: master + 1,
        force: Vector3::new(0.0, -500.0, 200.0),
        moment: Vector3::zeros(),
    });
    m
}

/// The master of a rigid coupling has a dense row (every neighbour of the coupled face): kept out of the
/// prolongator smoothing, it leaves the coarse operator sparse, and CG still agrees with the direct solver.
#[test]
fn dense_coupling_rows_keep_the_coarse_operators_sparse() {
    let m = coupled_bar();
    let asm = Assembly::new(&m).unwrap();
    let b = asm.load_vector(&asm.nodal_loads(&m).unwrap());
    let build = |dense_row_factor| {
        let p = AmgParams {
            dense_row_factor,
            ..small_coarse()
        };
        Amg::new(&asm.k, &asm.dofs, &m.nodes, p).unwrap()
    };
    let (plain, treated) = (build(0.0), build(AmgParams::default().dense_row_factor));
    let fine = &treated.info[0];
    let mean = fine.nonzeros as f64 / fine.equations as f64 / 3.0;
    assert!(
        fine.max_row_blocks as f64 > 10.0 * mean,
        "the master's row should be dense: {} blocks, mean {mean:.1}\n{}",
        fine.max_row_blocks,
        treated.report()
    );
    let (c0, c1) = (&plain.info[1], &treated.info[1]);
    assert!(
        (c1.nonzeros as f64) < 0.8 * c0.nonzeros as f64 && c1.max_row_blocks < c0.max_row_blocks,
        "level 1 with the dense row smoothed:\n{}\nkept tentative:\n{}",
        plain.report(),
        treated.report()
    );
    // Coarse levels aggregate into ≥ 4 blocks on average, θ halved where they would not (at most 3 times).
    let p = AmgParams::default();
    for l in &treated.info[1..treated.info.len() - 1] {
        assert!(
            l.mean_aggregate >= p.min_mean_aggregate || l.theta == p.theta / 8.0,
            "{}",
            treated.report()
        );
    }
    let direct = solve(
        &m,
        &Options {
            solver: SolverKind::Direct,
            ..Options::default()
        },
    )
    .unwrap();
    let (x, its) = pcg_amg(&asm.k, &b, &treated, 1e-12, 500, &mut |_, _| {}).unwrap();
    let u = asm.dofs.expand(&x);
    let end = m.nodes.len() - 1;
    let (ud, ua) = (
        Vector3::new(direct.u[end][0], direct.u[end][1], direct.u[end][2]),
        Vector3::new(u[end][0], u[end][1], u[end][2]),
    );
    assert!(
        (ud - ua).norm() < 1e-9 * ud.norm(),
        "direct {ud:?} vs AMG-CG {ua:?} ({its} iterations)"
    );
    let (_, its_plain) = pcg_amg(&asm.k, &b, &plain, 1e-12, 500, &mut |_, _| {}).unwrap();
    assert!(its <= its_plain + 3, "{its} vs {its_plain} iterations");
}
