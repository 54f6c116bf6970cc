//! The segment frame of a scanned limb: an orthonormal right-handed frame `(origin; x, y, z)` in
//! the scan's coordinates (m), `z` along the limb from distal to proximal, `x` toward the
//! anterior direction the caller gives, `y = z × x`, and a crop of the skin along `z`.
//!
//! **Axis, [`Axis::Auto`].**
//! 1. *Principal axis.* Over the skin's triangles, with area `A` and vertices `v₁, v₂, v₃`, the
//!    area-weighted first and second moments are exact for a flat triangle:
//!    `∫ p dA = A·s/3` and `∫ p pᵀ dA = A/12 · (Σᵢ vᵢvᵢᵀ + s sᵀ)` with `s = Σᵢ vᵢ`. The covariance
//!    `C = ∫ p pᵀ dA / A_tot − c̄ c̄ᵀ` (`c̄` the area centroid) is decomposed by nalgebra's
//!    symmetric eigen solver; `z₀` is the eigenvector of the largest eigenvalue `λ₁`. A skin
//!    with no area, or with `λ₁ < `[`MIN_ELONGATION`]` · λ₂` (no direction stands out: a ball, a
//!    disc), is [`GeometryError::SkinDegenerate`].
//! 2. *Centre line.* The skin is sliced by `SECTIONS` planes normal to the current axis `z`,
//!    at heights `tₖ` spread evenly over the middle of its extent (an `END_MARGIN` of the length
//!    left out at each end, where the cut and the distal cap make partial sections). Each
//!    triangle crossing a plane gives one segment of the section's outline; the section's
//!    centroid `cₖ` is the length-weighted mean of the segment midpoints, its perimeter `Lₖ` their
//!    summed length. A section is *closed* when every edge it crosses is crossed by exactly two
//!    of its triangles; sections that are not (through a hole, or the oblique cut of a scan)
//!    are left out when at least 3 closed ones remain. The least-squares line `c(t) = a + b·t` through the `(tₖ, cₖ)`,
//!    `b = Σ (tₖ − t̄)(cₖ − c̄) / Σ (tₖ − t̄)²`, gives the refined axis `z ← b / |b|` through
//!    `a + b·t̄`. At most `REFINE_ITERATIONS` passes, stopping early when `z` turns by less than
//!    [`ANGLE_EPS`]. Fewer than 3 non-empty sections is [`GeometryError::SkinDegenerate`].
//! 3. *Sign.* Auto has no landmark, so the sign of `z` comes from the shape: the distal end of a
//!    limb segment is the narrower one (a shank narrows toward the ankle, a residual limb ends in
//!    its distal cap). `z` points from the third of the sections with the smaller mean perimeter
//!    to the third with the larger one. A scan that still has the foot on it is wider at its
//!    distal end (and its principal axis is pulled toward the foot): give it `Landmarks`.
//! 4. *Origin.* On the axis, at the distal end of the skin: `o = p₀ + z·min_v (v − p₀)·z` over the
//!    skin's vertices, `p₀` a point of the fitted line.
//!
//! **Axis, [`Axis::Landmarks`].** `z = (p_prox − p_dist)/|p_prox − p_dist|`, origin at the distal
//! landmark; landmarks closer than [`LIMB_MIN_M`](super::LIMB_MIN_M) are
//! [`GeometryError::LandmarksTooClose`].
//!
//! **Anterior.** `x = (a − (a·z) z) / |a − (a·z) z|` for the given anterior direction `a`; if `a`
//! lies within [`MIN_ANTERIOR_ANGLE_DEG`] of `±z` (or is zero or not finite) the direction is
//! undefined: [`GeometryError::AnteriorAlongAxis`]. Then `y = z × x`, so `(x, y, z)` is
//! right-handed.
//!
//! **Crop** ([`SegmentFrame::crop`]): the skin triangles whose centroid's height
//! `(c − o)·z` lies in `[from, to]`, as indices into the prepared mesh's triangles. A range that
//! is empty, not finite, or misses every triangle is [`GeometryError::CropEmpty`], naming the
//! skin's own range of heights.

use super::{Body, PreparedScan};
use crate::math::{Real, Vec3, ANGLE_EPS, LENGTH_EPS};
use crate::GeometryError;

