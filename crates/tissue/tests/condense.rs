//! The condensed compliance `C = Bᵀ K⁻¹ B` of [`TissueSection::condensed`] (the forward
//! substitution `Y = L⁻¹ P B` alone, `C = Yᵀ Y`, skipping the supernodes no load reaches)
//! against full solves `x_j = K⁻¹ b_j` dotted with each `b_i`, on an annulus loaded over a
//! third of its skin (a cuff's wrap), at the wavenumbers a cuff samples.

mod support;

use cuff_tissue::TissueSection;

/// The loads of every other hat over the first third of the skin, along the inward normal, as
/// sparse free-dof columns.
fn wrap_loads(sec: &TissueSection) -> Vec<Vec<(usize, f64)>> {
    let hats = 2 * sec.mesh().skin.len();
    (0..hats / 3)
        .step_by(2)
        .map(|j| {
            sec.hat_load(j)
                .into_iter()
                .enumerate()
                .filter(|(_, v)| *v != 0.0)
                .collect()
        })
        .collect()
}

#[test]
fn the_forward_only_condensation_equals_full_solves() {
    let sec = support::fe::annulus(0.012, 0.05, 0.45, 2e-3);
    let loads = wrap_loads(&sec);
    let m = loads.len();
    assert!(m > 20, "{m} loads");
    let ks = [0.0, 25.0, 400.0];
    let facts = sec.factorise_all(&ks).expect("spd");
    let condensed = sec.condensed(&facts, &loads);
    for (fact, c) in facts.iter().zip(&condensed) {
        let n = sec.n_free();
        let x: Vec<Vec<f64>> = loads
            .iter()
            .map(|b| {
                let mut f = vec![0.0; n];
                b.iter().for_each(|&(r, v)| f[r] += v);
                fact.solve(&f)
            })
            .collect();
        let scale = (0..m).map(|i| c[i * m + i]).fold(0.0_f64, f64::max);
        let mut worst: f64 = 0.0;
        for i in 0..m {
            for j in 0..m {
                let direct: f64 = loads[i].iter().map(|&(r, v)| v * x[j][r]).sum();
                worst = worst.max((c[i * m + j] - direct).abs() / scale);
                assert_eq!(c[i * m + j], c[j * m + i], "symmetric");
            }
        }
        // rounding of two orders of summation over a few thousand dofs
        assert!(
            worst < 1e-11,
            "k = {}: worst {worst:e}",
            fact.wavenumber_per_m
        );
        // the compliance is positive definite: its diagonal positive
        assert!((0..m).all(|i| c[i * m + i] > 0.0));
    }
}
