//! The files of a sweep directory: `sweep.json` (what the sweep is, whether it is complete) and
//! the rows of `results.csv` (one per run, ordered by run index).

use std::io::Write;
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

/// A CSV field: quoted when it holds a comma, a quote or a line break.
pub fn field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!(
            "\"{}\"",
            text.replace('"', "\"\"").replace(['\n', '\r'], " ")
        )
    } else {
        text.to_string()
    }
}

/// A number as a CSV field: the shortest text that reads back to the same `f64`.
pub fn number_field(v: f64) -> String {
    zmij::Buffer::new().format(v).to_string()
}

/// A swept value as a CSV field.
pub fn value_field(v: &Value) -> String {
    match v {
        Value::Float(f) => number_field(*f),
        Value::String(s) => field(s),
        other => field(&other.to_string()),
    }
}

/// Splits one CSV line (without its line break) into fields, undoing [`field`]'s quoting.
pub fn split(line: &str) -> Option<Vec<String>> {
    let mut fields = Vec::new();
    let mut chars = line.chars().peekable();
    loop {
        let mut f = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next()? {
                    '"' if chars.peek() == Some(&'"') => {
                        chars.next();
                        f.push('"');
                    }
                    '"' => break,
                    c => f.push(c),
                }
            }
        }
        while let Some(&c) = chars.peek() {
            if c == ',' {
                break;
            }
            f.push(c);
            chars.next();
        }
        fields.push(f);
        if chars.next().is_none() {
            return Some(fields);
        }
    }
}

/// The finished rows at the start of a partial results file: `(bytes that hold complete,
/// valid rows, their (run index, status))`. A row counts only when it ends with a line break,
/// has every column, an index among `expected` in order, and a known status: a row cut short
/// by a crash is never taken for a finished one.
pub fn finished_rows(
    text: &str,
    header: &str,
    expected: &[usize],
) -> anyhow::Result<(usize, Vec<(usize, String)>)> {
    let Some(first) = text.find('\n') else {
        return Ok((0, Vec::new()));
    };
    if &text[..first] != header {
        bail!("the partial results were written by a different sweep (their header differs)");
    }
    let columns = header.split(',').count();
    let status_column = header
        .split(',')
        .position(|c| c == "status")
        .context("no status column")?;
    let mut valid = first + 1;
    let mut rows = Vec::new();
    let mut expected = expected.iter();
    for line in text[first + 1..].split_inclusive('\n') {
        let Some(body) = line.strip_suffix('\n') else {
            break;
        };
        let Some(fields) = split(body).filter(|f| f.len() == columns) else {
            break;
        };
        let Some(&next) = expected.next() else { break };
        let status = &fields[status_column];
        if fields[0].parse::<usize>().ok() != Some(next)
            || !["ok", "diverged", "failed"].contains(&status.as_str())
        {
            break;
        }
        rows.push((next, status.clone()));
        valid += line.len();
    }
    Ok((valid, rows))
}

/// Writes one line of fields.
pub fn write_line(out: &mut dyn Write, fields: &[String]) -> std::io::Result<()> {
    out.write_all(fields.join(",").as_bytes())?;
    out.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_round_trip_through_quoting() {
        let texts = ["plain", "a, b", "say \"hi\"", "", "x\ny"];
        let line: Vec<String> = texts.iter().map(|t| field(t)).collect();
        let back = split(&line.join(",")).unwrap();
        assert_eq!(back, ["plain", "a, b", "say \"hi\"", "", "x y"]);
    }

    #[test]
    fn a_row_cut_short_is_not_finished() {
        let header = "run,k,status,message,m,wall_s";
        let text = format!("{header}\n0,1,ok,,0.5,0.1\n2,3,diverged,\"at t, 3\",,0.2\n4,5,ok,,0.");
        let (valid, rows) = finished_rows(&text, header, &[0, 2, 4]).unwrap();
        assert_eq!(
            rows,
            vec![(0, "ok".to_string()), (2, "diverged".to_string())]
        );
        assert_eq!(&text[valid..], "4,5,ok,,0.");
        // A complete-looking row with a wrong index stops the scan too.
        let text = format!("{header}\n0,1,ok,,0.5,0.1\n3,3,ok,,0.5,0.1\n");
        assert_eq!(finished_rows(&text, header, &[0, 2]).unwrap().1.len(), 1);
        assert!(finished_rows("other\n", header, &[0]).is_err());
    }
}
