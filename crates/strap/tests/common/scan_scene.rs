//! A shipped scan scene (`designs/`), changed, validated with its scan and secured: shared by the
//! test binaries on the OpenLimbTT limb.

use cuff_strap::scene::scan::{load_scan, scan_path};
use cuff_strap::scene::{parse_scene, validate_with, Scene, SceneFile};
use cuff_strap::solution::Solution;

/// A file in the repository's `designs/`.
pub fn designs(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../designs")
        .join(name)
}

/// A shipped scan scene changed by `edit`, validated (load cases and curves left out).
pub fn validated(name: &str, edit: impl FnOnce(&mut SceneFile)) -> Scene {
    let text = std::fs::read_to_string(designs(name)).expect("the shipped scene");
    let mut raw = parse_scene(&text, name).expect("parses");
    edit(&mut raw);
    raw.load_cases.clear();
    raw.spring_curves = None;
    let rel = scan_path(&raw).expect("a scan scene").to_string();
    let bytes = std::fs::read(designs(&rel)).expect("the shipped scan");
    let loaded = load_scan(&raw, name, &bytes).expect("loads");
    validate_with(&raw, name, Some(&loaded)).unwrap_or_else(|e| panic!("{e}"))
}

/// The secured state of [`validated`]; it must converge.
pub fn secured_with(name: &str, edit: impl FnOnce(&mut SceneFile)) -> (Scene, Solution) {
    let scene = validated(name, edit);
    let sol = cuff_strap::solve::solve(&scene);
    assert!(sol.converged(), "{name}: {:?}", sol.status);
    (scene, sol)
}
