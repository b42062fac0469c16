//! Errors of scenario files: each names the file (when there is one), the dotted key, the value
//! and what is allowed, in the words of the scenario file.

use std::fmt;
use std::path::{Path, PathBuf};

/// What can be wrong with a scenario.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// The file cannot be read.
    Read {
        /// The scenario file.
        file: PathBuf,
        /// Why not.
        source: std::io::Error,
    },
    /// The text is not TOML (toml's message, with line, column and the line itself).
    Syntax {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// What the TOML parser says.
        message: String,
    },
    /// The TOML is not a scenario: an unknown key or kind, a missing key, a wrong type or an
    /// array of the wrong length.
    Schema {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// Dotted key, e.g. `trajectory.kind` or `arm.link_masses`.
        key: String,
        /// The value as written, if there is one.
        value: Option<String>,
        /// What is wrong and what is allowed (the list of allowed names or keys comes from the
        /// schema's types).
        message: String,
    },
    /// A value outside its range.
    Invalid {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// Dotted key; array entries by their index from 0, e.g. `arm.link_masses.2`.
        key: String,
        /// The value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The URDF file of `[arm] urdf` cannot be read or does not give an arm (the URDF error
    /// names the file, the element and what is allowed).
    Urdf {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// Dotted key, `arm.urdf` or `controller_model.arm.urdf`.
        key: String,
        /// The URDF file as resolved.
        urdf: PathBuf,
        /// What is wrong with it (boxed: it is large and rare).
        source: Box<mobman_urdf::Error>,
    },
    /// The CSV file of a table (`trajectory.file`, `arm_trajectory.file`) cannot be read or
    /// is not a table of its kind.
    Table {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// Dotted key, `trajectory.file` or `arm_trajectory.file`.
        key: String,
        /// The CSV file as resolved.
        table: PathBuf,
        /// The line of the CSV file, from 1, if the error is on one.
        line: Option<u64>,
        /// What is wrong and what is allowed.
        message: String,
    },
}

impl Error {
    /// The same error, naming `file` (errors of [`crate::Scenario::simulation`] do not know it).
    pub fn in_file(mut self, path: &Path) -> Self {
        match &mut self {
            Error::Read { .. } => {}
            Error::Syntax { file, .. }
            | Error::Schema { file, .. }
            | Error::Invalid { file, .. }
            | Error::Urdf { file, .. }
            | Error::Table { file, .. } => {
                *file = Some(path.to_path_buf());
            }
        }
        self
    }

    /// The dotted key the error is about, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            Error::Schema { key, .. }
            | Error::Invalid { key, .. }
            | Error::Urdf { key, .. }
            | Error::Table { key, .. } => Some(key),
            Error::Read { .. } | Error::Syntax { .. } => None,
        }
    }

    pub(crate) fn invalid(key: impl Into<String>, value: impl fmt::Display, allowed: &str) -> Self {
        Error::Invalid {
            file: None,
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// A number as a scenario file would write it: in exponent form when very large or very small
/// (`1e308`, not 309 digits).
pub(crate) struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v != 0.0 && v.is_finite() && !(1e-6..1e16).contains(&v.abs()) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = match self {
            Error::Read { file, source } => {
                return write!(f, "cannot read scenario file {}: {source}", file.display());
            }
            Error::Syntax { file, .. }
            | Error::Schema { file, .. }
            | Error::Invalid { file, .. }
            | Error::Urdf { file, .. }
            | Error::Table { file, .. } => file,
        };
        if let Some(file) = file {
            write!(f, "in scenario file {}: ", file.display())?;
        }
        match self {
            Error::Read { .. } => Ok(()),
            Error::Syntax { message, .. } => write!(f, "{message}"),
            Error::Schema {
                key,
                value: Some(value),
                message,
                ..
            } => write!(f, "`{key}` = {value} is not allowed: {message}"),
            Error::Schema { key, message, .. } => write!(f, "`{key}`: {message}"),
            Error::Invalid {
                key,
                value,
                allowed,
                ..
            } => write!(f, "`{key}` = {value} is not allowed: it must be {allowed}"),
            Error::Urdf { key, source, .. } => write!(f, "`{key}`: {source}"),
            Error::Table {
                key,
                table,
                line,
                message,
                ..
            } => {
                write!(f, "`{key}`: table {}", table.display())?;
                if let Some(line) = line {
                    write!(f, ", line {line}")?;
                }
                write!(f, ": {message}")
            }
        }
    }
}

/// The messages already end with their causes' (the read error, the URDF error), so no
/// `source` is given: a chain printer (anyhow's `{:#}`) would say each cause twice.
impl std::error::Error for Error {}
