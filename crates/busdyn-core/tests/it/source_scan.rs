//! Reading the workspace's Rust sources for the structure tests (layers, function length): the
//! files of a `src` folder and their code with comments and literals blanked out.

use std::path::{Path, PathBuf};

/// The workspace's `crates` folder.
pub fn crates_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("crates/busdyn-core sits in crates/")
        .to_path_buf()
}

/// Every `.rs` file under `dir`, as paths relative to `dir` with `/` separators, sorted.
pub fn rust_files(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        let entries = std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        for entry in entries {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                walk(root, &path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let rel = path.strip_prefix(root).expect("under root");
                let parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                out.push(parts.join("/"));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// `text` with every comment and the inside of every string and character literal replaced by
/// spaces (newlines kept), so that byte offsets and line numbers stay those of the file and
/// what is left is code.
pub fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let mut i = 0;
    while i < b.len() {
        let ident_before = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if b[i..].starts_with(b"//") {
            let end = text[i..].find('\n').map_or(b.len(), |n| i + n);
            blank(&mut out, i, end);
            i = end;
        } else if b[i..].starts_with(b"/*") {
            let mut depth = 0;
            let mut j = i;
            while j < b.len() {
                if b[j..].starts_with(b"/*") {
                    depth += 1;
                    j += 2;
                } else if b[j..].starts_with(b"*/") {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    j += 1;
                }
            }
            blank(&mut out, i, j);
            i = j;
        } else if !ident_before && (b[i] == b'r' || b[i..].starts_with(b"br")) && raw_start(b, i) {
            // r"..." or r#"..."#, possibly b-prefixed.
            let mut j = i + if b[i] == b'b' { 2 } else { 1 };
            let mut hashes = 0;
            while b[j] == b'#' {
                hashes += 1;
                j += 1;
            }
            let close: Vec<u8> = std::iter::once(b'"')
                .chain(std::iter::repeat_n(b'#', hashes))
                .collect();
            let body = j + 1;
            let end = b[body..]
                .windows(close.len())
                .position(|w| w == close.as_slice())
                .map_or(b.len(), |n| body + n);
            blank(&mut out, body, end);
            i = (end + close.len()).min(b.len());
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            blank(&mut out, i + 1, j.min(b.len()));
            i = j + 1;
        } else if b[i] == b'\'' {
            // A character literal ('x', '\n', '\u{..}', '"'), or else a lifetime.
            let end = if b.get(i + 1) == Some(&b'\\') {
                // Skip the escaped character itself ('\'' is a quote).
                b.get(i + 3..)
                    .and_then(|r| r.iter().position(|&c| c == b'\''))
                    .map(|n| i + 3 + n)
            } else {
                let ch = text[i + 1..].chars().next().map_or(1, char::len_utf8);
                (b.get(i + 1 + ch) == Some(&b'\'')).then_some(i + 1 + ch)
            };
            match end {
                Some(e) => {
                    blank(&mut out, i + 1, e);
                    i = e + 1;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8(out).expect("only ASCII bytes were replaced, by spaces")
}

/// Whether a raw string literal starts at `i` (`r"`, `r#"`, `br"`, `br#"`).
fn raw_start(b: &[u8], i: usize) -> bool {
    let mut j = i + if b[i] == b'b' { 2 } else { 1 };
    while j < b.len() && b[j] == b'#' {
        j += 1;
    }
    j < b.len() && b[j] == b'"'
}

/// 1-based line of byte offset `at` in `text`.
pub fn line_at(text: &str, at: usize) -> usize {
    text[..at].matches('\n').count() + 1
}

/// The identifier starting at byte `at` of `code` (empty if none).
pub fn ident_at(code: &str, at: usize) -> &str {
    let rest = &code[at..];
    let end = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    &rest[..end]
}

/// Byte offset of the bracket closing the one opened at `open` (`{`, `(` or `[`), or the end.
pub fn matching_close(code: &str, open: usize) -> usize {
    let b = code.as_bytes();
    let mut depth = 0usize;
    for (k, &c) in b.iter().enumerate().skip(open) {
        match c {
            b'{' | b'(' | b'[' => depth += 1,
            b'}' | b')' | b']' => {
                depth -= 1;
                if depth == 0 {
                    return k;
                }
            }
            _ => {}
        }
    }
    b.len()
}

/// Whether the word at byte `at` of `code` stands alone (not part of a longer identifier, nor
/// `$crate`).
pub fn word_starts(code: &str, at: usize) -> bool {
    at == 0 || {
        let c = code.as_bytes()[at - 1];
        !(c.is_ascii_alphanumeric() || c == b'_' || c == b'$')
    }
}

/// Byte ranges of the `#[cfg(test)] mod ... { ... }` blocks of `code`.
pub fn test_modules(code: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (at, _) in code.match_indices("#[cfg(test)]") {
        let rest = &code[at + "#[cfg(test)]".len()..];
        let trimmed = rest.trim_start();
        if let Some(after) = trimmed
            .strip_prefix("mod ")
            .or_else(|| trimmed.strip_prefix("pub mod "))
            .or_else(|| trimmed.strip_prefix("pub(crate) mod "))
        {
            let name_at = code.len() - after.len();
            if let Some(brace) = code[name_at..].find(['{', ';']).map(|n| name_at + n)
                && code.as_bytes()[brace] == b'{'
            {
                out.push((at, matching_close(code, brace)));
            }
        }
    }
    out
}

#[test]
fn code_only_blanks_comments_and_literals_and_keeps_lines() {
    let text = "let a = \"crate::x\"; // crate::y\n/* crate::z\n */ let c = '{'; \
                let q = '\\''; r#\"crate::w\"#; 'a";
    let code = code_only(text);
    assert_eq!(code.len(), text.len());
    assert_eq!(code.matches('\n').count(), text.matches('\n').count());
    assert!(!code.contains("crate::"), "{code}");
    assert!(!code.contains('{'), "{code}");
    assert!(code.contains("let c ="), "{code}");
    assert!(code.ends_with("'a"), "{code}");
}
