//! Conforming (custom) shells: `shape: Conforming(standoff_mm, relief: [..])` against the
//! circular conforming shells of today, reliefs against the plain shell, an elliptic limb, and
//! bad input.

use cuff_foundation::SolveStatus;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::Vec3;
use cuff_strap::scene::{parse_scene, to_ron, Scene, ShellShape};
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve;

/// Grid positions, normals and areas of the two shells agree to this (m, m², 1).
const GRID_TOL: f64 = 1e-12;
/// The two scenes' pressures, forces and poses agree to this, relative.
const PARITY_REL_TOL: f64 = 1e-6;
/// Force balance of a secured scene, relative to the strap force.
const BALANCE_REL_TOL: f64 = 1e-6;

const CUSTOM_SHANK: &str = include_str!("../../../designs/custom-shank.ron");

/// The shipped custom shank without its spring curves (not compared here, and slow).
fn custom_shank_arc() -> String {
    CUSTOM_SHANK.replace("    spring_curves: SpringCurves(points: 81),\n", "")
}

/// The same scene with each circular conforming shell written as `Conforming(standoff_mm: 0.0)`.
fn custom_shank_conforming() -> String {
    let text = custom_shank_arc();
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        if line.trim_start().starts_with("shell_radius_mm:") {
            out.push_str("            shape: Conforming(standoff_mm: 0.0),\n");
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn scene(text: &str) -> Scene {
    Scene::from_str_named(text, "test.ron").unwrap_or_else(|e| panic!("scene must validate: {e}"))
}

fn grids_agree(a: &CellGrid, b: &CellGrid) -> f64 {
    assert_eq!((a.n_arc, a.n_axial), (b.n_arc, b.n_axial));
    let mut worst: f64 = 0.0;
    for (x, y) in a.cells.iter().zip(&b.cells) {
        worst = worst
            .max((x.centre - y.centre).norm())
            .max((x.normal - y.normal).norm())
            .max((x.area_m2 - y.area_m2).abs())
            .max((x.arc_m - y.arc_m).abs())
            .max((x.axial_m - y.axial_m).abs());
    }
    worst.max((a.d_arc_m - b.d_arc_m).abs())
}

/// Largest pressure difference relative to the larger field's peak.
fn pressure_gap(a: &[f64], b: &[f64]) -> f64 {
    let peak = a.iter().chain(b).fold(0.0f64, |m, p| m.max(p.abs()));
    let worst = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    worst / peak
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn on_a_circular_limb_a_conforming_shape_is_the_circular_conforming_shell() {
    let arc = scene(&custom_shank_arc());
    let conf = scene(&custom_shank_conforming());
    for (a, c) in arc.cuffs.iter().zip(&conf.cuffs) {
        assert!(matches!(a.shape, ShellShape::Arc { .. }));
        assert!(matches!(c.shape, ShellShape::Conforming(_)));
        assert_eq!((a.n_arc, a.n_axial), (c.n_arc, c.n_axial), "{}", a.name);
        let gap = grids_agree(
            &a.grid().expect("arc grid"),
            &c.grid().expect("free-form grid"),
        );
        println!("cuff {}: grid difference {gap:e}", a.name);
        assert!(gap <= GRID_TOL, "cuff {}: {gap:e}", a.name);
        assert!(rel(a.shell_radius_m(), c.shell_radius_m()) < GRID_TOL);
        let (pa, pc) = (
            cuff_strap::routing::anchors(a),
            cuff_strap::routing::anchors(c),
        );
        assert!((pa.0 - pc.0).norm() < GRID_TOL && (pa.1 - pc.1).norm() < GRID_TOL);
    }
}

#[test]
fn on_a_circular_limb_a_conforming_shape_solves_as_the_circular_conforming_shell() {
    let (sa, sc) = (
        scene(&custom_shank_arc()),
        scene(&custom_shank_conforming()),
    );
    let (a, c): (Solution, Solution) = (solve(&sa), solve(&sc));
    assert_eq!(a.status, SolveStatus::Converged);
    assert_eq!(c.status, SolveStatus::Converged);
    let mut worst: f64 = 0.0;
    for (x, y) in a.cuffs.iter().zip(&c.cuffs) {
        worst = worst.max(pressure_gap(&x.pressures_pa, &y.pressures_pa));
        worst = worst.max(rel(x.metrics.peak_pa, y.metrics.peak_pa));
    }
    for (x, y) in a.straps.iter().zip(&c.straps) {
        worst = worst.max((x.force_n - y.force_n).norm() / x.force_n.norm());
    }
    println!("secured: largest relative difference {worst:e}");
    assert!(worst <= PARITY_REL_TOL, "secured {worst:e}");
    assert_eq!(a.load_cases.len(), sa.load_cases.len());
    let mut worst_lc: f64 = 0.0;
    for (x, y) in a.load_cases.iter().zip(&c.load_cases) {
        assert_eq!(x.status, y.status, "{}", x.name);
        let scale = x.displacement_m.norm().max(1e-6);
        worst_lc = worst_lc.max((x.displacement_m - y.displacement_m).norm() / scale);
        for (p, q) in x.cuffs.iter().zip(&y.cuffs) {
            worst_lc = worst_lc.max(pressure_gap(&p.result.pressures_pa, &q.result.pressures_pa));
        }
    }
    println!("load cases: largest relative difference {worst_lc:e}");
    assert!(worst_lc <= PARITY_REL_TOL, "load cases {worst_lc:e}");
}

/// One circular limb, one conforming cuff facing backwards, one strap; `{relief}` is the
/// shape's relief list.
fn relief_scene(relief: &str) -> String {
    format!(
        r#"Scene(
            limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
            cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 50.0,
                         shape: Conforming(standoff_mm: 0.0, relief: [{relief}]),
                         wrap_angle_deg: 160.0, facing_angle_deg: 180.0,
                         foam: [(youngs_modulus_kpa: 300.0, poisson: 0.2, thickness_mm: 8.0)])],
            straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 60.0)],
            fidelity: Cells(arc: 80, axial: 25),
        )"#
    )
}

