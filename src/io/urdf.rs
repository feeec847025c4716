//! URDF, the one writer: a robot is a list of [`Element`]s (links with their inertia and optional visual
//! shapes, fixed and revolute joints) rendered by [`Robot::to_urdf`]. Two robots are built here: any [`Tree`]
//! (the biped, one leg) by [`to_urdf`] / [`tree_robot`], and the KUBIR-2 arm by [`arm_urdf`] / [`arm_robot`];
//! `biped-cosim urdf` writes them without visuals, the walk viewer (`crate::studies::view`) adds its shapes. Joint angles of the URDF equal the models' generalised
//! coordinates; inertias are written about the centre of mass in the link frame (inertial `rpy` = 0).

use crate::arm::model::{ArmModel, N};
use crate::dynamics::tree::{Tree, TreeJoint};
use crate::kinematics::Pose;
use nalgebra::{Matrix3, Vector3};
use std::fmt::Write;

/// Mass data of a link: centre of mass (m) and inertia about it (kg·m²), both in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Inertial {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

/// The kind of a joint.
#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    Fixed,
    /// About `axis` (joint frame), with limits `[lower, upper]` (rad), effort (N·m) and velocity (rad/s).
    Revolute {
        axis: Vector3<f64>,
        lower: f64,
        upper: f64,
        effort: f64,
        velocity: f64,
    },
}

/// The geometry of a visual shape (m): a box (edge lengths along x y z), a cylinder along z, a sphere.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box([f64; 3]),
    Cylinder { radius: f64, length: f64 },
    Sphere(f64),
}

/// A shape drawn for a link (`<visual>`): no mass, no effect on the dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// Pose of the shape in the link frame.
    pub origin: Pose,
    pub shape: Shape,
    /// Colour, red green blue alpha in 0..1.
    pub rgba: [f64; 4],
}

/// One element of a URDF robot, written in order.
#[derive(Clone, Debug, PartialEq)]
pub enum Element {
    /// A link; without inertial data it is massless (`world`, marker frames).
    Link {
        name: String,
        comment: Option<String>,
        inertial: Option<Inertial>,
        visuals: Vec<Visual>,
    },
    /// A joint placing `child` at `origin` in `parent`'s frame.
    Joint {
        name: String,
        parent: String,
        child: String,
        origin: Pose,
        kind: JointKind,
    },
}

/// A URDF robot: name, an optional comment before `<robot>`, and its elements.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub comment: Option<String>,
    pub elements: Vec<Element>,
}

fn origin(p: &Pose) -> String {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        t.x, t.y, t.z, r, pi, y
    )
}

fn visual(v: &Visual) -> String {
    let geometry = match v.shape {
        Shape::Box([x, y, z]) => format!("<box size=\"{x} {y} {z}\"/>"),
        Shape::Cylinder { radius, length } => {
            format!("<cylinder radius=\"{radius}\" length=\"{length}\"/>")
        }
        Shape::Sphere(r) => format!("<sphere radius=\"{r}\"/>"),
    };
    let [r, g, b, a] = v.rgba;
    format!(
        "    <visual>\n      {}\n      <geometry>{geometry}</geometry>\n      <material name=\"rgba_{r}_{g}_{b}_{a}\"><color rgba=\"{r} {g} {b} {a}\"/></material>\n    </visual>\n",
        origin(&v.origin)
    )
}

impl Robot {
    /// Adds `v` to the visuals of link `link`; false if the robot has no such link.
    pub fn add_visual(&mut self, link: &str, v: Visual) -> bool {
        for e in &mut self.elements {
            if let Element::Link { name, visuals, .. } = e {
                if name == link {
                    visuals.push(v);
                    return true;
                }
            }
        }
        false
    }

    /// URDF text.
    pub fn to_urdf(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\"?>\n");
        if let Some(c) = &self.comment {
            let _ = writeln!(s, "<!-- {c} -->");
        }
        let _ = writeln!(s, "<robot name=\"{}\">", self.name);
        for e in &self.elements {
            match e {
                Element::Link {
                    name,
                    comment,
                    inertial: None,
                    visuals,
                } if visuals.is_empty() => {
                    let _ = writeln!(s, "  <link name=\"{name}\"/>");
                    debug_assert!(comment.is_none(), "massless links carry no comment");
                }
                Element::Link {
                    name,
                    comment,
                    inertial,
                    visuals,
                } => {
                    let _ = writeln!(s, "  <link name=\"{name}\">");
                    if let Some(c) = comment {
                        let _ = writeln!(s, "    <!-- {c} -->");
                    }
                    if let Some(m) = inertial {
                        let i = &m.inertia;
                        let _ = writeln!(
                            s,
                            "    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>",
                            m.com.x, m.com.y, m.com.z, m.mass, i[(0, 0)], i[(0, 1)], i[(0, 2)], i[(1, 1)], i[(1, 2)], i[(2, 2)]
                        );
                    }
                    for v in visuals {
                        s.push_str(&visual(v));
                    }
                    s.push_str("  </link>\n");
                }
                Element::Joint {
                    name,
                    parent,
                    child,
                    origin: o,
                    kind,
                } => {
                    let ty = match kind {
                        JointKind::Fixed => "fixed",
                        JointKind::Revolute { .. } => "revolute",
                    };
                    let _ = write!(
                        s,
                        "  <joint name=\"{name}\" type=\"{ty}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    {}\n",
                        origin(o)
                    );
                    if let JointKind::Revolute {
                        axis,
                        lower,
                        upper,
                        effort,
                        velocity,
                    } = kind
                    {
                        let _ = write!(
                            s,
                            "    <axis xyz=\"{} {} {}\"/>\n    <limit lower=\"{lower}\" upper=\"{upper}\" effort=\"{effort}\" velocity=\"{velocity}\"/>\n",
                            axis.x, axis.y, axis.z
                        );
                    }
                    s.push_str("  </joint>\n");
                }
            }
        }
        s.push_str("</robot>\n");
        s
    }
}

