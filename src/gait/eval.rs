//! A solved gait evaluated at any instant with loads on the trunk: what the BipedGait FMU runs.
//!
//! [`SolvedGait::solve`] plans and solves once — stages 1–3 of [`simulate`](super::simulate) on its sample grid,
//! for the robot with the *expected* payload at the shoulders — and [`SolvedGait::at`] gives every stage-4 output
//! at any time:
//!
//! - legs and hip exactly from the plan and the leg IK at that time;
//! - the trunk angles and rates by quintic Hermite interpolation of the solved samples (exact at the grid
//!   points), the trunk accelerations from the trunk equation (3.5) at that state, so the planned trunk motion
//!   keeps the desired ZMP of the expected load at every instant, not only at the samples;
//! - the *actual* loads: the wrenches the arms exert at the shoulders act on the bare robot's trunk; the ground
//!   reaction is the inertial wrench of the bare robot minus those, its ZMP is the actual ZMP, and that is what
//!   the feet share by (4.2) and what the joint torques carry. With the expected payload hanging still, actual
//!   and planned ZMP coincide.
//!
//! A periodic plan (one two-step cycle) repeats for ever: cycle k is the base cycle carried by the k-th power of
//! the cycle's displacement (the planar forward, lateral and turn of the footprints over one cycle). That is exact
//! because gravity is normal to the ground whenever a periodic gait turns (a turning gait on a slope is refused by
//! [`GaitPlan::cyclic`]); on a slope the displacement is a pure translation along it. A walk from standing to
//! standing holds its last pose, at rest, after its end: the rest-to-rest trunk solution ends with zero rates
//! but not with zero accelerations (the trunk equation is unstable, so only the rates can be prescribed at both
//! ends), and the acceleration (3.5) still asks for there drops to zero, so trunk torques and shoulder
//! accelerations step once at the end. The step shrinks as the final standing phase grows (the deviation from
//! static balance decays along it); e.g. experiment 1, 4 steps, 28 kg expected at 0.46 m: T1 torque 72 → 84 N·m
//! with 0.5 s of standing, 53 → 56 N·m with 2 s.

use super::error::Result;
use super::plan::{Boundary, FrameState, GaitPlan};
use super::robot::BipedRobot;
use super::{known_at, sample_with, solve_stages_1_to_3, trunk, GaitSample, Hulls};
use crate::dynamics::Wrench;
use crate::kinematics::Pose;
use nalgebra::{Matrix3, Point3, Vector2, Vector3};

/// Relative time tolerance at the end of a walk from standing to standing: a host that accumulates its
/// communication steps (`t += h`) reaches the stop time a few hundred ulps late, which must not count as after
/// the end (where the trunk's accelerations drop to zero).
const END_TOLERANCE: f64 = 1e-9;

/// Force (N) and moment about the shoulder (N·m) that an arm exerts on the trunk, in the shoulder frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShoulderLoad {
    /// Force (N).
    pub force: Vector3<f64>,
    /// Moment about the shoulder point (N·m).
    pub moment: Vector3<f64>,
}

/// Everything at one instant.
#[derive(Clone, Debug)]
pub struct Snapshot {
    /// Stage-4 outputs with the actual loads (`zmp` = actual ZMP, `zmp_plan` = desired ZMP; `zmp_margin` is
    /// the margin of the desired ZMP as in [`GaitSample`]).
    pub sample: GaitSample,
    /// Signed distance of the actual ZMP to the support-polygon boundary (m, positive inside).
    pub actual_margin: f64,
    /// Shoulder frames [left, right] (world frame; axes = the trunk's upright axes, see
    /// [`BipedRobot::shoulders`]).
    pub shoulders: [FrameState; 2],
    /// Gravitational acceleration (m/s²), world frame.
    pub gravity: Vector3<f64>,
}

impl Snapshot {
    /// Specific force of shoulder `s` in its own frame: $R^T(a - g)$ (m/s²), what an accelerometer there reads.
    pub fn specific_force(&self, s: usize) -> Vector3<f64> {
        let f = &self.shoulders[s];
        f.pose.rotation.inverse() * (f.a - self.gravity)
    }
}

/// A gait solved once and evaluated at any time.
#[derive(Clone, Debug)]
pub struct SolvedGait {
    robot: BipedRobot,
    planning: BipedRobot,
    plan: GaitPlan,
    gravity: Vector3<f64>,
    h: f64,
    /// Trunk angles and rates at the samples.
    trunk: Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)>,
    /// Displacement of one cycle (periodic plans).
    cycle: Option<Pose>,
    /// Boundary residual of the trunk solution.
    pub trunk_residual: f64,
    /// Newton iterations of the trunk solution.
    pub trunk_iterations: usize,
}

/// The k-th power of a rigid displacement by repeated squaring (k ≥ 0).
fn power(d: &Pose, mut k: u64) -> Pose {
    let (mut result, mut base) = (Pose::identity(), *d);
    while k > 0 {
        if k & 1 == 1 {
            result *= base;
        }
        base *= base;
        k >>= 1;
    }
    result
}

