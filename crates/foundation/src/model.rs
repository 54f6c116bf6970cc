//! The model ladder's two choices, shared by every crate: which rung solves a contact
//! ([`Model`]) and how accurate it must be ([`Fidelity`]). Scenes, indentation cases, the
//! validation suite and the optimiser all speak these two types.

use serde::{Deserialize, Serialize};

/// A rung of the foundation ladder (DESIGN §2), or `Auto` to let the validity rules of
/// [`crate::ladder::auto`] choose the lowest rung that meets the fidelity. A solved cuff or
/// indentation reports the rung it used, never `Auto`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Model {
    /// The lowest rung that meets the fidelity, from validity rules (reported with the reason).
    #[default]
    Auto,
    /// Independent springs `p = k δ⁺`.
    Winkler,
    /// Springs coupled by a shear layer (Vlasov `k`, `G`).
    Pasternak,
    /// Bonded elastic layers on a rigid base (exact linear elasticity).
    LayeredElastic,
    /// Boussinesq half-space of the top layer's material (thick foam).
    HalfSpace,
    /// The limb's soft tissue over its bones as a continuous elastic body (finite elements of
    /// the cross-section, Fourier in the axis), the foam a local layer in series with it.
    SoftTissue,
}

impl Model {
    /// The name as written in case files and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Auto => "Auto",
            Model::Winkler => "Winkler",
            Model::Pasternak => "Pasternak",
            Model::LayeredElastic => "LayeredElastic",
            Model::HalfSpace => "HalfSpace",
            Model::SoftTissue => "SoftTissue",
        }
    }
}

/// Accuracy preset: the error against linear elasticity a model must stay within, and the
/// grid resolution used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Fidelity {
    /// ≈ 10 %.
    Fast,
    /// ≈ 2 %.
    Balanced,
    /// ≈ 0.5 %.
    Reference,
}

impl Fidelity {
    /// Relative error target against linear elasticity.
    pub fn tolerance(&self) -> f64 {
        match self {
            Fidelity::Fast => 0.10,
            Fidelity::Balanced => 0.02,
            Fidelity::Reference => 0.005,
        }
    }

    /// Cells across the contact half-width (plane strain) or radius (axisymmetric).
    pub(crate) fn cells_per_half_width(&self) -> usize {
        match self {
            Fidelity::Fast => 40,
            Fidelity::Balanced => 160,
            Fidelity::Reference => 480,
        }
    }

    /// Relative tolerance of the iterative contact solves.
    pub(crate) fn solver_tolerance(&self) -> f64 {
        match self {
            Fidelity::Fast => 1e-6,
            Fidelity::Balanced => 1e-8,
            Fidelity::Reference => 1e-10,
        }
    }

    /// Target cell size (arc, axial) on a cuff's foam surface in metres for each preset, chosen from the front `cuff bench`
    /// measures (peak-pressure error against the 0.125 × 0.5 mm grid): a size qualifies for a bound
    /// when it meets it on both shipped scenes for every rung whose peak converges with the grid
    /// (Winkler, Pasternak, Auto) **and** at the 90th percentile of 24 designs of
    /// `h3-shank-space.ron` (two scenes alone over-fit: 8 × 20 mm is within 7 % on them, 17 % at the
    /// percentile).
    ///
    /// * **Fast** 2 × 5 mm, bound 10 %: shipped ≤ 2.3 %, percentile 9.4 %, worst design 11 %.
    ///   (3 × 7.5 mm also passes, 9.6 %, but its worst design is 17 % and one other sample of 30
    ///   designs put it at 13 %: too marginal to buy its 2× speed.)
    /// * **Balanced** 1 × 1.25 mm, bound 2 %: shipped ≤ 1.1 %, percentile 1.1 %, worst design 3.9 %;
    ///   the axial size is what the peak needs (1 × 2.5 and 0.5 × 2 mm: 2.3 %, 2.2 %).
    /// * **Reference** 0.125 × 0.5 mm: the grid the others are measured against.
    pub fn cuff_cell_size_m(&self) -> (f64, f64) {
        match self {
            Fidelity::Fast => (2.0e-3, 5.0e-3),
            Fidelity::Balanced => (1.0e-3, 1.25e-3),
            Fidelity::Reference => (0.125e-3, 0.5e-3),
        }
    }

    /// The name as written in case files.
    pub fn name(&self) -> &'static str {
        match self {
            Fidelity::Fast => "Fast",
            Fidelity::Balanced => "Balanced",
            Fidelity::Reference => "Reference",
        }
    }
}
