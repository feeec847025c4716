//! The biped of Kim & Kim: leg chains (Table 2), mass data (Table 3) and the geometry the paper omits, read
//! from `data/biped.toml`. Builds the two leg chains (foot {L0} → hip-joint centre {L6}), the trunk chain
//! (TB → {T2}) and the constant transforms between them, and the whole robot as a floating-base
//! [`Tree`] rooted at the hip link (the URDF export and the independent dynamics check).

use super::error::{check_positive, check_range, GaitError, Result};
use crate::dynamics::tree::{Tree, TreeJoint};
use crate::dynamics::{Body, ChainDynamics};
use crate::kinematics::{Chain, DhParam, Pose};
use nalgebra::{Matrix3, Rotation3, SVector, Translation3, Vector3};
use serde::Deserialize;

/// Robot data file as written in TOML.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// |g| (m/s²).
    pub gravity: f64,
    /// Coulomb friction coefficient of sole and ground (default [`super::contact::DEFAULT_FRICTION`]).
    #[serde(default = "default_friction")]
    pub friction_coefficient: f64,
    /// Foot and hip geometry.
    pub geometry: GeometryConfig,
    /// Leg chain (both legs).
    pub leg: LegConfig,
    /// Hip link.
    pub hip: BodyConfig,
    /// Trunk part.
    pub trunk: TrunkConfig,
}

fn default_friction() -> f64 {
    super::contact::DEFAULT_FRICTION
}

/// Geometry values (m).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryConfig {
    /// H_w.
    pub hip_width: f64,
    /// F_F.
    pub toe: f64,
    /// F_H.
    pub heel: f64,
    /// First ankle axis above the sole.
    pub ankle_height: f64,
    /// Hip centre of mass above the hip-joint centres.
    pub hip_drop: f64,
    /// Sole width.
    pub sole_width: f64,
}

/// Leg chain data.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegConfig {
    /// Six DH joints, foot to hip.
    pub joints: Vec<DhParam>,
    /// Columns x0, y0, z0 of {L0} in the foot base frame.
    pub l0_axes_in_foot: [[f64; 3]; 3],
    /// Joint angles of the straight vertical leg (defines the hip orientation on {L6}).
    pub home: [f64; 6],
    /// Massive links.
    pub bodies: Vec<LegBodyConfig>,
}

/// One massive leg link.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegBodyConfig {
    /// Name (Table 3).
    pub name: String,
    /// DH frame index 0..=6.
    pub frame: usize,
    /// kg.
    pub mass: f64,
    /// m, in the frame.
    pub com: [f64; 3],
    /// Principal moments along the frame axes (kg·m²).
    pub inertia: [f64; 3],
}

/// Mass data of a body.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    /// kg.
    pub mass: f64,
    /// m.
    pub com: [f64; 3],
    /// Principal moments (kg·m²).
    pub inertia: [f64; 3],
}

/// Trunk part data.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrunkConfig {
    /// Waist joints above TB (m).
    pub waist_height: f64,
    /// Trunk centre of mass from the waist (m).
    pub com_distance: f64,
    /// kg.
    pub mass: f64,
    /// Principal moments along {T2} (kg·m²).
    pub inertia: [f64; 3],
    /// Left shoulder (arm mount) relative to the trunk centre of mass {T2}, in the trunk's upright axes
    /// (x forward, y left, z up when T1 = T2 = 0) (m); the right shoulder is mirrored in y.
    #[serde(default = "default_shoulder")]
    pub shoulder: [f64; 3],
}

fn default_shoulder() -> [f64; 3] {
    [0.0, 0.22, 0.15]
}

/// Which leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Left leg (+y side).
    Left,
    /// Right leg.
    Right,
}

impl Side {
    /// `left` / `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
    /// +1 for left, −1 for right (lateral sign).
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
    /// The other leg.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
    /// URDF/CSV joint-name prefix.
    pub fn prefix(self) -> &'static str {
        match self {
            Side::Left => "L",
            Side::Right => "R",
        }
    }
}

/// One leg: chain with its foot as base body, and the constant transforms to the foot base frame and the hip.
#[derive(Clone, Debug)]
pub struct Leg {
    /// Foot {L0} → {L6}; base body = foot.
    pub dynamics: ChainDynamics<6>,
    /// Pose of {L0} in the foot base frame (LB).
    pub foot_to_l0: Pose,
    /// Pose of {L6} in the hip frame (TB).
    pub hip_to_l6: Pose,
    /// Reference angles for the IK branch.
    pub home: SVector<f64, 6>,
}

