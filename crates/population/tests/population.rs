//! The population crate against hand computations and the distributions it draws from.

use cuff_optimise::objective::{score, INFEASIBLE_OFFSET};
use cuff_optimise::{Constraints, EvalStatus, Metrics};
use cuff_population::config::{parse, validate};
use cuff_population::{aggregate, table, DrawKind, Evaluation, Figures, LimbResult, Outcome};
use cuff_population::{percentile, Meta, Population, Statistic, Summary};
use cuff_strap::scene::{parse_scene, LimbFile};
use std::collections::BTreeMap;

fn designs(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/../../designs/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("shipped file")
}

fn shank_population(limbs: usize) -> Population {
    let text = designs("shank-population.ron").replace("limbs: 100,", &format!("limbs: {limbs},"));
    let text = text.replace("robust_limbs: 64,", "");
    let raw = parse(&text, "shank-population.ron").expect("parses");
    validate(&raw, "shank-population.ron", &BTreeMap::new()).expect("valid")
}

fn solved(peak_kpa: f64, cop_mm: f64) -> Metrics {
    let mut m = Metrics::unsolved(EvalStatus::Solved);
    m.worst_peak_pressure_pa = peak_kpa * 1e3;
    m.worst_cop_shift_m = cop_mm * 1e-3;
    m.fitted_fraction = 1.0;
    m
}

/// Five limbs: four fitted with peaks 10, 40, 20, 30 kPa and CoP shifts 4, 1, 3, 2 mm, one whose
/// cuff separates. By hand, over the four fitted: sorted 10, 20, 30, 40, the P95 rank is
/// h = 0.95 × 3 = 2.85, so P95 = 30 + 0.85 × 10 = 38.5 kPa; the CoP P95 is 3 + 0.85 = 3.85 mm;
/// the max 40 kPa, the mean 25 kPa; the share fitted 4/5 = 0.8. With at least 0.9 fitted the
/// violation is 1 − 0.8/0.9 = 1/9.
#[test]
fn percentile_objective_and_fit_fraction_by_hand() {
    let mut loose = solved(5.0, 9.0);
    loose.separations = 1;
    let limbs = [
        solved(10.0, 4.0),
        solved(40.0, 1.0),
        loose,
        solved(20.0, 3.0),
        solved(30.0, 2.0),
    ];
    let p95 = aggregate(&limbs, Statistic::P95);
    assert!((p95.worst_peak_pressure_pa - 38.5e3).abs() < 1e-9);
    assert!((p95.worst_cop_shift_m - 3.85e-3).abs() < 1e-15);
    assert_eq!(p95.fitted_fraction, 0.8);
    assert_eq!(p95.separations, 0);
    assert!((aggregate(&limbs, Statistic::Max).worst_peak_pressure_pa - 40e3).abs() < 1e-9);
    assert!((aggregate(&limbs, Statistic::Mean).worst_peak_pressure_pa - 25e3).abs() < 1e-9);
    let mut c = Constraints {
        max_peak_pressure_pa: 45e3,
        max_strap_skin_pressure_pa: 45e3,
        max_displacement_m: 10e-3,
        max_outer_extent_m: None,
        allow_separation: false,
        allow_slip: false,
        min_fitted_fraction: 0.7,
        limits: cuff_optimise::LimitConstraints::default(),
    };
    // 0.8 ≥ 0.7: feasible, J = 1 × 38.5 + 0.5 × 3.85
    assert!((score(&p95, &c, (1.0, 0.5)) - (38.5 + 0.5 * 3.85)).abs() < 1e-9);
    c.min_fitted_fraction = 0.9;
    let v = score(&p95, &c, (1.0, 0.5)) - INFEASIBLE_OFFSET;
    assert!((v - 1.0 / 9.0).abs() < 1e-9, "violation {v}");
    // nothing fitted: unsolved, with the first limb's own failure (not the fallback)
    let mut slips = solved(5.0, 1.0);
    slips.slips = 1;
    let too_wide = cuff_strap::SceneError::Invalid {
        file: "d.ron".into(),
        field: "cuffs[0].width_mm".into(),
        value: "400".into(),
        expected: "too wide".into(),
    };
    let invalid = Metrics::unsolved(EvalStatus::Invalid(too_wide.clone()));
    let none = aggregate(&[invalid, slips], Statistic::P95);
    assert_eq!(none.status, EvalStatus::Invalid(too_wide));
    assert_eq!(none.fitted_fraction, 0.0);
    assert_eq!(percentile(&[], 0.5), None);
    assert_eq!(percentile(&[3.0], 0.95), Some(3.0));
}

