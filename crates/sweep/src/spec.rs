//! Sweep files: a base scenario, a Cartesian grid and random draws over dotted keys of the
//! scenario schema, expanded into numbered runs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mobman_scenario::{Scenario, abridged};
use mobman_sim::{Run, standard_normal};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Deserialize;
use toml::{Table, Value};

use crate::Error;

/// A distribution of a random key, read from its table: which pair of keys it gives says
/// which distribution it is.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum Draw {
    /// Uniform on `[min, max)`.
    Uniform {
        /// The lower end, included.
        min: f64,
        /// The upper end, excluded.
        max: f64,
    },
    /// Normal with mean and standard deviation.
    Normal {
        /// The mean.
        mean: f64,
        /// The standard deviation.
        std: f64,
    },
    /// Log-normal, `median · exp(log_std · z)` with `z` standard normal: positive, for a key
    /// that must be (a mass, a friction coefficient).
    LogNormal {
        /// The median, > 0.
        median: f64,
        /// The standard deviation of the value's logarithm, ≥ 0.
        log_std: f64,
    },
}

/// A sweep file's own tables; the swept keys are checked against the base scenario.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    /// The base scenario file, relative to the sweep file.
    base: PathBuf,
    /// Dotted key → non-empty array of values.
    #[serde(default)]
    grid: BTreeMap<String, Value>,
    random: Option<Random>,
}

/// `[random]`: `count` draws per grid point from the streams of `seed`, and the distributions.
#[derive(Deserialize)]
struct Random {
    count: i64,
    #[serde(default)]
    seed: i64,
    /// Dotted key → `{ min, max }` or `{ mean, std }`.
    #[serde(flatten)]
    draws: BTreeMap<String, Value>,
}

/// A loaded and checked sweep file.
#[derive(Debug)]
pub struct Sweep {
    /// The base scenario file's table, as written: each run starts from it.
    written: Table,
    /// The base scenario with every default filled in, as a table: it says which keys exist.
    base: Value,
    /// Grid keys (alphabetical) and their values; the last key varies fastest.
    grid: Vec<(String, Vec<Value>)>,
    /// The sweep file's folder: a swept `arm.urdf` is relative to it, as the base's own is to
    /// the base file's.
    dir: PathBuf,
    /// Draws per grid point (1 without `[random]`).
    count: usize,
    /// Seed of the random streams.
    seed: u64,
    /// Random keys (alphabetical) and their distributions.
    random: Vec<(String, Draw)>,
    /// Identity of the expanded sweep, shared by its shards.
    pub fingerprint: String,
    /// The number of arm joints.
    joints: usize,
}

/// FNV-1a, 64 bit: a stable hash for fingerprints (std's hasher may change between releases).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

fn parse_draw(key: &str, v: &Value) -> Result<Draw, Error> {
    let valid = |draw: &Draw| match *draw {
        Draw::Uniform { min, max } => min.is_finite() && max.is_finite() && min < max,
        Draw::Normal { mean, std } => mean.is_finite() && std.is_finite() && std >= 0.0,
        Draw::LogNormal { median, log_std } => {
            median.is_finite() && median > 0.0 && log_std.is_finite() && log_std >= 0.0
        }
    };
    Draw::deserialize(v.clone())
        .ok()
        .filter(valid)
        .ok_or_else(|| Error::Draw {
            key: key.to_string(),
            value: v.to_string(),
            hint: quote_hint(key, v),
        })
}

/// When `value` of `key` is a table holding what looks like a swept value deeper down, TOML
/// read an unquoted dotted key (`controller.kd = [...]`) as nested tables: the hint to quote it.
fn quote_hint(key: &str, value: &Value) -> String {
    fn leaf(path: String, value: &Value) -> Option<(String, &Value)> {
        let draw = |t: &Table| {
            ["min", "max", "mean", "std"]
                .iter()
                .any(|k| t.contains_key(*k))
        };
        match value {
            Value::Table(t) if draw(t) => Some((path, value)),
            Value::Table(t) if t.len() == 1 => {
                let (k, v) = t.iter().next()?;
                leaf(format!("{path}.{k}"), v)
            }
            Value::Table(_) => None,
            _ => Some((path, value)),
        }
    }
    leaf(key.to_string(), value)
        .filter(|(dotted, _)| dotted != key)
        .map(|(dotted, v)| {
            format!("; to sweep `{dotted}`, quote the dotted key: \"{dotted}\" = {v}")
        })
        .unwrap_or_default()
}

