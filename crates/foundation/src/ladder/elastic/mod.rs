//! Layered-elastic and half-space indentation: grid, influence coefficients, exact contact.
//!
//! # Method
//!
//! Cylinder (plane strain): `2n+1` strips of width `Δ` centred on the first-contact point,
//! Toeplitz influence coefficients (`influence::plane_strain_coefficients`) applied by a
//! zero-padded FFT, so the answer does not depend on the grid's extent as long as the contact
//! lies inside it. Sphere and flat punch (axisymmetric): `n` rings; the ring matrix is exact
//! for axisymmetric pressure (elliptic integrals plus a Hankel integral for layers), which is
//! why cuff uses rings rather than a 2D FFT grid: the same accuracy with `n` instead of `n²`
//! unknowns, and no square-cell staircase at the contact edge.
//! Contact by `projected_cg::solve` (Polonsky–Keer).
//!
//! The grid adapts: it starts at 1.25 × the expected half-width, grows by 1.5 when the contact
//! reaches its last cell and is refined when the contact turns out much smaller than expected,
//! so the resolution is `Fidelity::cells_per_half_width` cells across the actual contact.
//!
//! Contact half-width: the pressure of a smooth frictionless contact falls like `√(a − x)` at
//! the edge, so `a` is where the straight line through `p²` of the last two contact cells
//! reaches zero. Units: SI.

pub(crate) mod grid_operator;
pub(crate) mod influence;
pub mod kernel;
pub(crate) mod projected_cg;

pub use projected_cg::Control;

use super::solved::Solved;
use super::{Indenter, DOMAIN_OVER_CONTACT, RADIUS_MARGIN};
use crate::Fidelity;
use crate::FoundationError;
use crate::SolveStatus;
use influence::{
    axisymmetric_matrix, plane_strain_coefficients, ComplianceOperator, DenseOperator,
    ToeplitzOperator,
};
use kernel::Compliance;
use projected_cg::PcgSettings;

/// Growth of the domain when the contact reaches its edge.
const DOMAIN_GROWTH: f64 = 1.5;
/// Refine when the contact is smaller than this fraction of the expected half-width.
const REFINE_BELOW: f64 = 0.8;
/// Rounding guard of the cell count: a ratio a few ulps above an integer must not add a cell
/// (so that scaling the modulus cannot change the grid).
const CELL_COUNT_ROUNDING: f64 = 1e-6;
/// Adaptation passes before giving up with the last answer.
const MAX_PASSES: usize = 8;

/// Outermost contact cell on the positive side, as an index into `p` (`None` if no contact).
pub(crate) fn outermost_contact(p: &[f64], start: usize) -> Option<usize> {
    (start..p.len()).rev().find(|&i| p[i] > 0.0)
}

/// The `√(a − x)` edge estimate between cells `k−1` and `k` (module docs).
pub(crate) fn sqrt_edge(x: &[f64], p: &[f64], k: usize, dx: f64) -> f64 {
    if k == 0 {
        return x[0] + 0.5 * dx;
    }
    let (p1, p2) = (p[k - 1] * p[k - 1], p[k] * p[k]);
    if p1 > p2 {
        (x[k] + dx * p2 / (p1 - p2)).min(x[k] + dx)
    } else {
        x[k] + 0.5 * dx
    }
}

