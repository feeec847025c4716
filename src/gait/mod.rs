//! Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped walking robot": biped
//! gait from ten walking parameters, the trunk motion that keeps the ZMP on plan, and the joint torques — the four stages of the paper's algorithm (sec. 5):
//!
//! 1. [`plan`]: base-frame trajectories of both feet and the hip, eqs. (2.4)–(2.10), contact state, desired ZMP;
//! 2. [`ik`]: leg inverse kinematics with rates and accelerations, (2.1)–(2.3);
//! 3. [`trunk`]: the trunk equation (3.5) with the boundary condition (3.6);
//! 4. [`simulate`]: ground reaction reduced to the ZMP (4.1), distributed to the feet (4.2), joint torques by
//!    Newton–Euler recursions (4.3)–(4.4).
//!
//! Gravity (IN-6) is carried as the gravitational acceleration vector and included everywhere consistently:
//! $F_{ZMP} = \sum m(\ddot r - g)$. On the slope (G-23) the inertial frame lies in the slope surface, z normal to
//! it, and the robot walks uphill along +x: $g = (-|g|\sin g_\theta,\ 0,\ -|g|\cos g_\theta)$.
//!
//! Joint torques: each leg's from its foot side (foot wrench known from (4.2)), which equals (4.3)–(4.4) from the
//! hip side because the two foot wrenches sum to the whole robot's inertial wrench; the trunk's by Newton–Euler
//! from its tip. All are the generalised forces of the model's q (the torque of link i−1 on link i about
//! $z_{i-1}$).

pub mod config;
pub mod contact;
pub mod error;
pub mod eval;
pub mod ik;
pub mod jet;
pub mod par;
pub mod params;
pub mod plan;
mod reuse;
pub mod robot;
pub mod trunk;

pub use error::{GaitError, Result};
pub use params::{experiment, WalkingParams};
pub use plan::{Boundary, GaitPlan, ZmpDesign};
pub use robot::{BipedRobot, Side};

use crate::dynamics::Wrench;
use nalgebra::{Point3, Vector2, Vector3};
use plan::{FrameState, Phase};
use trunk::{TrunkBoundary, TrunkContext};

/// One output sample.
#[derive(Clone, Copy, Debug)]
pub struct GaitSample {
    /// Time (s).
    pub t: f64,
    /// Hip frame (TB) motion, world frame.
    pub hip: FrameState,
    /// Left foot base frame (LB).
    pub left_foot: FrameState,
    /// Right foot base frame (RB).
    pub right_foot: FrameState,
    /// Joint angles `L1…L6, R1…R6, T1, T2` (rad).
    pub q: [f64; 14],
    /// Joint rates (rad/s).
    pub qd: [f64; 14],
    /// Joint accelerations (rad/s²).
    pub qdd: [f64; 14],
    /// Joint torques (N·m).
    pub tau: [f64; 14],
    /// Desired ZMP (m).
    pub zmp_plan: (f64, f64),
    /// ZMP of the computed motion, from the whole-body wrench (m).
    pub zmp: (f64, f64),
    /// Supporting foot (`None` while standing).
    pub support: Option<Side>,
    /// Phase of the swing foot.
    pub phase: Phase,
    /// Contact coefficients (K_L, K_R).
    pub contact: (f64, f64),
    /// Ground wrench on the left foot: force (N) and moment about the LB origin (N·m), world frame.
    pub left_wrench: FootLoad,
    /// Ground wrench on the right foot, about the RB origin.
    pub right_wrench: FootLoad,
    /// Signed distance of the desired ZMP to the support-polygon boundary (m, positive inside).
    pub zmp_margin: f64,
    /// The feet's loads judged against the ground [left, right]: normal force, friction needed, centre of
    /// pressure and its margin ([`contact`]).
    pub foot_contact: [contact::FootContact; 2],
    /// Ground reaction on the robot (sum of both feet), world frame about the world origin.
    pub ground: Wrench,
}

