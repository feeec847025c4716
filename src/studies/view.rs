//! The walk as a browser sees it (`biped-cosim view`): the robots as URDF with visual shapes, their joint
//! trajectories and base pose frame by frame, the planned and actual ZMP (Kim & Kim, "A study on the motion
//! trajectory planning and dynamic simulation of biped walking robot", eq. (4.1)) and the support polygon of the
//! soles on the ground, from a gait study ([`from_gait`]) or from the master's table of a `cosim system` run
//! with the two KubirArm arms of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot" and their
//! payload ([`from_system_dir`], [`from_system_table`]). `crate::io::view` writes it as one HTML page.
//!
//! The robots' URDF is the one `biped-cosim urdf` writes (link frames = the models' frames, joint angles = the
//! models' q) with shapes added for drawing: a cylinder along every joint offset (the bones), a sphere at every
//! revolute joint, the soles (heel F_H to toe F_F, the sole width), the pelvis, the trunk and a head, and a
//! gripper block on the arm. The shapes carry no mass.

use super::gait::GaitStudy;
use super::system::{SystemSummary, MASTER_OUTPUTS};
use super::StudyError;
use crate::arm::io::builtin_model;
use crate::cosim::ssp::{self, ARMS};
use crate::cosim::{biped_gait, kubir_arm, FmiVersion};
use crate::gait::plan::{convex_hull, CONTACT_TOLERANCE};
use crate::gait::{experiment, BipedRobot, Side};
use crate::io::csv::{self, NumTable};
use crate::io::urdf::{arm_robot, tree_robot, Element, JointKind, Robot, Shape, Visual};
use crate::io::IoError;
use crate::kinematics::Pose;
use nalgebra::{Point3, Rotation3, SVector, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;
use std::path::Path;

/// Frames per second of the embedded trajectories by default (the gait samples every 1 ms).
pub const DEFAULT_FPS: u32 = 100;
/// Density of the payload block drawn between the grippers (kg/m³, water): its size shows its mass.
pub const PAYLOAD_DENSITY: f64 = 1000.0;

/// Where a robot is mounted on another one's link.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mount {
    /// The carrying robot and its link.
    pub robot: String,
    pub link: String,
    /// Pose of this robot's root link in that link: position (m) and quaternion x y z w.
    pub xyz: [f64; 3],
    pub quat: [f64; 4],
    /// Mirrored in the link's y (the right arm: the same arm, mirrored as the gait mirrors the right shoulder).
    pub mirror_y: bool,
}

/// One robot of the page.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewRobot {
    pub name: String,
    /// Its URDF text, with visual shapes.
    pub urdf: String,
    /// The URDF joints animated, in the order of the rows of `q`.
    pub joints: Vec<String>,
    /// Joint angles (rad), one row per frame.
    pub q: Vec<Vec<f64>>,
    /// Pose of the root link in the ground frame per frame: x y z (m), quaternion x y z w (free robots).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base: Option<Vec<[f64; 7]>>,
    /// Or where it is mounted (the arms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mount: Option<Mount>,
}

/// The payload held between two links (drawn as a block of [`PAYLOAD_DENSITY`] spanning them).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ViewPayload {
    pub kg: f64,
    pub density: f64,
    /// (robot, link) of the two ends.
    pub between: [[String; 2]; 2],
}

/// Everything the page shows, all in the ground frame of the walk (x forward, z normal to the ground; on a
/// slope the page turns it by `slope_rad` about y).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WalkView {
    pub title: String,
    pub subtitle: String,
    pub slope_rad: f64,
    /// Frame times (s).
    pub t: Vec<f64>,
    /// The biped first (the camera follows its root), then what is mounted on it.
    pub robots: Vec<ViewRobot>,
    /// Planned ZMP x y per frame (m).
    pub zmp_planned: Vec<[f64; 2]>,
    /// ZMP of the computed motion (gait study) or with the arms' wrenches (system), per frame (m).
    pub zmp_actual: Vec<[f64; 2]>,
    /// Support polygon per frame: convex hull (counter-clockwise) of the sole corners on the ground (m).
    pub support: Vec<Vec<[f64; 2]>>,
    /// Outlines of every distinct sole placement flat on the ground (m).
    pub footprints: Vec<Vec<[f64; 2]>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub payload: Option<ViewPayload>,
}

