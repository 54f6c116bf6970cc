//! A conforming cuff's free-form foam surface: on a circular limb it is the circular grid of
//! today; it lies at limb + standoff + relief; its nodes, edge points and mean radius; and on a
//! scan of a limb it is the surface on that limb.

use cuff_geometry::conforming::{ConformingSurface, Relief};
use cuff_geometry::cuff_grid::CuffSurface;
use cuff_geometry::limb::scan::{Resolution, ScanLimb, ZOrigin};
use cuff_geometry::limb::tessellate::{closed_mesh, columns_for_chord};
use cuff_geometry::limb::{LimbSurface, Station};
use cuff_geometry::math::{Vec2, Vec3};
use cuff_geometry::mesh::{self, Axis, MeshFormat, SegmentFrame};
use std::f64::consts::PI;
use std::sync::Arc;

/// Positions, normals, areas and arc coordinates agree to this (SI).
const PARITY_TOL: f64 = 1e-12;

fn station(z_m: f64, a_m: f64, b_m: f64) -> Station {
    Station { z_m, a_m, b_m }
}

fn circular(radius_m: f64) -> LimbSurface {
    LimbSurface::new(0.4, vec![station(0.0, radius_m, radius_m)]).expect("limb")
}

fn on(limb: LimbSurface, facing: f64, wrap: f64) -> ConformingSurface {
    ConformingSurface {
        limb,
        standoff_m: 0.0,
        reliefs: Vec::new(),
        rectification: Default::default(),
        facing_rad: facing,
        wrap_rad: wrap,
        z_centre_m: 0.2,
        width_m: 0.05,
    }
}

#[test]
fn on_a_circular_limb_without_standoff_or_relief_it_is_the_circular_grid() {
    let r = 0.05;
    for (facing, wrap, n_arc, n_axial) in [
        (PI, PI, 60, 8),
        (2.9, 2.0, 37, 5),
        (-0.4, 5.5, 101, 1),
        (0.0, 0.3, 8, 2),
    ] {
        let free = on(circular(r), facing, wrap);
        let arc = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: r,
            facing_rad: facing,
            wrap_rad: wrap,
            z_centre_m: 0.2,
            width_m: 0.05,
        };
        let (a, b) = (
            arc.grid(n_arc, n_axial).expect("arc"),
            free.grid(n_arc, n_axial).expect("free"),
        );
        assert_eq!(a.cells.len(), b.cells.len());
        for (x, y) in a.cells.iter().zip(&b.cells) {
            assert!((x.centre - y.centre).norm() <= PARITY_TOL);
            assert!((x.normal - y.normal).norm() <= PARITY_TOL);
            assert!((x.area_m2 - y.area_m2).abs() <= PARITY_TOL * x.area_m2);
            assert!((x.arc_m - y.arc_m).abs() <= PARITY_TOL);
            assert_eq!(x.axial_m, y.axial_m);
        }
        assert!((a.d_arc_m - b.d_arc_m).abs() <= PARITY_TOL);
        assert_eq!(a.d_axial_m, b.d_axial_m);
        // its cell edges along the arc are the arc grid's, d_arc apart about the centres
        assert!(a.arc_edges_m.is_empty());
        assert_eq!(b.arc_edges_m.len(), (n_arc + 1) * n_axial);
        for (j, edges) in b.arc_edges_m.chunks(n_arc + 1).enumerate() {
            for (i, e) in edges.iter().enumerate() {
                let want = a.cells[j * n_arc].arc_m + (i as f64 - 0.5) * a.d_arc_m;
                assert!((e - want).abs() <= PARITY_TOL, "edge {i}: {e} vs {want}");
            }
        }
        assert!((free.mean_radius_m() - r).abs() <= PARITY_TOL);
        let eq = free.equivalent_arc();
        assert!((eq.foam_radius_m - r).abs() <= PARITY_TOL && eq.centre_m == Vec2::zeros());
    }
}

