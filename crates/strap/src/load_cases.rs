//! Load cases: gait forces and moments applied to the secured limb.
//!
//! From the secured pose, with every strap fastened as an elastic band (see
//! [`crate::routing`]), the external wrench `[F; x × F + M]` of each load case is added and the
//! pose equilibrium re-solved on the free DOFs; its tangential part (`F_z`, `M_z`) goes to the
//! friction solve of [`crate::friction`]. Per cuff: the pressure-map metrics, the CoP shift from
//! the secured state, and a separation flag when the cuff has lost contact entirely. Across load
//! cases ([`variability`]): the sample variances (n − 1) of the CoP's arc and axial coordinates
//! and of the active-area fraction, the thesis' ch. 4 metrics.

use crate::equilibrium::{Evaluator, MOMENT_ARM_M};
use crate::friction::{self, FrictionPatch};
use crate::readout::cuff_results;
use crate::scene::Scene;
use crate::solution::{LoadCaseCuff, LoadCaseResult, Solution, UnsolvedLoadCase, Variability};
use cuff_foundation::material::Layer;
use cuff_foundation::stats::sample_variance;

/// Series shear stiffness of a cuff's foam (and the tissue) per unit area `1 / Σ h/G` (Pa/m).
pub(crate) fn shear_stiffness(scene: &Scene, ci: usize) -> f64 {
    let c: f64 = scene.cuffs[ci]
        .foam
        .iter()
        .chain(scene.tissue.iter())
        .map(Layer::shear_compliance)
        .sum();
    1.0 / c
}

/// Solve every load case of the scene from the secured state `sol`: the solved ones, and those
/// whose limb could not be evaluated where their solve ended, with why.
pub(crate) fn solve_load_cases(
    scene: &Scene,
    ev: &mut Evaluator,
    sol: &Solution,
) -> (Vec<LoadCaseResult>, Vec<UnsolvedLoadCase>) {
    let bands = sol.bands();
    let strap_force: f64 = sol.straps.iter().map(|s| s.force_n.norm()).sum();
    let mut out = Vec::with_capacity(scene.load_cases.len());
    let mut unsolved = Vec::new();
    for lc in &scene.load_cases {
        let applied = lc.wrench();
        let scale = strap_force + lc.force_n.norm() + lc.moment_nm.norm() / MOMENT_ARM_M;
        let eq = ev.equilibrate(sol.pose, &bands, &applied, scale);
        // a converged solve ended on an evaluation at its pose: the buffers already hold it
        let e = match ev.last_converged.take() {
            Some((pose, e)) if pose == eq.pose => e,
            _ => match ev.evaluate(&eq.pose, &bands, &applied) {
                Some(e) => e,
                None => {
                    unsolved.push(UnsolvedLoadCase {
                        name: lc.name.clone(),
                        status: eq.status,
                        contact_failure: ev.contact_failure.take(),
                    });
                    continue;
                }
            },
        };
        let results = cuff_results(ev, &e.cuff_wrenches, &e.max_overlaps_m);
        let patches: Vec<FrictionPatch> = results
            .iter()
            .enumerate()
            .map(|(ci, r)| FrictionPatch {
                grid: &r.grid,
                pressures_pa: &r.pressures_pa,
                k_t_pa_per_m: shear_stiffness(scene, ci),
            })
            .collect();
        // the friction result has one entry per patch, i.e. per cuff, as `results` has
        let fr = friction::solve(&patches, scene.skin_friction, applied[2], applied[5]);
        let cuffs = results
            .iter()
            .zip(&sol.cuffs)
            .enumerate()
            .map(|(ci, (r, secured))| {
                let cop_shift_m = match (r.metrics.cop_m, secured.metrics.cop_m) {
                    (Some(a), Some(b)) => Some([a[0] - b[0], a[1] - b[1]]),
                    _ => None,
                };
                let separated = r.metrics.normal_force_sum_n <= 0.0;
                LoadCaseCuff {
                    result: r.clone(),
                    cop_shift_m,
                    separated,
                    friction_utilisation: fr.utilisation[ci],
                    slip_area_fraction: fr.slip_area_fraction[ci],
                    slipped: !fr.holds && !separated,
                }
            })
            .collect();
        out.push(LoadCaseResult {
            name: lc.name.clone(),
            status: eq.status,
            residual_n: eq.residual_n,
            iterations: eq.iterations,
            pose: eq.pose,
            displacement_m: eq.pose.translation() - sol.pose.translation(),
            rotation_rad: eq.pose.rotation() - sol.pose.rotation(),
            cuffs,
            strap_tensions_n: e.straps.iter().map(|s| s.end_tensions_n).collect(),
            friction: fr,
            applied,
        });
    }
    (out, unsolved)
}

/// Per cuff: CoP and active-area variances over the load cases.
pub fn variability(cases: &[LoadCaseResult], n_cuffs: usize) -> Vec<Variability> {
    // every load case has one cuff entry per cuff of the scene (`n_cuffs`)
    (0..n_cuffs)
        .map(|ci| {
            let cops: Vec<[f64; 2]> = cases
                .iter()
                .filter_map(|c| c.cuffs[ci].result.metrics.cop_m)
                .collect();
            let xs: Vec<f64> = cops.iter().map(|c| c[0]).collect();
            let zs: Vec<f64> = cops.iter().map(|c| c[1]).collect();
            let act: Vec<f64> = cases
                .iter()
                .map(|c| c.cuffs[ci].result.metrics.active_area_fraction)
                .collect();
            Variability {
                cop_variance_m2: [sample_variance(&xs), sample_variance(&zs)],
                active_area_variance: sample_variance(&act),
            }
        })
        .collect()
}
