//! CalculiX (`ccx`) input deck of a solid-only model: identical nodes, elements (C3D10 / C3D20, same node
//! order), node sets of every group, material, supports and nodal loads; `*NODE PRINT` of every group.
use crate::error::{FeaError, Result};
use crate::model::{Element, Model};
use crate::solid::SolidKind;
use std::fmt::Write;

/// The `.inp` deck. Beams and rigid couplings are not exported (error).
pub fn inp(m: &Model) -> Result<String> {
    let mut o = String::from("** written by biped-cosim fea (identical mesh for the CalculiX comparison)\n*NODE, NSET=NALL\n");
    for (i, p) in m.nodes.iter().enumerate() {
        let _ = writeln!(o, "{},{},{},{}", i + 1, p.x, p.y, p.z);
    }
    if m.gravity.is_some() {
        return Err(FeaError::Invalid(
            "CalculiX export does not write gravity; use point loads".into(),
        ));
    }
    if !m.couplings.is_empty() {
        return Err(FeaError::Invalid(
            "CalculiX export supports solid-only models (no rigid couplings)".into(),
        ));
    }
    for kind in [SolidKind::Tet10, SolidKind::Hex20] {
        let els: Vec<(usize, &Vec<usize>, usize)> = m
            .elements
            .iter()
            .enumerate()
            .filter_map(|(i, e)| match e {
                Element::Solid {
                    kind: k,
                    nodes,
                    material,
                } if *k == kind => Some((i, nodes, *material)),
                _ => None,
            })
            .collect();
        for mat in 0..m.materials.len() {
            let sel: Vec<_> = els.iter().filter(|e| e.2 == mat).collect();
            if sel.is_empty() {
                continue;
            }
            let t = if kind == SolidKind::Tet10 {
                "C3D10"
            } else {
                "C3D20"
            };
            let _ = writeln!(o, "*ELEMENT, TYPE={t}, ELSET=E_{}_{}", t, mat);
            for (i, nodes, _) in sel {
                let ids: Vec<String> = nodes.iter().map(|n| (n + 1).to_string()).collect();
                // At most 16 entries per line in CalculiX.
                let mut first = true;
                for chunk in std::iter::once(&(i + 1).to_string())
                    .chain(ids.iter())
                    .collect::<Vec<_>>()
                    .chunks(15)
                {
                    if !first {
                        o.push_str(",\n");
                    }
                    o.push_str(
                        &chunk
                            .iter()
                            .map(|s| s.as_str())
                            .collect::<Vec<_>>()
                            .join(","),
                    );
                    first = false;
                }
                o.push('\n');
            }
            let _ = writeln!(o, "*SOLID SECTION, ELSET=E_{t}_{mat}, MATERIAL=M{mat}");
        }
    }
    if m.elements.iter().any(|e| matches!(e, Element::Beam { .. })) {
        return Err(FeaError::Invalid(
            "CalculiX export supports solid-only models (model has beams)".into(),
        ));
    }
    for (mi, (_, mat)) in m.materials.iter().enumerate() {
        let _ = writeln!(
            o,
            "*MATERIAL, NAME=M{mi}\n*ELASTIC\n{},{}\n*DENSITY\n{}",
            mat.e, mat.nu, mat.density
        );
    }
    for (name, nodes) in &m.groups {
        let _ = writeln!(o, "*NSET, NSET=N_{}", name.to_uppercase());
        for c in nodes.chunks(10) {
            let _ = writeln!(
                o,
                "{}",
                c.iter()
                    .map(|n| (n + 1).to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            );
        }
    }
    o.push_str("*BOUNDARY\n");
    for s in &m.supports {
        for &n in &s.nodes {
            for d in 0..3 {
                if s.dofs[d] {
                    let _ = writeln!(o, "{},{},{}", n + 1, d + 1, d + 1);
                }
            }
        }
    }
    o.push_str("*STEP\n*STATIC\n");
    o.push_str("*CLOAD\n");
    for l in &m.loads {
        for d in 0..3 {
            if l.force[d] != 0.0 {
                let _ = writeln!(o, "{},{},{}", l.node + 1, d + 1, l.force[d]);
            }
        }
    }
    for name in m.groups.keys() {
        let _ = writeln!(o, "*NODE PRINT, NSET=N_{}\nU", name.to_uppercase());
    }
    o.push_str("*END STEP\n");
    Ok(o)
}
