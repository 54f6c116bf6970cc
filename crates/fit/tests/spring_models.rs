//! Baseline spring models fitted to synthetic spring curves with known parameters: each fit
//! recovers the parameters that generated the curve, its residual is ~0 for the generating model
//! and clearly larger for a wrong one, and bad curves give the documented errors.

use cuff_fit::{
    fit_all, fit_linear_elasto_gap, fit_power_law, fit_precompression, perfectly_coupled, FitError,
    PrecompressionFit, Side, SpringPoint,
};
use proptest::prelude::*;

/// Relative tolerance for noiseless recovery.
const EXACT_REL: f64 = 1e-6;
/// Relative tolerance for recovery from the 1 %-noise curve.
const NOISY_REL: f64 = 0.03;

fn rel_err(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

fn assert_rel(name: &str, got: f64, want: f64, tol: f64) {
    assert!(
        rel_err(got, want) <= tol,
        "{name}: got {got}, want {want} (relative error {:.3e} > {tol:.1e})",
        rel_err(got, want)
    );
}

/// `n` displacements evenly spaced over `[lo, hi]` (m).
fn sweep(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Curve from a restoring force and its derivative (stiffness = −dF/dx).
fn curve(xs: &[f64], force: impl Fn(f64) -> f64) -> Vec<SpringPoint> {
    let h = 1e-9;
    xs.iter()
        .map(|&x| SpringPoint {
            displacement_m: x,
            force_n: force(x),
            stiffness_n_per_m: -(force(x + h) - force(x - h)) / (2.0 * h),
        })
        .collect()
}

/// The thesis' precompression curve: `F = −k₁ (x_s1 + x)⁺ + k₂ (x_s2 − x)⁺`, `k₁ x_s1 = k₂ x_s2 = P`.
fn precompression_force(k1: f64, k2: f64, preload: f64) -> impl Fn(f64) -> f64 {
    let (xs1, xs2) = (preload / k1, preload / k2);
    move |x: f64| -k1 * (xs1 + x).max(0.0) + k2 * (xs2 - x).max(0.0)
}

/// Two opposing power-law sides with equal preload: `F = −c₁ (a₁ + x)⁺ⁿ + c₂ (a₂ − x)⁺ⁿ`.
fn power_pair_force(c1: f64, a1: f64, c2: f64, n: f64) -> (impl Fn(f64) -> f64, f64) {
    // Equal preload: c₁ a₁ⁿ = c₂ a₂ⁿ.
    let a2 = a1 * (c1 / c2).powf(1.0 / n);
    (
        move |x: f64| -c1 * (a1 + x).max(0.0).powf(n) + c2 * (a2 - x).max(0.0).powf(n),
        a2,
    )
}

/// Deterministic noise in [−1, 1] (a fixed linear congruential sequence).
fn noise(i: usize) -> f64 {
    let mut s = (i as u64)
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    s ^= s >> 33;
    s = s.wrapping_mul(0xff51afd7ed558ccd);
    s ^= s >> 33;
    (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

// Foam side k1 = 20 N/mm, strap side k2 = 8 N/mm, preload 12.34 N: x_s1 = 0.617 mm,
// x_s2 = 1.5425 mm, both between samples of the 0.1 mm sweep.
const K1: f64 = 20e3;
const K2: f64 = 8e3;
const P: f64 = 12.34;

fn check_precompression(fit: &PrecompressionFit, k1: f64, k2: f64, preload: f64, tol: f64) {
    assert_rel("k1", fit.k1_n_per_m, k1, tol);
    assert_rel("k2", fit.k2_n_per_m, k2, tol);
    assert_rel("preload", fit.preload_n, preload, tol);
    assert_rel("x_static1", fit.x_static1_m, preload / k1, tol);
    assert_rel("x_static2", fit.x_static2_m, preload / k2, tol);
    assert_rel("separation +", fit.separation_positive_m, preload / k2, tol);
    assert_rel(
        "separation −",
        fit.separation_negative_m,
        -preload / k1,
        tol,
    );
}

#[test]
fn precompression_fit_recovers_noiseless_parameters() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let fit = fit_precompression(&c).expect("fit");
    check_precompression(&fit, K1, K2, P, EXACT_REL);
    assert_rel(
        "two-sided stiffness",
        fit.two_sided_stiffness_n_per_m,
        K1 + K2,
        EXACT_REL,
    );
    // Eq. 7.3: the load at positive separation is P + k1 x_s2.
    assert_rel(
        "separation load +",
        fit.separation_load_positive_n,
        P + K1 * P / K2,
        EXACT_REL,
    );
    let f_max = c.iter().fold(0.0_f64, |m, p| m.max(p.force_n.abs()));
    assert!(
        fit.rms_residual_n <= 1e-9 * f_max,
        "rms {}",
        fit.rms_residual_n
    );
}

#[test]
fn precompression_fit_with_breakpoints_on_samples() {
    // x_s2 = 1.5 mm and x_s1 = 0.6 mm exactly on the 0.1 mm grid.
    let (k1, k2, preload) = (20e3, 8e3, 12.0);
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(k1, k2, preload));
    let fit = fit_precompression(&c).expect("fit");
    check_precompression(&fit, k1, k2, preload, EXACT_REL);
}

#[test]
fn precompression_fit_with_one_separation_only() {
    // The sweep stops at −0.5 mm, before side 1 separates at −0.617 mm: k1 + k2 from the
    // two-sided phase and k1 from the positive branch still identify every parameter.
    let xs = sweep(-0.5e-3, 5e-3, 56);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let fit = fit_precompression(&c).expect("fit");
    check_precompression(&fit, K1, K2, P, EXACT_REL);
}

#[test]
fn precompression_fit_ignores_point_order() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let mut c = curve(&xs, precompression_force(K1, K2, P));
    let sorted = fit_precompression(&c).expect("fit");
    // Two sweeps out from the secured state, as a curve maker may write them.
    c.reverse();
    c.rotate_left(37);
    let shuffled = fit_precompression(&c).expect("fit");
    assert_rel("k1", shuffled.k1_n_per_m, sorted.k1_n_per_m, 1e-12);
    assert_rel("preload", shuffled.preload_n, sorted.preload_n, 1e-12);
}

#[test]
fn precompression_fit_with_one_percent_noise() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let clean = curve(&xs, precompression_force(K1, K2, P));
    let f_max = clean.iter().fold(0.0_f64, |m, p| m.max(p.force_n.abs()));
    let amplitude = 0.01 * f_max;
    let noisy: Vec<SpringPoint> = clean
        .iter()
        .enumerate()
        .map(|(i, p)| SpringPoint {
            force_n: p.force_n + amplitude * noise(i),
            ..*p
        })
        .collect();
    let fit = fit_precompression(&noisy).expect("fit");
    check_precompression(&fit, K1, K2, P, NOISY_REL);
    // The residual is the noise (uniform in ±a has RMS a/√3), not model error.
    assert!(
        fit.rms_residual_n <= amplitude / 3f64.sqrt() * 1.2,
        "rms {} vs noise rms {}",
        fit.rms_residual_n,
        amplitude / 3f64.sqrt()
    );
    let linear = fit_linear_elasto_gap(&noisy).expect("linear");
    assert!(linear.rms_residual_n > 3.0 * fit.rms_residual_n);
}

