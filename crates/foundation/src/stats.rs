//! Descriptive statistics, the one home of the workspace's conventions:
//!
//! * the maps' — shared by the simulated maps (`pressure_field`) and the sensor metrics
//!   (`cuff-sensors`), MATLAB's `var` and `prctile` ([`sample_variance`], [`prctile_sorted`]),
//!   so that simulated and measured maps compare like for like (the thesis' metrics are MATLAB's);
//! * the populations' — over limbs, NumPy's default linear quantile ([`quantile`]), the
//!   convention of the ANSUR II tables the anthropometric populations are drawn from.

/// Arithmetic mean; 0 for an empty slice.
pub fn mean(values: &[f64]) -> f64 {
    if values.is_empty() {
        0.0
    } else {
        values.iter().sum::<f64>() / values.len() as f64
    }
}

/// Sample variance `Σ (v − v̄)² / (n − 1)` (MATLAB `var`); 0 for fewer than two values.
pub fn sample_variance(values: &[f64]) -> f64 {
    let n = values.len();
    if n < 2 {
        return 0.0;
    }
    let m = mean(values);
    values.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64
}

/// Percentile `pct` (0–100) of ascending-sorted values, MATLAB `prctile` convention: `v_k` is the
/// `100 (k − ½) / n`-th percentile, linear in between, clamped to the extremes outside.
/// Returns 0 for an empty slice.
pub fn prctile_sorted(sorted: &[f64], pct: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return 0.0;
    }
    // Fractional 1-based rank: pct = 100 (k − ½) / n  ⇔  k = n·pct/100 + ½.
    let k = n as f64 * pct / 100.0 + 0.5;
    // a NaN `pct` takes the first branch, so `lo` below is never NaN
    if k.is_nan() || k <= 1.0 {
        return sorted[0];
    }
    if k >= n as f64 {
        return sorted[n - 1];
    }
    let lo = k.floor();
    let frac = k - lo;
    // 1 ≤ lo < n, so both indices are in range.
    let i = lo as usize - 1;
    sorted[i] + frac * (sorted[i + 1] - sorted[i])
}

/// The `p`-quantile (`0 ≤ p ≤ 1`, clamped) of `values`, linear between ranks: with the values
/// sorted `x₀ ≤ … ≤ x_{n−1}` and `h = p (n − 1)`, `x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋₊₁ − x_⌊h⌋)` (NumPy's
/// and the ANSUR tables' default). `None` when `values` is empty.
pub fn quantile(values: &[f64], p: f64) -> Option<f64> {
    let mut x: Vec<f64> = values.to_vec();
    x.sort_by(f64::total_cmp);
    let n = x.len();
    let last = *x.last()?;
    let h = p.clamp(0.0, 1.0) * (n - 1) as f64;
    let lo = h.floor() as usize;
    if lo + 1 >= n {
        return Some(last);
    }
    Some(x[lo] + (h - lo as f64) * (x[lo + 1] - x[lo]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn the_two_percentile_conventions_differ_as_stated() {
        let ten: Vec<f64> = (1..=10).map(f64::from).collect();
        // NumPy linear: h = 0.95 · 9 = 8.55 → 9 + 0.55 (10 − 9)
        assert!((quantile(&ten, 0.95).expect("values") - 9.55).abs() < TOL);
        // MATLAB prctile: k = 10 · 0.95 + ½ = 10 → the largest
        assert!((prctile_sorted(&ten, 95.0) - 10.0).abs() < TOL);
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[3.0, 1.0], 2.0), Some(3.0));
    }

    #[test]
    fn variance_of_one_value_is_zero() {
        assert_eq!(sample_variance(&[3.0]), 0.0);
        assert_eq!(sample_variance(&[]), 0.0);
    }

    #[test]
    fn variance_is_n_minus_one() {
        // mean 2, squared deviations 1 + 0 + 1 = 2, / (3 − 1) = 1
        assert!((sample_variance(&[1.0, 2.0, 3.0]) - 1.0).abs() < TOL);
    }

    #[test]
    fn prctile_matches_matlab_convention() {
        // MATLAB: prctile([1 2 3 4], 50) = 2.5; prctile([1 2 3 4], 95) = 4 (rank 4.3 > n);
        // prctile(1:10, 95) = 10 (rank 10); prctile(1:20, 95): rank 19.5 → 19.5.
        let four = [1.0, 2.0, 3.0, 4.0];
        assert!((prctile_sorted(&four, 50.0) - 2.5).abs() < TOL);
        assert!((prctile_sorted(&four, 95.0) - 4.0).abs() < TOL);
        assert!((prctile_sorted(&four, 1.0) - 1.0).abs() < TOL);
        let ten: Vec<f64> = (1..=10).map(f64::from).collect();
        assert!((prctile_sorted(&ten, 95.0) - 10.0).abs() < TOL);
        let twenty: Vec<f64> = (1..=20).map(f64::from).collect();
        assert!((prctile_sorted(&twenty, 95.0) - 19.5).abs() < TOL);
        assert!((prctile_sorted(&[7.0], 95.0) - 7.0).abs() < TOL);
    }

    #[test]
    fn prctile_of_a_nan_percentile_is_the_first_value_not_a_panic() {
        assert_eq!(prctile_sorted(&[1.0, 2.0, 3.0], f64::NAN), 1.0);
    }
}
