//! Closed outlines of a cross-section: the skin and each bone, counter-clockwise.
//!
//! An outline is a curve `x(t)`, `t ∈ [0, 1)`, closed and simple. The mesher samples it at
//! equal arc lengths and places the midside nodes of boundary elements on the curve itself
//! (isoparametric P2), so a circle is met to `O(h⁴)` in position rather than a polygon's
//! `O(h²)`.
//!
//! * `Circle`: `c + r (cos 2πt, sin 2πt)`.
//! * `Ellipse` (axes along x and y): `c + (a cos 2πt, b sin 2πt)`.
//! * `Polar`: `c + r(φ) (cos φ, sin φ)`, `φ = 2πt`, with `r` the periodic Catmull–Rom
//!   interpolant of radii at equally spaced angles (a scan's section about the limb axis).
//!
//! Units: metres.

use std::f64::consts::TAU;

/// A closed outline (module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// A circle.
    Circle {
        /// Centre \[m\].
        centre_m: [f64; 2],
        /// Radius \[m\].
        radius_m: f64,
    },
    /// An ellipse with axes along x and y.
    Ellipse {
        /// Centre \[m\].
        centre_m: [f64; 2],
        /// Semi-axes along x and y \[m\].
        semi_axes_m: [f64; 2],
    },
    /// A star-shaped outline about `centre_m`: radii at `φ_i = 2π i / n`.
    Polar {
        /// The centre the radii are measured from \[m\].
        centre_m: [f64; 2],
        /// Radii at equally spaced angles, counter-clockwise from +x \[m\] (at least 8).
        radii_m: Vec<f64>,
    },
}

/// Samples of the cumulative arc length used to place points at equal spacing.
const ARC_SAMPLES: usize = 8192;

impl Outline {
    /// The point at parameter `t` (any real; periodic with period 1) \[m\].
    pub fn point(&self, t: f64) -> [f64; 2] {
        let phi = TAU * t.rem_euclid(1.0);
        match self {
            Outline::Circle { centre_m, radius_m } => [
                centre_m[0] + radius_m * phi.cos(),
                centre_m[1] + radius_m * phi.sin(),
            ],
            Outline::Ellipse {
                centre_m,
                semi_axes_m,
            } => [
                centre_m[0] + semi_axes_m[0] * phi.cos(),
                centre_m[1] + semi_axes_m[1] * phi.sin(),
            ],
            Outline::Polar { centre_m, radii_m } => {
                let r = polar_radius(radii_m, t.rem_euclid(1.0));
                [centre_m[0] + r * phi.cos(), centre_m[1] + r * phi.sin()]
            }
        }
    }

    /// The outline's parameters at `n` points of equal arc length, starting at `t = 0`.
    pub(crate) fn equal_arc_parameters(&self, n: usize) -> Vec<f64> {
        let cum = self.cumulative_length();
        let total = cum[ARC_SAMPLES];
        let mut out = Vec::with_capacity(n);
        let mut j = 0;
        for i in 0..n {
            let s = total * i as f64 / n as f64;
            while j + 1 < ARC_SAMPLES && cum[j + 1] < s {
                j += 1;
            }
            let f = (s - cum[j]) / (cum[j + 1] - cum[j]).max(f64::MIN_POSITIVE);
            out.push((j as f64 + f.clamp(0.0, 1.0)) / ARC_SAMPLES as f64);
        }
        out
    }

    /// The perimeter \[m\] (by `ARC_SAMPLES` chords).
    pub fn perimeter_m(&self) -> f64 {
        self.cumulative_length()[ARC_SAMPLES]
    }

    fn cumulative_length(&self) -> Vec<f64> {
        let mut cum = Vec::with_capacity(ARC_SAMPLES + 1);
        cum.push(0.0);
        let mut last = self.point(0.0);
        for i in 1..=ARC_SAMPLES {
            let p = self.point(i as f64 / ARC_SAMPLES as f64);
            let d = ((p[0] - last[0]).powi(2) + (p[1] - last[1]).powi(2)).sqrt();
            cum.push(cum[i - 1] + d);
            last = p;
        }
        cum
    }

    /// A polygon of `n` points on the outline (equal parameter steps).
    pub(crate) fn polygon(&self, n: usize) -> Vec<[f64; 2]> {
        (0..n).map(|i| self.point(i as f64 / n as f64)).collect()
    }

    /// The values that make the outline a curve: positive finite sizes, finite centre,
    /// at least 8 polar radii.
    pub(crate) fn is_well_formed(&self) -> bool {
        let finite = |c: &[f64; 2]| c.iter().all(|v| v.is_finite());
        match self {
            Outline::Circle { centre_m, radius_m } => {
                finite(centre_m) && radius_m.is_finite() && *radius_m > 0.0
            }
            Outline::Ellipse {
                centre_m,
                semi_axes_m,
            } => finite(centre_m) && semi_axes_m.iter().all(|v| v.is_finite() && *v > 0.0),
            Outline::Polar { centre_m, radii_m } => {
                finite(centre_m)
                    && radii_m.len() >= 8
                    && radii_m.iter().all(|v| v.is_finite() && *v > 0.0)
            }
        }
    }
}

/// Periodic Catmull–Rom interpolation of `radii` at `t ∈ [0, 1)`.
fn polar_radius(radii: &[f64], t: f64) -> f64 {
    let n = radii.len();
    let x = t * n as f64;
    let i = (x.floor() as usize) % n;
    let f = x - x.floor();
    let at = |k: isize| radii[(i as isize + k).rem_euclid(n as isize) as usize];
    let (p0, p1, p2, p3) = (at(-1), at(0), at(1), at(2));
    let f2 = f * f;
    let f3 = f2 * f;
    0.5 * (2.0 * p1
        + (p2 - p0) * f
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * f2
        + (3.0 * p1 - p0 - 3.0 * p2 + p3) * f3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_arc_points_are_equally_spaced_on_an_ellipse() {
        let e = Outline::Ellipse {
            centre_m: [0.01, 0.0],
            semi_axes_m: [0.05, 0.03],
        };
        let t = e.equal_arc_parameters(200);
        let pts: Vec<[f64; 2]> = t.iter().map(|&t| e.point(t)).collect();
        let d: Vec<f64> = (0..200)
            .map(|i| {
                let (a, b) = (pts[i], pts[(i + 1) % 200]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
            })
            .collect();
        let (lo, hi) = d
            .iter()
            .fold((f64::MAX, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
        assert!(hi / lo - 1.0 < 1e-3, "{lo} {hi}");
    }

    #[test]
    fn a_polar_outline_of_a_constant_radius_is_a_circle() {
        let p = Outline::Polar {
            centre_m: [0.0, 0.0],
            radii_m: vec![0.05; 16],
        };
        for i in 0..50 {
            let q = p.point(i as f64 / 50.0 + 0.003);
            assert!(((q[0] * q[0] + q[1] * q[1]).sqrt() - 0.05).abs() < 1e-15);
        }
    }
}
