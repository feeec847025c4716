//! A small FMI 2.0 Co-Simulation host (importer) for any FMI 2 CS FMU on Linux x86-64: unzip the `.fmu` into a
//! temporary directory, read `modelDescription.xml`, load `binaries/linux64/<modelIdentifier>.so`, and drive
//! instances through the standard's C functions.
//!
//! This is the one module of the crate outside safe Rust (`#[allow(unsafe_code)]` in `cosim/mod.rs`): loading a
//! foreign library and calling it cannot be checked by the compiler. Every `unsafe` block states why it holds.
//! The Rust `fmi` crate would do the same, but it generates its bindings with bindgen and needs libclang at
//! build time, so it is only a dev-dependency (an independent host in `tests/fmu_fmi_crate.rs`); the CLI needs a
//! host that builds everywhere the crate builds.
//!
//! The FMI 2 logger is C-variadic (`message` is a printf format). Stable Rust cannot define such a function, so
//! the callback handed to the FMU is the C function of `host_logger.c` (compiled by `build.rs`): it formats the
//! message with `vsnprintf` and passes the text to [`log_sink`], which collects it per instance. Every failing
//! call becomes a [`HostError`] carrying the status and the messages the FMU logged.
//!
//! ```no_run
//! use biped_cosim::cosim::host::Fmu;
//! let fmu = Fmu::load("KubirArm.fmu".as_ref()).unwrap();
//! let payload = fmu.real_vr("payload.mass").unwrap();
//! let z = fmu.real_vr("gripper.total.z").unwrap();
//! let mut arm = fmu.instantiate("arm", false).unwrap();
//! arm.set_real(&[payload], &[5.0]).unwrap();
//! arm.setup_experiment(None, 0.0, None).unwrap();
//! arm.enter_initialization_mode().unwrap();
//! arm.exit_initialization_mode().unwrap();
//! for k in 0..1000 {
//!     arm.do_step(k as f64 * 1e-3, 1e-3).unwrap();
//! }
//! println!("gripper z = {} m", arm.get_real(&[z]).unwrap()[0]);
//! arm.terminate().unwrap();
//! ```
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Platform folder of the binaries this host loads.
pub const PLATFORM: &str = "linux64";

/// What can go wrong while loading or driving an FMU. Messages name the file, the variable or the call, and
/// carry the FMU's own log where there is one.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum HostError {
    /// The `.fmu` file cannot be read.
    #[error("cannot read FMU {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file is not a zip archive, or an entry cannot be extracted.
    #[error("{path} is not a valid FMU (zip archive): {message}")]
    Zip { path: PathBuf, message: String },
    /// Extracting into the temporary directory failed.
    #[error("extracting {path}: {source}")]
    Extract {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A required part of the FMU is missing.
    #[error("{path} is not a valid FMU: {message}")]
    Invalid { path: PathBuf, message: String },
    /// `modelDescription.xml` cannot be parsed.
    #[error("modelDescription.xml of {path}: {message}")]
    Description { path: PathBuf, message: String },
    /// The FMU is not an FMI 2.0 Co-Simulation FMU.
    #[error("{path}: {message} (this host runs FMI 2.0 Co-Simulation FMUs only)")]
    Unsupported { path: PathBuf, message: String },
    /// The shared library cannot be loaded or lacks a function.
    #[error("FMU binary {path}: {message}")]
    Library { path: PathBuf, message: String },
    /// No variable of that name.
    #[error("model {model} has no variable {name:?}{hint}")]
    UnknownVariable {
        model: String,
        name: String,
        hint: String,
    },
    /// A variable of another type than requested.
    #[error("variable {name:?} of model {model} is of type {actual}, not {requested}")]
    WrongType {
        model: String,
        name: String,
        actual: String,
        requested: &'static str,
    },
    /// An argument the host rejects before calling the FMU.
    #[error("{function}: {message}")]
    Argument {
        function: &'static str,
        message: String,
    },
    /// `fmi2Instantiate` returned NULL.
    #[error("fmi2Instantiate of {model} (instance {instance:?}) failed{}", log_suffix(.log))]
    Instantiate {
        model: String,
        instance: String,
        log: Vec<LogMessage>,
    },
    /// An FMI function returned a status worse than Warning.
    #[error("{function} returned {} (instance {instance:?}){}", .status.name(), log_suffix(.log))]
    Call {
        function: &'static str,
        status: Status,
        instance: String,
        log: Vec<LogMessage>,
    },
}

