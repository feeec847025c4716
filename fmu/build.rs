// The models cache their variable declarations in process-wide statics (`declare_variables!`), which Rust never
// drops: if a host's dlclose unmapped the library, each load/unload cycle would lose them. Marking the library
// NODELETE keeps one mapping for the life of the process, so a re-load reuses it and nothing accumulates.
fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
