//! Errors of sweep files and of swept keys: each names the file, the key, the value and what
//! is allowed. Context comes first and the cause is its `source`, so that a chain of them reads
//! `in sweep file s.toml: base scenario: in scenario file b.toml: ...` (anyhow's `{:#}`, or
//! [`Error::chain`]).

use std::path::PathBuf;

use mobman_scenario::{ScenarioError, abridged, abridged_lines};

/// What can be wrong with a sweep or a swept key.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The sweep file cannot be read.
    #[error("cannot read sweep file {}", .path.display())]
    ReadSweep {
        /// The sweep file.
        path: PathBuf,
        /// Why not.
        source: std::io::Error,
    },
    /// An error inside the sweep file `path`.
    #[error("in sweep file {}", .path.display())]
    InFile {
        /// The sweep file.
        path: PathBuf,
        /// What is wrong there.
        source: Box<Error>,
    },
    /// The text is not TOML or not a sweep (toml's message: unknown tables, a missing `base`).
    #[error("{}", abridged_lines(&.0.to_string()))]
    Syntax(toml::de::Error),
    /// The base scenario file cannot be read.
    #[error("cannot read base scenario {}", .path.display())]
    ReadBase {
        /// The base scenario file.
        path: PathBuf,
        /// Why not.
        source: std::io::Error,
    },
    /// The base scenario is not a valid scenario.
    #[error("base scenario")]
    Base(#[source] ScenarioError),
    /// A `[grid]` entry is not a non-empty array.
    #[error(
        "[grid] `{key}` = {} is not allowed: it must be a non-empty array{hint}",
        abridged(.value)
    )]
    Grid {
        /// The dotted key.
        key: String,
        /// The value as written.
        value: String,
        /// How to quote an unquoted dotted key, if that is what went wrong.
        hint: String,
    },
    /// A `[random]` entry is not a distribution.
    #[error(
        "[random] `{key}` = {} is not allowed: it must be {{ min = a, max = b }} with finite \
         a < b, {{ mean = m, std = s }} with finite m and s ≥ 0, or {{ median = m, log_std = s }} \
         (log-normal) with finite m > 0 and s ≥ 0{hint}",
        abridged(.value)
    )]
    Draw {
        /// The dotted key.
        key: String,
        /// The value as written.
        value: String,
        /// How to quote an unquoted dotted key, if that is what went wrong.
        hint: String,
    },
    /// `[random] count` is not an integer ≥ 1.
    #[error("[random] `count` = {0} is not allowed: it must be an integer ≥ 1")]
    Count(i64),
    /// `[random] seed` is not an integer ≥ 0.
    #[error("[random] `seed` = {0} is not allowed: it must be an integer ≥ 0")]
    Seed(i64),
    /// More than 1e8 runs.
    #[error(
        "the sweep has {runs:e} runs (the [grid] points × [random] `count`): at most 1e8 are \
         allowed"
    )]
    TooManyRuns {
        /// The number of runs.
        runs: f64,
    },
    /// A key is both in `[grid]` and `[random]`.
    #[error("`{key}` is both in [grid] and in [random]")]
    Both {
        /// The dotted key.
        key: String,
    },
    /// A dotted key that the scenario does not have.
    #[error("unknown key `{key}` (no `{part}` there)")]
    UnknownKey {
        /// The dotted key.
        key: String,
        /// Its first part that does not exist.
        part: String,
    },
    /// A dotted key that names a table, not a value.
    #[error("`{key}` is a table, not a key")]
    IsTable {
        /// The dotted key.
        key: String,
    },
    /// An array index past the array's end (or not a number).
    #[error("`{key}`: index {index} is out of range (the array has {len} entries)")]
    OutOfRange {
        /// The dotted key.
        key: String,
        /// The index as written.
        index: String,
        /// The number of entries of the array.
        len: usize,
    },
    /// The scenario with the swept values set is not valid (transparent: the scenario's own
    /// text and source).
    #[error(transparent)]
    Scenario(ScenarioError),
    /// An error of run `index` of a sweep.
    #[error("run {index} ({assignments})")]
    Run {
        /// The run index.
        index: usize,
        /// `key = value` of each swept key of the run, joined by `, `.
        assignments: String,
        /// What is wrong with the run.
        source: Box<Error>,
    },
}

impl Error {
    /// The same error inside the sweep file `path`.
    pub fn in_file(self, path: impl Into<PathBuf>) -> Self {
        Error::InFile {
            path: path.into(),
            source: Box::new(self),
        }
    }

    /// The whole message: this error's text and each of its sources', joined by `: ` (as the
    /// command-line tool prints it).
    pub fn chain(&self) -> String {
        let first: &dyn std::error::Error = self;
        let texts: Vec<String> = std::iter::successors(Some(first), |e| e.source())
            .map(ToString::to_string)
            .collect();
        texts.join(": ")
    }

    /// The dotted key the error is about, if any (of the innermost error that has one).
    pub fn key(&self) -> Option<&str> {
        match self {
            Error::InFile { source, .. } | Error::Run { source, .. } => source.key(),
            Error::Base(e) | Error::Scenario(e) => e.key(),
            Error::Grid { key, .. }
            | Error::Draw { key, .. }
            | Error::Both { key }
            | Error::UnknownKey { key, .. }
            | Error::IsTable { key }
            | Error::OutOfRange { key, .. } => Some(key),
            Error::Count(_) => Some("count"),
            Error::Seed(_) => Some("seed"),
            Error::ReadSweep { .. }
            | Error::Syntax(_)
            | Error::ReadBase { .. }
            | Error::TooManyRuns { .. } => None,
        }
    }
}
