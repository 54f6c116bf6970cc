//! `model: Auto`: the lowest rung of the ladder whose validity rules meet the fidelity.
//!
//! # Rules (derived from the exact compliance `g(ξ)` of [`super::elastic::kernel`])
//!
//! A foundation model replaces the exact kernel `g(ξ)` by an approximation: Winkler by its
//! `ξ → 0` limit `g(0) = Σh/M`; Pasternak/Vlasov by `g_P(ξ) = 1/(k + Gξ²)`. Two things decide
//! whether that is good enough for a contact of (geometric) half-width `a` on a stack of total
//! thickness `H`:
//!
//! 1. **Kernel flatness over the contact's band.** The pressure of a contact of half-width `a`
//!    carries its energy at wavenumbers `ξ ≲ π/a`. The model is consistent to `ε` there when
//!    `max_{ξ ≤ π/a} |g_model(ξ)/g(ξ) − 1| ≤ ε`. For one layer the expansion is
//!    `g M/h = 1 + c₂ t² + O(t⁴)`, `c₂ = ν(4ν−1)/(3(1−ν)(1−2ν))`, `t = ξh`: the rule rejects
//!    near-incompressible layers (`c₂ → ∞` as `ν → ½`: squeeze flow, not springs) and thick ones.
//! 2. **The edge boundary layer.** An elastic layer cannot localise deformation on scales
//!    shorter than its thickness, so the free surface sinks in over a width of order `H` around
//!    the contact; a foundation model misplaces the contact edge by a fraction of order `H/a`.
//!    Winkler is admitted when `H/a ≤ ε`, Pasternak (whose shear term models part of that
//!    sinking-in) when `H/a ≤ 2ε`.
//!
//! The half-space rung is exact for a `HalfSpace` body; the layered-elastic rung is exact for
//! any stack (to discretisation), so it is the fallback. The flat punch is always elastic: its
//! edge singularity is outside every foundation model. Each rule is checked in
//! `tests/ladder_fe.rs` (`auto_choice_meets_fidelity_on_a_sweep`): whenever Auto picks a
//! foundation model, its measured error against the layered-elastic reference is within the
//! fidelity.

use super::elastic::kernel::Compliance;
use super::pasternak::vlasov_parameters;
use super::{Body, Indenter};
use crate::material::Layer;
use crate::{Fidelity, Model};

/// Wavenumbers sampled per rule check.
const BAND_SAMPLES: usize = 64;

/// `max_{0 < ξ ≤ ξ_max} |g_model(ξ)/g(ξ) − 1|`.
fn band_mismatch(c: &Compliance, xi_max: f64, model: impl Fn(f64) -> f64) -> f64 {
    (1..=BAND_SAMPLES)
        .map(|i| {
            let xi = xi_max * i as f64 / BAND_SAMPLES as f64;
            (model(xi) / c.g(xi) - 1.0).abs()
        })
        .fold(0.0, f64::max)
}

/// Pick the model for `Auto`, with the reason in words.
pub fn choose(
    indenter: &Indenter,
    body: &Body,
    depth_m: f64,
    fidelity: Fidelity,
) -> (Model, String) {
    let layers = match body {
        Body::HalfSpace { .. } => {
            return (
                Model::HalfSpace,
                "HalfSpace: the body is an elastic half-space, which this rung solves exactly"
                    .into(),
            )
        }
        Body::BondedLayers(l) => l,
    };
    if matches!(indenter, Indenter::FlatPunch { .. }) {
        return (
            Model::LayeredElastic,
            "LayeredElastic: a flat punch has an edge singularity no foundation model represents"
                .into(),
        );
    }
    choose_for_layers(layers, indenter.overlap_half_width(depth_m), fidelity)
}

