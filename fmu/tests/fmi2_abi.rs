//! The FMI 2.0 C ABI called in-process the way a C host calls it: life cycle, the misuse suite (calls out of
//! order, NULL pointers, wrong GUID, invalid value references, NaN inputs, h <= 0, a jump of the communication
//! point, a second terminate, missing resources), panics, FMU state round trips and parallel instances.
mod common;

use biped_cosim::cosim::{biped_gait, kubir_arm, FmiVersion, ModelKind};
use biped_cosim_fmu::core::{self as fcore, st};
use biped_cosim_fmu::fmi2::*;
use common::*;
use std::ffi::CString;
use std::path::Path;

/// One instance with its logger; freed on drop.
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
    _cbs: Box<fmi2CallbackFunctions>,
}

impl Fmu {
    fn try_new(kind: ModelKind, guid: &CString, res: &Path) -> (Option<Fmu>, Box<Log>) {
        let log = Box::new(Log::default());
        let cbs = Box::new(fmi2_callbacks(&log));
        let name = CString::new(format!("{}1", kind.identifier())).unwrap();
        let loc = uri(res);
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c =
            unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), loc.as_ptr(), &*cbs, 0, 0) };
        if c.is_null() {
            (None, log)
        } else {
            (Some(Fmu { c, log, _cbs: cbs }), Box::new(Log::default()))
        }
    }
    fn new(kind: ModelKind) -> Fmu {
        let (f, log) = Fmu::try_new(kind, &token(kind, FmiVersion::Fmi2), &resources());
        f.unwrap_or_else(|| panic!("instantiate failed: {}", dump(&log)))
    }
    fn init(&self) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(
                fmi2ExitInitializationMode(self.c),
                OK,
                "{}",
                dump(&self.log)
            );
        }
    }
    fn step(&self, t: f64, h: f64) -> i32 {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: live instance, arrays of matching length.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(s, OK, "{}", dump(&self.log));
        out
    }
    fn set(&self, vrs: &[u32], vals: &[f64]) -> i32 {
        // SAFETY: live instance, arrays of matching length.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr()) }
    }
    fn state(&self) -> u32 {
        // SAFETY: live instance created by fmi2Instantiate.
        unsafe { (*(self.c as *const fcore::Instance)).state }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn arm_outputs() -> Vec<u32> {
    let v = kubir_arm::vrs();
    let mut o: Vec<u32> = v.q.to_vec();
    o.extend(v.qd);
    o.extend(v.servo_error);
    o.extend(v.joint_torque);
    o.extend(v.reaction_force);
    o.extend(v.grip_total);
    o
}

fn gait_outputs() -> Vec<u32> {
    let v = biped_gait::vrs();
    let mut o: Vec<u32> = v.q.to_vec();
    o.extend(v.tau);
    o.extend(v.zmp_actual);
    o.extend(v.shoulder[0]);
    o
}

/// Steps an arm with a set-point change and a payload; returns the outputs after every step.
fn run_arm(f: &Fmu, t0: f64, n: usize) -> Vec<Vec<f64>> {
    let v = kubir_arm::vrs();
    let outs = arm_outputs();
    let h = 1e-3;
    let mut rows = Vec::new();
    for k in 0..n {
        let t = t0 + k as f64 * h;
        let sp = if t >= 0.05 { 0.4 } else { 0.0 };
        assert_eq!(
            f.set(&[v.q_set[1], v.q_set[2], v.payload], &[sp, 0.5 * sp, 2.0]),
            OK,
            "{}",
            dump(&f.log)
        );
        assert_eq!(f.step(t, h), OK, "{}", dump(&f.log));
        rows.push(f.get(&outs));
    }
    rows
}

#[test]
fn life_cycle_of_both_models() {
    for kind in ModelKind::ALL {
        let f = Fmu::new(kind);
        f.init();
        for k in 0..100 {
            assert_eq!(f.step(k as f64 * 1e-3, 1e-3), OK, "{}", dump(&f.log));
        }
        let outs = if kind == ModelKind::KubirArm {
            arm_outputs()
        } else {
            gait_outputs()
        };
        assert!(f.get(&outs).iter().all(|x| x.is_finite()));
        assert!(
            (f.get(&[0])[0] - 0.1).abs() < 1e-12,
            "time variable follows the steps"
        );
        // SAFETY: live instance.
        unsafe { assert_eq!(fmi2Terminate(f.c), OK) };
    }
}

#[test]
fn instantiate_checks_name_guid_logger_and_resources() {
    let res = resources();
    let guid = token(ModelKind::KubirArm, FmiVersion::Fmi2);
    let (f, log) = Fmu::try_new(
        ModelKind::KubirArm,
        &CString::new("{00000000-0000-0000-0000-000000000000}").unwrap(),
        &res,
    );
    assert!(f.is_none());
    assert!(contains(&log, "matches no model"), "{}", dump(&log));
    // The FMI 3 token is not an FMI 2 GUID.
    let (f, _) = Fmu::try_new(
        ModelKind::KubirArm,
        &token(ModelKind::KubirArm, FmiVersion::Fmi3),
        &res,
    );
    assert!(f.is_none());
    // Missing robot data.
    let empty = res.parent().unwrap().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let (f, log) = Fmu::try_new(ModelKind::KubirArm, &guid, &empty);
    assert!(f.is_none());
    assert!(
        contains(&log, "kubir2.toml not found in the FMU resources"),
        "{}",
        dump(&log)
    );
    // Invalid robot data.
    let bad = res.parent().unwrap().join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(bad.join("kubir2.toml"), "[geometry]\na1 = \"long\"\n").unwrap();
    let (f, log) = Fmu::try_new(ModelKind::KubirArm, &guid, &bad);
    assert!(f.is_none());
    assert!(contains(&log, "is invalid"), "{}", dump(&log));
    // Resource location forms: file:/ and percent-encoded.
    let spaced = res.parent().unwrap().join("with space");
    std::fs::create_dir_all(&spaced).unwrap();
    ModelKind::KubirArm.write_resources(&spaced).unwrap();
    std::fs::write(
        spaced.join("kubir2.toml"),
        ModelKind::KubirArm.default_resource(),
    )
    .unwrap();
    let log = Box::new(Log::default());
    let cbs = fmi2_callbacks(&log);
    let loc = CString::new(format!(
        "file:{}",
        spaced.display().to_string().replace(' ', "%20")
    ))
    .unwrap();
    let name = c"arm";
    // SAFETY: valid arguments; instance freed below.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), loc.as_ptr(), &cbs, 0, 0);
        assert!(!c.is_null(), "{}", dump(&log));
        fmi2FreeInstance(c);
        // Empty name, Model Exchange, NULL callbacks, NULL logger, NULL GUID.
        assert!(
            fmi2Instantiate(c"".as_ptr(), 1, guid.as_ptr(), loc.as_ptr(), &cbs, 0, 0).is_null()
        );
        assert!(
            fmi2Instantiate(std::ptr::null(), 1, guid.as_ptr(), loc.as_ptr(), &cbs, 0, 0).is_null()
        );
        assert!(
            fmi2Instantiate(name.as_ptr(), 0, guid.as_ptr(), loc.as_ptr(), &cbs, 0, 0).is_null()
        );
        assert!(contains(&log, "only Co-Simulation"));
        assert!(fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            loc.as_ptr(),
            std::ptr::null(),
            0,
            0
        )
        .is_null());
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            ..fmi2_callbacks(&log)
        };
        assert!(fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            loc.as_ptr(),
            &no_logger,
            0,
            0
        )
        .is_null());
        assert!(
            fmi2Instantiate(name.as_ptr(), 1, std::ptr::null(), loc.as_ptr(), &cbs, 0, 0).is_null()
        );
        assert!(fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &cbs,
            0,
            0
        )
        .is_null());
        assert!(fmi2Instantiate(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            c"http://example.org/r".as_ptr(),
            &cbs,
            0,
            0
        )
        .is_null());
    }
}