/// Result of a gait simulation.
#[derive(Clone, Debug)]
pub struct GaitResult {
    /// The plan.
    pub plan: GaitPlan,
    /// Gravitational acceleration (m/s²), world frame.
    pub gravity: Vector3<f64>,
    /// Samples, uniform in time.
    pub samples: Vec<GaitSample>,
    /// Sample spacing (s).
    pub dt: f64,
    /// Boundary residual of the trunk solution (angles and rates).
    pub trunk_residual: f64,
    /// Newton iterations of the trunk BVP.
    pub trunk_iterations: usize,
}

/// Largest trunk angle accepted (rad): beyond it the planned ZMP is judged not followable.
pub const TRUNK_LIMIT: f64 = 1.2;

/// Steps of the slope continuation of the trunk solve.
pub const CONTINUATION_STEPS: usize = 10;

/// Longest shooting segment of the trunk boundary-value problem (s).
pub const SHOOTING_SPAN: f64 = 0.1;

/// Fewest half-sample points of stages 1–2 (or samples of stage 4) given to a part of their own ([`par`]):
/// about 0.1 ms of work at 1.7 µs a point, several times what handing a part to another thread costs.
const MIN_POINTS_PER_THREAD: usize = 64;

/// What stage 4 needs of one leg at one instant: the joint state, the bodies' inertial wrenches minus weights
/// (about the world origin; foot first, then links 1–6) and the joint axes $z_{i-1}$ through $o_{i-1}$ — a
/// third of the leg's full motion ([`ik::LegState`]), computed without the rest by [`ik::leg_loads_into`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct LegLoads {
    q: nalgebra::SVector<f64, 6>,
    qd: nalgebra::SVector<f64, 6>,
    qdd: nalgebra::SVector<f64, 6>,
    inertial: [Wrench; 7],
    axes: [(Vector3<f64>, Point3<f64>); 6],
}

impl LegLoads {
    const ZERO: LegLoads = LegLoads {
        q: nalgebra::SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        qd: nalgebra::SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        qdd: nalgebra::SVector::<f64, 6>::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        inertial: [Wrench::ZERO; 7],
        axes: [(Vector3::new(0.0, 0.0, 1.0), Point3::new(0.0, 0.0, 0.0)); 6],
    };

    /// Sum of inertial wrenches, foot first (the order of `total_inertial_wrench`).
    fn total_of(inertial: &[Wrench; 7]) -> Wrench {
        inertial[1..].iter().fold(inertial[0], |acc, w| acc + *w)
    }

    /// Joint torques from the foot side with the ground wrench `foot` on the foot and no other external load:
    /// [`crate::dynamics::ChainDynamics::joint_torques_from_base`], operation for operation.
    fn torques_from_foot(&self, foot: &Wrench) -> [f64; 6] {
        let mut tau = [0.0; 6];
        let mut acc = *foot - self.inertial[0];
        for i in 1..=6 {
            let (z, o) = &self.axes[i - 1];
            tau[i - 1] = z.dot(&acc.moment_about(o));
            acc += Wrench::ZERO - self.inertial[i];
        }
        tau
    }
}

/// Stages 1–2 at one instant: what stage 4 needs of both legs, what the trunk equation needs
/// ([`Known::ctx`]) and the plan's instant.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Known {
    legs: [LegLoads; 2],
    /// Known wrench of legs and hip, their mass and first moment, the ZMP the trunk is solved for
    /// ([`TrunkContext`]).
    known: Wrench,
    mass: (f64, Vector3<f64>),
    zmp: (f64, f64),
    inst: plan::Instant,
    /// Whether `known` and `mass` hold stages 1–2 of `inst` (not a placeholder's).
    filled: bool,
    /// Whether `legs` does too (filled only where stage 4 needs them).
    legs_filled: bool,
}

/// Where [`Known::fill`] puts the legs' loads of a point whose loads stage 4 does not keep (the trunk needs only
/// their sum).
pub(crate) type LegScratch = [LegLoads; 2];

pub(crate) fn leg_scratch() -> LegScratch {
    [LegLoads::ZERO; 2]
}

impl Known {
    /// A value to be overwritten by [`Known::fill`] (the plan at its start).
    pub(crate) fn placeholder(plan: &GaitPlan) -> Self {
        Self::placeholder_at(plan.at(0.0))
    }

