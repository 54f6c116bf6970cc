//! The scanned limb's polar height field: an analytic limb meshed and placed in a random rigid
//! pose comes back as its own surface (radius, gap, derivatives); gaps and derivatives on the
//! shipped OpenLimbTT scan against finite differences; holes bridged and reported; sections
//! that are not star-shaped refused with the place.

mod common;
use cuff_geometry::limb::scan::{Resolution, ScanLimb, ZOrigin, MAX_BRIDGE_M};
use cuff_geometry::limb::tessellate::{closed_mesh, columns_for_chord};
use cuff_geometry::limb::{LimbSurface, Station};
use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::{
    self, Axis, LengthUnit, MeshFormat, PreparedScan, ScanMesh, SegmentFrame,
};
use cuff_geometry::GeometryError;
use nalgebra::{Rotation3, Unit};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Chord error of the generated meshes (m): 0.02 mm.
const CHORD_M: f64 = 2e-5;

/// A tapered elliptic limb like the shipped shank (m).
fn analytic() -> LimbSurface {
    let st = |z: f64, a: f64, b: f64| Station {
        z_m: z,
        a_m: a,
        b_m: b,
    };
    LimbSurface::new(
        0.3,
        vec![
            st(0.0, 0.040, 0.034),
            st(0.15, 0.050, 0.044),
            st(0.3, 0.056, 0.048),
        ],
    )
    .expect("limb")
}

/// `analytic()` meshed to [`CHORD_M`], its rows 2 mm apart, moved by the rigid `place`.
fn meshed(limb: &LimbSurface, place: &dyn Fn(Vec3) -> Vec3) -> ScanMesh {
    let n = columns_for_chord(0.056, CHORD_M);
    let rows: Vec<f64> = (0..=150).map(|j| 0.002 * j as f64).collect();
    let mut m = closed_mesh(limb, n, &rows);
    for v in &mut m.vertices {
        *v = place(*v);
    }
    m
}

fn prepared(m: &ScanMesh) -> PreparedScan {
    mesh::prepare(m, MeshFormat::Stl).expect("prepares")
}

/// A rigid pose: rotation about a tilted axis by 0.7 rad, then a shift.
fn pose() -> impl Fn(Vec3) -> Vec3 {
    let rot = Rotation3::from_axis_angle(&Unit::new_normalize(Vec3::new(0.3, -0.5, 0.8)), 0.7);
    move |p: Vec3| rot * p + Vec3::new(0.12, -0.05, 0.4)
}

/// The scan of `analytic()` through its landmarks (distal at z = 0, proximal at z = 0.3).
fn scanned(place: &dyn Fn(Vec3) -> Vec3, heights: (f64, f64)) -> (ScanLimb, SegmentFrame) {
    let scan = prepared(&meshed(&analytic(), place));
    let axis = Axis::Landmarks {
        distal: place(Vec3::zeros()),
        proximal: place(Vec3::new(0.0, 0.0, 0.3)),
    };
    let anterior = place(Vec3::new(1.0, 0.0, 0.0)) - place(Vec3::zeros());
    let frame = SegmentFrame::fit(&scan, axis, anterior).expect("frame");
    let limb = ScanLimb::from_scan(
        &scan,
        &frame,
        heights,
        ZOrigin::Height(0.0),
        false,
        Resolution::default(),
    )
    .expect("scan limb");
    (limb, frame)
}

#[test]
fn a_meshed_analytic_limb_in_any_pose_gives_back_its_radius_and_gaps() {
    let place = pose();
    let (scan, _) = scanned(&place, (0.02, 0.28));
    let exact = analytic();
    assert!((scan.z_range_m().0 - 0.02).abs() < 1e-12 && (scan.length_m() - 0.26).abs() < 1e-12);
    let (mut worst_r, mut worst_gap, mut worst_slope) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..400 {
        let th = TAU * (k as f64 * 0.618_034).fract();
        let z = 0.03 + 0.24 * (k as f64 * 0.414_214).fract();
        let (a, b) = (exact.radius_at(th, z), scan.radius_at(th, z));
        worst_r = worst_r.max((a.r_m - b.r_m).abs());
        worst_slope = worst_slope.max((a.dr_dtheta_m - b.dr_dtheta_m).abs() / a.r_m);
        // a cell 3 mm inside the skin, its normal tilted 10° from the radial direction
        let p = Vec3::new((a.r_m - 0.003) * th.cos(), (a.r_m - 0.003) * th.sin(), z);
        let n = -Vec3::new((th + 0.17).cos(), (th + 0.17).sin(), 0.0);
        let (ga, gb) = (
            exact.ray_gap(&p, &n).expect("gap"),
            scan.ray_gap_at(&scan.point_query(&p), &p, &n).expect("gap"),
        );
        worst_gap = worst_gap.max((ga.gap_m - gb.gap_m).abs());
    }
    eprintln!(
        "meshed limb vs analytic: radius {:.2e} m, gap {:.2e} m, dr/dθ / r {:.2e}",
        worst_r, worst_gap, worst_slope
    );
    // the facets lie up to the chord error inside the surface; sampling and interpolation add
    // less than that again
    assert!(worst_r <= 2.0 * CHORD_M, "radius off by {worst_r} m");
    assert!(worst_gap <= 2.5 * CHORD_M, "gap off by {worst_gap} m");
    // a facet `Δθ = 2π/n` wide has `r = d / cos(θ − θ_mid)`: its slope `r tan(θ − θ_mid)` swings by
    // up to `tan(π/n)` of r about the smooth one's
    let facet = (std::f64::consts::PI / columns_for_chord(0.056, CHORD_M) as f64).tan();
    assert!(
        worst_slope <= 1.2 * facet,
        "dr/dθ off by {worst_slope} of r (facet {facet})"
    );
}