/// Rounded to 10 µm / 10 µrad: what a picture can show, and a third of the JSON.
fn r5(x: f64) -> f64 {
    (x * 1e5).round() / 1e5
}

fn pose7(p: &Pose) -> [f64; 7] {
    let t = p.translation.vector;
    let q = UnitQuaternion::from_rotation_matrix(&p.rotation);
    [t.x, t.y, t.z, q.i, q.j, q.k, q.w].map(r5)
}

/// Indices of the frames: every `every`-th sample and the last one.
fn frames(n: usize, every: usize) -> Vec<usize> {
    let mut k: Vec<usize> = (0..n).step_by(every.max(1)).collect();
    if n > 0 && k.last() != Some(&(n - 1)) {
        k.push(n - 1);
    }
    k
}

/// Samples per frame for samples `dt` apart at `fps` frames per second.
fn every(dt: f64, fps: u32) -> usize {
    ((1.0 / f64::from(fps.max(1))) / dt).round().max(1.0) as usize
}

const LEFT: [f64; 4] = [0.36, 0.56, 0.86, 1.0];
const RIGHT: [f64; 4] = [0.86, 0.55, 0.33, 1.0];
const BODY: [f64; 4] = [0.62, 0.66, 0.72, 1.0];
const JOINT: [f64; 4] = [0.25, 0.27, 0.30, 1.0];
const SOLE: [f64; 4] = [0.22, 0.24, 0.27, 1.0];
const ARM: [f64; 4] = [0.55, 0.72, 0.52, 1.0];

/// A cylinder of `radius` from `a` to `b` (link frame).
fn bone(a: Vector3<f64>, b: Vector3<f64>, radius: f64, rgba: [f64; 4]) -> Visual {
    let d = b - a;
    let rot = Rotation3::rotation_between(&Vector3::z(), &d)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    Visual {
        origin: Pose::from_parts(Translation3::from(0.5 * (a + b)), rot),
        shape: Shape::Cylinder {
            radius,
            length: d.norm(),
        },
        rgba,
    }
}

fn shape_at(p: Vector3<f64>, rot: Rotation3<f64>, shape: Shape, rgba: [f64; 4]) -> Visual {
    Visual {
        origin: Pose::from_parts(Translation3::from(p), rot),
        shape,
        rgba,
    }
}

/// Adds a bone along every joint offset longer than 5 mm (in the parent link) and a sphere of `ball` at every
/// revolute joint, coloured by `colour(child link)`.
fn add_bones(robot: &mut Robot, radius: f64, ball: f64, colour: impl Fn(&str) -> [f64; 4]) {
    let joints: Vec<(String, String, Vector3<f64>, bool)> = robot
        .elements
        .iter()
        .filter_map(|e| match e {
            Element::Joint {
                parent,
                child,
                origin,
                kind,
                ..
            } => Some((
                parent.clone(),
                child.clone(),
                origin.translation.vector,
                matches!(kind, JointKind::Revolute { .. }),
            )),
            _ => None,
        })
        .collect();
    for (parent, child, p, revolute) in joints {
        if p.norm() > 5e-3 {
            robot.add_visual(&parent, bone(Vector3::zeros(), p, radius, colour(&child)));
        }
        if revolute {
            robot.add_visual(
                &parent,
                shape_at(p, Rotation3::identity(), Shape::Sphere(ball), JOINT),
            );
        }
    }
}

