//! The limb's skin as a closed triangle mesh, for pictures and viewers: the geometry crate's
//! [`closed_mesh`] (a polar `(θ, z)` grid closed by fans to the axis, wound outward), with each
//! vertex's `(θ, z)` kept for the pressure lookup (module docs of [`super`]).

use cuff_geometry::limb::tessellate::closed_mesh;
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::Vec3;
use std::f64::consts::TAU;

/// Vertices around the limb (2° apart).
pub(crate) const N_THETA: usize = 180;
/// The largest axial spacing of the vertex rings (m), for a limb up to [`MAX_RINGS`] × this long.
pub(crate) const MAX_RING_SPACING_M: f64 = 2e-3;
/// The most rings: a longer limb (scene validation accepts up to 10 m) gets rings further apart
/// rather than a mesh, a `.vtp` and a picture that grow with its length (1000 rings of 180
/// vertices: a 10 MB file).
pub(crate) const MAX_RINGS: usize = 1000;

/// A closed, outward-wound triangle mesh of the skin in the limb frame (m).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LimbMesh {
    /// Vertex positions (m, limb frame): `n_rings × n_theta` ring vertices (index
    /// `j · n_theta + i`), then the distal and the proximal axis point.
    pub(crate) vertices_m: Vec<Vec3>,
    /// Per vertex: its polar angle about the axis (rad, in `[0, 2π)`) and height (m); the axis
    /// points have angle 0.
    pub(crate) theta_z: Vec<(f64, f64)>,
    /// Triangles as vertex indices, counter-clockwise seen from outside.
    pub(crate) triangles: Vec<[u32; 3]>,
    /// Vertices around the limb.
    pub(crate) n_theta: usize,
    /// Rings along the axis.
    pub(crate) n_rings: usize,
}

impl LimbMesh {
    /// The mesh of `limb` with [`N_THETA`] vertices round and rings at most
    /// [`MAX_RING_SPACING_M`] apart.
    pub(crate) fn of_limb(limb: &LimbSurface) -> LimbMesh {
        Self::with_resolution(limb, N_THETA, MAX_RING_SPACING_M)
    }

    /// The mesh with `n_theta` (≥ 3) vertices round and rings at most `max_spacing_m` apart
    /// (and at most [`MAX_RINGS`] of them), over the limb's whole axial span.
    pub(crate) fn with_resolution(
        limb: &LimbSurface,
        n_theta: usize,
        max_spacing_m: f64,
    ) -> LimbMesh {
        let n_theta = n_theta.max(3);
        let (z_lo, z_hi) = limb.z_range_m();
        // at least one interval; the limb's span is validated (≥ 1 µm, ≤ 10 m)
        let n_intervals = ((z_hi - z_lo) / max_spacing_m)
            .ceil()
            .clamp(1.0, (MAX_RINGS - 1) as f64) as usize;
        let rows_m: Vec<f64> = (0..=n_intervals)
            .map(|j| z_lo + (z_hi - z_lo) * j as f64 / n_intervals as f64)
            .collect();
        let mesh = closed_mesh(limb, n_theta, &rows_m);
        // the vertices' (θ, z) in `closed_mesh`'s order: row-major rings, then the two axis points
        let mut theta_z: Vec<(f64, f64)> = rows_m
            .iter()
            .flat_map(|&z| (0..n_theta).map(move |i| (TAU * i as f64 / n_theta as f64, z)))
            .collect();
        theta_z.push((0.0, z_lo));
        theta_z.push((0.0, z_hi));
        debug_assert_eq!(theta_z.len(), mesh.vertices.len());
        LimbMesh {
            vertices_m: mesh.vertices,
            theta_z,
            triangles: mesh.triangles,
            n_theta,
            n_rings: rows_m.len(),
        }
    }

    /// The number of vertices on the skin (the rings), before the two axis points.
    pub(crate) fn ring_vertices(&self) -> usize {
        self.n_rings * self.n_theta
    }

