//! The analytic limb: a generalised cylinder about the segment's `z` axis (one kind of
//! [`LimbSurface`](crate::limb::LimbSurface)).
//!
//! Each axial station gives an elliptical cross-section with semi-axes `a` (along `x`, anterior)
//! and `b` (along `y`); a circle is `a = b`. Between stations the semi-axes are interpolated
//! linearly; beyond the first and last station they are held constant.
//!
//! ## Gap along a ray (analytic)
//! The cross-section at height `z` is the level set `F(x, y) = x²/a² + y²/b² = 1`. The gap of a
//! cuff cell at `P` with inward normal `N` is the smallest root `t₁` of
//!
//! ```text
//! f(t) = F(P + t N) − 1 = A t² + B t + C = 0,
//! A = Nx²/a² + Ny²/b²,   B = 2 (Px Nx/a² + Py Ny/b²),   C = Px²/a² + Py²/b² − 1
//! ```
//!
//! taken in the cross-section plane through `P` (the ray's small out-of-plane component, of the
//! order of the limb's tilt, is neglected: exact for prismatic limbs, second order for tapered
//! ones). `t₁ > 0` is a clearance, `t₁ < 0` an overlap of depth `−t₁` (the cell point is inside
//! the limb and must move back along `−N` by `−t₁` to reach its surface). If the ray misses, or
//! the limb lies entirely behind the cell, the cell cannot touch: no gap is returned.
//!
//! Derivatives by implicit differentiation of `f(t₁; P, N, a, b) = 0`, with `Q = P + t₁ N` the
//! hit point and `∂f/∂t = 2 A t₁ + B = −√D`:
//!
//! ```text
//! ∂t₁/∂P = ∇F(Q) / √D,   ∂t₁/∂N = t₁ ∇F(Q) / √D,
//! ∂t₁/∂a = −2 Qx² / (a³ √D),   ∂t₁/∂b = −2 Qy² / (b³ √D)
//! ```
//! and `∂t₁/∂Pz = ∂t₁/∂a · a'(z) + ∂t₁/∂b · b'(z)` through the interpolation.
//!
//! ## Accepted inputs
//! [`AnalyticLimb::new`] is the last line of defence behind scene validation: it accepts a limb
//! length and semi-axes in `[MIN_LIMB_FEATURE_M, MAX_LIMB_SIZE_M]` = [1 µm, 10 m], axial
//! positions in `[−10, 10]` m and stations at least 1 µm apart. A human limb measures
//! centimetres to decimetres, so these bounds reject only typos (a radius of 10³⁰⁵ m), and they
//! keep every product a query forms finite: `a² b² ≤ 10⁴ m⁴`, `1/a² ≤ 10¹² m⁻²` and slopes
//! `|da/dz| ≤ 10⁷`.

use crate::error::GeometryError;
use crate::limb::{PolarRadius, RayGap};
use crate::math::{Real, Vec2, Vec3};

/// The largest limb dimension accepted (m): length, semi-axis or `|z|` of a station.
pub const MAX_LIMB_SIZE_M: Real = 10.0;
/// The smallest limb dimension accepted (m): length, semi-axis, and the spacing of stations.
pub const MIN_LIMB_FEATURE_M: Real = 1e-6;

/// One axial station: position along the axis and the cross-section's semi-axes (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Axial position (m).
    pub z_m: Real,
    /// Semi-axis along `x`, anterior (m).
    pub a_m: Real,
    /// Semi-axis along `y` (m).
    pub b_m: Real,
}

/// The limb's cross-section at some `z`, with the slopes of its semi-axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Semi-axis along `x` (m).
    pub a_m: Real,
    /// Semi-axis along `y` (m).
    pub b_m: Real,
    /// `da/dz` (dimensionless); zero outside the stations' span.
    pub da_dz: Real,
    /// `db/dz` (dimensionless); zero outside the stations' span.
    pub db_dz: Real,
}