fn row(index: usize, outcome: Outcome, peak: f64, cop: f64) -> LimbResult {
    let figures = (outcome != Outcome::DoesNotFit).then_some(Figures {
        worst_peak_kpa: peak,
        cop_shift_mm: cop,
        displacement_mm: 1.0,
        secured_peak_kpa: peak / 2.0,
        strap_skin_kpa: 10.0,
    });
    LimbResult {
        index,
        group: "g".into(),
        parameters: vec![index as f64 * 0.1],
        girth_mm: vec![Some(300.0 + index as f64)],
        generic: Evaluation {
            outcome,
            reason: String::new(),
            figures,
        },
        custom: None,
        rectified: None,
    }
}

fn meta() -> Meta {
    Meta {
        population: "p".into(),
        population_file: "p.ron".into(),
        design: "d".into(),
        design_file: "d.ron".into(),
        model: "m".into(),
        seed: 1,
        limbs: 6,
        fidelity: "Fast".into(),
        statistic: Statistic::P95,
        min_fitted: 0.9,
        custom_limbs: 0,
        parameters: vec!["x".into()],
        cuffs: vec!["c".into()],
        rectify: None,
    }
}

/// The summary of six hand-made limbs: four fitted (peaks 10, 20, 30, 40 kPa), one loose, one
/// that does not fit. Fitted share 4/6, fits 5/6; P50 of the fitted peaks 25, P95 38.5.
#[test]
fn the_summary_of_a_small_set_by_hand() {
    let rows = [
        row(3, Outcome::Fitted, 30.0, 3.0),
        row(0, Outcome::Fitted, 10.0, 1.0),
        row(1, Outcome::Loose, 99.0, 9.0),
        row(2, Outcome::DoesNotFit, 0.0, 0.0),
        row(4, Outcome::Fitted, 40.0, 4.0),
        row(5, Outcome::Fitted, 20.0, 2.0),
    ];
    let s = Summary::new(meta(), &rows);
    assert_eq!(s.evaluated, 6);
    assert!((s.fitted_fraction - 4.0 / 6.0).abs() < 1e-15);
    assert!((s.fits_fraction - 5.0 / 6.0).abs() < 1e-15);
    let p = s.figures["worst_peak_pressure_kpa"];
    assert_eq!((p.n, p.p50, p.max, p.mean), (4, 25.0, 40.0, 25.0));
    assert!((p.p95 - 38.5).abs() < 1e-12);
    assert!((s.robust["worst_peak_pressure_kpa"] - 38.5).abs() < 1e-12);
    assert_eq!(s.worst_served[0].limb_index, 4);
    assert_eq!(s.worst_served.len(), 4);
    let unfitted: Vec<usize> = s.not_fitted.iter().map(|n| n.limb_index).collect();
    assert_eq!(unfitted, [1, 2]);
    assert_eq!(s.outcomes["does_not_fit"], 1);
}

/// The table parses back to the same rows, whatever order they were given in, and shard merge
/// refuses gaps and repeats.
#[test]
fn the_table_round_trips_and_merges() {
    let mut rows = vec![
        row(2, Outcome::DoesNotFit, 0.0, 0.0),
        row(0, Outcome::Fitted, 10.123456789012345, 1.0 / 3.0),
        row(1, Outcome::Loose, 99.0, 9.0),
    ];
    rows[1].custom = Some(Evaluation {
        outcome: Outcome::Fitted,
        reason: String::new(),
        figures: rows[1].generic.figures,
    });
    rows[2].generic.reason = "too wide, it says\nover two lines".into();
    let m = meta();
    let text = table::table(&m.parameters, &m.cuffs, None, &rows);
    let back = table::parse(&text, "t.csv", 1, 1, None).expect("parses");
    let mut want = rows.clone();
    want.sort_by_key(|r| r.index);
    want[1].generic.reason = "too wide; it says;over two lines".into();
    assert_eq!(back, want);
    assert_eq!(table::table(&m.parameters, &m.cuffs, None, &back), text);
    let mut lines = text.lines();
    let head = lines.next().expect("header");
    let body: Vec<&str> = lines.collect();
    let a = (
        "a".to_string(),
        format!("{head}\n{}\n{}\n", body[0], body[2]),
    );
    let b = ("b".to_string(), format!("{head}\n{}\n", body[1]));
    assert_eq!(table::merge(&[b.clone(), a.clone()]).expect("merges"), text);
    assert!(table::merge(std::slice::from_ref(&a)).is_err());
    assert!(table::merge(&[a, b.clone(), b]).is_err());
}