/// The biped's URDF with its visual shapes (module doc), the URDF of `biped-cosim urdf biped` otherwise.
pub fn biped_urdf(robot: &BipedRobot) -> String {
    let (limit, effort, velocity) = (2.0 * std::f64::consts::PI, 2000.0, 50.0);
    let mut r = tree_robot(&robot.tree(), "biped", limit, effort, velocity);
    let side = |link: &str| match link.chars().next() {
        Some('L') => LEFT,
        Some('R') => RIGHT,
        _ => BODY,
    };
    add_bones(&mut r, 0.028, 0.036, side);
    let g = &robot.geometry;
    // the soles in each foot link ({L0}): the foot base frame LB is foot_to_l0⁻¹ there
    for s in [Side::Left, Side::Right] {
        let lb = robot.leg(s).foot_to_l0.inverse();
        let link = format!("{}foot", s.prefix());
        let h = 0.035;
        let centre = lb * Point3::new(0.5 * (g.toe - g.heel), 0.0, 0.5 * h);
        r.add_visual(
            &link,
            shape_at(
                centre.coords,
                lb.rotation,
                Shape::Box([g.toe + g.heel, g.sole_width, h]),
                SOLE,
            ),
        );
        let (a, b) = (lb * Point3::new(0.0, 0.0, h), lb * Point3::origin());
        r.add_visual(&link, bone(a.coords, b.coords, 0.026, side(&link)));
    }
    // pelvis around TB, down to the hip joints
    r.add_visual(
        "hip",
        shape_at(
            Vector3::new(0.0, 0.0, -0.5 * g.hip_drop),
            Rotation3::identity(),
            Shape::Box([0.14, g.hip_width, g.hip_drop + 0.07]),
            BODY,
        ),
    );
    // trunk from the waist to above the shoulders, and a head: placed in the trunk's upright axes (TB's with
    // T1 = T2 = 0), moved into the link `trunk2` (frame {T1}·Rz(q2); {T2} is its DH constant part further)
    let t2 = robot.trunk.chain.forward(&nalgebra::Vector2::zeros())[1];
    let x2 = robot.trunk.chain.joints[1].fixed_part();
    let waist = robot.trunk.chain.base.translation.vector.z;
    let sh = t2 * Point3::from(robot.shoulders[0].translation.vector); // left shoulder in TB, upright
    let (lo, hi) = (waist + 0.04, sh.z + 0.05);
    let half = (sh.y - 0.045).max(0.05);
    // a pose given in TB's upright axes, in the link trunk2
    let link_pose = |p: Vector3<f64>| {
        x2 * t2.inverse() * Pose::from_parts(Translation3::from(p), Rotation3::identity())
    };
    let put = |r: &mut Robot, p: Vector3<f64>, shape: Shape, rgba: [f64; 4]| {
        r.add_visual(
            "trunk2",
            Visual {
                origin: link_pose(p),
                shape,
                rgba,
            },
        );
    };
    put(
        &mut r,
        Vector3::new(sh.x, 0.0, 0.5 * (lo + hi)),
        Shape::Box([0.17, 2.0 * half, hi - lo]),
        BODY,
    );
    put(
        &mut r,
        Vector3::new(sh.x, 0.0, hi + 0.03),
        Shape::Cylinder {
            radius: 0.035,
            length: 0.06,
        },
        JOINT,
    );
    put(
        &mut r,
        Vector3::new(sh.x, 0.0, hi + 0.15),
        Shape::Sphere(0.1),
        BODY,
    );
    for s in &robot.shoulders {
        let p = x2 * Point3::from(s.translation.vector);
        r.add_visual(
            "trunk2",
            shape_at(p.coords, Rotation3::identity(), Shape::Sphere(0.045), JOINT),
        );
    }
    r.to_urdf()
}

/// The KUBIR-2 arm's URDF (no payload in the links: the page draws it) with its visual shapes.
pub fn arm_view_urdf() -> Result<String, StudyError> {
    let mut r = arm_robot(&builtin_model()?, 0.0);
    add_bones(&mut r, 0.022, 0.03, |_| ARM);
    r.add_visual(
        "gripper_centre",
        shape_at(
            Vector3::zeros(),
            Rotation3::identity(),
            Shape::Box([0.05, 0.05, 0.05]),
            JOINT,
        ),
    );
    Ok(r.to_urdf())
}

