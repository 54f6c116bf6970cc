//! The series foam + tissue compliance of a conforming cuff, by hand (issue 14, "Reference and
//! tests"): a cuff that wraps the whole limb and presses every point of the skin by the same
//! overlap `δ` loads a concentric bonded annulus (bone radius `a`, skin `b`) with a uniform
//! pressure, so
//!
//! ```text
//!     δ = p / k_f + w p,     p = δ / (1/k_f + w),
//!     w = −u_r(b)/p = (b − a²/b) / (2(λ + μ) + 2μ a²/b²)          [m/Pa]
//! ```
//!
//! `k_f = M/h` the foam's Winkler modulus (`M = E(1−ν)/((1+ν)(1−2ν))`), `w` Lamé's inward
//! radial displacement of the skin per unit pressure in plane strain (`u_r = A r + B/r`,
//! `u_r(a) = 0`, `σ_rr(b) = −p`: `A = −p/(2(λ+μ) + 2μa²/b²)`, `B = −A a²`).
//!
//! Checked twice: the plane-strain rung (`plane_strain::solve`, the cells one row round the
//! whole skin, `G = G(k = 0)`), to 1e-4; and the 3-D rung (`CuffContact::soft_tissue`, a band of
//! `n_axial` rows with the tissue's compliance sampled in `k`), whose mid-row pressure must
//! approach the plane-strain one as the band widens.

use cuff_foundation::ladder::cuff_contact::{CuffContact, CuffSolveSettings};
use cuff_foundation::ladder::soft_tissue::basis::NodeBasis;
use cuff_foundation::ladder::soft_tissue::galerkin::on_arc_nodes;
use cuff_foundation::ladder::soft_tissue::grid::node_spacing;
use cuff_foundation::ladder::soft_tissue::plane_strain;
use cuff_foundation::material::Layer;
use cuff_tissue::{
    wavenumber_samples, CellCompliance, Material, MeshSettings, Outline, SkinCell, TissueSection,
};
use std::f64::consts::TAU;

const A_M: f64 = 0.012;
const B_M: f64 = 0.05;
const TISSUE: Material = Material {
    youngs_modulus_pa: 50e3,
    poisson: 0.45,
};
/// Cells round the skin (equal angles, 4° each).
const N_CELLS: usize = 90;
/// The skin's corner spacing \[m\]: `H(k)` on every hat costs `(hats)² × dofs` per `k`, so the
/// mesh is the coarsest whose Lamé error (~1.5e-5 at 2 mm, O(h³)) is well under the bound.
const SPACING_M: f64 = 2e-3;
/// The rigid overlap pressed everywhere \[m\].
const OVERLAP_M: f64 = 1e-3;

/// Lamé's `w = −u_r(b)/p` of the bonded annulus in plane strain (module docs) \[m/Pa\].
fn lame_compliance(m: &Material) -> f64 {
    let (e, nu) = (m.youngs_modulus_pa, m.poisson);
    let mu = e / (2.0 * (1.0 + nu));
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    (B_M - A_M * A_M / B_M) / (2.0 * (lambda + mu) + 2.0 * mu * A_M * A_M / (B_M * B_M))
}

/// The foams pressed against the tissue: a thin stiff EVA-like pad (the tissue dominates) and
/// a thick soft one (foam and tissue of the same order).
fn foams() -> [Layer; 2] {
    [
        Layer {
            youngs_modulus_pa: 1e6,
            poisson: 0.05,
            thickness_m: 5e-3,
        },
        Layer {
            youngs_modulus_pa: 40e3,
            poisson: 0.1,
            thickness_m: 10e-3,
        },
    ]
}

/// The annulus meshed at [`SPACING_M`] on the skin, its compliance on `N_CELLS` equal cells round the
/// whole skin at the wavenumbers `ks`, and the cells' arc width \[m\].
fn ring_compliance(ks: &[f64]) -> (CellCompliance, f64) {
    let section = TissueSection::new(
        &Outline::Circle {
            centre_m: [0.0, 0.0],
            radius_m: B_M,
        },
        &[Outline::Circle {
            centre_m: [0.0, 0.0],
            radius_m: A_M,
        }],
        TISSUE,
        &MeshSettings {
            skin_spacing_m: SPACING_M,
            bone_spacing_m: SPACING_M,
            max_edge_m: 4.0 * SPACING_M,
            min_angle_deg: 28.0,
        },
    )
    .expect("mesh");
    let hats = section.skin_hats();
    let all: Vec<usize> = (0..hats.nodes.len()).collect();
    let compliance = section.skin_compliance(&all, ks).expect("compliance");
    // the hats' dual intervals tile one turn from half a gap before the first hat
    let gap = hats.angles_rad[1] - hats.angles_rad[0];
    let start = hats.angles_rad[0] - 0.5 * gap;
    let d = TAU / N_CELLS as f64;
    let cells: Vec<SkinCell> = (0..N_CELLS)
        .map(|i| SkinCell {
            theta_lo_rad: start + i as f64 * d,
            // the last cell ends where the last hat's dual interval does (to rounding)
            theta_hi_rad: (start + (i + 1) as f64 * d).min(
                hats.angles_rad[all.len() - 1]
                    + 0.5 * (hats.angles_rad[all.len() - 1] - hats.angles_rad[all.len() - 2]),
            ),
            cos_beta: 1.0,
        })
        .collect();
    (
        compliance.on_cells(&hats, &cells, B_M).expect("cells"),
        B_M * d,
    )
}

