//! Runs the three experiments of seed 000 Table 4 and prints the key figures (a quick look from the shell):
//! the median wall time of `RUNS` runs of one two-step cycle at 1 ms (plan + IK + trunk BVP + torques), the
//! Newton iterations and periodic residual of the trunk solve, the largest distance of the computed ZMP from
//! the plan, the smallest ZMP margin, the largest trunk angle and the largest torque of every joint
//! (`L1…L6, R1…R6, T1, T2`, N·m).
use biped_cosim::gait::{experiment, simulate, BipedRobot, GaitPlan, GaitResult, ZmpDesign};

/// Runs per experiment for the median time.
const RUNS: usize = 5;

fn main() {
    let robot = BipedRobot::default_robot();
    for n in 1..=3 {
        let e = experiment(n).expect("Table 4 experiment");
        let mut times = Vec::with_capacity(RUNS);
        let mut result: Option<GaitResult> = None;
        for _ in 0..RUNS {
            let t0 = std::time::Instant::now();
            let plan = GaitPlan::cyclic(&robot, &e.params, 1, ZmpDesign::default()).expect("plan");
            match simulate(&robot, plan, 1e-3) {
                Ok(r) => {
                    times.push(t0.elapsed().as_secs_f64() * 1e3);
                    result = Some(r);
                }
                Err(e) => {
                    println!("exp {n}: error {e}");
                    break;
                }
            }
        }
        let Some(r) = result else { continue };
        times.sort_by(f64::total_cmp);
        let median = times[times.len() / 2];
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
            "exp {n}: {median:.1} ms (median of {}), {} iters, residual {:.2e}, zmp err {:.2e} m, min margin {:.4} m, max |qT| {:.3} rad\n  max|tau| {:?}",
            times.len(), r.trunk_iterations, r.trunk_residual, zerr, margin, qt,
            taumax.iter().map(|v| (v * 10.0).round() / 10.0).collect::<Vec<_>>()
        );
    }
}
