//! The segment frame of a scanned limb: a synthetic tapered elliptic cylinder in random rigid
//! poses, the shipped OpenLimbTT mean limb against the frame its README gives, landmarks, crops
//! and each error.

mod common;
use common::octahedron;
use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::{
    self, Axis, LengthUnit, MeshFormat, PreparedScan, ScanMesh, SegmentFrame,
};
use cuff_geometry::GeometryError;
use nalgebra::{Rotation3, Unit};
use proptest::prelude::*;

/// Millimetres per metre, for readable assertions.
const MM: f64 = 1e3;
/// How close the fitted axis of the synthetic limb must be (degrees).
const AXIS_TOL_DEG: f64 = 0.1;
/// How close the fitted origin of the synthetic limb must be (m): 0.1 mm.
const ORIGIN_TOL_M: f64 = 1e-4;
/// How far the OpenLimb mean limb's fitted axis may lie from the file's `z` (degrees).
const OPENLIMB_TILT_DEG: f64 = 8.0;
/// Length of the synthetic limb (m).
const LENGTH_M: f64 = 0.3;

/// An open tapered elliptic tube along local `z` from 0 to [`LENGTH_M`], outward
/// counter-clockwise, semi-axes growing linearly from (40, 30) mm at `z = 0` (distal, narrower)
/// to (60, 45) mm; placed by `place` (a rigid motion).
fn tapered_tube(place: impl Fn(Vec3) -> Vec3) -> ScanMesh {
    let (n_around, n_along) = (64usize, 40usize);
    let mut vertices = Vec::with_capacity(n_around * (n_along + 1));
    for k in 0..=n_along {
        let t = k as f64 / n_along as f64;
        let (a, b) = (0.04 + 0.02 * t, 0.03 + 0.015 * t);
        for j in 0..n_around {
            let th = std::f64::consts::TAU * j as f64 / n_around as f64;
            vertices.push(place(Vec3::new(a * th.cos(), b * th.sin(), LENGTH_M * t)));
        }
    }
    let id = |k: usize, j: usize| (k * n_around + j % n_around) as u32;
    let mut triangles = Vec::new();
    for k in 0..n_along {
        for j in 0..n_around {
            triangles.push([id(k, j), id(k, j + 1), id(k + 1, j + 1)]);
            triangles.push([id(k, j), id(k + 1, j + 1), id(k + 1, j)]);
        }
    }
    ScanMesh {
        vertices,
        triangles,
    }
}

fn prepared(mesh: &ScanMesh) -> PreparedScan {
    mesh::prepare(mesh, MeshFormat::Stl).expect("prepares")
}

/// The angle between two directions (degrees).
fn angle_deg(a: Vec3, b: Vec3) -> f64 {
    a.angle(&b).to_degrees()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn a_tapered_tube_in_any_pose_gives_back_its_axis_origin_and_anterior(
        axis in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        angle in 0.0f64..std::f64::consts::TAU,
        shift in (-0.5f64..0.5, -0.5f64..0.5, -0.5f64..0.5),
        lean in -0.8f64..0.8,
    ) {
        let axis = Vec3::new(axis.0, axis.1, axis.2);
        prop_assume!(axis.norm() > 0.1);
        let rotation = Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
        let shift = Vec3::new(shift.0, shift.1, shift.2);
        let place = |p: Vec3| rotation * p + shift;
        let scan = prepared(&tapered_tube(place));
        // anterior is local +x, given with a component along the axis that the fit removes
        let anterior = rotation * Vec3::new(1.0, 0.0, lean);
        let frame = SegmentFrame::fit(&scan, Axis::Auto, anterior).expect("a frame");
        let (x, y, z) = (rotation * Vec3::x(), rotation * Vec3::y(), rotation * Vec3::z());
        prop_assert!(angle_deg(frame.z, z) < AXIS_TOL_DEG, "z {:?} against {:?}", frame.z, z);
        prop_assert!(angle_deg(frame.x, x) < AXIS_TOL_DEG, "x {:?} against {:?}", frame.x, x);
        prop_assert!(angle_deg(frame.y, y) < AXIS_TOL_DEG);
        prop_assert!((frame.origin - shift).norm() < ORIGIN_TOL_M, "origin {:?}", frame.origin - shift);
        // orthonormal and right-handed
        prop_assert!((frame.x.cross(&frame.y) - frame.z).norm() < 1e-12);
        prop_assert!(frame.x.dot(&frame.z).abs() < 1e-12);
        let p = Vec3::new(0.01, -0.02, 0.15);
        prop_assert!((frame.to_local(frame.to_scan(p)) - p).norm() < 1e-12);
    }
}