impl Section {
    /// Distance from the axis to the surface along the in-plane direction at angle `phi`:
    /// `ρ(φ) = a b / √((b cos φ)² + (a sin φ)²)`.
    pub(crate) fn radius_towards(&self, phi: Real) -> Real {
        let (s, c) = phi.sin_cos();
        self.a_m * self.b_m / ((self.b_m * c).powi(2) + (self.a_m * s).powi(2)).sqrt()
    }
    /// Radius of curvature of the outline at the surface point in direction `phi` (polar angle):
    /// for the point `(a cos τ, b sin τ)`, `R = (a² sin² τ + b² cos² τ)^{3/2} / (a b)`.
    pub fn curvature_radius_towards(&self, phi: Real) -> Real {
        // eccentric anomaly τ of the surface point in polar direction φ
        let tau = (self.a_m * phi.sin()).atan2(self.b_m * phi.cos());
        let (s, c) = tau.sin_cos();
        ((self.a_m * s).powi(2) + (self.b_m * c).powi(2)).powf(1.5) / (self.a_m * self.b_m)
    }
    /// `F(x, y) = x²/a² + y²/b²` (1 on the surface, < 1 inside).
    #[cfg(test)]
    pub(crate) fn level(&self, p: Vec2) -> Real {
        (p.x / self.a_m).powi(2) + (p.y / self.b_m).powi(2)
    }
    /// Mean radius `(a + b) / 2`, for reporting.
    pub fn mean_radius(&self) -> Real {
        0.5 * (self.a_m + self.b_m)
    }
}

/// What a gap query needs of the point alone (see [`AnalyticLimb::point_query`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticQuery {
    /// Cross-section at the point's height.
    pub sec: Section,
    /// `a²` (m²).
    pub a2: Real,
    /// `b²` (m²).
    pub b2: Real,
    /// `C' = a² b² (F(P) − 1) = Px² b² + Py² a² − a² b²` (m⁴): negative strictly inside.
    pub qc: Real,
}

/// A limb surface built from validated stations.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticLimb {
    /// Non-empty, strictly increasing in `z` (checked by [`AnalyticLimb::new`]).
    stations: Vec<Station>,
    length_m: Real,
    /// Per interval between stations: `(a'(z), b'(z))`, so a section needs no division;
    /// `slopes.len() == stations.len() − 1`.
    slopes: Vec<(Real, Real)>,
}

/// `Ok` when `value_m` is finite and in `[min_m, max_m]`, else the error `out_of_range` builds.
fn in_range(
    value_m: Real,
    min_m: Real,
    max_m: Real,
    out_of_range: impl FnOnce() -> GeometryError,
) -> Result<(), GeometryError> {
    // NaN fails both comparisons; ±∞ fails one of them
    if value_m >= min_m && value_m <= max_m {
        Ok(())
    } else {
        Err(out_of_range())
    }
}

/// Check one station's dimensions (module docs, *Accepted inputs*).
fn check_station(index: usize, s: &Station) -> Result<(), GeometryError> {
    let dims = [
        ("semi-axis a", s.a_m, MIN_LIMB_FEATURE_M),
        ("semi-axis b", s.b_m, MIN_LIMB_FEATURE_M),
        ("axial position", s.z_m, -MAX_LIMB_SIZE_M),
    ];
    for (what, value_m, min_m) in dims {
        in_range(value_m, min_m, MAX_LIMB_SIZE_M, || {
            GeometryError::StationOutOfRange {
                what,
                index,
                value_m,
                min_m,
                max_m: MAX_LIMB_SIZE_M,
            }
        })?;
    }
    Ok(())
}

