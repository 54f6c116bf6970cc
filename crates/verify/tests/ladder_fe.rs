//! The model ladder against the finite-element references (`fe_thin_layer.json`): layered
//! elastic within 1 %, Auto within 2 %, Winkler and Pasternak errors measured and checked to be
//! what the physics says.

use cuff_foundation::ladder::auto;
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{Body, Indenter};
use cuff_foundation::material::Layer;
use cuff_foundation::{Fidelity, Model};
use cuff_verify::validate::{all_pass, builtin_fe_cases, run_suite, FeCase};
use std::time::Instant;

fn cases() -> Vec<FeCase> {
    builtin_fe_cases().expect("the embedded fe_thin_layer.json parses")
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// (force, p_max, half-width) relative errors of `model` on `fe`.
fn errors(fe: &FeCase, model: Model, fidelity: Fidelity) -> [f64; 3] {
    let s = solve_with(&fe.as_case(model, fidelity), model).expect("solves");
    [
        rel(s.force, fe.force_per_length_n_per_m),
        rel(s.p_max_pa, fe.p_max_pa),
        rel(s.contact_half_width_m, fe.contact_half_width_m),
    ]
}

#[test]
fn layered_elastic_at_balanced_is_within_1_percent_of_every_fe_case() {
    for fe in cases() {
        let e = errors(&fe, Model::LayeredElastic, Fidelity::Balanced);
        for (q, v) in ["force", "p_max", "half-width"].iter().zip(e) {
            assert!(v.abs() < 0.01, "{} {q}: {:+.3} %", fe.name, 100.0 * v);
        }
    }
}

#[test]
fn auto_at_balanced_is_within_2_percent_of_every_fe_case() {
    for fe in cases() {
        let e = errors(&fe, Model::Auto, Fidelity::Balanced);
        for (q, v) in ["force", "p_max", "half-width"].iter().zip(e) {
            assert!(v.abs() < 0.02, "{} {q}: {:+.3} %", fe.name, 100.0 * v);
        }
    }
}

#[test]
fn winkler_contact_is_too_wide_and_fails_near_incompressibility() {
    for fe in cases().iter().filter(|c| c.name.starts_with('A')) {
        let [force, _, width] = errors(fe, Model::Winkler, Fidelity::Balanced);
        if fe.poisson <= 0.3 {
            // Thin compressible foam: force within a few %, contact 7–22 % too wide.
            assert!(
                force.abs() < 0.07,
                "{}: force {:+.2} %",
                fe.name,
                100.0 * force
            );
            assert!(
                (0.07..0.22).contains(&width),
                "{}: width {:+.2} %",
                fe.name,
                100.0 * width
            );
        } else {
            // ν = 0.45: the layer stops acting like springs; Winkler is far too stiff.
            assert!(force > 0.35, "{}: force {:+.2} %", fe.name, 100.0 * force);
        }
    }
    // Thick layers (B cases): Winkler is a different physics altogether.
    for fe in cases().iter().filter(|c| c.name.starts_with('B')) {
        let [force, _, width] = errors(fe, Model::Winkler, Fidelity::Fast);
        assert!(force < -0.5 && width > 1.0, "{}", fe.name);
    }
}

#[test]
fn textbook_vlasov_pasternak_overshoots_the_force_and_narrows_the_contact() {
    for fe in cases()
        .iter()
        .filter(|c| c.name.starts_with('A') && c.poisson <= 0.3)
    {
        let [force, _, width] = errors(fe, Model::Pasternak, Fidelity::Balanced);
        let [_, _, w_width] = errors(fe, Model::Winkler, Fidelity::Balanced);
        assert!(
            (0.03..0.12).contains(&force),
            "{}: force {:+.2} %",
            fe.name,
            100.0 * force
        );
        assert!(width < w_width, "{}: Pasternak width not narrower", fe.name);
    }
}

#[test]
fn one_fe_case_takes_milliseconds_at_balanced() {
    let fe = &cases()[4];
    let case = fe.as_case(Model::LayeredElastic, Fidelity::Balanced);
    let mut times = Vec::new();
    for _ in 0..7 {
        let t = Instant::now();
        solve_with(&case, Model::LayeredElastic).expect("solves");
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let median = times[3];
    eprintln!(
        "layered elastic, {} at Balanced: median {:.2} ms",
        fe.name,
        median * 1e3
    );
    // The target is < 10 ms; allow a loaded CI machine some slack.
    assert!(median < 0.03, "median {median} s");
}

#[test]
fn validation_suite_passes() {
    let rows = run_suite(&cases(), Fidelity::Balanced).expect("suite runs");
    let failing: Vec<_> = rows.iter().filter(|r| !r.pass).collect();
    assert!(all_pass(&rows), "{failing:#?}");
    // Every model appears on every FE case, errors reported.
    for fe in cases() {
        for m in ["LayeredElastic", "Winkler", "Pasternak"] {
            assert!(rows.iter().any(|r| r.case == fe.name && r.model == m));
        }
    }
}

fn layered(layers: Vec<Layer>, r: f64, d: f64, fidelity: Fidelity) -> ValidCase {
    ValidCase {
        indenter: Indenter::Cylinder { radius_m: r },
        body: Body::BondedLayers(layers),
        depth_m: d,
        model: Model::Auto,
        fidelity,
    }
}

fn layer(e: f64, nu: f64, h: f64) -> Layer {
    Layer {
        youngs_modulus_pa: e,
        poisson: nu,
        thickness_m: h,
    }
}

#[test]
fn unpublished_cases_converge_balanced_to_reference() {
    // Same family, other ν, thicknesses, radii and stacks: Balanced within 1 % of Reference.
    let family = [
        layered(vec![layer(3e5, 0.2, 0.003)], 0.08, 4e-4, Fidelity::Balanced),
        layered(
            vec![layer(1e6, 0.49, 0.004)],
            0.05,
            3e-4,
            Fidelity::Balanced,
        ),
        layered(vec![layer(1e6, 0.0, 0.02)], 0.03, 1e-3, Fidelity::Balanced),
        layered(
            vec![layer(2e5, 0.3, 0.002), layer(2e6, 0.45, 0.006)],
            0.06,
            5e-4,
            Fidelity::Balanced,
        ),
        layered(
            vec![layer(5e6, 0.3, 0.001), layer(1e5, 0.1, 0.008)],
            0.1,
            8e-4,
            Fidelity::Balanced,
        ),
    ];
    for case in family {
        let b = solve_with(&case, Model::LayeredElastic).expect("balanced");
        let r = solve_with(
            &ValidCase {
                fidelity: Fidelity::Reference,
                ..case.clone()
            },
            Model::LayeredElastic,
        )
        .expect("reference");
        for (q, x, y) in [
            ("force", b.force, r.force),
            ("p_max", b.p_max_pa, r.p_max_pa),
            ("width", b.contact_half_width_m, r.contact_half_width_m),
        ] {
            assert!(rel(x, y).abs() < 0.01, "{case:?} {q}: {x} vs {y}");
        }
    }
}

#[test]
fn a_stack_of_equal_layers_indents_like_one_layer() {
    let one = layered(vec![layer(1e6, 0.3, 0.006)], 0.05, 5e-4, Fidelity::Balanced);
    let two = layered(
        vec![layer(1e6, 0.3, 0.002), layer(1e6, 0.3, 0.004)],
        0.05,
        5e-4,
        Fidelity::Balanced,
    );
    let a = solve_with(&one, Model::LayeredElastic).expect("one");
    let b = solve_with(&two, Model::LayeredElastic).expect("two");
    assert!(rel(a.force, b.force).abs() < 1e-6);
    assert!(rel(a.p_max_pa, b.p_max_pa).abs() < 1e-6);
}

#[test]
fn auto_choice_meets_fidelity_on_a_sweep() {
    // Whenever Auto picks a foundation model, its error against the layered-elastic reference
    // is inside the fidelity; whenever it picks the elastic rung, that is within 1 %.
    let mut foundation_picks = 0;
    for &nu in &[0.0, 0.1, 0.3, 0.45] {
        for &h in &[0.0005, 0.002, 0.005, 0.02] {
            for &(r, d_frac) in &[(0.05, 0.1), (0.2, 0.2), (1.0, 0.5)] {
                for fidelity in [Fidelity::Fast, Fidelity::Balanced] {
                    let case = layered(vec![layer(1e6, nu, h)], r, d_frac * h, fidelity);
                    let choice = auto::choose(&case.indenter, &case.body, case.depth_m, fidelity);
                    let (m, reason) = (choice.model, choice.to_string());
                    let exact = solve_with(
                        &ValidCase {
                            fidelity: Fidelity::Reference,
                            ..case.clone()
                        },
                        Model::LayeredElastic,
                    )
                    .expect("reference");
                    let got = solve_with(&case, m).expect("auto");
                    let tol = if m == Model::LayeredElastic {
                        0.01
                    } else {
                        foundation_picks += 1;
                        fidelity.tolerance()
                    };
                    for (q, x, y) in [
                        ("force", got.force, exact.force),
                        ("p_max", got.p_max_pa, exact.p_max_pa),
                        (
                            "width",
                            got.contact_half_width_m,
                            exact.contact_half_width_m,
                        ),
                    ] {
                        assert!(
                            rel(x, y).abs() <= tol,
                            "ν {nu} h {h} R {r} {fidelity:?} → {m:?} ({reason}): {q} {:+.2} %",
                            100.0 * rel(x, y)
                        );
                    }
                }
            }
        }
    }
    assert!(
        foundation_picks > 0,
        "the sweep never exercised a foundation pick"
    );
}