#[test]
fn the_surface_lies_at_limb_plus_standoff_plus_relief() {
    let limb = LimbSurface::new(
        0.4,
        vec![station(0.0, 0.046, 0.038), station(0.4, 0.056, 0.044)],
    )
    .expect("limb");
    let mut s = on(limb.clone(), PI, 3.0);
    s.standoff_m = 0.0007;
    s.reliefs = vec![
        Relief {
            arc_rad: 0.3,
            axial_m: 0.01,
            radius_m: 0.012,
            depth_m: 0.002,
        },
        Relief {
            arc_rad: -0.5,
            axial_m: -0.005,
            radius_m: 0.02,
            depth_m: -0.001,
        },
    ];
    let g = s.grid(90, 20).expect("grid");
    let mut bumped = 0;
    for c in &g.cells {
        let theta = c.centre.y.atan2(c.centre.x);
        let relief = s.relief_at(theta, c.centre.z).r_m;
        bumped += usize::from(relief != 0.0);
        let want = limb.radius_at(theta, c.centre.z).r_m + s.standoff_m + relief;
        assert!((c.centre.xy().norm() - want).abs() <= PARITY_TOL);
        assert!(c.area_m2 > 0.0);
    }
    assert!(bumped > 20, "the reliefs cover cells: {bumped}");
    let total: f64 = g.cells.iter().map(|c| c.area_m2).sum();
    // the surface is longer than its equivalent arc's midline area only by its slopes
    let eq = s.equivalent_arc();
    assert!(
        (total / eq.area_m2() - 1.0).abs() < 0.05,
        "{total} {}",
        eq.area_m2()
    );
}

#[test]
fn nodes_span_the_edges_with_outward_normals_and_edge_points_are_pushed_out() {
    let r = 0.05;
    let s = on(circular(r), PI, PI);
    let n = s.nodes(12, 3).expect("nodes");
    assert_eq!((n.n_arc_nodes, n.n_axial_nodes), (13, 4));
    assert_eq!(n.points.len(), 13 * 4);
    let first = n.points[0];
    assert!(
        (first - Vec3::new(0.0, r, 0.175)).norm() < PARITY_TOL,
        "{first}"
    );
    for (p, d) in n.points.iter().zip(&n.normals_out) {
        assert!((d - Vec3::new(p.x, p.y, 0.0) / r).norm() < PARITY_TOL);
    }
    let (a, b) = s.edge_points(0.012).expect("edges");
    assert!((a - Vec2::new(0.0, -0.062)).norm() < PARITY_TOL, "{a}");
    assert!((b - Vec2::new(0.0, 0.062)).norm() < PARITY_TOL, "{b}");
    assert!(s.nodes(0, 1).is_err());
}

/// On the scan of a limb (meshed to 0.02 mm chords), the conforming surface is the one on the
/// limb itself: to the scan's accuracy in position, normal and area (the scan's slopes carry its
/// facets' chord error over its ray spacing).
#[test]
fn on_a_scan_it_is_the_surface_on_the_scanned_limb() {
    let limb = LimbSurface::new(
        0.3,
        vec![
            station(0.0, 0.040, 0.034),
            station(0.15, 0.050, 0.044),
            station(0.3, 0.056, 0.048),
        ],
    )
    .expect("limb");
    let rows: Vec<f64> = (0..=150).map(|j| 0.002 * j as f64).collect();
    let m = closed_mesh(&limb, columns_for_chord(0.056, 2e-5), &rows);
    let scan = mesh::prepare(&m, MeshFormat::Stl).expect("prepares");
    let axis = Axis::Landmarks {
        distal: Vec3::zeros(),
        proximal: Vec3::new(0.0, 0.0, 0.3),
    };
    let frame = SegmentFrame::fit(&scan, axis, Vec3::x()).expect("frame");
    let scanned = ScanLimb::from_scan(
        &scan,
        &frame,
        (0.02, 0.28),
        ZOrigin::Height(0.0),
        false,
        Resolution::default(),
    )
    .expect("scan");
    let mut a = on(limb, PI, 3.0);
    a.z_centre_m = 0.075; // between stations: the analytic slope is constant there
    let mut b = a.clone();
    b.limb = LimbSurface::Scan(Arc::new(scanned));
    let (ga, gb) = (
        a.grid(60, 10).expect("analytic"),
        b.grid(60, 10).expect("scan"),
    );
    let (mut dp, mut dn, mut da) = (0.0f64, 0.0f64, 0.0f64);
    for (x, y) in ga.cells.iter().zip(&gb.cells) {
        dp = dp.max((x.centre - y.centre).norm());
        dn = dn.max((x.normal - y.normal).norm());
        da = da.max((x.area_m2 / y.area_m2 - 1.0).abs());
    }
    println!("scan vs analytic: position {dp:e} m, normal {dn:e}, area {da:e}");
    // a slope is known to about (chord error) / (ray spacing) = 2e-5 m / (0.05 m · 2π/256) ≈ 0.02
    assert!(dp < 5e-5 && dn < 3e-2 && da < 5e-3, "{dp} {dn} {da}");
}
