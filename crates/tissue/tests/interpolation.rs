//! The cell compliance between its sampled wavenumbers: `CellCompliance::at(k)`, the cubic
//! Lagrange interpolant in `s = ln(1 + kℓ)` (`cells` module docs), against the compliance
//! condensed directly at that `k` and moved onto the same cells.
//!
//! The geometry is the FE reference's (`reference/fe_tissue.json` in cuff-verify): skin radius
//! 50 mm, a bone of radius 12 mm bonded 25 mm off centre, E = 50 kPa, ν = 0.45; cells 1 mm wide
//! round the skin over 120° facing 180° (behind the calf, over the thick tissue). The samples are
//! those the strap takes: `wavenumber_samples(R, π/Δz, n)` with the fidelity's axial cell size
//! `Δz` and count `n` (`cuff_strap::tissue::rung::wavenumber_count`). The interpolation must
//! stay at least 5× under the fidelity's tolerance (`Fidelity::tolerance`), so that it is a
//! small part of the error budget the fidelity promises.

use cuff_tissue::{
    wavenumber_samples, CellCompliance, Material, MeshSettings, Outline, SkinCell, TissueSection,
};
use std::f64::consts::{PI, TAU};

const SKIN_RADIUS_M: f64 = 0.05;

/// A fidelity's wavenumber sampling and its budget: name, `n`, the axial cell size `Δz` \[m\]
/// (`Fidelity::cuff_cell_size_m`), the fidelity's tolerance (`Fidelity::tolerance`).
struct Sampling {
    name: &'static str,
    count: usize,
    dz_m: f64,
    tolerance: f64,
}

const SAMPLINGS: [Sampling; 3] = [
    Sampling {
        name: "Fast",
        count: 10,
        dz_m: 5e-3,
        tolerance: 0.10,
    },
    Sampling {
        name: "Balanced",
        count: 14,
        dz_m: 1.25e-3,
        tolerance: 0.02,
    },
    Sampling {
        name: "Reference",
        count: 20,
        dz_m: 0.5e-3,
        tolerance: 0.005,
    },
];

/// How far under the fidelity's tolerance the interpolation must stay.
const UNDER_TOLERANCE: f64 = 5.0;

/// The FE case's section on the Balanced mesh of the soft-tissue rung
/// (`cuff_foundation::ladder::soft_tissue::mesh_settings`: 2 mm on the skin, 3 mm on bone,
/// ≤ 10 mm inside, 25°).
fn section() -> TissueSection {
    TissueSection::new(
        &Outline::Circle {
            centre_m: [0.0, 0.0],
            radius_m: SKIN_RADIUS_M,
        },
        &[Outline::Circle {
            centre_m: [0.025, 0.0],
            radius_m: 0.012,
        }],
        Material {
            youngs_modulus_pa: 50e3,
            poisson: 0.45,
        },
        &MeshSettings {
            skin_spacing_m: 2e-3,
            bone_spacing_m: 3e-3,
            max_edge_m: 10e-3,
            min_angle_deg: 25.0,
        },
    )
    .expect("mesh")
}

/// Cells 1 mm wide (at the skin) over 120° facing 180°, and the hats under them with a margin
/// of 0.05 rad (2.5 mm) either side.
fn cells_and_hats(angles_rad: &[f64]) -> (Vec<SkinCell>, Vec<usize>) {
    let (facing, wrap) = (PI, 120f64.to_radians());
    let n = (wrap * SKIN_RADIUS_M / 1e-3).round() as usize;
    let d = wrap / n as f64;
    let lo = facing - 0.5 * wrap;
    let cells: Vec<SkinCell> = (0..n)
        .map(|i| SkinCell {
            theta_lo_rad: lo + i as f64 * d,
            theta_hi_rad: lo + (i + 1) as f64 * d,
            cos_beta: 1.0,
        })
        .collect();
    let margin = 0.05;
    let hats: Vec<usize> = (0..angles_rad.len())
        .filter(|&j| {
            let a = angles_rad[j].rem_euclid(TAU);
            a >= lo - margin && a <= lo + wrap + margin
        })
        .collect();
    // the window must be one run on the hats' own branch (the first hat is near θ = 0)
    assert!(
        hats.windows(2).all(|w| w[1] == w[0] + 1),
        "the hats under the cells are not contiguous"
    );
    assert!(
        hats.iter()
            .all(|&j| (angles_rad[j] - angles_rad[j].rem_euclid(TAU)).abs() < 1e-12),
        "the hats' branch is not [0, 2π) here"
    );
    (cells, hats)
}

