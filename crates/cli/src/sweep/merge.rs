//! `mobman merge`: the shards of one sweep joined into one `results.csv`.

use std::fs::File;
use std::io::{BufRead, BufReader, Lines};
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use super::table::{self, Manifest};
use crate::atomic::write_atomic;

fn lines(dir: &Path) -> anyhow::Result<Lines<BufReader<File>>> {
    let path = dir.join("results.csv");
    let file = File::open(&path).with_context(|| format!("cannot open {}", path.display()))?;
    Ok(BufReader::new(file).lines())
}

/// Joins the shard directories `dirs` into `out`; checks that they are all shards of one
/// sweep, complete, and that none is missing or given twice. Streams: memory does not grow
/// with the number of runs.
pub fn run(dirs: &[PathBuf], out: &Path, no_plots: bool) -> anyhow::Result<bool> {
    let manifests: Vec<Manifest> = dirs
        .iter()
        .map(|d| Manifest::read(d))
        .collect::<anyhow::Result<_>>()?;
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
    let order: Vec<usize> = by_shard.into_iter().flatten().collect();
    let mut readers: Vec<_> = order
        .iter()
        .map(|&i| lines(&dirs[i]))
        .collect::<anyhow::Result<_>>()?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;

    let mut merged = Manifest {
        shard: [1, 1],
        ok: 0,
        diverged: 0,
        failed: 0,
        ..first.clone()
    };
    write_atomic(&out.join("results.csv"), |w| {
        let mut header = None;
        for (k, r) in readers.iter_mut().enumerate() {
            let h = r.next().context("empty results.csv")??;
            if header.get_or_insert_with(|| h.clone()) != &h {
                bail!("{} has a different header", dirs[order[k]].display());
            }
        }
        let header = header.unwrap_or_default();
        let status_column = header
            .split(',')
            .position(|c| c == "status")
            .context("no status column")?;
        writeln!(w, "{header}")?;
        // Shard K holds the runs i ≡ K − 1 (mod N), in order: the merged order is round robin.
        for run in 0..first.runs {
            let k = run % n;
            let line = readers[k]
                .next()
                .with_context(|| format!("{} ends before run {run}", dirs[order[k]].display()))??;
            let fields = table::split(&line).context("unreadable row")?;
            if fields[0].parse::<usize>().ok() != Some(run) {
                bail!(
                    "{}: expected run {run}, found `{}`",
                    dirs[order[k]].display(),
                    fields[0]
                );
            }
            merged.count(&fields[status_column]);
            writeln!(w, "{line}")?;
        }
        Ok(())
    })?;
    merged.complete = true;
    merged.write(out)?;
    if !no_plots {
        super::plots::write_all(out, &merged)?;
    }
    say!(
        "merged {n} shards, {} runs: {} ok, {} diverged, {} failed, into {}",
        merged.runs,
        merged.ok,
        merged.diverged,
        merged.failed,
        out.display()
    );
    Ok(merged.ok == merged.runs)
}