impl HostError {
    /// The messages the FMU logged up to the failing call (empty for errors before instantiation).
    pub fn log(&self) -> &[LogMessage] {
        match self {
            HostError::Instantiate { log, .. } | HostError::Call { log, .. } => log,
            _ => &[],
        }
    }
}

fn log_suffix(log: &[LogMessage]) -> String {
    if log.is_empty() {
        return String::new();
    }
    let msgs: Vec<String> = log.iter().map(|m| m.to_string()).collect();
    format!(": {}", msgs.join("; "))
}

/// An `fmi2Status`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    /// A value outside the standard's enumeration.
    Unknown(i32),
}

impl Status {
    fn from_raw(s: i32) -> Status {
        match s {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            x => Status::Unknown(x),
        }
    }

    /// The standard's name (`fmi2OK`, ...).
    pub fn name(self) -> String {
        match self {
            Status::Ok => "fmi2OK".into(),
            Status::Warning => "fmi2Warning".into(),
            Status::Discard => "fmi2Discard".into(),
            Status::Error => "fmi2Error".into(),
            Status::Fatal => "fmi2Fatal".into(),
            Status::Pending => "fmi2Pending".into(),
            Status::Unknown(x) => format!("unknown status {x}"),
        }
    }
}

/// One message of the FMU's logger.
#[derive(Clone, Debug, PartialEq)]
pub struct LogMessage {
    pub status: Status,
    pub category: String,
    pub message: String,
}

impl std::fmt::Display for LogMessage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}] {}", self.category, self.message)
    }
}

/// One `ScalarVariable` of the description.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub ty: String,
    pub causality: String,
    pub variability: String,
    pub unit: Option<String>,
    pub start: Option<String>,
    pub description: Option<String>,
}

/// What the host reads of `modelDescription.xml`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    /// `CoSimulation/@modelIdentifier`: the binary's file name.
    pub model_identifier: String,
    pub variables: Vec<ScalarVariable>,
    /// `DefaultExperiment/@stepSize`, if given.
    pub default_step: Option<f64>,
}

mod xml {
    //! serde shapes of the parts of modelDescription.xml the host reads (attributes are `@name`).
    use serde::Deserialize;

    #[derive(Deserialize)]
    pub struct Root {
        #[serde(rename = "@fmiVersion")]
        pub fmi_version: String,
        #[serde(rename = "@modelName")]
        pub model_name: String,
        #[serde(rename = "@guid", default)]
        pub guid: Option<String>,
        #[serde(rename = "CoSimulation", default)]
        pub co_simulation: Option<CoSimulation>,
        #[serde(rename = "ModelVariables", default)]
        pub model_variables: Option<ModelVariables>,
        #[serde(rename = "DefaultExperiment", default)]
        pub default_experiment: Option<DefaultExperiment>,
    }

    #[derive(Deserialize)]
    pub struct CoSimulation {
        #[serde(rename = "@modelIdentifier")]
        pub model_identifier: String,
    }

    #[derive(Deserialize)]
    pub struct DefaultExperiment {
        #[serde(rename = "@stepSize", default)]
        pub step_size: Option<f64>,
    }

    #[derive(Deserialize, Default)]
    pub struct ModelVariables {
        #[serde(rename = "ScalarVariable", default)]
        pub vars: Vec<ScalarVariable>,
    }

    #[derive(Deserialize, Default)]
    pub struct TypeAttrs {
        #[serde(rename = "@unit", default)]
        pub unit: Option<String>,
        #[serde(rename = "@start", default)]
        pub start: Option<String>,
    }

