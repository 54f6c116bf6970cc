//! Pasternak foundation with Vlasov's parameters, contact solved as a convex QP (Clarabel).
//!
//! # Equation
//!
//! ```text
//!     q = k w − G ∇²w       (w: surface deflection into the body, q: contact pressure)
//! ```
//!
//! # Vlasov's `k` and `G` (Vlasov & Leont'ev 1960; Jones & Xenophontos, *Int. J. Mech. Sci.*
//! 19 (1977) 317)
//!
//! Assume the layer deforms only vertically with a fixed through-thickness shape:
//! `u_x = 0`, `u_z(x, z) = w(x) φ(z)`, `φ(0) = 1` at the surface, `φ(H) = 0` on the rigid base.
//! Then `ε_zz = w φ'`, `γ_xz = w' φ`, and with `u_x = 0` the normal stress is `σ_zz = M ε_zz`
//! (`M` the constrained modulus), so the strain energy per unit surface area is
//!
//! ```text
//!     ½ ∫₀^H (M w² φ'² + μ w'² φ²) dz = ½ (k w² + G w'²),
//!     k = ∫₀^H M φ'² dz,    G = ∫₀^H μ φ² dz.
//! ```
//!
//! Minimising the total energy gives `k w − G ∇²w = q` (and the natural edge condition
//! `G ∂w/∂n = 0` at a free foam edge). The mode shape cuff assumes is the one that makes the
//! layers act as springs in series: `φ` piecewise linear, its slope in layer `i` proportional
//! to that layer's compliance, `φ'_i = −(1/M_i)/S`, `S = Σ h_j/M_j`. Then
//! `k = Σ M_i h_i/(M_i S)² = 1/S` (exactly the Winkler modulus) and
//! `G = Σ μ_i ∫_layer φ² dz = Σ μ_i h_i (φ_top² + φ_top φ_bot + φ_bot²)/3`; one layer gives the
//! textbook `k = M/h`, `G = μh/3`. Nothing is tuned: `k` and `G` follow from `E, ν, h` and the
//! assumed shape, and the error this shape makes is measured, not hidden (`cuff-verify`'s validation suite).
//!
//! # Contact as a QP (DESIGN §2)
//!
//! ```text
//!     minimise ½ wᵀ H w   subject to  w_i ≥ δ − z_i  (cells under the indenter face)
//!     H = diag(k A_i) + G L
//! ```
//!
//! `L` is the stiffness of `∫ (∇w)² dA` on the grid (plane strain: `Σ (w_{i+1} − w_i)²/Δ`;
//! axisymmetric: `Σ 2π r_{i+½} (w_{i+1} − w_i)²/Δr`), free at the outer edge. The
//! multipliers of the constraints are the cell forces, `p_i = λ_i / A_i`; the separation point
//! is where they vanish. The problem is scaled to `ŵ = w/δ`, `Ĥ = H/(k A_ref)` before Clarabel
//! sees it. Units: SI.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

pub(crate) mod active_set;
pub(crate) mod grid;

use super::solved::Solved;
use super::winkler::{finite_layers, grid, Grid};
use super::{Body, Indenter};
use crate::material::Layer;
use crate::material::{constrained_modulus, shear_modulus};
use crate::Fidelity;
use crate::FoundationError;
use crate::SolveStatus;

/// Grid extent beyond the overlap, in decay lengths `√(G/k)`.
pub(crate) const DECAY_LENGTHS: f64 = 12.0;
/// Cells per decay length, at least (the grid resolves the shear layer's decay too).
pub(crate) const CELLS_PER_DECAY_LENGTH: f64 = 4.0;
/// Upper bound on the QP size.
pub(crate) const MAX_CELLS: usize = 20_000;
/// Interior-point iterations of one Clarabel QP (its own default, stated here as the budget):
/// running out is [`SolveStatus::MaxIterations`] with the primal/dual residual.
pub(crate) const QP_MAX_ITERATIONS: u32 = 200;
/// A multiplier below this fraction of the largest counts as "no contact" for the edge.
pub(crate) const CONTACT_THRESHOLD: f64 = 1e-7;

/// Vlasov parameters `(k [Pa/m], G [N/m])` of a stack with the series mode shape.
pub fn vlasov_parameters(layers: &[Layer]) -> (f64, f64) {
    let s: f64 = layers.iter().map(Layer::compliance).sum();
    let mut phi_top = 1.0;
    let mut g = 0.0;
    for l in layers {
        let m = constrained_modulus(l.youngs_modulus_pa, l.poisson);
        let phi_bot = phi_top - l.thickness_m / (m * s);
        let mu = shear_modulus(l.youngs_modulus_pa, l.poisson);
        g += mu * l.thickness_m * (phi_top * phi_top + phi_top * phi_bot + phi_bot * phi_bot) / 3.0;
        phi_top = phi_bot;
    }
    (1.0 / s, g)
}

