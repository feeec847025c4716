//! Gait planning (Kim & Kim sec. 2.3, eqs. 2.4–2.10): foot and hip base-frame trajectories for a sequence of steps,
//! contact state and the desired ZMP.
//!
//! **Steps.** Each step has a supporting foot that stays fixed and a swing foot that moves from one ground
//! pose to another through the three phases of Fig. 3: depart (rotation about the toe, pitch 0 → α_d, eq. 2.7),
//! swing (cycloidal travel, height up to S_h at mid-swing, pitch α_d → α_p, yaw to the new heading, eq. 2.8 in
//! its corrected form G-15/G-16) and place (rotation about the heel, pitch α_p → 0, eq. 2.9, G-17). The paper's
//! two-step cycle (2.4) is the case "right foot from (−S_x, −H_w) to (S_x, S_y − H_w, S_θ), then left foot
//! from the origin to P_L"; cycles are composed by the left foot's pose at the end of each cycle (IN-3).
//!
//! **Hip.** At every step boundary the hip (TB) is at the midpoint of the two foot base origins plus H_a along
//! the mean heading, at height H_h, with the mean yaw — the closure property of (2.4)/(2.10). Within a
//! step it moves by a cycloid (2.6), sways by H_b along **n₃/n₄ = the horizontal unit vector toward the support
//! foot's side**, normal to its heading, and rolls by S₂H_θ toward the supporting foot at mid-step. n₃ and n₄ are
//! drawn only in the paper's Fig. 4, which is missing; Table 1 defines H_b as the largest displacement of the hip
//! *toward the supporting foot*, so a positive H_b sways toward it. Table 4 then sways experiment 2 (slope,
//! +0.06 m) toward the support foot and experiments 1 and 3 (−0.03 m) 30 mm away from it. The opposite reading
//! (H_b < 0 toward the support) was used before and measured against this one: on experiment 2 it makes the
//! ground pull (total normal force down to −0.92 N, friction needed up to 1360) where this one keeps it pushing
//! (≥ 8.3 N, friction needed up to 68); on experiments 1 and 3 the two readings differ little (friction needed
//! 6.5 / 6.6 and 4.0 / 4.9). Neither makes the paper's walks feasible.
//!
//! **Desired ZMP** (the paper gives none). Each foot has a ZMP point at `forward` ahead of its base
//! origin (moved downhill by $H_h\tan g_\theta$ on a slope, within 20 mm of heel and toe) and `inset` toward
//! the other foot. The ZMP rests on the support foot's point during the swing
//! phase and moves by a cycloid (C²-continuous) from the old support point to the new one across the place
//! phase of one step and the depart phase of the next, while both feet touch the ground; during standing
//! phases it goes to or from the midpoint of the two points. That path stays inside the convex hull of the
//! contacts: the support sole, plus the swing foot's toe line (depart) or heel line (place).
//!
//! **Contact coefficients** K_L, K_R of (4.2): 1 for the supporting foot; the swing foot's falls from 1 to 0 by a
//! cycloid over the depart phase and rises back over the place phase (a continuous reading of "1 in contact"
//! that avoids a jump of the foot loads at lift-off and touch-down).

use super::error::{check_positive, check_range, GaitError, Result};
use super::jet::{CycloidAt, Jet};
use super::params::WalkingParams;
use super::robot::{BipedRobot, Side};
pub use crate::dynamics::FrameState;
use crate::kinematics::Pose;
use nalgebra::{Point3, Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

/// A foot pose on the ground: base-frame origin (x, y) and heading (yaw), world frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootPlace {
    /// m.
    pub x: f64,
    /// m.
    pub y: f64,
    /// rad.
    pub yaw: f64,
}

impl FootPlace {
    /// Pose `rel` (forward, left, turn in this foot's frame) composed onto this place.
    pub fn then(&self, forward: f64, left: f64, turn: f64) -> FootPlace {
        let (s, c) = self.yaw.sin_cos();
        FootPlace {
            x: self.x + c * forward - s * left,
            y: self.y + s * forward + c * left,
            yaw: self.yaw + turn,
        }
    }
    fn heading(&self) -> Vector3<f64> {
        Vector3::new(self.yaw.cos(), self.yaw.sin(), 0.0)
    }
    fn xy(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, 0.0)
    }
}

/// Phase of the swing foot within a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Phase {
    /// Both feet flat (start or stop).
    Stand,
    /// Swing foot rotating about its toe.
    Depart,
    /// Swing foot off the ground.
    Swing,
    /// Swing foot rotating about its heel.
    Place,
}

