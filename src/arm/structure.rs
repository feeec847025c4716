//! The structure of the KUBIR-2 arm as a finite-element model of the generic `fea` crate, for the deflection
//! study of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", M.S. thesis, Korea Maritime
//! University, 2007, ch. 5 ([`crate::studies::deflection`]), and the arm's compliance at the gripper centre that
//! the `KubirArm` FMU ships ([`gripper_compliance`]).
//!
//! Model (every choice is in `data/kubir2_structure.toml`, commented there):
//! - the arm straight and horizontal along +x from the shoulder (worst case for a payload; the thesis does
//!   not give the posture);
//! - joint housings (shoulder, elbow, wrist) as hex20 solid blocks, links as Timoshenko beams (Table 5.2:
//!   "mechanism parts SOLID, links BEAM"), each beam end rigidly coupled to the whole housing face it meets;
//!   [`Geometry::build_solid`] takes the housings from a Gmsh tet10 mesh at Table 5.2's element count instead
//!   (104,642 solids, 360 beams), with everything else the same;
//! - AL6061 of Table 5.1 (E = 68.9 GPa, ν = 0.35, ρ = 2710 kg/m³);
//! - shoulder root face clamped in all directions ("shoulder fixed to a rigid body");
//! - loads at the gripper centre (the study's payload m·g, g = 9.80665 m/s², downward).
//!
//! The wall thickness of the two link tubes (`link_wall`) is the one parameter identified from Table 5.3
//! (`studies::deflection::calibrate_link_wall`). Errors are the `fea` crate's ([`fea::FeaError`]).
use fea::analysis::{solve_cases, Options};
use fea::beam::Section;
use fea::generate::{add_solid, GenElement, Generate, Shape};
use fea::material::Material;
use fea::model::{Element, Model, RigidCoupling, Support};
use fea::{FeaError, Result};
use nalgebra::{Matrix6, Vector3};
use serde::Deserialize;
use std::path::Path;

/// One part of the arm along +x, from the shoulder outwards.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Part {
    /// Joint housing: solid block `length` × `width` (y) × `height` (z), hex20 divisions [x, y, z].
    Housing {
        name: String,
        length: f64,
        width: f64,
        height: f64,
        divisions: [usize; 3],
    },
    /// Link: beam of `length` with a section; `calibrated = true` links use the wall `link_wall`.
    Link {
        name: String,
        length: f64,
        segments: usize,
        section: Section,
        #[serde(default)]
        calibrated: bool,
    },
}

/// Arm geometry of the structural model (SI), as `data/kubir2_structure.toml` gives it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    pub material: Material,
    /// Gravity used for kgf → N, m/s².
    pub g: f64,
    /// Arm length from the shoulder root face to the gripper centre, m (76 cm in the thesis).
    pub total_length: f64,
    /// Wall thickness of the calibrated link tubes, m.
    pub link_wall: f64,
    pub parts: Vec<Part>,
}

/// The built FE model of the arm with its special nodes.
pub struct StructureModel {
    pub model: Model,
    /// Gripper centre (load point) node.
    pub gripper: usize,
}

