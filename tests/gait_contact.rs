//! Contact feasibility of the foot loads of Kim & Kim's distribution (4.2), the friction-aware share of the
//! same ground reaction, and KubirArm (Lim 2007) starting at rest under its payload.
use biped_cosim::cosim::{kubir_arm, reference, ModelKind};
use biped_cosim::gait::contact::{
    distribute_feasible, violation, FootContact, Violation, LOAD_TOLERANCE,
};
use biped_cosim::gait::plan::FrameState;
use biped_cosim::gait::{distribute, experiment, zmp_of, BipedRobot, GaitPlan, ZmpDesign};
use biped_cosim::io::csv;
use biped_cosim::studies::gait::{self, GaitInput, GaitStudy};
use nalgebra::Point3;

fn study(n: u32) -> GaitStudy {
    let case = gait::prepare(&GaitInput::Experiment {
        n,
        cycles: 1,
        dt: 1e-3,
    })
    .unwrap();
    gait::run(case).unwrap()
}

/// The figures of `summary.json`'s contact block recomputed from `gait.csv`'s foot wrenches (force, moment about
/// the foot base origin) and foot positions, independently of `gait::contact`.
#[test]
fn contact_figures_of_the_summary_follow_from_the_csv_wrenches() {
    for n in 1..=3 {
        let st = study(n);
        let files = st.files().unwrap();
        let text =
            String::from_utf8(files.iter().find(|f| f.0 == "gait.csv").unwrap().1.clone()).unwrap();
        let t = csv::parse_text(&text, "gait.csv").unwrap();
        let c = &st.summary.contact;
        let (mut fn_min, mut mu_max, mut total_min) = (f64::INFINITY, 0.0f64, f64::INFINITY);
        let mut first_bad: Option<f64> = None;
        for r in 0..t.rows.len() {
            let num = |name: &str| t.num(r, name).unwrap();
            let time = num("time").unwrap();
            let mut total = 0.0;
            let mut sample_bad = false;
            for foot in ["left", "right"] {
                let w: Vec<f64> = ["fx", "fy", "fz", "mx", "my", "mz"]
                    .iter()
                    .map(|k| num(&format!("{foot}_{k}")).unwrap())
                    .collect();
                total += w[2];
                let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
                let loaded = norm(&w[..3]) > LOAD_TOLERANCE || norm(&w[3..]) > LOAD_TOLERANCE;
                assert_eq!(
                    loaded,
                    num(&format!("{foot}_normal_force")).is_some(),
                    "exp {n} t = {time}: {foot} loaded flag"
                );
                if !loaded {
                    continue;
                }
                fn_min = fn_min.min(w[2]);
                if w[2] > 0.0 {
                    let need = w[0].hypot(w[1]) / w[2];
                    mu_max = mu_max.max(need);
                    // the CoP on z = 0 from the wrench about the foot origin o
                    let o: Vec<f64> = ["x", "y", "z"]
                        .iter()
                        .map(|k| num(&format!("{foot}_foot_{k}")).unwrap())
                        .collect();
                    let cx = o[0] - (w[4] + o[2] * w[0]) / w[2];
                    let cy = o[1] - (o[2] * w[1] - w[3]) / w[2];
                    let (ex, ey) = (
                        num(&format!("{foot}_cop_x")).unwrap(),
                        num(&format!("{foot}_cop_y")).unwrap(),
                    );
                    assert!(
                        (cx - ex).abs() < 1e-9 && (cy - ey).abs() < 1e-9,
                        "exp {n} t = {time}: {foot} CoP ({cx}, {cy}) vs CSV ({ex}, {ey})"
                    );
                }
                let bad = w[2] <= 0.0
                    || w[0].hypot(w[1]) / w[2] > c.friction_coefficient
                    || num(&format!("{foot}_cop_margin")).unwrap() < -1e-6;
                sample_bad |= bad;
            }
            total_min = total_min.min(total);
            sample_bad |= total <= 0.0;
            if sample_bad && first_bad.is_none() {
                first_bad = Some(time);
            }
            let flag = t.get(r, "contact").unwrap();
            assert_eq!(
                flag == "ok",
                !sample_bad,
                "exp {n} t = {time}: contact column {flag}"
            );
        }
        let rel = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        assert!(
            rel(c.normal_force_min, fn_min),
            "exp {n}: {} vs {fn_min}",
            c.normal_force_min
        );
        assert!(rel(c.total_normal_force_min, total_min), "exp {n}");
        assert!(
            rel(c.friction_required_max, mu_max),
            "exp {n}: {} vs {mu_max}",
            c.friction_required_max
        );
        assert_eq!(c.feasible, first_bad.is_none(), "exp {n}: feasible flag");
        assert_eq!(c.first_violation, first_bad, "exp {n}: first violation");
    }
}

