//! The in-memory model: nodes, elements, materials, sections, named node groups, supports, loads, rigid
//! couplings and gravity. All SI; coordinates and vectors in the model's global frame.
use crate::beam::{Section, SectionProps};
use crate::error::{FeaError, Result};
use crate::material::Material;
use crate::solid::{self, SolidKind};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::collections::BTreeMap;

/// One element. Node indices are 0-based into [`Model::nodes`].
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// Timoshenko beam; `up` fixes the local y axis (see [`crate::beam`]).
    Beam {
        nodes: [usize; 2],
        material: usize,
        section: usize,
        up: Option<Vector3<f64>>,
    },
    /// Quadratic solid (tet10 or hex20), VTK node order.
    Solid {
        kind: SolidKind,
        nodes: Vec<usize>,
        material: usize,
    },
}

impl Element {
    /// Node indices.
    pub fn nodes(&self) -> &[usize] {
        match self {
            Element::Beam { nodes, .. } => nodes,
            Element::Solid { nodes, .. } => nodes,
        }
    }

    /// Material index into [`Model::materials`].
    pub fn material(&self) -> usize {
        match self {
            Element::Beam { material, .. } | Element::Solid { material, .. } => *material,
        }
    }

    /// DOFs per node: 6 (ux uy uz rx ry rz) for a beam, 3 (translations) for a solid.
    pub fn dofs_per_node(&self) -> usize {
        match self {
            Element::Beam { .. } => 6,
            Element::Solid { .. } => 3,
        }
    }
}

/// Degree-of-freedom names, in node order.
pub const DOF_NAMES: [&str; 6] = ["ux", "uy", "uz", "rx", "ry", "rz"];

/// Fixed support: the listed DOFs (0..6 = ux uy uz rx ry rz) of every node of a group are zero.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    pub nodes: Vec<usize>,
    pub dofs: [bool; 6],
}

/// Point load on one node: force (N) and moment (N·m), global frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PointLoad {
    pub node: usize,
    pub force: Vector3<f64>,
    pub moment: Vector3<f64>,
}

/// Rigid coupling: every slave node moves with the master node as a rigid body,
/// $u_s = u_m + \theta_m \times (x_s - x_m)$ (small rotations); the master carries rotations.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidCoupling {
    pub master: usize,
    pub slaves: Vec<usize>,
}

/// A linear-static model.
#[derive(Debug, Clone, Default)]
pub struct Model {
    /// Node coordinates, m.
    pub nodes: Vec<Vector3<f64>>,
    pub elements: Vec<Element>,
    /// Named materials (index = position).
    pub materials: Vec<(String, Material)>,
    /// Named beam sections.
    pub sections: Vec<(String, Section)>,
    /// Named node groups (Gmsh physical groups or generator groups).
    pub groups: BTreeMap<String, Vec<usize>>,
    pub supports: Vec<Support>,
    pub loads: Vec<PointLoad>,
    pub couplings: Vec<RigidCoupling>,
    /// Gravitational acceleration (m/s², global); applied to every element with its density.
    pub gravity: Option<Vector3<f64>>,
    /// Where each element came from, for error messages (e.g. "Gmsh element 812, arm.msh line 9410");
    /// empty, or one entry per element.
    pub element_origin: Vec<String>,
}

impl Model {
    /// Node group by name, or an error listing the known names.
    pub fn group(&self, name: &str) -> Result<&[usize]> {
        self.groups
            .get(name)
            .map(|v| v.as_slice())
            .ok_or_else(|| FeaError::UnknownName {
                what: "node group",
                name: name.to_string(),
                known: self.groups.keys().cloned().collect::<Vec<_>>().join(", "),
            })
    }

    /// Coordinates of the nodes `nodes`, in that order.
    pub fn coords(&self, nodes: &[usize]) -> Vec<Vector3<f64>> {
        nodes.iter().map(|&i| self.nodes[i]).collect()
    }

    /// Adds a point load spread equally over the nodes of a set (total force `total`, N).
    pub fn load_spread(&mut self, nodes: &[usize], total: Vector3<f64>) {
        let n = nodes.len() as f64;
        for &i in nodes {
            self.loads.push(PointLoad {
                node: i,
                force: total / n,
                moment: Vector3::zeros(),
            });
        }
    }

    /// Section properties of every section (validated), in section order.
    pub fn section_props(&self) -> Result<Vec<SectionProps>> {
        // Poisson's ratio of the first beam that uses each section enters Cowper's coefficient.
        let mut nu = vec![0.3; self.sections.len()];
        for e in &self.elements {
            if let Element::Beam {
                material, section, ..
            } = e
            {
                nu[*section] = self.materials[*material].1.nu;
            }
        }
        self.sections
            .iter()
            .zip(nu)
            .map(|((name, s), nu)| s.props(name, nu))
            .collect()
    }

