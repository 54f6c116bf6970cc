//! The README stays a short front page and the pages under `docs/` stay reachable (issue 26,
//! item 6): the README is at most 250 lines, links every `docs/*.md` page, and every relative
//! link or picture in `README.md` and `docs/*.md` names a file that exists (and, with a `#`, a
//! heading of that file). The examples the README shows (a scene, a design space, each checked to
//! parse elsewhere) are the same text on the pages that explain them.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

const MAX_README_LINES: usize = 250;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every `docs/*.md` page, sorted.
fn docs_pages() -> Vec<PathBuf> {
    let mut pages: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    pages.sort();
    pages
}

/// The text outside fenced code blocks, with inline code spans blanked, line by line (1-based
/// line numbers kept), so that a `](` inside code is not read as a link.
fn prose_lines(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut fence: Option<&str> = None;
    for (n, line) in text.lines().enumerate() {
        let t = line.trim_start();
        let marker = if t.starts_with("```") {
            Some("```")
        } else if t.starts_with("~~~") {
            Some("~~~")
        } else {
            None
        };
        match (fence, marker) {
            (None, Some(m)) => {
                fence = Some(m);
                continue;
            }
            (Some(f), Some(m)) if f == m => {
                fence = None;
                continue;
            }
            (Some(_), _) => continue,
            (None, None) => {}
        }
        // blank inline code spans (a run of backticks closes on the same run)
        let mut s = String::with_capacity(line.len());
        let chars: Vec<char> = line.chars().collect();
        let mut i = 0;
        while i < chars.len() {
            if chars[i] == '`' {
                let mut run = 0;
                while i + run < chars.len() && chars[i + run] == '`' {
                    run += 1;
                }
                let ticks: String = "`".repeat(run);
                let rest: String = chars[i + run..].iter().collect();
                if let Some(close) = rest.find(&ticks) {
                    s.push(' ');
                    i += run + rest[..close].chars().count() + run;
                    continue;
                }
                s.push_str(&ticks);
                i += run;
                continue;
            }
            s.push(chars[i]);
            i += 1;
        }
        out.push((n + 1, s));
    }
    out
}

/// The targets of the inline links and pictures `[..](target)` / `![..](target)` of a text,
/// with their line numbers.
fn link_targets(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in prose_lines(text) {
        let mut rest = line.as_str();
        while let Some(i) = rest.find("](") {
            let after = &rest[i + 2..];
            // the target runs to the matching ')' (a target may hold balanced parentheses)
            let mut depth = 0usize;
            let mut end = None;
            for (j, c) in after.char_indices() {
                match c {
                    '(' => depth += 1,
                    ')' if depth == 0 => {
                        end = Some(j);
                        break;
                    }
                    ')' => depth -= 1,
                    _ => {}
                }
            }
            let Some(end) = end else { break };
            let target = after[..end].trim();
            // drop a title: [x](file "title")
            let target = target.split_whitespace().next().unwrap_or("");
            let target = target.trim_start_matches('<').trim_end_matches('>');
            out.push((n, target.to_string()));
            rest = &after[end..];
        }
    }
    out
}

fn is_external(target: &str) -> bool {
    target.contains("://") || target.starts_with("mailto:")
}

/// GitHub's anchor for a heading: lower case, letters, digits, spaces, `-` and `_` kept, the rest
/// dropped, spaces turned into `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of a Markdown file's headings (repeats numbered `-1`, `-2`, … as GitHub does).
fn anchors(text: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut fence = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fence = !fence;
            continue;
        }
        if fence {
            continue;
        }
        let t = line.trim_start();
        let hashes = t.chars().take_while(|&c| c == '#').count();
        if (1..=6).contains(&hashes) && t[hashes..].starts_with(' ') {
            let base = slug(&t[hashes..]);
            let mut a = base.clone();
            let mut k = 1;
            while seen.contains(&a) {
                a = format!("{base}-{k}");
                k += 1;
            }
            seen.insert(a);
        }
    }
    seen
}

#[test]
fn the_readme_is_at_most_250_lines() {
    let readme = read(&root().join("README.md"));
    let lines = readme.lines().count();
    assert!(
        lines <= MAX_README_LINES,
        "README.md has {lines} lines, more than {MAX_README_LINES}: move the detail into a page under docs/"
    );
}

