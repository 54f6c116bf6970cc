//! The pressure–compression law of a cuff's foam stack for the Winkler rung: linear `p = k δ`,
//! or nonlinear layers in series (foam densification, strain-stiffening tissue, a measured
//! table; see [`crate::ladder::nonlinear`]) tabulated once per cuff.
//!
//! For a nonlinear stack, the exact law `p(w)` (inverse of `w(p) = Σ h_i ε_i(p)`) and its tangent
//! `dp/dw` are evaluated at `TABLE_POINTS` deflections spaced more densely towards the stack's
//! densification limit, and interpolated by cubic Hermite segments (C¹, exact values and slopes
//! at the nodes). Past the last node (at `TABLE_LIMIT_FRACTION` of the limit) the law continues
//! with the last node's tangent, so an overlap past densification gives a large, finite pressure
//! rather than infinity. Each cell's problem stays explicit, so "a sequence of convex problems"
//! reduces here to one monotone 1-D law per cuff, evaluated per cell.

use crate::ladder::nonlinear::SeriesStack;

/// Halvings of [`SpringLaw::compression_at`]'s bracket search and of its bisection.
pub(crate) const INVERSE_BISECTIONS: usize = 60;
/// Nodes of the tabulated law.
pub(crate) const TABLE_POINTS: usize = 1024;
/// The table ends at this fraction of the stack's densification limit (when it has one).
pub(crate) const TABLE_LIMIT_FRACTION: f64 = 0.995;

/// A Winkler spring law `p(δ)` \[Pa\] for compression `δ` \[m\].
#[derive(Debug, Clone, PartialEq)]
pub enum SpringLaw {
    /// `p = k δ`.
    Linear {
        /// The foundation modulus `k` [Pa/m].
        k_pa_per_m: f64,
    },
    /// A nonlinear stack's law, tabulated by [`SpringLaw::from_stack`] (module docs).
    Tabulated(SpringTable),
}

/// The nodes of a tabulated law: `TABLE_POINTS` deflections, ascending from 0, with the exact
/// pressure and tangent at each. Built only by [`SpringLaw::from_stack`], so it is never empty.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringTable {
    w_m: Vec<f64>,
    p_pa: Vec<f64>,
    dp_pa_per_m: Vec<f64>,
    /// `∫₀^{w_j} p dw` at each node (J/m²), the exact integral of the Hermite segments.
    energy_j_per_m2: Vec<f64>,
}

impl SpringLaw {
    /// Tabulate a nonlinear stack up to `w_max_m` (used when it has no densification limit).
    pub fn from_stack(stack: &SeriesStack, w_max_m: f64) -> SpringLaw {
        let limit = stack.deflection_limit();
        let end = if limit.is_finite() {
            TABLE_LIMIT_FRACTION * limit
        } else {
            w_max_m
        };
        let n = TABLE_POINTS;
        // nodes w_j = end (1 − (1 − j/(n−1))²): dense near `end`, where the law stiffens
        let w_m: Vec<f64> = (0..n)
            .map(|j| {
                let t = 1.0 - j as f64 / (n - 1) as f64;
                end * (1.0 - t * t)
            })
            .collect();
        let p_pa: Vec<f64> = w_m.iter().map(|&w| stack.pressure_at(w)).collect();
        let dp_pa_per_m: Vec<f64> = w_m
            .iter()
            .zip(&p_pa)
            .map(|(_, &p)| 1.0 / stack.compliance(p))
            .collect();
        let mut energy_j_per_m2 = vec![0.0; n];
        for j in 1..n {
            let h = w_m[j] - w_m[j - 1];
            let seg = hermite_integral(
                (p_pa[j - 1], p_pa[j]),
                (dp_pa_per_m[j - 1] * h, dp_pa_per_m[j] * h),
                1.0,
            );
            energy_j_per_m2[j] = energy_j_per_m2[j - 1] + seg * h;
        }
        SpringLaw::Tabulated(SpringTable {
            w_m,
            p_pa,
            dp_pa_per_m,
            energy_j_per_m2,
        })
    }