#[test]
fn linear_fit_recovers_a_straight_spring() {
    let k = 15e3;
    let xs = sweep(-3e-3, 3e-3, 61);
    let c = curve(&xs, |x| -k * x);
    let fit = fit_linear_elasto_gap(&c).expect("fit");
    assert_rel("k", fit.k_n_per_m, k, 1e-12);
    assert!(fit.rms_residual_n <= 1e-12 * k * 3e-3);
    assert!((fit.force_n(1e-3) + 15.0).abs() <= 1e-9);
}

#[test]
fn linear_model_misses_the_preloaded_curve_and_precompression_does_not() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let f_max = c.iter().fold(0.0_f64, |m, p| m.max(p.force_n.abs()));
    let models = fit_all(&c).expect("fit_all");
    assert!(models.precompression.rms_residual_n <= 1e-9 * f_max);
    // The straight line through the origin is off by several newtons on a ~90 N curve.
    assert!(
        models.linear_elasto_gap.rms_residual_n >= 0.02 * f_max,
        "linear rms {} N of {f_max} N",
        models.linear_elasto_gap.rms_residual_n
    );
}

#[test]
fn power_law_recovers_a_hertzian_branch() {
    // F = −k (x − x0)^1.5 beyond 1.2 mm, with the acting side unloaded at x0 = −0.8 mm.
    let (k, n, x0) = (1.4e5, 1.5, -0.8e-3);
    let xs = sweep(1.2e-3, 6e-3, 49);
    let c = curve(&xs, |x| -k * (x - x0).powf(n));
    let fit = fit_power_law(&c, Side::Positive, 1.2e-3).expect("fit");
    assert_rel("k", fit.k_n_per_m_pow_n, k, EXACT_REL);
    assert_rel("n", fit.n, n, EXACT_REL);
    assert_rel("x0", fit.contact_origin_m, x0, EXACT_REL);
    assert_eq!(fit.branch_points, 49);
    let f_max = c.iter().fold(0.0_f64, |m, p| m.max(p.force_n.abs()));
    assert!(
        fit.rms_residual_n <= 1e-9 * f_max,
        "rms {}",
        fit.rms_residual_n
    );
}