/// One segment of a walk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Segment {
    /// Both feet flat and still, hip still, for `duration` s.
    Stand {
        /// s.
        duration: f64,
        /// Left foot.
        left: FootPlace,
        /// Right foot.
        right: FootPlace,
    },
    /// A step.
    Step {
        /// Supporting foot.
        support: Side,
        /// Its place.
        support_at: FootPlace,
        /// Swing foot start.
        from: FootPlace,
        /// Swing foot end.
        to: FootPlace,
    },
}

/// Boundary conditions of the trunk motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Boundary {
    /// (3.6): trunk angles and rates equal at the start and the end (a cyclic gait).
    Periodic,
    /// Trunk at rest (zero rates) at the start and the end (a walk with start and stop).
    RestToRest,
}

/// An offset (x, y, m) of the ZMP target of the trunk equation over the walk's time (s from its start),
/// linear between the samples and held beyond them. It carries what the plan's model of the arms misses: a
/// co-simulation with the real arms measures the actual ZMP's error from the desired one, and the next trunk
/// plan aims that much the other way (`biped-cosim cosim system --replan`).
#[derive(Clone, Debug, PartialEq)]
pub struct ZmpCorrection {
    /// Sample times (s), increasing.
    pub t: Vec<f64>,
    /// Offsets (m) at the samples.
    pub offset: Vec<(f64, f64)>,
}

impl ZmpCorrection {
    /// The offset at time `t`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let n = self.t.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        if t <= self.t[0] {
            return self.offset[0];
        }
        if t >= self.t[n - 1] {
            return self.offset[n - 1];
        }
        let k = self.t.partition_point(|x| *x <= t).clamp(1, n - 1);
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let s = (t - t0) / (t1 - t0);
        let (a, b) = (self.offset[k - 1], self.offset[k]);
        (a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1))
    }

    /// CSV text `time [s],dx [m],dy [m]`, full precision.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("time [s],dx [m],dy [m]\n");
        for (t, (x, y)) in self.t.iter().zip(&self.offset) {
            s.push_str(&format!("{t:?},{x:?},{y:?}\n"));
        }
        s
    }
}

/// How the ground reaction is shared between the two feet.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Distribution {
    /// Kim & Kim's (4.2): by the feet's distances to the ZMP and the contact coefficients (the reproduction).
    #[default]
    Paper,
    /// [`super::contact::distribute_feasible`]: (4.2) where it is feasible, otherwise forces at the touching
    /// sole corners inside the friction pyramids with minimal norm (where that exists).
    FrictionAware,
}

/// ZMP design parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZmpDesign {
    /// Each foot's ZMP point ahead of its base origin (m).
    pub forward: f64,
    /// Each foot's ZMP point toward the other foot from its base origin (m).
    pub inset: f64,
}

impl Default for ZmpDesign {
    fn default() -> Self {
        // Chosen: 25 mm ahead of the base origin is near the middle of the sole (−0.07 … +0.125 m), 40 mm inward
        // keeps 20 mm to the inner edge of a 120 mm sole and shortens the lateral ZMP travel the trunk must
        // produce.
        Self {
            forward: 0.025,
            inset: 0.04,
        }
    }
}

/// Everything at one instant of the plan.
#[derive(Clone, Copy, Debug)]
pub struct Instant {
    /// Time (s).
    pub t: f64,
    /// Left foot base frame (LB).
    pub left: FrameState,
    /// Right foot base frame (RB).
    pub right: FrameState,
    /// Hip frame (TB).
    pub hip: FrameState,
    /// Contact coefficients (K_L, K_R) of (4.2).
    pub contact: (f64, f64),
    /// Supporting foot (`None` while standing).
    pub support: Option<Side>,
    /// Phase of the swing foot.
    pub phase: Phase,
    /// Desired ZMP (x, y) on the ground, with rates.
    pub zmp: (Jet, Jet),
    /// Index of the segment.
    pub segment: usize,
}

/// A planned walk: segments, timing, hip boundary poses, desired ZMP keyframes.
#[derive(Clone, Debug)]
pub struct GaitPlan {
    /// Parameters.
    pub params: WalkingParams,
    /// ZMP design.
    pub zmp_design: ZmpDesign,
    /// Segments in order.
    pub segments: Vec<Segment>,
    /// Start time of each segment, and the end time last (s).
    pub times: Vec<f64>,
    /// Trunk boundary conditions.
    pub boundary: Boundary,
    /// How the ground reaction is shared between the feet (default: the paper's (4.2)).
    pub distribution: Distribution,
    /// A correction of the ZMP the trunk is solved for (not of the desired ZMP the results are judged against):
    /// learned from a co-simulation of the arms ([`ZmpCorrection`]); `None`: the desired ZMP itself.
    pub zmp_correction: Option<std::sync::Arc<ZmpCorrection>>,
    geometry: (f64, f64, f64, f64),
    /// Forward offset of the foot ZMP points actually used (m): `zmp_design.forward` moved downhill by
    /// $H_h\tan g_\theta$ on a slope, at least 20 mm inside heel and toe.
    pub zmp_forward: f64,
    zmp_keys: Vec<(f64, Vector3<f64>)>,
    /// What [`GaitPlan::at`] needs of each segment that does not depend on the time, computed once at
    /// construction (as `zmp_keys`) by the same expressions it would evaluate at every call.
    consts: Vec<SegmentConst>,
}

