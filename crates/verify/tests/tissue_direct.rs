//! The direct finite-element contact solve of the tissue-over-bone case (no condensation)
//! against the condensed soft-tissue rung: the same discretisation, so travel, peak pressure
//! and contact half-angle agree to the solvers' tolerances (issue 14, the speed comparison's
//! check that both solve the same problem).

use cuff_foundation::Fidelity;
use cuff_verify::tissue::direct::solve_tissue_case_direct;
use cuff_verify::tissue::fe::{builtin_tissue_case, solve_tissue_case};

/// The agreement asked of the two solves: 0.1 % (they differ only by the condensed solve's
/// re-aiming tolerance, 1e-4 in travel, and the contact solvers' tolerances; about 2e-6 seen).
const AGREEMENT: f64 = 1e-3;

#[test]
fn the_direct_fe_contact_solve_reproduces_the_condensed_rung() {
    let case = builtin_tissue_case().expect("embedded");
    for fidelity in [Fidelity::Fast, Fidelity::Balanced] {
        let condensed = solve_tissue_case(&case, fidelity).expect("condensed solves");
        let (direct, cost) = solve_tissue_case_direct(&case, fidelity).expect("direct solves");
        eprintln!(
            "{fidelity:?}: direct travel {:.5} mm, peak {:.5} kPa, half-angle {:.4} deg; condensed {:.5}, {:.5}, {:.4}; {cost:?}",
            direct.travel_mm,
            direct.p_max_kpa,
            direct.half_angle_deg,
            condensed.travel_mm,
            condensed.p_max_kpa,
            condensed.half_angle_deg,
        );
        for (name, got, want) in [
            ("travel", direct.travel_mm, condensed.travel_mm),
            ("peak", direct.p_max_kpa, condensed.p_max_kpa),
            (
                "half-angle",
                direct.half_angle_deg,
                condensed.half_angle_deg,
            ),
        ] {
            assert!(
                (got / want - 1.0).abs() < AGREEMENT,
                "{fidelity:?} {name}: direct {got} against condensed {want}"
            );
        }
        assert!((direct.force_n_per_m / case.load_n_per_m - 1.0).abs() < 1e-6);
        assert_eq!(direct.mesh_nodes, condensed.mesh_nodes);
        assert!(cost.factorisations >= cost.contact_solves.min(1));
    }
}