#[test]
fn calls_out_of_order_are_illegal_and_terminate() {
    let f = Fmu::new(ModelKind::KubirArm);
    // doStep before initialisation.
    assert_eq!(f.step(0.0, 1e-3), ERROR);
    assert!(
        contains(&f.log, "fmi2DoStep: Illegal call sequence"),
        "{}",
        dump(&f.log)
    );
    assert_eq!(f.state(), st::TERMINATED);
    // Terminated: stepping and initialising stay illegal, getting is allowed, reset recovers.
    assert_eq!(f.step(0.0, 1e-3), ERROR);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), ERROR);
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(f.state(), st::INSTANTIATED);
        // Exit before enter.
        assert_eq!(fmi2ExitInitializationMode(f.c), ERROR);
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
        // SetupExperiment after initialisation.
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
        assert_eq!(fmi2Terminate(f.c), OK);
        // Second terminate.
        assert_eq!(fmi2Terminate(f.c), ERROR);
        assert!(contains(&f.log, "fmi2Terminate: Illegal call sequence"));
        // CancelStep is never allowed (no asynchronous steps).
        assert_eq!(fmi2CancelStep(f.c), ERROR);
    }
}

#[test]
fn null_pointers_invalid_references_and_nan_are_errors() {
    let v = kubir_arm::vrs();
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    let mut x = 0.0;
    // SAFETY: deliberately NULL arrays with non-zero counts: the FMU must reject them without reading.
    unsafe {
        assert_eq!(
            fmi2GetReal(std::ptr::null_mut(), [1u32].as_ptr(), 1, &mut x),
            ERROR
        );
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 1e-3, 0), ERROR);
        fmi2FreeInstance(std::ptr::null_mut());
        assert_eq!(fmi2GetReal(f.c, std::ptr::null(), 1, &mut x), ERROR);
        assert!(contains(&f.log, "NULL"));
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
        assert_eq!(
            fmi2GetReal(f.c, [v.q[0]].as_ptr(), 1, std::ptr::null_mut()),
            ERROR
        );
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
        // Zero-length calls with NULL are fine.
        assert_eq!(
            fmi2GetReal(f.c, std::ptr::null(), 0, std::ptr::null_mut()),
            OK
        );
        // Invalid value reference.
        assert_eq!(fmi2GetReal(f.c, [100_000u32].as_ptr(), 1, &mut x), ERROR);
        assert!(
            contains(&f.log, "unknown value reference 100000"),
            "{}",
            dump(&f.log)
        );
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
    }
    // NaN input, and an input set that fails changes nothing.
    let before = f.get(&[v.q_set[0]]);
    assert_eq!(f.set(&[v.q_set[0], v.q_set[1]], &[0.2, f64::NAN]), ERROR);
    assert!(contains(&f.log, "non-finite value NaN"), "{}", dump(&f.log));
    assert_eq!(f.get(&[v.q_set[0]]), before);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    f.init();
    // Setting an output or a fixed parameter after initialisation.
    assert_eq!(f.set(&[v.q[0]], &[1.0]), ERROR);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    f.init();
    assert_eq!(f.set(&[v.q0[0]], &[0.1]), ERROR);
    assert!(
        contains(&f.log, "cannot be set after initialization"),
        "{}",
        dump(&f.log)
    );
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    // ... but before it, yes; and out of range is rejected.
    assert_eq!(f.set(&[v.q0[0]], &[0.1]), OK);
    assert_eq!(f.set(&[v.payload], &[-1.0]), ERROR);
}

