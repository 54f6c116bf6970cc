//! The house rules of issue 26 that a script can check: no source file of a crate over 700 lines,
//! no function over 120 lines (a `fn` at the start of a line, to the `}` at its indentation),
//! every library crate's `lib.rs` opening with a crate doc that says what it offers, and
//! no failure passed as a string in a library crate (every crate but `cli`): no `Result<_, E>`
//! whose `E` names `String`, no `pub` field named for a failure (`error`, `failure`, `reason`,
//! `why`, `cause`) that is a `String`, and no enum variant `Name(String)` or
//! `Name(Option<String>)`, apart from [`STRING_ALLOWED`].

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

/// The library sources: every crate's but `cli`'s (which formats failures for the terminal).
fn library_sources() -> Vec<PathBuf> {
    let cli = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates")
        .join("cli");
    sources()
        .into_iter()
        .filter(|p| !p.starts_with(&cli))
        .collect()
}

/// Strings the check below allows, as `(file under crates/, the line's text trimmed, why)`.
const STRING_ALLOWED: &[(&str, &str, &str)] = &[
    (
        "strap/src/scene/file/shape.rs",
        "Bone(String),",
        "a bone's name as written in the scene file, not a failure",
    ),
    (
        "strap/src/scene/file.rs",
        "File(String),",
        "a cycle file's path as written in the scene file, not a failure",
    ),
    (
        "fit/src/damped/mod.rs",
        "pub reason: String,",
        "`UnfittedModel` is serialised with the fits; the text is `FitError`'s `Display`, and \
         `FitError` (with `&'static str` fields) is not serde",
    ),
    (
        "population/src/evaluate.rs",
        "pub reason: String,",
        "a population table's `reason` column: written to and read back from the CSV as text, \
         next to the typed `Outcome`",
    ),
    (
        "population/src/summary.rs",
        "pub reason: String,",
        "the summary's copy of the table's `reason` column (see `evaluate.rs`)",
    ),
];

/// The failure-as-string findings of `text` (a library source), as `(line, text trimmed)`; the
/// `#[cfg(test)]` module at a file's end is left out.
fn string_failures(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let t = l.trim();
        if t.starts_with("#[cfg(test)]") {
            break;
        }
        if t.starts_with("//") {
            continue;
        }
        let found = result_errors(t).iter().any(|e| names_string(e))
            || failure_field(t)
            || string_variant(t);
        if found {
            out.push((i + 1, t.to_string()));
        }
    }
    out
}

/// Whether a type's text names `String` as a whole word.
fn names_string(ty: &str) -> bool {
    ty.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .any(|w| w == "String")
}

/// The error type `E` of each `Result<T, E>` written on the line.
fn result_errors(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(k) = rest.find("Result<") {
        let body = &rest[k + "Result<".len()..];
        let (mut depth, mut comma, mut end) = (0i32, None, None);
        for (j, c) in body.char_indices() {
            match c {
                '<' | '(' | '[' => depth += 1,
                '>' | ')' | ']' if depth == 0 => {
                    end = Some(j);
                    break;
                }
                '>' | ')' | ']' => depth -= 1,
                ',' if depth == 0 => comma = Some(j),
                _ => {}
            }
        }
        if let (Some(c), Some(e)) = (comma, end) {
            out.push(body[c + 1..e].trim().to_string());
        }
        rest = body;
    }
    out
}

/// A `pub` field named for a failure whose type is a `String` (or holds one).
fn failure_field(line: &str) -> bool {
    let Some(field) = line.strip_prefix("pub ") else {
        return false;
    };
    let Some((name, ty)) = field.split_once(':') else {
        return false;
    };
    let failure = ["error", "failure", "reason", "why", "cause"]
        .iter()
        .any(|w| name.trim().contains(w));
    failure && !name.contains('(') && names_string(ty)
}

/// An enum variant that carries a bare string: `Name(String),` or `Name(Option<String>),`.
fn string_variant(line: &str) -> bool {
    let Some((name, rest)) = line.split_once('(') else {
        return false;
    };
    name.chars().next().is_some_and(|c| c.is_ascii_uppercase())
        && name.chars().all(|c| c.is_alphanumeric() || c == '_')
        && matches!(rest, "String)," | "Option<String>),")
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

#[test]
fn no_library_crate_passes_a_failure_as_a_string() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates");
    let mut found = Vec::new();
    let mut used = vec![false; STRING_ALLOWED.len()];
    for p in library_sources() {
        let text = std::fs::read_to_string(&p).expect("source");
        let rel = p.strip_prefix(&crates).expect("under crates/");
        let rel = rel.to_string_lossy().replace('\\', "/");
        for (line, t) in string_failures(&text) {
            match STRING_ALLOWED
                .iter()
                .position(|(f, l, _)| *f == rel && *l == t)
            {
                Some(k) => used[k] = true,
                None => found.push(format!("crates/{rel}:{line}: {t}")),
            }
        }
    }
    assert!(
        found.is_empty(),
        "failures as strings in library crates (give them a type, or allow one in \
         STRING_ALLOWED with the reason): {found:#?}"
    );
    let stale: Vec<_> = STRING_ALLOWED
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(a, _)| a)
        .collect();
    assert!(
        stale.is_empty(),
        "allowed but no longer present: {stale:#?}"
    );
}

#[test]
fn the_string_failure_check_finds_each_form() {
    let text = "pub fn f() -> Result<usize, String> {\n\
                fn g() -> Result<(), (SolveStatus, String)> {\n\
                fn fine() -> Result<Vec<String>, SceneError> {\n\
                fn also_fine() -> Result<HashMap<String, String>, SceneError> {\n\
                pub failure: Option<String>,\n\
                pub name: Option<String>,\n\
                Invalid(String),\n\
                Other(Option<String>),\n\
                Typed(SceneError),\n\
                #[cfg(test)]\n\
                fn test_helper() -> Result<(), String> {\n";
    let lines: Vec<usize> = string_failures(text).iter().map(|f| f.0).collect();
    assert_eq!(lines, vec![1, 2, 5, 7, 8]);
}
