//! Shared helper of the tests that load the packaged FMUs: where the FMI cdylib of this build is.
use biped_cosim::cosim::package;
use std::path::PathBuf;

/// The library the CLI of this build packages ([`package::default_cdylib`] of `target/<profile>`, the
/// directory above the test binary's `deps/`): the glibc 2.28 build of `scripts/build_fmu.sh` when it is
/// current, else the host build `target/<profile>/libbiped_cosim_fmu.so`.
pub fn cdylib() -> PathBuf {
    // target/<profile>/deps/<test binary> -> target/<profile>
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap();
    let lib = package::default_cdylib(dir);
    assert!(
        lib.is_file(),
        "{} missing: run `cargo build --release --workspace` first",
        lib.display()
    );
    lib
}