impl Geometry {
    /// Reads the geometry TOML.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| FeaError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let g: Geometry = toml::from_str(&text).map_err(|e| FeaError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        g.material.validate("kubir2 material")?;
        Ok(g)
    }

    /// Builds the FE model: hex20 housings, links with their `segments` beams.
    pub fn build(&self) -> Result<StructureModel> {
        self.build_with(None, None)
    }

    /// Builds the solid model of Table 5.2 (Lim 2007): the housings from a Gmsh tet10 mesh (physical volumes
    /// `NAME`, faces `NAME_root` / `NAME_tip`, as `scripts/mesh_kubir2.py` writes them; each face must lie at
    /// the housing's place along x), the links as `beams` Timoshenko beams in all, shared out by length (Table
    /// 5.2: 360). Same sections, supports, couplings and load point as [`Geometry::build`].
    pub fn build_solid(&self, mesh: &fea::io::msh::Mesh, beams: usize) -> Result<StructureModel> {
        let links: Vec<f64> = self
            .parts
            .iter()
            .filter_map(|p| match p {
                Part::Link { length, .. } => Some(*length),
                _ => None,
            })
            .collect();
        if beams < links.len() {
            return Err(FeaError::Invalid(format!(
                "{beams} beam elements for {} links: need at least one per link",
                links.len()
            )));
        }
        let total: f64 = links.iter().sum();
        let mut seg: Vec<usize> = links
            .iter()
            .map(|l| ((beams as f64 * l / total).round() as usize).max(1))
            .collect();
        let sum: usize = seg.iter().sum();
        let last = seg.len() - 1;
        seg[last] = (seg[last] + beams).saturating_sub(sum).max(1);
        self.build_with(Some(mesh), Some(seg))
    }

    fn build_with(
        &self,
        mesh: Option<&fea::io::msh::Mesh>,
        link_segments: Option<Vec<usize>>,
    ) -> Result<StructureModel> {
        let len: f64 = self
            .parts
            .iter()
            .map(|p| match p {
                Part::Housing { length, .. } | Part::Link { length, .. } => *length,
            })
            .sum();
        if (len - self.total_length).abs() > 1e-9 {
            return Err(FeaError::Invalid(format!(
                "arm parts add up to {:.4} m, total_length is {:.4} m",
                len, self.total_length
            )));
        }
        let mut m = Model::default();
        m.materials.push(("AL6061".into(), self.material.clone()));
        if let Some(mesh) = mesh {
            m.nodes = mesh.nodes.clone();
            m.groups = mesh.groups.clone();
            for (kind, nodes, _) in &mesh.solids {
                m.elements.push(Element::Solid {
                    kind: *kind,
                    nodes: nodes.clone(),
                    material: 0,
                });
            }
            m.element_origin = mesh
                .solid_origin
                .iter()
                .map(|(tag, line)| format!("Gmsh element {tag} (line {line})"))
                .collect();
        }
        let mut link_index = 0;
        let mut x = 0.0;
        // Node at the end of the previous part (beam node) or the previous housing's tip face group.
        enum Prev {
            None,
            Face(Vec<usize>),
            Node(usize),
        }
        let mut prev = Prev::None;
        let mut first = true;
        for p in &self.parts {
            match p {
                Part::Housing {
                    name,
                    length,
                    width,
                    height,
                    divisions,
                } => {
                    if mesh.is_none() {
                        let g = Generate {
                            shape: Shape::Bar {
                                length: *length,
                                width: *width,
                                height: *height,
                                x0: x,
                            },
                            element: GenElement::Hex20,
                            divisions: *divisions,
                        };
                        add_solid(&mut m, &g, 0, &format!("{name}_"));
                    }
                    let root = m.group(&format!("{name}_root"))?.to_vec();
                    let tip = m.group(&format!("{name}_tip"))?.to_vec();
                    for (face, nodes, at) in [("root", &root, x), ("tip", &tip, x + length)] {
                        if let Some(n) = nodes.iter().find(|&&n| (m.nodes[n].x - at).abs() > 1e-6) {
                            return Err(FeaError::Invalid(format!(
                                "housing `{name}`: node {n} of face {name}_{face} is at x = {:.6} m, the geometry puts that face at x = {at:.6} m",
                                m.nodes[*n].x
                            )));
                        }
                    }
                    match prev {
                        Prev::Node(n) => m.couplings.push(RigidCoupling {
                            master: n,
                            slaves: root,
                        }),
                        Prev::None if first => m.supports.push(Support {
                            nodes: root,
                            dofs: [true; 6],
                        }),
                        _ => {
                            return Err(FeaError::Invalid(format!(
                                "housing `{name}` follows another housing; put a link between"
                            )))
                        }
                    }
                    prev = Prev::Face(tip);
                    x += length;
                }
                Part::Link {
                    name,
                    length,
                    segments,
                    section,
                    calibrated,
                } => {
                    let sec = match (section, calibrated) {
                        (Section::RectTube { b, h, .. }, true) => Section::RectTube {
                            b: *b,
                            h: *h,
                            t: self.link_wall,
                        },
                        (Section::RoundTube { d, .. }, true) => Section::RoundTube {
                            d: *d,
                            t: self.link_wall,
                        },
                        (_, true) => {
                            return Err(FeaError::Invalid(format!(
                                "link `{name}`: only tube sections can be calibrated"
                            )))
                        }
                        (s, false) => s.clone(),
                    };
                    m.sections.push((name.clone(), sec));
                    let si = m.sections.len() - 1;
                    let start = match prev {
                        // Link after link: continue from the shared node.
                        Prev::Node(n) => n,
                        Prev::Face(f) => {
                            m.nodes.push(Vector3::new(x, 0.0, 0.0));
                            let n = m.nodes.len() - 1;
                            m.couplings.push(RigidCoupling {
                                master: n,
                                slaves: f,
                            });
                            n
                        }
                        Prev::None => {
                            m.nodes.push(Vector3::new(x, 0.0, 0.0));
                            let n = m.nodes.len() - 1;
                            m.supports.push(Support {
                                nodes: vec![n],
                                dofs: [true; 6],
                            });
                            n
                        }
                    };
                    let segments = link_segments.as_ref().map_or(*segments, |s| s[link_index]);
                    link_index += 1;
                    let mut a = start;
                    for s in 1..=segments {
                        m.nodes.push(Vector3::new(
                            x + length * s as f64 / segments as f64,
                            0.0,
                            0.0,
                        ));
                        let b = m.nodes.len() - 1;
                        m.elements.push(Element::Beam {
                            nodes: [a, b],
                            material: 0,
                            section: si,
                            up: None,
                        });
                        a = b;
                    }
                    m.groups.insert(format!("{name}_end"), vec![a]);
                    prev = Prev::Node(a);
                    x += length;
                }
            }
            first = false;
        }
        let gripper = match prev {
            Prev::Node(n) => n,
            _ => {
                return Err(FeaError::Invalid(
                    "the arm must end with a link whose end is the gripper centre".into(),
                ))
            }
        };
        m.groups.insert("gripper_centre".into(), vec![gripper]);
        Ok(StructureModel { model: m, gripper })
    }
}

