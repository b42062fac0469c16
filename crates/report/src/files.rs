//! A run's files as text: `trajectory.csv`'s lines and `summary.json`, written the same way by
//! the command-line tool and the Python package.

use std::io::{self, Write};

use crate::RunSummary;

/// Appends numbers as one CSV line to `line`: the shortest text that reads back to the same
/// `f64` (NaN for non-finite values). The line is built in memory and written once, not two
/// writer calls per number.
pub fn push_csv_numbers(line: &mut Vec<u8>, values: &[f64]) {
    let mut buffer = zmij::Buffer::new();
    for (i, &v) in values.iter().enumerate() {
        if i > 0 {
            line.push(b',');
        }
        let text = if v.is_finite() {
            buffer.format_finite(v)
        } else {
            "NaN"
        };
        line.extend_from_slice(text.as_bytes());
    }
    line.push(b'\n');
}

/// `summary.json`: the summary as pretty-printed JSON.
///
/// # Errors
/// The writer's.
pub fn write_summary(out: &mut dyn Write, summary: &RunSummary) -> io::Result<()> {
    serde_json::to_writer_pretty(out, summary).map_err(io::Error::other)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip() {
        let mut out = b"header\n".to_vec();
        let longest = -2.2250738585072014e-308;
        let values = [
            0.1,
            -1e-300,
            1.0 / 3.0,
            60.0,
            f64::NAN,
            longest,
            f64::MAX,
            -0.0,
        ];
        push_csv_numbers(&mut out, &values);
        let text = String::from_utf8(out).unwrap();
        let row = text.strip_prefix("header\n").unwrap();
        assert!(row.ends_with('\n') && !row[..row.len() - 1].contains('\n'));
        let back: Vec<f64> = row
            .trim_end()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(back.len(), values.len());
        for (b, v) in back.iter().zip(&values) {
            assert!(
                b.to_bits() == v.to_bits() || (b.is_nan() && v.is_nan()),
                "{b} vs {v}"
            );
        }
        assert!(row.contains("-2.2250738585072014e-308"));

        let mut empty = Vec::new();
        push_csv_numbers(&mut empty, &[]);
        assert_eq!(empty, b"\n");
    }
}
