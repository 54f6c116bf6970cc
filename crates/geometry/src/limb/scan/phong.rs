//! The curved surface a scan's facets stand for: Phong tessellation with angle-weighted vertex
//! normals, so the height field samples a smooth skin rather than its flat facets.
//!
//! A scanner's vertices lie on the skin; its flat triangles cut inside it by up to the chord's
//! sagitta `R (1 − cos(Δθ/2)) ≈ R Δθ²/8`, a ripple that a Winkler foam a fraction of a millimetre
//! deep feels. With the vertex normals `nᵢ` (the face normals at each vertex weighted by the
//! face's angle there, normalised), the point `p = Σ λᵢ Pᵢ` of a facet (barycentric `λ`) is lifted
//! to (Boubekeur & Alexa 2008)
//!
//! ```text
//! πᵢ(p) = p − ((p − Pᵢ)·nᵢ) nᵢ          (p projected on the tangent plane at Pᵢ)
//! p*   = (1 − α) p + α Σ λᵢ πᵢ(p),      α = ½
//! ```
//! which passes through the vertices and, on a circle of radius `R` with exact normals, lifts a
//! chord's midpoint by `R cos φ · α sin² φ` (`φ = Δθ/2`): with `α = ½` the result lies on the
//! circle to `O(φ⁴)` where the facet is off by `O(φ²)`. The sample keeps the ray's direction: the
//! lift's component along the face normal `n_f`, `δ = (p* − p)·n_f`, moves the crossing along a
//! ray of direction `d` by `δ / (n_f·d)`.

use crate::math::{Real, Vec3};

/// The blend of the facet and its tangent-plane projections (module docs).
const ALPHA: Real = 0.5;

/// One facet with its corners, vertex normals and face normal.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Facet {
    pub corners: [Vec3; 3],
    pub vertex_normals: [Vec3; 3],
    pub normal: Vec3,
}

/// Angle-weighted vertex normals of the triangles `tris` over `points` (zero for a vertex no
/// triangle uses).
pub(crate) fn vertex_normals(points: &[Vec3], tris: &[[u32; 3]]) -> Vec<Vec3> {
    let mut acc = vec![Vec3::zeros(); points.len()];
    for t in tris {
        let p = t.map(|i| points[i as usize]);
        let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
        let Some(n) = n.try_normalize(0.0) else {
            continue;
        };
        for k in 0..3 {
            let (a, b) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
            acc[t[k] as usize] += n * a.angle(&b);
        }
    }
    acc.into_iter()
        .map(|n| n.try_normalize(0.0).unwrap_or_default())
        .collect()
}

impl Facet {
    /// The distance to add along the ray direction `d` from its crossing `p` of this facet to
    /// the crossing of the lifted surface (module docs).
    pub(crate) fn lift_along(&self, p: Vec3, d: Vec3) -> Real {
        let [a, b, c] = self.corners;
        let area2 = (b - a).cross(&(c - a));
        let denom = area2.norm_squared();
        if !(denom > 0.0) {
            return 0.0;
        }
        // barycentric coordinates of p from the sub-triangle areas
        let l0 = (b - p).cross(&(c - p)).dot(&area2) / denom;
        let l1 = (c - p).cross(&(a - p)).dot(&area2) / denom;
        let l = [l0, l1, 1.0 - l0 - l1];
        let mut proj = Vec3::zeros();
        for k in 0..3 {
            let n = self.vertex_normals[k];
            proj += (p - n * (p - self.corners[k]).dot(&n)) * l[k];
        }
        let lifted = p * (1.0 - ALPHA) + proj * ALPHA;
        let cos = self.normal.dot(&d);
        if cos > 0.0 {
            (lifted - p).dot(&self.normal) / cos
        } else {
            0.0
        }
    }
}
