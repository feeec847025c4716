//! The structural check tool: beam and solid elements, assembly, solvers (filled by issue 4).
#![deny(unsafe_code)]
