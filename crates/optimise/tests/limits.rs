//! The optional injury and comfort objectives and limits of a design space (issue 24, item 3;
//! `docs/limits.md`): validation naming the field, the sweep CSV's columns only when asked for,
//! and the deep-tissue measures, constraints and weight on the soft shank.

use cuff_optimise::config::{parse, validate};
use cuff_optimise::objective::{evaluate, kpa, score, INFEASIBLE_OFFSET};
use cuff_optimise::{optimise, DesignSpace, OptimiseError, OptimiseOptions};
use std::path::{Path, PathBuf};

fn designs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs")
}

/// A space over `base` (a shipped scene) with one strap-tension parameter and `extra` fields.
fn space(base: &str, extra: &str) -> Result<DesignSpace, OptimiseError> {
    let base_path = designs().join(base);
    let text = format!(
        "DesignSpace(base: {base_path:?}, fidelity: Fast, ramp_steps: 3, parameters: \
         [StrapTension(cuff: \"distal\", lower_n: 20.0, upper_n: 60.0)], {extra})"
    );
    let raw = parse(&text, "limits-space.ron")?;
    let base_text = std::fs::read_to_string(&base_path).expect("base scene");
    validate(&raw, "limits-space.ron", &base_text, base_path)
}

fn field_of(e: OptimiseError) -> String {
    match e {
        OptimiseError::Invalid { field, .. } => field,
        other => panic!("not an Invalid error: {other}"),
    }
}

#[test]
fn limits_out_of_range_or_without_soft_tissue_are_errors_naming_the_field() {
    let cases = [
        (
            "h3-shank.ron",
            "constraints: Constraints(min_dti_margin_kpa: 0.0)",
            "constraints.min_dti_margin_kpa",
        ),
        (
            "h3-shank.ron",
            "constraints: Constraints(max_tissue_strain: 0.3)",
            "constraints.max_tissue_strain",
        ),
        (
            "h3-shank.ron",
            "constraints: Constraints(max_bone_pressure_kpa: 20.0)",
            "constraints.max_bone_pressure_kpa",
        ),
        (
            "h3-shank.ron",
            "objective: Objective(bone_pressure_weight: 1.0)",
            "objective.bone_pressure_weight",
        ),
        (
            "h3-shank-tissue.ron",
            "constraints: Constraints(max_tissue_strain: 1.5)",
            "constraints.max_tissue_strain",
        ),
        (
            "h3-shank-tissue.ron",
            "constraints: Constraints(min_dti_margin_kpa: 40.0)",
            "constraints.min_dti_margin_kpa",
        ),
        (
            "h3-shank-tissue.ron",
            "constraints: Constraints(max_bone_pressure_kpa: -1.0)",
            "constraints.max_bone_pressure_kpa",
        ),
        (
            "h3-shank.ron",
            "constraints: Constraints(max_area_above_discomfort_pct: 150.0)",
            "constraints.max_area_above_discomfort_pct",
        ),
        (
            "h3-shank.ron",
            "constraints: Constraints(max_peak_to_mean: 0.5)",
            "constraints.max_peak_to_mean",
        ),
        (
            "h3-shank.ron",
            "objective: Objective(p95_weight: -1.0)",
            "objective.p95_weight",
        ),
        (
            "h3-shank.ron",
            "objective: Objective(peak_weight: 0.0, p95_weight: 0.0)",
            "objective.peak_weight",
        ),
        (
            "h3-shank.ron",
            "objective: Objective(peak_to_mean_weight: 101.0)",
            "objective.peak_to_mean_weight",
        ),
    ];
    for (base, extra, field) in cases {
        let e = space(base, extra).expect_err(extra);
        assert_eq!(field_of(e), field, "{base}: {extra}");
    }
    // a P95 objective alone is an objective; the skin-only limit needs no soft tissue
    let ok = space(
        "h3-shank.ron",
        "objective: Objective(peak_weight: 0.0, p95_weight: 1.0), \
         constraints: Constraints(max_area_above_discomfort_pct: 0.0)",
    )
    .expect("valid");
    assert_eq!(ok.objective.p95_weight, 1.0);
    assert_eq!(
        ok.constraints.limits.max_area_above_discomfort_fraction,
        Some(0.0)
    );
}