/// Sections sliced for the centre line.
pub(crate) const SECTIONS: usize = 24;
/// Fraction of the skin's length left out at each end when slicing.
pub(crate) const END_MARGIN: Real = 0.1;
/// The most centre-line refinement passes.
pub(crate) const REFINE_ITERATIONS: usize = 4;
/// The smallest ratio of the largest to the second covariance eigenvalue for the skin to have
/// an axis.
pub const MIN_ELONGATION: Real = 1.2;
/// The smallest angle (degrees) between the anterior direction and the axis.
pub const MIN_ANTERIOR_ANGLE_DEG: Real = 5.0;

/// How the limb axis is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis {
    /// Fitted to the skin (see the module docs); `z` from the narrower end to the wider one.
    Auto,
    /// Through two landmarks in the scan's coordinates (m); `z` from distal to proximal, origin
    /// at the distal one.
    Landmarks {
        /// The distal landmark (m), e.g. the ankle.
        distal: Vec3,
        /// The proximal landmark (m), e.g. the knee.
        proximal: Vec3,
    },
}

/// An orthonormal right-handed frame in the scan's coordinates (m): `z` along the limb from
/// distal to proximal, `x` anterior, `y = z × x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentFrame {
    /// The origin (m): on the axis at the distal end of the skin, or the distal landmark.
    pub origin: Vec3,
    /// Unit vector toward anterior, normal to `z`.
    pub x: Vec3,
    /// Unit vector `z × x`.
    pub y: Vec3,
    /// Unit vector along the limb, distal to proximal.
    pub z: Vec3,
}

impl SegmentFrame {
    /// Fit the frame to the skin of `scan` (see the module docs). `anterior` is a direction in
    /// the scan's coordinates, not necessarily normal to the axis or of unit length.
    pub fn fit(scan: &PreparedScan, axis: Axis, anterior: Vec3) -> Result<Self, GeometryError> {
        let skin = scan.skin().ok_or(GeometryError::SkinDegenerate {
            why: "the scan has no body",
        })?;
        let (origin, z) = match axis {
            Axis::Auto => auto_axis(scan, skin)?,
            Axis::Landmarks { distal, proximal } => landmark_axis(distal, proximal)?,
        };
        let x = anterior_x(anterior, z)?;
        Ok(SegmentFrame {
            origin,
            x,
            y: z.cross(&x),
            z,
        })
    }

    /// A point of the scan in this frame's coordinates (m).
    pub fn to_local(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        Vec3::new(d.dot(&self.x), d.dot(&self.y), d.dot(&self.z))
    }

    /// A point of this frame (m) in the scan's coordinates.
    pub fn to_scan(&self, local: Vec3) -> Vec3 {
        self.origin + self.x * local.x + self.y * local.y + self.z * local.z
    }

    /// The skin triangles (indices into `scan.mesh.triangles`) whose centroid lies at a height
    /// `(c − origin)·z` within `[from_m, to_m]` (see the module docs).
    pub fn crop(
        &self,
        scan: &PreparedScan,
        from_m: Real,
        to_m: Real,
    ) -> Result<Vec<u32>, GeometryError> {
        let skin = scan.skin().ok_or(GeometryError::SkinDegenerate {
            why: "the scan has no body",
        })?;
        let height = |t: u32| {
            let [a, b, c] = triangle(scan, t);
            ((a + b + c) / 3.0 - self.origin).dot(&self.z)
        };
        let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
        let mut kept = Vec::new();
        for &t in &skin.triangles {
            let h = height(t);
            lo = lo.min(h);
            hi = hi.max(h);
            if from_m <= h && h <= to_m {
                kept.push(t);
            }
        }
        if kept.is_empty() || !(from_m < to_m) {
            return Err(GeometryError::CropEmpty {
                from_m,
                to_m,
                skin_from_m: lo,
                skin_to_m: hi,
            });
        }
        Ok(kept)
    }
}

/// The three corners of triangle `t` of the prepared mesh.
fn triangle(scan: &PreparedScan, t: u32) -> [Vec3; 3] {
    scan.mesh.triangles[t as usize].map(|i| scan.mesh.vertices[i as usize])
}