/// The time-independent part of [`GaitPlan::at`] in one segment.
#[derive(Clone, Copy, Debug)]
enum SegmentConst {
    /// Feet and hip of a standing segment.
    Stand {
        hip: FrameState,
        left: FrameState,
        right: FrameState,
    },
    /// A step: the swing foot's headings at start and end, its heights at lift-off and touch-down above the
    /// toe and heel (`toe_lift`, `heel_drop` = −heel·sin α_p), the ends of its swing travel, the hip's boundary
    /// poses, the sway direction, the yaw changes and the fixed support foot.
    Step {
        support: Side,
        from: FootPlace,
        to: FootPlace,
        u0: Vector3<f64>,
        u1: Vector3<f64>,
        toe_lift: f64,
        heel_drop: f64,
        pa: Vector3<f64>,
        pb: Vector3<f64>,
        swing_turn: f64,
        h0: Vector3<f64>,
        h1: Vector3<f64>,
        y0: f64,
        hip_turn: f64,
        side_dir: Vector3<f64>,
        fixed: FrameState,
        /// The sines and cosines of the swing foot's start and end yaw and the hip's start yaw.
        from_yaw: SinCos,
        to_yaw: SinCos,
        hip_yaw: SinCos,
    },
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn xyz(x: Jet, y: Jet, z: Jet) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(x.v, y.v, z.v),
        Vector3::new(x.d, y.d, z.d),
        Vector3::new(x.dd, y.dd, z.dd),
    )
}

/// `Rotation3::from_axis_angle` about the coordinate axis `axis` (0 = x, 1 = y, 2 = z) from the angle's
/// `(sin, cos)`: the entries of its formula $\cos\theta\,1 + \sin\theta\,[u]_\times + (1-\cos\theta)uu^T$ for a unit
/// axis, term for term (so the same bits, zeros' signs included, and the identity at θ = 0), without its own
/// `sin_cos` call.
fn axis_rotation(axis: usize, s: f64, c: f64) -> Rotation3<f64> {
    let (n, p) = (0.0 - s, 0.0 + s);
    Rotation3::from_matrix_unchecked(match axis {
        0 => nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, c, n, 0.0, p, c),
        1 => nalgebra::Matrix3::new(c, 0.0, p, 0.0, 1.0, 0.0, n, 0.0, c),
        _ => nalgebra::Matrix3::new(c, n, 0.0, p, c, 0.0, 0.0, 0.0, 1.0),
    })
}

/// Frame state of a yaw about z followed by a tilt about the body axis `axis` (x or y), with (2.5):
/// $\omega = \dot\psi\,z + \dot\theta\,u$ and $\dot\omega = \ddot\psi\,z + \ddot\theta\,u + \dot\theta\dot\psi\,(z \times u)$,
/// where $u = R_z(\psi)\,$axis; written out per component so the numbers are those of the two forms it replaces.
fn yaw_tilt_state(
    x: Jet,
    y: Jet,
    z: Jet,
    yaw: Jet,
    tilt: Jet,
    axis: Vector3<f64>,
    yaw_memo: &SinCos,
) -> FrameState {
    let (p, v, a) = xyz(x, y, z);
    let (s, c) = yaw_memo.of(yaw.v);
    let (st, ct) = tilt.v.sin_cos();
    // R_z(yaw) R_axis(tilt), as the product of the two `from_axis_angle` rotations it replaces
    let r = axis_rotation(2, s, c) * axis_rotation(if axis.x != 0.0 { 0 } else { 1 }, st, ct);
    // u = Rz(yaw) axis and z × u, for axis = x: (c, s), (−s, c); for axis = y: (−s, c), (−c, −s)
    let (u, zu) = if axis.x != 0.0 {
        ((c, s), (-s, c))
    } else {
        ((-s, c), (-c, -s))
    };
    let rate = tilt.d * yaw.d;
    FrameState {
        pose: Pose::from_parts(Translation3::from(p), r),
        v,
        a,
        w: Vector3::new(tilt.d * u.0, tilt.d * u.1, yaw.d),
        dw: Vector3::new(
            tilt.dd * u.0 + rate * zu.0,
            tilt.dd * u.1 + rate * zu.1,
            yaw.dd,
        ),
    }
}