/// Finite-difference check of a gap's derivatives at one ray.
fn check_derivatives(limb: &ScanLimb, p: Vec3, n: Vec3) -> f64 {
    let gap = |p: Vec3, n: Vec3| {
        limb.ray_gap_at(&limb.point_query(&p), &p, &n)
            .map(|g| g.gap_m)
    };
    let g = limb.ray_gap_at(&limb.point_query(&p), &p, &n).expect("gap");
    let h = 1e-7;
    let mut worst = 0.0f64;
    for k in 0..3 {
        let e = Vec3::ith(k, h);
        let fd_p = (gap(p + e, n).expect("gap") - gap(p - e, n).expect("gap")) / (2.0 * h);
        worst = worst.max((fd_p - g.d_point[k]).abs());
        if k < 2 {
            let fd_n = (gap(p, n + e).expect("gap") - gap(p, n - e).expect("gap")) / (2.0 * h);
            worst = worst.max((fd_n - g.d_dir[k]).abs());
        }
    }
    worst
}

#[test]
fn gap_derivatives_on_a_meshed_limb_match_finite_differences() {
    let (scan, _) = scanned(&pose(), (0.02, 0.28));
    let mut worst = 0.0f64;
    for k in 0..60 {
        let th = TAU * k as f64 / 60.0;
        let z = 0.05 + 0.003 * k as f64;
        let r = scan.radius_at(th, z).r_m;
        for depth in [-0.004, 0.002] {
            let p = Vec3::new((r + depth) * th.cos(), (r + depth) * th.sin(), z);
            let n = -Vec3::new((th - 0.2).cos(), (th - 0.2).sin(), 0.05).normalize();
            worst = worst.max(check_derivatives(&scan, p, n));
        }
    }
    eprintln!("meshed limb: worst |FD − analytic| derivative {worst:.2e}");
    assert!(worst < 1e-5, "derivative off by {worst}");
}

fn openlimb() -> PreparedScan {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl"
    );
    let bytes = std::fs::read(path).expect("the shipped OpenLimbTT mean limb");
    prepared(&mesh::read_stl(&bytes, LengthUnit::Mm).expect("reads"))
}

#[test]
fn gap_derivatives_on_the_openlimb_scan_match_finite_differences() {
    let scan = openlimb();
    let frame = SegmentFrame::fit(&scan, Axis::Auto, Vec3::new(0.0, -1.0, 0.0)).expect("frame");
    let t0 = std::time::Instant::now();
    let limb = ScanLimb::from_scan(
        &scan,
        &frame,
        (0.03, 0.16),
        ZOrigin::CropStart,
        false,
        Resolution::default(),
    )
    .expect("scan limb");
    eprintln!(
        "OpenLimb height field: {:?}, {} holes",
        t0.elapsed(),
        limb.holes().len()
    );
    let mut worst = 0.0f64;
    for k in 0..80 {
        let th = TAU * k as f64 / 80.0;
        let z = 0.01 + 0.0014 * k as f64;
        let r = limb.radius_at(th, z).r_m;
        assert!((0.030..0.075).contains(&r), "radius {r} m at {th}, {z}");
        let p = Vec3::new((r - 0.003) * th.cos(), (r - 0.003) * th.sin(), z);
        let n = -Vec3::new((th + 0.1).cos(), (th + 0.1).sin(), 0.0);
        worst = worst.max(check_derivatives(&limb, p, n));
    }
    eprintln!("OpenLimb: worst |FD − analytic| derivative {worst:.2e}");
    assert!(worst < 1e-4, "derivative off by {worst}");
}