/// A table of a run that rectifies its custom cuffs: the rectify columns (kind, evaluations,
/// the skin copy, the parameter values, the custom reason) parse back to the same rows, and the
/// summary counts the kinds and takes the rectified / skin-copy peak ratio by hand.
#[test]
fn a_rectified_table_round_trips_and_summarises() {
    use cuff_population::{CustomKind, Rectified};
    let mut rows = vec![
        row(0, Outcome::Fitted, 40.0, 1.0),
        row(1, Outcome::Fitted, 50.0, 2.0),
        row(2, Outcome::Fitted, 60.0, 3.0),
        row(3, Outcome::Fitted, 70.0, 4.0),
    ];
    let base = rows[0].generic.figures;
    let fig = |p: f64| {
        base.map(|f| Figures {
            worst_peak_kpa: p,
            ..f
        })
    };
    let eval = |outcome, p: f64, reason: &str| Evaluation {
        outcome,
        reason: reason.into(),
        figures: (outcome != Outcome::DoesNotFit).then(|| fig(p)).flatten(),
    };
    let kinds = [
        (
            CustomKind::Rectified,
            30.0,
            40.0,
            vec!["1.5".to_string(), "EVA".to_string()],
        ),
        (CustomKind::SkinCopy, 45.0, 45.0, Vec::new()),
        (CustomKind::NotSearched, 0.0, 0.0, Vec::new()),
    ];
    for (r, (kind, own, skin, values)) in rows.iter_mut().zip(kinds) {
        let searched = kind != CustomKind::NotSearched;
        r.custom = Some(if searched {
            eval(Outcome::Fitted, own, "")
        } else {
            eval(Outcome::DoesNotFit, 0.0, "the skin copy; too wide")
        });
        r.rectified = Some(Rectified {
            kind,
            skin_copy: eval(
                if searched {
                    Outcome::Fitted
                } else {
                    Outcome::DoesNotFit
                },
                skin,
                "",
            ),
            evaluations: if searched { 8 } else { 0 },
            values,
        });
    }
    let mut m = meta();
    let names = vec![
        "c.reduction_posterior_mm".to_string(),
        "c.foam0.material".to_string(),
    ];
    let text = table::table(&m.parameters, &m.cuffs, Some(&names), &rows);
    assert!(text
        .lines()
        .next()
        .expect("header")
        .ends_with("rectified_c.reduction_posterior_mm,rectified_c.foam0.material,custom_reason"));
    let back = table::parse(&text, "t.csv", 1, 1, Some(2)).expect("parses");
    assert_eq!(back, rows);
    assert_eq!(
        table::table(&m.parameters, &m.cuffs, Some(&names), &back),
        text
    );
    // read as a table without the rectify columns: refused (the width differs)
    assert!(table::parse(&text, "t.csv", 1, 1, None).is_err());
    m.custom_limbs = 3;
    m.rectify = Some(cuff_population::RectifyMeta {
        space_file: "s.ron".into(),
        max_evals: 8,
        seed: 1,
        parameters: names,
    });
    let g = Summary::new(m, &back).genericity.expect("genericity");
    let r = g.rectified.expect("rectified");
    assert_eq!((r.rectified, r.skin_copy, r.not_searched), (1, 1, 1));
    assert_eq!(r.skin_copy_fitted, 2);
    let ratio = r.rectified_peak_ratio.expect("ratios");
    assert_eq!(ratio.n, 2);
    assert_eq!(ratio.max, 1.0);
    assert_eq!(ratio.p50, 0.5 * (0.75 + 1.0));
}

/// The perimeter of the ellipse with semi-axes `a`, `b` by a polygon of 200 000 sides (its
/// error is below 1e-10 of the perimeter): independent of the crate's Ramanujan formula.
fn ellipse_polygon(a: f64, b: f64) -> f64 {
    let n = 200_000;
    let at = |k: usize| {
        let t = std::f64::consts::TAU * k as f64 / n as f64;
        (a * t.cos(), b * t.sin())
    };
    (0..n)
        .map(|k| {
            let (p, q) = (at(k), at(k + 1));
            (q.0 - p.0).hypot(q.1 - p.1)
        })
        .sum()
}