/// `‖A − B‖_F / ‖B‖_F` and `max_i |A_ii − B_ii| / B_ii` of two `n × n` row-major matrices.
fn relative_errors(a: &[f64], b: &[f64], n: usize) -> (f64, f64) {
    let diff: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let norm: f64 = b.iter().map(|y| y * y).sum();
    let diag = (0..n)
        .map(|i| (a[i * n + i] - b[i * n + i]).abs() / b[i * n + i])
        .fold(0.0, f64::max);
    ((diff / norm).sqrt(), diag)
}

/// The wavenumbers between samples where the cubic in `s` is checked: the midpoints (in `s`)
/// of every interval and the quarter points of the first and last (where the stencil is
/// one-sided).
fn between(samples: &[f64]) -> Vec<f64> {
    let s: Vec<f64> = samples
        .iter()
        .map(|k| (1.0 + k * SKIN_RADIUS_M).ln())
        .collect();
    let m = s.len();
    let mut at: Vec<f64> = s.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    for (a, b) in [(s[0], s[1]), (s[m - 2], s[m - 1])] {
        at.push(0.75 * a + 0.25 * b);
        at.push(0.25 * a + 0.75 * b);
    }
    at.iter().map(|s| (s.exp() - 1.0) / SKIN_RADIUS_M).collect()
}

/// The worst interpolation errors of one sampling over the probes of [`between`].
struct Worst {
    frobenius: f64,
    diagonal: f64,
    at_k: f64,
}

/// Sample the compliance as `sampling` says, interpolate it at the probes between the samples,
/// and compare with the compliance condensed directly there.
fn interpolation_errors(
    section: &TissueSection,
    (cells, chosen): (&[SkinCell], &[usize]),
    sampling: &Sampling,
) -> Worst {
    let ks = wavenumber_samples(SKIN_RADIUS_M, PI / sampling.dz_m, sampling.count);
    let probes = between(&ks);
    errors_at(section, (cells, chosen), sampling, (&ks, &probes))
}

/// [`interpolation_errors`] for given samples `ks` and probes.
fn errors_at(
    section: &TissueSection,
    (cells, chosen): (&[SkinCell], &[usize]),
    sampling: &Sampling,
    (ks, probes): (&[f64], &[f64]),
) -> Worst {
    let hats = section.skin_hats();
    let n = cells.len();
    let sampled: CellCompliance = section
        .skin_compliance(chosen, ks)
        .expect("sampled")
        .on_cells(&hats, cells, SKIN_RADIUS_M)
        .expect("cells");
    let direct = section
        .skin_compliance(chosen, probes)
        .expect("direct")
        .on_cells(&hats, cells, SKIN_RADIUS_M)
        .expect("cells");
    let mut out = vec![0.0; n * n];
    // at the samples the interpolant is the sample
    for (j, k) in ks.iter().enumerate() {
        sampled.at(*k, &mut out);
        let (frob, _) = relative_errors(&out, &sampled.matrices[j], n);
        assert!(
            frob < SAMPLE_REPRODUCED,
            "{}: sample {j} reproduced to {frob:e}",
            sampling.name
        );
    }
    let mut worst = Worst {
        frobenius: 0.0,
        diagonal: 0.0,
        at_k: 0.0,
    };
    for (k, g) in probes.iter().zip(&direct.matrices) {
        sampled.at(*k, &mut out);
        let (frob, diag) = relative_errors(&out, g, n);
        if frob.max(diag) > worst.frobenius.max(worst.diagonal) {
            worst.at_k = *k;
        }
        worst.frobenius = worst.frobenius.max(frob);
        worst.diagonal = worst.diagonal.max(diag);
    }
    eprintln!(
        "{} (n = {}, k_max = {:.0}/m, k_max R = {:.0}): {n} cells, worst Frobenius {:.3e}, worst diagonal {:.3e} (at k = {:.1}/m, kR = {:.2}); tolerance/5 = {:.1e}",
        sampling.name,
        sampling.count,
        PI / sampling.dz_m,
        PI / sampling.dz_m * SKIN_RADIUS_M,
        worst.frobenius,
        worst.diagonal,
        worst.at_k,
        worst.at_k * SKIN_RADIUS_M,
        sampling.tolerance / UNDER_TOLERANCE
    );
    worst
}

