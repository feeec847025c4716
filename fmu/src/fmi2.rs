//! The FMI 2.0 Co-Simulation C ABI: every function of `fmi2Functions.h` (the Model Exchange ones return Error
//! with a message: these are Co-Simulation FMUs), over [`crate::core::Instance`].
#![allow(non_snake_case, non_camel_case_types)]

use crate::core::{
    self, st, Category, Instance, Logger, SavedState, Status, INSTANCE_MAGIC, STATE_MAGIC,
};
use biped_cosim::cosim::model::{Session, SetPhase};
use biped_cosim::cosim::{CosimError, FmiVersion};
use std::ffi::{c_char, c_void, CString};
use std::sync::Arc;

pub type fmi2Component = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = u32;
pub type fmi2Real = f64;
pub type fmi2Integer = i32;
pub type fmi2Boolean = i32;
pub type fmi2String = *const c_char;
pub type fmi2Byte = c_char;
pub type fmi2Status = i32;
pub type fmi2Type = i32;
pub type fmi2StatusKind = i32;

const FMI2_COSIMULATION: fmi2Type = 1;

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct fmi2CallbackFunctions {
    pub logger: Option<core::Fmi2LoggerFn>,
    pub allocateMemory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub freeMemory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub stepFinished: Option<unsafe extern "C" fn(*mut c_void, fmi2Status)>,
    pub componentEnvironment: *mut c_void,
}

const M_SET_DEBUG: u32 = st::ALIVE;
const M_FREE: u32 = st::ANY;
const M_SETUP: u32 = st::INSTANTIATED;
const M_ENTER_INIT: u32 = st::INSTANTIATED;
const M_EXIT_INIT: u32 = st::INITIALIZATION;
const M_TERMINATE: u32 = st::STEP | st::STEP_FAILED;
const M_RESET: u32 = st::ALIVE;
const M_GET: u32 = st::INITIALIZATION | st::STEP | st::STEP_FAILED | st::TERMINATED;
const M_SET: u32 = st::INSTANTIATED | st::INITIALIZATION | st::STEP;
const M_STATE: u32 = st::ALIVE;
const M_DO_STEP: u32 = st::STEP;
const M_STATUS: u32 = st::STEP | st::STEP_FAILED | st::TERMINATED;

fn phase(inst: &Instance) -> SetPhase {
    match inst.state {
        st::INSTANTIATED => SetPhase::Instantiated,
        st::INITIALIZATION => SetPhase::Initialization,
        _ => SetPhase::Stepping,
    }
}

fn result(inst: &mut Instance, fname: &str, r: Result<(), CosimError>) -> Status {
    match r {
        Ok(()) => Status::Ok,
        Err(e) => inst.error(fname, &e.to_string()),
    }
}

// ------------------------------------------------------------------ inquiry, logging, creation

