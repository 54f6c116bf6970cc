//! Rectification of conforming shells (`docs/rectification.md`): on the shipped soft scanned
//! limb a posterior reduction and a relief at the tibia secure the limb, the relief lowers the
//! pressure over the tibia and the reduction raises it posteriorly; on an analytic shank with
//! bones each bad control is refused naming its field; the syntax writes back as read.

#[path = "common/scan_scene.rs"]
mod scan_scene;
use cuff_geometry::math::{Real, Vec3};
use cuff_strap::scene::{
    parse_scene, ReductionFile, ReliefAtFile, ReliefFile, Scene, SceneFile, ShapeFile, SideFile,
};
use cuff_strap::solution::CuffResult;
use scan_scene::*;
use std::f64::consts::PI;

/// `a` brought into `(−π, π]`.
fn wrap(a: Real) -> Real {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// Mean pressure (Pa) of the cells of `c` within `half_deg` of the angle `theta` (limb frame)
/// and `half_mm` of the mid-plane.
fn mean_in_sector(c: &CuffResult, theta: Real, half_deg: Real, half_mm: Real) -> Real {
    let (mut sum, mut n) = (0.0, 0.0);
    for (cell, p) in c.grid.cells.iter().zip(&c.pressures_pa) {
        let t = cell.centre.y.atan2(cell.centre.x);
        if wrap(t - theta).abs() < half_deg.to_radians() && cell.axial_m.abs() < half_mm * 1e-3 {
            (sum, n) = (sum + p, n + 1.0);
        }
    }
    assert!(n > 0.0, "no cell in the sector");
    sum / n
}

/// The scan's tibia: its body of 7 362 triangles (designs/scans/openlimb-tt-2025-04/README.md),
/// by its short name.
const SCAN_TIBIA: &str = "body 3";

/// A reduction of `depth_mm` over a whole side, with the default span and tapers.
fn side_reduction(side: SideFile, depth_mm: f64) -> ReductionFile {
    ReductionFile {
        side: Some(side),
        arc_deg: None,
        span_deg: None,
        taper_deg: None,
        band: None,
        axial_from_mm: None,
        axial_to_mm: None,
        taper_mm: None,
        depth_mm,
    }
}

/// Every cuff of the scene rectified: a 2 mm posterior reduction (90° with 30° tapers, the
/// whole width) and a 3 mm relief of radius 15 mm where the tissue over the tibia is thinnest.
fn rectify(raw: &mut SceneFile) {
    for c in &mut raw.cuffs {
        let mut shape = ShapeFile::conforming(0.0);
        let ShapeFile::Conforming {
            relief, reduction, ..
        } = &mut shape;
        relief.push(ReliefFile {
            at: Some(ReliefAtFile::Bone(SCAN_TIBIA.to_string())),
            arc_deg: None,
            axial_mm: None,
            radius_mm: 15.0,
            depth_mm: 3.0,
        });
        reduction.push(side_reduction(SideFile::Posterior, 2.0));
        c.shape = Some(shape);
    }
}

#[test]
fn a_posterior_reduction_and_a_tibia_relief_move_the_load_off_the_tibia() {
    let name = "openlimb-custom.ron";
    let (_, plain) = secured_with(name, |_| {});
    let (scene, rect) = secured_with(name, rectify);
    for (k, c) in scene.cuffs.iter().enumerate() {
        let surface = c.conforming().expect("conforming");
        let relief = surface.reliefs[0];
        let theta_k = surface.facing_rad + relief.arc_rad;
        let (p0, p1) = (&plain.cuffs[k], &rect.cuffs[k]);
        let (over0, over1) = (
            mean_in_sector(p0, theta_k, 8.0, 7.5),
            mean_in_sector(p1, theta_k, 8.0, 7.5),
        );
        let (post0, post1) = (
            mean_in_sector(p0, PI, 30.0, 20.0),
            mean_in_sector(p1, PI, 30.0, 20.0),
        );
        let peak = p0
            .grid
            .cells
            .iter()
            .zip(&p0.pressures_pa)
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(c, _)| (c.centre.y.atan2(c.centre.x).to_degrees(), c.axial_m * 1e3));
        eprintln!("{}: plain peak at {peak:?}", c.name);
        eprintln!(
            "{}: relief at {:.1}° (limb frame); over it {:.2} → {:.2} kPa; posterior {:.2} → {:.2} kPa; peak {:.1} → {:.1} kPa, active {:.1} → {:.1} %",
            c.name,
            theta_k.to_degrees(),
            over0 * 1e-3,
            over1 * 1e-3,
            post0 * 1e-3,
            post1 * 1e-3,
            p0.metrics.peak_pa * 1e-3,
            p1.metrics.peak_pa * 1e-3,
            p0.metrics.active_area_fraction * 1e2,
            p1.metrics.active_area_fraction * 1e2
        );
        assert!(
            over1 < 0.8 * over0,
            "{}: over the tibia {over0} → {over1}",
            c.name
        );
        assert!(
            post1 > 1.1 * post0,
            "{}: posterior {post0} → {post1}",
            c.name
        );
    }
    let strap: f64 = rect.straps.iter().map(|s| s.force_n.norm()).sum();
    assert!(
        rect.residual_n <= 1e-6 * strap,
        "residual {} N",
        rect.residual_n
    );
}

