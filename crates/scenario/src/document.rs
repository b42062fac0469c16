//! From TOML text to a [`Scenario`]: the kinds left out filled in, then serde over the TOML
//! values with a typed error ([`Fault`]) and the exact key path of serde_path_to_error.
//!
//! The tagged tables (`[trajectory] kind`, `[solver] method`, `[controller] kinematic` and
//! `dynamic`, ...) are read tag first ([`tagged`]): [`ValueDe`] hands a table's listed keys out
//! before the others, so the tag's value picks the kind before any other key is read, and each
//! key is then read once, by the kind's own keys (`deny_unknown_fields`), with its path.

use std::fmt::Display;
use std::marker::PhantomData;

use serde::de::value::{MapAccessDeserializer, MapDeserializer, SeqDeserializer};
use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, Unexpected, Visitor};
use serde::{Deserialize, Deserializer};
use serde_path_to_error::Segment;
use toml::{Table, Value};

use crate::{Error, Scenario};

/// The tags of the tagged tables: `(table, tag, whether it may be left out)`. A tag that is left
/// out takes the default scenario's kind, so `[solver] rtol = 1e-8` is still BDF.
const TAGS: [(&str, &str, bool); 5] = [
    ("trajectory", "kind", false),
    ("arm_trajectory", "kind", true),
    ("controller", "kinematic", true),
    ("controller", "dynamic", true),
    ("solver", "method", true),
];

/// Parses and deserializes `text` (no value checks: those are [`Scenario::simulation`]'s).
pub(crate) fn parse(text: &str) -> Result<Scenario, Error> {
    let mut table: Table = text.parse().map_err(|e: toml::de::Error| Error::Syntax {
        file: None,
        message: e.to_string(),
    })?;
    sampled_data_default_solver(&mut table);
    let defaults = Table::try_from(Scenario::default()).expect("the default serializes");
    for (name, tag, optional) in TAGS {
        if let Some(Value::Table(t)) = table.get_mut(name) {
            if optional && !t.contains_key(tag) {
                t.insert(tag.into(), defaults[name][tag].clone());
            }
        }
    }
    let mut scenario = read::<Scenario>(Value::Table(table.clone()))
        .map_err(|(path, fault)| keyed(path, fault, &table))?;
    // The per-joint keys have defaults for the 5R only: an arm from a URDF file must write them
    // (the build says so, with the arm's joint count).
    if scenario.arm.urdf.is_none() {
        scenario.arm_trajectory.fill_five_r();
        scenario.initial.fill_five_r();
    }
    Ok(scenario)
}

/// With `[sensing] rate` and no `solver.method`, the method is `"rk43"`: between two ticks
/// the plant alone is not stiff, and the explicit pair restarts at a tick for no right-hand
/// side (docs/performance.md, Sampled-data runs). Other keys of `[solver]` stay as written.
fn sampled_data_default_solver(table: &mut Table) {
    let has_rate = matches!(table.get("sensing"), Some(Value::Table(t)) if t.contains_key("rate"));
    if !has_rate {
        return;
    }
    let solver = table
        .entry("solver")
        .or_insert_with(|| Value::Table(Table::new()));
    if let Value::Table(t) = solver {
        t.entry("method").or_insert_with(|| "rk43".into());
    }
}

/// `T` from `value`, or the key path (entries of arrays by their index) and what is wrong there.
pub(crate) fn read<T: de::DeserializeOwned>(value: Value) -> Result<T, (Vec<String>, Fault)> {
    serde_path_to_error::deserialize(ValueDe::new(value)).map_err(|e| {
        let path = e.path().iter().filter_map(|segment| match segment {
            Segment::Seq { index } => Some(index.to_string()),
            Segment::Map { key } => Some(key.clone()),
            Segment::Enum { .. } | Segment::Unknown => None,
        });
        (path.collect(), e.into_inner())
    })
}

/// The value at `path` (entries of arrays by their index) in `table`.
pub(crate) fn at<'a>(table: &'a Table, path: &[String]) -> Option<&'a Value> {
    let (first, rest) = path.split_first()?;
    rest.iter().try_fold(table.get(first)?, |v, part| match v {
        Value::Array(a) => a.get(part.parse::<usize>().ok()?),
        _ => v.get(part.as_str()),
    })
}

