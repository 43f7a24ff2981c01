//! Structured files (TOML, JSON) read into typed settings with errors that name the key: a
//! wrong type, a `null`, a duplicate key or an unknown key is reported as
//! `file:line: key.path: what is wrong` (one-line JSON also gets the column), never as a bare
//! "invalid type" without saying where.

use serde::de::DeserializeOwned;

use crate::error::{BusdynError, Result};

/// `a.b` for a serde path, or `""` for the document itself.
fn path_text(p: &serde_path_to_error::Path) -> String {
    let s = p.to_string();
    if s == "." { String::new() } else { s }
}

fn with_key(path: &str, message: &str) -> String {
    if path.is_empty() {
        message.to_string()
    } else {
        format!("{path}: {message}")
    }
}

/// The 1-based line where `key` (the last segment of `path`) is written in `text`, searching
/// from the line of its parent segments for JSON objects (`"key"`) and TOML (`key =`); 0 if
/// it cannot be found.
fn line_of_path(text: &str, path: &str, json: bool) -> usize {
    let mut from = 0;
    let mut found = 0;
    for seg in path
        .split('.')
        .filter(|s| !s.is_empty() && !s.starts_with('['))
    {
        let seg = seg.split('[').next().unwrap_or(seg);
        let hit = text.lines().enumerate().skip(from).find(|(_, l)| {
            let t = l.trim_start();
            if json {
                t.contains(&format!("\"{seg}\""))
            } else {
                t.strip_prefix(seg)
                    .is_some_and(|r| r.trim_start().starts_with('=') || r.starts_with('.'))
                    || t.starts_with(&format!("[{seg}"))
                    || t.contains(&format!(".{seg}]"))
                    || t.contains(&format!(".{seg} ="))
            }
        });
        if let Some((i, _)) = hit {
            from = i;
            found = i + 1;
        }
    }
    found
}

/// The first `null` in a JSON value, as a path.
fn find_null(v: &serde_json::Value, path: &str) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(path.to_string()),
        serde_json::Value::Object(m) => m.iter().find_map(|(k, x)| {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            find_null(x, &p)
        }),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| find_null(x, &format!("{path}[{i}]"))),
        _ => None,
    }
}

/// serde_json's message without the " at line L column C" it appends (the line is reported
/// separately).
pub(crate) fn json_message(e: &serde_json::Error) -> String {
    let s = e.to_string();
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// Read `text` (JSON) as `T`. Errors name `source`, the line (and column), and the key.
pub fn from_json<T: DeserializeOwned>(text: &str, source: &str) -> Result<T> {
    let at = |line: usize, column: usize, message: String| {
        // One-line documents are common for JSON; the column then says where.
        let single = text.trim_end().lines().count() <= 1;
        let message = if single && column > 0 {
            format!("{message} (column {column})")
        } else {
            message
        };
        BusdynError::file(source, line, message)
    };
    // Syntax first, so a broken document is reported as such.
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| at(e.line(), e.column(), json_message(&e)))?;
    if let Some(path) = find_null(&value, "") {
        return Err(BusdynError::file(
            source,
            line_of_path(text, &path, true),
            with_key(
                &path,
                "null is not a value; give the value or leave the key out",
            ),
        ));
    }
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = path_text(e.path());
        let inner = e.inner();
        at(
            inner.line(),
            inner.column(),
            with_key(&path, &json_message(inner)),
        )
    })
}

/// Read `text` (TOML) as `T`. Errors name `source`, the line and the key; `unknown_hint` is
/// appended to unknown-key messages (e.g. where the valid keys are listed).
pub fn from_toml<T: DeserializeOwned>(text: &str, source: &str, unknown_hint: &str) -> Result<T> {
    let line_of =
        |span: Option<std::ops::Range<usize>>| span.map_or(0, |s| super::line_of(text, s.start));
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let mut msg = e.message().trim().to_string();
        // The parser says "duplicate key" without the key; its span covers the key itself.
        if let Some(key) = e
            .span()
            .and_then(|s| text.get(s))
            .map(|k| k.trim().trim_matches('"'))
            .filter(|k| !k.is_empty() && !msg.contains(*k))
        {
            msg = format!("{key}: {msg}");
        }
        BusdynError::file(source, line_of(e.span()), msg)
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = path_text(e.path());
        let inner = e.inner();
        let mut msg = inner.message().trim().to_string();
        if msg.contains("unknown field") {
            msg.push_str(unknown_hint);
        }
        // toml already names a duplicate key; the span points at the value.
        let line = match line_of(inner.span()) {
            0 => line_of_path(text, &path, false),
            l => l,
        };
        BusdynError::file(source, line, with_key(&path, &msg))
    })
}

/// A structured file as text, its name for messages, and whether it is JSON (content that
/// starts with `{` after white space, or a `.json` name) rather than TOML.
pub fn read_structured(path: &std::path::Path) -> Result<(String, String, bool)> {
    let source = path.display().to_string();
    let text = super::read_text(path)?;
    let is_json = text.trim_start().starts_with('{')
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    Ok((text, source, is_json))
}