/// A shank of radius 50 mm with the tibia and fibula of `h3-shank-tissue-custom.ron` (tissue
/// over the tibia 10.1 mm anteriorly) and one conforming cuff facing `facing_deg`, wrapping
/// 160°, 40 mm wide, 5 mm of EVA under a 5 mm shell, with `shape` its `Conforming(..)` body.
fn shank(bones: bool, facing_deg: f64, shape: &str) -> String {
    let (tissue, bone_list) = if bones {
        (
            "tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45),",
            r#"bones: [
                Bone(name: "tibia", sections: [(axial_mm: 0.0, centre_mm: (22.93, -1.17), radius_mm: 16.99)]),
                Bone(name: "fibula", sections: [(axial_mm: 0.0, centre_mm: (-7.57, -31.17), radius_mm: 4.06)]),
            ],"#,
        )
    } else {
        ("", "")
    };
    format!(
        r#"Scene(
            limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)], {tissue} {bone_list}),
            cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0,
                         shape: Conforming({shape}),
                         wrap_angle_deg: 160.0, facing_angle_deg: {facing_deg},
                         shell_thickness_mm: 5.0,
                         foam: [(material: "EVA", thickness_mm: 5.0)])],
            straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2)],
            fidelity: Fast,
        )"#
    )
}

/// The scene must be refused naming `field`, its message saying `says`.
fn refused(text: &str, field: &str, says: &str) {
    let e = Scene::from_str_named(text, "bad.ron").expect_err(field);
    assert_eq!(e.field(), Some(field), "{e}");
    assert!(e.to_string().contains(says), "{e}");
}

