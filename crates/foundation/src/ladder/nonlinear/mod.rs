//! Nonlinear foundation materials: foam densification and strain-stiffening soft tissue,
//! layered in series, solved as a sequence of convex problems.
//!
//! The laws and stacks are in [`law`]; see its docs for the equations.
//!
//! # Contact as a sequence of convex problems
//!
//! Winkler: `p_i = p(δ⁺_i)`, explicit. Pasternak (`G` from [`super::pasternak`] on the
//! initial moduli): `min Σ A_i Ψ(w_i) + ½ G ∫|∇w|²` subject to `w_i ≥ δ − z_i`, convex; each
//! Newton step is the convex QP of the second-order model of `Ψ` at the current iterate
//! (Clarabel), followed by a backtracking line search on the true objective that keeps every
//! `w_i` below the densification limit. Units: SI.

pub mod law;

pub use law::{NonlinearLayer, SeriesStack, StressStrainLaw};

use super::pasternak::{
    foundation_qp, CELLS_PER_DECAY_LENGTH, CONTACT_THRESHOLD, DECAY_LENGTHS, MAX_CELLS,
};
use super::solved::Solved;
use super::winkler::grid;
use super::{Indenter, DOMAIN_OVER_CONTACT, RADIUS_MARGIN};
use crate::Fidelity;
use crate::FoundationError;
use crate::SolveStatus;

/// Newton steps of the nonlinear Pasternak solve.
const SQP_ITERATIONS: usize = 60;
/// Stop when the relative deflection update falls below this.
const SQP_TOLERANCE: f64 = 1e-9;
/// Step halvings of the backtracking line search before the step counts as no descent.
const LINE_SEARCH_HALVINGS: usize = 40;
/// A trial is a descent when it raises the objective by no more than this fraction of it
/// (rounding in the energy quadrature).
const DESCENT_SLACK: f64 = 1e-14;
/// Floor of the tangent stiffness in the quadratic model, relative to the initial stiffness
/// (keeps the QP strictly convex where a table's slope vanishes).
const TANGENT_FLOOR: f64 = 1e-12;

