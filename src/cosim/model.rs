//! What a model is: the [`Model`] trait a model type implements (identifier, description, resources,
//! constructor, its variables as typed handles declared once), the [`CosimModel`] calls the FMI layer drives an
//! instance with, and the [`Session`] that wraps an instance with its time and the causality rules. Which models
//! exist is the registry's business ([`super::registry`]), not this module's.
use super::error::CosimError;
use super::state::{StateReader, StateWriter};
pub use super::vars::Values;
use super::vars::{Causality, DefaultExperiment, ModelInfo, VarSet, VarType, Variability};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// When a set happens, for the causality/variability rules of both standards.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetPhase {
    /// After instantiate, before initialisation mode.
    Instantiated,
    /// In initialisation mode.
    Initialization,
    /// Between steps (step complete / step mode).
    Stepping,
}

impl SetPhase {
    fn describe(self) -> &'static str {
        match self {
            SetPhase::Instantiated => "after instantiation",
            SetPhase::Initialization => "in initialization mode",
            SetPhase::Stepping => "after initialization",
        }
    }
}

/// Result of a step that did not fail outright.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepOutcome {
    /// Reached `t + h`.
    Completed,
}

/// The three accessors of [`CosimModel`] that every model writes the same way, for a model that keeps its
/// declarations in a field `info: Arc<ModelInfo>` and its values in a field `values: Values`. Used inside the
/// model's `impl CosimModel`.
#[macro_export]
macro_rules! model_storage {
    () => {
        fn info(&self) -> &::std::sync::Arc<$crate::cosim::vars::ModelInfo> {
            &self.info
        }
        fn values(&self) -> &$crate::cosim::vars::Values {
            &self.values
        }
        fn values_mut(&mut self) -> &mut $crate::cosim::vars::Values {
            &mut self.values
        }
    };
}

/// A co-simulation model behind an FMU. Implemented by the adapters; driven by the FMI layer.
///
/// Time bookkeeping (continuity of the communication point, h > 0) is done by [`Session`], not by the model.
pub trait CosimModel: Send {
    /// The declarations (shared, immutable).
    fn info(&self) -> &Arc<ModelInfo>;
    /// All variable values.
    fn values(&self) -> &Values;
    /// All variable values, mutable (the FMI layer writes inputs and parameters through [`Session`]).
    fn values_mut(&mut self) -> &mut Values;
    /// End of initialisation: parameters are final; compute the outputs at `t0`.
    fn initialize(&mut self, t0: f64) -> Result<(), CosimError>;
    /// Inputs changed at the current time: recompute the outputs that depend on them directly.
    fn update_outputs(&mut self, t: f64);
    /// Advance from `t` to `t + h` with internal sub-steps. On failure the model stays at the last completed
    /// sub-step and reports its time in [`CosimError::StepFailed`].
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, CosimError>;
    /// Internal state beyond the variable values (integrator states), written pointer-free.
    fn save_internal(&self, w: &mut StateWriter);
    /// Restores what [`CosimModel::save_internal`] wrote.
    fn load_internal(&mut self, r: &mut StateReader) -> Result<(), CosimError>;
    /// A hash of the robot data read from `resources/`, so a state is not restored over other data.
    fn resource_hash(&self) -> u64;
    /// Warnings raised since the last call (e.g. a walk's first infeasible contact), for the FMU's log
    /// (`logStatusWarning`). They never change the status a call returns.
    fn take_warnings(&mut self) -> Vec<String> {
        Vec::new()
    }
    /// What the last successful step did inside (e.g. its internal step count), for the FMU's `logEvents`;
    /// called only when that category is logged.
    fn step_diagnostics(&self) -> Option<String> {
        None
    }
}

/// A data file of `resources/`: its name and the default contents packaging ships.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Resource {
    pub file: &'static str,
    pub default: &'static str,
}

