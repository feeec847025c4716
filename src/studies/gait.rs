//! The gait study of Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped
//! walking robot": one of the three walking experiments of Table 4 (one or more periodic two-step cycles), or
//! any walk of a gait configuration file, through the four stages of the paper (trajectories (2.4)–(2.10), leg
//! IK, the trunk equation (3.5) with (3.6), ground reaction (4.1)–(4.2) and joint torques (4.3)–(4.4)).
//!
//! [`prepare`] reads the input into a [`GaitCase`], [`run`] simulates it into a [`GaitStudy`]: its figures
//! ([`GaitSummary`], written as `summary.json`) and its files ([`GaitStudy::files`]: `gait.csv`, the summary
//! and the figures of Figs. 6–8 as SVG and PNG).

use super::StudyError;
use crate::gait::config::GaitConfig;
use crate::gait::contact::{
    distribute_feasible, violation, ContactSummary, FootContact, Violation,
};
use crate::gait::plan::Phase;
use crate::gait::{
    experiment, simulate, BipedRobot, GaitError, GaitPlan, GaitResult, Side, WalkingParams,
    ZmpDesign,
};
use crate::io::csv::{Cell, Table};
use crate::io::plot::{Chart, Figure, Legend, Series, Stick, WalkScene};
use crate::io::IoError;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What to walk.
#[derive(Clone, Debug, PartialEq)]
pub enum GaitInput {
    /// Experiment `n` of Table 4 (1 flat, 2 slope, 3 turning): `cycles` periodic two-step cycles sampled
    /// every `dt` s, on the robot of `data/biped.toml`.
    Experiment { n: u32, cycles: usize, dt: f64 },
    /// A gait configuration file (see `crate::gait::config`), with its robot file if it names one.
    Config(PathBuf),
}

/// A walk ready to simulate.
#[derive(Clone, Debug)]
pub struct GaitCase {
    pub robot: BipedRobot,
    pub plan: GaitPlan,
    /// Sample spacing (s).
    pub dt: f64,
    /// Name of the case in titles and the summary.
    pub label: String,
}

/// Reads `input` into a walk: the experiment's parameters or the configuration file and its robot.
pub fn prepare(input: &GaitInput) -> Result<GaitCase, StudyError> {
    match input {
        GaitInput::Experiment { n, cycles, dt } => {
            let e = experiment(*n)?;
            let robot = BipedRobot::default_robot();
            let plan = GaitPlan::cyclic(&robot, &e.params, *cycles, ZmpDesign::default())?;
            Ok(GaitCase {
                robot,
                plan,
                dt: *dt,
                label: format!("Experiment {n} ({})", e.description),
            })
        }
        GaitInput::Config(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| IoError::file(path, e))?;
            let cfg = GaitConfig::from_toml(&text, &path.display().to_string())?;
            let robot = match &cfg.robot {
                None => BipedRobot::default_robot(),
                Some(r) => {
                    let rp = path.parent().unwrap_or(Path::new(".")).join(r);
                    let t = std::fs::read_to_string(&rp).map_err(|e| GaitError::Config {
                        path: rp.display().to_string(),
                        message: e.to_string(),
                    })?;
                    BipedRobot::from_toml(&t, &rp.display().to_string())?
                }
            };
            let plan = cfg.plan(&robot)?;
            Ok(GaitCase {
                robot,
                plan,
                dt: cfg.dt,
                label: path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            })
        }
    }
}

