//! The gait study of Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped
//! walking robot": one of the three walking experiments of Table 4 (one or more periodic two-step cycles), or
//! any walk of a gait configuration file, through the four stages of the paper (trajectories (2.4)–(2.10), leg
//! IK, the trunk equation (3.5) with (3.6), ground reaction (4.1)–(4.2) and joint torques (4.3)–(4.4)).
//!
//! [`prepare`] reads the input into a [`GaitCase`], [`run`] simulates it into a [`GaitStudy`]: its figures
//! ([`GaitSummary`], written as `summary.json`) and its files ([`GaitStudy::files`]: `gait.csv`, the summary
//! and the SVG plots of Figs. 6–8).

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
use crate::io::plot::{Plot, Series};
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
    /// The output files (name, bytes): `gait.csv`, `summary.json`, `stick_figure.svg`, `zmp.svg`,
    /// `torque_trunk.svg`, `torque_left_leg.svg`, `torque_right_leg.svg`.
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
        files.extend(
            plots(&self.result, &self.robot, &self.summary.case)
                .into_iter()
                .map(|(n, s)| (n, s.into_bytes())),
        );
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

/// SVG plots: stick figure (side and top views), ZMP over the footprints, trunk and leg torques.
fn plots(result: &GaitResult, robot: &BipedRobot, label: &str) -> Vec<(String, String)> {
    let s = &result.samples;
    let tree = robot.tree();
    // stick figure: side view (x-z) every 0.1 s
    let mut side = Plot::new(
        &format!("{label}: configuration every 0.1 s (side view)"),
        "x [m]",
        "z [m]",
    );
    side.equal_aspect = true;
    let every = ((0.1 / result.dt).round() as usize).max(1);
    for (k, smp) in s.iter().enumerate().step_by(every) {
        let poses = tree.forward_kinematics(&smp.hip.pose, &BipedRobot::tree_q(&smp.q));
        let pt = |name: &str| {
            let i = tree.body_index(name).expect("link of the biped tree");
            let o = poses[i] * Point3::origin();
            (o.x, o.z)
        };
        let trunk_top = {
            let i = tree.body_index("trunk2").expect("trunk link");
            let o = poses[i] * Point3::new(robot.trunk.chain.joints[1].a, 0.0, 0.0);
            (o.x, o.z)
        };
        let c = k / every;
        for p in ["L", "R"] {
            let pts = vec![
                pt(&format!("{p}foot")),
                pt(&format!("{p}link2")),
                pt(&format!("{p}link4")),
                pt("hip"),
            ];
            side = side.with(Series {
                width: 1.0,
                ..Series::new("", pts, c)
            });
        }
        side = side.with(Series {
            width: 2.0,
            ..Series::new("", vec![pt("hip"), pt("trunk1"), trunk_top], c)
        });
    }
    // ZMP over footprints (top view)
    let mut top = Plot::new(
        &format!("{label}: planned and computed ZMP over the footprints"),
        "x [m]",
        "y [m]",
    );
    top.equal_aspect = true;
    let mut last: Option<(f64, f64, f64)> = None;
    for smp in s.iter() {
        for (f, k) in [(&smp.left_foot, 2), (&smp.right_foot, 3)] {
            let p = f.pose.translation.vector;
            let key = (p.x, p.y, k as f64);
            if p.z.abs() < 1e-9 && last.is_none_or(|l| (l.0 - key.0).hypot(l.1 - key.1) > 1e-3) {
                top = top.with(Series {
                    width: 1.0,
                    ..Series::new("", result.plan.sole_outline(f), k)
                });
                last = Some(key);
            }
        }
    }
    top = top.with(Series::new(
        "planned ZMP",
        s.iter().map(|x| x.zmp_plan).collect(),
        0,
    ));
    top = top.with(Series::new("ZMP of the motion", s.iter().map(|x| x.zmp).collect(), 1).dashed());
    let names = BipedRobot::joint_names();
    let torque_plot = |title: &str, joints: std::ops::Range<usize>| {
        let mut p = Plot::new(title, "time [s]", "torque [N·m]");
        for (c, j) in joints.enumerate() {
            p = p.with(Series::new(
                &names[j],
                s.iter().map(|x| (x.t, x.tau[j])).collect(),
                c,
            ));
        }
        p.to_svg(900.0, 420.0)
    };
    vec![
        ("stick_figure.svg".into(), side.to_svg(1000.0, 450.0)),
        ("zmp.svg".into(), top.to_svg(1000.0, 450.0)),
        (
            "torque_trunk.svg".into(),
            torque_plot(&format!("{label}: trunk joint torques (Fig. 8b)"), 12..14),
        ),
        (
            "torque_left_leg.svg".into(),
            torque_plot(&format!("{label}: left leg joint torques (Fig. 8c)"), 0..6),
        ),
        (
            "torque_right_leg.svg".into(),
            torque_plot(
                &format!("{label}: right leg joint torques (Fig. 8d)"),
                6..12,
            ),
        ),
    ]
}
