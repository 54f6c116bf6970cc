//! Perfectly coupled (rigid) model (thesis §6.1, eq. 6.1): under a segment load `L` the
//! interaction force is `L` at zero relative displacement; compared with the curve and the
//! fitted precompression model.

use serde::{Deserialize, Serialize};

use crate::prepare::{prepare, Prepared};
use crate::{FitError, PrecompressionFit, SpringPoint, MIN_POINTS_LINEAR};

/// The rigid model under one segment load, and what it misses (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerfectlyCoupled {
    /// Applied segment load along +x (N).
    pub load_n: f64,
    /// Interaction force of the rigid model: the full load (N).
    pub interaction_force_n: f64,
    /// Relative displacement of the rigid model: zero (m).
    pub displacement_m: f64,
    /// Force on the side the load pushes into, rigid model: `|L|` (N).
    pub loaded_side_force_n: f64,
    /// Force on the other side, rigid model: zero, no securing force (N).
    pub unloaded_side_force_n: f64,
    /// Displacement at which the curve's restoring force balances the load, interpolated; `None`
    /// when the load is beyond the curve's range (m).
    pub curve_displacement_m: Option<f64>,
    /// Displacement of the precompression model under the load (m).
    pub precompression_displacement_m: f64,
    /// Force on the loaded side, precompression model (N).
    pub precompression_loaded_side_force_n: f64,
    /// Force on the other side, precompression model (N).
    pub precompression_unloaded_side_force_n: f64,
    /// Preload the rigid model leaves out (N).
    pub missed_preload_n: f64,
    /// How much the rigid model underestimates the loaded side's force (N): the other side's
    /// force, which the loaded side must also balance.
    pub missed_peak_force_n: f64,
}

/// The rigid (perfectly coupled) model under a segment load `load_n` along +x, against the curve
/// and the fitted precompression model.
pub fn perfectly_coupled(
    curve: &[SpringPoint],
    precompression: &PrecompressionFit,
    load_n: f64,
) -> Result<PerfectlyCoupled, FitError> {
    if !load_n.is_finite() {
        return Err(FitError::InvalidLoad { load_n });
    }
    let p = prepare(curve, "perfectly coupled", MIN_POINTS_LINEAR)?;
    let x_model = precompression.displacement_m(load_n);
    let [f1, f2] = precompression.side_forces_n(x_model);
    let (loaded, unloaded) = if load_n >= 0.0 { (f1, f2) } else { (f2, f1) };
    Ok(PerfectlyCoupled {
        load_n,
        interaction_force_n: load_n,
        displacement_m: 0.0,
        loaded_side_force_n: load_n.abs(),
        unloaded_side_force_n: 0.0,
        curve_displacement_m: balance_on_curve(&p, load_n),
        precompression_displacement_m: x_model,
        precompression_loaded_side_force_n: loaded,
        precompression_unloaded_side_force_n: unloaded,
        missed_preload_n: precompression.preload_n,
        missed_peak_force_n: loaded - load_n.abs(),
    })
}

/// First displacement outward from the secured state, in the load's direction, where
/// `F(x) + L = 0`, by linear interpolation between samples.
fn balance_on_curve(p: &Prepared, load_n: f64) -> Option<f64> {
    let g: Vec<f64> = p.f.iter().map(|f| f + load_n).collect();
    let n = p.x.len();
    // Start at the sample nearest x = 0. Every index below is < n: `i0` comes from 0..n and
    // `step` only returns neighbours inside 0..n.
    let i0 = (0..n).min_by(|&i, &j| p.x[i].abs().total_cmp(&p.x[j].abs()))?;
    if g[i0] == 0.0 {
        return Some(p.x[i0]);
    }
    let step = |i: usize| -> Option<usize> {
        if load_n >= 0.0 {
            (i + 1 < n).then_some(i + 1)
        } else {
            i.checked_sub(1)
        }
    };
    let mut i = i0;
    while let Some(j) = step(i) {
        if g[i] == 0.0 {
            return Some(p.x[i]);
        }
        if g[i].signum() != g[j].signum() {
            let t = g[i] / (g[i] - g[j]);
            return Some(p.x[i] + t * (p.x[j] - p.x[i]));
        }
        i = j;
    }
    (g[i] == 0.0).then_some(p.x[i])
}
