//! Compiles the one C function of the crate: the variadic `fmi2CallbackLogger` of the FMI 2 host
//! (`src/cosim/host.rs`). Stable Rust can call a C-variadic function but not define one (`c_variadic` is
//! unstable), and the logger must format the FMU's printf-style message with `vsnprintf`; FMPy
//! (`fmpy/logging/logging.c`) and rust-fmi (`src/logger.c`) solve it the same way.
fn main() {
    println!("cargo:rerun-if-changed=src/cosim/host_logger.c");
    cc::Build::new()
        .file("src/cosim/host_logger.c")
        .warnings(true)
        .compile("biped_cosim_host_logger");
}