    #[derive(Deserialize)]
    pub struct ScalarVariable {
        #[serde(rename = "@name")]
        pub name: String,
        #[serde(rename = "@valueReference")]
        pub value_reference: u32,
        #[serde(rename = "@causality", default)]
        pub causality: Option<String>,
        #[serde(rename = "@variability", default)]
        pub variability: Option<String>,
        #[serde(rename = "@description", default)]
        pub description: Option<String>,
        #[serde(rename = "Real", default)]
        pub real: Option<TypeAttrs>,
        #[serde(rename = "Integer", default)]
        pub integer: Option<TypeAttrs>,
        #[serde(rename = "Boolean", default)]
        pub boolean: Option<TypeAttrs>,
        #[serde(rename = "String", default)]
        pub string: Option<TypeAttrs>,
        #[serde(rename = "Enumeration", default)]
        pub enumeration: Option<TypeAttrs>,
    }
}

impl ModelDescription {
    /// Parses `modelDescription.xml` (`path` names the FMU in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, HostError> {
        let root: xml::Root =
            quick_xml::de::from_str(text).map_err(|e| HostError::Description {
                path: path.into(),
                message: e.to_string(),
            })?;
        let mut variables = Vec::new();
        for v in root.model_variables.unwrap_or_default().vars {
            let (ty, attrs) = match (v.real, v.integer, v.boolean, v.string, v.enumeration) {
                (Some(a), ..) => ("Real", a),
                (_, Some(a), ..) => ("Integer", a),
                (_, _, Some(a), ..) => ("Boolean", a),
                (_, _, _, Some(a), _) => ("String", a),
                (.., Some(a)) => ("Enumeration", a),
                _ => {
                    return Err(HostError::Description {
                        path: path.into(),
                        message: format!("variable {:?} has no type element", v.name),
                    })
                }
            };
            variables.push(ScalarVariable {
                name: v.name,
                value_reference: v.value_reference,
                ty: ty.into(),
                causality: v.causality.unwrap_or_else(|| "local".into()),
                variability: v.variability.unwrap_or_else(|| "continuous".into()),
                unit: attrs.unit,
                start: attrs.start,
                description: v.description,
            });
        }
        Ok(ModelDescription {
            fmi_version: root.fmi_version,
            model_name: root.model_name,
            guid: root.guid.unwrap_or_default(),
            model_identifier: root
                .co_simulation
                .map(|c| c.model_identifier)
                .unwrap_or_default(),
            variables,
            default_step: root.default_experiment.and_then(|d| d.step_size),
        })
    }
}

// ------------------------------------------------------------------------------------------ the C ABI