#[test]
fn a_value_reference_of_another_type_is_an_error() {
    let v = biped_gait::vrs();
    let f = Fmu::new(ModelKind::BipedGait);
    f.init();
    let mut x = 0.0;
    // SAFETY: live instance, arrays of length 1.
    unsafe { assert_eq!(fmi2GetReal(f.c, [v.n_steps].as_ptr(), 1, &mut x), ERROR) };
    assert!(
        contains(&f.log, "is of type Integer, not Real"),
        "{}",
        dump(&f.log)
    );
}

#[test]
fn step_size_and_communication_point_are_checked() {
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    assert_eq!(f.step(0.0, 0.0), ERROR);
    assert!(contains(&f.log, "must be > 0"));
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    f.init();
    assert_eq!(f.step(0.0, -1e-3), ERROR);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    f.init();
    assert_eq!(f.step(0.0, f64::NAN), ERROR);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    f.init();
    // Accumulated t += h jitters in the last bits: accepted.
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(f.step(t, 0.1e-2), OK, "{}", dump(&f.log));
        t += 0.1e-2;
    }
    assert_ne!(t, 1.0, "the accumulated time really jitters");
    assert_eq!(f.step(1.0 + 1e-14, 1e-3), OK);
    // A jump of the communication point.
    assert_eq!(f.step(1.5, 1e-3), ERROR);
    assert!(
        contains(&f.log, "differs from the FMU time"),
        "{}",
        dump(&f.log)
    );
}