/// The plane-strain pressure against the hand calculation (measured 1.2e-5 for the stiff foam,
/// 3.7e-6 for the soft one): the P2 mesh meets Lamé's
/// displacement to ~2e-6 at 1 mm and ~1.5e-5 at 2 mm (O(h³), tissue tests) and the contact
/// solve runs to 1e-10, so 1e-4 leaves room for the cells' spreading of the force over the
/// hats.
const SERIES_BOUND: f64 = 1e-4;

#[test]
fn a_conforming_cuff_presses_with_the_series_foam_and_tissue_compliance() {
    let (tissue, width) = ring_compliance(&[0.0]);
    let w = lame_compliance(&TISSUE);
    for foam in foams() {
        let k_f = 1.0 / foam.compliance();
        let want = OVERLAP_M / (1.0 / k_f + w);
        let sol = plane_strain::solve(
            &tissue,
            &vec![width; N_CELLS],
            k_f,
            &vec![OVERLAP_M; N_CELLS],
            (1e-10, 20_000),
        )
        .expect("solves");
        assert!(sol.status.is_converged(), "{:?}", sol.status);
        let worst = sol
            .pressures_pa
            .iter()
            .map(|p| (p / want - 1.0).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "foam h/M {:.3e} m/Pa, tissue w {w:.4e} m/Pa: p by hand {want:.4} Pa, plane strain worst rel err {worst:.2e} ({} iterations)",
            foam.compliance(),
            sol.iterations
        );
        assert!(worst < SERIES_BOUND, "worst {worst:e}");
    }
}

/// Band widths of the 3-D check, as multiples of the skin radius, and the axial cell size.
const BAND_WIDTHS_B: [f64; 4] = [2.0, 4.0, 8.0, 16.0];
const DZ_M: f64 = 10e-3;
/// Wavenumber samples of the 3-D rung (the strap's Balanced count).
const WAVENUMBERS: usize = 14;
/// The widest band's (16 b) mid-row pressure against the plane-strain one. Measured, mid-row
/// against plane strain at 2, 4, 8, 16 b: −23.9 %, −12.5 %, −3.6 %, −0.20 %: the band's ends
/// let the near-incompressible tissue flow out axially, which relieves the middle over several
/// skin radii (the long-wave squeeze flow of fourier.rs, `U(k)/U(0) − 1 ≈ 3 (kb)²` at ν = 0.45).
/// The bound is 2.5× the widest band's measured difference.
const WIDE_BAND_BOUND: f64 = 5e-3;

#[test]
fn a_wide_band_of_cells_approaches_the_plane_strain_pressure_at_its_middle() {
    let ks = wavenumber_samples(B_M, std::f64::consts::PI / DZ_M, WAVENUMBERS);
    let (tissue, width) = ring_compliance(&ks);
    let w = lame_compliance(&TISSUE);
    let foam = foams()[1];
    let plane = OVERLAP_M / (foam.compliance() + w);
    let mut last_error = f64::INFINITY;
    for wb in BAND_WIDTHS_B {
        let n_axial = ((wb * B_M / DZ_M).round() as usize).max(1) | 1; // odd: a middle row
        let band = n_axial as f64 * DZ_M;
        let n = N_CELLS * n_axial;
        let spacing = node_spacing((N_CELLS, n_axial), (1, 1));
        let nodes = on_arc_nodes(
            &tissue,
            &NodeBasis::new(N_CELLS, spacing.0),
            &[width; N_CELLS],
        )
        .expect("nodes");
        let mut cuff = CuffContact::soft_tissue(
            &[foam],
            &nodes,
            (N_CELLS, n_axial, DZ_M),
            spacing,
            &vec![width * DZ_M; n],
            band + 8.0 * B_M,
            CuffSolveSettings {
                tolerance: 1e-10,
                ..CuffSolveSettings::default()
            },
        )
        .expect("grid");
        let mut p = vec![0.0; n];
        let report = cuff
            .solve(&vec![OVERLAP_M; n], &vec![width * DZ_M; n], &mut p)
            .expect("solves");
        assert!(report.status.is_converged(), "{:?}", report.status);
        let mid = &p[(n_axial / 2) * N_CELLS..(n_axial / 2 + 1) * N_CELLS];
        let mean = mid.iter().sum::<f64>() / N_CELLS as f64;
        let spread = mid
            .iter()
            .map(|x| (x / mean - 1.0).abs())
            .fold(0.0, f64::max);
        let error = (mean / plane - 1.0).abs();
        eprintln!(
            "band {band:.3} m ({n_axial} rows, {wb} b): mid-row p {mean:.4} Pa (round the ring ±{spread:.1e}), plane strain {plane:.4} Pa, rel diff {:+.3e}; edge row {:.4} Pa; {} iterations",
            mean / plane - 1.0,
            p[..N_CELLS].iter().sum::<f64>() / N_CELLS as f64,
            report.iterations
        );
        assert!(
            error <= last_error,
            "band {band}: the middle moves away from plane strain ({error:e} after {last_error:e})"
        );
        last_error = error;
    }
    assert!(
        last_error < WIDE_BAND_BOUND,
        "the widest band's middle is {last_error:e} from plane strain"
    );
}
