//! Sweep files: a base scenario, a Cartesian grid and random draws over dotted keys of the
//! scenario schema, expanded into numbered runs.

use std::path::Path;

use anyhow::{Context, bail};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use toml::{Table, Value};

use crate::scenario::Scenario;

/// A distribution of a random key.
#[derive(Clone, Debug, PartialEq)]
pub enum Draw {
    /// Uniform on `[min, max)`.
    Uniform { min: f64, max: f64 },
    /// Normal with mean and standard deviation.
    Normal { mean: f64, std: f64 },
}

/// A loaded and checked sweep file.
#[derive(Debug)]
pub struct Sweep {
    /// The base scenario with every default filled in.
    base: Table,
    /// Grid keys (alphabetical) and their values; the last key varies fastest.
    grid: Vec<(String, Vec<Value>)>,
    /// Draws per grid point (1 without `[random]`).
    count: usize,
    /// Seed of the random streams.
    seed: u64,
    /// Random keys (alphabetical) and their distributions.
    random: Vec<(String, Draw)>,
    /// Identity of the expanded sweep, shared by its shards.
    pub fingerprint: String,
}

/// FNV-1a, 64 bit: a stable hash for fingerprints (std's hasher may change between releases).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

fn parse_draw(key: &str, v: &Value) -> anyhow::Result<Draw> {
    let Some(t) = v.as_table() else {
        bail!("[random] `{key}` must be {{ min = .., max = .. }} or {{ mean = .., std = .. }}");
    };
    let field = |name: &str| t.get(name).and_then(number);
    let mut names: Vec<&str> = t.keys().map(String::as_str).collect();
    names.sort_unstable();
    match (
        names.as_slice(),
        field("min"),
        field("max"),
        field("mean"),
        field("std"),
    ) {
        (["max", "min"], Some(min), Some(max), _, _)
            if min.is_finite() && max.is_finite() && min < max =>
        {
            Ok(Draw::Uniform { min, max })
        }
        (["mean", "std"], _, _, Some(mean), Some(std))
            if mean.is_finite() && std.is_finite() && std >= 0.0 =>
        {
            Ok(Draw::Normal { mean, std })
        }
        _ => bail!(
            "[random] `{key}` = {v} is not allowed: it must be {{ min = a, max = b }} with finite \
             a < b, or {{ mean = m, std = s }} with finite m and s ≥ 0"
        ),
    }
}

/// Sets the dotted `key` (`table.key`, `.N` indexes an array from 0) in `root`, the fully
/// resolved base scenario. Its tables and arrays must exist; a new leaf in an existing table is
/// allowed (optional keys such as a trajectory's parameters) and checked by the scenario schema
/// when the run is built.
pub fn set_key(root: &mut Table, key: &str, value: Value) -> anyhow::Result<()> {
    let parts: Vec<&str> = key.split('.').collect();
    let (last, path) = parts.split_last().context("empty key")?;
    let mut here: &mut Value = root
        .get_mut(parts[0])
        .filter(|_| !path.is_empty())
        .map_or_else(|| Err(anyhow::anyhow!("unknown key `{key}`")), Ok)?;
    for part in &path[1..] {
        here = match here {
            Value::Table(t) => t.get_mut(*part),
            Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        }
        .with_context(|| format!("unknown key `{key}` (no `{part}` there)"))?;
    }
    let slot = match here {
        // A new leaf is checked by the scenario schema when the run is built.
        Value::Table(t) => t.entry(last.to_string()).or_insert(Value::Boolean(false)),
        Value::Array(a) => {
            let len = a.len();
            last.parse::<usize>()
                .ok()
                .and_then(|i| a.get_mut(i))
                .with_context(|| {
                    format!("`{key}`: index {last} is out of range (the array has {len} entries)")
                })?
        }
        _ => bail!("unknown key `{key}`"),
    };
    // Integers are fine where the schema holds a float.
    *slot = match (&*slot, value) {
        (Value::Float(_), Value::Integer(i)) => Value::Float(i as f64),
        (_, v) => v,
    };
    Ok(())
}

