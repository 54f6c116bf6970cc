//! Analytic parity: every shipped analytic scene with its limb replaced by a triangulated scan
//! of the same limb (chord error ≤ 0.05 mm), placed in a random rigid pose and found again by the
//! fitted (`Auto`) frame, gives the analytic run's peak, contact force and CoP to 0.5 % and its
//! limb displacement to 1 %.

use cuff_geometry::limb::tessellate::scan_mesh;
use cuff_geometry::math::Vec3;
use cuff_geometry::shell_mesh::TriMesh;
use cuff_strap::scene::scan::load_scan;
use cuff_strap::scene::{
    parse_scene, validate, validate_with, AxisFile, LimbFile, SceneFile, UnitsFile,
};
use cuff_strap::solution::Solution;
use nalgebra::{Rotation3, Unit};

/// Chord error of the generated scans (m).
const CHORD_M: f64 = 5e-5;
/// The mesh runs this far past each end of the limb (m), where the analytic limb holds its end
/// sections, so that the crop's end rows are not on a cap.
const OVERHANG_M: f64 = 0.02;
/// Row spacing of the generated scans (m).
const ROW_M: f64 = 1e-3;
/// Relative tolerance of peak, force and CoP (CoP relative to the cuff's arc length).
const TOL: f64 = 5e-3;
/// Relative tolerance of the limb displacement.
const TOL_DISPLACEMENT: f64 = 1e-2;

/// A deterministic pseudo-random rigid pose for seed `k` (a rotation by up to ~1 rad about a
/// tilted axis and a shift of up to ~0.2 m).
fn pose(k: u64) -> impl Fn(Vec3) -> Vec3 {
    let mut s = k.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(12345);
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let axis = Unit::new_normalize(Vec3::new(next(), next(), next()));
    let rot = Rotation3::from_axis_angle(&axis, 2.0 * next());
    let shift = Vec3::new(next(), next(), next()) * 0.4;
    move |p| rot * p + shift
}

/// The scan scene of `raw` (an analytic scene): its limb meshed, posed, as STL bytes, and the
/// raw scene naming it.
fn scanned(raw: &SceneFile, name: &str, seed: u64) -> (SceneFile, Vec<u8>) {
    let scene = validate(raw, name).expect("the shipped scene is valid");
    let length = scene.limb.length_m();
    let mesh = scan_mesh(&scene.limb, CHORD_M, ROW_M, OVERHANG_M);
    let place = pose(seed);
    let vertices: Vec<[f64; 3]> = mesh.vertices.iter().map(|v| place(*v).into()).collect();
    let stl = TriMesh::from_parts(vertices, mesh.triangles)
        .to_stl_bytes_mm()
        .expect("stl");
    let anterior = place(Vec3::x()) - place(Vec3::zeros());
    let mut out = raw.clone();
    let tissue = raw.limb.tissue().cloned();
    out.limb = LimbFile::Scan {
        file: "limb.stl".into(),
        units: UnitsFile::Mm,
        scale: None,
        anterior: (anterior.x, anterior.y, anterior.z),
        axis: AxisFile::Auto,
        // Auto puts the origin at the mesh's distal end, OVERHANG below the limb's z = 0
        crop_mm: Some((OVERHANG_M * 1e3, (OVERHANG_M + length) * 1e3)),
        tissue,
    };
    (out, stl)
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

/// The worst relative differences (peak/force/CoP, displacement) of the secured state and every
/// load case between the two solutions.
fn compare(a: &Solution, b: &Solution, arcs_m: &[f64]) -> (f64, f64) {
    let mut worst = 0.0f64;
    let cuffs = |s: &Solution| -> Vec<Vec<cuff_foundation::pressure_field::FieldMetrics>> {
        let mut out = vec![s
            .cuffs
            .iter()
            .map(|c| c.metrics.clone())
            .collect::<Vec<_>>()];
        for l in &s.load_cases {
            out.push(l.cuffs.iter().map(|c| c.result.metrics.clone()).collect());
        }
        out
    };
    for (sa, sb) in cuffs(a).iter().zip(cuffs(b).iter()) {
        for ((ma, mb), arc) in sa.iter().zip(sb).zip(arcs_m) {
            let scale = ma.peak_pa.max(1.0);
            worst = worst.max(rel(ma.peak_pa, mb.peak_pa, scale));
            let f = ma.force_n.norm().max(1e-3);
            worst = worst.max((ma.force_n - mb.force_n).norm() / f);
            if let (Some(ca), Some(cb)) = (ma.cop_m, mb.cop_m) {
                worst = worst
                    .max(rel(ca[0], cb[0], *arc))
                    .max(rel(ca[1], cb[1], *arc));
            }
        }
    }
    let mut disp = 0.0f64;
    let mut displacements = vec![(a.displacement_m(), b.displacement_m())];
    for (la, lb) in a.load_cases.iter().zip(&b.load_cases) {
        displacements.push((la.displacement_m, lb.displacement_m));
    }
    for (da, db) in displacements {
        disp = disp.max((da - db).norm() / da.norm().max(1e-4));
    }
    (worst, disp)
}

fn parity(name: &str, text: &str, seed: u64) {
    let mut raw = parse_scene(text, name).expect("parses");
    raw.gait = None;
    let analytic = validate(&raw, name).expect("valid");
    let (scan_raw, stl) = scanned(&raw, name, seed);
    let loaded = load_scan(&scan_raw, name, &stl).expect("the scan loads");
    let scan = validate_with(&scan_raw, name, Some(&loaded)).expect("the scan scene is valid");
    let (sa, sb) = (
        cuff_strap::solve::solve(&analytic),
        cuff_strap::solve::solve(&scan),
    );
    assert_eq!(sa.status, sb.status, "{name}");
    let arcs: Vec<f64> = analytic
        .cuffs
        .iter()
        .map(|c| c.surface.arc_length_m())
        .collect();
    let (worst, disp) = compare(&sa, &sb, &arcs);
    eprintln!("{name}: worst peak/force/CoP {worst:.2e}, displacement {disp:.2e}");
    assert!(worst <= TOL, "{name}: peak/force/CoP differ by {worst:.3e}");
    assert!(
        disp <= TOL_DISPLACEMENT,
        "{name}: displacement differs by {disp:.3e}"
    );
}

#[test]
fn h3_shank_on_its_scanned_limb() {
    parity(
        "h3-shank.ron",
        include_str!("../../../designs/h3-shank.ron"),
        1,
    );
}

#[test]
fn custom_shank_on_its_scanned_limb() {
    parity(
        "custom-shank.ron",
        include_str!("../../../designs/custom-shank.ron"),
        2,
    );
}

#[test]
fn custom_clamp_shank_on_its_scanned_limb() {
    parity(
        "custom-clamp-shank.ron",
        include_str!("../../../designs/custom-clamp-shank.ron"),
        3,
    );
}
