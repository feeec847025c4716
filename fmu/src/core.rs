//! What the FMI 2 and FMI 3 exports share: the instance, its state machine (a bitmask of allowed states per
//! function, as in the Reference FMUs), logging through the host's callback, the panic guard, and the checked
//! conversion of C arrays into slices. Everything here is written once for all models.
use biped_cosim::cosim::model::Session;
use biped_cosim::cosim::{FmiVersion, ModelKind};
use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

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
    pub version: FmiVersion,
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
    pub fn deserialize(b: &[u8]) -> Result<Self, String> {
        if b.len() < 4 {
            return Err(format!(
                "serialized FMU state of {} bytes is too short",
                b.len()
            ));
        }
        let fmi_state = u32::from_le_bytes(b[..4].try_into().expect("4 bytes"));
        if fmi_state.count_ones() != 1
            || fmi_state
                & (st::INSTANTIATED
                    | st::INITIALIZATION
                    | st::STEP
                    | st::EVENT
                    | st::STEP_FAILED
                    | st::TERMINATED)
                == 0
        {
            return Err(format!(
                "serialized FMU state carries an invalid FMI state {fmi_state:#x}"
            ));
        }
        Ok(SavedState {
            magic: STATE_MAGIC,
            fmi_state,
            bytes: b[4..].to_vec(),
        })
    }
}

impl Instance {
    /// Logs if the category is enabled: with logging on, every enabled category; with logging off, still the
    /// enabled Discard, Error and Fatal categories, so a failing call always explains itself unless the host
    /// disabled that category with SetDebugLogging.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        let severe = matches!(
            category,
            Category::Error | Category::Fatal | Category::Discard
        );
        if self.categories[category as usize] && (self.logging_on || severe) {
            self.logger
                .send(&self.name, status, category.name(), message);
        }
    }

    /// Logs an error of `fname`, moves to Terminated and returns Error.
    pub fn error(&mut self, fname: &str, message: &str) -> Status {
        self.log(
            Status::Error,
            Category::Error,
            &format!("{fname}: {message}"),
        );
        self.state = st::TERMINATED;
        Status::Error
    }

    /// An unsupported function: Error with a log message.
    pub fn unsupported(&mut self, fname: &str, why: &str) -> Status {
        self.error(fname, &format!("not supported by this FMU ({why})"))
    }

    /// Checks the state machine.
    fn allowed(&mut self, fname: &str, mask: u32) -> Result<(), Status> {
        if self.state & mask == 0 {
            if self.state == st::FATAL {
                return Err(Status::Fatal);
            }
            return Err(self.error(
                fname,
                &format!(
                    "Illegal call sequence (instance is {}).",
                    state_name(self.state)
                ),
            ));
        }
        Ok(())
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
            Err(e) => self.error(fname, &e.to_string()),
        }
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
                        &format!(
                            "unknown log category {c:?}; declared: {}",
                            Category::NAMES.join(", ")
                        ),
                    );
                }
            }
        }
        Status::Ok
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

/// Runs `f` on the instance behind `c` if the state machine allows `fname`, inside `catch_unwind`:
/// a panic becomes Fatal with a log message and the instance only accepts being freed afterwards.
///
/// # Safety
/// `c` must be NULL or a pointer returned by this library's instantiate and not yet freed, not used
/// concurrently by another thread (the FMI standard's contract for the importer).
pub unsafe fn with_instance(
    c: *mut c_void,
    fname: &str,
    mask: u32,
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
        inst.allowed(fname, mask)?;
        if inst.logging_on && inst.categories[Category::Calls as usize] {
            inst.log(Status::Ok, Category::Calls, fname);
        }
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

/// The resource directory from an FMI 2 `fmuResourceLocation` URI (`file:/…`, `file:///…`, percent-encoded)
/// or an FMI 3 `resourcePath` (a native path; a `file:` URI is accepted too).
pub fn resource_dir(s: &str) -> Result<std::path::PathBuf, String> {
    let path = if let Some(rest) = s.strip_prefix("file://") {
        // file:///abs/path or file://localhost/abs/path
        let rest = rest.strip_prefix("localhost").unwrap_or(rest);
        if !rest.starts_with('/') {
            return Err(format!(
                "resource location {s:?}: only local file URIs are supported"
            ));
        }
        percent_decode(rest)?
    } else if let Some(rest) = s.strip_prefix("file:") {
        percent_decode(rest)?
    } else if s.contains("://") {
        return Err(format!(
            "resource location {s:?}: only file URIs are supported"
        ));
    } else {
        s.to_string()
    };
    if path.is_empty() {
        return Err("empty resource location".into());
    }
    Ok(std::path::PathBuf::from(path))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .ok_or_else(|| format!("truncated percent escape at byte {i} of {s:?}"))?;
            out.push(
                u8::from_str_radix(hex, 16)
                    .map_err(|_| format!("invalid percent escape %{hex} in {s:?}"))?,
            );
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out)
        .map_err(|_| format!("resource location {s:?} is not UTF-8 after percent-decoding"))
}

/// Chooses the model whose token equals `token` for this standard.
pub fn model_for_token(
    version: FmiVersion,
    token: &str,
) -> Result<(ModelKind, biped_cosim::cosim::ModelInfo), String> {
    let mut known = Vec::new();
    for kind in ModelKind::ALL {
        let info = kind.info();
        let t = biped_cosim::cosim::xml::token(&info, version).map_err(|e| e.to_string())?;
        if t == token {
            return Ok((kind, info));
        }
        known.push(format!("{} {t}", kind.identifier()));
    }
    Err(format!(
        "{} {token:?} matches no model of this binary ({}): the modelDescription.xml and the binary come from different builds",
        if version == FmiVersion::Fmi2 { "GUID" } else { "instantiationToken" },
        known.join(", ")
    ))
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
