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
//! p95              95th percentile of active-cell pressures, MATLAB's `prctile` convention
//!                  (the k-th of n sorted values is the 100 (k − ½)/n-th percentile), the same
//!                  as the sensor metrics of `cuff-sensors` `map_metrics`, so simulated and measured
//!                  maps compare like for like
//! ```

use crate::stats::prctile_sorted;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::Vec3;

/// Pressure-map summary for one cuff (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldMetrics {
    /// Largest cell pressure \[Pa\].
    pub peak_pa: f64,
    /// 95th percentile of the active cells' pressures \[Pa\] (module docs).
    pub p95_pa: f64,
    /// Mean pressure over the active area \[Pa\].
    pub mean_active_pa: f64,
    /// Active area over the whole grid's area.
    pub active_area_fraction: f64,
    /// Active area \[m²\].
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
        p95_pa: prctile_sorted(&active, 95.0),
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
    use cuff_geometry::cuff_grid::CuffSurface;
    use cuff_geometry::math::Vec2;

    #[test]
    fn metrics_of_a_hand_made_field() {
        // 4 arc × 1 axial cells of equal area A; pressures 0, 10, 30, 0 kPa
        let s = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: 0.1,
            facing_rad: 0.0,
            wrap_rad: 0.4,
            z_centre_m: 0.0,
            width_m: 0.01,
        };
        let g = s.grid(4, 1).expect("grid");
        let a = g.cells[0].area_m2;
        let p = [0.0, 10e3, 30e3, 0.0];
        let m = field_metrics(&g, &p, 20e3);
        assert_eq!(m.peak_pa, 30e3);
        assert!((m.active_area_fraction - 0.5).abs() < 1e-15);
        assert!((m.mean_active_pa - 20e3).abs() < 1e-9); // (10 + 30) A / 2A
        assert!((m.normal_force_sum_n - 40e3 * a).abs() < 1e-12);
        assert!((m.fraction_above_threshold - 0.25).abs() < 1e-15);
        // CoP arc: (10·s1 + 30·s2)/40 with s1 = −0.1·0.05, s2 = +0.1·0.05 → +0.0025 m
        let cop = m.cop_m.expect("contact");
        assert!((cop[0] - 0.0025).abs() < 1e-15 && cop[1].abs() < 1e-15);
        // prctile of [10, 30] at 95 %: ranks are 25 % and 75 %, so clamped to 30
        assert!((m.p95_pa - 30e3).abs() < 1e-9);
        let none = field_metrics(&g, &[0.0; 4], 20e3);
        assert!(none.cop_m.is_none() && none.mean_active_pa == 0.0);
    }
}
