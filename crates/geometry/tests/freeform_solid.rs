//! Printable free-form solids (issue 13, item 4): closed solids between two offsets of a surface
//! patch, checked for closedness, winding, Euler characteristic and volume against the analytic
//! arc solid, an independent Jacobian integral and the STL file read back.

use cuff_geometry::freeform_solid::{
    cuff_solids, offset_solid, offset_volume_m3, polar_point_normal, SurfacePatch,
    MIN_TRIANGLE_AREA_M2,
};
use cuff_geometry::math::{Real, Vec2, Vec3};
use cuff_geometry::mesh::{prepare, read_stl, LengthUnit, MeshFormat};
use cuff_geometry::shell_mesh::{ArcSolid, TriMesh, DEFAULT_CHORD_TOLERANCE_M};
use cuff_geometry::GeometryError;
use proptest::prelude::*;
use std::f64::consts::PI;

/// The mesh volume must match its references to 0.5 % (issue 13).
const VOLUME_TOL: Real = 5e-3;
/// An STL stores `f32` millimetres (7 digits): the volume read back agrees to 1e-5.
const F32_VOLUME_TOL: Real = 1e-5;

/// Cuff of test 1: radius 58 mm, wrap 180° about the facing direction 30°, width 60 mm.
const R_FOAM_M: Real = 0.058;
const FOAM_M: Real = 0.008;
const SHELL_M: Real = 0.003;
const WIDTH_M: Real = 0.06;
const Z_CENTRE_M: Real = 0.12;
const FACING_RAD: Real = PI / 6.0;

fn rel(a: Real, b: Real) -> Real {
    (a - b).abs() / b.abs()
}

/// A circular-arc patch of radius `R_FOAM_M` about the `z` axis, `n_u × n_v` samples.
fn arc_patch(n_u: usize, n_v: usize) -> SurfacePatch {
    let theta = [FACING_RAD - PI / 2.0, FACING_RAD + PI / 2.0];
    let z = [Z_CENTRE_M - WIDTH_M / 2.0, Z_CENTRE_M + WIDTH_M / 2.0];
    SurfacePatch::from_params(theta, z, n_u, n_v, |t, z| {
        polar_point_normal(t, z, R_FOAM_M, 0.0, 0.0)
    })
    .expect("arc patch")
}

/// `r(θ, z) = 50 mm (1 + 0.15 cos 2θ + 0.05 sin(z / 30 mm))` and its derivatives.
fn freeform_radius(theta: Real, z: Real) -> [Real; 3] {
    let (r0, l) = (0.05, 0.03);
    [
        r0 * (1.0 + 0.15 * (2.0 * theta).cos() + 0.05 * (z / l).sin()),
        -r0 * 0.3 * (2.0 * theta).sin(),
        r0 * 0.05 * (z / l).cos() / l,
    ]
}

/// The free-form patch over `θ ∈ theta`, `z ∈ [20, 100] mm`.
fn freeform_patch(theta: [Real; 2], n_u: usize, n_v: usize) -> SurfacePatch {
    SurfacePatch::from_params(theta, [0.02, 0.10], n_u, n_v, |t, z| {
        let [r, r_t, r_z] = freeform_radius(t, z);
        polar_point_normal(t, z, r, r_t, r_z)
    })
    .expect("free-form patch")
}

/// Closed, oriented, genus 0, outward, no triangle under 1e-12 m²: panics with the reason.
fn assert_printable(mesh: &TriMesh, what: &str) {
    let top = mesh.topology();
    assert!(top.is_closed_and_oriented(), "{what}: {top:?}");
    assert_eq!(top.euler_characteristic(), 2, "{what}: {top:?}");
    assert!(top.signed_volume_m3 > 0.0, "{what}: inward ({top:?})");
    assert!(top.min_area_m2 >= 1e-12, "{what}: degenerate ({top:?})");
    // the library's own bound is that 1 µm²
    assert!(top.min_area_m2 >= MIN_TRIANGLE_AREA_M2, "{what}: {top:?}");
}