/// The semi-axes (mm) of a limb block's section at `z_mm`, linear between its sections.
fn semi_axes_at(sections: &[cuff_strap::scene::SectionFile], z_mm: f64) -> (f64, f64) {
    let ab = |s: &cuff_strap::scene::SectionFile| {
        s.semi_axes_mm
            .unwrap_or((s.radius_mm.unwrap_or(0.0), s.radius_mm.unwrap_or(0.0)))
    };
    let k = sections
        .windows(2)
        .position(|w| w[0].axial_mm <= z_mm && z_mm <= w[1].axial_mm)
        .expect("a section pair around z");
    let (s0, s1) = (&sections[k], &sections[k + 1]);
    let t = (z_mm - s0.axial_mm) / (s1.axial_mm - s0.axial_mm);
    let ((a0, b0), (a1, b1)) = (ab(s0), ab(s1));
    (a0 + t * (a1 - a0), b0 + t * (b1 - b0))
}

/// Every limb's girth at the stations is the one drawn (the sections are added there), to 1e-8
/// of a 200 000-gon's perimeter, and the table's girth at each cuff (a 720-gon through the skin)
/// agrees with that perimeter of the section there to 1e-4.
#[test]
fn anthropometric_limbs_have_the_drawn_girths() {
    let pop = shank_population(30);
    let design = parse_scene(&designs("h3-shank.ron"), "h3-shank.ron").expect("design");
    for i in 0..30 {
        let d = pop.draw(i);
        let DrawKind::Girths {
            axial_m, girth_m, ..
        } = &d.kind
        else {
            panic!("an anthropometric draw")
        };
        let p = pop.prepare(&design, "h3-shank.ron", &d).expect("prepared");
        let LimbFile::Limb { sections, .. } = &p.limb else {
            panic!("an analytic limb")
        };
        for (z, c) in axial_m.iter().zip(girth_m) {
            let (a, b) = semi_axes_at(sections, z * 1e3);
            let got = ellipse_polygon(a, b);
            assert!(
                (got - c * 1e3).abs() < 1e-8 * got,
                "limb {i} at {z}: {got} vs {}",
                c * 1e3
            );
        }
        if i < 3 {
            let r = cuff_population::evaluate_limb(
                &pop,
                &design,
                "h3-shank.ron",
                &d,
                Some(cuff_strap::scene::Resolution::Fast),
                None,
            );
            for (k, cuff) in p.apply(&design).cuffs.iter().enumerate() {
                let (a, b) = semi_axes_at(sections, cuff.axial_mm);
                let want = ellipse_polygon(a, b);
                let g = r.girth_mm[k].expect("a girth at the cuff");
                assert!(
                    (g - want).abs() < 1e-4 * want,
                    "limb {i} cuff {k}: {g} vs {want}"
                );
            }
        }
    }
}

/// 40 000 limbs: the group shares, the girths' means and SDs per group and their correlation,
/// within 4 standard errors. A normal truncated at ±2.5 SD has SD 0.95460 σ
/// (`√(1 − 2·2.5·φ(2.5)/(2Φ(2.5) − 1))`); the band (2.5 % for the smaller group) is narrower
/// than the truncation's 4.5 %, so drawing without it would fail.
#[test]
fn the_drawn_girths_follow_the_ansur_tables() {
    const N: usize = 40_000;
    const TRUNCATED_SD: f64 = 0.954_597_5;
    let pop = shank_population(N);
    let mut by: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for i in 0..N {
        let d = pop.draw(i);
        assert_eq!(d, pop.draw(i), "a draw is a function of its index");
        let DrawKind::Girths { girth_m, .. } = &d.kind else {
            panic!("girths")
        };
        by.entry(d.group)
            .or_default()
            .push((girth_m[0] * 1e3, girth_m[1] * 1e3));
    }
    let female = by["female"].len() as f64 / N as f64;
    assert!(
        (female - 0.327).abs() < 4.0 * (0.327f64 * 0.673 / N as f64).sqrt(),
        "female share {female}"
    );
    for (g, (ankle, calf)) in [
        ("female", ((216.0, 15.0), (373.0, 29.0))),
        ("male", ((229.0, 15.0), (392.0, 30.0))),
    ] {
        let v = &by[g];
        let n = v.len() as f64;
        let mean = |f: fn(&(f64, f64)) -> f64| v.iter().map(f).sum::<f64>() / n;
        let (ma, mc) = (mean(|p| p.0), mean(|p| p.1));
        let sd = |f: fn(&(f64, f64)) -> f64, m: f64| {
            (v.iter().map(|p| (f(p) - m).powi(2)).sum::<f64>() / n).sqrt()
        };
        let (sa, sc) = (sd(|p| p.0, ma), sd(|p| p.1, mc));
        let cov = v.iter().map(|p| (p.0 - ma) * (p.1 - mc)).sum::<f64>() / n;
        let r = cov / (sa * sc);
        for (m, s, (mu, sigma)) in [(ma, sa, ankle), (mc, sc, calf)] {
            assert!(
                (m - mu).abs() < 4.0 * sigma / n.sqrt(),
                "{g} mean {m} vs {mu}"
            );
            let want = TRUNCATED_SD * sigma;
            assert!(
                (s - want).abs() < 4.0 * want / (2.0 * n).sqrt(),
                "{g} sd {s} vs {want}"
            );
        }
        assert!(
            (r - 0.7).abs() < 4.0 * (1.0 - 0.49) / n.sqrt(),
            "{g} correlation {r}"
        );
    }
}

