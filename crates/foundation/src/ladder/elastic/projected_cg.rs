//! Frictionless normal contact of a rigid indenter on a linear elastic surface, solved exactly
//! by a projected conjugate gradient (Polonsky & Keer, *Wear* 231 (1999) 206–219).
//!
//! # Equation
//!
//! Cells `i` with area (or width) `A_i`, pressure `p_i`, surface displacement `u = C p`
//! (into the body, `elastic::influence`), indenter face height `z_i ≥ 0` above its lowest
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

/// Default relative pressure change `Σ A|Δp| / Σ A p` at which the iteration stops.
pub(crate) const DEFAULT_TOLERANCE: f64 = 1e-8;
/// Default iteration budget.
pub(crate) const DEFAULT_MAX_ITERATIONS: usize = 5000;

/// What is prescribed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Rigid approach `δ` \[m\].
    Depth {
        /// The approach \[m\].
        approach_m: f64,
    },
    /// Total force `Σ A_i p_i` [N, or N/m in plane strain].
    Load {
        /// The force [N, or N/m in plane strain].
        force: f64,
    },
}

/// Settings of the projected conjugate gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PcgSettings {
    /// Stop when `Σ A|Δp| / Σ A p` falls below this (default 1e-8, range 1e-14..1e-2).
    pub tolerance: f64,
    /// Iteration cap (default 5000).
    pub max_iterations: usize,
}

impl Default for PcgSettings {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

/// Result of a contact solve.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ContactSolution {
    /// Pressure per cell \[Pa\].
    pub pressure: Vec<f64>,
    /// Surface displacement per cell \[m\].
    pub displacement: Vec<f64>,
    /// Rigid approach \[m\] (given, or found under load control).
    pub approach_m: f64,
    /// How the iteration ended.
    pub status: SolveStatus,
    /// Iterations taken.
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

/// `Σ_{mask} a_i x_i` (the `A`-weighted sum of `x` over the contact set).
fn wsum(a: &[f64], x: &[f64], mask: &[bool]) -> f64 {
    a.iter()
        .zip(x)
        .zip(mask)
        .filter(|(_, &m)| m)
        .map(|((ai, xi), _)| ai * xi)
        .sum()
}

/// The buffers of one projected-CG solve, owned by a caller that solves repeatedly (the cuff
/// contact, once per pose), so a solve allocates nothing once they have grown to the grid.
#[derive(Debug, Clone, Default)]
pub(crate) struct PcgWorkspace {
    /// Pressure per cell \[Pa\]: the answer after [`solve_in`].
    pub pressure: Vec<f64>,
    /// Surface displacement per cell \[m\] of that pressure.
    pub displacement: Vec<f64>,
    gap: Vec<f64>,
    direction: Vec<f64>,
    response: Vec<f64>,
    mask: Vec<bool>,
}

impl PcgWorkspace {
    fn resize(&mut self, n: usize) {
        for v in [
            &mut self.pressure,
            &mut self.displacement,
            &mut self.gap,
            &mut self.direction,
            &mut self.response,
        ] {
            v.clear();
            v.resize(n, 0.0);
        }
        self.mask.clear();
        self.mask.resize(n, false);
    }
}

/// How a [`solve_in`] ended; the pressures and displacements are in its workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PcgOutcome {
    /// Rigid approach \[m\] (given, or found under load control).
    pub approach_m: f64,
    /// How the iteration ended.
    pub status: SolveStatus,
    /// Iterations taken.
    pub iterations: usize,
    /// Complementarity residual, as [`ContactSolution::residual`].
    pub residual: f64,
}

