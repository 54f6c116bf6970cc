//! [`Material`]: an isotropic linear elastic material `(E, ν)`, the one material type of the
//! workspace (a foam layer, a strap pad, the soft tissue); `cuff-foundation` re-exports it.
//!
//! ## Moduli
//! ```text
//! M  = E (1 − ν) / ((1 + ν)(1 − 2ν))   constrained (P-wave, oedometric) modulus
//! E* = E / (1 − ν²)                     plane-strain modulus
//! G  = E / (2 (1 + ν))                  shear modulus
//! ```
//! A thin layer bonded to a rigid shell and compressed normal to its face cannot expand
//! sideways, so its one-dimensional stiffness is `M` (linear elasticity with
//! `ε_xx = ε_yy = 0`: `σ_zz = (λ + 2μ) ε_zz`; Johnson, *Contact Mechanics*, 1985, §5.9;
//! Timoshenko & Goodier, *Theory of Elasticity*, §84). It tends to `E` as ν → 0 and diverges as
//! ν → ½ (incompressible layers do not act as springs).
//!
//! [`Material::new`] takes every `(E, ν)` of linear elasticity (`E > 0`, `−1 < ν < ½`); the
//! tissue cross-section asks for less compressibility still (ν ≤ [`crate::section::MAX_POISSON`])
//! where it is built ([`crate::TissueSection::new`]).

use crate::error::{invalid, TissueError};

/// Constrained (oedometric, P-wave) modulus `M = E(1−ν)/((1+ν)(1−2ν))` \[Pa\].
pub fn constrained_modulus(youngs_modulus_pa: f64, poisson: f64) -> f64 {
    youngs_modulus_pa * (1.0 - poisson) / ((1.0 + poisson) * (1.0 - 2.0 * poisson))
}

/// Plane-strain modulus `E* = E/(1−ν²)` \[Pa\].
pub fn plane_strain_modulus(youngs_modulus_pa: f64, poisson: f64) -> f64 {
    youngs_modulus_pa / (1.0 - poisson * poisson)
}

/// Shear modulus `G = E/(2(1+ν))` \[Pa\].
pub fn shear_modulus(youngs_modulus_pa: f64, poisson: f64) -> f64 {
    youngs_modulus_pa / (2.0 * (1.0 + poisson))
}

/// An isotropic linear elastic material (SI: Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus `E` \[Pa\].
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio `ν` [-].
    pub poisson: f64,
}

impl Material {
    /// Checked constructor: `E > 0` and finite, `−1 < ν < 0.5`.
    pub fn new(youngs_modulus_pa: f64, poisson: f64) -> Result<Self, TissueError> {
        if !(youngs_modulus_pa.is_finite() && youngs_modulus_pa > 0.0) {
            return Err(invalid(
                "youngs_modulus",
                youngs_modulus_pa,
                "positive and finite [Pa]",
            ));
        }
        if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
            return Err(invalid("poisson", poisson, "in (−1, 0.5)"));
        }
        Ok(Material {
            youngs_modulus_pa,
            poisson,
        })
    }

    /// Constrained modulus `M = E(1−ν)/((1+ν)(1−2ν))` (Pa).
    pub fn constrained_modulus_pa(&self) -> f64 {
        constrained_modulus(self.youngs_modulus_pa, self.poisson)
    }

    /// Plane-strain modulus `E* = E / (1 − ν²)` (Pa).
    pub fn plane_strain_modulus_pa(&self) -> f64 {
        plane_strain_modulus(self.youngs_modulus_pa, self.poisson)
    }

    /// Shear modulus `G = E / (2(1 + ν))` (Pa).
    pub fn shear_modulus_pa(&self) -> f64 {
        shear_modulus(self.youngs_modulus_pa, self.poisson)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checked_constructor_takes_linear_elasticity_s_range() {
        assert!(Material::new(1.0e6, 0.0).is_ok());
        assert!(Material::new(1.0e6, 0.49).is_ok());
        assert!(Material::new(1.0e6, 0.5).is_err());
        assert!(Material::new(1.0e6, -1.0).is_err());
        assert!(Material::new(0.0, 0.2).is_err());
        assert!(Material::new(f64::NAN, 0.2).is_err());
    }

    #[test]
    fn constrained_modulus_is_e_at_zero_poisson() {
        let m = Material::new(1.0e6, 0.0).expect("valid");
        assert_eq!(m.constrained_modulus_pa(), 1.0e6);
    }
}