type Component = *mut c_void;
type Fmi2LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions` (FMI 2.0 §2.1.5).
#[repr(C)]
struct CallbackFunctions {
    logger: Option<Fmi2LoggerFn>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, c_int)>,
    component_environment: *mut c_void,
}

/// Shared with `biped_cosim_log_env` in host_logger.c.
#[repr(C)]
struct LogEnv {
    sink: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    ctx: *mut c_void,
}

extern "C" {
    /// host_logger.c: formats the message and calls `LogEnv::sink`.
    fn biped_cosim_fmi2_logger(
        env: *mut c_void,
        instance_name: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// Text of a C string from the FMU (lossy; NULL becomes empty).
///
/// # Safety
/// `p` is NULL or a NUL-terminated string valid for the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-NULL and NUL-terminated (caller's contract).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// The sink the C logger calls: appends the message to the instance's log. Never panics (a panic cannot
/// unwind through the FMU's C frames).
unsafe extern "C" fn log_sink(
    ctx: *mut c_void,
    _instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    if ctx.is_null() {
        return;
    }
    // SAFETY: `ctx` is the `Mutex<Vec<LogMessage>>` boxed in the `Instance` that owns this environment; the
    // instance outlives every call of its FMU component (it frees the component before dropping the box).
    let log = unsafe { &*(ctx as *const Mutex<Vec<LogMessage>>) };
    // SAFETY: the FMU passes NUL-terminated strings valid for the duration of the call (FMI 2.0 §2.1.5).
    let (category, message) = unsafe { (text(category), text(message)) };
    let mut guard = log.lock().unwrap_or_else(|p| p.into_inner());
    guard.push(LogMessage {
        status: Status::from_raw(status),
        category,
        message,
    });
}

/// The FMI 2 functions a Co-Simulation host calls, resolved once per FMU.
struct Api {
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    free_instance: unsafe extern "C" fn(Component),
    get_version: unsafe extern "C" fn() -> *const c_char,
    set_debug_logging: unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> c_int,
    setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int,
    enter_initialization_mode: unsafe extern "C" fn(Component) -> c_int,
    exit_initialization_mode: unsafe extern "C" fn(Component) -> c_int,
    terminate: unsafe extern "C" fn(Component) -> c_int,
    reset: unsafe extern "C" fn(Component) -> c_int,
    set_real: unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> c_int,
    get_real: unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> c_int,
    set_integer: unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    get_integer: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    set_boolean: unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    get_boolean: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int,
    /// Kept last: dropped after the function pointers above are no longer reachable.
    _lib: libloading::Library,
}

impl Api {
    fn load(path: &Path) -> Result<Api, HostError> {
        let lerr = |message: String| HostError::Library {
            path: path.into(),
            message,
        };
        // SAFETY: loading runs the library's initialisers; an FMU binary is code the user chose to run, as in
        // every FMI host. The library stays loaded as long as `Api` lives.
        let lib = unsafe { libloading::Library::new(path) }.map_err(|e| lerr(e.to_string()))?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the symbol is the FMI 2.0 function of that name; its C signature is the one the
                // field declares (fmi2Functions.h). The pointer is used only while `lib` is loaded.
                *unsafe { lib.get($name) }.map_err(|e| {
                    lerr(format!(
                        "missing FMI 2 function {}: {e}",
                        String::from_utf8_lossy(&$name[..$name.len() - 1])
                    ))
                })?
            };
        }
        Ok(Api {
            instantiate: sym!(b"fmi2Instantiate\0"),
            free_instance: sym!(b"fmi2FreeInstance\0"),
            get_version: sym!(b"fmi2GetVersion\0"),
            set_debug_logging: sym!(b"fmi2SetDebugLogging\0"),
            setup_experiment: sym!(b"fmi2SetupExperiment\0"),
            enter_initialization_mode: sym!(b"fmi2EnterInitializationMode\0"),
            exit_initialization_mode: sym!(b"fmi2ExitInitializationMode\0"),
            terminate: sym!(b"fmi2Terminate\0"),
            reset: sym!(b"fmi2Reset\0"),
            set_real: sym!(b"fmi2SetReal\0"),
            get_real: sym!(b"fmi2GetReal\0"),
            set_integer: sym!(b"fmi2SetInteger\0"),
            get_integer: sym!(b"fmi2GetInteger\0"),
            set_boolean: sym!(b"fmi2SetBoolean\0"),
            get_boolean: sym!(b"fmi2GetBoolean\0"),
            do_step: sym!(b"fmi2DoStep\0"),
            _lib: lib,
        })
    }
}

// ------------------------------------------------------------------------------------------ FMU, instance

/// An FMU unpacked into a temporary directory (removed on drop) with its binary loaded.
pub struct Fmu {
    path: PathBuf,
    description: ModelDescription,
    resource_uri: CString,
    // Field order = drop order: the library is unloaded before the directory holding it is removed.
    api: Api,
    dir: tempfile::TempDir,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.path)
            .field("model", &self.description.model_name)
            .field("dir", &self.dir.path())
            .finish()
    }
}

/// `file://` URI of an absolute path, percent-encoding every byte outside RFC 3986's unreserved set and `/`.
fn file_uri(path: &Path) -> String {
    use std::os::unix::ffi::OsStrExt;
    let mut s = String::from("file://");
    for &b in path.as_os_str().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            s.push(b as char);
        } else {
            s.push_str(&format!("%{b:02X}"));
        }
    }
    s
}