#[test]
fn bad_populations_name_the_field() {
    let text = designs("shank-population.ron");
    let bad = |from: &str, to: &str| {
        let raw = parse(&text.replacen(from, to, 1), "p.ron").expect("parses");
        validate(&raw, "p.ron", &BTreeMap::new())
            .expect_err("invalid")
            .to_string()
    };
    assert!(bad("share: 0.327", "share: -1.0").contains("model.groups[0].share"));
    assert!(bad(
        "Girth(axial_mm: 285.0, mean_mm: 373.0",
        "Girth(axial_mm: 0.0, mean_mm: 373.0"
    )
    .contains("increasing"));
    assert!(bad("[[1.0, 0.7], [0.7, 1.0]]", "[[1.0, 0.7]]").contains("2 × 2"));
    assert!(bad("robust_limbs: 64", "robust_limbs: 101").contains("robust_limbs"));
    assert!(bad(
        "ellipticity: (mean: 1.0, sd: 0.05)",
        "ellipticity: (mean: 1.0, sd: -0.05)"
    )
    .contains("ellipticity.sd"));
    // draws that would reach a section of ellipticity < 0.3 (1 − 2.5 × 0.4), or a girth under
    // 50 mm: at 10 SD the ankle 216 ± 54 mm reaches 216 − 540 < 0; at 4 SD the calf
    // 373 ± 29 mm (correlated 0.7 with the ankle: Σ|L| = 0.7 + √0.51) reaches 209 mm, allowed
    assert!(bad(
        "ellipticity: (mean: 1.0, sd: 0.05)",
        "ellipticity: (mean: 1.0, sd: 0.4)"
    )
    .contains("must stay ≥ 0.3"));
    let deep = text.replacen("truncate_sd: 2.5", "truncate_sd: 10.0", 1);
    let raw = parse(&deep.replacen("sd_mm: 15.0", "sd_mm: 54.0", 1), "p.ron").expect("parses");
    let e = validate(&raw, "p.ron", &BTreeMap::new()).expect_err("girth below 50 mm");
    assert!(
        e.to_string().contains("model.groups[0].girths[0].sd_mm")
            && e.to_string().contains("50 mm"),
        "{e}"
    );
    let four = text.replacen("truncate_sd: 2.5", "truncate_sd: 4.0", 1);
    let raw = parse(&four, "p.ron").expect("parses");
    validate(&raw, "p.ron", &BTreeMap::new()).expect("every girth ≥ 156 mm at 4 SD");
    let e =
        parse("Population(seed: 1, limbs: 3, model: Nope)", "p.ron").expect_err("does not parse");
    assert!(e.to_string().starts_with("p.ron:1:"), "{e}");
    // a shape model whose files were not handed over
    let shape = designs("openlimb-population.ron");
    let raw = parse(&shape, "o.ron").expect("parses");
    let e = validate(&raw, "o.ron", &BTreeMap::new()).expect_err("no data");
    assert!(
        e.to_string().contains("normalised-mean-limb-shape.stl"),
        "{e}"
    );
}
