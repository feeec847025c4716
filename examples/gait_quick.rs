//! Runs the three experiments of seed 000 Table 4 and prints the key figures (a quick look from the shell).
use biped_cosim::gait::{experiment, simulate, BipedRobot, GaitPlan, ZmpDesign};

fn main() {
    let robot = BipedRobot::default_robot();
    for n in 1..=3 {
        let e = experiment(n).expect("Table 4 experiment");
        let t0 = std::time::Instant::now();
        let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).expect("plan");
        match simulate(&robot, plan, 1e-3) {
            Ok(r) => {
                let zerr = r
                    .samples
                    .iter()
                    .map(|s| (s.zmp.0 - s.zmp_plan.0).hypot(s.zmp.1 - s.zmp_plan.1))
                    .fold(0.0, f64::max);
                let margin = r
                    .samples
                    .iter()
                    .map(|s| s.zmp_margin)
                    .fold(f64::INFINITY, f64::min);
                let qt = r
                    .samples
                    .iter()
                    .map(|s| s.q[12].abs().max(s.q[13].abs()))
                    .fold(0.0, f64::max);
                let taumax: Vec<f64> = (0..14)
                    .map(|j| r.samples.iter().map(|s| s.tau[j].abs()).fold(0.0, f64::max))
                    .collect();
                println!(
                    "exp {n}: {:.1} ms, {} iters, residual {:.2e}, zmp err {:.2e} m, min margin {:.4} m, max |qT| {:.3} rad\n  max|tau| {:?}",
                    t0.elapsed().as_secs_f64() * 1e3, r.trunk_iterations, r.trunk_residual, zerr, margin, qt,
                    taumax.iter().map(|v| (v * 10.0).round() / 10.0).collect::<Vec<_>>()
                );
            }
            Err(e) => println!("exp {n}: error {e}"),
        }
    }
}
