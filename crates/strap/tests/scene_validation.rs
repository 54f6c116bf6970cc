//! Every bad input names its field and the valid range; good input converts to SI.

use cuff_strap::scene::Scene;
use cuff_strap::SceneError;

const GOOD: &str = r#"Scene(
    limb: Limb(length_mm: 400.0, sections: [(axial_mm: 0.0, radius_mm: 50.0), (axial_mm: 400.0, radius_mm: 55.0)]),
    cuffs: [Cuff(name: "c", axial_mm: 200.0, width_mm: 40.0, shell_radius_mm: 70.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(material: "EVA", thickness_mm: 5.0), (youngs_modulus_kpa: 300.0, poisson: 0.3, thickness_mm: 2.0)])],
    straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2)],
)"#;

fn invalid(text: &str) -> (String, String) {
    match Scene::from_str_named(text, "bad.ron") {
        Err(e @ SceneError::Invalid { .. }) => {
            (e.field().unwrap_or_default().to_string(), e.to_string())
        }
        Err(e) => panic!("expected a validation error, got {e}"),
        Ok(_) => panic!("expected a validation error for\n{text}"),
    }
}

#[test]
fn good_scene_converts_to_si() {
    let s = Scene::from_str_named(GOOD, "good.ron").expect("valid");
    let c = &s.cuffs[0];
    assert!((c.shell_radius_m - 0.070).abs() < 1e-15);
    assert!((c.surface.foam_radius_m - 0.063).abs() < 1e-15);
    assert!((c.surface.width_m - 0.040).abs() < 1e-15);
    assert!((c.foam[1].youngs_modulus_pa - 300.0e3).abs() < 1e-9);
    // series stiffness of the two layers: 1/(h1/M1 + h2/M2)
    let m1 = 1.0e6 * 0.95 / (1.05 * 0.9);
    let m2 = 300.0e3 * 0.7 / (1.3 * 0.4);
    let k = 1.0 / (0.005 / m1 + 0.002 / m2);
    assert!((c.k_pa_per_m - k).abs() < 1e-9 * k);
    assert_eq!(s.free, [true, true, false, false, false, false]);
}

#[test]
fn each_bad_value_names_its_field_and_range() {
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "poisson: 0.3",
            "poisson: 0.5",
            "cuffs[0].foam[1].poisson",
            "(-1, 0.5)",
        ),
        (
            "poisson: 0.3",
            "poisson: -1.0",
            "cuffs[0].foam[1].poisson",
            "(-1, 0.5)",
        ),
        (
            "thickness_mm: 2.0",
            "thickness_mm: -2.0",
            "cuffs[0].foam[1].thickness_mm",
            "> 0",
        ),
        (
            "width_mm: 40.0, shell",
            "width_mm: 0.0, shell",
            "cuffs[0].width_mm",
            "> 0",
        ),
        (
            "shell_radius_mm: 70.0",
            "shell_radius_mm: -70.0",
            "cuffs[0].shell_radius_mm",
            "> 0",
        ),
        (
            "shell_radius_mm: 70.0",
            "shell_radius_mm: 6.0",
            "cuffs[0].shell_radius_mm",
            "exceed the total foam thickness",
        ),
        (
            "length_mm: 400.0",
            "length_mm: 0.0",
            "limb.length_mm",
            "> 0",
        ),
        (
            "radius_mm: 50.0",
            "radius_mm: 0.0",
            "limb.sections[0].radius_mm",
            "> 0",
        ),
        (
            "wrap_angle_deg: 120.0",
            "wrap_angle_deg: 360.0",
            "cuffs[0].wrap_angle_deg",
            "(0, 360)",
        ),
        (
            "wrap_angle_deg: 120.0",
            "wrap_angle_deg: 0.0",
            "cuffs[0].wrap_angle_deg",
            "(0, 360)",
        ),
        (
            "tension_n: 39.2",
            "tension_n: -1.0",
            "straps[0].tension_n",
            "≥ 0",
        ),
        (
            "material: \"EVA\"",
            "material: \"EVB\"",
            "cuffs[0].foam[0].material",
            "known materials: EVA",
        ),
        ("cuff: \"c\"", "cuff: \"d\"", "straps[0].cuff", "cuffs: c"),
        (
            "axial_mm: 200.0",
            "axial_mm: 390.0",
            "cuffs[0].axial_mm",
            "[0, 400]",
        ),
        (
            "youngs_modulus_kpa: 300.0",
            "youngs_modulus_kpa: 0.0",
            "cuffs[0].foam[1].youngs_modulus_kpa",
            "> 0",
        ),
    ];
    for (from, to, field, range) in cases {
        assert!(
            GOOD.contains(from),
            "test case pattern {from} not in the good scene"
        );
        let (f, msg) = invalid(&GOOD.replacen(from, to, 1));
        assert_eq!(&f, field, "for {to}: {msg}");
        assert!(
            msg.contains(range),
            "message for {to} must give the valid range {range}: {msg}"
        );
        assert!(msg.starts_with("bad.ron"), "message names the file: {msg}");
    }
}

#[test]
fn cell_counts_are_range_checked_and_memory_capped() {
    let with = |f: &str| GOOD.replace(")],\n)", &format!(")],\n    fidelity: {f},\n)"));
    assert!(Scene::from_str_named(&with("Cells(arc: 10, axial: 2)"), "ok.ron").is_ok());
    let (field, msg) = invalid(&with("Cells(arc: 0, axial: 2)"));
    assert_eq!(field, "fidelity.Cells.arc");
    assert!(msg.contains("1..="), "{msg}");
    let (field, msg) = invalid(&with("Cells(arc: 100000, axial: 1000)"));
    assert_eq!(field, "fidelity");
    assert!(msg.contains("memory cap"), "{msg}");
}

#[test]
fn malformed_ron_gives_file_line_and_column() {
    let text = GOOD.replace("width_mm: 40.0, shell", "width_mm: 40.0,, shell");
    match Scene::from_str_named(&text, "bad.ron") {
        Err(SceneError::Parse {
            file,
            line,
            col,
            message,
        }) => {
            assert_eq!(file, "bad.ron");
            assert_eq!(line, 3, "{message}");
            assert!(col > 1);
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
    // a value of the wrong type names its field
    let text = GOOD.replace("width_mm: 40.0, shell", "width_mm: \"forty\", shell");
    let err = Scene::from_str_named(&text, "bad.ron").expect_err("wrong type");
    assert!(
        err.to_string().starts_with("bad.ron:3:") && err.to_string().contains("width_mm"),
        "{err}"
    );
    // unknown field
    let text = GOOD.replace("width_mm: 40.0, shell", "widht_mm: 40.0, shell");
    let err = Scene::from_str_named(&text, "bad.ron").expect_err("unknown field");
    assert!(err.to_string().contains("widht_mm"), "{err}");
}

#[test]
fn a_scene_written_back_as_ron_reads_the_same() {
    for file in ["h3-shank.ron", "custom-shank.ron"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../designs")
            .join(file);
        let text = std::fs::read_to_string(&path).expect("read");
        let raw = cuff_strap::scene::parse_scene(&text, file).expect("parses");
        let again = cuff_strap::scene::to_ron(&raw).expect("serialises");
        let a = cuff_strap::scene::validate(&raw, file).expect("valid");
        let b = Scene::from_str_named(&again, file)
            .unwrap_or_else(|e| panic!("round trip of {file}: {e}\n{again}"));
        assert_eq!(a, b, "{file}");
    }
}