    /// A value to be overwritten by [`Known::fill`], holding the instant `inst`.
    fn placeholder_at(inst: plan::Instant) -> Self {
        Known {
            legs: [LegLoads::ZERO; 2],
            known: Wrench::ZERO,
            mass: (0.0, Vector3::zeros()),
            zmp: (0.0, 0.0),
            inst,
            filled: false,
            legs_filled: false,
        }
    }

    /// What the trunk equation needs at this instant.
    pub(crate) fn ctx(&self) -> TrunkContext {
        TrunkContext {
            t: self.inst.t,
            hip: self.inst.hip,
            known: self.known,
            mass: self.mass,
            zmp: self.zmp,
        }
    }

    /// Stages 1–2 at time `t`, written in place; the legs' loads for stage 4 (and their joint angles) only
    /// `with_legs`, else in `scratch` (the trunk needs only their sum). When feet and hip are where and as they were at the instant this
    /// value holds (standing), the legs and the known wrench are those of that instant: the same function of
    /// the same inputs, kept rather than computed again.
    pub(crate) fn fill(
        &mut self,
        robot: &BipedRobot,
        plan: &GaitPlan,
        gravity: &Vector3<f64>,
        t: f64,
        with_legs: bool,
        scratch: &mut LegScratch,
    ) -> Result<()> {
        self.fill_at(robot, plan, gravity, plan.at(t), with_legs, scratch)
    }

    /// [`Known::fill`] at the plan's instant `inst` (time `inst.t`).
    fn fill_at(
        &mut self,
        robot: &BipedRobot,
        plan: &GaitPlan,
        gravity: &Vector3<f64>,
        inst: plan::Instant,
        with_legs: bool,
        scratch: &mut LegScratch,
    ) -> Result<()> {
        let t = inst.t;
        let same = self.filled
            && inst.left == self.inst.left
            && inst.right == self.inst.right
            && inst.hip == self.inst.hip;
        self.inst = inst;
        let inst = &self.inst;
        let zmp = match &plan.zmp_correction {
            None => (inst.zmp.0.v, inst.zmp.1.v),
            Some(c) => match c.at(t) {
                // no offset: the desired ZMP itself, bit for bit
                (0.0, 0.0) => (inst.zmp.0.v, inst.zmp.1.v),
                (dx, dy) => (inst.zmp.0.v + dx, inst.zmp.1.v + dy),
            },
        };
        self.zmp = zmp;
        if same && (self.legs_filled || !with_legs) {
            return Ok(());
        }
        self.filled = false;
        self.legs_filled = false;
        let hip_m =
            crate::dynamics::chain_body_motion(&robot.hip, &inst.hip.pose, &inst.hip.base_motion());
        // mass and first moment of legs and hip, for re-weighing under another gravity (hip, left, right)
        let mut mass = (robot.hip.mass, robot.hip.mass * hip_m.com.coords);
        let [l, r] = if with_legs { &mut self.legs } else { scratch };
        // the joint angles only where stage 4 outputs them
        let (left, right) = (&robot.left, &robot.right);
        let tl = ik::leg_loads_into(
            left,
            &inst.left,
            &inst.hip,
            Side::Left,
            t,
            gravity,
            with_legs,
            l,
            &mut mass,
        )?;
        let tr = ik::leg_loads_into(
            right,
            &inst.right,
            &inst.hip,
            Side::Right,
            t,
            gravity,
            with_legs,
            r,
            &mut mass,
        )?;
        let known = tl + tr + crate::dynamics::body_inertial_wrench(&robot.hip, &hip_m, gravity);
        self.known = known;
        self.mass = mass;
        self.filled = true;
        self.legs_filled = with_legs;
        Ok(())
    }
}

/// Stages 1–2 of a walk point by point, as [`simulate`]'s trunk solve runs them: the plan's instant, both legs'
/// loads by [`ik::leg_loads_into`] and the known wrench of legs and hip (their inertial wrenches minus weights,
/// about the world origin) that the trunk equation (3.5) balances.
pub struct KnownWrenches<'a> {
    robot: &'a BipedRobot,
    plan: &'a GaitPlan,
    gravity: Vector3<f64>,
    known: Known,
    scratch: LegScratch,
}

