//! Everything the FMI 2 and FMI 3 exports share, written once for all models and both standards:
//! - the instance and its state machine (a bitmask of allowed states per function, as in the Reference FMUs);
//! - the call guard [`with_instance`]: state check, logging of calls, `catch_unwind`;
//! - instantiation, the life cycle (initialisation, doStep, terminate, reset), logging through the host's
//!   callback and SetDebugLogging;
//! - get/set by value reference, dispatched by variable type ([`Scalar`]), and the types no model declares;
//! - the FMU state functions (get, set, free, serialized size, serialize, deserialize) over [`SavedState`];
//! - the variable dependencies, the stubs of the functions this FMU does not provide ([`unsupported!`]);
//! - the checked conversion of C arrays and strings into slices and `&str`.
//!
//! `fmi2.rs` and `fmi3.rs` keep only the `extern "C"` signatures, the conversion of their arguments and what
//! differs between the standards; every call into the models (`Session`, `ModelKind`) is made here.
use biped_cosim::cosim::model::{Session, SetPhase};
use biped_cosim::cosim::vars::Causality;
use biped_cosim::cosim::{CosimError, FmiVersion, ModelInfo, ModelKind};
use std::ffi::{c_char, c_void, CStr, CString};
use std::fmt::Display;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

/// FMI status codes (identical values in FMI 2 and FMI 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// States of the union of the FMI 2 and FMI 3 Co-Simulation state machines, as bits.
pub mod st {
    pub const INSTANTIATED: u32 = 1 << 0;
    pub const INITIALIZATION: u32 = 1 << 1;
    /// FMI 2 stepComplete / FMI 3 Step Mode.
    pub const STEP: u32 = 1 << 2;
    /// FMI 3 Event Mode.
    pub const EVENT: u32 = 1 << 3;
    /// FMI 2 stepFailed (a doStep returned Discard).
    pub const STEP_FAILED: u32 = 1 << 4;
    pub const TERMINATED: u32 = 1 << 5;
    pub const FATAL: u32 = 1 << 6;
    /// Every state with a usable instance.
    pub const ALIVE: u32 = INSTANTIATED | INITIALIZATION | STEP | EVENT | STEP_FAILED | TERMINATED;
    pub const ANY: u32 = ALIVE | FATAL;
}

/// The errors of this layer that are not a call sequence or a NULL argument (those are logged as they are
/// found). Each message is what the host's logger receives after the function name.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FmuError {
    #[error("instanceName must be a non-empty string")]
    EmptyInstanceName,
    /// FMI 2 fmi2Instantiate with an fmuType other than fmi2CoSimulation.
    #[error("fmuType {requested} requested, this FMU supports only Co-Simulation (1)")]
    FmuType { requested: i32 },
    /// The GUID / instantiationToken argument (`arg`) is NULL.
    #[error("{arg} = NULL")]
    NullToken { arg: &'static str },
    /// The resource location argument (`arg`) is NULL.
    #[error("{arg} = NULL: the robot data is read from the FMU's resources/")]
    NullResources { arg: &'static str },
    #[error(
        "{} {token:?} matches no model of this binary ({known}): the modelDescription.xml and the binary come from different builds",
        token_name(.version)
    )]
    UnknownToken {
        version: FmiVersion,
        token: String,
        /// Each model of the binary with its token.
        known: String,
    },
    #[error("resource location {location:?}: only local file URIs are supported")]
    RemoteFileUri { location: String },
    #[error("resource location {location:?}: only file URIs are supported")]
    NotFileUri { location: String },
    #[error("empty resource location")]
    EmptyResourceLocation,
    #[error("truncated percent escape at byte {at} of {text:?}")]
    TruncatedEscape { at: usize, text: String },
    #[error("invalid percent escape %{hex} in {text:?}")]
    InvalidEscape {
        hex: String,
        text: String,
        #[source]
        source: std::num::ParseIntError,
    },
    #[error("resource location {text:?} is not UTF-8 after percent-decoding")]
    NotUtf8 {
        text: String,
        #[source]
        source: std::string::FromUtf8Error,
    },
    #[error("serialized FMU state of {len} bytes is too short")]
    StateTooShort { len: usize },
    #[error("serialized FMU state carries an invalid FMI state {bits:#x}")]
    StateBits { bits: u32 },
    /// The models' layer refused: a bad description, missing or invalid robot data, a rejected state.
    #[error("{0}")]
    Model(#[source] CosimError),
}

fn token_name(version: &FmiVersion) -> &'static str {
    match version {
        FmiVersion::Fmi2 => "GUID",
        FmiVersion::Fmi3 => "instantiationToken",
    }
}

/// What the shared logic needs to know of the standard it serves: its version, how it names the arguments
/// that messages mention, and where a discarded step leaves the instance.
pub struct Abi {
    pub version: FmiVersion,
    /// The instantiate argument carrying the model's token: `fmuGUID` / `instantiationToken`.
    pub token_arg: &'static str,
    /// The instantiate argument carrying the resources: `fmuResourceLocation` / `resourcePath`.
    pub resource_arg: &'static str,
    /// The FMU state argument: `FMUstate` / `FMUState`.
    pub state_arg: &'static str,
    /// The function that gives the serialized size: `fmi2SerializedFMUstateSize` / `fmi3SerializedFMUStateSize`.
    pub serialized_size_fn: &'static str,
    /// The state after a doStep that returned Discard: FMI 2 stepFailed; FMI 3 stays in Step Mode.
    pub discarded_step: u32,
}

/// The log categories of the model descriptions, by index into `standard_log_categories()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Discard = 2,
    Fatal = 3,
    Calls = 4,
    Events = 5,
}

impl Category {
    pub const NAMES: [&'static str; 6] = [
        "logStatusError",
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusFatal",
        "logCalls",
        "logEvents",
    ];
    fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }
}

