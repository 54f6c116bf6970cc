//! Linear elastic materials and the table of named cuff materials.
//!
//! The material `(E, ν)` itself, [`Material`], and its moduli live in `cuff-tissue` (the lowest
//! crate that needs them) and are re-exported here: one material type for foam, pads and tissue.
//!
//! Its equations (`M`, `E*`, `G`) are in [`cuff_tissue::material`].

use crate::error::FoundationError;
pub use cuff_tissue::material::{
    constrained_modulus, plane_strain_modulus, shear_modulus, Material,
};

/// One bonded linear elastic layer, SI: the one layer type of the workspace (foam, tissue, a
/// strap pad, an indented body's layer). Validated by [`Layer::new`]: `E > 0`, `−1 < ν < 0.5`,
/// `h > 0`, all finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layer {
    /// Young's modulus `E` \[Pa\].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio `ν` [-].
    pub poisson: f64,
    /// Thickness `h` \[m\].
    pub thickness_m: f64,
}

impl Layer {
    /// Checked constructor: a thickness that is positive and finite.
    pub fn new(material: Material, thickness_m: f64) -> Result<Self, FoundationError> {
        if !(thickness_m.is_finite() && thickness_m > 0.0) {
            return Err(FoundationError::NonPositive {
                what: "layer thickness",
                value: thickness_m,
            });
        }
        Ok(Layer {
            youngs_modulus_pa: material.youngs_modulus_pa,
            poisson: material.poisson,
            thickness_m,
        })
    }

    /// The layer's material.
    pub fn material(&self) -> Material {
        Material {
            youngs_modulus_pa: self.youngs_modulus_pa,
            poisson: self.poisson,
        }
    }

    /// Constrained modulus `M` (Pa).
    pub fn constrained_modulus_pa(&self) -> f64 {
        constrained_modulus(self.youngs_modulus_pa, self.poisson)
    }

    /// Shear modulus `G` (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        shear_modulus(self.youngs_modulus_pa, self.poisson)
    }

    /// Normal compliance per unit area `h / M` (m/Pa).
    pub fn compliance(&self) -> f64 {
        self.thickness_m / self.constrained_modulus_pa()
    }

    /// Shear compliance per unit area `h / G` (m/Pa).
    pub fn shear_compliance(&self) -> f64 {
        self.thickness_m / self.shear_modulus_pa()
    }
}

/// A named entry of the materials table with where its numbers come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NamedMaterial {
    /// The name scenes use.
    pub name: &'static str,
    /// Its moduli.
    pub material: Material,
    /// Source of each value, or the admission that there is none.
    pub source: &'static str,
}

/// The table of named materials (see `docs/sources.md` §2 for the survey).
///
/// | name | E (kPa) | ν | source |
/// |---|---|---|---|
/// | `EVA` | 1000 | 0.05 | **no published E found**; 1 MPa sits in the 0.3–3 MPa band suggested (uncited) for soft EVA/PE foams; ν = 0.05 is the thesis' EVA-like validation foam (ch. 8) |
/// | `Pelite` | 990 | 0.20 | E: Sanders & Daly 1994, POI 18(1):43, compressive tangent below 80 kPa (0.99 ± 0.11 MPa); ν: **no source**, closed-cell foam judgement (0.1–0.3) |
/// | `PU_foam` | 150 | 0.25 | **no source**: open-cell PU comfort foam, E of order 0.05–0.5 MPa (uncited judgement); ν judgement |
/// | `soft_tissue` | 30 | 0.45 | E: within 10–90 kPa reported for lower-limb sites (Zheng & Mak 1999, unchecked recollection); ν = 0.45 as used by Lu & Zheng 2004, Med Biol Eng Comput 42:535 |
pub const MATERIALS: [NamedMaterial; 4] = [
    NamedMaterial {
        name: "EVA",
        material: Material { youngs_modulus_pa: 1.0e6, poisson: 0.05 },
        source: "E: no published value found, 1 MPa is inside the uncited 0.3-3 MPa band for soft EVA/PE foams; nu: thesis ch. 8 EVA-like validation foam",
    },
    NamedMaterial {
        name: "Pelite",
        material: Material { youngs_modulus_pa: 0.99e6, poisson: 0.2 },
        source: "E: Sanders & Daly 1994, POI 18(1):43 (compressive tangent < 80 kPa); nu: no source, closed-cell foam judgement",
    },
    NamedMaterial {
        name: "PU_foam",
        material: Material { youngs_modulus_pa: 0.15e6, poisson: 0.25 },
        source: "no source: open-cell PU comfort foam, E of order 0.05-0.5 MPa (uncited judgement)",
    },
    NamedMaterial {
        name: "soft_tissue",
        material: Material { youngs_modulus_pa: 30.0e3, poisson: 0.45 },
        source: "E: inside 10-90 kPa for lower-limb sites (Zheng & Mak 1999, unchecked); nu: Lu & Zheng 2004, Med Biol Eng Comput 42:535",
    },
];

