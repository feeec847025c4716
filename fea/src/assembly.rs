//! Degree-of-freedom numbering (supports and rigid couplings eliminated), the sparsity pattern (built once),
//! and the parallel refill of the stiffness values and the load vector.
//!
//! Rigid couplings are imposed exactly by master–slave elimination: a slave translation is the linear
//! combination $u_s = u_m + \theta_m \times (x_s - x_m)$ of master equations, so an element that touches a
//! slave contributes $T^T K_e T$.
use crate::beam::{self, SectionProps};
use crate::error::{FeaError, Result};
use crate::model::{Element, Model, DOF_NAMES};
use crate::solid;
use nalgebra::DMatrix;
use rayon::prelude::*;
use sprs::CsMatI;

/// How one node DOF maps onto the equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DofRef {
    /// Not used by any element.
    Off,
    /// Supported (zero).
    Fixed,
    /// Free, equation number.
    Eq(usize),
    /// Dependent (rigid-coupling slave): sum of `coef × u[eq]` over the first `n` terms.
    Dep { n: u8, terms: [(usize, f64); 3] },
}

impl DofRef {
    /// Iterates the (equation, coefficient) terms.
    pub fn terms(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (s, n): (&[(usize, f64)], usize) = match self {
            DofRef::Eq(_) => (&[], 0),
            DofRef::Dep { n, terms } => (terms, *n as usize),
            _ => (&[], 0),
        };
        let single = if let DofRef::Eq(e) = self {
            Some((*e, 1.0))
        } else {
            None
        };
        single.into_iter().chain(s[..n].iter().copied())
    }
}

/// DOF map of a model.
#[derive(Debug, Clone)]
pub struct DofMap {
    /// Per node: the six DOFs ux uy uz rx ry rz.
    pub node: Vec<[DofRef; 6]>,
    /// Per equation: (node, dof index).
    pub eq_owner: Vec<(usize, usize)>,
    /// Number of active DOFs per node (0, 3 or 6).
    pub active: Vec<u8>,
}

impl DofMap {
    /// Number of equations.
    pub fn n_eq(&self) -> usize {
        self.eq_owner.len()
    }

    /// Builds the map: activity from the elements, supports, couplings.
    pub fn new(m: &Model) -> Result<Self> {
        let nn = m.nodes.len();
        let mut active = vec![0u8; nn];
        for e in &m.elements {
            let a = e.dofs_per_node() as u8;
            for &n in e.nodes() {
                active[n] = active[n].max(a);
            }
        }
        let mut slave_of = vec![usize::MAX; nn];
        for (ci, c) in m.couplings.iter().enumerate() {
            active[c.master] = 6;
            for &s in &c.slaves {
                active[s] = active[s].max(3);
                if slave_of[s] != usize::MAX {
                    return Err(FeaError::Invalid(format!(
                        "node {s} is a slave of couplings {} and {ci}",
                        slave_of[s]
                    )));
                }
                slave_of[s] = ci;
            }
        }
        for (ci, c) in m.couplings.iter().enumerate() {
            if slave_of[c.master] != usize::MAX {
                return Err(FeaError::Invalid(format!(
                    "coupling {ci}: master node {} is a slave of coupling {} (chained couplings are not supported)",
                    c.master, slave_of[c.master]
                )));
            }
        }
        let mut node = vec![[DofRef::Off; 6]; nn];
        for s in &m.supports {
            for &n in &s.nodes {
                if slave_of[n] != usize::MAX {
                    return Err(FeaError::Invalid(format!(
                        "node {n} is both supported and a rigid-coupling slave (coupling {})",
                        slave_of[n]
                    )));
                }
                for d in 0..active[n] as usize {
                    if s.dofs[d] {
                        node[n][d] = DofRef::Fixed;
                    }
                }
            }
        }
        let mut eq_owner = Vec::new();
        for n in 0..nn {
            if slave_of[n] != usize::MAX {
                continue;
            }
            for d in 0..active[n] as usize {
                if node[n][d] == DofRef::Off {
                    node[n][d] = DofRef::Eq(eq_owner.len());
                    eq_owner.push((n, d));
                }
            }
        }
        for c in &m.couplings {
            let xm = m.nodes[c.master];
            let mref = node[c.master];
            let eqof = |d: usize| {
                if let DofRef::Eq(e) = mref[d] {
                    Some(e)
                } else {
                    None
                }
            };
            for &s in &c.slaves {
                let r = m.nodes[s] - xm;
                // (θ × r)_k coefficients on θx, θy, θz.
                let rot = [[0.0, r.z, -r.y], [-r.z, 0.0, r.x], [r.y, -r.x, 0.0]];
                for k in 0..3 {
                    let mut terms = [(0usize, 0.0f64); 3];
                    let mut cnt = 0u8;
                    let mut push = |e: Option<usize>, c: f64| {
                        if let Some(e) = e {
                            if c != 0.0 {
                                terms[cnt as usize] = (e, c);
                                cnt += 1;
                            }
                        }
                    };
                    push(eqof(k), 1.0);
                    for j in 0..3 {
                        if j != k {
                            push(eqof(3 + j), rot[k][j]);
                        }
                    }
                    // At most three non-zero terms: the translation and two rotations.
                    node[s][k] = DofRef::Dep { n: cnt, terms };
                }
                if active[s] == 6 {
                    for k in 3..6 {
                        let mut terms = [(0usize, 0.0f64); 3];
                        let n = if let Some(e) = eqof(k) {
                            terms[0] = (e, 1.0);
                            1
                        } else {
                            0
                        };
                        node[s][k] = DofRef::Dep { n, terms };
                    }
                }
            }
        }
        Ok(DofMap {
            node,
            eq_owner,
            active,
        })
    }

