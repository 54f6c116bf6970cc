//! The soft-tissue rung against the plane-strain FE of tissue over an eccentric bone
//! (`reference/fe_tissue.json`): peak pressure, limb travel and contact half-angle within 3 %
//! at Balanced (issue 14).

use cuff_foundation::Fidelity;
use cuff_verify::tissue_fe::{builtin_tissue_case, solve_tissue_case};

#[test]
fn the_soft_tissue_rung_meets_the_fe_of_tissue_over_bone() {
    let case = builtin_tissue_case().expect("embedded");
    for (fidelity, bound) in [(Fidelity::Fast, 0.10), (Fidelity::Balanced, 0.03)] {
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
        for (name, got, want) in [
            ("travel", a.travel_mm, r.travel_u_mm),
            ("peak", a.p_max_kpa, r.p_max_kpa),
            ("half-angle", a.half_angle_deg, r.contact_half_angle_deg),
        ] {
            assert!(
                (got / want - 1.0).abs() < bound,
                "{fidelity:?} {name}: {got} against the FE's {want}"
            );
        }
        assert!((a.force_n_per_m / case.load_n_per_m - 1.0).abs() < 1e-6);
        for target in [0.0, 5.0, 10.0, 20.0, 30.0, 40.0] {
            let near = a
                .profile
                .iter()
                .min_by(|x, y| (x.0 - target).abs().total_cmp(&(y.0 - target).abs()))
                .unwrap();
            let lo = a
                .profile
                .iter()
                .filter(|x| (x.0 - target).abs() < 1.0)
                .map(|x| x.1)
                .fold(f64::MAX, f64::min);
            let hi = a
                .profile
                .iter()
                .filter(|x| (x.0 - target).abs() < 1.0)
                .map(|x| x.1)
                .fold(0.0, f64::max);
            eprintln!(
                "  psi {:.2}: p {:.4} (range within 1 deg {lo:.4}..{hi:.4})",
                near.0, near.1
            );
        }
    }
}
