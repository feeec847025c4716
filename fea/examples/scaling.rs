//! One timed assembly + solve of a clamped hex20 (or tet10) bar, for the scaling study (one size per process so
//! that the peak memory, VmHWM, belongs to that size). Usage:
//! `cargo run --release -p fea --example scaling -- hex20 NX NY NZ [direct|cg] [INP_PATH]`
//! Prints one CSV line: element,nodes,equations,nonzeros,solver,assembly_s,solve_s,peak_rss_mib,tip_uy_m.
//! With INP_PATH it also writes the identical CalculiX deck (for fea/benches/compare_calculix.sh).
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
    let el = if a.get(1).map(|s| s.as_str()) == Some("tet10") {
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
    let g = Generate::bar(1.0, 0.1, 0.1, el, div);
    let tip_load = Vector3::new(0.0, -1000.0, 0.0);
    let m = cantilever(&g, "al", Material::al6061(), tip_load);
    let tip = m.group("tip").unwrap();
    if let Some(p) = a.get(6) {
        std::fs::write(p, fea::io::inp::inp(&m).unwrap()).unwrap();
    }
    let s = solve(
        &m,
        &Options {
            solver,
            cg_tol: 1e-8,
            verbose: std::env::var("FEA_VERBOSE").is_ok(),
            ..Options::default()
        },
    )
    .unwrap();
    println!(
        "{:?},{},{},{},{:?},{:.3},{:.3},{:.0},{:.9e}",
        el,
        m.nodes.len(),
        s.n_eq,
        s.nnz,
        s.solver,
        s.t_assembly,
        s.t_solve,
        peak_rss_mib(),
        s.mean_translation(tip).y
    );
}
