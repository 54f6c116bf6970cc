//! The soft-tissue rung against the plane-strain FE of tissue over an eccentric bone
//! (`reference/fe_tissue.json`): peak pressure, limb travel and contact half-angle within 3 %
//! at Balanced (issue 14).

use cuff_foundation::ladder::soft_tissue::mesh_settings;
use cuff_foundation::Fidelity;
use cuff_verify::tissue::fe::{builtin_tissue_case, solve_tissue_case, solve_tissue_case_on};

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
                .expect("a profile");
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

/// Poisson's ratios of the sweep (issue 14: "ν = 0.49 does not lock: the result changes
/// smoothly from 0.45 to 0.49 (report it) and agrees with a refined mesh within 1 %").
const SWEEP_NU: [f64; 5] = [0.45, 0.46, 0.47, 0.48, 0.49];

/// Smooth in ν: every second difference of the sweep at most this fraction of the largest first
/// difference (or of [`FLAT`] times the value, for a quantity that hardly moves). A locking
/// element stiffens without bound as ν → ½, its travel's steps growing; measured 0.04 for the
/// travel.
const SMOOTHNESS: f64 = 0.25;
/// A change below this fraction of the value counts as flat: the force loop's and the contact
/// solve's tolerances (1e-7, 1e-10) are far below it, the mesh's scatter between ν not.
const FLAT: f64 = 1e-3;
/// The bound between the Balanced mesh and a refined one at ν = 0.49.
const REFINED_BOUND: f64 = 0.01;

/// The peak of the mean of two neighbouring cells: the rigid cuff's cell pressures carry an
/// odd–even sawtooth where the Balanced mesh's hats (1 mm apart, corner and midside nodes
/// alternating) meet cells of the same width (±12 % at ν = 0.47, reported), which the pair
/// mean cancels; on the refined mesh (hats 0.5 mm apart) the profile is smooth.
fn pair_peak(profile: &[(f64, f64)]) -> f64 {
    profile
        .windows(2)
        .map(|x| 0.5 * (x[0].1 + x[1].1))
        .fold(0.0, f64::max)
}

/// The largest second difference over the largest first difference (floored by [`FLAT`]).
fn roughness(values: &[f64]) -> f64 {
    let first: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
    let scale = first
        .iter()
        .map(|d| d.abs())
        .fold(FLAT * values[0].abs(), f64::max);
    first
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn near_incompressible_tissue_does_not_lock() {
    let mut case = builtin_tissue_case().expect("embedded");
    let mut answers = Vec::new();
    for nu in SWEEP_NU {
        case.material.nu = nu;
        let a = solve_tissue_case(&case, Fidelity::Balanced).expect("solves");
        eprintln!(
            "ν {nu}: travel {:.4} mm, peak {:.4} kPa (pair mean {:.4}), half-angle {:.3} deg",
            a.travel_mm,
            a.p_max_kpa,
            pair_peak(&a.profile),
            a.half_angle_deg
        );
        answers.push(a);
    }
    let travel: Vec<f64> = answers.iter().map(|a| a.travel_mm).collect();
    let peak: Vec<f64> = answers.iter().map(|a| pair_peak(&a.profile)).collect();
    let half: Vec<f64> = answers.iter().map(|a| a.half_angle_deg).collect();
    let raw_peak: Vec<f64> = answers.iter().map(|a| a.p_max_kpa).collect();
    eprintln!(
        "roughness (|Δ²|/max|Δ|): travel {:.3}, pair-mean peak {:.3}, half-angle {:.3}; the single-cell peak {:.3} (not asserted: the sawtooth)",
        roughness(&travel),
        roughness(&peak),
        roughness(&half),
        roughness(&raw_peak)
    );
    // the tissue stiffens as it nears incompressibility: the limb travels less
    assert!(
        travel.windows(2).all(|w| w[1] < w[0]),
        "travel not decreasing in ν: {travel:?}"
    );
    for (name, v) in [("travel", &travel), ("peak", &peak), ("half-angle", &half)] {
        let r = roughness(v);
        assert!(r <= SMOOTHNESS, "{name} not smooth in ν ({r:.3}): {v:?}");
    }
    // the half-angle moves by whole cells (1.02° at R_c = 56 mm): at most one per step
    let cell_deg = (answers[0].profile[1].0 - answers[0].profile[0].0).abs();
    assert!(
        half.windows(2)
            .all(|w| (w[1] - w[0]).abs() <= cell_deg * (1.0 + FLAT)),
        "half-angle jumps: {half:?}"
    );
    // ν = 0.49 on a refined mesh (1 mm skin spacing, the Reference mesh; the cells stay the
    // Balanced ones, the refined hats 0.5 mm apart under 1 mm cells)
    let fine = solve_tissue_case_on(
        &case,
        Fidelity::Balanced,
        &mesh_settings(Fidelity::Reference),
    )
    .expect("solves");
    let last = &answers[answers.len() - 1];
    eprintln!(
        "ν 0.49, refined mesh ({} nodes against {}): travel {:.4} mm (Balanced {:+.3} %), peak {:.4} kPa (pair mean {:.4}: Balanced {:+.3} %; single cell {:+.3} %), half-angle {:.3} deg ({:+.3} %)",
        fine.mesh_nodes,
        last.mesh_nodes,
        fine.travel_mm,
        100.0 * (last.travel_mm / fine.travel_mm - 1.0),
        fine.p_max_kpa,
        pair_peak(&fine.profile),
        100.0 * (pair_peak(&last.profile) / pair_peak(&fine.profile) - 1.0),
        100.0 * (last.p_max_kpa / fine.p_max_kpa - 1.0),
        fine.half_angle_deg,
        100.0 * (last.half_angle_deg / fine.half_angle_deg - 1.0),
    );
    for (name, got, want) in [
        ("travel", last.travel_mm, fine.travel_mm),
        ("peak", pair_peak(&last.profile), pair_peak(&fine.profile)),
        ("half-angle", last.half_angle_deg, fine.half_angle_deg),
    ] {
        assert!(
            (got / want - 1.0).abs() < REFINED_BOUND,
            "ν 0.49 {name}: Balanced {got} against the refined mesh's {want}"
        );
    }
}
