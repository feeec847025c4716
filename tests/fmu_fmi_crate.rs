//! The packaged FMI 2 FMUs loaded from disk by an independent host, the Rust `fmi` crate (0.8): instantiate,
//! initialise and step BipedGait and KubirArm, read outputs, save and restore an FMU state.
//!
//! The test packages the FMUs itself with the library's packaging function, from the cdylib that
//! `cargo build --release --workspace` (or nextest's workspace build) puts next to the test binary's
//! directory: target/release/libbiped_cosim_fmu.so.
use biped_cosim::cosim::{biped_gait, kubir_arm, package, ModelKind};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

mod fmu_common;
use fmu_common::cdylib;

/// The packaged FMUs in a temporary directory, removed when the returned handle drops.
fn packaged() -> tempfile::TempDir {
    let out = tempfile::Builder::new()
        .prefix("biped-cosim-fmi-crate-")
        .tempdir()
        .unwrap();
    package::package_all(&cdylib(), out.path()).unwrap();
    out
}

#[test]
fn fmi_crate_loads_and_steps_the_packaged_fmi2_fmus() {
    let out = packaged();
    for kind in ModelKind::ALL {
        let path = out
            .path()
            .join("fmi2")
            .join(format!("{}.fmu", kind.identifier()));
        let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
        assert_eq!(import.model_description().fmi_version, "2.0");
        assert_eq!(import.model_description().model_name, kind.identifier());
        let mut inst = import.instantiate_cs("inst1", false, true).unwrap();
        assert_eq!(inst.get_version(), "2.0");
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let (inputs, outputs): (Vec<u32>, Vec<u32>) = if kind == ModelKind::KubirArm {
            let v = kubir_arm::vrs();
            (vec![v.q_set[1], v.payload], v.q.to_vec())
        } else {
            let v = biped_gait::vrs();
            (vec![v.wrench[0][2], v.wrench[1][2]], v.q.to_vec())
        };
        let h = 1e-3;
        for k in 0..500 {
            inst.set_real(&inputs, &[0.3, 1.0]).unwrap();
            inst.do_step(k as f64 * h, h, true).unwrap();
        }
        let mut q = vec![0.0; outputs.len()];
        inst.get_real(&outputs, &mut q).unwrap();
        assert!(q.iter().all(|x| x.is_finite()));
        assert!(q.iter().any(|x| *x != 0.0), "{kind:?} moved: {q:?}");
        // A saved state restores the same continuation.
        let state = inst.get_fmu_state().unwrap();
        let bytes = inst.serialize_fmu_state(&state).unwrap();
        let run = |inst: &mut fmi::fmi2::instance::InstanceCS, t0: usize| {
            let mut rows = Vec::new();
            for k in t0..t0 + 100 {
                inst.do_step(k as f64 * h, h, true).unwrap();
                let mut q = vec![0.0; outputs.len()];
                inst.get_real(&outputs, &mut q).unwrap();
                rows.push(q);
            }
            rows
        };
        let a = run(&mut inst, 500);
        let restored = inst.deserialize_fmu_state(&bytes).unwrap();
        fmi::traits::FmiStatus::ok(inst.set_fmu_state(&restored)).unwrap();
        assert_eq!(run(&mut inst, 500), a);
        inst.terminate().unwrap();
    }
    // A step of 10⁹ s returns (it used to hang KubirArm: 10¹² internal steps): refused with an error status.
    let path = out.path().join("fmi2").join("KubirArm.fmu");
    let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
    let mut inst = import.instantiate_cs("long", false, true).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert!(inst.do_step(0.0, 1e9, true).is_err());
}
