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