/// `fmi2CallbackLogger`: variadic; the message is always passed as the argument of a `"%s"` format.
pub type Fmi2LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, i32, *const c_char, *const c_char, ...);
/// `fmi3LogMessageCallback`.
pub type Fmi3LogFn = unsafe extern "C" fn(*mut c_void, i32, *const c_char, *const c_char);

/// The host's logging callback with its environment pointer.
#[derive(Clone, Copy)]
pub enum Logger {
    Fmi2 {
        cb: Fmi2LoggerFn,
        env: *mut c_void,
    },
    Fmi3 {
        cb: Option<Fmi3LogFn>,
        env: *mut c_void,
    },
}

fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).expect("interior NULs replaced")
}

impl Logger {
    /// Sends one message to the host.
    pub fn send(&self, instance_name: &CStr, status: Status, category: &str, message: &str) {
        let cat = cstring(category);
        let msg = cstring(message);
        match *self {
            Logger::Fmi2 { cb, env } => {
                // SAFETY: `cb` is the host's fmi2CallbackLogger given at instantiation, called with valid
                // NUL-terminated strings that outlive the call, the componentEnvironment the host passed, and a
                // "%s" format with exactly one string argument, so no format directive of the message is read.
                unsafe {
                    cb(
                        env,
                        instance_name.as_ptr(),
                        status as i32,
                        cat.as_ptr(),
                        c"%s".as_ptr(),
                        msg.as_ptr(),
                    )
                }
            }
            Logger::Fmi3 { cb: Some(cb), env } => {
                // SAFETY: `cb` is the host's fmi3LogMessageCallback given at instantiation, called with the
                // instanceEnvironment the host passed and valid NUL-terminated strings that outlive the call.
                unsafe { cb(env, status as i32, cat.as_ptr(), msg.as_ptr()) }
            }
            Logger::Fmi3 { cb: None, .. } => {}
        }
    }
}

/// Magic number of a live instance (guards against foreign or freed pointers, best effort).
pub const INSTANCE_MAGIC: u64 = 0x4250_4353_494e_5354;
/// Magic number of a live saved FMU state.
pub const STATE_MAGIC: u64 = 0x4250_4353_5354_4154;

/// One FMU instance behind an `fmi2Component` / `fmi3Instance` pointer.
pub struct Instance {
    pub magic: u64,
    pub name: CString,
    pub kind: ModelKind,
    /// The standard the instance was created through.
    pub abi: &'static Abi,
    pub state: u32,
    pub session: Session,
    pub logger: Logger,
    pub logging_on: bool,
    pub categories: [bool; 6],
    /// Status of the last doStep (FMI 2 fmi2GetStatus).
    pub last_step_status: Status,
    /// FMI 3: the importer uses Event Mode.
    pub event_mode_used: bool,
    /// The state right after instantiation, restored by Reset.
    pub initial_state: Vec<u8>,
    /// FMI 3: reused buffer of the flat value references an array get/set expands to (no allocation per call).
    pub flat_vrs: Vec<u32>,
}

/// The arguments of instantiate, converted from C by the export.
pub struct Instantiate<'a> {
    /// The instance name ("" for NULL).
    pub name: &'a str,
    /// Why the export refuses the call whatever the model (FMI 2: an fmuType other than Co-Simulation).
    pub refused: Option<FmuError>,
    pub token: Option<&'a str>,
    pub resources: Option<&'a str>,
    pub logger: Logger,
    pub logging_on: bool,
    pub event_mode_used: bool,
}

/// Instantiate of both standards: the model chosen by the token, its robot data read from the resources. Returns
/// the new instance as the host's pointer, or NULL after logging why.
pub fn instantiate(abi: &'static Abi, fname: &str, args: Instantiate) -> *mut c_void {
    let (name, logger) = (args.name, args.logger);
    match Instance::create(abi, args) {
        Ok(inst) => Box::into_raw(inst) as *mut c_void,
        Err(e) => {
            let n = cstring(if name.is_empty() { "?" } else { name });
            logger.send(
                &n,
                Status::Error,
                Category::Error.name(),
                &format!("{fname}: {e}"),
            );
            std::ptr::null_mut()
        }
    }
}

/// Instantiate for an interface type this FMU does not provide (FMI 3 Model Exchange, Scheduled Execution):
/// logs why and returns NULL.
pub fn refuse_instantiate(logger: Logger, fname: &str) -> *mut c_void {
    logger.send(
        c"?",
        Status::Error,
        Category::Error.name(),
        &format!("{fname}: this FMU supports only Co-Simulation"),
    );
    std::ptr::null_mut()
}

/// FreeInstance of both standards, allowed in every state (also after a panic).
///
/// # Safety
/// As for [`with_instance`]; the host does not use `c` after this call.
pub unsafe fn free_instance(c: *mut c_void, fname: &str) {
    // SAFETY: per this function's contract.
    let s = unsafe { with_instance(c, fname, st::ANY, |_| Status::Ok) };
    if s == Status::Ok as i32 {
        // SAFETY: `c` is a live Box<Instance> from `instantiate` (checked by with_instance); the host does not use
        // it after this call. The magic is cleared first to catch a double free, best effort.
        unsafe {
            (*(c as *mut Instance)).magic = 0;
            drop(Box::from_raw(c as *mut Instance));
        }
    }
}

/// Values converted at a time between the host's type and the model's (see [`Instance::get_converted`]).
pub const CONVERT_CHUNK: usize = 64;

/// The variable types the models declare, each with the session's get and set: the dispatch by type.
pub trait Scalar: Copy + Default {
    fn get(session: &mut Session, vrs: &[u32], out: &mut [Self]) -> Result<(), CosimError>;
    fn set(
        session: &mut Session,
        vrs: &[u32],
        vals: &[Self],
        phase: SetPhase,
    ) -> Result<(), CosimError>;
}

macro_rules! scalar {
    ($($ty:ty: $get:ident, $set:ident;)+) => {$(
        impl Scalar for $ty {
            fn get(session: &mut Session, vrs: &[u32], out: &mut [Self]) -> Result<(), CosimError> {
                session.$get(vrs, out)
            }
            fn set(session: &mut Session, vrs: &[u32], vals: &[Self], phase: SetPhase) -> Result<(), CosimError> {
                session.$set(vrs, vals, phase)
            }
        }
    )+};
}