/// Experiment 2 (slope) as it was read before Table 1's sign of H_b was followed (the hip sways 60 mm away from
/// the supporting foot): the ground would have to pull, and that is detected.
#[test]
fn a_walk_that_needs_the_ground_to_pull_is_detected() {
    let mut p = experiment(2).unwrap().params;
    p.h_b = -p.h_b;
    let robot = BipedRobot::default_robot();
    let plan = GaitPlan::cyclic(&robot, &p, 1, ZmpDesign::default()).unwrap();
    let st = gait::run(gait::GaitCase {
        robot,
        plan,
        dt: 1e-3,
        label: "experiment 2, hip sway away from the support".into(),
    })
    .unwrap();
    let c = &st.summary.contact;
    assert!(!c.feasible);
    assert!(
        c.total_normal_force_min < 0.0,
        "min total normal force {} N",
        c.total_normal_force_min
    );
    // the first sample with f_n <= 0 is flagged as such in gait.csv
    let pulls = st
        .result
        .samples
        .iter()
        .find(|s| s.ground.force.z <= 0.0)
        .expect("a sample that pulls");
    assert_eq!(
        violation(
            &pulls.foot_contact,
            pulls.ground.force.z,
            c.friction_coefficient
        ),
        Some(Violation::TotalNormalForce),
        "t = {} s",
        pulls.t
    );
}

/// The friction-aware share: the same total wrench as (4.2), every constraint met, and never more friction
/// than (4.2) where (4.2) is feasible.
#[test]
fn friction_aware_share_keeps_the_wrench_and_meets_the_constraints() {
    let mut shared = 0;
    for n in [1, 3] {
        let st = study(n);
        let plan = &st.result.plan;
        let mu = st.robot.friction_coefficient;
        for s in &st.result.samples {
            let frames: [&FrameState; 2] = [&s.left_foot, &s.right_foot];
            let paper = (&s.left_wrench, &s.right_wrench);
            let Some((l, r)) = distribute_feasible(plan, frames, &s.ground, paper, mu) else {
                continue;
            };
            // total wrench about the world origin
            let about_origin = |w: &(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>),
                                f: &FrameState| {
                let o = f.pose.translation.vector;
                (w.0, w.1 + o.cross(&w.0))
            };
            let (a, b) = (about_origin(&l, frames[0]), about_origin(&r, frames[1]));
            let (pa, pb) = (
                about_origin(paper.0, frames[0]),
                about_origin(paper.1, frames[1]),
            );
            let scale = s.ground.force.norm() + s.ground.moment.norm();
            let df = (a.0 + b.0 - pa.0 - pb.0).norm();
            let dm = (a.1 + b.1 - pa.1 - pb.1).norm();
            assert!(
                df + dm <= 1e-9 * scale,
                "exp {n} t = {}: wrench differs by {df} N, {dm} N.m",
                s.t
            );
            let feet = [
                FootContact::of(plan, frames[0], &l),
                FootContact::of(plan, frames[1], &r),
            ];
            for f in feet.iter().filter(|f| f.loaded) {
                assert!(f.normal > 0.0, "exp {n} t = {}: {f:?}", s.t);
                assert!(
                    f.friction_required <= mu * (1.0 + 1e-9),
                    "exp {n} t = {}: {f:?}",
                    s.t
                );
                assert!(f.cop_margin >= -1e-6, "exp {n} t = {}: {f:?}", s.t);
            }
            let paper_ok = violation(&s.foot_contact, s.ground.force.z, mu).is_none();
            if paper_ok {
                let need = |fs: &[FootContact; 2]| {
                    fs.iter().map(|f| f.friction_required).fold(0.0, f64::max)
                };
                assert!(
                    need(&feet) <= need(&s.foot_contact) + 1e-12,
                    "exp {n} t = {}",
                    s.t
                );
            } else {
                shared += 1;
            }
        }
        // the summary's verdict on the friction-aware share is that of these samples
        let fa = &st.summary.contact_friction_aware;
        assert!(
            fa.friction_required_max <= mu * (1.0 + 1e-9),
            "exp {n}: {fa:?}"
        );
    }
    assert!(
        shared > 0,
        "the friction-aware share must have something to do on the paper's walks"
    );
}

#[test]
fn no_share_exists_for_a_zmp_outside_the_feet() {
    let st = study(1);
    let s = &st.result.samples[st.result.samples.len() / 3];
    let mut ground = s.ground;
    // move the ground reaction's line of action 1 m sideways: the ZMP leaves the support polygon
    ground.moment.x += ground.force.z * 1.0;
    let frames = [&s.left_foot, &s.right_foot];
    let origin = |f: &FrameState| Point3::from(f.pose.translation.vector);
    let (l, r) = distribute(
        &ground,
        zmp_of(&ground),
        &origin(frames[0]),
        &origin(frames[1]),
        s.contact,
    );
    assert!(distribute_feasible(&st.result.plan, frames, &ground, (&l, &r), 0.6).is_none());
}