/// One model type: everything packaging, the FMI layer and the documentation need to know about it. A model is
/// added by one file implementing this trait (its variables declared with [`crate::declare_variables!`]) and one
/// line in [`super::registry`].
pub trait Model: CosimModel + Sized + 'static {
    /// `modelName` and `modelIdentifier` (binary and `.fmu` name).
    const IDENTIFIER: &'static str;
    /// The description of modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// The default experiment of modelDescription.xml.
    const DEFAULT_EXPERIMENT: DefaultExperiment;
    /// The data file the constructor reads from `resources/`, if any.
    const RESOURCE: Option<Resource>;
    /// The papers the model follows (full citations, [`crate::papers`]), listed in `documentation/index.html`.
    const REFERENCES: &'static [&'static str] = &[];
    /// The variables, as a struct of handles.
    type Vars: VarSet;

    /// A new instance with the data in `resource_dir` (the FMU's `resources/`).
    fn new(info: Arc<ModelInfo>, resource_dir: &Path) -> Result<Self, CosimError>;

    /// The equations and notes of `documentation/index.html` (HTML).
    fn equations() -> String;

    /// A Python example (FMPy) for `documentation/index.html` of the FMU of `version` (FMI 3 names its arrays).
    fn example(version: super::FmiVersion) -> String;

    /// Every file of `resources/`: (name, contents). Default: [`Model::RESOURCE`] alone.
    fn resources() -> Result<Vec<(String, String)>, CosimError> {
        Ok(Self::RESOURCE
            .iter()
            .map(|r| (r.file.to_string(), r.default.to_string()))
            .collect())
    }

    /// The handles of the variables (declared once per process).
    fn vars() -> &'static Self::Vars {
        &Self::Vars::declared().vars
    }

    /// The declarations of the model.
    fn model_info() -> ModelInfo {
        ModelInfo::new(
            Self::IDENTIFIER,
            Self::DESCRIPTION,
            env!("CARGO_PKG_VERSION"),
            Self::Vars::declared().variables.clone(),
            Self::DEFAULT_EXPERIMENT,
            Self::RESOURCE.map(|r| r.file),
        )
    }
}

/// Reads the data file `name` of `resource_dir`: (its path, its text).
pub fn read_resource(resource_dir: &Path, name: &str) -> Result<(PathBuf, String), CosimError> {
    let path = resource_dir.join(name);
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok((path, text)),
        Err(source) => Err(CosimError::ResourceMissing { path, source }),
    }
}

/// Relative tolerance on the communication point: hosts accumulate `t += h` and jitter in the last bits.
pub const TIME_TOLERANCE: f64 = 1e-9;

/// One model instance with its time, independent of the FMI version: get/set by value reference with the
/// causality rules, the continuity check of the communication point, saved states.
pub struct Session {
    pub model: Box<dyn CosimModel>,
    /// Current model time.
    pub time: f64,
    /// Time of the end of the last successful (sub-)step.
    pub last_successful_time: f64,
    /// Outputs need recomputing because inputs changed.
    dirty: bool,
}

impl Session {
    /// Wraps a freshly instantiated model at time 0.
    pub fn new(model: Box<dyn CosimModel>) -> Self {
        Session {
            model,
            time: 0.0,
            last_successful_time: 0.0,
            dirty: false,
        }
    }

    /// The declarations.
    pub fn info(&self) -> Arc<ModelInfo> {
        self.model.info().clone()
    }

    fn check(&self, vr: u32, ty: VarType) -> Result<usize, CosimError> {
        match self.model.info().slot(vr) {
            Some((actual, index)) if actual == ty => Ok(index),
            _ => Err(self.not_of_type(vr, ty)),
        }
    }

    /// The error for a value reference that is unknown or not of type `ty`.
    #[cold]
    fn not_of_type(&self, vr: u32, ty: VarType) -> CosimError {
        let info = self.model.info();
        match info.slot(vr) {
            None => CosimError::UnknownValueReference {
                vr,
                max: info.max_vr(),
            },
            Some((actual, _)) => CosimError::WrongType {
                vr,
                name: info.variables[vr as usize].name.clone(),
                actual: actual.name(),
                requested: ty.name(),
            },
        }
    }

    fn check_settable(&self, vr: u32, phase: SetPhase) -> Result<(), CosimError> {
        let v = &self.model.info().variables[vr as usize];
        let ok = match (v.causality, v.variability) {
            (Causality::Input, _) => true,
            (Causality::Parameter, Variability::Tunable) => true,
            (Causality::Parameter, Variability::Fixed) => phase != SetPhase::Stepping,
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(CosimError::NotSettable {
                vr,
                name: v.name.clone(),
                causality: v.causality.as_str(),
                variability: v.variability.as_str(),
                when: phase.describe(),
            })
        }
    }

