//! Meshes shared by the geometry test binaries.
#![allow(dead_code)] // each test binary uses a subset

use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::ScanMesh;

/// A closed octahedron of radius `r` (m) about `c`, outward counter-clockwise: 6 vertices, 8
/// triangles.
pub fn octahedron(r: f64, c: Vec3) -> ScanMesh {
    let vertices = vec![
        c + Vec3::new(r, 0.0, 0.0),
        c + Vec3::new(-r, 0.0, 0.0),
        c + Vec3::new(0.0, r, 0.0),
        c + Vec3::new(0.0, -r, 0.0),
        c + Vec3::new(0.0, 0.0, r),
        c + Vec3::new(0.0, 0.0, -r),
    ];
    let triangles = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    ScanMesh {
        vertices,
        triangles,
    }
}
