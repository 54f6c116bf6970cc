//! The shipped real limb: the H3-like generic shells and the custom conforming cuffs made from
//! the OpenLimbTT scan (designs/openlimb-generic.ron, designs/openlimb-custom.ron), same widths
//! and strap tension. The custom cuffs must load at least 90 % of their foam and peak at least
//! 4× lower than the generic shells.

use cuff_strap::scene::scan::load_scan;
use cuff_strap::scene::{parse_scene, validate_with, ReliefFile, Scene, SceneFile, ShapeFile};
use cuff_strap::solution::Solution;

fn designs(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../designs")
        .join(name)
}

/// The secured state of a shipped scan scene (its load cases and curves left out).
fn secured(name: &str) -> (Scene, Solution) {
    secured_with(name, |_| {})
}

/// [`secured`] of the scene changed by `edit`.
fn secured_with(name: &str, edit: impl FnOnce(&mut SceneFile)) -> (Scene, Solution) {
    let text = std::fs::read_to_string(designs(name)).expect("the shipped scene");
    let mut raw = parse_scene(&text, name).expect("parses");
    edit(&mut raw);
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

/// The mean pressure (Pa) of a cuff's cells within `radius_m` of the arc/axial point `at_m`, and
/// of the others.
fn mean_inside_outside(
    c: &cuff_strap::solution::CuffResult,
    at_m: (f64, f64),
    radius_m: f64,
) -> (f64, f64) {
    let (mut si, mut ni, mut so, mut no) = (0.0, 0.0, 0.0, 0.0);
    for (cell, p) in c.grid.cells.iter().zip(&c.pressures_pa) {
        if (cell.arc_m - at_m.0).hypot(cell.axial_m - at_m.1) < radius_m {
            (si, ni) = (si + p, ni + 1.0);
        } else {
            (so, no) = (so + p, no + 1.0);
        }
    }
    (si / ni, so / no)
}

#[test]
fn a_relief_on_the_scanned_limb_unloads_the_skin_under_it_and_loads_the_rest() {
    let (_, plain) = secured("openlimb-custom.ron");
    // a 1 mm relief of radius 15 mm on the distal cuff's centre line, where it presses most
    let (scene, relieved) = secured_with("openlimb-custom.ron", |raw| {
        let mut shape = ShapeFile::conforming(0.0);
        let ShapeFile::Conforming { relief, .. } = &mut shape;
        relief.push(ReliefFile {
            at: None,
            arc_deg: Some(0.0),
            axial_mm: Some(0.0),
            radius_mm: 15.0,
            depth_mm: 1.0,
        });
        raw.cuffs[0].shape = Some(shape);
    });
    assert!(!scene.cuffs[0]
        .conforming()
        .expect("conforming")
        .reliefs
        .is_empty());
    let (a_in, a_out) = mean_inside_outside(&plain.cuffs[0], (0.0, 0.0), 0.01);
    let (b_in, b_out) = mean_inside_outside(&relieved.cuffs[0], (0.0, 0.0), 0.01);
    eprintln!(
        "under the relief {:.2} → {:.2} kPa; elsewhere {:.2} → {:.2} kPa; residual {:.2e} N",
        a_in * 1e-3,
        b_in * 1e-3,
        a_out * 1e-3,
        b_out * 1e-3,
        relieved.residual_n
    );
    assert!(b_in < 0.5 * a_in, "under the relief: {a_in} → {b_in}");
    assert!(b_out > a_out, "elsewhere: {a_out} → {b_out}");
    let strap: f64 = relieved.straps.iter().map(|s| s.force_n.norm()).sum();
    assert!(
        relieved.residual_n <= 1e-6 * strap,
        "residual {} N",
        relieved.residual_n
    );
}

#[test]
fn the_scans_bones_give_the_tissue_thickness_the_reference_measured() {
    use cuff_geometry::limb::bones::tissue_thickness_m;
    use cuff_geometry::math::{Vec2, Vec3};
    let (scene, _) = secured("openlimb-custom.ron");
    assert!(
        scene.bones.len() >= 4,
        "{:?}",
        scene
            .bones
            .iter()
            .map(|b| b.name().to_string())
            .collect::<Vec<_>>()
    );
    // designs/scans/openlimb-tt-2025-04/README.md, skin-to-nearest-bone on sections of the full-size mean
    // limb (mean over ±20° sectors round the section centroid): at file z = −100 mm anterior
    // 7.8 mm, posterior 39.5 mm; at −50 mm anterior 9.6 mm, posterior 38.8 mm. The scene's
    // limb z is the height above the distal tip (file z ≈ −153 mm) less its 20 mm crop, along an
    // axis tilted ~6° from the file's: file z −100 ≈ limb z 33 mm, −50 ≈ 83 mm.
    let along = |z: f64, theta: f64| {
        let sector: Vec<f64> = (-4..=4)
            .filter_map(|k| {
                let th = theta + 0.087 * k as f64;
                let r = scene.limb.radius_at(th, z).r_m;
                let p = Vec3::new(r * th.cos(), r * th.sin(), z);
                tissue_thickness_m(&scene.bones, &p, Vec2::new(-th.cos(), -th.sin()))
            })
            .collect();
        sector.iter().sum::<f64>() / sector.len() as f64
    };
    for (z, anterior_mm, posterior_mm) in [(0.033, 7.8, 39.5), (0.083, 9.6, 38.8)] {
        let (a, p) = (along(z, 0.0) * 1e3, along(z, std::f64::consts::PI) * 1e3);
        eprintln!("limb z {:.0} mm: anterior {a:.1} mm (reference {anterior_mm}), posterior {p:.1} mm (reference {posterior_mm})", z * 1e3);
        // anterior, the tibia lies straight under the skin: the distance along the inward
        // normal is the nearest distance the reference measured
        assert!(
            (a - anterior_mm).abs() < 2.0,
            "anterior {a} vs {anterior_mm}"
        );
        // posterior, the normal runs beside the fibula to the tibia: along it the tissue is
        // thicker than the nearest distance, never thinner
        assert!(
            p > posterior_mm - 1.0 && p < posterior_mm + 10.0,
            "posterior {p} vs {posterior_mm}"
        );
    }
}