/// One load set per DOF of `node`: a unit force (N) or moment (N·m) there, nothing elsewhere.
pub fn unit_loads(m: &Model, node: usize) -> Vec<Vec<[f64; 6]>> {
    (0..6)
        .map(|d| {
            let mut l = vec![[0.0; 6]; m.nodes.len()];
            l[node][d] = 1.0;
            l
        })
        .collect()
}

/// Compliance of the arm at the gripper centre, 6×6, global frame, rows/columns [ux uy uz rx ry rz] per
/// [Fx Fy Fz Mx My Mz]: units m/N, m/(N·m), rad/N, rad/(N·m). Symmetric positive definite.
pub fn gripper_compliance(geo: &Geometry) -> Result<Matrix6<f64>> {
    let arm = geo.build()?;
    let sols = solve_cases(
        &arm.model,
        &Options::default(),
        Some(unit_loads(&arm.model, arm.gripper)),
    )?;
    let mut c = Matrix6::zeros();
    for (j, s) in sols.iter().enumerate() {
        for i in 0..6 {
            c[(i, j)] = s.u[arm.gripper][i];
        }
    }
    Ok(c)
}

/// Downward gripper deflection per kg of payload, mm/kg.
pub fn slope_mm_per_kg(geo: &Geometry) -> Result<f64> {
    let arm = geo.build()?;
    let mut l = vec![[0.0; 6]; arm.model.nodes.len()];
    l[arm.gripper][2] = -geo.g;
    let s = solve_cases(&arm.model, &Options::default(), Some(vec![l]))?;
    Ok(-s[0].u[arm.gripper][2] * 1e3)
}