/// URDF text of `tree`, named `robot` ([`tree_robot`]).
pub fn to_urdf(tree: &Tree, robot: &str, joint_limit: f64, effort: f64, velocity: f64) -> String {
    tree_robot(tree, robot, joint_limit, effort, velocity).to_urdf()
}

/// The URDF robot of `tree`, named `robot`: all links, then all joints. Revolute joints get symmetric limits of
/// `joint_limit` rad and the given effort and velocity limits (URDF requires them; they do not enter the
/// dynamics). Link frames equal the tree's body frames.
pub fn tree_robot(tree: &Tree, robot: &str, joint_limit: f64, effort: f64, velocity: f64) -> Robot {
    let mut elements: Vec<Element> = tree
        .bodies
        .iter()
        .map(|b| Element::Link {
            name: b.name.clone(),
            comment: None,
            inertial: Some(Inertial {
                mass: b.body.mass,
                com: b.body.com,
                inertia: b.body.inertia,
            }),
            visuals: Vec::new(),
        })
        .collect();
    for b in tree.bodies.iter().skip(1) {
        let parent = &tree.bodies[b.parent.expect("non-root body has a parent")].name;
        elements.push(Element::Joint {
            name: b.joint_name.clone(),
            parent: parent.clone(),
            child: b.name.clone(),
            origin: b.placement,
            kind: match b.joint {
                TreeJoint::Fixed => JointKind::Fixed,
                TreeJoint::Revolute { axis } => JointKind::Revolute {
                    axis: axis.into_inner(),
                    lower: -joint_limit,
                    upper: joint_limit,
                    effort,
                    velocity,
                },
            },
        });
    }
    Robot {
        name: robot.to_string(),
        comment: None,
        elements,
    }
}

/// URDF text of the KUBIR-2 arm with `payload` (kg) at the gripper centre ([`arm_robot`]).
pub fn arm_urdf(model: &ArmModel, payload: f64) -> String {
    arm_robot(model, payload).to_urdf()
}

/// The URDF robot of the KUBIR-2 arm (Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot",
/// Table 4.1) with `payload` (kg) lumped into link 5 at the gripper centre.
///
/// World = frame 0 of the model (gravity along −z). Joint `qi` turns about `z_{i−1}`; the URDF frame of
/// `link{i}` is `frame_{i−1} · Rz(q_i)`, so the joint angles equal the model's `q` and the next joint sits at the
/// constant DH transform `Rz(θ0) Tz(d) Tx(a) Rx(α)`. Inertias are expressed in these frames. A massless
/// `gripper_centre` link marks the load point.
pub fn arm_robot(model: &ArmModel, payload: f64) -> Robot {
    let links = model.links_with_payload(payload);
    let names = [
        "shoulder_yaw",
        "shoulder_pitch",
        "elbow_pitch",
        "wrist_pitch",
        "wrist_roll",
    ];
    let mut elements = vec![Element::Link {
        name: "world".into(),
        comment: None,
        inertial: None,
        visuals: Vec::new(),
    }];
    let mut parent = "world".to_string();
    let mut origin = model.chain.base;
    for i in 0..N {
        let child = format!("link{}", i + 1);
        let [lower, upper] = model.q_range[i];
        elements.push(Element::Joint {
            name: format!("q{}", i + 1),
            parent: parent.clone(),
            child: child.clone(),
            origin,
            kind: JointKind::Revolute {
                axis: Vector3::z(),
                lower,
                upper,
                effort: 1000.0,
                velocity: 10.0,
            },
        });
        // Frame i relative to the URDF frame of link i.
        let x = model.chain.joints[i].transform(0.0);
        let b = &links[i];
        let rm = x.rotation.matrix();
        elements.push(Element::Link {
            name: child.clone(),
            comment: Some(names[i].into()),
            inertial: Some(Inertial {
                mass: b.mass,
                com: (x * nalgebra::Point3::from(b.com)).coords,
                inertia: rm * b.inertia * rm.transpose(),
            }),
            visuals: Vec::new(),
        });
        parent = child;
        origin = x;
    }
    let g = model.gripper_point;
    elements.push(Element::Joint {
        name: "gripper".into(),
        parent,
        child: "gripper_centre".into(),
        origin: origin * Pose::translation(g.x, g.y, g.z),
        kind: JointKind::Fixed,
    });
    elements.push(Element::Link {
        name: "gripper_centre".into(),
        comment: None,
        inertial: None,
        visuals: Vec::new(),
    });
    Robot {
        name: "kubir2_arm".into(),
        comment: Some(format!(
            "KUBIR-2 arm (Lim 2007), generated by biped-cosim from the arm data; payload {payload} kg at the gripper centre."
        )),
        elements,
    }
}
