//! The shipped real limb: the H3-like generic shells and the custom conforming cuffs made from
//! the OpenLimbTT scan (designs/openlimb-generic.ron, designs/openlimb-custom.ron), same widths
//! and strap tension, on the soft limb the files ship (tissue over the scan's bones) and on the
//! rigid limb (the tissue line removed). The custom cuffs must load at least 90 % of their foam
//! on both; on the rigid limb they peak at least 4× lower than the generic shells, on the soft
//! limb the advantage shrinks (to 1.27× / 1.14×: 72.5 → 57.2 kPa distal, 46.2 → 40.5 kPa
//! proximal) but stays above 1.05×.

#[path = "common/scan_scene.rs"]
mod scan_scene;
use cuff_strap::scene::{LimbFile, ReliefFile, Scene, SceneFile, ShapeFile};
use cuff_strap::solution::Solution;
use scan_scene::*;

/// The secured state of a shipped scan scene (its load cases and curves left out).
fn secured(name: &str) -> (Scene, Solution) {
    secured_with(name, |_| {})
}

/// The scene on the rigid limb: its tissue removed.
fn rigid(raw: &mut SceneFile) {
    match &mut raw.limb {
        LimbFile::Scan { tissue, .. } => *tissue = None,
        other => panic!("a scan scene, not {other:?}"),
    }
}

/// The peak ratio generic / custom of each cuff, on the shipped scenes changed by `edit`; each
/// custom cuff loads at least 90 % of its foam.
fn peak_ratios(edit: fn(&mut SceneFile), limb: &str) -> Vec<f64> {
    let (gs, generic) = secured_with("openlimb-generic.ron", edit);
    let (cs, custom) = secured_with("openlimb-custom.ron", edit);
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
    let mut ratios = Vec::new();
    for (g, c) in generic.cuffs.iter().zip(&custom.cuffs) {
        let ratio = g.metrics.peak_pa / c.metrics.peak_pa;
        eprintln!(
            "{limb}, {}: generic peak {:.1} kPa, {:.1} % active; custom peak {:.1} kPa, {:.1} % active; ratio {ratio:.1}",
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
        ratios.push(ratio);
    }
    ratios
}

#[test]
fn the_custom_cuffs_load_their_foam_and_peak_below_the_generic_shells() {
    let soft = peak_ratios(|_| {}, "soft limb");
    let hard = peak_ratios(rigid, "rigid limb");
    for (s, h) in soft.iter().zip(&hard) {
        // the thesis' mannequin claim holds on a rigid limb only; the tissue takes up most of the
        // generic shell's misfit, so the custom cuff's advantage shrinks several times over
        assert!(*h >= 4.0, "rigid peak ratio {h}");
        assert!(
            *s >= 1.05 && *s < 0.25 * h,
            "soft peak ratio {s} (rigid {h})"
        );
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

/// The distal cuff of `openlimb-custom.ron` (its limb changed by `limb`) plain and with a 1 mm
/// relief of radius 15 mm on its centre line, where it presses most: the mean pressure under the
/// relief and elsewhere, plain → relieved (Pa), and the relieved solve's residual over its strap
/// force.
fn relief_effect(limb: fn(&mut SceneFile)) -> ((f64, f64), (f64, f64), f64) {
    let (_, plain) = secured_with("openlimb-custom.ron", limb);
    let (scene, relieved) = secured_with("openlimb-custom.ron", |raw| {
        limb(raw);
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
    let strap: f64 = relieved.straps.iter().map(|s| s.force_n.norm()).sum();
    ((a_in, b_in), (a_out, b_out), relieved.residual_n / strap)
}

#[test]
fn a_relief_on_the_scanned_limb_unloads_the_skin_under_it_and_loads_the_rest() {
    // rigid limb: the 1 mm relief is deep against the foam's few-mm travel
    let ((a_in, b_in), (a_out, b_out), residual) = relief_effect(rigid);
    assert!(
        b_in < 0.5 * a_in,
        "rigid, under the relief: {a_in} → {b_in}"
    );
    assert!(b_out > a_out, "rigid, elsewhere: {a_out} → {b_out}");
    assert!(
        residual <= 1e-6,
        "rigid: residual {residual} of the strap force"
    );
    // soft limb: the tissue takes up part of the same 1 mm, so the relief unloads less
    let ((c_in, d_in), (c_out, d_out), residual) = relief_effect(|_| {});
    assert!(
        d_in < 0.9 * c_in && d_in / c_in > b_in / a_in,
        "soft, under the relief: {c_in} → {d_in} (rigid {a_in} → {b_in})"
    );
    assert!(d_out > c_out, "soft, elsewhere: {c_out} → {d_out}");
    assert!(
        residual <= 1e-6,
        "soft: residual {residual} of the strap force"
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