/// The figures of a walk (`summary.json`; its keys are written in sorted order).
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitSummary {
    /// Name of the case.
    pub case: String,
    /// The walking parameters (Table 4).
    pub parameters: WalkingParams,
    /// Boundary condition of the trunk motion (`Periodic`, (3.6), or `RestToRest`).
    pub boundary: String,
    pub duration_s: f64,
    pub dt_s: f64,
    pub samples: usize,
    /// Gravitational acceleration (m/s²), world frame.
    pub gravity: [f64; 3],
    pub total_mass_kg: f64,
    /// Boundary residual of the trunk solution (angles and rates).
    pub trunk_boundary_residual: f64,
    pub trunk_newton_iterations: usize,
    /// Largest distance between the ZMP of the computed motion and the planned ZMP (m).
    pub max_zmp_error_m: f64,
    /// Smallest distance of the ZMP inside the support polygon (m; < 0 outside).
    pub min_zmp_margin_m: f64,
    pub zmp_forward_offset_m: f64,
    pub zmp_inset_m: f64,
    /// Largest |torque| of each joint `L1…L6, R1…R6, T1, T2` (N·m).
    pub max_abs_torque_Nm: BTreeMap<String, f64>,
    /// Smallest and largest angle of each joint (rad).
    pub joint_range_rad: BTreeMap<String, [f64; 2]>,
    /// Whether the ground can produce the foot loads (4.2) asks for: normal forces, friction, centres of
    /// pressure ([`crate::gait::contact`]).
    pub contact: ContactSummary,
    /// The same figures for the friction-aware share of the same ground reaction
    /// ([`crate::gait::contact::distribute_feasible`]), reported beside (4.2), which stays the rule of the
    /// reproduction.
    pub contact_friction_aware: ContactSummary,
}

impl GaitSummary {
    /// Largest |torque| of the leg joints (N·m).
    pub fn max_leg_torque(&self) -> f64 {
        self.max_abs_torque_Nm
            .iter()
            .filter(|(k, _)| k.starts_with(['L', 'R']))
            .fold(0.0, |m, (_, v)| m.max(*v))
    }

    /// Largest |torque| of the trunk joints (N·m).
    pub fn max_trunk_torque(&self) -> f64 {
        self.max_abs_torque_Nm
            .iter()
            .filter(|(k, _)| k.starts_with('T'))
            .fold(0.0, |m, (_, v)| m.max(*v))
    }

    /// Largest |angle| of the trunk joints (rad).
    pub fn max_trunk_angle(&self) -> f64 {
        self.joint_range_rad
            .iter()
            .filter(|(k, _)| k.starts_with('T'))
            .flat_map(|(_, r)| r.iter())
            .fold(0.0, |m, v| m.max(v.abs()))
    }
}

/// A simulated walk: the figures and the motion.
#[derive(Clone, Debug, Serialize)]
pub struct GaitStudy {
    /// The figures.
    pub summary: GaitSummary,
    /// The motion, sample by sample (published as `gait.csv`, not as JSON).
    #[serde(skip)]
    pub result: GaitResult,
    /// The robot that walked.
    #[serde(skip)]
    pub robot: BipedRobot,
}

/// Simulates `case`.
pub fn run(case: GaitCase) -> Result<GaitStudy, StudyError> {
    let result = simulate(&case.robot, case.plan, case.dt)?;
    let summary = summary(&result, &case.robot, &case.label);
    Ok(GaitStudy {
        summary,
        result,
        robot: case.robot,
    })
}

impl GaitStudy {
    /// The output files (name, bytes): `gait.csv`, `summary.json` and the figures `stick_figure`, `zmp`,
    /// `torque_trunk`, `torque_left_leg`, `torque_right_leg`, `torque_legs`, each as `.svg` and `.png`.
    pub fn files(&self) -> Result<Vec<(String, Vec<u8>)>, StudyError> {
        let json = crate::io::json_sorted_pretty(&self.summary)
            .map_err(|e| StudyError::json("the gait summary", e))?;
        let mut files = vec![
            (
                "gait.csv".to_string(),
                csv(&self.result, self.robot.friction_coefficient).into_bytes(),
            ),
            ("summary.json".to_string(), json.into_bytes()),
        ];
        files.extend(plots(&self.result, &self.robot, &self.summary.case)?);
        Ok(files)
    }
}