/// Frame state from position jets and (yaw, pitch) foot angles: $R = R_z(\alpha_z)R_y(\alpha_y)$ with (2.5).
fn foot_state(x: Jet, y: Jet, z: Jet, yaw: Jet, pitch: Jet, yaw_memo: &SinCos) -> FrameState {
    yaw_tilt_state(x, y, z, yaw, pitch, Vector3::y(), yaw_memo)
}

/// Frame state of the hip: $R = R_z(\beta_z)R_x(\beta_x)$ with (2.5).
fn hip_state(x: Jet, y: Jet, z: Jet, yaw: Jet, roll: Jet, yaw_memo: &SinCos) -> FrameState {
    yaw_tilt_state(x, y, z, yaw, roll, Vector3::x(), yaw_memo)
}

/// `x.sin_cos()` of one angle kept: [`SinCos::of`] answers for the same bits of the angle from it (the same
/// function of the same argument), else by the library. A segment keeps the yaws its feet and hip hold or
/// start from, which straight walking keeps for the whole phase.
#[derive(Clone, Copy, Debug)]
struct SinCos {
    x: f64,
    sin_cos: (f64, f64),
}

impl SinCos {
    fn new(x: f64) -> Self {
        SinCos {
            x,
            sin_cos: x.sin_cos(),
        }
    }

    /// No angle kept.
    const NONE: SinCos = SinCos {
        x: f64::NAN,
        sin_cos: (f64::NAN, f64::NAN),
    };

    #[inline]
    fn of(&self, x: f64) -> (f64, f64) {
        if x.to_bits() == self.x.to_bits() {
            self.sin_cos
        } else {
            x.sin_cos()
        }
    }
}

fn flat(p: &FootPlace) -> FrameState {
    foot_state(
        Jet::c(p.x),
        Jet::c(p.y),
        Jet::c(0.0),
        Jet::c(p.yaw),
        Jet::c(0.0),
        &SinCos::NONE,
    )
}

/// `+1` ramps over a half period, one per height `k`: each rises by cycloid to `k` over `[0, T/2]` and returns to
/// 0 over `[T/2, T]`, all on one evaluation of the cycloid's sine and cosine.
fn bumps<const M: usize>(k: [f64; M], t: f64, period: f64) -> [Jet; M] {
    let half = 0.5 * period;
    if t < half {
        let c = CycloidAt::new(t, half);
        k.map(|k| c.scaled(k))
    } else {
        let c = CycloidAt::new(t - half, half);
        k.map(|k| Jet::c(k) - c.scaled(k))
    }
}

impl GaitPlan {
    /// The paper's gait: `cycles` two-step cycles (left support first), trunk periodic (3.6).
    pub fn cyclic(
        robot: &BipedRobot,
        params: &WalkingParams,
        cycles: usize,
        zmp: ZmpDesign,
    ) -> Result<Self> {
        params.validate()?;
        if cycles == 0 || cycles > 1000 {
            return Err(GaitError::Parameter {
                name: "cycles".into(),
                value: cycles as f64,
                limit: "must lie in 1..=1000".into(),
            });
        }
        if params.s_theta != 0.0 && params.g_theta != 0.0 {
            return Err(GaitError::Parameter {
                name: "s_theta".into(),
                value: params.s_theta,
                limit: "a periodic gait (3.6) on a slope (g_theta ≠ 0) cannot turn: gravity does not turn with the cycle".into(),
            });
        }
        let hw = robot.geometry.hip_width;
        let (sx, th) = (params.s_x, params.s_theta);
        let sy = sx * th.tan();
        let mut segments = Vec::with_capacity(2 * cycles);
        let mut origin = FootPlace {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
        };
        for _ in 0..cycles {
            let left0 = origin;
            let right0 = origin.then(-sx, -hw, 0.0);
            let right1 = origin.then(sx, sy - hw, th);
            // P_L = S_x i + (S_y − H_w) j + S_x n1 + H_w n2 (2.4): S_x ahead of the right foot, H_w to its left
            let left1 = right1.then(sx, hw, 0.0);
            segments.push(Segment::Step {
                support: Side::Left,
                support_at: left0,
                from: right0,
                to: right1,
            });
            segments.push(Segment::Step {
                support: Side::Right,
                support_at: right1,
                from: left0,
                to: left1,
            });
            origin = left1;
        }
        Self::build(robot, params, segments, Boundary::Periodic, zmp)
    }

