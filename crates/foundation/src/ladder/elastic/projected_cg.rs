//! Frictionless normal contact of a rigid indenter on a linear elastic surface, solved exactly
//! by a projected conjugate gradient (Polonsky & Keer, *Wear* 231 (1999) 206–219).
//!
//! # Equation
//!
//! Cells `i` with area (or width) `A_i`, pressure `p_i`, surface displacement `u = C p`
//! (into the body, [`super::influence`]), indenter face height `z_i ≥ 0` above its lowest
//! point, rigid approach `δ` (the depth at the first-contact point):
//!
//! ```text
//!     gap_i = u_i + z_i − δ ≥ 0,     p_i ≥ 0,     p_i · gap_i = 0.
//! ```
//!
//! These are the KKT conditions of `min ½ pᵀ(AC)p + pᵀA(z − δ)` over `p ≥ 0` (`AC` is
//! symmetric by Betti's reciprocity). Depth control fixes `δ`; load control fixes
//! `W = Σ A_i p_i` and `δ` is the multiplier of that constraint (Polonsky–Keer's mean-gap
//! shift). The conjugate directions live on the current contact set, in the `A`-weighted inner
//! product; cells that penetrate with zero pressure re-enter with a steepest-descent step and
//! reset the conjugacy. Units: SI (Pa, m).

use super::influence::ComplianceOperator;
use crate::SolveStatus;

/// What is prescribed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Rigid approach `δ` [m].
    Depth { approach_m: f64 },
    /// Total force `Σ A_i p_i` [N, or N/m in plane strain].
    Load { force: f64 },
}

/// Settings of the projected conjugate gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcgSettings {
    /// Stop when `Σ A|Δp| / Σ A p` falls below this (default 1e-8, range 1e-14..1e-2).
    pub tolerance: f64,
    /// Iteration cap (default 5000).
    pub max_iterations: usize,
}

impl Default for PcgSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            max_iterations: 5000,
        }
    }
}

/// Result of a contact solve.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSolution {
    /// Pressure per cell [Pa].
    pub pressure: Vec<f64>,
    /// Surface displacement per cell [m].
    pub displacement: Vec<f64>,
    /// Rigid approach [m] (given, or found under load control).
    pub approach_m: f64,
    pub status: SolveStatus,
    pub iterations: usize,
    /// Complementarity residual: max |gap| on the contact set and max penetration outside it,
    /// relative to the approach.
    pub residual: f64,
}

fn wdot(a: &[f64], x: &[f64], y: &[f64], mask: &[bool]) -> f64 {
    a.iter()
        .zip(x)
        .zip(y)
        .zip(mask)
        .filter(|(_, &m)| m)
        .map(|(((ai, xi), yi), _)| ai * xi * yi)
        .sum()
}

/// Solve the contact problem (module docs) for cells with areas `areas` and face heights
/// `profile` under `control`.
pub fn solve(
    op: &mut dyn ComplianceOperator,
    areas: &[f64],
    profile: &[f64],
    control: Control,
    settings: PcgSettings,
) -> ContactSolution {
    solve_from(op, areas, profile, control, settings, None)
}

