//! Gmsh `.msh` 4.1 ASCII reader: nodes, tet10 (type 11) and hex20 (type 17) volume elements, physical groups.
//! Every physical group (any dimension) becomes a node group with its name; physical volumes also name
//! element sets for material assignment. Node orders are converted to VTK / CalculiX order. Each solid keeps
//! its Gmsh element tag and line, so that errors name them rather than internal indices.
use crate::error::{FeaError, Result};
use nalgebra::Vector3;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Contents of a Gmsh mesh.
#[derive(Debug, Clone, Default)]
pub struct Mesh {
    pub nodes: Vec<Vector3<f64>>,
    /// (kind, nodes in VTK order, physical volume names).
    pub solids: Vec<(crate::solid::SolidKind, Vec<usize>, Vec<String>)>,
    /// Per solid: its Gmsh element tag and the (1-based) line of the file that defines it.
    pub solid_origin: Vec<(usize, usize)>,
    pub groups: BTreeMap<String, Vec<usize>>,
}

fn nodes_of_type(t: usize) -> Option<usize> {
    Some(match t {
        1 => 2,
        2 => 3,
        3 => 4,
        4 => 4,
        5 => 8,
        6 => 6,
        7 => 5,
        8 => 3,
        9 => 6,
        10 => 9,
        11 => 10,
        12 => 27,
        15 => 1,
        16 => 8,
        17 => 20,
        18 => 15,
        _ => return None,
    })
}

/// (entity dim, entity tag, element type, per element (tag, 0-based line, node tags)).
type ElementBlock = (usize, i64, usize, Vec<(usize, usize, Vec<usize>)>);

/// Gmsh hex20 order → VTK order: VTK node i is Gmsh node `GMSH_HEX20[i]`.
const GMSH_HEX20: [usize; 20] = [
    0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 13, 9, 16, 18, 19, 17, 10, 12, 14, 15,
];
/// Gmsh tet10 order → VTK order (nodes 8 and 9 swapped).
const GMSH_TET10: [usize; 10] = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8];

/// Whitespace-separated integers of line `ln` (those that parse; none past the end of the text).
fn ints<T: std::str::FromStr>(lines: &[&str], ln: usize) -> Vec<T> {
    lines
        .get(ln)
        .unwrap_or(&"")
        .split_whitespace()
        .filter_map(|v| v.parse().ok())
        .collect()
}

/// The four integers of a section or block header at line `ln`; `None` unless there are exactly four.
fn header<T: std::str::FromStr>(lines: &[&str], ln: usize) -> Option<Vec<T>> {
    Some(ints(lines, ln)).filter(|h: &Vec<T>| h.len() == 4)
}

/// Reads a `.msh` 4.1 ASCII file.
pub fn read(path: &Path) -> Result<Mesh> {
    let text = std::fs::read_to_string(path).map_err(|e| FeaError::io(path, e))?;
    parse(&text, path)
}