/// `z` and the origin through two landmarks.
fn landmark_axis(distal: Vec3, proximal: Vec3) -> Result<(Vec3, Vec3), GeometryError> {
    let d = proximal - distal;
    let distance_m = d.norm();
    if !(distance_m >= super::LIMB_MIN_M) {
        return Err(GeometryError::LandmarksTooClose {
            distance_m,
            min_m: super::LIMB_MIN_M,
        });
    }
    Ok((distal, d / distance_m))
}

/// `x`: the anterior direction projected normal to `z`.
fn anterior_x(anterior: Vec3, z: Vec3) -> Result<Vec3, GeometryError> {
    let along = anterior.dot(&z);
    let normal = anterior - z * along;
    let angle_deg = normal.norm().atan2(along.abs()).to_degrees();
    if !(angle_deg >= MIN_ANTERIOR_ANGLE_DEG) {
        return Err(GeometryError::AnteriorAlongAxis {
            anterior: [anterior.x, anterior.y, anterior.z],
            angle_deg,
            min_deg: MIN_ANTERIOR_ANGLE_DEG,
        });
    }
    Ok(normal.normalize())
}

/// The fitted axis: origin at the distal end of the skin and `z` (module docs, steps 1–4).
fn auto_axis(scan: &PreparedScan, skin: &Body) -> Result<(Vec3, Vec3), GeometryError> {
    let (mut point, mut z) = principal_axis(scan, skin)?;
    let mut sections = Vec::new();
    for _ in 0..REFINE_ITERATIONS {
        sections = slice(scan, skin, point, z);
        if sections.iter().filter(|s| s.closed).count() >= 3 {
            sections.retain(|s| s.closed);
        }
        let (p, b) = centre_line(&sections).ok_or(GeometryError::SkinDegenerate {
            why: "fewer than 3 of its cross-sections along the principal axis have an outline",
        })?;
        let b = b.dot(&z).signum() * b;
        let turned = b.angle(&z);
        point = p;
        z = b;
        if turned < ANGLE_EPS {
            break;
        }
    }
    let third = sections.len() / 3;
    let mean = |s: &[Section]| s.iter().map(|s| s.perimeter_m).sum::<Real>() / s.len() as Real;
    if third > 0 && mean(&sections[sections.len() - third..]) < mean(&sections[..third]) {
        z = -z;
    }
    let start = vertices(scan, skin)
        .map(|v| (v - point).dot(&z))
        .fold(Real::INFINITY, Real::min);
    Ok((point + z * start, z))
}

/// The skin's vertices (each as often as a triangle uses it: enough for extremes).
fn vertices<'a>(scan: &'a PreparedScan, skin: &'a Body) -> impl Iterator<Item = Vec3> + 'a {
    skin.triangles.iter().flat_map(|&t| triangle(scan, t))
}

/// The area centroid and the principal direction of the skin (module docs, step 1).
fn principal_axis(scan: &PreparedScan, skin: &Body) -> Result<(Vec3, Vec3), GeometryError> {
    let mut area = 0.0;
    let mut first = Vec3::zeros();
    let mut second = nalgebra::Matrix3::<Real>::zeros();
    for &t in &skin.triangles {
        let [a, b, c] = triangle(scan, t);
        let da = 0.5 * (b - a).cross(&(c - a)).norm();
        let s = a + b + c;
        area += da;
        first += s * (da / 3.0);
        second += (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose())
            * (da / 12.0);
    }
    if !(area > LENGTH_EPS * LENGTH_EPS) {
        return Err(GeometryError::SkinDegenerate {
            why: "it has no area",
        });
    }
    let centroid = first / area;
    let covariance = second / area - centroid * centroid.transpose();
    let eigen = nalgebra::SymmetricEigen::new(covariance);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eigen.eigenvalues[j].total_cmp(&eigen.eigenvalues[i]));
    let (l1, l2) = (eigen.eigenvalues[order[0]], eigen.eigenvalues[order[1]]);
    if !(l1 >= MIN_ELONGATION * l2) || !(l1 > 0.0) {
        return Err(GeometryError::SkinDegenerate {
            why: "no direction stands out as its length (it is about as wide as it is long)",
        });
    }
    let z: Vec3 = eigen.eigenvectors.column(order[0]).into_owned();
    Ok((centroid, z.normalize()))
}