#[test]
fn unsupported_functions_return_error_with_a_message() {
    let f = Fmu::new(ModelKind::BipedGait);
    f.init();
    // SAFETY: live instance; the unsupported functions do not read their arguments.
    unsafe {
        assert_eq!(
            fmi2GetDirectionalDerivative(
                f.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut()
            ),
            ERROR
        );
        assert!(contains(&f.log, "not supported"));
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(fmi2SetTime(f.c, 0.0), ERROR);
        assert!(contains(&f.log, "Model Exchange"));
        assert_eq!(fmi2Reset(f.c), OK);
        assert_eq!(
            fmi2GetString(f.c, [1u32].as_ptr(), 1, std::ptr::null_mut()),
            ERROR
        );
    }
}

#[test]
fn a_panic_becomes_fatal_and_only_free_remains() {
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    // SAFETY: live instance; the closure panics inside the guard used by every export.
    let s = unsafe {
        fcore::with_instance(f.c, "fmi2Test", st::ALIVE, |_| {
            panic!("injected failure 42")
        })
    };
    assert_eq!(s, FATAL);
    assert!(
        contains(&f.log, "internal error (panic): injected failure 42"),
        "{}",
        dump(&f.log)
    );
    assert_eq!(f.step(0.0, 1e-3), FATAL);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), FATAL) };
    // Drop frees it.
}

#[test]
fn logging_uses_the_percent_s_format_and_honours_categories() {
    let f = Fmu::new(ModelKind::KubirArm);
    // SAFETY: live instance, valid category strings.
    unsafe {
        let cats = [c"logCalls".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()), OK);
        f.init();
        assert!(
            contains(&f.log, "0|logCalls|fmi2ExitInitializationMode"),
            "{}",
            dump(&f.log)
        );
        let bad = [c"logNothing".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, bad.as_ptr()), ERROR);
        assert!(contains(&f.log, "unknown log category \"logNothing\""));
        assert_eq!(fmi2Reset(f.c), OK);
        // All categories off: even errors stay silent.
        assert_eq!(fmi2SetDebugLogging(f.c, 0, 0, std::ptr::null()), OK);
        let n = f.log.lock().unwrap().len();
        assert_eq!(f.step(0.0, 1e-3), ERROR);
        assert_eq!(f.log.lock().unwrap().len(), n);
    }
    // A message with format directives reaches the host verbatim (it is an argument, not the format).
    let g = Fmu::new(ModelKind::KubirArm);
    // SAFETY: live instance, valid category strings.
    unsafe {
        let evil = [c"%s%n%d".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(g.c, 1, 1, evil.as_ptr()), ERROR);
    }
    assert!(
        contains(
            &g.log,
            "3|logStatusError|fmi2SetDebugLogging: unknown log category \"%s%n%d\""
        ),
        "{}",
        dump(&g.log)
    );
}

#[test]
fn an_unreachable_walk_is_refused_at_initialisation() {
    // BipedGait solves its walk when initialisation ends: S_x = 0.8 m makes the legs too short, so
    // ExitInitializationMode fails with the reason instead of a later step.
    let v = biped_gait::vrs();
    let f = Fmu::new(ModelKind::BipedGait);
    assert_eq!(f.set(&[v.walk[0]], &[0.8]), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), ERROR);
    }
    assert!(contains(&f.log, "unreachable"), "{}", dump(&f.log));
    assert!(contains(&f.log, "leg"), "{}", dump(&f.log));
}