/// Pasternak indentation to depth `depth_m`.
pub fn solve(
    indenter: &Indenter,
    body: &Body,
    depth_m: f64,
    fidelity: Fidelity,
) -> Result<Solved, FoundationError> {
    let layers = finite_layers(body, "Pasternak")?;
    let (k, g_s) = vlasov_parameters(layers);
    let decay = (g_s / k).sqrt();
    let a = indenter.overlap_half_width(depth_m).max(f64::MIN_POSITIVE);
    let extent = a + DECAY_LENGTHS * decay;
    let mut per_length = fidelity.cells_per_half_width() as f64 / a;
    // Resolve the decay length too, and cap the problem size.
    per_length = per_length.max(CELLS_PER_DECAY_LENGTH / decay);
    let cells_est = per_length * extent * if indenter.is_plane_strain() { 2.0 } else { 1.0 };
    if cells_est > MAX_CELLS as f64 {
        per_length *= MAX_CELLS as f64 / cells_est;
    }
    let gr = grid(indenter, extent, per_length)?;
    let n = gr.positions.len();
    let stiffness = vec![k; n];
    let linear = vec![0.0; n];
    let lower: Vec<Option<f64>> = gr.profile.iter().map(|z| z.map(|z| depth_m - z)).collect();
    let qp = foundation_qp(
        &gr,
        indenter.is_plane_strain(),
        &stiffness,
        g_s,
        &linear,
        &lower,
        depth_m,
        k,
    )?;
    let status = qp.status;
    let pressure: Vec<f64> = qp
        .forces
        .iter()
        .zip(&gr.areas)
        .map(|(f, a)| (f / a).max(0.0))
        .collect();
    let p_max = pressure.iter().cloned().fold(0.0, f64::max);
    let force: f64 = gr.areas.iter().zip(&pressure).map(|(a, p)| a * p).sum();
    let edge = (gr.centre..n)
        .rev()
        .find(|&i| pressure[i] > CONTACT_THRESHOLD * p_max)
        .map_or(0.0, |i| gr.positions[i] + 0.5 * gr.spacing);
    Ok(Solved {
        positions_m: gr.positions,
        pressure_pa: pressure,
        areas: gr.areas,
        force,
        p_max_pa: p_max,
        contact_half_width_m: edge,
        approach_m: depth_m,
        status,
        iterations: qp.iterations,
        residual: qp.residual,
    })
}

/// Result of one foundation QP.
pub(crate) struct QpSolution {
    /// Deflection per cell \[m\].
    pub w: Vec<f64>,
    /// Contact force per cell (the constraint multiplier) [N or N/m].
    pub forces: Vec<f64>,
    pub status: SolveStatus,
    pub iterations: usize,
    pub residual: f64,
}

/// `min ½ wᵀ(diag(k_i A_i) + G L)w + cᵀw` subject to `w_i ≥ l_i` where `l_i` is given, by
/// Clarabel, scaled by `w_scale` \[m\] and `k_ref` [Pa/m] (module docs).
#[allow(clippy::too_many_arguments)]
pub(crate) fn foundation_qp(
    gr: &Grid,
    plane_strain: bool,
    stiffness: &[f64],
    g_s: f64,
    linear: &[f64],
    lower: &[Option<f64>],
    w_scale: f64,
    k_ref: f64,
) -> Result<QpSolution, FoundationError> {
    let n = gr.positions.len();
    let a_ref = gr.areas.iter().cloned().fold(f64::INFINITY, f64::min);
    let scale = k_ref * a_ref;
    let mut diag: Vec<f64> = gr
        .areas
        .iter()
        .zip(stiffness)
        .map(|(a, k)| k * a / scale)
        .collect();
    let mut upper = vec![0.0; n.saturating_sub(1)];
    for i in 0..n.saturating_sub(1) {
        let c = if plane_strain {
            g_s / gr.spacing
        } else {
            // 2π r_{i+½} / Δr with r_{i+½} = (i+1)Δr.
            g_s * 2.0 * std::f64::consts::PI * (i as f64 + 1.0)
        } / scale;
        diag[i] += c;
        diag[i + 1] += c;
        upper[i] = -c;
    }
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(2 * n);
    let mut nzval = Vec::with_capacity(2 * n);
    colptr.push(0);
    for j in 0..n {
        if j > 0 {
            rowval.push(j - 1);
            nzval.push(upper[j - 1]);
        }
        rowval.push(j);
        nzval.push(diag[j]);
        colptr.push(rowval.len());
    }
    let p_mat = CscMatrix::new(n, n, colptr, rowval, nzval);
    let q: Vec<f64> = linear.iter().map(|c| c / (scale * w_scale)).collect();
    // Constraints −ŵ_i + s = −l_i/w_scale, s ≥ 0.
    // A Pasternak deflection is never negative (maximum principle: k w − G∇²w = q ≥ 0 with
    // w → 0 far away), so bounds below −w_scale can never be active; leaving them out keeps
    // the interior-point problem well scaled.
    let rows: Vec<usize> = (0..n)
        .filter(|&i| lower[i].is_some_and(|l| l > -w_scale))
        .collect();
    let bounds: Vec<f64> = rows
        .iter()
        .map(|&j| lower[j].unwrap_or(0.0) / w_scale)
        .collect();
    let (solver, status) = lower_bounded_qp(&p_mat, &q, &rows, &bounds, "foundation QP")?;
    let mut forces = vec![0.0; n];
    for (c, &j) in rows.iter().enumerate() {
        forces[j] = solver.solution.z[c] * scale * w_scale;
    }
    Ok(QpSolution {
        w: solver.solution.x.iter().map(|x| x * w_scale).collect(),
        forces,
        status,
        iterations: solver.info.iterations as usize,
        residual: solver.info.res_primal.max(solver.info.res_dual),
    })
}