/// The interpolant at a sample is that sample, to rounding of the Lagrange weights.
const SAMPLE_REPRODUCED: f64 = 1e-12;

/// The budget: the interpolation in `k` at least 5× under the fidelity's tolerance, for
/// the sampling the strap takes (`wavenumber_samples_on_bins`: the grid's first four bins
/// `2πm/L` exactly, then equally in `ln(1 + kR)` to the Nyquist of the tissue blocks), at the
/// grid's own bins — the only wavenumbers the rung's operator evaluates. The period is the
/// h3-shank cuffs' (40 mm wide, `L ≥ 40 mm + 4R`, 240 mm); the blocks are 5, 2.5 and 1 mm long at
/// Fast, Balanced and Reference (`soft_tissue::block_size_m`).
///
/// The samples equally spaced in `ln(1 + kR)` alone (`wavenumber_samples`, the regression test
/// below) miss this budget: Fast 2.07e-2 / 1.42e-2 (bound 2e-2), Balanced 1.81e-2 / 1.22e-2
/// (bound 4e-3), Reference 7.0e-3 / 4.8e-3 (bound 1e-3), worst at `kR` 0.2–1.6, where the
/// near-incompressible tissue's long-wave squeeze flow changes `H(k)` by tens of percent.
#[test]
fn the_cell_compliance_at_the_grids_bins_is_the_direct_one_within_a_fifth_of_the_tolerance() {
    let section = section();
    let (cells, chosen) = cells_and_hats(&section.skin_hats().angles_rad);
    let period = 0.24;
    for (sampling, block_m) in SAMPLINGS.iter().zip([5e-3, 2.5e-3, 1e-3]) {
        let k_max = PI / block_m;
        let ks =
            cuff_tissue::wavenumber_samples_on_bins(period, SKIN_RADIUS_M, k_max, sampling.count);
        // every third bin not sampled, up to the Nyquist
        let bins = (period / (2.0 * block_m)).round() as usize;
        let probes: Vec<f64> = (0..=bins)
            .step_by(3)
            .map(|m| TAU * m as f64 / period)
            .filter(|k| ks.iter().all(|s| (s - k).abs() > 1e-9 * k.max(1.0)))
            .collect();
        let w = errors_at(&section, (&cells, &chosen), sampling, (&ks, &probes));
        let bound = sampling.tolerance / UNDER_TOLERANCE;
        assert!(
            w.frobenius < bound && w.diagonal < bound,
            "{}: Frobenius {:e}, diagonal {:e} against {bound:e}",
            sampling.name,
            w.frobenius,
            w.diagonal
        );
    }
}

/// The interpolation errors measured on main (Frobenius, diagonal) per sampling, with a 25 %
/// margin: the guard that a change of the interpolation or of the sampling does not make them
/// worse while the budget above is not met.
const MEASURED_ON_MAIN: [(f64, f64); 3] =
    [(2.07e-2, 1.42e-2), (1.81e-2, 1.22e-2), (7.0e-3, 4.8e-3)];
const REGRESSION_MARGIN: f64 = 1.25;

#[test]
fn regression_the_interpolation_in_k_is_no_worse_than_measured() {
    let section = section();
    let (cells, chosen) = cells_and_hats(&section.skin_hats().angles_rad);
    for (sampling, (frob, diag)) in SAMPLINGS.iter().zip(MEASURED_ON_MAIN) {
        let w = interpolation_errors(&section, (&cells, &chosen), sampling);
        assert!(
            w.frobenius < REGRESSION_MARGIN * frob && w.diagonal < REGRESSION_MARGIN * diag,
            "{}: Frobenius {:e}, diagonal {:e} against the measured {frob:e}, {diag:e}",
            sampling.name,
            w.frobenius,
            w.diagonal
        );
    }
}
