//! Built-in parametric meshes: structured bars and round tubes of hex20 or tet10 elements along global x,
//! with node groups `root` (x = 0 face) and `tip` (x = length face), and the clamped solid cantilever built
//! on them ([`cantilever`]).
use crate::material::Material;
use crate::model::{Element, Model, Support};
use crate::solid::SolidKind;
use nalgebra::Vector3;
use serde::Deserialize;
use std::collections::BTreeMap;

/// Shape of a generated mesh (all lengths in m).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// Box `length` (x) × `width` (y) × `height` (z), centred on the x axis, from x = `x0`.
    Bar {
        length: f64,
        width: f64,
        height: f64,
        #[serde(default)]
        x0: f64,
    },
    /// Round tube of outer diameter `d` and wall `t` along x; divisions = [axial, circumferential, wall].
    Tube { length: f64, d: f64, t: f64 },
}

/// Solid element type of a generated mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GenElement {
    Hex20,
    Tet10,
}

/// Generator parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Generate {
    pub shape: Shape,
    pub element: GenElement,
    /// Element divisions [x, y, z] (bar) or [axial, circumferential, wall] (tube).
    pub divisions: [usize; 3],
}

/// Adds a generated solid mesh to `m` with material index `material`; groups are prefixed with `prefix`
/// (`"{prefix}root"`, `"{prefix}tip"`). Returns the element index range.
pub fn add_solid(
    m: &mut Model,
    g: &Generate,
    material: usize,
    prefix: &str,
) -> std::ops::Range<usize> {
    let [nx, ny, nz] = g.divisions;
    assert!(
        nx > 0 && ny > 0 && nz > 0,
        "divisions must be positive, got {:?}",
        g.divisions
    );
    let periodic = matches!(g.shape, Shape::Tube { .. });
    assert!(
        !periodic || ny >= 3,
        "a tube needs at least 3 circumferential divisions, got {ny}"
    );
    let (hy, hz) = (if periodic { 2 * ny } else { 2 * ny + 1 }, 2 * nz + 1);
    let map = |i: usize, j: usize, k: usize| -> Vector3<f64> {
        let (u, v, w) = (
            i as f64 / (2 * nx) as f64,
            j as f64 / (2 * ny) as f64,
            k as f64 / (2 * nz) as f64,
        );
        match g.shape {
            Shape::Bar {
                length,
                width,
                height,
                x0,
            } => Vector3::new(x0 + u * length, (v - 0.5) * width, (w - 0.5) * height),
            Shape::Tube { length, d, t } => {
                let r = d / 2.0 - t + w * t;
                // Angle decreasing with v keeps the (axial, circumferential, radial) mapping right-handed.
                let th = -2.0 * std::f64::consts::PI * v;
                Vector3::new(u * length, r * th.cos(), r * th.sin())
            }
        }
    };
    let mut id: BTreeMap<(usize, usize, usize), usize> = BTreeMap::new();
    let mut node = |m: &mut Model, i: usize, j: usize, k: usize| -> usize {
        let j = j % hy;
        *id.entry((i, j, k)).or_insert_with(|| {
            m.nodes.push(map(i, j, k));
            m.nodes.len() - 1
        })
    };
    let e0 = m.elements.len();
    let _ = hz;
    for ex in 0..nx {
        for ey in 0..ny {
            for ez in 0..nz {
                let (i0, j0, k0) = (2 * ex, 2 * ey, 2 * ez);
                // Corner half-index offsets in VTK hex order.
                let c = [
                    [0, 0, 0],
                    [2, 0, 0],
                    [2, 2, 0],
                    [0, 2, 0],
                    [0, 0, 2],
                    [2, 0, 2],
                    [2, 2, 2],
                    [0, 2, 2],
                ];
                // Corner nodes (half-index offsets), then the midside node of every edge.
                let mut element_nodes =
                    |m: &mut Model, corners: &[[usize; 3]], edges: &[[usize; 2]]| -> Vec<usize> {
                        let mut nodes = Vec::with_capacity(corners.len() + edges.len());
                        for o in corners {
                            nodes.push(node(m, i0 + o[0], j0 + o[1], k0 + o[2]));
                        }
                        for &[a, b] in edges {
                            let (p, q) = (corners[a], corners[b]);
                            nodes.push(node(
                                m,
                                i0 + (p[0] + q[0]) / 2,
                                j0 + (p[1] + q[1]) / 2,
                                k0 + (p[2] + q[2]) / 2,
                            ));
                        }
                        nodes
                    };
                match g.element {
                    GenElement::Hex20 => {
                        let nodes = element_nodes(m, &c, &crate::solid::HEX20_EDGES);
                        m.elements.push(Element::Solid {
                            kind: SolidKind::Hex20,
                            nodes,
                            material,
                        });
                    }
                    GenElement::Tet10 => {
                        // Kuhn split of the cube into six tetrahedra along the 000–111 diagonal (conforming).
                        for perm in [
                            [0, 1, 2],
                            [0, 2, 1],
                            [1, 0, 2],
                            [1, 2, 0],
                            [2, 0, 1],
                            [2, 1, 0],
                        ] {
                            let mut v = [[0usize; 3]; 4];
                            for s in 0..3 {
                                v[s + 1] = v[s];
                                v[s + 1][perm[s]] += 2;
                            }
                            let mut corners = v;
                            let vol = {
                                let p: Vec<Vector3<f64>> = corners
                                    .iter()
                                    .map(|o| map(i0 + o[0], j0 + o[1], k0 + o[2]))
                                    .collect();
                                (p[1] - p[0]).cross(&(p[2] - p[0])).dot(&(p[3] - p[0]))
                            };
                            if vol < 0.0 {
                                corners.swap(1, 2);
                            }
                            let nodes = element_nodes(m, &corners, &crate::solid::TET10_EDGES);
                            m.elements.push(Element::Solid {
                                kind: SolidKind::Tet10,
                                nodes,
                                material,
                            });
                        }
                    }
                }
            }
        }
    }
    let mut root = Vec::new();
    let mut tip = Vec::new();
    for (&(i, _, _), &n) in &id {
        if i == 0 {
            root.push(n);
        }
        if i == 2 * nx {
            tip.push(n);
        }
    }
    root.sort_unstable();
    tip.sort_unstable();
    m.groups.insert(format!("{prefix}root"), root);
    m.groups.insert(format!("{prefix}tip"), tip);
    e0..m.elements.len()
}

