//! Where each key of a TOML document is written, so that a value rejected after parsing can be
//! reported at its file line. Keys are dotted paths with 0-based indices for arrays of tables:
//! `traffic.bus_passes_per_lane_per_day`, `cases[1].scale.damping`.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::io::line_of;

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