/// Solve an elastic (layered or half-space) indentation. `expected_half_width_m` sizes the
/// first grid; the grid then adapts (module docs).
pub fn solve(
    indenter: &Indenter,
    compliance: &Compliance,
    control: Control,
    fidelity: Fidelity,
    expected_half_width_m: f64,
) -> Result<Solved, FoundationError> {
    if indenter.is_plane_strain() {
        if let (Compliance::HalfSpace { .. }, Control::Depth { .. }) = (compliance, control) {
            return Err(FoundationError::Unsupported {
                model: "HalfSpace".into(),
                reason: "a plane-strain half-space has no displacement datum, so a \
                         depth-controlled cylinder is undefined; give the body a finite \
                         thickness (BondedLayers) or use a sphere"
                    .into(),
            });
        }
    }
    let settings = PcgSettings {
        tolerance: fidelity.solver_tolerance(),
        ..PcgSettings::default()
    };
    let cells = fidelity.cells_per_half_width();
    let radius = indenter.radius_m();
    let mut a_cur = expected_half_width_m.max(f64::MIN_POSITIVE);
    let mut refined = 0;
    let mut last: Option<Solved> = None;
    for _ in 0..MAX_PASSES {
        let punch = matches!(indenter, Indenter::FlatPunch { .. });
        let mut extent = if punch {
            radius
        } else {
            DOMAIN_OVER_CONTACT * a_cur
        };
        let capped = !punch && extent >= radius;
        if capped {
            extent = radius * (1.0 - RADIUS_MARGIN);
        }
        let solved = if indenter.is_plane_strain() {
            let n = cell_count(cells, extent / a_cur);
            let dx = extent / (n as f64 + 0.5);
            let x: Vec<f64> = (0..2 * n + 1).map(|i| (i as f64 - n as f64) * dx).collect();
            let z: Vec<f64> = x
                .iter()
                .map(|&s| indenter.profile(s).unwrap_or(f64::MAX))
                .collect();
            let coeffs = plane_strain_coefficients(compliance, dx, 2 * n + 1);
            let mut op = ToeplitzOperator::new(coeffs);
            let areas = vec![dx; 2 * n + 1];
            finish(&mut op, x, areas, &z, control, settings, dx, n)
        } else {
            let n = if punch {
                cells
            } else {
                cell_count(cells, extent / a_cur)
            };
            let dr = extent / n as f64;
            let r: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * dr).collect();
            let z: Vec<f64> = r
                .iter()
                .map(|&s| indenter.profile(s).unwrap_or(f64::MAX))
                .collect();
            let areas: Vec<f64> = (0..n)
                .map(|i| std::f64::consts::PI * dr * dr * (2.0 * i as f64 + 1.0))
                .collect();
            let m = axisymmetric_matrix(compliance, dr, n);
            let mut op = DenseOperator::new(n, m);
            finish(&mut op, r, areas, &z, control, settings, dr, 0)
        };
        if punch || solved.status == SolveStatus::NoContact {
            return Ok(solved);
        }
        let reaches_edge = solved.pressure_pa.last().is_some_and(|&p| p > 0.0);
        if reaches_edge {
            if capped {
                return Err(FoundationError::ContactBeyondIndenter {
                    reason: format!(
                        "the contact half-width would exceed the indenter radius {radius} m"
                    ),
                });
            }
            a_cur = DOMAIN_GROWTH * extent;
            last = Some(solved);
            continue;
        }
        if solved.contact_half_width_m < REFINE_BELOW * a_cur && refined < 3 {
            a_cur = quantise_up(solved.contact_half_width_m);
            refined += 1;
            last = Some(solved);
            continue;
        }
        return Ok(solved);
    }
    last.ok_or_else(|| FoundationError::SolverFailed {
        what: "elastic contact".into(),
        status: "no grid pass completed".into(),
    })
}

/// Cells for `ratio` expected half-widths at `cells` per half-width, immune to rounding noise
/// in `ratio` (so that scaling the modulus cannot change the grid).
fn cell_count(cells: usize, ratio: f64) -> usize {
    // ratio = extent / a_cur ≤ DOMAIN_OVER_CONTACT (solve), so the count is bounded by the preset
    ((cells as f64 * ratio - CELL_COUNT_ROUNDING).ceil() as usize).max(2)
}

/// Round a length up to the ladder `2^{k/8}` so nearby estimates share one grid.
fn quantise_up(length: f64) -> f64 {
    ((8.0 * length.log2()).ceil() / 8.0).exp2()
}

#[allow(clippy::too_many_arguments)]
fn finish(
    op: &mut dyn ComplianceOperator,
    positions: Vec<f64>,
    areas: Vec<f64>,
    z: &[f64],
    control: Control,
    settings: PcgSettings,
    dx: f64,
    centre: usize,
) -> Solved {
    let sol = projected_cg::solve(op, &areas, z, control, settings);
    let force: f64 = areas.iter().zip(&sol.pressure).map(|(a, p)| a * p).sum();
    let p_max = sol.pressure.iter().cloned().fold(0.0, f64::max);
    let half_width = match outermost_contact(&sol.pressure, centre) {
        Some(k) => sqrt_edge(&positions, &sol.pressure, k, dx),
        None => 0.0,
    };
    Solved {
        positions_m: positions,
        pressure_pa: sol.pressure,
        areas,
        force,
        p_max_pa: p_max,
        contact_half_width_m: half_width,
        approach_m: sol.approach_m,
        status: sol.status,
        iterations: sol.iterations,
        residual: sol.residual,
    }
}