#[test]
fn a_step_that_cannot_complete_is_discarded_with_the_last_successful_time() {
    // A KubirArm set-point outside the joint range cannot be followed: the step is discarded and the arm stays
    // at its start.
    let v = kubir_arm::vrs();
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    let h = 1e-3;
    for k in 0..5 {
        assert_eq!(f.step(k as f64 * h, h), OK);
    }
    let before = f.get(&v.q);
    assert_eq!(f.set(&[v.q_set[1]], &[10.0]), OK);
    let t = 5.0 * h;
    assert_eq!(f.step(t, h), DISCARD, "{}", dump(&f.log));
    assert!(
        contains(&f.log, "q_set") || contains(&f.log, "range"),
        "{}",
        dump(&f.log)
    );
    let mut lst = 0.0;
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut lst), OK);
        assert!(
            lst >= t && lst < t + h,
            "last successful time {lst} in [{t}, {})",
            t + h
        );
        assert_eq!(f.get(&v.q), before, "nothing of the discarded step is kept");
        assert_eq!(f.state(), st::STEP_FAILED);
        assert_eq!(
            f.step(lst, h),
            ERROR,
            "no doStep after a discarded step in FMI 2"
        );
        assert_eq!(fmi2Reset(f.c), OK);
    }
}

#[test]
fn fmu_state_round_trip_continues_bit_for_bit() {
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    run_arm(&f, 0.0, 100);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: live instance; state pointers managed per the standard.
    let bytes = unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut s), OK);
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut size), OK);
        let mut b = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr(), size), OK);
        assert_eq!(
            fmi2SerializeFMUstate(f.c, s, b.as_mut_ptr(), size - 1),
            ERROR,
            "wrong size rejected"
        );
        assert_eq!(fmi2Reset(f.c), OK);
        f.init();
        run_arm(&f, 0.0, 100);
        b
    };
    let reference = run_arm(&f, 0.1, 200);
    // Same instance, restored from the in-memory state.
    // SAFETY: live instance and state.
    unsafe { assert_eq!(fmi2SetFMUstate(f.c, s), OK) };
    assert_eq!(run_arm(&f, 0.1, 200), reference);
    // Another instance, restored from the bytes.
    let g = Fmu::new(ModelKind::KubirArm);
    let mut s2: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instance; bytes from fmi2SerializeFMUstate.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, bytes.as_ptr(), bytes.len(), &mut s2),
            OK,
            "{}",
            dump(&g.log)
        );
        assert_eq!(fmi2SetFMUstate(g.c, s2), OK, "{}", dump(&g.log));
    }
    let again = run_arm(&g, 0.1, 200);
    assert_eq!(again.len(), reference.len());
    for (a, b) in again.iter().zip(&reference) {
        assert!(
            a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
            "bit-identical continuation"
        );
    }
    // A state of another model, or corrupted bytes, is rejected.
    let gait = Fmu::new(ModelKind::BipedGait);
    let mut s3: fmi2FMUstate = std::ptr::null_mut();
    let mut corrupt = bytes.clone();
    let mid = corrupt.len() / 2;
    corrupt[mid] ^= 1;
    // SAFETY: live instances; byte buffers valid.
    unsafe {
        assert_eq!(
            fmi2DeSerializeFMUstate(gait.c, bytes.as_ptr(), bytes.len(), &mut s3),
            ERROR
        );
        assert!(
            contains(&gait.log, "state of model \"KubirArm\""),
            "{}",
            dump(&gait.log)
        );
        assert_eq!(
            fmi2DeSerializeFMUstate(g.c, corrupt.as_ptr(), corrupt.len(), &mut s3),
            ERROR
        );
        assert!(contains(&g.log, "checksum"));
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), OK);
        assert!(s.is_null());
        assert_eq!(fmi2FreeFMUstate(g.c, &mut s2), OK);
    }
}

