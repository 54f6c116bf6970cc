//! The painted limb on a solved scene: the pressure reaches the right vertices, the `.vtp` is
//! consistent, the picture has its size.

use super::paint::{paint, Painter, VertexPressure};
use super::surface::{LimbMesh, MAX_RING_SPACING_M, N_THETA};
use super::*;
use std::f64::consts::{PI, TAU};

/// One circular-limb cuff behind the shank (facing 180°) at 150 mm, 40 mm wide.
const SCENE: &str = r#"Scene(
    name: "view3d test",
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [Cuff(name: "back cuff", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(youngs_modulus_kpa: 800.0, poisson: 0.1, thickness_mm: 5.0)])],
    straps: [Strap(cuff: "back cuff", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#;
const CUFF_Z_M: f64 = 0.150;
const CUFF_HALF_WIDTH_M: f64 = 0.020;

fn solved(text: &str) -> (Scene, Solution) {
    let scene = Scene::from_str_named(text, "test").expect("a valid scene");
    let sol = cuff_strap::solve::solve(&scene);
    assert!(sol.converged(), "the test scene secures");
    (scene, sol)
}

fn cell_peak_pa(sol: &Solution) -> f64 {
    sol.cuffs
        .iter()
        .flat_map(|c| c.pressures_pa.iter().copied())
        .fold(0.0, f64::max)
}

fn vertex_peak_pa(field: &VertexPressure) -> f64 {
    field.pressure_pa.iter().copied().fold(0.0, f64::max)
}

/// The cells' centres in the limb frame as `(polar angle, z)`, with their pressures.
fn cells_seen_from_axis(sol: &Solution) -> Vec<(f64, f64, f64)> {
    let c = &sol.cuffs[0];
    c.grid
        .cells
        .iter()
        .zip(&c.pressures_pa)
        .map(|(cell, &p)| {
            let q = sol.pose.point_to_limb(&cell.centre);
            (q.y.atan2(q.x), q.z, p)
        })
        .collect()
}

/// `|a − b|` of two angles, the short way round.
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

#[test]
fn a_mesh_finer_than_the_cells_carries_the_exact_peak() {
    let (scene, sol) = solved(SCENE);
    let g = &sol.cuffs[0].grid;
    // about 0.25° and 0.5 mm: a vertex falls inside every cell (a cell spans > 1° about the
    // limb axis and `d_axial` = the width over n_axial)
    let (n_theta, dz) = (1440, 0.5e-3);
    let cells = cells_seen_from_axis(&sol);
    let min_gap = cells
        .windows(2)
        .filter(|w| (w[0].1 - w[1].1).abs() < 1e-9)
        .map(|w| angle_between(w[0].0, w[1].0))
        .fold(f64::INFINITY, f64::min);
    assert!(
        min_gap > TAU / n_theta as f64 && g.d_axial_m > dz,
        "mesh not finer"
    );
    let mesh = LimbMesh::with_resolution(&scene.limb, n_theta, dz);
    let field = paint(&mesh, &Painter::new(&sol));
    assert!(cell_peak_pa(&sol) > 0.0);
    assert_eq!(vertex_peak_pa(&field), cell_peak_pa(&sol));
}

#[test]
fn the_default_mesh_peak_is_a_cell_next_to_the_peak_cell() {
    let (scene, sol) = solved(SCENE);
    let mesh = LimbMesh::of_limb(&scene.limb);
    let field = paint(&mesh, &Painter::new(&sol));
    let (vmax, cmax) = (vertex_peak_pa(&field), cell_peak_pa(&sol));
    // vertex values are cell values: never above the cells' peak
    assert!(vmax <= cmax);
    // the vertex nearest the peak cell's centre is within half a vertex spacing of it, and its
    // cell within half a cell spacing of the vertex: the vertices' peak is at least the lowest
    // pressure over the cells that close to the peak cell
    let cells = cells_seen_from_axis(&sol);
    let g = &sol.cuffs[0].grid;
    let peak = cells
        .iter()
        .copied()
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .expect("cells");
    let cell_angle = g.d_arc_m / (0.050 + 1e-3); // arc over about the limb radius, generous
    let window_rad = 0.5 * (TAU / N_THETA as f64) + cell_angle;
    let window_m = 0.5 * MAX_RING_SPACING_M + g.d_axial_m;
    let floor = cells
        .iter()
        .filter(|c| angle_between(c.0, peak.0) <= window_rad && (c.1 - peak.1).abs() <= window_m)
        .map(|c| c.2)
        .fold(f64::INFINITY, f64::min);
    assert!(
        vmax >= floor,
        "vertex peak {vmax} below {floor} (cell peak {cmax})"
    );
    assert!(vmax > 0.9 * cmax, "vertex peak {vmax} vs cell peak {cmax}");
}

#[test]
fn no_pressure_and_no_cuff_away_from_the_cuff() {
    let (scene, sol) = solved(SCENE);
    let mesh = LimbMesh::of_limb(&scene.limb);
    let field = paint(&mesh, &Painter::new(&sol));
    let margin_m = MAX_RING_SPACING_M;
    let mut under = 0;
    for (v, &(theta, z)) in mesh.theta_z.iter().enumerate() {
        let off_axis = (z - CUFF_Z_M).abs() > CUFF_HALF_WIDTH_M + margin_m;
        // the shell faces 180° with a 120° wrap: the front half never touches
        let in_front = angle_between(theta, 0.0) < PI / 2.0;
        if off_axis || in_front {
            assert_eq!(field.pressure_pa[v], 0.0, "vertex {v} at θ {theta}, z {z}");
            assert_eq!(field.cuff[v], -1, "vertex {v} at θ {theta}, z {z}");
        }
        if field.pressure_pa[v] > 0.0 {
            assert_eq!(field.cuff[v], 0);
            under += 1;
        }
    }
    assert!(under > 0, "some vertices are pressed");
    // the cuff's footprint (its index) reaches further than its contact
    assert!(field.cuff.iter().filter(|&&c| c == 0).count() > under);
}

/// The text between `<DataArray ... Name="name" ...>` and `</DataArray>`.
fn data_array<'a>(text: &'a str, name: &str) -> &'a str {
    let tag = format!("Name=\"{name}\"");
    let start = text.find(&tag).expect("the array exists");
    let body = start + text[start..].find('>').expect("tag closes") + 1;
    let end = body + text[body..].find("</DataArray>").expect("array closes");
    &text[body..end]
}

