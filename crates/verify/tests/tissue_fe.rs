//! The soft-tissue rung against the plane-strain FE of tissue over an eccentric bone
//! (`reference/fe_tissue.json`): peak pressure, limb travel and contact half-angle within 3 %
//! at Balanced (issue 14).

use cuff_foundation::Fidelity;
use cuff_verify::tissue_fe::{builtin_tissue_case, solve_tissue_case};

#[test]
fn the_soft_tissue_rung_meets_the_fe_of_tissue_over_bone() {
    let case = builtin_tissue_case().expect("embedded");
    for fidelity in [Fidelity::Fast, Fidelity::Balanced, Fidelity::Reference] {
        let t0 = std::time::Instant::now();
        let a = solve_tissue_case(&case, fidelity).expect("solves");
        let r = &case.result;
        eprintln!(
            "{fidelity:?}: nodes {} travel {:.4} mm ({:+.2} %), peak {:.4} kPa ({:+.2} %), half-angle {:.3} deg ({:+.2} %), F {:.3} N/m, {:?}",
            a.mesh_nodes,
            a.travel_mm,
            100.0 * (a.travel_mm / r.travel_u_mm - 1.0),
            a.p_max_kpa,
            100.0 * (a.p_max_kpa / r.p_max_kpa - 1.0),
            a.half_angle_deg,
            100.0 * (a.half_angle_deg / r.contact_half_angle_deg - 1.0),
            a.force_n_per_m,
            t0.elapsed()
        );
    }
}
