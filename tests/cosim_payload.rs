//! The payload study of Lim (2007) ch. 5 through the packaged KubirArm FMU, loaded from disk by the FMI 2 importer
//! (`fmi_importer`): the co-simulated table against the library's computation of the same cases and against
//! Table 5.4, the host's errors for missing / corrupt FMUs and wrong variables, bad payloads reported by the FMU
//! through the host, and the CLI leaving its output directory untouched on error.
//!
//! The FMU is packaged here with the library's packaging code from the cdylib that
//! `cargo build --release --workspace` puts next to the test binary's directory (as in tests/fmu_fmi_crate.rs).
use biped_cosim::arm::io as aio;
use biped_cosim::cosim::{package, reference, FmiVersion, ModelKind};
use biped_cosim::studies::payload::{self, PayloadError, Settle, TABLE_PAYLOADS_KG};
use fmi_importer::{Fmu, HostError, Status};
use std::io::Write;
use std::path::{Path, PathBuf};

mod fmu_common;
use fmu_common::cdylib;

/// A fresh KubirArm FMI 2 FMU in a temporary directory (kept alive by the returned guard).
fn packaged() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("KubirArm.fmu");
    let lib = std::fs::read(cdylib()).unwrap();
    package::write_fmu(ModelKind::KubirArm, FmiVersion::Fmi2, &lib, &path).unwrap();
    (dir, path)
}

fn table(text: &str, col: &str) -> Vec<f64> {
    aio::parse_csv(text, "fixture")
        .unwrap()
        .column(col, "fixture")
        .unwrap()
}

const FEM_TABLE: &str = include_str!("../data/lim2007_table5_3_fem_deflection.csv");
const MEASURED_TABLE: &str = include_str!("../data/lim2007_table5_4_measured_deflection.csv");

#[test]
fn cosimulated_table_equals_library_computation_and_meets_table_5_4() {
    let (_guard, path) = packaged();
    let fmu = Fmu::load(&path).unwrap();
    let (model, c) = payload::resources_of(&fmu).unwrap();
    let pose: [f64; 5] = std::array::from_fn(|i| model.test_posture[i]);
    let settle = Settle::default();
    let study = payload::study(&fmu, &pose, &TABLE_PAYLOADS_KG, &settle, &mut |_| {}).unwrap();
    assert_eq!(study.rows.len(), 10);

    // Independent structural reference: the fea crate's full finite-element solve of each load case (the
    // README's "Structural check"), not the compliance matrix the FMU was packaged with.
    let geo: biped_cosim::arm::structure::Geometry =
        toml::from_str(biped_cosim::cosim::kubir_arm::STRUCTURE_DATA).unwrap();
    let servo = biped_cosim::studies::deflection::Servo {
        source: "unused".into(),
        mm: vec![0.0; 10],
    };
    let fe = biped_cosim::studies::deflection::study(&geo, &servo).unwrap();

    for (r, fem) in study.rows.iter().zip(&fe.fem_mm) {
        let lib = payload::library_case(&model, &c, &model.test_posture, r.payload_kg).unwrap();
        // drop = servo sag + structural exactly (gripper.total = rigid + deflection inside the FMU).
        assert!((r.drop_mm - r.servo_sag_mm - r.structural_mm).abs() < 1e-9);
        // Structural: linear, same compliance and g: equal to rounding; vs the full FE solve: to its solver
        // tolerance.
        assert!(
            (r.structural_mm - lib.structural_mm).abs() <= 1e-9 * lib.structural_mm,
            "{} kg: structural {} vs library {}",
            r.payload_kg,
            r.structural_mm,
            lib.structural_mm
        );
        assert!(
            (r.structural_mm - fem).abs() <= 1e-6 * fem,
            "{} kg: structural {} vs fea study {fem}",
            r.payload_kg,
            r.structural_mm
        );
        // Servo sag: the library's static forward model linearises the slider-crank stroke–angle relation and
        // the gravity torque at the pose, the FMU settles at the drooped pose; the difference is second order
        // in the droop (measured 0.20 % at 1 kg to 0.45 % at 10 kg). Tolerance 0.6 % + 1 µm.
        let tol = 6e-3 * lib.servo_sag_mm + 1e-3;
        assert!(
            (r.servo_sag_mm - lib.servo_sag_mm).abs() <= tol,
            "{} kg: servo sag {} mm vs library {} mm (tol {tol})",
            r.payload_kg,
            r.servo_sag_mm,
            lib.servo_sag_mm
        );
        for k in 0..3 {
            let (a, b) = (r.servo_error_pulse[k], lib.servo_error_pulse[k]);
            assert!(
                (a - b).abs() <= 6e-3 * b + 0.05,
                "{} kg, {}: {a} vs {b} pulses",
                r.payload_kg,
                payload::SCREWS[k]
            );
        }
        assert!(r.settle_time_s < settle.max_time);
    }
    let drop: Vec<f64> = study.rows.iter().map(|r| r.drop_mm).collect();
    let rms = payload::rms(&drop, &table(MEASURED_TABLE, "displacement_mm"));
    println!("RMS drop vs Table 5.4: {rms:.4} mm");
    assert!(rms <= 1.0, "RMS vs Table 5.4 = {rms} mm > 1 mm");
    let structural: Vec<f64> = study.rows.iter().map(|r| r.structural_mm).collect();
    let rms3 = payload::rms(&structural, &table(FEM_TABLE, "displacement_mm"));
    // The link wall is calibrated to Table 5.3's slope (README "Calibration"): RMS 0.034 mm.
    assert!(rms3 < 0.05, "RMS structural vs Table 5.3 = {rms3} mm");
}