scalar! {
    f64: get_real, set_real;
    i32: get_integer, set_integer;
    bool: get_boolean, set_boolean;
}

impl Instance {
    fn create(abi: &'static Abi, args: Instantiate) -> Result<Box<Instance>, FmuError> {
        if args.name.is_empty() {
            return Err(FmuError::EmptyInstanceName);
        }
        if let Some(e) = args.refused {
            return Err(e);
        }
        let token = args
            .token
            .ok_or(FmuError::NullToken { arg: abi.token_arg })?;
        let (kind, info) = model_for_token(abi.version, token)?;
        let location = args.resources.ok_or(FmuError::NullResources {
            arg: abi.resource_arg,
        })?;
        let dir = resource_dir(location)?;
        let model = kind
            .instantiate(Arc::new(info), &dir)
            .map_err(FmuError::Model)?;
        let mut inst = Box::new(Instance {
            magic: INSTANCE_MAGIC,
            name: CString::new(args.name).expect("C string has no NUL"),
            kind,
            abi,
            state: st::INSTANTIATED,
            session: Session::new(model),
            logger: args.logger,
            logging_on: args.logging_on,
            categories: [true; 6],
            last_step_status: Status::Ok,
            event_mode_used: args.event_mode_used,
            initial_state: Vec::new(),
            flat_vrs: Vec::new(),
        });
        inst.initial_state = inst.session.save_state();
        inst.log(
            Status::Ok,
            Category::Events,
            &format!("instantiated {} from {}", kind.identifier(), dir.display()),
        );
        Ok(inst)
    }

