//! Contact feasibility of the foot loads: can the ground produce the wrench each foot is asked to carry?
//!
//! Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped walking robot", reduce
//! the ground reaction to the ZMP (4.1) and share it between the feet by (4.2); nothing in the paper checks that
//! the shares are physically possible. A foot standing on rigid ground can only push (normal force > 0), can
//! only carry a tangential force up to μ times the normal force (Coulomb), and can only carry a moment whose
//! centre of pressure (CoP) lies inside the part of its sole that touches the ground — the whole sole while it is
//! flat, the toe line while it rotates about its toe (depart), the heel line while it rotates about its heel
//! (place). On a line contact the CoP must lie on that line: a line cannot resist a moment about itself.
//!
//! The ground plane is z = 0 of the world frame (on a slope the frame lies in the slope surface, so z is its
//! normal). A foot is *loaded* (in contact) where its wrench is not zero (above [`LOAD_TOLERANCE`]): (4.2)
//! gives the swing foot exactly zero while it is in the air.

use super::plan::{convex_hull, polygon_margin, FrameState, GaitPlan};
use super::FootLoad;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// Default Coulomb friction coefficient of sole and ground, when the robot data give none: rubber soles on a
/// dry indoor floor are about 0.6–0.8; 0.6 is the lower, safer end.
pub const DEFAULT_FRICTION: f64 = 0.6;

/// How far (m) a centre of pressure may lie outside its contact area before it counts as a violation: the
/// numerical noise of a CoP that (4.2) puts on a toe or heel line, well below a sole's compliance.
pub const COP_TOLERANCE: f64 = 1e-6;

/// A foot load (N, and N·m) at or below which the foot counts as unloaded: rounding of a contact coefficient a
/// few ulps from 0 at lift-off or touch-down (seen: −3.5e-14 N), far below any physical load.
pub const LOAD_TOLERANCE: f64 = 1e-9;

/// The load of one foot judged against the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootContact {
    /// The foot carries a load (its wrench is not zero).
    pub loaded: bool,
    /// Normal force (N, along the ground normal; must be > 0 while loaded).
    pub normal: f64,
    /// Tangential force |f_t| (N).
    pub tangential: f64,
    /// Friction coefficient the load needs, |f_t| / f_n (0 unloaded, +∞ for f_n ≤ 0 while loaded).
    pub friction_required: f64,
    /// Centre of pressure on the ground, world x y (m); NaN unloaded or for f_n ≤ 0.
    pub cop: (f64, f64),
    /// Signed distance (m) of the CoP inside the foot's contact area (> 0 inside; for a line contact, minus
    /// its distance from the line segment, so at best 0); NaN unloaded, −∞ for f_n ≤ 0 or no contact point.
    pub cop_margin: f64,
}

impl FootContact {
    /// An unloaded foot.
    pub const UNLOADED: FootContact = FootContact {
        loaded: false,
        normal: 0.0,
        tangential: 0.0,
        friction_required: 0.0,
        cop: (f64::NAN, f64::NAN),
        cop_margin: f64::NAN,
    };

    /// The contact of a foot whose base frame is `frame`, carrying `load` (force, moment about the frame's
    /// origin, world frame), with its contact area the sole corners of `plan` that touch the ground.
    pub fn of(plan: &GaitPlan, frame: &FrameState, load: &FootLoad) -> FootContact {
        Self::with_hull(plan, frame, load, None)
    }

