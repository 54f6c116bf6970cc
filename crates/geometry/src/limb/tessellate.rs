//! A limb surface as a closed triangle mesh: the rows `z₀ < … < z_last` of a polar grid,
//! `vᵢⱼ = (r(θᵢ, zⱼ) cos θᵢ, r(θᵢ, zⱼ) sin θᵢ, zⱼ)` with `θᵢ = 2π i / n_θ`, two triangles per
//! quad wound counter-clockwise seen from outside, and each end closed by a fan to its axis
//! point (outward: `−z` at the first row, `+z` at the last).
//!
//! **Chord error.** Between two vertices `Δθ` apart on an arc of radius `R`, the chord lies at
//! most `R (1 − cos(Δθ/2))` inside it; [`columns_for_chord`] gives the fewest columns for a
//! given error.

use crate::limb::LimbSurface;
use crate::math::{Real, Vec3};
use crate::mesh::ScanMesh;
use std::f64::consts::{PI, TAU};

/// The fewest columns with `R (1 − cos(π/n)) ≤ chord_m` (at least 8).
pub fn columns_for_chord(radius_m: Real, chord_m: Real) -> usize {
    let c = (1.0 - chord_m / radius_m).clamp(-1.0, 1.0);
    ((PI / c.acos()).ceil() as usize).max(8)
}

/// The closed mesh of `limb` over the heights `rows_m` (increasing, at least two) with
/// `n_theta ≥ 3` columns (module docs).
pub fn closed_mesh(limb: &LimbSurface, n_theta: usize, rows_m: &[Real]) -> ScanMesh {
    let n = n_theta.max(3);
    let mut vertices = Vec::with_capacity(n * rows_m.len() + 2);
    for &z in rows_m {
        for i in 0..n {
            let th = TAU * i as Real / n as Real;
            let r = limb.radius_at(th, z).r_m;
            vertices.push(Vec3::new(r * th.cos(), r * th.sin(), z));
        }
    }
    let at = |i: usize, j: usize| (j * n + i % n) as u32;
    let mut triangles = Vec::with_capacity(2 * n * rows_m.len());
    for j in 0..rows_m.len().saturating_sub(1) {
        for i in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    if let (Some(&z0), Some(&z1)) = (rows_m.first(), rows_m.last()) {
        let (bottom, top) = (vertices.len() as u32, vertices.len() as u32 + 1);
        vertices.push(Vec3::new(0.0, 0.0, z0));
        vertices.push(Vec3::new(0.0, 0.0, z1));
        let last = rows_m.len() - 1;
        for i in 0..n {
            triangles.push([bottom, at(i + 1, 0), at(i, 0)]);
            triangles.push([top, at(i, last), at(i + 1, last)]);
        }
    }
    ScanMesh {
        vertices,
        triangles,
    }
}