#[test]
fn every_docs_page_is_linked_from_the_readme() {
    let readme = read(&root().join("README.md"));
    let linked: BTreeSet<String> = link_targets(&readme)
        .into_iter()
        .map(|(_, t)| t.split('#').next().unwrap_or("").to_string())
        .collect();
    let pages = docs_pages();
    assert!(pages.len() >= 10, "only {} pages under docs/", pages.len());
    let unlinked: Vec<String> = pages
        .iter()
        .map(|p| format!("docs/{}", p.file_name().expect("name").to_string_lossy()))
        .filter(|p| !linked.contains(p) && !linked.contains(&format!("./{p}")))
        .collect();
    assert!(
        unlinked.is_empty(),
        "docs pages the README does not link: {unlinked:?}"
    );
}

#[test]
fn every_relative_link_and_picture_points_to_a_file_that_exists() {
    let mut files = vec![root().join("README.md")];
    files.extend(docs_pages());
    let mut checked = 0;
    let mut broken = Vec::new();
    for file in &files {
        let text = read(file);
        let dir = file.parent().expect("a folder");
        let rel = file
            .strip_prefix(root())
            .unwrap_or(file)
            .display()
            .to_string();
        for (n, target) in link_targets(&text) {
            if target.is_empty() {
                broken.push(format!("{rel}:{n}: an empty link"));
                continue;
            }
            if is_external(&target) {
                continue;
            }
            let (path, anchor) = match target.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (target.as_str(), None),
            };
            let resolved = if path.is_empty() {
                file.clone()
            } else {
                dir.join(path)
            };
            checked += 1;
            if !resolved.exists() {
                broken.push(format!(
                    "{rel}:{n}: {target} (no file {})",
                    resolved.display()
                ));
                continue;
            }
            // the resolved file must lie inside the repository
            let inside = resolved
                .canonicalize()
                .ok()
                .zip(root().canonicalize().ok())
                .is_some_and(|(r, base)| r.starts_with(base));
            if !inside {
                broken.push(format!("{rel}:{n}: {target} points outside the repository"));
                continue;
            }
            if let Some(anchor) = anchor {
                if resolved.extension().is_some_and(|x| x == "md") {
                    let heads = anchors(&read(&resolved));
                    if !heads.contains(anchor) {
                        broken.push(format!(
                            "{rel}:{n}: {target}: no heading #{anchor} in {}",
                            resolved.strip_prefix(root()).unwrap_or(&resolved).display()
                        ));
                    }
                }
            }
        }
    }
    assert!(checked > 50, "only {checked} relative links found");
    assert!(
        broken.is_empty(),
        "links and pictures that point nowhere:\n{}",
        broken.join("\n")
    );
}

/// The fenced block of `text` that starts with `opening` (its first line after the fence).
fn block<'a>(text: &'a str, opening: &str, name: &str) -> &'a str {
    let start = text
        .find(opening)
        .unwrap_or_else(|| panic!("{name} has no block starting {opening:?}"));
    let end = start
        + 8
        + text[start + 8..]
            .find("```")
            .unwrap_or_else(|| panic!("{name}: the block is not closed"));
    &text[start..end]
}

#[test]
fn the_readme_examples_are_the_pages_examples() {
    // The README's scene is the one `tests/shipped_designs.rs` parses and solves, its design
    // space the one `crates/optimise/tests/optimise.rs` validates; the pages show the same text.
    let readme = read(&root().join("README.md"));
    for (opening, page) in [
        ("```ron\nScene(", "docs/scenes-and-scans.md"),
        ("```ron\nDesignSpace(", "docs/optimisation.md"),
    ] {
        let text = read(&root().join(page));
        assert_eq!(
            block(&readme, opening, "README.md"),
            block(&text, opening, page),
            "the README's example differs from {page}'s"
        );
    }
}

#[test]
fn the_link_reader_reads_links_and_skips_code() {
    let text = "see [a](docs/a.md#x-y) and ![p](docs/p.png \"t\")\n`[no](code.md)`\n```\n[no](fence.md)\n```\n[b](https://x.org/(y))\n";
    let targets: Vec<String> = link_targets(text).into_iter().map(|(_, t)| t).collect();
    assert_eq!(
        targets,
        ["docs/a.md#x-y", "docs/p.png", "https://x.org/(y)"]
    );
    assert_eq!(
        slug(" Walking: gait sequences with memory (`gait:`)"),
        "walking-gait-sequences-with-memory-gait"
    );
    assert_eq!(
        slug(" Gait sequences (`cuff bench --study gait`, quiet machine)"),
        "gait-sequences-cuff-bench---study-gait-quiet-machine"
    );
    let heads = anchors("# T\n## A b\n```\n## not\n```\n## A b\n");
    assert!(heads.contains("a-b") && heads.contains("a-b-1") && !heads.contains("not"));
}
