//! The imports keep the layers: every `crate::` and `super::` path of a core source file names
//! a top-level module before the file's own in the order of the crate docs (lib.rs, "Layers"),
//! and the CLI's top-level modules import one another without a cycle.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::source_scan::{
    code_only, crates_dir, ident_at, line_at, matching_close, rust_files, word_starts,
};

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The module order of the numbered list under `# Layers` in the crate docs of `lib_rs`: the
/// backticked names before each item's colon, in the order written.
fn written_order(lib_rs: &str) -> Vec<String> {
    let mut in_section = false;
    let mut order = Vec::new();
    for line in lib_rs.lines() {
        let Some(doc) = line.strip_prefix("//!") else {
            continue;
        };
        let doc = doc.trim();
        if doc.starts_with('#') {
            in_section = doc == "# Layers";
            continue;
        }
        let Some((num, rest)) = doc.split_once(". ") else {
            continue;
        };
        if !in_section || num.is_empty() || !num.bytes().all(|c| c.is_ascii_digit()) {
            continue;
        }
        let names = rest.split(':').next().unwrap_or_default();
        order.extend(names.split('`').skip(1).step_by(2).map(str::to_string));
    }
    order
}

/// The modules `lib_rs` declares (`mod x;`, `pub mod x;`, `pub(crate) mod x;`).
fn declared_modules(lib_rs: &str) -> BTreeSet<String> {
    let code = code_only(lib_rs);
    code.lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l
                .strip_prefix("pub(crate) ")
                .or_else(|| l.strip_prefix("pub "))
                .unwrap_or(l);
            l.strip_prefix("mod ")?
                .strip_suffix(';')
                .map(str::to_string)
        })
        .collect()
}

/// Module path of a file under `src/`: `road/erd.rs` is `[road, erd]`, `road/mod.rs` is
/// `[road]`, the crate roots `lib.rs` and `main.rs` are `[]`.
fn module_path(rel: &str) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_string)
        .collect();
    if parts.last().is_some_and(|p| p == "mod")
        || (parts.len() == 1 && ["lib", "main"].contains(&parts[0].as_str()))
    {
        parts.pop();
    }
    parts
}

/// The first names of the use tree at byte `at` of `code`: `a` for `a::b`, `a` and `b` for
/// `{a::x, b}` (`self` and globs name nothing).
fn tree_heads(code: &str, at: usize) -> Vec<String> {
    let rest = &code[at..];
    let start = at + (rest.len() - rest.trim_start().len());
    if code.as_bytes().get(start) != Some(&b'{') {
        let id = ident_at(code, start);
        return if id.is_empty() || id == "self" {
            vec![]
        } else {
            vec![id.to_string()]
        };
    }
    let close = matching_close(code, start);
    let inner = &code[start + 1..close];
    let mut heads = Vec::new();
    let mut depth = 0;
    let mut item_start = 0;
    for (k, c) in inner
        .char_indices()
        .chain(std::iter::once((inner.len(), ',')))
    {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                let item = &inner[item_start..k];
                let off = start + 1 + item_start + (item.len() - item.trim_start().len());
                heads.extend(tree_heads(code, off));
                item_start = k + 1;
            }
            _ => {}
        }
    }
    heads
}

/// Depth of inline `mod name { ... }` blocks around byte `at` of `code`.
fn inline_depth(code: &str, at: usize) -> usize {
    let mut depth = 0;
    for (m, _) in code.match_indices("mod ") {
        if !word_starts(code, m) || m > at {
            continue;
        }
        let name_at = m + 4;
        let name = ident_at(code, name_at);
        let after = &code[name_at + name.len()..];
        if !name.is_empty() && after.trim_start().starts_with('{') {
            let open = name_at + name.len() + (after.len() - after.trim_start().len());
            if matching_close(code, open) > at {
                depth += 1;
            }
        }
    }
    depth
}

/// The top-level modules the file `rel` (under `src/`) names through `crate::` and `super::`
/// paths, other than its own, each with the line that names it.
fn imports(rel: &str, text: &str) -> Vec<(usize, String)> {
    let code = code_only(text);
    let path = module_path(rel);
    let own = path.first().cloned().unwrap_or_default();
    let mut out = Vec::new();
    for (at, _) in code.match_indices("crate::") {
        if word_starts(&code, at) {
            for head in tree_heads(&code, at + "crate::".len()) {
                out.push((line_at(text, at), head));
            }
        }
    }
    for (at, _) in code.match_indices("super::") {
        // The first `super::` of a chain only.
        if !word_starts(&code, at) || code[..at].ends_with("super::") {
            continue;
        }
        let mut end = at;
        let mut n = 0;
        while code[end..].starts_with("super::") {
            end += "super::".len();
            n += 1;
        }
        if n == path.len() + inline_depth(&code, at) {
            // Up to the crate root: the next name is a top-level module.
            for head in tree_heads(&code, end) {
                out.push((line_at(text, at), head));
            }
        }
    }
    out.retain(|(_, m)| *m != own);
    out
}