    /// Logs if the category is enabled: with logging on, every enabled category; with logging off, still the
    /// enabled Warning, Discard, Error and Fatal categories, so a failing call always explains itself, and a
    /// result no real robot could produce is always flagged, unless the host disabled that category with
    /// SetDebugLogging.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let severe = matches!(
            category,
            Category::Error | Category::Fatal | Category::Discard | Category::Warning
        );
        if self.categories[category as usize] && (self.logging_on || severe) {
            self.logger
                .send(&self.name, status, category.name(), message);
        }
    }

    /// Logs an error of `fname`, moves to Terminated and returns Error.
    pub fn error(&mut self, fname: &str, message: impl Display) -> Status {
        self.log(
            Status::Error,
            Category::Error,
            &format!("{fname}: {message}"),
        );
        self.state = st::TERMINATED;
        Status::Error
    }

    /// Ok, or the error logged as of `fname`.
    fn status(&mut self, fname: &str, r: Result<(), impl Display>) -> Status {
        match r {
            Ok(()) => Status::Ok,
            Err(e) => self.error(fname, e),
        }
    }

    /// An unsupported function: Error with a log message.
    pub fn unsupported(&mut self, fname: &str, why: &str) -> Status {
        self.error(fname, format_args!("not supported by this FMU ({why})"))
    }

    /// Checks the state machine.
    fn allowed(&mut self, fname: &str, mask: u32) -> Result<(), Status> {
        if self.state & mask == 0 {
            if self.state == st::FATAL {
                return Err(Status::Fatal);
            }
            return Err(self.error(
                fname,
                format_args!(
                    "Illegal call sequence (instance is {}).",
                    state_name(self.state)
                ),
            ));
        }
        Ok(())
    }

    /// SetDebugLogging of both standards.
    pub fn set_debug_logging(&mut self, fname: &str, on: bool, categories: &[&str]) -> Status {
        if categories.is_empty() {
            self.logging_on = on;
            self.categories = [on; 6];
            return Status::Ok;
        }
        // Only the listed categories change; switching one on switches logging on.
        self.logging_on |= on;
        for c in categories {
            match Category::NAMES.iter().position(|n| n == c) {
                Some(i) => self.categories[i] = on,
                None => {
                    return self.error(
                        fname,
                        format_args!(
                            "unknown log category {c:?}; declared: {}",
                            Category::NAMES.join(", ")
                        ),
                    );
                }
            }
        }
        Status::Ok
    }

    // ---------------------------------------------------------------- life cycle

    /// The experiment's start time (FMI 2 SetupExperiment, FMI 3 EnterInitializationMode), checked.
    pub fn setup_experiment(&mut self, fname: &str, start: f64, stop: Option<f64>) -> Status {
        if !start.is_finite() {
            return self.error(fname, format_args!("startTime = {start} is not finite"));
        }
        if let Some(stop) = stop.filter(|t| t.is_nan() || *t < start) {
            return self.error(
                fname,
                format_args!("stopTime = {stop} s is before startTime = {start} s"),
            );
        }
        self.session.set_start_time(start);
        Status::Ok
    }

    pub fn enter_initialization(&mut self) -> Status {
        self.state = st::INITIALIZATION;
        Status::Ok
    }

    /// The model's warnings since the last call, logged as `logStatusWarning` (the call's status stays Ok).
    fn log_model_warnings(&mut self, fname: &str) {
        for w in self.session.model.take_warnings() {
            self.log(Status::Warning, Category::Warning, &format!("{fname}: {w}"));
        }
    }

    /// ExitInitializationMode: the model initialises; then Event Mode if the importer uses it, else Step Mode.
    pub fn exit_initialization(&mut self, fname: &str) -> Status {
        match self.session.initialize() {
            Ok(()) => {
                self.log_model_warnings(fname);
                self.state = if self.event_mode_used {
                    st::EVENT
                } else {
                    st::STEP
                };
                Status::Ok
            }
            Err(e) => self.error(fname, e),
        }
    }

    /// FMI 3 EnterEventMode: only for an importer that declared it uses Event Mode.
    pub fn enter_event_mode(&mut self, fname: &str) -> Status {
        if !self.event_mode_used {
            return self.error(
                fname,
                "Illegal call sequence: the instance was created with eventModeUsed = false",
            );
        }
        self.state = st::EVENT;
        Status::Ok
    }

    pub fn enter_step_mode(&mut self) -> Status {
        self.state = st::STEP;
        Status::Ok
    }

    pub fn terminate(&mut self) -> Status {
        self.state = st::TERMINATED;
        Status::Ok
    }

    /// Reset of both standards: back to the state after instantiation.
    pub fn reset(&mut self, fname: &str) -> Status {
        let init = std::mem::take(&mut self.initial_state);
        let r = self.session.load_state(&init);
        self.initial_state = init;
        match r {
            Ok(()) => {
                self.state = st::INSTANTIATED;
                self.last_step_status = Status::Ok;
                Status::Ok
            }
            Err(e) => self.error(fname, e),
        }
    }

    /// doStep from `t` over `h`: Ok, Discard (logged, the model stopped at its last successful time) or Error.
    pub fn do_step(&mut self, fname: &str, t: f64, h: f64) -> Status {
        if let Err(e) = self.session.check_step(t, h) {
            return self.error(fname, e);
        }
        let s = match self.session.do_step(t, h) {
            Ok(_) => {
                self.log_model_warnings(fname);
                if self.logging_on && self.categories[Category::Events as usize] {
                    if let Some(d) = self.session.model.step_diagnostics() {
                        self.log(Status::Ok, Category::Events, &format!("{fname}: {d}"));
                    }
                }
                Status::Ok
            }
            Err(CosimError::StepFailed {
                last_successful_time,
                reason,
                ..
            }) => {
                self.log(Status::Discard, Category::Discard, &format!("{fname}: step from {t} s with h = {h} s discarded at {last_successful_time} s: {reason}"));
                self.state = self.abi.discarded_step;
                Status::Discard
            }
            Err(e) => self.error(fname, e),
        };
        self.last_step_status = s;
        s
    }

    /// End time of the last successful (sub-)step.
    pub fn last_successful_time(&self) -> f64 {
        self.session.last_successful_time
    }

    // ---------------------------------------------------------------- get / set

    fn phase(&self) -> SetPhase {
        match self.state {
            st::INSTANTIATED => SetPhase::Instantiated,
            st::INITIALIZATION => SetPhase::Initialization,
            _ => SetPhase::Stepping,
        }
    }

    /// Get by value reference (outputs recomputed first when inputs changed).
    pub fn get<T: Scalar>(&mut self, fname: &str, vrs: &[u32], out: &mut [T]) -> Status {
        let r = T::get(&mut self.session, vrs, out);
        self.status(fname, r)
    }

    /// Set by value reference, with the causality, variability and range rules of the current phase; a rejected
    /// call changes nothing.
    pub fn set<T: Scalar>(&mut self, fname: &str, vrs: &[u32], vals: &[T]) -> Status {
        let phase = self.phase();
        let r = T::set(&mut self.session, vrs, vals, phase);
        self.status(fname, r)
    }

    /// FMI 3 value references as the session's flat ones: a scalar is itself, an array its elements (consecutive
    /// from its value reference). `Ok(None)`: `vrs` are flat already (scalars only); `Ok(Some(buffer))`: the
    /// expansion, in the instance's reused buffer (give it back with [`Instance::give_back`]). Checks that
    /// `n_values` is the number of values the value references denote.
    fn fmi3_flat(
        &mut self,
        fname: &str,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<Option<Vec<u32>>, Status> {
        let counted = {
            let info = self.session.model.info();
            let mut total = 0usize;
            let mut arrays = false;
            let mut element = None;
            for &vr in vrs {
                match info.fmi3_len(vr) {
                    Some(n) => {
                        total += n;
                        arrays |= n != 1;
                    }
                    None => match info.var(vr).and_then(|v| v.array.as_ref()) {
                        Some(a) => {
                            element = Some(format!(
                                "value reference {vr} is no FMI 3 variable: it is element {} of the array {} (value reference {})",
                                a.element + 1,
                                a.name,
                                vr - a.element as u32
                            ));
                            break;
                        }
                        // unknown: the session names it
                        None => total += 1,
                    },
                }
            }
            element.map_or(Ok((total, arrays)), Err)
        };
        let (total, arrays) = match counted {
            Ok(c) => c,
            Err(msg) => return Err(self.error(fname, msg)),
        };
        if total != n_values {
            return Err(self.error(
                fname,
                format_args!(
                    "nValues = {n_values}, the {} value references denote {total} values (an array counts its elements)",
                    vrs.len()
                ),
            ));
        }
        if !arrays {
            return Ok(None);
        }
        let mut flat = std::mem::take(&mut self.flat_vrs);
        flat.clear();
        let info = self.session.model.info();
        for &vr in vrs {
            let n = info.fmi3_len(vr).unwrap_or(1) as u32;
            flat.extend(vr..vr + n);
        }
        Ok(Some(flat))
    }

    fn give_back(&mut self, flat: Option<Vec<u32>>) {
        if let Some(f) = flat {
            self.flat_vrs = f;
        }
    }

    /// FMI 3 get: an array's value reference yields its N values (`out` has one value per element).
    pub fn get_fmi3<T: Scalar>(&mut self, fname: &str, vrs: &[u32], out: &mut [T]) -> Status {
        let flat = match self.fmi3_flat(fname, vrs, out.len()) {
            Ok(f) => f,
            Err(s) => return s,
        };
        let r = T::get(&mut self.session, flat.as_deref().unwrap_or(vrs), out);
        self.give_back(flat);
        self.status(fname, r)
    }

    /// FMI 3 set: an array's value reference takes its N values; a rejected call changes nothing.
    pub fn set_fmi3<T: Scalar>(&mut self, fname: &str, vrs: &[u32], vals: &[T]) -> Status {
        let flat = match self.fmi3_flat(fname, vrs, vals.len()) {
            Ok(f) => f,
            Err(s) => return s,
        };
        let phase = self.phase();
        let r = T::set(
            &mut self.session,
            flat.as_deref().unwrap_or(vrs),
            vals,
            phase,
        );
        self.give_back(flat);
        self.status(fname, r)
    }

    /// FMI 3 fmi3GetVariableDependencies of `vr`: `(element of the output, independent, element of it)`
    /// (1-based elements, 0 for scalars); `None`: no information. Error for a variable that is no FMI 3 output.
    pub fn fmi3_output_dependencies(
        &mut self,
        fname: &str,
        vr: u32,
    ) -> Result<Option<Vec<biped_cosim::cosim::vars::Fmi3Dependency>>, Status> {
        let info = self.session.info();
        match (info.fmi3_len(vr), info.var(vr)) {
            (Some(_), Some(v)) if v.causality == Causality::Output => {
                Ok(info.fmi3_dependencies(vr))
            }
            (Some(_), Some(v)) => Err(self.error(
                fname,
                format_args!(
                    "{} (vr {vr}) is not an output: dependencies are declared for outputs only",
                    v.array
                        .as_ref()
                        .map_or(v.name.as_str(), |a| a.name.as_str())
                ),
            )),
            _ => Err(self.error(
                fname,
                format_args!("unknown value reference {vr} (no FMI 3 variable of this model)"),
            )),
        }
    }

    /// Get into the host's array of another type (FMI 2 `fmi2Boolean` is an int): converted through a buffer on
    /// the stack, [`CONVERT_CHUNK`] values at a time (no allocation per call).
    pub fn get_converted<T: Scalar, U>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        out: &mut [U],
        conv: impl Fn(T) -> U,
    ) -> Status {
        let mut tmp = [T::default(); CONVERT_CHUNK];
        for (v, o) in vrs.chunks(CONVERT_CHUNK).zip(out.chunks_mut(CONVERT_CHUNK)) {
            let s = self.get(fname, v, &mut tmp[..v.len()]);
            if s != Status::Ok {
                return s;
            }
            for (o, t) in o.iter_mut().zip(&tmp) {
                *o = conv(*t);
            }
        }
        Status::Ok
    }

    /// Set from the host's array of another type; all values are converted first (on the stack up to
    /// [`CONVERT_CHUNK`] values), so a rejected call still changes nothing.
    pub fn set_converted<T: Scalar, U>(
        &mut self,
        fname: &str,
        vrs: &[u32],
        vals: &[U],
        conv: impl Fn(&U) -> T,
    ) -> Status {
        if vals.len() <= CONVERT_CHUNK {
            let mut tmp = [T::default(); CONVERT_CHUNK];
            for (t, v) in tmp.iter_mut().zip(vals) {
                *t = conv(v);
            }
            self.set(fname, vrs, &tmp[..vals.len()])
        } else {
            let tmp: Vec<T> = vals.iter().map(conv).collect();
            self.set(fname, vrs, &tmp)
        }
    }

    /// Get/set of a type the models declare no variable of: Ok for zero value references, else Error.
    pub fn no_variables_of_type(&mut self, fname: &str, vrs: &[u32], type_name: &str) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(vr) => self.error(
                fname,
                format_args!(
                    "value reference {vr} is not a {type_name} variable (this model declares none)"
                ),
            ),
        }
    }

    /// The inputs an output depends on directly (`None`: on none), or Error for a variable that is no output.
    pub fn output_dependencies(
        &mut self,
        fname: &str,
        vr: u32,
    ) -> Result<Option<Vec<u32>>, Status> {
        let info = self.session.info();
        match info.var(vr) {
            None => Err(self.error(
                fname,
                format_args!(
                    "unknown value reference {vr} (the model declares 0..={})",
                    info.max_vr()
                ),
            )),
            Some(v) if v.causality == Causality::Output => Ok(v.depends_on.clone()),
            Some(v) => Err(self.error(
                fname,
                format_args!(
                    "{} (vr {vr}) is not an output: dependencies are declared for outputs only",
                    v.name
                ),
            )),
        }
    }

    // ---------------------------------------------------------------- FMU state

    fn saved_state(&self) -> SavedState {
        SavedState {
            magic: STATE_MAGIC,
            fmi_state: self.state,
            bytes: self.session.save_state(),
        }
    }

    /// GetFMUState: a new state in the host's variable, or the one it holds overwritten.
    pub fn get_fmu_state(&mut self, fname: &str, slot: Option<StateSlot>) -> Status {
        let arg = self.abi.state_arg;
        let Some(mut slot) = slot else {
            return self.error(fname, format_args!("{arg} = NULL"));
        };
        let state = self.saved_state();
        match slot.held() {
            Ok(None) => slot.put(state),
            Ok(Some(old)) => *old = state,
            Err(Foreign) => {
                return self.error(
                    fname,
                    format_args!("*{arg} is not an FMU state of this FMU"),
                )
            }
        }
        Status::Ok
    }

    /// SetFMUState: the model and the FMI state as saved.
    pub fn set_fmu_state(&mut self, fname: &str, state: Option<&SavedState>) -> Status {
        let Some(s) = state else {
            return self.not_a_state(fname);
        };
        match self.session.load_state(&s.bytes) {
            Ok(()) => {
                self.state = s.fmi_state;
                Status::Ok
            }
            Err(e) => self.error(fname, e),
        }
    }

    /// FreeFMUState: frees the state the host's variable holds (none: nothing to do) and sets it to NULL.
    pub fn free_fmu_state(&mut self, fname: &str, slot: Option<StateSlot>) -> Status {
        let arg = self.abi.state_arg;
        match slot.map(|mut s| s.free()) {
            None => self.error(fname, format_args!("{arg} = NULL")),
            Some(Ok(())) => Status::Ok,
            Some(Err(Foreign)) => self.error(
                fname,
                format_args!("*{arg} is not an FMU state of this FMU"),
            ),
        }
    }

    fn not_a_state(&mut self, fname: &str) -> Status {
        let arg = self.abi.state_arg;
        self.error(
            fname,
            format_args!("{arg} is NULL or not an FMU state of this FMU"),
        )
    }

    /// SerializedFMUStateSize.
    pub fn serialized_size(
        &mut self,
        fname: &str,
        state: Option<&SavedState>,
        size: Option<&mut usize>,
    ) -> Status {
        let Some(s) = state else {
            return self.not_a_state(fname);
        };
        let Some(out) = size else {
            return self.error(fname, "size = NULL");
        };
        *out = s.serialize().len();
        Status::Ok
    }

    /// SerializeFMUState into the host's buffer of `size` bytes (`None`: NULL).
    pub fn serialize_fmu_state(
        &mut self,
        fname: &str,
        state: Option<&SavedState>,
        buffer: Option<&mut [u8]>,
        size: usize,
    ) -> Status {
        let Some(s) = state else {
            return self.not_a_state(fname);
        };
        let bytes = s.serialize();
        if size != bytes.len() {
            let size_fn = self.abi.serialized_size_fn;
            return self.error(
                fname,
                format_args!(
                    "size {size} bytes, the state needs {} ({size_fn})",
                    bytes.len()
                ),
            );
        }
        let Some(out) = buffer else {
            return self.error(fname, "serializedState = NULL");
        };
        out.copy_from_slice(&bytes);
        Status::Ok
    }

    /// DeserializeFMUState: the bytes checked against this model and its robot data, then a new state in the
    /// host's variable or the one it holds overwritten.
    pub fn deserialize_fmu_state(
        &mut self,
        fname: &str,
        bytes: Option<&[u8]>,
        slot: Option<StateSlot>,
    ) -> Status {
        let arg = self.abi.state_arg;
        let Some(bytes) = bytes else {
            return self.error(fname, "serializedState = NULL");
        };
        let Some(mut slot) = slot else {
            return self.error(fname, format_args!("{arg} = NULL"));
        };
        let s = match SavedState::deserialize(bytes) {
            Ok(s) => s,
            Err(e) => return self.error(fname, e),
        };
        if let Err(e) = self.session.validate_state(&s.bytes) {
            return self.error(fname, e);
        }
        match slot.held() {
            Ok(None) => slot.put(s),
            Ok(Some(old)) => *old = s,
            Err(Foreign) => {
                return self.error(
                    fname,
                    format_args!("*{arg} is not an FMU state of this FMU"),
                )
            }
        }
        Status::Ok
    }
}