/// Runs `kind` packaged as FMI 2 through the host with the real start values `starts` for `steps` steps of
/// 1 ms (reference::run's communication points) and compares every Real output with the library's own Session
/// (cosim::reference, no FMI call): they must be equal bit for bit.
fn host_equals_library(kind: ModelKind, starts: &[(&str, f64)], steps: usize) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("{}.fmu", kind.identifier()));
    let lib = std::fs::read(cdylib()).unwrap();
    package::write_fmu(kind, FmiVersion::Fmi2, &lib, &path).unwrap();
    let fmu = Fmu::load(&path).unwrap();
    let outputs: Vec<(String, u32)> = fmu
        .description()
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.ty == "Real")
        .map(|v| (v.name.clone(), v.value_reference))
        .collect();
    assert!(outputs.len() > 10, "{kind:?}: {} outputs", outputs.len());
    let vrs: Vec<u32> = outputs.iter().map(|o| o.1).collect();
    let mut inst = fmu.instantiate("inst", true).unwrap();
    for (name, value) in starts {
        inst.set_real(&[fmu.real_vr(name).unwrap()], &[*value])
            .unwrap();
    }
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let dt = 1e-3;
    let mut host_rows = vec![inst.get_real(&vrs).unwrap()];
    let mut t = 0.0;
    for n in 0..steps {
        let next = (n + 1) as f64 * dt;
        inst.do_step(t, next - t).unwrap();
        t = next;
        host_rows.push(inst.get_real(&vrs).unwrap());
    }
    inst.terminate().unwrap();
    assert!(
        !inst.log().is_empty(),
        "logging on: the FMU's messages reach the host"
    );
    let starts: Vec<(String, f64)> = starts.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let res = fmu.unpacked_dir().join("resources");
    let traj = reference::run(
        kind,
        &res,
        &starts,
        &reference::Signals::default(),
        steps as f64 * dt,
        dt,
    )
    .unwrap();
    assert_eq!(traj.rows.len(), host_rows.len());
    let cols: Vec<usize> = outputs
        .iter()
        .map(|(n, _)| 1 + traj.names.iter().position(|m| m == n).unwrap())
        .collect();
    for (lib, host) in traj.rows.iter().zip(&host_rows) {
        for (j, c) in cols.iter().enumerate() {
            assert_eq!(
                lib[*c].to_bits(),
                host[j].to_bits(),
                "{kind:?} {} at t = {} s",
                outputs[j].0,
                lib[0]
            );
        }
    }
}

#[test]
fn host_run_equals_the_library_session_bit_for_bit() {
    // KubirArm with 10 kg for 0.3 s, and the other FMU of the crate, BipedGait, over a whole walk: the host is
    // not specific to one model.
    host_equals_library(ModelKind::KubirArm, &[("payload.mass", 10.0)], 300);
    host_equals_library(ModelKind::BipedGait, &[("S_x", 0.3)], 3400);
}