/// The rules of the module docs for a stack of bonded `layers` (top first) under a contact
/// of half-width `half_width_m` \[m\] (the narrower in-plane half-dimension of the patch). A
/// half-width that is not positive and finite selects `LayeredElastic`, which is valid for
/// every contact.
pub(crate) fn choose_for_layers(
    layers: &[Layer],
    half_width_m: f64,
    fidelity: Fidelity,
) -> (Model, String) {
    let tol = fidelity.tolerance();
    if !(half_width_m.is_finite() && half_width_m > 0.0) {
        return (
            Model::LayeredElastic,
            format!(
                "LayeredElastic: no contact half-width to judge a foundation model by \
                 (got {half_width_m} m); the exact rung is valid for every contact"
            ),
        );
    }
    let c = Compliance::Layered {
        layers: layers.to_vec(),
    };
    let h = c.total_thickness();
    let a = half_width_m;
    let xi_c = std::f64::consts::PI / a;
    let edge = h / a;
    let g0 = c.static_compliance();
    let winkler_band = band_mismatch(&c, xi_c, |_| g0);
    if winkler_band <= tol && edge <= tol {
        return (
            Model::Winkler,
            format!(
                "Winkler: thickness/contact half-width H/a = {edge:.3} ≤ {tol} and the exact \
                 kernel departs from k = M/h by at most {:.2} % over the contact band \
                 (≤ {:.1} %)",
                100.0 * winkler_band,
                100.0 * tol
            ),
        );
    }
    let (k, g_s) = vlasov_parameters(layers);
    let pasternak_band = band_mismatch(&c, xi_c, |xi| 1.0 / (k + g_s * xi * xi));
    if pasternak_band <= tol && edge <= 2.0 * tol {
        return (
            Model::Pasternak,
            format!(
                "Pasternak: H/a = {edge:.3} ≤ {} and the Vlasov kernel 1/(k + Gξ²) matches the \
                 exact one to {:.2} % over the contact band (≤ {:.1} %); Winkler's kernel is \
                 off by {:.2} %",
                2.0 * tol,
                100.0 * pasternak_band,
                100.0 * tol,
                100.0 * winkler_band
            ),
        );
    }
    (
        Model::LayeredElastic,
        format!(
            "LayeredElastic: the foundation models are outside their validity for {} % \
             (H/a = {edge:.3}; kernel mismatch over the contact band: Winkler {:.1} %, \
             Pasternak {:.1} %)",
            100.0 * tol,
            100.0 * winkler_band,
            100.0 * pasternak_band
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ladder::Layer;

    fn layer(nu: f64, h: f64) -> Body {
        Body::BondedLayers(vec![Layer {
            youngs_modulus_pa: 1e6,
            poisson: nu,
            thickness_m: h,
        }])
    }

    #[test]
    fn thin_compressible_layer_under_wide_contact_is_winkler_at_fast() {
        let ind = Indenter::Cylinder { radius_m: 1.0 };
        let (m, reason) = choose(&ind, &layer(0.1, 0.001), 0.0005, Fidelity::Fast);
        assert_eq!(m, Model::Winkler, "{reason}");
    }

    #[test]
    fn near_incompressible_layer_is_never_a_foundation() {
        let ind = Indenter::Cylinder { radius_m: 1.0 };
        for f in [Fidelity::Fast, Fidelity::Balanced, Fidelity::Reference] {
            let (m, reason) = choose(&ind, &layer(0.49, 0.001), 0.0005, f);
            assert_eq!(m, Model::LayeredElastic, "{reason}");
        }
    }

    #[test]
    fn fe_geometry_is_layered_elastic_at_balanced() {
        let ind = Indenter::Cylinder { radius_m: 0.05 };
        let (m, _) = choose(&ind, &layer(0.05, 0.005), 0.0005, Fidelity::Balanced);
        assert_eq!(m, Model::LayeredElastic);
    }

    #[test]
    fn half_space_body_is_half_space() {
        let ind = Indenter::Sphere { radius_m: 0.1 };
        let body = Body::HalfSpace {
            youngs_modulus_pa: 1e6,
            poisson: 0.3,
        };
        assert_eq!(
            choose(&ind, &body, 1e-3, Fidelity::Fast).0,
            Model::HalfSpace
        );
    }
}
