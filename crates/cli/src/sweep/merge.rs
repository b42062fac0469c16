//! `mobman merge`: the shards of one sweep joined into one `results.csv`.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::table::{self, Manifest, STATUSES};
use crate::count;
use mobman_draw::atomic::{AtomicFile, create_output_dir};

/// Joins the shard directories `dirs` into `out`; checks that they are all shards of one
/// sweep, complete, that none is missing or given twice, and that `out` is none of them. Streams:
/// memory does not grow with the number of runs. A failed merge leaves no `out` it created.
pub fn run(dirs: &[PathBuf], out: &Path, no_plots: bool) -> anyhow::Result<bool> {
    let manifests: Vec<Manifest> = dirs
        .iter()
        .map(|d| Manifest::read(d))
        .collect::<anyhow::Result<_>>()?;
    crate::out_is_no_input(out, dirs, "merging into a shard would replace its results")?;
    let first = manifests.first().context("no shard directories given")?;
    let n = first.shard[1];
    let mut by_shard: Vec<Option<usize>> = vec![None; n];
    for (i, (m, dir)) in manifests.iter().zip(dirs).enumerate() {
        if m.fingerprint != first.fingerprint || m.shard[1] != n || m.runs != first.runs {
            bail!(
                "{} is not a shard of the same sweep as {}",
                dir.display(),
                dirs[0].display()
            );
        }
        if !m.complete {
            bail!(
                "{} is not complete: finish it with `mobman sweep ... --resume` first",
                dir.display()
            );
        }
        let slot = &mut by_shard[m.shard[0] - 1];
        if let Some(other) = slot.replace(i) {
            bail!(
                "shard {}/{n} is given twice: {} and {}",
                m.shard[0],
                dirs[other].display(),
                dir.display()
            );
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|k| by_shard[k - 1].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        bail!("shards missing: {}", missing.join(", "));
    }
    let order: Vec<&Path> = by_shard
        .into_iter()
        .flatten()
        .map(|i| dirs[i].as_path())
        .collect();
    Manifest::refuse_foreign(out, &first.fingerprint)?;
    let created = !out.exists();
    create_output_dir(out)?;
    let merged = write(&order, first, out, no_plots);
    if merged.is_err() && created {
        let _ = std::fs::remove_dir_all(out);
    }
    let merged = merged?;
    say!(
        "merged {}, {}: {} ok, {} diverged, {} failed, into {}",
        count(n, "shard"),
        count(merged.runs, "run"),
        merged.ok,
        merged.diverged,
        merged.failed,
        out.display()
    );
    Ok(merged.ok == merged.runs)
}

/// Writes the merged `results.csv`, `sweep.json` and plots of the checked shards `dirs`
/// (in shard order) into `out`; returns the merged manifest.
fn write(dirs: &[&Path], first: &Manifest, out: &Path, no_plots: bool) -> anyhow::Result<Manifest> {
    let n = dirs.len();
    let mut readers: Vec<_> = dirs
        .iter()
        .map(|d| table::results(d))
        .collect::<anyhow::Result<_>>()?;
    let mut merged = Manifest {
        shard: [1, 1],
        ok: 0,
        diverged: 0,
        failed: 0,
        ..first.clone()
    };
    let target = out.join("results.csv");
    let mut file = AtomicFile::create(&target)?;
    let shard = |k: usize| dirs[k].join("results.csv").display().to_string();
    let mut header = None;
    for (k, r) in readers.iter_mut().enumerate() {
        let h = r
            .next()
            .with_context(|| format!("{} is empty", shard(k)))?
            .with_context(|| format!("cannot read {}", shard(k)))?;
        if header.get_or_insert_with(|| h.clone()) != &h {
            bail!("{} has a different header", shard(k));
        }
    }
    let header = header.unwrap_or_default();
    let status_column = table::column(&header, "status")?;
    let mut w = csv::Writer::from_writer(&mut file);
    let written =
        |e: csv::Error| anyhow::Error::new(e).context(format!("cannot write {}", target.display()));
    w.write_record(&header).map_err(written)?;
    // Shard K holds the runs i ≡ K − 1 (mod N), in order: the merged order is round robin.
    for run in 0..first.runs {
        let k = run % n;
        let row = readers[k]
            .next()
            .with_context(|| format!("{} ends before run {run}", shard(k)))?
            .with_context(|| format!("cannot read {}", shard(k)))?;
        if row.len() != header.len() {
            bail!("{}: run {run} has {} columns", shard(k), row.len());
        }
        if row[0].parse::<usize>().ok() != Some(run) {
            bail!("{}: expected run {run}, found `{}`", shard(k), &row[0]);
        }
        let status = &row[status_column];
        if !STATUSES.contains(&status) {
            bail!(
                "{}: run {run} has status `{status}`, which is not allowed: it must be one of {}",
                shard(k),
                STATUSES.map(|s| format!("`{s}`")).join(", ")
            );
        }
        merged.count(status);
        w.write_record(&row).map_err(written)?;
    }
    for (k, r) in readers.iter_mut().enumerate() {
        if let Some(row) = r.next() {
            let row = row.with_context(|| format!("cannot read {}", shard(k)))?;
            bail!(
                "{}: line {}, `{}`: a row after the shard's last run; a shard's results.csv holds its runs' rows alone",
                shard(k),
                row.position().map_or(0, csv::Position::line),
                row.iter().collect::<Vec<_>>().join(",")
            );
        }
    }
    w.flush()
        .with_context(|| format!("cannot write {}", target.display()))?;
    drop(w);
    file.commit()?;
    merged.complete = true;
    merged.write(out)?;
    if !no_plots {
        super::figures::write_all(out, &merged)?;
    }
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A complete shard `k` of `n` of a sweep of `runs` runs whose messages are `messages[run]`.
    fn shard(dir: &Path, k: usize, n: usize, messages: &[&str]) {
        std::fs::create_dir_all(dir).unwrap();
        let header = mobman_sweep::header(&["controller.kd".into()], &["m".into()]);
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&header).unwrap();
        for (run, message) in messages.iter().enumerate().skip(k - 1).step_by(n) {
            let run = run.to_string();
            w.write_record([run.as_str(), "100", "diverged", message, "", "0.5"])
                .unwrap();
        }
        std::fs::write(dir.join("results.csv"), w.into_inner().unwrap()).unwrap();
        let manifest = Manifest {
            fingerprint: "f".into(),
            sweep: "s.toml".into(),
            runs: messages.len(),
            shard: [k, n],
            grid_keys: vec!["controller.kd".into()],
            random_keys: Vec::new(),
            complete: true,
            ok: 0,
            diverged: 0,
            failed: 0,
        };
        manifest.write(dir).unwrap();
    }

    #[test]
    fn messages_with_line_breaks_commas_and_quotes_merge_unchanged() {
        let dir = tempfile::tempdir().unwrap();
        let messages = [
            "diverged at t = 1 s, q = [1, 2]",
            "two\nlines",
            "a \"quoted\" word",
            "",
            "\r\n,\"",
        ];
        shard(&dir.path().join("all"), 1, 1, &messages);
        let shards: Vec<PathBuf> = (1..=2).map(|k| dir.path().join(format!("s{k}"))).collect();
        for (k, d) in shards.iter().enumerate() {
            shard(d, k + 1, 2, &messages);
        }
        let out = dir.path().join("merged");
        assert!(!run(&shards, &out, true).unwrap(), "no run is ok");
        let merged = std::fs::read(out.join("results.csv")).unwrap();
        assert_eq!(
            merged,
            std::fs::read(dir.path().join("all/results.csv")).unwrap()
        );
        let rows: Vec<csv::StringRecord> = table::reader(merged.as_slice())
            .into_records()
            .map(Result::unwrap)
            .collect();
        let back: Vec<&str> = rows[1..].iter().map(|r| &r[3]).collect();
        assert_eq!(back, messages);
        assert_eq!(Manifest::read(&out).unwrap().diverged, messages.len());
        // A row after a shard's last run is refused, named by file and line.
        let results = shards[1].join("results.csv");
        let mut text = std::fs::read_to_string(&results).unwrap();
        text += "garbage,1\n";
        std::fs::write(&results, text).unwrap();
        let e = format!(
            "{:#}",
            run(&shards, &dir.path().join("m2"), true).unwrap_err()
        );
        let line = format!("{}: line 5, `garbage,1`: a row after", results.display());
        assert!(e.contains(&line), "{e}");
        assert!(!dir.path().join("m2").exists());
    }
}