    /// Checks indices, materials, sections and element geometry. Returns section properties.
    pub fn validate(&self) -> Result<Vec<SectionProps>> {
        let nn = self.nodes.len();
        if self.elements.is_empty() {
            return Err(FeaError::Invalid("model has no elements".into()));
        }
        for (name, m) in &self.materials {
            m.validate(name)?;
        }
        let props = self.section_props()?;
        let chk = |ctx: &dyn Fn() -> String, i: usize| -> Result<()> {
            if i >= nn {
                Err(FeaError::BadNode {
                    context: ctx(),
                    node: i,
                    n_nodes: nn,
                })
            } else {
                Ok(())
            }
        };
        // The geometry of the solids, checked in parallel: the first bad element (in element order) among
        // those with valid node indices and counts, reported when the sequential checks below reach it.
        let bad_geometry = self
            .elements
            .par_iter()
            .enumerate()
            .with_min_len(256)
            .find_map_first(|(ei, e)| match e {
                Element::Solid { kind, nodes, .. }
                    if nodes.len() == kind.n_nodes() && nodes.iter().all(|&n| n < nn) =>
                {
                    solid::check_geometry(*kind, &self.coords(nodes), ei)
                        .err()
                        .map(|err| (ei, err))
                }
                _ => None,
            });
        let mut bad_geometry = bad_geometry.map(|(ei, e)| (ei, Some(e)));
        for (ei, e) in self.elements.iter().enumerate() {
            for &n in e.nodes() {
                chk(&|| format!("element {ei}"), n)?;
            }
            match e {
                Element::Beam {
                    nodes: [a, b],
                    material,
                    section,
                    up,
                } => {
                    assert!(
                        *material < self.materials.len() && *section < self.sections.len(),
                        "beam {ei}: material/section index out of range"
                    );
                    let l = (self.nodes[*b] - self.nodes[*a]).norm();
                    if !(l > 1e-12) {
                        return Err(FeaError::ZeroLengthBeam {
                            element: ei,
                            length: l,
                        });
                    }
                    if let Some(u) = up {
                        let ax = (self.nodes[*b] - self.nodes[*a]) / l;
                        if u.cross(&ax).norm() < 1e-6 * u.norm().max(1e-300) {
                            return Err(FeaError::Invalid(format!(
                                "beam element {ei}: `up` vector is parallel to the beam axis"
                            )));
                        }
                    }
                }
                Element::Solid {
                    kind,
                    nodes,
                    material,
                } => {
                    assert!(
                        *material < self.materials.len(),
                        "solid {ei}: material index out of range"
                    );
                    if nodes.len() != kind.n_nodes() {
                        return Err(FeaError::Invalid(format!(
                            "element {ei}: {} needs {} nodes, got {}",
                            kind.name(),
                            kind.n_nodes(),
                            nodes.len()
                        )));
                    }
                    let geometry = match &mut bad_geometry {
                        Some((g, err)) if *g == ei => Err(err.take().expect("reported once")),
                        _ => Ok(()),
                    };
                    geometry.map_err(|e| match (e, self.element_origin.get(ei)) {
                        (
                            FeaError::BadElement {
                                element,
                                kind,
                                det_j,
                                where_,
                                ..
                            },
                            Some(o),
                        ) => FeaError::BadElement {
                            element,
                            kind,
                            det_j,
                            where_,
                            origin: Some(o.clone()),
                        },
                        (e, _) => e,
                    })?;
                }
            }
        }
        for s in &self.supports {
            for &n in &s.nodes {
                chk(&|| "support".to_string(), n)?;
            }
        }
        for l in &self.loads {
            chk(&|| "load".to_string(), l.node)?;
            if !(l.force.iter().chain(l.moment.iter()).all(|v| v.is_finite())) {
                return Err(FeaError::Invalid(format!(
                    "load on node {} is not finite",
                    l.node
                )));
            }
        }
        for (ci, c) in self.couplings.iter().enumerate() {
            chk(&|| format!("coupling {ci} master"), c.master)?;
            for &s in &c.slaves {
                chk(&|| format!("coupling {ci} slave"), s)?;
                if s == c.master {
                    return Err(FeaError::Invalid(format!(
                        "coupling {ci}: master node {s} is also a slave"
                    )));
                }
            }
        }
        Ok(props)
    }
}