impl<'a> KnownWrenches<'a> {
    /// For `plan` walked by `robot` under gravity `gravity` (m/s², world frame).
    pub fn new(robot: &'a BipedRobot, plan: &'a GaitPlan, gravity: Vector3<f64>) -> Self {
        KnownWrenches {
            robot,
            plan,
            gravity,
            known: Known::placeholder(plan),
            scratch: leg_scratch(),
        }
    }

    /// The known wrench at time `t` (s); `with_legs`: also the legs' joint states and loads for stage 4 (what
    /// [`simulate`] does on its samples, not on the half-sample points between them).
    pub fn at(&mut self, t: f64, with_legs: bool) -> Result<Wrench> {
        let (robot, plan) = (self.robot, self.plan);
        self.known
            .fill(robot, plan, &self.gravity, t, with_legs, &mut self.scratch)?;
        Ok(self.known.known)
    }
}

/// [`Known`] at time `t` (stages 1–2 at one instant).
pub(crate) fn known_at(
    robot: &BipedRobot,
    plan: &GaitPlan,
    gravity: &Vector3<f64>,
    t: f64,
) -> Result<Known> {
    let inst = plan.at(t);
    let mut k = Known::placeholder_at(inst);
    k.fill_at(robot, plan, gravity, inst, true, &mut leg_scratch())?;
    Ok(k)
}

/// Gravitational acceleration for slope angle `g_theta` (walking uphill along +x).
pub fn gravity_vector(g: f64, g_theta: f64) -> Vector3<f64> {
    Vector3::new(-g * g_theta.sin(), 0.0, -g * g_theta.cos())
}

/// ZMP on the ground plane z = 0 of a whole-body wrench (the ground reaction): the point about which its
/// horizontal moment vanishes.
pub fn zmp_of(w: &Wrench) -> (f64, f64) {
    (-w.moment.y / w.force.z, w.moment.x / w.force.z)
}

/// Force (N) and moment about the foot base origin (N·m) on one foot, world frame.
pub type FootLoad = (Vector3<f64>, Vector3<f64>);

/// Distribution (4.2) of the ground reaction `ground` (about the world origin) to the feet at `pl`, `pr`
/// (foot base origins) with contact coefficients `(kl, kr)`, ZMP `zmp`. Returns (force, moment about the
/// foot origin) of each foot.
pub fn distribute(
    ground: &Wrench,
    zmp: (f64, f64),
    pl: &Point3<f64>,
    pr: &Point3<f64>,
    (kl, kr): (f64, f64),
) -> (FootLoad, FootLoad) {
    let p = Point3::new(zmp.0, zmp.1, 0.0);
    let m_zmp = ground.moment_about(&p);
    let (vl, vr) = (pl - p, pr - p);
    let (nl, nr) = (vl.norm(), vr.norm());
    let wl = ((1.0 - kr) * nl + kl * nr) / (nl + nr);
    let wr = (kr * nl + (1.0 - kl) * nr) / (nl + nr);
    let (fl, fr) = (wl * ground.force, wr * ground.force);
    let mo = m_zmp - vl.cross(&fl) - vr.cross(&fr);
    ((fl, wl * mo), (fr, wr * mo))
}

/// The buffers of stages 1–2 kept for stage 4 ([`TrunkSolved`]), kept in turn between solves ([`reuse`]).
static KEPT: reuse::Pool<Known> = reuse::Pool::new();

/// The buffers of stage 4's parts after the first (whose samples are appended to the first's), kept between
/// solves ([`reuse`]).
static PARTS: reuse::Pool<GaitSample> = reuse::Pool::new();

/// Frees the buffers the gait solve keeps for the next solve in this process (a few megabytes per walk of a few
/// seconds at 1 ms, which every solve after the first reuses without the page faults of new memory): for a host
/// done with its solves that wants the memory back.
/// Buffers in use by a solve running in that instant stay with it (and are kept after it).
pub fn release_buffers() {
    trunk::release_buffers();
    KEPT.release();
    PARTS.release();
}

/// Stages 1–3 of a walk on its sample grid.
pub(crate) struct TrunkSolved {
    /// Sample spacing (s).
    pub(crate) h: f64,
    /// Gravitational acceleration (m/s²), world frame.
    pub(crate) gravity: Vector3<f64>,
    /// The trunk solution at every sample.
    pub(crate) sol: trunk::TrunkSolution,
    /// Stages 1–2 at every sample when kept (else empty).
    grid: Vec<Known>,
    /// The runs of samples the threads computed stages 1–2 of (stage 4 keeps them).
    runs: Vec<std::ops::Range<usize>>,
}