/// Look a material up by name (case-insensitive; `-`, `_` and spaces are equivalent).
pub fn named_material(name: &str) -> Result<NamedMaterial, FoundationError> {
    let norm = |s: &str| s.to_ascii_lowercase().replace(['-', ' '], "_");
    let key = norm(name);
    MATERIALS
        .iter()
        .find(|m| norm(m.name) == key)
        .copied()
        .ok_or_else(|| FoundationError::UnknownMaterial {
            name: name.to_string(),
            known: MATERIALS
                .iter()
                .map(|m| m.name)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constrained_modulus_limits() {
        let m = Material::new(1.0e6, 0.0).expect("valid");
        assert!((m.constrained_modulus_pa() - 1.0e6).abs() < 1e-6);
        // ν = 0.25: M = E·0.75/(1.25·0.5) = 1.2 E
        let m = Material::new(1.0e6, 0.25).expect("valid");
        assert!((m.constrained_modulus_pa() - 1.2e6).abs() < 1e-6);
        assert!(Material::new(1.0e6, 0.5).is_err());
        assert!(Material::new(1.0e6, -1.0).is_err());
        assert!(Material::new(0.0, 0.2).is_err());
    }

    #[test]
    fn lookup_is_forgiving_about_case_and_separators() {
        assert_eq!(named_material("eva").expect("known").name, "EVA");
        assert_eq!(named_material("pu-foam").expect("known").name, "PU_foam");
        let err = named_material("EVB").expect_err("unknown");
        assert!(err.to_string().contains("EVA, Pelite"));
    }
}

/// A layer's viscous branch: the standard linear solid (Zener) of a layer is its elastic spring
/// (the long-time, equilibrium modulus the static solves use) beside a Maxwell element of
/// modulus `E₁ = modulus_ratio · E` and relaxation time `τ = η / E₁`; under a step strain the
/// layer's stress relaxes from `(1 + ratio)·E ε` to `E ε` as `exp(−t/τ)`. Checked by
/// [`Viscosity::new`]: ratio in `[0, 1000]`, `τ` in `(0, 10⁶]` s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viscosity {
    /// `E₁ / E` (≥ 0).
    pub modulus_ratio: f64,
    /// `τ = η / E₁` (s, > 0).
    pub relaxation_s: f64,
}

impl Viscosity {
    /// Largest modulus ratio accepted: a Maxwell branch a thousand times the layer's modulus.
    pub const MAX_RATIO: f64 = 1e3;
    /// Longest relaxation time accepted (s): about eleven days.
    pub const MAX_RELAXATION_S: f64 = 1e6;

    /// Checked constructor.
    pub fn new(modulus_ratio: f64, relaxation_s: f64) -> Result<Self, FoundationError> {
        if !(modulus_ratio.is_finite() && (0.0..=Self::MAX_RATIO).contains(&modulus_ratio)) {
            return Err(FoundationError::InvalidField {
                field: "viscous.modulus_ratio".into(),
                value: modulus_ratio,
                valid: format!("in [0, {}]", Self::MAX_RATIO),
            });
        }
        if !(relaxation_s.is_finite()
            && relaxation_s > 0.0
            && relaxation_s <= Self::MAX_RELAXATION_S)
        {
            return Err(FoundationError::InvalidField {
                field: "viscous.relaxation_s".into(),
                value: relaxation_s,
                valid: format!("in (0, {}] s", Self::MAX_RELAXATION_S),
            });
        }
        Ok(Viscosity {
            modulus_ratio,
            relaxation_s,
        })
    }
}