#[test]
fn power_law_with_one_percent_noise() {
    let (k, n, x0) = (1.4e5, 1.5, -0.8e-3);
    let xs = sweep(1.2e-3, 6e-3, 49);
    let clean = curve(&xs, |x| -k * (x - x0).powf(n));
    let f_max = clean.iter().fold(0.0_f64, |m, p| m.max(p.force_n.abs()));
    let amplitude = 0.01 * f_max;
    let noisy: Vec<SpringPoint> = clean
        .iter()
        .enumerate()
        .map(|(i, p)| SpringPoint {
            force_n: p.force_n + amplitude * noise(i),
            ..*p
        })
        .collect();
    let fit = fit_power_law(&noisy, Side::Positive, 1.2e-3).expect("fit");
    assert_rel("k", fit.k_n_per_m_pow_n, k, NOISY_REL);
    assert_rel("n", fit.n, n, NOISY_REL);
    // The contact origin trades off against k and n: looser (measured 3.8 %).
    assert_rel("x0", fit.contact_origin_m, x0, 0.1);
    assert!(fit.rms_residual_n <= amplitude / 3f64.sqrt() * 1.2);
}

#[test]
fn power_law_on_the_negative_branch() {
    // Mirror image: F = +k (x0 − x)^2.2 for x ≤ −2 mm, x0 = 0.5 mm.
    let (k, n, x0) = (3e6, 2.2, 0.5e-3);
    let xs = sweep(-7e-3, 1e-3, 81);
    let c = curve(&xs, |x| k * (x0 - x).max(0.0).powf(n));
    let fit = fit_power_law(&c, Side::Negative, -2e-3).expect("fit");
    assert_rel("k", fit.k_n_per_m_pow_n, k, EXACT_REL);
    assert_rel("n", fit.n, n, EXACT_REL);
    assert_rel("x0", fit.contact_origin_m, x0, EXACT_REL);
    assert_eq!(fit.branch_points, 51);
}

#[test]
fn power_law_on_a_linear_branch_is_the_precompression_spring() {
    // Beyond separation the precompression curve is side 1 alone: n = 1, k = k1,
    // contact origin at −x_static1.
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let models = fit_all(&c).expect("fit_all");
    let pos = models.power_law_positive.expect("positive branch");
    assert_rel("n", pos.n, 1.0, EXACT_REL);
    assert_rel("k", pos.k_n_per_m_pow_n, K1, EXACT_REL);
    assert_rel("x0", pos.contact_origin_m, -P / K1, EXACT_REL);
    let neg = models.power_law_negative.expect("negative branch");
    assert_rel("n", neg.n, 1.0, EXACT_REL);
    assert_rel("k", neg.k_n_per_m_pow_n, K2, EXACT_REL);
    assert_rel("x0", neg.contact_origin_m, P / K2, EXACT_REL);
    // Used alone as a one-sided contact, the power law misses the other side and the preload.
    assert!(pos.rms_residual_curve_n > 1e3 * pos.rms_residual_n.max(1e-12));
}