/// A saved FMU state behind an `fmi2FMUstate` / `fmi3FMUState` pointer: the FMI state bit and the session bytes.
pub struct SavedState {
    pub magic: u64,
    pub fmi_state: u32,
    pub bytes: Vec<u8>,
}

impl SavedState {
    /// The serialised form: FMI state (u32 LE) followed by the session bytes.
    pub fn serialize(&self) -> Vec<u8> {
        let mut v = Vec::with_capacity(4 + self.bytes.len());
        v.extend_from_slice(&self.fmi_state.to_le_bytes());
        v.extend_from_slice(&self.bytes);
        v
    }
    /// Inverse of [`SavedState::serialize`]; checks only the framing (the content is checked when set).
    pub fn deserialize(b: &[u8]) -> Result<Self, FmuError> {
        if b.len() < 4 {
            return Err(FmuError::StateTooShort { len: b.len() });
        }
        let fmi_state = u32::from_le_bytes(b[..4].try_into().expect("4 bytes"));
        if fmi_state.count_ones() != 1 || fmi_state & st::ALIVE == 0 {
            return Err(FmuError::StateBits { bits: fmi_state });
        }
        Ok(SavedState {
            magic: STATE_MAGIC,
            fmi_state,
            bytes: b[4..].to_vec(),
        })
    }
}

