//! The FMI 3.0 C ABI called in-process: life cycle, event mode, misuse, dependencies and FMU state.
mod common;

use biped_cosim::cosim::{biped_gait, kubir_arm, FmiVersion, ModelKind};
use biped_cosim_fmu::fmi3::*;
use common::*;
use std::ffi::{c_void, CString};

struct Fmu {
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu {
    fn try_new(
        kind: ModelKind,
        token: &CString,
        path: &CString,
        event_mode: bool,
    ) -> (Option<Fmu>, Box<Log>) {
        let log = Box::new(Log::default());
        let name = CString::new(kind.identifier()).unwrap();
        // SAFETY: valid strings and a logger environment that outlives the instance.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                path.as_ptr(),
                false,
                false,
                event_mode,
                false,
                std::ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(fmi3_logger),
                std::ptr::null_mut(),
            )
        };
        if c.is_null() {
            (None, log)
        } else {
            (Some(Fmu { c, log }), Box::new(Log::default()))
        }
    }
    fn new(kind: ModelKind, event_mode: bool) -> Fmu {
        // FMI 3 passes a native path with a trailing separator.
        let res = resources();
        let path = CString::new(format!("{}/", res.display())).unwrap();
        let (f, log) = Fmu::try_new(kind, &token(kind, FmiVersion::Fmi3), &path, event_mode);
        f.unwrap_or_else(|| panic!("instantiate failed: {}", dump(&log)))
    }
    fn init(&self) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0),
                OK
            );
            assert_eq!(
                fmi3ExitInitializationMode(self.c),
                OK,
                "{}",
                dump(&self.log)
            );
        }
    }
    fn step(&self, t: f64, h: f64) -> (i32, f64) {
        let (mut ev, mut term, mut early, mut lst) = (true, true, true, -1.0);
        // SAFETY: live instance, valid output pointers.
        let s = unsafe { fmi3DoStep(self.c, t, h, true, &mut ev, &mut term, &mut early, &mut lst) };
        if s == OK {
            assert!(!ev && !term && !early);
        }
        (s, lst)
    }
    /// The values of FMI 3 value references denoting `n` values (an array counts its elements).
    fn get_n(&self, vrs: &[u32], n: usize) -> Vec<f64> {
        let mut out = vec![0.0; n];
        // SAFETY: live instance, arrays of matching length.
        let s =
            unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        assert_eq!(s, OK, "{}", dump(&self.log));
        out
    }
    /// The values of an array, addressed by its FMI 3 value reference (that of its first element).
    fn array<const N: usize>(&self, elements: [u32; N]) -> Vec<f64> {
        self.get_n(&[elements[0]], N)
    }
    /// The independents of an output: its count, then the arrays of that length.
    fn dependencies(&self, vr: u32) -> Vec<u32> {
        self.dependencies_with_elements(vr)
            .into_iter()
            .map(|(_, ind, _)| ind)
            .collect()
    }
    /// `(element of the output, independent, element of the independent)` of each dependency.
    fn dependencies_with_elements(&self, vr: u32) -> Vec<(usize, u32, usize)> {
        let mut n = 0usize;
        // SAFETY: live instance; output arrays sized from the count.
        unsafe {
            assert_eq!(fmi3GetNumberOfVariableDependencies(self.c, vr, &mut n), OK);
            let (mut e, mut ind, mut ei, mut k) = (
                vec![0usize; n],
                vec![0u32; n],
                vec![0usize; n],
                vec![0i32; n],
            );
            assert_eq!(
                fmi3GetVariableDependencies(
                    self.c,
                    vr,
                    e.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ei.as_mut_ptr(),
                    k.as_mut_ptr(),
                    n
                ),
                OK
            );
            assert!(k.iter().all(|k| *k == 5), "every dependency is 'dependent'");
            e.into_iter()
                .zip(ind)
                .zip(ei)
                .map(|((e, i), ei)| (e, i, ei))
                .collect()
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { fmi3FreeInstance(self.c) }
    }
}

