//! Criterion benchmarks of the FMI 2 importer (`fmi_importer`): loading a packaged FMU (unzip + dlopen), and one
//! communication step through the host (FMI C ABI, the FMU's state machine and logging) against the same step
//! on the library's own `Session` (no FMI call), for KubirArm (1 ms, 20 RK4 sub-steps) and BipedGait (one
//! evaluation of the solved walk, every Real output read). The ratio host / session is the cost of the FMI
//! layer; the README quotes the medians.
//!
//! Needs the cdylib: `cargo build --release --workspace` first.
use biped_cosim::cosim::model::{Session, SetPhase};
use biped_cosim::cosim::{package, FmiVersion, ModelKind};
use criterion::{criterion_group, criterion_main, Criterion};
use fmi_importer::Fmu;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

fn packaged(kind: ModelKind, dir: &Path) -> PathBuf {
    // target/release/deps/<bench> -> target/release/libbiped_cosim_fmu.so
    let exe = std::env::current_exe().unwrap();
    let lib = exe
        .parent()
        .and_then(|d| d.parent())
        .unwrap()
        .join(package::CDYLIB_NAME);
    let bytes = std::fs::read(&lib).unwrap_or_else(|e| {
        panic!(
            "{}: {e}: run `cargo build --release --workspace` first",
            lib.display()
        )
    });
    let path = dir.join(format!("{}.fmu", kind.identifier()));
    package::write_fmu(kind, FmiVersion::Fmi2, &bytes, &path).unwrap();
    path
}

/// Real outputs of `kind` (value references), and a Boolean `continuous` to set if the model has it.
fn real_outputs(kind: ModelKind) -> Vec<u32> {
    kind.info()
        .variables
        .iter()
        .filter(|v| v.causality == biped_cosim::cosim::Causality::Output)
        .filter(|v| v.ty == biped_cosim::cosim::VarType::Real)
        .map(|v| v.vr)
        .collect()
}

fn step_pair(c: &mut Criterion, kind: ModelKind, fmu: &Fmu, res: &Path) {
    let outs = real_outputs(kind);
    let info = Arc::new(kind.info());
    let continuous = info.vr_of("continuous");
    let h = 1e-3;
    let mut group = c.benchmark_group(format!("{}_step_1ms", kind.identifier()));
    group
        .measurement_time(Duration::from_secs(4))
        .sample_size(30);

    let mut inst = fmu.instantiate("bench", false).unwrap();
    if let Some(vr) = continuous {
        inst.set_boolean(&[vr], &[true]).unwrap();
    }
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut out = vec![0.0; outs.len()];
    let mut k = 0u64;
    group.bench_function("host", |b| {
        b.iter(|| {
            inst.do_step(k as f64 * h, h).unwrap();
            inst.get_real_into(&outs, &mut out).unwrap();
            k += 1;
        })
    });
    drop(inst);

    let mut s = Session::new(kind.instantiate(info.clone(), res).unwrap());
    s.set_start_time(0.0);
    if let Some(vr) = continuous {
        s.set_boolean(&[vr], &[true], SetPhase::Instantiated)
            .unwrap();
    }
    s.initialize().unwrap();
    let mut k = 0u64;
    group.bench_function("session", |b| {
        b.iter(|| {
            s.do_step(k as f64 * h, h).unwrap();
            s.get_real(&outs, &mut out).unwrap();
            k += 1;
        })
    });
    group.finish();
}

fn host(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let arm = packaged(ModelKind::KubirArm, dir.path());
    let gait = packaged(ModelKind::BipedGait, dir.path());
    let mut g = c.benchmark_group("host_fmu_load");
    g.sample_size(10);
    g.bench_function("KubirArm", |b| b.iter(|| Fmu::load(&arm).unwrap()));
    g.finish();
    for (kind, path) in [(ModelKind::KubirArm, &arm), (ModelKind::BipedGait, &gait)] {
        let fmu = Fmu::load(path).unwrap();
        let res = fmu.unpacked_dir().join("resources");
        step_pair(c, kind, &fmu, &res);
    }
}

criterion_group!(benches, host);
criterion_main!(benches);
