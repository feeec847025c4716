//! The trunk motion of seed 000 §3: the ZMP equation (3.1) written for the two trunk joints (3.2)–(3.5) and
//! the boundary-value problem with the periodic condition (3.6), solved without linearisation.
//!
//! At each instant the prescribed motion of the legs and the hip gives a known wrench
//! $W_k = \sum_{\text{legs, hip}}\big(m(\ddot r - g),\ r\times m(\ddot r-g) + \dot{(I\omega)}\big)$; the trunk adds
//! $W_T(q_T,\dot q_T,\ddot q_T)$, affine in $\ddot q_T$. The ZMP condition — zero horizontal moment of
//! $W_k+W_T$ about the desired ZMP $p(t)$ — is the pair of equations $K_1(q_T)\ddot q_T + K_2(q_T,\dot q_T) = \phi$
//! of (3.5); $K_1$ and the right side are evaluated exactly from three trunk motions (at $\ddot q_T = 0, e_1, e_2$),
//! so the ODE keeps all its nonlinear terms.
//!
//! The ODE is integrated by classical RK4 on the sampling grid; the boundary-value problem is solved by multiple
//! shooting (one shooting segment per walking segment, since the trunk equation is unstable forward in time)
//! with Newton's method and a finite-difference Jacobian of each segment's flow.

use super::error::{GaitError, Result};
use crate::dynamics::{ChainDynamics, ChainMotion, Wrench};
use crate::gait::plan::FrameState;
use nalgebra::{DMatrix, DVector, Matrix2, Point3, Vector2, Vector3, Vector4};

/// What the trunk equation needs at one instant.
#[derive(Clone, Copy, Debug)]
pub struct TrunkContext {
    /// Time (s).
    pub t: f64,
    /// Hip frame (TB) motion.
    pub hip: FrameState,
    /// Known wrench of legs and hip (about the world origin) under the gravity it was computed with.
    pub known: Wrench,
    /// Mass of legs and hip (kg) and its first moment Σ m c (kg·m), to re-weigh `known` under another
    /// gravity ([`TrunkContext::with_gravity`]).
    pub mass: (f64, Vector3<f64>),
    /// Desired ZMP on the ground (m).
    pub zmp: (f64, f64),
}

impl TrunkContext {
    /// The same instant with the known wrench under gravity `to` instead of `from`: the weight wrench
    /// $(-m g,\ -\sum m c \times g)$ is linear in $g$.
    pub fn with_gravity(&self, from: &Vector3<f64>, to: &Vector3<f64>) -> TrunkContext {
        let dg = to - from;
        let (m, h) = self.mass;
        let mut c = *self;
        c.known.force -= m * dg;
        c.known.moment -= h.cross(&dg);
        c
    }
}

/// Horizontal moment about the ZMP point.
#[inline]
fn zmp_residual(w: &Wrench, zmp: (f64, f64)) -> Vector2<f64> {
    let m = w.moment_about(&Point3::new(zmp.0, zmp.1, 0.0));
    Vector2::new(m.x, m.y)
}

/// Motion of the trunk part carried by the hip frame `hip` (TB); the chain's base pose is {T0} in TB.
pub fn trunk_motion(
    trunk: &ChainDynamics<2>,
    hip: &FrameState,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    qdd: &Vector2<f64>,
) -> ChainMotion<2> {
    let t0 = hip.then(&trunk.chain.base);
    trunk.motion_from(&t0.pose, q, qd, qdd, &t0.base_motion())
}

/// Trunk accelerations that keep the ZMP on plan, from (3.5).
pub fn trunk_qdd(
    trunk: &ChainDynamics<2>,
    ctx: &TrunkContext,
    gravity: &Vector3<f64>,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
) -> Result<Vector2<f64>> {
    let eval = |qdd: Vector2<f64>| {
        let m = trunk_motion(trunk, &ctx.hip, q, qd, &qdd);
        zmp_residual(
            &(ctx.known + trunk.total_inertial_wrench(&m, gravity)),
            ctx.zmp,
        )
    };
    let r0 = eval(Vector2::zeros());
    let k1 = Matrix2::from_columns(&[
        eval(Vector2::new(1.0, 0.0)) - r0,
        eval(Vector2::new(0.0, 1.0)) - r0,
    ]);
    let det = k1.determinant();
    let scale = k1.norm_squared();
    if det.is_nan() || det.abs() <= 1e-10 * scale || !det.is_finite() {
        return Err(GaitError::TrunkSingular { time: ctx.t, det });
    }
    Ok(-(k1.try_inverse().expect("det checked") * r0))
}