#[test]
fn the_layer_order_is_written_once_and_names_every_core_module() {
    let lib = read(&crates_dir().join("busdyn-core/src/lib.rs"));
    let order = written_order(&lib);
    let listed: BTreeSet<String> = order.iter().cloned().collect();
    assert_eq!(
        listed.len(),
        order.len(),
        "a module is listed twice: {order:?}"
    );
    assert_eq!(
        listed,
        declared_modules(&lib),
        "lib.rs, # Layers, must list exactly the modules lib.rs declares"
    );
}

#[test]
fn core_modules_import_only_earlier_layers() {
    let src = crates_dir().join("busdyn-core/src");
    let order = written_order(&read(&src.join("lib.rs")));
    let rank = |m: &str| order.iter().position(|o| o == m);
    let mut wrong = Vec::new();
    for rel in rust_files(&src) {
        let path = module_path(&rel);
        let Some(own) = path.first() else {
            continue;
        };
        let Some(own_rank) = rank(own) else {
            wrong.push(format!(
                "src/{rel}: module `{own}` is not in lib.rs, # Layers"
            ));
            continue;
        };
        for (line, target) in imports(&rel, &read(&src.join(&rel))) {
            if rank(&target).is_some_and(|r| r > own_rank) {
                wrong.push(format!(
                    "src/{rel}:{line}: `{own}` uses `{target}`, which comes after it in the \
                     layers of lib.rs"
                ));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports against the layers:\n{}",
        wrong.join("\n")
    );
}

/// The strongly connected components of more than one module of a graph (Tarjan).
fn cycles(edges: &BTreeMap<(String, String), String>) -> Vec<Vec<String>> {
    let nodes: BTreeSet<&String> = edges.keys().flat_map(|(a, b)| [a, b]).collect();
    let nodes: Vec<&String> = nodes.into_iter().collect();
    let index_of = |n: &String| nodes.iter().position(|m| *m == n).expect("a node");
    let succ: Vec<Vec<usize>> = nodes
        .iter()
        .map(|n| {
            edges
                .keys()
                .filter(|(a, _)| a == *n)
                .map(|(_, b)| index_of(b))
                .collect()
        })
        .collect();
    struct State {
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(v: usize, succ: &[Vec<usize>], s: &mut State) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in &succ[v] {
            match s.index[w] {
                None => {
                    visit(w, succ, s);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                Some(_) => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                s.out.push(comp);
            }
        }
    }
    let n = nodes.len();
    let mut s = State {
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(v, &succ, &mut s);
        }
    }
    s.out
        .into_iter()
        .map(|c| {
            let mut names: Vec<String> = c.into_iter().map(|i| nodes[i].clone()).collect();
            names.sort();
            names
        })
        .collect()
}

#[test]
fn cli_modules_import_one_another_without_a_cycle() {
    let src = crates_dir().join("busdyn-cli/src");
    let mut edges: BTreeMap<(String, String), String> = BTreeMap::new();
    for rel in rust_files(&src) {
        let Some(own) = module_path(&rel).first().cloned() else {
            continue;
        };
        for (line, target) in imports(&rel, &read(&src.join(&rel))) {
            edges
                .entry((own.clone(), target))
                .or_insert_with(|| format!("src/{rel}:{line}"));
        }
    }
    let found = cycles(&edges);
    let text: Vec<String> = found
        .iter()
        .map(|c| {
            let at: Vec<String> = edges
                .iter()
                .filter(|((a, b), _)| c.contains(a) && c.contains(b))
                .map(|((a, b), at)| format!("  {at}: `{a}` uses `{b}`"))
                .collect();
            format!("{}:\n{}", c.join(" <-> "), at.join("\n"))
        })
        .collect();
    assert!(
        found.is_empty(),
        "import cycles among the CLI's modules:\n{}",
        text.join("\n")
    );
}

#[test]
fn the_import_reader_follows_groups_super_and_inline_modules() {
    let text = "use crate::{a::x, b::{y, z}, self};\nuse super::super::c::D;\n\
                mod tests { use super::super::super::e; fn f() { crate::g::h(); } }\n\
                // crate::commented\nlet s = \"crate::quoted\"; $crate::macro_path();";
    let mut got: Vec<(usize, String)> = imports("m/n.rs", text);
    got.sort();
    let want: Vec<(usize, String)> = [(1, "a"), (1, "b"), (2, "c"), (3, "e"), (3, "g")]
        .into_iter()
        .map(|(l, m)| (l, m.to_string()))
        .collect();
    assert_eq!(got, want);
    let order = written_order(
        "//! # Layers\n//!\n//! 1. `a`, `b`: low.\n//! 2. `c`: high, not `d`.\n//! # Next\n//! 3. `e`: other.",
    );
    assert_eq!(order, ["a", "b", "c"]);
}

#[test]
fn the_cycle_finder_finds_a_cycle_and_only_a_cycle() {
    let edges = |pairs: &[(&str, &str)]| -> BTreeMap<(String, String), String> {
        pairs
            .iter()
            .map(|(a, b)| ((a.to_string(), b.to_string()), String::new()))
            .collect()
    };
    assert!(cycles(&edges(&[("a", "b"), ("b", "c"), ("a", "c")])).is_empty());
    assert_eq!(
        cycles(&edges(&[("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")])),
        vec![vec!["a".to_string(), "b".to_string(), "c".to_string()]]
    );
}
