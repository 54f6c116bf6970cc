//! The soft-tissue rung in the strap's pipeline (issue 14): `Auto` picks it on a limb with
//! tissue over bone thicker than the foam, and says so with the numbers; never on a limb
//! without bones; and the secured soft limb balances its straps and sinks deeper than the
//! rigid one.

use cuff_foundation::stack::Stack;
use cuff_foundation::Model;
use cuff_geometry::math::Vec6;
use cuff_strap::equilibrium::MOMENT_ARM_M;
use cuff_strap::scene::Scene;
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve;

const TISSUE_DESIGN: &str = include_str!("../../../designs/h3-shank-tissue.ron");
const RIGID_DESIGN: &str = include_str!("../../../designs/h3-shank.ron");

/// `text` at fidelity Fast, its load cases and spring curves dropped (the securing-in is what
/// these tests look at).
fn securing_only(text: &str) -> String {
    let mut t = text.replace("fidelity: Balanced", "fidelity: Fast");
    let start = t
        .find("    load_cases: [")
        .expect("the design has load cases");
    let end = start + t[start..].find("\n    ],").expect("their end") + "\n    ],".len();
    t.replace_range(start..end, "");
    let curves = "    spring_curves: SpringCurves(points: 81),";
    assert!(t.contains(curves), "the design's spring curves");
    t.replace(curves, "")
}

