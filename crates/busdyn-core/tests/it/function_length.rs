//! No function of the workspace's library and binary code (`crates/*/src`, outside
//! `#[cfg(test)]` modules) is longer than [`MAX_LINES`]; tests, benches and examples are free.

use super::source_scan::{
    code_only, crates_dir, ident_at, line_at, matching_close, rust_files, test_modules, word_starts,
};

/// Most lines of one function, from its `fn` line to its closing brace.
const MAX_LINES: usize = 150;

/// `(name, first line, lines)` of every `fn` with a body in `text`, outside test modules.
fn functions(text: &str) -> Vec<(String, usize, usize)> {
    let code = code_only(text);
    let tests = test_modules(&code);
    let mut out = Vec::new();
    for (at, _) in code.match_indices("fn ") {
        if !word_starts(&code, at) || tests.iter().any(|&(a, b)| (a..b).contains(&at)) {
            continue;
        }
        let name_at = at + 3 + (code[at + 3..].len() - code[at + 3..].trim_start().len());
        let name = ident_at(&code, name_at);
        if name.is_empty() {
            continue;
        }
        // The body opens at the first `{` outside the signature's brackets; a `;` first means
        // a declaration without a body.
        let b = code.as_bytes();
        let mut k = name_at + name.len();
        let mut depth = 0i32;
        let open = loop {
            match b.get(k) {
                None => break None,
                Some(b'(' | b'[') => depth += 1,
                Some(b')' | b']') => depth -= 1,
                Some(b';') if depth == 0 => break None,
                Some(b'{') if depth == 0 => break Some(k),
                _ => {}
            }
            k += 1;
        };
        if let Some(open) = open {
            let first = line_at(text, at);
            let last = line_at(text, matching_close(&code, open).min(code.len() - 1));
            out.push((name.to_string(), first, last - first + 1));
        }
    }
    out
}

#[test]
fn no_function_is_longer_than_the_limit() {
    let crates = crates_dir();
    let mut long = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(&crates)
        .expect("crates/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        let krate = dir
            .file_name()
            .expect("name")
            .to_string_lossy()
            .into_owned();
        for rel in rust_files(&dir.join("src")) {
            let text = std::fs::read_to_string(dir.join("src").join(&rel)).expect("source");
            for (name, line, len) in functions(&text) {
                if len > MAX_LINES {
                    long.push(format!(
                        "crates/{krate}/src/{rel}:{line}: fn {name} is {len} lines"
                    ));
                }
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_LINES} lines (split them at their seams):\n{}",
        long.join("\n")
    );
}

#[test]
fn the_function_reader_measures_bodies_and_skips_declarations_and_tests() {
    let text = "fn a(x: [u8; 2]) -> u8 {\n    x[0]\n}\ntrait T {\n    fn b(&self);\n}\n\
                type F = fn(u8) -> u8;\n#[cfg(test)]\nmod tests {\n    fn c() {}\n}\n\
                fn d<T>(t: T) where T: Copy { let _s = \"}\"; }\n";
    assert_eq!(
        functions(text),
        vec![("a".to_string(), 1, 3), ("d".to_string(), 12, 1)]
    );
}
