//! Results read off an [`Evaluator`]'s state: per-cuff results at its current pressures, shared
//! by the securing-in and the load cases.

use crate::equilibrium::Evaluator;
use crate::solution::CuffResult;
use cuff_foundation::limits::map_limits;
use cuff_foundation::pressure_field::field_metrics;
use cuff_geometry::math::Vec6;

/// Capillary closing pressure used for the "area above" metric (Pa): 32 mmHg
/// (`cuff_foundation::limits`, the one home of the thresholds).
pub const CAPILLARY_PA: f64 = cuff_foundation::limits::CAPILLARY_CLOSING_PA;

/// Per-cuff results at the evaluator's current pressures, with the evaluation's per-cuff
/// wrenches and largest overlaps (one entry per cuff, as every evaluation gives).
pub(crate) fn cuff_results(
    ev: &Evaluator,
    wrenches: &[Vec6],
    max_overlaps: &[f64],
) -> Vec<CuffResult> {
    let scene = ev.scene;
    // every evaluation (and the unroutable fallback) gives one wrench and overlap per cuff, and
    // the evaluator one grid, pressure buffer and clamp state per cuff
    scene
        .cuffs
        .iter()
        .enumerate()
        .map(|(ci, cuff)| {
            let thickness: f64 = cuff
                .foam
                .iter()
                .chain(scene.tissue.iter())
                .map(|l| l.thickness_m)
                .sum();
            CuffResult {
                name: cuff.name.clone(),
                grid: ev.grids[ci].clone(),
                pressures_pa: ev.pressures[ci].clone(),
                metrics: field_metrics(&ev.grids[ci], &ev.pressures[ci], CAPILLARY_PA),
                limits: map_limits(&ev.grids[ci], &ev.pressures[ci], scene.wear_time_s),
                wrench: wrenches[ci],
                k_pa_per_m: cuff.k_pa_per_m,
                max_overlap_m: max_overlaps[ci].max(0.0),
                // validation gives every layer a positive thickness, so `thickness > 0`; on
                // the soft-tissue rung the foam's own strain, p / (k h), the tissue taking the
                // rest of the overlap
                max_strain: if ev.models[ci].model == cuff_foundation::Model::SoftTissue {
                    field_metrics(&ev.grids[ci], &ev.pressures[ci], CAPILLARY_PA).peak_pa
                        / (cuff.k_pa_per_m * thickness)
                } else {
                    max_overlaps[ci].max(0.0) / thickness
                },
                clamp_offset_m: cuff.is_floating().then(|| ev.clamps[ci].offset_m),
                deep_tissue: None,
            }
        })
        .collect()
}
