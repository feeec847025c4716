//! Compiles the one C function of the crate: the variadic `fmi2CallbackLogger` handed to every FMU
//! (`src/ffi.rs`). Stable Rust can call a C-variadic function but not define one (`c_variadic` is unstable), and
//! the logger must format the FMU's printf-style message with `vsnprintf`; FMPy (`fmpy/logging/logging.c`) and
//! rust-fmi (`src/logger.c`) solve it the same way.
fn main() {
    println!("cargo:rerun-if-changed=src/host_logger.c");
    cc::Build::new()
        .file("src/host_logger.c")
        .warnings(true)
        .compile("biped_cosim_host_logger");
}