#[test]
fn a_crop_keeps_the_skin_between_its_heights() {
    let scan = prepared(&tapered_tube(|p| p));
    let frame = SegmentFrame::fit(&scan, Axis::Auto, Vec3::x()).expect("a frame");
    // rings are 7.5 mm tall with 128 triangles each: 105–210 mm keeps rings 14 to 27
    let kept = frame.crop(&scan, 0.105, 0.21).expect("a crop");
    assert_eq!(kept.len(), 14 * 128);
    for &t in &kept {
        let c = scan.mesh.triangles[t as usize]
            .iter()
            .map(|&i| scan.mesh.vertices[i as usize])
            .sum::<Vec3>()
            / 3.0;
        let h = frame.to_local(c).z;
        assert!((0.105..=0.21).contains(&h), "height {h}");
    }
}

#[test]
fn an_empty_crop_names_the_skin_range() {
    let scan = prepared(&tapered_tube(|p| p));
    let frame = SegmentFrame::fit(&scan, Axis::Auto, Vec3::x()).expect("a frame");
    for (from, to) in [(0.4, 0.5), (-0.2, -0.1), (0.2, 0.1), (f64::NAN, 0.1)] {
        let err = frame.crop(&scan, from, to).expect_err("misses the skin");
        let GeometryError::CropEmpty {
            skin_from_m,
            skin_to_m,
            ..
        } = err
        else {
            panic!("{err:?}");
        };
        assert!(skin_from_m > 0.0 && skin_from_m < 0.01, "{skin_from_m}");
        assert!(
            skin_to_m < LENGTH_M && skin_to_m > LENGTH_M - 0.01,
            "{skin_to_m}"
        );
        assert!(err.to_string().contains("keeps none of the skin"), "{err}");
    }
}

