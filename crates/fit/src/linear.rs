//! Linear elasto-gap spring (thesis eq. 6.2 / 7.1 without the damper): `F(x) = −k x`,
//! `k = −Σ xᵢFᵢ / Σ xᵢ²`, least squares over the whole curve.

use serde::{Deserialize, Serialize};

use crate::prepare::{check_flat, prepare, rms};
use crate::{FitError, SpringPoint, MIN_POINTS_LINEAR};

/// Thesis eq. 7.1 without damping: `F = −k x` (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearElastoGapFit {
    /// Spring constant (N/m).
    pub k_n_per_m: f64,
    /// RMS of `F_model − F` over the curve (N).
    pub rms_residual_n: f64,
}

impl LinearElastoGapFit {
    /// Restoring force at displacement `x_m` (N).
    pub fn force_n(&self, x_m: f64) -> f64 {
        -self.k_n_per_m * x_m
    }
}

/// Linear elasto-gap spring through the secured state, `F = −k x` (thesis eq. 7.1, no damper).
pub fn fit_linear_elasto_gap(curve: &[SpringPoint]) -> Result<LinearElastoGapFit, FitError> {
    let p = prepare(curve, "linear elasto-gap", MIN_POINTS_LINEAR)?;
    check_flat(&p)?;
    // Scaled sums keep the ratio well conditioned whatever the units' magnitudes.
    let (sxf, sxx) = p.x.iter().zip(&p.f).fold((0.0, 0.0), |(a, b), (&x, &f)| {
        let xs = x / p.x_scale;
        (a + xs * f, b + xs * xs)
    });
    if sxx <= 0.0 {
        return Err(FitError::TooShort {
            model: "linear elasto-gap",
            points: 1,
            needed: MIN_POINTS_LINEAR,
        });
    }
    let k = -(sxf / sxx) / p.x_scale;
    let fit = LinearElastoGapFit {
        k_n_per_m: k,
        rms_residual_n: 0.0,
    };
    let rms_residual_n = rms(p.x.iter().zip(&p.f).map(|(&x, &f)| fit.force_n(x) - f));
    Ok(LinearElastoGapFit {
        rms_residual_n,
        ..fit
    })
}