#[test]
fn power_law_curve_is_fitted_by_the_power_law_not_by_the_linear_models() {
    // Both sides Hertzian (n = 1.5), equally preloaded.
    let (c1, a1, c2, n) = (1.4e5, 0.8e-3, 6e4, 1.5);
    let (force, a2) = power_pair_force(c1, a1, c2, n);
    let xs = sweep(-6e-3, 6e-3, 121);
    let c = curve(&xs, force);
    // On the true one-sided branch the power law is exact.
    let pos = fit_power_law(&c, Side::Positive, a2).expect("power law");
    assert_rel("k", pos.k_n_per_m_pow_n, c1, EXACT_REL);
    assert_rel("n", pos.n, n, EXACT_REL);
    assert_rel("x0", pos.contact_origin_m, -a1, EXACT_REL);
    // The precompression model (linear springs) leaves a clear residual on this curve, and
    // fit_all's power law beats it on the branch it describes.
    let models = fit_all(&c).expect("fit_all");
    let f_max = c.iter().fold(0.0_f64, |m, p| m.max(p.force_n.abs()));
    assert!(models.precompression.rms_residual_n >= 1e-3 * f_max);
    let fitted = models.power_law_positive.expect("positive branch");
    assert!(
        fitted.rms_residual_n < 0.1 * models.precompression.rms_residual_n,
        "power law {} N vs precompression {} N",
        fitted.rms_residual_n,
        models.precompression.rms_residual_n
    );
    assert_rel("fitted n", fitted.n, n, 0.05);
}

#[test]
fn perfectly_coupled_misses_displacement_and_preload() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let models = fit_all(&c).expect("fit_all");
    // 10 N along +x: inside the two-sided phase (separation at P + k1 x_s2 = 43.2 N).
    let load = 10.0;
    let rigid = models.perfectly_coupled(&c, load).expect("rigid");
    assert_eq!(rigid.interaction_force_n, load);
    assert_eq!(rigid.displacement_m, 0.0);
    assert_eq!(rigid.loaded_side_force_n, load);
    assert_eq!(rigid.unloaded_side_force_n, 0.0);
    let x = load / (K1 + K2);
    assert_rel(
        "model displacement",
        rigid.precompression_displacement_m,
        x,
        EXACT_REL,
    );
    assert_rel(
        "curve displacement",
        rigid.curve_displacement_m.expect("within the curve"),
        x,
        1e-9,
    );
    assert_rel("missed preload", rigid.missed_preload_n, P, EXACT_REL);
    assert_rel(
        "loaded side",
        rigid.precompression_loaded_side_force_n,
        P + K1 * x,
        EXACT_REL,
    );
    assert_rel(
        "missed peak",
        rigid.missed_peak_force_n,
        P - K2 * x,
        EXACT_REL,
    );
    // Net force is the same in both models (statics).
    let net = rigid.precompression_loaded_side_force_n - rigid.precompression_unloaded_side_force_n;
    assert_rel("net", net, load, EXACT_REL);

    // −35 N: beyond the negative separation (−(P + k2 x_s1) = −17.3 N); side 1 has let go,
    // so the rigid model's side force is right and only the displacement is missed.
    let far = perfectly_coupled(&c, &models.precompression, -35.0).expect("rigid");
    let x_far = (-35.0 + P) / K2;
    assert_rel(
        "displacement",
        far.precompression_displacement_m,
        x_far,
        EXACT_REL,
    );
    assert!(far.missed_peak_force_n.abs() <= 1e-9);
    assert_rel(
        "curve",
        far.curve_displacement_m.expect("in range"),
        x_far,
        1e-9,
    );
    // Beyond the curve's range there is no curve displacement.
    let beyond = models.perfectly_coupled(&c, 1e4).expect("rigid");
    assert_eq!(beyond.curve_displacement_m, None);
    assert!(matches!(
        models.perfectly_coupled(&c, f64::NAN),
        Err(FitError::InvalidLoad { .. })
    ));
}