#[test]
fn host_rejects_missing_and_corrupt_fmus() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.fmu");
    let e = Fmu::load(&missing).unwrap_err();
    assert!(matches!(e, HostError::Read { .. }), "{e:?}");
    assert!(e.to_string().contains("nope.fmu"), "{e}");

    let garbage = dir.path().join("garbage.fmu");
    std::fs::write(&garbage, b"this is not a zip archive").unwrap();
    let e = Fmu::load(&garbage).unwrap_err();
    assert!(matches!(e, HostError::Zip { .. }), "{e:?}");
    assert!(e.to_string().contains("not a valid FMU"), "{e}");

    // A zip without modelDescription.xml.
    let empty = dir.path().join("empty.fmu");
    let mut z = zip::ZipWriter::new(std::fs::File::create(&empty).unwrap());
    z.start_file("readme.txt", zip::write::SimpleFileOptions::default())
        .unwrap();
    z.write_all(b"hello").unwrap();
    z.finish().unwrap();
    let e = Fmu::load(&empty).unwrap_err();
    assert!(e.to_string().contains("modelDescription.xml"), "{e}");

    // The real description without its binary.
    let (_guard, path) = packaged();
    let nobin = dir.path().join("nobin.fmu");
    rewrite_zip(&path, &nobin, |name| !name.starts_with("binaries/"), None);
    let e = Fmu::load(&nobin).unwrap_err();
    assert!(
        e.to_string().contains("binaries/linux64/KubirArm.so"),
        "{e}"
    );

    // A truncated archive (cut in the middle).
    let bytes = std::fs::read(&path).unwrap();
    let cut = dir.path().join("cut.fmu");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    assert!(Fmu::load(&cut).is_err());

    // A description of FMI 3.0 is refused with the reason.
    let v3 = dir.path().join("v3.fmu");
    rewrite_zip(
        &path,
        &v3,
        |_| true,
        Some(&|xml: &str| xml.replacen("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"", 1)),
    );
    let e = Fmu::load(&v3).unwrap_err();
    assert!(
        e.to_string().contains("\"3.0\"") && e.to_string().contains("FMI 2.0"),
        "{e}"
    );

    // A GUID that does not match the binary: fmi2Instantiate fails and its log says why.
    let guid = dir.path().join("guid.fmu");
    rewrite_zip(
        &path,
        &guid,
        |_| true,
        Some(&|xml: &str| {
            let i = xml.find("guid=\"").unwrap() + 6;
            format!("{}0{}", &xml[..i], &xml[i + 1..])
        }),
    );
    let fmu = Fmu::load(&guid).unwrap();
    let e = fmu.instantiate("arm", false).map(|_| ()).unwrap_err();
    assert!(matches!(e, HostError::Instantiate { .. }), "{e:?}");
    assert!(!e.log().is_empty(), "{e}");
    println!("{e}");
}

/// Copies the zip `src` to `dst`, keeping entries for which `keep` holds and editing modelDescription.xml.
fn rewrite_zip(
    src: &Path,
    dst: &Path,
    keep: impl Fn(&str) -> bool,
    edit: Option<&dyn Fn(&str) -> String>,
) {
    use std::io::Read;
    let mut zin = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).unwrap();
        let name = e.name().to_string();
        if !keep(&name) {
            continue;
        }
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            if let Some(f) = edit {
                bytes = f(std::str::from_utf8(&bytes).unwrap()).into_bytes();
            }
        }
        zout.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        zout.write_all(&bytes).unwrap();
    }
    zout.finish().unwrap();
}

#[test]
fn host_rejects_unknown_and_mistyped_variables() {
    let (_guard, path) = packaged();
    let fmu = Fmu::load(&path).unwrap();
    let e = fmu.real_vr("payload.mas").unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("\"payload.mas\"") && msg.contains("KubirArm") && msg.contains("payload.mass"),
        "{msg}"
    );
    let e = fmu.integer_vr("payload.mass").unwrap_err();
    assert!(matches!(e, HostError::WrongType { .. }), "{e:?}");
    assert!(e.to_string().contains("Real"), "{e}");
    // A value reference the model does not declare: the FMU says so through the host.
    let mut inst = fmu.instantiate("arm", false).unwrap();
    let e = inst.set_real(&[999_999], &[1.0]).unwrap_err();
    assert!(e.to_string().contains("999999"), "{e}");
    // Mismatched lengths are refused before the call.
    let e = inst.set_real(&[0, 1], &[1.0]).unwrap_err();
    assert!(matches!(e, HostError::Argument { .. }), "{e:?}");
    // Debug logging switched on for one category reaches the host's log; an unknown category is an error.
    let mut inst = fmu.instantiate("arm2", false).unwrap();
    inst.set_debug_logging(true, &["logCalls"]).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    assert!(
        inst.log().iter().any(|m| m.category == "logCalls"),
        "{:?}",
        inst.log()
    );
    let e = inst.set_debug_logging(true, &["logNothing"]).unwrap_err();
    assert!(e.to_string().contains("logNothing"), "{e}");
}