#[test]
fn sweep_csv_gains_the_limit_columns_only_when_the_space_reads_them() {
    let plain = space("h3-shank.ron", "").expect("valid");
    let h = cuff_optimise::sweep::header(&plain);
    assert!(h.ends_with(",separations,slips"), "{h}");
    let with = space(
        "h3-shank.ron",
        "constraints: Constraints(max_area_above_discomfort_pct: 50.0)",
    )
    .expect("valid");
    let h = cuff_optimise::sweep::header(&with);
    let per_cuff = |c: &str| {
        format!("{c}.secured_peak_kpa,{c}.peak_to_mean,{c}.bone_pressure_kpa,{c}.tissue_strain")
    };
    let want = format!(
        ",slips,worst_p95_pressure_kpa,max_area_above_discomfort_pct,max_bone_pressure_kpa,\
         max_tissue_strain,min_dti_margin_kpa,max_trim_line_pressure_kpa,{},{}",
        per_cuff("distal"),
        per_cuff("proximal")
    );
    assert!(h.ends_with(&want), "{h}");
    // a rigid limb: the deep-tissue columns are empty, the skin ones filled; per cuff, its own
    // secured peak and peak over mean, whose largest are the whole design's
    let m = evaluate(&with.search_base(), "base", None);
    let row = cuff_optimise::sweep::row(&with, 0, &with.base_point(), &m);
    let cells: Vec<&str> = row.split(',').collect();
    assert_eq!(cells.len(), h.split(',').count());
    let tail = &cells[cells.len() - 12..];
    assert_eq!(&tail[..3], &["", "", ""], "{row}");
    let num = |s: &str| s.parse::<f64>().expect("a number");
    assert!(
        (num(tail[3]) - m.max_trim_line_pressure_pa / 1e3).abs() < 1e-6,
        "{row}"
    );
    let tail = &tail[1..];
    for c in [&tail[3..7], &tail[7..]] {
        assert!(
            num(c[0]) > 0.0 && num(c[1]) >= 1.0 && c[2].is_empty() && c[3].is_empty(),
            "{row}"
        );
    }
    let peak = num(tail[3]).max(num(tail[7]));
    assert!(
        (peak - m.secured_peak_pressure_pa / 1e3).abs() < 1e-6,
        "{peak}"
    );
    let ptm = num(tail[4]).max(num(tail[8]));
    assert!((ptm - m.max_peak_to_mean).abs() < 1e-6, "{ptm}");
    assert!(m.worst_p95_pressure_pa > 0.0 && m.worst_p95_pressure_pa <= m.worst_peak_pressure_pa);
    assert!(m.max_bone_pressure_pa.is_none());
}

#[test]
fn deep_tissue_constraints_and_weight_on_the_soft_shank() {
    let loose = space(
        "h3-shank-tissue.ron",
        "objective: Objective(peak_weight: 0.0, bone_pressure_weight: 1.0), \
         constraints: Constraints(max_peak_pressure_kpa: 1000.0, max_displacement_mm: 50.0, \
         max_bone_pressure_kpa: 100.0, \
         min_dti_margin_kpa: 0.0, max_tissue_strain: 0.9), max_evals: 6, solver: NelderMead",
    )
    .expect("valid");
    let m = evaluate(&loose.search_base(), "base", None);
    let bone = m
        .max_bone_pressure_pa
        .expect("the soft-tissue rung gives a bone pressure");
    let margin = m.min_dti_margin_pa.expect("and its margin");
    let strain = m.max_tissue_strain.expect("and the strain");
    // the margin at the default 1 h wear is the 32 kPa threshold less the bone's pressure
    assert!((margin - (cuff_foundation::limits::dti_threshold_pa(3600.0) - bone)).abs() < 1e-6);
    assert!(
        margin > 0.0 && strain > 0.0 && strain < 0.9,
        "{margin} {strain}"
    );
    assert!(loose.constraints.met(&m), "{m:?}");
    // the feasible score is the bone pressure in kPa (w_B = 1, every other weight 0)
    let w = loose.objective.weights();
    assert!((score(&m, &loose.constraints, w) - kpa(bone)).abs() < 1e-12);
    // a bone limit below it: infeasible by B / L − 1
    let mut tight = loose.constraints.clone();
    tight.limits.max_bone_pressure_pa = Some(0.5 * bone);
    assert!(!tight.met(&m));
    assert!((score(&m, &tight, w) - (INFEASIBLE_OFFSET + 1.0)).abs() < 1e-9);
    // a margin limit above the margin: infeasible by the kPa it is short, over the limit
    let mut tight = loose.constraints.clone();
    tight.limits.min_dti_margin_pa = Some(margin + 2e3);
    let v = score(&m, &tight, w) - INFEASIBLE_OFFSET;
    assert!((v - 2e3 / (margin + 2e3)).abs() < 1e-9, "{v}");
    // a short search under the weight: its best design is feasible, scored by its bone pressure,
    // and no worse than the base
    let r = optimise(&loose, &OptimiseOptions::default()).expect("runs");
    assert!(r.best_feasible);
    let best_bone = r.best.max_bone_pressure_pa.expect("bone pressure");
    assert!((r.best_score - kpa(best_bone)).abs() < 1e-12);
    assert!(best_bone <= bone, "{best_bone} > {bone}");
}

