//! A gait sequence on the soft limb (issue 23, point 3): the cuffs stay on the soft-tissue rung
//! and the foam's viscous branch acts there, in series with the tissue (the rung's foam modulus
//! the step's `k̂`, its overlap less the foam's unrecovered compression). Checked by the energy
//! ledger per cycle (the tissue's stored energy with the foam's), by the dashpots' dissipation,
//! and by the instantaneous stiffening a viscous foam gives (less travel under the same load
//! than the same foam elastic).

use cuff_foundation::{Model, SolveStatus};
use cuff_strap::gait::GaitResult;
use cuff_strap::scene::{parse_scene, validate_inputs, Resolution, Scene};
use cuff_strap::solution::Solution;
use cuff_strap::solve;

fn shipped(name: &str) -> String {
    let path = format!("{}/../../designs/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).expect("a shipped file")
}

/// `h3-shank-tissue.ron` at Fast, without load cases, curves and sensors, its foams given the
/// viscous branch of `h3-shank.ron` (EVA 0.5, 0.3 s), walking `cycles` of the shipped cycle.
fn soft_walk(cycles: usize, viscosity: bool, memory: bool) -> (Scene, Solution) {
    let text = shipped("h3-shank-tissue.ron")
        .replace(
            "foam: [(youngs_modulus_kpa: 1000.0, poisson: 0.05, thickness_mm: 5.0)]",
            "foam: [(youngs_modulus_kpa: 1000.0, poisson: 0.05, thickness_mm: 5.0, viscous: (modulus_ratio: 0.5, relaxation_s: 0.3))]",
        )
        .replace(
            "foam: [(material: \"EVA\", thickness_mm: 5.0)]",
            "foam: [(material: \"EVA\", thickness_mm: 5.0, viscous: (modulus_ratio: 0.5, relaxation_s: 0.3))]",
        );
    assert_eq!(
        text.matches("relaxation_s: 0.3").count(),
        2,
        "both foams made viscous"
    );
    let gait = format!(
        "ramp_steps: 10,\n    gait: Gait(cycle: File(\"gait/h3-cycle.csv\"), cycles: {cycles}, rate_hz: 100.0, at_cuff: \"distal\", friction_memory: {memory}, strap_slip: {memory}, viscosity: {viscosity}),"
    );
    let text = text.replacen("ramp_steps: 10,", &gait, 1);
    let mut raw = parse_scene(&text, "h3-shank-tissue.ron").expect("parses");
    raw.fidelity = Resolution::Fast;
    raw.load_cases.clear();
    raw.spring_curves = None;
    raw.sensors.clear();
    assert!(raw.gait.is_some());
    let cycle = shipped("gait/h3-cycle.csv");
    let scene = validate_inputs(&raw, "soft-walk.ron", None, Some(&cycle)).expect("valid");
    let sol = solve(&scene);
    assert!(sol.converged(), "{:?}", sol.status);
    (scene, sol)
}

fn gait(sol: &Solution) -> &GaitResult {
    let g = sol.gait.as_ref().expect("a gait result");
    assert_eq!(g.status, SolveStatus::Converged, "{:?}", g.failure);
    g
}

/// The limb's largest anterior travel from its secured pose over the sequence (m).
fn travel(g: &GaitResult) -> f64 {
    g.steps
        .iter()
        .map(|s| s.offset_m.x.abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_soft_limb_walks_with_its_foam_viscous_and_the_ledger_closes() {
    let (scene, sol) = soft_walk(2, true, true);
    assert!(
        sol.models.iter().all(|c| c.model == Model::SoftTissue),
        "{:?}",
        sol.models
    );
    let g = gait(&sol);
    assert!(
        g.notes.iter().all(|n| !n.contains("not applied")),
        "the viscous branch acts on the soft rung: {:?}",
        g.notes
    );
    assert_eq!(g.steps.len(), 2 * 450);
    assert_eq!(g.cycle_stats.len(), 2);
    for c in &g.cycle_stats {
        let e = &c.energy;
        let scale = e.work_j.abs().max(e.dissipated_j());
        assert!(
            e.imbalance_j().abs() <= 0.01 * scale,
            "cycle {}: W {} + W_c {} + W_n {} vs ΔU {} + D {} (friction {}, strap {}, viscous {})",
            c.cycle,
            e.work_j,
            e.capstan_work_j,
            e.direction_work_j,
            e.stored_j,
            e.dissipated_j(),
            e.friction_j,
            e.strap_j,
            e.viscous_j
        );
        assert!(e.viscous_j > 0.0, "the dashpots dissipate: {e:?}");
    }
    assert_eq!(scene.cuffs.len(), 2);
}

#[test]
fn a_viscous_foam_stiffens_the_soft_limb_and_its_dashpots_dissipate() {
    let (_, visc) = soft_walk(1, true, true);
    let (_, elastic) = soft_walk(1, false, true);
    let (gv, ge) = (gait(&visc), gait(&elastic));
    let (ev, ee) = (
        gv.steps.last().expect("steps").energy,
        ge.steps.last().expect("steps").energy,
    );
    assert!(ev.viscous_j > 0.0 && ee.viscous_j == 0.0, "{ev:?} {ee:?}");
    // each ledger closes to 1 % of its work (friction memory on: the ledger counts the
    // tangential slide's dissipation only when friction has a memory)
    for e in [ev, ee] {
        let scale = e.work_j.abs().max(e.dissipated_j());
        assert!(e.imbalance_j().abs() <= 0.01 * scale, "{e:?}");
    }
    // instantaneously a viscous foam is stiffer (K = M + Ĝ > M): the limb travels less, though
    // only a little, since the tissue (E 50 kPa) is far more compliant than the EVA in series
    // (E 1 MPa, 5 mm): 10.71 against 10.74 mm when measured
    let (tv, te) = (travel(gv), travel(ge));
    assert!(te > 1e-3, "the cycle moves the limb: {te} m");
    assert!(
        tv < (1.0 - 1e-3) * te,
        "viscous {tv} m against elastic {te} m"
    );
}