impl AnalyticLimb {
    /// A limb of length `length_m` through `stations` (strictly increasing in `z`). Rejects, with
    /// the value and its valid range, anything outside the module's *Accepted inputs*.
    pub fn new(length_m: Real, stations: Vec<Station>) -> Result<Self, GeometryError> {
        in_range(length_m, MIN_LIMB_FEATURE_M, MAX_LIMB_SIZE_M, || {
            GeometryError::LengthOutOfRange {
                what: "limb length",
                value_m: length_m,
                min_m: MIN_LIMB_FEATURE_M,
                max_m: MAX_LIMB_SIZE_M,
            }
        })?;
        if stations.is_empty() {
            return Err(GeometryError::NoStations);
        }
        for (i, s) in stations.iter().enumerate() {
            check_station(i, s)?;
        }
        // `windows(2)` yields slices of exactly two: w[0], w[1] are in bounds
        for (i, w) in stations.windows(2).enumerate() {
            // both finite (checked above), so the difference is too
            if !(w[1].z_m - w[0].z_m >= MIN_LIMB_FEATURE_M) {
                return Err(GeometryError::StationOrder {
                    index: i + 1,
                    z_m: w[1].z_m,
                    previous_z_m: w[0].z_m,
                    min_spacing_m: MIN_LIMB_FEATURE_M,
                });
            }
        }
        let slopes = stations
            .windows(2)
            .map(|w| {
                let dz = w[1].z_m - w[0].z_m;
                ((w[1].a_m - w[0].a_m) / dz, (w[1].b_m - w[0].b_m) / dz)
            })
            .collect();
        Ok(AnalyticLimb {
            stations,
            length_m,
            slopes,
        })
    }

    /// The segment's length (m).
    pub fn length_m(&self) -> Real {
        self.length_m
    }

    /// Cross-section at axial position `z` (linear interpolation, constant beyond the ends).
    /// Any `z` gives an answer: a NaN `z` gets the first station's section (the NaN stays in
    /// the point and reaches the caller's gap), never an index out of bounds.
    #[inline]
    pub fn section_at(&self, z: Real) -> Section {
        let st = &self.stations;
        // `stations` is non-empty: `new` rejects an empty list and nothing else builds one
        let first = st[0];
        let last = st[st.len() - 1];
        let constant = |s: Station| Section {
            a_m: s.a_m,
            b_m: s.b_m,
            da_dz: 0.0,
            db_dz: 0.0,
        };
        // `!(z > first)` (not `z <= first`) sends a NaN here (issue 12: it used to fall through
        // to `hi = 0` below and index `st[usize::MAX]`); for every other `z` the two agree
        if st.len() == 1 || !(z > first.z_m) {
            return constant(first);
        }
        if z >= last.z_m {
            return constant(last);
        }
        // Here first.z < z < last.z and the stations strictly increase (`new` checks it), so
        // `s.z_m <= z` holds at index 0 and fails at len − 1: 1 ≤ hi ≤ len − 1, and hi − 1
        // indexes both `st` and `slopes` (len − 1 entries).
        let hi = st.partition_point(|s| s.z_m <= z);
        let s0 = st[hi - 1];
        let (da_dz, db_dz) = self.slopes[hi - 1];
        let dz = z - s0.z_m;
        Section {
            a_m: s0.a_m + dz * da_dz,
            b_m: s0.b_m + dz * db_dz,
            da_dz,
            db_dz,
        }
    }

    /// Largest distance from the axis to the surface over `z ∈ [z0, z1]` in direction `phi`:
    /// the maximum sits at an end of the interval or at a station inside it (piecewise linear).
    pub fn max_radius_towards(&self, z0: Real, z1: Real, phi: Real) -> Real {
        let mut r = self
            .section_at(z0)
            .radius_towards(phi)
            .max(self.section_at(z1).radius_towards(phi));
        for s in &self.stations {
            if s.z_m > z0 && s.z_m < z1 {
                r = r.max(self.section_at(s.z_m).radius_towards(phi));
            }
        }
        r
    }

    /// Distance from the axis to the surface in direction `theta` at height `z`, with its
    /// derivatives: `ρ = a b / √D`, `D = (b cos θ)² + (a sin θ)²`,
    /// `∂ρ/∂θ = −a b (a² − b²) sin θ cos θ / D^{3/2}`,
    /// `∂ρ/∂z = (b³ cos² θ · a' + a³ sin² θ · b') / D^{3/2}`.
    pub fn radius_at(&self, theta: Real, z: Real) -> PolarRadius {
        let sec = self.section_at(z);
        let (a, b) = (sec.a_m, sec.b_m);
        let (s, c) = theta.sin_cos();
        let d = (b * c).powi(2) + (a * s).powi(2);
        let d32 = d * d.sqrt();
        PolarRadius {
            r_m: a * b / d.sqrt(),
            dr_dtheta_m: -a * b * (a * a - b * b) * s * c / d32,
            dr_dz: (b.powi(3) * c * c * sec.da_dz + a.powi(3) * s * s * sec.db_dz) / d32,
        }
    }

