//! One linear-static analysis: assemble, check rigid-body modes, solve, recover reactions and stresses.
use crate::amg::{pcg_amg, Amg, AmgParams};
use crate::assembly::Assembly;
use crate::error::{FeaError, Result};
use crate::material::von_mises;
use crate::model::{Element, Model};
use crate::progress::Progress;
use crate::solid;
use crate::solver::{check_rigid_modes, direct_cost_estimate, pcg, DirectSolver, SolverKind};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::time::Instant;

/// Solver options.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub solver: SolverKind,
    /// Relative residual tolerance of CG.
    pub cg_tol: f64,
    pub cg_max_iter: usize,
    /// Print the solver's details (levels, iterations, time per level, the `auto` choice) to stderr.
    pub verbose: bool,
    /// Show a progress line of long solves on stderr (phase, iteration, residual, elapsed).
    pub progress: bool,
    /// Parameters of the multigrid preconditioner (`SolverKind::Cg`).
    pub amg: AmgParams,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            solver: SolverKind::Auto,
            cg_tol: 1e-10,
            cg_max_iter: 100_000,
            verbose: false,
            progress: false,
            amg: AmgParams::default(),
        }
    }
}

/// Result of one analysis.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Node displacements [ux uy uz rx ry rz] (m, rad), global frame; zero for unused DOFs.
    pub u: Vec<[f64; 6]>,
    /// Reactions at supported DOFs [Fx Fy Fz Mx My Mz] (N, N·m); zero elsewhere.
    pub reactions: Vec<[f64; 6]>,
    /// Von Mises stress averaged at solid nodes (Pa); `None` for nodes without solids.
    pub von_mises: Vec<Option<f64>>,
    /// Number of equations.
    pub n_eq: usize,
    /// Non-zeros of the full stiffness.
    pub nnz: usize,
    /// Seconds spent in assembly and in the solve.
    pub t_assembly: f64,
    pub t_solve: f64,
    /// Solver that ran.
    pub solver: SolverKind,
    /// CG iterations of this load case (multigrid-preconditioned CG only).
    pub cg_iterations: Option<usize>,
    /// Seconds of the multigrid set-up, part of `t_solve` (multigrid-preconditioned CG only).
    pub t_amg_setup: Option<f64>,
}

impl Solution {
    /// Mean translation of a set of nodes (m).
    pub fn mean_translation(&self, nodes: &[usize]) -> Vector3<f64> {
        let mut s = Vector3::zeros();
        for &n in nodes {
            s += Vector3::new(self.u[n][0], self.u[n][1], self.u[n][2]);
        }
        s / nodes.len().max(1) as f64
    }
}