impl TrunkSolved {
    /// Gives the buffers back for the next solve ([`reuse`]) once they are no longer needed.
    pub(crate) fn recycle(self) {
        KEPT.give(self.grid);
        self.sol.recycle();
    }
}

/// Stages 1–3 for `plan` at sample spacing `dt` (s): the plan and leg IK on the half-sample grid (the trunk
/// needs the context of every point), the trunk BVP, and the trunk angles checked against [`TRUNK_LIMIT`].
/// With `keep`, stages 1–2 of the samples are kept for stage 4.
pub(crate) fn solve_stages_1_to_3(
    robot: &BipedRobot,
    plan: &GaitPlan,
    dt: f64,
    keep: bool,
) -> Result<TrunkSolved> {
    error::check_positive("dt", dt, 0.1)?;
    let duration = plan.duration();
    let n = ((duration / dt).round() as usize).max(2);
    if n > 10_000_000 {
        return Err(GaitError::Parameter {
            name: "dt".into(),
            value: dt,
            limit: format!("gives {n} samples; at most 10^7"),
        });
    }
    let h = duration / n as f64;
    let gravity = gravity_vector(robot.gravity, plan.params.g_theta);
    // the trunk equation's points are built as stages 1–2 run (no grid of contexts); the legs' loads only
    // on the samples, where stage 4 needs them. The points split over threads in contiguous runs ([`par`]),
    // each run written in place into the whole grid: no run is allocated, copied and freed apart from it
    // (the allocator then returned the solve's memory to the system at its end, and the next solve met a
    // page fault for every 4 kB of it).
    let runs = par::split(2 * n + 1, par::threads(), MIN_POINTS_PER_THREAD);
    // sample i is half-sample point 2i
    let sample_runs: Vec<_> = runs
        .iter()
        .map(|r| r.start.div_ceil(2)..r.end.div_ceil(2))
        .collect();
    let mut points = trunk::TrunkGrid::with_len(&robot.trunk, &gravity, 2 * n + 1);
    let first = Known::placeholder(plan);
    // every sample is written below before stage 4 reads it
    let mut grid = KEPT.take(if keep { n + 1 } else { 0 }, first);
    let mut grid_rest = &mut grid[..];
    let mut work = Vec::with_capacity(runs.len());
    for (p, run) in points
        .runs(runs.iter().map(|r| r.len()))
        .into_iter()
        .enumerate()
    {
        let len = if keep { sample_runs[p].len() } else { 0 };
        let (kept, after) = std::mem::take(&mut grid_rest).split_at_mut(len);
        grid_rest = after;
        work.push((runs[p].clone(), run, kept));
    }
    let parts = par::map(work, |(run, mut points, kept)| -> Result<()> {
        let mut known = first;
        let mut scratch = leg_scratch();
        let start = run.start;
        for k in run {
            let t = 0.5 * h * k as f64;
            if keep && k % 2 == 0 {
                // a sample's stages 1-2 written in place into the grid (2.3 kB not copied): every value of
                // it, as the point before it (between two samples) computed no legs to reuse
                let slot = &mut kept[k / 2 - start.div_ceil(2)];
                slot.filled = false;
                slot.fill(robot, plan, &gravity, t, true, &mut scratch)?;
                points.set(k - start, &slot.ctx());
            } else {
                known.fill(robot, plan, &gravity, t, false, &mut scratch)?;
                points.set(k - start, &known.ctx());
            }
        }
        Ok(())
    });
    // the first error in time order, as one thread would meet it
    parts.into_iter().collect::<Result<()>>()?;
    // stage 3
    // shooting segments: every walking segment, split to at most SHOOTING_SPAN so that the unstable trunk
    // equation cannot run away inside one segment from the zero initial guess
    let mut seg_starts = Vec::new();
    for w in plan.times.windows(2) {
        let (a, b) = (
            (w[0] / h).round() as usize,
            ((w[1] / h).round() as usize).min(n),
        );
        let pieces = (((b - a) as f64 * h) / SHOOTING_SPAN).ceil().max(1.0) as usize;
        for p in 0..pieces {
            seg_starts.push(a + (b - a) * p / pieces);
        }
    }
    seg_starts.dedup();
    seg_starts.retain(|&s| s < n);
    let boundary = match plan.boundary {
        Boundary::Periodic => TrunkBoundary::Periodic,
        Boundary::RestToRest => TrunkBoundary::RestToRest,
    };
    // the contexts again, only for the continuation in the slope (when the direct solve fails)
    let contexts = || -> Result<Vec<TrunkContext>> {
        let mut known = Known::placeholder(plan);
        let mut scratch = leg_scratch();
        (0..=2 * n)
            .map(|k| {
                known.fill(
                    robot,
                    plan,
                    &gravity,
                    0.5 * h * k as f64,
                    false,
                    &mut scratch,
                )?;
                Ok(known.ctx())
            })
            .collect()
    };
    let sol = solve_trunk(
        robot,
        points,
        contexts,
        &gravity,
        h,
        &seg_starts,
        n,
        boundary,
    )?;
    for (i, x) in sol.states.iter().enumerate() {
        for a in [x[0], x[1]] {
            if a.abs() > TRUNK_LIMIT {
                return Err(GaitError::TrunkRange {
                    angle: a,
                    time: 0.5 * h * (2 * i) as f64,
                    limit: TRUNK_LIMIT,
                });
            }
        }
    }
    Ok(TrunkSolved {
        h,
        gravity,
        sol,
        grid,
        runs: sample_runs,
    })
}

