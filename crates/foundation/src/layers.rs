//! Layer stacks in series: the Winkler stiffness of foam (and tissue) layers.
//!
//! Thin layers bonded face to face carry the same normal pressure `p` and add their
//! compressions `h_i p / M_i`, so the stack's foundation modulus is
//!
//! ```text
//! k = 1 / Σ_i (h_i / M_i)          [Pa/m]
//! ```
//!
//! (DESIGN §2; the thesis' `k_s = 1 / ∫ g(z)/E(z) dz` over the thickness with the constrained
//! modulus in place of `E`, which is what a bonded thin layer feels). A limb soft-tissue layer is
//! one more term in the same sum.

use crate::error::FoundationError;
use crate::material::Material;

/// One bonded layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layer {
    pub material: Material,
    pub thickness_m: f64,
}

impl Layer {
    pub fn new(material: Material, thickness_m: f64) -> Result<Self, FoundationError> {
        if !(thickness_m.is_finite() && thickness_m > 0.0) {
            return Err(FoundationError::NonPositive {
                what: "layer thickness",
                value: thickness_m,
            });
        }
        Ok(Layer {
            material,
            thickness_m,
        })
    }
    /// Compliance per unit area `h / M` (m/Pa).
    pub fn compliance(&self) -> f64 {
        self.thickness_m / self.material.constrained_modulus_pa()
    }
}

/// Series stiffness `1 / Σ h_i/M_i` of the given layers (Pa/m).
pub fn series_stiffness<'a>(
    layers: impl IntoIterator<Item = &'a Layer>,
) -> Result<f64, FoundationError> {
    let mut compliance = 0.0;
    let mut n = 0;
    for l in layers {
        compliance += l.compliance();
        n += 1;
    }
    if n == 0 {
        return Err(FoundationError::EmptyStack);
    }
    Ok(1.0 / compliance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_equal_layers_halve_the_stiffness() {
        let m = Material::new(1.0e6, 0.1).expect("valid");
        let one = Layer::new(m, 0.005).expect("valid");
        let k1 = series_stiffness([&one]).expect("one layer");
        let k2 = series_stiffness([&one, &one]).expect("two layers");
        assert!((k1 / k2 - 2.0).abs() < 1e-12);
        assert!((k1 - m.constrained_modulus_pa() / 0.005).abs() < 1e-6 * k1);
        assert!(series_stiffness(std::iter::empty()).is_err());
        assert!(Layer::new(m, -1.0).is_err());
    }
}