/// The number in `attr="…"`.
fn attribute(text: &str, attr: &str) -> usize {
    let tag = format!("{attr}=\"");
    let start = text.find(&tag).expect("attribute exists") + tag.len();
    let end = start + text[start..].find('"').expect("quote closes");
    text[start..end].parse().expect("a count")
}

#[test]
fn the_vtp_counts_agree_with_its_arrays() {
    let (scene, sol) = solved(SCENE);
    let mesh = LimbMesh::of_limb(&scene.limb);
    let field = paint(&mesh, &Painter::new(&sol));
    let text = vtp::vtp_text(&mesh, &field, &scene.name, &["back cuff".into()]);
    assert!(text.starts_with("<?xml") && text.trim_end().ends_with("</VTKFile>"));
    for tag in [
        "VTKFile",
        "PolyData",
        "Piece",
        "PointData",
        "Points",
        "Polys",
    ] {
        assert_eq!(text.matches(&format!("<{tag}")).count(), 1, "{tag}");
        assert_eq!(text.matches(&format!("</{tag}>")).count(), 1, "{tag}");
    }
    assert_eq!(
        text.matches("<DataArray").count(),
        text.matches("</DataArray>").count()
    );
    // the comment opens and closes once and holds no `--`
    let comment = &text[text.find("<!--").expect("comment") + 4..text.find("-->").expect("end")];
    assert!(!comment.contains("--"));

    let (n_points, n_polys) = (
        attribute(&text, "NumberOfPoints"),
        attribute(&text, "NumberOfPolys"),
    );
    assert_eq!(n_points, mesh.vertices_m.len());
    assert_eq!(n_polys, mesh.triangles.len());
    let count = |name: &str| data_array(&text, name).split_whitespace().count();
    assert_eq!(count("pressure_kpa"), n_points);
    assert_eq!(count("cuff"), n_points);
    assert_eq!(count("position_mm"), 3 * n_points);
    assert_eq!(count("connectivity"), 3 * n_polys);
    assert_eq!(count("offsets"), n_polys);
    let corners: Vec<usize> = data_array(&text, "connectivity")
        .split_whitespace()
        .map(|t| t.parse().expect("an index"))
        .collect();
    assert!(corners.iter().all(|&k| k < n_points));
    let last_offset: usize = data_array(&text, "offsets")
        .split_whitespace()
        .last()
        .and_then(|t| t.parse().ok())
        .expect("offsets");
    assert_eq!(last_offset, corners.len());
    // the peak survives the kPa formatting (6 decimals)
    let peak_kpa = data_array(&text, "pressure_kpa")
        .split_whitespace()
        .map(|t| t.parse::<f64>().expect("a number"))
        .fold(0.0, f64::max);
    assert!((peak_kpa - vertex_peak_pa(&field) * 1e-3).abs() <= 5e-7);
}

#[test]
fn both_files_are_written_and_the_picture_has_its_size() {
    let (scene, sol) = solved(SCENE);
    let dir = tempfile::tempdir().expect("temp dir");
    write(dir.path(), &scene, &sol, true).expect("written");
    let bytes = std::fs::read(dir.path().join(PNG_FILE)).expect("the picture");
    // PNG signature, then the IHDR chunk: width and height, big-endian, at bytes 16..24
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    assert_eq!((be(16), be(20)), png::PNG_SIZE_PX);
    assert!(dir.path().join(VTP_FILE).is_file());
    // no temporary file left behind
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");

    let plain = tempfile::tempdir().expect("temp dir");
    write(plain.path(), &scene, &sol, false).expect("written");
    assert!(plain.path().join(VTP_FILE).is_file());
    assert!(!plain.path().join(PNG_FILE).exists());
}
