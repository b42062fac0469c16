//! Errors of scenario files: each names the file (when there is one), the dotted key, the value
//! and what is allowed, in the words of the scenario file.

use std::fmt;
use std::path::{Path, PathBuf};

/// What can be wrong with a scenario. Each message already ends with its cause's (the read
/// error, the URDF error), so no `source` is given: a chain printer (anyhow's `{:#}`) would say
/// each cause twice.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file cannot be read.
    #[error("cannot read scenario file {}: {cause}", .file.display())]
    Read {
        /// The scenario file.
        file: PathBuf,
        /// Why not.
        cause: std::io::Error,
    },
    /// The text is not TOML (toml's message, with line, column and the line itself).
    #[error("{}{}", at(.file), abridged_lines(.message))]
    Syntax {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// What the TOML parser says.
        message: String,
    },
    /// The TOML is not a scenario: an unknown key or kind, a missing key, a wrong type or an
    /// array of the wrong length.
    #[error("{}{}{}: {}", at(.file), shown_key(.key),
        .value.as_ref().map(|v| format!(" = {} is not allowed", abridged(v))).unwrap_or_default(),
        abridged_quotes(.message))]
    Schema {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// Dotted key, e.g. `trajectory.kind` or `arm.link_masses`.
        key: String,
        /// The value as TOML writes it, if there is one.
        value: Option<String>,
        /// What is wrong and what is allowed (the list of allowed names or keys comes from the
        /// schema's types).
        message: String,
    },
    /// A value outside its range.
    #[error("{}{} = {} is not allowed: it must be {allowed}", at(.file), shown_key(.key),
        abridged(.value))]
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
    #[error("{}`{key}`: {cause}", at(.file))]
    Urdf {
        /// The scenario file, if the text came from one.
        file: Option<PathBuf>,
        /// Dotted key, `arm.urdf` or `controller_model.arm.urdf`.
        key: String,
        /// The URDF file as resolved.
        urdf: PathBuf,
        /// What is wrong with it (boxed: it is large and rare).
        cause: Box<mobman_urdf::Error>,
    },
    /// The CSV file of a table (`trajectory.file`, `arm_trajectory.file`) cannot be read or
    /// is not a table of its kind.
    #[error("{}`{key}`: table {}{}: {message}", at(.file), .table.display(),
        .line.map(|l| format!(", line {l}")).unwrap_or_default())]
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

/// The message's opening that names the scenario file, if there is one.
fn at(file: &Option<PathBuf>) -> String {
    file.as_ref()
        .map(|f| format!("in scenario file {}: ", f.display()))
        .unwrap_or_default()
}

/// A dotted key in backquotes, cut when it is long.
fn shown_key(key: &str) -> String {
    abridged_quotes(&format!("`{key}`"))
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

    pub(crate) fn schema(key: impl Into<String>, value: Option<String>, message: String) -> Self {
        Error::Schema {
            file: None,
            key: key.into(),
            value,
            message,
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

/// The longest value, key or quoted name a message shows whole \[characters\].
const SHOWN: usize = 80;

/// A value as written in a scenario or sweep file, cut for a message when it is long: a number
/// in short form (`1e300`, not 301 digits), an array's first entries and its length, a
/// string's first characters and its length. A short value is shown as written.
///
/// ```
/// use mobman_scenario::abridged;
/// let ones = format!("[{}]", vec!["1.0"; 1000].join(", "));
/// let shown = format!("[{}, …] (1000 entries)", vec!["1.0"; 15].join(", "));
/// assert_eq!(abridged(&ones), shown);
/// assert_eq!(abridged(&format!("1{}.0", "0".repeat(300))), "1e300");
/// assert_eq!(abridged("[0.5, 1.0]"), "[0.5, 1.0]");
/// ```
pub fn abridged(value: &str) -> String {
    let value = value.trim();
    let chars = value.chars().count();
    if chars <= SHOWN {
        return value.to_string();
    }
    if let Ok(v) = value.replace('_', "").parse::<f64>() {
        return Number(v).to_string();
    }
    if value.starts_with('[') && value.ends_with(']') {
        let entries = entries(&value[1..value.len() - 1]);
        let mut shown = String::from("[");
        for entry in &entries {
            let entry = abridged(entry);
            if shown.chars().count() + entry.chars().count() > SHOWN - 2 {
                break;
            }
            shown.push_str(&entry);
            shown.push_str(", ");
        }
        return format!("{shown}…] ({} entries)", entries.len());
    }
    let head: String = value.chars().take(SHOWN / 2).collect();
    match value.chars().next() {
        Some(quote @ ('"' | '\'')) => format!("{head}…{quote} ({chars} characters)"),
        _ => format!("{head}… ({chars} characters)"),
    }
}

/// The top-level entries of an array's text without its brackets: split at the commas outside
/// nested arrays, inline tables and strings (comments of a multi-line array are not read).
fn entries(inner: &str) -> Vec<&str> {
    let (mut depth, mut quote, mut start) = (0usize, None, 0);
    let mut entries = Vec::new();
    for (i, c) in inner.char_indices() {
        match (quote, c) {
            (Some(q), _) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth = depth.saturating_sub(1),
            (None, ',') if depth == 0 => {
                entries.push(inner[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    let last = inner[start..].trim();
    if !last.is_empty() {
        entries.push(last);
    }
    entries
}

/// `text` with each quoted name longer than [`SHOWN`] cut (serde's messages quote the value:
/// `invalid type: string "…"`), and a key cut the same way.
fn abridged_quotes(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(4 * SHOWN));
    let mut rest = text;
    while let Some(open) = rest.find(['"', '`']) {
        let quote = &rest[open..open + 1];
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        let Some(close) = rest.find(quote) else { break };
        let inner = &rest[..close];
        if inner.chars().count() > SHOWN {
            let head: String = inner.chars().take(SHOWN / 2).collect();
            out.push_str(&format!("{head}… ({} characters)", inner.chars().count()));
        } else {
            out.push_str(inner);
        }
        out.push_str(quote);
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// A message of several lines (toml's, which quotes the line of the error) with each long line
/// cut, and the caret line under a cut line left out: the message's first line gives the column.
pub fn abridged_lines(text: &str) -> String {
    let mut out = Vec::new();
    let mut cut = false;
    for line in text.lines() {
        let chars = line.chars().count();
        let caret = line.trim_start().starts_with('|')
            && line
                .chars()
                .all(|c| c.is_whitespace() || matches!(c, '|' | '^'));
        if caret && cut {
            continue;
        }
        cut = chars > 2 * SHOWN;
        if cut {
            let head: String = line.chars().take(SHOWN).collect();
            out.push(format!("{head}… ({chars} characters)"));
        } else {
            out.push(line.to_string());
        }
    }
    out.join("\n")
}
