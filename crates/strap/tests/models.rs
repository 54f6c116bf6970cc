//! The foundation ladder inside the scene solve: every rung on the shipped scenes converges and
//! balances; `Auto` applies its validity rules and says why.

use cuff_foundation::Model;
use cuff_foundation::SolveStatus;
use cuff_geometry::math::Vec6;
use cuff_strap::equilibrium::MOMENT_ARM_M;
use cuff_strap::scene::{parse_scene, validate, Resolution, Scene};
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve;
use std::path::Path;

fn shipped(name: &str, model: Model) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../designs")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("shipped scene");
    let mut raw = parse_scene(&text, name).expect("parses");
    raw.fidelity = Resolution::Fast;
    raw.load_cases.clear();
    raw.spring_curves = None;
    raw.gait = None;
    raw.model = Some(model);
    validate(&raw, name).expect("valid")
}

/// Max relative imbalance of the free generalised forces (cells recomputed from the map).
fn imbalance(sc: &Scene, sol: &Solution) -> f64 {
    let mut total = Vec6::zeros();
    for c in &sol.cuffs {
        for (cell, p) in c.grid.cells.iter().zip(&c.pressures_pa) {
            let f = cell.normal * (p * cell.area_m2);
            let m = cell.centre.cross(&f);
            total += Vec6::new(f.x, f.y, f.z, m.x, m.y, m.z);
        }
    }
    for s in &sol.straps {
        total += s.wrench;
    }
    let scale: f64 = sol.straps.iter().map(|s| s.force_n.norm()).sum();
    (0..6)
        .filter(|&i| sc.free[i])
        .map(|i| total[i].abs() / if i >= 3 { MOMENT_ARM_M } else { 1.0 } / scale)
        .fold(0.0, f64::max)
}

#[test]
fn shipped_scenes_run_with_every_model_and_still_balance() {
    for file in ["h3-shank.ron", "custom-shank.ron"] {
        let mut peaks = Vec::new();
        for model in [
            Model::Winkler,
            Model::Pasternak,
            Model::LayeredElastic,
            Model::HalfSpace,
        ] {
            let sc = shipped(file, model);
            let sol = solve(&sc);
            assert_eq!(
                sol.status,
                SolveStatus::Converged,
                "{file} {model:?}: {:?}",
                sol.contact_failure
            );
            let name = format!("{model:?}");
            assert!(
                sol.models.iter().all(|c| format!("{:?}", c.model) == name),
                "{file}: {:?}",
                sol.models
            );
            let worst = imbalance(&sc, &sol);
            assert!(
                worst < 1e-6,
                "{file} {model:?}: relative imbalance {worst:e}"
            );
            assert!(sol
                .cuffs
                .iter()
                .all(|c| c.pressures_pa.iter().all(|p| p.is_finite() && *p >= 0.0)));
            peaks.push((model, sol.cuffs[0].metrics.peak_pa));
        }
        eprintln!("{file}: distal peak by model {peaks:?}");
    }
}

#[test]
fn auto_keeps_winkler_where_the_contact_runs_onto_the_free_edge_and_says_so() {
    let sc = shipped("h3-shank.ron", Model::Auto);
    let sol = solve(&sc);
    for c in &sol.models {
        let (m, why) = (c.model, c.to_string());
        assert_eq!(m, Model::Winkler);
        assert!(why.contains("free edge"), "{why}");
    }
}

#[test]
fn auto_refines_a_contact_inside_the_pad_at_reference_fidelity() {
    // a limb that bulges under the cuff: the contact is a patch well inside the foam
    let text = r#"Scene(
        limb: Limb(length_mm: 300.0, sections: [(axial_mm: 100.0, radius_mm: 47.0), (axial_mm: 150.0, radius_mm: 50.0), (axial_mm: 200.0, radius_mm: 47.0)]),
        cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 60.0, shell_radius_mm: 65.0, wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                     foam: [(youngs_modulus_kpa: 800.0, poisson: 0.3, thickness_mm: 3.0)])],
        straps: [Strap(cuff: "c", width_mm: 30.0, tension_n: 20.0)],
        fidelity: Reference,
    )"#;
    let sc = Scene::from_str_named(text, "bulge.ron").expect("valid");
    let sol = solve(&sc);
    assert_eq!(
        sol.status,
        SolveStatus::Converged,
        "{:?}",
        sol.contact_failure
    );
    let (m, why) = (sol.models[0].model, sol.models[0].to_string());
    assert_ne!(m, Model::Winkler, "{why}");
    assert!(why.contains("mm wide"), "{why}");
    assert!(imbalance(&sc, &sol) < 1e-6);
}

fn nonlinear_scene(law: &str, tension: f64, tissue: &str) -> String {
    format!(
        r#"Scene(
            limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]{tissue}),
            cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 64.0, wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                         foam: [(youngs_modulus_kpa: 300.0, poisson: 0.1, thickness_mm: 4.0{law})])],
            straps: [Strap(cuff: "c", width_mm: 30.0, tension_n: {tension})],
            fidelity: Fast,
        )"#
    )
}

