//! Errors of the file-format layer: reading or writing a file, CSV text that is not the expected table, a figure
//! that cannot be drawn.
use std::path::PathBuf;

/// A file that cannot be read or written, or CSV text that does not parse; every message names the file and
/// the line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// Reading, writing, creating or renaming a file or directory failed.
    #[error("{path}: {source}")]
    File {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A CSV text without a header line.
    #[error("{file}: empty file")]
    EmptyCsv { file: String },
    /// A CSV row with another number of fields than the header.
    #[error("{file}: line {line}: {fields} fields, header has {header}")]
    FieldCount {
        file: String,
        line: usize,
        fields: usize,
        header: usize,
    },
    /// A CSV field that is not a number.
    #[error("{file}: line {line}: column `{column}`: `{text}` is not a number")]
    NotANumber {
        file: String,
        line: usize,
        column: String,
        text: String,
    },
    /// A column asked for by name that the table does not have.
    #[error("{file}: missing column `{name}` (have: {have})")]
    MissingColumn {
        file: String,
        name: String,
        have: String,
    },
    /// A figure that the plotting crate could not draw or encode.
    #[error("figure `{figure}`: {reason}")]
    Plot { figure: String, reason: String },
}

impl IoError {
    /// The error of a file operation on `path`.
    pub fn file(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        IoError::File {
            path: path.into(),
            source,
        }
    }
}
