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

/// `Auto` uses the layered rungs only where the contact stays this many foam thicknesses inside
/// the pad's free edges (their kernel is an infinite bonded layer's; see
/// [`choose_for_patch`]).
pub const EDGE_MARGIN_THICKNESSES: f64 = 2.0;

/// A rung and why it was chosen: the one record of a model choice. `Display` gives the sentence
/// the reports print, `"<Model>: <reason>"`, with ` (contact … mm wide)` when the choice judged
/// a cuff's contact patch.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChoice {
    /// The rung.
    pub model: Model,
    /// Why.
    pub reason: ChoiceReason,
    /// The narrower dimension of the contact patch the choice judged \[m\], when it judged one.
    pub contact_width_m: Option<f64>,
}

impl ModelChoice {
    fn new(model: Model, reason: ChoiceReason) -> ModelChoice {
        ModelChoice {
            model,
            reason,
            contact_width_m: None,
        }
    }

    /// The rung a scene or case asked for by name.
    pub fn asked(model: Model) -> ModelChoice {
        ModelChoice::new(model, ChoiceReason::Asked)
    }

    /// Winkler before any rule was applied (an evaluator's starting rung).
    pub fn fast_path() -> ModelChoice {
        ModelChoice::new(Model::Winkler, ChoiceReason::FastPath)
    }

    /// Winkler for a floating clamp shell.
    pub fn floating_clamp() -> ModelChoice {
        ModelChoice::new(Model::Winkler, ChoiceReason::FloatingClamp)
    }
}

impl std::fmt::Display for ModelChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.model.name(), self.reason)?;
        if let Some(w) = self.contact_width_m {
            write!(f, " (contact {:.1} mm wide)", w * 1e3)?;
        }
        Ok(())
    }
}

/// Why a rung was chosen (the figures the rules of the module docs judged). Lengths in m,
/// shares as fractions; `Display` gives the words after `"<Model>: "`.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ChoiceReason {
    /// The scene or case asked for the rung by name.
    Asked,
    /// Winkler, before any rule was applied.
    FastPath,
    /// A floating clamp shell is solved on Winkler.
    FloatingClamp,
    /// The body is an elastic half-space: the half-space rung is exact.
    HalfSpaceBody,
    /// A flat punch's edge singularity is outside every foundation model.
    FlatPunch,
    /// No positive, finite contact half-width to judge a foundation model by.
    NoHalfWidth {
        /// The half-width given \[m\].
        half_width_m: f64,
    },
    /// Winkler's rules hold.
    WinklerValid {
        /// `H/a`.
        edge: f64,
        /// The fidelity's tolerance `ε`.
        tolerance: f64,
        /// Winkler's kernel mismatch over the contact band.
        winkler_band: f64,
    },
    /// Pasternak's rules hold (Winkler's do not).
    PasternakValid {
        /// `H/a`.
        edge: f64,
        /// The fidelity's tolerance `ε`.
        tolerance: f64,
        /// The Vlasov kernel's mismatch over the contact band.
        pasternak_band: f64,
        /// Winkler's kernel mismatch over the contact band.
        winkler_band: f64,
    },
    /// Neither foundation model holds: the exact layered rung.
    FoundationsInvalid {
        /// `H/a`.
        edge: f64,
        /// The fidelity's tolerance `ε`.
        tolerance: f64,
        /// Winkler's kernel mismatch over the contact band.
        winkler_band: f64,
        /// The Vlasov kernel's mismatch over the contact band.
        pasternak_band: f64,
    },
    /// Nothing touches: no contact to refine.
    NoContact,
    /// The contact comes closer to the foam's free edge than [`EDGE_MARGIN_THICKNESSES`] foam
    /// thicknesses.
    NearFreeEdge {
        /// The contact's distance from the free edge \[m\] (≥ 0).
        margin_m: f64,
        /// The foam's thickness \[m\].
        foam_thickness_m: f64,
    },
    /// The tissue under the cuff is thicker than its foam: the soft-tissue rung.
    TissueThickerThanFoam {
        /// The tissue's thinnest \[m\] (infinite when it runs through to the other side).
        thinnest_tissue_m: f64,
        /// The foam's thickness \[m\].
        foam_thickness_m: f64,
        /// The tissue has a nonlinear law (solved linear, at its small-strain modulus).
        nonlinear_law: bool,
    },
    /// The tissue under the cuff is no thicker than its foam: the limb is rigid under it.
    TissueNoThickerThanFoam {
        /// The tissue's thinnest \[m\].
        thinnest_tissue_m: f64,
        /// The foam's thickness \[m\].
        foam_thickness_m: f64,
    },
}