#[test]
fn life_cycle_and_outputs_match_fmi2_semantics() {
    let v = kubir_arm::vrs();
    let f = Fmu::new(ModelKind::KubirArm, false);
    f.init();
    for k in 0..200 {
        let (s, lst) = f.step(k as f64 * 1e-3, 1e-3);
        assert_eq!(s, OK, "{}", dump(&f.log));
        assert!((lst - (k + 1) as f64 * 1e-3).abs() < 1e-12);
    }
    assert!(f.array(v.q).iter().all(|x| x.is_finite()));
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi3Terminate(f.c), OK);
        assert_eq!(fmi3Terminate(f.c), ERROR, "second terminate");
        assert!(contains(&f.log, "fmi3Terminate: Illegal call sequence"));
    }
}

#[test]
fn event_mode_is_honoured_when_the_importer_uses_it() {
    let f = Fmu::new(ModelKind::BipedGait, true);
    f.init();
    assert_eq!(
        f.step(0.0, 1e-3).0,
        ERROR,
        "doStep in event mode is illegal"
    );
    // SAFETY: live instance; valid output pointers.
    unsafe {
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        let mut b = [true; 5];
        let mut t = 1.0;
        let [b0, b1, b2, b3, b4] = &mut b;
        assert_eq!(
            fmi3UpdateDiscreteStates(f.c, b0, b1, b2, b3, b4, &mut t),
            OK
        );
        assert!(b.iter().all(|x| !x));
        assert_eq!(fmi3EnterStepMode(f.c), OK);
        assert_eq!(f.step(0.0, 1e-3).0, OK);
        assert_eq!(fmi3EnterEventMode(f.c), OK);
        assert_eq!(fmi3EnterStepMode(f.c), OK);
    }
    let g = Fmu::new(ModelKind::BipedGait, false);
    g.init();
    // SAFETY: live instance.
    unsafe { assert_eq!(fmi3EnterEventMode(g.c), ERROR) };
}

#[test]
fn misuse_wrong_token_counts_types_and_nan() {
    let res = resources();
    let path = CString::new(format!("{}/", res.display())).unwrap();
    let (f, log) = Fmu::try_new(
        ModelKind::KubirArm,
        &token(ModelKind::KubirArm, FmiVersion::Fmi2),
        &path,
        false,
    );
    assert!(f.is_none());
    assert!(contains(&log, "instantiationToken"), "{}", dump(&log));
    let missing = CString::new("/nonexistent/resources/").unwrap();
    let (f, log) = Fmu::try_new(
        ModelKind::KubirArm,
        &token(ModelKind::KubirArm, FmiVersion::Fmi3),
        &missing,
        false,
    );
    assert!(f.is_none());
    assert!(
        contains(&log, "not found in the FMU resources"),
        "{}",
        dump(&log)
    );

    let v = kubir_arm::vrs();
    let f = Fmu::new(ModelKind::KubirArm, false);
    let mut x = [0.0; 2];
    // SAFETY: live instance; arrays of the lengths given (or deliberately inconsistent counts, not read).
    unsafe {
        assert_eq!(
            fmi3GetFloat64(f.c, v.q.as_ptr(), 1, x.as_mut_ptr(), 1),
            ERROR,
            "get before initialization"
        );
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        assert_eq!(
            fmi3GetFloat64(f.c, v.q.as_ptr(), 1, x.as_mut_ptr(), 2),
            ERROR,
            "nValues is not the length of the array q"
        );
        assert!(
            contains(
                &f.log,
                "nValues = 2, the 1 value references denote 5 values"
            ),
            "{}",
            dump(&f.log)
        );
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        assert_eq!(
            fmi3GetFloat64(f.c, [v.q[1]].as_ptr(), 1, x.as_mut_ptr(), 1),
            ERROR,
            "an array element has no FMI 3 value reference"
        );
        assert!(
            contains(
                &f.log,
                &format!(
                    "value reference {} is no FMI 3 variable: it is element 2 of the array q (value reference {})",
                    v.q[1], v.q[0]
                )
            ),
            "{}",
            dump(&f.log)
        );
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        let mut y = 0.0f32;
        assert_eq!(fmi3GetFloat32(f.c, v.q.as_ptr(), 1, &mut y, 1), ERROR);
        assert!(contains(&f.log, "is not a Float32 variable"));
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        assert_eq!(
            fmi3GetFloat32(f.c, std::ptr::null(), 0, std::ptr::null_mut(), 0),
            OK
        );
        assert_eq!(
            fmi3SetFloat64(f.c, [v.payload].as_ptr(), 1, [f64::INFINITY].as_ptr(), 1),
            ERROR
        );
        assert!(contains(&f.log, "non-finite"));
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        assert_eq!(f.step(0.0, -1.0).0, ERROR);
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        assert_eq!(f.step(0.0, 1e-3).0, OK);
        assert_eq!(
            f.step(0.5, 1e-3).0,
            ERROR,
            "jump of the communication point"
        );
        assert_eq!(fmi3Reset(f.c), OK);
        f.init();
        let mut ev = false;
        assert_eq!(
            fmi3DoStep(
                f.c,
                0.0,
                1e-3,
                true,
                &mut ev,
                std::ptr::null_mut(),
                &mut ev,
                std::ptr::null_mut()
            ),
            ERROR
        );
        assert_eq!(fmi3SetTime(f.c, 0.0), ERROR, "Model Exchange function");
    }
}