impl Fmu {
    /// Unzips `path` into a new temporary directory, reads its description and loads its Linux x86-64 binary.
    pub fn load(path: &Path) -> Result<Fmu, HostError> {
        let file = std::fs::File::open(path).map_err(|source| HostError::Read {
            path: path.into(),
            source,
        })?;
        let zerr = |e: zip::result::ZipError| HostError::Zip {
            path: path.into(),
            message: e.to_string(),
        };
        let mut zip = zip::ZipArchive::new(file).map_err(zerr)?;
        let dir = tempfile::Builder::new()
            .prefix("biped-cosim-fmu-")
            .tempdir()
            .map_err(|source| HostError::Extract {
                path: std::env::temp_dir(),
                source,
            })?;
        for i in 0..zip.len() {
            let mut entry = zip.by_index(i).map_err(zerr)?;
            // Entries that would escape the directory (absolute, `..`) are refused, not extracted.
            let Some(rel) = entry.enclosed_name() else {
                return Err(HostError::Invalid {
                    path: path.into(),
                    message: format!("entry {:?} points outside the archive", entry.name()),
                });
            };
            let out = dir.path().join(rel);
            let xerr = |source| HostError::Extract {
                path: out.clone(),
                source,
            };
            if entry.is_dir() {
                std::fs::create_dir_all(&out).map_err(xerr)?;
                continue;
            }
            if let Some(p) = out.parent() {
                std::fs::create_dir_all(p).map_err(xerr)?;
            }
            let mut bytes = Vec::with_capacity(entry.size() as usize);
            entry.read_to_end(&mut bytes).map_err(|e| HostError::Zip {
                path: path.into(),
                message: format!("entry {:?}: {e}", entry.name()),
            })?;
            std::fs::write(&out, bytes).map_err(xerr)?;
        }
        let md_path = dir.path().join("modelDescription.xml");
        let md_text = std::fs::read_to_string(&md_path).map_err(|e| HostError::Invalid {
            path: path.into(),
            message: format!("no readable modelDescription.xml at the archive root ({e})"),
        })?;
        let description = ModelDescription::parse(&md_text, path)?;
        if description.fmi_version != "2.0" {
            return Err(HostError::Unsupported {
                path: path.into(),
                message: format!("fmiVersion is {:?}", description.fmi_version),
            });
        }
        if description.model_identifier.is_empty() {
            return Err(HostError::Unsupported {
                path: path.into(),
                message: "no CoSimulation element in modelDescription.xml".into(),
            });
        }
        let bin = dir
            .path()
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{}.so", description.model_identifier));
        if !bin.is_file() {
            let present: Vec<String> = std::fs::read_dir(dir.path().join("binaries"))
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            return Err(HostError::Invalid {
                path: path.into(),
                message: format!(
                    "no binary binaries/{PLATFORM}/{}.so (platforms in the FMU: {})",
                    description.model_identifier,
                    if present.is_empty() {
                        "none".into()
                    } else {
                        present.join(", ")
                    }
                ),
            });
        }
        let api = Api::load(&bin)?;
        // SAFETY: fmi2GetVersion takes no argument and returns a static NUL-terminated string (FMI 2.0 §2.1.4).
        let version = unsafe { text((api.get_version)()) };
        if version != "2.0" {
            return Err(HostError::Unsupported {
                path: path.into(),
                message: format!("the binary's fmi2GetVersion() is {version:?}"),
            });
        }
        let resources = dir.path().join("resources");
        let resource_uri = CString::new(file_uri(&resources)).map_err(|_| HostError::Invalid {
            path: path.into(),
            message: "temporary directory path contains NUL".into(),
        })?;
        Ok(Fmu {
            path: path.into(),
            description,
            resource_uri,
            api,
            dir,
        })
    }