/// Runs the four stages for `plan` at sample spacing `dt` (s).
pub fn simulate(robot: &BipedRobot, plan: GaitPlan, dt: f64) -> Result<GaitResult> {
    // stage 4 needs the leg loads of the samples (3 kB each with the instant); those are kept up to KEEP_SAMPLES (30 MB) and
    // evaluated again beyond, where memory matters more than the third more time it costs
    const KEEP_SAMPLES: usize = 10_000;
    error::check_positive("dt", dt, 0.1)?;
    let keep = ((plan.duration() / dt).round() as usize).max(2) < KEEP_SAMPLES;
    let solved = solve_stages_1_to_3(robot, &plan, dt, keep)?;
    let (h, gravity, sol) = (solved.h, solved.gravity, &solved.sol);
    // stage 4, over threads in the runs of samples stages 1–2 kept (or in even runs, computing those again)
    let runs: Vec<(std::ops::Range<usize>, Option<&[Known]>)> = if keep {
        solved
            .runs
            .iter()
            .map(|r| (r.clone(), Some(&solved.grid[r.clone()])))
            .collect()
    } else {
        par::split(sol.states.len(), par::threads(), MIN_POINTS_PER_THREAD)
            .into_iter()
            .map(|r| (r, None))
            .collect()
    };
    // the parts' storage from this thread, the first with room for all samples (as stages 1–2 above)
    let total = sol.states.len();
    let work: Vec<_> = runs
        .into_iter()
        .enumerate()
        .map(|(p, (run, kept))| {
            // the first part's buffer is the result's; the others' go back to PARTS once appended
            let samples = match p {
                0 => Vec::with_capacity(total),
                _ => PARTS.take_empty(run.len()),
            };
            (run, kept, samples)
        })
        .collect();
    let parts = par::map(
        work,
        |(run, kept, mut samples)| -> Result<Vec<GaitSample>> {
            let mut hulls = Hulls::default();
            let mut again = kept
                .is_none()
                .then(|| (Known::placeholder(&plan), leg_scratch()));
            for i in run.clone() {
                let k = match (kept, again.as_mut()) {
                    (Some(g), _) => &g[i - run.start],
                    (None, Some((a, scratch))) => {
                        a.fill(
                            robot,
                            &plan,
                            &gravity,
                            0.5 * h * (2 * i) as f64,
                            true,
                            scratch,
                        )?;
                        a
                    }
                    (None, None) => unreachable!("stages 1-2 kept or computed again"),
                };
                let x = &sol.states[i];
                let (qt, qdt) = (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]));
                let qddt = sol.accelerations[i];
                samples.push(sample(robot, &plan, &gravity, k, qt, qdt, qddt, &mut hulls));
            }
            Ok(samples)
        },
    );
    let mut parts = parts.into_iter();
    let mut samples = parts.next().expect("one part at least")?;
    for part in parts {
        let part = part?;
        samples.extend_from_slice(&part);
        PARTS.give(part);
    }
    let (trunk_residual, trunk_iterations) = (sol.boundary_residual, sol.iterations);
    solved.recycle();
    Ok(GaitResult {
        plan,
        gravity,
        samples,
        dt: h,
        trunk_residual,
        trunk_iterations,
    })
}