/// Parses `.msh` 4.1 ASCII text (`path` for messages).
pub fn parse(text: &str, path: &Path) -> Result<Mesh> {
    let lines: Vec<&str> = text.lines().collect();
    let err = |line: usize, m: String| FeaError::Msh {
        path: path.to_path_buf(),
        line: line + 1,
        message: m,
    };
    let mut i = 0;
    let mut phys_names: HashMap<(usize, i64), String> = HashMap::new();
    let mut entity_phys: HashMap<(usize, i64), Vec<i64>> = HashMap::new();
    let mut tag_to_idx: HashMap<usize, usize> = HashMap::new();
    let mut mesh = Mesh::default();
    let mut elem_blocks: Vec<ElementBlock> = Vec::new();
    let mut seen_format = false;
    let num = |s: &str, line: usize| -> Result<f64> {
        s.parse::<f64>()
            .map_err(|_| err(line, format!("expected a number, got `{s}`")))
    };
    while i < lines.len() {
        let l = lines[i].trim();
        match l {
            "$MeshFormat" => {
                let f: Vec<&str> = lines.get(i + 1).unwrap_or(&"").split_whitespace().collect();
                if f.first().map(|v| v.starts_with("4.1")) != Some(true) || f.get(1) != Some(&"0") {
                    return Err(err(
                        i + 1,
                        format!("only ASCII MSH 4.1 is supported, got `{}`", f.join(" ")),
                    ));
                }
                seen_format = true;
                i += 2;
            }
            "$PhysicalNames" => {
                let n = num(lines.get(i + 1).unwrap_or(&""), i + 1)? as usize;
                for k in 0..n {
                    let ln = i + 2 + k;
                    let s = lines
                        .get(ln)
                        .ok_or_else(|| err(ln, "truncated $PhysicalNames".into()))?;
                    let mut it = s.splitn(3, char::is_whitespace);
                    let dim = num(it.next().unwrap_or(""), ln)? as usize;
                    let tag = num(it.next().unwrap_or(""), ln)? as i64;
                    let name = it.next().unwrap_or("").trim().trim_matches('"').to_string();
                    phys_names.insert((dim, tag), name);
                }
                i += 2 + n;
            }
            "$Entities" => {
                let c: Vec<usize> = header(&lines, i + 1)
                    .ok_or_else(|| err(i + 1, "bad $Entities header".into()))?;
                let mut ln = i + 2;
                for (dim, &cnt) in c.iter().enumerate() {
                    for _ in 0..cnt {
                        let f: Vec<f64> = lines
                            .get(ln)
                            .unwrap_or(&"")
                            .split_whitespace()
                            .map(|v| num(v, ln))
                            .collect::<Result<_>>()?;
                        // point: tag x y z nphys phys...; others: tag minx miny minz maxx maxy maxz nphys phys... nbound ...
                        let off = if dim == 0 { 4 } else { 7 };
                        let np = *f
                            .get(off)
                            .ok_or_else(|| err(ln, "truncated entity".into()))?
                            as usize;
                        let phys: Vec<i64> = f
                            .get(off + 1..off + 1 + np)
                            .ok_or_else(|| err(ln, "truncated entity".into()))?
                            .iter()
                            .map(|v| *v as i64)
                            .collect();
                        entity_phys.insert((dim, f[0] as i64), phys);
                        ln += 1;
                    }
                }
                i = ln + 1;
            }
            "$Nodes" => {
                let h: Vec<usize> =
                    header(&lines, i + 1).ok_or_else(|| err(i + 1, "bad $Nodes header".into()))?;
                let mut ln = i + 2;
                for _ in 0..h[0] {
                    let b: Vec<usize> = header(&lines, ln)
                        .ok_or_else(|| err(ln, "bad node block header".into()))?;
                    if b[2] != 0 {
                        return Err(err(ln, "parametric nodes are not supported".into()));
                    }
                    let n = b[3];
                    for k in 0..n {
                        let tag: usize = lines
                            .get(ln + 1 + k)
                            .and_then(|s| s.trim().parse().ok())
                            .ok_or_else(|| err(ln + 1 + k, "bad node tag".into()))?;
                        let c: Vec<f64> = lines
                            .get(ln + 1 + n + k)
                            .unwrap_or(&"")
                            .split_whitespace()
                            .map(|v| num(v, ln + 1 + n + k))
                            .collect::<Result<_>>()?;
                        if c.len() != 3 {
                            return Err(err(
                                ln + 1 + n + k,
                                format!("node {tag}: expected 3 coordinates, got {}", c.len()),
                            ));
                        }
                        tag_to_idx.insert(tag, mesh.nodes.len());
                        mesh.nodes.push(Vector3::new(c[0], c[1], c[2]));
                    }
                    ln += 1 + 2 * n;
                }
                i = ln + 1;
            }
            "$Elements" => {
                let h: Vec<usize> = header(&lines, i + 1)
                    .ok_or_else(|| err(i + 1, "bad $Elements header".into()))?;
                let mut ln = i + 2;
                for _ in 0..h[0] {
                    let b: Vec<i64> = header(&lines, ln)
                        .ok_or_else(|| err(ln, "bad element block header".into()))?;
                    let (dim, etag, ty, n) = (b[0] as usize, b[1], b[2] as usize, b[3] as usize);
                    let nn = nodes_of_type(ty)
                        .ok_or_else(|| err(ln, format!("unsupported Gmsh element type {ty}")))?;
                    let mut els = Vec::with_capacity(n);
                    for k in 0..n {
                        let v: Vec<usize> = ints(&lines, ln + 1 + k);
                        if v.len() != nn + 1 {
                            return Err(err(
                                ln + 1 + k,
                                format!(
                                    "element type {ty} needs {nn} nodes, got {}",
                                    v.len().saturating_sub(1)
                                ),
                            ));
                        }
                        els.push((v[0], ln + 1 + k, v[1..].to_vec()));
                    }
                    elem_blocks.push((dim, etag, ty, els));
                    ln += 1 + n;
                }
                i = ln + 1;
            }
            _ => i += 1,
        }
    }
    if !seen_format {
        return Err(err(0, "no $MeshFormat section".into()));
    }
    let mut groups: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (dim, etag, ty, els) in elem_blocks {
        let phys = entity_phys.get(&(dim, etag)).cloned().unwrap_or_default();
        let names: Vec<String> = phys
            .iter()
            .map(|p| {
                phys_names
                    .get(&(dim, *p))
                    .cloned()
                    .unwrap_or_else(|| format!("{dim}:{p}"))
            })
            .collect();
        for (tag, ln, v) in els {
            let mut idx = Vec::with_capacity(v.len());
            for t in &v {
                idx.push(*tag_to_idx.get(t).ok_or_else(|| {
                    err(ln, format!("element {tag} references undefined node {t}"))
                })?);
            }
            for nm in &names {
                groups
                    .entry(nm.clone())
                    .or_default()
                    .extend(idx.iter().copied());
            }
            let (kind, order): (_, &[usize]) = match ty {
                11 => (crate::solid::SolidKind::Tet10, &GMSH_TET10),
                17 => (crate::solid::SolidKind::Hex20, &GMSH_HEX20),
                4 | 5 | 12 if dim == 3 => return Err(err(ln, format!("element {tag}: volume element type {ty} is linear or unsupported; mesh with second order tet10 (11) or hex20 (17, Mesh.SecondOrderIncomplete = 1)"))),
                _ => continue,
            };
            mesh.solids
                .push((kind, order.iter().map(|&k| idx[k]).collect(), names.clone()));
            mesh.solid_origin.push((tag, ln + 1));
        }
    }
    for v in groups.values_mut() {
        v.sort_unstable();
        v.dedup();
    }
    mesh.groups = groups;
    Ok(mesh)
}