/// [`solve`] warm-started from the pressures `initial` (e.g. the previous solve of a nearby
/// problem). Under depth control a warm start with at least one positive, finite pressure
/// replaces the default start `(δ − z)⁺/C_ii`; negative entries are clipped to zero. A warm
/// start of the wrong length, or without a positive pressure, is ignored.
pub fn solve_from(
    op: &mut dyn ComplianceOperator,
    areas: &[f64],
    profile: &[f64],
    control: Control,
    settings: PcgSettings,
    initial: Option<&[f64]>,
) -> ContactSolution {
    let n = op.len();
    let warm = initial
        .filter(|w| w.len() == n && w.iter().all(|v| v.is_finite()) && w.iter().any(|&v| v > 0.0));
    let mut p = vec![0.0; n];
    let mut u = vec![0.0; n];
    let no_contact = |u: Vec<f64>, approach: f64| ContactSolution {
        pressure: vec![0.0; n],
        displacement: u,
        approach_m: approach,
        status: SolveStatus::NoContact,
        iterations: 0,
        residual: 0.0,
    };
    let (depth, load) = match control {
        Control::Depth { approach_m } => (Some(approach_m), None),
        Control::Load { force } => (None, Some(force)),
    };
    match (depth, load) {
        (Some(d), _) => {
            if d <= 0.0 || !profile.iter().any(|&z| z < d) {
                return no_contact(u, d);
            }
            match warm {
                Some(w) => {
                    for (pi, &wi) in p.iter_mut().zip(w) {
                        *pi = wi.max(0.0);
                    }
                }
                None => {
                    for i in 0..n {
                        p[i] = (d - profile[i]).max(0.0) / op.diagonal(i).max(f64::MIN_POSITIVE);
                    }
                }
            }
        }
        (None, Some(w)) => {
            if w <= 0.0 {
                return no_contact(u, 0.0);
            }
            // Uniform start on the cells the indenter face covers.
            let covered = |z: f64| z < f64::MAX / 2.0;
            let total: f64 = areas
                .iter()
                .zip(profile)
                .filter(|(_, &z)| covered(z))
                .map(|(a, _)| a)
                .sum();
            if total <= 0.0 {
                return no_contact(u, 0.0);
            }
            for (v, &z) in p.iter_mut().zip(profile) {
                *v = if covered(z) { w / total } else { 0.0 };
            }
        }
        (None, None) => return no_contact(u, 0.0),
    }
    let mut gap = vec![0.0; n];
    let mut t = vec![0.0; n];
    let mut r = vec![0.0; n];
    let mut mask = vec![false; n];
    let mut g_old = 1.0;
    let mut reset = true;
    let mut status = SolveStatus::MaxIterations;
    let mut iterations = 0;
    let mut approach = depth.unwrap_or(0.0);
    for it in 0..settings.max_iterations {
        iterations = it + 1;
        op.apply(&p, &mut u);
        for i in 0..n {
            mask[i] = p[i] > 0.0;
            gap[i] = u[i] + profile[i] - depth.unwrap_or(0.0);
        }
        let area_c: f64 = areas
            .iter()
            .zip(&mask)
            .filter(|(_, &m)| m)
            .map(|(a, _)| a)
            .sum();
        if area_c <= 0.0 {
            status = SolveStatus::NoContact;
            break;
        }
        if load.is_some() {
            let mean = wdot(areas, &gap, &vec![1.0; n], &mask) / area_c;
            approach = mean;
            for g in gap.iter_mut() {
                *g -= mean;
            }
        }
        let g_now = wdot(areas, &gap, &gap, &mask);
        let beta = if reset { 0.0 } else { g_now / g_old };
        for i in 0..n {
            t[i] = if mask[i] { gap[i] + beta * t[i] } else { 0.0 };
        }
        g_old = g_now.max(f64::MIN_POSITIVE);
        op.apply(&t, &mut r);
        if load.is_some() {
            let mean = wdot(areas, &r, &vec![1.0; n], &mask) / area_c;
            for v in r.iter_mut() {
                *v -= mean;
            }
        }
        let denom = wdot(areas, &r, &t, &mask);
        if denom.is_nan() || denom <= 0.0 {
            status = SolveStatus::Converged;
            break;
        }
        let tau = wdot(areas, &gap, &t, &mask) / denom;
        let mut change = 0.0;
        let mut entered = false;
        for i in 0..n {
            let old = p[i];
            if mask[i] {
                p[i] = (p[i] - tau * t[i]).max(0.0);
            } else if gap[i] < 0.0 {
                p[i] = -tau * gap[i];
                entered = true;
            }
            change += areas[i] * (p[i] - old).abs();
        }
        reset = entered;
        if let Some(w) = load {
            let total: f64 = areas.iter().zip(&p).map(|(a, q)| a * q).sum();
            if total > 0.0 {
                for v in p.iter_mut() {
                    *v *= w / total;
                }
            }
        }
        let total: f64 = areas.iter().zip(&p).map(|(a, q)| a * q).sum();
        if total <= 0.0 {
            status = SolveStatus::NoContact;
            break;
        }
        if change / total < settings.tolerance {
            status = SolveStatus::Converged;
            break;
        }
    }
    op.apply(&p, &mut u);
    let scale = approach.abs().max(f64::MIN_POSITIVE);
    let mut residual: f64 = 0.0;
    for i in 0..n {
        let g = u[i] + profile[i] - approach;
        let v = if p[i] > 0.0 { g.abs() } else { (-g).max(0.0) };
        residual = residual.max(v / scale);
    }
    if status == SolveStatus::NoContact {
        return no_contact(u, approach);
    }
    ContactSolution {
        pressure: p,
        displacement: u,
        approach_m: approach,
        status,
        iterations,
        residual,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ladder::elastic::influence::DenseOperator;

    #[test]
    fn winkler_like_diagonal_operator_is_solved_exactly() {
        // C = c I: p = max(δ − z, 0)/c, converged in a step or two.
        let n = 21;
        let c = 2e-9;
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            m[i * n + i] = c;
        }
        let mut op = DenseOperator::new(n, m);
        let z: Vec<f64> = (0..n).map(|i| ((i as f64 - 10.0) * 1e-4).powi(2)).collect();
        let areas = vec![1e-4; n];
        let d = 2e-7;
        let s = solve(
            &mut op,
            &areas,
            &z,
            Control::Depth { approach_m: d },
            PcgSettings::default(),
        );
        assert_eq!(s.status, SolveStatus::Converged);
        for i in 0..n {
            let want = (d - z[i]).max(0.0) / c;
            assert!((s.pressure[i] - want).abs() < 1e-6 * want.max(1.0));
        }
    }

    #[test]
    fn no_contact_for_non_positive_depth() {
        let mut op = DenseOperator::new(1, vec![1.0]);
        let s = solve(
            &mut op,
            &[1.0],
            &[0.0],
            Control::Depth { approach_m: 0.0 },
            PcgSettings::default(),
        );
        assert_eq!(s.status, SolveStatus::NoContact);
        assert_eq!(s.pressure, vec![0.0]);
    }
}
