//! From TOML text to a [`Scenario`]: the default kinds filled in, then serde, and serde's error
//! turned into one that names the dotted key, from the place in the text toml points at.

use std::ops::Range;

use serde::Deserialize;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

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
    let mut doc = DeTable::parse(text).map_err(|e| Error::Syntax {
        file: None,
        message: e.to_string(),
    })?;
    let defaults = toml::Table::try_from(Scenario::default()).expect("the default serializes");
    sampled_data_default_solver(&mut doc);
    for (table, tag, optional) in TAGS {
        let Some(DeValue::Table(t)) = doc.get_mut().get_mut(table).map(Spanned::get_mut) else {
            continue;
        };
        if optional && !t.contains_key(tag) {
            let value = defaults[table][tag].as_str().expect("tags are strings");
            t.insert(
                Spanned::new(0..0, tag.into()),
                Spanned::new(0..0, DeValue::String(value.to_string().into())),
            );
        }
    }
    let mut scenario = Scenario::deserialize(toml::de::Deserializer::from(doc.clone()))
        .map_err(|e| keyed(doc.get_ref(), text, &e))?;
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
fn sampled_data_default_solver(doc: &mut Spanned<DeTable<'_>>) {
    let has_rate = matches!(
        doc.get_ref().get("sensing").map(Spanned::get_ref),
        Some(DeValue::Table(t)) if t.contains_key("rate")
    );
    if !has_rate {
        return;
    }
    let root = doc.get_mut();
    if !root.contains_key("solver") {
        root.insert(
            Spanned::new(0..0, "solver".into()),
            Spanned::new(0..0, DeValue::Table(DeTable::new())),
        );
    }
    if let Some(DeValue::Table(t)) = root.get_mut("solver").map(Spanned::get_mut) {
        if !t.contains_key("method") {
            t.insert(
                Spanned::new(0..0, "method".into()),
                Spanned::new(0..0, DeValue::String("rk43".into())),
            );
        }
    }
}

/// The deepest key whose key or value covers `span`: its dotted path in `path`, its value, and
/// whether toml pointed at the key itself (an unknown key) rather than into its value.
fn locate<'a, 'i>(
    table: &'a DeTable<'i>,
    span: &Range<usize>,
    path: &mut Vec<String>,
) -> Option<(&'a Spanned<DeValue<'i>>, bool)> {
    for (key, value) in table {
        if covers(key.span(), span) {
            path.push(key.get_ref().to_string());
            return Some((value, true));
        }
        path.push(key.get_ref().to_string());
        // A `[table]`'s span is its header only: look at its keys first.
        if let DeValue::Table(t) = value.get_ref() {
            if let Some(found) = locate(t, span, path) {
                return Some(found);
            }
        }
        // An array of tables (`[[terrain.patch]]`): each table's span is its header only too.
        if let DeValue::Array(a) = value.get_ref() {
            for (i, item) in a.iter().enumerate() {
                if let DeValue::Table(t) = item.get_ref() {
                    path.push(i.to_string());
                    if let Some(found) = locate(t, span, path) {
                        return Some(found);
                    }
                    if covers(item.span(), span) {
                        return Some((item, false));
                    }
                    path.pop();
                }
            }
        }
        if covers(value.span(), span) {
            return Some(within(value, span, path));
        }
        path.pop();
    }
    None
}

fn covers(outer: Range<usize>, inner: &Range<usize>) -> bool {
    outer != (0..0) && outer.start <= inner.start && inner.end <= outer.end
}

fn within<'a, 'i>(
    value: &'a Spanned<DeValue<'i>>,
    span: &Range<usize>,
    path: &mut Vec<String>,
) -> (&'a Spanned<DeValue<'i>>, bool) {
    match value.get_ref() {
        DeValue::Table(t) => locate(t, span, path).unwrap_or((value, false)),
        DeValue::Array(a) => match a.iter().position(|v| covers(v.span(), span)) {
            Some(i) => {
                path.push(i.to_string());
                within(&a[i], span, path)
            }
            None => (value, false),
        },
        _ => (value, false),
    }
}

/// The name between the first pair of backticks after `prefix`, as serde writes
/// "unknown field `x`, expected ...".
pub(crate) fn quoted<'m>(message: &'m str, prefix: &str) -> Option<(&'m str, &'m str)> {
    let rest = message.strip_prefix(prefix)?.strip_prefix('`')?;
    let (name, rest) = rest.split_once('`')?;
    Some((name, rest.trim_start_matches(", ")))
}

