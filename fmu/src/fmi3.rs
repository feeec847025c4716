//! The FMI 3.0 Co-Simulation C ABI: every function of `fmi3Functions.h` (Model Exchange, Scheduled Execution,
//! clocks and the types this FMU does not declare return Error with a message), over [`crate::core::Instance`].
#![allow(non_snake_case, non_camel_case_types)]

use crate::core::{
    self, st, Category, Instance, Logger, SavedState, Status, INSTANCE_MAGIC, STATE_MAGIC,
};
use crate::fmi2::saved;
use biped_cosim::cosim::model::{Session, SetPhase};
use biped_cosim::cosim::vars::Causality;
use biped_cosim::cosim::{CosimError, FmiVersion};
use std::ffi::{c_char, c_void, CString};
use std::sync::Arc;

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float64 = f64;
pub type fmi3Int32 = i32;
pub type fmi3Boolean = bool;
pub type fmi3String = *const c_char;
pub type fmi3Byte = u8;
pub type fmi3Status = i32;

const M_SET_DEBUG: u32 = st::ALIVE;
const M_FREE: u32 = st::ANY;
const M_ENTER_INIT: u32 = st::INSTANTIATED;
const M_EXIT_INIT: u32 = st::INITIALIZATION;
const M_ENTER_EVENT: u32 = st::STEP;
const M_TERMINATE: u32 = st::STEP | st::EVENT;
const M_RESET: u32 = st::ALIVE;
const M_GET: u32 = st::INITIALIZATION | st::EVENT | st::STEP | st::TERMINATED;
const M_SET: u32 = st::INSTANTIATED | st::INITIALIZATION | st::EVENT | st::STEP;
const M_STATE: u32 = st::ALIVE;
const M_DO_STEP: u32 = st::STEP;
const M_EVENT: u32 = st::EVENT;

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
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    const F: &str = "fmi3SetDebugLogging";
    // SAFETY: `instance` comes from fmi3InstantiateCoSimulation (FMI contract); see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_SET_DEBUG, |inst| {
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
            inst.set_debug_logging(F, loggingOn, &names)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<core::Fmi3LogFn>,
) -> fmi3Instance {
    core::guarded(std::ptr::null_mut(), || {
        let l = Logger::Fmi3 {
            cb: logMessage,
            env: instanceEnvironment,
        };
        l.send(
            c"?",
            Status::Error,
            "logStatusError",
            "fmi3InstantiateModelExchange: this FMU supports only Co-Simulation",
        );
        std::ptr::null_mut()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    _instanceName: fmi3String,
    _instantiationToken: fmi3String,
    _resourcePath: fmi3String,
    _visible: fmi3Boolean,
    _loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<core::Fmi3LogFn>,
    _clockUpdate: *mut c_void,
    _lockPreemption: *mut c_void,
    _unlockPreemption: *mut c_void,
) -> fmi3Instance {
    core::guarded(std::ptr::null_mut(), || {
        let l = Logger::Fmi3 {
            cb: logMessage,
            env: instanceEnvironment,
        };
        l.send(
            c"?",
            Status::Error,
            "logStatusError",
            "fmi3InstantiateScheduledExecution: this FMU supports only Co-Simulation",
        );
        std::ptr::null_mut()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    _visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<core::Fmi3LogFn>,
    _intermediateUpdate: *mut c_void,
) -> fmi3Instance {
    core::guarded(std::ptr::null_mut(), || {
        let logger = Logger::Fmi3 {
            cb: logMessage,
            env: instanceEnvironment,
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
                &format!("fmi3InstantiateCoSimulation: {msg}"),
            );
            std::ptr::null_mut()
        };
        if name.is_empty() {
            return fail("instanceName must be a non-empty string".into());
        }
        if earlyReturnAllowed {
            // Allowed but never used: doStep always completes or discards.
        }
        // SAFETY: as above.
        let Some(token) = (unsafe { core::string(instantiationToken) }) else {
            return fail("instantiationToken = NULL".into());
        };
        let (kind, info) = match core::model_for_token(FmiVersion::Fmi3, token) {
            Ok(x) => x,
            Err(e) => return fail(e),
        };
        // SAFETY: as above.
        let Some(loc) = (unsafe { core::string(resourcePath) }) else {
            return fail(
                "resourcePath = NULL: the robot data is read from the FMU's resources/".into(),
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
        let mut inst = Box::new(Instance {
            magic: INSTANCE_MAGIC,
            name: CString::new(name).expect("C string has no NUL"),
            kind,
            version: FmiVersion::Fmi3,
            state: st::INSTANTIATED,
            session: Session::new(model),
            logger,
            logging_on: loggingOn,
            categories: [true; 6],
            last_step_status: Status::Ok,
            event_mode_used: eventModeUsed,
            initial_state: Vec::new(),
        });
        inst.initial_state = inst.session.save_state();
        inst.log(
            Status::Ok,
            Category::Events,
            &format!("instantiated {} from {}", kind.identifier(), dir.display()),
        );
        Box::into_raw(inst) as fmi3Instance
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: see `with_instance`.
    let s = unsafe { core::with_instance(instance, "fmi3FreeInstance", M_FREE, |_| Status::Ok) };
    if s == Status::Ok as i32 {
        // SAFETY: `instance` is a live Box<Instance> from fmi3InstantiateCoSimulation (checked by with_instance);
        // the host does not use it after this call. The magic is cleared to catch a double free, best effort.
        unsafe {
            (*(instance as *mut Instance)).magic = 0;
            drop(Box::from_raw(instance as *mut Instance));
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _toleranceDefined: fmi3Boolean,
    _tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_ENTER_INIT, |inst| {
            if !startTime.is_finite() {
                return inst.error(F, &format!("startTime = {startTime} is not finite"));
            }
            if stopTimeDefined && (stopTime.is_nan() || stopTime < startTime) {
                return inst.error(
                    F,
                    &format!("stopTime = {stopTime} s is before startTime = {startTime} s"),
                );
            }
            inst.session.set_start_time(startTime);
            inst.state = st::INITIALIZATION;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_EXIT_INIT, |inst| {
            match inst.session.initialize() {
                Ok(()) => {
                    inst.state = if inst.event_mode_used {
                        st::EVENT
                    } else {
                        st::STEP
                    };
                    Status::Ok
                }
                Err(e) => inst.error(F, &e.to_string()),
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterEventMode";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_ENTER_EVENT, |inst| {
            if !inst.event_mode_used {
                return inst.error(
                    F,
                    "Illegal call sequence: the instance was created with eventModeUsed = false",
                );
            }
            inst.state = st::EVENT;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, "fmi3EnterStepMode", M_EVENT, |inst| {
            inst.state = st::STEP;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_EVENT, |inst| {
            // The models have no events: nothing to update. Each output pointer is the host's variable (FMI
            // contract); NULL ones are skipped.
            for p in [
                discreteStatesNeedUpdate,
                terminateSimulation,
                nominalsOfContinuousStatesChanged,
                valuesOfContinuousStatesChanged,
                nextEventTimeDefined,
            ] {
                if let Some(b) = p.as_mut() {
                    *b = false;
                }
            }
            if let Some(t) = nextEventTime.as_mut() {
                *t = 0.0;
            }
            let _ = inst;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(
            instance,
            "fmi3EvaluateDiscreteStates",
            M_EVENT | M_DO_STEP,
            |_| Status::Ok,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, "fmi3Terminate", M_TERMINATE, |inst| {
            inst.state = st::TERMINATED;
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, "fmi3Reset", M_RESET, |inst| {
            inst.reset("fmi3Reset")
        })
    }
}

// ------------------------------------------------------------------ get / set

macro_rules! getter {
    ($fname:ident, $ty:ty, $method:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *mut $ty, nValues: usize) -> fmi3Status {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_instance`.
            unsafe {
                core::with_instance(instance, F, M_GET, |inst| {
                    if nValues != nValueReferences {
                        return inst.error(F, &format!("expected {nValueReferences} values (scalar variables only), got nValues = {nValues}"));
                    }
                    // SAFETY: the host passes the arrays with the given lengths (FMI contract); NULL rejected.
                    let (Some(vrs), Some(out)) = (core::slice(valueReferences, nValueReferences), core::slice_mut(values, nValues)) else {
                        return inst.error(F, "valueReferences or values = NULL with a non-zero count");
                    };
                    let r = inst.session.$method(vrs, out);
                    result(inst, F, r)
                })
            }
        }
    };
}

getter!(fmi3GetFloat64, fmi3Float64, get_real);
getter!(fmi3GetInt32, fmi3Int32, get_integer);
getter!(fmi3GetBoolean, fmi3Boolean, get_boolean);

macro_rules! setter {
    ($fname:ident, $ty:ty, $method:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, values: *const $ty, nValues: usize) -> fmi3Status {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_instance`.
            unsafe {
                core::with_instance(instance, F, M_SET, |inst| {
                    if nValues != nValueReferences {
                        return inst.error(F, &format!("expected {nValueReferences} values (scalar variables only), got nValues = {nValues}"));
                    }
                    // SAFETY: the host passes the arrays with the given lengths (FMI contract); NULL rejected.
                    let (Some(vrs), Some(vals)) = (core::slice(valueReferences, nValueReferences), core::slice(values, nValues)) else {
                        return inst.error(F, "valueReferences or values = NULL with a non-zero count");
                    };
                    let ph = phase(inst);
                    let r = inst.session.$method(vrs, vals, ph);
                    result(inst, F, r)
                })
            }
        }
    };
}

setter!(fmi3SetFloat64, fmi3Float64, set_real);
setter!(fmi3SetInt32, fmi3Int32, set_integer);
setter!(fmi3SetBoolean, fmi3Boolean, set_boolean);

/// Get/set of a type the models declare no variable of: OK for zero value references, else Error.
fn no_such_type(inst: &mut Instance, fname: &str, vrs: Option<&[u32]>, type_name: &str) -> Status {
    match vrs {
        None => inst.error(fname, "valueReferences = NULL with nValueReferences > 0"),
        Some([]) => Status::Ok,
        Some([vr, ..]) => inst.error(
            fname,
            &format!(
                "value reference {vr} is not a {type_name} variable (this model declares none)"
            ),
        ),
    }
}

macro_rules! absent_type {
    ($fname:ident, $type_name:literal, $mask:expr, $($arg:ident : $ty:ty),*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize, $($arg: $ty),*) -> fmi3Status {
            const F: &str = stringify!($fname);
            $(let _ = $arg;)*
            // SAFETY: see `with_instance`; the value references are read as `nValueReferences` elements (FMI
            // contract), the values are never touched.
            unsafe {
                core::with_instance(instance, F, $mask, |inst| {
                    let vrs = core::slice(valueReferences, nValueReferences);
                    no_such_type(inst, F, vrs, $type_name)
                })
            }
        }
    };
}

absent_type!(fmi3GetFloat32, "Float32", M_GET, values: *mut f32, nValues: usize);
absent_type!(fmi3GetInt8, "Int8", M_GET, values: *mut i8, nValues: usize);
absent_type!(fmi3GetUInt8, "UInt8", M_GET, values: *mut u8, nValues: usize);
absent_type!(fmi3GetInt16, "Int16", M_GET, values: *mut i16, nValues: usize);
absent_type!(fmi3GetUInt16, "UInt16", M_GET, values: *mut u16, nValues: usize);
absent_type!(fmi3GetUInt32, "UInt32", M_GET, values: *mut u32, nValues: usize);
absent_type!(fmi3GetInt64, "Int64", M_GET, values: *mut i64, nValues: usize);
absent_type!(fmi3GetUInt64, "UInt64", M_GET, values: *mut u64, nValues: usize);
absent_type!(fmi3GetString, "String", M_GET, values: *mut fmi3String, nValues: usize);
absent_type!(fmi3GetBinary, "Binary", M_GET, valueSizes: *mut usize, values: *mut *const u8, nValues: usize);
absent_type!(fmi3GetClock, "Clock", M_GET, values: *mut bool);
absent_type!(fmi3SetFloat32, "Float32", M_SET, values: *const f32, nValues: usize);
absent_type!(fmi3SetInt8, "Int8", M_SET, values: *const i8, nValues: usize);
absent_type!(fmi3SetUInt8, "UInt8", M_SET, values: *const u8, nValues: usize);
absent_type!(fmi3SetInt16, "Int16", M_SET, values: *const i16, nValues: usize);
absent_type!(fmi3SetUInt16, "UInt16", M_SET, values: *const u16, nValues: usize);
absent_type!(fmi3SetUInt32, "UInt32", M_SET, values: *const u32, nValues: usize);
absent_type!(fmi3SetInt64, "Int64", M_SET, values: *const i64, nValues: usize);
absent_type!(fmi3SetUInt64, "UInt64", M_SET, values: *const u64, nValues: usize);
absent_type!(fmi3SetString, "String", M_SET, values: *const fmi3String, nValues: usize);
absent_type!(fmi3SetBinary, "Binary", M_SET, valueSizes: *const usize, values: *const *const u8, nValues: usize);
absent_type!(fmi3SetClock, "Clock", M_SET, values: *const bool);
absent_type!(fmi3GetIntervalDecimal, "Clock", M_GET, intervals: *mut f64, qualifiers: *mut i32);
absent_type!(fmi3GetIntervalFraction, "Clock", M_GET, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut i32);
absent_type!(fmi3GetShiftDecimal, "Clock", M_GET, shifts: *mut f64);
absent_type!(fmi3GetShiftFraction, "Clock", M_GET, counters: *mut u64, resolutions: *mut u64);
absent_type!(fmi3SetIntervalDecimal, "Clock", M_SET, intervals: *const f64);
absent_type!(fmi3SetIntervalFraction, "Clock", M_SET, counters: *const u64, resolutions: *const u64);
absent_type!(fmi3SetShiftDecimal, "Clock", M_SET, shifts: *const f64);
absent_type!(fmi3SetShiftFraction, "Clock", M_SET, counters: *const u64, resolutions: *const u64);

// ------------------------------------------------------------------ dependencies

fn output_deps(inst: &mut Instance, fname: &str, vr: u32) -> Result<Option<Vec<u32>>, Status> {
    let info = inst.session.info();
    match info.var(vr) {
        None => Err(inst.error(
            fname,
            &format!(
                "unknown value reference {vr} (the model declares 0..={})",
                info.max_vr()
            ),
        )),
        Some(v) if v.causality == Causality::Output => Ok(v.depends_on.clone()),
        Some(v) => Err(inst.error(
            fname,
            &format!(
                "{} (vr {vr}) is not an output: dependencies are declared for outputs only",
                v.name
            ),
        )),
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, st::ALIVE, |inst| {
            let d = match output_deps(inst, F, valueReference) {
                Ok(d) => d,
                Err(s) => return s,
            };
            // SAFETY: nDependencies is the host's variable (FMI contract); NULL rejected.
            let Some(out) = nDependencies.as_mut() else {
                return inst.error(F, "nDependencies = NULL");
            };
            *out = d.map_or(0, |d| d.len());
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut i32,
    nDependencies: usize,
) -> fmi3Status {
    const F: &str = "fmi3GetVariableDependencies";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, st::ALIVE, |inst| {
            let d = match output_deps(inst, F, dependent) {
                Ok(d) => d.unwrap_or_default(),
                Err(s) => return s,
            };
            if nDependencies != d.len() {
                return inst.error(
                    F,
                    &format!(
                        "nDependencies = {nDependencies}, the output has {}",
                        d.len()
                    ),
                );
            }
            // SAFETY: the host provides arrays of nDependencies elements (FMI contract); NULL rejected.
            let (Some(ed), Some(ind), Some(ei), Some(k)) = (
                core::slice_mut(elementIndicesOfDependent, nDependencies),
                core::slice_mut(independents, nDependencies),
                core::slice_mut(elementIndicesOfIndependents, nDependencies),
                core::slice_mut(dependencyKinds, nDependencies),
            ) else {
                return inst.error(F, "an output array is NULL");
            };
            const FMI3_DEPENDENT: i32 = 5;
            for (i, vr) in d.iter().enumerate() {
                ed[i] = 0;
                ind[i] = *vr;
                ei[i] = 0;
                k[i] = FMI3_DEPENDENT;
            }
            Status::Ok
        })
    }
}

// ------------------------------------------------------------------ FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3GetFMUState";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_STATE, |inst| {
            // SAFETY: FMUState points to the host's fmi3FMUState variable (FMI contract); NULL rejected.
            let Some(slot) = FMUState.as_mut() else {
                return inst.error(F, "FMUState = NULL");
            };
            let bytes = inst.session.save_state();
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(SavedState {
                    magic: STATE_MAGIC,
                    fmi_state: inst.state,
                    bytes,
                })) as fmi3FMUState;
            } else {
                // SAFETY: a non-NULL *FMUState is a state of this library to overwrite (FMI contract).
                let Some(s) = saved(*slot) else {
                    return inst.error(F, "*FMUState is not an FMU state of this FMU");
                };
                s.fmi_state = inst.state;
                s.bytes = bytes;
            }
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3SetFMUState";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_STATE, |inst| {
            // SAFETY: FMUState was produced by this library (FMI contract); magic checked.
            let Some(s) = saved(FMUState) else {
                return inst.error(F, "FMUState is NULL or not an FMU state of this FMU");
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
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_STATE, |inst| {
            // SAFETY: FMUState points to the host's fmi3FMUState variable (FMI contract).
            let Some(slot) = FMUState.as_mut() else {
                return inst.error(F, "FMUState = NULL");
            };
            if slot.is_null() {
                return Status::Ok;
            }
            // SAFETY: *slot was produced by this library (magic checked) and is freed exactly once here.
            if saved(*slot).is_none() {
                return inst.error(F, "*FMUState is not an FMU state of this FMU");
            }
            (*(*slot as *mut SavedState)).magic = 0;
            drop(Box::from_raw(*slot as *mut SavedState));
            *slot = std::ptr::null_mut();
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_STATE, |inst| {
            // SAFETY: FMUState produced by this library (magic checked); size is the host's variable.
            let Some(s) = saved(FMUState) else {
                return inst.error(F, "FMUState is NULL or not an FMU state of this FMU");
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
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializeFMUState";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_STATE, |inst| {
            // SAFETY: FMUState produced by this library (magic checked).
            let Some(s) = saved(FMUState) else {
                return inst.error(F, "FMUState is NULL or not an FMU state of this FMU");
            };
            let bytes = s.serialize();
            if size != bytes.len() {
                return inst.error(
                    F,
                    &format!(
                        "size {size} bytes, the state needs {} (fmi3SerializedFMUStateSize)",
                        bytes.len()
                    ),
                );
            }
            // SAFETY: the host provides `size` writable bytes (FMI contract); NULL rejected.
            let Some(out) = core::slice_mut(serializedState, size) else {
                return inst.error(F, "serializedState = NULL");
            };
            out.copy_from_slice(&bytes);
            Status::Ok
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3DeserializeFMUState";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_STATE, |inst| {
            // SAFETY: the host passes `size` readable bytes and its fmi3FMUState variable (FMI contract).
            let Some(bytes) = core::slice(serializedState, size) else {
                return inst.error(F, "serializedState = NULL");
            };
            let Some(slot) = FMUState.as_mut() else {
                return inst.error(F, "FMUState = NULL");
            };
            let s = match SavedState::deserialize(bytes) {
                Ok(s) => s,
                Err(e) => return inst.error(F, &e),
            };
            if let Err(e) = inst.session.validate_state(&s.bytes) {
                return inst.error(F, &e.to_string());
            }
            if !slot.is_null() {
                // SAFETY: a non-NULL *FMUState is a state of this library to overwrite (FMI contract).
                let Some(old) = saved(*slot) else {
                    return inst.error(F, "*FMUState is not an FMU state of this FMU");
                };
                *old = s;
            } else {
                *slot = Box::into_raw(Box::new(s)) as fmi3FMUState;
            }
            Status::Ok
        })
    }
}

// ------------------------------------------------------------------ derivatives, configuration (not provided)

macro_rules! unsupported {
    ($fname:ident, $why:literal, $($arg:ident : $ty:ty),*) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            const F: &str = stringify!($fname);
            $(let _ = $arg;)*
            // SAFETY: see `with_instance`; no argument is dereferenced.
            unsafe { core::with_instance(instance, F, st::ALIVE, |inst| inst.unsupported(F, $why)) }
        }
    };
}

unsupported!(fmi3GetDirectionalDerivative, "providesDirectionalDerivatives=\"false\"", unknowns: *const u32, nUnknowns: usize, knowns: *const u32, nKnowns: usize, seed: *const f64, nSeed: usize, sensitivity: *mut f64, nSensitivity: usize);
unsupported!(fmi3GetAdjointDerivative, "providesAdjointDerivatives=\"false\"", unknowns: *const u32, nUnknowns: usize, knowns: *const u32, nKnowns: usize, seed: *const f64, nSeed: usize, sensitivity: *mut f64, nSensitivity: usize);
unsupported!(fmi3EnterConfigurationMode, "no structural parameters",);
unsupported!(fmi3ExitConfigurationMode, "no structural parameters",);
unsupported!(fmi3GetOutputDerivatives, "maxOutputDerivativeOrder=\"0\"", valueReferences: *const u32, nValueReferences: usize, orders: *const i32, values: *mut f64, nValues: usize);
unsupported!(
    fmi3EnterContinuousTimeMode,
    "Model Exchange function; this is a Co-Simulation FMU",
);
unsupported!(fmi3CompletedIntegratorStep, "Model Exchange function; this is a Co-Simulation FMU", noSetFMUStatePriorToCurrentPoint: bool, enterEventMode: *mut bool, terminateSimulation: *mut bool);
unsupported!(fmi3SetTime, "Model Exchange function; this is a Co-Simulation FMU", time: f64);
unsupported!(fmi3SetContinuousStates, "Model Exchange function; this is a Co-Simulation FMU", continuousStates: *const f64, nContinuousStates: usize);
unsupported!(fmi3GetContinuousStateDerivatives, "Model Exchange function; this is a Co-Simulation FMU", derivatives: *mut f64, nContinuousStates: usize);
unsupported!(fmi3GetEventIndicators, "Model Exchange function; this is a Co-Simulation FMU", eventIndicators: *mut f64, nEventIndicators: usize);
unsupported!(fmi3GetContinuousStates, "Model Exchange function; this is a Co-Simulation FMU", continuousStates: *mut f64, nContinuousStates: usize);
unsupported!(fmi3GetNominalsOfContinuousStates, "Model Exchange function; this is a Co-Simulation FMU", nominals: *mut f64, nContinuousStates: usize);
unsupported!(fmi3GetNumberOfEventIndicators, "Model Exchange function; this is a Co-Simulation FMU", nEventIndicators: *mut usize);
unsupported!(fmi3GetNumberOfContinuousStates, "Model Exchange function; this is a Co-Simulation FMU", nContinuousStates: *mut usize);
unsupported!(fmi3ActivateModelPartition, "Scheduled Execution function; this is a Co-Simulation FMU", clockReference: u32, activationTime: f64);

// ------------------------------------------------------------------ stepping

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    _noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    let (t, h) = (currentCommunicationPoint, communicationStepSize);
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_instance(instance, F, M_DO_STEP, |inst| {
            // SAFETY: the four outputs are the host's variables (FMI contract); NULL rejected.
            let (Some(ev), Some(term), Some(early), Some(lst)) = (
                eventHandlingNeeded.as_mut(),
                terminateSimulation.as_mut(),
                earlyReturn.as_mut(),
                lastSuccessfulTime.as_mut(),
            ) else {
                return inst.error(F, "eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime = NULL");
            };
            *ev = false;
            *term = false;
            *early = false;
            if let Err(e) = inst.session.check_step(t, h) {
                *lst = inst.session.last_successful_time;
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
                    Status::Discard
                }
                Err(e) => inst.error(F, &e.to_string()),
            };
            *lst = inst.session.last_successful_time;
            inst.last_step_status = s;
            s
        })
    }
}