#[test]
fn spring_models_serialise_with_unit_suffixed_fields() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let models = fit_all(&c).expect("fit_all");
    let text = ron::to_string(&models).expect("serialise");
    for field in [
        "k_n_per_m",
        "k1_n_per_m",
        "k2_n_per_m",
        "x_static1_m",
        "x_static2_m",
        "preload_n",
        "separation_positive_m",
        "separation_negative_m",
        "k_n_per_m_pow_n",
        "contact_origin_m",
        "rms_residual_n",
    ] {
        assert!(text.contains(field), "{field} missing from {text}");
    }
}

#[test]
fn converged_fits_report_it_and_keep_their_json_unchanged() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    let models = fit_all(&c).expect("fit_all");
    assert_eq!(
        models.precompression.status,
        cuff_foundation::SolveStatus::Converged
    );
    for pl in [models.power_law_positive, models.power_law_negative]
        .into_iter()
        .flatten()
    {
        assert_eq!(pl.status, cuff_foundation::SolveStatus::Converged);
    }
    // The status is written only when a budget ran out.
    let text = ron::to_string(&models).expect("serialise");
    assert!(!text.contains("status"), "{text}");
    let pl = cuff_fit::PowerLawFit {
        status: cuff_foundation::SolveStatus::MaxIterations,
        ..models.power_law_positive.expect("branch")
    };
    assert!(ron::to_string(&pl)
        .expect("serialise")
        .contains("MaxIterations"));
}

// ---- errors ----

#[test]
fn two_points_are_too_short() {
    let c = curve(&[-1e-3, 1e-3], precompression_force(K1, K2, P));
    assert!(matches!(
        fit_all(&c),
        Err(FitError::TooShort {
            points: 2,
            needed: 5,
            ..
        })
    ));
    // Two points are enough for the linear spring.
    assert!(fit_linear_elasto_gap(&c).is_ok());
    // Repeated displacements do not count twice.
    let one = curve(&[1e-3; 6], |x| -1e3 * x);
    assert!(matches!(
        fit_linear_elasto_gap(&one),
        Err(FitError::TooShort { points: 1, .. })
    ));
}

#[test]
fn non_finite_values_are_named() {
    let xs = sweep(-5e-3, 5e-3, 21);
    let mut c = curve(&xs, precompression_force(K1, K2, P));
    c[7].force_n = f64::NAN;
    match fit_all(&c) {
        Err(FitError::NonFinite {
            index: 7,
            field: "force_n",
            ..
        }) => {}
        other => panic!("expected NonFinite at 7, got {other:?}"),
    }
    c[7].force_n = 0.0;
    c[3].stiffness_n_per_m = f64::INFINITY;
    assert!(matches!(
        fit_linear_elasto_gap(&c),
        Err(FitError::NonFinite {
            index: 3,
            field: "stiffness_n_per_m",
            ..
        })
    ));
    c[3].stiffness_n_per_m = 0.0;
    c[0].displacement_m = f64::NEG_INFINITY;
    assert!(matches!(
        fit_power_law(&c, Side::Positive, 0.0),
        Err(FitError::NonFinite {
            index: 0,
            field: "displacement_m",
            ..
        })
    ));
}

#[test]
fn constant_curves_are_flat() {
    let xs = sweep(-5e-3, 5e-3, 21);
    for level in [0.0, 3.5] {
        let c = curve(&xs, |_| level);
        assert!(
            matches!(fit_all(&c), Err(FitError::Flat { .. })),
            "level {level}"
        );
        assert!(matches!(
            fit_linear_elasto_gap(&c),
            Err(FitError::Flat { .. })
        ));
    }
}