/// Trunk state (q1, q2, q̇1, q̇2).
pub type TrunkState = Vector4<f64>;

fn deriv(
    trunk: &ChainDynamics<2>,
    ctx: &TrunkContext,
    g: &Vector3<f64>,
    x: &TrunkState,
) -> Result<TrunkState> {
    let q = Vector2::new(x[0], x[1]);
    let qd = Vector2::new(x[2], x[3]);
    let qdd = trunk_qdd(trunk, ctx, g, &q, &qd)?;
    Ok(TrunkState::new(qd.x, qd.y, qdd.x, qdd.y))
}

#[allow(clippy::too_many_arguments)]
/// Integrates the trunk ODE by RK4 from sample `i0` to `i1` on a grid of contexts at half-sample spacing
/// (`ctx[2i]` at sample i, `ctx[2i+1]` halfway), storing every sample's state in `out` when given.
pub fn integrate(
    trunk: &ChainDynamics<2>,
    ctx: &[TrunkContext],
    g: &Vector3<f64>,
    h: f64,
    i0: usize,
    i1: usize,
    x0: TrunkState,
    mut out: Option<&mut Vec<TrunkState>>,
) -> Result<TrunkState> {
    let mut x = x0;
    if let Some(o) = out.as_deref_mut() {
        o.push(x);
    }
    for i in i0..i1 {
        let (c0, cm, c1) = (&ctx[2 * i], &ctx[2 * i + 1], &ctx[2 * i + 2]);
        let k1 = deriv(trunk, c0, g, &x)?;
        let k2 = deriv(trunk, cm, g, &(x + 0.5 * h * k1))?;
        let k3 = deriv(trunk, cm, g, &(x + 0.5 * h * k2))?;
        let k4 = deriv(trunk, c1, g, &(x + h * k3))?;
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if !x.iter().all(|v| v.is_finite()) || x[0].abs() > 1e3 || x[1].abs() > 1e3 {
            return Err(GaitError::TrunkNoConvergence {
                residual: f64::INFINITY,
                iterations: 0,
            });
        }
        if let Some(o) = out.as_deref_mut() {
            o.push(x);
        }
    }
    Ok(x)
}

/// Boundary conditions of the trunk BVP.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrunkBoundary {
    /// x(T) = x(0).
    Periodic,
    /// q̇(0) = q̇(T) = 0.
    RestToRest,
}

/// Solution of the trunk BVP.
#[derive(Clone, Debug)]
pub struct TrunkSolution {
    /// State at every sample.
    pub states: Vec<TrunkState>,
    /// Newton iterations.
    pub iterations: usize,
    /// Norm of the boundary residual: |x(T) − x(0)| (periodic) or |(q̇(0), q̇(T))| (rest to rest).
    pub boundary_residual: f64,
    /// Converged shooting-node states (an initial guess for a neighbouring problem).
    pub nodes: DVector<f64>,
}

