//! URDF export of a [`Tree`]: the one place where URDF is written. Joint angles of the URDF equal the tree's
//! generalised coordinates; link frames equal the tree's body frames; inertias are written in the link frame
//! (inertial `rpy` = 0) about the centre of mass.

use crate::dynamics::tree::{Tree, TreeJoint};
use crate::kinematics::Pose;
use std::fmt::Write;

fn origin(p: &Pose) -> String {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        t.x, t.y, t.z, r, pi, y
    )
}

/// URDF text of `tree`, named `robot`. Revolute joints get symmetric limits of `joint_limit` rad and the
/// given effort and velocity limits (URDF requires them; they do not enter the dynamics).
pub fn to_urdf(tree: &Tree, robot: &str, joint_limit: f64, effort: f64, velocity: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>\n<robot name=\"{robot}\">");
    for b in &tree.bodies {
        let m = &b.body;
        let i = &m.inertia;
        let _ = writeln!(
            s,
            "  <link name=\"{}\">\n    <inertial>\n      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n  </link>",
            b.name, m.com.x, m.com.y, m.com.z, m.mass, i[(0, 0)], i[(0, 1)], i[(0, 2)], i[(1, 1)], i[(1, 2)], i[(2, 2)]
        );
    }
    for b in tree.bodies.iter().skip(1) {
        let parent = &tree.bodies[b.parent.expect("non-root body has a parent")].name;
        match b.joint {
            TreeJoint::Fixed => {
                let _ = writeln!(
                    s,
                    "  <joint name=\"{}\" type=\"fixed\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{}\"/>\n    {}\n  </joint>",
                    b.joint_name,
                    b.name,
                    origin(&b.placement)
                );
            }
            TreeJoint::Revolute { axis } => {
                let _ = writeln!(
                    s,
                    "  <joint name=\"{}\" type=\"revolute\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{}\"/>\n    {}\n    <axis xyz=\"{} {} {}\"/>\n    <limit lower=\"{}\" upper=\"{}\" effort=\"{effort}\" velocity=\"{velocity}\"/>\n  </joint>",
                    b.joint_name,
                    b.name,
                    origin(&b.placement),
                    axis.x,
                    axis.y,
                    axis.z,
                    -joint_limit,
                    joint_limit
                );
            }
        }
    }
    s.push_str("</robot>\n");
    s
}