fn move_frame(d: &Pose, f: &FrameState) -> FrameState {
    let r = d.rotation;
    FrameState {
        pose: d * f.pose,
        v: r * f.v,
        w: r * f.w,
        a: r * f.a,
        dw: r * f.dw,
    }
}

fn move_xy(d: &Pose, (x, y): (f64, f64)) -> (f64, f64) {
    let p = d * Point3::new(x, y, 0.0);
    (p.x, p.y)
}

/// Quintic Hermite interpolation on `[0, 1]` with end values, rates and accelerations (rates scaled by `h`):
/// value, rate and acceleration at `s`.
fn hermite5(
    s: f64,
    h: f64,
    a: &(Vector2<f64>, Vector2<f64>, Vector2<f64>),
    b: &(Vector2<f64>, Vector2<f64>, Vector2<f64>),
) -> (Vector2<f64>, Vector2<f64>) {
    let (s2, s3, s4, s5) = (s * s, s * s * s, s.powi(4), s.powi(5));
    let h0 = [
        1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
        -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
    ];
    let h1 = [
        s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
        1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
    ];
    let h2 = [
        0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
        0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
    ];
    let h3 = [
        10.0 * s3 - 15.0 * s4 + 6.0 * s5,
        30.0 * s2 - 60.0 * s3 + 30.0 * s4,
    ];
    let h4 = [
        -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
        -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
    ];
    let h5 = [
        0.5 * (s3 - 2.0 * s4 + s5),
        0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
    ];
    let comb = |k: usize| {
        h0[k] * a.0
            + h1[k] * h * a.1
            + h2[k] * h * h * a.2
            + h3[k] * b.0
            + h4[k] * h * b.1
            + h5[k] * h * h * b.2
    };
    (comb(0), comb(1) / h)
}

impl SolvedGait {
    /// Solves `plan` on `robot` at sample spacing `dt`, the trunk planned for `expected_mass` kg carried rigidly
    /// by the arms, half on each side, centred at `offset` from each shoulder in its frame (see
    /// [`BipedRobot::with_shoulder_loads`]).
    pub fn solve(
        robot: &BipedRobot,
        plan: GaitPlan,
        dt: f64,
        expected_mass: f64,
        offset: Vector3<f64>,
    ) -> Result<Self> {
        Self::solve_with_inertia(robot, plan, dt, expected_mass, offset, &Matrix3::zeros())
    }