/// A saved state pointer as a reference, checked for this library's magic number.
///
/// # Safety
/// `s` must be NULL or a pointer produced by this library's get/deserialize state functions, not yet freed.
pub unsafe fn saved<'a>(s: *mut c_void) -> Option<&'a mut SavedState> {
    // SAFETY: per this function's contract.
    let r = unsafe { (s as *mut SavedState).as_mut()? };
    (r.magic == STATE_MAGIC).then_some(r)
}

/// The host's `fmi2FMUstate` / `fmi3FMUState` variable, which GetFMUState and DeserializeFMUState fill and
/// FreeFMUState clears.
pub struct StateSlot<'a>(&'a mut *mut c_void);

/// A non-NULL pointer that is not a live state of this library.
struct Foreign;

impl StateSlot<'_> {
    /// The host's variable, `None` for NULL.
    ///
    /// # Safety
    /// `p` must be NULL or point to the host's state variable, valid for the call, holding NULL or a pointer
    /// produced by this library's get/deserialize state functions and not yet freed (the FMI contract).
    pub unsafe fn new(p: *mut *mut c_void) -> Option<Self> {
        // SAFETY: per this function's contract.
        unsafe { p.as_mut() }.map(StateSlot)
    }

    /// The state the variable holds (`None`: NULL).
    fn held(&mut self) -> Result<Option<&mut SavedState>, Foreign> {
        if self.0.is_null() {
            return Ok(None);
        }
        // SAFETY: a non-NULL variable holds a state of this library (contract of `new`); the magic is checked.
        unsafe { saved(*self.0) }.map(Some).ok_or(Foreign)
    }

    /// Stores a new state in the variable (which holds NULL).
    fn put(&mut self, s: SavedState) {
        *self.0 = Box::into_raw(Box::new(s)) as *mut c_void;
    }

    /// Frees the state the variable holds, if any, and sets it to NULL.
    fn free(&mut self) -> Result<(), Foreign> {
        let Some(s) = self.held()? else {
            return Ok(());
        };
        // The magic is cleared first to catch a double free, best effort.
        s.magic = 0;
        // SAFETY: the variable holds a live state of this library (checked by `held`), made by Box::into_raw in
        // `put`; it is freed once, as the variable is set to NULL.
        drop(unsafe { Box::from_raw(*self.0 as *mut SavedState) });
        *self.0 = std::ptr::null_mut();
        Ok(())
    }
}