fn unknown(key: &str, part: &str) -> Error {
    Error::UnknownKey {
        key: key.into(),
        part: part.into(),
    }
}

/// Sets the dotted `key` (`table.key`, `.N` indexes an array from 0) in `written`, a scenario
/// file's table, to `value`. The key must exist in `base`, the same scenario with its defaults
/// filled in, except that a new leaf in an existing table is allowed (a key of another kind,
/// say) and left to the scenario schema. What `written` lacks on the way is added: an empty
/// table (its defaults are the schema's, so that a swept kind, `solver.method` = "rk4" say,
/// does not inherit the keys of the base's kind) or the base's array.
pub fn set_key(written: &mut Table, base: &Value, key: &str, value: Value) -> Result<(), Error> {
    fn set(
        here: &mut Value,
        base: Option<&Value>,
        parts: &[&str],
        key: &str,
        value: Value,
    ) -> Result<(), Error> {
        let Some((part, rest)) = parts.split_first() else {
            if here.is_table() {
                return Err(Error::IsTable { key: key.into() });
            }
            *here = value;
            return Ok(());
        };
        match here {
            Value::Table(t) => {
                let below = base.and_then(|b| b.get(*part));
                if !t.contains_key(*part) {
                    let fresh = match below {
                        Some(Value::Table(_)) => Value::Table(Table::new()),
                        Some(other) => other.clone(),
                        None if rest.is_empty() => Value::Boolean(false),
                        None => return Err(unknown(key, part)),
                    };
                    t.insert(part.to_string(), fresh);
                }
                set(&mut t[*part], below, rest, key, value)
            }
            Value::Array(a) => {
                let len = a.len();
                let Some(i) = part.parse::<usize>().ok().filter(|&i| i < len) else {
                    return Err(Error::OutOfRange {
                        key: key.into(),
                        index: part.to_string(),
                        len,
                    });
                };
                set(&mut a[i], base.and_then(|b| b.get(i)), rest, key, value)
            }
            _ => Err(unknown(key, part)),
        }
    }
    let parts: Vec<&str> = key.split('.').collect();
    let mut root = Value::Table(std::mem::take(written));
    let result = set(&mut root, Some(base), &parts, key, value);
    if let Value::Table(t) = root {
        *written = t;
    }
    result
}

/// The table that says which dotted keys `scenario` has: every key with its defaults filled
/// in, and `[controller_model.<table>]` with every key of the plant's `[<table>]`, whether or
/// not the scenario has that override table (a key it does not write is the plant's, so that
/// an array swept by entry starts as the plant's array).
pub fn key_base(scenario: &Scenario) -> Value {
    let mut base = Value::try_from(scenario).expect("a scenario is a TOML table");
    if let Value::Table(t) = &mut base {
        let plant: Table = ["platform", "arm", "terrain"]
            .into_iter()
            .filter_map(|k| Some((k.to_string(), t.get(k)?.clone())))
            .collect();
        t.insert("controller_model".into(), Value::Table(plant));
        // `[limits]` is left out when it sets nothing; its keys are new leaves of it.
        t.entry("limits")
            .or_insert_with(|| Value::Table(Table::new()));
    }
    base
}

/// The scenario file's table `written` with the dotted keys of `values` set ([`set_key`],
/// the keys checked against `base`, a [`key_base`]), read as a scenario (its schema checked;
/// its values are checked when its simulation is built).
pub fn with_values<'a>(
    written: &Table,
    base: &Value,
    values: impl IntoIterator<Item = (&'a str, Value)>,
) -> Result<(Table, Scenario), Error> {
    let mut table = written.clone();
    for (key, value) in values {
        set_key(&mut table, base, key, value)?;
    }
    let scenario = Scenario::from_toml(&table).map_err(Error::Scenario)?;
    Ok((table, scenario))
}

/// The thread pool for `runs` runs: `jobs` threads (all cores when `None`), but no more than
/// there are runs: thousands of idle workers (`--jobs 5000`) took minutes to run two runs.
pub fn pool(
    jobs: Option<usize>,
    runs: usize,
) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(jobs) = jobs {
        // At least one: zero threads would be rayon's default, all cores.
        pool = pool.num_threads(jobs.min(runs.max(1)));
    }
    pool.build()
}