/// toml's error, keyed. Inside a tagged table serde has buffered the keys and toml can only point
/// at the table; there the key comes from serde's message where it names it (unknown and
/// missing keys, unknown kinds), and from [`culprit`] where it does not (a wrong value).
fn keyed(doc: &DeTable<'_>, text: &str, e: &toml::de::Error) -> Error {
    let message = e.message().to_string();
    let mut path = Vec::new();
    let found = e.span().and_then(|span| locate(doc, &span, &mut path));
    // A table toml pointed into, as opposed to a key or a value.
    let table = match found {
        Some((v, false)) => v.get_ref().as_table(),
        _ => None,
    };
    let tags: Vec<String> = match table {
        Some(t) => TAGS
            .iter()
            .filter(|(name, _, _)| path.len() == 1 && path[0] == *name)
            .filter_map(|(_, tag, _)| {
                let v = t.get(*tag)?.get_ref().as_str()?;
                Some(format!("{tag} = \"{v}\""))
            })
            .collect(),
        None => Vec::new(),
    };
    let of_kind = if tags.is_empty() {
        String::new()
    } else {
        format!(" for {}", tags.join(", "))
    };
    let schema = |path: Vec<String>, value: Option<String>, message: String| Error::Schema {
        file: None,
        key: if path.is_empty() {
            "(top level)".into()
        } else {
            path.join(".")
        },
        value,
        message,
    };
    if let Some((field, expected)) = quoted(&message, "unknown field ") {
        if table.is_some() {
            path.push(field.to_string());
        }
        return schema(path, None, format!("unknown key{of_kind}, {expected}"));
    }
    if let Some((field, _)) = quoted(&message, "missing field ") {
        path.push(field.to_string());
        return schema(
            path,
            Some("(missing)".into()),
            format!("it must be given{of_kind}"),
        );
    }
    if let Some((variant, expected)) = quoted(&message, "unknown variant ") {
        // In a buffered table the key is the one holding that name.
        if let Some(t) = table {
            if let Some((key, _)) = t
                .iter()
                .find(|(_, v)| v.get_ref().as_str() == Some(variant))
            {
                path.push(key.get_ref().to_string());
            }
        }
        let allowed = expected.strip_prefix("expected ").unwrap_or(expected);
        return schema(
            path,
            Some(format!("\"{variant}\"")),
            format!("it must be {allowed}"),
        );
    }
    if let (Some(t), [name]) = (table, path.as_slice()) {
        if let Some(key) = culprit(doc, name, &message) {
            let value = t.get(key.as_str()).and_then(|v| text.get(v.span()));
            let value = value.map(str::to_string);
            return schema(vec![name.clone(), key], value, message);
        }
    }
    let value = match found {
        Some((v, false)) if table.is_none() => text.get(v.span()).map(str::to_string),
        _ => None,
    };
    schema(path, value, message)
}

/// The key of the tagged table `name` whose value gives the error `message`. serde reads a
/// tagged table whole before it looks at its keys, so toml can only point at the table, and
/// serde's message names no key. Each key is read again alone, with the table's tags (a tag
/// alone, with the default scenario's other tags), the rest of the scenario at its defaults:
/// serde checks a key's value as it reads it, before it looks for missing keys, so a key that
/// alone gives the same message is the one (of two keys with the same fault, the first).
fn culprit(doc: &DeTable<'_>, name: &str, message: &str) -> Option<String> {
    let tags: Vec<&str> = TAGS
        .iter()
        .filter(|(table, _, _)| *table == name)
        .map(|(_, tag, _)| *tag)
        .collect();
    if tags.is_empty() {
        return None;
    }
    // The document as written, its left-out tags filled in (as `parse` did).
    let doc = Spanned::new(0..0, doc.clone());
    let whole = toml::Table::deserialize(toml::de::Deserializer::from(doc)).ok()?;
    let table = whole.get(name)?.as_table()?;
    let defaults = toml::Table::try_from(Scenario::default()).ok()?;
    let pick = |from: &toml::Table| -> toml::Table {
        let tagged = from.iter().filter(|(k, _)| tags.contains(&k.as_str()));
        tagged.map(|(k, v)| (k.clone(), v.clone())).collect()
    };
    let (written_tags, default_tags) = (pick(table), pick(defaults.get(name)?.as_table()?));
    let is_tag = |k: &String| tags.contains(&k.as_str());
    let mut keys = table
        .keys()
        .filter(|k| is_tag(k))
        .chain(table.keys().filter(|k| !is_tag(k)));
    keys.find(|key| {
        let mut alone = if is_tag(key) {
            default_tags.clone()
        } else {
            written_tags.clone()
        };
        alone.insert((*key).clone(), table[*key].clone());
        let probe = toml::Table::from_iter([(name.to_string(), toml::Value::Table(alone))]);
        matches!(Scenario::deserialize(probe), Err(e) if e.message() == message)
    })
    .cloned()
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
        assert!(matches!(s.solver, crate::SolverSection::Bdf { rtol, .. } if rtol == 1e-8));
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
        ];
        for (text, expected) in cases {
            let e = error(text);
            assert!(e.contains(expected), "{text:?}: {e}");
        }
        assert!(error("a = [").contains("line 1"));
    }
}