#[test]
fn variable_dependencies_are_the_declared_ones() {
    let va = kubir_arm::vrs();
    let f = Fmu::new(ModelKind::KubirArm, false);
    let mut n = 99usize;
    // SAFETY: live instance, valid output pointer.
    unsafe {
        assert_eq!(
            fmi3GetNumberOfVariableDependencies(f.c, va.q[0], &mut n),
            OK
        );
        assert_eq!(n, 0, "joint angles have no direct feedthrough");
        let ind = f.dependencies_with_elements(va.reaction_force[2]);
        // the array q_set once per element, then the scalar inputs
        let mut expected: Vec<(usize, u32, usize)> = (1..=5).map(|e| (0, va.q_set[0], e)).collect();
        let scalars = va
            .base_acc
            .iter()
            .chain(&va.base_omega)
            .chain(&va.base_alpha);
        expected.extend(scalars.map(|vr| (0, *vr, 0)));
        expected.push((0, va.payload, 0));
        assert_eq!(
            ind, expected,
            "the reaction wrench responds at once to every input"
        );
        // element 2 of joint_torque (the shoulder screw) depends on element 2 of q_set and on the payload
        let ind = f.dependencies_with_elements(va.joint_torque[0]);
        assert!(
            ind.contains(&(2, va.q_set[0], 2)) && ind.contains(&(2, va.payload, 0)),
            "{ind:?}"
        );
        assert!(
            ind.contains(&(1, va.q_set[0], 1)) && !ind.contains(&(1, va.payload, 0)),
            "{ind:?}"
        );
        let ind = f.dependencies(va.reaction_force[2]);
        let mut expected = vec![va.q_set[0]; 5];
        expected.extend(va.base_acc);
        expected.extend(va.base_omega);
        expected.extend(va.base_alpha);
        expected.push(va.payload);
        assert_eq!(
            ind, expected,
            "the reaction wrench responds at once to every input"
        );
        let ind = f.dependencies(va.grip_deflection[2]);
        let mut expected = va.base_acc.to_vec();
        expected.push(va.payload);
        assert_eq!(ind, expected);
    }
    let vg = biped_gait::vrs();
    let g = Fmu::new(ModelKind::BipedGait, false);
    // SAFETY: live instance.
    unsafe {
        for s in vg.shoulder.iter().flatten() {
            assert_eq!(fmi3GetNumberOfVariableDependencies(g.c, *s, &mut n), OK);
            assert_eq!(
                n, 0,
                "the shoulder motion fed to the arms has no direct feedthrough from the wrenches"
            );
        }
    }
}