    /// [`FootContact::of`] with the convex hull of the foot's contact points
    /// ([`GaitPlan::foot_contact_points`] at `frame`) when the caller has it.
    pub(crate) fn with_hull(
        plan: &GaitPlan,
        frame: &FrameState,
        load: &FootLoad,
        hull: Option<&[(f64, f64)]>,
    ) -> FootContact {
        let (f, m) = load;
        if f.norm() <= LOAD_TOLERANCE && m.norm() <= LOAD_TOLERANCE {
            return Self::UNLOADED;
        }
        let normal = f.z;
        let tangential = f.x.hypot(f.y);
        if normal <= 0.0 {
            return FootContact {
                loaded: true,
                normal,
                tangential,
                friction_required: f64::INFINITY,
                cop: (f64::NAN, f64::NAN),
                cop_margin: f64::NEG_INFINITY,
            };
        }
        // CoP c on z = 0 where the horizontal moment vanishes: M_c = M + (o − c) × F
        let o = frame.pose.translation.vector;
        let dx = (m.y + o.z * f.x) / normal;
        let dy = (o.z * f.y - m.x) / normal;
        let cop = (o.x - dx, o.y - dy);
        FootContact {
            loaded: true,
            normal,
            tangential,
            friction_required: tangential / normal,
            cop,
            cop_margin: match hull {
                Some(h) => hull_margin(h, cop),
                None => area_margin(&plan.foot_contact_points(frame), cop),
            },
        }
    }

    /// The CoP moved by a planar rigid motion (for the repeated cycles of a periodic walk).
    pub fn moved(mut self, map: impl Fn((f64, f64)) -> (f64, f64)) -> FootContact {
        if self.cop.0.is_finite() {
            self.cop = map(self.cop);
        }
        self
    }
}

/// Signed distance of `p` inside the contact area spanned by `points` (convex hull; a segment for two points).
fn area_margin(points: &[Point3<f64>], p: (f64, f64)) -> f64 {
    hull_margin(&convex_hull(points), p)
}

/// Signed distance of `p` inside the contact area with convex hull `hull` (a segment for two points).
fn hull_margin(hull: &[(f64, f64)], p: (f64, f64)) -> f64 {
    match hull.len() {
        0 => f64::NEG_INFINITY,
        1 => -(p.0 - hull[0].0).hypot(p.1 - hull[0].1),
        2 => {
            let (a, b) = (hull[0], hull[1]);
            let (ex, ey) = (b.0 - a.0, b.1 - a.1);
            let s = (((p.0 - a.0) * ex + (p.1 - a.1) * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
            -(p.0 - a.0 - s * ex).hypot(p.1 - a.1 - s * ey)
        }
        _ => polygon_margin(hull, p.0, p.1),
    }
}

/// Which condition a sample breaks first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Violation {
    /// The total normal force is ≤ 0: the robot would have to be pulled down (the ZMP is not defined).
    TotalNormalForce,
    /// A loaded foot's normal force is ≤ 0.
    NormalForce,
    /// A loaded foot needs more friction than the ground's coefficient.
    Friction,
    /// A loaded foot's CoP lies outside its contact area.
    CentreOfPressure,
    /// No share of the ground reaction between the feet is feasible (friction-aware distribution).
    NoFeasibleShare,
}

impl Violation {
    /// What it means, in words.
    pub fn describe(self) -> &'static str {
        match self {
            Violation::TotalNormalForce => {
                "total normal force <= 0 (the ground would have to pull; the ZMP is not defined)"
            }
            Violation::NormalForce => "a loaded foot's normal force <= 0 (the ground would have to pull)",
            Violation::Friction => "a foot needs more friction than the ground's coefficient",
            Violation::CentreOfPressure => "a foot's centre of pressure lies outside its contact area",
            Violation::NoFeasibleShare => {
                "no share of the ground reaction between the feet is feasible (ZMP outside the support polygon, or more friction than the ground gives)"
            }
        }
    }
}

/// The first condition that `feet` (with total normal force `total_normal`, N) break under friction
/// coefficient `mu`, if any.
pub fn violation(feet: &[FootContact; 2], total_normal: f64, mu: f64) -> Option<Violation> {
    let loaded = || feet.iter().filter(|f| f.loaded);
    if total_normal <= 0.0 {
        Some(Violation::TotalNormalForce)
    } else if loaded().any(|f| f.normal <= 0.0) {
        Some(Violation::NormalForce)
    } else if loaded().any(|f| f.friction_required > mu) {
        Some(Violation::Friction)
    } else if loaded().any(|f| f.cop_margin.is_nan() || f.cop_margin < -COP_TOLERANCE) {
        Some(Violation::CentreOfPressure)
    } else {
        None
    }
}

