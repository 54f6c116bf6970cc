//! Bones in the limb: the tissue thickness from a skin point to the nearest bone against an
//! independent ray–circle computation, interpolation of a bone's sections, and bad bones.

use cuff_geometry::limb::bones::{tissue_thickness_m, Bone, BoneMesh, BoneSection, BoneShape};
use cuff_geometry::math::{Vec2, Vec3};
use cuff_geometry::GeometryError;
use std::f64::consts::TAU;

fn circle(z: f64, c: (f64, f64), r: f64) -> BoneSection {
    BoneSection {
        z_m: z,
        centre_m: Vec2::new(c.0, c.1),
        a_m: r,
        b_m: r,
    }
}

/// Distance from `p` along unit `d` to a circle (centre `c`, radius `r`) by the chord
/// geometry: `t = (c − p)·d − √(r² − |(c − p) − ((c − p)·d) d|²)`.
fn ray_circle(p: Vec2, d: Vec2, c: Vec2, r: f64) -> Option<f64> {
    let w = c - p;
    let along = w.dot(&d);
    let perp2 = (w - d * along).norm_squared();
    (perp2 <= r * r && along > 0.0).then(|| along - (r * r - perp2).sqrt())
}

#[test]
fn tissue_thickness_is_the_distance_to_the_nearest_bone() {
    // the shank of the tissue issue: skin radius 50 mm, a tibia of radius 12 mm 25 mm to the
    // front, and a fibula of 7 mm behind and to the side
    let tibia = Bone::new("tibia", vec![circle(0.0, (0.025, 0.0), 0.012)]).expect("bone");
    let fibula = Bone::new("fibula", vec![circle(0.0, (-0.01, -0.03), 0.007)]).expect("bone");
    let bones = [BoneShape::Sections(tibia), BoneShape::Sections(fibula)];
    let (mut worst, mut hits) = (0.0f64, 0);
    for k in 0..720 {
        let th = TAU * k as f64 / 720.0;
        let skin = Vec3::new(0.05 * th.cos(), 0.05 * th.sin(), 0.1);
        // rays from the skin toward the axis and 15° off it
        for tilt in [0.0, 0.26] {
            let d = Vec2::new(-(th + tilt).cos(), -(th + tilt).sin());
            let got = tissue_thickness_m(&bones, &skin, d);
            let p = skin.xy();
            let want = [(0.025, 0.0, 0.012), (-0.01, -0.03, 0.007)]
                .iter()
                .filter_map(|&(cx, cy, r)| ray_circle(p, d, Vec2::new(cx, cy), r))
                .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.min(t))));
            match (got, want) {
                (Some(a), Some(b)) => {
                    worst = worst.max((a - b).abs());
                    hits += 1;
                }
                (None, None) => {}
                other => panic!("at θ = {th}, tilt {tilt}: {other:?}"),
            }
        }
    }
    assert!(hits > 200, "{hits}");
    assert!(worst < 1e-12, "{worst}");
    // straight in over the tibia: 50 − 25 − 12 = 13 mm
    let t =
        tissue_thickness_m(&bones, &Vec3::new(0.05, 0.0, 0.1), Vec2::new(-1.0, 0.0)).expect("hits");
    assert!((t - 0.013).abs() < 1e-15, "{t}");
}

#[test]
fn a_bone_interpolates_its_sections_and_refuses_bad_ones() {
    let b = Bone::new(
        "tibia",
        vec![
            circle(0.0, (0.02, 0.0), 0.01),
            circle(0.2, (0.03, 0.01), 0.014),
        ],
    )
    .expect("bone");
    let s = b.section_at(0.05);
    assert!(
        (s.centre_m - Vec2::new(0.0225, 0.0025)).norm() < 1e-15 && (s.a_m - 0.011).abs() < 1e-15
    );
    assert_eq!(b.section_at(-1.0).a_m, 0.01);
    assert_eq!(b.section_at(9.0).a_m, 0.014);
    assert_eq!(b.section_at(f64::NAN).a_m, 0.01);
    assert!(matches!(
        Bone::new("x", vec![]),
        Err(GeometryError::NoStations)
    ));
    assert!(Bone::new("x", vec![circle(0.0, (0.0, 0.0), -0.01)]).is_err());
    assert!(Bone::new(
        "x",
        vec![circle(0.1, (0.0, 0.0), 0.01), circle(0.1, (0.0, 0.0), 0.01)]
    )
    .is_err());
    assert!(Bone::new("x", vec![circle(0.0, (f64::NAN, 0.0), 0.01)]).is_err());
}

#[test]
fn a_meshed_bone_gives_the_thickness_of_its_sections() {
    use cuff_geometry::limb::tessellate::{closed_mesh, columns_for_chord};
    use cuff_geometry::limb::{LimbSurface, Station};
    // a round bone of radius 12 mm on the axis, meshed finely: from a skin point at 50 mm the
    // thickness is 38 mm less the chord's sagitta at most
    let st = |z: f64| Station {
        z_m: z,
        a_m: 0.012,
        b_m: 0.012,
    };
    let bone = LimbSurface::new(0.2, vec![st(0.0), st(0.2)]).expect("limb");
    let n = columns_for_chord(0.012, 1e-6);
    let rows: Vec<f64> = (0..=40).map(|j| 0.005 * j as f64).collect();
    let m = closed_mesh(&bone, n, &rows);
    let mesh = BoneShape::Mesh(BoneMesh::new("bone", &m.vertices, &m.triangles).expect("mesh"));
    for k in 0..36 {
        let th = TAU * k as f64 / 36.0 + 0.01;
        let p = Vec3::new(0.05 * th.cos(), 0.05 * th.sin(), 0.1);
        let t = tissue_thickness_m(
            std::slice::from_ref(&mesh),
            &p,
            Vec2::new(-th.cos(), -th.sin()),
        )
        .expect("hits");
        assert!((t - 0.038).abs() <= 1.1e-6, "{t} at {th}");
    }
    assert_eq!(mesh.name(), "bone");
}