/// The ground corners of the sole of foot frame `foot` (within [`CONTACT_TOLERANCE`] of the ground) and its
/// outline.
fn sole(robot: &BipedRobot, foot: &Pose) -> (Vec<Point3<f64>>, Vec<[f64; 2]>) {
    let g = &robot.geometry;
    let corners = [
        (-g.heel, -0.5 * g.sole_width),
        (g.toe, -0.5 * g.sole_width),
        (g.toe, 0.5 * g.sole_width),
        (-g.heel, 0.5 * g.sole_width),
    ]
    .map(|(x, y)| foot * Point3::new(x, y, 0.0));
    let on: Vec<Point3<f64>> = corners
        .iter()
        .filter(|p| p.z.abs() <= CONTACT_TOLERANCE)
        .map(|p| Point3::new(p.x, p.y, 0.0))
        .collect();
    (on, corners.iter().map(|p| [r5(p.x), r5(p.y)]).collect())
}

/// A polygon on the ground, its corners (x, y) in m.
type Polygon = Vec<[f64; 2]>;

/// Support polygons and footprints of the feet poses `[left, right]` per frame.
fn ground(robot: &BipedRobot, feet: &[[Pose; 2]]) -> (Vec<Polygon>, Vec<Polygon>) {
    let mut support = Vec::with_capacity(feet.len());
    let mut prints: Vec<Polygon> = Vec::new();
    for f in feet {
        let mut on = Vec::new();
        for p in f {
            let (pts, outline) = sole(robot, p);
            if pts.len() == 4 {
                let fresh = prints.iter().all(|o| {
                    o.iter()
                        .zip(&outline)
                        .any(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]) > 1e-3)
                });
                if fresh {
                    prints.push(outline);
                }
            }
            on.extend(pts);
        }
        support.push(
            convex_hull(&on)
                .into_iter()
                .map(|(x, y)| [r5(x), r5(y)])
                .collect(),
        );
    }
    (support, prints)
}

fn joint_names() -> Vec<String> {
    BipedRobot::joint_names().to_vec()
}

/// The page of a gait study, `fps` frames per second.
pub fn from_gait(study: &GaitStudy, fps: u32) -> WalkView {
    let r = &study.result;
    let keep = frames(r.samples.len(), every(r.dt, fps));
    let s: Vec<_> = keep.iter().map(|&k| &r.samples[k]).collect();
    let feet: Vec<[Pose; 2]> = s
        .iter()
        .map(|x| [x.left_foot.pose, x.right_foot.pose])
        .collect();
    let (support, footprints) = ground(&study.robot, &feet);
    let p = &study.summary.parameters;
    WalkView {
        title: format!("biped-cosim: {}", study.summary.case),
        subtitle: format!(
            "walking parameters (Kim & Kim, Table 1) S_x = {} m, S_θ = {} rad, slope g_θ = {} rad; {:.2} s; the ZMP of the computed motion (eq. 4.1) dashed",
            p.s_x, p.s_theta, p.g_theta, study.summary.duration_s
        ),
        slope_rad: p.g_theta,
        t: s.iter().map(|x| r5(x.t)).collect(),
        robots: vec![ViewRobot {
            name: "biped".into(),
            urdf: biped_urdf(&study.robot),
            joints: joint_names(),
            q: s.iter().map(|x| x.q.iter().map(|v| r5(*v)).collect()).collect(),
            base: Some(s.iter().map(|x| pose7(&x.hip.pose)).collect()),
            mount: None,
        }],
        zmp_planned: s.iter().map(|x| [r5(x.zmp_plan.0), r5(x.zmp_plan.1)]).collect(),
        zmp_actual: s.iter().map(|x| [r5(x.zmp.0), r5(x.zmp.1)]).collect(),
        support,
        footprints,
        payload: None,
    }
}

/// The hip (TB) pose from a foot base frame and that leg's joint angles: foot · {L0} · {L6}(q) · (TB→{L6})⁻¹,
/// the leg's forward kinematics (the system's outputs give the hip's yaw but not its roll).
pub fn hip_from_foot(robot: &BipedRobot, side: Side, foot: &Pose, q: &[f64; 6]) -> Pose {
    let leg = robot.leg(side);
    let l6 = leg.dynamics.chain.forward(&SVector::<f64, 6>::from(*q))[5];
    leg.l0_pose(foot) * l6 * leg.hip_to_l6.inverse()
}