/// Solves several load cases that share the model's stiffness (loads replaced by `load_sets`, each a list of
/// nodal loads per node); `None` runs the model's own loads once.
pub fn solve_cases(
    m: &Model,
    opts: &Options,
    load_sets: Option<Vec<Vec<[f64; 6]>>>,
) -> Result<Vec<Solution>> {
    let t0 = Instant::now();
    let asm = Assembly::new(m)?;
    let t_assembly = t0.elapsed().as_secs_f64();
    if opts.verbose {
        let (tp, tv) = asm.times();
        eprintln!(
            "fea: {} equations, {} non-zeros, assembled in {:.2} s [pattern {:.2}, values {:.2}]",
            asm.dofs.n_eq(),
            asm.k.nnz(),
            t_assembly,
            tp,
            tv
        );
    }
    check_rigid_modes(&asm.k, &asm.dofs, &m.nodes)?;
    let nodal = match load_sets {
        Some(s) => s,
        None => vec![asm.nodal_loads(m)?],
    };
    for (i, l) in nodal.iter().enumerate() {
        assert_eq!(
            l.len(),
            m.nodes.len(),
            "load set {i}: expected {} nodes, got {}",
            m.nodes.len(),
            l.len()
        );
    }
    let mut rhs: Vec<Vec<f64>> = nodal.iter().map(|l| asm.load_vector(l)).collect();
    let mut cg_iterations = Vec::new();
    let mut t_amg_setup = None;
    let t1 = Instant::now();
    let n = asm.dofs.n_eq();
    let mut bar = Progress::new(opts.progress);
    let kind = match opts.solver {
        SolverKind::Auto => {
            let t = Instant::now();
            let (kind, why) = choose_solver(&asm.k, &asm.dofs)?;
            if opts.verbose {
                eprintln!(
                    "fea: auto solver: {why} (estimated in {:.2} s)",
                    t.elapsed().as_secs_f64()
                );
            }
            kind
        }
        k => k,
    };
    match kind {
        SolverKind::Cg => {
            let pre = Amg::new_with_progress(&asm.k, &asm.dofs, &m.nodes, opts.amg, &mut |p| {
                bar.phase(p)
            })?;
            t_amg_setup = Some(pre.setup_seconds());
            let mut iters = Vec::new();
            for (i, b) in rhs.iter_mut().enumerate() {
                let phase = format!("AMG-CG load case {}/{}", i + 1, nodal.len());
                let tol = opts.cg_tol;
                let mut prog = |it: usize, r: f64| bar.update(&phase, it, r, tol);
                let (x, its) = pcg_amg(&asm.k, b, &pre, opts.cg_tol, opts.cg_max_iter, &mut prog)?;
                iters.push(its);
                *b = x;
            }
            bar.finish();
            if opts.verbose {
                eprint!("fea: {}", pre.report());
                eprintln!("fea: CG iterations per load case: {iters:?}");
            }
            cg_iterations = iters;
        }
        SolverKind::JacobiCg => {
            for (i, b) in rhs.iter_mut().enumerate() {
                let phase = format!("Jacobi-CG load case {}/{}", i + 1, nodal.len());
                let tol = opts.cg_tol;
                let mut prog = |it: usize, r: f64| bar.update(&phase, it, r, tol);
                *b = pcg(&asm.k, b, opts.cg_tol, opts.cg_max_iter, &mut prog)?;
            }
            bar.finish();
        }
        _ => {
            bar.phase("sparse Cholesky: ordering and symbolic analysis");
            let ds = DirectSolver::symbolic(&asm.k)?;
            bar.phase("sparse Cholesky: numeric factorisation and solve");
            ds.solve(&asm.k, &asm.dofs, &mut rhs)?;
        }
    }
    let t_solve = t1.elapsed().as_secs_f64();
    if opts.verbose {
        eprintln!(
            "fea: solved {} load case(s) in {:.2} s ({:?})",
            rhs.len(),
            t_solve,
            kind
        );
    }
    // Check the solution: a singular system shows as a huge or non-finite result.
    let t2 = Instant::now();
    let mut out = Vec::new();
    for (x, ext) in rhs.iter().zip(&nodal) {
        if x.iter().any(|v| !v.is_finite()) {
            return Err(FeaError::Singular {
                equation: 0,
                n_eq: n,
                node: usize::MAX,
                dof: "?",
            });
        }
        let u = asm.dofs.expand(x);
        let fint = asm.support_forces(m, &u);
        let mut reactions = vec![[0.0; 6]; m.nodes.len()];
        for (i, d) in asm.dofs.node.iter().enumerate() {
            for k in 0..6 {
                if d[k] == crate::assembly::DofRef::Fixed {
                    reactions[i][k] = fint[i][k] - ext[i][k];
                }
            }
        }
        let von_mises = nodal_von_mises(m, &u);
        out.push(Solution {
            u,
            reactions,
            von_mises,
            n_eq: n,
            nnz: asm.k.nnz(),
            t_assembly,
            t_solve,
            solver: kind,
            cg_iterations: cg_iterations.get(out.len()).copied(),
            t_amg_setup,
        });
    }
    if opts.verbose {
        eprintln!(
            "fea: reactions and nodal stresses in {:.2} s",
            t2.elapsed().as_secs_f64()
        );
    }
    Ok(out)
}

/// Solves the model's own load case.
pub fn solve(m: &Model, opts: &Options) -> Result<Solution> {
    Ok(solve_cases(m, opts, None)?.remove(0))
}

