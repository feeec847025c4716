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

/// Adds $T^T K_e T$ of an element (equation terms of its local DOFs as in [`DofMap`]) to the rows
/// `r0..r1` of a CSR value slice that starts at entry `base`, term by term in local DOF order.
#[allow(clippy::too_many_arguments)]
fn scatter_terms(
    dofs: &DofMap,
    e: &Element,
    ke: &DMatrix<f64>,
    indptr: &[u32],
    indices: &[u32],
    r0: usize,
    r1: usize,
    base: usize,
    vals: &mut [f64],
) {
    let terms = dofs.element_terms(e);
    for (a, ta) in terms.iter().enumerate() {
        for &(ra, ca) in ta {
            if ra < r0 || ra >= r1 {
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
                    let p = cols.binary_search(&(rb as u32)).expect("pattern entry");
                    vals[s + p - base] += ca * cb * kab;
                }
            }
        }
    }
}

/// Global stiffness with a pattern built once and values refilled in parallel.
pub struct Assembly {
    pub dofs: DofMap,
    /// Symmetric stiffness, full pattern, CSR (equal to CSC by symmetry).
    pub k: CsMatI<f64, u32>,
    props: Vec<SectionProps>,
    /// Nodal blocks (the equations of a node are consecutive): block `b` holds equations
    /// `block_start[b]..block_start[b + 1]`.
    block_start: Vec<usize>,
    /// Block of each node's own equations (`u32::MAX`: none, e.g. fully supported or a coupling slave).
    node_block: Vec<u32>,
    /// Whether a node's DOFs are dependent (rigid-coupling slave).
    node_dep: Vec<bool>,
    /// Seconds of the pattern and of the values in the last [`Assembly::new`].
    times: (f64, f64),
}

const CHUNK: usize = 2048;

/// The nodal blocks an element couples: its nodes' own blocks, or for a coupling slave the blocks of the
/// master equations it depends on; sorted, without repeats.
fn element_blocks(
    dofs: &DofMap,
    blk: &[u32],
    node_block: &[u32],
    node_dep: &[bool],
    e: &Element,
) -> Vec<u32> {
    let per = e.dofs_per_node();
    let mut bl: Vec<u32> = Vec::with_capacity(e.nodes().len());
    for &n in e.nodes() {
        if node_dep[n] {
            for d in 0..per {
                bl.extend(dofs.node[n][d].terms().map(|(q, _)| blk[q]));
            }
        } else if node_block[n] != u32::MAX {
            bl.push(node_block[n]);
        }
    }
    bl.sort_unstable();
    bl.dedup();
    bl
}

impl Assembly {
    /// Validates the model, numbers DOFs and builds the sparsity pattern, then fills the values.
    ///
    /// The pattern is built on the graph of nodal blocks (an element couples every equation of the blocks it
    /// touches, a ninth of the scalar work for solids), in parallel over block rows from the list of the
    /// elements at each block; every equation of a block has the same columns.
    pub fn new(m: &Model) -> Result<Self> {
        let t0 = std::time::Instant::now();
        let props = m.validate()?;
        let dofs = DofMap::new(m)?;
        let n = dofs.n_eq();
        if n == 0 {
            return Err(FeaError::Invalid(
                "model has no free degrees of freedom".into(),
            ));
        }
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
        let mut node_block = vec![u32::MAX; m.nodes.len()];
        for (b, &s) in start[..nb].iter().enumerate() {
            node_block[dofs.eq_owner[s].0] = b as u32;
        }
        let node_dep: Vec<bool> = dofs
            .node
            .iter()
            .map(|d| d.iter().any(|r| matches!(r, DofRef::Dep { .. })))
            .collect();
        // Blocks of each element (flattened), then the elements of each block.
        let per_elem: Vec<Vec<u32>> = m
            .elements
            .par_iter()
            .with_min_len(1024)
            .map(|e| element_blocks(&dofs, &blk, &node_block, &node_dep, e))
            .collect();
        let mut count = vec![0u32; nb + 1];
        for bl in &per_elem {
            for &b in bl {
                count[b as usize + 1] += 1;
            }
        }
        for b in 0..nb {
            count[b + 1] += count[b];
        }
        let mut fill = count.clone();
        let mut elems_of = vec![0u32; count[nb] as usize];
        for (ei, bl) in per_elem.iter().enumerate() {
            for &b in bl {
                elems_of[fill[b as usize] as usize] = ei as u32;
                fill[b as usize] += 1;
            }
        }
        drop(fill);
        // Block columns of each block row.
        let rows: Vec<Vec<u32>> = (0..nb)
            .into_par_iter()
            .with_min_len(256)
            .map(|b| {
                let mut r: Vec<u32> = vec![b as u32];
                for &ei in &elems_of[count[b] as usize..count[b + 1] as usize] {
                    r.extend_from_slice(&per_elem[ei as usize]);
                }
                r.sort_unstable();
                r.dedup();
                r
            })
            .collect();
        drop(per_elem);
        drop(elems_of);
        // Row pointers: every equation of block b has the equations of its block columns.
        let mut indptr = Vec::with_capacity(n + 1);
        indptr.push(0u32);
        let mut total = 0usize;
        for (b, r) in rows.iter().enumerate() {
            let len: usize = r
                .iter()
                .map(|&c| start[c as usize + 1] - start[c as usize])
                .sum();
            for _ in start[b]..start[b + 1] {
                total += len;
                let p = u32::try_from(total).map_err(|_| {
                    FeaError::Invalid(format!("more than {} matrix entries", u32::MAX))
                })?;
                indptr.push(p);
            }
        }
        let mut indices = vec![0u32; total];
        {
            let mut dst: Vec<&mut [u32]> = Vec::with_capacity(nb);
            let mut rest = indices.as_mut_slice();
            for b in 0..nb {
                let len = (indptr[start[b + 1]] - indptr[start[b]]) as usize;
                let (head, tail) = std::mem::take(&mut rest).split_at_mut(len);
                dst.push(head);
                rest = tail;
            }
            dst.par_iter_mut()
                .zip(&rows)
                .enumerate()
                .with_min_len(256)
                .for_each(|(b, (out, r))| {
                    let mut k = 0;
                    for _ in start[b]..start[b + 1] {
                        for &c in r.iter() {
                            for q in start[c as usize]..start[c as usize + 1] {
                                out[k] = q as u32;
                                k += 1;
                            }
                        }
                    }
                });
        }
        drop(rows);
        let data = vec![0.0; indices.len()];
        let k = CsMatI::new((n, n), indptr, indices, data);
        let t_pattern = t0.elapsed().as_secs_f64();
        let mut a = Assembly {
            dofs,
            k,
            props,
            block_start: start,
            node_block,
            node_dep,
            times: (t_pattern, 0.0),
        };
        let t1 = std::time::Instant::now();
        a.refill(m);
        a.times.1 = t1.elapsed().as_secs_f64();
        Ok(a)
    }