/// The most runs a sweep may have: their indices alone take 8 bytes a run (0.8 GB here), and a
/// larger product of the grid and the draws is a mistake sooner than a plan.
pub(crate) const MAX_RUNS: f64 = 1e8;

impl Sweep {
    /// Reads a sweep file; its `base` is relative to the sweep file.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::ReadSweep {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(path.parent().unwrap_or(Path::new(".")), &text).map_err(|e| e.in_file(path))
    }

    /// Reads a sweep from TOML text; its `base` is relative to `dir`.
    pub fn parse(dir: &Path, text: &str) -> Result<Self, Error> {
        let file: File = toml::from_str(text).map_err(Error::Syntax)?;
        let base_path = dir.join(&file.base);
        let base_text = std::fs::read_to_string(&base_path).map_err(|source| Error::ReadBase {
            path: base_path.clone(),
            source,
        })?;
        let mut scenario =
            Scenario::parse(&base_text).map_err(|e| Error::Base(e.in_file(&base_path)))?;
        // The scenario parsed, so the text is a TOML table.
        let mut written: Table = base_text.parse().map_err(Error::Syntax)?;
        // An arm's URDF file is relative to the base scenario file, and every run rereads the
        // table.
        let base_dir = base_path.parent().unwrap_or(Path::new(""));
        scenario.resolve_paths(base_dir);
        mobman_scenario::resolve_table_paths(&mut written, base_dir);
        let base = Value::try_from(&scenario).expect("a scenario is a TOML table");

        let mut grid = Vec::new();
        for (key, values) in file.grid {
            match values {
                Value::Array(values) if !values.is_empty() => grid.push((key, values)),
                other => {
                    return Err(Error::Grid {
                        hint: quote_hint(&key, &other),
                        value: other.to_string(),
                        key,
                    });
                }
            }
        }
        let (mut count, mut seed, mut random) = (1, 0, Vec::new());
        if let Some(r) = file.random {
            count = usize::try_from(r.count)
                .ok()
                .filter(|&n| n >= 1)
                .ok_or(Error::Count(r.count))?;
            seed = u64::try_from(r.seed).map_err(|_| Error::Seed(r.seed))?;
            for (key, v) in &r.draws {
                random.push((key.clone(), parse_draw(key, v)?));
            }
        }
        // In floating point, so that a product past `usize` is refused too, not wrapped.
        let runs = grid.iter().map(|(_, v)| v.len() as f64).product::<f64>() * count as f64;
        if runs > MAX_RUNS {
            return Err(Error::TooManyRuns { runs });
        }
        if let Some((key, _)) = random
            .iter()
            .find(|(k, _)| grid.iter().any(|(g, _)| g == k))
        {
            return Err(Error::Both { key: key.clone() });
        }
        let canonical = format!(
            "{}\n{:?}\n{grid:?}\n{count} {seed} {random:?}",
            toml::to_string(&base).expect("a scenario is a TOML table"),
            file.base
        );
        let fingerprint = format!("{:016x}", fnv1a(canonical.as_bytes()));
        let sweep = Sweep {
            written,
            base: key_base(&scenario),
            grid,
            dir: dir.to_path_buf(),
            count,
            seed,
            random,
            fingerprint,
            joints: scenario
                .joints()
                .map_err(|e| Error::Base(e.in_file(&base_path)))?,
        };
        // The keys' paths are checked once here; values when every run is built.
        let mut probe = sweep.written.clone();
        for key in sweep.keys() {
            set_key(&mut probe, &sweep.base, &key, Value::Float(0.0))?;
        }
        Ok(sweep)
    }

    /// Number of runs: grid points × draws.
    pub fn len(&self) -> usize {
        self.grid.iter().map(|(_, v)| v.len()).product::<usize>() * self.count
    }

    /// Whether there are no runs; never for a loaded sweep (its arrays are not empty, its
    /// `count` is at least 1).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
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
                Draw::Normal { mean, std } => mean + std * standard_normal(&mut rng),
                Draw::LogNormal { median, log_std } => {
                    median * (log_std * standard_normal(&mut rng)).exp()
                }
            };
            values.push(Value::Float(x));
        }
        values
    }

    /// The scenario of run `index`, its schema checked (its values are checked as its
    /// simulation is built).
    pub fn scenario(&self, index: usize) -> Result<Scenario, Error> {
        let keys = self.keys();
        let values = keys.iter().map(String::as_str).zip(self.values(index));
        // A URDF file named in the sweep file is relative to it.
        let values = values.map(|(key, value)| match value {
            Value::String(path) if matches!(key, "arm.urdf" | "controller_model.arm.urdf") => {
                let resolved = mobman_scenario::resolve_path(&path, &self.dir);
                (key, Value::String(resolved))
            }
            other => (key, other),
        });
        Ok(with_values(&self.written, &self.base, values)?.1)
    }

    /// The number of arm joints of every run (the base scenario's arm; the arm is not swept).
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// The checked simulation of run `index`; errors name the run and its swept values.
    pub fn simulation(&self, index: usize) -> Result<Box<dyn Run>, Error> {
        let simulation = self
            .scenario(index)
            .and_then(|s| s.simulation().map_err(Error::Scenario));
        simulation.map_err(|source| {
            let assignments: Vec<String> = self
                .keys()
                .iter()
                .zip(self.values(index))
                .map(|(k, v)| format!("{k} = {}", abridged(&v.to_string())))
                .collect();
            Error::Run {
                index,
                assignments: assignments.join(", "),
                source: Box::new(source),
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mobman_scenario::{Dynamic, SolverSection};
    use proptest::prelude::*;

    fn base() -> Value {
        key_base(&Scenario::default())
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
                Scenario::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                continue;
            }
            sweeps += 1;
            let sweep =
                Sweep::load(path).unwrap_or_else(|e| panic!("{}: {}", path.display(), e.chain()));
            let runs: Vec<usize> = if sweep.len() <= 1000 {
                (0..sweep.len()).collect()
            } else {
                vec![0, sweep.len() - 1]
            };
            for i in runs {
                sweep
                    .simulation(i)
                    .unwrap_or_else(|e| panic!("{} run {i}: {}", path.display(), e.chain()));
            }
        }
        assert!(paths.len() >= 10 && sweeps >= 5, "{paths:?}");
    }

    #[test]
    fn dotted_keys_reach_tables_and_array_entries() {
        // A file that leaves everything out: the tables and arrays come from the base.
        let mut t = Table::new();
        set_key(&mut t, &base(), "controller.kd", Value::Integer(100)).unwrap();
        set_key(&mut t, &base(), "arm.link_masses.3", Value::Float(1.5)).unwrap();
        set_key(&mut t, &base(), "duration", Value::Float(2.0)).unwrap();
        let s = Scenario::from_toml(&t).unwrap();
        assert_eq!(
            s.controller.dynamic,
            Dynamic::FactitiousForce {
                kd: Some(mobman_scenario::Kd::Scalar(100.0)),
                kd_inertia: None
            }
        );
        assert_eq!(s.arm.link_masses, [3.0, 2.0, 1.0, 1.5]);
        assert_eq!(s.duration, 2.0);
        let mut t = Table::new();
        for bad in [
            "controller",
            "nothing.kd",
            "arm.link_masses.4",
            "arm.link_masses.x.y",
            "duration.x",
        ] {
            assert!(
                set_key(&mut t, &base(), bad, Value::Float(1.0)).is_err(),
                "{bad}"
            );
        }
        // An unknown leaf in a known table is caught by the schema.
        set_key(&mut t, &base(), "controller.kx", Value::Float(1.0)).unwrap();
        let e = Scenario::from_toml(&t).unwrap_err().to_string();
        assert!(e.contains("`controller.kx`: unknown key"), "{e}");
    }

    /// The adaptive controller's arrays and the patches' keys sweep by entry like any array.
    #[test]
    fn adaptive_and_patch_keys_are_sweepable() {
        let text = "[controller]\ndynamic = \"adaptive-factitious-force\"\n\
                    [[terrain.patch]]\nx = [5.0, 12.0]\ny = [-2.0, 4.0]\n\
                    longitudinal_friction = 0.05\nlateral_friction = 0.2\nblend = 1.0\n";
        let written: Table = text.parse().unwrap();
        let base = Value::try_from(Scenario::parse(text).unwrap()).unwrap();
        let mut t = written.clone();
        set_key(
            &mut t,
            &base,
            "controller.adaptation_gain.1",
            Value::Float(0.5),
        )
        .unwrap();
        set_key(
            &mut t,
            &base,
            "controller.estimate_bounds.1.0",
            Value::Float(0.1),
        )
        .unwrap();
        set_key(
            &mut t,
            &base,
            "terrain.patch.0.lateral_friction",
            Value::Float(0.3),
        )
        .unwrap();
        set_key(&mut t, &base, "terrain.patch.0.x.1", Value::Float(9.0)).unwrap();
        let s = Scenario::from_toml(&t).unwrap();
        let Dynamic::AdaptiveFactitiousForce {
            adaptation_gain,
            estimate_bounds,
            ..
        } = s.controller.dynamic
        else {
            panic!("{:?}", s.controller.dynamic)
        };
        assert_eq!(adaptation_gain[1], 0.5);
        assert_eq!(estimate_bounds[1], [0.1, 2.0]);
        assert_eq!(s.terrain.patch[0].lateral_friction, 0.3);
        assert_eq!(s.terrain.patch[0].x, [5.0, 9.0]);
        s.validate().unwrap();
        assert!(set_key(&mut t, &base, "terrain.patch.1.blend", Value::Float(1.0)).is_err());
    }

    /// A swept kind starts from the keys written in the base file, not from the defaults of
    /// the base's kind: `solver.method = "rk4"` must not inherit BDF's `rtol`.
    #[test]
    fn a_swept_kind_takes_its_own_defaults() {
        let mut t = Table::new();
        set_key(&mut t, &base(), "solver.method", Value::from("rk4")).unwrap();
        set_key(
            &mut t,
            &base(),
            "controller.dynamic",
            Value::from("artificial-constraint"),
        )
        .unwrap();
        let s = Scenario::from_toml(&t).unwrap();
        assert_eq!(s.solver, SolverSection::Rk4 { step: 5e-5 });
        assert_eq!(
            s.controller.dynamic,
            Dynamic::ArtificialConstraint {
                kd: Some(mobman_scenario::Kd::Scalar(300.0)),
                kd_inertia: None,
                x0: 0.2
            }
        );
        // A key written for the base's kind stays, and is an error for the other kind.
        let mut t: Table = "[solver]\nmethod = \"bdf\"\nrtol = 1e-8\n".parse().unwrap();
        set_key(&mut t, &base(), "solver.method", Value::from("rk4")).unwrap();
        let e = Scenario::from_toml(&t).unwrap_err().to_string();
        assert!(
            e.contains("`solver.rtol`: unknown key for method = \"rk4\""),
            "{e}"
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
            written: Table::new(),
            base: base(),
            grid,
            dir: PathBuf::new(),
            count,
            seed: 3,
            random,
            fingerprint: String::new(),
            joints: 5,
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

    /// Which pair of keys a draw gives says its distribution; any other set of keys, or values
    /// out of range, is refused.
    #[test]
    fn draws_are_read_by_their_keys() {
        let draw = |text: &str| parse_draw("k", &text.parse::<Table>().unwrap().into());
        assert_eq!(
            draw("min = 1\nmax = 2.5").unwrap(),
            Draw::Uniform { min: 1.0, max: 2.5 }
        );
        assert_eq!(
            draw("mean = 1.0\nstd = 0").unwrap(),
            Draw::Normal {
                mean: 1.0,
                std: 0.0
            }
        );
        assert_eq!(
            draw("median = 2.0\nlog_std = 0.1").unwrap(),
            Draw::LogNormal {
                median: 2.0,
                log_std: 0.1
            }
        );
        for bad in [
            "min = 1.0\nmax = 2.0\nmean = 1.0",
            "min = 1.0",
            "mean = 1.0\nstd = 0.1\nmedian = 1.0\nlog_std = 0.1",
            "min = 2.0\nmax = 1.0",
            "mean = 1.0\nstd = -0.1",
            "median = 0.0\nlog_std = 0.1",
            "min = 1.0\nmax = \"2\"",
        ] {
            assert!(
                matches!(draw(bad), Err(Error::Draw { .. })),
                "{bad}: {:?}",
                draw(bad)
            );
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
