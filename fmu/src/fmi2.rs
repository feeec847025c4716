//! The FMI 2.0 Co-Simulation C ABI: every function of `fmi2Functions.h` (the Model Exchange ones return Error
//! with a message: these are Co-Simulation FMUs). Each function converts its arguments and calls
//! [`crate::core`] inside the call guard [`core::with_instance`].
#![allow(non_snake_case, non_camel_case_types)]

use crate::core::{
    self, st, Abi, FmuError, Instance, Instantiate, Logger, Scalar, StateSlot, Status,
};
use biped_cosim::cosim::FmiVersion;
use std::ffi::{c_char, c_void};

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

static ABI: Abi = Abi {
    version: FmiVersion::Fmi2,
    token_arg: "fmuGUID",
    resource_arg: "fmuResourceLocation",
    state_arg: "FMUstate",
    serialized_size_fn: "fmi2SerializedFMUstateSize",
    discarded_step: st::STEP_FAILED,
};

const M_SET_DEBUG: u32 = st::ALIVE;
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
        core::with_call(
            c,
            F,
            M_SET_DEBUG,
            |log| {
                log.arg("loggingOn", loggingOn)
                    .arg("nCategories", nCategories);
                // SAFETY: the host passes `nCategories` C strings (FMI contract).
                let names = core::categories(categories, nCategories).ok();
                log.list("categories", names.as_deref());
            },
            |inst| {
                // SAFETY: the host passes `nCategories` C strings (FMI contract); NULL is rejected.
                match core::categories(categories, nCategories) {
                    Ok(names) => inst.set_debug_logging(F, loggingOn != 0, &names),
                    Err(e) => inst.error(F, e),
                }
            },
        )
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
        let args = Instantiate {
            // SAFETY: the three strings are NULL or NUL-terminated (FMI contract).
            name: unsafe { core::string(instanceName) }.unwrap_or(""),
            refused: (fmuType != FMI2_COSIMULATION)
                .then_some(FmuError::FmuType { requested: fmuType }),
            // SAFETY: as above.
            token: unsafe { core::string(fmuGUID) },
            // SAFETY: as above.
            resources: unsafe { core::string(fmuResourceLocation) },
            logger: Logger::Fmi2 {
                cb,
                env: cbs.componentEnvironment,
            },
            logging_on: loggingOn != 0,
            event_mode_used: false,
        };
        core::instantiate(&ABI, "fmi2Instantiate", args)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: `c` comes from fmi2Instantiate (FMI contract); see `free_instance`.
    unsafe { core::free_instance(c, "fmi2FreeInstance") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetupExperiment";
    let stop = (stopTimeDefined != 0).then_some(stopTime);
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_call(
            c,
            F,
            M_SETUP,
            |log| {
                log.arg("toleranceDefined", toleranceDefined)
                    .arg("tolerance", tolerance)
                    .arg("startTime", startTime)
                    .arg("stopTimeDefined", stopTimeDefined)
                    .arg("stopTime", stopTime);
            },
            |inst| inst.setup_experiment(F, startTime, stop),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2EnterInitializationMode";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(c, F, M_ENTER_INIT, |inst| inst.enter_initialization()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(c, F, M_EXIT_INIT, |inst| inst.exit_initialization(F)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(c, "fmi2Terminate", M_TERMINATE, |inst| inst.terminate()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2Reset";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(c, F, M_RESET, |inst| inst.reset(F)) }
}

// ------------------------------------------------------------------ get / set

/// fmi2Get*: the values reach the host's array converted to its type, and only when every reference is valid.
///
/// # Safety
/// `c` as for [`core::with_instance`]; `vr` and `value` NULL or arrays of `nvr` elements.
unsafe fn get<T: Scalar, U: Copy + std::fmt::Display>(
    c: fmi2Component,
    fname: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut U,
    conv: impl Fn(T) -> U,
) -> fmi2Status {
    // SAFETY: see `with_call`.
    unsafe {
        core::with_call(
            c,
            fname,
            M_GET,
            |log| {
                log.list("vr", core::slice(vr, nvr)).arg("nvr", nvr);
            },
            |inst| {
                // SAFETY: `nvr` value references and room for `nvr` values (FMI contract); NULL rejected.
                let (Some(vrs), Some(out)) = (core::slice(vr, nvr), core::slice_mut(value, nvr))
                else {
                    return inst.error(fname, "vr or value = NULL with nvr > 0");
                };
                let s = inst.get_converted(fname, vrs, out, &conv);
                inst.log_returned(fname, s, out);
                s
            },
        )
    }
}