/// `(mean pressure under the relief, mean elsewhere, peak elsewhere)` and the force balance.
fn under_and_elsewhere(sol: &Solution, radius_m: f64) -> ((f64, f64, f64), f64) {
    let cuff = &sol.cuffs[0];
    let (mut under, mut n_under, mut rest, mut n_rest, mut peak_rest) = (0.0, 0, 0.0, 0, 0.0f64);
    for (cell, p) in cuff.grid.cells.iter().zip(&cuff.pressures_pa) {
        if cell.arc_m.hypot(cell.axial_m) < 0.5 * radius_m {
            under += p;
            n_under += 1;
        } else if cell.arc_m.hypot(cell.axial_m) > radius_m {
            rest += p;
            n_rest += 1;
            peak_rest = peak_rest.max(*p);
        }
    }
    let cells: Vec3 = cuff
        .grid
        .cells
        .iter()
        .zip(&cuff.pressures_pa)
        .map(|(c, p)| c.normal * (p * c.area_m2))
        .sum();
    let strap = sol.straps[0].force_n;
    let balance = (cells + strap).xy().norm() / strap.norm();
    (
        (under / n_under as f64, rest / n_rest as f64, peak_rest),
        balance,
    )
}

#[test]
fn a_relief_unloads_the_skin_under_it_and_loads_the_rest_and_a_load_does_the_opposite() {
    let radius_mm = 15.0;
    let r = radius_mm * 1e-3;
    let plain = solve(&scene(&relief_scene("")));
    let relieved = solve(&scene(&relief_scene(&format!(
        "Relief(arc_deg: 0.0, axial_mm: 0.0, radius_mm: {radius_mm}, depth_mm: 0.5)"
    ))));
    let loaded = solve(&scene(&relief_scene(&format!(
        "Relief(arc_deg: 0.0, axial_mm: 0.0, radius_mm: {radius_mm}, depth_mm: -0.5)"
    ))));
    for s in [&plain, &relieved, &loaded] {
        assert_eq!(s.status, SolveStatus::Converged);
    }
    let ((p_under, p_rest, p_peak), b0) = under_and_elsewhere(&plain, r);
    let ((r_under, r_rest, r_peak), b1) = under_and_elsewhere(&relieved, r);
    let ((l_under, l_rest, _), b2) = under_and_elsewhere(&loaded, r);
    println!("plain: under {p_under:.1} Pa, elsewhere mean {p_rest:.1} Pa / peak {p_peak:.1} Pa");
    println!("relief +0.5 mm: under {r_under:.1} Pa, elsewhere mean {r_rest:.1} Pa / peak {r_peak:.1} Pa");
    println!("load -0.5 mm: under {l_under:.1} Pa, elsewhere mean {l_rest:.1} Pa");
    println!("force balance: {b0:e} {b1:e} {b2:e}");
    assert!(
        r_under < 0.8 * p_under,
        "a relief lowers the pressure under it"
    );
    assert!(
        r_rest > p_rest && r_peak > p_peak,
        "and raises it elsewhere"
    );
    assert!(
        l_under > 1.2 * p_under,
        "a load raises the pressure under it"
    );
    assert!(l_rest < p_rest, "and lowers it elsewhere");
    let peak_under = |s: &Solution| {
        let c = &s.cuffs[0];
        c.grid
            .cells
            .iter()
            .zip(&c.pressures_pa)
            .filter(|(cell, _)| cell.arc_m.hypot(cell.axial_m) < 0.5 * r)
            .fold(0.0f64, |m, (_, p)| m.max(*p))
    };
    assert!(peak_under(&relieved) < peak_under(&plain));
    for b in [b0, b1, b2] {
        assert!(b <= BALANCE_REL_TOL, "force balance {b:e}");
    }
}

