//! Property tests of the ladder over the extreme ranges: modulus 1 kPa–1 GPa,
//! ν 0–0.499, depth 1 nm–90 % of the layer, radii 5 mm–1 m. Answers are finite or a clear
//! error; pressures are non-negative; force grows with depth and is linear in modulus;
//! plane-strain profiles are mirror-symmetric.

use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{Body, Indenter};
use cuff_foundation::material::Layer;
use cuff_foundation::FoundationError;
use cuff_foundation::{Fidelity, Model};
use proptest::prelude::*;

fn case(e: f64, nu: f64, h: f64, r: f64, d: f64, sphere: bool) -> ValidCase {
    ValidCase {
        indenter: if sphere {
            Indenter::Sphere { radius_m: r }
        } else {
            Indenter::Cylinder { radius_m: r }
        },
        body: Body::BondedLayers(vec![Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: h,
        }]),
        depth_m: d,
        model: Model::LayeredElastic,
        fidelity: Fidelity::Fast,
    }
}

/// Log-uniform in `[lo, hi]`.
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn acceptable_error(e: &FoundationError) -> bool {
    matches!(
        e,
        FoundationError::ContactBeyondIndenter { .. } | FoundationError::InvalidField { .. }
    )
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 16,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn every_model_is_finite_non_negative_or_a_clear_error(
        e in log_range(1e3, 1e9),
        nu in 0.0f64..0.499,
        h in log_range(1e-3, 5e-2),
        r in log_range(5e-3, 1.0),
        frac in log_range(1e-6, 0.9),
        sphere in any::<bool>(),
    ) {
        let d = (frac * h).max(1e-9);
        let c = case(e, nu, h, r, d, sphere);
        for m in [Model::LayeredElastic, Model::Winkler, Model::Auto] {
            if d >= r {
                continue; // rejected by validation (depth < radius)
            }
            match solve_with(&c, m) {
                Ok(s) => {
                    prop_assert!(s.force.is_finite() && s.force > 0.0, "{m:?} force {}", s.force);
                    prop_assert!(s.p_max_pa.is_finite());
                    prop_assert!(s.contact_half_width_m.is_finite() && s.contact_half_width_m > 0.0);
                    prop_assert!(s.pressure_pa.iter().all(|p| p.is_finite() && *p >= 0.0));
                }
                Err(err) => prop_assert!(acceptable_error(&err), "{m:?}: {err}"),
            }
        }
    }

    #[test]
    fn force_increases_with_depth(
        nu in 0.0f64..0.499,
        h in log_range(1e-3, 2e-2),
        r in log_range(1e-2, 1.0),
        frac in log_range(1e-4, 0.3),
        sphere in any::<bool>(),
    ) {
        let d = frac * h;
        prop_assume!(1.3 * d < r);
        let a = solve_with(&case(1e6, nu, h, r, d, sphere), Model::LayeredElastic);
        let b = solve_with(&case(1e6, nu, h, r, 1.3 * d, sphere), Model::LayeredElastic);
        if let (Ok(a), Ok(b)) = (a, b) {
            prop_assert!(b.force > a.force, "{} !> {}", b.force, a.force);
        }
    }

    #[test]
    fn force_is_linear_in_modulus(
        e in log_range(1e3, 1e8),
        scale in log_range(1.5, 10.0),
        nu in 0.0f64..0.49,
        frac in log_range(1e-3, 0.3),
        sphere in any::<bool>(),
    ) {
        let (h, r) = (0.005, 0.05);
        let c1 = case(e, nu, h, r, frac * h, sphere);
        let c2 = ValidCase { body: c1.body.scaled_modulus(scale), ..c1.clone() };
        for m in [Model::LayeredElastic, Model::Winkler] {
            let a = solve_with(&c1, m).map(|s| s.force);
            let b = solve_with(&c2, m).map(|s| s.force);
            if let (Ok(a), Ok(b)) = (a, b) {
                prop_assert!((b / (scale * a) - 1.0).abs() < 1e-6, "{m:?}: {b} vs {}", scale * a);
            }
        }
    }

    #[test]
    fn plane_strain_pressure_is_mirror_symmetric(
        nu in 0.0f64..0.499,
        h in log_range(1e-3, 2e-2),
        frac in log_range(1e-3, 0.5),
    ) {
        let c = case(1e6, nu, h, 0.05, frac * h, false);
        prop_assume!(c.depth_m < 0.05);
        for m in [Model::LayeredElastic, Model::Winkler, Model::Pasternak] {
            let s = solve_with(&c, m).expect("solves");
            let n = s.pressure_pa.len();
            let scale = s.p_max_pa.max(f64::MIN_POSITIVE);
            for i in 0..n / 2 {
                prop_assert!((s.positions_m[i] + s.positions_m[n - 1 - i]).abs() < 1e-15);
                prop_assert!(
                    (s.pressure_pa[i] - s.pressure_pa[n - 1 - i]).abs() < 1e-6 * scale,
                    "{m:?} cell {i}"
                );
            }
        }
    }
}
