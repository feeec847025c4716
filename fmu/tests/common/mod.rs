//! Helpers of the in-process host tests: a resources directory, loggers that record what the FMU says, tokens.
#![allow(dead_code)]
use biped_cosim::cosim::{xml, FmiVersion, ModelKind};
use biped_cosim_fmu::fmi2::fmi2CallbackFunctions;
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// FMI status codes as the C functions return them.
pub const OK: i32 = 0;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;
pub const FATAL: i32 = 4;

/// A fresh `resources/` directory with both robot TOMLs, as an FMU's would be, inside a temporary directory of
/// its own (siblings such as `res.parent().join("bad")` go there too); both are removed when the guard drops, so
/// keep it alive until the instance is created (the FMU reads its resources at instantiation).
pub struct Resources {
    _dir: tempfile::TempDir,
    path: PathBuf,
}

impl std::ops::Deref for Resources {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for Resources {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

pub fn resources() -> Resources {
    let dir = tempfile::Builder::new()
        .prefix("biped-cosim-fmu-test-")
        .tempdir()
        .unwrap();
    let path = dir.path().join("resources");
    std::fs::create_dir_all(&path).unwrap();
    for k in ModelKind::ALL {
        k.write_resources(&path).unwrap();
    }
    Resources { _dir: dir, path }
}

/// `file:///…/resources` URI of a directory (percent-encodes spaces only; test paths have no other specials).
pub fn uri(dir: &std::path::Path) -> CString {
    CString::new(format!(
        "file://{}",
        dir.display().to_string().replace(' ', "%20")
    ))
    .unwrap()
}

pub fn token(kind: ModelKind, v: FmiVersion) -> CString {
    CString::new(xml::token(&kind.info(), v).unwrap()).unwrap()
}

/// Messages received by a logger: "status|category|message".
pub type Log = Mutex<Vec<String>>;

/// The FMI 2 logger is variadic; Rust cannot define a C-variadic function on stable, so the tests define
/// the fixed-argument form with the single "%s" argument the FMU passes and call it through the variadic
/// type. On x86-64 System V both have the same register assignment for these integer/pointer arguments
/// (the callee ignores %al), which is what a C host's variadic logger would see too.
unsafe extern "C" fn fmi2_logger_fixed(
    env: *mut c_void,
    _name: *const c_char,
    status: i32,
    category: *const c_char,
    fmt: *const c_char,
    arg: *const c_char,
) {
    // SAFETY: env is the &Log the test passed as componentEnvironment; strings are valid for the call.
    unsafe {
        let log = &*(env as *const Log);
        let fmt = CStr::from_ptr(fmt).to_str().unwrap();
        assert_eq!(
            fmt, "%s",
            "the FMU must pass its message as the argument of a \"%s\" format"
        );
        let msg = CStr::from_ptr(arg).to_string_lossy();
        let cat = CStr::from_ptr(category).to_string_lossy();
        log.lock().unwrap().push(format!("{status}|{cat}|{msg}"));
    }
}

pub fn fmi2_callbacks(log: &Log) -> fmi2CallbackFunctions {
    // SAFETY: see fmi2_logger_fixed.
    let logger = unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(
                *mut c_void,
                *const c_char,
                i32,
                *const c_char,
                *const c_char,
                *const c_char,
            ),
            biped_cosim_fmu::core::Fmi2LoggerFn,
        >(fmi2_logger_fixed)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

pub unsafe extern "C" fn fmi3_logger(
    env: *mut c_void,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the &Log the test passed as instanceEnvironment; strings are valid for the call.
    unsafe {
        let log = &*(env as *const Log);
        let msg = CStr::from_ptr(message).to_string_lossy();
        let cat = CStr::from_ptr(category).to_string_lossy();
        log.lock().unwrap().push(format!("{status}|{cat}|{msg}"));
    }
}

pub fn contains(log: &Log, needle: &str) -> bool {
    log.lock().unwrap().iter().any(|m| m.contains(needle))
}

pub fn dump(log: &Log) -> String {
    log.lock().unwrap().join("\n")
}
