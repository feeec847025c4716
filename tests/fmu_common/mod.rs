//! Shared helper of the tests that load the packaged FMUs: where the FMI cdylib of this build is.
use biped_cosim::cosim::package;
use std::path::PathBuf;

/// `target/<profile>/libbiped_cosim_fmu.so` beside the test binary's `deps/` directory.
pub fn cdylib() -> PathBuf {
    // target/<profile>/deps/<test binary> -> target/<profile>/libbiped_cosim_fmu.so
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap();
    let lib = dir.join(package::CDYLIB_NAME);
    assert!(
        lib.is_file(),
        "{} missing: run `cargo build --release --workspace` first",
        lib.display()
    );
    lib
}