#[test]
fn controls_place_themselves_on_the_limb_and_good_ones_validate() {
    let ok = |bones, facing, shape: &str| {
        Scene::from_str_named(&shank(bones, facing, shape), "ok.ron")
            .unwrap_or_else(|e| panic!("{shape}: {e}"))
    };
    // facing anterior, the tibia's thinnest tissue lies dead ahead: 10.1 mm at 0°
    let s = ok(
        true,
        0.0,
        r#"relief: [Relief(at: Bone("tibia"), radius_mm: 15.0, depth_mm: 3.0), Relief(at: ThinnestTissue, axial_mm: 5.0, radius_mm: 10.0, depth_mm: 1.0)]"#,
    );
    let surface = s.cuffs[0].conforming().expect("conforming");
    let tibia = surface.reliefs[0];
    let expect = (-1.17f64).atan2(22.93);
    assert!((tibia.arc_rad - expect).abs() < 1e-6, "{}", tibia.arc_rad);
    assert!((surface.reliefs[1].arc_rad - expect).abs() < 1e-6);
    assert!((surface.reliefs[1].axial_m - 0.005).abs() < 1e-15);
    // the tissue lets a 12 mm press-in (over 5 mm of foam) posteriorly, blended over 80°
    ok(
        true,
        180.0,
        "reduction: [Reduction(side: Posterior, span_deg: 100.0, taper_deg: 80.0, depth_mm: 12.0)]",
    );
    // a reduction per band and side, and a flare
    let s = ok(
        true,
        180.0,
        "reduction: [Reduction(side: Posterior, band: Distal, depth_mm: 1.5), Reduction(side: Medial, axial_from_mm: -5.0, axial_to_mm: 20.0, taper_mm: 8.0, depth_mm: 1.0), Reduction(arc_deg: -60.0, span_deg: 40.0, taper_deg: 20.0, depth_mm: -1.0)], wrap_flare_mm: 3.0, wrap_flare_length_mm: 20.0",
    );
    let r = s.cuffs[0]
        .conforming()
        .expect("conforming")
        .rectification
        .clone();
    assert_eq!(r.reductions.len(), 3);
    assert!(
        (r.reductions[0].arc_rad).abs() < 1e-12,
        "posterior, facing posterior: 0 from the facing"
    );
    assert!(
        (r.reductions[1].arc_rad + 0.5 * PI).abs() < 1e-12,
        "medial (+y) is −90° from posterior"
    );
    assert_eq!(r.reductions[0].band.from_m, None);
    assert!((r.reductions[0].band.to_m.expect("closed") + 0.04 / 6.0).abs() < 1e-15);
    assert!(
        (r.reductions[0].band.taper_m - 0.01).abs() < 1e-15,
        "the default taper"
    );
    assert_eq!(
        r.reductions[1].band.to_m, None,
        "20 mm is the cuff's edge: open"
    );
    assert!(r.wrap_flare.is_some());
    assert!(r.end_flare.is_none(), "no end flare written");
    let s = ok(true, 180.0, "end_flare_mm: 3.0, end_flare_length_mm: 12.0");
    let r = &s.cuffs[0].conforming().expect("conforming").rectification;
    let end = r.end_flare.expect("an end flare");
    assert!((end.lift_m - 0.003).abs() < 1e-15 && (end.length_m - 0.012).abs() < 1e-15);
}