#[test]
fn a_hole_is_bridged_reported_and_refused_under_a_cuff() {
    let limb = analytic();
    let mut m = meshed(&limb, &|p| p);
    // cut a window of about 20 mm (arc) × 16 mm (axial) out of the skin at θ ≈ 90°, z ≈ 150 mm
    let centroid = |t: &[u32; 3]| {
        (m.vertices[t[0] as usize] + m.vertices[t[1] as usize] + m.vertices[t[2] as usize]) / 3.0
    };
    let keep: Vec<[u32; 3]> = m
        .triangles
        .iter()
        .filter(|t| {
            let c = centroid(t);
            let th = c.y.atan2(c.x);
            !((th - FRAC_PI_2).abs() < 0.2 && (c.z - 0.15).abs() < 0.008)
        })
        .copied()
        .collect();
    m.triangles = keep;
    let scan = prepared(&m);
    let axis = Axis::Landmarks {
        distal: Vec3::zeros(),
        proximal: Vec3::new(0.0, 0.0, 0.3),
    };
    let frame = SegmentFrame::fit(&scan, axis, Vec3::x()).expect("frame");
    let s = ScanLimb::from_scan(
        &scan,
        &frame,
        (0.02, 0.28),
        ZOrigin::Height(0.0),
        false,
        Resolution::default(),
    )
    .expect("bridged");
    assert_eq!(s.holes().len(), 1, "{:?}", s.holes());
    let h = &s.holes()[0];
    eprintln!("hole: {h:?}");
    assert!(
        (h.z_range_m.0 - 0.142).abs() < 0.003 && (h.z_range_m.1 - 0.158).abs() < 0.003,
        "{h:?}"
    );
    assert!(h.size_m > MAX_BRIDGE_M && h.size_m < 0.03, "{h:?}");
    // bridged: the radius across it within 0.2 mm of the analytic one
    let r = s.radius_at(FRAC_PI_2, 0.15).r_m;
    assert!(
        (r - limb.radius_at(FRAC_PI_2, 0.15).r_m).abs() < 2e-4,
        "{r}"
    );
    // under a cuff spanning it: refused with its place; beside it: accepted
    let err = s
        .check_cover((0.12, 0.18), (1.0, 2.0))
        .expect_err("hole under the cuff");
    assert!(
        matches!(err, GeometryError::ScanHoleUnderCuff { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("mm under the cuff"), "{err}");
    assert!(s.check_cover((0.12, 0.18), (-1.2, 0.8)).is_ok());
    assert!(s.check_cover((0.2, 0.26), (1.0, 2.0)).is_ok());
}

#[test]
fn a_section_that_is_not_star_shaped_is_refused_with_its_place() {
    // a banana: an outline bent so far round that the axis through its ends' midpoint leaves it
    let n = 120;
    let rows: Vec<f64> = (0..=40).map(|j| 0.005 * j as f64).collect();
    let mut vertices = Vec::new();
    for &z in &rows {
        for i in 0..n {
            let tau = TAU * i as f64 / n as f64;
            // an annular sector from −100° to 100°, radii 40 and 60 mm, around (−30 mm, 0)
            let (ang, rad) = (1.745 * tau.sin(), 0.05 + 0.01 * tau.cos());
            vertices.push(Vec3::new(rad * ang.cos() - 0.03, rad * ang.sin(), z));
        }
    }
    let at = |i: usize, j: usize| (j * n + i % n) as u32;
    let mut triangles = Vec::new();
    for j in 0..rows.len() - 1 {
        for i in 0..n {
            triangles.push([at(i, j), at(i + 1, j), at(i + 1, j + 1)]);
            triangles.push([at(i, j), at(i + 1, j + 1), at(i, j + 1)]);
        }
    }
    let scan = prepared(&ScanMesh {
        vertices,
        triangles,
    });
    let axis = Axis::Landmarks {
        distal: Vec3::zeros(),
        proximal: Vec3::new(0.0, 0.0, 0.2),
    };
    let frame = SegmentFrame::fit(&scan, axis, Vec3::x()).expect("frame");
    let err = ScanLimb::from_scan(
        &scan,
        &frame,
        (0.05, 0.15),
        ZOrigin::Height(0.0),
        false,
        Resolution::default(),
    )
    .expect_err("not star-shaped");
    assert!(
        matches!(err, GeometryError::ScanNotStarShaped { .. }),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(text.contains("height 50.0 mm"), "{text}");
}

#[test]
fn rows_over_span_the_limb_and_its_overhang_evenly() {
    // rounding of sums of a few lengths of order 0.1 m
    const ROUNDING_M: f64 = 1e-15;
    let rows = cuff_geometry::limb::tessellate::rows_over(0.3, 0.02, 35);
    assert_eq!(rows.len(), 35);
    assert_eq!(rows[0], -0.02);
    assert!((rows[34] - 0.32).abs() <= ROUNDING_M);
    let steps: Vec<f64> = rows.windows(2).map(|w| w[1] - w[0]).collect();
    assert!(steps.iter().all(|d| (d - 0.01).abs() <= ROUNDING_M));
}
