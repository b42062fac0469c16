//! CSV tables of desired motions (`[trajectory] kind = "table"`, `[arm_trajectory] kind =
//! "table"`): a header naming the columns, then one row of numbers per sample (docs/cli.md,
//! Scenario files).

use std::path::Path;

use mobman_controllers as ctl;

use crate::Error;

/// The samples of a table: times and one column per other header name, with each row's line
/// in the file.
pub(crate) struct Samples {
    /// The header's names, the time's first.
    pub names: Vec<String>,
    /// The times.
    pub times: Vec<f64>,
    /// The other columns.
    pub columns: Vec<Vec<f64>>,
    /// The line of each row, from 1.
    lines: Vec<u64>,
    /// The file, for errors.
    file: String,
    /// The key that names it.
    key: &'static str,
}

/// Reads the CSV file `file` of `key`; its header must be one of `headers` (names trimmed).
/// Lines starting with `#` are comments.
pub(crate) fn read(
    key: &'static str,
    file: &str,
    headers: &[Vec<String>],
) -> Result<Samples, Error> {
    let mut samples = Samples {
        names: Vec::new(),
        times: Vec::new(),
        columns: Vec::new(),
        lines: Vec::new(),
        file: file.into(),
        key,
    };
    let allowed = || {
        let names: Vec<String> = headers
            .iter()
            .map(|h| format!("`{}`", h.join(", ")))
            .collect();
        names.join(" or ")
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(Path::new(file))
        .map_err(|e| samples.failure(None, format!("cannot be read: {e}")))?;
    let header = reader
        .headers()
        .map_err(|e| samples.failure(e.position().map(csv::Position::line), e.to_string()))?;
    samples.names = header.iter().map(str::to_string).collect();
    if !headers.contains(&samples.names) {
        return Err(samples.failure(
            Some(1),
            format!(
                "the header is `{}`, expected {} (a first line naming the columns)",
                samples.names.join(", "),
                allowed()
            ),
        ));
    }
    samples.columns = vec![Vec::new(); samples.names.len() - 1];
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(csv::Position::line);
            let message = match e.kind() {
                csv::ErrorKind::UnequalLengths { len, .. } => format!(
                    "{len} fields, expected {} (the header's columns)",
                    samples.names.len()
                ),
                _ => e.to_string(),
            };
            samples.failure(line, message)
        })?;
        let line = record.position().map_or(0, csv::Position::line);
        for (k, field) in record.iter().enumerate() {
            let value: f64 = field.parse().map_err(|_| {
                samples.failure(
                    Some(line),
                    format!("`{}` = {field:?} is not a number", samples.names[k]),
                )
            })?;
            match k {
                0 => samples.times.push(value),
                _ => samples.columns[k - 1].push(value),
            }
        }
        samples.lines.push(line);
    }
    Ok(samples)
}

impl Samples {
    /// A controller library's error about these samples, naming the row's line and the column.
    pub(crate) fn error(&self, e: ctl::Error) -> Error {
        let line = |index: usize| self.lines.get(index).copied();
        let (line, message) = match e {
            ctl::Error::TooFewSamples { got, needed } => (
                None,
                format!("{got} rows: at least {needed} are needed (a quintic spline through them)"),
            ),
            ctl::Error::NotIncreasing {
                index,
                value,
                previous,
            } => (
                line(index),
                format!(
                    "`{}` = {value} does not come after {previous}: times must increase strictly",
                    self.names[0]
                ),
            ),
            ctl::Error::NotFiniteSample { index, column } => (
                line(index),
                format!(
                    "`{}` is NaN or infinite: every number must be finite",
                    self.names[column]
                ),
            ),
            other => (None, other.to_string()),
        };
        self.failure(line, message)
    }

    /// An error about this table.
    pub(crate) fn failure(&self, line: Option<u64>, message: String) -> Error {
        Error::Table {
            file: None,
            key: self.key.into(),
            table: self.file.clone().into(),
            line,
            message,
        }
    }

    /// The table's times must cover the run, `[0, duration]`.
    pub(crate) fn covers(&self, (first, last): (f64, f64), duration: f64) -> Result<(), Error> {
        if first <= 0.0 && last >= duration {
            return Ok(());
        }
        Err(self.failure(
            None,
            format!(
                "its times run from {first} to {last} s; they must cover the run, from 0 to the \
                 duration {duration} s"
            ),
        ))
    }
}