/// The trunk BVP on `points`; when Newton fails from upright (strong slopes), by continuation in the slope
/// angle on the contexts `contexts()`: the tilt of gravity is raised in steps, each solution the initial
/// guess of the next.
#[allow(clippy::too_many_arguments)]
fn solve_trunk(
    robot: &BipedRobot,
    points: trunk::TrunkGrid,
    contexts: impl FnOnce() -> Result<Vec<TrunkContext>>,
    gravity: &Vector3<f64>,
    h: f64,
    seg_starts: &[usize],
    n: usize,
    boundary: TrunkBoundary,
) -> Result<trunk::TrunkSolution> {
    let direct = trunk::solve_bvp_on(points, h, seg_starts, n, boundary, None);
    let tilt = (-gravity.x).atan2(-gravity.z);
    if direct.is_ok() || tilt.abs() < 1e-12 {
        return direct;
    }
    let ctx = contexts()?;
    let mut guess = None;
    let mut last = direct;
    for k in 0..=CONTINUATION_STEPS {
        let lambda = k as f64 / CONTINUATION_STEPS as f64;
        let g = gravity_vector(robot.gravity, lambda * tilt);
        let c: Vec<TrunkContext> = ctx.iter().map(|c| c.with_gravity(gravity, &g)).collect();
        last = trunk::solve_bvp(
            &robot.trunk,
            &c,
            &g,
            h,
            seg_starts,
            n,
            boundary,
            guess.as_ref(),
        );
        match &last {
            Ok(sol) => guess = Some(sol.nodes.clone()),
            Err(_) => return last,
        }
    }
    last
}

#[allow(clippy::too_many_arguments)]
fn sample(
    robot: &BipedRobot,
    plan: &GaitPlan,
    gravity: &Vector3<f64>,
    k: &Known,
    qt: Vector2<f64>,
    qdt: Vector2<f64>,
    qddt: Vector2<f64>,
    hulls: &mut Hulls,
) -> GaitSample {
    let tm = trunk::trunk_motion(&robot.trunk, &k.inst.hip, &qt, &qdt, &qddt);
    sample_with(
        robot,
        plan,
        gravity,
        k,
        [qt, qdt, qddt],
        &tm,
        &[Wrench::ZERO; 2],
        hulls,
    )
}

/// The convex hulls of the support polygon and of each foot's contact area for the sole corners touching the
/// ground they were last computed for: stage 4 computes a hull again only when its corners have changed (the
/// same function of the same points otherwise), not at every sample. The support polygon depends only on the
/// corners in contact, so a swing foot moving in the air leaves it (and the support foot's hull) as it is.
#[derive(Default)]
pub(crate) struct Hulls {
    /// The feet's poses [left, right] and their touching corners the hulls belong to.
    at: [Option<(crate::kinematics::Pose, plan::SoleContact)>; 2],
    support: Vec<(f64, f64)>,
    feet: [Vec<(f64, f64)>; 2],
}

impl Hulls {
    /// The hulls at the feet of `inst`.
    pub(crate) fn update(&mut self, plan: &GaitPlan, inst: &plan::Instant) -> &Self {
        let mut changed = [false; 2];
        for (s, f) in [&inst.left, &inst.right].into_iter().enumerate() {
            // a foot where it was touches where it did; else its corners again, and its hull if they moved
            let old = self.at[s];
            if old.is_some_and(|(p, _)| p == f.pose) {
                continue;
            }
            let c = plan.foot_contact_corners(f);
            changed[s] = old.is_none_or(|(_, o)| o != c);
            self.at[s] = Some((f.pose, c));
        }
        if changed[0] || changed[1] {
            let at = [self.at[0].expect("set").1, self.at[1].expect("set").1];
            // the points of `GaitPlan::contact_points`, in its order
            let mut pts = Vec::with_capacity(8);
            pts.extend_from_slice(at[0].points());
            pts.extend_from_slice(at[1].points());
            self.support = plan::convex_hull(&pts);
            for s in 0..2 {
                if changed[s] {
                    self.feet[s] = plan::convex_hull(at[s].points());
                }
            }
        }
        self
    }

