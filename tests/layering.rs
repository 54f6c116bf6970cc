//! The workspace's one-way layering, checked on every crate's `Cargo.toml`:
//!
//! ```text
//! geometry, tissue  ←  foundation  ←  sensors, fit  ←  strap  ←  optimise  ←  population  ←  verify  ←  cli
//! ```
//!
//! (`tissue` is the finite-element cross-section of the limb's soft tissue over its bones: it
//! knows outlines and a material, nothing of cuffs, so it sits beside `geometry`.)
//! (`fit` knows force–displacement points and the shared `SolveStatus`, nothing of limbs, cuffs
//! or straps, so it sits under `strap`, whose pipeline calls it; `sensors` knows cell grids and
//! sensel maps, and a scene's sensor placement is one of its types, so it sits under `strap`.) A crate may depend only on crates of a lower rank,
//! and only the crates that own a file format may depend on a format library: `ron` for the scene
//! (strap, whose `parse_ron` the design space and the population file also go through), the
//! design space and checkpoints (optimise), the indentation case (verify);
//! `serde_json` for checkpoints (optimise) and the embedded references (verify); `anyhow` and the
//! plotting, terminal and HTTP-server crates (`tiny_http`, `ctrlc`: the studio) only in the CLI. `cargo tree -e normal -p cuff-cli` shows the same
//! graph.

use std::path::Path;

/// Rank of each workspace crate in the layering (lower is further down).
const RANKS: [(&str, usize); 10] = [
    ("cuff-geometry", 0),
    ("cuff-tissue", 0),
    ("cuff-foundation", 1),
    ("cuff-sensors", 2),
    ("cuff-fit", 2),
    ("cuff-strap", 3),
    ("cuff-optimise", 4),
    ("cuff-population", 5),
    ("cuff-verify", 6),
    ("cuff-cli", 7),
];

/// Format and front-end libraries, and the crates allowed to use each.
const RESTRICTED: [(&str, &[&str]); 8] = [
    (
        "ron",
        &["cuff-strap", "cuff-optimise", "cuff-verify", "cuff-cli"],
    ),
    ("serde_json", &["cuff-optimise", "cuff-verify", "cuff-cli"]),
    ("anyhow", &["cuff-cli"]),
    ("plotters", &["cuff-cli"]),
    ("clap", &["cuff-cli"]),
    ("indicatif", &["cuff-cli"]),
    ("tiny_http", &["cuff-cli"]),
    ("ctrlc", &["cuff-cli"]),
];

/// The crate folder of each workspace crate.
fn folder(name: &str) -> &str {
    name.strip_prefix("cuff-").unwrap_or(name)
}

/// The names in the `[dependencies]` table of a manifest (normal dependencies only).
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let mut deps = Vec::new();
    let mut inside = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            inside = line == "[dependencies]";
            continue;
        }
        if inside && !line.is_empty() && !line.starts_with('#') {
            if let Some((name, _)) = line.split_once(['=', '.']) {
                deps.push(name.trim().to_string());
            }
        }
    }
    deps
}

fn manifest_of(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates")
        .join(folder(name))
        .join("Cargo.toml");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn the_dependency_parser_reads_only_normal_dependencies() {
    let manifest = "[package]\nname = \"x\"\n[dependencies]\ncuff-geometry.workspace = true\nron = \"0.12\"\n\n[dev-dependencies]\nserde_json.workspace = true\n";
    assert_eq!(normal_dependencies(manifest), vec!["cuff-geometry", "ron"]);
}

#[test]
fn every_crate_depends_only_on_crates_below_it() {
    let rank = |n: &str| RANKS.iter().find(|(c, _)| *c == n).map(|(_, r)| *r);
    let mut wrong = Vec::new();
    for (name, own) in RANKS {
        for dep in normal_dependencies(&manifest_of(name)) {
            if let Some(r) = rank(&dep) {
                if r >= own {
                    wrong.push(format!("{name} (rank {own}) depends on {dep} (rank {r})"));
                }
            } else if dep.starts_with("cuff") {
                wrong.push(format!("{name} depends on {dep}, which has no rank"));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn only_the_crates_that_own_a_file_format_use_a_format_library() {
    let mut wrong = Vec::new();
    for (name, _) in RANKS {
        let deps = normal_dependencies(&manifest_of(name));
        for (lib, allowed) in RESTRICTED {
            if deps.iter().any(|d| d == lib) && !allowed.contains(&name) {
                wrong.push(format!(
                    "{name} depends on {lib} (allowed only in {allowed:?})"
                ));
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn every_workspace_crate_has_a_rank() {
    let root = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml"))
        .expect("workspace manifest");
    for line in root.lines() {
        let member = line.trim().trim_end_matches(',').trim_matches('"');
        if let Some(dir) = member.strip_prefix("crates/") {
            assert!(
                RANKS.iter().any(|(c, _)| folder(c) == dir),
                "workspace member crates/{dir} is not in the layering table"
            );
        }
    }
}