#[test]
fn one_sided_curve_has_no_two_sided_phase() {
    // A plain elasto-gap contact: only the foam pushes, nothing for x < 0.
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, |x| -20e3 * x.max(0.0));
    let err = fit_all(&c).expect_err("one-sided");
    assert!(matches!(err, FitError::NoTwoSidedPhase { .. }), "{err}");
    assert!(err.to_string().contains("nothing pushes back"), "{err}");
    // A curve that never crosses the secured state.
    let half = curve(&sweep(0.0, 5e-3, 51), precompression_force(K1, K2, P));
    assert!(matches!(
        fit_precompression(&half),
        Err(FitError::NoTwoSidedPhase { .. })
    ));
}

#[test]
fn straight_curve_never_separates() {
    let xs = sweep(-2e-3, 2e-3, 41);
    let c = curve(&xs, |x| -28e3 * x);
    assert!(matches!(fit_all(&c), Err(FitError::NoSeparation { .. })));
}

#[test]
fn power_law_branch_errors() {
    let xs = sweep(-5e-3, 5e-3, 101);
    let c = curve(&xs, precompression_force(K1, K2, P));
    // Only three points beyond 4.75 mm.
    assert!(matches!(
        fit_power_law(&c, Side::Positive, 4.75e-3),
        Err(FitError::PowerLawBranch {
            side: Side::Positive,
            ..
        })
    ));
    // A branch that includes points pushing the wrong way.
    let wrong = curve(&xs, |x| 1e3 * x);
    assert!(matches!(
        fit_power_law(&wrong, Side::Positive, 1e-3),
        Err(FitError::PowerLawBranch { .. })
    ));
    assert!(matches!(
        fit_power_law(&c, Side::Positive, f64::NAN),
        Err(FitError::PowerLawBranch { .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Noiseless precompression curves over wide parameter ranges, swept to 3× the larger
    /// separation on each side, are recovered to 1e-6.
    #[test]
    fn precompression_recovery_over_wide_ranges(
        log_k1 in 2.0f64..6.0,
        log_k2 in 2.0f64..6.0,
        log_p in -1.0f64..2.0,
        points in 31usize..121,
    ) {
        let (k1, k2, preload) = (10f64.powf(log_k1), 10f64.powf(log_k2), 10f64.powf(log_p));
        let reach = 3.0 * (preload / k1).max(preload / k2);
        let xs = sweep(-reach, reach, points);
        let c = curve(&xs, precompression_force(k1, k2, preload));
        let models = fit_all(&c).expect("fit_all");
        let fit = models.precompression;
        prop_assert!(rel_err(fit.k1_n_per_m, k1) <= EXACT_REL, "k1 {} vs {k1}", fit.k1_n_per_m);
        prop_assert!(rel_err(fit.k2_n_per_m, k2) <= EXACT_REL, "k2 {} vs {k2}", fit.k2_n_per_m);
        prop_assert!(rel_err(fit.preload_n, preload) <= EXACT_REL);
        prop_assert!(models.linear_elasto_gap.rms_residual_n.is_finite());
    }

    /// Arbitrary finite curves give a finite fit or an error, never a panic or NaN.
    #[test]
    fn arbitrary_curves_never_give_nan(
        forces in proptest::collection::vec(-100.0f64..100.0, 0..40),
    ) {
        let n = forces.len();
        let c: Vec<SpringPoint> = forces
            .iter()
            .enumerate()
            .map(|(i, &f)| SpringPoint {
                displacement_m: (i as f64 - n as f64 / 2.0) * 1e-4,
                force_n: f,
                stiffness_n_per_m: 0.0,
            })
            .collect();
        if let Ok(m) = fit_all(&c) {
            let p = m.precompression;
            for v in [p.k1_n_per_m, p.k2_n_per_m, p.preload_n, p.rms_residual_n,
                      m.linear_elasto_gap.k_n_per_m, m.linear_elasto_gap.rms_residual_n] {
                prop_assert!(v.is_finite());
            }
            for pl in [m.power_law_positive, m.power_law_negative].into_iter().flatten() {
                prop_assert!(pl.k_n_per_m_pow_n.is_finite() && pl.n.is_finite());
                prop_assert!(pl.rms_residual_n.is_finite() && pl.rms_residual_curve_n.is_finite());
            }
        }
    }
}