#[test]
fn an_anterior_along_the_axis_is_an_error() {
    let scan = prepared(&tapered_tube(|p| p));
    // 3° off the axis, either way, and no direction at all
    let tilt = 3f64.to_radians();
    for anterior in [
        Vec3::new(tilt.sin(), 0.0, tilt.cos()),
        Vec3::new(0.0, tilt.sin(), -tilt.cos()),
        Vec3::zeros(),
        Vec3::new(f64::NAN, 0.0, 0.0),
    ] {
        let err = SegmentFrame::fit(&scan, Axis::Auto, anterior).expect_err("along the axis");
        assert!(
            matches!(err, GeometryError::AnteriorAlongAxis { .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("from the limb axis"), "{err}");
    }
    // 6° off is enough
    let anterior = Vec3::new(6f64.to_radians().sin(), 0.0, 6f64.to_radians().cos());
    let frame = SegmentFrame::fit(&scan, Axis::Auto, anterior).expect("a frame");
    assert!(angle_deg(frame.x, Vec3::x()) < AXIS_TOL_DEG);
}

#[test]
fn a_skin_without_an_axis_is_an_error() {
    // a closed octahedron is as wide as it is long
    let r = 0.05;
    let scan = prepared(&octahedron(r, Vec3::zeros()));
    let err = SegmentFrame::fit(&scan, Axis::Auto, Vec3::x()).expect_err("no axis");
    assert!(
        matches!(err, GeometryError::SkinDegenerate { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("Landmarks"), "{err}");
    // landmarks give it one
    let axis = Axis::Landmarks {
        distal: Vec3::new(0.0, 0.0, -r),
        proximal: Vec3::new(0.0, 0.0, r),
    };
    let frame = SegmentFrame::fit(&scan, axis, Vec3::x()).expect("a frame");
    assert_eq!(frame.z, Vec3::z());
}

#[test]
fn landmarks_closer_than_a_limb_segment_are_an_error() {
    let scan = prepared(&tapered_tube(|p| p));
    let axis = Axis::Landmarks {
        distal: Vec3::zeros(),
        proximal: Vec3::new(0.0, 0.0, 0.01),
    };
    let err = SegmentFrame::fit(&scan, axis, Vec3::x()).expect_err("too close");
    assert!(
        matches!(err, GeometryError::LandmarksTooClose { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("apart"), "{err}");
}

/// The shipped scan, read and prepared.
fn openlimb() -> PreparedScan {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl"
    );
    let bytes = std::fs::read(path).expect("the shipped OpenLimbTT mean limb");
    let raw = mesh::read_stl(&bytes, LengthUnit::Mm).expect("reads");
    mesh::prepare(&raw, MeshFormat::Stl).expect("prepares")
}

#[test]
fn openlimb_mean_limb_frame_is_the_one_its_readme_gives() {
    let scan = openlimb();
    let t0 = std::time::Instant::now();
    // its README: z along the limb, distal end at z ≈ −153 mm, anterior −y. Its section
    // centroids lean: they move ~19 mm toward −y from z = −127 to +37 mm (the shank leans
    // forward against the file's z, then the knee comes back), so the fitted axis is tilted by
    // ~6° about x; "a few degrees" is [`OPENLIMB_TILT_DEG`].
    let frame = SegmentFrame::fit(&scan, Axis::Auto, Vec3::new(0.0, -1.0, 0.0)).expect("a frame");
    eprintln!("OpenLimb frame fit: {:?}, {frame:?}", t0.elapsed());
    let tilt = angle_deg(frame.z, Vec3::z());
    eprintln!(
        "OpenLimb axis {tilt:.2}° from +z, origin {:?} mm",
        frame.origin * MM
    );
    assert!(
        tilt < OPENLIMB_TILT_DEG,
        "z {:?} is {tilt}° from +z",
        frame.z
    );
    assert!(
        frame.z.y < 0.0,
        "the axis leans anterior, as the centroids do"
    );
    let x_tilt = angle_deg(frame.x, -Vec3::y());
    assert!(
        x_tilt < OPENLIMB_TILT_DEG,
        "x {:?} is {x_tilt}° from -y",
        frame.x
    );
    assert!(
        (frame.origin.z * MM + 153.0).abs() < 5.0,
        "origin {:?} mm",
        frame.origin * MM
    );
    // the fitted axis runs inside the limb: the origin is within the distal cap's width of the
    // bounding box's middle
    let skin = scan.skin().expect("a skin");
    let mid = (skin.min_m + skin.max_m) / 2.0;
    assert!(
        ((frame.origin - mid).xy()).norm() * MM < 30.0,
        "origin {:?}",
        frame.origin * MM
    );

    // a landmark frame: exact
    let axis = Axis::Landmarks {
        distal: Vec3::new(0.0, 0.0, -0.153),
        proximal: Vec3::new(0.0, 0.0, 0.05),
    };
    let frame = SegmentFrame::fit(&scan, axis, Vec3::new(0.0, -1.0, 0.3)).expect("a frame");
    assert_eq!(frame.origin, Vec3::new(0.0, 0.0, -0.153));
    assert!((frame.z - Vec3::z()).norm() < 1e-15);
    assert!((frame.x + Vec3::y()).norm() < 1e-15);
    assert!(
        (frame.y - Vec3::x()).norm() < 1e-15,
        "y = z × x is medial, +x"
    );

    // a crop 50–150 mm up from the distal landmark keeps the shank, not the distal cap or knee
    let kept = frame.crop(&scan, 0.05, 0.15).expect("a crop");
    assert!(
        !kept.is_empty() && kept.len() < skin.triangles.len() / 2,
        "{}",
        kept.len()
    );
    let err = frame.crop(&scan, 0.4, 0.5).expect_err("above the limb");
    assert!(matches!(err, GeometryError::CropEmpty { .. }), "{err:?}");
}

#[test]
fn a_hole_in_the_skin_does_not_pull_the_axis() {
    let rotation = Rotation3::from_axis_angle(&Unit::new_normalize(Vec3::new(0.3, -1.0, 0.4)), 1.1);
    let shift = Vec3::new(0.12, -0.3, 0.05);
    let mut tube = tapered_tube(|p| rotation * p + shift);
    // a hole 8 rings tall (60 mm) and an eighth of the way round, on the +x side
    let around = 64;
    tube.triangles = tube
        .triangles
        .iter()
        .enumerate()
        .filter(|(i, _)| {
            let (ring, j) = (i / 2 / around, i / 2 % around);
            !((16..24).contains(&ring) && (j < 4 || j >= around - 4))
        })
        .map(|(_, t)| *t)
        .collect();
    let scan = prepared(&tube);
    assert_eq!(
        scan.skin().expect("a skin").boundaries.len(),
        3,
        "two ends and the hole"
    );
    let frame = SegmentFrame::fit(&scan, Axis::Auto, rotation * Vec3::x()).expect("a frame");
    let z = rotation * Vec3::z();
    eprintln!("axis with a hole: {:.4}°", angle_deg(frame.z, z));
    assert!(angle_deg(frame.z, z) < AXIS_TOL_DEG, "z {:?}", frame.z);
    assert!(
        (frame.origin - shift).norm() < ORIGIN_TOL_M,
        "origin {:?}",
        frame.origin - shift
    );
}