/// Test 1: the arc patch offset by (0, 8 mm) is the annular sector `W/2 (R₂² − R₁²) w`, to
/// 0.5 % and converging at second order in the arc step; it matches `ArcSolid`'s foam insert,
/// and the shell [8, 11] mm matches `ArcSolid`'s shell.
#[test]
fn circular_arc_patch_reproduces_the_annular_sector() {
    let exact = |r1: Real, r2: Real| 0.5 * PI * (r2 * r2 - r1 * r1) * WIDTH_M;
    let foam_exact = exact(R_FOAM_M, R_FOAM_M + FOAM_M);
    let mut previous = Real::INFINITY;
    for n_u in [32, 64, 128, 256, 512] {
        let patch = arc_patch(n_u, 4);
        let mesh = offset_solid(&patch, 0.0, FOAM_M).expect("foam");
        assert_printable(&mesh, "arc foam");
        let err = rel(mesh.signed_volume(), foam_exact);
        let integral = offset_volume_m3(&patch, 0.0, FOAM_M).expect("integral");
        eprintln!(
            "n_u {n_u}: mesh {err:.3e}, integral {:.3e}",
            rel(integral, foam_exact)
        );
        assert!(err <= VOLUME_TOL, "n_u {n_u}: {err:e}");
        assert!(rel(integral, foam_exact) <= VOLUME_TOL);
        // second order: halving the step divides the error by about 4
        assert!(
            err < 0.3 * previous,
            "n_u {n_u}: {err:e} after {previous:e}"
        );
        previous = err;
    }
    assert!(previous < 1e-5, "{previous:e}");

    let surface = cuff_geometry::cuff_grid::CuffSurface {
        centre_m: Vec2::zeros(),
        foam_radius_m: R_FOAM_M,
        facing_rad: FACING_RAD,
        wrap_rad: PI,
        z_centre_m: Z_CENTRE_M,
        width_m: WIDTH_M,
    };
    let r_shell = R_FOAM_M + FOAM_M;
    let arc_foam = ArcSolid::foam(&surface, r_shell).expect("arc foam");
    let arc_shell = ArcSolid::shell(&surface, r_shell, SHELL_M, 0.0).expect("arc shell");
    let solids = cuff_solids(&arc_patch(256, 4), FOAM_M, SHELL_M).expect("solids");
    for (free, arc, what) in [
        (&solids.foam, arc_foam, "foam"),
        (&solids.shell, arc_shell, "shell"),
    ] {
        assert_printable(free, what);
        let arc_mesh = arc.mesh(DEFAULT_CHORD_TOLERANCE_M).expect("arc mesh");
        let (v, v_arc) = (free.signed_volume(), arc.analytic_volume_m3());
        eprintln!(
            "{what}: free-form {:.3e} from analytic, arc mesh {:.3e}",
            rel(v, v_arc),
            rel(arc_mesh.signed_volume(), v_arc)
        );
        assert!(rel(v, v_arc) <= 1e-4, "{what}: {v} vs {v_arc}");
        // the arc mesh's chords lose up to 2e-4 at the default tolerance (shell_mesh docs)
        assert!(rel(v, arc_mesh.signed_volume()) <= 5e-4);
    }
}

/// Test 2: a free-form (ellipse-like, axially undulating) patch gives printable foam and shell
/// solids whose mesh volume matches the Jacobian integral to 0.5 %, whichever way the patch
/// runs around the arc.
#[test]
fn freeform_patch_gives_closed_outward_solids_with_the_integrated_volume() {
    let forward = [-100f64.to_radians(), 100f64.to_radians()];
    let backward = [forward[1], forward[0]];
    let mut volumes = Vec::new();
    for theta in [forward, backward] {
        let patch = freeform_patch(theta, 240, 60);
        let solids = cuff_solids(&patch, FOAM_M, SHELL_M).expect("solids");
        for (mesh, (t_i, t_o), what) in [
            (&solids.foam, (0.0, FOAM_M), "foam"),
            (&solids.shell, (FOAM_M, FOAM_M + SHELL_M), "shell"),
        ] {
            assert_printable(mesh, what);
            let top = mesh.topology();
            assert_eq!(top.signed_volume_m3, mesh.signed_volume().abs());
            assert_eq!(top.vertices, 2 * 240 * 60);
            assert_eq!(top.triangles, 4 * (240 * 60 - 1));
            let integral = offset_volume_m3(&patch, t_i, t_o).expect("integral");
            let err = rel(mesh.signed_volume(), integral);
            eprintln!("free-form {what}: mesh vs integral {err:.3e}");
            assert!(err <= VOLUME_TOL, "{what}: {err:e}");
            volumes.push(mesh.signed_volume());
        }
    }
    // reversing the arc reverses the sense, not the solid
    assert!(rel(volumes[2], volumes[0]) < 1e-12);
    assert!(rel(volumes[3], volumes[1]) < 1e-12);
}