/// Figures of a run.
fn summary(result: &GaitResult, robot: &BipedRobot, label: &str) -> GaitSummary {
    let s = &result.samples;
    let zmp_err = s
        .iter()
        .map(|x| (x.zmp.0 - x.zmp_plan.0).hypot(x.zmp.1 - x.zmp_plan.1))
        .fold(0.0, f64::max);
    let margin = s.iter().map(|x| x.zmp_margin).fold(f64::INFINITY, f64::min);
    let mu = robot.friction_coefficient;
    let mut contact = ContactSummary::new(mu);
    let mut aware = ContactSummary::new(mu);
    for x in s {
        contact.add(x.t, &x.foot_contact, x.ground.force.z);
        let frames = [&x.left_foot, &x.right_foot];
        match distribute_feasible(
            &result.plan,
            frames,
            &x.ground,
            (&x.left_wrench, &x.right_wrench),
            mu,
        ) {
            Some((l, r)) => {
                let feet = [
                    FootContact::of(&result.plan, frames[0], &l),
                    FootContact::of(&result.plan, frames[1], &r),
                ];
                aware.add(x.t, &feet, x.ground.force.z);
            }
            None => aware.add_infeasible(x.t, Violation::NoFeasibleShare),
        }
    }
    let names = BipedRobot::joint_names();
    let mut max_tau = BTreeMap::new();
    let mut range_q = BTreeMap::new();
    for (j, n) in names.iter().enumerate() {
        max_tau.insert(
            n.clone(),
            s.iter().map(|x| x.tau[j].abs()).fold(0.0, f64::max),
        );
        let lo = s.iter().map(|x| x.q[j]).fold(f64::INFINITY, f64::min);
        let hi = s.iter().map(|x| x.q[j]).fold(f64::NEG_INFINITY, f64::max);
        range_q.insert(n.clone(), [lo, hi]);
    }
    GaitSummary {
        case: label.to_string(),
        parameters: result.plan.params,
        // the variant's name, as serde writes a unit variant
        boundary: format!("{:?}", result.plan.boundary),
        duration_s: result.plan.duration(),
        dt_s: result.dt,
        samples: s.len(),
        gravity: [result.gravity.x, result.gravity.y, result.gravity.z],
        total_mass_kg: robot.total_mass(),
        trunk_boundary_residual: result.trunk_residual,
        trunk_newton_iterations: result.trunk_iterations,
        max_zmp_error_m: zmp_err,
        min_zmp_margin_m: margin,
        zmp_forward_offset_m: result.plan.zmp_forward,
        zmp_inset_m: result.plan.zmp_design.inset,
        max_abs_torque_Nm: max_tau,
        joint_range_rad: range_q,
        contact,
        contact_friction_aware: aware,
    }
}

fn support_name(s: Option<Side>, phase: Phase) -> &'static str {
    match (s, phase) {
        (None, _) => "LR",
        (Some(Side::Left), Phase::Swing) => "L",
        (Some(Side::Right), Phase::Swing) => "R",
        _ => "LR",
    }
}