/// Solve the contact problem (module docs) for cells with areas `areas` and face heights
/// `profile` under `control`.
pub(crate) fn solve(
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
pub(crate) fn solve_from(
    op: &mut dyn ComplianceOperator,
    areas: &[f64],
    profile: &[f64],
    control: Control,
    settings: PcgSettings,
    initial: Option<&[f64]>,
) -> ContactSolution {
    let mut ws = PcgWorkspace::default();
    let out = solve_in(op, areas, profile, control, settings, initial, &mut ws);
    ContactSolution {
        pressure: ws.pressure,
        displacement: ws.displacement,
        approach_m: out.approach_m,
        status: out.status,
        iterations: out.iterations,
        residual: out.residual,
    }
}

/// [`solve_from`] in the caller's workspace: the pressures and displacements are left in
/// `ws.pressure` and `ws.displacement` (zero pressure when nothing touches).
pub(crate) fn solve_in(
    op: &mut dyn ComplianceOperator,
    areas: &[f64],
    profile: &[f64],
    control: Control,
    settings: PcgSettings,
    initial: Option<&[f64]>,
    ws: &mut PcgWorkspace,
) -> PcgOutcome {
    let n = op.len();
    ws.resize(n);
    let no_contact = |approach_m: f64| PcgOutcome {
        approach_m,
        status: SolveStatus::NoContact,
        iterations: 0,
        residual: 0.0,
    };
    if let Err(approach) = start(op, areas, profile, control, initial, &mut ws.pressure) {
        ws.pressure.iter_mut().for_each(|p| *p = 0.0);
        return no_contact(approach);
    }
    let (status, iterations, approach) = iterate(op, areas, profile, control, settings, ws);
    let p = &ws.pressure;
    let u = &mut ws.displacement;
    op.apply(p, u);
    let scale = approach.abs().max(f64::MIN_POSITIVE);
    let mut residual: f64 = 0.0;
    for i in 0..n {
        let g = u[i] + profile[i] - approach;
        let v = if p[i] > 0.0 { g.abs() } else { (-g).max(0.0) };
        residual = residual.max(v / scale);
    }
    if status == SolveStatus::NoContact {
        ws.pressure.iter_mut().for_each(|p| *p = 0.0);
        return no_contact(approach);
    }
    PcgOutcome {
        approach_m: approach,
        status,
        iterations,
        residual,
    }
}

/// The starting pressures into `p` (module docs of [`solve_from`]), or `Err(approach)` when
/// nothing can touch (a non-positive depth or load, or no cell under the indenter face).
fn start(
    op: &dyn ComplianceOperator,
    areas: &[f64],
    profile: &[f64],
    control: Control,
    initial: Option<&[f64]>,
    p: &mut [f64],
) -> Result<(), f64> {
    let n = p.len();
    let warm = initial
        .filter(|w| w.len() == n && w.iter().all(|v| v.is_finite()) && w.iter().any(|&v| v > 0.0));
    match control {
        Control::Depth { approach_m: d } => {
            if d <= 0.0 || !profile.iter().any(|&z| z < d) {
                return Err(d);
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
        Control::Load { force: w } => {
            if w <= 0.0 {
                return Err(0.0);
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
                return Err(0.0);
            }
            for (v, &z) in p.iter_mut().zip(profile) {
                *v = if covered(z) { w / total } else { 0.0 };
            }
        }
    }
    Ok(())
}

/// The projected CG iterations from the pressures in `ws.pressure` (module docs), at most
/// `settings.max_iterations` of them. Returns (status, iterations, approach).
fn iterate(
    op: &mut dyn ComplianceOperator,
    areas: &[f64],
    profile: &[f64],
    control: Control,
    settings: PcgSettings,
    ws: &mut PcgWorkspace,
) -> (SolveStatus, usize, f64) {
    let n = op.len();
    let (depth, load) = match control {
        Control::Depth { approach_m } => (Some(approach_m), None),
        Control::Load { force } => (None, Some(force)),
    };
    let PcgWorkspace {
        pressure: p,
        displacement: u,
        gap,
        direction: t,
        response: r,
        mask,
    } = ws;
    let mut g_old = 1.0;
    let mut reset = true;
    let mut status = SolveStatus::MaxIterations;
    let mut iterations = 0;
    let mut approach = depth.unwrap_or(0.0);
    for it in 0..settings.max_iterations {
        iterations = it + 1;
        op.apply(p, u);
        for i in 0..n {
            mask[i] = p[i] > 0.0;
            gap[i] = u[i] + profile[i] - depth.unwrap_or(0.0);
        }
        let area_c: f64 = areas
            .iter()
            .zip(mask.iter())
            .filter(|(_, &m)| m)
            .map(|(a, _)| a)
            .sum();
        if area_c <= 0.0 {
            status = SolveStatus::NoContact;
            break;
        }
        if load.is_some() {
            let mean = wsum(areas, gap, mask) / area_c;
            approach = mean;
            for g in gap.iter_mut() {
                *g -= mean;
            }
        }
        let g_now = wdot(areas, gap, gap, mask);
        let beta = if reset { 0.0 } else { g_now / g_old };
        for i in 0..n {
            t[i] = if mask[i] { gap[i] + beta * t[i] } else { 0.0 };
        }
        g_old = g_now.max(f64::MIN_POSITIVE);
        op.apply(t, r);
        if load.is_some() {
            let mean = wsum(areas, r, mask) / area_c;
            for v in r.iter_mut() {
                *v -= mean;
            }
        }
        let denom = wdot(areas, r, t, mask);
        if denom.is_nan() || denom <= 0.0 {
            status = SolveStatus::Converged;
            break;
        }
        let tau = wdot(areas, gap, t, mask) / denom;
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
            let total: f64 = areas.iter().zip(p.iter()).map(|(a, q)| a * q).sum();
            if total > 0.0 {
                for v in p.iter_mut() {
                    *v *= w / total;
                }
            }
        }
        let total: f64 = areas.iter().zip(p.iter()).map(|(a, q)| a * q).sum();
        if total <= 0.0 {
            status = SolveStatus::NoContact;
            break;
        }
        if change / total < settings.tolerance {
            status = SolveStatus::Converged;
            break;
        }
    }
    (status, iterations, approach)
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
        for (p, zi) in s.pressure.iter().zip(&z) {
            let want = (d - zi).max(0.0) / c;
            assert!((p - want).abs() < 1e-6 * want.max(1.0));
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