fn scene(text: &str, name: &str) -> Scene {
    Scene::from_str_static(text, name).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The shipped tissue design, secured at Fast.
fn tissue_scene() -> Scene {
    let s = scene(&securing_only(TISSUE_DESIGN), "h3-shank-tissue.ron");
    assert!(s.soft_tissue.is_some() && s.load_cases.is_empty() && s.spring_curves.is_none());
    s
}

/// The number written before `unit` in `text`, searching back from the first `unit`.
fn number_before(text: &str, unit: &str) -> f64 {
    let at = text
        .find(unit)
        .unwrap_or_else(|| panic!("no {unit:?} in {text:?}"));
    let head = text[..at].trim_end();
    let start = head
        .rfind(|c: char| !(c.is_ascii_digit() || c == '.'))
        .map_or(0, |i| i + 1);
    head[start..]
        .parse()
        .unwrap_or_else(|e| panic!("{:?} in {text:?}: {e}", &head[start..]))
}

/// How far the thinnest tissue `Auto` quotes may lie from the thinnest under the secured cells
/// \[mm\]: the rule measures at the pose it is chosen at (first contact, before the ramp) and
/// quotes one decimal; the limb then moves by a few mm.
const QUOTED_THICKNESS_TOL_MM: f64 = 2.0;

#[test]
fn auto_picks_the_soft_tissue_rung_over_bone_and_names_the_tissue_and_the_foam() {
    let s = tissue_scene();
    let sol = solve(&s);
    assert!(
        sol.converged(),
        "{:?} {:?}",
        sol.status,
        sol.contact_failure
    );
    for (choice, (cuff, spec)) in sol.models.iter().zip(sol.cuffs.iter().zip(&s.cuffs)) {
        let (model, reason) = (choice.model, choice.to_string());
        let reason = reason.as_str();
        eprintln!("{}: {model:?}: {reason}", cuff.name);
        assert_eq!(model, Model::SoftTissue, "{}: {reason}", cuff.name);
        let tissue_mm = number_before(reason, "mm at its thinnest");
        let foam_mm = number_before(reason, "mm of foam");
        assert!(
            (foam_mm - spec.foam.thickness_m() * 1e3).abs() < 0.05,
            "{}: foam {foam_mm} mm quoted in {reason:?}",
            cuff.name
        );
        let under = cuff_strap::tissue::tissue_under_cells(&s, cuff, &sol.pose).expect("bones");
        let thinnest = under.iter().flatten().fold(f64::INFINITY, |m, &t| m.min(t)) * 1e3;
        eprintln!(
            "  quoted thinnest {tissue_mm} mm, under the secured cells {thinnest:.2} mm, foam {foam_mm} mm"
        );
        assert!(tissue_mm > foam_mm, "{}: {reason}", cuff.name);
        assert!(
            (tissue_mm - thinnest).abs() < QUOTED_THICKNESS_TOL_MM,
            "{}: quoted {tissue_mm} mm, {thinnest} mm under the secured cells",
            cuff.name
        );
    }
}

#[test]
fn auto_never_picks_the_soft_tissue_rung_on_a_limb_without_bones() {
    let s = scene(&securing_only(RIGID_DESIGN), "h3-shank.ron");
    assert!(s.bones.is_empty() && s.soft_tissue.is_none());
    let sol = solve(&s);
    assert!(sol.converged(), "{:?}", sol.status);
    for choice in &sol.models {
        eprintln!("h3-shank: {:?}: {choice}", choice.model);
        assert_ne!(choice.model, Model::SoftTissue, "{choice}");
    }
}

/// How an explicit `model: SoftTissue` on a limb without bones is refused: at validation
/// (naming the field), or else by the solve (a status with the reason, not a panic).
#[test]
fn an_explicit_soft_tissue_model_without_bones_is_refused_clearly() {
    let text = securing_only(RIGID_DESIGN).replacen("Scene(", "Scene(\n    model: SoftTissue,", 1);
    match Scene::from_str_static(&text, "h3-shank.ron") {
        Err(e) => {
            eprintln!("refused at validation: {e}");
            let message = e.to_string();
            assert!(
                message.contains("bone") || message.contains("tissue"),
                "{message}"
            );
        }
        Ok(s) => {
            assert!(s.cuffs.iter().all(|c| c.model == Model::SoftTissue));
            let sol = solve(&s);
            let failure = sol
                .contact_failure
                .as_ref()
                .map(ToString::to_string)
                .unwrap_or_default();
            eprintln!(
                "accepted at validation; the solve ends {:?}: {failure}",
                sol.status
            );
            assert!(!sol.converged(), "a boneless limb solved on SoftTissue");
            assert!(
                failure.contains("bones") && failure.contains("tissue"),
                "the failure does not say what is missing: {failure:?}"
            );
        }
    }
}

/// The free-motion residual of the contact and strap wrenches, relative to the straps' force
/// (moments over [`MOMENT_ARM_M`]): Σ over cells `n p A` and its moment, plus the straps'.
fn imbalance(sol: &Solution) -> (f64, f64) {
    let mut total = Vec6::zeros();
    for c in &sol.cuffs {
        for (cell, p) in c.grid.cells.iter().zip(&c.pressures_pa) {
            let f = cell.normal * (p * cell.area_m2);
            let m = cell.centre.cross(&f);
            total += Vec6::new(f.x, f.y, f.z, m.x, m.y, m.z);
        }
    }
    let scale: f64 = sol.straps.iter().map(|s| s.force_n.norm()).sum();
    for s in &sol.straps {
        total += s.wrench;
    }
    let force = total[0].abs().max(total[1].abs()) / scale;
    let moment = total[3].abs().max(total[4].abs()) / (scale * MOMENT_ARM_M);
    (force, moment)
}

/// The secured state's force balance: the equilibrium solve stops at a relative residual of
/// 1e-9 on the ladder rungs (`LADDER_RESIDUAL_REL_TOL`); the cells' wrench recomputed here
/// from the pressures adds rounding only, so 1e-6 (the rigid-limb tests' bound) is ample.
const BALANCE_BOUND: f64 = 1e-6;

#[test]
fn the_secured_soft_limb_balances_its_straps_and_sinks_deeper_than_the_rigid_one() {
    let soft = tissue_scene();
    let text = securing_only(TISSUE_DESIGN);
    let tissue_line = "        tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45),";
    assert!(text.contains(tissue_line), "the design's tissue block");
    let rigid = scene(&text.replace(tissue_line, ""), "h3-shank-tissue.ron");
    assert!(rigid.soft_tissue.is_none() && rigid.tissue.is_none());
    let (s_sol, r_sol) = (solve(&soft), solve(&rigid));
    for (name, sol) in [("soft", &s_sol), ("rigid", &r_sol)] {
        assert!(
            sol.converged() && sol.straps.len() == 2,
            "{name}: {:?} {:?}",
            sol.status,
            sol.contact_failure
        );
        let (force, moment) = imbalance(sol);
        let d = sol.displacement_m();
        eprintln!(
            "{name}: models {:?}, displacement from first contact ({:.3}, {:.3}, {:.3}) mm, |d| {:.3} mm, residual {:.2e} N, imbalance force {force:.1e} moment {moment:.1e}, peak {:.2} / {:.2} kPa",
            sol.models.iter().map(|m| m.model).collect::<Vec<_>>(),
            d.x * 1e3,
            d.y * 1e3,
            d.z * 1e3,
            d.norm() * 1e3,
            sol.residual_n,
            sol.cuffs[0].metrics.peak_pa * 1e-3,
            sol.cuffs[1].metrics.peak_pa * 1e-3,
        );
        assert!(
            force < BALANCE_BOUND && moment < BALANCE_BOUND,
            "{name}: force {force:e}, moment {moment:e}"
        );
    }
    assert!(s_sol.models.iter().all(|m| m.model == Model::SoftTissue));
    assert!(r_sol.models.iter().all(|m| m.model != Model::SoftTissue));
    let (ds, dr) = (s_sol.displacement_m().norm(), r_sol.displacement_m().norm());
    assert!(
        ds > dr,
        "the soft limb sinks {ds} m, the rigid one {dr} m: tissue should add travel"
    );
}