/// The scenario error of `fault` at `path` in `doc`: the value there, and an unknown or missing
/// key of a tagged table named with the table's kinds.
pub(crate) fn keyed(mut path: Vec<String>, fault: Fault, doc: &Table) -> Error {
    let of_kind = |table: &[String]| {
        let tags = TAGS.iter().filter(|(name, ..)| table == [*name]);
        let tags: Vec<String> = tags
            .filter_map(|(name, tag, _)| {
                let value = doc.get(*name)?.get(*tag)?.as_str()?;
                Some(format!("{tag} = \"{value}\""))
            })
            .collect();
        match tags.is_empty() {
            true => String::new(),
            false => format!(" for {}", tags.join(", ")),
        }
    };
    let (value, message) = match fault {
        Fault::UnknownKey { mut allowed, .. } => {
            // `[controller]` holds the keys of two kinds and of the arm reference.
            if path.len() == 2 && path[0] == "controller" {
                allowed.extend(crate::sections::CONTROLLER_KEYS);
                allowed.sort_unstable();
            }
            let kind = of_kind(&path[..path.len().saturating_sub(1)]);
            (
                None,
                format!("unknown key{kind}, expected {}", one_of(&allowed)),
            )
        }
        Fault::Missing(key) => {
            let kind = of_kind(&path);
            path.push(key.into());
            (Some("(missing)".into()), format!("it must be given{kind}"))
        }
        Fault::UnknownName { name, allowed } => (
            Some(format!("\"{name}\"")),
            format!("it must be {}", one_of(allowed)),
        ),
        Fault::Other(message) => {
            let value = at(doc, &path).filter(|v| !v.is_table());
            (value.map(Value::to_string), message)
        }
    };
    let key = match path.is_empty() {
        true => "(top level)".into(),
        false => path.join("."),
    };
    Error::schema(key, value, message)
}

/// Names as serde lists them: "`a`", "`a` or `b`", "one of `a`, `b`, `c`".
fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.as_slice() {
        [] => "nothing".into(),
        [one] => one.clone(),
        [a, b] => format!("{a} or {b}"),
        all => format!("one of {}", all.join(", ")),
    }
}

/// What serde found wrong, before it is keyed: unknown keys and names and missing keys are
/// typed (with what is allowed, from the schema's types), so that no message text is read.
#[derive(Debug, thiserror::Error)]
pub(crate) enum Fault {
    /// A key the table does not have; `allowed` are its keys.
    #[error("unknown key `{key}`")]
    UnknownKey {
        key: String,
        allowed: Vec<&'static str>,
    },
    /// A key that must be given.
    #[error("missing key `{0}`")]
    Missing(&'static str),
    /// A name (a kind, a word) that is not one of `allowed`.
    #[error("unknown name `{name}`")]
    UnknownName {
        name: String,
        allowed: &'static [&'static str],
    },
    /// Any other fault, in serde's words (a wrong type or length names what is expected).
    #[error("{0}")]
    Other(String),
}

impl de::Error for Fault {
    fn custom<T: Display>(message: T) -> Self {
        Fault::Other(message.to_string())
    }

    fn unknown_field(key: &str, allowed: &'static [&'static str]) -> Self {
        Fault::UnknownKey {
            key: key.into(),
            allowed: allowed.to_vec(),
        }
    }

    fn missing_field(key: &'static str) -> Self {
        Fault::Missing(key)
    }

    fn unknown_variant(name: &str, allowed: &'static [&'static str]) -> Self {
        Fault::UnknownName {
            name: name.into(),
            allowed,
        }
    }
}

/// A TOML value as a serde deserializer whose error is `E` (a [`Fault`] for a scenario file,
/// the caller's for a table read again, [`tagged`]). A struct's listed fields come first, in
/// the order listed, then its other keys; an array or a table must be read to its end.
pub(crate) struct ValueDe<E>(Value, PhantomData<E>);

impl<E> ValueDe<E> {
    pub(crate) fn new(value: Value) -> Self {
        Self(value, PhantomData)
    }
}

impl<'de, E: de::Error> IntoDeserializer<'de, E> for ValueDe<E> {
    type Deserializer = Self;

    fn into_deserializer(self) -> Self {
        self
    }
}