/// The whole biped, immutable.
#[derive(Clone, Debug)]
pub struct BipedRobot {
    /// Left leg.
    pub left: Leg,
    /// Right leg.
    pub right: Leg,
    /// Trunk part on TB: T1 (pitch), T2 (roll); {T2} at the trunk centre of mass.
    pub trunk: ChainDynamics<2>,
    /// Hip link at TB.
    pub hip: Body,
    /// |g| (m/s²).
    pub gravity: f64,
    /// Coulomb friction coefficient of sole and ground.
    pub friction_coefficient: f64,
    /// Geometry as configured.
    pub geometry: GeometryConfig,
    /// Pose of the shoulder frames [left, right] in {T2}: origin at the shoulder, axes those of TB when the
    /// trunk is upright (x forward, y left, z up). The arms' base frames.
    pub shoulders: [Pose; 2],
}

/// Built-in robot data (`data/biped.toml`).
pub const DEFAULT_ROBOT_TOML: &str = include_str!("../../data/biped.toml");

fn body_of(mass: f64, com: [f64; 3], j: [f64; 3], what: &str) -> Result<Body> {
    check_range(&format!("{what}.mass"), mass, 0.0, 1e4)?;
    for (k, v) in com.iter().enumerate() {
        check_range(&format!("{what}.com[{k}]"), *v, -10.0, 10.0)?;
    }
    for (k, v) in j.iter().enumerate() {
        check_range(&format!("{what}.inertia[{k}]"), *v, 0.0, 1e3)?;
    }
    Ok(Body::new(mass, Vector3::from(com), Vector3::from(j)))
}

impl Leg {
    /// The leg's world poses of its foot base frame's {L0}.
    pub fn l0_pose(&self, foot: &Pose) -> Pose {
        foot * self.foot_to_l0
    }
}

impl BipedRobot {
    /// Robot from the built-in data file.
    pub fn default_robot() -> Self {
        Self::from_toml(DEFAULT_ROBOT_TOML, "<built-in data/biped.toml>")
            .expect("built-in robot data is valid")
    }