/// Solve `min ½ xᵀ P x + qᵀ x` subject to `x_j ≥ b_c` for `j = rows[c]` with Clarabel (`P` upper
/// triangle, CSC). Returns the solver (solution `x`, multipliers `z` in `rows` order) and the
/// status: infeasibility is an error, stopping early a status with the last iterate.
pub(crate) fn lower_bounded_qp(
    p_mat: &CscMatrix<f64>,
    q: &[f64],
    rows: &[usize],
    bounds: &[f64],
    what: &str,
) -> Result<(DefaultSolver<f64>, SolveStatus), FoundationError> {
    let n = q.len();
    let m = rows.len();
    // Constraints −x_j + s = −b, s ≥ 0.
    let mut a_col = vec![0usize; n + 1];
    let mut a_row = Vec::with_capacity(m);
    let mut a_val = Vec::with_capacity(m);
    let mut b = Vec::with_capacity(m);
    let mut next = 0;
    for j in 0..n {
        if next < m && rows[next] == j {
            a_row.push(next);
            a_val.push(-1.0);
            b.push(-bounds[next]);
            next += 1;
        }
        a_col[j + 1] = a_row.len();
    }
    let a_mat = CscMatrix::new(m, n, a_col, a_row, a_val);
    let cones = [SupportedConeT::NonnegativeConeT(m)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(QP_MAX_ITERATIONS)
        .build()
        .map_err(|e| FoundationError::SolverFailed {
            what: format!("{what} settings"),
            status: format!("{e:?}"),
        })?;
    let mut solver = DefaultSolver::new(p_mat, q, &a_mat, &b, &cones, settings).map_err(|e| {
        FoundationError::SolverFailed {
            what: format!("{what} setup"),
            status: format!("{e:?}"),
        }
    })?;
    solver.solve();
    let status = match solver.solution.status {
        SolverStatus::Solved => SolveStatus::Converged,
        SolverStatus::PrimalInfeasible
        | SolverStatus::DualInfeasible
        | SolverStatus::AlmostPrimalInfeasible
        | SolverStatus::AlmostDualInfeasible => {
            return Err(FoundationError::SolverFailed {
                what: what.into(),
                status: format!("{:?}", solver.solution.status),
            })
        }
        // Stopped early (iteration cap, insufficient progress, reduced accuracy): a status,
        // with the last iterate, not an error.
        _ => SolveStatus::MaxIterations,
    };
    Ok((solver, status))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_layer_gives_textbook_vlasov() {
        let l = Layer {
            youngs_modulus_pa: 1e6,
            poisson: 0.3,
            thickness_m: 0.005,
        };
        let (k, g) = vlasov_parameters(&[l]);
        assert!((k / (constrained_modulus(1e6, 0.3) / 0.005) - 1.0).abs() < 1e-14);
        assert!((g / (shear_modulus(1e6, 0.3) * 0.005 / 3.0) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn split_layer_gives_same_parameters() {
        let l = |h| Layer {
            youngs_modulus_pa: 4e5,
            poisson: 0.2,
            thickness_m: h,
        };
        let (k1, g1) = vlasov_parameters(&[l(0.006)]);
        let (k2, g2) = vlasov_parameters(&[l(0.002), l(0.004)]);
        assert!((k1 / k2 - 1.0).abs() < 1e-13 && (g1 / g2 - 1.0).abs() < 1e-13);
    }

    #[test]
    fn zero_shear_limit_is_winkler() {
        // With G → 0 the QP returns p = k δ⁺: check on a stiff-k, tiny-G layer (ν = 0).
        let l = Layer {
            youngs_modulus_pa: 1e6,
            poisson: 0.0,
            thickness_m: 1e-5,
        };
        let ind = Indenter::Cylinder { radius_m: 0.05 };
        let d = 2e-6;
        let s = solve(&ind, &Body::BondedLayers(vec![l]), d, Fidelity::Balanced).expect("solves");
        let k = 1e6 / 1e-5;
        assert!(
            (s.p_max_pa / (k * d) - 1.0).abs() < 2e-3,
            "{} vs {}",
            s.p_max_pa,
            k * d
        );
    }
}
