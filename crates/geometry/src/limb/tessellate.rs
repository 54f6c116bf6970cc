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

/// Evenly spaced heights from `−overhang` to `length + overhang`, `count` of them (at least 2).
pub fn rows_over(length_m: Real, overhang_m: Real, count: usize) -> Vec<Real> {
    let count = count.max(2);
    let span = length_m + 2.0 * overhang_m;
    (0..count)
        .map(|j| -overhang_m + span * j as Real / (count - 1) as Real)
        .collect()
}

/// `limb` as a scanner would give it: columns for the chord error `chord_m` at its largest
/// radius (the larger semi-axis of 101 sections), rows at most `row_m` apart running
/// `overhang_m` past each end (where an analytic limb holds its end sections, so a crop to its
/// length sits on no cap).
pub fn scan_mesh(limb: &LimbSurface, chord_m: Real, row_m: Real, overhang_m: Real) -> ScanMesh {
    let length = limb.length_m();
    let r_max = (0..=100)
        .map(|k| limb.section_at(length * k as Real / 100.0))
        .map(|s| s.a_m.max(s.b_m))
        .fold(0.0, Real::max);
    let count = ((length + 2.0 * overhang_m) / row_m).ceil() as usize + 1;
    closed_mesh(
        limb,
        columns_for_chord(r_max, chord_m),
        &rows_over(length, overhang_m, count),
    )
}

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
