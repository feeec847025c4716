//! The walking system run in this process (`cosim::system`) and the trunk re-planned by it
//! (`studies::replan`): Kim & Kim's experiment 1 of Table 4 with two KubirArm arms (Lim 2007) holding 10 kg.
//! The agreement with the external masters (Ecos, libcosim) is checked by `tests/python/test_system_replan.py`.
use biped_cosim::cosim::ssp::Scenario;
use biped_cosim::cosim::system::{simulate, Scheme};
use biped_cosim::studies::replan::{replan, zmp_error_max as worst, zmp_errors, STALL_RUNS};

fn experiment(n: u32) -> Scenario {
    Scenario {
        experiment: n,
        payload: 10.0,
        ..Scenario::default()
    }
}

/// Re-planning brings the actual ZMP of experiment 1 from about 0.2 m off plan to within 10 mm (measured:
/// 194.6 → 3.09 mm in 10 runs); the shipped correction gives the best run's error again, bit for bit; the log
/// holds every run and stops once the best is [`STALL_RUNS`] runs old.
#[test]
fn replanning_brings_experiment_1_within_10_mm_of_plan() {
    let sc = experiment(1);
    let mut heard = Vec::new();
    let (planned, r) =
        replan(&sc, Scheme::Sequential, 20, 5e-4, |k, e| heard.push((k, e))).unwrap();
    assert_eq!(heard.len(), r.zmp_error_max_m.len());
    assert!(heard.iter().enumerate().all(|(i, (k, _))| *k == i + 1));
    let (first, best) = (r.zmp_error_max_m[0], r.best());
    assert!(first > 0.1, "the plan as given is {first} m off");
    assert!(best <= 0.010, "re-planned: {best} m off plan");
    let best_run = r.zmp_error_max_m.iter().position(|e| *e == best).unwrap();
    assert!(r.zmp_error_max_m.len() <= best_run + 1 + STALL_RUNS);
    assert!(!r.converged && r.tolerance_m == 5e-4);
    let again = worst(&zmp_errors(&planned, Scheme::Sequential).unwrap());
    assert_eq!(again.to_bits(), best.to_bits(), "{again} vs {best}");
    // the correction is what moved it: the scenario as given is as far off as the first run
    let given = worst(&zmp_errors(&sc, Scheme::Sequential).unwrap());
    assert_eq!(given.to_bits(), first.to_bits());
}

/// A run of `runs = 1` is the plan as given: nothing re-planned, no correction added.
#[test]
fn one_run_changes_nothing() {
    let sc = experiment(3);
    let (planned, r) = replan(&sc, Scheme::Jacobi, 1, 5e-4, |_, _| {}).unwrap();
    assert_eq!(r.zmp_error_max_m.len(), 1);
    assert!(planned.zmp_correction.is_none());
}

/// The two couplings differ only by where the one-step lag sits; both record every communication point after
/// the start, and a variable that does not exist is refused with its name.
#[test]
fn both_couplings_record_every_point_and_unknown_names_are_refused() {
    let spec = experiment(1).check().unwrap();
    let n = (spec.stop_time / spec.step).round() as usize;
    for scheme in [Scheme::Sequential, Scheme::Jacobi] {
        let rec = simulate(&spec, scheme, &[("gait", "zmp.actual.x"), ("left", "q[2]")]).unwrap();
        assert_eq!(rec.time.len(), n);
        assert!((rec.time[0] - spec.step).abs() < 1e-15);
        assert!(rec
            .column("left.q[2]")
            .unwrap()
            .iter()
            .all(|q| q.is_finite()));
    }
    let e = simulate(&spec, Scheme::Sequential, &[("gait", "no_such_output")]).unwrap_err();
    assert!(e.to_string().contains("no_such_output"), "{e}");
    let e = simulate(&spec, Scheme::Sequential, &[("torso", "q[1]")]).unwrap_err();
    assert!(e.to_string().contains("torso"), "{e}");
}