/// One cross-section of the skin.
#[derive(Debug, Clone, Copy)]
struct Section {
    /// Height along the axis it was cut at (m).
    height_m: Real,
    /// The centroid of its outline (m).
    centroid: Vec3,
    /// The length of its outline (m).
    perimeter_m: Real,
    /// Whether its outline closes (every crossed edge shared by two crossing triangles).
    closed: bool,
}

/// The non-empty cross-sections of the skin normal to `z` through `point` (module docs, step 2).
fn slice(scan: &PreparedScan, skin: &Body, point: Vec3, z: Vec3) -> Vec<Section> {
    let (lo, hi) = vertices(scan, skin)
        .map(|v| (v - point).dot(&z))
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), h| {
            (lo.min(h), hi.max(h))
        });
    let length = hi - lo;
    let first = lo + END_MARGIN * length;
    let step = (1.0 - 2.0 * END_MARGIN) * length / (SECTIONS - 1) as Real;
    let heights: Vec<Real> = (0..SECTIONS).map(|k| first + step * k as Real).collect();
    let mut sums = vec![(Vec3::zeros(), 0.0); SECTIONS];
    let mut crossed: Vec<Vec<(u32, u32)>> = vec![Vec::new(); SECTIONS];
    for &t in &skin.triangles {
        let index = scan.mesh.triangles[t as usize];
        let corners = triangle(scan, t);
        let h = corners.map(|v| (v - point).dot(&z));
        let (tlo, thi) = (h[0].min(h[1]).min(h[2]), h[0].max(h[1]).max(h[2]));
        for (k, &s) in heights.iter().enumerate() {
            if s < tlo || s >= thi {
                continue;
            }
            let mut ends = [Vec3::zeros(); 2];
            let mut n = 0;
            for i in 0..3 {
                let j = (i + 1) % 3;
                if (h[i] >= s) != (h[j] >= s) && n < 2 {
                    let f = (s - h[i]) / (h[j] - h[i]);
                    ends[n] = corners[i] + (corners[j] - corners[i]) * f;
                    n += 1;
                    crossed[k].push((index[i].min(index[j]), index[i].max(index[j])));
                }
            }
            if n == 2 {
                let len = (ends[1] - ends[0]).norm();
                sums[k].0 += (ends[0] + ends[1]) * (0.5 * len);
                sums[k].1 += len;
            }
        }
    }
    heights
        .iter()
        .zip(sums)
        .zip(crossed)
        .filter(|((_, (_, len)), _)| *len > LENGTH_EPS)
        .map(|((&height_m, (weighted, len)), edges)| Section {
            height_m,
            centroid: weighted / len,
            perimeter_m: len,
            closed: every_edge_twice(edges),
        })
        .collect()
}

/// Whether every crossed edge of a section is crossed by exactly two triangles: its outline
/// closes (no hole, no open cut, no non-manifold edge on it).
fn every_edge_twice(mut edges: Vec<(u32, u32)>) -> bool {
    edges.sort_unstable();
    edges.len().is_multiple_of(2)
        && edges
            .chunks(2)
            .enumerate()
            .all(|(i, pair)| pair[0] == pair[1] && edges.get(2 * i + 2) != Some(&pair[0]))
}

/// The least-squares line `c(t) = a + b·t` through the section centroids: a point of it (at the
/// mean height) and `b` normalised; `None` for fewer than 3 sections.
fn centre_line(sections: &[Section]) -> Option<(Vec3, Vec3)> {
    if sections.len() < 3 {
        return None;
    }
    let n = sections.len() as Real;
    let t_mean = sections.iter().map(|s| s.height_m).sum::<Real>() / n;
    let c_mean = sections.iter().map(|s| s.centroid).sum::<Vec3>() / n;
    let mut b = Vec3::zeros();
    let mut tt = 0.0;
    for s in sections {
        let dt = s.height_m - t_mean;
        b += (s.centroid - c_mean) * dt;
        tt += dt * dt;
    }
    let b = b / tt;
    let norm = b.norm();
    if !(norm > 0.0) || !norm.is_finite() {
        return None;
    }
    Some((c_mean, b / norm))
}