    /// Triangle `t`'s three corners (m).
    pub(crate) fn corners(&self, t: &[u32; 3]) -> [Vec3; 3] {
        // indices come from `closed_mesh`, which only names vertices of this mesh
        t.map(|k| self.vertices_m[k as usize])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuff_geometry::limb::Station;
    use std::collections::HashMap;

    fn cylinder(r_m: f64, length_m: f64) -> LimbSurface {
        LimbSurface::new(
            length_m,
            vec![Station {
                z_m: 0.0,
                a_m: r_m,
                b_m: r_m,
            }],
        )
        .expect("a valid limb")
    }

    /// Signed volume `Σ (a · (b × c)) / 6` of a closed mesh (positive when wound outward).
    fn signed_volume_m3(mesh: &LimbMesh) -> f64 {
        mesh.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = mesh.corners(t);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn every_edge_is_shared_by_two_triangles_in_opposite_directions() {
        let mesh = LimbMesh::with_resolution(&cylinder(0.05, 0.3), 36, 0.01);
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for t in &mesh.triangles {
            for k in 0..3 {
                *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "edge {a}->{b} used {n} times in one direction");
            assert_eq!(directed.get(&(b, a)), Some(&1), "edge {a}->{b} has no twin");
        }
        // Euler: V − E + F = 2 for a closed surface of genus 0
        let (v, e, f) = (
            mesh.vertices_m.len() as i64,
            directed.len() as i64 / 2,
            mesh.triangles.len() as i64,
        );
        assert_eq!(v - e + f, 2);
    }

    #[test]
    fn a_cylinder_mesh_is_outward_with_the_cylinder_volume() {
        let (r, l) = (0.05, 0.3);
        let mesh = LimbMesh::of_limb(&cylinder(r, l));
        let v = signed_volume_m3(&mesh);
        let exact = std::f64::consts::PI * r * r * l;
        // the inscribed 180-gon holds sin(2π/n) n / 2π ≈ 1 − 2·10⁻⁴ of the circle's area
        let rel = (v - exact) / exact;
        assert!(
            v > 0.0 && rel.abs() < 0.01,
            "volume {v:e} vs πr²L {exact:e}"
        );
        assert!(
            rel.abs() < 3e-4,
            "polygon error larger than expected: {rel:e}"
        );
    }

    #[test]
    fn theta_z_matches_the_vertices() {
        let mesh = LimbMesh::with_resolution(&cylinder(0.05, 0.3), 36, 0.01);
        for (p, &(theta, z)) in mesh
            .vertices_m
            .iter()
            .zip(&mesh.theta_z)
            .take(mesh.ring_vertices())
        {
            assert!((p.z - z).abs() < 1e-15);
            assert!((p.y.atan2(p.x).rem_euclid(TAU) - theta).abs() < 1e-9 || theta == 0.0);
        }
        let axis = &mesh.vertices_m[mesh.ring_vertices()..];
        assert_eq!(axis.len(), 2);
        assert!(axis.iter().all(|p| p.xy().norm() == 0.0));
    }

    /// `½ ∫∫ r(θ, z)² dθ dz` by the midpoint rule on an `n × n` grid: the volume inside a
    /// polar height field.
    fn polar_volume_m3(limb: &LimbSurface, n: usize) -> f64 {
        let (z0, z1) = limb.z_range_m();
        let (dth, dz) = (TAU / n as f64, (z1 - z0) / n as f64);
        let mut v = 0.0;
        for j in 0..n {
            for i in 0..n {
                let (th, z) = ((i as f64 + 0.5) * dth, z0 + (j as f64 + 0.5) * dz);
                v += 0.5 * limb.radius_at(th, z).r_m.powi(2) * dth * dz;
            }
        }
        v
    }

    #[test]
    fn the_shipped_scan_meshes_closed_and_outward_with_its_volume() {
        use cuff_geometry::limb::scan::{Resolution, ScanLimb, ZOrigin};
        use cuff_geometry::mesh::{self, Axis, LengthUnit, MeshFormat, SegmentFrame};
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl"
        );
        let bytes = std::fs::read(path).expect("the shipped OpenLimbTT mean limb");
        let stl = mesh::read_stl(&bytes, LengthUnit::Mm).expect("reads");
        let scan = mesh::prepare(&stl, MeshFormat::Stl).expect("prepares");
        let frame = SegmentFrame::fit(&scan, Axis::Auto, Vec3::new(0.0, -1.0, 0.0)).expect("frame");
        let limb = ScanLimb::from_scan(
            &scan,
            &frame,
            (0.03, 0.16),
            ZOrigin::CropStart,
            false,
            Resolution::default(),
        )
        .expect("scan limb");
        let limb = LimbSurface::Scan(std::sync::Arc::new(limb));
        let mesh = LimbMesh::of_limb(&limb);
        let (z0, z1) = limb.z_range_m();
        assert_eq!(mesh.theta_z[0].1, z0);
        assert_eq!(mesh.theta_z[mesh.ring_vertices() - 1].1, z1);
        let v = signed_volume_m3(&mesh);
        let exact = polar_volume_m3(&limb, 720);
        // the 180-gon's chords and the 2 mm rows cut off well under 1 % of the volume
        assert!(
            v > 0.0 && ((v - exact) / exact).abs() < 0.01,
            "{v:e} vs {exact:e}"
        );
    }

    #[test]
    fn a_long_limb_gets_at_most_the_ring_cap() {
        let mesh = LimbMesh::of_limb(&cylinder(0.05, 10.0));
        assert_eq!(mesh.n_rings, MAX_RINGS);
    }

    #[test]
    fn rings_are_at_most_the_spacing_apart_and_span_the_limb() {
        let mesh = LimbMesh::of_limb(&cylinder(0.05, 0.301));
        let z_hi = mesh.theta_z[(mesh.n_rings - 1) * mesh.n_theta].1;
        assert_eq!(mesh.theta_z[0].1, 0.0);
        assert!((z_hi - 0.301).abs() < 1e-12);
        assert!(0.301 / (mesh.n_rings - 1) as f64 <= MAX_RING_SPACING_M);
        assert_eq!(mesh.vertices_m.len(), mesh.n_rings * mesh.n_theta + 2);
    }
}
