//! Every citation resolves inside the repository: no text file names a folder outside it (the
//! survey and reference folders a checkout may happen to have beside it, or a path reaching up
//! out of the repository). Facts from outside are copied into `docs/sources.md`, the reference
//! results into `crates/verify/reference/`, the scans into `designs/scans/`, with their sources.

use std::path::{Path, PathBuf};

/// Text that names something outside the repository. Spelt in pieces so that this file does not
/// match itself.
fn forbidden() -> Vec<String> {
    vec![
        ["..", "/shared"].concat(),
        ["shared", "/reference"].concat(),
        ["domain", "-facts"].concat(),
        ["steering ", "repository"].concat(),
    ]
}

/// Folders that are not the repository's own text (build output, git's store).
const SKIPPED_DIRS: [&str; 2] = ["target", ".git"];

fn text_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().collect();
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let path = entry.path();
        let name = entry.file_name();
        if path.is_dir() {
            if !SKIPPED_DIRS.iter().any(|s| name == *s) {
                text_files(&path, out);
            }
        } else {
            out.push(path);
        }
    }
}

#[test]
fn no_file_names_a_folder_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    text_files(root, &mut files);
    assert!(
        files.len() > 100,
        "only {} files found under {}",
        files.len(),
        root.display()
    );
    let patterns = forbidden();
    let mut found = Vec::new();
    let mut read = 0;
    for file in &files {
        // binary files (STL, PNG) are not text and cannot cite anything
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        read += 1;
        for (n, line) in text.lines().enumerate() {
            if let Some(p) = patterns.iter().find(|p| line.contains(p.as_str())) {
                let rel = file.strip_prefix(root).unwrap_or(file);
                found.push(format!("{}:{}: names {p:?}", rel.display(), n + 1));
            }
        }
    }
    assert!(read > 100, "only {read} text files read");
    assert!(
        found.is_empty(),
        "text naming a folder outside the repository:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_sources_page_is_linked_and_cited() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    assert!(
        readme.contains("docs/sources.md"),
        "the README links docs/sources.md"
    );
    let sources = std::fs::read_to_string(root.join("docs/sources.md")).expect("docs/sources.md");
    // each section a design or the code cites by number exists
    for section in ["## 1.", "## 2.", "### 2.2", "## 3.", "## 4.", "## 5."] {
        assert!(sources.contains(section), "docs/sources.md lacks {section}");
    }
}