    /// [`SolvedGait::solve`] with each side's expected load a rigid body of inertia `inertia_each` about its
    /// centre (kg·m², left shoulder frame; see [`BipedRobot::with_shoulder_bodies`]).
    pub fn solve_with_inertia(
        robot: &BipedRobot,
        plan: GaitPlan,
        dt: f64,
        expected_mass: f64,
        offset: Vector3<f64>,
        inertia_each: &Matrix3<f64>,
    ) -> Result<Self> {
        let planning = robot.with_shoulder_bodies(0.5 * expected_mass, offset, inertia_each)?;
        // stages 1–3 only: the trunk states are all that is kept (stage 4 runs at every `at`)
        let solved = solve_stages_1_to_3(&planning, &plan, dt, false)?;
        let sol = &solved.sol;
        let trunk = sol
            .states
            .iter()
            .zip(&sol.accelerations)
            .map(|(x, a)| (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]), *a))
            .collect();
        let cycle = (plan.boundary == Boundary::Periodic).then(|| {
            let (a, b) = (plan.at(0.0).left.pose, plan.at(plan.duration()).left.pose);
            b * a.inverse()
        });
        let (gravity, h) = (solved.gravity, solved.h);
        let (trunk_residual, trunk_iterations) = (sol.boundary_residual, sol.iterations);
        solved.recycle();
        Ok(Self {
            robot: robot.clone(),
            planning,
            gravity,
            h,
            trunk,
            cycle,
            plan,
            trunk_residual,
            trunk_iterations,
        })
    }

    /// The plan (one cycle for a periodic gait).
    pub fn plan(&self) -> &GaitPlan {
        &self.plan
    }

    /// The robot the loads act on (without the expected payload).
    pub fn robot(&self) -> &BipedRobot {
        &self.robot
    }

    /// Whether the gait repeats for ever.
    pub fn is_periodic(&self) -> bool {
        self.cycle.is_some()
    }

    /// Sample spacing of the solution (s).
    pub fn sample_spacing(&self) -> f64 {
        self.h
    }

    /// Trunk angles, rates and accelerations of the planned motion at time `tb` of the base plan (clamped to it).
    fn trunk_state(
        &self,
        tb: f64,
        ctx: &trunk::TrunkContext,
    ) -> Result<(Vector2<f64>, Vector2<f64>, Vector2<f64>)> {
        let n = self.trunk.len() - 1;
        let x = (tb / self.h).clamp(0.0, n as f64);
        let i = (x.floor() as usize).min(n - 1);
        let s = x - i as f64;
        let (q, qd) = if s == 0.0 {
            (self.trunk[i].0, self.trunk[i].1)
        } else {
            hermite5(s, self.h, &self.trunk[i], &self.trunk[i + 1])
        };
        let qdd = trunk::trunk_qdd(&self.planning.trunk, ctx, &self.gravity, &q, &qd)?;
        Ok((q, qd, qdd))
    }

    /// Every output at time `t` (s) with the arms' loads `loads` [left, right].
    pub fn at(&self, t: f64, loads: &[ShoulderLoad; 2]) -> Result<Snapshot> {
        let duration = self.plan.duration();
        let (tb, moved, after_end) = match &self.cycle {
            Some(d) => {
                let k = (t / duration).floor().max(0.0);
                let tb = (t - k * duration).clamp(0.0, duration);
                (tb, (k > 0.0).then(|| power(d, k as u64)), false)
            }
            // a communication point a rounding past the end (a host that accumulates its steps) is the end
            None => (
                t.clamp(0.0, duration),
                None,
                t > duration + END_TOLERANCE * duration.max(1.0),
            ),
        };
        let known = known_at(&self.robot, &self.plan, &self.gravity, tb)?;
        let (q, qd, qdd) = if after_end {
            (
                self.trunk[self.trunk.len() - 1].0,
                Vector2::zeros(),
                Vector2::zeros(),
            )
        } else {
            self.trunk_state(tb, &known.ctx())?
        };
        let tm = trunk::trunk_motion(&self.robot.trunk, &known.inst.hip, &q, &qd, &qdd);
        let t2 = &tm.links[1];
        let t2_frame = FrameState {
            pose: tm.frames[1],
            v: t2.v_origin,
            w: t2.w,
            a: t2.a_origin,
            dw: t2.dw,
        };
        let shoulders = self.robot.shoulders.map(|s| t2_frame.then(&s));
        let mut on_trunk = Wrench::ZERO;
        for (f, l) in shoulders.iter().zip(loads) {
            let r = f.pose.rotation;
            on_trunk += Wrench::at_point(
                r * l.force,
                &Point3::from(f.pose.translation.vector),
                r * l.moment,
            );
        }
        let mut hulls = Hulls::default();
        let mut sample = sample_with(
            &self.robot,
            &self.plan,
            &self.gravity,
            &known,
            [q, qd, qdd],
            &tm,
            &[Wrench::ZERO, on_trunk],
            &mut hulls,
        );
        let actual_margin = hulls.support_margin(sample.zmp.0, sample.zmp.1);
        sample.t = t;
        let mut shoulders = shoulders;
        if let Some(d) = moved {
            let r = d.rotation;
            let s = &mut sample;
            s.hip = move_frame(&d, &s.hip);
            s.left_foot = move_frame(&d, &s.left_foot);
            s.right_foot = move_frame(&d, &s.right_foot);
            s.zmp_plan = move_xy(&d, s.zmp_plan);
            s.zmp = move_xy(&d, s.zmp);
            s.foot_contact = s.foot_contact.map(|c| c.moved(|p| move_xy(&d, p)));
            for w in [&mut s.left_wrench, &mut s.right_wrench] {
                *w = (r * w.0, r * w.1);
            }
            let f = r * s.ground.force;
            s.ground = Wrench {
                force: f,
                moment: r * s.ground.moment + d.translation.vector.cross(&f),
            };
            shoulders = shoulders.map(|f| move_frame(&d, &f));
        }
        let snap = Snapshot {
            sample,
            actual_margin,
            shoulders,
            gravity: self.gravity,
        };
        Ok(snap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_quintics() {
        // p(τ) = 1 + 2τ − τ² + 0.5τ³ − 0.25τ⁴ + 0.1τ⁵ on [0, h]
        let h = 0.3;
        let p =
            |t: f64| 1.0 + 2.0 * t - t * t + 0.5 * t.powi(3) - 0.25 * t.powi(4) + 0.1 * t.powi(5);
        let v = |t: f64| 2.0 - 2.0 * t + 1.5 * t * t - t.powi(3) + 0.5 * t.powi(4);
        let a = |t: f64| -2.0 + 3.0 * t - 3.0 * t * t + 2.0 * t.powi(3);
        let end = |t: f64| {
            (
                Vector2::new(p(t), 0.0),
                Vector2::new(v(t), 0.0),
                Vector2::new(a(t), 0.0),
            )
        };
        for s in [0.0, 0.17, 0.5, 0.93, 1.0] {
            let (q, qd) = hermite5(s, h, &end(0.0), &end(h));
            assert!((q.x - p(s * h)).abs() < 1e-14, "{s}");
            assert!((qd.x - v(s * h)).abs() < 1e-13, "{s}");
        }
    }

    #[test]
    fn powers_compose() {
        let d = Pose::from_parts(
            nalgebra::Translation3::new(0.8, 0.05, 0.0),
            nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.1),
        );
        let mut slow = Pose::identity();
        for k in 0..40u64 {
            assert!((power(&d, k).to_homogeneous() - slow.to_homogeneous()).norm() < 1e-12);
            slow *= d;
        }
    }
}