    /// A walk from standing to standing: `stand` s of standing, the given steps, `stand` s of standing. Each
    /// step is `(forward, lateral, turn)` of the swing foot's landing pose relative to the supporting foot
    /// (lateral positive to the left); supports alternate starting with `first_support`; the feet start side by
    /// side, H_w apart.
    pub fn sequence(
        robot: &BipedRobot,
        params: &WalkingParams,
        steps: &[(f64, f64, f64)],
        first_support: Side,
        stand: f64,
        zmp: ZmpDesign,
    ) -> Result<Self> {
        params.validate()?;
        check_positive("stand", stand, 100.0)?;
        if steps.is_empty() || steps.len() > 2000 {
            return Err(GaitError::Parameter {
                name: "steps".into(),
                value: steps.len() as f64,
                limit: "need 1..=2000 steps".into(),
            });
        }
        let hw = robot.geometry.hip_width;
        let mut left = FootPlace {
            x: 0.0,
            y: 0.0,
            yaw: 0.0,
        };
        let mut right = left.then(0.0, -hw, 0.0);
        let mut segments = vec![Segment::Stand {
            duration: stand,
            left,
            right,
        }];
        let mut support = first_support;
        for (k, &(f, l, turn)) in steps.iter().enumerate() {
            check_range(&format!("steps[{k}].forward"), f, -2.0, 2.0)?;
            check_range(&format!("steps[{k}].lateral"), l, -2.0, 2.0)?;
            check_range(&format!("steps[{k}].turn"), turn, -1.0, 1.0)?;
            if l * support.sign() > -0.5 * hw {
                return Err(GaitError::Parameter {
                    name: format!("steps[{k}].lateral"),
                    value: l,
                    limit: format!(
                        "the {} foot must land at least H_w/2 = {:.3} m to the {} of the {} foot",
                        support.other().name(),
                        0.5 * hw,
                        support.other().name(),
                        support.name()
                    ),
                });
            }
            let (s_at, from) = match support {
                Side::Left => (left, right),
                Side::Right => (right, left),
            };
            let to = s_at.then(f, l, turn);
            segments.push(Segment::Step {
                support,
                support_at: s_at,
                from,
                to,
            });
            match support {
                Side::Left => right = to,
                Side::Right => left = to,
            }
            support = support.other();
        }
        segments.push(Segment::Stand {
            duration: stand,
            left,
            right,
        });
        Self::build(robot, params, segments, Boundary::RestToRest, zmp)
    }

    fn build(
        robot: &BipedRobot,
        params: &WalkingParams,
        segments: Vec<Segment>,
        boundary: Boundary,
        zmp: ZmpDesign,
    ) -> Result<Self> {
        check_range(
            "zmp.forward",
            zmp.forward,
            -robot.geometry.heel,
            robot.geometry.toe,
        )?;
        check_range(
            "zmp.inset",
            zmp.inset,
            -0.5 * robot.geometry.sole_width,
            0.5 * robot.geometry.sole_width,
        )?;
        let g = &robot.geometry;
        let mut times = Vec::with_capacity(segments.len() + 1);
        let mut t = 0.0;
        for s in &segments {
            times.push(t);
            t += match s {
                Segment::Stand { duration, .. } => *duration,
                Segment::Step { .. } => params.step_time(),
            };
        }
        times.push(t);
        // On the slope gravity pulls the static ZMP a distance (COM height)·tan(g_θ) downhill of the centre of
        // mass; planning the foot ZMP points that much downhill (as far as the sole allows) leaves the trunk
        // only the dynamic part to do.
        let zmp_forward =
            (zmp.forward - params.h_h * params.g_theta.tan()).clamp(-g.heel + 0.02, g.toe - 0.02);
        let mut plan = Self {
            params: *params,
            zmp_design: zmp,
            segments,
            times,
            boundary,
            distribution: Distribution::default(),
            zmp_correction: None,
            geometry: (g.hip_width, g.toe, g.heel, g.sole_width),
            zmp_forward,
            zmp_keys: Vec::new(),
            consts: Vec::new(),
        };
        plan.zmp_keys = plan.zmp_keyframes();
        plan.consts = plan.segment_consts();
        Ok(plan)
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        *self.times.last().expect("times has the end time")
    }

    /// ZMP point of a foot placed at `p` on `side`.
    pub fn zmp_point(&self, p: &FootPlace, side: Side) -> Vector3<f64> {
        let q = p.then(self.zmp_forward, -side.sign() * self.zmp_design.inset, 0.0);
        q.xy()
    }