/// The contact figures of a run: extremes over all samples and over the feet in contact (`summary.json`'s
/// `"contact"` block).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSummary {
    /// Smallest normal force of a loaded foot (N).
    #[serde(rename = "normal_force_min_N")]
    pub normal_force_min: f64,
    /// Smallest total normal force of both feet (N).
    #[serde(rename = "total_normal_force_min_N")]
    pub total_normal_force_min: f64,
    /// Largest friction coefficient a loaded foot with f_n > 0 needs.
    pub friction_required_max: f64,
    /// The ground's friction coefficient (robot data).
    pub friction_coefficient: f64,
    /// Smallest CoP margin of a loaded foot with f_n > 0 inside its contact area (m).
    #[serde(rename = "cop_margin_min_m")]
    pub cop_margin_min: f64,
    /// Every sample's contact is feasible.
    pub feasible: bool,
    /// Time of the first infeasible sample (s).
    #[serde(rename = "first_violation_s")]
    pub first_violation: Option<f64>,
    /// What the first infeasible sample breaks.
    pub first_violation_kind: Option<Violation>,
}

impl ContactSummary {
    /// Before the first sample.
    pub fn new(mu: f64) -> Self {
        ContactSummary {
            normal_force_min: f64::INFINITY,
            total_normal_force_min: f64::INFINITY,
            friction_required_max: 0.0,
            friction_coefficient: mu,
            cop_margin_min: f64::INFINITY,
            feasible: true,
            first_violation: None,
            first_violation_kind: None,
        }
    }

    /// Adds the sample at time `t`; returns its violation if it is the run's first.
    pub fn add(&mut self, t: f64, feet: &[FootContact; 2], total_normal: f64) -> Option<Violation> {
        self.total_normal_force_min = self.total_normal_force_min.min(total_normal);
        // friction and CoP are defined only while the foot pushes (f_n > 0); a foot that would have to pull is
        // counted by the normal force and the flag, so the extremes stay finite numbers in JSON
        for f in feet.iter().filter(|f| f.loaded) {
            self.normal_force_min = self.normal_force_min.min(f.normal);
            if f.normal > 0.0 {
                self.friction_required_max = self.friction_required_max.max(f.friction_required);
                if f.cop_margin.is_finite() {
                    self.cop_margin_min = self.cop_margin_min.min(f.cop_margin);
                }
            }
        }
        let v = violation(feet, total_normal, self.friction_coefficient)?;
        if !self.feasible {
            return None;
        }
        self.feasible = false;
        self.first_violation = Some(t);
        self.first_violation_kind = Some(v);
        Some(v)
    }

    /// Adds a sample at time `t` that breaks `v` outright (no foot figures, e.g. no feasible share exists).
    pub fn add_infeasible(&mut self, t: f64, v: Violation) {
        if self.feasible {
            self.feasible = false;
            self.first_violation = Some(t);
            self.first_violation_kind = Some(v);
        }
    }

    /// One line for logs and warnings: the first violation with the figures, or that all is feasible.
    pub fn message(&self) -> String {
        match (self.first_violation, self.first_violation_kind) {
            (Some(t), Some(v)) => format!(
                "contact infeasible from t = {t:.3} s: {}; over the run: min foot normal force {:.2} N, min total normal force {:.2} N, friction needed up to {:.3} (ground {:.2}), min CoP margin {:.1} mm",
                v.describe(),
                self.normal_force_min,
                self.total_normal_force_min,
                self.friction_required_max,
                self.friction_coefficient,
                self.cop_margin_min * 1e3
            ),
            _ => format!(
                "contact feasible: min foot normal force {:.2} N, friction needed up to {:.3} (ground {:.2}), min CoP margin {:.1} mm",
                self.normal_force_min,
                self.friction_required_max,
                self.friction_coefficient,
                self.cop_margin_min * 1e3
            ),
        }
    }
}