#[no_mangle]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    // SAFETY: `c` comes from fmi2Instantiate (FMI contract); see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_SET_DEBUG, |inst| {
            // SAFETY: the host passes `nCategories` valid C strings (FMI contract); NULL is rejected.
            let Some(ptrs) = core::slice(categories, nCategories) else {
                return inst.error(F, "categories = NULL with nCategories > 0");
            };
            let mut names = Vec::with_capacity(ptrs.len());
            for p in ptrs {
                // SAFETY: each entry is a NUL-terminated string of the host (FMI contract).
                match core::string(*p) {
                    Some(s) => names.push(s),
                    None => return inst.error(F, "a category is NULL or not UTF-8"),
                }
            }
            inst.set_debug_logging(F, loggingOn != 0, &names)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    core::guarded(std::ptr::null_mut(), || {
        // SAFETY: the host passes a valid fmi2CallbackFunctions or NULL (checked); copied, not kept.
        let Some(cbs) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let Some(cb) = cbs.logger else {
            return std::ptr::null_mut();
        };
        let logger = Logger::Fmi2 {
            cb,
            env: cbs.componentEnvironment,
        };
        // SAFETY: instanceName is NULL or a NUL-terminated string (FMI contract).
        let name = unsafe { core::string(instanceName) }.unwrap_or("");
        let fail = |msg: String| {
            let n = CString::new(if name.is_empty() { "?" } else { name }.replace('\0', " "))
                .expect("no NUL");
            logger.send(
                &n,
                Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {msg}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        if fmuType != FMI2_COSIMULATION {
            return fail(format!(
                "fmuType {fmuType} requested, this FMU supports only Co-Simulation (1)"
            ));
        }
        // SAFETY: as above.
        let Some(guid) = (unsafe { core::string(fmuGUID) }) else {
            return fail("fmuGUID = NULL".into());
        };
        let (kind, info) = match core::model_for_token(FmiVersion::Fmi2, guid) {
            Ok(x) => x,
            Err(e) => return fail(e),
        };
        // SAFETY: as above.
        let Some(loc) = (unsafe { core::string(fmuResourceLocation) }) else {
            return fail(
                "fmuResourceLocation = NULL: the robot data is read from the FMU's resources/"
                    .into(),
            );
        };
        let dir = match core::resource_dir(loc) {
            Ok(d) => d,
            Err(e) => return fail(e),
        };
        let model = match kind.instantiate(Arc::new(info), &dir) {
            Ok(m) => m,
            Err(e) => return fail(e.to_string()),
        };
        let inst = Box::new(Instance {
            magic: INSTANCE_MAGIC,
            name: CString::new(name).expect("C string has no NUL"),
            kind,
            version: FmiVersion::Fmi2,
            state: st::INSTANTIATED,
            session: Session::new(model),
            logger,
            logging_on: loggingOn != 0,
            categories: [true; 6],
            last_step_status: Status::Ok,
            event_mode_used: false,
            initial_state: Vec::new(),
        });
        let mut inst = inst;
        inst.initial_state = inst.session.save_state();
        inst.log(
            Status::Ok,
            Category::Events,
            &format!("instantiated {} from {}", kind.identifier(), dir.display()),
        );
        Box::into_raw(inst) as fmi2Component
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: `c` comes from fmi2Instantiate (FMI contract); see `with_instance`.
    let s = unsafe { core::with_instance(c, "fmi2FreeInstance", M_FREE, |_| Status::Ok) };
    if s == Status::Ok as i32 {
        // SAFETY: `c` is a live Box<Instance> from fmi2Instantiate (checked by with_instance); the host does not
        // use it after this call. The magic is cleared first to catch a double free, best effort.
        unsafe {
            (*(c as *mut Instance)).magic = 0;
            drop(Box::from_raw(c as *mut Instance));
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_SETUP, |inst| {
            if !startTime.is_finite() {
                return inst.error(F, &format!("startTime = {startTime} is not finite"));
            }
            if stopTimeDefined != 0 && (stopTime.is_nan() || stopTime < startTime) {
                return inst.error(
                    F,
                    &format!("stopTime = {stopTime} s is before startTime = {startTime} s"),
                );
            }
            inst.session.set_start_time(startTime);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, "fmi2EnterInitializationMode", M_ENTER_INIT, |inst| {
            inst.state = st::INITIALIZATION;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_EXIT_INIT, |inst| match inst.session.initialize() {
            Ok(()) => {
                inst.state = st::STEP;
                Status::Ok
            }
            Err(e) => inst.error(F, &e.to_string()),
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, "fmi2Terminate", M_TERMINATE, |inst| {
            inst.state = st::TERMINATED;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(c, "fmi2Reset", M_RESET, |inst| inst.reset("fmi2Reset")) }
}

// ------------------------------------------------------------------ get / set

macro_rules! getter {
    ($fname:ident, $ty:ty, $conv:expr, $method:ident, $rust:ty) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $ty,
        ) -> fmi2Status {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_instance`.
            unsafe {
                core::with_instance(c, F, M_GET, |inst| {
                    // SAFETY: the host passes `nvr` value references and room for `nvr` values (FMI contract);
                    // NULL is rejected.
                    let (Some(vrs), Some(out)) =
                        (core::slice(vr, nvr), core::slice_mut(value, nvr))
                    else {
                        return inst.error(F, "vr or value = NULL with nvr > 0");
                    };
                    let mut tmp: Vec<$rust> = vec![Default::default(); nvr];
                    let r = inst.session.$method(vrs, &mut tmp);
                    if r.is_ok() {
                        for (o, t) in out.iter_mut().zip(tmp) {
                            *o = $conv(t);
                        }
                    }
                    result(inst, F, r)
                })
            }
        }
    };
}

getter!(fmi2GetReal, fmi2Real, |x: f64| x, get_real, f64);
getter!(fmi2GetInteger, fmi2Integer, |x: i32| x, get_integer, i32);
getter!(
    fmi2GetBoolean,
    fmi2Boolean,
    |x: bool| x as i32,
    get_boolean,
    bool
);

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_GET, |inst| {
            // SAFETY: `nvr` value references (FMI contract); NULL rejected.
            let Some(vrs) = core::slice(vr, nvr) else {
                return inst.error(F, "vr = NULL with nvr > 0");
            };
            match vrs.first() {
                None => Status::Ok,
                Some(v) => inst.error(
                    F,
                    &format!(
                        "value reference {v} is not a String variable (this model declares none)"
                    ),
                ),
            }
        })
    }
}

macro_rules! setter {
    ($fname:ident, $ty:ty, $conv:expr, $method:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $ty,
        ) -> fmi2Status {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_instance`.
            unsafe {
                core::with_instance(c, F, M_SET, |inst| {
                    // SAFETY: the host passes `nvr` value references and values (FMI contract); NULL rejected.
                    let (Some(vrs), Some(vals)) = (core::slice(vr, nvr), core::slice(value, nvr))
                    else {
                        return inst.error(F, "vr or value = NULL with nvr > 0");
                    };
                    let vals: Vec<_> = vals.iter().map($conv).collect();
                    let ph = phase(inst);
                    let r = inst.session.$method(vrs, &vals, ph);
                    result(inst, F, r)
                })
            }
        }
    };
}

setter!(fmi2SetReal, fmi2Real, |x: &f64| *x, set_real);
setter!(fmi2SetInteger, fmi2Integer, |x: &i32| *x, set_integer);
setter!(fmi2SetBoolean, fmi2Boolean, |x: &i32| *x != 0, set_boolean);

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_SET, |inst| {
            // SAFETY: `nvr` value references (FMI contract); NULL rejected.
            let Some(vrs) = core::slice(vr, nvr) else {
                return inst.error(F, "vr = NULL with nvr > 0");
            };
            match vrs.first() {
                None => Status::Ok,
                Some(v) => inst.error(
                    F,
                    &format!(
                        "value reference {v} is not a String variable (this model declares none)"
                    ),
                ),
            }
        })
    }
}

// ------------------------------------------------------------------ FMU state

/// A saved state pointer as a reference, checked for our magic number.
///
/// # Safety
/// `s` must be NULL or a pointer produced by this library's get/deserialize state functions, not yet freed.
pub(crate) unsafe fn saved<'a>(s: *mut c_void) -> Option<&'a mut SavedState> {
    // SAFETY: per this function's contract.
    let r = unsafe { (s as *mut SavedState).as_mut()? };
    (r.magic == STATE_MAGIC).then_some(r)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATE, |inst| {
            // SAFETY: FMUstate points to the host's fmi2FMUstate variable (FMI contract); NULL rejected.
            let Some(slot) = FMUstate.as_mut() else {
                return inst.error(F, "FMUstate = NULL");
            };
            let bytes = inst.session.save_state();
            if slot.is_null() {
                let b = Box::new(SavedState {
                    magic: STATE_MAGIC,
                    fmi_state: inst.state,
                    bytes,
                });
                *slot = Box::into_raw(b) as fmi2FMUstate;
            } else {
                // SAFETY: a non-NULL *FMUstate is a state of this library to overwrite (FMI contract).
                let Some(s) = saved(*slot) else {
                    return inst.error(F, "*FMUstate is not an FMU state of this FMU");
                };
                s.fmi_state = inst.state;
                s.bytes = bytes;
            }
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATE, |inst| {
            // SAFETY: FMUstate was produced by this library (FMI contract); magic checked.
            let Some(s) = saved(FMUstate) else {
                return inst.error(F, "FMUstate is NULL or not an FMU state of this FMU");
            };
            match inst.session.load_state(&s.bytes) {
                Ok(()) => {
                    inst.state = s.fmi_state;
                    Status::Ok
                }
                Err(e) => inst.error(F, &e.to_string()),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATE, |inst| {
            // SAFETY: FMUstate points to the host's fmi2FMUstate variable (FMI contract).
            let Some(slot) = FMUstate.as_mut() else {
                return inst.error(F, "FMUstate = NULL");
            };
            if slot.is_null() {
                return Status::Ok;
            }
            // SAFETY: *slot was produced by this library (magic checked) and is freed exactly once here.
            if saved(*slot).is_none() {
                return inst.error(F, "*FMUstate is not an FMU state of this FMU");
            }
            (*(*slot as *mut SavedState)).magic = 0;
            drop(Box::from_raw(*slot as *mut SavedState));
            *slot = std::ptr::null_mut();
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATE, |inst| {
            // SAFETY: FMUstate produced by this library (magic checked); size is the host's variable.
            let Some(s) = saved(FMUstate) else {
                return inst.error(F, "FMUstate is NULL or not an FMU state of this FMU");
            };
            let Some(out) = size.as_mut() else {
                return inst.error(F, "size = NULL");
            };
            *out = s.serialize().len();
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATE, |inst| {
            // SAFETY: FMUstate produced by this library (magic checked).
            let Some(s) = saved(FMUstate) else {
                return inst.error(F, "FMUstate is NULL or not an FMU state of this FMU");
            };
            let bytes = s.serialize();
            if size != bytes.len() {
                return inst.error(
                    F,
                    &format!(
                        "size {size} bytes, the state needs {} (fmi2SerializedFMUstateSize)",
                        bytes.len()
                    ),
                );
            }
            // SAFETY: the host provides `size` writable bytes (FMI contract); NULL rejected.
            let Some(out) = core::slice_mut(serializedState as *mut u8, size) else {
                return inst.error(F, "serializedState = NULL");
            };
            out.copy_from_slice(&bytes);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATE, |inst| {
            // SAFETY: the host passes `size` readable bytes and its fmi2FMUstate variable (FMI contract).
            let Some(bytes) = core::slice(serializedState as *const u8, size) else {
                return inst.error(F, "serializedState = NULL");
            };
            let Some(slot) = FMUstate.as_mut() else {
                return inst.error(F, "FMUstate = NULL");
            };
            let s = match SavedState::deserialize(bytes) {
                Ok(s) => s,
                Err(e) => return inst.error(F, &e),
            };
            if let Err(e) = inst.session.validate_state(&s.bytes) {
                return inst.error(F, &e.to_string());
            }
            if !slot.is_null() {
                // SAFETY: a non-NULL *FMUstate is a state of this library to overwrite (FMI contract).
                let Some(old) = saved(*slot) else {
                    return inst.error(F, "*FMUstate is not an FMU state of this FMU");
                };
                *old = s;
            } else {
                *slot = Box::into_raw(Box::new(s)) as fmi2FMUstate;
            }
            Status::Ok
        })
    }
}

// ------------------------------------------------------------------ derivatives (not provided)

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, st::ALIVE, |inst| {
            inst.unsupported(F, "providesDirectionalDerivative=\"false\"")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, st::ALIVE, |inst| {
            inst.unsupported(F, "canInterpolateInputs=\"false\"")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, st::ALIVE, |inst| {
            inst.unsupported(F, "maxOutputDerivativeOrder=\"0\"")
        })
    }
}

// ------------------------------------------------------------------ stepping

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    let (t, h) = (currentCommunicationPoint, communicationStepSize);
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_DO_STEP, |inst| {
            if let Err(e) = inst.session.check_step(t, h) {
                return inst.error(F, &e);
            }
            let s = match inst.session.do_step(t, h) {
                Ok(_) => Status::Ok,
                Err(CosimError::StepFailed {
                    last_successful_time,
                    reason,
                    ..
                }) => {
                    inst.log(Status::Discard, Category::Discard, &format!("{F}: step from {t} s with h = {h} s discarded at {last_successful_time} s: {reason}"));
                    inst.state = st::STEP_FAILED;
                    Status::Discard
                }
                Err(e) => inst.error(F, &e.to_string()),
            };
            inst.last_step_status = s;
            s
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    // SAFETY: see `with_instance`. doStep never returns Pending, so no state allows CancelStep.
    unsafe { core::with_instance(c, F, 0, |_| Status::Error) }
}

const FMI2_DO_STEP_STATUS: fmi2StatusKind = 0;
const FMI2_PENDING_STATUS: fmi2StatusKind = 1;
const FMI2_LAST_SUCCESSFUL_TIME: fmi2StatusKind = 2;
const FMI2_TERMINATED: fmi2StatusKind = 3;

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATUS, |inst| {
            // SAFETY: value is the host's variable (FMI contract); NULL rejected.
            let Some(out) = value.as_mut() else {
                return inst.error(F, "value = NULL");
            };
            match s {
                FMI2_DO_STEP_STATUS => {
                    *out = inst.last_step_status as i32;
                    Status::Ok
                }
                _ => inst.error(
                    F,
                    &format!("status kind {s} is not of type fmi2Status (use 0, fmi2DoStepStatus)"),
                ),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATUS, |inst| {
            // SAFETY: value is the host's variable (FMI contract); NULL rejected.
            let Some(out) = value.as_mut() else {
                return inst.error(F, "value = NULL");
            };
            match s {
                FMI2_LAST_SUCCESSFUL_TIME => {
                    *out = inst.session.last_successful_time;
                    Status::Ok
                }
                _ => inst.error(
                    F,
                    &format!(
                        "status kind {s} is not of type fmi2Real (use 2, fmi2LastSuccessfulTime)"
                    ),
                ),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATUS, |inst| {
            inst.error(
                F,
                &format!("status kind {s}: no status of type fmi2Integer is defined"),
            )
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATUS, |inst| {
            // SAFETY: value is the host's variable (FMI contract); NULL rejected.
            let Some(out) = value.as_mut() else {
                return inst.error(F, "value = NULL");
            };
            match s {
                // The FMU never asks the master to stop the simulation.
                FMI2_TERMINATED => {
                    *out = 0;
                    Status::Ok
                }
                _ => inst.error(
                    F,
                    &format!("status kind {s} is not of type fmi2Boolean (use 3, fmi2Terminated)"),
                ),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(c, F, M_STATUS, |inst| {
            // SAFETY: value is the host's variable (FMI contract); NULL rejected.
            let Some(out) = value.as_mut() else {
                return inst.error(F, "value = NULL");
            };
            match s {
                FMI2_PENDING_STATUS => {
                    *out = c"no asynchronous step is pending".as_ptr();
                    Status::Ok
                }
                _ => inst.error(
                    F,
                    &format!(
                        "status kind {s} is not of type fmi2String (use 1, fmi2PendingStatus)"
                    ),
                ),
            }
        })
    }
}

// ------------------------------------------------------------------ Model Exchange (not provided)

macro_rules! me_only {
    ($fname:ident ( $($arg:ident : $ty:ty),* )) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi2Component, $($arg: $ty),*) -> fmi2Status {
            const F: &str = stringify!($fname);
            $(let _ = $arg;)*
            // SAFETY: see `with_instance`.
            unsafe { core::with_instance(c, F, st::ALIVE, |inst| inst.unsupported(F, "Model Exchange function; this is a Co-Simulation FMU")) }
        }
    };
}

me_only!(fmi2EnterEventMode());
me_only!(fmi2NewDiscreteStates(eventInfo: *mut c_void));
me_only!(fmi2EnterContinuousTimeMode());
me_only!(fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint: fmi2Boolean, enterEventMode: *mut fmi2Boolean, terminateSimulation: *mut fmi2Boolean));
me_only!(fmi2SetTime(time: fmi2Real));
me_only!(fmi2SetContinuousStates(x: *const fmi2Real, nx: usize));
me_only!(fmi2GetDerivatives(derivatives: *mut fmi2Real, nx: usize));
me_only!(fmi2GetEventIndicators(eventIndicators: *mut fmi2Real, ni: usize));
me_only!(fmi2GetContinuousStates(x: *mut fmi2Real, nx: usize));
me_only!(fmi2GetNominalsOfContinuousStates(x_nominal: *mut fmi2Real, nx: usize));