/// A flat rectangle with a constant normal: both volumes are exactly area × thickness.
#[test]
fn flat_patch_volume_is_exact() {
    let (a, b) = (0.03, 0.05);
    let patch = SurfacePatch::from_fn(7, 5, |u, v| {
        let p = Vec3::new(a * u as Real / 6.0, 0.01, b * v as Real / 4.0);
        (p, -Vec3::y())
    })
    .expect("flat");
    let mesh = offset_solid(&patch, 0.002, 0.005).expect("slab");
    assert_printable(&mesh, "slab");
    let exact = a * b * 0.003;
    assert!(rel(mesh.signed_volume(), exact) < 1e-12);
    let integral = offset_volume_m3(&patch, 0.002, 0.005).expect("integral");
    assert!(rel(integral, exact) < 1e-12);
}

/// Test 3: the STL in millimetres reads back with the same triangles and volume (mm³), and
/// welds into one closed body without flips, holes or degenerate triangles.
#[test]
fn stl_round_trip_keeps_triangles_and_volume() {
    let patch = freeform_patch([-1.5, 1.8], 120, 30);
    let solids = cuff_solids(&patch, FOAM_M, SHELL_M).expect("solids");
    for mesh in [&solids.foam, &solids.shell] {
        let bytes = mesh.to_stl_bytes_mm().expect("stl");
        let back = read_stl(&bytes, LengthUnit::Mm).expect("read");
        assert_eq!(back.triangles.len(), mesh.triangles().len());
        let to_mm = |p: Vec3| p * 1e3;
        let volume_mm3: Real = back
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| to_mm(back.vertices[i as usize]));
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum();
        let expected_mm3 = mesh.signed_volume() * 1e9;
        assert!(
            rel(volume_mm3, expected_mm3) < F32_VOLUME_TOL,
            "{volume_mm3} vs {expected_mm3} mm³"
        );
        let prepared = prepare(&back, MeshFormat::Stl).expect("prepare");
        assert_eq!(prepared.bodies.len(), 1);
        let body = &prepared.bodies[0];
        assert_eq!((body.flipped, body.non_manifold_edges), (0, 0));
        assert!(body.boundaries.is_empty(), "{:?}", body.boundaries);
        assert_eq!(prepared.report.welded_vertices, mesh.vertices().len());
        assert_eq!(prepared.report.degenerates + prepared.report.duplicates, 0);
    }
}

/// A 50 mm circle with a groove of depth `d` and angular half-width `σ` at `θ = 0`:
/// `r = R − d exp(−(θ/σ)²)`, constant along `z`.
fn grooved_patch(n_u: usize) -> (SurfacePatch, Real) {
    let (r0, d, sigma) = (0.05, 0.003, 0.04);
    let patch = SurfacePatch::from_params([-0.5, 0.5], [0.0, 0.04], n_u, 5, |t, z| {
        let g = d * (-(t / sigma).powi(2)).exp();
        polar_point_normal(t, z, r0 - g, 2.0 * t / (sigma * sigma) * g, 0.0)
    })
    .expect("grooved patch");
    // radius of curvature at the groove's bottom (r' = 0): ρ = r² / (r'' − r), r'' = 2d/σ²
    let r = r0 - d;
    (patch, r * r / (2.0 * d / (sigma * sigma) - r))
}

