//! VTK XML unstructured grid (`.vtu`, ASCII) for ParaView: beams as lines, tet10 / hex20 as quadratic cells,
//! point data displacement, rotation and von Mises stress.
use crate::analysis::Solution;
use crate::model::{Element, Model};
use crate::solid::SolidKind;
use std::fmt::Write;

/// The `.vtu` document.
pub fn vtu(m: &Model, s: Option<&Solution>) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>");
    let _ = writeln!(
        o,
        "<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
        m.nodes.len(),
        m.elements.len()
    );
    o.push_str(
        "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for p in &m.nodes {
        let _ = writeln!(o, "{:.9e} {:.9e} {:.9e}", p.x, p.y, p.z);
    }
    o.push_str("</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    let mut offsets = Vec::new();
    let mut types = Vec::new();
    let mut off = 0;
    for e in &m.elements {
        let n = e.nodes();
        let line: Vec<String> = n.iter().map(|i| i.to_string()).collect();
        o.push_str(&line.join(" "));
        o.push('\n');
        off += n.len();
        offsets.push(off);
        types.push(match e {
            Element::Beam { .. } => 3,
            Element::Solid {
                kind: SolidKind::Tet10,
                ..
            } => 24,
            Element::Solid {
                kind: SolidKind::Hex20,
                ..
            } => 25,
        });
    }
    o.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    o.push_str(
        &offsets
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" "),
    );
    o.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    o.push_str(
        &types
            .iter()
            .map(|v| v.to_string())
            .collect::<Vec<_>>()
            .join(" "),
    );
    o.push_str("\n</DataArray>\n</Cells>\n");
    if let Some(s) = s {
        o.push_str("<PointData Vectors=\"displacement\" Scalars=\"von_mises\">\n");
        for (name, r) in [("displacement", 0..3), ("rotation", 3..6)] {
            let _ = writeln!(o, "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">");
            for u in &s.u {
                let v = &u[r.clone()];
                let _ = writeln!(o, "{:.9e} {:.9e} {:.9e}", v[0], v[1], v[2]);
            }
            o.push_str("</DataArray>\n");
        }
        o.push_str("<DataArray type=\"Float64\" Name=\"von_mises\" format=\"ascii\">\n");
        for v in &s.von_mises {
            let _ = writeln!(o, "{:.6e}", v.unwrap_or(0.0));
        }
        o.push_str("</DataArray>\n</PointData>\n");
    }
    o.push_str("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    o
}
