//! The limb's skin as a closed triangle mesh, for pictures and viewers (see the module docs of
//! [`super`] for the parametrisation and the winding).

use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::Vec3;
use std::f64::consts::TAU;

/// Vertices around the limb (2° apart).
pub(crate) const N_THETA: usize = 180;
/// The largest axial spacing of the vertex rings (m).
pub(crate) const MAX_RING_SPACING_M: f64 = 2e-3;

/// The distance from the limb axis to the skin in direction `theta_rad` at height `z_m` (m).
/// The one place the mesh asks the limb for its shape.
fn skin_radius_m(limb: &LimbSurface, theta_rad: f64, z_m: f64) -> f64 {
    limb.section_at(z_m).radius_towards(theta_rad)
}

/// The limb's axial extent `(z_lo, z_hi)` (m).
fn axial_range_m(limb: &LimbSurface) -> (f64, f64) {
    (0.0, limb.length_m())
}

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

    /// The mesh with `n_theta` (≥ 3) vertices round and rings at most `max_spacing_m` apart.
    pub(crate) fn with_resolution(
        limb: &LimbSurface,
        n_theta: usize,
        max_spacing_m: f64,
    ) -> LimbMesh {
        let n_theta = n_theta.max(3);
        let (z_lo, z_hi) = axial_range_m(limb);
        // at least one interval; the limb length is validated (≥ 1 µm, ≤ 10 m)
        let n_intervals = ((z_hi - z_lo) / max_spacing_m).ceil().max(1.0) as usize;
        let n_rings = n_intervals + 1;
        let mut vertices_m = Vec::with_capacity(n_rings * n_theta + 2);
        let mut theta_z = Vec::with_capacity(n_rings * n_theta + 2);
        for j in 0..n_rings {
            let z = z_lo + (z_hi - z_lo) * j as f64 / n_intervals as f64;
            for i in 0..n_theta {
                let theta = TAU * i as f64 / n_theta as f64;
                let r = skin_radius_m(limb, theta, z);
                vertices_m.push(Vec3::new(r * theta.cos(), r * theta.sin(), z));
                theta_z.push((theta, z));
            }
        }
        vertices_m.push(Vec3::new(0.0, 0.0, z_lo));
        theta_z.push((0.0, z_lo));
        vertices_m.push(Vec3::new(0.0, 0.0, z_hi));
        theta_z.push((0.0, z_hi));
        LimbMesh {
            vertices_m,
            theta_z,
            triangles: triangles(n_theta, n_rings),
            n_theta,
            n_rings,
        }
    }

    /// The number of vertices on the skin (the rings), before the two axis points.
    pub(crate) fn ring_vertices(&self) -> usize {
        self.n_rings * self.n_theta
    }

    /// Triangle `t`'s three corners (m).
    pub(crate) fn corners(&self, t: &[u32; 3]) -> [Vec3; 3] {
        // indices come from `triangles`, which only names vertices of this mesh
        t.map(|k| self.vertices_m[k as usize])
    }
}

/// The triangles of an `n_theta × n_rings` ring grid closed by fans to the two axis points
/// (indices `n_rings · n_theta` distal and `+ 1` proximal), wound outward.
fn triangles(n_theta: usize, n_rings: usize) -> Vec<[u32; 3]> {
    let v = |i: usize, j: usize| (j * n_theta + i % n_theta) as u32;
    let distal = (n_rings * n_theta) as u32;
    let proximal = distal + 1;
    let mut out = Vec::with_capacity(2 * n_theta * n_rings);
    for j in 0..n_rings - 1 {
        for i in 0..n_theta {
            // (θ, z) counter-clockwise: ∂p/∂θ × ∂p/∂z points out of the skin
            out.push([v(i, j), v(i + 1, j), v(i + 1, j + 1)]);
            out.push([v(i, j), v(i + 1, j + 1), v(i, j + 1)]);
        }
    }
    let top = n_rings - 1;
    for i in 0..n_theta {
        out.push([distal, v(i + 1, 0), v(i, 0)]);
        out.push([proximal, v(i, top), v(i + 1, top)]);
    }
    out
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
            assert_eq!(
                directed.get(&(b, a)),
                Some(&1),
                "edge {a}->{b} has no twin"
            );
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
        assert!(v > 0.0 && rel.abs() < 0.01, "volume {v:e} vs πr²L {exact:e}");
        assert!(rel.abs() < 3e-4, "polygon error larger than expected: {rel:e}");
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
