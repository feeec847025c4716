//! `biped-cosim fea MODEL.toml --out DIR`: one linear-static solve of a finite-element model file of the generic
//! `fea` crate; writes displacements, reactions, group results, a summary and, if the model asks, VTU and
//! CalculiX files. `--export-matrix FILE.mtx` also writes the assembled stiffness (Matrix Market, symmetric lower
//! triangle) and the load vector beside it (`FILE.mtx.rhs.mtx`), for comparisons with other solvers. This file
//! only parses, calls and publishes.
use super::CliResult;
use biped_cosim::io::publish_staged;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct FeaArgs {
    /// Model file (TOML; format: docs/formats.md, "fea model").
    pub model: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write the assembled stiffness to this Matrix Market file (and the load vector to FILE.rhs.mtx).
    #[arg(long, value_name = "FILE.mtx")]
    pub export_matrix: Option<PathBuf>,
    /// No progress line on stderr.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run_fea(a: FeaArgs) -> CliResult {
    let mut mf = fea::io::toml_model::read(&a.model)?;
    mf.options.progress = !a.quiet;
    if let Some(p) = &a.export_matrix {
        let asm = fea::assembly::Assembly::new(&mf.model)?;
        let b = asm.load_vector(&asm.nodal_loads(&mf.model)?);
        fea::io::write_atomic(p, fea::io::mtx::symmetric(&asm.k).as_bytes())?;
        let rhs = PathBuf::from(format!("{}.rhs.mtx", p.display()));
        fea::io::write_atomic(&rhs, fea::io::mtx::vector(&b).as_bytes())?;
    }
    let s = fea::analysis::solve(&mf.model, &mf.options)?;
    let m = &mf.model;
    let mut files: Vec<(String, Vec<u8>)> = vec![
        (
            "displacements.csv".into(),
            fea::io::csv::displacements(m, &s).into_bytes(),
        ),
        (
            "reactions.csv".into(),
            fea::io::csv::reactions(&s).into_bytes(),
        ),
        (
            "groups.csv".into(),
            fea::io::csv::groups(m, &s).into_bytes(),
        ),
    ];
    if mf.output.vtu {
        files.push((
            "model.vtu".into(),
            fea::io::vtu::vtu(m, Some(&s)).into_bytes(),
        ));
    }
    if mf.output.calculix {
        files.push(("model.inp".into(), fea::io::inp::inp(m)?.into_bytes()));
    }
    let umax =
        s.u.iter()
            .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
            .fold(0.0, f64::max);
    let vm = s.von_mises.iter().flatten().fold(0.0f64, |a, b| a.max(*b));
    let summary = format!(
        "nodes {}\nelements {}\nequations {}\nnonzeros {}\nsolver {:?}\ncg_iterations {}\nassembly_s {:.3}\nsolve_s {:.3}\nmax_displacement_m {:.9e}\nmax_von_mises_pa {:.6e}\n",
        m.nodes.len(),
        m.elements.len(),
        s.n_eq,
        s.nnz,
        s.solver,
        s.cg_iterations.map_or("-".to_string(), |i| i.to_string()),
        s.t_assembly,
        s.t_solve,
        umax,
        vm
    );
    files.push(("summary.txt".into(), summary.clone().into_bytes()));
    publish_staged(&a.out, &files)?;
    print!("{summary}");
    Ok(())
}