#[allow(clippy::too_many_arguments)]
/// Solves the trunk BVP on the sample grid with shooting segments starting at `seg_starts` (sample indices,
/// first 0) and the last sample `n`.
pub fn solve_bvp(
    trunk: &ChainDynamics<2>,
    ctx: &[TrunkContext],
    g: &Vector3<f64>,
    h: f64,
    seg_starts: &[usize],
    n: usize,
    boundary: TrunkBoundary,
    initial: Option<&DVector<f64>>,
) -> Result<TrunkSolution> {
    let s = seg_starts.len();
    let mut ends: Vec<usize> = seg_starts[1..].to_vec();
    ends.push(n);
    let blocks = match boundary {
        TrunkBoundary::Periodic => s,
        TrunkBoundary::RestToRest => s + 1,
    };
    let dim = 4 * blocks;
    let mut x = match initial {
        Some(x0) => {
            assert_eq!(
                x0.len(),
                dim,
                "initial guess has {} values, expected {dim}",
                x0.len()
            );
            x0.clone()
        }
        None => DVector::<f64>::zeros(dim),
    };
    let block = |x: &DVector<f64>, k: usize| -> TrunkState {
        let k = if boundary == TrunkBoundary::Periodic {
            k % s
        } else {
            k
        };
        TrunkState::new(x[4 * k], x[4 * k + 1], x[4 * k + 2], x[4 * k + 3])
    };
    let residual = |x: &DVector<f64>, jac: Option<&mut DMatrix<f64>>| -> Result<DVector<f64>> {
        let mut r = DVector::<f64>::zeros(dim);
        let mut jac = jac;
        for k in 0..s {
            let xk = block(x, k);
            let phi = integrate(trunk, ctx, g, h, seg_starts[k], ends[k], xk, None)?;
            let next = block(x, k + 1);
            for c in 0..4 {
                r[4 * k + c] = phi[c] - next[c];
            }
            if let Some(jm) = jac.as_deref_mut() {
                let col0 = 4 * k;
                let next_col = if boundary == TrunkBoundary::Periodic {
                    4 * ((k + 1) % s)
                } else {
                    4 * (k + 1)
                };
                for c in 0..4 {
                    let eps = 1e-7 * (1.0 + xk[c].abs());
                    let mut xp = xk;
                    xp[c] += eps;
                    let pp = integrate(trunk, ctx, g, h, seg_starts[k], ends[k], xp, None)?;
                    for rr in 0..4 {
                        jm[(4 * k + rr, col0 + c)] += (pp[rr] - phi[rr]) / eps;
                    }
                }
                for c in 0..4 {
                    jm[(4 * k + c, next_col + c)] -= 1.0;
                }
            }
        }
        if boundary == TrunkBoundary::RestToRest {
            let (a, b) = (block(x, 0), block(x, s));
            r[4 * s] = a[2];
            r[4 * s + 1] = a[3];
            r[4 * s + 2] = b[2];
            r[4 * s + 3] = b[3];
            if let Some(jm) = jac {
                jm[(4 * s, 2)] = 1.0;
                jm[(4 * s + 1, 3)] = 1.0;
                jm[(4 * s + 2, 4 * s + 2)] = 1.0;
                jm[(4 * s + 3, 4 * s + 3)] = 1.0;
            }
        }
        Ok(r)
    };
    let mut r = residual(&x, None)?;
    let mut iterations = 0;
    let max_iter = 30;
    while r.norm() > 1e-11 {
        if iterations == max_iter {
            return Err(GaitError::TrunkNoConvergence {
                residual: r.norm(),
                iterations,
            });
        }
        iterations += 1;
        let mut jm = DMatrix::<f64>::zeros(dim, dim);
        residual(&x, Some(&mut jm))?;
        let dx = jm.lu().solve(&(-&r)).ok_or(GaitError::TrunkNoConvergence {
            residual: r.norm(),
            iterations,
        })?;
        // damped Newton: halve the step until the residual decreases
        let mut lambda = 1.0;
        loop {
            let xt = &x + lambda * &dx;
            match residual(&xt, None) {
                Ok(rt) if rt.norm() < r.norm() => {
                    x = xt;
                    r = rt;
                    break;
                }
                _ if lambda > 1e-4 => lambda *= 0.5,
                _ => {
                    return Err(GaitError::TrunkNoConvergence {
                        residual: r.norm(),
                        iterations,
                    })
                }
            }
        }
    }
    let mut states = Vec::with_capacity(n + 1);
    for k in 0..s {
        let mut part = Vec::new();
        integrate(
            trunk,
            ctx,
            g,
            h,
            seg_starts[k],
            ends[k],
            block(&x, k),
            Some(&mut part),
        )?;
        if k + 1 < s {
            part.pop();
        }
        states.extend(part);
    }
    let boundary_residual = match boundary {
        TrunkBoundary::Periodic => (states[n] - states[0]).norm(),
        TrunkBoundary::RestToRest => {
            Vector4::new(states[0][2], states[0][3], states[n][2], states[n][3]).norm()
        }
    };
    Ok(TrunkSolution {
        states,
        iterations,
        boundary_residual,
        nodes: x,
    })
}
