//! The TOML model format (documented in `docs/formats.md`, section "fea model", with the example `data/examples/fea_model.toml`).
use crate::analysis::Options;
use crate::beam::Section;
use crate::error::{FeaError, Result};
use crate::generate::{add_solid, Generate};
use crate::material::Material;
use crate::model::{Element, Model, RigidCoupling, Support, DOF_NAMES};
use crate::solver::SolverKind;
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MeshSpec {
    file: Option<PathBuf>,
    generate: Option<GenerateSpec>,
    material: String,
}

/// Flat form of [`Generate`] for TOML (`shape = "bar" | "tube"`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GenerateSpec {
    shape: String,
    element: crate::generate::GenElement,
    divisions: [usize; 3],
    length: f64,
    width: Option<f64>,
    height: Option<f64>,
    d: Option<f64>,
    t: Option<f64>,
}

impl GenerateSpec {
    fn to_generate(&self) -> Result<Generate> {
        let need = |v: Option<f64>, n: &str| -> Result<f64> {
            match v {
                Some(x) if x.is_finite() && x > 0.0 => Ok(x),
                Some(x) => Err(FeaError::Invalid(format!(
                    "generate.{n} = {x} must be positive"
                ))),
                None => Err(FeaError::Invalid(format!(
                    "generate shape `{}` needs `{n}`",
                    self.shape
                ))),
            }
        };
        if !(self.length.is_finite() && self.length > 0.0) {
            return Err(FeaError::Invalid(format!(
                "generate.length = {} must be positive",
                self.length
            )));
        }
        let shape = match self.shape.as_str() {
            "bar" => crate::generate::Shape::Bar {
                length: self.length,
                width: need(self.width, "width")?,
                height: need(self.height, "height")?,
                x0: 0.0,
            },
            "tube" => {
                let (d, t) = (need(self.d, "d")?, need(self.t, "t")?);
                if 2.0 * t >= d {
                    return Err(FeaError::Invalid(format!(
                        "tube wall t = {t} m must be below the radius {} m",
                        d / 2.0
                    )));
                }
                if self.divisions[1] < 3 {
                    return Err(FeaError::Invalid(format!(
                        "a tube needs at least 3 circumferential divisions, got {}",
                        self.divisions[1]
                    )));
                }
                crate::generate::Shape::Tube {
                    length: self.length,
                    d,
                    t,
                }
            }
            s => {
                return Err(FeaError::UnknownName {
                    what: "generator shape",
                    name: s.to_string(),
                    known: "bar, tube".into(),
                })
            }
        };
        Ok(Generate {
            shape,
            element: self.element,
            divisions: self.divisions,
        })
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SolidSpec {
    group: String,
    material: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BeamSpec {
    from: String,
    to: String,
    #[serde(default = "one")]
    segments: usize,
    section: String,
    material: String,
    up: Option<[f64; 3]>,
}
fn one() -> usize {
    1
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CouplingSpec {
    master: String,
    slaves: String,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Dofs {
    All(String),
    List(Vec<String>),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SupportSpec {
    group: String,
    dofs: Dofs,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LoadSpec {
    group: String,
    #[serde(default)]
    force: [f64; 3],
    #[serde(default)]
    moment: [f64; 3],
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SolverSpec {
    #[serde(default)]
    kind: SolverKind,
    tol: Option<f64>,
    max_iter: Option<usize>,
    #[serde(default)]
    verbose: bool,
}

/// Output switches of a model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Also write `model.inp` for CalculiX (solid-only models).
    #[serde(default)]
    pub calculix: bool,
    /// Write `model.vtu` (default true).
    #[serde(default = "yes")]
    pub vtu: bool,
}
fn yes() -> bool {
    true
}
impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            calculix: false,
            vtu: true,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    mesh: Option<MeshSpec>,
    #[serde(default)]
    solids: Vec<SolidSpec>,
    #[serde(default)]
    materials: BTreeMap<String, Material>,
    #[serde(default)]
    sections: BTreeMap<String, Section>,
    #[serde(default)]
    points: BTreeMap<String, [f64; 3]>,
    #[serde(default)]
    beams: Vec<BeamSpec>,
    #[serde(default)]
    couplings: Vec<CouplingSpec>,
    #[serde(default)]
    supports: Vec<SupportSpec>,
    #[serde(default)]
    loads: Vec<LoadSpec>,
    gravity: Option<[f64; 3]>,
    #[serde(default)]
    solver: SolverSpec,
    #[serde(default)]
    output: OutputSpec,
}

/// A model read from TOML with its solver options and output switches.
pub struct ModelFile {
    pub model: Model,
    pub options: Options,
    pub output: OutputSpec,
}

fn unknown(what: &'static str, name: &str, known: impl Iterator<Item = String>) -> FeaError {
    FeaError::UnknownName {
        what,
        name: name.to_string(),
        known: known.collect::<Vec<_>>().join(", "),
    }
}

/// Reads and builds a model file; relative mesh paths are relative to the TOML file.
pub fn read(path: &Path) -> Result<ModelFile> {
    let text = std::fs::read_to_string(path).map_err(|e| FeaError::io(path, e))?;
    let f: File = toml::from_str(&text).map_err(|e| FeaError::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut m = Model::default();
    let mat_index: BTreeMap<String, usize> = f
        .materials
        .keys()
        .enumerate()
        .map(|(i, k)| (k.clone(), i))
        .collect();
    m.materials = f.materials.into_iter().collect();
    for (name, mat) in &m.materials {
        mat.validate(name)?;
    }
    let mat_of = |n: &str| {
        mat_index
            .get(n)
            .copied()
            .ok_or_else(|| unknown("material", n, mat_index.keys().cloned()))
    };
    let sec_index: BTreeMap<String, usize> = f
        .sections
        .keys()
        .enumerate()
        .map(|(i, k)| (k.clone(), i))
        .collect();
    m.sections = f.sections.into_iter().collect();
    if let Some(ms) = &f.mesh {
        let mat = mat_of(&ms.material)?;
        match (&ms.file, &ms.generate) {
            (Some(file), None) => {
                let p = if file.is_relative() {
                    path.parent().unwrap_or(Path::new(".")).join(file)
                } else {
                    file.clone()
                };
                let mesh = super::msh::read(&p)?;
                m.nodes = mesh.nodes;
                m.groups = mesh.groups;
                let mut overrides = Vec::new();
                for s in &f.solids {
                    overrides.push((s.group.clone(), mat_of(&s.material)?));
                }
                let vol_groups: std::collections::BTreeSet<&String> =
                    mesh.solids.iter().flat_map(|s| s.2.iter()).collect();
                for (g, _) in &overrides {
                    if !vol_groups.contains(g) {
                        return Err(unknown(
                            "volume group",
                            g,
                            vol_groups.iter().map(|s| s.to_string()),
                        ));
                    }
                }
                let fname = p.file_name().map(|f| f.to_string_lossy().into_owned());
                let fname = fname.unwrap_or_else(|| p.display().to_string());
                m.element_origin = mesh
                    .solid_origin
                    .iter()
                    .map(|(tag, line)| format!("Gmsh element {tag} ({fname} line {line})"))
                    .collect();
                for (kind, nodes, names) in mesh.solids {
                    let material = overrides
                        .iter()
                        .rev()
                        .find(|(g, _)| names.contains(g))
                        .map(|o| o.1)
                        .unwrap_or(mat);
                    m.elements.push(Element::Solid {
                        kind,
                        nodes,
                        material,
                    });
                }
                if m.elements.is_empty() {
                    return Err(FeaError::Invalid(format!(
                        "mesh {} has no tet10 or hex20 volume elements",
                        p.display()
                    )));
                }
            }
            (None, Some(g)) => {
                let g = &g.to_generate()?;
                if g.divisions.contains(&0) {
                    return Err(FeaError::Invalid(format!(
                        "generator divisions {:?} must be positive",
                        g.divisions
                    )));
                }
                add_solid(&mut m, g, mat, "");
                if !f.solids.is_empty() {
                    return Err(FeaError::Invalid(
                        "[[solids]] material groups need a Gmsh mesh".into(),
                    ));
                }
            }
            _ => {
                return Err(FeaError::Invalid(
                    "[mesh] needs exactly one of `file` or `generate`".into(),
                ))
            }
        }
    }
    // Points and beams.
    let mut point_node: BTreeMap<String, usize> = BTreeMap::new();
    for (name, p) in &f.points {
        if m.groups.contains_key(name) {
            return Err(FeaError::Invalid(format!(
                "point `{name}` clashes with a mesh group of the same name"
            )));
        }
        point_node.insert(name.clone(), m.nodes.len());
        m.groups.insert(name.clone(), vec![m.nodes.len()]);
        m.nodes.push(Vector3::from(*p));
    }
    for (bi, b) in f.beams.iter().enumerate() {
        let pn = |n: &str| {
            point_node
                .get(n)
                .copied()
                .ok_or_else(|| unknown("point", n, point_node.keys().cloned()))
        };
        let (a, z) = (pn(&b.from)?, pn(&b.to)?);
        let section = *sec_index
            .get(&b.section)
            .ok_or_else(|| unknown("section", &b.section, sec_index.keys().cloned()))?;
        let material = mat_of(&b.material)?;
        if b.segments == 0 {
            return Err(FeaError::Invalid(format!(
                "beam {bi}: segments must be >= 1"
            )));
        }
        let (xa, xz) = (m.nodes[a], m.nodes[z]);
        let mut prev = a;
        for s in 1..=b.segments {
            let next = if s == b.segments {
                z
            } else {
                m.nodes
                    .push(xa + (xz - xa) * (s as f64 / b.segments as f64));
                m.nodes.len() - 1
            };
            m.elements.push(Element::Beam {
                nodes: [prev, next],
                material,
                section,
                up: b.up.map(Vector3::from),
            });
            prev = next;
        }
    }
    for c in &f.couplings {
        let master = m.group(&c.master)?;
        if master.len() != 1 {
            return Err(FeaError::Invalid(format!(
                "coupling master `{}` must be one node, has {}",
                c.master,
                master.len()
            )));
        }
        let master = master[0];
        let slaves = m.group(&c.slaves)?.to_vec();
        m.couplings.push(RigidCoupling { master, slaves });
    }
    for s in &f.supports {
        let nodes = m.group(&s.group)?.to_vec();
        let mut dofs = [false; 6];
        match &s.dofs {
            Dofs::All(a) if a == "all" => dofs = [true; 6],
            Dofs::All(a) => {
                return Err(FeaError::Invalid(format!(
                    "support dofs must be \"all\" or a list of {DOF_NAMES:?}, got `{a}`"
                )))
            }
            Dofs::List(l) => {
                for d in l {
                    let k = DOF_NAMES.iter().position(|n| n == d).ok_or_else(|| {
                        unknown("dof", d, DOF_NAMES.iter().map(|s| s.to_string()))
                    })?;
                    dofs[k] = true;
                }
            }
        }
        m.supports.push(Support { nodes, dofs });
    }
    for l in &f.loads {
        let nodes = m.group(&l.group)?.to_vec();
        let mo = Vector3::from(l.moment);
        if mo.norm() > 0.0 && nodes.len() != 1 {
            return Err(FeaError::Invalid(format!(
                "load on `{}`: a moment needs a one-node group, it has {} nodes",
                l.group,
                nodes.len()
            )));
        }
        m.load_spread(&nodes, Vector3::from(l.force));
        if mo.norm() > 0.0 {
            m.loads.push(crate::model::PointLoad {
                node: nodes[0],
                force: Vector3::zeros(),
                moment: mo,
            });
        }
    }
    m.gravity = f.gravity.map(Vector3::from);
    let mut options = Options {
        solver: f.solver.kind,
        verbose: f.solver.verbose,
        ..Options::default()
    };
    if let Some(t) = f.solver.tol {
        options.cg_tol = t;
    }
    if let Some(t) = f.solver.max_iter {
        options.cg_max_iter = t;
    }
    Ok(ModelFile {
        model: m,
        options,
        output: f.output,
    })
}
