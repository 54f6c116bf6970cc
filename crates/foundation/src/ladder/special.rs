//! Special functions the influence coefficients need: Bessel `J₀`, `J₁`, complete elliptic
//! integrals `K(k)`, `E(k)`, the integral of `ln coth`, and Gauss–Legendre nodes.
//!
//! Sources: Abramowitz & Stegun (1964) 9.1.10 (Bessel series), 9.2.5–9.2.10 (Hankel asymptotic
//! expansion), 17.6 (arithmetic–geometric mean); Gradshteyn & Ryzhik 1.518 (series of
//! `ln(u coth u)`). Accuracy is about 1e-12 relative, far below the discretisation errors.

use std::f64::consts::{FRAC_PI_2, PI};

/// Switch from the power series to the asymptotic expansion for `J₀`, `J₁`.
const BESSEL_ASYMPTOTIC_FROM: f64 = 12.0;
/// A series stops when its term falls below this (below `f64`'s resolution, 1.1e-16): relative
/// to the sum (or [`TINY_SUM`]) for the power series, absolute for the asymptotic one, whose
/// terms start at 1.
const SERIES_REL_EPS: f64 = 1e-17;
/// Floor of the sum in [`SERIES_REL_EPS`]'s test (a sum of zero would never stop it).
const TINY_SUM: f64 = 1e-300;
/// The Landen/AGM iteration of the elliptic integrals stops when `c` falls below this.
const AGM_EPS: f64 = 1e-17;
/// The exponential series of `Λ(z)` (`z ≥ ¼`, terms `≤ 1`) stops when a term falls below this.
const LN_COTH_TERM_EPS: f64 = 1e-18;
/// Most odd terms of that series: at `z = ¼` the term falls below [`LN_COTH_TERM_EPS`] by
/// `k ≈ 70`, so the cap only stops a non-finite `z`.
const LN_COTH_MAX_TERMS: usize = 64;
/// Newton on a Legendre root stops when its step falls below this.
const LEGENDRE_ROOT_EPS: f64 = 1e-16;

/// Bessel function of the first kind, order 0.
pub(crate) fn bessel_j0(x: f64) -> f64 {
    bessel_j(0, x.abs())
}

/// Bessel function of the first kind, order 1.
pub(crate) fn bessel_j1(x: f64) -> f64 {
    if x < 0.0 {
        -bessel_j(1, -x)
    } else {
        bessel_j(1, x)
    }
}

fn bessel_j(n: u32, x: f64) -> f64 {
    if x < BESSEL_ASYMPTOTIC_FROM {
        // J_n(x) = (x/2)^n Σ (−x²/4)^k / (k! (k+n)!)
        let q = -0.25 * x * x;
        let mut term = if n == 0 { 1.0 } else { 0.5 * x };
        let mut sum = term;
        for k in 1..80 {
            let kf = k as f64;
            term *= q / (kf * (kf + n as f64));
            sum += term;
            if term.abs() < SERIES_REL_EPS * sum.abs().max(TINY_SUM) {
                break;
            }
        }
        sum
    } else {
        // Hankel: J_n = √(2/(πx)) (P cos χ − Q sin χ), χ = x − (n/2 + 1/4)π.
        let mu = 4.0 * (n * n) as f64;
        let mut p = 0.0;
        let mut q = 0.0;
        let mut a = 1.0;
        for k in 0..30 {
            if k > 0 {
                let odd = (2 * k - 1) as f64;
                a *= (mu - odd * odd) / (k as f64 * 8.0 * x);
            }
            let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
            if k % 2 == 0 {
                p += sign * a;
            } else {
                q += sign * a;
            }
            if a.abs() < SERIES_REL_EPS {
                break;
            }
        }
        let chi = x - (0.5 * n as f64 + 0.25) * PI;
        (2.0 / (PI * x)).sqrt() * (p * chi.cos() - q * chi.sin())
    }
}

/// Complete elliptic integrals `(K(k), E(k))` of modulus `k` (`0 ≤ k < 1`) by the AGM.
pub(crate) fn elliptic_ke(k: f64) -> (f64, f64) {
    let mut a = 1.0;
    let mut b = (1.0 - k * k).max(0.0).sqrt();
    let mut c = k;
    let mut sum = 0.5 * c * c;
    let mut pow = 0.5;
    for _ in 0..60 {
        if c.abs() < AGM_EPS {
            break;
        }
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        c = 0.5 * (a - b);
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
    }
    let kk = FRAC_PI_2 / a;
    (kk, kk * (1.0 - sum))
}

