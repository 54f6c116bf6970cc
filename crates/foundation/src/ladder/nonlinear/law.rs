//! The compressive laws of nonlinear foundation layers (foam densification, strain-stiffening
//! soft tissue, a measured table) and their stacks in series; the contact solves that use them
//! are in [`super`].
//!
//! # Laws (compressive engineering strain `ε = w/h ≥ 0`, stress `σ ≥ 0` in compression)
//!
//! * **Linear**: `σ = M ε`.
//! * **Foam densification** (a cellular solid cannot compress past its solid fraction `φ_s`;
//!   Gibson & Ashby, *Cellular Solids*, 2nd ed. 1997, ch. 5, densification strain
//!   `ε_d ≈ 1 − φ_s`): `σ = M ε / (1 − ε/ε_d)`. Initial tangent `M`; tangent `M/(1 − ε/ε_d)²`
//!   rises without bound as `ε → ε_d`, so no strain ever reaches `ε_d`.
//! * **Exponential tissue** (Fung, *Biomechanics*, 1993, §7.5; the strain-stiffening of
//!   gluteal and limb tissue in `docs/sources.md` §2.2): `σ = (E₀/β)(e^{βε} − 1)`,
//!   initial modulus `E₀`, stiffening `β`.
//! * **Table**: a measured stress–strain curve through `(0, 0)`, piecewise linear and strictly
//!   increasing, extended past its last point with the last slope.
//!
//! Each law's strain energy density `W(ε) = ∫₀^ε σ` is convex (σ increasing).
//!
//! # Layers in series
//!
//! The same pressure `p` crosses every layer: `w(p) = Σ h_i ε_i(p)` with `ε_i = σ_i⁻¹(p)`,
//! which is increasing in `p`; its inverse `p(w)` is the foundation's nonlinear spring, and
//! `Ψ(w) = ∫₀^w p(s) ds` is convex. A limb soft-tissue layer in series with the foam is simply
//! one more layer of the stack.
//!
//! Units: SI (Pa, m).

use crate::FoundationError;

/// Bisection/Newton iterations for inverting a law.
const INVERSE_ITERATIONS: usize = 200;
/// Doublings that grow an inverse's upper bracket: 2100 span every positive `f64` (from the
/// smallest subnormal to overflow), so the cap only ends a bracket that can never close
/// (e.g. a zero start).
const BRACKET_DOUBLINGS: usize = 2100;
/// `ε(σ)` stops when `|σ(ε) − σ|` falls below this fraction of `σ`.
const STRAIN_RESIDUAL_REL: f64 = 1e-14;
/// ... or when its bracket is narrower than this fraction of its upper end.
const STRAIN_BRACKET_REL: f64 = 1e-15;
/// `p(w)` stops when `|w(p) − w|` falls below this fraction of `w`.
const DEFLECTION_RESIDUAL_REL: f64 = 1e-15;
/// ... or when its bracket is narrower than this fraction of its upper end.
const PRESSURE_BRACKET_REL: f64 = 1e-14;

/// A compressive stress–strain law (module docs).
#[derive(Debug, Clone, PartialEq)]
pub enum StressStrainLaw {
    /// `σ = M ε`.
    Linear {
        /// The (constrained) modulus `M` \[Pa\].
        modulus_pa: f64,
    },
    /// `σ = M ε / (1 − ε/ε_d)`.
    FoamDensification {
        /// The initial modulus `M` \[Pa\].
        modulus_pa: f64,
        /// The densification strain `ε_d`, in (0, 1].
        densification_strain: f64,
    },
    /// `σ = (E₀/β)(e^{βε} − 1)`.
    ExponentialTissue {
        /// The initial modulus `E₀` \[Pa\].
        initial_modulus_pa: f64,
        /// The stiffening exponent `β`, in (0, 100).
        stiffening: f64,
    },
    /// A measured curve through `(0, 0)`, piecewise linear, extended with its last slope.
    Table {
        /// Strains, strictly increasing, after 0.
        strain: Vec<f64>,
        /// Stresses at those strains \[Pa\], strictly increasing, after 0.
        stress_pa: Vec<f64>,
    },
}