impl<'de, E: de::Error> Deserializer<'de> for ValueDe<E> {
    type Error = E;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, E> {
        match self.0 {
            Value::String(s) => visitor.visit_string(s),
            Value::Integer(i) => visitor.visit_i64(i),
            Value::Float(x) => visitor.visit_f64(x),
            Value::Boolean(b) => visitor.visit_bool(b),
            Value::Datetime(d) => visitor.visit_string(d.to_string()),
            Value::Array(a) => {
                let mut seq = SeqDeserializer::new(a.into_iter().map(ValueDe::new));
                let out = visitor.visit_seq(&mut seq)?;
                seq.end()?;
                Ok(out)
            }
            Value::Table(t) => visit_map(t.into_iter().collect(), visitor),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, E> {
        visitor.visit_some(self)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, E> {
        match self.0 {
            Value::String(s) => visitor.visit_enum(s.into_deserializer()),
            other => ValueDe::new(other).deserialize_any(visitor),
        }
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, E> {
        // Only a table: serde's derived structs also read an array, field by field in order,
        // which would take `platform = [1.0, 2.0]` for a mass and a wheel mass (and their
        // error would name the Rust type: "expected struct ArmKeys").
        let t = match self.0 {
            Value::Table(t) => t,
            other => {
                let found = Unexpected::Other(other.type_str());
                return Err(de::Error::invalid_type(found, &"a table"));
            }
        };
        let mut entries: Vec<(String, Value)> = t.into_iter().collect();
        entries.sort_by_key(|(k, _)| fields.iter().position(|f| f == k).unwrap_or(fields.len()));
        visit_map(entries, visitor)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        unit unit_struct newtype_struct seq tuple tuple_struct map identifier ignored_any
    }
}

fn visit_map<'de, E: de::Error, V: Visitor<'de>>(
    entries: Vec<(String, Value)>,
    visitor: V,
) -> Result<V::Value, E> {
    let mut map = MapDeserializer::new(entries.into_iter().map(|(k, v)| (k, ValueDe::new(v))));
    let out = visitor.visit_map(&mut map)?;
    map.end()?;
    Ok(out)
}

/// A tagged table read tag first: `Kinds`, the table's enum read externally tagged, takes the
/// tag's value for its variant and the table's other keys for the variant's. The tag must be
/// the table's first key, as [`ValueDe`] hands it out; from another deserializer (summary.json
/// read back) a table whose tag is not first is read whole and handed out again in that order.
pub(crate) fn tagged<'de, D, Kinds>(d: D, tag: &'static [&'static str]) -> Result<Kinds, D::Error>
where
    D: Deserializer<'de>,
    Kinds: Deserialize<'de>,
{
    d.deserialize_struct("tagged table", tag, TagFirst(tag, false, PhantomData))
}

/// The visitor of [`tagged`]: the tag, whether the table is handed out again, the kinds.
struct TagFirst<Kinds>(&'static [&'static str], bool, PhantomData<Kinds>);

impl<'de, Kinds: Deserialize<'de>> Visitor<'de> for TagFirst<Kinds> {
    type Value = Kinds;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a table with `{}`", self.0[0])
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Kinds, A::Error> {
        let TagFirst(tag, again, _) = self;
        match map.next_key::<String>()? {
            Some(key) if key == tag[0] => {
                Kinds::deserialize(MapAccessDeserializer::new(AsVariant(map, false)))
            }
            Some(key) if !again => replay(key, map, tag, TagFirst(tag, true, PhantomData)),
            _ => Err(de::Error::missing_field(tag[0])),
        }
    }
}

/// `first` (whose value is next) and the rest of `map` read into a table and handed out again
/// by [`ValueDe`], the keys of `fields` first.
pub(crate) fn replay<'de, A: MapAccess<'de>, V: Visitor<'de>>(
    first: String,
    mut map: A,
    fields: &'static [&'static str],
    visitor: V,
) -> Result<V::Value, A::Error> {
    let mut table = Table::new();
    table.insert(first, map.next_value()?);
    while let Some((key, value)) = map.next_entry::<String, Value>()? {
        table.insert(key, value);
    }
    ValueDe::new(Value::Table(table)).deserialize_struct("table", fields, visitor)
}

/// A tagged table whose tag was just read as serde reads an externally tagged enum, a table of
/// one key: the tag's value (read through the table, so that its path is the tag's), whose
/// value is the table's other keys.
struct AsVariant<A>(A, bool);

impl<'de, A: MapAccess<'de>> MapAccess<'de> for AsVariant<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        if std::mem::replace(&mut self.1, true) {
            return Ok(None);
        }
        self.0.next_value_seed(seed).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        seed.deserialize(MapAccessDeserializer::new(&mut self.0))
    }
}