    /// The parsed description.
    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The `.fmu` file this was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The directory the FMU is unpacked in (its `resources/` is what the instances read).
    pub fn unpacked_dir(&self) -> &Path {
        self.dir.path()
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, HostError> {
        if let Some(v) = self.description.variables.iter().find(|v| v.name == name) {
            return Ok(v);
        }
        // Suggest names sharing the first dotted segment (or a case-insensitive match).
        let head = name.split(['.', '[']).next().unwrap_or(name).to_lowercase();
        let close: Vec<&str> = self
            .description
            .variables
            .iter()
            .map(|v| v.name.as_str())
            .filter(|n| n.eq_ignore_ascii_case(name) || n.to_lowercase().starts_with(&head))
            .take(8)
            .collect();
        let hint = if close.is_empty() {
            format!(" ({} variables declared)", self.description.variables.len())
        } else {
            format!(" (similar: {})", close.join(", "))
        };
        Err(HostError::UnknownVariable {
            model: self.description.model_name.clone(),
            name: name.into(),
            hint,
        })
    }

    /// Value reference of the Real variable `name`.
    pub fn real_vr(&self, name: &str) -> Result<u32, HostError> {
        self.typed_vr(name, "Real")
    }

    /// Value reference of the Integer variable `name`.
    pub fn integer_vr(&self, name: &str) -> Result<u32, HostError> {
        self.typed_vr(name, "Integer")
    }

    /// Value reference of the Boolean variable `name`.
    pub fn boolean_vr(&self, name: &str) -> Result<u32, HostError> {
        self.typed_vr(name, "Boolean")
    }

    fn typed_vr(&self, name: &str, ty: &'static str) -> Result<u32, HostError> {
        let v = self.variable(name)?;
        if v.ty != ty {
            return Err(HostError::WrongType {
                model: self.description.model_name.clone(),
                name: name.into(),
                actual: v.ty.clone(),
                requested: ty,
            });
        }
        Ok(v.value_reference)
    }

    /// Creates a Co-Simulation instance called `name`; `logging_on` asks the FMU for its debug messages too
    /// (errors are logged either way by well-behaved FMUs).
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Instance<'_>, HostError> {
        let cname = CString::new(name).map_err(|_| HostError::Argument {
            function: "fmi2Instantiate",
            message: format!("instance name {name:?} contains NUL"),
        })?;
        let guid =
            CString::new(self.description.guid.as_str()).map_err(|_| HostError::Argument {
                function: "fmi2Instantiate",
                message: "GUID contains NUL".into(),
            })?;
        let log: Box<Mutex<Vec<LogMessage>>> = Box::new(Mutex::new(Vec::new()));
        let mut env = Box::new(LogEnv {
            sink: log_sink,
            ctx: &*log as *const Mutex<Vec<LogMessage>> as *mut c_void,
        });
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(biped_cosim_fmi2_logger as Fmi2LoggerFn),
            allocate_memory: Some(calloc),
            free_memory: Some(free),
            step_finished: None,
            component_environment: &mut *env as *mut LogEnv as *mut c_void,
        });
        const CO_SIMULATION: c_int = 1;
        // SAFETY: fmi2Instantiate with valid NUL-terminated strings that outlive the call, and a callbacks
        // struct whose logger environment (`env`, `log`) is boxed in the returned `Instance` and so outlives
        // the component (FMI 2.0 lets the FMU keep the callbacks pointer: it is boxed there too).
        let c = unsafe {
            (self.api.instantiate)(
                cname.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                self.resource_uri.as_ptr(),
                &*callbacks,
                0,
                c_int::from(logging_on),
            )
        };
        let messages = log.lock().unwrap_or_else(|p| p.into_inner()).clone();
        if c.is_null() {
            return Err(HostError::Instantiate {
                model: self.description.model_name.clone(),
                instance: name.into(),
                log: messages,
            });
        }
        Ok(Instance {
            fmu: self,
            name: name.into(),
            component: c,
            log,
            _env: env,
            _callbacks: callbacks,
        })
    }
}

/// One instance of an FMU. Freed (`fmi2FreeInstance`) on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    name: String,
    component: Component,
    log: Box<Mutex<Vec<LogMessage>>>,
    _env: Box<LogEnv>,
    _callbacks: Box<CallbackFunctions>,
}