/// Human-readable state name for messages.
pub fn state_name(s: u32) -> &'static str {
    match s {
        st::INSTANTIATED => "instantiated",
        st::INITIALIZATION => "in initialization mode",
        st::STEP => "between steps",
        st::EVENT => "in event mode",
        st::STEP_FAILED => "after a failed step",
        st::TERMINATED => "terminated",
        st::FATAL => "in a fatal error",
        _ => "in an unknown state",
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// Arrays in a logged call show this many elements, then "… (N more)".
pub const LOG_LIST_MAX: usize = 8;

/// `[a, b, c, … (N more)]`: the first [`LOG_LIST_MAX`] elements of `xs`.
pub fn write_list<T: Display>(out: &mut String, xs: &[T]) {
    use std::fmt::Write;
    out.push('[');
    for (i, x) in xs.iter().take(LOG_LIST_MAX).enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        let _ = write!(out, "{x}");
    }
    if xs.len() > LOG_LIST_MAX {
        let _ = write!(out, ", … ({} more)", xs.len() - LOG_LIST_MAX);
    }
    out.push(']');
}

/// The arguments of a call as the logCalls message shows them: `fname(name = value, …)`. Built only when
/// logCalls is enabled: the closures that fill it are not called otherwise.
pub struct CallLog {
    text: String,
    args: usize,
}

impl CallLog {
    fn sep(&mut self, name: &str) {
        if self.args > 0 {
            self.text.push_str(", ");
        }
        self.args += 1;
        self.text.push_str(name);
        self.text.push_str(" = ");
    }
    /// A scalar argument.
    pub fn arg(&mut self, name: &str, value: impl Display) -> &mut Self {
        use std::fmt::Write;
        self.sep(name);
        let _ = write!(self.text, "{value}");
        self
    }
    /// An argument of any other type (pointers as addresses).
    pub fn debug(&mut self, name: &str, value: impl std::fmt::Debug) -> &mut Self {
        self.arg(name, format_args!("{value:?}"))
    }
    /// An array argument (`None`: NULL), truncated to [`LOG_LIST_MAX`] elements.
    pub fn list<T: Display>(&mut self, name: &str, xs: Option<&[T]>) -> &mut Self {
        self.sep(name);
        match xs {
            Some(xs) => write_list(&mut self.text, xs),
            None => self.text.push_str("NULL"),
        }
        self
    }
    /// A string argument (`None`: NULL or not UTF-8).
    pub fn string(&mut self, name: &str, s: Option<&str>) -> &mut Self {
        match s {
            Some(s) => self.arg(name, format_args!("{s:?}")),
            None => self.arg(name, "NULL"),
        }
    }
}

impl Instance {
    /// Whether logCalls messages reach the host.
    pub fn calls_logged(&self) -> bool {
        self.logging_on && self.categories[Category::Calls as usize]
    }

    /// logCalls: the values a get function returns (formatted only when logCalls is enabled).
    pub fn log_returned<T: Display>(&self, fname: &str, status: Status, values: &[T]) {
        if self.calls_logged() {
            let mut m = format!("{fname} returned {status:?}, values = ");
            write_list(&mut m, values);
            self.log(Status::Ok, Category::Calls, &m);
        }
    }
}

/// [`with_call`] of a function whose only argument is the instance.
///
/// # Safety
/// As for [`with_call`].
pub unsafe fn with_instance(
    c: *mut c_void,
    fname: &str,
    mask: u32,
    f: impl FnOnce(&mut Instance) -> Status,
) -> i32 {
    // SAFETY: per this function's contract.
    unsafe { with_call(c, fname, mask, |_| {}, f) }
}

/// Runs `f` on the instance behind `c` if the state machine allows `fname`, inside `catch_unwind`:
/// a panic becomes Fatal with a log message and the instance only accepts being freed afterwards. With logCalls
/// enabled, the call is logged first with the arguments `args` writes (not called otherwise).
///
/// # Safety
/// `c` must be NULL or a pointer returned by this library's instantiate and not yet freed, not used
/// concurrently by another thread (the FMI standard's contract for the importer).
pub unsafe fn with_call(
    c: *mut c_void,
    fname: &str,
    mask: u32,
    args: impl FnOnce(&mut CallLog),
    f: impl FnOnce(&mut Instance) -> Status,
) -> i32 {
    if c.is_null() {
        return Status::Error as i32;
    }
    // SAFETY: per this function's contract `c` points to a live `Instance` created by Box::into_raw in
    // instantiate, and no other reference to it exists during this call.
    let inst = unsafe { &mut *(c as *mut Instance) };
    if inst.magic != INSTANCE_MAGIC {
        return Status::Error as i32;
    }
    let r = catch_unwind(AssertUnwindSafe(|| {
        if inst.calls_logged() {
            let mut call = CallLog {
                text: format!("{fname}("),
                args: 0,
            };
            args(&mut call);
            call.text.push(')');
            inst.log(Status::Ok, Category::Calls, &call.text);
        }
        inst.allowed(fname, mask)?;
        Ok::<Status, Status>(f(inst))
    }));
    match r {
        Ok(Ok(s)) | Ok(Err(s)) => s as i32,
        Err(p) => {
            inst.state = st::FATAL;
            let msg = format!(
                "{fname}: internal error (panic): {}",
                panic_message(p.as_ref())
            );
            // The logger itself is host code; a second panic cannot come from it.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                inst.log(Status::Fatal, Category::Fatal, &msg)
            }));
            Status::Fatal as i32
        }
    }
}