impl std::fmt::Display for ChoiceReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            ChoiceReason::Asked => f.write_str("asked for in the scene"),
            ChoiceReason::FastPath => f.write_str("the explicit fast path"),
            ChoiceReason::FloatingClamp => {
                f.write_str("a floating clamp shell is solved on the Winkler rung")
            }
            ChoiceReason::HalfSpaceBody => {
                f.write_str("the body is an elastic half-space, which this rung solves exactly")
            }
            ChoiceReason::FlatPunch => {
                f.write_str("a flat punch has an edge singularity no foundation model represents")
            }
            ChoiceReason::NoHalfWidth { half_width_m } => write!(
                f,
                "no contact half-width to judge a foundation model by \
                 (got {half_width_m} m); the exact rung is valid for every contact"
            ),
            ChoiceReason::WinklerValid {
                edge,
                tolerance,
                winkler_band,
            } => write!(
                f,
                "thickness/contact half-width H/a = {edge:.3} ≤ {tolerance} and the exact \
                 kernel departs from k = M/h by at most {:.2} % over the contact band \
                 (≤ {:.1} %)",
                100.0 * winkler_band,
                100.0 * tolerance
            ),
            ChoiceReason::PasternakValid {
                edge,
                tolerance,
                pasternak_band,
                winkler_band,
            } => write!(
                f,
                "H/a = {edge:.3} ≤ {} and the Vlasov kernel 1/(k + Gξ²) matches the \
                 exact one to {:.2} % over the contact band (≤ {:.1} %); Winkler's kernel is \
                 off by {:.2} %",
                2.0 * tolerance,
                100.0 * pasternak_band,
                100.0 * tolerance,
                100.0 * winkler_band
            ),
            ChoiceReason::FoundationsInvalid {
                edge,
                tolerance,
                winkler_band,
                pasternak_band,
            } => write!(
                f,
                "the foundation models are outside their validity for {} % \
                 (H/a = {edge:.3}; kernel mismatch over the contact band: Winkler {:.1} %, \
                 Pasternak {:.1} %)",
                100.0 * tolerance,
                100.0 * winkler_band,
                100.0 * pasternak_band
            ),
            ChoiceReason::NoContact => {
                f.write_str("nothing touches, so there is no contact to refine")
            }
            ChoiceReason::NearFreeEdge {
                margin_m,
                foam_thickness_m,
            } => write!(
                f,
                "the contact reaches within {:.1} mm of the foam's free edge (< {EDGE_MARGIN_THICKNESSES} × {:.1} mm thickness), where the layered rungs' infinite-layer kernel is not valid; Winkler's edge-free springs are used, error at the edge not quantified",
                margin_m.max(0.0) * 1e3,
                foam_thickness_m * 1e3
            ),
            ChoiceReason::TissueThickerThanFoam {
                thinnest_tissue_m,
                foam_thickness_m,
                nonlinear_law,
            } => {
                let thin = if thinnest_tissue_m.is_finite() {
                    format!("{:.1} mm at its thinnest", thinnest_tissue_m * 1e3)
                } else {
                    "running through to the other side".into()
                };
                let linear = if nonlinear_law {
                    " (linear, at its law's small-strain modulus)"
                } else {
                    ""
                };
                write!(
                    f,
                    "the tissue under the cuff ({thin}) is thicker than its {:.1} mm of foam, so the limb's own compliance dominates: the tissue over bone is solved as a continuous body{linear}",
                    foam_thickness_m * 1e3
                )
            }
            ChoiceReason::TissueNoThickerThanFoam {
                thinnest_tissue_m,
                foam_thickness_m,
            } => write!(
                f,
                "the tissue under the cuff is {:.1} mm at its thinnest, no thicker than its {:.1} mm of foam; the limb is taken as rigid under the foam",
                thinnest_tissue_m * 1e3,
                foam_thickness_m * 1e3
            ),
        }
    }
}

