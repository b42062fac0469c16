//! The files of a sweep directory: `sweep.json` (what the sweep is, whether it is complete) and
//! the rows of `results.csv` (one per run, ordered by run index; a row's fields are
//! [`mobman_sweep::RunRow::fields`]).

use std::fs::File;
use std::io::{BufReader, Read, Write};
use std::ops::Range;
use std::path::Path;

use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};

use mobman_draw::atomic::write_atomic;

/// `sweep.json`: the identity and the state of one sweep directory.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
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

    /// Refuses an output directory `dir` that holds a run (`summary.json`) or another sweep (a
    /// `sweep.json` with another fingerprint than `fingerprint`): writing there would mix the
    /// files of two results. A directory of the same sweep may be written again.
    pub fn refuse_foreign(dir: &Path, fingerprint: &str) -> anyhow::Result<()> {
        if dir.join("summary.json").exists() {
            bail!(
                "{} holds a run (its summary.json): writing a sweep there would mix their \
                 files; choose another --out",
                dir.display()
            );
        }
        if dir.join("sweep.json").exists()
            && Manifest::read(dir).map_or(true, |m| m.fingerprint != fingerprint)
        {
            bail!(
                "{} holds another sweep (its sweep.json is of a different sweep file, base or \
                 draws): writing there would mix their files; choose another --out",
                dir.display()
            );
        }
        Ok(())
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

/// A CSV reader of `results.csv`, header included among the records; rows of any length (the
/// callers check it). The rows are written by a default [`csv::Writer`] (RFC 4180 quoting
/// where a field needs it: a comma, a quote, a line break; `\n` after each row), which this
/// reads back field for field.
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

/// A finished row of a partial results file.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The run index.
    pub run: usize,
    /// `ok`, `diverged` or `failed`.
    pub status: String,
    /// Where the row is in the file, its line break included.
    pub span: Range<usize>,
}

/// The finished rows of a partial results file, rows are appended as runs finish, so they may
/// come in any order. A row counts only when it ends with a line break, has every column, an
/// index among `expected` (sorted) not seen before, and a known status. The scan stops at a row
/// cut short by a crash (no line break, or a character cut in two), which is never taken for a
/// finished one; a complete row that does not count (a corrupt line) is skipped, its run done
/// again, and the rows after it are kept.
pub fn finished_rows(
    bytes: &[u8],
    header: &[String],
    expected: &[usize],
) -> anyhow::Result<Finished> {
    let mut rows = reader(bytes);
    let mut record = csv::StringRecord::new();
    // A record counts once the line break after it has been read.
    let complete = |rows: &csv::Reader<&[u8]>| {
        let end = rows.position().byte() as usize;
        (end > 0 && bytes[end - 1] == b'\n').then_some(end)
    };
    let mut finished = Finished::default();
    if !rows.read_record(&mut record).unwrap_or(false) || complete(&rows).is_none() {
        return Ok(finished);
    }
    if record.iter().ne(header.iter().map(String::as_str)) {
        bail!("the partial results were written by a different sweep (their header differs)");
    }
    let status_column = header
        .iter()
        .position(|c| c == "status")
        .context("no status column")?;
    finished.end = complete(&rows).unwrap_or(0);
    finished.header = finished.end;
    let mut seen = vec![false; expected.len()];
    // Invalid UTF-8 (a character cut in two) is a row cut short too.
    while rows.read_record(&mut record).unwrap_or(false) {
        let line = record.position().map_or(0, csv::Position::line);
        let Some(end) = complete(&rows) else { break };
        let start = std::mem::replace(&mut finished.end, end);
        let slot = record[0]
            .parse::<usize>()
            .ok()
            .and_then(|run| Some((run, expected.binary_search(&run).ok()?)));
        let status = record.get(status_column).unwrap_or_default();
        match slot.filter(|&(_, slot)| !seen[slot]) {
            Some((run, slot)) if record.len() == header.len() && STATUSES.contains(&status) => {
                seen[slot] = true;
                finished.rows.push(Row {
                    run,
                    status: status.to_string(),
                    span: start..end,
                });
            }
            _ => finished.dropped.push(line),
        }
    }
    Ok(finished)
}

/// What [`finished_rows`] found in a partial results file.
#[derive(Debug, Default)]
pub struct Finished {
    /// Where the header line ends.
    pub header: usize,
    /// Where the complete lines end (the header's and the rows', counted or not): what a run
    /// that continues the file keeps.
    pub end: usize,
    /// The finished rows, in file order.
    pub rows: Vec<Row>,
    /// The lines (from 1, the header's) of the complete rows that did not count.
    pub dropped: Vec<u64>,
}

