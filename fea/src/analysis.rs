//! One linear-static analysis: assemble, check rigid-body modes, solve, recover reactions and stresses.
use crate::assembly::Assembly;
use crate::error::{FeaError, Result};
use crate::material::von_mises;
use crate::model::{Element, Model};
use crate::solid;
use crate::solver::{check_rigid_modes, pcg, DirectSolver, SolverKind};
use nalgebra::Vector3;
use std::time::Instant;

/// Solver options.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    pub solver: SolverKind,
    /// Relative residual tolerance of CG.
    pub cg_tol: f64,
    pub cg_max_iter: usize,
    /// Print progress of long solves to stderr.
    pub verbose: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            solver: SolverKind::Auto,
            cg_tol: 1e-10,
            cg_max_iter: 100_000,
            verbose: false,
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
        eprintln!(
            "fea: {} equations, {} non-zeros, assembled in {:.2} s",
            asm.dofs.n_eq(),
            asm.k.nnz(),
            t_assembly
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
    let t1 = Instant::now();
    let n = asm.dofs.n_eq();
    let kind = match opts.solver {
        // Measured on this 2-core machine (README): the two-level CG overtakes the direct solver at about
        // 50,000 equations of a hex20 solid and needs a fraction of its memory.
        SolverKind::Auto if n > 50_000 => SolverKind::Cg,
        SolverKind::Auto => SolverKind::Direct,
        k => k,
    };
    match kind {
        SolverKind::Cg => {
            let tp = Instant::now();
            let pre = crate::solver::TwoLevel::new(&asm.k, &asm.dofs, &m.nodes, 100)?;
            if opts.verbose {
                eprintln!(
                    "fea: two-level preconditioner, coarse size {}, set up in {:.2} s",
                    pre.coarse_size(),
                    tp.elapsed().as_secs_f64()
                );
            }
            for (i, b) in rhs.iter_mut().enumerate() {
                let verbose = opts.verbose;
                let mut prog = |it: usize, r: f64| {
                    if verbose {
                        eprintln!(
                            "fea: CG load case {i}: iteration {it}, relative residual {r:.3e}"
                        );
                    }
                };
                let (x, its) = crate::solver::pcg_two_level(
                    &asm.k,
                    b,
                    &pre,
                    opts.cg_tol,
                    opts.cg_max_iter,
                    &mut prog,
                )?;
                if opts.verbose {
                    eprintln!("fea: CG load case {i}: converged in {its} iterations");
                }
                *b = x;
            }
        }
        SolverKind::JacobiCg => {
            for (i, b) in rhs.iter_mut().enumerate() {
                let verbose = opts.verbose;
                let mut prog = |it: usize, r: f64| {
                    if verbose && it.is_multiple_of(500) {
                        eprintln!("fea: Jacobi-CG load case {i}: iteration {it}, relative residual {r:.3e}");
                    }
                };
                *b = pcg(&asm.k, b, opts.cg_tol, opts.cg_max_iter, &mut prog)?;
            }
        }
        _ => {
            let ds = DirectSolver::symbolic(&asm.k)?;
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
        let fint = asm.internal_forces(m, &u);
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
        });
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
    for e in &m.elements {
        if let Element::Solid {
            kind,
            nodes,
            material,
        } = e
        {
            let c: Vec<Vector3<f64>> = nodes.iter().map(|&i| m.nodes[i]).collect();
            let ue: Vec<f64> = nodes.iter().flat_map(|&i| u[i][..3].to_vec()).collect();
            for (s, &i) in solid::nodal_stress(*kind, &m.materials[*material].1, &c, &ue)
                .iter()
                .zip(nodes)
            {
                sum[i] += von_mises(s);
                cnt[i] += 1;
            }
        }
    }
    sum.iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { Some(s / c as f64) } else { None })
        .collect()
}