/// fmi2Set*: the host's values converted from its type.
///
/// # Safety
/// As for [`get`], with `value` read only.
unsafe fn set<T: Scalar, U: Copy + std::fmt::Display>(
    c: fmi2Component,
    fname: &str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const U,
    conv: impl Fn(&U) -> T,
) -> fmi2Status {
    // SAFETY: see `with_call`.
    unsafe {
        core::with_call(
            c,
            fname,
            M_SET,
            |log| {
                log.list("vr", core::slice(vr, nvr))
                    .arg("nvr", nvr)
                    .list("value", core::slice(value, nvr));
            },
            |inst| {
                // SAFETY: `nvr` value references and values (FMI contract); NULL rejected.
                let (Some(vrs), Some(vals)) = (core::slice(vr, nvr), core::slice(value, nvr))
                else {
                    return inst.error(fname, "vr or value = NULL with nvr > 0");
                };
                inst.set_converted(fname, vrs, vals, &conv)
            },
        )
    }
}

macro_rules! get_set {
    ($($fname:ident($call:ident, $values:ty, $conv:expr);)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $fname(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: $values,
        ) -> fmi2Status {
            // SAFETY: the FMI contract is the contract of `get` / `set`.
            unsafe { $call(c, stringify!($fname), vr, nvr, value, $conv) }
        }
    )+};
}

get_set! {
    fmi2GetReal(get, *mut fmi2Real, |x: f64| x);
    fmi2GetInteger(get, *mut fmi2Integer, |x: i32| x);
    fmi2GetBoolean(get, *mut fmi2Boolean, |x: bool| x as fmi2Boolean);
    fmi2SetReal(set, *const fmi2Real, |x: &fmi2Real| *x);
    fmi2SetInteger(set, *const fmi2Integer, |x: &fmi2Integer| *x);
    fmi2SetBoolean(set, *const fmi2Boolean, |x: &fmi2Boolean| *x != 0);
}

core::absent_type! { "vr = NULL with nvr > 0";
    fmi2GetString("String", M_GET, _value: *mut fmi2String);
    fmi2SetString("String", M_SET, _value: *const fmi2String);
}