/// `Λ(z) = ∫₀^z ln coth u du` for `z ≥ 0`; `Λ(∞) = π²/8`.
///
/// Small `z`: `ln coth u = −ln u + Σ c_k u^k` (even `k`), integrated term by term.
/// Large `z`: `ln coth u = 2 Σ_{k odd} e^{−2ku}/k`, so `Λ(z) = π²/8 − Σ_{k odd} e^{−2kz}/k²`.
pub(crate) fn ln_coth_integral(z: f64) -> f64 {
    if z <= 0.0 {
        return 0.0;
    }
    if z < 0.25 {
        const C: [(i32, f64); 7] = [
            (2, 1.0 / 3.0),
            (4, -7.0 / 90.0),
            (6, 62.0 / 2835.0),
            (8, -127.0 / 18900.0),
            (10, 146.0 / 66825.0),
            (12, -1414477.0 / 1915538625.0),
            (14, 32764.0 / 127702575.0),
        ];
        let mut s = z - z * z.ln();
        for (k, c) in C {
            s += c * z.powi(k + 1) / (k + 1) as f64;
        }
        s
    } else {
        let mut s = 0.0;
        let mut k = 1.0;
        for _ in 0..LN_COTH_MAX_TERMS {
            let term = (-2.0 * k * z).exp() / (k * k);
            s += term;
            if term < LN_COTH_TERM_EPS {
                break;
            }
            k += 2.0;
        }
        PI * PI / 8.0 - s
    }
}

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton on `P_n`).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pnm1 = if n == 0 { 0.0 } else { p0 };
            dp = n as f64 * (x * pn - pnm1) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < LEGENDRE_ROOT_EPS {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_known_values_and_continuity() {
        // J0 zeros and the Wronskian-free identity J0' = −J1 by finite differences.
        assert!(bessel_j0(2.404_825_557_695_773).abs() < 1e-12);
        assert!(bessel_j1(3.831_705_970_207_512).abs() < 1e-12);
        assert!(bessel_j0(14.930_917_708_487_786).abs() < 1e-12);
        for &x in &[0.5, 3.0, 11.999, 12.001, 40.0] {
            let h = 1e-5;
            let d = (bessel_j0(x + h) - bessel_j0(x - h)) / (2.0 * h);
            assert!((d + bessel_j1(x)).abs() < 1e-8, "x {x}");
        }
        let a = bessel_j1(BESSEL_ASYMPTOTIC_FROM - 1e-12);
        let b = bessel_j1(BESSEL_ASYMPTOTIC_FROM + 1e-12);
        assert!((a - b).abs() < 1e-11);
    }

    #[test]
    fn elliptic_known_values() {
        let (k0, e0) = elliptic_ke(0.0);
        assert!((k0 - FRAC_PI_2).abs() < 1e-15 && (e0 - FRAC_PI_2).abs() < 1e-15);
        // K(1/√2) = Γ(1/4)²/(4√π).
        let (k, _) = elliptic_ke(std::f64::consts::FRAC_1_SQRT_2);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-13);
        // Legendre relation at k = 1/√2: 2EK − K² = π/2.
        let (k, e) = elliptic_ke(std::f64::consts::FRAC_1_SQRT_2);
        assert!((2.0 * e * k - k * k - FRAC_PI_2).abs() < 1e-13);
    }

    #[test]
    fn ln_coth_integral_branches_agree_and_derivative_is_ln_coth() {
        let z = 0.25;
        let below = ln_coth_integral(z - 1e-13);
        let above = ln_coth_integral(z + 1e-13);
        assert!((below - above).abs() < 1e-11, "{below} vs {above}");
        for &z in &[0.01, 0.2, 0.3, 1.0, 3.0] {
            let h = 1e-6;
            let d = (ln_coth_integral(z + h) - ln_coth_integral(z - h)) / (2.0 * h);
            let want = (1.0 / z.tanh()).ln();
            assert!(
                (d - want).abs() < 1e-7 * want.max(1.0),
                "z {z}: {d} vs {want}"
            );
        }
        assert!((ln_coth_integral(40.0) - PI * PI / 8.0).abs() < 1e-15);
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        let gl = gauss_legendre(8);
        let s: f64 = gl.iter().map(|(x, w)| w * x.powi(14)).sum();
        assert!((s - 2.0 / 15.0).abs() < 1e-14);
        let s: f64 = gl.iter().map(|(_, w)| w).sum();
        assert!((s - 2.0).abs() < 1e-14);
    }

    #[test]
    fn ln_coth_integral_of_nan_ends() {
        assert!(ln_coth_integral(f64::NAN).is_nan());
    }
}