impl Generate {
    /// A round tube of outer diameter `d` and wall `t`, `length` along x from x = 0, of `element`s with
    /// `divisions` [along, around, through the wall].
    pub fn tube(length: f64, d: f64, t: f64, element: GenElement, divisions: [usize; 3]) -> Self {
        Generate {
            shape: Shape::Tube { length, d, t },
            element,
            divisions,
        }
    }

    /// A bar `length` (x) × `width` (y) × `height` (z) from x = 0, of `element`s with `divisions` [x, y, z].
    pub fn bar(
        length: f64,
        width: f64,
        height: f64,
        element: GenElement,
        divisions: [usize; 3],
    ) -> Self {
        Generate {
            shape: Shape::Bar {
                length,
                width,
                height,
                x0: 0.0,
            },
            element,
            divisions,
        }
    }
}

/// A solid cantilever ready to solve: the mesh of `g` in the one material `material` (named `name`), every
/// DOF of the `root` group fixed and the total force `tip_force` (N) spread equally over the `tip` group.
pub fn cantilever(g: &Generate, name: &str, material: Material, tip_force: Vector3<f64>) -> Model {
    let mut m = Model::default();
    m.materials.push((name.into(), material));
    add_solid(&mut m, g, 0, "");
    let root = m.groups["root"].clone();
    let tip = m.groups["tip"].clone();
    m.supports.push(Support {
        nodes: root,
        dofs: [true; 6],
    });
    m.load_spread(&tip, tip_force);
    m
}
