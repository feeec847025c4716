//! The FMI 3.0 Co-Simulation C ABI: every function of `fmi3Functions.h` (Model Exchange, Scheduled Execution,
//! clocks and the types this FMU does not declare return Error with a message). Each function converts its
//! arguments and calls [`crate::core`] inside the call guard [`core::with_instance`].
#![allow(non_snake_case, non_camel_case_types)]

use crate::core::{self, st, Abi, Instantiate, Logger, StateSlot, Status};
use biped_cosim::cosim::FmiVersion;
use std::ffi::{c_char, c_void};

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

static ABI: Abi = Abi {
    version: FmiVersion::Fmi3,
    token_arg: "instantiationToken",
    resource_arg: "resourcePath",
    state_arg: "FMUState",
    serialized_size_fn: "fmi3SerializedFMUStateSize",
    discarded_step: st::STEP,
};

const M_SET_DEBUG: u32 = st::ALIVE;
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
        core::with_call(
            instance,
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
                    Ok(names) => inst.set_debug_logging(F, loggingOn, &names),
                    Err(e) => inst.error(F, e),
                }
            },
        )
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
        let logger = Logger::Fmi3 {
            cb: logMessage,
            env: instanceEnvironment,
        };
        core::refuse_instantiate(logger, "fmi3InstantiateModelExchange")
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
        let logger = Logger::Fmi3 {
            cb: logMessage,
            env: instanceEnvironment,
        };
        core::refuse_instantiate(logger, "fmi3InstantiateScheduledExecution")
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
    // Allowed but never used: doStep always completes or discards.
    _earlyReturnAllowed: fmi3Boolean,
    _requiredIntermediateVariables: *const fmi3ValueReference,
    _nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: Option<core::Fmi3LogFn>,
    _intermediateUpdate: *mut c_void,
) -> fmi3Instance {
    core::guarded(std::ptr::null_mut(), || {
        let args = Instantiate {
            // SAFETY: the three strings are NULL or NUL-terminated (FMI contract).
            name: unsafe { core::string(instanceName) }.unwrap_or(""),
            refused: None,
            // SAFETY: as above.
            token: unsafe { core::string(instantiationToken) },
            // SAFETY: as above.
            resources: unsafe { core::string(resourcePath) },
            logger: Logger::Fmi3 {
                cb: logMessage,
                env: instanceEnvironment,
            },
            logging_on: loggingOn,
            event_mode_used: eventModeUsed,
        };
        core::instantiate(&ABI, "fmi3InstantiateCoSimulation", args)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: `instance` comes from fmi3InstantiateCoSimulation (FMI contract); see `free_instance`.
    unsafe { core::free_instance(instance, "fmi3FreeInstance") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3EnterInitializationMode";
    let stop = stopTimeDefined.then_some(stopTime);
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_call(
            instance,
            F,
            M_ENTER_INIT,
            |log| {
                log.arg("toleranceDefined", toleranceDefined)
                    .arg("tolerance", tolerance)
                    .arg("startTime", startTime)
                    .arg("stopTimeDefined", stopTimeDefined)
                    .arg("stopTime", stopTime);
            },
            |inst| match inst.setup_experiment(F, startTime, stop) {
                Status::Ok => inst.enter_initialization(),
                s => s,
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(instance, F, M_EXIT_INIT, |inst| inst.exit_initialization(F)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterEventMode";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(instance, F, M_ENTER_EVENT, |inst| inst.enter_event_mode(F)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterStepMode";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(instance, F, M_EVENT, |inst| inst.enter_step_mode()) }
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
        core::with_call(
            instance,
            F,
            M_EVENT,
            |log| {
                log.debug("discreteStatesNeedUpdate", discreteStatesNeedUpdate)
                    .debug("terminateSimulation", terminateSimulation)
                    .debug(
                        "nominalsOfContinuousStatesChanged",
                        nominalsOfContinuousStatesChanged,
                    )
                    .debug(
                        "valuesOfContinuousStatesChanged",
                        valuesOfContinuousStatesChanged,
                    )
                    .debug("nextEventTimeDefined", nextEventTimeDefined)
                    .debug("nextEventTime", nextEventTime);
            },
            |_| {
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
                Status::Ok
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EvaluateDiscreteStates";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(instance, F, M_EVENT | M_DO_STEP, |_| Status::Ok) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3Terminate";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(instance, F, M_TERMINATE, |inst| inst.terminate()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3Reset";
    // SAFETY: see `with_instance`.
    unsafe { core::with_instance(instance, F, M_RESET, |inst| inst.reset(F)) }
}

// ------------------------------------------------------------------ get / set

/// Get or set of a declared type: `fname(allowed states, values array type, its conversion, core call)`. An
/// array's value reference stands for its N values (nValues counts the elements).
macro_rules! get_set {
    ($($fname:ident($mask:ident, $values:ty, $slice:ident, $call:ident, $input:literal);)+) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $fname(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: $values,
            nValues: usize,
        ) -> fmi3Status {
            const F: &str = stringify!($fname);
            // SAFETY: see `with_instance`.
            unsafe {
                core::with_call(instance, F, $mask, |log| {
                    log.list("valueReferences", core::slice(valueReferences, nValueReferences))
                        .arg("nValueReferences", nValueReferences);
                    if $input {
                        log.list("values", core::slice(values as *const _, nValues));
                    }
                    log.arg("nValues", nValues);
                }, |inst| {
                    // SAFETY: the host passes the arrays with the given lengths (FMI contract); NULL rejected.
                    let (Some(vrs), Some(values)) =
                        (core::slice(valueReferences, nValueReferences), core::$slice(values, nValues))
                    else {
                        return inst.error(F, "valueReferences or values = NULL with a non-zero count");
                    };
                    let s = inst.$call(F, vrs, values);
                    if !$input {
                        inst.log_returned(F, s, values);
                    }
                    s
                })
            }
        }
    )+};
}

get_set! {
    fmi3GetFloat64(M_GET, *mut fmi3Float64, slice_mut, get_fmi3, false);
    fmi3GetInt32(M_GET, *mut fmi3Int32, slice_mut, get_fmi3, false);
    fmi3GetBoolean(M_GET, *mut fmi3Boolean, slice_mut, get_fmi3, false);
    fmi3SetFloat64(M_SET, *const fmi3Float64, slice, set_fmi3, true);
    fmi3SetInt32(M_SET, *const fmi3Int32, slice, set_fmi3, true);
    fmi3SetBoolean(M_SET, *const fmi3Boolean, slice, set_fmi3, true);
}

core::absent_type! { "valueReferences = NULL with nValueReferences > 0";
    fmi3GetFloat32("Float32", M_GET, values: *mut f32, nValues: usize);
    fmi3GetInt8("Int8", M_GET, values: *mut i8, nValues: usize);
    fmi3GetUInt8("UInt8", M_GET, values: *mut u8, nValues: usize);
    fmi3GetInt16("Int16", M_GET, values: *mut i16, nValues: usize);
    fmi3GetUInt16("UInt16", M_GET, values: *mut u16, nValues: usize);
    fmi3GetUInt32("UInt32", M_GET, values: *mut u32, nValues: usize);
    fmi3GetInt64("Int64", M_GET, values: *mut i64, nValues: usize);
    fmi3GetUInt64("UInt64", M_GET, values: *mut u64, nValues: usize);
    fmi3GetString("String", M_GET, values: *mut fmi3String, nValues: usize);
    fmi3GetBinary("Binary", M_GET, valueSizes: *mut usize, values: *mut *const u8, nValues: usize);
    fmi3GetClock("Clock", M_GET, values: *mut bool);
    fmi3SetFloat32("Float32", M_SET, values: *const f32, nValues: usize);
    fmi3SetInt8("Int8", M_SET, values: *const i8, nValues: usize);
    fmi3SetUInt8("UInt8", M_SET, values: *const u8, nValues: usize);
    fmi3SetInt16("Int16", M_SET, values: *const i16, nValues: usize);
    fmi3SetUInt16("UInt16", M_SET, values: *const u16, nValues: usize);
    fmi3SetUInt32("UInt32", M_SET, values: *const u32, nValues: usize);
    fmi3SetInt64("Int64", M_SET, values: *const i64, nValues: usize);
    fmi3SetUInt64("UInt64", M_SET, values: *const u64, nValues: usize);
    fmi3SetString("String", M_SET, values: *const fmi3String, nValues: usize);
    fmi3SetBinary("Binary", M_SET, valueSizes: *const usize, values: *const *const u8, nValues: usize);
    fmi3SetClock("Clock", M_SET, values: *const bool);
    fmi3GetIntervalDecimal("Clock", M_GET, intervals: *mut f64, qualifiers: *mut i32);
    fmi3GetIntervalFraction("Clock", M_GET, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut i32);
    fmi3GetShiftDecimal("Clock", M_GET, shifts: *mut f64);
    fmi3GetShiftFraction("Clock", M_GET, counters: *mut u64, resolutions: *mut u64);
    fmi3SetIntervalDecimal("Clock", M_SET, intervals: *const f64);
    fmi3SetIntervalFraction("Clock", M_SET, counters: *const u64, resolutions: *const u64);
    fmi3SetShiftDecimal("Clock", M_SET, shifts: *const f64);
    fmi3SetShiftFraction("Clock", M_SET, counters: *const u64, resolutions: *const u64);
}

// ------------------------------------------------------------------ dependencies

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3GetNumberOfVariableDependencies";
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_call(
            instance,
            F,
            st::ALIVE,
            |log| {
                log.arg("valueReference", valueReference)
                    .debug("nDependencies", nDependencies);
            },
            |inst| {
                let d = match inst.fmi3_output_dependencies(F, valueReference) {
                    Ok(d) => d,
                    Err(s) => return s,
                };
                // SAFETY: nDependencies is the host's variable (FMI contract); NULL rejected.
                let Some(out) = nDependencies.as_mut() else {
                    return inst.error(F, "nDependencies = NULL");
                };
                *out = d.map_or(0, |d| d.len());
                Status::Ok
            },
        )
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
        core::with_call(
            instance,
            F,
            st::ALIVE,
            |log| {
                log.arg("dependent", dependent)
                    .arg("nDependencies", nDependencies);
            },
            |inst| {
                let d = match inst.fmi3_output_dependencies(F, dependent) {
                    Ok(d) => d.unwrap_or_default(),
                    Err(s) => return s,
                };
                if nDependencies != d.len() {
                    return inst.error(
                        F,
                        format_args!(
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
                for (i, (element, vr, element_of_vr)) in d.iter().enumerate() {
                    ed[i] = *element;
                    ind[i] = *vr;
                    ei[i] = *element_of_vr;
                    k[i] = FMI3_DEPENDENT;
                }
                Status::Ok
            },
        )
    }
}

// ------------------------------------------------------------------ FMU state

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3GetFMUState";
    // SAFETY: see `with_instance`; FMUState is the host's fmi3FMUState variable (FMI contract).
    unsafe {
        core::with_call(
            instance,
            F,
            M_STATE,
            |log| {
                log.debug("FMUState", FMUState);
            },
            |inst| inst.get_fmu_state(F, StateSlot::new(FMUState)),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3SetFMUState";
    // SAFETY: see `with_instance`; FMUState was produced by this library (FMI contract), magic checked.
    unsafe {
        core::with_call(
            instance,
            F,
            M_STATE,
            |log| {
                log.debug("FMUState", FMUState);
            },
            |inst| inst.set_fmu_state(F, core::saved(FMUState).as_deref()),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    const F: &str = "fmi3FreeFMUState";
    // SAFETY: see `with_instance`; FMUState is the host's fmi3FMUState variable (FMI contract).
    unsafe {
        core::with_call(
            instance,
            F,
            M_STATE,
            |log| {
                log.debug("FMUState", FMUState);
            },
            |inst| inst.free_fmu_state(F, StateSlot::new(FMUState)),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    const F: &str = "fmi3SerializedFMUStateSize";
    // SAFETY: see `with_instance`; FMUState produced by this library (magic checked), size is the host's
    // variable (FMI contract).
    unsafe {
        core::with_call(
            instance,
            F,
            M_STATE,
            |log| {
                log.debug("FMUState", FMUState).debug("size", size);
            },
            |inst| {
                let s = inst.serialized_size(F, core::saved(FMUState).as_deref(), size.as_mut());
                if let Some(n) = size.as_ref() {
                    inst.log_returned(F, s, &[*n]);
                }
                s
            },
        )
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
    // SAFETY: see `with_instance`; FMUState produced by this library (magic checked), `size` writable bytes
    // (FMI contract).
    unsafe {
        core::with_call(
            instance,
            F,
            M_STATE,
            |log| {
                log.debug("FMUState", FMUState)
                    .debug("serializedState", serializedState)
                    .arg("size", size);
            },
            |inst| {
                let buffer = core::slice_mut(serializedState, size);
                inst.serialize_fmu_state(F, core::saved(FMUState).as_deref(), buffer, size)
            },
        )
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
    // SAFETY: see `with_instance`; `size` readable bytes and the host's fmi3FMUState variable (FMI contract).
    unsafe {
        core::with_call(
            instance,
            F,
            M_STATE,
            |log| {
                log.debug("serializedState", serializedState)
                    .arg("size", size)
                    .debug("FMUState", FMUState);
            },
            |inst| {
                let bytes = core::slice(serializedState, size);
                inst.deserialize_fmu_state(F, bytes, StateSlot::new(FMUState))
            },
        )
    }
}

// ------------------------------------------------------------------ not provided

core::unsupported! { "providesDirectionalDerivatives=\"false\"";
    fmi3GetDirectionalDerivative(unknowns: *const u32, nUnknowns: usize, knowns: *const u32, nKnowns: usize,
        seed: *const f64, nSeed: usize, sensitivity: *mut f64, nSensitivity: usize);
}
core::unsupported! { "providesAdjointDerivatives=\"false\"";
    fmi3GetAdjointDerivative(unknowns: *const u32, nUnknowns: usize, knowns: *const u32, nKnowns: usize,
        seed: *const f64, nSeed: usize, sensitivity: *mut f64, nSensitivity: usize);
}
core::unsupported! { "no structural parameters";
    fmi3EnterConfigurationMode();
    fmi3ExitConfigurationMode();
}
core::unsupported! { "maxOutputDerivativeOrder=\"0\"";
    fmi3GetOutputDerivatives(valueReferences: *const u32, nValueReferences: usize, orders: *const i32,
        values: *mut f64, nValues: usize);
}
core::unsupported! { "Model Exchange function; this is a Co-Simulation FMU";
    fmi3EnterContinuousTimeMode();
    fmi3CompletedIntegratorStep(noSetFMUStatePriorToCurrentPoint: bool, enterEventMode: *mut bool,
        terminateSimulation: *mut bool);
    fmi3SetTime(time: f64);
    fmi3SetContinuousStates(continuousStates: *const f64, nContinuousStates: usize);
    fmi3GetContinuousStateDerivatives(derivatives: *mut f64, nContinuousStates: usize);
    fmi3GetEventIndicators(eventIndicators: *mut f64, nEventIndicators: usize);
    fmi3GetContinuousStates(continuousStates: *mut f64, nContinuousStates: usize);
    fmi3GetNominalsOfContinuousStates(nominals: *mut f64, nContinuousStates: usize);
    fmi3GetNumberOfEventIndicators(nEventIndicators: *mut usize);
    fmi3GetNumberOfContinuousStates(nContinuousStates: *mut usize);
}
core::unsupported! { "Scheduled Execution function; this is a Co-Simulation FMU";
    fmi3ActivateModelPartition(clockReference: u32, activationTime: f64);
}

// ------------------------------------------------------------------ stepping

#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    let (t, h) = (currentCommunicationPoint, communicationStepSize);
    // SAFETY: see `with_instance`.
    unsafe {
        core::with_call(
            instance,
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
            |inst| {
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
                let s = inst.do_step(F, t, h);
                *lst = inst.last_successful_time();
                s
            },
        )
    }
}
