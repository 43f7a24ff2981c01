//! Where each key of a TOML document is written, so that a value rejected after parsing can be
//! reported at its file line. Keys are dotted paths with 0-based indices for arrays of tables:
//! `traffic.bus_passes_per_lane_per_day`, `cases[1].scale.damping`. [`KeyStyle`] finds a key
//! of a flat parameter file, TOML or JSON, by a line scan.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::line_of;

/// The 1-based line of every key path of a document.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct KeyLines {
    lines: Vec<(String, usize)>,
}

impl KeyLines {
    /// Index the keys of `text`; a document that does not parse gives an empty index (its parse
    /// error is reported by the deserialiser, with its own line).
    pub(crate) fn of_toml(text: &str) -> Self {
        let mut lines = Vec::new();
        if let Ok(doc) = DeTable::parse(text) {
            walk(text, doc.get_ref(), "", &mut lines);
        }
        Self { lines }
    }

    /// Line of `path`, or of its closest enclosing key that was written (a table header for a
    /// key left at its default), or 0 when nothing of it is in the document.
    pub(crate) fn line(&self, path: &str) -> usize {
        let mut p = path;
        loop {
            if let Some((_, l)) = self.lines.iter().find(|(k, _)| k == p) {
                return *l;
            }
            match p.rfind(['.', '[']) {
                Some(i) => p = &p[..i],
                None => return 0,
            }
        }
    }
}

fn walk(text: &str, table: &DeTable<'_>, prefix: &str, out: &mut Vec<(String, usize)>) {
    for (key, value) in table.iter() {
        let path = if prefix.is_empty() {
            key.get_ref().to_string()
        } else {
            format!("{prefix}.{}", key.get_ref())
        };
        out.push((path.clone(), line_of(text, key.span().start)));
        visit(text, value, &path, out);
    }
}

fn visit(text: &str, value: &Spanned<DeValue<'_>>, path: &str, out: &mut Vec<(String, usize)>) {
    match value.get_ref() {
        DeValue::Table(t) => walk(text, t, path, out),
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let p = format!("{path}[{i}]");
                out.push((p.clone(), line_of(text, item.span().start)));
                visit(text, item, &p, out);
            }
        }
        _ => {}
    }
}

/// The syntax of a parameter file, for finding the line of a key in it.
#[derive(Clone, Copy)]
pub(crate) enum KeyStyle {
    /// TOML.
    Toml,
    /// JSON.
    Json,
}

impl KeyStyle {
    /// 1-based line where `key` is assigned, 0 if it cannot be found.
    pub(crate) fn line_of_key(self, text: &str, key: &str) -> usize {
        for (i, line) in text.lines().enumerate() {
            let t = line.trim_start();
            let hit = match self {
                KeyStyle::Toml => t
                    .strip_prefix(key)
                    .is_some_and(|rest| rest.trim_start().starts_with('=')),
                KeyStyle::Json => t.contains(&format!("\"{key}\"")),
            };
            if hit {
                return i + 1;
            }
        }
        0
    }
}

impl KeyStyle {
    /// 1-based line of the table `[name]` (TOML) or the key `"name"` (JSON), 0 if absent.
    pub(crate) fn line_of_section(self, text: &str, name: &str) -> usize {
        let hit = |t: &str| match self {
            KeyStyle::Toml => {
                t.starts_with(&format!("[{name}]"))
                    || t.starts_with(&format!("[{name}."))
                    || t.starts_with(&format!("{name}."))
                    || t.starts_with(&format!("{name} "))
                    || t.starts_with(&format!("{name}="))
            }
            KeyStyle::Json => t.contains(&format!("\"{name}\"")),
        };
        text.lines()
            .position(|l| hit(l.trim_start()))
            .map_or(0, |i| i + 1)
    }
}
