//! One timed assembly + solve of a clamped solid cantilever, for the scaling study (one size per process so
//! that the peak memory, VmHWM, belongs to that size). Usage:
//! `cargo run --release -p fea --example scaling -- MESH NX NY NZ [auto|direct|cg] [INP_PATH] [MTX_PATH]`
//! with MESH `hex20` / `tet10` (bar 1 × 0.1 × 0.1 m, divisions x y z) or `tube-hex20` / `tube-tet10` (round
//! tube 0.8 m, d 60 mm, wall 6 mm, divisions axial, circumferential, wall).
//! Prints one CSV line:
//! element,nodes,equations,nonzeros,solver,assembly_s,solve_s,peak_rss_mib,tip_uy_m,cg_iterations,amg_setup_s
//! (the multigrid set-up is part of solve_s).
//! With INP_PATH it also writes the identical CalculiX deck, with MTX_PATH the assembled stiffness and load
//! vector in Matrix Market format (MTX_PATH and MTX_PATH with `.rhs.mtx`) and the tip's uy equations
//! (`.tip.txt`), for `scripts/bench_fea.py`.
use fea::analysis::{solve, Options};
use fea::generate::{cantilever, GenElement, Generate};
use fea::material::Material;
use fea::solver::SolverKind;
use nalgebra::Vector3;

fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<f64>().ok())
            })
        })
        .map(|kb| kb / 1024.0)
        .unwrap_or(f64::NAN)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mesh = a.get(1).map(|s| s.as_str()).unwrap_or("hex20");
    let el = if mesh.ends_with("tet10") {
        GenElement::Tet10
    } else {
        GenElement::Hex20
    };
    let d = |i: usize, def: usize| a.get(i).and_then(|s| s.parse().ok()).unwrap_or(def);
    let div = [d(2, 40), d(3, 8), d(4, 8)];
    let solver = match a.get(5).map(|s| s.as_str()) {
        Some("cg") => SolverKind::Cg,
        Some("direct") => SolverKind::Direct,
        _ => SolverKind::Auto,
    };
    let g = if mesh.starts_with("tube") {
        Generate::tube(0.8, 0.06, 0.006, el, div)
    } else {
        Generate::bar(1.0, 0.1, 0.1, el, div)
    };
    let tip_load = Vector3::new(0.0, -1000.0, 0.0);
    let m = cantilever(&g, "al", Material::al6061(), tip_load);
    let tip = m.group("tip").unwrap();
    if let Some(p) = a.get(6) {
        std::fs::write(p, fea::io::inp::inp(&m).unwrap()).unwrap();
    }
    if let Some(p) = a.get(7) {
        let asm = fea::assembly::Assembly::new(&m).unwrap();
        let b = asm.load_vector(&asm.nodal_loads(&m).unwrap());
        std::fs::write(p, fea::io::mtx::symmetric(&asm.k)).unwrap();
        std::fs::write(format!("{p}.rhs.mtx"), fea::io::mtx::vector(&b)).unwrap();
        // 0-based equations of the tip nodes' uy, to compare the other solvers' tip deflection.
        let eqs: Vec<String> = tip
            .iter()
            .filter_map(|&n| match asm.dofs.node[n][1] {
                fea::assembly::DofRef::Eq(e) => Some(e.to_string()),
                _ => None,
            })
            .collect();
        std::fs::write(format!("{p}.tip.txt"), eqs.join("\n") + "\n").unwrap();
    }
    let mut amg = fea::amg::AmgParams::default();
    // FEA_AMG="theta,degree,cheb_ratio,lmax_safety,coarse_size,max_neighbours[,filter 0|1[,f32 smoother 0|1[,block Jacobi 0|1]]]" overrides the multigrid parameters (tuning).
    if let Ok(v) = std::env::var("FEA_AMG") {
        let f: Vec<f64> = v.split(',').map(|x| x.parse().unwrap()).collect();
        amg.theta = f[0];
        amg.degree = f[1] as usize;
        amg.cheb_ratio = f[2];
        amg.lmax_safety = f[3];
        amg.coarse_size = f[4] as usize;
        amg.max_neighbours = f[5] as usize;
        if let Some(&x) = f.get(6) {
            amg.filter = x != 0.0;
        }
        if let Some(&x) = f.get(7) {
            amg.f32_smoother = x != 0.0;
        }
        if let Some(&x) = f.get(8) {
            amg.block_jacobi = x != 0.0;
        }
    }
    let s = solve(
        &m,
        &Options {
            solver,
            cg_tol: 1e-8,
            verbose: std::env::var("FEA_VERBOSE").is_ok(),
            amg,
            ..Options::default()
        },
    )
    .unwrap();
    println!(
        "{:?},{},{},{},{:?},{:.3},{:.3},{:.0},{:.9e},{},{}",
        el,
        m.nodes.len(),
        s.n_eq,
        s.nnz,
        s.solver,
        s.t_assembly,
        s.t_solve,
        peak_rss_mib(),
        s.mean_translation(tip).y,
        s.cg_iterations.map(|i| i.to_string()).unwrap_or_default(),
        s.t_amg_setup.map(|t| format!("{t:.3}")).unwrap_or_default()
    );
}
