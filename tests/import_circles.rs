//! No import circle inside a crate: the modules of each crate's `src/`, joined by what they name
//! of each other (`use crate::…`, `use super::…`, and `crate::…` / `super::…` paths in code;
//! `mod` declarations and `#[cfg(test)]` modules left out), form no cycle. A module is one file
//! (`a/mod.rs` is `a`, `a/b.rs` is `a::b`); a path names the longest module it starts with (an
//! item of a `mod.rs`, such as `super::Solved`, names that `mod.rs`). As the crate layering does
//! for crates (`tests/layering.rs`), this keeps each crate's inside one-way: a shared type lives
//! below both its users, not in the dispatcher that calls them.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

#[path = "common/files.rs"]
mod files;
use files::rust_files;

/// The module path of `file` under the crate's `src` (`[]` for `lib.rs` / `main.rs`).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).expect("under src");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The code of a file: comments, string literals and everything from the first `#[cfg(test)]`
/// on removed.
fn code_of(text: &str) -> String {
    let text = match text.find("#[cfg(test)]") {
        Some(i) => &text[..i],
        None => text,
    };
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let line = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        // string literals can hold `crate::` in messages: drop their contents
        let mut in_str = false;
        let mut prev = ' ';
        for ch in line.chars() {
            if ch == '"' && prev != '\\' {
                in_str = !in_str;
            } else if !in_str {
                out.push(ch);
            }
            prev = ch;
        }
        out.push('\n');
    }
    out
}

/// The module paths named by `crate::…` and `super::…` paths (and `use` groups of them) in
/// `code` of module `me`, resolved against `modules`.
fn named(code: &str, me: &[String], modules: &BTreeSet<Vec<String>>) -> BTreeSet<Vec<String>> {
    let mut out = BTreeSet::new();
    let bytes = code.as_bytes();
    for start in ["crate::", "super::"] {
        let mut from = 0;
        while let Some(i) = code[from..].find(start).map(|i| i + from) {
            from = i + start.len();
            // only a path's own start (not `foo::super::`)
            let before = code[..i].chars().next_back().unwrap_or(' ');
            if before.is_alphanumeric() || before == '_' || before == ':' {
                continue;
            }
            let mut base: Vec<String> = if start == "crate::" {
                Vec::new()
            } else {
                me[..me.len().saturating_sub(1)].to_vec()
            };
            // further `super::`
            let mut rest = &code[from..];
            while let Some(r) = rest.strip_prefix("super::") {
                base.pop();
                rest = r;
            }
            let mut segs: Vec<String> = Vec::new();
            let mut j = code.len() - rest.len();
            loop {
                let k = j + code[j..]
                    .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(code.len() - j);
                if k == j {
                    break;
                }
                segs.push(code[j..k].to_string());
                if code[k..].starts_with("::") && bytes.get(k + 2).is_some_and(|b| *b != b'{') {
                    j = k + 2;
                } else {
                    break;
                }
            }
            let mut target = base.clone();
            let mut best = base.clone();
            for s in segs {
                target.push(s);
                if modules.contains(&target) {
                    best = target.clone();
                } else {
                    break;
                }
            }
            if best != me {
                out.insert(best);
            }
        }
    }
    out
}

/// The cycles of the graph: each strongly connected component with more than one module.
fn cycles(graph: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<String>> {
    let nodes: Vec<&Vec<String>> = graph.keys().collect();
    let reach = |from: &Vec<String>| {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(n) = stack.pop() {
            for m in graph.get(&n).into_iter().flatten() {
                if seen.insert(m.clone()) {
                    stack.push(m.clone());
                }
            }
        }
        seen
    };
    let reaches: BTreeMap<&Vec<String>, BTreeSet<Vec<String>>> =
        nodes.iter().map(|n| (*n, reach(n))).collect();
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for n in &nodes {
        if done.contains(*n) {
            continue;
        }
        let comp: Vec<String> = nodes
            .iter()
            .filter(|m| reaches[*n].contains(**m) && reaches[**m].contains(*n))
            .map(|m| {
                done.insert((*m).clone());
                if m.is_empty() {
                    "(crate root)".to_string()
                } else {
                    m.join("::")
                }
            })
            .collect();
        if comp.len() > 1 {
            out.push(comp);
        }
    }
    out
}

#[test]
fn no_crate_has_an_import_circle() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("crates/")
        .flatten()
        .map(|e| e.path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    crates.sort();
    assert!(crates.len() >= 10, "{} crates", crates.len());
    let mut found = Vec::new();
    for src in &crates {
        let mut files = Vec::new();
        rust_files(src, &mut files);
        // a binary's `src/bin/…` would be crates of their own: none here
        let modules: BTreeSet<Vec<String>> = files.iter().map(|f| module_of(src, f)).collect();
        let mut graph = BTreeMap::new();
        for f in &files {
            let me = module_of(src, f);
            let text = std::fs::read_to_string(f).expect("source");
            graph.insert(me.clone(), named(&code_of(&text), &me, &modules));
        }
        for c in cycles(&graph) {
            let rel = src.strip_prefix(root).unwrap_or(src);
            found.push(format!("{}: {}", rel.display(), c.join(" ↔ ")));
        }
    }
    assert!(found.is_empty(), "import circles:\n{}", found.join("\n"));
}

#[test]
fn the_checker_sees_a_circle_and_a_parents_item() {
    let modules: BTreeSet<Vec<String>> =
        [vec![], vec!["a".to_string()], vec!["a".into(), "b".into()]]
            .into_iter()
            .collect();
    let a = vec!["a".to_string()];
    let b = vec!["a".to_string(), "b".to_string()];
    // a child naming its parent's item names the parent's file
    let from_b = named(&code_of("use super::Solved;\n"), &b, &modules);
    assert_eq!(from_b, [a.clone()].into_iter().collect());
    // a group import names the module it starts with; strings and comments are not code
    let from_a = named(
        &code_of("use crate::a::b::{X, Y};\n// crate::nothing\nlet s = \"crate::a\";\n"),
        &a,
        &modules,
    );
    assert_eq!(from_a, [b.clone()].into_iter().collect());
    let graph: BTreeMap<_, _> = [(a.clone(), from_a), (b.clone(), from_b)]
        .into_iter()
        .collect();
    assert_eq!(
        cycles(&graph),
        vec![vec!["a".to_string(), "a::b".to_string()]]
    );
}