/// `gait.csv`: one row per sample; the hip pose is that of the URDF root link (R = Rz(yaw)·Ry(pitch)·Rx(roll));
/// foot forces and moments (about each foot base origin) and the hip's velocity and acceleration (origin,
/// world frame), so that a floating-base inverse dynamics can be rerun from the file alone; then each foot's
/// contact figures (normal force, friction needed, centre of pressure and its margin inside the foot's contact
/// area; empty while the foot is unloaded) and `contact`: `ok` or the condition the sample breaks under the
/// robot's friction coefficient `mu`.
fn csv(result: &GaitResult, mu: f64) -> String {
    let names = BipedRobot::joint_names();
    let mut header: Vec<String> = [
        "time [s]",
        "hip_x [m]",
        "hip_y [m]",
        "hip_z [m]",
        "hip_roll [rad]",
        "hip_pitch [rad]",
        "hip_yaw [rad]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for (prefix, unit) in [
        ("q", "rad"),
        ("qd", "rad/s"),
        ("qdd", "rad/s^2"),
        ("tau", "N*m"),
    ] {
        header.extend(names.iter().map(|n| format!("{prefix}_{n} [{unit}]")));
    }
    header.extend(
        [
            "zmp_plan_x [m]",
            "zmp_plan_y [m]",
            "zmp_x [m]",
            "zmp_y [m]",
            "zmp_margin [m]",
            "support",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    for foot in ["left", "right"] {
        for c in ["fx", "fy", "fz"] {
            header.push(format!("{foot}_{c} [N]"));
        }
        for c in ["mx", "my", "mz"] {
            header.push(format!("{foot}_{c} [N*m]"));
        }
    }
    for foot in ["left_foot", "right_foot"] {
        for c in ["x", "y", "z"] {
            header.push(format!("{foot}_{c} [m]"));
        }
    }
    for (name, unit) in [
        ("hip_v", "m/s"),
        ("hip_w", "rad/s"),
        ("hip_a", "m/s^2"),
        ("hip_dw", "rad/s^2"),
    ] {
        for c in ["x", "y", "z"] {
            header.push(format!("{name}{c} [{unit}]"));
        }
    }
    for foot in ["left", "right"] {
        for c in [
            "normal_force [N]",
            "friction_needed [-]",
            "cop_x [m]",
            "cop_y [m]",
            "cop_margin [m]",
        ] {
            header.push(format!("{foot}_{c}"));
        }
    }
    header.push("contact".into());
    let mut t = Table::new(header);
    for s in &result.samples {
        let p = s.hip.pose.translation.vector;
        let (roll, pitch, yaw) = s.hip.pose.rotation.euler_angles();
        let mut row: Vec<Cell> = vec![
            s.t.into(),
            p.x.into(),
            p.y.into(),
            p.z.into(),
            roll.into(),
            pitch.into(),
            yaw.into(),
        ];
        row.extend(
            s.q.iter()
                .chain(s.qd.iter())
                .chain(s.qdd.iter())
                .chain(s.tau.iter())
                .map(|v| Cell::Num(*v)),
        );
        row.extend([s.zmp_plan.0, s.zmp_plan.1, s.zmp.0, s.zmp.1, s.zmp_margin].map(Cell::Num));
        row.push(support_name(s.support, s.phase).into());
        for w in [&s.left_wrench, &s.right_wrench] {
            row.extend(w.0.iter().chain(w.1.iter()).map(|v| Cell::Num(*v)));
        }
        for f in [&s.left_foot, &s.right_foot] {
            row.extend(f.pose.translation.vector.iter().map(|x| Cell::Num(*x)));
        }
        for v in [&s.hip.v, &s.hip.w, &s.hip.a, &s.hip.dw] {
            row.extend(v.iter().map(|x| Cell::Num(*x)));
        }
        for c in &s.foot_contact {
            row.extend(contact_cells(c));
        }
        row.push(Cell::Text(
            match violation(&s.foot_contact, s.ground.force.z, mu) {
                None => "ok".to_string(),
                Some(v) => format!("{v:?}"),
            },
        ));
        t.push(row);
    }
    t.to_csv()
}

/// The CSV cells of one foot's contact: numbers while loaded, empty while not.
fn contact_cells(c: &FootContact) -> [Cell; 5] {
    if !c.loaded {
        return std::array::from_fn(|_| Cell::Text(String::new()));
    }
    [
        c.normal,
        c.friction_required,
        c.cop.0,
        c.cop.1,
        c.cop_margin,
    ]
    .map(Cell::Num)
}

/// What the leg joints `L1…L6` (and `R1…R6`) of the shipped robot are, with the axes of `data/biped.toml`
/// (checked by `tests/gait.rs`, `hip_joint_axes_are_yaw_pitch_roll`): Kim & Kim's chain runs from the foot to
/// the hip, so joint 1 is at the ankle.
pub const LEG_JOINT_NAMES: [&str; 6] = [
    "ankle roll",
    "ankle pitch",
    "knee",
    "hip yaw",
    "hip pitch",
    "hip roll",
];

/// What the trunk joints `T1`, `T2` are (`src/gait/robot.rs`: T1 pitch, T2 roll, above the hip).
pub const TRUNK_JOINT_NAMES: [&str; 2] = ["waist pitch", "waist roll"];

/// The legend of joint `j` of the CSV order `L1…L6, R1…R6, T1, T2`: its name and its code, e.g.
/// `hip yaw (L4)`.
pub fn joint_label(j: usize) -> String {
    let code = &BipedRobot::joint_names()[j];
    match j {
        0..=11 => format!("{} ({code})", LEG_JOINT_NAMES[j % 6]),
        _ => format!("{} ({code})", TRUNK_JOINT_NAMES[j - 12]),
    }
}

/// The walk as Figs. 6–8 of Kim & Kim draw it ([`WalkScene`]): the configuration every 0.1 s, the footprints,
/// the ground and the ZMP paths, in a frame with z up against gravity (on the slope of experiment 2 the model's
/// frame, which lies in the slope, is turned back by the slope angle, so the ground is drawn tilted).
pub fn walk_scene(result: &GaitResult, robot: &BipedRobot, label: &str) -> WalkScene {
    let s = &result.samples;
    let tree = robot.tree();
    let (c, sn) = (
        result.plan.params.g_theta.cos(),
        result.plan.params.g_theta.sin(),
    );
    let up = |p: Point3<f64>| [p.x * c - p.z * sn, p.y, p.x * sn + p.z * c];
    let g = &robot.geometry;
    let sole = |f: &crate::gait::plan::FrameState| -> Vec<[f64; 3]> {
        [
            (-g.heel, -0.5 * g.sole_width),
            (g.toe, -0.5 * g.sole_width),
            (g.toe, 0.5 * g.sole_width),
            (-g.heel, 0.5 * g.sole_width),
            (-g.heel, -0.5 * g.sole_width),
        ]
        .iter()
        .map(|&(x, y)| up(f.pose * Point3::new(x, y, 0.0)))
        .collect()
    };
    // a configuration every 0.1 s, or every 0.2, 0.25, 0.5, 1 s... so that a long walk shows at most about 16
    let duration = s.last().map_or(0.0, |x| x.t) - s.first().map_or(0.0, |x| x.t);
    let spacing = [0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .find(|d| duration / d <= 16.0)
        .unwrap_or(10.0);
    let every = ((spacing / result.dt).round() as usize).max(1);
    let mut sticks = Vec::new();
    for smp in s.iter().step_by(every) {
        let poses = tree.forward_kinematics(&smp.hip.pose, &BipedRobot::tree_q(&smp.q));
        let pt = |name: &str| {
            let i = tree.body_index(name).expect("link of the biped tree");
            up(poses[i] * Point3::origin())
        };
        let trunk_top = {
            let i = tree.body_index("trunk2").expect("trunk link");
            up(poses[i] * Point3::new(robot.trunk.chain.joints[1].a, 0.0, 0.0))
        };
        let mut lines = Vec::new();
        for (p, f) in [("L", &smp.left_foot), ("R", &smp.right_foot)] {
            lines.push(sole(f));
            lines.push(vec![
                up(f.pose * Point3::origin()),
                pt(&format!("{p}foot")),
                pt(&format!("{p}link2")),
                pt(&format!("{p}link4")),
                pt("hip"),
            ]);
        }
        lines.push(vec![pt("hip"), pt("trunk1"), trunk_top]);
        sticks.push(Stick { t: smp.t, lines });
    }
    // footprints: every new place a foot stands flat on
    let mut footprints: Vec<Vec<[f64; 3]>> = Vec::new();
    let mut placed: Vec<(f64, f64)> = Vec::new();
    for smp in s {
        for f in [&smp.left_foot, &smp.right_foot] {
            let p = f.pose.translation.vector;
            if p.z.abs() < 1e-9 && !placed.iter().any(|q| (q.0 - p.x).hypot(q.1 - p.y) < 1e-3) {
                placed.push((p.x, p.y));
                footprints.push(sole(f));
            }
        }
    }
    // the ground under the walk (model frame z = 0), 0.15 m beyond the foot origins
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for smp in s {
        for f in [&smp.left_foot, &smp.right_foot] {
            let p = f.pose.translation.vector;
            (x0, x1, y0, y1) = (x0.min(p.x), x1.max(p.x), y0.min(p.y), y1.max(p.y));
        }
    }
    let m = 0.15;
    let ground = [
        (x0 - m, y0 - m),
        (x1 + m, y0 - m),
        (x1 + m, y1 + m),
        (x0 - m, y1 + m),
        (x0 - m, y0 - m),
    ]
    .iter()
    .map(|&(x, y)| up(Point3::new(x, y, 0.0)))
    .collect();
    let on_ground = |z: &(f64, f64)| up(Point3::new(z.0, z.1, 0.0));
    WalkScene {
        title: format!("{label} (cf. Kim & Kim, Figs. 6–8)"),
        spacing: every as f64 * result.dt,
        sticks,
        footprints,
        ground,
        zmp_planned: s.iter().map(|x| on_ground(&x.zmp_plan)).collect(),
        zmp: s.iter().map(|x| on_ground(&x.zmp)).collect(),
        time_range: (
            s.first().map_or(0.0, |x| x.t),
            s.last().map_or(1.0, |x| x.t),
        ),
    }
}

/// The figures, each as SVG and PNG: the walk in three views (`stick_figure`), the ZMP over the footprints
/// (`zmp`), the trunk torques (`torque_trunk`, Fig. 8b), each leg's torques (`torque_left_leg`,
/// `torque_right_leg`, Figs. 8c–8d) and both legs joint by joint (`torque_legs`, one panel per joint).
fn plots(
    result: &GaitResult,
    robot: &BipedRobot,
    label: &str,
) -> Result<Vec<(String, Vec<u8>)>, StudyError> {
    let s = &result.samples;
    let scene = walk_scene(result, robot, label);
    let mut zmp = scene.zmp_chart();
    zmp.title = format!("{label}: planned and computed ZMP over the footprints");
    let tau = |j: usize| -> Vec<(f64, f64)> { s.iter().map(|x| (x.t, x.tau[j])).collect() };
    let torque_chart = |title: &str, joints: std::ops::Range<usize>| {
        let mut p = Chart::new(title, "time [s]", "joint torque [N·m]");
        for (c, j) in joints.enumerate() {
            p = p.with(Series::new(&joint_label(j), tau(j), c));
        }
        p.figure(900, 460)
    };
    let legs = Figure::grid(
        &format!("{label}: leg joint torques, one panel per joint"),
        (0..6)
            .map(|j| {
                Chart::new(LEG_JOINT_NAMES[j], "time [s]", "joint torque [N·m]")
                    .legend(if j == 0 {
                        Legend::UpperRight
                    } else {
                        Legend::None
                    })
                    .with(Series::new(&format!("left leg (L{})", j + 1), tau(j), 0))
                    .with(Series::new(&format!("right leg (R{})", j + 1), tau(j + 6), 1).dashed())
            })
            .collect(),
        3,
        1200,
        680,
    );
    let mut files = scene.figure(1200, 900).files("stick_figure")?;
    files.extend(zmp.figure(1000, 460).files("zmp")?);
    files.extend(
        torque_chart(&format!("{label}: trunk joint torques (Fig. 8b)"), 12..14)
            .files("torque_trunk")?,
    );
    files.extend(
        torque_chart(&format!("{label}: left leg joint torques (Fig. 8c)"), 0..6)
            .files("torque_left_leg")?,
    );
    files.extend(
        torque_chart(
            &format!("{label}: right leg joint torques (Fig. 8d)"),
            6..12,
        )
        .files("torque_right_leg")?,
    );
    files.extend(legs.files("torque_legs")?);
    Ok(files)
}
