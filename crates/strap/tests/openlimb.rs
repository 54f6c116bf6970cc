//! The shipped real limb: the H3-like generic shells and the custom conforming cuffs made from
//! the OpenLimbTT scan (designs/openlimb-generic.ron, designs/openlimb-custom.ron), same widths
//! and strap tension. The custom cuffs must load at least 90 % of their foam and peak at least
//! 4× lower than the generic shells.

use cuff_strap::scene::scan::load_scan;
use cuff_strap::scene::{parse_scene, validate_with, Scene};
use cuff_strap::solution::Solution;

fn designs(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../designs")
        .join(name)
}

/// The secured state of a shipped scan scene (its load cases and curves left out).
fn secured(name: &str) -> (Scene, Solution) {
    let text = std::fs::read_to_string(designs(name)).expect("the shipped scene");
    let mut raw = parse_scene(&text, name).expect("parses");
    raw.load_cases.clear();
    raw.spring_curves = None;
    let rel = cuff_strap::scene::scan::scan_path(&raw)
        .expect("a scan scene")
        .to_string();
    let bytes = std::fs::read(designs(&rel)).expect("the shipped scan");
    let loaded = load_scan(&raw, name, &bytes).expect("loads");
    let scene = validate_with(&raw, name, Some(&loaded)).expect("valid");
    let sol = cuff_strap::solve::solve(&scene);
    assert!(sol.converged(), "{name}: {:?}", sol.status);
    (scene, sol)
}

#[test]
fn the_custom_cuffs_load_their_foam_and_peak_far_below_the_generic_shells() {
    let (gs, generic) = secured("openlimb-generic.ron");
    let (cs, custom) = secured("openlimb-custom.ron");
    for (g, c) in gs.cuffs.iter().zip(&cs.cuffs) {
        assert_eq!(
            (g.name.as_str(), g.surface.width_m),
            (c.name.as_str(), c.surface.width_m)
        );
        assert!(c.conforming().is_some() && g.conforming().is_none());
    }
    for (s, g) in gs.straps.iter().zip(&cs.straps) {
        assert_eq!(s.tension_n, g.tension_n);
    }
    for (g, c) in generic.cuffs.iter().zip(&custom.cuffs) {
        let ratio = g.metrics.peak_pa / c.metrics.peak_pa;
        eprintln!(
            "{}: generic peak {:.1} kPa, {:.1} % active; custom peak {:.1} kPa, {:.1} % active; ratio {ratio:.1}",
            g.name,
            g.metrics.peak_pa * 1e-3,
            g.metrics.active_area_fraction * 1e2,
            c.metrics.peak_pa * 1e-3,
            c.metrics.active_area_fraction * 1e2
        );
        assert!(
            c.metrics.active_area_fraction >= 0.9,
            "{}: {}",
            c.name,
            c.metrics.active_area_fraction
        );
        assert!(ratio >= 4.0, "{}: peak ratio {ratio}", c.name);
    }
}
