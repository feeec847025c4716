//! The walking system run in this process: the components of an SSP system ([`SystemSpec`]) as [`Session`]s,
//! stepped at fixed communication points `t_n = n·h` the way the two masters the project runs step them
//! ([`Scheme`]), with no FMI call in between.
//!
//! It is what lets the trunk plan be re-planned against the arms without an external master
//! ([`crate::studies::replan`]): a whole system run of a Table 4 walk takes about 0.4 s here. Measured against
//! the same SSP in the masters (experiment 1, 10 kg, 3400 steps): [`Scheme::Sequential`] follows Ecos 0.7.2 to
//! 2.3e-7 m in the actual ZMP and 4e-5 N in the shoulder forces (Ecos accumulates its time, so its points are a
//! few ulp off `n·h`); [`Scheme::Jacobi`] follows libcosim 0.0.6 to 3.2e-5 N.
use super::error::CosimError;
use super::model::{Session, SetPhase};
use super::ssp::{SystemSpec, Value};
use super::ModelKind;
use std::sync::Arc;

/// Recorded values of a run: `time` and one column per requested `component.variable`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Recording {
    /// The requested names, `component.variable`.
    pub names: Vec<String>,
    /// Communication points (s), from the first one after the start.
    pub time: Vec<f64>,
    /// `columns[k][i]`: name k at `time[i]`.
    pub columns: Vec<Vec<f64>>,
}

impl Recording {
    /// The column of `name` (`component.variable`).
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let k = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[k])
    }
}

/// How the components are stepped and coupled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Each component in turn — every other component before BipedGait — and each one's outputs passed along
    /// its connections as soon as it has stepped: the arms step on the gait's outputs of `t_n`, the gait on the
    /// arms' outputs of `t_{n+1}`. This is how Ecos 0.7.2 runs the SSP (measured, see the module doc).
    Sequential,
    /// Every output read at `t_n`, then every input set, then every component stepped (each coupling lags one
    /// step): how libcosim 0.0.6 runs it. Its first step gives BipedGait the arms' outputs of initialisation,
    /// before any base motion has reached them.
    Jacobi,
}

struct Component {
    name: &'static str,
    session: Session,
}

fn vr_of(kind: ModelKind, info: &super::vars::ModelInfo, name: &str) -> Result<u32, CosimError> {
    info.vr_of(name).ok_or_else(|| CosimError::UnknownVariable {
        model: kind.identifier(),
        name: name.to_string(),
    })
}

/// Runs `spec` from 0 to its stop time with its communication step, coupled by `scheme`, and records the Real
/// variables `record` (`(component, variable)`) after every step. The models read their data from a temporary `resources/`
/// folder holding what their FMUs ship (and, for BipedGait, the SSP's extra resources, e.g. a ZMP
/// correction), removed again when the run ends.
pub fn simulate(
    spec: &SystemSpec,
    scheme: Scheme,
    record: &[(&str, &str)],
) -> Result<Recording, CosimError> {
    let tmp = tempfile::Builder::new()
        .prefix("biped-cosim-system-")
        .tempdir()
        .map_err(|source| CosimError::Io {
            path: std::env::temp_dir(),
            source,
        })?;
    let mut comps = Vec::with_capacity(spec.components.len());
    for c in &spec.components {
        let dir = tmp.path().join(c.name);
        c.kind.write_resources(&dir)?;
        if c.kind == ModelKind::BipedGait {
            for (name, text) in &spec.gait_resources {
                let p = dir.join(name);
                std::fs::write(&p, text).map_err(|source| CosimError::Io { path: p, source })?;
            }
        }
        let info = Arc::new(c.info.clone());
        let mut s = Session::new(c.kind.instantiate(info.clone(), &dir)?);
        for (var, value) in &c.parameters {
            let vr = vr_of(c.kind, &info, var)?;
            match *value {
                Value::Real(x) => s.set_real(&[vr], &[x], SetPhase::Instantiated)?,
                Value::Integer(i) => s.set_integer(&[vr], &[i], SetPhase::Instantiated)?,
                Value::Boolean(b) => s.set_boolean(&[vr], &[b], SetPhase::Instantiated)?,
            }
        }
        s.set_start_time(0.0);
        s.initialize()?;
        comps.push(Component {
            name: c.name,
            session: s,
        });
    }
    let index = |name: &str| {
        comps
            .iter()
            .position(|c| c.name == name)
            .ok_or_else(|| CosimError::UnknownComponent {
                component: name.to_string(),
                context: String::new(),
                known: spec
                    .components
                    .iter()
                    .map(|c| c.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    };
    let kind_of = |k: usize| spec.components[k].kind;
    // connections resolved to (from component, from vr, to component, to vr)
    let mut links = Vec::with_capacity(spec.connections.len());
    for c in &spec.connections {
        let (a, b) = (index(c.start_element)?, index(c.end_element)?);
        links.push((
            a,
            vr_of(kind_of(a), &spec.components[a].info, &c.start_connector)?,
            b,
            vr_of(kind_of(b), &spec.components[b].info, &c.end_connector)?,
        ));
    }
    let mut probes = Vec::with_capacity(record.len());
    for (comp, var) in record {
        let k = index(comp)?;
        probes.push((k, vr_of(kind_of(k), &spec.components[k].info, var)?));
    }
    let h = spec.step;
    let n = (spec.stop_time / h - 1e-9).ceil().max(0.0) as usize;
    let mut rec = Recording {
        names: record.iter().map(|(c, v)| format!("{c}.{v}")).collect(),
        time: Vec::with_capacity(n),
        columns: vec![Vec::with_capacity(n); record.len()],
    };
    // the sequential order: BipedGait last
    let mut order: Vec<usize> = (0..comps.len()).collect();
    order.sort_by_key(|k| kind_of(*k) == ModelKind::BipedGait);
    let mut x = [0.0];
    // Transfers along the connections leaving `from` (all when None), each value read just before it is set.
    let transfer = |comps: &mut Vec<Component>, from: Option<usize>| -> Result<(), CosimError> {
        let mut y = [0.0];
        for (a, avr, b, bvr) in &links {
            if from.is_some_and(|f| f != *a) {
                continue;
            }
            comps[*a].session.get_real(&[*avr], &mut y)?;
            comps[*b]
                .session
                .set_real(&[*bvr], &y, SetPhase::Stepping)?;
        }
        Ok(())
    };
    let mut values = vec![0.0; links.len()];
    if scheme == Scheme::Sequential {
        // what the first component steps on: the others' outputs of initialisation
        transfer(&mut comps, None)?;
    }
    for step in 0..n {
        let t = step as f64 * h;
        let next = (step + 1) as f64 * h;
        match scheme {
            Scheme::Sequential => {
                for &k in &order {
                    comps[k].session.do_step(t, next - t)?;
                    transfer(&mut comps, Some(k))?;
                }
            }
            Scheme::Jacobi => {
                for (v, (a, avr, _, _)) in values.iter_mut().zip(&links) {
                    comps[*a].session.get_real(&[*avr], &mut x)?;
                    *v = x[0];
                }
                for (v, (_, _, b, bvr)) in values.iter().zip(&links) {
                    comps[*b]
                        .session
                        .set_real(&[*bvr], &[*v], SetPhase::Stepping)?;
                }
                for c in comps.iter_mut() {
                    c.session.do_step(t, next - t)?;
                }
            }
        }
        rec.time.push(next);
        for (col, (k, vr)) in rec.columns.iter_mut().zip(&probes) {
            comps[*k].session.get_real(&[*vr], &mut x)?;
            col.push(x[0]);
        }
    }
    Ok(rec)
}