/// KubirArm with 10 kg starts in static equilibrium: the gripper moves less than 1 mm/s over the first 10 ms;
/// with `start_at_rest = false` it sags into its load (the old start, kept as a parameter).
#[test]
fn kubir_arm_starts_at_rest_under_its_payload() {
    let dir = tempfile::tempdir().unwrap();
    let kind = ModelKind::KubirArm;
    let v = kubir_arm::vars();
    kind.write_resources(dir.path()).unwrap();
    let run = |at_rest: bool| {
        let starts = vec![
            (v.payload.name().to_string(), 10.0),
            (
                v.start_at_rest.name().to_string(),
                if at_rest { 1.0 } else { 0.0 },
            ),
        ];
        let tr = reference::run(
            kind,
            dir.path(),
            &starts,
            &reference::Signals::default(),
            0.01,
            1e-3,
        )
        .unwrap();
        let col = |name: &str| 1 + tr.names.iter().position(|n| n == name).unwrap();
        let g: Vec<usize> = ["x", "y", "z"]
            .iter()
            .map(|k| col(&format!("gripper.total.{k}")))
            .collect();
        let mut vmax = 0.0f64;
        for w in tr.rows.windows(2) {
            let d: f64 = g
                .iter()
                .map(|c| (w[1][*c] - w[0][*c]).powi(2))
                .sum::<f64>()
                .sqrt();
            vmax = vmax.max(d / (w[1][0] - w[0][0]));
        }
        vmax
    };
    let rest = run(true);
    let sag = run(false);
    assert!(rest < 1e-3, "gripper speed at rest {rest} m/s");
    assert!(
        sag > 10.0 * rest.max(1e-4),
        "the unloaded start sags: {sag} m/s"
    );
    eprintln!("gripper speed over the first 10 ms with 10 kg: {rest:.2e} m/s at rest, {sag:.2e} m/s from q0");
}

/// `distribution = "friction-aware"` in a gait configuration: the feet carry the friction-aware share. On
/// experiment 1 the double-support CoP violations of (4.2) are gone (the first violation moves from the first
/// depart phase to single support, where the motion itself needs more friction than the ground has); on the
/// carrying walk, where (4.2) is feasible, nothing changes, bit for bit.
#[test]
fn friction_aware_distribution_as_an_option() {
    use biped_cosim::gait::config::GaitConfig;
    use biped_cosim::gait::plan::Distribution;
    let robot = BipedRobot::default_robot();
    let carry = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/walks/carry.toml"
    ))
    .unwrap();
    let mut runs = Vec::new();
    for text in [
        carry.clone(),
        format!("distribution = \"friction-aware\"\n{carry}"),
    ] {
        let cfg = GaitConfig::from_toml(&text, "carry").unwrap();
        let case = gait::GaitCase {
            robot: robot.clone(),
            plan: cfg.plan(&robot).unwrap(),
            dt: cfg.dt,
            label: "carry".into(),
        };
        runs.push(gait::run(case).unwrap());
    }
    for (a, b) in runs[0].result.samples.iter().zip(&runs[1].result.samples) {
        assert_eq!(
            a.tau.map(f64::to_bits),
            b.tau.map(f64::to_bits),
            "t = {}",
            a.t
        );
    }
    let p = experiment(1).unwrap().params;
    let mut plan = GaitPlan::cyclic(&robot, &p, 1, ZmpDesign::default()).unwrap();
    let paper = study(1);
    plan.distribution = Distribution::FrictionAware;
    let aware = gait::run(gait::GaitCase {
        robot,
        plan,
        dt: 1e-3,
        label: "experiment 1, friction-aware".into(),
    })
    .unwrap();
    let (cp, ca) = (&paper.summary.contact, &aware.summary.contact);
    assert_eq!(cp.first_violation_kind, Some(Violation::CentreOfPressure));
    assert_eq!(ca.first_violation_kind, Some(Violation::Friction), "{ca:?}");
    assert!(
        ca.first_violation.unwrap() > cp.first_violation.unwrap() + 0.1,
        "{ca:?}"
    );
    let changed = paper
        .result
        .samples
        .iter()
        .zip(&aware.result.samples)
        .filter(|(a, b)| a.tau != b.tau)
        .count();
    assert!(
        changed > 0,
        "the share changes the joint torques where (4.2) is infeasible"
    );
}