    fn refresh(&mut self) {
        if self.dirty {
            self.model.update_outputs(self.time);
            self.dirty = false;
        }
    }

    /// Reads reals (recomputing direct-feedthrough outputs first when inputs changed). The declarations and
    /// values are looked up once per call, not per value (hosts such as FMPy read every output at every step).
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CosimError> {
        self.refresh();
        let (info, reals) = (self.model.info(), &self.model.values().reals);
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match info.slot(*vr) {
                Some((VarType::Real, _)) if *vr == 0 => self.time,
                Some((VarType::Real, i)) => reals[i],
                _ => return Err(self.not_of_type(*vr, VarType::Real)),
            };
        }
        Ok(())
    }

    /// Reads integers.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CosimError> {
        self.refresh();
        let (info, ints) = (self.model.info(), &self.model.values().ints);
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match info.slot(*vr) {
                Some((VarType::Integer, i)) => ints[i],
                _ => return Err(self.not_of_type(*vr, VarType::Integer)),
            };
        }
        Ok(())
    }

    /// Reads booleans.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), CosimError> {
        self.refresh();
        let (info, bools) = (self.model.info(), &self.model.values().bools);
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            *o = match info.slot(*vr) {
                Some((VarType::Boolean, i)) => bools[i],
                _ => return Err(self.not_of_type(*vr, VarType::Boolean)),
            };
        }
        Ok(())
    }

    /// Writes reals; all are checked before any is written, so a rejected call changes nothing.
    pub fn set_real(
        &mut self,
        vrs: &[u32],
        vals: &[f64],
        phase: SetPhase,
    ) -> Result<(), CosimError> {
        for (vr, val) in vrs.iter().zip(vals) {
            self.check(*vr, VarType::Real)?;
            self.check_settable(*vr, phase)?;
            let v = &self.model.info().variables[*vr as usize];
            if !val.is_finite() {
                return Err(CosimError::NonFinite {
                    vr: *vr,
                    name: v.name.clone(),
                    value: *val,
                });
            }
            if !v.range_checked_at_step {
                check_range(v, *val)?;
            }
        }
        for (vr, val) in vrs.iter().zip(vals) {
            let i = self.check(*vr, VarType::Real)?;
            self.model.values_mut().reals[i] = *val;
        }
        self.dirty |= phase == SetPhase::Stepping && !vrs.is_empty();
        Ok(())
    }

    /// Writes integers.
    pub fn set_integer(
        &mut self,
        vrs: &[u32],
        vals: &[i32],
        phase: SetPhase,
    ) -> Result<(), CosimError> {
        for (vr, val) in vrs.iter().zip(vals) {
            self.check(*vr, VarType::Integer)?;
            self.check_settable(*vr, phase)?;
            check_range(&self.model.info().variables[*vr as usize], *val as f64)?;
        }
        for (vr, val) in vrs.iter().zip(vals) {
            let i = self.check(*vr, VarType::Integer)?;
            self.model.values_mut().ints[i] = *val;
        }
        self.dirty |= phase == SetPhase::Stepping && !vrs.is_empty();
        Ok(())
    }

    /// Writes booleans.
    pub fn set_boolean(
        &mut self,
        vrs: &[u32],
        vals: &[bool],
        phase: SetPhase,
    ) -> Result<(), CosimError> {
        for vr in vrs {
            self.check(*vr, VarType::Boolean)?;
            self.check_settable(*vr, phase)?;
        }
        for (vr, val) in vrs.iter().zip(vals) {
            let i = self.check(*vr, VarType::Boolean)?;
            self.model.values_mut().bools[i] = *val;
        }
        self.dirty |= phase == SetPhase::Stepping && !vrs.is_empty();
        Ok(())
    }

    /// Sets the start time (setup experiment / enter initialisation mode).
    pub fn set_start_time(&mut self, t0: f64) {
        self.time = t0;
        self.last_successful_time = t0;
    }

    /// End of initialisation mode.
    pub fn initialize(&mut self) -> Result<(), CosimError> {
        self.model.initialize(self.time)?;
        self.dirty = false;
        Ok(())
    }

    /// Checks the communication point against the model time (relative tolerance [`TIME_TOLERANCE`]).
    pub fn check_communication_point(&self, t: f64, h: f64) -> Result<(), CosimError> {
        if !(h > 0.0) || !h.is_finite() {
            return Err(CosimError::StepSize { h });
        }
        if !t.is_finite() {
            return Err(CosimError::NonFiniteTime { t });
        }
        let tolerance = TIME_TOLERANCE * self.time.abs().max(h).max(1.0);
        if (t - self.time).abs() > tolerance {
            return Err(CosimError::TimeMismatch {
                t,
                time: self.time,
                tolerance,
            });
        }
        Ok(())
    }

    /// [`Session::check_communication_point`] as the message the FMI layer logs.
    pub fn check_step(&self, t: f64, h: f64) -> Result<(), String> {
        self.check_communication_point(t, h)
            .map_err(|e| e.to_string())
    }

    /// One communication step from `t` (already checked with [`Session::check_step`]).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome, CosimError> {
        // The step reads the inputs itself and writes the outputs at its end, so outputs made stale by inputs set
        // at t are not evaluated at t first (a host that sets, steps and gets pays for one evaluation, not two).
        match self.model.do_step(t, h) {
            Ok(o) => {
                self.dirty = false;
                self.time = t + h;
                self.last_successful_time = self.time;
                Ok(o)
            }
            Err(e) => {
                // the outputs are those before the step: bring them up to the current inputs on the next get
                self.dirty = true;
                if let CosimError::StepFailed {
                    last_successful_time,
                    ..
                } = &e
                {
                    self.time = *last_successful_time;
                    self.last_successful_time = *last_successful_time;
                }
                Err(e)
            }
        }
    }

    /// The complete state as versioned, pointer-free bytes.
    pub fn save_state(&self) -> Vec<u8> {
        let info = self.model.info();
        let mut w = StateWriter::new(info.model_name, self.model.resource_hash());
        w.f64(self.time);
        w.f64(self.last_successful_time);
        w.bool(self.dirty);
        let v = self.model.values();
        w.f64s(&v.reals);
        w.i32s(&v.ints);
        w.bools(&v.bools);
        self.model.save_internal(&mut w);
        w.finish()
    }

    /// Checks that `bytes` is a state of this model and robot data (header and checksum), without loading it.
    pub fn validate_state(&self, bytes: &[u8]) -> Result<(), CosimError> {
        StateReader::new(
            bytes,
            self.model.info().model_name,
            self.model.resource_hash(),
        )
        .map(|_| ())
    }

    /// Restores a state written by [`Session::save_state`] (possibly in another process).
    pub fn load_state(&mut self, bytes: &[u8]) -> Result<(), CosimError> {
        let info = self.model.info().clone();
        let mut r = StateReader::new(bytes, info.model_name, self.model.resource_hash())?;
        let time = r.f64()?;
        let lst = r.f64()?;
        let dirty = r.bool()?;
        let reals = r.f64s(info.counts[0])?;
        let ints = r.i32s(info.counts[1])?;
        let bools = r.bools(info.counts[2])?;
        // Validate everything before touching the model: load into a copy first.
        let backup = self.model.values().clone();
        *self.model.values_mut() = Values { reals, ints, bools };
        if let Err(e) = self.model.load_internal(&mut r).and_then(|_| r.end()) {
            *self.model.values_mut() = backup;
            return Err(e);
        }
        self.time = time;
        self.last_successful_time = lst;
        self.dirty = dirty;
        Ok(())
    }
}

fn check_range(v: &super::Variable, val: f64) -> Result<(), CosimError> {
    let (min, max) = (
        v.min.unwrap_or(f64::NEG_INFINITY),
        v.max.unwrap_or(f64::INFINITY),
    );
    if val < min || val > max {
        return Err(CosimError::OutOfRange {
            vr: v.vr,
            name: v.name.clone(),
            value: val,
            min,
            max,
        });
    }
    Ok(())
}