/// One sample's violation message for a log: time, what, and the feet's figures.
pub fn violation_message(
    t: f64,
    v: Violation,
    feet: &[FootContact; 2],
    total_normal: f64,
    mu: f64,
) -> String {
    let foot = |f: &FootContact| {
        if f.loaded {
            format!(
                "f_n {:.2} N, |f_t| {:.2} N (needs mu {:.3}), CoP margin {:.1} mm",
                f.normal,
                f.tangential,
                f.friction_required,
                f.cop_margin * 1e3
            )
        } else {
            "unloaded".to_string()
        }
    };
    format!(
        "contact infeasible at t = {t:.4} s: {} (ground mu = {mu}); total normal force {total_normal:.2} N; left foot: {}; right foot: {}",
        v.describe(),
        foot(&feet[0]),
        foot(&feet[1])
    )
}

/// Edges of the friction pyramid at each contact vertex: an octagonal pyramid inscribed in the Coulomb cone
/// (every combination needs at most μ; a force along the cone's surface between two edges is given up, at most
/// 1 − cos 22.5° = 7.6 % of the tangential capacity).
const PYRAMID_EDGES: usize = 8;

/// The friction-aware distribution: the ground reaction `ground` (about the world origin) shared by the feet as
/// forces at the corners of each sole that touch the ground, each inside the friction pyramid of coefficient
/// `mu`, with the smallest sum of squared edge forces. By construction every foot then pushes, needs no more
/// friction than `mu` and has its centre of pressure inside its contact area; the total wrench is that of
/// `ground` (to rounding). `paper` is the share of (4.2): where it is feasible it is returned unchanged, so
/// this rule never needs more friction than (4.2) where (4.2) would do. `None` when no such distribution
/// exists (e.g. a total normal force ≤ 0, or a ZMP outside the support polygon).
///
/// Solved as the dual of `min ½|λ|²` s.t. `Aλ = w, λ ≥ 0` (λ = max(0, Aᵀν)) by a semi-smooth Newton method
/// on the six multipliers ν, with a backtracking line search on the concave dual.
pub fn distribute_feasible(
    plan: &GaitPlan,
    frames: [&FrameState; 2],
    ground: &crate::dynamics::Wrench,
    paper: (&FootLoad, &FootLoad),
    mu: f64,
) -> Option<(FootLoad, FootLoad)> {
    use nalgebra::{DMatrix, DVector, Matrix6, Vector3, Vector6};
    let feet = [
        FootContact::of(plan, frames[0], paper.0),
        FootContact::of(plan, frames[1], paper.1),
    ];
    if ground.force.z <= 0.0 {
        return None;
    }
    if violation(&feet, ground.force.z, mu).is_none() {
        return Some((*paper.0, *paper.1));
    }
    let verts: [Vec<Point3<f64>>; 2] = frames.map(|f| plan.foot_contact_points(f));
    let n_v = verts[0].len() + verts[1].len();
    if n_v == 0 {
        return None;
    }
    // reference point: the centroid of the vertices, for conditioning
    let c = verts
        .iter()
        .flatten()
        .fold(Vector3::zeros(), |a, p| a + p.coords)
        / n_v as f64;
    let edges: Vec<Vector3<f64>> = (0..PYRAMID_EDGES)
        .map(|k| {
            let th = std::f64::consts::TAU * k as f64 / PYRAMID_EDGES as f64;
            Vector3::new(mu * th.cos(), mu * th.sin(), 1.0).normalize()
        })
        .collect();
    let n = n_v * PYRAMID_EDGES;
    let mut a = DMatrix::<f64>::zeros(6, n);
    let mut col = 0;
    for p in verts.iter().flatten() {
        let r = p.coords - c;
        for u in &edges {
            a.fixed_view_mut::<3, 1>(0, col).copy_from(u);
            a.fixed_view_mut::<3, 1>(3, col).copy_from(&r.cross(u));
            col += 1;
        }
    }
    let m_c = ground.moment - c.cross(&ground.force);
    let w = Vector6::new(
        ground.force.x,
        ground.force.y,
        ground.force.z,
        m_c.x,
        m_c.y,
        m_c.z,
    );
    let w_d = DVector::from_column_slice(w.as_slice());
    let scale = w.norm().max(1e-300);
    let lambda_of = |nu: &Vector6<f64>| -> DVector<f64> {
        (a.transpose() * DVector::from_column_slice(nu.as_slice())).map(|x| x.max(0.0))
    };
    let dual = |nu: &Vector6<f64>| -> f64 {
        let l = lambda_of(nu);
        w.dot(nu) - 0.5 * l.norm_squared()
    };
    // start from the unconstrained minimum-norm solution's multipliers
    let aat: Matrix6<f64> = Matrix6::from_iterator((&a * a.transpose()).iter().copied());
    let mut nu = aat.lu().solve(&w)?;
    let mut lambda = lambda_of(&nu);
    for _ in 0..200 {
        let res = &w_d - &a * &lambda;
        if res.norm() <= 1e-12 * scale {
            break;
        }
        let active: Vec<usize> = (0..n).filter(|&i| lambda[i] > 0.0).collect();
        let mut h = Matrix6::<f64>::zeros();
        for &i in &active {
            let ci = a.column(i);
            h += ci * ci.transpose();
        }
        let reg = 1e-12 * h.trace().max(1e-12);
        let g = Vector6::from_iterator(res.iter().copied());
        let step = (h + Matrix6::identity() * reg).lu().solve(&g)?;
        // backtracking on the concave dual
        let (d0, slope) = (dual(&nu), g.dot(&step));
        let mut t = 1.0;
        while t > 1e-12 && dual(&(nu + step * t)) < d0 + 1e-4 * t * slope {
            t *= 0.5;
        }
        nu += step * t;
        if !nu.iter().all(|x| x.is_finite()) || nu.norm() > 1e15 {
            return None;
        }
        lambda = lambda_of(&nu);
    }
    if (&w_d - &a * &lambda).norm() > 1e-9 * scale {
        return None;
    }
    let mut loads = [(Vector3::zeros(), Vector3::zeros()); 2];
    let mut col = 0;
    for (s, vs) in verts.iter().enumerate() {
        let o = frames[s].pose.translation.vector;
        for p in vs {
            for u in &edges {
                let f = u * lambda[col];
                loads[s].0 += f;
                loads[s].1 += (p.coords - o).cross(&f);
                col += 1;
            }
        }
    }
    Some((loads[0], loads[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_margin_is_minus_the_distance() {
        let pts = [Point3::new(0.0, -0.06, 0.0), Point3::new(0.0, 0.06, 0.0)];
        assert_eq!(area_margin(&pts, (0.0, 0.0)), 0.0);
        assert!((area_margin(&pts, (0.01, 0.0)) + 0.01).abs() < 1e-15);
        assert!((area_margin(&pts, (0.0, 0.1)) + 0.04).abs() < 1e-15);
    }

    #[test]
    fn violations_in_order_of_severity() {
        let ok = FootContact {
            loaded: true,
            normal: 100.0,
            tangential: 10.0,
            friction_required: 0.1,
            cop: (0.0, 0.0),
            cop_margin: 0.01,
        };
        assert_eq!(violation(&[ok, FootContact::UNLOADED], 100.0, 0.6), None);
        assert_eq!(
            violation(&[ok, FootContact::UNLOADED], -1.0, 0.6),
            Some(Violation::TotalNormalForce)
        );
        let slip = FootContact {
            friction_required: 0.7,
            ..ok
        };
        assert_eq!(
            violation(&[ok, slip], 200.0, 0.6),
            Some(Violation::Friction)
        );
        let off = FootContact {
            cop_margin: -0.002,
            ..ok
        };
        assert_eq!(
            violation(&[off, ok], 200.0, 0.6),
            Some(Violation::CentreOfPressure)
        );
        let mut s = ContactSummary::new(0.6);
        assert_eq!(s.add(0.0, &[ok, ok], 200.0), None);
        assert_eq!(
            s.add(0.1, &[off, ok], 200.0),
            Some(Violation::CentreOfPressure)
        );
        assert_eq!(
            s.add(0.2, &[slip, ok], 200.0),
            None,
            "only the first is reported"
        );
        assert!(!s.feasible);
        assert_eq!(s.first_violation, Some(0.1));
        assert_eq!(s.friction_required_max, 0.7);
    }
}