impl Sweep {
    /// Reads a sweep file; its `base` is relative to the sweep file.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read sweep file {}", path.display()))?;
        Self::parse(path, &text).with_context(|| format!("in sweep file {}", path.display()))
    }

    fn parse(path: &Path, text: &str) -> anyhow::Result<Self> {
        let mut file: Table = toml::from_str(text)?;
        if let Some(unknown) = file
            .keys()
            .find(|k| !["base", "grid", "random"].contains(&k.as_str()))
        {
            bail!("unknown key `{unknown}`: a sweep file has `base`, [grid] and [random]");
        }
        let base_name = file
            .get("base")
            .and_then(Value::as_str)
            .context("`base` (the scenario file) is missing")?;
        let base_path = path.parent().unwrap_or(Path::new(".")).join(base_name);
        let scenario = Scenario::load(&base_path).context("base scenario")?;
        let base = match Value::try_from(&scenario)? {
            Value::Table(t) => t,
            _ => bail!("base scenario is not a table"),
        };

        let mut grid = Vec::new();
        if let Some(g) = file.remove("grid") {
            let Value::Table(g) = g else {
                bail!("[grid] must be a table")
            };
            for (key, values) in g {
                match values {
                    Value::Array(values) if !values.is_empty() => grid.push((key, values)),
                    other => bail!(
                        "[grid] `{key}` = {other} is not allowed: it must be a non-empty array"
                    ),
                }
            }
        }
        let (mut count, mut seed, mut random) = (1, 0, Vec::new());
        if let Some(r) = file.remove("random") {
            let Value::Table(mut r) = r else {
                bail!("[random] must be a table")
            };
            count = match r.remove("count") {
                Some(Value::Integer(n)) if n >= 1 => n as usize,
                other => {
                    bail!("[random] `count` = {other:?} is not allowed: it must be an integer ≥ 1")
                }
            };
            seed = match r.remove("seed") {
                None => 0,
                Some(Value::Integer(n)) if n >= 0 => n as u64,
                Some(other) => {
                    bail!("[random] `seed` = {other} is not allowed: it must be an integer ≥ 0")
                }
            };
            for (key, v) in r {
                random.push((key.clone(), parse_draw(&key, &v)?));
            }
        }
        if let Some((key, _)) = random
            .iter()
            .find(|(k, _)| grid.iter().any(|(g, _)| g == k))
        {
            bail!("`{key}` is both in [grid] and in [random]");
        }
        let canonical = format!(
            "{}\n{file:?}\n{grid:?}\n{count} {seed} {random:?}",
            toml::to_string(&base)?
        );
        let fingerprint = format!("{:016x}", fnv1a(canonical.as_bytes()));
        let sweep = Sweep {
            base,
            grid,
            count,
            seed,
            random,
            fingerprint,
        };
        // The keys' paths are checked once here; values when every run is built.
        let mut probe = sweep.base.clone();
        for key in sweep.keys() {
            set_key(&mut probe, &key, Value::Float(0.0))?;
        }
        Ok(sweep)
    }

    /// Number of runs: grid points × draws.
    pub fn len(&self) -> usize {
        self.grid.iter().map(|(_, v)| v.len()).product::<usize>() * self.count
    }

    /// The swept keys, grid keys first, as they appear as columns.
    pub fn keys(&self) -> Vec<String> {
        self.grid
            .iter()
            .map(|(k, _)| k.clone())
            .chain(self.random.iter().map(|(k, _)| k.clone()))
            .collect()
    }

    /// Number of grid keys (the first ones of [`Sweep::keys`]).
    pub fn grid_dims(&self) -> usize {
        self.grid.len()
    }

    /// The swept values of run `index` (grid point `index / count`, draw `index % count`).
    pub fn values(&self, index: usize) -> Vec<Value> {
        let mut point = index / self.count;
        let mut values = vec![Value::Boolean(false); self.grid.len()];
        for (slot, (_, options)) in values.iter_mut().zip(&self.grid).rev() {
            *slot = options[point % options.len()].clone();
            point /= options.len();
        }
        // One stream per run index: the draws do not depend on which thread runs what.
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index as u64);
        for (_, draw) in &self.random {
            let x = match *draw {
                Draw::Uniform { min, max } => min + (max - min) * rng.random::<f64>(),
                Draw::Normal { mean, std } => {
                    // Box-Muller; 1 − u lies in (0, 1], so the logarithm is finite.
                    let (u1, u2) = (1.0 - rng.random::<f64>(), rng.random::<f64>());
                    mean + std * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
                }
            };
            values.push(Value::Float(x));
        }
        values
    }

    /// The checked scenario of run `index`; errors name the run and its swept values.
    pub fn scenario(&self, index: usize) -> anyhow::Result<Scenario> {
        let values = self.values(index);
        let mut table = self.base.clone();
        for (key, value) in self.keys().iter().zip(&values) {
            set_key(&mut table, key, value.clone())?;
        }
        Scenario::from_table(table).with_context(|| {
            let assignments: Vec<String> = self
                .keys()
                .iter()
                .zip(&values)
                .map(|(k, v)| format!("{k} = {v}"))
                .collect();
            format!("run {index} ({})", assignments.join(", "))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn base() -> Table {
        match Value::try_from(Scenario::default()).unwrap() {
            Value::Table(t) => t,
            _ => unreachable!(),
        }
    }

    /// Every scenario and sweep file shipped in `scenarios/` loads, and every run of every
    /// sweep (the first and last of the big ones) builds a valid simulation.
    #[test]
    fn every_shipped_scenario_and_sweep_is_valid() {
        fn files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    files(&path, out);
                } else if path.extension().is_some_and(|e| e == "toml") {
                    out.push(path);
                }
            }
        }
        let mut paths = Vec::new();
        files(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios"),
            &mut paths,
        );
        let mut sweeps = 0;
        for path in &paths {
            let text = std::fs::read_to_string(path).unwrap();
            let table: Table = toml::from_str(&text).unwrap();
            if !table.contains_key("base") {
                Scenario::load(path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
                continue;
            }
            sweeps += 1;
            let sweep = Sweep::load(path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
            let runs: Vec<usize> = if sweep.len() <= 1000 {
                (0..sweep.len()).collect()
            } else {
                vec![0, sweep.len() - 1]
            };
            for i in runs {
                let scenario = sweep.scenario(i).unwrap();
                scenario
                    .simulation()
                    .unwrap_or_else(|e| panic!("{} run {i}: {e}", path.display()));
            }
        }
        assert!(paths.len() >= 10 && sweeps >= 5, "{paths:?}");
    }

    #[test]
    fn dotted_keys_reach_tables_and_array_entries() {
        let mut t = base();
        set_key(&mut t, "controller.kd", Value::Integer(100)).unwrap();
        set_key(&mut t, "arm.link_masses.3", Value::Float(1.5)).unwrap();
        let s = Scenario::from_table(t).unwrap();
        assert_eq!(s.controller.kd, 100.0);
        assert_eq!(s.arm.link_masses, [3.0, 2.0, 1.0, 1.5]);
        let mut t = base();
        for bad in [
            "controller",
            "nothing.kd",
            "arm.link_masses.4",
            "arm.link_masses.x.y",
            "duration.x",
        ] {
            assert!(set_key(&mut t, bad, Value::Float(1.0)).is_err(), "{bad}");
        }
        // An unknown leaf in a known table is caught by the schema.
        set_key(&mut t, "controller.kx", Value::Float(1.0)).unwrap();
        assert!(
            Scenario::from_table(t)
                .unwrap_err()
                .to_string()
                .contains("kx")
        );
    }

    fn grid_sweep(sizes: &[usize], count: usize) -> Sweep {
        let keys = [
            "controller.k1",
            "controller.k2",
            "controller.kd",
            "controller.lambda",
        ];
        let grid = sizes
            .iter()
            .zip(keys)
            .map(|(&n, k)| {
                (
                    k.to_string(),
                    (1..=n).map(|i| Value::Float(i as f64)).collect(),
                )
            })
            .collect();
        let random = vec![(
            "terrain.lateral_friction".to_string(),
            Draw::Uniform { min: 0.2, max: 0.8 },
        )];
        Sweep {
            base: base(),
            grid,
            count,
            seed: 3,
            random,
            fingerprint: String::new(),
        }
    }

    proptest! {
        #[test]
        fn the_grid_is_the_cartesian_product_in_run_order(sizes in prop::collection::vec(1usize..4, 1..4), count in 1usize..3) {
            let sweep = grid_sweep(&sizes, count);
            let n = sweep.len();
            prop_assert_eq!(n, sizes.iter().product::<usize>() * count);
            let mut seen = std::collections::BTreeSet::new();
            for i in 0..n {
                let values = sweep.values(i);
                // Mixed radix: run i is grid point i / count; the last key varies fastest.
                let mut stride = 1;
                for j in (0..sizes.len()).rev() {
                    let expected = 1 + (i / count / stride) % sizes[j];
                    prop_assert_eq!(&values[j], &Value::Float(expected as f64));
                    stride *= sizes[j];
                }
                seen.insert(format!("{:?}", &values[..sizes.len()]));
            }
            prop_assert_eq!(seen.len(), n / count);
        }

        #[test]
        fn draws_depend_on_the_run_index_only(index in 0usize..1000, seed in 0u64..100) {
            let mut sweep = grid_sweep(&[2], 500);
            sweep.seed = seed;
            let a = sweep.values(index);
            prop_assert_eq!(&a, &sweep.values(index));
            let x = a[1].as_float().unwrap();
            prop_assert!((0.2..0.8).contains(&x));
            prop_assert_ne!(&a[1], &sweep.values(index + 1)[1]);
        }
    }

    #[test]
    fn normal_draws_have_the_asked_moments() {
        let mut sweep = grid_sweep(&[1], 4000);
        sweep.random = vec![(
            "arm.link_masses.3".into(),
            Draw::Normal {
                mean: 1.0,
                std: 0.1,
            },
        )];
        let x: Vec<f64> = (0..4000)
            .map(|i| sweep.values(i)[1].as_float().unwrap())
            .collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        assert!((mean - 1.0).abs() < 0.01, "mean {mean}");
        assert!((var.sqrt() - 0.1).abs() < 0.005, "std {}", var.sqrt());
    }
}