    /// Analytic gap from the limb-frame point `p` along the limb-frame direction `n` (see the
    /// module docs). `None` when the ray cannot reach the limb.
    pub fn ray_gap(&self, p: &Vec3, n: &Vec3) -> Option<RayGap> {
        self.ray_gap_at(&self.point_query(p), p, n)
    }

    /// The part of a gap query that depends on the point alone: its cross-section, `a²`, `b²`
    /// and `C' = a² b² (F(P) − 1)` (see [`AnalyticQuery`]). A ray from `P` overlaps the limb
    /// (`t₁ < 0`) **iff `C' < 0`**, whatever its direction: `t₁ t₂ = C' / A'` with `A' > 0`, so
    /// the roots have opposite signs exactly when `P` is inside the section (and then
    /// `D' > 0`). The fast paths test `C'` (no division) before paying for the root and its
    /// derivatives.
    #[inline]
    pub fn point_query(&self, p: &Vec3) -> AnalyticQuery {
        let sec = self.section_at(p.z);
        let (a2, b2) = (sec.a_m * sec.a_m, sec.b_m * sec.b_m);
        AnalyticQuery {
            qc: p.x * p.x * b2 + p.y * p.y * a2 - a2 * b2,
            sec,
            a2,
            b2,
        }
    }

    /// [`Self::ray_gap`] from an [`AnalyticQuery`] of the same `p`, on the quadratic scaled by
    /// `a² b² > 0` (same roots, no division in its coefficients):
    ///
    /// ```text
    /// A' = Nx² b² + Ny² a²,   B' = 2 (Px Nx b² + Py Ny a²),   C' = Px² b² + Py² a² − a² b²,
    /// ∇G(Q) = (2 Qx b², 2 Qy a²) = a² b² ∇F(Q),   √D' = a² b² √D,
    /// ∂t₁/∂P = ∇G(Q)/√D',   ∂t₁/∂N = t₁ ∇G(Q)/√D',
    /// ∂t₁/∂a = 2a (Qy² − b²)/√D',   ∂t₁/∂b = 2b (Qx² − a²)/√D'
    /// ```
    /// (the last two are the module's `−2Qx²/(a³√D)`, `−2Qy²/(b³√D)` with `Q` on the ellipse).
    #[inline]
    pub fn ray_gap_at(&self, pq: &AnalyticQuery, p: &Vec3, n: &Vec3) -> Option<RayGap> {
        let AnalyticQuery { sec, a2, b2, qc } = *pq;
        let qa = n.x * n.x * b2 + n.y * n.y * a2;
        if qa <= 0.0 {
            return None;
        }
        let qb = 2.0 * (p.x * n.x * b2 + p.y * n.y * a2);
        let disc = qb * qb - 4.0 * qa * qc;
        if !(disc > 0.0) {
            return None; // misses, or grazes: no finite-area contact possible
        }
        let sd = disc.sqrt();
        // stable roots: q = −(B + sign(B) √D)/2, t = q/A and C/q
        let sign_b = if qb >= 0.0 { 1.0 } else { -1.0 };
        let qq = -0.5 * (qb + sign_b * sd);
        let t1 = if qc < 0.0 {
            // inside: the roots have opposite signs and t₁ is the negative one, q/A when
            // B ≥ 0 (q < 0), else C/q (q > 0); one division
            if qb >= 0.0 {
                qq / qa
            } else {
                qc / qq
            }
        } else {
            let (r1, r2) = if qq != 0.0 {
                (qq / qa, qc / qq)
            } else {
                (0.0, 0.0)
            };
            let (t1, t2) = if r1 <= r2 { (r1, r2) } else { (r2, r1) };
            if t2 < 0.0 {
                return None; // the whole limb is behind the cell
            }
            t1
        };
        let inv_sd = 1.0 / sd;
        let hit = Vec2::new(p.x + t1 * n.x, p.y + t1 * n.y);
        let gx = 2.0 * hit.x * b2 * inv_sd;
        let gy = 2.0 * hit.y * a2 * inv_sd;
        let d_a = 2.0 * sec.a_m * (hit.y * hit.y - b2) * inv_sd;
        let d_b = 2.0 * sec.b_m * (hit.x * hit.x - a2) * inv_sd;
        let d_point = Vec3::new(gx, gy, d_a * sec.da_dz + d_b * sec.db_dz);
        let d_dir = Vec3::new(t1 * gx, t1 * gy, 0.0);
        Some(RayGap {
            gap_m: t1,
            d_point,
            d_dir,
        })
    }

