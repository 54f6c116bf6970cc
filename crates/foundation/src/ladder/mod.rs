//! The model ladder: Winkler, Pasternak/Vlasov, layered elastic, half-space, for indentation
//! (a rigid indenter on a body, [`indentation`]) and on a cuff's foam grid ([`cuff_contact`]).
//!
//! Each rung is a module that opens with its equation, sign convention, units and source:
//!
//! * [`winkler`]: `p = k δ⁺`, `k = 1/Σ h_i/M_i`; its [`winkler::cell_contact`] is the explicit
//!   contact of a limb on a cuff's cells (the scene solve's hot path) and
//!   [`winkler::spring_law`] the nonlinear stack's `p(δ)` it can use.
//! * [`pasternak`]: Vlasov `k`, `G` from `E, ν, h`, contact as a convex QP (Clarabel); on the
//!   cuff grid its matrix-free operator (`pasternak::grid`) and active-set solver
//!   (`pasternak::active_set`).
//! * [`elastic`]: the layered-elastic and half-space rungs: the surface compliance
//!   [`elastic::kernel`] `g(ξ) = 2K/(E*|ξ|)`, its influence coefficients
//!   (`elastic::influence` on strips and rings, `elastic::grid_operator` on the cuff grid)
//!   and the projected conjugate gradient `elastic::projected_cg` (Polonsky–Keer) for
//!   `p ≥ 0`, `gap ≥ 0`, `p·gap = 0`.
//! * [`nonlinear`]: foam densification and strain-stiffening tissue, as sequences of convex
//!   problems.
//! * [`auto`]: the rung a fidelity needs, with the reason.
//! * [`cuff_contact`]: any rung on a cuff's unrolled foam grid (arc × axial), the scene
//!   solve's entry point; `cg` the masked conjugate gradients it and the Pasternak grid share.
//! * `special`: Bessel, elliptic and `ln coth` integrals, Gauss–Legendre nodes.
//! * [`indentation`]: one indentation problem (SI) solved with a given or automatic rung.
//!
//! Everything here is SI; the indentation case file and the validation suite against Hertz and
//! the finite-element references live in `cuff-verify`.

pub mod auto;
pub(crate) mod cg;
pub mod cuff_contact;
pub mod elastic;
pub mod indentation;
pub mod nonlinear;
pub mod pasternak;
pub mod soft_tissue;
pub(crate) mod solved;
pub(crate) mod special;
pub mod winkler;

use crate::material::Layer;

/// The strip and ring grids stop this fraction short of a curved indenter's radius, where its
/// face (and the profile) ends.
pub(crate) const RADIUS_MARGIN: f64 = 1e-9;
/// The explicit rungs' grids extend this many overlap half-widths (the elastic rung starts
/// there and grows).
pub(crate) const DOMAIN_OVER_CONTACT: f64 = 1.25;

/// The indented body, SI.
#[derive(Debug, Clone, PartialEq)]
pub enum Body {
    /// Layers bonded to each other and to a rigid base; top (contact side) first.
    BondedLayers(Vec<Layer>),
    /// An elastic half-space.
    HalfSpace {
        /// Young's modulus `E` \[Pa\].
        youngs_modulus_pa: f64,
        /// Poisson's ratio `ν` [-].
        poisson: f64,
    },
}

impl Body {
    /// Total thickness \[m\]; `+∞` for a half-space.
    pub fn total_thickness_m(&self) -> f64 {
        match self {
            Body::BondedLayers(l) => l.iter().map(|x| x.thickness_m).sum(),
            Body::HalfSpace { .. } => f64::INFINITY,
        }
    }

    /// The top (contact-side) material `(E [Pa], ν)`.
    pub(crate) fn top_material(&self) -> (f64, f64) {
        match self {
            Body::BondedLayers(l) => l
                .first()
                .map(|x| (x.youngs_modulus_pa, x.poisson))
                .unwrap_or((f64::NAN, f64::NAN)),
            Body::HalfSpace {
                youngs_modulus_pa,
                poisson,
            } => (*youngs_modulus_pa, *poisson),
        }
    }

    /// A copy with every modulus multiplied by `factor` (linear materials scale exactly).
    pub fn scaled_modulus(&self, factor: f64) -> Body {
        match self {
            Body::BondedLayers(l) => Body::BondedLayers(
                l.iter()
                    .map(|x| Layer {
                        youngs_modulus_pa: x.youngs_modulus_pa * factor,
                        ..*x
                    })
                    .collect(),
            ),
            Body::HalfSpace {
                youngs_modulus_pa,
                poisson,
            } => Body::HalfSpace {
                youngs_modulus_pa: youngs_modulus_pa * factor,
                poisson: *poisson,
            },
        }
    }
}

/// The rigid indenter, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Indenter {
    /// Exact circle of radius `radius_m`, plane strain (results per unit length).
    Cylinder {
        /// Radius \[m\].
        radius_m: f64,
    },
    /// Exact sphere, axisymmetric.
    Sphere {
        /// Radius \[m\].
        radius_m: f64,
    },
    /// Flat-ended cylindrical punch of radius `radius_m`, axisymmetric.
    FlatPunch {
        /// Radius \[m\].
        radius_m: f64,
    },
}

impl Indenter {
    /// Height of the indenter face above its lowest point at distance `s` from the axis \[m\];
    /// `None` where the face does not exist (beyond a circle's radius or a punch's rim).
    pub fn profile(&self, s: f64) -> Option<f64> {
        let s = s.abs();
        match *self {
            Indenter::Cylinder { radius_m } | Indenter::Sphere { radius_m } => {
                if s < radius_m {
                    // R − √(R² − s²), written without cancellation.
                    Some(s * s / (radius_m + (radius_m * radius_m - s * s).sqrt()))
                } else {
                    None
                }
            }
            Indenter::FlatPunch { radius_m } => (s <= radius_m).then_some(0.0),
        }
    }

    /// The indenter radius \[m\].
    pub fn radius_m(&self) -> f64 {
        match *self {
            Indenter::Cylinder { radius_m }
            | Indenter::Sphere { radius_m }
            | Indenter::FlatPunch { radius_m } => radius_m,
        }
    }

    /// Plane strain (cylinder) or axisymmetric (sphere, punch).
    pub fn is_plane_strain(&self) -> bool {
        matches!(self, Indenter::Cylinder { .. })
    }

    /// Half-width of the geometric overlap at depth `δ` (the Winkler contact) \[m\].
    pub(crate) fn overlap_half_width(&self, depth_m: f64) -> f64 {
        match *self {
            Indenter::Cylinder { radius_m } | Indenter::Sphere { radius_m } => {
                let d = depth_m.min(radius_m);
                (d * (2.0 * radius_m - d)).max(0.0).sqrt()
            }
            Indenter::FlatPunch { radius_m } => radius_m,
        }
    }
}