    fn zmp_keyframes(&self) -> Vec<(f64, Vector3<f64>)> {
        let p = &self.params;
        let mut keys = Vec::new();
        let n = self.segments.len();
        for (k, s) in self.segments.iter().enumerate() {
            let t0 = self.times[k];
            match s {
                Segment::Stand {
                    duration,
                    left,
                    right,
                } => {
                    let mid = 0.5
                        * (self.zmp_point(left, Side::Left) + self.zmp_point(right, Side::Right));
                    if k == 0 {
                        keys.push((t0, mid));
                    } else {
                        keys.push((t0 + duration, mid));
                    }
                }
                Segment::Step {
                    support,
                    support_at,
                    from,
                    to,
                } => {
                    let sp = self.zmp_point(support_at, *support);
                    if k == 0 && self.boundary == Boundary::Periodic {
                        // the previous step's support is this step's swing foot at its start
                        keys.push((t0 - p.t_p, self.zmp_point(from, support.other())));
                    }
                    keys.push((t0 + p.t_d, sp));
                    keys.push((t0 + p.t_d + p.t_s, sp));
                    if k + 1 == n && self.boundary == Boundary::Periodic {
                        keys.push((
                            t0 + p.step_time() + p.t_d,
                            self.zmp_point(to, support.other()),
                        ));
                    }
                }
            }
        }
        keys
    }

    fn segment_consts(&self) -> Vec<SegmentConst> {
        let p = &self.params;
        let (_hw, toe, heel, _w) = self.geometry;
        self.segments
            .iter()
            .map(|s| match *s {
                Segment::Stand { left, right, .. } => {
                    let (h, yaw) = self.hip_between(&left, &right);
                    SegmentConst::Stand {
                        hip: hip_state(
                            Jet::c(h.x),
                            Jet::c(h.y),
                            Jet::c(h.z),
                            Jet::c(yaw),
                            Jet::c(0.0),
                            &SinCos::NONE,
                        ),
                        left: flat(&left),
                        right: flat(&right),
                    }
                }
                Segment::Step {
                    support,
                    support_at,
                    from,
                    to,
                } => {
                    let (u0, u1) = (from.heading(), to.heading());
                    let (lf, rf) = match support {
                        Side::Left => ((support_at, from), (support_at, to)),
                        Side::Right => ((from, support_at), (to, support_at)),
                    };
                    let (h0, y0) = self.hip_between(&lf.0, &lf.1);
                    let (h1, y1) = self.hip_between(&rf.0, &rf.1);
                    SegmentConst::Step {
                        support,
                        from,
                        to,
                        u0,
                        u1,
                        toe_lift: toe * p.alpha_d.sin(),
                        heel_drop: -heel * p.alpha_p.sin(),
                        pa: from.xy() + toe * (1.0 - p.alpha_d.cos()) * u0,
                        pb: to.xy() - heel * (1.0 - p.alpha_p.cos()) * u1,
                        swing_turn: wrap(to.yaw - from.yaw),
                        h0,
                        h1,
                        y0,
                        hip_turn: wrap(y1 - y0),
                        // n3/n4: toward the support foot's side, normal to the support heading (Table 1:
                        // H_b > 0 sways toward the supporting foot)
                        side_dir: support.sign()
                            * Vector3::new(-support_at.yaw.sin(), support_at.yaw.cos(), 0.0),
                        fixed: flat(&support_at),
                        from_yaw: SinCos::new(from.yaw),
                        to_yaw: SinCos::new(to.yaw),
                        hip_yaw: SinCos::new(y0),
                    }
                }
            })
            .collect()
    }

    fn zmp_at(&self, t: f64) -> (Jet, Jet) {
        let keys = &self.zmp_keys;
        let i = keys.partition_point(|k| k.0 <= t);
        if i == 0 {
            return (Jet::c(keys[0].1.x), Jet::c(keys[0].1.y));
        }
        if i == keys.len() {
            let l = keys[keys.len() - 1].1;
            return (Jet::c(l.x), Jet::c(l.y));
        }
        let ((ta, a), (tb, b)) = (keys[i - 1], keys[i]);
        if a.x == b.x && a.y == b.y && a.x != 0.0 && a.y != 0.0 {
            // resting: a + 0·s is a itself (and zero rates), bit for bit, without the cycloid's sine
            return (Jet::c(a.x), Jet::c(a.y));
        }
        let s = Jet::cycloid(1.0, t - ta, tb - ta);
        (Jet::c(a.x) + (b.x - a.x) * s, Jet::c(a.y) + (b.y - a.y) * s)
    }