    /// Robot from TOML text; `origin` names the source in error messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self> {
        let cfg: RobotConfig = toml::from_str(text).map_err(|e| GaitError::Config {
            path: origin.into(),
            message: e.to_string(),
        })?;
        Self::from_config(cfg)
    }

    /// Robot from parsed data, validated.
    pub fn from_config(cfg: RobotConfig) -> Result<Self> {
        let g = &cfg.geometry;
        check_positive("gravity", cfg.gravity, 100.0)?;
        check_positive("friction_coefficient", cfg.friction_coefficient, 10.0)?;
        check_positive("geometry.hip_width", g.hip_width, 5.0)?;
        check_positive("geometry.toe", g.toe, 5.0)?;
        check_positive("geometry.heel", g.heel, 5.0)?;
        check_positive("geometry.ankle_height", g.ankle_height, 5.0)?;
        check_range("geometry.hip_drop", g.hip_drop, -5.0, 5.0)?;
        check_positive("geometry.sole_width", g.sole_width, 5.0)?;
        if cfg.leg.joints.len() != 6 {
            return Err(GaitError::Parameter {
                name: "leg.joints".into(),
                value: cfg.leg.joints.len() as f64,
                limit: "the leg needs exactly 6 DH joints (Table 2)".into(),
            });
        }
        for (k, j) in cfg.leg.joints.iter().enumerate() {
            check_range(&format!("leg.joints[{k}].a"), j.a, -5.0, 5.0)?;
            check_range(&format!("leg.joints[{k}].d"), j.d, -5.0, 5.0)?;
            check_range(&format!("leg.joints[{k}].alpha"), j.alpha, -7.0, 7.0)?;
        }
        let joints: [DhParam; 6] = std::array::from_fn(|k| cfg.leg.joints[k]);
        let ax = cfg.leg.l0_axes_in_foot;
        let r = Matrix3::from_columns(&[
            Vector3::from(ax[0]),
            Vector3::from(ax[1]),
            Vector3::from(ax[2]),
        ]);
        if (r.transpose() * r - Matrix3::identity()).norm() > 1e-9
            || (r.determinant() - 1.0).abs() > 1e-9
        {
            return Err(GaitError::Parameter {
                name: "leg.l0_axes_in_foot".into(),
                value: r.determinant(),
                limit: "columns must be a right-handed orthonormal frame (determinant 1)".into(),
            });
        }
        let foot_to_l0 = Pose::from_parts(
            Translation3::new(0.0, 0.0, g.ankle_height),
            Rotation3::from_matrix_unchecked(r),
        );
        let mut base_body = Body::ZERO;
        let mut bodies = [Body::ZERO; 6];
        for b in &cfg.leg.bodies {
            let body = body_of(b.mass, b.com, b.inertia, &format!("leg.bodies.{}", b.name))?;
            match b.frame {
                0 => base_body = body,
                1..=6 => bodies[b.frame - 1] = body,
                f => {
                    return Err(GaitError::Parameter {
                        name: format!("leg.bodies.{}.frame", b.name),
                        value: f as f64,
                        limit: "must be a DH frame 0..=6".into(),
                    })
                }
            }
        }
        let home = SVector::<f64, 6>::from(cfg.leg.home);
        let chain = Chain::new(joints);
        // {L6} at home relative to the foot base frame: the hip frame is level and aligned with the foot
        let l6_home = foot_to_l0 * chain.forward(&home)[5];
        let make_leg = |side: Side| {
            let hip_to_l6 = Pose::from_parts(
                Translation3::new(0.0, side.sign() * 0.5 * g.hip_width, -g.hip_drop),
                l6_home.rotation,
            );
            Leg {
                dynamics: ChainDynamics {
                    chain: chain.clone(),
                    base_body,
                    bodies,
                },
                foot_to_l0,
                hip_to_l6,
                home,
            }
        };
        let t = &cfg.trunk;
        check_range("trunk.waist_height", t.waist_height, -5.0, 5.0)?;
        check_positive("trunk.com_distance", t.com_distance, 5.0)?;
        let trunk_body = body_of(t.mass, [0.0; 3], t.inertia, "trunk")?;
        // {T0}: x up, y forward, z left (pitch axis); T1 turns about z0 then twists -90° so that z1 = forward
        let t0 = Pose::from_parts(
            Translation3::new(0.0, 0.0, t.waist_height),
            Rotation3::from_matrix_unchecked(Matrix3::new(
                0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0,
            )),
        );
        let trunk_chain = Chain {
            base: t0,
            joints: [
                DhParam::new(0.0, -std::f64::consts::FRAC_PI_2, 0.0),
                DhParam::new(t.com_distance, 0.0, 0.0),
            ],
        };
        let trunk = ChainDynamics {
            chain: trunk_chain,
            base_body: Body::ZERO,
            bodies: [Body::ZERO, trunk_body],
        };
        let hip = body_of(cfg.hip.mass, cfg.hip.com, cfg.hip.inertia, "hip")?;
        for (k, v) in t.shoulder.iter().enumerate() {
            check_range(&format!("trunk.shoulder[{k}]"), *v, -5.0, 5.0)?;
        }
        // {T2} in TB with the trunk upright; the shoulder frames keep TB's axes in that pose
        let t2_up = trunk.chain.forward(&nalgebra::Vector2::zeros())[1].rotation;
        let shoulders = [1.0, -1.0].map(|sign: f64| {
            let p = Vector3::new(t.shoulder[0], sign * t.shoulder[1], t.shoulder[2]);
            Pose::from_parts(Translation3::from(t2_up.inverse() * p), t2_up.inverse())
        });
        Ok(Self {
            left: make_leg(Side::Left),
            right: make_leg(Side::Right),
            trunk,
            hip,
            gravity: cfg.gravity,
            friction_coefficient: cfg.friction_coefficient,
            geometry: cfg.geometry,
            shoulders,
        })
    }

    /// The same robot with a point mass `mass_each` (kg) fixed on the trunk body {T2} at `offset` (m) from each
    /// shoulder in its shoulder frame (mirrored in y for the right one): what a trunk plan sees of an expected
    /// load carried by the arms, taken as rigid.
    pub fn with_shoulder_loads(&self, mass_each: f64, offset: Vector3<f64>) -> Result<BipedRobot> {
        self.with_shoulder_bodies(mass_each, offset, &Matrix3::zeros())
    }

    /// [`BipedRobot::with_shoulder_loads`] with each load a rigid body: `inertia_each` is its inertia tensor
    /// about its own centre (kg·m²) in the left shoulder frame, mirrored in y for the right side (e.g. an arm
    /// holding a payload, frozen in its working pose).
    pub fn with_shoulder_bodies(
        &self,
        mass_each: f64,
        offset: Vector3<f64>,
        inertia_each: &Matrix3<f64>,
    ) -> Result<BipedRobot> {
        check_range("shoulder load", mass_each, 0.0, 1e3)?;
        for (k, v) in inertia_each.iter().enumerate() {
            check_range(&format!("shoulder load inertia[{k}]"), *v, -1e3, 1e3)?;
        }
        for (k, v) in offset.iter().enumerate() {
            check_range(&format!("shoulder load offset[{k}]"), *v, -5.0, 5.0)?;
        }
        let mut r = self.clone();
        let b = &mut r.trunk.bodies[1];
        let points = [1.0, -1.0].map(|sign| {
            let o = Vector3::new(offset.x, sign * offset.y, offset.z);
            let k = if sign > 0.0 { 0 } else { 1 };
            (self.shoulders[k] * nalgebra::Point3::from(o)).coords
        });
        let m = b.mass + 2.0 * mass_each;
        if m <= 0.0 {
            return Ok(r);
        }
        let c = (b.mass * b.com + mass_each * (points[0] + points[1])) / m;
        // parallel axes: I_c' = I_c + Σ m (|d|² 1 − d dᵀ) for every mass moved to the new centre
        let shift = |mass: f64, d: Vector3<f64>| {
            mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
        };
        let mut inertia = b.inertia + shift(b.mass, b.com - c);
        let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
        for (k, p) in points.into_iter().enumerate() {
            let own = if k == 0 {
                *inertia_each
            } else {
                mirror * inertia_each * mirror
            };
            let r = self.shoulders[k].rotation;
            inertia += shift(mass_each, p - c) + r.matrix() * own * r.matrix().transpose();
        }
        b.mass = m;
        b.com = c;
        b.inertia = inertia;
        Ok(r)
    }

    /// The leg on `side`.
    pub fn leg(&self, side: Side) -> &Leg {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// Total mass (kg).
    pub fn total_mass(&self) -> f64 {
        self.left.dynamics.total_mass()
            + self.right.dynamics.total_mass()
            + self.trunk.total_mass()
            + self.hip.mass
    }

    /// Joint names in the order of the CSV and the tree: `L1`…`L6`, `R1`…`R6`, `T1`, `T2`.
    pub fn joint_names() -> [String; 14] {
        std::array::from_fn(|k| match k {
            0..=5 => format!("L{}", k + 1),
            6..=11 => format!("R{}", k - 5),
            _ => format!("T{}", k - 11),
        })
    }

    /// The whole robot as a floating-base tree rooted at the hip link (frame TB).
    ///
    /// Legs run from the hip to the foot, so each DH joint is reversed: the joint `Li` connects link `i`
    /// (parent) to link `i−1` (child) with ${}^{i}T_{i-1} = R_x(-\alpha_i)T_x(-a_i)T_z(-d_i)R_z(-q_i)$, i.e.
    /// placement $R_x(-\alpha_i)T_x(-a_i)T_z(-d_i)$ and axis $-z$; body frames equal the DH frames, so joint
    /// angles equal the model's q. The trunk joints keep their direction (body frame = $\{T_{k-1}\}R_z(q)$).
    /// Generalised coordinates are ordered `L1…L6, R1…R6, T1, T2` by [`BipedRobot::tree_q`].
    pub fn tree(&self) -> Tree {
        let mut t = Tree::new("hip", self.hip);
        for side in [Side::Left, Side::Right] {
            let leg = self.leg(side);
            let p = side.prefix();
            let link6 = t.add(
                &format!("{p}link6"),
                &format!("{p}fix6"),
                0,
                leg.hip_to_l6,
                TreeJoint::Fixed,
                leg.dynamics.bodies[5],
            );
            let mut parent = link6;
            for i in (1..=6).rev() {
                let j = leg.dynamics.chain.joints[i - 1];
                let placement = Pose::from_parts(
                    Translation3::identity(),
                    Rotation3::from_axis_angle(&Vector3::x_axis(), -j.alpha),
                ) * Pose::translation(-j.a, 0.0, -j.d)
                    * Pose::from_parts(
                        Translation3::identity(),
                        Rotation3::from_axis_angle(&Vector3::z_axis(), -j.theta_offset),
                    );
                let child_body = if i == 1 {
                    leg.dynamics.base_body
                } else {
                    leg.dynamics.bodies[i - 2]
                };
                let name = if i == 1 {
                    format!("{p}foot")
                } else {
                    format!("{p}link{}", i - 1)
                };
                parent = t.add(
                    &name,
                    &format!("{p}{i}"),
                    parent,
                    placement,
                    TreeJoint::Revolute {
                        axis: -Vector3::z_axis(),
                    },
                    child_body,
                );
            }
        }
        // trunk: grafted on the hip with {T0} at its chain base; bodies trunk1, trunk2, joints T1, T2
        t.add_chain(0, &self.trunk.chain.base, &self.trunk, "trunk", "T");
        t
    }

    /// Tree coordinates from the model's joint vector (order `L1…L6, R1…R6, T1, T2`) — the tree adds joints
    /// in the order `L6…L1, R6…R1, T1, T2`.
    pub fn tree_q(q: &[f64; 14]) -> Vec<f64> {
        let mut v = Vec::with_capacity(14);
        v.extend((0..6).rev().map(|k| q[k]));
        v.extend((6..12).rev().map(|k| q[k]));
        v.extend_from_slice(&q[12..14]);
        v
    }

    /// Inverse of [`BipedRobot::tree_q`].
    pub fn from_tree_q(v: &[f64]) -> [f64; 14] {
        let mut q = [0.0; 14];
        for k in 0..6 {
            q[k] = v[5 - k];
            q[6 + k] = v[11 - k];
        }
        q[12] = v[12];
        q[13] = v[13];
        q
    }
}