/// Runs `f` inside `catch_unwind` where no instance exists yet (instantiate); a panic yields `fallback`.
pub fn guarded<T>(fallback: T, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// Declares exported functions this FMU does not provide: each logs `why` ("not supported by this FMU (why)"),
/// returns Error and moves the instance to Terminated; no argument is read. The first argument, the instance,
/// is implicit; the others are listed with their C types.
macro_rules! unsupported {
    ($why:expr; $($fname:ident($($arg:ident: $ty:ty),*);)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $fname(instance: *mut std::ffi::c_void, $($arg: $ty),*) -> i32 {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_call`; no argument is dereferenced (pointers are logged as addresses).
            unsafe {
                $crate::core::with_call(
                    instance,
                    F,
                    $crate::core::st::ALIVE,
                    |_log| {
                        $(_log.debug(stringify!($arg), $arg);)*
                    },
                    |inst| inst.unsupported(F, $why),
                )
            }
        }
    )+};
}
pub(crate) use unsupported;

/// Declares exported get/set functions of types the models declare no variable of (see
/// [`Instance::no_variables_of_type`]): `fname(type name, allowed states, the arguments after the value
/// references…)`. `$null` is the message for NULL value references with a non-zero count.
macro_rules! absent_type {
    ($null:literal; $($fname:ident($type_name:literal, $mask:expr $(, $arg:ident: $ty:ty)*);)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $fname(
            instance: *mut std::ffi::c_void,
            valueReferences: *const u32,
            nValueReferences: usize,
            $($arg: $ty),*
        ) -> i32 {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_call`; the value references are read as `nValueReferences` elements (FMI
            // contract), the values are never touched (logged as addresses).
            unsafe {
                $crate::core::with_call(
                    instance,
                    F,
                    $mask,
                    |log| {
                        log.list("valueReferences", $crate::core::slice(valueReferences, nValueReferences))
                            .arg("nValueReferences", nValueReferences);
                        $(log.debug(stringify!($arg), $arg);)*
                    },
                    |inst| match $crate::core::slice(valueReferences, nValueReferences) {
                        Some(vrs) => inst.no_variables_of_type(F, vrs, $type_name),
                        None => inst.error(F, $null),
                    },
                )
            }
        }
    )+};
}
pub(crate) use absent_type;

/// A C array as a slice: `None` for NULL with `n > 0`.
///
/// # Safety
/// If not NULL, `p` must point to `n` valid, initialised elements that outlive `'a` and are not mutated.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() {
        return None;
    }
    // SAFETY: per this function's contract.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable C array as a slice: `None` for NULL with `n > 0`.
///
/// # Safety
/// If not NULL, `p` must point to `n` writable elements that outlive `'a`, aliased by nothing else.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() {
        return None;
    }
    // SAFETY: per this function's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string, or `None` for NULL or invalid UTF-8.
///
/// # Safety
/// If not NULL, `p` must point to a NUL-terminated string valid for the call.
pub unsafe fn string<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: per this function's contract.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// The `categories` argument of SetDebugLogging: `n` C strings.
///
/// # Safety
/// If not NULL, `p` must point to `n` pointers, each NULL or to a NUL-terminated string valid for the call.
pub unsafe fn categories<'a>(
    p: *const *const c_char,
    n: usize,
) -> Result<Vec<&'a str>, &'static str> {
    // SAFETY: per this function's contract.
    let ptrs = unsafe { slice(p, n) }.ok_or("categories = NULL with nCategories > 0")?;
    ptrs.iter()
        // SAFETY: per this function's contract.
        .map(|p| unsafe { string(*p) }.ok_or("a category is NULL or not UTF-8"))
        .collect()
}

/// The resource directory from an FMI 2 `fmuResourceLocation` URI (`file:/…`, `file:///…`, percent-encoded)
/// or an FMI 3 `resourcePath` (a native path; a `file:` URI is accepted too).
pub fn resource_dir(s: &str) -> Result<std::path::PathBuf, FmuError> {
    let path = if let Some(rest) = s.strip_prefix("file://") {
        // file:///abs/path or file://localhost/abs/path
        let rest = rest.strip_prefix("localhost").unwrap_or(rest);
        if !rest.starts_with('/') {
            return Err(FmuError::RemoteFileUri { location: s.into() });
        }
        percent_decode(rest)?
    } else if let Some(rest) = s.strip_prefix("file:") {
        percent_decode(rest)?
    } else if s.contains("://") {
        return Err(FmuError::NotFileUri { location: s.into() });
    } else {
        s.to_string()
    };
    if path.is_empty() {
        return Err(FmuError::EmptyResourceLocation);
    }
    Ok(std::path::PathBuf::from(path))
}

fn percent_decode(s: &str) -> Result<String, FmuError> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .ok_or_else(|| FmuError::TruncatedEscape {
                    at: i,
                    text: s.into(),
                })?;
            out.push(
                u8::from_str_radix(hex, 16).map_err(|source| FmuError::InvalidEscape {
                    hex: hex.into(),
                    text: s.into(),
                    source,
                })?,
            );
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|source| FmuError::NotUtf8 {
        text: s.into(),
        source,
    })
}

/// Chooses the model whose token equals `token` for this standard.
pub fn model_for_token(
    version: FmiVersion,
    token: &str,
) -> Result<(ModelKind, ModelInfo), FmuError> {
    let mut known = Vec::new();
    for kind in ModelKind::registered() {
        let info = kind.info();
        let t = biped_cosim::cosim::xml::token(&info, version).map_err(FmuError::Model)?;
        if t == token {
            return Ok((kind, info));
        }
        known.push(format!("{} {t}", kind.identifier()));
    }
    Err(FmuError::UnknownToken {
        version,
        token: token.into(),
        known: known.join(", "),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_uris_decode() {
        assert_eq!(
            resource_dir("file:///tmp/a%20b/resources").unwrap(),
            std::path::PathBuf::from("/tmp/a b/resources")
        );
        assert_eq!(
            resource_dir("file:/tmp/x/resources/").unwrap(),
            std::path::PathBuf::from("/tmp/x/resources/")
        );
        assert_eq!(
            resource_dir("file://localhost/tmp/x").unwrap(),
            std::path::PathBuf::from("/tmp/x")
        );
        assert_eq!(
            resource_dir("/tmp/x/").unwrap(),
            std::path::PathBuf::from("/tmp/x/")
        );
        assert!(resource_dir("http://example.org/r").is_err());
        assert!(resource_dir("file:///tmp/%zz").is_err());
    }
}
