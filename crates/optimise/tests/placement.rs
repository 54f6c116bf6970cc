//! `Axial`: a design-space parameter moving a cuff along the limb (its `axial_mm`, where the cuff
//! bears). Its column, how a unit point lands in the scene and the base reads back, the cuff's
//! straps and load cases following it, and the bounds refused naming the field: off the limb,
//! and two cuffs that could overlap.

use cuff_optimise::config::{parse, validate};
use cuff_optimise::objective::{evaluate, EvalStatus};
use cuff_optimise::{DesignSpace, OptimiseError};
use std::path::PathBuf;

/// A 300 mm analytic shank of radius 50 mm, bare (rigid), with two arc cuffs at 100 and 220 mm.
const BASE: &str = r#"Scene(
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [
        Cuff(name: "distal", axial_mm: 100.0, width_mm: 40.0, shell_radius_mm: 56.0,
             wrap_angle_deg: 120.0, facing_angle_deg: 0.0, foam: [(material: "EVA", thickness_mm: 5.0)]),
        Cuff(name: "proximal", axial_mm: 220.0, width_mm: 40.0, shell_radius_mm: 56.0,
             wrap_angle_deg: 120.0, facing_angle_deg: 0.0, foam: [(material: "EVA", thickness_mm: 5.0)]),
    ],
    straps: [Strap(cuff: "distal", width_mm: 40.0, tension_n: 39.2),
             Strap(cuff: "proximal", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
    ramp_steps: 3,
    load_cases: [LoadCase(name: "swing", force_n: (30.0, 0.0, 0.0), at_cuff: "distal")],
)"#;

fn space(params: &str) -> Result<DesignSpace, OptimiseError> {
    let text = format!("DesignSpace(base: \"base.ron\", parameters: [{params}])");
    let raw = parse(&text, "space.ron")?;
    validate(&raw, "space.ron", BASE, PathBuf::from("base.ron"))
}

const PARAMS: &str = r#"
    Axial(cuff: "distal", lower_mm: 60.0, upper_mm: 110.0),
    Width(cuff: "distal", lower_mm: 30.0, upper_mm: 60.0),
    Axial(cuff: "proximal", lower_mm: 200.0, upper_mm: 250.0),
"#;

#[test]
fn axial_moves_the_cuff_and_reads_the_base_back() {
    let s = space(PARAMS).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = s.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["distal.axial_mm", "distal.width_mm", "proximal.axial_mm"]
    );
    // base 100 of [60, 110] = 0.8; width 40 of [30, 60] = 1/3; 220 of [200, 250] = 0.4
    let base = s.base_point();
    for (b, e) in base.iter().zip([0.8, 1.0 / 3.0, 0.4]) {
        assert!((b - e).abs() < 1e-12, "{base:?}");
    }
    let d = s.design(&[0.0, 1.0, 1.0]);
    assert_eq!((d.cuffs[0].axial_mm, d.cuffs[0].width_mm), (60.0, 60.0));
    assert_eq!(d.cuffs[1].axial_mm, 250.0);
    // the moved scene is valid and solves; its straps and load case follow their cuff by name
    let m = evaluate(&d, "design.ron", None);
    assert_eq!(m.status, EvalStatus::Solved, "{:?}", m.status);
    assert!(m.worst_peak_pressure_pa > 0.0 && m.worst_peak_pressure_pa.is_finite());
    // moving a cuff along a uniform, bare cylinder changes nothing of its own contact: the
    // secured peak of the distal cuff alone at 60 and at 110 mm agree (a symmetry check)
    let at = |u: f64| evaluate(&s.design(&[u, 1.0 / 3.0, 0.4]), "design.ron", None);
    let (low, high) = (at(0.0), at(1.0));
    let rel = (low.secured_peak_pressure_pa - high.secured_peak_pressure_pa).abs()
        / high.secured_peak_pressure_pa;
    assert!(
        rel < 1e-6,
        "{} vs {}",
        low.secured_peak_pressure_pa,
        high.secured_peak_pressure_pa
    );
}

#[test]
fn axial_bounds_are_refused_with_their_field() {
    let refused = |params: &str, field: &str, says: &str| {
        let e = space(params).expect_err(params).to_string();
        assert!(e.contains(field) && e.contains(says), "{params}: {e}");
    };
    // off the 300 mm limb
    refused(
        r#"Axial(cuff: "distal", lower_mm: -5.0, upper_mm: 110.0)"#,
        "parameters[0].lower_mm",
        "≥ 0 mm",
    );
    refused(
        r#"Axial(cuff: "proximal", lower_mm: 200.0, upper_mm: 400.0)"#,
        "parameters[0].upper_mm",
        "300",
    );
    // the distal cuff at 160 mm, 60 mm wide, reaches 190 mm; the proximal one at 200 mm, 40
    // wide, starts at 180 mm
    refused(
        r#"Axial(cuff: "distal", lower_mm: 60.0, upper_mm: 160.0),
           Width(cuff: "distal", lower_mm: 30.0, upper_mm: 60.0),
           Axial(cuff: "proximal", lower_mm: 200.0, upper_mm: 250.0)"#,
        "parameters[0]",
        "cannot overlap",
    );
    // the fixed proximal cuff covers 200..240 mm; the distal one at 185 mm reaches 205 mm
    refused(
        r#"Axial(cuff: "distal", lower_mm: 60.0, upper_mm: 185.0)"#,
        "parameters[0]",
        "\"proximal\"",
    );
    // at most 160 + 20 = 180 mm, clear of the fixed proximal cuff's 200 mm
    assert!(space(r#"Axial(cuff: "distal", lower_mm: 60.0, upper_mm: 160.0)"#).is_ok());
}