    /// Section properties used.
    pub fn section_props(&self) -> &[SectionProps] {
        &self.props
    }

    /// Seconds of the sparsity pattern (validation and DOF numbering included) and of the values in
    /// [`Assembly::new`].
    pub fn times(&self) -> (f64, f64) {
        self.times
    }

    /// Recomputes all stiffness values (same model topology), in parallel: element matrices over elements,
    /// the scatter over row ranges (each entry sums its element contributions in element order).
    ///
    /// An element without coupling slaves adds its matrix block by block: the position of a block column in
    /// a block row is searched once, the same for every equation of the block. An element with slaves adds
    /// $T^T K_e T$ term by term.
    pub fn refill(&mut self, m: &Model) {
        let n = self.dofs.n_eq();
        let k = std::mem::replace(&mut self.k, CsMatI::zero((n, n)));
        let (indptr, indices, mut values) = k.into_raw_storage();
        values.iter_mut().for_each(|v| *v = 0.0);
        let nthreads = rayon::current_num_threads().max(1);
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
        let (start, node_block, node_dep) = (&self.block_start, &self.node_block, &self.node_dep);
        let (indptr_s, indices_s) = (&indptr[..], &indices[..]);
        for chunk in m.elements.chunks(CHUNK) {
            let contrib: Vec<DMatrix<f64>> = chunk
                .par_iter()
                .map(|e| element_matrix(m, props, e))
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
                let (r0, r1) = (*r0, *r1);
                let base = indptr_s[r0] as usize;
                for (e, ke) in chunk.iter().zip(&contrib) {
                    let nodes = e.nodes();
                    if nodes.iter().any(|&q| node_dep[q]) {
                        scatter_terms(dofs, e, ke, indptr_s, indices_s, r0, r1, base, vals);
                        continue;
                    }
                    let per = e.dofs_per_node();
                    for (i, &ni) in nodes.iter().enumerate() {
                        let bi = node_block[ni];
                        if bi == u32::MAX {
                            continue;
                        }
                        let si = start[bi as usize];
                        if start[bi as usize + 1] <= r0 || si >= r1 {
                            continue;
                        }
                        let cols = &indices_s[indptr_s[si] as usize..indptr_s[si + 1] as usize];
                        for (j, &nj) in nodes.iter().enumerate() {
                            let bj = node_block[nj];
                            if bj == u32::MAX {
                                continue;
                            }
                            let sj = start[bj as usize];
                            // Offset of block column bj in the rows of block bi.
                            let off = cols.binary_search(&(sj as u32)).expect("pattern entry");
                            for di in 0..per {
                                let DofRef::Eq(ra) = dofs.node[ni][di] else {
                                    continue;
                                };
                                if ra < r0 || ra >= r1 {
                                    continue;
                                }
                                let row = indptr_s[ra] as usize + off - base;
                                for dj in 0..per {
                                    if let DofRef::Eq(rb) = dofs.node[nj][dj] {
                                        vals[row + rb - sj] += ke[(per * i + di, per * j + dj)];
                                    }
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