#[test]
fn arm_discards_with_last_successful_time_and_state_round_trip() {
    let v = kubir_arm::vrs();
    {
        // A set-point outside the joint range cannot be followed: Discard, lastSuccessfulTime = t.
        let f = Fmu::new(ModelKind::KubirArm, false);
        f.init();
        let h = 1e-3;
        for k in 0..5 {
            assert_eq!(f.step(k as f64 * h, h).0, OK);
        }
        // SAFETY: live instance.
        unsafe {
            let mut q_set = f.array(v.q_set);
            q_set[1] = 10.0;
            assert_eq!(
                fmi3SetFloat64(f.c, [v.q_set[0]].as_ptr(), 1, q_set.as_ptr(), 5),
                OK,
                "the set-point range is checked by doStep"
            )
        };
        let (s, lst) = f.step(5.0 * h, h);
        assert_eq!(s, DISCARD, "{}", dump(&f.log));
        assert!(
            contains(&f.log, "joint 2") && contains(&f.log, "60"),
            "the message names value and limit: {}",
            dump(&f.log)
        );
        assert!(lst >= 5.0 * h && lst < 6.0 * h, "{lst}");
    }

    let v = kubir_arm::vrs();
    let a = Fmu::new(ModelKind::KubirArm, false);
    a.init();
    // SAFETY: live instance; state pointers managed per the standard.
    unsafe {
        let mut q_set = a.array(v.q_set);
        q_set[1] = 0.5;
        assert_eq!(
            fmi3SetFloat64(a.c, [v.q_set[0]].as_ptr(), 1, q_set.as_ptr(), 5),
            OK
        );
        assert_eq!(a.array(v.q_set), q_set, "an array set reads back");
        for k in 0..50 {
            assert_eq!(a.step(k as f64 * 1e-3, 1e-3).0, OK);
        }
        let mut st: fmi3FMUState = std::ptr::null_mut();
        assert_eq!(fmi3GetFMUState(a.c, &mut st), OK);
        let mut size = 0;
        assert_eq!(fmi3SerializedFMUStateSize(a.c, st, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi3SerializeFMUState(a.c, st, bytes.as_mut_ptr(), size), OK);
        let run = |f: &Fmu| -> Vec<f64> {
            (50..150)
                .flat_map(|k| {
                    assert_eq!(f.step(k as f64 * 1e-3, 1e-3).0, OK);
                    f.array(v.q)
                })
                .collect()
        };
        let reference = run(&a);
        let b = Fmu::new(ModelKind::KubirArm, false);
        let mut st2: fmi3FMUState = std::ptr::null_mut();
        assert_eq!(
            fmi3DeserializeFMUState(b.c, bytes.as_ptr(), size, &mut st2),
            OK
        );
        assert_eq!(fmi3SetFMUState(b.c, st2), OK);
        let again = run(&b);
        assert!(again
            .iter()
            .zip(&reference)
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(fmi3FreeFMUState(a.c, &mut st), OK);
        assert_eq!(fmi3FreeFMUState(b.c, &mut st2), OK);
    }
}

#[test]
fn log_calls_gives_every_call_with_its_arguments_and_array_values() {
    let v = biped_gait::vrs();
    let f = Fmu::new(ModelKind::BipedGait, false);
    // SAFETY: live instance, valid category strings.
    unsafe {
        let cats = [c"logCalls".as_ptr()];
        assert_eq!(fmi3SetDebugLogging(f.c, true, 1, cats.as_ptr()), OK);
    }
    f.init();
    assert!(
        contains(
            &f.log,
            "0|logCalls|fmi3EnterInitializationMode(toleranceDefined = false, tolerance = 0, startTime = 0, stopTimeDefined = false, stopTime = 0)"
        ),
        "{}",
        dump(&f.log)
    );
    assert_eq!(f.step(0.0, 1e-3).0, OK);
    let q = f.array(v.q);
    assert_eq!(q.len(), 14);
    let shown: Vec<String> = q.iter().take(8).map(f64::to_string).collect();
    for line in [
        format!(
            "0|logCalls|fmi3GetFloat64(valueReferences = [{}], nValueReferences = 1, nValues = 14)",
            v.q[0]
        ),
        format!(
            "0|logCalls|fmi3GetFloat64 returned Ok, values = [{}, … (6 more)]",
            shown.join(", ")
        ),
        "0|logCalls|fmi3DoStep(currentCommunicationPoint = 0, communicationStepSize = 0.001, noSetFMUStatePriorToCurrentPoint = true)".to_string(),
    ] {
        assert!(contains(&f.log, &line), "{line}\n{}", dump(&f.log));
    }
}