/// Test 4a: an offset beyond the groove's radius of curvature folds, and the error names the
/// quad at the groove and the offset where the fold starts; a thinner layer is fine.
#[test]
fn folding_offset_is_an_error_naming_the_place() {
    // 801 samples over 1 rad: the groove's half-width σ = 0.04 rad spans 32 steps, so a quad's
    // mean curvature is within 2 % of the peak at the bottom (ρ grows by 30 % at σ/8)
    let n_u = 801;
    let (patch, rho) = grooved_patch(n_u);
    let err = offset_solid(&patch, 0.0, FOAM_M).expect_err("folds");
    let GeometryError::OffsetFolds {
        u,
        v,
        fold_m,
        outer_m,
        ..
    } = err
    else {
        panic!("not a fold: {err}");
    };
    eprintln!("groove ρ = {rho:e} m: folds at u = {u}, v = {v}, from {fold_m:e} m");
    // the groove's bottom is sample 400 (θ = 0): the quad at it is 399 or 400
    assert!((399..=400).contains(&u), "u = {u}");
    assert_eq!(outer_m, FOAM_M);
    assert!(rel(fold_m, rho) < 0.02, "fold at {fold_m}, ρ = {rho}");
    let message = err.to_string();
    assert!(message.contains(&format!("u = {u}..")), "{message}");
    assert!(message.contains("0.008"), "{message}");
    assert!(matches!(
        cuff_solids(&patch, 0.5 * rho, SHELL_M),
        Err(GeometryError::OffsetFolds { .. })
    ));
    let thin = offset_solid(&patch, 0.0, 0.5 * rho).expect("under ρ");
    assert_printable(&thin, "thin layer in the groove");
}

/// Test 4b: bad patch sizes, non-finite samples, non-unit or flipped normals and bad offsets
/// are their own errors; nothing panics.
#[test]
fn bad_patches_and_offsets_are_errors() {
    let flat = |u: usize, v: usize| {
        (
            Vec3::new(0.01 * u as Real, 0.0, 0.01 * v as Real),
            Vec3::y(),
        )
    };
    let flat_patch = |n_u, n_v| SurfacePatch::from_fn(n_u, n_v, flat);
    // flat's u × v = x × z = −y: the sense is −1, which is fine
    assert!(flat_patch(3, 3).is_ok());
    for (n_u, n_v) in [(1, 5), (5, 1), (0, 0)] {
        assert_eq!(
            flat_patch(n_u, n_v),
            Err(GeometryError::PatchSamples { n_u, n_v })
        );
    }
    for (n_u, n_v) in [(1 << 12, 1 << 11), (usize::MAX, 2)] {
        assert!(matches!(
            flat_patch(n_u, n_v),
            Err(GeometryError::PatchTooLarge { .. })
        ));
    }
    let (points, normals): (Vec<Vec3>, Vec<Vec3>) =
        (0..3).flat_map(|v| (0..4).map(move |u| flat(u, v))).unzip();
    let with = |k: usize, p: Option<Vec3>, n: Option<Vec3>| {
        let (mut ps, mut ns) = (points.clone(), normals.clone());
        ps[k] = p.unwrap_or(ps[k]);
        ns[k] = n.unwrap_or(ns[k]);
        SurfacePatch::new(4, 3, ps, ns)
    };
    assert!(with(0, None, None).is_ok());
    assert_eq!(
        SurfacePatch::new(4, 3, points[..11].to_vec(), normals.clone()),
        Err(GeometryError::PatchLength {
            what: "points",
            len: 11,
            n_u: 4,
            n_v: 3
        })
    );
    let nan = Vec3::new(0.0, Real::NAN, 0.0);
    let (u, v) = (2, 1);
    let k = u + 4 * v;
    assert_eq!(
        with(k, Some(nan), None),
        Err(GeometryError::PatchNotFinite {
            what: "point",
            u,
            v
        })
    );
    assert_eq!(
        with(k, None, Some(nan)),
        Err(GeometryError::PatchNotFinite {
            what: "normal",
            u,
            v
        })
    );
    assert!(matches!(
        with(k, None, Some(1.01 * Vec3::y())),
        Err(GeometryError::PatchNormalNotUnit { u: 2, v: 1, .. })
    ));
    // one normal flipped: the quads at it are turned over; the first is (1, 0)
    assert_eq!(
        with(k, None, Some(-Vec3::y())),
        Err(GeometryError::PatchDegenerate { u: 1, v: 0 })
    );
    // two samples on top of each other
    assert!(matches!(
        with(1, Some(points[0]), None),
        Err(GeometryError::PatchDegenerate { u: 0, v: 0 })
    ));
    // a polar field at r = 0 has no normal
    assert!(matches!(
        SurfacePatch::from_params([0.0, 1.0], [0.0, 0.1], 3, 3, |t, z| {
            polar_point_normal(t, z, 0.0, 0.0, 0.0)
        }),
        Err(GeometryError::PatchNotFinite { what: "normal", .. })
    ));
    assert!(matches!(
        SurfacePatch::from_params([0.0, Real::NAN], [0.0, 0.1], 3, 3, |t, z| {
            polar_point_normal(t, z, 0.05, 0.0, 0.0)
        }),
        Err(GeometryError::NotFinite { .. })
    ));
    let patch = flat_patch(4, 3).expect("flat");
    for (t_i, t_o) in [
        (-0.001, 0.002),
        (0.002, 0.002),
        (0.003, 0.002),
        (0.0, 5e-7),
        (0.0, Real::NAN),
        (Real::INFINITY, Real::INFINITY),
    ] {
        assert!(matches!(
            offset_solid(&patch, t_i, t_o),
            Err(GeometryError::OffsetOrder { .. })
        ));
        assert!(offset_volume_m3(&patch, t_i, t_o).is_err());
    }
    assert!(cuff_solids(&patch, 0.005, -0.001).is_err());
    assert!(cuff_solids(&patch, 0.0, 0.003).is_err());
}