/// A space over `h3-shank.ron` with `objective` and loose constraints, its base scene solved
/// directly (`cuff_strap::solve`, independent of the optimiser's reductions) and evaluated.
fn loose_h3_shank(objective: &str) -> (DesignSpace, cuff_strap::Solution, cuff_optimise::Metrics) {
    let u = space(
        "h3-shank.ron",
        &format!(
            "objective: {objective}, constraints: Constraints(max_peak_pressure_kpa: 1000.0, \
             max_displacement_mm: 50.0, allow_separation: true, allow_slip: true)"
        ),
    )
    .expect("valid");
    let raw = u.search_base();
    let scene = cuff_strap::scene::validate_with(&raw, "base", None).expect("valid");
    let sol = cuff_strap::solve(&scene);
    let m = evaluate(&raw, "base", None);
    (u, sol, m)
}

/// `max_trim_line_pressure_kpa`: `T`, the largest secured pressure on any cuff's outer ring of
/// cells, read off the solve by hand (the first and last cell of every row and every cell of
/// the first and last rows), and the violation it adds with a 0 kPa limit is `T` per kPa.
#[test]
fn the_trim_line_limit_reads_the_outer_ring_of_cells() {
    let (_, sol, m) = loose_h3_shank("Objective(peak_weight: 1.0)");
    let by_hand = sol
        .cuffs
        .iter()
        .flat_map(|c| {
            let (na, nz) = (c.grid.n_arc, c.grid.n_axial);
            (0..na * nz)
                .filter(move |k| {
                    let (i, j) = (k % na, k / na);
                    i == 0 || j == 0 || i == na - 1 || j == nz - 1
                })
                .map(|k| c.pressures_pa[k])
        })
        .fold(0.0, f64::max);
    assert!(by_hand > 0.0, "the H3-like cuffs' ends bear");
    assert_eq!(m.max_trim_line_pressure_pa, by_hand);
    let limited = space(
        "h3-shank.ron",
        "constraints: Constraints(max_peak_pressure_kpa: 1000.0, max_displacement_mm: 50.0, \
         allow_separation: true, allow_slip: true, max_trim_line_pressure_kpa: 0.0)",
    )
    .expect("valid");
    assert!((limited.constraints.violation(&m) - by_hand / 1e3).abs() < 1e-9);
    let e = space(
        "h3-shank.ron",
        "constraints: Constraints(max_trim_line_pressure_kpa: -1.0)",
    )
    .expect_err("negative");
    assert_eq!(field_of(e), "constraints.max_trim_line_pressure_kpa");
}

/// `w_U`: the least uniform cuff's secured peak over its own mean active pressure, read off the
/// solve independently of `limits`' fold, is the whole score when it is the only weight, and
/// adds to the peak's when both are set.
#[test]
fn the_uniformity_weight_scores_the_least_uniform_cuffs_peak_over_its_mean() {
    let (u, sol, m) = loose_h3_shank("Objective(peak_weight: 0.0, peak_to_mean_weight: 1.0)");
    let by_hand = sol
        .cuffs
        .iter()
        .map(|c| c.metrics.peak_pa / c.metrics.mean_active_pa)
        .fold(0.0, f64::max);
    assert!(by_hand > 1.0, "a peak is above its mean: {by_hand}");
    let w = u.objective.weights();
    assert!(u.constraints.met(&m), "{m:?}");
    assert!(
        (score(&m, &u.constraints, w) - by_hand).abs() < 1e-12,
        "{m:?}"
    );
    let both = space(
        "h3-shank.ron",
        "objective: Objective(peak_weight: 1.0, peak_to_mean_weight: 10.0), \
         constraints: Constraints(max_peak_pressure_kpa: 1000.0, max_displacement_mm: 50.0, \
         allow_separation: true, allow_slip: true)",
    )
    .expect("valid");
    let s = score(&m, &both.constraints, both.objective.weights());
    assert!(
        (s - (kpa(m.worst_peak_pressure_pa) + 10.0 * by_hand)).abs() < 1e-9,
        "{s}"
    );
}

