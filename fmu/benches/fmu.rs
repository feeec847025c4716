//! Cost of the FMI 2 C ABI from a native host: doStep at a 1 ms communication step (targets: BipedGait
//! <= 10 us, KubirArm <= 20 us), one step with a set of the inputs and a get of all outputs (inputs held, and
//! inputs changing at every step), and
//! instantiate + free (which includes hashing the model description to check the GUID).
#[path = "../tests/common/mod.rs"]
mod common;

use biped_cosim::cosim::vars::Causality;
use biped_cosim::cosim::{FmiVersion, ModelKind};
use biped_cosim_fmu::fmi2::*;
use common::{fmi2_callbacks, resources, token, uri, Log};
use criterion::{criterion_group, criterion_main, Criterion};
use std::ffi::CString;

fn bench(c: &mut Criterion) {
    let res = resources();
    let loc = uri(&res);
    // The logger is never called (no errors, logging off).
    let log = Log::default();
    let cbs = fmi2_callbacks(&log);
    for kind in ModelKind::ALL {
        let info = kind.info();
        let guid = token(kind, FmiVersion::Fmi2);
        let name = CString::new(kind.identifier()).unwrap();
        let outputs: Vec<u32> = info
            .variables
            .iter()
            .filter(|v| {
                v.causality == Causality::Output && v.ty == biped_cosim::cosim::VarType::Real
            })
            .map(|v| v.vr)
            .collect();
        let inputs: Vec<u32> = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        // SAFETY: valid arguments; the instance is freed at the end of the block.
        unsafe {
            let inst = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), loc.as_ptr(), &cbs, 0, 0);
            assert!(!inst.is_null());
            assert_eq!(fmi2SetupExperiment(inst, 0, 0.0, 0.0, 0, 0.0), 0);
            if kind == ModelKind::BipedGait {
                // walk for ever, so that every step evaluates the walking gait (not the standing end)
                let vr = [info
                    .vr_of("continuous")
                    .expect("BipedGait has `continuous`")];
                assert_eq!(fmi2SetBoolean(inst, vr.as_ptr(), 1, [1].as_ptr()), 0);
            }
            assert_eq!(fmi2EnterInitializationMode(inst), 0);
            assert_eq!(fmi2ExitInitializationMode(inst), 0);
            let h = 1e-3;
            let mut t = 0.0;
            c.bench_function(&format!("{}_doStep_1ms", kind.identifier()), |b| {
                b.iter(|| {
                    assert_eq!(fmi2DoStep(inst, t, h, 1), 0);
                    t += h;
                })
            });
            let mut out = vec![0.0; outputs.len()];
            // The start values (inside the joint ranges).
            let vals: Vec<f64> = inputs
                .iter()
                .map(|vr| info.variables[*vr as usize].start.unwrap_or(0.0))
                .collect();
            // One communication step as a co-simulation master makes it: set the inputs, step, get the outputs.
            let mut set_step_get = |vals: &[f64]| {
                assert_eq!(
                    fmi2SetReal(inst, inputs.as_ptr(), inputs.len(), vals.as_ptr()),
                    0
                );
                assert_eq!(fmi2DoStep(inst, t, h, 1), 0);
                t += h;
                assert_eq!(
                    fmi2GetReal(inst, outputs.as_ptr(), outputs.len(), out.as_mut_ptr()),
                    0
                );
            };
            c.bench_function(&format!("{}_set_doStep_get_1ms", kind.identifier()), |b| {
                b.iter(|| set_step_get(&vals))
            });
            // Inputs that change at every step, as from a co-simulation partner (for KubirArm each change starts
            // a servo transient inside the step): start + 0.05 (1 + sin), in each input's unit (stays inside the
            // joint ranges and keeps the payload >= 0).
            let mut k = 0u64;
            let mut varying = vals.clone();
            c.bench_function(
                &format!("{}_set_varying_doStep_get_1ms", kind.identifier()),
                |b| {
                    b.iter(|| {
                        for (i, v) in varying.iter_mut().enumerate() {
                            *v = vals[i] + 0.05 * (1.0 + (0.013 * k as f64 + 0.7 * i as f64).sin());
                        }
                        k += 1;
                        set_step_get(&varying);
                    })
                },
            );
            fmi2FreeInstance(inst);
            c.bench_function(&format!("{}_instantiate_free", kind.identifier()), |b| {
                b.iter(|| {
                    let i =
                        fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), loc.as_ptr(), &cbs, 0, 0);
                    assert!(!i.is_null());
                    fmi2FreeInstance(i);
                })
            });
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