    /// Equation terms of every local DOF of an element (beam: 6 per node; solid: 3 per node).
    fn element_terms(&self, e: &Element) -> Vec<Vec<(usize, f64)>> {
        let per = e.dofs_per_node();
        let mut out = Vec::with_capacity(per * e.nodes().len());
        for &n in e.nodes() {
            for d in 0..per {
                out.push(self.node[n][d].terms().collect());
            }
        }
        out
    }

    /// Expands an equation vector to node displacements [ux uy uz rx ry rz] (m, rad).
    pub fn expand(&self, x: &[f64]) -> Vec<[f64; 6]> {
        self.node
            .iter()
            .map(|d| {
                let mut u = [0.0; 6];
                for k in 0..6 {
                    u[k] = d[k].terms().map(|(e, c)| c * x[e]).sum();
                }
                u
            })
            .collect()
    }

    /// Names an equation ("node 12 uy").
    pub fn describe(&self, eq: usize) -> (usize, &'static str) {
        let (n, d) = self.eq_owner[eq];
        (n, DOF_NAMES[d])
    }
}

/// Element matrix of element `i` (global frame), local DOF order as in [`DofMap`].
pub fn element_matrix(m: &Model, props: &[SectionProps], e: &Element) -> DMatrix<f64> {
    let material = &m.materials[e.material()].1;
    match e {
        Element::Beam {
            nodes: [a, b],
            section,
            up,
            ..
        } => {
            let k = beam::stiffness(material, &props[*section], &m.nodes[*a], &m.nodes[*b], *up);
            DMatrix::from_column_slice(12, 12, k.as_slice())
        }
        Element::Solid { kind, nodes, .. } => solid::stiffness(*kind, material, &m.coords(nodes)),
    }
}

/// Adds the element vector `fe` (`per` entries a node, in element node order) to the per-node rows of `out`.
fn scatter(out: &mut [[f64; 6]], e: &Element, per: usize, fe: &[f64]) {
    for (i, &n) in e.nodes().iter().enumerate() {
        for d in 0..per {
            out[n][d] += fe[per * i + d];
        }
    }
}

/// Global stiffness with a pattern built once and values refilled in parallel.
pub struct Assembly {
    pub dofs: DofMap,
    /// Symmetric stiffness, full pattern, CSR (equal to CSC by symmetry).
    pub k: CsMatI<f64, u32>,
    props: Vec<SectionProps>,
}

const CHUNK: usize = 2048;

/// Equation terms of each local DOF and the element matrix.
type Contribution = (Vec<Vec<(usize, f64)>>, DMatrix<f64>);