#[test]
fn reset_gives_the_results_of_a_fresh_instance() {
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    let a = run_arm(&f, 0.0, 80);
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi2Reset(f.c), OK) };
    f.init();
    assert_eq!(run_arm(&f, 0.0, 80), a);
}

#[test]
fn hundred_instances_in_parallel_threads_match_one_alone() {
    let alone = {
        let f = Fmu::new(ModelKind::KubirArm);
        f.init();
        run_arm(&f, 0.0, 300)
    };
    let gait_alone = {
        let f = Fmu::new(ModelKind::BipedGait);
        f.init();
        (0..300)
            .map(|k| {
                assert_eq!(f.step(k as f64 * 1e-3, 1e-3), OK);
                f.get(&gait_outputs())
            })
            .collect::<Vec<_>>()
    };
    let results: Vec<(ModelKind, Vec<Vec<f64>>)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..100)
            .map(|i| {
                s.spawn(move || {
                    let kind = if i % 2 == 0 {
                        ModelKind::KubirArm
                    } else {
                        ModelKind::BipedGait
                    };
                    let f = Fmu::new(kind);
                    f.init();
                    let rows = if kind == ModelKind::KubirArm {
                        run_arm(&f, 0.0, 300)
                    } else {
                        (0..300)
                            .map(|k| {
                                assert_eq!(f.step(k as f64 * 1e-3, 1e-3), OK);
                                f.get(&gait_outputs())
                            })
                            .collect()
                    };
                    (kind, rows)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (kind, rows) in results {
        let expected = if kind == ModelKind::KubirArm {
            &alone
        } else {
            &gait_alone
        };
        assert!(
            rows == *expected,
            "{kind:?} instance differs from one alone"
        );
    }
}

#[test]
fn log_calls_gives_every_call_with_its_arguments_truncated_after_eight_values() {
    let v = kubir_arm::vrs();
    let f = Fmu::new(ModelKind::KubirArm);
    f.init();
    let base: Vec<u32> = [v.base_acc, v.base_omega, v.base_alpha]
        .iter()
        .flatten()
        .copied()
        .collect();
    let vals: Vec<f64> = (0..9).map(|i| 0.125 * i as f64).collect();
    // logCalls off (the default with loggingOn = false): nothing is logged, nothing is formatted
    assert_eq!(f.set(&base, &vals), OK);
    assert!(!contains(&f.log, "logCalls"), "{}", dump(&f.log));
    // SAFETY: live instance, valid category strings.
    unsafe {
        let cats = [c"logCalls".as_ptr()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()), OK);
    }
    assert_eq!(f.set(&base, &vals), OK);
    let vrs: Vec<String> = base.iter().take(8).map(u32::to_string).collect();
    let expected = format!(
        "0|logCalls|fmi2SetReal(vr = [{}, … (1 more)], nvr = 9, value = [0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, … (1 more)])",
        vrs.join(", ")
    );
    assert!(contains(&f.log, &expected), "{expected}\n{}", dump(&f.log));
    assert_eq!(f.step(0.0, 1e-3), OK);
    assert!(
        contains(
            &f.log,
            "0|logCalls|fmi2DoStep(currentCommunicationPoint = 0, communicationStepSize = 0.001, noSetFMUStatePriorToCurrentPoint = 1)"
        ),
        "{}",
        dump(&f.log)
    );
    let q = f.get(&v.q);
    let shown: Vec<String> = q.iter().map(f64::to_string).collect();
    assert!(
        contains(
            &f.log,
            &format!(
                "0|logCalls|fmi2GetReal returned Ok, values = [{}]",
                shown.join(", ")
            )
        ),
        "{}",
        dump(&f.log)
    );
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut 0.0), OK);
        assert_eq!(fmi2Terminate(f.c), OK);
    }
    assert!(contains(
        &f.log,
        "0|logCalls|fmi2GetRealStatus(s = 2, value = 0x"
    ));
    assert!(contains(&f.log, "0|logCalls|fmi2Terminate()"));
}
