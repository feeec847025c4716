//! Re-planning the trunk of the walking system against its arms (the system of [`super::system`]: BipedGait of
//! Kim & Kim with two KubirArm arms of Lim (2007) holding a payload).
//!
//! The trunk plan of Kim & Kim's (3.5)/(3.6) places the ZMP where the walk wants it for the loads it models:
//! the legs, the trunk, and each arm with its payload as a rigid body at the shoulder. The real arms are
//! servo-compliant: the payload lags and swings, so the wrenches at the shoulders differ from the rigid body's
//! and the actual ZMP leaves the plan. [`replan`] runs the whole system in this process
//! ([`crate::cosim::system::simulate`], coupled as the master that will run the SSP couples it), measures the actual
//! ZMP's error `e(t)` from the desired one and moves the trunk's ZMP target by a correction `c(t)`
//! ([`ZmpCorrection`], shipped with the SSP as BipedGait's `resources/zmp_correction.csv`), until
//! `max_t |e(t)|` is below the tolerance.
//!
//! The plain update `c ← c − e` converges only as fast as the arms' response to a changed trunk motion fades
//! (measured on the fast walks of Table 4: the error falls by a factor 0.5–0.85 per run and stalls). The update
//! here is Anderson's acceleration of that fixed-point iteration (type II, the last [`ANDERSON_DEPTH`] runs):
//! the next correction is the combination of the past updates whose residuals cancel best in the least-squares
//! sense. The best run is kept; every run's error is returned for the log.
use super::StudyError;
use crate::cosim::biped_gait;
use crate::cosim::ssp::{self, Scenario};
use crate::cosim::system::{self, Scheme};
use crate::gait::plan::ZmpCorrection;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Past runs the update combines.
pub const ANDERSON_DEPTH: usize = 5;
/// Runs without a new best after which the re-planning stops (it has stalled).
pub const STALL_RUNS: usize = 4;
/// The actual ZMP's distance from plan (m) below which re-planning stops.
pub const TOLERANCE: f64 = 5e-4;

/// The convergence of a re-planning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replan {
    /// How the in-process runs were coupled (as the master that runs the SSP couples it).
    pub scheme: Scheme,
    /// Largest distance of the actual ZMP from the desired one in each in-process run (m), from the first
    /// judged step on; the first run has the plan as given, the best one is shipped.
    pub zmp_error_max_m: Vec<f64>,
    /// The best run is at or below the tolerance.
    pub converged: bool,
    /// The tolerance (m).
    pub tolerance_m: f64,
    /// The same figure in the external master's run of the shipped plan, when there was one (m).
    pub master_zmp_error_max_m: Option<f64>,
}

impl Replan {
    /// The error of the best run (m).
    pub fn best(&self) -> f64 {
        self.zmp_error_max_m
            .iter()
            .fold(f64::INFINITY, |m, e| m.min(*e))
    }
}

/// The actual ZMP's error from the desired one (time, dx, dy) of `scenario` run in this process, at every
/// communication point a system run judges: under [`Scheme::Jacobi`] not the first, where the gait has stepped
/// on the arms' outputs of initialisation (what [`super::system`] leaves out of a libcosim run too).
pub fn zmp_errors(scenario: &Scenario, scheme: Scheme) -> Result<Vec<(f64, f64, f64)>, StudyError> {
    let spec = scenario.check()?;
    let v = biped_gait::vars();
    let names = [
        v.zmp_actual[0].name(),
        v.zmp_actual[1].name(),
        v.zmp_planned[0].name(),
        v.zmp_planned[1].name(),
    ];
    let rec = system::simulate(&spec, scheme, &names.map(|n| (ssp::GAIT, n)))?;
    let c = &rec.columns;
    let first = usize::from(scheme == Scheme::Jacobi);
    Ok((first..rec.time.len())
        .map(|i| (rec.time[i], c[0][i] - c[2][i], c[1][i] - c[3][i]))
        .collect())
}

/// The largest distance (m) of the errors `(time, dx, dy)`.
pub fn zmp_error_max(e: &[(f64, f64, f64)]) -> f64 {
    e.iter().fold(0.0f64, |m, r| m.max(r.1.hypot(r.2)))
}

