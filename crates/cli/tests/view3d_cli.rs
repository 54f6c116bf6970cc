//! End-to-end: `cuff run` paints the limb (`limb_pressure.vtp`, `pressure_3d.png`).

mod common;
use common::{cuff, s};

const SCENE: &str = r#"Scene(
    name: "view3d cli test",
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [Cuff(name: "back cuff", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(youngs_modulus_kpa: 800.0, poisson: 0.1, thickness_mm: 5.0)])],
    straps: [Strap(cuff: "back cuff", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#;

/// The peak of the `pressure_kpa` array of a `.vtp` written by `cuff run`.
fn vtp_peak_kpa(vtp: &str) -> f64 {
    let start = vtp.find("Name=\"pressure_kpa\"").expect("pressure array");
    let body = start + vtp[start..].find('>').expect("tag closes") + 1;
    let end = body + vtp[body..].find("</DataArray>").expect("array closes");
    vtp[body..end]
        .split_whitespace()
        .map(|t| t.parse::<f64>().expect("a number"))
        .fold(0.0, f64::max)
}

#[test]
fn run_paints_the_limb_in_a_vtp_and_a_picture() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, SCENE).expect("write scene");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let png = std::fs::read(out.join("pressure_3d.png")).expect("the picture");
    assert_eq!(&png[1..4], b"PNG");
    let vtp = std::fs::read_to_string(out.join("limb_pressure.vtp")).expect("the vtp");
    assert!(vtp.contains("<VTKFile type=\"PolyData\"") && vtp.contains("Name=\"cuff\""));
    // the painted peak is a cell's pressure: at most the summary's peak, and close to it on
    // the 2 mm mesh (the cells here are about as large as the mesh's spacing)
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("json"))
            .expect("valid json");
    let peak_kpa = summary["cuffs"][0]["peak_pressure_kpa"]
        .as_f64()
        .expect("peak");
    let painted = vtp_peak_kpa(&vtp);
    assert!(
        painted > 0.0 && painted <= peak_kpa * (1.0 + 1e-6),
        "{painted} vs {peak_kpa}"
    );

    let plain = dir.path().join("plain");
    let o = cuff(&["run", s(&scene), "--out", s(&plain), "--no-pictures"]);
    assert!(o.status.success());
    assert!(plain.join("limb_pressure.vtp").is_file());
    assert!(!plain.join("pressure_3d.png").exists());
}