#[test]
fn bad_payload_is_reported_by_the_fmu_through_the_host() {
    let (_guard, path) = packaged();
    let fmu = Fmu::load(&path).unwrap();
    let pose = [0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0];
    for (bad, expect) in [(-1.0, "outside [0, 50]"), (f64::NAN, "non-finite")] {
        let e = payload::steady_state(&fmu, &pose, bad, &Settle::default()).unwrap_err();
        let PayloadError::Host(HostError::Call {
            function,
            status,
            ref log,
            ..
        }) = e
        else {
            panic!("{e:?}")
        };
        assert_eq!(function, "fmi2SetReal");
        assert_eq!(status, Status::Error);
        let text = e.to_string();
        assert!(
            text.contains("payload.mass") && text.contains(expect),
            "{text}"
        );
        assert!(
            log.iter().any(|m| m.category == "logStatusError"),
            "{log:?}"
        );
    }
    // Settling options out of range: a clear error before anything runs.
    let s = Settle {
        step: 0.0,
        ..Settle::default()
    };
    let e = payload::steady_state(&fmu, &pose, 1.0, &s).unwrap_err();
    assert!(e.to_string().contains("step 0 s"), "{e}");
    // A time limit too short to settle (KubirArm starts at rest in its equilibrium, so the tolerance is set
    // below the rounding of an arm at rest too).
    let s = Settle {
        max_time: 0.06,
        position_tol: 1e-300,
        pulse_tol: 1e-300,
        ..Settle::default()
    };
    let e = payload::steady_state(&fmu, &pose, 5.0, &s).unwrap_err();
    assert!(matches!(e, PayloadError::NotSettled { .. }), "{e:?}");
    assert!(
        e.to_string().contains("did not settle within 0.06 s"),
        "{e}"
    );
}

fn cli(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_biped-cosim"))
        .args(args)
        .output()
        .unwrap()
}

/// `biped-cosim cosim payload --fmu FMU --payloads LIST --out OUT`.
fn payload_cli(fmu: &str, payloads: &str, out: &std::path::Path) -> std::process::Output {
    cli(&[
        "cosim",
        "payload",
        "--fmu",
        fmu,
        "--payloads",
        payloads,
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn cli_writes_the_table_and_leaves_the_output_untouched_on_error() {
    let (_guard, path) = packaged();
    let dir = tempfile::tempdir().unwrap();
    let fmu = path.to_str().unwrap();

    // Bad payload: the FMU's message reaches the user; nothing is created.
    let out = dir.path().join("bad");
    let o = payload_cli(fmu, "1,-2", &out);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("payload.mass") && err.contains("-2"), "{err}");
    assert!(!out.exists(), "output directory created on error");

    // An existing directory keeps its contents untouched when the FMU is missing.
    let keep = dir.path().join("keep");
    std::fs::create_dir_all(&keep).unwrap();
    std::fs::write(keep.join("payload.csv"), "old").unwrap();
    let o = cli(&[
        "cosim",
        "payload",
        "--fmu",
        "/nonexistent/KubirArm.fmu",
        "--out",
        keep.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/KubirArm.fmu"));
    assert_eq!(
        std::fs::read_to_string(keep.join("payload.csv")).unwrap(),
        "old"
    );
    assert_eq!(std::fs::read_dir(&keep).unwrap().count(), 1);

    // A good run of two payloads writes the table with units in the header and the plot.
    let good = dir.path().join("good");
    let o = payload_cli(fmu, "2,5", &good);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(good.join("payload.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("payload_kg,drop_mm,servo_sag_mm,structural_mm,"));
    assert!(header.contains("table5_3_fem_mm,table5_4_measured_mm,table5_5_servo_mm"));
    assert_eq!(lines.count(), 2);
    assert!(std::fs::read_to_string(good.join("payload.svg"))
        .unwrap()
        .starts_with("<svg"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("RMS drop vs Table 5.4"));
}