impl Instance<'_> {
    /// Instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Everything the FMU has logged so far.
    pub fn log(&self) -> Vec<LogMessage> {
        self.log.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    fn check(&self, function: &'static str, status: c_int) -> Result<Status, HostError> {
        let s = Status::from_raw(status);
        match s {
            Status::Ok | Status::Warning => Ok(s),
            _ => Err(HostError::Call {
                function,
                status: s,
                instance: self.name.clone(),
                log: self.log(),
            }),
        }
    }

    /// `fmi2SetDebugLogging`: debug messages on or off, for `categories` (empty: all of them).
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, HostError> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| {
                CString::new(*c).map_err(|_| HostError::Argument {
                    function: "fmi2SetDebugLogging",
                    message: format!("category {c:?} contains NUL"),
                })
            })
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `ptrs.len()` NUL-terminated strings that outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_debug_logging)(
                self.component,
                c_int::from(logging_on),
                ptrs.len(),
                ptrs.as_ptr(),
            )
        };
        self.check("fmi2SetDebugLogging", s)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, HostError> {
        // SAFETY: `component` is a live instance of this FMU (freed only in Drop).
        let s = unsafe {
            (self.fmu.api.setup_experiment)(
                self.component,
                c_int::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                c_int::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi2SetupExperiment", s)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.enter_initialization_mode)(self.component) };
        self.check("fmi2EnterInitializationMode", s)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", s)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.terminate)(self.component) };
        self.check("fmi2Terminate", s)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.reset)(self.component) };
        self.check("fmi2Reset", s)
    }

    fn same_len(function: &'static str, vrs: usize, values: usize) -> Result<(), HostError> {
        if vrs != values {
            return Err(HostError::Argument {
                function,
                message: format!("{vrs} value references but {values} values"),
            });
        }
        Ok(())
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, HostError> {
        Self::same_len("fmi2SetReal", vrs.len(), values.len())?;
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetReal", s)
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> Result<Vec<f64>, HostError> {
        let mut out = vec![0.0; vrs.len()];
        self.get_real_into(vrs, &mut out)?;
        Ok(out)
    }

    /// `fmi2GetReal` into a caller's buffer (no allocation).
    pub fn get_real_into(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<Status, HostError> {
        Self::same_len("fmi2GetReal", vrs.len(), out.len())?;
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.get_real)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetReal", s)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, HostError> {
        Self::same_len("fmi2SetInteger", vrs.len(), values.len())?;
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check("fmi2SetInteger", s)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32]) -> Result<Vec<i32>, HostError> {
        let mut out = vec![0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.get_integer)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        self.check("fmi2GetInteger", s)?;
        Ok(out)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, HostError> {
        Self::same_len("fmi2SetBoolean", vrs.len(), values.len())?;
        let raw: Vec<c_int> = values.iter().map(|&b| c_int::from(b)).collect();
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.set_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        };
        self.check("fmi2SetBoolean", s)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> Result<Vec<bool>, HostError> {
        let mut raw: Vec<c_int> = vec![0; vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements and outlive the call; the component is live.
        let s = unsafe {
            (self.fmu.api.get_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        };
        self.check("fmi2GetBoolean", s)?;
        Ok(raw.into_iter().map(|b| b != 0).collect())
    }

    /// `fmi2DoStep` from communication point `t` over `h` (a new step: `noSetFMUStatePriorToCurrentPoint`
    /// true). Discard, Error and Fatal become errors.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, HostError> {
        // SAFETY: as in `setup_experiment`.
        let s = unsafe { (self.fmu.api.do_step)(self.component, t, h, 1) };
        self.check("fmi2DoStep", s)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed exactly once, here; the logger environment it may call
        // during FreeInstance is still alive (fields drop after this body).
        unsafe { (self.fmu.api.free_instance)(self.component) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uri_percent_encodes() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résumé")),
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9"
        );
    }

    #[test]
    fn description_parses_types_and_defaults() {
        let xml = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{x}">
  <CoSimulation modelIdentifier="M_id"/>
  <ModelVariables>
    <ScalarVariable name="a" valueReference="3" causality="input"><Real unit="kg" start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0"><Integer/></ScalarVariable>
  </ModelVariables>
  <DefaultExperiment stepSize="0.001"/>
</fmiModelDescription>"#;
        let d = ModelDescription::parse(xml, Path::new("m.fmu")).unwrap();
        assert_eq!(d.model_identifier, "M_id");
        assert_eq!(d.guid, "{x}");
        assert_eq!(d.default_step, Some(1e-3));
        assert_eq!(d.variables[0].ty, "Real");
        assert_eq!(d.variables[0].unit.as_deref(), Some("kg"));
        assert_eq!(d.variables[1].causality, "local");
        assert_eq!(d.variables[1].ty, "Integer");
    }
}