/// A side wall under the smallest printable area: samples 1.5 µm apart around the arc and a
/// layer 1 µm thick make wall triangles of 0.75 µm².
#[test]
fn degenerate_side_wall_is_an_error() {
    let patch = SurfacePatch::from_fn(3, 2, |u, v| {
        let p = Vec3::new(1.5e-6 * u as Real, 0.0, 0.01 * v as Real);
        (p, -Vec3::y())
    })
    .expect("narrow patch");
    assert!(matches!(
        offset_solid(&patch, 0.0, 1e-6),
        Err(GeometryError::SideWallDegenerate { v: 0, .. })
    ));
    assert!(offset_solid(&patch, 0.0, 1e-3).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Any smooth polar patch `r = R (1 + a cos(kθ + φ) + b sin(z / L))`, either way round, with
    /// any layer: a printable solid whose volume is the integral's to 0.5 %, or a fold error.
    #[test]
    fn any_smooth_patch_is_printable_or_a_fold_error(
        r0 in 0.03f64..0.08,
        a in 0.0f64..0.2,
        k in 1u32..4,
        phase in 0.0f64..std::f64::consts::TAU,
        b in 0.0f64..0.1,
        wrap_deg in 30.0f64..300.0,
        reversed: bool,
        t_i in 0.0f64..0.01,
        thickness in 0.001f64..0.01,
    ) {
        let (kf, l) = (Real::from(k), 0.03);
        let half = 0.5 * wrap_deg.to_radians();
        let theta = if reversed { [half, -half] } else { [-half, half] };
        let patch = SurfacePatch::from_params(theta, [0.0, 0.05], 200, 12, |t, z| {
            let r = r0 * (1.0 + a * (kf * t + phase).cos() + b * (z / l).sin());
            let r_t = -r0 * a * kf * (kf * t + phase).sin();
            let r_z = r0 * b * (z / l).cos() / l;
            polar_point_normal(t, z, r, r_t, r_z)
        })
        .expect("a smooth patch");
        match offset_solid(&patch, t_i, t_i + thickness) {
            Ok(mesh) => {
                assert_printable(&mesh, "random patch");
                let integral = offset_volume_m3(&patch, t_i, t_i + thickness).expect("integral");
                prop_assert!(rel(mesh.signed_volume(), integral) <= VOLUME_TOL);
            }
            Err(e) => prop_assert!(
                matches!(e, GeometryError::OffsetFolds { .. }),
                "{e}"
            ),
        }
    }
}