// ------------------------------------------------------------------ FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: see `with_instance`; FMUstate is the host's fmi2FMUstate variable (FMI contract).
    unsafe {
        core::with_call(
            c,
            F,
            M_STATE,
            |log| {
                log.debug("FMUstate", FMUstate);
            },
            |inst| inst.get_fmu_state(F, StateSlot::new(FMUstate)),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: see `with_instance`; FMUstate was produced by this library (FMI contract), magic checked.
    unsafe {
        core::with_call(
            c,
            F,
            M_STATE,
            |log| {
                log.debug("FMUstate", FMUstate);
            },
            |inst| inst.set_fmu_state(F, core::saved(FMUstate).as_deref()),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: see `with_instance`; FMUstate is the host's fmi2FMUstate variable (FMI contract).
    unsafe {
        core::with_call(
            c,
            F,
            M_STATE,
            |log| {
                log.debug("FMUstate", FMUstate);
            },
            |inst| inst.free_fmu_state(F, StateSlot::new(FMUstate)),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: see `with_instance`; FMUstate produced by this library (magic checked), size is the host's
    // variable (FMI contract).
    unsafe {
        core::with_call(
            c,
            F,
            M_STATE,
            |log| {
                log.debug("FMUstate", FMUstate).debug("size", size);
            },
            |inst| {
                let s = inst.serialized_size(F, core::saved(FMUstate).as_deref(), size.as_mut());
                if let Some(n) = size.as_ref() {
                    inst.log_returned(F, s, &[*n]);
                }
                s
            },
        )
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
    // SAFETY: see `with_instance`; FMUstate produced by this library (magic checked), `size` writable bytes
    // (FMI contract).
    unsafe {
        core::with_call(
            c,
            F,
            M_STATE,
            |log| {
                log.debug("FMUstate", FMUstate)
                    .debug("serializedState", serializedState)
                    .arg("size", size);
            },
            |inst| {
                let buffer = core::slice_mut(serializedState as *mut u8, size);
                inst.serialize_fmu_state(F, core::saved(FMUstate).as_deref(), buffer, size)
            },
        )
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
    // SAFETY: see `with_instance`; `size` readable bytes and the host's fmi2FMUstate variable (FMI contract).
    unsafe {
        core::with_call(
            c,
            F,
            M_STATE,
            |log| {
                log.debug("serializedState", serializedState)
                    .arg("size", size)
                    .debug("FMUstate", FMUstate);
            },
            |inst| {
                let bytes = core::slice(serializedState as *const u8, size);
                inst.deserialize_fmu_state(F, bytes, StateSlot::new(FMUstate))
            },
        )
    }
}

// ------------------------------------------------------------------ stepping

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2DoStep";
    let (t, h) = (currentCommunicationPoint, communicationStepSize);
    // SAFETY: see `with_call`.
    unsafe {
        core::with_call(
            c,
            F,
            M_DO_STEP,
            |log| {
                log.arg("currentCommunicationPoint", t)
                    .arg("communicationStepSize", h)
                    .arg(
                        "noSetFMUStatePriorToCurrentPoint",
                        noSetFMUStatePriorToCurrentPoint,
                    );
            },
            |inst| inst.do_step(F, t, h),
        )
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

/// fmi2Get<type>Status for the one status kind of each type: `fname(host type, kind, its name, value)`.
macro_rules! get_status {
    ($($fname:ident($ty:ident, $kind:ident, $kind_name:literal, $read:expr);)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi2Component, s: fmi2StatusKind, value: *mut $ty) -> fmi2Status {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_instance`.
            unsafe {
                core::with_call(c, F, M_STATUS, |log| { log.arg("s", s).debug("value", value); }, |inst| {
                    // SAFETY: value is the host's variable (FMI contract); NULL rejected.
                    let Some(out) = value.as_mut() else {
                        return inst.error(F, "value = NULL");
                    };
                    if s != $kind {
                        return inst.error(F, format_args!(
                            "status kind {s} is not of type {} (use {}, {})", stringify!($ty), $kind, $kind_name
                        ));
                    }
                    *out = $read(inst);
                    Status::Ok
                })
            }
        }
    )+};
}

get_status! {
    fmi2GetStatus(fmi2Status, FMI2_DO_STEP_STATUS, "fmi2DoStepStatus", |i: &mut Instance| i.last_step_status as fmi2Status);
    fmi2GetRealStatus(fmi2Real, FMI2_LAST_SUCCESSFUL_TIME, "fmi2LastSuccessfulTime", |i: &mut Instance| i.last_successful_time());
    // The FMU never asks the master to stop the simulation.
    fmi2GetBooleanStatus(fmi2Boolean, FMI2_TERMINATED, "fmi2Terminated", |_| 0);
    fmi2GetStringStatus(fmi2String, FMI2_PENDING_STATUS, "fmi2PendingStatus", |_| c"no asynchronous step is pending".as_ptr());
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
        core::with_call(
            c,
            F,
            M_STATUS,
            |log| {
                log.arg("s", s);
            },
            |inst| {
                inst.error(
                    F,
                    format_args!("status kind {s}: no status of type fmi2Integer is defined"),
                )
            },
        )
    }
}

// ------------------------------------------------------------------ not provided

core::unsupported! { "providesDirectionalDerivative=\"false\"";
    fmi2GetDirectionalDerivative(vUnknown_ref: *const fmi2ValueReference, nUnknown: usize,
        vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real, dvUnknown: *mut fmi2Real);
}
core::unsupported! { "canInterpolateInputs=\"false\"";
    fmi2SetRealInputDerivatives(vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real);
}
core::unsupported! { "maxOutputDerivativeOrder=\"0\"";
    fmi2GetRealOutputDerivatives(vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real);
}
core::unsupported! { "Model Exchange function; this is a Co-Simulation FMU";
    fmi2EnterEventMode();
    fmi2NewDiscreteStates(eventInfo: *mut c_void);
    fmi2EnterContinuousTimeMode();
    fmi2CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint: fmi2Boolean, enterEventMode: *mut fmi2Boolean,
        terminateSimulation: *mut fmi2Boolean);
    fmi2SetTime(time: fmi2Real);
    fmi2SetContinuousStates(x: *const fmi2Real, nx: usize);
    fmi2GetDerivatives(derivatives: *mut fmi2Real, nx: usize);
    fmi2GetEventIndicators(eventIndicators: *mut fmi2Real, ni: usize);
    fmi2GetContinuousStates(x: *mut fmi2Real, nx: usize);
    fmi2GetNominalsOfContinuousStates(x_nominal: *mut fmi2Real, nx: usize);
}
