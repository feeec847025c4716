//! CSV tables of displacements (with nodal von Mises stress), reactions and group means.
use crate::analysis::Solution;
use crate::model::Model;
use std::fmt::Write;

/// `node,x,y,z,ux,uy,uz,rx,ry,rz,von_mises` (m, rad, Pa; von Mises empty for nodes without solids).
pub fn displacements(m: &Model, s: &Solution) -> String {
    let mut o = String::from("node,x_m,y_m,z_m,ux_m,uy_m,uz_m,rx_rad,ry_rad,rz_rad,von_mises_pa\n");
    for (i, (x, u)) in m.nodes.iter().zip(&s.u).enumerate() {
        let vm = s.von_mises[i]
            .map(|v| format!("{v:.6e}"))
            .unwrap_or_default();
        let _ = writeln!(
            o,
            "{i},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{vm}",
            x.x, x.y, x.z, u[0], u[1], u[2], u[3], u[4], u[5]
        );
    }
    o
}

/// `node,fx,fy,fz,mx,my,mz` for supported nodes (N, N·m).
pub fn reactions(s: &Solution) -> String {
    let mut o = String::from("node,fx_n,fy_n,fz_n,mx_nm,my_nm,mz_nm\n");
    for (i, r) in s.reactions.iter().enumerate() {
        if r.iter().any(|v| *v != 0.0) {
            let _ = writeln!(
                o,
                "{i},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}",
                r[0], r[1], r[2], r[3], r[4], r[5]
            );
        }
    }
    o
}

/// `group,nodes,mean_ux,mean_uy,mean_uz,max_von_mises` for every named group.
pub fn groups(m: &Model, s: &Solution) -> String {
    let mut o = String::from("group,nodes,mean_ux_m,mean_uy_m,mean_uz_m,max_von_mises_pa\n");
    for (name, nodes) in &m.groups {
        let t = s.mean_translation(nodes);
        let vm = nodes
            .iter()
            .filter_map(|&n| s.von_mises[n])
            .fold(0.0f64, f64::max);
        let _ = writeln!(
            o,
            "{name},{},{:.12e},{:.12e},{:.12e},{vm:.6e}",
            nodes.len(),
            t.x,
            t.y,
            t.z
        );
    }
    o
}