    /// Translation `s ≥ …` along the in-plane unit direction `d` at which the limb surface, moved
    /// by `s d`, passes through the point `p`: the roots `s₁ ≤ s₂` of `F(p − s d) = 1` in the
    /// section at `p.z`. Between them `p` is inside the moved limb. `None` if the line misses.
    pub fn entry_interval(&self, p: &Vec3, d: Vec2) -> Option<(Real, Real)> {
        let sec = self.section_at(p.z);
        let (ia2, ib2) = (1.0 / (sec.a_m * sec.a_m), 1.0 / (sec.b_m * sec.b_m));
        // F(p − s d) = 1  ⇔  A s² − B s + C = 0 with the ray coefficients for direction d
        let qa = d.x * d.x * ia2 + d.y * d.y * ib2;
        let qb = -2.0 * (p.x * d.x * ia2 + p.y * d.y * ib2);
        let qc = p.x * p.x * ia2 + p.y * p.y * ib2 - 1.0;
        let disc = qb * qb - 4.0 * qa * qc;
        if !(qa > 0.0 && disc > 0.0) {
            return None;
        }
        let sd = disc.sqrt();
        Some(((-qb - sd) / (2.0 * qa), (-qb + sd) / (2.0 * qa)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::REL_EPS;

    fn cone() -> AnalyticLimb {
        AnalyticLimb::new(
            0.4,
            vec![
                Station {
                    z_m: 0.0,
                    a_m: 0.04,
                    b_m: 0.035,
                },
                Station {
                    z_m: 0.2,
                    a_m: 0.06,
                    b_m: 0.05,
                },
                Station {
                    z_m: 0.4,
                    a_m: 0.05,
                    b_m: 0.05,
                },
            ],
        )
        .expect("valid limb")
    }

    #[test]
    fn circle_gap_is_distance_to_surface() {
        let limb = AnalyticLimb::new(
            0.1,
            vec![Station {
                z_m: 0.0,
                a_m: 0.05,
                b_m: 0.05,
            }],
        )
        .expect("limb");
        // point at radius 0.06 looking at the axis: gap 0.01
        let g = limb
            .ray_gap(&Vec3::new(0.06, 0.0, 0.0), &Vec3::new(-1.0, 0.0, 0.0))
            .expect("hit");
        assert!((g.gap_m - 0.01).abs() < 1e-15);
        // point inside at radius 0.049: overlap 0.001
        let g = limb
            .ray_gap(&Vec3::new(0.0, 0.049, 0.0), &Vec3::new(0.0, -1.0, 0.0))
            .expect("hit");
        assert!((g.gap_m + 0.001).abs() < 1e-15);
        // looking away from a limb that is behind: no contact
        assert!(limb
            .ray_gap(&Vec3::new(0.06, 0.0, 0.0), &Vec3::new(1.0, 0.0, 0.0))
            .is_none());
    }

    #[test]
    fn ray_gap_derivatives_match_finite_differences() {
        let limb = cone();
        let p = Vec3::new(0.052, 0.012, 0.13);
        let n = Vec3::new(-0.95, -0.2, 0.0);
        let g = limb.ray_gap(&p, &n).expect("hit");
        let h = 1e-7;
        for k in 0..3 {
            let mut dp = Vec3::zeros();
            dp[k] = h;
            let fd = (limb.ray_gap(&(p + dp), &n).expect("hit").gap_m
                - limb.ray_gap(&(p - dp), &n).expect("hit").gap_m)
                / (2.0 * h);
            assert!(
                (fd - g.d_point[k]).abs() < 1e-6 * (1.0 + fd.abs()),
                "dP[{k}]: fd {fd} vs {}",
                g.d_point[k]
            );
            if k < 2 {
                let fd = (limb.ray_gap(&p, &(n + dp)).expect("hit").gap_m
                    - limb.ray_gap(&p, &(n - dp)).expect("hit").gap_m)
                    / (2.0 * h);
                assert!(
                    (fd - g.d_dir[k]).abs() < 1e-6 * (1.0 + fd.abs()),
                    "dN[{k}]: fd {fd} vs {}",
                    g.d_dir[k]
                );
            }
        }
    }

    #[test]
    fn point_query_sign_is_the_overlap_test() {
        // C = F(P) − 1 < 0 exactly when the ray's gap is an overlap, for any inward direction
        let limb = cone();
        let mut overlaps = 0;
        for i in 0..40 {
            for j in 0..40 {
                let phi = 0.157 * i as f64;
                let r = 0.03 + 0.001 * j as f64;
                let p = Vec3::new(r * phi.cos(), r * phi.sin(), 0.005 * i as f64);
                let psi = phi + std::f64::consts::PI + 0.6 * ((i * j) as f64).sin();
                let n = Vec3::new(psi.cos(), psi.sin(), 0.0);
                let inside = limb.point_query(&p).qc < 0.0;
                let overlap = limb.ray_gap(&p, &n).is_some_and(|g| g.gap_m < 0.0);
                assert_eq!(inside, overlap, "p {p:?}, n {n:?}");
                overlaps += usize::from(overlap);
            }
        }
        assert!(overlaps > 100 && overlaps < 1500, "{overlaps} overlaps");
    }

    #[test]
    fn entry_interval_brackets_the_surface() {
        let limb = cone();
        let p = Vec3::new(0.07, 0.01, 0.25);
        let d = Vec2::new(1.0, 0.0);
        let (s1, s2) = limb.entry_interval(&p, d).expect("line hits");
        let sec = limb.section_at(p.z);
        for s in [s1, s2] {
            let q = Vec2::new(p.x - s * d.x, p.y - s * d.y);
            assert!((sec.level(q) - 1.0).abs() < 1e-12);
        }
        assert!(s1 < s2);
    }

    #[test]
    fn ellipse_radius_and_curvature() {
        let s = Section {
            a_m: 0.06,
            b_m: 0.04,
            da_dz: 0.0,
            db_dz: 0.0,
        };
        assert!((s.radius_towards(0.0) - 0.06).abs() < 1e-15);
        assert!((s.radius_towards(std::f64::consts::FRAC_PI_2) - 0.04).abs() < 1e-15);
        // curvature radius at the end of the major axis is b²/a
        assert!((s.curvature_radius_towards(0.0) - 0.04 * 0.04 / 0.06).abs() < 1e-15);
        assert!(
            (s.curvature_radius_towards(std::f64::consts::FRAC_PI_2) - 0.06 * 0.06 / 0.04).abs()
                < 1e-14
        );
    }

    fn one_station(a_m: Real, b_m: Real, z_m: Real) -> Result<AnalyticLimb, GeometryError> {
        AnalyticLimb::new(0.4, vec![Station { z_m, a_m, b_m }])
    }

    /// Issue 12: a station radius of 10³⁰⁸ mm used to build a limb whose queries produced NaN
    /// points and then indexed `stations[usize::MAX]`. The constructor now names the value and
    /// the range.
    #[test]
    fn absurd_station_radius_is_rejected_with_value_and_range() {
        let absurd = 1e308 * 1e-3;
        let err = AnalyticLimb::new(
            0.4,
            vec![
                Station {
                    z_m: 0.0,
                    a_m: 0.038,
                    b_m: 0.038,
                },
                Station {
                    z_m: 0.08,
                    a_m: absurd,
                    b_m: absurd,
                },
            ],
        )
        .expect_err("absurd radius");
        assert_eq!(
            err,
            GeometryError::StationOutOfRange {
                what: "semi-axis a",
                index: 1,
                value_m: absurd,
                min_m: MIN_LIMB_FEATURE_M,
                max_m: MAX_LIMB_SIZE_M,
            }
        );
        let msg = err.to_string();
        assert!(
            msg.contains("is 1e305 m") && msg.contains("[1e-6, 10] m"),
            "{msg}"
        );
    }

    #[test]
    fn non_finite_or_out_of_range_limb_inputs_are_errors() {
        for v in [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e-7, 10.5, f64::MAX] {
            assert!(one_station(v, 0.05, 0.0).is_err(), "a = {v}");
            assert!(one_station(0.05, v, 0.0).is_err(), "b = {v}");
            assert!(AnalyticLimb::new(
                v,
                vec![Station {
                    z_m: 0.0,
                    a_m: 0.05,
                    b_m: 0.05
                }]
            )
            .is_err());
        }
        for z in [f64::NAN, f64::NEG_INFINITY, 11.0, -11.0] {
            assert!(one_station(0.05, 0.05, z).is_err(), "z = {z}");
        }
        // the bounds themselves are accepted
        assert!(one_station(MIN_LIMB_FEATURE_M, MAX_LIMB_SIZE_M, -MAX_LIMB_SIZE_M).is_ok());
        // stations closer than the smallest feature, or out of order
        let st = |z_m| Station {
            z_m,
            a_m: 0.05,
            b_m: 0.05,
        };
        for dz in [0.0, -0.01, 0.5e-6] {
            let err = AnalyticLimb::new(0.4, vec![st(0.1), st(0.1 + dz)]).expect_err("order");
            assert!(
                matches!(err, GeometryError::StationOrder { index: 1, .. }),
                "{err}"
            );
        }
        assert!(AnalyticLimb::new(0.4, vec![]).is_err());
    }

    /// The interpolation indexes `stations[hi − 1]`; the comment in `section_at` proves
    /// `1 ≤ hi ≤ len − 1`. Every `z`, finite or not, on or between stations, gets a section.
    #[test]
    fn section_at_is_in_bounds_for_every_z() {
        let limb = cone();
        let specials = [
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            0.0,
            -0.0,
            0.2,
            0.2 - f64::EPSILON,
            0.2 + f64::EPSILON,
            0.4,
            0.4 - 1e-17,
        ];
        for z in specials {
            let s = limb.section_at(z);
            assert!(s.a_m.is_finite() && s.b_m.is_finite(), "z = {z}: {s:?}");
            assert!((0.035..=0.06).contains(&s.a_m.min(s.b_m)), "z = {z}: {s:?}");
        }
        // and a query from a NaN point is an answer (None or NaN), not a panic
        let nan = Vec3::new(f64::NAN, 0.0, f64::NAN);
        assert!(limb.ray_gap(&nan, &Vec3::new(-1.0, 0.0, 0.0)).is_none());
    }

    proptest::proptest! {
        /// Any limb the constructor accepts answers `section_at` for any `z` with a section
        /// inside the stations' range of semi-axes.
        #[test]
        fn any_accepted_limb_interpolates_any_z(
            raw in proptest::collection::vec((1e-6f64..=10.0, 1e-6f64..=10.0, 1e-6f64..=1.0), 1..8),
            z in proptest::num::f64::ANY,
        ) {
            let mut z_m = -5.0;
            let stations: Vec<Station> = raw
                .iter()
                .map(|&(a_m, b_m, dz)| {
                    z_m += dz;
                    Station { z_m, a_m, b_m }
                })
                .collect();
            let limb = AnalyticLimb::new(1.0, stations.clone()).expect("accepted");
            let s = limb.section_at(z);
            let lo = stations.iter().map(|s| s.a_m).fold(f64::INFINITY, f64::min);
            let hi = stations.iter().map(|s| s.a_m).fold(0.0, f64::max);
            proptest::prop_assert!(s.a_m >= lo * (1.0 - REL_EPS) && s.a_m <= hi * (1.0 + REL_EPS));
        }
    }
}
