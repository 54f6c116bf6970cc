//! A scene's sensor arrays read off a finished [`Solution`]: each sensor's cuff map in the
//! secured state, then in each solved load case (scene order), sampled onto its sensels by
//! [`cuff_sensors::sensor_sampling::sample_sequence`] — the area average
//!
//! ```text
//! p_rc = (1/A_s) Σ_ij p_ij |F_rc ∩ C_ij|
//! ```
//!
//! over sensel `(r, c)`'s footprint `F_rc` (area `A_s`) and the cells `C_ij`, so that
//! `Σ_rc p_rc A_s` is the map's force over the sensor (the whole cuff's when the sensor covers
//! its foam). Values leave in kPa, one frame per map, no frame times. The gait sequence's
//! sensors are read during the sequence instead ([`crate::gait::sensor_sequence`]).
//!
//! Formatting the sequence (a synthetic Tekscan recording, its metrics in a summary) is the
//! caller's; this module reads no files.

use crate::scene::SensorSpec;
use crate::solution::Solution;
use cuff_sensors::map_metrics::PressureSequence;
use cuff_sensors::sensor_sampling::{sample_sequence, CuffMap};
use cuff_sensors::SensorsError;

/// Why a sensor's maps could not be read off a solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SensorMapError {
    /// The solution has no result for the sensor's cuff (the solution is not the scene's).
    #[error("sensor {sensor:?}: its cuff has no result")]
    NoCuffResult {
        /// The sensor's name.
        sensor: String,
    },
    /// A load case has no result for the sensor's cuff.
    #[error("sensor {sensor:?}: load case {load_case:?} has no result for its cuff")]
    NoLoadCaseResult {
        /// The sensor's name.
        sensor: String,
        /// The load case's name.
        load_case: String,
    },
    /// The maps do not sample onto the sensor (e.g. it lies off its cuff's grid).
    #[error("sensor {sensor:?}: {source}")]
    Sampling {
        /// The sensor's name.
        sensor: String,
        /// What the sampling found.
        source: SensorsError,
    },
}

/// What each frame of [`sequence`] is: `secured`, then the solved load cases by name.
pub fn frame_names(sol: &Solution) -> Vec<String> {
    std::iter::once("secured".to_owned())
        .chain(sol.load_cases.iter().map(|l| l.name.clone()))
        .collect()
}

/// Sensor `s`'s sampled sequence: the secured state, then each solved load case
/// ([`frame_names`]), in kPa on the sensor's grid.
pub fn sequence(s: &SensorSpec, sol: &Solution) -> Result<PressureSequence, SensorMapError> {
    let Some(c) = sol.cuffs.get(s.cuff) else {
        return Err(SensorMapError::NoCuffResult {
            sensor: s.name.clone(),
        });
    };
    let mut maps = vec![CuffMap {
        grid: &c.grid,
        pressures_pa: &c.pressures_pa,
    }];
    for l in &sol.load_cases {
        let Some(lc) = l.cuffs.get(s.cuff) else {
            return Err(SensorMapError::NoLoadCaseResult {
                sensor: s.name.clone(),
                load_case: l.name.clone(),
            });
        };
        maps.push(CuffMap {
            grid: &lc.result.grid,
            pressures_pa: &lc.result.pressures_pa,
        });
    }
    sample_sequence(&s.placement, &maps).map_err(|source| SensorMapError::Sampling {
        sensor: s.name.clone(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    /// One cuff on a cylinder, pushed by a load case, with a sensor of 32 × 10 sensels of 5 mm
    /// that covers its whole foam (136 mm of arc at the 65 mm foam radius, 40 mm wide).
    const SCENE: &str = r#"Scene(
        limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
        cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 70.0,
                     wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                     foam: [(youngs_modulus_kpa: 300.0, poisson: 0.2, thickness_mm: 5.0)])],
        straps: [Strap(cuff: "c", width_mm: 30.0, tension_n: 40.0, axial_stiffness_n: 1500.0)],
        fidelity: Cells(arc: 41, axial: 8),
        load_cases: [LoadCase(name: "push", force_n: (10.0, 0.0, 0.0), at_mm: (0.0, 0.0, 150.0))],
        sensors: [Sensor(name: "s", cuff: "c", rows: 10, cols: 32, row_spacing_mm: 5.0, col_spacing_mm: 5.0)],
    )"#;

    /// Relative tolerance of the force balance: the overlaps are exact, so only rounding over
    /// a few hundred cells and sensels remains.
    const FORCE_REL_TOL: f64 = 1e-9;

    fn solved() -> (Scene, Solution) {
        let scene = Scene::from_str_named(SCENE, "sensor_maps.ron").expect("test scene is valid");
        let sol = crate::solve::solve(&scene);
        (scene, sol)
    }

    /// The force of a cuff map over its unrolled cells (a regular grid: `Δs Δz` each).
    fn map_force_n(c: &crate::solution::CuffResult) -> f64 {
        assert!(c.grid.arc_edges_m.is_empty(), "a regular grid");
        let cell_area = c.grid.d_arc_m * c.grid.d_axial_m;
        c.pressures_pa.iter().sum::<f64>() * cell_area
    }

    #[test]
    fn a_sensor_over_the_whole_foam_reads_the_cuffs_force_in_every_frame() {
        let (scene, sol) = solved();
        assert_eq!(sol.load_cases.len(), 1, "the load case is solved");
        let s = &scene.sensors[0];
        let seq = sequence(s, &sol).expect("samples");
        assert_eq!(frame_names(&sol), ["secured", "push"]);
        assert_eq!(seq.frames().len(), 2);
        let sensel_area_m2 = s.placement.row_spacing_m * s.placement.col_spacing_m;
        let maps = [&sol.cuffs[0], &sol.load_cases[0].cuffs[0].result];
        for (frame, map) in seq.frames().iter().zip(maps) {
            let sensed_n: f64 =
                frame.values_kpa.iter().flatten().sum::<f64>() * 1e3 * sensel_area_m2;
            let expected_n = map_force_n(map);
            assert!(expected_n > 1.0, "the cuff is pressed: {expected_n} N");
            assert!(
                (sensed_n - expected_n).abs() <= FORCE_REL_TOL * expected_n,
                "sensed {sensed_n} N against the map's {expected_n} N"
            );
        }
        // the load case changes the map, and the frames follow it
        assert_ne!(seq.frames()[0].values_kpa, seq.frames()[1].values_kpa);
    }

    #[test]
    fn a_solution_without_the_sensors_cuff_is_an_error_naming_the_sensor() {
        let (scene, sol) = solved();
        let s = &scene.sensors[0];
        let mut no_case_cuff = sol.clone();
        no_case_cuff.load_cases[0].cuffs.clear();
        let e = sequence(s, &no_case_cuff).expect_err("load case without the cuff");
        assert_eq!(
            e,
            SensorMapError::NoLoadCaseResult {
                sensor: "s".into(),
                load_case: "push".into()
            }
        );
        assert_eq!(
            e.to_string(),
            "sensor \"s\": load case \"push\" has no result for its cuff"
        );
        let mut no_cuff = sol;
        no_cuff.cuffs.clear();
        let e = sequence(s, &no_cuff).expect_err("no cuff result");
        assert_eq!(e.to_string(), "sensor \"s\": its cuff has no result");
    }
}
