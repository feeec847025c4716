//! The registry: which [`Model`] types exist. The FMI layer (which model a GUID / instantiationToken names),
//! packaging, the SSP writer and the CLI find models here and nowhere else.
//!
//! A model is added by its file (a type implementing [`Model`]) and one line below: under `shipped` it is
//! packaged by `biped-cosim fmu` and its modelDescription is checked in; under `examples` it is compiled into the
//! same FMI binary and packaged only on request (`biped-cosim fmu --model NAME`).
use super::error::CosimError;
use super::model::{CosimModel, Model};
use super::vars::ModelInfo;
use std::marker::PhantomData;
use std::path::Path;
use std::sync::Arc;

macro_rules! registry {
    (
        shipped { $( $(#[$sm:meta])* $s:ident => $st:ty, )* }
        examples { $( $(#[$em:meta])* $e:ident => $et:ty, )* }
    ) => {
        // Upper-camel-case like the model identifiers they stand for.
        #[allow(non_upper_case_globals)]
        impl ModelKind {
            $( $(#[$sm])* pub const $s: ModelKind = ModelKind::of::<$st>(); )*
            $( $(#[$em])* pub const $e: ModelKind = ModelKind::of::<$et>(); )*
            /// Every shipped model, in packaging order (what `biped-cosim fmu` packages).
            pub const ALL: [ModelKind; [$(stringify!($s)),*].len()] = [$(ModelKind::$s),*];
            /// The example models: in the FMI binary, packaged only on request.
            pub const EXAMPLES: [ModelKind; [$(stringify!($e)),*].len()] = [$(ModelKind::$e),*];
        }

        /// [`Model::resources`] of each registered model, by identifier. Kept out of [`ModelKind`]'s vtable so
        /// that the FMI binary, which never packages, does not link what packaging computes (the fea crate's
        /// compliance of KubirArm).
        static PACKAGED_RESOURCES: &[(&str, fn() -> Result<Vec<(String, String)>, CosimError>)] = &[
            $( (<$st as Model>::IDENTIFIER, <$st as Model>::resources), )*
            $( (<$et as Model>::IDENTIFIER, <$et as Model>::resources), )*
        ];
    };
}

registry! {
    shipped {
        /// The biped gait of Kim & Kim: trunk motion, joint torques, ZMP.
        BipedGait => super::biped_gait::BipedGait,
        /// One KUBIR-2 arm of Lim (2007).
        KubirArm => super::kubir_arm::KubirArm,
    }
    examples {
        /// A damped mass–spring oscillator (the smallest model; its solution is known in closed form).
        Oscillator => super::oscillator::Oscillator,
    }
}

/// A registered model: a copyable handle on its [`Model`] type, compared by identifier.
#[derive(Clone, Copy)]
pub struct ModelKind(&'static dyn Registered);

/// What the registry needs of a [`Model`] type, callable through a handle.
trait Registered: Sync {
    fn identifier(&self) -> &'static str;
    fn info(&self) -> ModelInfo;
    fn resource(&self) -> Option<super::model::Resource>;
    fn instantiate(
        &self,
        info: Arc<ModelInfo>,
        resource_dir: &Path,
    ) -> Result<Box<dyn CosimModel>, CosimError>;
    fn equations(&self) -> String;
    fn example(&self, version: super::FmiVersion) -> String;
    fn references(&self) -> &'static [&'static str];
}

struct Entry<M> {
    model: PhantomData<fn() -> M>,
}

impl<M: Model> Registered for Entry<M> {
    fn identifier(&self) -> &'static str {
        M::IDENTIFIER
    }
    fn info(&self) -> ModelInfo {
        M::model_info()
    }
    fn resource(&self) -> Option<super::model::Resource> {
        M::RESOURCE
    }
    fn instantiate(
        &self,
        info: Arc<ModelInfo>,
        resource_dir: &Path,
    ) -> Result<Box<dyn CosimModel>, CosimError> {
        Ok(Box::new(M::new(info, resource_dir)?))
    }
    fn equations(&self) -> String {
        M::equations()
    }
    fn example(&self, version: super::FmiVersion) -> String {
        M::example(version)
    }
    fn references(&self) -> &'static [&'static str] {
        M::REFERENCES
    }
}

impl ModelKind {
    /// The handle of model type `M`.
    pub const fn of<M: Model>() -> ModelKind {
        ModelKind(&Entry::<M> { model: PhantomData })
    }

    /// Every registered model: the shipped ones, then the examples.
    pub fn registered() -> impl Iterator<Item = ModelKind> {
        ModelKind::ALL.into_iter().chain(ModelKind::EXAMPLES)
    }

    /// The registered model with this identifier.
    pub fn find(identifier: &str) -> Option<ModelKind> {
        ModelKind::registered().find(|k| k.identifier() == identifier)
    }

    /// The model identifier (binary and `.fmu` name).
    pub fn identifier(self) -> &'static str {
        self.0.identifier()
    }

    /// The declarations of the model.
    pub fn info(self) -> ModelInfo {
        self.0.info()
    }

    /// The data file the model reads from `resources/`, if any.
    pub fn resource(self) -> Option<super::model::Resource> {
        self.0.resource()
    }

    /// The default contents of the model's data file (the repository's data).
    ///
    /// # Panics
    /// For a model that reads no data file (see [`ModelKind::resource`]).
    pub fn default_resource(self) -> &'static str {
        match self.resource() {
            Some(r) => r.default,
            None => panic!("{} reads no data file from resources/", self.identifier()),
        }
    }

    /// Every file of `resources/`: (name, contents). They depend only on the built-in data, so each model's are
    /// computed once per process (KubirArm's compliance is an FE solve of ≈ 0.1 s, which packaging, the SSP and
    /// every in-process system run of a re-planning would otherwise repeat); a failure is not kept.
    pub fn resources(self) -> Result<Vec<(String, String)>, CosimError> {
        type Files = Vec<(String, String)>;
        static CACHE: std::sync::Mutex<Vec<(&str, Files)>> = std::sync::Mutex::new(Vec::new());
        let id = self.identifier();
        let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, r)) = cache.iter().find(|(k, _)| *k == id) {
            return Ok(r.clone());
        }
        let (_, resources) = PACKAGED_RESOURCES
            .iter()
            .find(|(k, _)| *k == id)
            .expect("every registered model is in PACKAGED_RESOURCES");
        let r = resources()?;
        cache.push((id, r.clone()));
        Ok(r)
    }

    /// Writes [`ModelKind::resources`] into `dir`.
    pub fn write_resources(self, dir: &Path) -> Result<(), CosimError> {
        std::fs::create_dir_all(dir).map_err(|source| CosimError::Io {
            path: dir.into(),
            source,
        })?;
        for (name, text) in self.resources()? {
            let p = dir.join(name);
            std::fs::write(&p, text).map_err(|source| CosimError::Io {
                path: p.clone(),
                source,
            })?;
        }
        Ok(())
    }

    /// Instantiates the model with the data from `resource_dir` (the FMU's `resources/`).
    pub fn instantiate(
        self,
        info: Arc<ModelInfo>,
        resource_dir: &Path,
    ) -> Result<Box<dyn CosimModel>, CosimError> {
        self.0.instantiate(info, resource_dir)
    }

    /// The equations and notes of the documentation (HTML).
    pub fn equations(self) -> String {
        self.0.equations()
    }

    /// The FMPy example of the documentation.
    pub fn example(self, version: super::FmiVersion) -> String {
        self.0.example(version)
    }

    /// The papers the model follows (full citations).
    pub fn references(self) -> &'static [&'static str] {
        self.0.references()
    }
}

impl PartialEq for ModelKind {
    fn eq(&self, other: &Self) -> bool {
        self.identifier() == other.identifier()
    }
}

impl Eq for ModelKind {}

impl std::hash::Hash for ModelKind {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.identifier().hash(state);
    }
}

impl std::fmt::Debug for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.identifier())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_are_unique_and_found_by_name() {
        let ids: Vec<&str> = ModelKind::registered().map(|k| k.identifier()).collect();
        let unique: std::collections::HashSet<&str> = ids.iter().copied().collect();
        assert_eq!(unique.len(), ids.len(), "{ids:?}");
        for k in ModelKind::registered() {
            assert_eq!(ModelKind::find(k.identifier()), Some(k));
            assert_eq!(k.info().model_name, k.identifier());
        }
        assert_eq!(ModelKind::find("Nope"), None);
        assert!(!ModelKind::ALL.contains(&ModelKind::Oscillator));
    }
}
