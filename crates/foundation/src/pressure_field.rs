//! Metrics of one cuff's pressure map (DESIGN §2 outputs; thesis ch. 4 definitions).
//!
//! For cells with pressure `p_i ≥ 0`, area `A_i`, unrolled coordinates `(s_i, z_i)`:
//!
//! ```text
//! active           p_i > 0
//! contact force    F = Σ p_i A_i n_i            (vector, N), normal-force sum Σ p_i A_i
//! mean active      p̄ = Σ p_i A_i / Σ_active A_i
//! active fraction  Σ_active A_i / Σ A_i
//! CoP              (Σ p_i A_i s_i, Σ p_i A_i z_i) / Σ p_i A_i
//! p95              95th percentile of active-cell pressures, linear interpolation between
//!                  order statistics at rank 0.95 (n − 1) (numpy's default)
//! ```

use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::Vec3;

/// Pressure-map summary for one cuff (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldMetrics {
    pub peak_pa: f64,
    pub p95_pa: f64,
    pub mean_active_pa: f64,
    pub active_area_fraction: f64,
    pub active_area_m2: f64,
    /// Resultant force of the foam on the limb (N).
    pub force_n: Vec3,
    /// Sum of the cells' normal forces `Σ p A` (N).
    pub normal_force_sum_n: f64,
    /// Centre of pressure `[arc, axial]` (m); `None` when nothing touches.
    pub cop_m: Option<[f64; 2]>,
    /// Area fraction above a threshold pressure (the one passed to [`field_metrics`]).
    pub fraction_above_threshold: f64,
}

/// Percentile `q ∈ [0, 1]` of sorted values by linear interpolation at rank `q (n − 1)`.
pub fn percentile_sorted(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => 0.0,
        1 => sorted[0],
        n => {
            let r = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let lo = r.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            let w = r - lo as f64;
            sorted[lo] * (1.0 - w) + sorted[hi] * w
        }
    }
}

/// Compute the metrics of `pressures_pa` on `grid`; `threshold_pa` sets `fraction_above_threshold`.
pub fn field_metrics(grid: &CellGrid, pressures_pa: &[f64], threshold_pa: f64) -> FieldMetrics {
    let mut total_area = 0.0;
    let mut active_area = 0.0;
    let mut above_area = 0.0;
    let mut force = Vec3::zeros();
    let mut fsum = 0.0;
    let mut ms = 0.0;
    let mut mz = 0.0;
    let mut peak: f64 = 0.0;
    let mut active: Vec<f64> = Vec::new();
    for (c, &p) in grid.cells.iter().zip(pressures_pa) {
        total_area += c.area_m2;
        if p > 0.0 {
            let f = p * c.area_m2;
            active_area += c.area_m2;
            force += c.normal * f;
            fsum += f;
            ms += f * c.arc_m;
            mz += f * c.axial_m;
            peak = peak.max(p);
            active.push(p);
            if p > threshold_pa {
                above_area += c.area_m2;
            }
        }
    }
    active.sort_by(f64::total_cmp);
    FieldMetrics {
        peak_pa: peak,
        p95_pa: percentile_sorted(&active, 0.95),
        mean_active_pa: if active_area > 0.0 {
            fsum / active_area
        } else {
            0.0
        },
        active_area_fraction: if total_area > 0.0 {
            active_area / total_area
        } else {
            0.0
        },
        active_area_m2: active_area,
        force_n: force,
        normal_force_sum_n: fsum,
        cop_m: if fsum > 0.0 {
            Some([ms / fsum, mz / fsum])
        } else {
            None
        },
        fraction_above_threshold: if total_area > 0.0 {
            above_area / total_area
        } else {
            0.0
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentile_interpolates() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(percentile_sorted(&v, 0.5), 3.0);
        // rank 0.95·4 = 3.8 → 4 + 0.8·1
        assert!((percentile_sorted(&v, 0.95) - 4.8).abs() < 1e-12);
        assert_eq!(percentile_sorted(&[], 0.95), 0.0);
    }
}