    /// The compression `δ ≥ 0` at which the law gives pressure `p` (0 for `p ≤ 0`): the law is
    /// increasing, so bisection on `[0, δ_hi]` (doubling `δ_hi` until it brackets `p`),
    /// `INVERSE_BISECTIONS` halvings, to ~1e-15 of the bracket.
    pub fn compression_at(&self, p_pa: f64) -> f64 {
        if p_pa <= 0.0 {
            return 0.0;
        }
        if let SpringLaw::Linear { k_pa_per_m } = self {
            return p_pa / k_pa_per_m;
        }
        let mut hi = p_pa / self.initial_stiffness().max(f64::MIN_POSITIVE);
        for _ in 0..INVERSE_BISECTIONS {
            if self.eval(hi).0 >= p_pa {
                break;
            }
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..INVERSE_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if self.eval(mid).0 < p_pa {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Stored energy per unit area `∫₀^δ p dw` (J/m²) at compression `δ ≥ 0` (0 below).
    pub fn energy(&self, delta_m: f64) -> f64 {
        if delta_m <= 0.0 {
            return 0.0;
        }
        match self {
            SpringLaw::Linear { k_pa_per_m } => 0.5 * k_pa_per_m * delta_m * delta_m,
            SpringLaw::Tabulated(t) => {
                let last = t.w_m.len() - 1;
                if delta_m >= t.w_m[last] {
                    let d = delta_m - t.w_m[last];
                    return t.energy_j_per_m2[last]
                        + t.p_pa[last] * d
                        + 0.5 * t.dp_pa_per_m[last] * d * d;
                }
                let j = t.w_m.partition_point(|&w| w <= delta_m).clamp(1, last);
                let h = t.w_m[j] - t.w_m[j - 1];
                let u = (delta_m - t.w_m[j - 1]) / h;
                t.energy_j_per_m2[j - 1]
                    + h * hermite_integral(
                        (t.p_pa[j - 1], t.p_pa[j]),
                        (t.dp_pa_per_m[j - 1] * h, t.dp_pa_per_m[j] * h),
                        u,
                    )
            }
        }
    }

    /// Initial stiffness `dp/dδ` at zero (Pa/m).
    pub(crate) fn initial_stiffness(&self) -> f64 {
        match self {
            SpringLaw::Linear { k_pa_per_m } => *k_pa_per_m,
            // a table has TABLE_POINTS ≥ 2 nodes (from_stack)
            SpringLaw::Tabulated(t) => t.dp_pa_per_m[0],
        }
    }

    /// `(p, dp/dδ)` at compression `δ > 0`.
    pub fn eval(&self, delta_m: f64) -> (f64, f64) {
        match self {
            SpringLaw::Linear { k_pa_per_m } => (k_pa_per_m * delta_m, *k_pa_per_m),
            SpringLaw::Tabulated(SpringTable {
                w_m,
                p_pa,
                dp_pa_per_m,
                ..
            }) => {
                // a table has TABLE_POINTS ≥ 2 nodes (from_stack), so `last ≥ 1` and the
                // segment index `j ∈ [1, last]` below is in range
                let last = w_m.len() - 1;
                if delta_m >= w_m[last] {
                    return (
                        p_pa[last] + dp_pa_per_m[last] * (delta_m - w_m[last]),
                        dp_pa_per_m[last],
                    );
                }
                let j = w_m.partition_point(|&w| w <= delta_m).clamp(1, last);
                let (w0, w1) = (w_m[j - 1], w_m[j]);
                let h = w1 - w0;
                let t = (delta_m - w0) / h;
                let (p0, p1, m0, m1) = (
                    p_pa[j - 1],
                    p_pa[j],
                    dp_pa_per_m[j - 1] * h,
                    dp_pa_per_m[j] * h,
                );
                // cubic Hermite basis and its derivative
                let (t2, t3) = (t * t, t * t * t);
                let p = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
                    + (t3 - 2.0 * t2 + t) * m0
                    + (-2.0 * t3 + 3.0 * t2) * p1
                    + (t3 - t2) * m1;
                let dpdt = (6.0 * t2 - 6.0 * t) * p0
                    + (3.0 * t2 - 4.0 * t + 1.0) * m0
                    + (-6.0 * t2 + 6.0 * t) * p1
                    + (3.0 * t2 - 2.0 * t) * m1;
                (p, dpdt / h)
            }
        }
    }
}

/// `∫₀ᵘ H(t) dt` of the cubic Hermite segment with end values `(p0, p1)` and end slopes
/// `(m0, m1)` per unit `t` (the basis of [`SpringLaw::eval`] integrated term by term).
fn hermite_integral((p0, p1): (f64, f64), (m0, m1): (f64, f64), u: f64) -> f64 {
    let (u2, u3, u4) = (u * u, u * u * u, u * u * u * u);
    (0.5 * u4 - u3 + u) * p0
        + (0.25 * u4 - 2.0 / 3.0 * u3 + 0.5 * u2) * m0
        + (-0.5 * u4 + u3) * p1
        + (0.25 * u4 - u3 / 3.0) * m1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ladder::nonlinear::{NonlinearLayer, StressStrainLaw};

    #[test]
    fn tabulated_law_matches_the_exact_inverse_and_its_slope() {
        let stack = SeriesStack {
            layers: vec![
                NonlinearLayer {
                    law: StressStrainLaw::FoamDensification {
                        modulus_pa: 1.0e6,
                        densification_strain: 0.8,
                    },
                    thickness_m: 0.005,
                },
                NonlinearLayer {
                    law: StressStrainLaw::ExponentialTissue {
                        initial_modulus_pa: 50e3,
                        stiffening: 8.0,
                    },
                    thickness_m: 0.01,
                },
            ],
        };
        let law = SpringLaw::from_stack(&stack, 0.02);
        assert!(
            (law.initial_stiffness() - stack.initial_stiffness()).abs()
                < 1e-9 * stack.initial_stiffness()
        );
        for w in [1e-6, 1e-4, 1e-3, 3e-3, 6e-3, 9e-3] {
            let (p, dp) = law.eval(w);
            let exact = stack.pressure_at(w);
            assert!((p - exact).abs() < 1e-6 * exact, "w {w}: {p} vs {exact}");
            let h = 1e-9;
            let fd = (stack.pressure_at(w + h) - stack.pressure_at(w - h)) / (2.0 * h);
            assert!((dp - fd).abs() < 1e-4 * fd, "w {w}: slope {dp} vs {fd}");
        }
        // its energy is the integral of its pressure (Simpson on a fine grid of the exact law)
        for w in [1e-4, 2.5e-3, 9e-3] {
            let n = 2000;
            let h = w / n as f64;
            let simpson: f64 = (0..=n)
                .map(|i| {
                    let c = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    c * stack.pressure_at(i as f64 * h)
                })
                .sum::<f64>()
                * h
                / 3.0;
            let e = law.energy(w);
            assert!(
                (e - simpson).abs() < 1e-6 * simpson,
                "w {w}: {e} vs {simpson}"
            );
            let back = law.compression_at(law.eval(w).0);
            assert!((back - w).abs() < 1e-12, "w {w}: inverse {back}");
        }
        // a densifying stack: past its limit the law stays finite and increasing
        let foam = SeriesStack {
            layers: vec![stack.layers[0].clone()],
        };
        let lim = foam.deflection_limit();
        assert!((lim - 0.004).abs() < 1e-15);
        let law = SpringLaw::from_stack(&foam, 0.02);
        let (p1, _) = law.eval(lim);
        let (p2, _) = law.eval(1.1 * lim);
        assert!(p1.is_finite() && p2 > p1 && p1 > 100.0 * law.eval(0.5 * lim).0);
    }
}
