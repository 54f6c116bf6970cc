//! Printable STL of cuff shells and foam inserts, checked without trusting the generator: the
//! binary STL is parsed back with `stl_io`, vertices are welded by their (f32) position, and the
//! closed-surface properties and the volume are recomputed from the file alone.

use cuff_geometry::cuff_grid::CuffSurface;
use cuff_geometry::math::Vec2;
use cuff_geometry::shell_mesh::{cuff_meshes, ArcSolid, DEFAULT_CHORD_TOLERANCE_M};
use std::collections::HashMap;

/// What the file says, recomputed from its triangles (millimetres).
#[derive(Debug)]
struct Report {
    triangles: usize,
    vertices: usize,
    volume_mm3: f64,
    min_area_mm2: f64,
}

/// Parse STL bytes, weld by position and check closedness; panics with the reason if not closed.
fn check_closed(bytes: &[u8]) -> Report {
    let mut cursor = std::io::Cursor::new(bytes);
    let reader = stl_io::create_stl_reader(&mut cursor).expect("an STL");
    let mut index: HashMap<[u32; 3], usize> = HashMap::new();
    let mut points: Vec<[f64; 3]> = Vec::new();
    let mut tris: Vec<[usize; 3]> = Vec::new();
    let mut facet_normals: Vec<[f64; 3]> = Vec::new();
    for t in reader {
        let t = t.expect("a triangle");
        facet_normals.push(t.normal.0.map(f64::from));
        let mut ids = [0usize; 3];
        for (slot, v) in ids.iter_mut().zip(t.vertices.iter()) {
            let key = v.0.map(f32::to_bits);
            *slot = *index.entry(key).or_insert_with(|| {
                points.push(v.0.map(f64::from));
                points.len() - 1
            });
        }
        tris.push(ids);
    }
    assert!(!tris.is_empty(), "the STL has no triangles");

    // every directed edge exactly once, and its reverse exactly once
    let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
    let mut min_area = f64::INFINITY;
    let mut volume = 0.0;
    for (&[a, b, c], fn_) in tris.iter().zip(&facet_normals) {
        assert!(a != b && b != c && c != a, "a triangle repeats a vertex");
        for e in [(a, b), (b, c), (c, a)] {
            *directed.entry(e).or_default() += 1;
        }
        let (pa, pb, pc) = (points[a], points[b], points[c]);
        let u = sub(pb, pa);
        let v = sub(pc, pa);
        let n = cross(u, v);
        min_area = min_area.min(0.5 * norm(n));
        // the stored facet normal is a unit vector that agrees with the winding
        assert!((norm(*fn_) - 1.0).abs() < 1e-5, "facet normal {fn_:?}");
        assert!(
            dot(*fn_, n) > 0.99 * norm(n),
            "facet normal disagrees with winding"
        );
        volume += dot(pa, cross(pb, pc)) / 6.0;
    }
    for (&(a, b), &count) in &directed {
        assert_eq!(count, 1, "directed edge {a}->{b} used {count} times");
        assert_eq!(
            directed.get(&(b, a)).copied().unwrap_or(0),
            1,
            "edge {a}-{b} is not shared by exactly two consistently oriented triangles"
        );
    }
    // Euler characteristic of a closed genus-0 surface: V − E + F = 2
    let edges = directed.len() / 2;
    let chi = points.len() as i64 - edges as i64 + tris.len() as i64;
    assert_eq!(chi, 2, "not a sphere-like closed surface (χ = {chi})");
    // a second opinion: stl_io's own hole / zero-area / orientation check
    stl_io::read_stl(&mut std::io::Cursor::new(bytes))
        .expect("parse")
        .validate()
        .expect("stl_io validates the mesh");
    Report {
        triangles: tris.len(),
        vertices: points.len(),
        volume_mm3: volume,
        min_area_mm2: min_area,
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

fn surface(wrap_deg: f64, foam_radius_m: f64, width_m: f64) -> CuffSurface {
    CuffSurface {
        centre_m: Vec2::new(-0.012, 0.004),
        foam_radius_m,
        facing_rad: 170f64.to_radians(),
        wrap_rad: wrap_deg.to_radians(),
        z_centre_m: 0.21,
        width_m,
    }
}

/// Relative volume error of the file against the analytic solid, after the closedness checks.
fn file_volume_error(solid: &ArcSolid) -> (f64, Report) {
    let mesh = solid.mesh(DEFAULT_CHORD_TOLERANCE_M).expect("mesh");
    let report = check_closed(&mesh.to_stl_bytes_mm().expect("stl"));
    assert!(report.volume_mm3 > 0.0, "inward normals: {report:?}");
    assert!(
        report.min_area_mm2 > 1e-6,
        "degenerate triangle: {report:?}"
    );
    // a closed triangulated sphere has F = 2V − 4
    assert_eq!(report.triangles, 2 * report.vertices - 4, "{report:?}");
    let exact_mm3 = solid.analytic_volume_m3() * 1e9;
    ((report.volume_mm3 - exact_mm3) / exact_mm3, report)
}

/// Shell and foam, several wraps, radii, thicknesses and widths: closed, outward, volume within
/// 0.1 % of `W/2 (R_o² − R_i²) w` (the target of issue 5 is 1 %).
#[test]
fn shell_and_foam_stl_are_closed_outward_and_have_the_analytic_volume() {
    let mut worst: f64 = 0.0;
    for wrap in [10.0, 120.0, 180.0, 300.0] {
        for (shell_r, foam_h, shell_t, width) in [
            (0.065, 0.005, 0.004, 0.04),
            (0.045, 0.012, 0.002, 0.025),
            (0.11, 0.003, 0.006, 0.08),
        ] {
            let s = surface(wrap, shell_r - foam_h, width);
            for solid in [
                ArcSolid::shell(&s, shell_r, shell_t, 0.0).expect("shell"),
                ArcSolid::foam(&s, shell_r).expect("foam"),
            ] {
                let (err, report) = file_volume_error(&solid);
                assert!(
                    err.abs() < 1e-3,
                    "wrap {wrap}°, R {shell_r}: volume error {err:e} ({report:?})"
                );
                // the polygon is inscribed: it can only lose volume
                assert!(err < 1e-6, "the mesh outgrew the solid: {err:e}");
                worst = worst.max(err.abs());
            }
        }
    }
    eprintln!("plain solids: worst relative volume error {worst:.3e}");
}

/// Flared shells (inner edges at both axial ends rounded): same closedness, and the volume
/// matches the exact flare formula.
#[test]
fn flared_shell_stl_is_closed_and_matches_the_flare_volume() {
    let mut worst: f64 = 0.0;
    for wrap in [10.0, 120.0, 180.0, 300.0] {
        for (shell_r, shell_t, width, flare) in [
            (0.065, 0.004, 0.04, 0.002),
            (0.065, 0.004, 0.04, 0.0039),
            (0.045, 0.008, 0.015, 0.0074),
            (0.11, 0.006, 0.08, 0.0002),
        ] {
            let s = surface(wrap, shell_r - 0.005, width);
            let solid = ArcSolid::shell(&s, shell_r, shell_t, flare).expect("shell");
            let plain = ArcSolid::shell(&s, shell_r, shell_t, 0.0).expect("shell");
            let (err, report) = file_volume_error(&solid);
            assert!(
                err.abs() < 1e-3,
                "wrap {wrap}°, flare {flare}: volume error {err:e} ({report:?})"
            );
            assert!(solid.analytic_volume_m3() < plain.analytic_volume_m3());
            worst = worst.max(err.abs());
        }
    }
    eprintln!("flared shells: worst relative volume error {worst:.3e}");
}

/// The file is in millimetres and in the limb-segment frame: its bounding box sits where the
/// cuff is.
#[test]
fn stl_is_in_millimetres_in_the_segment_frame() {
    let s = surface(120.0, 0.06, 0.04);
    let (shell, foam) = cuff_meshes(&s, 0.065, 0.004, 0.0, DEFAULT_CHORD_TOLERANCE_M).expect("m");
    for (mesh, r_in, r_out) in [(&shell, 65.0, 69.0), (&foam, 60.0, 65.0)] {
        let bytes = mesh.to_stl_bytes_mm().expect("stl");
        let m = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).expect("parse");
        let (cx, cy) = (-12.0, 4.0);
        for v in &m.vertices {
            let [x, y, z] = v.0.map(f64::from);
            assert!((190.0 - 1e-3..=230.0 + 1e-3).contains(&z), "z = {z} mm");
            let r = ((x - cx).powi(2) + (y - cy).powi(2)).sqrt();
            // vertices lie on the two radii, or at the cap fan centres in between
            assert!(r > r_in - 1e-3 && r < r_out + 1e-3, "r = {r} mm");
        }
        // facet normals point away from the solid: the inner face's look at the centre
        let inward = m
            .faces
            .iter()
            .filter(|f| {
                let p = m.vertices[f.vertices[0]].0.map(f64::from);
                let d = [p[0] - cx, p[1] - cy];
                let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let n = f.normal.0.map(f64::from);
                (r - r_in).abs() < 1e-3
                    && f.vertices.iter().all(|&i| {
                        let q = m.vertices[i].0.map(f64::from);
                        (((q[0] - cx).powi(2) + (q[1] - cy).powi(2)).sqrt() - r_in).abs() < 1e-3
                    })
                    && (n[0] * d[0] + n[1] * d[1]) / r < -0.99
            })
            .count();
        assert!(inward > 0, "no inner-face facet faces the curvature centre");
    }
}
