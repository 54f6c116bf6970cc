//! The house rules of issue 26 that a script can check: no source file of a crate over 700 lines,
//! no function over 120 lines (a `fn` at the start of a line, to the `}` at its indentation),
//! and every library crate's `lib.rs` opening with a crate doc that says what it offers.

use std::path::{Path, PathBuf};

#[path = "common/files.rs"]
mod files;
use files::rust_files;

const MAX_FILE_LINES: usize = 700;
const MAX_FN_LINES: usize = 120;
/// A crate doc shorter than this says too little about what the crate offers.
const MIN_CRATE_DOC_LINES: usize = 5;

/// Every `.rs` file under `crates/*/src` (the crates' own code, not their integration tests).
fn sources() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut crates: Vec<_> = std::fs::read_dir(root.join("crates"))
        .expect("crates/")
        .flatten()
        .map(|e| e.path())
        .collect();
    crates.sort();
    for c in crates {
        rust_files(&c.join("src"), &mut out);
    }
    assert!(out.len() > 100, "found only {} source files", out.len());
    out
}

/// `(first line, length)` of each function whose `fn` starts a line (after indentation and
/// qualifiers) and whose body closes with a `}` at the same indentation.
fn functions(text: &str) -> Vec<(usize, usize)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        let indent = l.len() - t.len();
        let bare = [
            "pub(crate) ",
            "pub(super) ",
            "pub ",
            "const ",
            "unsafe ",
            "async ",
        ]
        .iter()
        .fold(t, |s, q| s.strip_prefix(q).unwrap_or(s));
        if !bare.starts_with("fn ") || t.ends_with(';') {
            continue;
        }
        let close = " ".repeat(indent) + "}";
        if let Some(k) = lines[i..].iter().position(|m| *m == close) {
            out.push((i + 1, k + 1));
        }
    }
    out
}

#[test]
fn no_source_file_is_over_700_lines() {
    let long: Vec<String> = sources()
        .iter()
        .filter_map(|p| {
            let n = std::fs::read_to_string(p).ok()?.lines().count();
            (n > MAX_FILE_LINES).then(|| format!("{} ({n} lines)", p.display()))
        })
        .collect();
    assert!(long.is_empty(), "over {MAX_FILE_LINES} lines: {long:#?}");
}

#[test]
fn no_function_is_over_120_lines() {
    let mut long = Vec::new();
    for p in sources() {
        let text = std::fs::read_to_string(&p).expect("source");
        for (line, n) in functions(&text) {
            if n > MAX_FN_LINES {
                long.push(format!("{}:{line} ({n} lines)", p.display()));
            }
        }
    }
    assert!(
        long.is_empty(),
        "functions over {MAX_FN_LINES} lines: {long:#?}"
    );
}

#[test]
fn the_function_finder_finds_a_function_and_its_length() {
    let text = "fn a() {\n    1;\n}\n\n    pub(crate) fn b() {\n        2;\n    }\n";
    assert_eq!(functions(text), vec![(1, 3), (5, 3)]);
}

/// The `//!` lines `lib.rs` opens with (before its first other line).
fn crate_doc_lines(text: &str) -> usize {
    text.lines().take_while(|l| l.starts_with("//!")).count()
}

/// Issue 26 item 4: every library crate's `lib.rs` opens with a crate doc of at least
/// [`MIN_CRATE_DOC_LINES`] lines that links what it offers (intra-doc links, "[`…`]"), and
/// warns on undocumented public items.
#[test]
fn every_library_crate_opens_with_a_curated_crate_doc() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut libs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("crates/")
        .flatten()
        .map(|e| e.path().join("src").join("lib.rs"))
        .filter(|p| p.is_file())
        .collect();
    libs.sort();
    assert!(libs.len() >= 9, "found only {} library crates", libs.len());
    let mut bad = Vec::new();
    for p in &libs {
        let text = std::fs::read_to_string(p).expect("lib.rs");
        let n = crate_doc_lines(&text);
        let doc: String = text.lines().take(n).collect::<Vec<_>>().join("\n");
        if n < MIN_CRATE_DOC_LINES {
            bad.push(format!("{}: crate doc of {n} lines", p.display()));
        } else if !doc.contains("[`") {
            bad.push(format!("{}: crate doc links nothing", p.display()));
        }
        if !text.contains("#![warn(missing_docs") {
            bad.push(format!("{}: no #![warn(missing_docs)]", p.display()));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

#[test]
fn the_crate_doc_counter_stops_at_the_first_other_line() {
    assert_eq!(crate_doc_lines("//! a\n//! b\n\n//! c\n"), 2);
    assert_eq!(crate_doc_lines("#![warn(missing_docs)]\n//! a\n"), 0);
}