fn check_depth(stack: &SeriesStack, depth_m: f64) -> Result<(), FoundationError> {
    for l in &stack.layers {
        l.law.validate()?;
    }
    let limit = stack.deflection_limit();
    if depth_m >= limit {
        return Err(FoundationError::InvalidField {
            field: "depth_mm".into(),
            value: depth_m * 1e3,
            valid: format!(
                "< the densification limit Σ h ε_d = {} mm (foam cannot compress past its \
                 solid fraction)",
                limit * 1e3
            ),
        });
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn summarise(
    positions: Vec<f64>,
    areas: Vec<f64>,
    pressure: Vec<f64>,
    half_width: f64,
    depth_m: f64,
    status: SolveStatus,
    iterations: usize,
    residual: f64,
) -> Solved {
    let force = areas.iter().zip(&pressure).map(|(a, p)| a * p).sum();
    let p_max = pressure.iter().cloned().fold(0.0, f64::max);
    Solved {
        positions_m: positions,
        pressure_pa: pressure,
        areas,
        force,
        p_max_pa: p_max,
        contact_half_width_m: half_width,
        approach_m: depth_m,
        status,
        iterations,
        residual,
    }
}

/// Nonlinear Winkler indentation: `p_i = p(δ⁺_i)`.
pub fn winkler(
    indenter: &Indenter,
    stack: &SeriesStack,
    depth_m: f64,
    fidelity: Fidelity,
) -> Result<Solved, FoundationError> {
    check_depth(stack, depth_m)?;
    let a = indenter.overlap_half_width(depth_m);
    let extent = match indenter {
        Indenter::FlatPunch { radius_m } => *radius_m,
        _ => (DOMAIN_OVER_CONTACT * a).min(indenter.radius_m() * (1.0 - RADIUS_MARGIN)),
    };
    let g = grid(
        indenter,
        extent,
        fidelity.cells_per_half_width() as f64 / a.max(f64::MIN_POSITIVE),
    )?;
    let pressure: Vec<f64> = g
        .profile
        .iter()
        .map(|z| z.map_or(0.0, |z| stack.pressure_at((depth_m - z).max(0.0))))
        .collect();
    Ok(summarise(
        g.positions,
        g.areas,
        pressure,
        a,
        depth_m,
        SolveStatus::Converged,
        1,
        0.0,
    ))
}

/// Backtracking from `w` towards the QP's answer `target` on the true `objective`, staying
/// below the densification limit `w_limit`: the first of the steps `1, ½, ¼, …` (at most
/// [`LINE_SEARCH_HALVINGS`]) that does not raise it, or `None` (no descent).
fn backtrack(
    w: &[f64],
    target: &[f64],
    objective: &dyn Fn(&[f64]) -> f64,
    w_limit: f64,
) -> Option<Vec<f64>> {
    let f0 = objective(w);
    let mut step = 1.0;
    for _ in 0..LINE_SEARCH_HALVINGS {
        let trial: Vec<f64> = w
            .iter()
            .zip(target)
            .map(|(a, b)| a + step * (b - a))
            .collect();
        let admissible = trial.iter().all(|&t| t < w_limit);
        if admissible && objective(&trial) <= f0 + DESCENT_SLACK * f0.abs() {
            return Some(trial);
        }
        step *= 0.5;
    }
    None
}

/// Nonlinear Pasternak indentation: a sequence of convex QPs (module docs). `shear_stiffness`
/// is `G` [N/m] (e.g. Vlasov's from the initial moduli).
pub fn pasternak(
    indenter: &Indenter,
    stack: &SeriesStack,
    shear_stiffness: f64,
    depth_m: f64,
    fidelity: Fidelity,
) -> Result<Solved, FoundationError> {
    check_depth(stack, depth_m)?;
    let k0 = stack.initial_stiffness();
    let decay = (shear_stiffness / k0).sqrt();
    let a = indenter.overlap_half_width(depth_m).max(f64::MIN_POSITIVE);
    let extent = a + DECAY_LENGTHS * decay;
    let per_length =
        (fidelity.cells_per_half_width() as f64 / a).max(CELLS_PER_DECAY_LENGTH / decay);
    let per_length = per_length.min(MAX_CELLS as f64 / extent);
    let gr = grid(indenter, extent, per_length)?;
    let n = gr.positions.len();
    let plane = indenter.is_plane_strain();
    let lower: Vec<Option<f64>> = gr.profile.iter().map(|z| z.map(|z| depth_m - z)).collect();
    let w_limit = stack.deflection_limit();
    // Objective Σ A Ψ(w) + ½ G wᵀLw, evaluated exactly for the line search.
    let laplacian_energy = |w: &[f64]| -> f64 {
        (0..n.saturating_sub(1))
            .map(|i| {
                let c = if plane {
                    shear_stiffness / gr.spacing
                } else {
                    shear_stiffness * 2.0 * std::f64::consts::PI * (i as f64 + 1.0)
                };
                0.5 * c * (w[i + 1] - w[i]).powi(2)
            })
            .sum()
    };
    let objective = |w: &[f64]| -> f64 {
        w.iter()
            .zip(&gr.areas)
            .map(|(wi, ai)| ai * stack.energy(*wi))
            .sum::<f64>()
            + laplacian_energy(w)
    };
    // Start from the geometric overlap (feasible: w ≥ δ − z and below densification).
    let mut w: Vec<f64> = lower.iter().map(|l| l.unwrap_or(0.0).max(0.0)).collect();
    let mut status = SolveStatus::MaxIterations;
    let mut forces = vec![0.0; n];
    let mut iterations = 0;
    let mut residual = f64::INFINITY;
    for it in 0..SQP_ITERATIONS {
        iterations = it + 1;
        // Second-order model of Ψ at w: Ψ ≈ Ψ(w) + p (v − w) + ½ k_t (v − w)².
        let kt: Vec<f64> = w
            .iter()
            .map(|&wi| stack.tangent_stiffness(wi.max(0.0)).max(k0 * TANGENT_FLOOR))
            .collect();
        let linear: Vec<f64> = (0..n)
            .map(|i| gr.areas[i] * (stack.pressure_at(w[i].max(0.0)) - kt[i] * w[i]))
            .collect();
        let qp = foundation_qp(
            &gr,
            plane,
            &kt,
            shear_stiffness,
            &linear,
            &lower,
            depth_m,
            k0,
        )?;
        let Some(accepted) = backtrack(&w, &qp.w, &objective, w_limit) else {
            // No descent along the QP step: stop with the last iterate (reported as such).
            forces = qp.forces;
            break;
        };
        let change = accepted
            .iter()
            .zip(&w)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / depth_m;
        w = accepted;
        forces = qp.forces;
        residual = change;
        if change < SQP_TOLERANCE {
            status = SolveStatus::Converged;
            break;
        }
    }
    let pressure: Vec<f64> = forces
        .iter()
        .zip(&gr.areas)
        .map(|(f, a)| (f / a).max(0.0))
        .collect();
    let p_max = pressure.iter().cloned().fold(0.0, f64::max);
    let edge = (gr.centre..n)
        .rev()
        .find(|&i| pressure[i] > CONTACT_THRESHOLD * p_max)
        .map_or(0.0, |i| gr.positions[i] + 0.5 * gr.spacing);
    Ok(summarise(
        gr.positions,
        gr.areas,
        pressure,
        edge,
        depth_m,
        status,
        iterations,
        residual,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_law_reproduces_linear_winkler_and_pasternak() {
        use crate::ladder::{pasternak as lin_p, winkler as lin_w, Body, Layer};
        let (e, nu, h) = (1e6, 0.3, 0.005);
        let m = crate::material::constrained_modulus(e, nu);
        let stack = SeriesStack {
            layers: vec![NonlinearLayer {
                law: StressStrainLaw::Linear { modulus_pa: m },
                thickness_m: h,
            }],
        };
        let body = Body::BondedLayers(vec![Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: h,
        }]);
        let ind = Indenter::Cylinder { radius_m: 0.05 };
        let d = 5e-4;
        let a = winkler(&ind, &stack, d, Fidelity::Fast).expect("nonlinear");
        let b = lin_w::solve(&ind, &body, d, Fidelity::Fast).expect("linear");
        assert!((a.force / b.force - 1.0).abs() < 1e-9);
        let layers = [Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: h,
        }];
        let (_, g) = lin_p::vlasov_parameters(&layers);
        let a = pasternak(&ind, &stack, g, d, Fidelity::Fast).expect("nonlinear");
        let b = lin_p::solve(&ind, &body, d, Fidelity::Fast).expect("linear");
        assert!(
            (a.force / b.force - 1.0).abs() < 1e-3,
            "{} vs {}",
            a.force,
            b.force
        );
    }

    #[test]
    fn densifying_foam_stiffens_the_indentation_and_rejects_impossible_depths() {
        let foam = |ed: f64| SeriesStack {
            layers: vec![NonlinearLayer {
                law: StressStrainLaw::FoamDensification {
                    modulus_pa: 1e6,
                    densification_strain: ed,
                },
                thickness_m: 0.005,
            }],
        };
        let ind = Indenter::Sphere { radius_m: 0.05 };
        let d = 2e-3; // 40 % strain at the centre
        let soft = pasternak(&ind, &foam(1.0), 500.0, d, Fidelity::Fast).expect("ε_d = 1");
        let dense = pasternak(&ind, &foam(0.5), 500.0, d, Fidelity::Fast).expect("ε_d = 0.5");
        assert!(
            dense.force > 1.5 * soft.force,
            "{} vs {}",
            dense.force,
            soft.force
        );
        assert_eq!(dense.status, SolveStatus::Converged);
        assert!(matches!(
            winkler(&ind, &foam(0.3), d, Fidelity::Fast),
            Err(FoundationError::InvalidField { .. })
        ));
    }
}
