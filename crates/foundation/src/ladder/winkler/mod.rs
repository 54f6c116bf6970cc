//! Winkler foundation: the explicit lowest rung of the ladder.
//!
//! # Equation
//!
//! ```text
//!     p(x) = k_s δ⁺(x),   δ⁺ = max(δ − z(x), 0),   k_s = 1 / Σ_i h_i/M_i,
//!     M = E(1−ν)/((1+ν)(1−2ν))   (constrained modulus: a laterally confined layer)
//! ```
//!
//! Layers in series add compliances (thesis eq. 8.2 with `g(z)/E(z) = 1/M(z)`; DESIGN §2).
//! `δ` is the depth at the first-contact point and `z ≥ 0` the indenter face height above its
//! lowest point, so the contact is exactly the geometric overlap: its half-width is
//! `√(δ(2R − δ))`, wider than elasticity's (the surface around a real contact sinks in).
//! `k_s` is the `ξ → 0` limit of the exact layer compliance ([`crate::ladder::elastic::kernel`]), so Winkler is
//! the thin-layer, compressible limit of the layered-elastic rung. Units: SI (Pa/m for `k_s`).

pub mod cell_contact;
pub mod spring_law;
pub mod viscous;

use super::solved::Solved;
use super::{Body, Indenter, DOMAIN_OVER_CONTACT, RADIUS_MARGIN};
use crate::material::Layer;
use crate::Fidelity;
use crate::FoundationError;
use crate::SolveStatus;

/// Winkler modulus `k_s = 1/Σ h_i/M_i` [Pa/m] (each term [`Layer::compliance`]; `+∞` for no
/// layers: [`crate::stack::Stack::series_stiffness`] is the checked form).
pub(crate) fn winkler_modulus(layers: &[Layer]) -> f64 {
    1.0 / layers.iter().map(Layer::compliance).sum::<f64>()
}

/// The layers of a body that has a finite thickness, or the reason a foundation model cannot
/// represent it.
pub(crate) fn finite_layers<'a>(
    body: &'a Body,
    model: &str,
) -> Result<&'a [Layer], FoundationError> {
    match body {
        Body::BondedLayers(l) => Ok(l),
        Body::HalfSpace { .. } => Err(FoundationError::Unsupported {
            model: model.into(),
            reason: "a foundation model needs a finite layer thickness (k = M/h); a half-space \
                     has none. Use LayeredElastic or HalfSpace, or give BondedLayers"
                .into(),
        }),
    }
}

/// Cell grid shared by the foundation models: positions, cell widths/areas, face heights.
pub(crate) struct Grid {
    pub positions: Vec<f64>,
    pub areas: Vec<f64>,
    pub profile: Vec<Option<f64>>,
    pub spacing: f64,
    /// Index of the first cell on the positive side (the centre).
    pub centre: usize,
}

/// Largest cell count per side of a strip or ring grid: the presets need at most
/// `1.25 × 480` (Reference) and the Pasternak rung caps itself at 20 000, so a larger count
/// comes from a degenerate case (a contact far narrower than the indenter), refused.
pub(crate) const MAX_GRID_CELLS: usize = 1_000_000;

/// Cells per side for `cells_per_length` over `extent`: at least 2; an error past
/// [`MAX_GRID_CELLS`] (the float-to-count cast saturates, so a huge or infinite product is
/// caught here rather than in an allocation; a NaN product gives 2 cells).
fn side_cells(extent: f64, cells_per_length: f64) -> Result<usize, FoundationError> {
    let cells = (cells_per_length * extent).ceil();
    if cells > MAX_GRID_CELLS as f64 {
        return Err(FoundationError::InvalidField {
            field: "grid cells".into(),
            value: cells,
            valid: format!(
                "at most {MAX_GRID_CELLS} per side: the contact is too narrow for the indenter"
            ),
        });
    }
    Ok((cells as usize).max(2))
}

/// A grid over `[−extent, extent]` (plane strain) or rings over `[0, extent]` with `cells`
/// cells per `per_length`.
pub(crate) fn grid(
    indenter: &Indenter,
    extent: f64,
    cells_per_length: f64,
) -> Result<Grid, FoundationError> {
    let n = side_cells(extent, cells_per_length)?;
    Ok(if indenter.is_plane_strain() {
        let dx = extent / (n as f64 + 0.5);
        let positions: Vec<f64> = (0..2 * n + 1).map(|i| (i as f64 - n as f64) * dx).collect();
        let profile = positions.iter().map(|&x| indenter.profile(x)).collect();
        Grid {
            areas: vec![dx; 2 * n + 1],
            positions,
            profile,
            spacing: dx,
            centre: n,
        }
    } else {
        let dr = extent / n as f64;
        let positions: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) * dr).collect();
        let areas = (0..n)
            .map(|i| std::f64::consts::PI * dr * dr * (2.0 * i as f64 + 1.0))
            .collect();
        let profile = positions.iter().map(|&r| indenter.profile(r)).collect();
        Grid {
            positions,
            areas,
            profile,
            spacing: dr,
            centre: 0,
        }
    })
}

/// Winkler indentation to depth `depth_m`.
pub fn solve(
    indenter: &Indenter,
    body: &Body,
    depth_m: f64,
    fidelity: Fidelity,
) -> Result<Solved, FoundationError> {
    let layers = finite_layers(body, "Winkler")?;
    let k = winkler_modulus(layers);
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
        .map(|z| z.map_or(0.0, |z| k * (depth_m - z).max(0.0)))
        .collect();
    let force = g.areas.iter().zip(&pressure).map(|(a, p)| a * p).sum();
    let p_max = pressure.iter().cloned().fold(0.0, f64::max);
    Ok(Solved {
        positions_m: g.positions,
        pressure_pa: pressure,
        areas: g.areas,
        force,
        p_max_pa: p_max,
        contact_half_width_m: a,
        approach_m: depth_m,
        status: if force > 0.0 {
            SolveStatus::Converged
        } else {
            SolveStatus::NoContact
        },
        iterations: 1,
        residual: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_layers_add_compliances() {
        let a = Layer {
            youngs_modulus_pa: 1e6,
            poisson: 0.3,
            thickness_m: 0.004,
        };
        let b = Layer {
            youngs_modulus_pa: 2e5,
            poisson: 0.1,
            thickness_m: 0.002,
        };
        let k = winkler_modulus(&[a, b]);
        let ka = winkler_modulus(&[a]);
        let kb = winkler_modulus(&[b]);
        assert!((1.0 / k - 1.0 / ka - 1.0 / kb).abs() < 1e-15 / k);
    }

    #[test]
    fn cylinder_force_matches_closed_form_integral() {
        // F' = k ∫ (δ − x²/2R) dx ≈ (4/3) k δ a for δ ≪ R.
        let layer = Layer {
            youngs_modulus_pa: 1e6,
            poisson: 0.3,
            thickness_m: 0.005,
        };
        let ind = Indenter::Cylinder { radius_m: 0.05 };
        let d = 1e-5;
        let s = solve(
            &ind,
            &Body::BondedLayers(vec![layer]),
            d,
            Fidelity::Reference,
        )
        .expect("valid case");
        let k = winkler_modulus(&[layer]);
        let want = 4.0 / 3.0 * k * d * (2.0 * 0.05 * d).sqrt();
        assert!((s.force / want - 1.0).abs() < 1e-4, "{} vs {want}", s.force);
    }
}