fn nodal_von_mises(m: &Model, u: &[[f64; 6]]) -> Vec<Option<f64>> {
    let mut sum = vec![0.0; m.nodes.len()];
    let mut cnt = vec![0u32; m.nodes.len()];
    // Element stresses in parallel, averaged at the nodes in element order.
    let per_element: Vec<Option<Vec<f64>>> = m
        .elements
        .par_iter()
        .with_min_len(256)
        .map(|e| match e {
            Element::Solid {
                kind,
                nodes,
                material,
            } => {
                let c: Vec<Vector3<f64>> = nodes.iter().map(|&i| m.nodes[i]).collect();
                let ue: Vec<f64> = nodes.iter().flat_map(|&i| u[i][..3].to_vec()).collect();
                Some(
                    solid::nodal_stress(*kind, &m.materials[*material].1, &c, &ue)
                        .iter()
                        .map(von_mises)
                        .collect(),
                )
            }
            _ => None,
        })
        .collect();
    for (e, vm) in m.elements.iter().zip(&per_element) {
        if let Some(vm) = vm {
            for (&v, &i) in vm.iter().zip(e.nodes()) {
                sum[i] += v;
                cnt[i] += 1;
            }
        }
    }
    sum.iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { Some(s / c as f64) } else { None })
        .collect()
}

/// Solver speeds measured on this shared 2-core machine (tet10 tube cantilevers of `fea/examples/scaling.rs`,
/// 90,300 nodes / 270,000 equations / 2.04e7 non-zeros, load average 4.6–5.6, December 2026): faer's supernodal
/// Cholesky (both threads) ran the estimated 2.54e11 flops in 26.4 s, ordering included (≈ 1e10 flop/s); the
/// multigrid CG (block set-up, f32 smoothing, 35 iterations to 1e-8) took 6.7–10.4 s set-up and solve, about
/// 4.5e-7 s per stiffness non-zero; its peak memory, assembly included, about 60 bytes per non-zero.
const DIRECT_FLOPS_PER_S: f64 = 1.0e10;
const AMG_S_PER_NNZ: f64 = 4.5e-7;
const AMG_BYTES_PER_NNZ: f64 = 60.0;

/// Available memory (bytes) from /proc/meminfo, if known.
fn mem_available() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/meminfo").ok()?;
    let l = s.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = l.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// `solver.kind = "auto"`: the direct solver unless multigrid CG is estimated faster, or the factor (8 bytes
/// per entry, ×1.3 for the supernodal workspace) would not fit in 80 % of the available memory. The direct
/// cost comes from a symbolic analysis of the nodal graph ([`direct_cost_estimate`]). Returns the choice and
/// the reason.
pub fn choose_solver(
    k: &sprs::CsMatI<f64, u32>,
    dofs: &crate::assembly::DofMap,
) -> Result<(SolverKind, String)> {
    let (flops, nnz_l) = direct_cost_estimate(k, dofs)?;
    let t_direct = flops / DIRECT_FLOPS_PER_S;
    let mem_direct = 8.0 * 1.3 * nnz_l;
    let t_amg = AMG_S_PER_NNZ * k.nnz() as f64;
    let mem_amg = AMG_BYTES_PER_NNZ * k.nnz() as f64;
    let avail = mem_available();
    let gib = |b: f64| b / (1u64 << 30) as f64;
    let too_big = avail.is_some_and(|a| mem_direct > 0.8 * a);
    let kind = if too_big || t_amg < t_direct {
        SolverKind::Cg
    } else {
        SolverKind::Direct
    };
    let why = format!(
        "{kind:?}: direct estimated {t_direct:.1} s and {:.2} GiB ({:.2e} flops, {:.2e} factor entries), multigrid CG {t_amg:.1} s and {:.2} GiB{}",
        gib(mem_direct),
        flops,
        nnz_l,
        gib(mem_amg),
        match avail {
            Some(a) => format!(", {:.1} GiB available", gib(a)),
            None => String::new(),
        }
    );
    Ok((kind, why))
}
