//! A limb with bones end to end: the `tissue_mm` column, the tissue map and the peaks over bone.

mod common;
use common::{cuff, json, s};

const SCENE: &str = r#"Scene(
    name: "tissue over bone",
    limb: Limb(
        length_mm: 400.0,
        sections: [(axial_mm: 0.0, radius_mm: 50.0)],
        bones: [Bone(name: "tibia", sections: [(axial_mm: 0.0, centre_mm: (25.0, 0.0), radius_mm: 12.0)])],
    ),
    cuffs: [Cuff(name: "front", axial_mm: 200.0, width_mm: 40.0, shell_radius_mm: 70.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 0.0, foam: [(material: "EVA", thickness_mm: 5.0)])],
    straps: [Strap(cuff: "front", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#;

#[test]
fn bones_add_the_tissue_column_the_map_and_the_peaks_over_bone() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, SCENE).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("peak over bone"));
    let csv = std::fs::read_to_string(out.join("pressure_front.csv")).expect("csv");
    assert!(csv.lines().next().expect("header").ends_with(",tissue_mm"));
    // the thinnest tissue under the cuff: straight over the tibia, 50 − 25 − 12 = 13 mm
    let thinnest = csv
        .lines()
        .skip(1)
        .filter_map(|l| l.rsplit(',').next().and_then(|t| t.parse::<f64>().ok()))
        .fold(f64::INFINITY, f64::min);
    assert!((thinnest - 13.0).abs() < 0.2, "{thinnest}");
    let png = std::fs::read(out.join("tissue_front.png")).expect("the tissue map");
    assert_eq!(&png[1..4], b"PNG");
    let sum = json(&out.join("summary.json"));
    let c = &sum["cuffs"][0];
    let (over, elsewhere, peak) = (
        c["peak_over_bone_kpa"].as_f64().expect("over bone"),
        c["peak_elsewhere_kpa"].as_f64().expect("elsewhere"),
        c["peak_pressure_kpa"].as_f64().expect("peak"),
    );
    assert!(
        (over.max(elsewhere) - peak).abs() < 1e-9 * peak,
        "{over} {elsewhere} {peak}"
    );
}

/// The same limb with a tissue material: `Auto` takes the soft-tissue rung, says why, and the
/// summary gives the pressure at the bone and the tissue's largest compressive strain, where.
#[test]
fn soft_tissue_over_bone_reports_the_rung_the_bone_pressure_and_the_strain() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    let text = SCENE.replace(
        "bones: [Bone(",
        "tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45),\n        bones: [Bone(",
    );
    std::fs::write(&scene, text).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("at the bone (tibia)"), "{stdout}");
    let sum = json(&out.join("summary.json"));
    let c = &sum["cuffs"][0];
    assert_eq!(c["model"], "SoftTissue");
    let reason = c["model_reason"].as_str().expect("reason");
    assert!(
        reason.contains("13.") && reason.contains("5.0 mm of foam"),
        "{reason}"
    );
    let d = &c["deep_tissue"];
    assert_eq!(d["bone"], "tibia");
    // the front shell presses the 13 mm of tissue over the tibia: the bone takes a load of the
    // order of the skin's, under it (x > 25 mm, on the tibia's front face)
    let bone = d["bone_pressure_kpa"].as_f64().expect("kPa");
    let peak = c["peak_pressure_kpa"].as_f64().expect("kPa");
    assert!(bone > 0.2 * peak && bone < 3.0 * peak, "{bone} {peak}");
    let at = d["bone_pressure_at_mm"].as_array().expect("xyz");
    let x = at[0].as_f64().expect("x");
    assert!(x > 25.0 && x <= 37.5, "{at:?}");
    let strain = d["max_compressive_strain"].as_f64().expect("strain");
    assert!(strain > 0.0 && strain < 1.0, "{strain}");
    // the soft limb sinks further into the cuff than the rigid one (the scene without tissue)
    let rigid_scene = dir.path().join("rigid.ron");
    std::fs::write(&rigid_scene, SCENE).expect("write");
    let rigid = dir.path().join("rigid");
    let o = cuff(&["run", s(&rigid_scene), "--out", s(&rigid)]);
    assert!(o.status.success());
    let travel =
        |sum: &serde_json::Value| sum["limb_displacement_mm"][0].as_f64().expect("mm").abs();
    let soft = travel(&sum);
    let hard = travel(&json(&rigid.join("summary.json")));
    assert!(soft > 2.0 * hard, "soft {soft} mm, rigid {hard} mm");
}

/// A scanned limb's bone bodies are sliced at each cuff's height: the shipped OpenLimbTT scene
/// (tissue over the scan's bones) solves on the soft-tissue rung and names the bone under the load.
#[test]
fn soft_tissue_over_a_scans_bones_solves_and_reports_the_bone() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = std::fs::read_to_string(common::designs("openlimb-generic.ron")).expect("design");
    let stl = common::designs("scans/openlimb-tt-2025-04/mean-limb-full-size.stl");
    assert!(base.contains("tissue: ("), "the shipped scan scene is soft");
    let text = base
        .replace("scans/openlimb-tt-2025-04/mean-limb-full-size.stl", s(&stl))
        .replace("fidelity: Balanced", "fidelity: Fast");
    let scene = dir.path().join("openlimb-tissue.ron");
    std::fs::write(&scene, text).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out), "--no-pictures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sum = json(&out.join("summary.json"));
    for c in sum["cuffs"].as_array().expect("cuffs") {
        assert_eq!(c["model"], "SoftTissue", "{}", c["model_reason"]);
        let d = &c["deep_tissue"];
        assert!(
            d["bone"].as_str().is_some_and(|b| b.starts_with("body")),
            "{d}"
        );
        assert!(d["bone_pressure_kpa"].as_f64().expect("kPa") > 0.0);
    }
}

#[test]
fn a_bone_too_small_or_too_near_the_skin_is_refused_with_its_field() {
    // a 0.01 mm bone graded the tissue mesh down to its size and ran for minutes
    let with_tissue = SCENE.replace(
        "        bones:",
        "        tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45),\n        bones:",
    );
    for (bone, field, range) in [
        (
            "centre_mm: (25.0, 0.0), radius_mm: 0.01",
            "limb.bones[0].sections[0].radius_mm",
            "1",
        ),
        (
            "centre_mm: (37.8, 0.0), radius_mm: 12.0",
            "limb.bones[0].sections[0]",
            "0.5 mm of tissue",
        ),
    ] {
        let dir = tempfile::tempdir().expect("tempdir");
        let scene = dir.path().join("s.ron");
        let text = with_tissue.replace("centre_mm: (25.0, 0.0), radius_mm: 12.0", bone);
        std::fs::write(&scene, text).expect("write");
        let out = dir.path().join("out");
        let t = std::time::Instant::now();
        let o = cuff(&["run", s(&scene), "--out", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bone}: {err}");
        assert!(err.contains(field) && err.contains(range), "{bone}: {err}");
        assert!(!out.exists(), "a refused scene writes nothing");
        assert!(t.elapsed().as_secs_f64() < 10.0, "refused at once");
    }
}
