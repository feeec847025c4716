//! Output files of a gait simulation: `gait.csv` (units in the header), `summary.json`, SVG plots.

use super::csv::{Cell, Table};
use super::svg::{Plot, Series};
use crate::gait::plan::Phase;
use crate::gait::{BipedRobot, GaitResult, Side};
use nalgebra::Point3;
use serde_json::json;

/// Figures of a run (also written as `summary.json`).
pub fn summary(result: &GaitResult, robot: &BipedRobot, label: &str) -> serde_json::Value {
    let s = &result.samples;
    let zmp_err = s
        .iter()
        .map(|x| (x.zmp.0 - x.zmp_plan.0).hypot(x.zmp.1 - x.zmp_plan.1))
        .fold(0.0, f64::max);
    let margin = s.iter().map(|x| x.zmp_margin).fold(f64::INFINITY, f64::min);
    let names = BipedRobot::joint_names();
    let mut max_tau = serde_json::Map::new();
    let mut range_q = serde_json::Map::new();
    for (j, n) in names.iter().enumerate() {
        max_tau.insert(
            n.clone(),
            json!(s.iter().map(|x| x.tau[j].abs()).fold(0.0, f64::max)),
        );
        let lo = s.iter().map(|x| x.q[j]).fold(f64::INFINITY, f64::min);
        let hi = s.iter().map(|x| x.q[j]).fold(f64::NEG_INFINITY, f64::max);
        range_q.insert(n.clone(), json!([lo, hi]));
    }
    let p = &result.plan.params;
    json!({
        "case": label,
        "parameters": p,
        "boundary": result.plan.boundary,
        "duration_s": result.plan.duration(),
        "dt_s": result.dt,
        "samples": s.len(),
        "gravity": [result.gravity.x, result.gravity.y, result.gravity.z],
        "total_mass_kg": robot.total_mass(),
        "trunk_boundary_residual": result.trunk_residual,
        "trunk_newton_iterations": result.trunk_iterations,
        "max_zmp_error_m": zmp_err,
        "min_zmp_margin_m": margin,
        "zmp_forward_offset_m": result.plan.zmp_forward,
        "zmp_inset_m": result.plan.zmp_design.inset,
        "max_abs_torque_Nm": max_tau,
        "joint_range_rad": range_q,
    })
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
/// world frame) close the row, so that a floating-base inverse dynamics can be rerun from the file alone.
pub fn csv(result: &GaitResult) -> String {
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
        t.push(row);
    }
    t.to_csv()
}

/// SVG plots: stick figure (side and top views), ZMP over the footprints, trunk and leg torques.
pub fn plots(result: &GaitResult, robot: &BipedRobot, label: &str) -> Vec<(String, String)> {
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
