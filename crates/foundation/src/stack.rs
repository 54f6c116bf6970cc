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
//! one more term in the same sum. Under a tangential traction the layers shear in series the same
//! way, `k_t = 1 / Σ_i (h_i / G_i)`.

use crate::error::FoundationError;
use crate::material::Layer;

/// What a stack of bonded layers (skin side first) knows about itself.
pub trait Stack {
    /// Total thickness `Σ h_i` (m).
    fn thickness_m(&self) -> f64;
    /// Normal series stiffness `1 / Σ h_i/M_i` (Pa/m); an error for an empty stack.
    fn series_stiffness(&self) -> Result<f64, FoundationError>;
    /// Shear series stiffness `1 / Σ h_i/G_i` (Pa/m); an error for an empty stack.
    fn shear_series_stiffness(&self) -> Result<f64, FoundationError>;
}

impl Stack for [Layer] {
    fn thickness_m(&self) -> f64 {
        self.iter().map(|l| l.thickness_m).sum()
    }

    fn series_stiffness(&self) -> Result<f64, FoundationError> {
        series_stiffness(self)
    }

    fn shear_series_stiffness(&self) -> Result<f64, FoundationError> {
        if self.is_empty() {
            return Err(FoundationError::EmptyStack);
        }
        Ok(1.0 / self.iter().map(Layer::shear_compliance).sum::<f64>())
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
    use crate::material::Material;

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

    #[test]
    fn a_stack_knows_its_thickness_and_shear_stiffness() {
        let m = Material::new(1.2e6, 0.2).expect("valid");
        let stack = [
            Layer::new(m, 0.002).expect("valid"),
            Layer::new(m, 0.003).expect("valid"),
        ];
        assert!((stack.thickness_m() - 0.005).abs() < 1e-15);
        // G = 1.2e6 / 2.4 = 0.5 MPa; k_t = G / h over 5 mm = 1e8 Pa/m
        let kt = stack.shear_series_stiffness().expect("two layers");
        assert!((kt / 1.0e8 - 1.0).abs() < 1e-12);
        let empty: [Layer; 0] = [];
        assert!(empty.shear_series_stiffness().is_err());
    }
}