    /// Hip boundary pose between the feet: midpoint + H_a along the mean heading, mean yaw.
    fn hip_between(&self, left: &FootPlace, right: &FootPlace) -> (Vector3<f64>, f64) {
        let yaw = left.yaw + 0.5 * wrap(right.yaw - left.yaw);
        let mid = 0.5 * (left.xy() + right.xy())
            + self.params.h_a * Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        (Vector3::new(mid.x, mid.y, self.params.h_h), yaw)
    }

    /// Segment index and local time at `t` (clamped to the plan).
    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.segments.len();
        let k = self
            .times
            .partition_point(|&s| s <= t)
            .saturating_sub(1)
            .min(n - 1);
        (
            k,
            (t - self.times[k]).clamp(0.0, self.times[k + 1] - self.times[k]),
        )
    }

    /// Plan state at time `t` (s), clamped to `[0, duration]`.
    pub fn at(&self, t: f64) -> Instant {
        let (k, tau) = self.locate(t);
        let p = &self.params;
        let (_hw, toe, heel, _w) = self.geometry;
        let zmp = self.zmp_at(t);
        match self.consts[k] {
            SegmentConst::Stand { hip, left, right } => Instant {
                t,
                left,
                right,
                hip,
                contact: (1.0, 1.0),
                support: None,
                phase: Phase::Stand,
                zmp,
                segment: k,
            },
            SegmentConst::Step {
                support,
                from,
                to,
                u0,
                u1,
                toe_lift,
                heel_drop,
                pa,
                pb,
                swing_turn,
                h0,
                h1,
                y0,
                hip_turn,
                side_dir,
                fixed,
                from_yaw,
                to_yaw,
                hip_yaw,
            } => {
                // swing foot (2.7)–(2.9), generalised to arbitrary start and end poses
                let (phase, foot, k_swing) = if tau < p.t_d {
                    let c = CycloidAt::new(tau, p.t_d);
                    let a = c.scaled(p.alpha_d);
                    let (sin_a, cos_a) = a.sin_cos();
                    let back = toe * (Jet::c(1.0) - cos_a);
                    let f = foot_state(
                        Jet::c(from.x) + u0.x * back,
                        Jet::c(from.y) + u0.y * back,
                        toe * sin_a,
                        Jet::c(from.yaw),
                        a,
                        &from_yaw,
                    );
                    (Phase::Depart, f, Jet::c(1.0) - c.scaled(1.0))
                } else if tau < p.t_d + p.t_s {
                    let t1 = tau - p.t_d;
                    let s = Jet::cycloid(1.0, t1, p.t_s);
                    let z = if t1 < 0.5 * p.t_s {
                        Jet::cycloid(p.s_h - toe_lift, t1, 0.5 * p.t_s) + Jet::c(toe_lift)
                    } else {
                        Jet::cycloid(heel_drop - p.s_h, t1 - 0.5 * p.t_s, 0.5 * p.t_s)
                            + Jet::c(p.s_h)
                    };
                    let pitch = Jet::c(p.alpha_d) + (p.alpha_p - p.alpha_d) * s;
                    let yaw = Jet::c(from.yaw) + swing_turn * s;
                    let f = foot_state(
                        Jet::c(pa.x) + (pb.x - pa.x) * s,
                        Jet::c(pa.y) + (pb.y - pa.y) * s,
                        z,
                        yaw,
                        pitch,
                        &from_yaw,
                    );
                    (Phase::Swing, f, Jet::c(0.0))
                } else {
                    let t1 = tau - p.t_d - p.t_s;
                    let c = CycloidAt::new(t1, p.t_p);
                    let a = Jet::c(p.alpha_p) - c.scaled(p.alpha_p);
                    let (sin_a, cos_a) = a.sin_cos();
                    let fwd = heel * (cos_a - Jet::c(1.0));
                    let f = foot_state(
                        Jet::c(to.x) + u1.x * fwd,
                        Jet::c(to.y) + u1.y * fwd,
                        -(heel * sin_a),
                        Jet::c(to.yaw),
                        a,
                        &to_yaw,
                    );
                    (Phase::Place, f, c.scaled(1.0))
                };
                // hip (2.6)
                let t1 = p.step_time();
                let s = Jet::cycloid(1.0, tau, t1);
                // S2 = −1 on left support, +1 on right support (2.6): roll toward the supporting foot
                let s2 = -support.sign();
                let [sway, roll] = bumps([p.h_b, s2 * p.h_theta], tau, t1);
                let hx = Jet::c(h0.x) + (h1.x - h0.x) * s + side_dir.x * sway;
                let hy = Jet::c(h0.y) + (h1.y - h0.y) * s + side_dir.y * sway;
                let yaw = Jet::c(y0) + hip_turn * s;
                let hip = hip_state(hx, hy, Jet::c(p.h_h), yaw, roll, &hip_yaw);
                let (left, right, contact) = match support {
                    Side::Left => (fixed, foot, (1.0, k_swing.v)),
                    Side::Right => (foot, fixed, (k_swing.v, 1.0)),
                };
                Instant {
                    t,
                    left,
                    right,
                    hip,
                    contact,
                    support: Some(support),
                    phase,
                    zmp,
                    segment: k,
                }
            }
        }
    }

    /// Ground contact points (world) of the feet at `inst`: the sole corners of both feet that lie within
    /// [`CONTACT_TOLERANCE`] of the ground (whole soles of flat feet, the toe line while the heel lifts, the heel
    /// line while the toe comes down, nothing while swinging).
    pub fn contact_points(&self, inst: &Instant) -> Vec<Point3<f64>> {
        let mut pts = self.foot_contact_points(&inst.left);
        pts.extend(self.foot_contact_points(&inst.right));
        pts
    }

    /// The sole corners of the foot with base frame `f` that touch the ground (within [`CONTACT_TOLERANCE`]),
    /// on the ground plane.
    pub fn foot_contact_points(&self, f: &FrameState) -> Vec<Point3<f64>> {
        let c = self.foot_contact_corners(f);
        c.points().to_vec()
    }

    /// [`GaitPlan::foot_contact_points`] without an allocation.
    pub(crate) fn foot_contact_corners(&self, f: &FrameState) -> SoleContact {
        let (_hw, toe, heel, w) = self.geometry;
        let mut c = SoleContact {
            points: [Point3::origin(); 4],
            len: 0,
        };
        for x in [-heel, toe] {
            for y in [-0.5 * w, 0.5 * w] {
                let p = f.pose * Point3::new(x, y, 0.0);
                if p.z.abs() <= CONTACT_TOLERANCE {
                    c.points[c.len] = Point3::new(p.x, p.y, 0.0);
                    c.len += 1;
                }
            }
        }
        c
    }

    /// Signed distance (m) from the ground point `(x, y)` to the boundary of the support polygon at `inst`,
    /// positive inside: the ZMP stability margin.
    pub fn support_margin(&self, inst: &Instant, x: f64, y: f64) -> f64 {
        let hull = convex_hull(&self.contact_points(inst));
        polygon_margin(&hull, x, y)
    }

    /// Sole outline (closed polygon, world x-y) of a foot frame, for plots.
    pub fn sole_outline(&self, f: &FrameState) -> Vec<(f64, f64)> {
        let (_hw, toe, heel, w) = self.geometry;
        [
            (-heel, -0.5 * w),
            (toe, -0.5 * w),
            (toe, 0.5 * w),
            (-heel, 0.5 * w),
            (-heel, -0.5 * w),
        ]
        .iter()
        .map(|&(x, y)| {
            let p = f.pose * Point3::new(x, y, 0.0);
            (p.x, p.y)
        })
        .collect()
    }
}