#[test]
fn bad_controls_are_refused_naming_the_field_and_the_range() {
    let g = "cuffs[0].shape";
    // into bone: anterior, over 10.1 mm of tissue and 5 mm of foam
    refused(
        &shank(
            true,
            0.0,
            "reduction: [Reduction(side: Anterior, depth_mm: 16.0)]",
        ),
        &format!("{g}.reduction[0].depth_mm"),
        "stand in the bone",
    );
    // the same press-in is fine posteriorly (56 mm of tissue), but not on a bare rigid limb
    Scene::from_str_named(
        &shank(true, 180.0, "reduction: [Reduction(side: Posterior, span_deg: 100.0, taper_deg: 80.0, depth_mm: 16.0)]"),
        "ok.ron",
    )
    .expect("soft posterior");
    refused(
        &shank(false, 180.0, "reduction: [Reduction(side: Posterior, span_deg: 100.0, taper_deg: 80.0, depth_mm: 6.0)]"),
        &format!("{g}.reduction[0].depth_mm"),
        "foam stack (5.00 mm)",
    );
    // a relief and a reduction pressing together
    refused(
        &shank(false, 180.0, "relief: [Relief(arc_deg: 0.0, radius_mm: 20.0, depth_mm: -3.0)], reduction: [Reduction(side: Posterior, depth_mm: 3.5)]"),
        &format!("{g}.reduction[0].depth_mm"),
        "presses 6.50 mm",
    );
    // a band outside the cuff, a reversed band, a band given twice
    refused(
        &shank(
            true,
            180.0,
            "reduction: [Reduction(side: Posterior, axial_from_mm: 25.0, depth_mm: 1.0)]",
        ),
        &format!("{g}.reduction[0].axial_from_mm"),
        "within ±20 mm",
    );
    refused(
        &shank(true, 180.0, "reduction: [Reduction(side: Posterior, axial_from_mm: 5.0, axial_to_mm: -5.0, depth_mm: 1.0)]"),
        &format!("{g}.reduction[0].axial_to_mm"),
        "above its lower end",
    );
    refused(
        &shank(true, 180.0, "reduction: [Reduction(side: Posterior, band: Distal, axial_to_mm: -5.0, depth_mm: 1.0)]"),
        &format!("{g}.reduction[0].band"),
        "not both",
    );
    // a sector off the shell, no sector, a taper wider than the span, a taper longer than the band
    refused(
        &shank(
            true,
            180.0,
            "reduction: [Reduction(side: Anterior, depth_mm: 1.0)]",
        ),
        &format!("{g}.reduction[0].side"),
        "reach onto the shell",
    );
    refused(
        &shank(true, 180.0, "reduction: [Reduction(depth_mm: 1.0)]"),
        &format!("{g}.reduction[0].side"),
        "Posterior",
    );
    refused(
        &shank(true, 180.0, "reduction: [Reduction(side: Posterior, span_deg: 20.0, taper_deg: 30.0, depth_mm: 1.0)]"),
        &format!("{g}.reduction[0].taper_deg"),
        "[1, 20] degrees",
    );
    refused(
        &shank(
            true,
            180.0,
            "reduction: [Reduction(side: Posterior, band: Middle, taper_mm: 20.0, depth_mm: 1.0)]",
        ),
        &format!("{g}.reduction[0].taper_mm"),
        "at most the band's length",
    );
    // a bone that does not exist lists the known ones; no bones at all
    refused(
        &shank(
            true,
            0.0,
            r#"relief: [Relief(at: Bone("femur"), radius_mm: 15.0, depth_mm: 3.0)]"#,
        ),
        &format!("{g}.relief[0].at"),
        r#"its bones are "tibia", "fibula""#,
    );
    refused(
        &shank(
            false,
            0.0,
            "relief: [Relief(at: ThinnestTissue, radius_mm: 15.0, depth_mm: 3.0)]",
        ),
        &format!("{g}.relief[0].at"),
        "no bones",
    );
    refused(
        &shank(
            true,
            0.0,
            r#"relief: [Relief(at: Bone("tibia"), arc_deg: 3.0, radius_mm: 15.0, depth_mm: 3.0)]"#,
        ),
        &format!("{g}.relief[0].arc_deg"),
        "not both",
    );
    // unprintable: a relief too sharp, a flare too tight, a taper too short for its depth
    refused(
        &shank(
            true,
            0.0,
            "relief: [Relief(arc_deg: 0.0, radius_mm: 6.0, depth_mm: 4.0)]",
        ),
        &format!("{g}.relief[0].radius_mm"),
        "at least π √(|depth| T / 2) = 14.0 mm",
    );
    refused(
        &shank(true, 180.0, "wrap_flare_mm: 5.0, wrap_flare_length_mm: 6.0"),
        &format!("{g}.wrap_flare_length_mm"),
        "at least √(2 lift T) = 10.0 mm",
    );
    refused(
        &shank(true, 180.0, "reduction: [Reduction(side: Posterior, span_deg: 60.0, taper_deg: 2.0, depth_mm: 4.0)]"),
        &format!("{g}.reduction[0].taper_deg"),
        "lengthen the taper",
    );
    refused(
        &shank(true, 180.0, "wrap_flare_mm: 60.0"),
        &format!("{g}.wrap_flare_mm"),
        "[0, 50] mm",
    );
    // the end flare: folds along the axis, must fit half the 40 mm width, lifts at most 50 mm
    refused(
        &shank(true, 180.0, "end_flare_mm: 5.0, end_flare_length_mm: 6.0"),
        &format!("{g}.end_flare_length_mm"),
        "at least √(2 lift T) = 10.0 mm",
    );
    refused(
        &shank(true, 180.0, "end_flare_mm: 2.0, end_flare_length_mm: 25.0"),
        &format!("{g}.end_flare_length_mm"),
        "half the cuff's width (20.0 mm)",
    );
    refused(
        &shank(true, 180.0, "end_flare_mm: -1.0"),
        &format!("{g}.end_flare_mm"),
        "[0, 50] mm",
    );
}