/// A foot pose from its outputs x y z yaw pitch: R = Rz(yaw) Ry(pitch).
fn foot_pose(v: [f64; 5]) -> Pose {
    Pose::from_parts(
        Translation3::new(v[0], v[1], v[2]),
        Rotation3::from_axis_angle(&Vector3::z_axis(), v[3])
            * Rotation3::from_axis_angle(&Vector3::y_axis(), v[4]),
    )
}

/// The page of a system run from the master's table (`outputs_payload.csv`): BipedGait's joint angles, foot
/// poses and ZMP, both arms' joint angles, on the default robot (the system's), with `payload_kg` between the
/// grippers, on a ground of slope `slope_rad`.
pub fn from_system_table(
    table: &NumTable,
    payload_kg: f64,
    slope_rad: f64,
    title: &str,
    fps: u32,
) -> Result<WalkView, StudyError> {
    let robot = BipedRobot::default_robot();
    let (gv, av) = (biped_gait::vars(), kubir_arm::vars());
    let gait = |name: &str| table.values(&format!("{}.{name}", ssp::GAIT));
    let time = table.values("time")?;
    let dt = if time.len() > 1 {
        (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64
    } else {
        1.0
    };
    let keep = frames(time.len(), every(dt, fps));
    let pick = |v: Vec<f64>| keep.iter().map(|&k| v[k]).collect::<Vec<f64>>();
    let q: Vec<Vec<f64>> = (0..14)
        .map(|j| gait(gv.q[j].name()).map(pick))
        .collect::<Result<_, _>>()?;
    let foot: Vec<Vec<Vec<f64>>> = (0..2)
        .map(|s| {
            (0..5)
                .map(|k| gait(gv.foot[s][k].name()).map(pick))
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<_, _>>()?;
    let zmp = |x: &str, y: &str| -> Result<Vec<[f64; 2]>, IoError> {
        let (x, y) = (pick(gait(x)?), pick(gait(y)?));
        Ok(x.iter().zip(&y).map(|(a, b)| [r5(*a), r5(*b)]).collect())
    };
    let n = keep.len();
    let feet: Vec<[Pose; 2]> = (0..n)
        .map(|i| std::array::from_fn(|s| foot_pose(std::array::from_fn(|k| foot[s][k][i]))))
        .collect();
    let base = (0..n)
        .map(|i| {
            let ql: [f64; 6] = std::array::from_fn(|j| q[j][i]);
            pose7(&hip_from_foot(&robot, Side::Left, &feet[i][0], &ql))
        })
        .collect();
    let (support, footprints) = ground(&robot, &feet);
    let rows = |cols: &[Vec<f64>]| -> Vec<Vec<f64>> {
        (0..n)
            .map(|i| cols.iter().map(|c| r5(c[i])).collect())
            .collect()
    };
    let mut robots = vec![ViewRobot {
        name: "biped".into(),
        urdf: biped_urdf(&robot),
        joints: joint_names(),
        q: rows(&q),
        base: Some(base),
        mount: None,
    }];
    let arm = arm_view_urdf()?;
    for (k, name) in ARMS.iter().enumerate() {
        let cols: Vec<Vec<f64>> = (0..5)
            .map(|j| {
                table
                    .values(&format!("{name}.{}", av.q[j].name()))
                    .map(pick)
            })
            .collect::<Result<_, _>>()?;
        // the shoulder frame in the link trunk2 ({T2} is the DH constant part of T2 further)
        let s = robot.trunk.chain.joints[1].fixed_part() * robot.shoulders[k];
        let qt = UnitQuaternion::from_rotation_matrix(&s.rotation);
        robots.push(ViewRobot {
            name: format!("{name} arm"),
            urdf: arm.clone(),
            joints: (1..=5).map(|i| format!("q{i}")).collect(),
            q: rows(&cols),
            base: None,
            mount: Some(Mount {
                robot: "biped".into(),
                link: "trunk2".into(),
                xyz: s.translation.vector.into(),
                quat: [qt.i, qt.j, qt.k, qt.w],
                mirror_y: k == 1,
            }),
        });
    }
    Ok(WalkView {
        title: format!("biped-cosim: {title}"),
        subtitle: format!(
            "BipedGait with two KubirArm arms holding {payload_kg} kg (drawn as water between the grippers); {:.2} s; the actual ZMP with the arms' wrenches dashed",
            time.last().copied().unwrap_or(0.0)
        ),
        slope_rad,
        t: keep.iter().map(|&k| r5(time[k])).collect(),
        robots,
        zmp_planned: zmp(gv.zmp_planned[0].name(), gv.zmp_planned[1].name())?,
        zmp_actual: zmp(gv.zmp_actual[0].name(), gv.zmp_actual[1].name())?,
        support,
        footprints,
        payload: (payload_kg > 0.0).then(|| ViewPayload {
            kg: payload_kg,
            density: PAYLOAD_DENSITY,
            between: ARMS.map(|a| [format!("{a} arm"), "gripper_centre".to_string()]),
        }),
    })
}

/// The slope angle the SSP in `dir` gave BipedGait (`g_theta` in `resources/gait.ssv`; absent: the FMU's
/// default, 0), or `None` when `dir` holds no SSP.
fn ssp_slope(dir: &Path) -> Result<Option<f64>, StudyError> {
    let path = [FmiVersion::Fmi2, FmiVersion::Fmi3]
        .map(|v| dir.join(ssp::ssp_file_name(v)))
        .into_iter()
        .find(|p| p.is_file());
    let Some(path) = path else { return Ok(None) };
    let bad = |what: String| StudyError::MissingResult {
        path: path.clone(),
        what,
    };
    let file = std::fs::File::open(&path).map_err(|e| IoError::file(&path, e))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| bad(format!("not a zip: {e}")))?;
    let name = ssp::ssv_path(ssp::GAIT);
    let mut text = String::new();
    std::io::Read::read_to_string(
        &mut zip
            .by_name(&name)
            .map_err(|e| bad(format!("no {name}: {e}")))?,
        &mut text,
    )
    .map_err(|e| IoError::file(&path, e))?;
    // <ssv:Parameter name="g_theta" ...><ssv:Real value="..." .../></ssv:Parameter>
    let Some(at) = text.find("name=\"g_theta\"") else {
        return Ok(Some(0.0));
    };
    let rest = &text[at..];
    let value = rest
        .find("value=\"")
        .map(|i| &rest[i + 7..])
        .and_then(|r| r.split('"').next())
        .and_then(|v| v.parse::<f64>().ok())
        .ok_or_else(|| bad(format!("{name}: g_theta without a numeric value")))?;
    Ok(Some(value))
}

/// The page of a `biped-cosim cosim system` output directory: its `summary.json` (payload, walk), the master's
/// table with the payload (`outputs_payload.csv`) and the slope from the SSP that ran (else from the
/// experiment of Table 4).
pub fn from_system_dir(dir: &Path, fps: u32) -> Result<WalkView, StudyError> {
    let sp = dir.join("summary.json");
    let text = std::fs::read_to_string(&sp).map_err(|e| StudyError::MissingResult {
        path: sp.clone(),
        what: format!("not a `biped-cosim cosim system` output directory ({e})"),
    })?;
    let s: SystemSummary = serde_json::from_str(&text).map_err(|source| StudyError::JsonFile {
        path: sp.clone(),
        source,
    })?;
    let table = csv::read(&dir.join(MASTER_OUTPUTS[0]))?;
    let slope = match ssp_slope(dir)? {
        Some(g) => g,
        None if s.experiment > 0 => experiment(s.experiment)?.params.g_theta,
        None => 0.0,
    };
    let title = match s.experiment {
        0 => format!("walk {} in {}", s.walk, s.master),
        n => format!("experiment {n} in {}", s.master),
    };
    from_system_table(&table, s.payload_kg, slope, &title, fps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::studies::gait::{self, GaitInput};

    fn study() -> GaitStudy {
        let case = gait::prepare(&GaitInput::Experiment {
            n: 3,
            cycles: 1,
            dt: 1e-3,
        })
        .unwrap();
        gait::run(case).unwrap()
    }

    #[test]
    fn gait_view_follows_the_samples() {
        let st = study();
        let v = from_gait(&st, 50);
        let n = st.result.samples.len();
        // every 20th sample and the last
        assert_eq!(
            v.t.len(),
            (n - 1) / 20 + 1 + usize::from(!(n - 1).is_multiple_of(20))
        );
        assert_eq!(v.t.last().copied(), Some(r5(st.result.samples[n - 1].t)));
        let b = &v.robots[0];
        let (q, base) = (&b.q, b.base.as_ref().unwrap());
        assert_eq!(q.len(), v.t.len());
        let s20 = &st.result.samples[20];
        assert!((q[1][3] - s20.q[3]).abs() < 1e-5);
        assert!((base[1][0] - s20.hip.pose.translation.x).abs() < 1e-5);
        assert_eq!(v.zmp_actual[1], [r5(s20.zmp.0), r5(s20.zmp.1)]);
        // every animated joint is a revolute joint of the URDF
        for j in &b.joints {
            assert!(
                b.urdf
                    .contains(&format!("<joint name=\"{j}\" type=\"revolute\">")),
                "{j}"
            );
        }
        // the support polygon: both soles while standing on both feet, one while the other swings
        let sizes: Vec<usize> = v.support.iter().map(Vec::len).collect();
        assert!(sizes.iter().all(|&k| k >= 2), "{sizes:?}");
        assert!(
            sizes.contains(&4) && sizes.iter().any(|&k| k > 4),
            "{sizes:?}"
        );
        assert!(!v.footprints.is_empty());
    }

    #[test]
    fn the_support_polygon_holds_the_planned_zmp() {
        // the plan keeps its ZMP inside the support polygon; the polygon here is rebuilt from the sole corners
        let st = study();
        let v = from_gait(&st, 100);
        for (poly, z) in v.support.iter().zip(&v.zmp_planned) {
            if poly.len() < 3 {
                continue;
            }
            let inside = (0..poly.len()).all(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                (b[0] - a[0]) * (z[1] - a[1]) - (b[1] - a[1]) * (z[0] - a[0]) >= -1e-4
            });
            assert!(inside, "planned ZMP {z:?} outside {poly:?}");
        }
    }

    #[test]
    fn hip_from_the_foot_is_the_hip_of_the_gait() {
        let st = study();
        let robot = &st.robot;
        for s in st.result.samples.iter().step_by(97) {
            for (side, foot, off) in [
                (Side::Left, &s.left_foot, 0),
                (Side::Right, &s.right_foot, 6),
            ] {
                let q: [f64; 6] = std::array::from_fn(|j| s.q[off + j]);
                let h = hip_from_foot(robot, side, &foot.pose, &q);
                let d = (h.translation.vector - s.hip.pose.translation.vector).norm();
                // (the matrices: angle_to's acos loses half the digits)
                let a = (h.rotation.matrix() - s.hip.pose.rotation.matrix()).norm();
                assert!(d < 1e-9 && a < 1e-9, "t = {}: {d} m, {a} rad", s.t);
            }
        }
    }

    #[test]
    fn the_urdf_carries_the_shapes() {
        let u = biped_urdf(&BipedRobot::default_robot());
        assert!(
            u.contains("<box size=")
                && u.contains("<cylinder radius=")
                && u.contains("<sphere radius=")
        );
        // the model's part is the URDF of `biped-cosim urdf biped`: same joints, same origins
        let plain = crate::io::urdf::to_urdf(
            &BipedRobot::default_robot().tree(),
            "biped",
            2.0 * std::f64::consts::PI,
            2000.0,
            50.0,
        );
        let joints = |t: &str| -> Vec<String> {
            t.split("<joint ")
                .skip(1)
                .map(|s| s.split("</joint>").next().unwrap().to_string())
                .collect()
        };
        assert_eq!(joints(&u), joints(&plain));
        let a = arm_view_urdf().unwrap();
        assert!(a.contains("<link name=\"gripper_centre\">"));
    }
}
