//! The files of a sweep directory: `sweep.json` (what the sweep is, whether it is complete) and
//! the rows of `results.csv` (one per run, ordered by run index).

use std::fs::File;
use std::io::{BufReader, Read, Write};
use std::path::Path;

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};
use toml::Value;

use crate::atomic::write_atomic;

/// `sweep.json`: the identity and the state of one sweep directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Identity of the expanded sweep (base scenario, grid, draws); equal for all shards.
    pub fingerprint: String,
    /// The sweep file.
    pub sweep: String,
    /// Number of runs of the whole sweep.
    pub runs: usize,
    /// `[K, N]`: this directory holds the runs `i` with `i % N == K − 1`.
    pub shard: [usize; 2],
    /// Grid keys, in column order.
    pub grid_keys: Vec<String>,
    /// Random keys, in column order after the grid keys.
    pub random_keys: Vec<String>,
    /// Whether every run of the shard is in `results.csv`.
    pub complete: bool,
    /// Runs that finished, diverged, failed.
    pub ok: usize,
    /// Runs that diverged.
    pub diverged: usize,
    /// Runs that failed otherwise.
    pub failed: usize,
}

impl Manifest {
    /// Reads `dir/sweep.json`.
    pub fn read(dir: &Path) -> anyhow::Result<Self> {
        let path = dir.join("sweep.json");
        let text = std::fs::read_to_string(&path).with_context(|| {
            format!(
                "cannot read {} (is this a sweep directory?)",
                path.display()
            )
        })?;
        serde_json::from_str(&text).with_context(|| format!("in {}", path.display()))
    }

    /// Writes `dir/sweep.json` atomically.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        write_atomic(&dir.join("sweep.json"), |out| {
            Ok(serde_json::to_writer_pretty(out, self)?)
        })
    }

    /// The swept keys, in column order.
    pub fn keys(&self) -> Vec<String> {
        self.grid_keys
            .iter()
            .chain(&self.random_keys)
            .cloned()
            .collect()
    }

    /// Counts a row's status.
    pub fn count(&mut self, status: &str) {
        match status {
            "ok" => self.ok += 1,
            "diverged" => self.diverged += 1,
            _ => self.failed += 1,
        }
    }
}

/// The header of `results.csv`.
pub fn header(keys: &[String], metrics: &[String]) -> Vec<String> {
    let mut h = vec!["run".to_string()];
    h.extend(keys.iter().cloned());
    h.extend(["status".to_string(), "message".to_string()]);
    h.extend(metrics.iter().cloned());
    h.push("wall_s".into());
    h
}

/// A number as a CSV field: the shortest text that reads back to the same `f64`.
pub fn number_field(v: f64) -> String {
    zmij::Buffer::new().format(v).to_string()
}

