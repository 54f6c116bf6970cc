//! Half-space rung against Hertz (closed forms in `hertz_closed_form.json`, embedded from `crates/verify/reference/`),
//! the thick-layer limit of the layered rung, the flat punch, and the thesis case.

use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{Body, Indenter};
use cuff_foundation::material::plane_strain_modulus;
use cuff_foundation::material::Layer;
use cuff_foundation::{Fidelity, Model};
use cuff_verify::indent_case::run_ron;
use cuff_verify::validate::{half_space_cylinder_under_load, thesis_rows, HERTZ_CLOSED_FORM_JSON};

fn hertz() -> Vec<serde_json::Value> {
    serde_json::from_str::<serde_json::Value>(HERTZ_CLOSED_FORM_JSON)
        .expect("json")
        .as_array()
        .cloned()
        .expect("array")
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or(f64::NAN)
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

#[test]
fn half_space_sphere_matches_hertz_within_1_percent() {
    for c in hertz().iter().filter(|c| c["indenter"] == "sphere") {
        let case = ValidCase {
            indenter: Indenter::Sphere {
                radius_m: num(c, "R_m"),
            },
            body: Body::HalfSpace {
                youngs_modulus_pa: num(c, "E_pa"),
                poisson: num(c, "nu"),
            },
            depth_m: num(c, "depth_m"),
            model: Model::HalfSpace,
            fidelity: Fidelity::Balanced,
        };
        let s = solve_with(&case, Model::HalfSpace).expect("solves");
        for (q, x, y) in [
            ("force", s.force, num(c, "force_n")),
            ("p_max", s.p_max_pa, num(c, "p_max_pa")),
            ("a", s.contact_half_width_m, num(c, "contact_radius_m")),
        ] {
            assert!(rel(x, y).abs() < 0.01, "{c} {q}: {x} vs {y}");
        }
    }
}

#[test]
fn half_space_cylinder_under_load_matches_hertz_within_1_percent() {
    for c in hertz().iter().filter(|c| c["indenter"] != "sphere") {
        let s = half_space_cylinder_under_load(
            num(c, "R_m"),
            num(c, "force_per_length_n_per_m"),
            num(c, "E_pa"),
            num(c, "nu"),
            Fidelity::Balanced,
        )
        .expect("solves");
        assert!(rel(s.p_max_pa, num(c, "p_max_pa")).abs() < 0.01, "{c}");
        assert!(
            rel(s.contact_half_width_m, num(c, "half_width_m")).abs() < 0.01,
            "{c}"
        );
    }
}

#[test]
fn very_thick_layer_indents_like_the_half_space() {
    let (e, nu, r, d) = (1e6, 0.3, 0.1, 1e-3);
    let hs = ValidCase {
        indenter: Indenter::Sphere { radius_m: r },
        body: Body::HalfSpace {
            youngs_modulus_pa: e,
            poisson: nu,
        },
        depth_m: d,
        model: Model::HalfSpace,
        fidelity: Fidelity::Balanced,
    };
    let thick = ValidCase {
        body: Body::BondedLayers(vec![Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: 2.0,
        }]),
        model: Model::LayeredElastic,
        ..hs.clone()
    };
    let a = solve_with(&hs, Model::HalfSpace).expect("hs");
    let b = solve_with(&thick, Model::LayeredElastic).expect("layer");
    // A 2 m layer under a 10 mm contact: within 1 % (the rigid base is felt at O(a/h)).
    assert!(
        rel(b.force, a.force).abs() < 0.01,
        "{} vs {}",
        b.force,
        a.force
    );
    assert!(b.force > a.force, "the rigid base must stiffen");
}

#[test]
fn flat_punch_on_half_space_matches_boussinesq() {
    // F = 2 a E* δ (Johnson eq. 3.37).
    let (e, nu, a, d) = (5e5, 0.4, 0.005, 1e-4);
    let case = ValidCase {
        indenter: Indenter::FlatPunch { radius_m: a },
        body: Body::HalfSpace {
            youngs_modulus_pa: e,
            poisson: nu,
        },
        depth_m: d,
        model: Model::HalfSpace,
        fidelity: Fidelity::Balanced,
    };
    let s = solve_with(&case, Model::HalfSpace).expect("solves");
    let want = 2.0 * a * plane_strain_modulus(e, nu) * d;
    assert!(rel(s.force, want).abs() < 0.01, "{} vs {want}", s.force);
}

#[test]
fn sphere_case_file_reports_sphere_fields() {
    let r = run_ron(
        "IndentCase(indenter: Sphere(radius_mm: 100.0),
                    body: HalfSpace(youngs_modulus_kpa: 1000.0, poisson: 0.05),
                    depth_mm: 1.0, model: Auto, fidelity: Balanced)",
    )
    .expect("solves");
    assert_eq!(r.model, "HalfSpace");
    assert!(r.force_n.is_some() && r.contact_radius_mm.is_some());
    assert!(r.force_per_length_n_per_m.is_none() && r.contact_half_width_mm.is_none());
    // Profile through the centre is mirror-symmetric.
    let n = r.profile.len();
    for i in 0..n / 2 {
        assert!((r.profile[i][0] + r.profile[n - 1 - i][0]).abs() < 1e-12);
        assert!((r.profile[i][1] - r.profile[n - 1 - i][1]).abs() < 1e-12);
    }
}

#[test]
fn thesis_case_shows_winkler_too_wide_and_pasternak_too_stiff() {
    let rows = thesis_rows(Fidelity::Balanced).expect("runs");
    let get = |m: &str, q: &str| {
        rows.iter()
            .find(|r| r.model == m && r.quantity == q)
            .map(|r| r.value / r.reference)
            .unwrap_or(f64::NAN)
    };
    // Half-space rung is Hertz; Winkler's contact is the geometric overlap √2 × Hertz's.
    assert!((get("HalfSpace", "force") - 1.0).abs() < 0.01);
    assert!((get("Winkler", "contact_half_width") - 2f64.sqrt()).abs() < 0.01);
    assert!(get("Winkler", "p_max") < 1.0);
    assert!(get("Pasternak", "force") > 1.5);
    assert!(rows.iter().any(|r| r.thesis_ratio.is_some()));
}