/// The keys of a map up to the first that is not in `only` (every key when `only` is empty),
/// which stays pending for the next part of the table: the parts of `[controller]`.
pub(crate) struct Part<A> {
    /// The table.
    pub(crate) map: A,
    /// A key read whose value is not.
    pub(crate) pending: Option<String>,
    /// The keys of this part.
    pub(crate) only: &'static [&'static str],
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Part<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        let key = match self.pending.take() {
            Some(key) => key,
            // Through the table's own key, so that an unknown key's path is exact.
            None if self.only.is_empty() => return self.map.next_key_seed(seed),
            None => match self.map.next_key()? {
                Some(key) => key,
                None => return Ok(None),
            },
        };
        if !self.only.is_empty() && !self.only.contains(&key.as_str()) {
            self.pending = Some(key);
            return Ok(None);
        }
        seed.deserialize(key.into_deserializer()).map(Some)
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn the_optional_tags_default_to_the_default_scenario_s_kinds() {
        let s = parse("[solver]\nrtol = 1e-8\n[controller]\nkd = 100.0\n").unwrap();
        assert!(matches!(s.solver, crate::SolverSection::Bdf(t) if t.rtol == 1e-8));
        assert_eq!(
            s.controller.dynamic,
            crate::Dynamic::FactitiousForce {
                kd: Some(crate::Kd::Scalar(100.0)),
                kd_inertia: None
            }
        );
        for (table, tag, optional) in TAGS {
            let defaults = toml::Table::try_from(Scenario::default()).unwrap();
            assert!(defaults[table].get(tag).is_some(), "{table}.{tag}");
            if !optional {
                let e = error(&format!("[{table}]\n"));
                assert!(e.contains(&format!("`{table}.{tag}` = (missing)")), "{e}");
            }
        }
    }

    #[test]
    fn errors_name_the_dotted_key() {
        let cases = [
            (
                "[platform]\nmas = 1.0\n",
                "`platform.mas`: unknown key, expected one of `mass`",
            ),
            (
                "[platform]\nmass = \"a\"\n",
                "`platform.mass` = \"a\" is not allowed: invalid type",
            ),
            (
                "[arm]\nmount = [0, \"a\", 0]\n",
                "`arm.mount.1` = \"a\" is not allowed",
            ),
            ("duration = true\n", "`duration` = true is not allowed"),
            (
                "[controller]\nkd = \"a\"\n",
                "`controller.kd` = \"a\" is not allowed: invalid type: string \"a\", expected a \
                 number or an array of numbers (one per reduced velocity)",
            ),
            (
                "durashun = 1.0\n",
                "`durashun`: unknown key, expected one of `name`, `duration`",
            ),
            (
                "[controller_model.robot]\nmass = 1.0\n",
                "`controller_model.robot`: unknown key",
            ),
            (
                "[sensing]\nseed = -1\n",
                "`sensing.seed` = -1 is not allowed",
            ),
            // A key named like its table is a key of the table.
            (
                "[controller]\ncontroller = 1\n",
                "`controller.controller`: unknown key for kinematic = \"samson\"",
            ),
        ];
        for (text, expected) in cases {
            let e = error(text);
            assert!(e.contains(expected), "{text:?}: {e}");
        }
        assert!(error("a = [").contains("line 1"));
    }

    /// A table read back from another deserializer (summary.json's scenario) need not have its
    /// tags first.
    #[test]
    fn a_tagged_table_reads_whatever_the_order_of_its_keys() {
        let text = "[trajectory]\nkind = \"table\"\nfile = \"a.csv\"\n\
                    [controller]\ndynamic = \"artificial-constraint\"\nx0 = 0.3\n";
        let s = parse(text).unwrap();
        // serde_json's maps are sorted: `file` before `kind`, `dynamic` before `kinematic`.
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(serde_json::from_value::<Scenario>(json).unwrap(), s);
    }
}