/// A swept value as a CSV field.
pub fn value_field(v: &Value) -> String {
    match v {
        Value::Float(f) => number_field(*f),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A CSV writer of `results.csv` rows: RFC 4180 quoting where a field needs it (a comma, a
/// quote, a line break), `\n` after each row, so that [`reader`] gives back every field exactly.
pub fn writer<W: Write>(out: W) -> csv::Writer<W> {
    csv::WriterBuilder::new().from_writer(out)
}

/// A CSV reader of `results.csv`, header included among the records; rows of any length (the
/// callers check it).
pub fn reader<R: Read>(input: R) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(input)
}

/// The rows of `dir/results.csv`, the header first, read as they are needed.
pub fn results(dir: &Path) -> anyhow::Result<csv::StringRecordsIntoIter<BufReader<File>>> {
    let path = dir.join("results.csv");
    let file = File::open(&path).with_context(|| format!("cannot open {}", path.display()))?;
    Ok(reader(BufReader::new(file)).into_records())
}

/// The index of column `name` in `header`.
pub fn column(header: &csv::StringRecord, name: &str) -> anyhow::Result<usize> {
    header
        .iter()
        .position(|h| h == name)
        .with_context(|| format!("no column {name}"))
}

/// The finished rows at the start of a partial results file: `(bytes that hold complete,
/// valid rows, their (run index, status))`. A row counts only when it ends with a line break,
/// has every column, an index among `expected` in order, and a known status: a row cut short
/// by a crash is never taken for a finished one.
pub fn finished_rows(
    bytes: &[u8],
    header: &[String],
    expected: &[usize],
) -> anyhow::Result<(usize, Vec<(usize, String)>)> {
    let mut rows = reader(bytes);
    let mut record = csv::StringRecord::new();
    // A record counts once the line break after it has been read.
    let complete = |rows: &csv::Reader<&[u8]>| {
        let end = rows.position().byte() as usize;
        (end > 0 && bytes[end - 1] == b'\n').then_some(end)
    };
    if !rows.read_record(&mut record).unwrap_or(false) || complete(&rows).is_none() {
        return Ok((0, Vec::new()));
    }
    if record.iter().ne(header.iter().map(String::as_str)) {
        bail!("the partial results were written by a different sweep (their header differs)");
    }
    let status_column = header
        .iter()
        .position(|c| c == "status")
        .context("no status column")?;
    let mut valid = complete(&rows).unwrap_or(0);
    let mut done = Vec::new();
    for &next in expected {
        // Invalid UTF-8 (a character cut in two) is a row cut short too.
        if !rows.read_record(&mut record).unwrap_or(false) || record.len() != header.len() {
            break;
        }
        let Some(end) = complete(&rows) else { break };
        let status = &record[status_column];
        if record[0].parse::<usize>().ok() != Some(next)
            || !["ok", "diverged", "failed"].contains(&status)
        {
            break;
        }
        done.push((next, status.to_string()));
        valid = end;
    }
    Ok((valid, done))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header() -> Vec<String> {
        ["run", "k", "status", "message", "m", "wall_s"]
            .map(String::from)
            .into()
    }

    fn rows(rows: &[[&str; 6]]) -> Vec<u8> {
        let mut w = writer(Vec::new());
        w.write_record(header()).unwrap();
        for row in rows {
            w.write_record(row).unwrap();
        }
        w.into_inner().unwrap()
    }

    #[test]
    fn messages_round_trip_exactly() {
        let messages = [
            "plain",
            "diverged at t = 3.2 s, |x| > 1e3",
            "say \"hi\"",
            "",
            "two\nlines\r\nand a \"quoted, comma\"",
            "θ = 0.5 rad",
        ];
        let written: Vec<[&str; 6]> = messages
            .iter()
            .enumerate()
            .map(|(i, m)| {
                [
                    ["0", "1", "2", "3", "4", "5"][i],
                    "x",
                    "diverged",
                    m,
                    "",
                    "0.1",
                ]
            })
            .collect();
        let bytes = rows(&written);
        let mut back = reader(bytes.as_slice());
        let records: Vec<csv::StringRecord> = back.records().map(Result::unwrap).collect();
        assert_eq!(records[0].iter().collect::<Vec<_>>(), header());
        for (record, row) in records[1..].iter().zip(&written) {
            assert_eq!(record.iter().collect::<Vec<_>>(), row);
        }
        assert_eq!(records.len(), messages.len() + 1);
        // And as finished rows of a partial file.
        let (valid, done) = finished_rows(&bytes, &header(), &[0, 1, 2, 3, 4, 5]).unwrap();
        assert_eq!(valid, bytes.len());
        assert_eq!(done.len(), messages.len());
    }

    #[test]
    fn a_row_cut_short_is_not_finished() {
        let full = rows(&[
            ["0", "1", "ok", "", "0.5", "0.1"],
            ["2", "3", "diverged", "at t, 3\nand \"then\"", "", "0.2"],
            ["4", "5", "ok", "", "0.25", "0.3"],
        ]);
        let second_end = full.len() - "4,5,ok,,0.25,0.3\n".len();
        // Cut anywhere inside the third row, or inside the second one's quoted message.
        for cut in (second_end..full.len()).chain([second_end - 5]) {
            let (valid, done) = finished_rows(&full[..cut], &header(), &[0, 2, 4]).unwrap();
            let expected = if cut >= second_end { 2 } else { 1 };
            assert_eq!(done.len(), expected, "cut at {cut}");
            assert_eq!(done[0], (0, "ok".to_string()));
            if expected == 2 {
                assert_eq!(done[1], (2, "diverged".to_string()));
                assert_eq!(valid, second_end);
            }
        }
        let (valid, done) = finished_rows(&full, &header(), &[0, 2, 4]).unwrap();
        assert_eq!((valid, done.len()), (full.len(), 3));
        // A complete-looking row with a wrong index stops the scan too.
        let wrong = rows(&[
            ["0", "1", "ok", "", "0.5", "0.1"],
            ["3", "3", "ok", "", "0.5", "0.1"],
        ]);
        assert_eq!(
            finished_rows(&wrong, &header(), &[0, 2]).unwrap().1.len(),
            1
        );
        assert!(finished_rows(b"other\n", &header(), &[0]).is_err());
        assert_eq!(finished_rows(b"run,k,sta", &header(), &[0]).unwrap().0, 0);
    }
}