/// The statuses of a row.
pub const STATUSES: [&str; 3] = ["ok", "diverged", "failed"];

/// Writes the header and the finished rows of a partial results file `bytes`, as
/// [`finished_rows`] found them, ordered by run index, each byte for byte as it is in `bytes`.
pub fn write_ordered(bytes: &[u8], found: &Finished, out: &mut dyn Write) -> anyhow::Result<()> {
    let mut rows: Vec<&Row> = found.rows.iter().collect();
    rows.sort_unstable_by_key(|r| r.run);
    out.write_all(&bytes[..found.header])?;
    for row in rows {
        out.write_all(&bytes[row.span.clone()])?;
    }
    Ok(())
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
        let mut w = csv::Writer::from_writer(Vec::new());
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
        let found = finished_rows(&bytes, &header(), &[0, 1, 2, 3, 4, 5]).unwrap();
        assert_eq!(found.end, bytes.len());
        assert_eq!(found.rows.len(), messages.len());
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
            let found = finished_rows(&full[..cut], &header(), &[0, 2, 4]).unwrap();
            let (valid, done) = (found.end, found.rows);
            let expected = if cut >= second_end { 2 } else { 1 };
            assert_eq!(done.len(), expected, "cut at {cut}");
            assert_eq!((done[0].run, done[0].status.as_str()), (0, "ok"));
            if expected == 2 {
                assert_eq!((done[1].run, done[1].status.as_str()), (2, "diverged"));
                assert_eq!(valid, second_end);
            }
        }
        let found = finished_rows(&full, &header(), &[0, 2, 4]).unwrap();
        assert_eq!((found.end, found.rows.len()), (full.len(), 3));
        // A complete row with a wrong index, an index seen before or an unknown status is
        // dropped, and the rows after it are kept.
        for (second, status) in [("3", "ok"), ("0", "ok"), ("2", "okk")] {
            let bad = rows(&[
                ["0", "1", "ok", "", "0.5", "0.1"],
                [second, "3", status, "", "0.5", "0.1"],
                ["4", "5", "ok", "", "0.25", "0.3"],
            ]);
            let found = finished_rows(&bad, &header(), &[0, 2, 4]).unwrap();
            let runs: Vec<usize> = found.rows.iter().map(|r| r.run).collect();
            assert_eq!(runs, [0, 4], "{second} {status}");
            assert_eq!(found.dropped, [3], "{second} {status}");
            assert_eq!(found.end, bad.len());
        }
        assert!(finished_rows(b"other\n", &header(), &[0]).is_err());
        assert_eq!(finished_rows(b"run,k,sta", &header(), &[0]).unwrap().end, 0);
    }

    /// Rows appended as runs finish come in any order; they are written back ordered by run
    /// index, byte for byte.
    #[test]
    fn rows_in_any_order_are_finished_and_written_back_in_order() {
        let ordered = [
            ["0", "1", "ok", "", "0.5", "0.1"],
            ["2", "3", "diverged", "at t, 3\nand \"then\"", "", "0.2"],
            ["4", "5", "ok", "", "0.25", "0.3"],
            ["6", "7", "failed", "x", "", "0.4"],
        ];
        let shuffled = rows(&[ordered[2], ordered[0], ordered[3], ordered[1]]);
        let expected = [0, 2, 4, 6, 8];
        let found = finished_rows(&shuffled, &header(), &expected).unwrap();
        assert_eq!(found.end, shuffled.len());
        let runs: Vec<usize> = found.rows.iter().map(|r| r.run).collect();
        assert_eq!(runs, [4, 0, 6, 2]);
        let mut out = Vec::new();
        write_ordered(&shuffled, &found, &mut out).unwrap();
        assert_eq!(out, rows(&ordered));
        // A cut row at the end is left out.
        let cut = &shuffled[..shuffled.len() - 3];
        let found = finished_rows(cut, &header(), &expected).unwrap();
        assert_eq!(found.rows.len(), 3);
        let mut out = Vec::new();
        write_ordered(cut, &found, &mut out).unwrap();
        assert_eq!(out, rows(&[ordered[0], ordered[2], ordered[3]]));
        // No rows: the header alone.
        let header_only = rows(&[]);
        let mut out = Vec::new();
        let found = finished_rows(&header_only, &header(), &expected).unwrap();
        write_ordered(&header_only, &found, &mut out).unwrap();
        assert_eq!(out, header_only);
    }
}
