//! Re-planning the trunk of Kim & Kim's gait against what the arms actually do: a ZMP correction of the trunk's
//! target (learned by `cosim system --replan`, shipped as BipedGait's `resources/zmp_correction.csv`).
use biped_cosim::cosim::{biped_gait, reference, ModelKind};
use biped_cosim::gait::eval::{ShoulderLoad, SolvedGait};
use biped_cosim::gait::plan::ZmpCorrection;
use biped_cosim::gait::{BipedRobot, GaitPlan, Side, ZmpDesign};
use nalgebra::Vector3;
use std::sync::Arc;

fn walk() -> (BipedRobot, GaitPlan) {
    let robot = BipedRobot::default_robot();
    let p = biped_cosim::gait::experiment(1).unwrap().params;
    let hw = robot.geometry.hip_width;
    let steps = [(p.s_x, -hw, 0.0), (p.s_x, hw, 0.0)];
    let plan =
        GaitPlan::sequence(&robot, &p, &steps, Side::Left, 0.5, ZmpDesign::default()).unwrap();
    (robot, plan)
}

/// A smooth offset of a few millimetres over the walk.
fn offset(t: f64) -> (f64, f64) {
    (0.004 * (2.0 * t).sin(), -0.003 * (3.0 * t).cos())
}

fn correction(duration: f64) -> ZmpCorrection {
    let n = (duration / 1e-3).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * 1e-3).collect();
    ZmpCorrection {
        offset: t.iter().map(|t| offset(*t)).collect(),
        t,
    }
}

#[test]
fn correction_interpolates_and_holds_its_ends() {
    let c = ZmpCorrection {
        t: vec![0.0, 1.0, 3.0],
        offset: vec![(0.0, 1.0), (2.0, 3.0), (4.0, -1.0)],
    };
    assert_eq!(c.at(-1.0), (0.0, 1.0));
    assert_eq!(c.at(0.5), (1.0, 2.0));
    assert_eq!(c.at(2.0), (3.0, 1.0));
    assert_eq!(c.at(9.0), (4.0, -1.0));
}

/// Without arms the trunk follows the corrected target: the ZMP of the motion is the desired ZMP plus the
/// offset, while the outputs' planned ZMP stays the desired one; a zero correction changes nothing, bit for bit.
#[test]
fn the_trunk_follows_the_corrected_target_and_a_zero_correction_changes_nothing() {
    let (robot, plan) = walk();
    let none = [ShoulderLoad::default(); 2];
    let d = plan.duration();
    let base = SolvedGait::solve(&robot, plan.clone(), 1e-3, 0.0, Vector3::zeros()).unwrap();
    let mut corrected_plan = plan.clone();
    corrected_plan.zmp_correction = Some(Arc::new(correction(d)));
    let corrected = SolvedGait::solve(&robot, corrected_plan, 1e-3, 0.0, Vector3::zeros()).unwrap();
    let mut zero_plan = plan.clone();
    let mut zero = correction(d);
    zero.offset.iter_mut().for_each(|o| *o = (0.0, 0.0));
    zero_plan.zmp_correction = Some(Arc::new(zero));
    let unchanged = SolvedGait::solve(&robot, zero_plan, 1e-3, 0.0, Vector3::zeros()).unwrap();
    let mut worst = 0.0f64;
    for k in 0..=200 {
        let t = d * k as f64 / 200.0;
        let (a, b, z) = (
            base.at(t, &none).unwrap(),
            corrected.at(t, &none).unwrap(),
            unchanged.at(t, &none).unwrap(),
        );
        assert_eq!(
            a.sample.zmp_plan, b.sample.zmp_plan,
            "t = {t}: the desired ZMP stays"
        );
        let (ox, oy) = offset(t);
        let e = (b.sample.zmp.0 - b.sample.zmp_plan.0 - ox)
            .hypot(b.sample.zmp.1 - b.sample.zmp_plan.1 - oy);
        worst = worst.max(e);
        assert_eq!(
            a.sample.tau.map(f64::to_bits),
            z.sample.tau.map(f64::to_bits),
            "t = {t}: zero correction"
        );
    }
    assert!(
        worst < 1e-9,
        "the motion's ZMP is off the corrected target by {worst} m"
    );
}

/// BipedGait reads the correction from `resources/zmp_correction.csv`; a file that is not a correction is
/// refused at instantiation with the file named.
#[test]
fn bipedgait_reads_its_correction_from_resources() {
    let dir = tempfile::tempdir().unwrap();
    let kind = ModelKind::BipedGait;
    kind.write_resources(dir.path()).unwrap();
    let v = biped_gait::vars();
    let stop = 1.0;
    let run = || {
        reference::run(
            kind,
            dir.path(),
            &[],
            &reference::Signals::default(),
            stop,
            1e-3,
        )
        .unwrap()
    };
    let col = |tr: &reference::Trajectory, name: &str| {
        1 + tr.names.iter().position(|n| n == name).unwrap()
    };
    let plain = run();
    let c = correction(stop);
    std::fs::write(dir.path().join(biped_gait::CORRECTION_FILE), c.to_csv()).unwrap();
    let tr = run();
    let (ax, px) = (
        col(&tr, v.zmp_actual[0].name()),
        col(&tr, v.zmp_planned[0].name()),
    );
    let mut worst = 0.0f64;
    for (r, p) in tr.rows.iter().zip(&plain.rows) {
        assert_eq!(r[px], p[px], "the desired ZMP does not move");
        worst = worst.max((r[ax] - r[px] - offset(r[0]).0).abs());
    }
    assert!(
        worst < 1e-6,
        "actual - planned ZMP x differs from the correction by {worst} m"
    );
    std::fs::write(
        dir.path().join(biped_gait::CORRECTION_FILE),
        "time [s],dx [m]\n0,1\n",
    )
    .unwrap();
    let info = std::sync::Arc::new(kind.info());
    let e = kind
        .instantiate(info, dir.path())
        .err()
        .expect("a file without dy is refused");
    let msg = format!("{e}");
    assert!(msg.contains("zmp_correction.csv"), "{msg}");
}