#[test]
fn rectified_shapes_write_back_as_read_and_plain_ones_as_before() {
    let text = shank(
        true,
        0.0,
        r#"relief: [Relief(at: Bone("tibia"), radius_mm: 15.0, depth_mm: 3.0)], reduction: [Reduction(side: Posterior, band: Proximal, depth_mm: 2.0)], wrap_flare_mm: 2.0, end_flare_mm: 1.5"#,
    );
    let raw = parse_scene(&text, "t.ron").expect("parses");
    let written = cuff_strap::scene::to_ron(&raw).expect("writes");
    assert!(written.contains(r#"at: Bone("tibia")"#), "{written}");
    assert!(written.contains("side: Posterior"), "{written}");
    assert!(written.contains("band: Proximal"), "{written}");
    assert!(!written.contains("Some("), "{written}");
    let back = parse_scene(&written, "t.ron").expect("reads back");
    assert_eq!(back.cuffs[0].shape, raw.cuffs[0].shape);
    // an old relief, written as before: no new field appears
    let old = shank(false, 180.0, "standoff_mm: 0.0, relief: [Relief(arc_deg: 10.0, axial_mm: 0.0, radius_mm: 10.0, depth_mm: 1.0)]");
    let written =
        cuff_strap::scene::to_ron(&parse_scene(&old, "t.ron").expect("parses")).expect("writes");
    assert!(
        written.contains("arc_deg: 10.0") && written.contains("axial_mm: 0.0"),
        "{written}"
    );
    for new in ["reduction", "wrap_flare", "end_flare", "at:"] {
        assert!(!written.contains(new), "{new} in {written}");
    }
}

/// The least distance (m) from each outer-face sample `p + t_o n` to the inner-face samples
/// `p + t_i n` within `window` samples of it: the wall thickness, to the sampling's chord error.
fn least_wall_m(points: &[Vec3], normals: &[Vec3], n_u: usize, (t_i, t_o): (f64, f64)) -> f64 {
    let n_v = points.len() / n_u;
    let window = 24_usize; // 12 mm at 0.5 mm: past any wall of under 12 mm
    let mut least = f64::INFINITY;
    for v in 0..n_v {
        for u in 0..n_u {
            let k = u + n_u * v;
            let outer = points[k] + normals[k] * t_o;
            for vv in v.saturating_sub(window)..(v + window + 1).min(n_v) {
                for uu in u.saturating_sub(window)..(u + window + 1).min(n_u) {
                    let j = uu + n_u * vv;
                    least = least.min((points[j] + normals[j] * t_i - outer).norm());
                }
            }
        }
    }
    least
}

#[test]
fn the_rectified_scan_shells_print_closed_outward_unfolded_and_of_full_wall() {
    use cuff_foundation::stack::Stack;
    use cuff_geometry::freeform_solid::{cuff_solids, SurfacePatch};
    let scene = validated("openlimb-custom.ron", rectify);
    for c in &scene.cuffs {
        let surface = c.conforming().expect("conforming");
        assert!(!surface.rectification.is_empty());
        // the printed spacing of `cuff run --stl` (0.5 mm)
        let n_arc = (surface.mean_radius_m() * surface.wrap_rad
            / cuff_strap::printable::FREEFORM_SPACING_M)
            .ceil() as usize;
        let n_axial = (surface.width_m / cuff_strap::printable::FREEFORM_SPACING_M).ceil() as usize;
        let nodes = surface.nodes(n_arc, n_axial).expect("nodes");
        let (n_u, points, normals) = (
            nodes.n_arc_nodes,
            nodes.points.clone(),
            nodes.normals_out.clone(),
        );
        let patch = SurfacePatch::new(n_u, nodes.n_axial_nodes, nodes.points, nodes.normals_out)
            .expect("patch");
        let (h, t) = (c.foam.thickness_m(), c.shell_thickness_m);
        // meshing refuses any offset triangle that turns over (a fold)
        let solids = cuff_solids(&patch, h, t).unwrap_or_else(|e| panic!("{}: {e}", c.name));
        for (part, mesh, (t_i, t_o)) in [
            ("foam", &solids.foam, (0.0, h)),
            ("shell", &solids.shell, (h, h + t)),
        ] {
            let topo = mesh.topology();
            assert!(topo.is_closed_and_oriented(), "{} {part}: {topo:?}", c.name);
            assert_eq!(topo.euler_characteristic(), 2, "{} {part}", c.name);
            assert!(mesh.signed_volume() > 0.0, "{} {part}: inward", c.name);
            let wall = least_wall_m(&points, &normals, n_u, (t_i, t_o));
            eprintln!(
                "{} {part}: volume {:.0} mm³, least wall {:.3} mm of {:.3} mm",
                c.name,
                mesh.signed_volume() * 1e9,
                wall * 1e3,
                (t_o - t_i) * 1e3
            );
            assert!(
                wall >= (t_o - t_i) * (1.0 - 1e-3),
                "{} {part}: wall {wall}",
                c.name
            );
        }
    }
    // the same checks see an unprintable control that validation would refuse: a 4 mm relief of
    // radius 5 mm under 10 mm of foam and shell folds the shell's offset
    let c = &scene.cuffs[0];
    let mut sharp = c.conforming().expect("conforming").clone();
    sharp.reliefs.push(cuff_geometry::conforming::Relief {
        arc_rad: 0.0,
        axial_m: 0.0,
        radius_m: 0.005,
        depth_m: 0.004,
    });
    let n_arc = (sharp.mean_radius_m() * sharp.wrap_rad / cuff_strap::printable::FREEFORM_SPACING_M)
        .ceil() as usize;
    let nodes = sharp.nodes(n_arc, 80).expect("nodes");
    let (n_u, points, normals) = (
        nodes.n_arc_nodes,
        nodes.points.clone(),
        nodes.normals_out.clone(),
    );
    let patch = SurfacePatch::new(n_u, nodes.n_axial_nodes, nodes.points, nodes.normals_out)
        .expect("patch");
    let (h, t) = (c.foam.thickness_m(), c.shell_thickness_m);
    let folded = cuff_solids(&patch, h, t).is_err();
    let wall = least_wall_m(&points, &normals, n_u, (h, h + t));
    eprintln!(
        "sharp relief: meshing refused {folded}, least wall {:.3} mm of {:.3} mm",
        wall * 1e3,
        t * 1e3
    );
    assert!(folded && wall < t * (1.0 - 1e-2), "{folded} {wall}");
}

/// Three controls each under their own fold bound, together over it: on the soft scan's distal
/// cuff (32.17 mm wide, 3.81 mm of Pelite under 5 mm of shell), a 5.52 mm end flare (its
/// radius of curvature `L²/2F` = 20.4 mm) and a 2.96 mm relief of radius 15 mm at the thinnest
/// tissue (`2a²/(π²D)` = 15.4 mm) meet near the wrap edge, where their curvatures add to a
/// radius under the 8.81 mm of foam and shell. The scene's coarser lattice check lets it pass;
/// the mesher folds there (a search found this design), and `check_printable` says so.
#[test]
fn a_design_the_mesher_folds_is_refused_by_the_printable_check_naming_the_cuff() {
    let scene = validated("openlimb-custom.ron", |raw| {
        let c = &mut raw.cuffs[0];
        c.width_mm = 32.17;
        c.foam[0].material = Some("Pelite".into());
        c.foam[0].thickness_mm = 3.81;
        let mut shape = ShapeFile::conforming(0.0);
        let ShapeFile::Conforming {
            relief,
            reduction,
            wrap_flare_mm,
            end_flare_mm,
            ..
        } = &mut shape;
        for (side, depth_mm) in [
            (SideFile::Posterior, 2.43),
            (SideFile::Medial, 0.3),
            (SideFile::Lateral, 0.55),
        ] {
            reduction.push(side_reduction(side, depth_mm));
        }
        relief.push(ReliefFile {
            at: Some(ReliefAtFile::ThinnestTissue),
            arc_deg: None,
            axial_mm: None,
            radius_mm: 15.0,
            depth_mm: 2.96,
        });
        *wrap_flare_mm = 0.29;
        *end_flare_mm = 5.52;
        c.shape = Some(shape);
    });
    let e = cuff_strap::printable::check_printable(&scene, "openlimb-custom.ron")
        .expect_err("the mesher folds this shell");
    assert_eq!(e.field(), Some("cuffs[0].shape"));
    let text = e.to_string();
    assert!(
        text.contains("\"distal\"") && text.contains("folds"),
        "{text}"
    );
    // the skin copy itself prints
    let plain = validated("openlimb-custom.ron", |_| {});
    cuff_strap::printable::check_printable(&plain, "openlimb-custom.ron").expect("prints");
}