/// `deep_tissue_below_base`: the reference is the base design's own evaluation at the search's
/// fidelity, per cuff; the base meets it exactly; a tighter distal strap loads the bone and the
/// tissue more and adds `Σ_i (x_i / x_i⁰ − 1)⁺` over both measures, computed here by hand; a
/// rigid base is refused naming the field.
#[test]
fn no_deeper_than_the_base_compares_each_cuff_with_the_base_design() {
    let loose = "max_peak_pressure_kpa: 1000.0, max_displacement_mm: 50.0, \
                 allow_separation: true, allow_slip: true";
    let s = space(
        "h3-shank-tissue.ron",
        &format!("constraints: Constraints({loose}, deep_tissue_below_base: true)"),
    )
    .expect("valid");
    let reference = s.constraints.limits.below_base.clone().expect("measured");
    let m0 = evaluate(&s.search_base(), "base", None);
    assert_eq!(m0.per_cuff, reference);
    assert!(reference.bone_pressure_pa.iter().all(Option::is_some));
    assert_eq!(s.constraints.violation(&m0), 0.0);
    // the strap at 60 N instead of the base's tension
    let m1 = evaluate(&s.search_design(&[1.0]), "design", None);
    let mut without = s.constraints.clone();
    without.limits.below_base = None;
    let added = s.constraints.violation(&m1) - without.violation(&m1);
    let ratio = |a: &[Option<f64>], b: &[Option<f64>]| -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, b)| (x.expect("on the rung") / b.expect("on the rung") - 1.0).max(0.0))
            .sum()
    };
    let d = &m1.per_cuff;
    let by_hand = ratio(&d.bone_pressure_pa, &reference.bone_pressure_pa)
        + ratio(&d.tissue_strain, &reference.tissue_strain);
    assert!(
        by_hand > 0.0,
        "a tighter strap loads the bone more: {d:?} vs {reference:?}"
    );
    assert!((added - by_hand).abs() < 1e-12, "{added} vs {by_hand}");
    assert!(!s.constraints.met(&m1));
    let e = space(
        "h3-shank.ron",
        "constraints: Constraints(deep_tissue_below_base: true)",
    )
    .expect_err("a rigid limb has no deep tissue");
    assert_eq!(field_of(e), "constraints.deep_tissue_below_base");
}

/// `rerank_constraints: Constraints(deep_tissue_below_base: true)`: the re-ranking's reference is
/// the base design solved at the base scene's own fidelity (Balanced here), not the search's
/// (Fast), and the search's constraints stay without one.
#[test]
fn the_re_ranking_measures_no_deeper_than_the_base_at_the_base_fidelity() {
    let s = space(
        "h3-shank-tissue.ron",
        "rerank_best: 2, rerank_constraints: Constraints(deep_tissue_below_base: true)",
    )
    .expect("valid");
    assert!(s.constraints.limits.below_base.is_none());
    let reference = s
        .reported_constraints()
        .limits
        .below_base
        .clone()
        .expect("measured");
    assert_eq!(
        reference,
        evaluate(&s.confirm_base(), "base", None).per_cuff
    );
    let at_search = evaluate(&s.search_base(), "base", None).per_cuff;
    assert_ne!(
        reference.tissue_strain, at_search.tissue_strain,
        "two fidelities, two references"
    );
}

/// `w_S`: the sum over cuffs of each cuff's secured peak, read off the solve, is the whole score
/// when it is the only weight.
#[test]
fn the_secured_peak_sum_weight_scores_every_cuffs_own_peak() {
    let (u, sol, m) = loose_h3_shank("Objective(peak_weight: 0.0, secured_peak_sum_weight: 1.0)");
    assert_eq!(sol.cuffs.len(), 2);
    let by_hand: f64 = sol.cuffs.iter().map(|c| kpa(c.metrics.peak_pa)).sum();
    assert!(
        kpa(m.secured_peak_pressure_pa) < by_hand,
        "two cuffs, two peaks"
    );
    let got = score(&m, &u.constraints, u.objective.weights());
    assert!((got - by_hand).abs() < 1e-9, "{got} vs {by_hand}");
    let e = space(
        "h3-shank.ron",
        "objective: Objective(secured_peak_sum_weight: -1.0)",
    )
    .expect_err("negative");
    assert_eq!(field_of(e), "objective.secured_peak_sum_weight");
}