/// Pick the model for `Auto`, with the reason.
pub fn choose(indenter: &Indenter, body: &Body, depth_m: f64, fidelity: Fidelity) -> ModelChoice {
    let layers = match body {
        Body::HalfSpace { .. } => {
            return ModelChoice::new(Model::HalfSpace, ChoiceReason::HalfSpaceBody)
        }
        Body::BondedLayers(l) => l,
    };
    if matches!(indenter, Indenter::FlatPunch { .. }) {
        return ModelChoice::new(Model::LayeredElastic, ChoiceReason::FlatPunch);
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
) -> ModelChoice {
    let tolerance = fidelity.tolerance();
    if !(half_width_m.is_finite() && half_width_m > 0.0) {
        return ModelChoice::new(
            Model::LayeredElastic,
            ChoiceReason::NoHalfWidth { half_width_m },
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
    if winkler_band <= tolerance && edge <= tolerance {
        return ModelChoice::new(
            Model::Winkler,
            ChoiceReason::WinklerValid {
                edge,
                tolerance,
                winkler_band,
            },
        );
    }
    let (k, g_s) = vlasov_parameters(layers);
    let pasternak_band = band_mismatch(&c, xi_c, |xi| 1.0 / (k + g_s * xi * xi));
    if pasternak_band <= tolerance && edge <= 2.0 * tolerance {
        return ModelChoice::new(
            Model::Pasternak,
            ChoiceReason::PasternakValid {
                edge,
                tolerance,
                pasternak_band,
                winkler_band,
            },
        );
    }
    ModelChoice::new(
        Model::LayeredElastic,
        ChoiceReason::FoundationsInvalid {
            edge,
            tolerance,
            winkler_band,
            pasternak_band,
        },
    )
}

/// The rung the validity rules pick for a foam stack (top first) under a contact
/// patch whose narrower in-plane dimension is `contact_width_m` \[m\] (full width: the rules use
/// the half-width), with the reason. A width that is not positive and finite selects
/// `LayeredElastic`.
pub fn auto_model(layers: &[Layer], contact_width_m: f64, fidelity: Fidelity) -> ModelChoice {
    let mut choice = choose_for_layers(layers, 0.5 * contact_width_m, fidelity);
    if choice.model == Model::Auto {
        choice.model = Model::LayeredElastic;
    }
    choice
}

/// Where a cuff's Winkler contact patch lies on its foam: its narrower in-plane dimension and
/// its distance from the foam's nearest free edge (both m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPatch {
    /// The narrower in-plane dimension (full width) \[m\].
    pub width_m: f64,
    /// The distance from the foam's nearest free edge \[m\] (negative when it runs onto it).
    pub edge_margin_m: f64,
}

/// `Auto` for a cuff on a rigid limb: Winkler when nothing touches (`patch` is `None`) or the
/// patch comes within [`EDGE_MARGIN_THICKNESSES`] foam thicknesses of the foam's free edge (the
/// layered rungs treat the foam as part of an infinite bonded layer loaded only on the cuff: a
/// contact that runs onto the free edge sees a stiff, spiking edge where a real pad bulges and
/// softens); else the rules of the module docs for the foam stack `layers` (top first, total
/// thickness `foam_thickness_m`) at half the patch's width. The choice records the width.
pub fn choose_for_patch(
    layers: &[Layer],
    foam_thickness_m: f64,
    patch: Option<ContactPatch>,
    fidelity: Fidelity,
) -> ModelChoice {
    let Some(patch) = patch else {
        return ModelChoice::new(Model::Winkler, ChoiceReason::NoContact);
    };
    let mut choice = if patch.edge_margin_m < EDGE_MARGIN_THICKNESSES * foam_thickness_m {
        ModelChoice::new(
            Model::Winkler,
            ChoiceReason::NearFreeEdge {
                margin_m: patch.edge_margin_m,
                foam_thickness_m,
            },
        )
    } else {
        auto_model(layers, patch.width_m, fidelity)
    };
    choice.contact_width_m = Some(patch.width_m);
    choice
}

/// `Auto` for a cuff over soft tissue on bone: the soft-tissue rung whenever the tissue under
/// the cuff (`thinnest_tissue_m` at its thinnest; infinite when it runs through) is thicker than
/// its foam (the foam alone is then not what the limb feels); else Winkler, the limb rigid
/// under the foam.
pub fn choose_over_tissue(
    thinnest_tissue_m: f64,
    foam_thickness_m: f64,
    nonlinear_law: bool,
) -> ModelChoice {
    if thinnest_tissue_m > foam_thickness_m {
        ModelChoice::new(
            Model::SoftTissue,
            ChoiceReason::TissueThickerThanFoam {
                thinnest_tissue_m,
                foam_thickness_m,
                nonlinear_law,
            },
        )
    } else {
        ModelChoice::new(
            Model::Winkler,
            ChoiceReason::TissueNoThickerThanFoam {
                thinnest_tissue_m,
                foam_thickness_m,
            },
        )
    }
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
        let c = choose(&ind, &layer(0.1, 0.001), 0.0005, Fidelity::Fast);
        assert_eq!(c.model, Model::Winkler, "{c}");
    }

    #[test]
    fn near_incompressible_layer_is_never_a_foundation() {
        let ind = Indenter::Cylinder { radius_m: 1.0 };
        for f in [Fidelity::Fast, Fidelity::Balanced, Fidelity::Reference] {
            let c = choose(&ind, &layer(0.49, 0.001), 0.0005, f);
            assert_eq!(c.model, Model::LayeredElastic, "{c}");
        }
    }

    #[test]
    fn fe_geometry_is_layered_elastic_at_balanced() {
        let ind = Indenter::Cylinder { radius_m: 0.05 };
        let c = choose(&ind, &layer(0.05, 0.005), 0.0005, Fidelity::Balanced);
        assert_eq!(c.model, Model::LayeredElastic);
    }

    #[test]
    fn half_space_body_is_half_space() {
        let ind = Indenter::Sphere { radius_m: 0.1 };
        let body = Body::HalfSpace {
            youngs_modulus_pa: 1e6,
            poisson: 0.3,
        };
        assert_eq!(
            choose(&ind, &body, 1e-3, Fidelity::Fast).model,
            Model::HalfSpace
        );
    }

    #[test]
    fn choices_read_as_the_sentences_they_replace() {
        assert_eq!(
            ModelChoice::asked(Model::Pasternak).to_string(),
            "Pasternak: asked for in the scene"
        );
        assert_eq!(
            ModelChoice::fast_path().to_string(),
            "Winkler: the explicit fast path"
        );
        let mut edge = ModelChoice::new(
            Model::Winkler,
            ChoiceReason::NearFreeEdge {
                margin_m: -1e-3,
                foam_thickness_m: 5e-3,
            },
        );
        edge.contact_width_m = Some(0.0421);
        assert_eq!(edge.to_string(), "Winkler: the contact reaches within 0.0 mm of the foam's free edge (< 2 × 5.0 mm thickness), where the layered rungs' infinite-layer kernel is not valid; Winkler's edge-free springs are used, error at the edge not quantified (contact 42.1 mm wide)");
        assert_eq!(
            choose_over_tissue(f64::INFINITY, 4e-3, true).to_string(),
            "SoftTissue: the tissue under the cuff (running through to the other side) is thicker than its 4.0 mm of foam, so the limb's own compliance dominates: the tissue over bone is solved as a continuous body (linear, at its law's small-strain modulus)"
        );
        assert_eq!(
            choose_for_patch(&[], 5e-3, None, Fidelity::Fast).to_string(),
            "Winkler: nothing touches, so there is no contact to refine"
        );
    }
}