/// A tapering elliptic limb with one conforming cuff at `standoff_mm`.
fn elliptic_scene(standoff_mm: f64) -> String {
    format!(
        r#"Scene(
        limb: Limb(length_mm: 400.0, sections: [
            (axial_mm: 0.0, semi_axes_mm: (46.0, 38.0)),
            (axial_mm: 400.0, semi_axes_mm: (56.0, 44.0)),
        ]),
        cuffs: [Cuff(name: "c", axial_mm: 200.0, width_mm: 60.0,
                     shape: Conforming(standoff_mm: {standoff_mm:?}),
                     wrap_angle_deg: 180.0, facing_angle_deg: 180.0,
                     foam: [(material: "PU_foam", thickness_mm: 3.0), (material: "EVA", thickness_mm: 5.0)])],
        straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2)],
        fidelity: Balanced,
    )"#
    )
}

#[test]
fn on_an_elliptic_limb_the_foam_surface_lies_at_the_standoff_and_fits() {
    for standoff_mm in [0.0, 0.2, -0.5] {
        let sc = scene(&elliptic_scene(standoff_mm));
        let grid = sc.cuffs[0].grid().expect("grid");
        let mut worst: f64 = 0.0;
        for c in &grid.cells {
            let theta = c.centre.y.atan2(c.centre.x);
            let r = sc.limb.radius_at(theta, c.centre.z).r_m;
            worst = worst.max((c.centre.xy().norm() - (r + standoff_mm * 1e-3)).abs());
        }
        println!("standoff {standoff_mm} mm: largest distance of a cell from limb + standoff {worst:e} m");
        assert!(worst <= GRID_TOL);
    }
    let sol = solve(&scene(&elliptic_scene(0.0)));
    assert_eq!(sol.status, SolveStatus::Converged);
    let active = sol.cuffs[0].metrics.active_area_fraction;
    println!("active fraction when secured (standoff 0): {active:.4}");
    assert!(active >= 0.9, "{active}");
}

/// `cuffs[0]` of the relief scene with `from` replaced by `to` must fail naming `field`.
fn refused(from: &str, to: &str, field: &str, says: &str) {
    let text = relief_scene("Relief(arc_deg: 10.0, axial_mm: 0.0, radius_mm: 10.0, depth_mm: 1.0), Relief(arc_deg: 0.0, axial_mm: 5.0, radius_mm: 10.0, depth_mm: -1.0)");
    assert!(text.contains(from), "{from}");
    let bad = text.replace(from, to);
    let e = Scene::from_str_named(&bad, "bad.ron").expect_err(to);
    assert_eq!(e.field(), Some(field), "{e}");
    assert!(e.to_string().contains(says), "{e}");
}

#[test]
fn bad_conforming_shells_are_clear_errors_naming_the_field() {
    // the fixture itself is valid
    scene(&relief_scene("Relief(arc_deg: 10.0, axial_mm: 0.0, radius_mm: 10.0, depth_mm: 1.0), Relief(arc_deg: 0.0, axial_mm: 5.0, radius_mm: 10.0, depth_mm: -1.0)"));
    let shape = "shape: Conforming(";
    refused(
        shape,
        &format!("shell_radius_mm: 58.0, {shape}"),
        "cuffs[0].shape",
        "not both",
    );
    refused(
        shape,
        &format!("standoff_mm: 1.0, {shape}"),
        "cuffs[0].standoff_mm",
        "written in its shape",
    );
    let second = "Relief(arc_deg: 0.0, axial_mm: 5.0, radius_mm: 10.0, depth_mm: -1.0)";
    refused(
        second,
        "Relief(arc_deg: 0.0, axial_mm: 5.0, radius_mm: 0.0, depth_mm: -1.0)",
        "cuffs[0].shape.relief[1].radius_mm",
        "positive length",
    );
    refused(
        second,
        "Relief(arc_deg: 0.0, axial_mm: 5.0, radius_mm: NaN, depth_mm: -1.0)",
        "cuffs[0].shape.relief[1].radius_mm",
        "positive length",
    );
    refused(
        second,
        "Relief(arc_deg: 0.0, axial_mm: 5.0, radius_mm: 10.0, depth_mm: -8.0)",
        "cuffs[0].shape.relief[1].depth_mm",
        "foam stack (8 mm",
    );
    refused(
        second,
        "Relief(arc_deg: 95.0, axial_mm: 5.0, radius_mm: 10.0, depth_mm: -1.0)",
        "cuffs[0].shape.relief[1].arc_deg",
        "on the shell",
    );
    refused(
        "standoff_mm: 0.0",
        "standoff_mm: -9.0",
        "cuffs[0].shape.standoff_mm",
        "foam stack",
    );
}

#[test]
fn a_conforming_shape_is_written_bare_and_reads_back() {
    let raw = parse_scene(&relief_scene(""), "t.ron").expect("parses");
    let text = to_ron(&raw).expect("writes");
    assert!(text.contains("shape: Conforming("), "{text}");
    assert!(text.contains("standoff_mm: 0.0"), "{text}");
    assert!(!text.contains("shell_radius_mm"), "{text}");
    let back = parse_scene(&text, "t.ron").expect("reads back");
    assert_eq!(back.cuffs[0].shape, raw.cuffs[0].shape);
    let neither = relief_scene("").replace("shape: Conforming(standoff_mm: 0.0, relief: []),", "");
    let e = Scene::from_str_named(&neither, "t.ron").expect_err("neither");
    assert_eq!(e.field(), Some("cuffs[0].shell_radius_mm"), "{e}");
}