/// The sole corners of one foot that touch the ground, on the ground plane ([`GaitPlan::foot_contact_corners`]):
/// at most four, in the order of [`GaitPlan::foot_contact_points`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SoleContact {
    points: [Point3<f64>; 4],
    len: usize,
}

impl SoleContact {
    /// The touching corners.
    pub(crate) fn points(&self) -> &[Point3<f64>] {
        &self.points[..self.len]
    }
}

/// Height (m) below which a sole corner counts as touching the ground.
pub const CONTACT_TOLERANCE: f64 = 1e-3;

/// Convex hull (counter-clockwise, Andrew's monotone chain) of points in the x-y plane.
pub fn convex_hull(points: &[Point3<f64>]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points.iter().map(|q| (q.x, q.y)).collect();
    p.sort_by(|a, b| a.partial_cmp(b).expect("finite contact points"));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut h: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

/// Signed distance from `(x, y)` to the boundary of a counter-clockwise convex polygon, positive inside.
pub fn polygon_margin(hull: &[(f64, f64)], x: f64, y: f64) -> f64 {
    if hull.len() < 3 {
        return f64::NEG_INFINITY;
    }
    let mut m = f64::INFINITY;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let len = (ex * ex + ey * ey).sqrt();
        if len < 1e-15 {
            continue;
        }
        // left normal points inside for a counter-clockwise polygon
        m = m.min((ex * (y - a.1) - ey * (x - a.0)) / len);
    }
    m
}