impl StressStrainLaw {
    /// Check the law's parameters (the field names are this enum's).
    pub fn validate(&self) -> Result<(), FoundationError> {
        let bad = |field: &str, value: f64, valid: &str| {
            Err(FoundationError::InvalidField {
                field: field.into(),
                value,
                valid: valid.into(),
            })
        };
        match self {
            Self::Linear { modulus_pa } if !(*modulus_pa > 0.0 && modulus_pa.is_finite()) => {
                bad("modulus_pa", *modulus_pa, "> 0")
            }
            Self::FoamDensification {
                modulus_pa,
                densification_strain,
            } => {
                if !(*modulus_pa > 0.0 && modulus_pa.is_finite()) {
                    bad("modulus_pa", *modulus_pa, "> 0")
                } else if !(*densification_strain > 0.0 && *densification_strain <= 1.0) {
                    bad("densification_strain", *densification_strain, "in (0, 1]")
                } else {
                    Ok(())
                }
            }
            Self::ExponentialTissue {
                initial_modulus_pa,
                stiffening,
            } => {
                if !(*initial_modulus_pa > 0.0 && initial_modulus_pa.is_finite()) {
                    bad("initial_modulus_pa", *initial_modulus_pa, "> 0")
                } else if !(*stiffening > 0.0 && *stiffening < 100.0) {
                    bad("stiffening", *stiffening, "in (0, 100)")
                } else {
                    Ok(())
                }
            }
            Self::Table { strain, stress_pa } => {
                if strain.len() != stress_pa.len() || strain.is_empty() {
                    return bad(
                        "strain",
                        strain.len() as f64,
                        "as many points as stress_pa, ≥ 1",
                    );
                }
                let mut prev = (0.0, 0.0);
                for (i, (&e, &s)) in strain.iter().zip(stress_pa).enumerate() {
                    if !(e > prev.0 && s > prev.1 && e.is_finite() && s.is_finite()) {
                        return bad(
                            &format!("strain[{i}]/stress_pa[{i}]"),
                            e,
                            "strictly increasing in both strain and stress, after (0, 0)",
                        );
                    }
                    prev = (e, s);
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// Largest admissible strain (`ε_d` for foam, `+∞` otherwise).
    pub(crate) fn strain_limit(&self) -> f64 {
        match self {
            Self::FoamDensification {
                densification_strain,
                ..
            } => *densification_strain,
            _ => f64::INFINITY,
        }
    }

    /// `σ(ε)` \[Pa\].
    pub fn stress(&self, strain: f64) -> f64 {
        let e = strain.max(0.0);
        match self {
            Self::Linear { modulus_pa } => modulus_pa * e,
            Self::FoamDensification {
                modulus_pa,
                densification_strain,
            } => {
                let r = e / densification_strain;
                if r >= 1.0 {
                    f64::INFINITY
                } else {
                    modulus_pa * e / (1.0 - r)
                }
            }
            Self::ExponentialTissue {
                initial_modulus_pa,
                stiffening,
            } => initial_modulus_pa / stiffening * (stiffening * e).exp_m1(),
            Self::Table { strain, stress_pa } => {
                let (e0, s0, slope) = table_segment(strain, stress_pa, e);
                s0 + slope * (e - e0)
            }
        }
    }

    /// `dσ/dε` \[Pa\].
    pub fn tangent(&self, strain: f64) -> f64 {
        let e = strain.max(0.0);
        match self {
            Self::Linear { modulus_pa } => *modulus_pa,
            Self::FoamDensification {
                modulus_pa,
                densification_strain,
            } => {
                let r = e / densification_strain;
                if r >= 1.0 {
                    f64::INFINITY
                } else {
                    modulus_pa / ((1.0 - r) * (1.0 - r))
                }
            }
            Self::ExponentialTissue {
                initial_modulus_pa,
                stiffening,
            } => initial_modulus_pa * (stiffening * e).exp(),
            Self::Table { strain, stress_pa } => table_segment(strain, stress_pa, e).2,
        }
    }

    /// Strain `ε` at stress `σ` (inverse of [`Self::stress`]), by safeguarded Newton.
    pub(crate) fn strain_at(&self, stress_pa: f64) -> f64 {
        if stress_pa <= 0.0 {
            return 0.0;
        }
        let limit = self.strain_limit();
        let lo = 0.0;
        let hi = if limit.is_finite() {
            limit
        } else {
            let mut h = stress_pa / self.tangent(0.0);
            for _ in 0..BRACKET_DOUBLINGS {
                if self.stress(h) >= stress_pa {
                    break;
                }
                h *= 2.0;
            }
            h
        };
        let tol = (STRAIN_RESIDUAL_REL, STRAIN_BRACKET_REL);
        newton_in_bracket(
            (lo, hi),
            stress_pa,
            |e| self.stress(e),
            |e| self.tangent(e),
            tol,
        )
    }
}

/// `(ε₀, σ₀, slope)` of the table segment containing `e` (first segment from `(0, 0)`).
fn table_segment(strain: &[f64], stress: &[f64], e: f64) -> (f64, f64, f64) {
    let mut prev = (0.0, 0.0);
    for (&ei, &si) in strain.iter().zip(stress) {
        if e <= ei {
            return (prev.0, prev.1, (si - prev.1) / (ei - prev.0));
        }
        prev = (ei, si);
    }
    // Past the last point: the last slope.
    let n = strain.len();
    if n == 0 {
        // an empty table (refused by validate) carries no stress
        return (0.0, 0.0, 0.0);
    }
    let (e0, s0) = if n >= 2 {
        (strain[n - 2], stress[n - 2])
    } else {
        (0.0, 0.0)
    };
    let slope = (stress[n - 1] - s0) / (strain[n - 1] - e0);
    (strain[n - 1], stress[n - 1], slope)
}

/// A layer of a nonlinear stack: law and thickness \[m\].
#[derive(Debug, Clone, PartialEq)]
pub struct NonlinearLayer {
    /// The layer's compressive law.
    pub law: StressStrainLaw,
    /// Thickness `h` \[m\].
    pub thickness_m: f64,
}

/// Layers in series (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesStack {
    /// The layers, skin side first.
    pub layers: Vec<NonlinearLayer>,
}

impl SeriesStack {
    /// Total deflection `w(p)` \[m\] under pressure `p` \[Pa\].
    pub(crate) fn deflection(&self, pressure_pa: f64) -> f64 {
        self.layers
            .iter()
            .map(|l| l.thickness_m * l.law.strain_at(pressure_pa))
            .sum()
    }

    /// `dw/dp` [m/Pa] = Σ h_i / σ_i'(ε_i).
    pub fn compliance(&self, pressure_pa: f64) -> f64 {
        self.layers
            .iter()
            .map(|l| l.thickness_m / l.law.tangent(l.law.strain_at(pressure_pa)))
            .sum()
    }

    /// Largest deflection the stack can take (`Σ h_i ε_d,i`), `+∞` without densifying layers.
    pub(crate) fn deflection_limit(&self) -> f64 {
        self.layers
            .iter()
            .map(|l| l.thickness_m * l.law.strain_limit())
            .sum()
    }

    /// Initial (small-strain) stiffness `1/Σ h_i/σ_i'(0)` [Pa/m].
    pub(crate) fn initial_stiffness(&self) -> f64 {
        1.0 / self.compliance(0.0)
    }

    /// Pressure `p(w)` at deflection `w` \[m\] (inverse of [`Self::deflection`]).
    pub(crate) fn pressure_at(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        if w >= self.deflection_limit() {
            return f64::INFINITY;
        }
        let mut lo = 0.0;
        let mut hi = w * self.initial_stiffness();
        for _ in 0..BRACKET_DOUBLINGS {
            if self.deflection(hi) >= w {
                break;
            }
            lo = hi;
            hi *= 2.0;
        }
        let tol = (DEFLECTION_RESIDUAL_REL, PRESSURE_BRACKET_REL);
        newton_in_bracket(
            (lo, hi),
            w,
            |p| self.deflection(p),
            |p| self.compliance(p),
            tol,
        )
    }

    /// Tangent stiffness `dp/dw` at deflection `w` [Pa/m].
    pub(crate) fn tangent_stiffness(&self, w: f64) -> f64 {
        1.0 / self.compliance(self.pressure_at(w))
    }

    /// Stored energy per area `Ψ(w) = ∫₀^w p(s) ds` [J/m²] (Gauss–Legendre on `[0, w]`).
    pub fn energy(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        // Ψ = w p − ∫₀^p w(q) dq (integration by parts) is better conditioned near
        // densification, but the direct form is exact enough on the admissible range.
        let gl = crate::ladder::special::gauss_legendre(16);
        gl.iter()
            .map(|(x, wt)| 0.5 * w * wt * self.pressure_at(0.5 * w * (x + 1.0)))
            .sum()
    }
}

/// Solve `value(x) = target` for `x` in the bracket `(lo, hi)` (`value` increasing, `slope` its
/// derivative) by Newton's method safeguarded by bisection: a Newton step that leaves the
/// bracket is replaced by the midpoint. Stops when `|value − target| ≤ residual_rel · target`,
/// when the bracket is narrower than `bracket_rel · hi`, or after [`INVERSE_ITERATIONS`].
fn newton_in_bracket(
    (mut lo, mut hi): (f64, f64),
    target: f64,
    value: impl Fn(f64) -> f64,
    slope: impl Fn(f64) -> f64,
    (residual_rel, bracket_rel): (f64, f64),
) -> f64 {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..INVERSE_ITERATIONS {
        let f = value(x) - target;
        if f.abs() <= residual_rel * target {
            return x;
        }
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let newton = x - f / slope(x);
        x = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (hi - lo) < bracket_rel * hi {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laws() -> Vec<StressStrainLaw> {
        vec![
            StressStrainLaw::Linear { modulus_pa: 2e5 },
            StressStrainLaw::FoamDensification {
                modulus_pa: 3e5,
                densification_strain: 0.7,
            },
            StressStrainLaw::ExponentialTissue {
                initial_modulus_pa: 3e4,
                stiffening: 8.0,
            },
            StressStrainLaw::Table {
                strain: vec![0.1, 0.3, 0.5],
                stress_pa: vec![1e4, 5e4, 2e5],
            },
        ]
    }

    #[test]
    fn tangents_match_finite_differences() {
        for law in laws() {
            for &e in &[0.05, 0.2, 0.45, 0.6] {
                let h = 1e-6;
                let fd = (law.stress(e + h) - law.stress(e - h)) / (2.0 * h);
                let t = law.tangent(e);
                assert!((fd - t).abs() < 1e-5 * t, "{law:?} ε {e}: {fd} vs {t}");
            }
        }
    }

    #[test]
    fn inverse_round_trips() {
        for law in laws() {
            for &e in &[1e-4, 0.1, 0.4, 0.65] {
                let back = law.strain_at(law.stress(e));
                assert!(
                    (back - e).abs() < 1e-9 * e.max(1e-3),
                    "{law:?}: {e} → {back}"
                );
            }
        }
    }

    #[test]
    fn foam_never_compresses_past_densification() {
        let law = StressStrainLaw::FoamDensification {
            modulus_pa: 1e5,
            densification_strain: 0.6,
        };
        for &p in &[1e3, 1e6, 1e9, 1e12] {
            assert!(law.strain_at(p) < 0.6);
        }
    }

    #[test]
    fn series_stack_tangent_and_energy_are_consistent() {
        let stack = SeriesStack {
            layers: vec![
                NonlinearLayer {
                    law: laws()[1].clone(),
                    thickness_m: 0.004,
                },
                NonlinearLayer {
                    law: laws()[2].clone(),
                    thickness_m: 0.01,
                },
            ],
        };
        for &w in &[1e-4, 1e-3, 2.5e-3] {
            let h = 1e-8;
            let fd = (stack.pressure_at(w + h) - stack.pressure_at(w - h)) / (2.0 * h);
            let t = stack.tangent_stiffness(w);
            assert!((fd / t - 1.0).abs() < 1e-5, "w {w}: {fd} vs {t}");
            let fd_e = (stack.energy(w + 1e-7) - stack.energy(w - 1e-7)) / 2e-7;
            let p = stack.pressure_at(w);
            assert!((fd_e / p - 1.0).abs() < 1e-5, "w {w}: {fd_e} vs {p}");
        }
    }
}