#[test]
fn densifying_foam_stiffens_and_never_compresses_past_its_limit() {
    // At low tension the densifying foam behaves like the linear one; at high tension it carries
    // the same strap load on a smaller compression, below its densification strain.
    for tension in [2.0, 300.0] {
        let lin = solve(
            &Scene::from_str_named(&nonlinear_scene("", tension, ""), "lin.ron").expect("valid"),
        );
        let den = solve(
            &Scene::from_str_named(
                &nonlinear_scene(", law: Densifying(densification_strain: 0.6)", tension, ""),
                "den.ron",
            )
            .expect("valid"),
        );
        assert!(lin.converged() && den.converged());
        let (sl, sd) = (lin.cuffs[0].max_strain, den.cuffs[0].max_strain);
        assert!(sd < 0.6, "strain {sd} past densification");
        if tension < 10.0 {
            assert!(
                (sd - sl).abs() < 0.05 * sl,
                "small strains agree: {sd} vs {sl}"
            );
        } else {
            assert!(sd < 0.9 * sl, "densification must stiffen: {sd} vs {sl}");
            assert!(
                den.cuffs[0].metrics.peak_pa > lin.cuffs[0].metrics.peak_pa,
                "a stiffer, narrower contact peaks higher"
            );
        }
        // forces still balance
        let f: f64 = den.cuffs[0].metrics.force_n.norm();
        let s: f64 = den.straps[0].force_n.norm();
        assert!((f - s).abs() < 1e-6 * s, "{f} vs {s}");
    }
}

#[test]
fn stiffening_tissue_in_series_compresses_less_and_a_linear_table_is_linear() {
    let tissue = r#", tissue: (youngs_modulus_kpa: 30.0, poisson: 0.45, thickness_mm: 10.0, law: ExponentialTissue(stiffening: 6.0))"#;
    let lin_t = tissue.replace(", law: ExponentialTissue(stiffening: 6.0)", "");
    let a =
        solve(&Scene::from_str_named(&nonlinear_scene("", 40.0, &lin_t), "a.ron").expect("valid"));
    let b =
        solve(&Scene::from_str_named(&nonlinear_scene("", 40.0, tissue), "b.ron").expect("valid"));
    assert!(a.converged() && b.converged());
    // the stiffening tissue compresses less under the same strap load
    assert!(b.cuffs[0].max_overlap_m < a.cuffs[0].max_overlap_m);
    // and a table law equal to the linear law reproduces the linear result
    let m = 300.0e3 * 0.9 / (1.1 * 0.8) / 1e3; // constrained modulus in kPa
    let table = format!(
        ", law: Table(strain: [0.5, 1.0], stress_kpa: [{}, {}])",
        0.5 * m,
        m
    ); // through (0, 0)
    let t =
        solve(&Scene::from_str_named(&nonlinear_scene(&table, 40.0, ""), "t.ron").expect("valid"));
    let l = solve(&Scene::from_str_named(&nonlinear_scene("", 40.0, ""), "l.ron").expect("valid"));
    assert!(
        (t.cuffs[0].metrics.peak_pa - l.cuffs[0].metrics.peak_pa).abs()
            < 1e-6 * l.cuffs[0].metrics.peak_pa
    );
}

#[test]
fn nonlinear_layers_on_an_elastic_rung_are_refused_with_the_field() {
    let text = nonlinear_scene(", law: Densifying(densification_strain: 0.6)", 40.0, "")
        .replace("fidelity: Fast,", "fidelity: Fast, model: Pasternak,");
    let err = Scene::from_str_named(&text, "bad.ron").expect_err("refused");
    assert_eq!(err.field(), Some("cuffs[0].model"), "{err}");
    let bad = nonlinear_scene(", law: Densifying(densification_strain: 1.5)", 40.0, "");
    let err = Scene::from_str_named(&bad, "bad.ron").expect_err("refused");
    assert_eq!(err.field(), Some("cuffs[0].foam[0].law"), "{err}");
}

#[test]
fn grids_from_one_cell_to_a_million_give_finite_answers() {
    for (arc, axial) in [(1usize, 1usize), (3, 2), (1000, 1000)] {
        for model in ["Winkler", "Pasternak", "LayeredElastic"] {
            if arc * axial > 100_000 && model != "Winkler" {
                continue; // the elastic rungs at 10⁶ cells are a benchmark (cuff bench), not a test
            }
            let text = format!(
                r#"Scene(
                    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
                    cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0, wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                                 foam: [(material: "EVA", thickness_mm: 5.0)])],
                    straps: [Strap(cuff: "c", width_mm: 30.0, tension_n: 39.2)],
                    fidelity: Cells(arc: {arc}, axial: {axial}),
                    model: {model},
                    ramp_steps: 2,
                )"#
            );
            let sc = Scene::from_str_named(&text, "grid.ron").expect("valid");
            let sol = solve(&sc);
            assert!(
                sol.cuffs[0]
                    .pressures_pa
                    .iter()
                    .all(|p| p.is_finite() && *p >= 0.0),
                "{arc}x{axial} {model}"
            );
            assert!(
                sol.pose.q.iter().all(|v| v.is_finite()),
                "{arc}x{axial} {model}"
            );
            if sol.status == SolveStatus::Converged {
                assert!(imbalance(&sc, &sol) < 1e-6, "{arc}x{axial} {model}");
            }
        }
    }
}