/// The correction with the values `x` (x0, y0, x1, y1, …) at the times `t`; the start of the walk takes the
/// first sample's value.
fn correction(t: &[f64], x: &DVector<f64>) -> ZmpCorrection {
    let mut tt = Vec::with_capacity(t.len() + 1);
    let mut offset = Vec::with_capacity(t.len() + 1);
    if t.first().is_some_and(|t0| *t0 > 0.0) {
        tt.push(0.0);
        offset.push((x[0], x[1]));
    }
    for (i, ti) in t.iter().enumerate() {
        tt.push(*ti);
        offset.push((x[2 * i], x[2 * i + 1]));
    }
    ZmpCorrection { t: tt, offset }
}

/// Re-plans `scenario`'s trunk in up to `runs` system runs coupled by `scheme` (the first with its plan as
/// given) until the actual ZMP stays within `tolerance` (m) of the desired one, or [`STALL_RUNS`] runs bring no
/// new best. Returns the scenario with the best correction found and the convergence. `progress` hears of every
/// run: (run number, its largest error in m).
pub fn replan(
    scenario: &Scenario,
    scheme: Scheme,
    runs: usize,
    tolerance: f64,
    mut progress: impl FnMut(usize, f64),
) -> Result<(Scenario, Replan), StudyError> {
    let mut sc = scenario.clone();
    // the start: the scenario's own correction, if any
    let e0 = zmp_errors(&sc, scheme)?;
    let t: Vec<f64> = e0.iter().map(|r| r.0).collect();
    let n = 2 * t.len();
    let mut x = DVector::from_fn(n, |k, _| {
        let c = sc
            .zmp_correction
            .as_ref()
            .map_or((0.0, 0.0), |c| c.at(t[k / 2]));
        if k % 2 == 0 {
            c.0
        } else {
            c.1
        }
    });
    let residual = |e: &[(f64, f64, f64)]| {
        // f = g(x) − x = −e (the plain update's step)
        DVector::from_fn(n, |k, _| {
            let r = e.get(k / 2).map_or((0.0, 0.0), |r| (r.1, r.2));
            -if k % 2 == 0 { r.0 } else { r.1 }
        })
    };
    let mut errors = vec![zmp_error_max(&e0)];
    progress(1, errors[0]);
    let (mut best_x, mut best, mut best_run) = (x.clone(), errors[0], 0);
    let best_was_given = sc.zmp_correction.clone();
    let mut f = residual(&e0);
    let mut hist_x: Vec<DVector<f64>> = Vec::new();
    let mut hist_f: Vec<DVector<f64>> = Vec::new();
    while errors.len() < runs && best > tolerance && errors.len() - 1 - best_run < STALL_RUNS {
        hist_x.push(x.clone());
        hist_f.push(f.clone());
        if hist_x.len() > ANDERSON_DEPTH + 1 {
            hist_x.remove(0);
            hist_f.remove(0);
        }
        let m = hist_x.len() - 1;
        // x_{k+1} = x_k + f_k − (ΔX + ΔF) γ,  γ = argmin |f_k − ΔF γ|
        let mut next = &x + &f;
        if m > 0 {
            let df = DMatrix::from_fn(n, m, |i, j| hist_f[j + 1][i] - hist_f[j][i]);
            let dx = DMatrix::from_fn(n, m, |i, j| hist_x[j + 1][i] - hist_x[j][i]);
            if let Ok(gamma) = df.clone().svd(true, true).solve(&f, 1e-10) {
                next -= (dx + df) * gamma;
            }
        }
        x = next;
        sc.zmp_correction = Some(correction(&t, &x));
        let e = zmp_errors(&sc, scheme)?;
        let w = zmp_error_max(&e);
        errors.push(w);
        progress(errors.len(), w);
        if w < best {
            (best, best_x, best_run) = (w, x.clone(), errors.len() - 1);
        }
        f = residual(&e);
    }
    sc.zmp_correction = if best_run == 0 {
        best_was_given
    } else {
        Some(correction(&t, &best_x))
    };
    Ok((
        sc,
        Replan {
            scheme,
            zmp_error_max_m: errors,
            converged: best <= tolerance,
            tolerance_m: tolerance,
            master_zmp_error_max_m: None,
        },
    ))
}