impl Assembly {
    /// Validates the model, numbers DOFs and builds the sparsity pattern (values zero).
    pub fn new(m: &Model) -> Result<Self> {
        let props = m.validate()?;
        let dofs = DofMap::new(m)?;
        let n = dofs.n_eq();
        if n == 0 {
            return Err(FeaError::Invalid(
                "model has no free degrees of freedom".into(),
            ));
        }
        // The pattern on the graph of nodal blocks (the equations of a node are consecutive): an element
        // couples every equation of the blocks it touches, a ninth (solids) of the scalar work.
        let mut blk = vec![0u32; n];
        let mut start = vec![0usize];
        for e in 1..n {
            if dofs.eq_owner[e].0 != dofs.eq_owner[e - 1].0 {
                start.push(e);
            }
            blk[e] = (start.len() - 1) as u32;
        }
        let nb = start.len();
        start.push(n);
        let mut rows: Vec<Vec<u32>> = vec![Vec::new(); nb];
        let mut last_dedup: Vec<usize> = vec![0; nb];
        for e in &m.elements {
            let mut bl: Vec<u32> = dofs
                .element_terms(e)
                .into_iter()
                .flatten()
                .map(|(q, _)| blk[q])
                .collect();
            bl.sort_unstable();
            bl.dedup();
            for &a in &bl {
                let r = &mut rows[a as usize];
                r.extend_from_slice(&bl);
                if r.len() > 2 * last_dedup[a as usize] + 256 {
                    r.sort_unstable();
                    r.dedup();
                    last_dedup[a as usize] = r.len();
                }
            }
        }
        let mut indptr = Vec::with_capacity(n + 1);
        indptr.push(0u32);
        let mut indices: Vec<u32> = Vec::new();
        for (b, r) in rows.iter_mut().enumerate() {
            r.sort_unstable();
            r.dedup();
            if r.binary_search(&(b as u32)).is_err() {
                // A block with no stiffness at all (e.g. a coupling master with nothing attached).
                r.push(b as u32);
                r.sort_unstable();
            }
            for _ in start[b]..start[b + 1] {
                for &c in r.iter() {
                    indices.extend((start[c as usize]..start[c as usize + 1]).map(|q| q as u32));
                }
                let len = u32::try_from(indices.len()).map_err(|_| {
                    FeaError::Invalid(format!("more than {} matrix entries", u32::MAX))
                })?;
                indptr.push(len);
            }
            *r = Vec::new();
        }
        let data = vec![0.0; indices.len()];
        let k = CsMatI::new((n, n), indptr, indices, data);
        let mut a = Assembly { dofs, k, props };
        a.refill(m);
        Ok(a)
    }

    /// Section properties used.
    pub fn section_props(&self) -> &[SectionProps] {
        &self.props
    }

    /// Recomputes all stiffness values (same model topology), in parallel over elements.
    pub fn refill(&mut self, m: &Model) {
        let (indptr, indices, data) = {
            let (p, i, d) = (
                self.k.indptr().raw_storage().to_vec(),
                self.k.indices().to_vec(),
                self.k.data().len(),
            );
            (p, i, d)
        };
        let mut values = vec![0.0f64; data];
        let nthreads = rayon::current_num_threads().max(1);
        let n = self.dofs.n_eq();
        // Row ranges of equal nnz for the parallel scatter.
        let total = indptr[n] as usize;
        let mut bounds = vec![0usize];
        for t in 1..nthreads {
            let target = (total * t / nthreads) as u32;
            let r = indptr.partition_point(|&p| p < target).min(n);
            bounds.push(r.max(*bounds.last().unwrap()));
        }
        bounds.push(n);
        let dofs = &self.dofs;
        let props = &self.props;
        for chunk in m.elements.chunks(CHUNK) {
            let contrib: Vec<Contribution> = chunk
                .par_iter()
                .map(|e| (dofs.element_terms(e), element_matrix(m, props, e)))
                .collect();
            // Split the value array into the row ranges and scatter in parallel.
            let mut slices: Vec<(usize, usize, &mut [f64])> = Vec::new();
            let mut rest: &mut [f64] = &mut values;
            let mut offset = 0usize;
            for w in bounds.windows(2) {
                let (r0, r1) = (w[0], w[1]);
                let end = indptr[r1] as usize;
                let (head, tail) = rest.split_at_mut(end - offset);
                slices.push((r0, r1, head));
                rest = tail;
                offset = end;
            }
            slices.par_iter_mut().for_each(|(r0, r1, vals)| {
                let base = indptr[*r0] as usize;
                for (terms, ke) in &contrib {
                    for (a, ta) in terms.iter().enumerate() {
                        for &(ra, ca) in ta {
                            if ra < *r0 || ra >= *r1 {
                                continue;
                            }
                            let (s, e) = (indptr[ra] as usize, indptr[ra + 1] as usize);
                            let cols = &indices[s..e];
                            for (b, tb) in terms.iter().enumerate() {
                                let kab = ke[(a, b)];
                                if kab == 0.0 {
                                    continue;
                                }
                                for &(rb, cb) in tb {
                                    let p =
                                        cols.binary_search(&(rb as u32)).expect("pattern entry");
                                    vals[s + p - base] += ca * cb * kab;
                                }
                            }
                        }
                    }
                }
            });
        }
        self.k = CsMatI::new((n, n), indptr, indices, values);
    }

