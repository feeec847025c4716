//! File formats, each written once: TOML configs (with the models), [`csv`] (reader and writer), [`urdf`]
//! (the one URDF writer), [`plot`] (the figures, SVG and PNG), [`view`] (the walk viewer page, HTML with its
//! JavaScript inlined) and [`atomic`] output (nothing half-written is ever left behind). Numerics never see these.

pub mod atomic;
pub mod csv;
pub mod error;
pub mod plot;
pub mod urdf;
pub mod view;

pub use atomic::{publish_staged, write_atomic, write_outputs, Staging};
pub use error::IoError;

/// Pretty JSON text of `value` with the keys of every object in sorted order (as every `summary.json` of the
/// studies is written), without a trailing newline.
pub fn json_sorted_pretty<T: serde::Serialize>(value: &T) -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(&serde_json::to_value(value)?)
}