    /// Signed distance of the ground point `(x, y)` to the boundary of the support polygon (m, positive
    /// inside): [`GaitPlan::support_margin`] at the feet of the last [`Hulls::update`].
    pub(crate) fn support_margin(&self, x: f64, y: f64) -> f64 {
        plan::polygon_margin(&self.support, x, y)
    }
}

/// Stage 4 at one instant for the trunk state `(q, q̇, q̈)` and its motion `tm` (from
/// [`trunk::trunk_motion`], computed once by the caller), with external wrenches `ext` (world frame, about the
/// world origin) acting on the trunk links T1 and T2 (e.g. what arms exert at the shoulders): the ground
/// reaction is then the robot's inertial wrench minus the external ones, and its ZMP (not the plan's) is
/// distributed to the feet. `hulls` keeps the support polygon and the feet's contact areas between calls.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_with(
    robot: &BipedRobot,
    plan: &GaitPlan,
    gravity: &Vector3<f64>,
    k: &Known,
    [qt, qdt, qddt]: [Vector2<f64>; 3],
    tm: &crate::dynamics::ChainMotion<2>,
    ext: &[Wrench; 2],
    hulls: &mut Hulls,
) -> GaitSample {
    let inst = &k.inst;
    let hulls = hulls.update(plan, inst);
    // the trunk's torques and its inertial wrench on one evaluation of its bodies' wrenches
    let (tt, _, trunk_total) = robot.trunk.rnea_motion_with_total(tm, gravity, ext);
    let ground = k.known + trunk_total - ext[0] - ext[1];
    let zmp = zmp_of(&ground);
    let pl = Point3::from(inst.left.pose.translation.vector);
    let pr = Point3::from(inst.right.pose.translation.vector);
    let (mut wl, mut wr) = distribute(&ground, zmp, &pl, &pr, inst.contact);
    if plan.distribution == plan::Distribution::FrictionAware {
        if let Some((l, r)) = contact::distribute_feasible(
            plan,
            [&inst.left, &inst.right],
            &ground,
            (&wl, &wr),
            robot.friction_coefficient,
        ) {
            (wl, wr) = (l, r);
        }
    }
    let mut q = [0.0; 14];
    let mut qd = [0.0; 14];
    let mut qdd = [0.0; 14];
    let mut tau = [0.0; 14];
    for (s, (w, p)) in [(wl, pl), (wr, pr)].into_iter().enumerate() {
        let ls = &k.legs[s];
        let foot = Wrench::at_point(w.0, &p, w.1);
        let t = ls.torques_from_foot(&foot);
        for j in 0..6 {
            q[6 * s + j] = ls.q[j];
            qd[6 * s + j] = ls.qd[j];
            qdd[6 * s + j] = ls.qdd[j];
            tau[6 * s + j] = t[j];
        }
    }
    for j in 0..2 {
        q[12 + j] = qt[j];
        qd[12 + j] = qdt[j];
        qdd[12 + j] = qddt[j];
        tau[12 + j] = tt[j];
    }
    GaitSample {
        t: inst.t,
        hip: inst.hip,
        left_foot: inst.left,
        right_foot: inst.right,
        q,
        qd,
        qdd,
        tau,
        zmp_plan: (inst.zmp.0.v, inst.zmp.1.v),
        zmp,
        support: inst.support,
        phase: inst.phase,
        contact: inst.contact,
        left_wrench: wl,
        right_wrench: wr,
        zmp_margin: hulls.support_margin(inst.zmp.0.v, inst.zmp.1.v),
        foot_contact: [
            contact::FootContact::with_hull(plan, &inst.left, &wl, Some(&hulls.feet[0])),
            contact::FootContact::with_hull(plan, &inst.right, &wr, Some(&hulls.feet[1])),
        ],
        ground,
    }
}