    /// External nodal loads per node [Fx Fy Fz Mx My Mz] (N, N·m): point loads plus consistent gravity loads.
    pub fn nodal_loads(&self, m: &Model) -> Result<Vec<[f64; 6]>> {
        let mut out = vec![[0.0; 6]; m.nodes.len()];
        for l in &m.loads {
            let act = self.dofs.active[l.node];
            if act == 0 {
                return Err(FeaError::Invalid(format!(
                    "load on node {}, which no element uses",
                    l.node
                )));
            }
            if act < 6 && l.moment.norm() > 0.0 {
                return Err(FeaError::Invalid(format!(
                    "moment load on node {}, which has no rotational DOFs (solid node); couple it to a beam node",
                    l.node
                )));
            }
            let v = [
                l.force.x, l.force.y, l.force.z, l.moment.x, l.moment.y, l.moment.z,
            ];
            for d in 0..6 {
                out[l.node][d] += v[d];
            }
        }
        if let Some(g) = m.gravity {
            for e in &m.elements {
                // Weight per volume, N/m³.
                let w = g * m.materials[e.material()].1.density;
                let fe: Vec<f64> = match e {
                    Element::Beam {
                        nodes: [a, b],
                        section,
                        up,
                        ..
                    } => {
                        let q = w * self.props[*section].a;
                        beam::uniform_load(&q, &m.nodes[*a], &m.nodes[*b], *up).to_vec()
                    }
                    Element::Solid { kind, nodes, .. } => {
                        solid::body_load(*kind, &m.coords(nodes), &w)
                    }
                };
                scatter(&mut out, e, e.dofs_per_node(), &fe);
            }
        }
        Ok(out)
    }

    /// Load vector (equations) from nodal loads.
    pub fn load_vector(&self, nodal: &[[f64; 6]]) -> Vec<f64> {
        let mut f = vec![0.0; self.dofs.n_eq()];
        for (n, v) in nodal.iter().enumerate() {
            for d in 0..self.dofs.active[n] as usize {
                for (e, c) in self.dofs.node[n][d].terms() {
                    f[e] += c * v[d];
                }
            }
        }
        f
    }

    /// Nodal internal forces Σ K_e u_e per node and DOF (N, N·m), for reactions.
    pub fn internal_forces(&self, m: &Model, u: &[[f64; 6]]) -> Vec<[f64; 6]> {
        self.internal_forces_of(m, u, |_| true)
    }

    /// Internal forces at the supported DOFs, the only ones a reaction needs: the sum over the elements
    /// that touch a supported node (the others contribute nothing there). Equal to [`Assembly::internal_forces`]
    /// at those DOFs.
    pub fn support_forces(&self, m: &Model, u: &[[f64; 6]]) -> Vec<[f64; 6]> {
        let fixed: Vec<bool> = self
            .dofs
            .node
            .iter()
            .map(|d| d.contains(&DofRef::Fixed))
            .collect();
        self.internal_forces_of(m, u, |e| e.nodes().iter().any(|&n| fixed[n]))
    }

    /// Σ K_e u_e over the elements `take` accepts (element vectors in parallel, summed in element order).
    fn internal_forces_of(
        &self,
        m: &Model,
        u: &[[f64; 6]],
        take: impl Fn(&Element) -> bool + Sync,
    ) -> Vec<[f64; 6]> {
        let mut out = vec![[0.0; 6]; m.nodes.len()];
        let fes: Vec<Option<Vec<f64>>> = m
            .elements
            .par_iter()
            .with_min_len(256)
            .map(|e| {
                if !take(e) {
                    return None;
                }
                let ke = element_matrix(m, &self.props, e);
                let per = e.dofs_per_node();
                let ue: Vec<f64> = e
                    .nodes()
                    .iter()
                    .flat_map(|&n| u[n][..per].to_vec())
                    .collect();
                Some((&ke * nalgebra::DVector::from_vec(ue)).as_slice().to_vec())
            })
            .collect();
        for (e, fe) in m.elements.iter().zip(&fes) {
            if let Some(fe) = fe {
                scatter(&mut out, e, e.dofs_per_node(), fe);
            }
        }
        out
    }
}
