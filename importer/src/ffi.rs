//! The C side of the importer: the FMI 2.0 types the host passes (`fmi2CallbackFunctions`, the component
//! pointer), the function table resolved from the FMU's shared library ([`Api`]), the logger callback and its
//! environment ([`Logger`]), and the safe mirrors of what crosses back: [`Status`] and [`LogMessage`].
//!
//! The FMI 2 logger is C-variadic (`message` is a printf format). Stable Rust cannot define such a function, so
//! the callback handed to the FMU is the C function of `host_logger.c` (compiled by `build.rs`): it formats the
//! message with `vsnprintf` and passes the text to [`log_sink`], which appends it to the instance's log.
use std::ffi::{c_char, c_int, c_void, CStr};
use std::path::Path;
use std::sync::Mutex;

use crate::error::HostError;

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
    pub(crate) fn from_raw(s: c_int) -> Status {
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

/// `fmi2Component`: the FMU's opaque instance pointer.
pub(crate) type Component = *mut c_void;
type Fmi2LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions` (FMI 2.0 §2.1.5).
#[repr(C)]
pub(crate) struct CallbackFunctions {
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
pub(crate) unsafe fn text(p: *const c_char) -> String {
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
    // SAFETY: `ctx` is the `Mutex<Vec<LogMessage>>` boxed in the `Logger` that owns this environment; the
    // instance holding the logger outlives every call of its FMU component (it frees the component first).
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

/// The callbacks of one instance and the log they fill. Everything is boxed, so the pointers handed to the FMU
/// stay valid when the `Logger` moves; it must outlive the component (FMI 2.0 lets the FMU keep the callbacks
/// pointer until `fmi2FreeInstance`).
pub(crate) struct Logger {
    log: Box<Mutex<Vec<LogMessage>>>,
    _env: Box<LogEnv>,
    callbacks: Box<CallbackFunctions>,
}

impl Logger {
    pub(crate) fn new() -> Logger {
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
        Logger {
            log,
            _env: env,
            callbacks,
        }
    }

    /// The `fmi2CallbackFunctions` to pass to `fmi2Instantiate`.
    pub(crate) fn callbacks(&self) -> *const CallbackFunctions {
        &*self.callbacks
    }

    /// Everything logged so far.
    pub(crate) fn messages(&self) -> Vec<LogMessage> {
        self.log.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }
}

/// The FMI 2 functions a Co-Simulation host calls, resolved once per FMU.
pub(crate) struct Api {
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const CallbackFunctions,
        c_int,
        c_int,
    ) -> Component,
    pub free_instance: unsafe extern "C" fn(Component),
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub set_debug_logging:
        unsafe extern "C" fn(Component, c_int, usize, *const *const c_char) -> c_int,
    pub setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> c_int,
    pub enter_initialization_mode: unsafe extern "C" fn(Component) -> c_int,
    pub exit_initialization_mode: unsafe extern "C" fn(Component) -> c_int,
    pub terminate: unsafe extern "C" fn(Component) -> c_int,
    pub reset: unsafe extern "C" fn(Component) -> c_int,
    pub set_real: unsafe extern "C" fn(Component, *const u32, usize, *const f64) -> c_int,
    pub get_real: unsafe extern "C" fn(Component, *const u32, usize, *mut f64) -> c_int,
    pub set_integer: unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    pub get_integer: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    pub set_boolean: unsafe extern "C" fn(Component, *const u32, usize, *const c_int) -> c_int,
    pub get_boolean: unsafe extern "C" fn(Component, *const u32, usize, *mut c_int) -> c_int,
    pub do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> c_int,
    /// Kept last: dropped after the function pointers above are no longer reachable.
    _lib: libloading::Library,
}

impl Api {
    /// Loads the shared library at `path` and resolves every function above.
    pub(crate) fn load(path: &Path) -> Result<Api, HostError> {
        // SAFETY: loading runs the library's initialisers; an FMU binary is code the user chose to run, as in
        // every FMI host. The library stays loaded as long as `Api` lives.
        let lib =
            unsafe { libloading::Library::new(path) }.map_err(|source| HostError::Library {
                path: path.into(),
                source,
            })?;
        macro_rules! sym {
            ($name:literal) => {{
                let missing = |source| HostError::MissingFunction {
                    path: path.into(),
                    function: $name,
                    source,
                };
                let symbol = concat!($name, "\0").as_bytes();
                // SAFETY: the symbol is the FMI 2.0 function of that name; its C signature is the one the
                // field declares (fmi2Functions.h). The pointer is used only while `lib` is loaded.
                *unsafe { lib.get(symbol) }.map_err(missing)?
            }};
        }
        Ok(Api {
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            get_version: sym!("fmi2GetVersion"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            set_real: sym!("fmi2SetReal"),
            get_real: sym!("fmi2GetReal"),
            set_integer: sym!("fmi2SetInteger"),
            get_integer: sym!("fmi2GetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            get_boolean: sym!("fmi2GetBoolean"),
            do_step: sym!("fmi2DoStep"),
            _lib: lib,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The C shim formats the printf message (any length) and hands it to the sink with status and category.
    #[test]
    fn logger_formats_the_message_and_reaches_the_log() {
        let logger = Logger::new();
        // SAFETY: the environment is the logger's own (valid while `logger` lives) and every string is a
        // NUL-terminated literal; the variadic arguments match the format (%d: c_int, %s: C string).
        unsafe {
            let env = (*logger.callbacks()).component_environment;
            biped_cosim_fmi2_logger(
                env,
                c"arm".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"value reference %d: %s".as_ptr(),
                42 as c_int,
                c"unknown".as_ptr(),
            );
            // Longer than any fixed buffer a shim might use: 5000 characters through %s.
            let long = std::ffi::CString::new("x".repeat(5000)).unwrap();
            biped_cosim_fmi2_logger(
                env,
                c"arm".as_ptr(),
                0,
                c"logAll".as_ptr(),
                c"<%s>".as_ptr(),
                long.as_ptr(),
            );
            biped_cosim_fmi2_logger(env, c"arm".as_ptr(), 9, std::ptr::null(), std::ptr::null());
        }
        let log = logger.messages();
        assert_eq!(log.len(), 3, "{log:?}");
        assert_eq!(log[0].status, Status::Error);
        assert_eq!(log[0].category, "logStatusError");
        assert_eq!(log[0].message, "value reference 42: unknown");
        assert_eq!(log[1].message.len(), 5002);
        assert!(log[1].message.starts_with("<x") && log[1].message.ends_with("x>"));
        assert_eq!(log[2].status, Status::Unknown(9));
        assert_eq!(log[2].category, "");
        assert_eq!(log[2].message, "(NULL message)");
    }

    #[test]
    fn status_names_follow_the_standard() {
        let names: Vec<String> = (0..7).map(|s| Status::from_raw(s).name()).collect();
        assert_eq!(
            names,
            [
                "fmi2OK",
                "fmi2Warning",
                "fmi2Discard",
                "fmi2Error",
                "fmi2Fatal",
                "fmi2Pending",
                "unknown status 6"
            ]
        );
    }
}
