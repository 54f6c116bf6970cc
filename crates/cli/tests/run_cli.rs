//! End-to-end: run the real `cuff` binary on scenes in temporary folders.

mod common;
use common::{cuff, designs, json, s};

const SCENE: &str = r#"Scene(
    name: "cli test",
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [Cuff(name: "front cuff", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(youngs_modulus_kpa: 800.0, poisson: 0.1, thickness_mm: 5.0)])],
    straps: [Strap(cuff: "front cuff", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#;

#[test]
fn run_writes_summary_csv_and_png_that_agree() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, SCENE).expect("write scene");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out)]);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("kPa") && stdout.contains("mmHg") && stdout.contains("front cuff"),
        "{stdout}"
    );

    let s = json(&out.join("summary.json"));
    for key in [
        "converged",
        "held",
        "equilibrium_residual_n",
        "limb_displacement_mm",
        "cuffs",
        "straps",
        "solve_seconds",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(s["converged"], true);
    assert_eq!(s["held"], true);
    let c = &s["cuffs"][0];
    for key in [
        "name",
        "peak_pressure_kpa",
        "p95_pressure_kpa",
        "mean_active_pressure_kpa",
        "active_area_fraction",
        "contact_force_n",
        "cop_mm",
    ] {
        assert!(c.get(key).is_some(), "cuff summary lacks {key}");
    }
    let st = &s["straps"][0];
    for key in ["name", "tension_n", "net_force_n", "skin_pressure_kpa"] {
        assert!(st.get(key).is_some(), "strap summary lacks {key}");
    }

    // integrate the CSV ourselves: Σ p A n must equal the reported contact force
    let csv = std::fs::read_to_string(out.join("pressure_front_cuff.csv")).expect("csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    for col in [
        "arc_mm",
        "axial_mm",
        "x_mm",
        "y_mm",
        "z_mm",
        "nx",
        "ny",
        "nz",
        "area_mm2",
        "pressure_kpa",
    ] {
        assert!(header.contains(&col), "csv lacks {col}");
    }
    let idx = |n: &str| header.iter().position(|h| *h == n).expect("column");
    let (ia, ip, inx, iny) = (idx("area_mm2"), idx("pressure_kpa"), idx("nx"), idx("ny"));
    let (mut fx, mut fy, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for l in lines {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
        let f = v[ip] * 1e3 * v[ia] * 1e-6;
        fx += f * v[inx];
        fy += f * v[iny];
        peak = peak.max(v[ip]);
    }
    let reported = c["contact_force_n"].as_f64().expect("number");
    assert!(
        ((fx * fx + fy * fy).sqrt() - reported).abs() < 1e-6 * reported,
        "CSV force {fx},{fy} vs {reported}"
    );
    assert!((peak - c["peak_pressure_kpa"].as_f64().expect("number")).abs() < 1e-6 * peak);

    let png = std::fs::read(out.join("pressure_front_cuff.png")).expect("png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // no temporary files left behind
    for e in std::fs::read_dir(&out).expect("out dir") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(
            !name.ends_with(".tmp") && !name.starts_with('.'),
            "left over: {name}"
        );
    }
}

#[test]
fn json_flag_prints_the_summary() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("o");
    let o = cuff(&[
        "run",
        s(&designs("h3-shank.ron")),
        "--out",
        s(&out),
        "--json",
        "--no-pictures",
    ]);
    assert!(o.status.success());
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    let written = json(&out.join("summary.json"));
    assert_eq!(printed["cuffs"], written["cuffs"]);
    assert_eq!(printed["cuffs"].as_array().map(|a| a.len()), Some(2));
}

#[test]
fn zero_tension_is_a_result_not_an_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, SCENE.replace("tension_n: 39.2", "tension_n: 0.0")).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("NaN"), "{text}");
    let s = json(&out.join("summary.json"));
    assert_eq!(s["held"], false);
    assert_eq!(s["cuffs"][0]["peak_pressure_kpa"], 0.0);
    // nothing touches, so there is no centre of pressure: null, not a made-up number
    assert!(s["cuffs"][0]["cop_mm"].is_null());
}

#[test]
fn bad_input_exits_2_names_the_field_and_writes_nothing() {
    let cases: &[(&str, &str, &str)] = &[
        ("width_mm: 40.0, shell", "width_mm: 40.0 shell", "s.ron:4:"),
        ("poisson: 0.1", "poisson: 0.5", "cuffs[0].foam[0].poisson"),
        ("poisson: 0.1", "poisson: -1.2", "cuffs[0].foam[0].poisson"),
        (
            "thickness_mm: 5.0",
            "thickness_mm: 0.0",
            "cuffs[0].foam[0].thickness_mm",
        ),
        (
            "width_mm: 40.0, shell",
            "width_mm: -4.0, shell",
            "cuffs[0].width_mm",
        ),
        (
            "radius_mm: 50.0",
            "radius_mm: -50.0",
            "limb.sections[0].radius_mm",
        ),
        ("length_mm: 300.0", "length_mm: 0.0", "limb.length_mm"),
        (
            "wrap_angle_deg: 120.0",
            "wrap_angle_deg: 400.0",
            "cuffs[0].wrap_angle_deg",
        ),
        ("tension_n: 39.2", "tension_n: -3.0", "straps[0].tension_n"),
        (
            "fidelity: Fast",
            "fidelity: Cells(arc: 0, axial: 4)",
            "fidelity.Cells.arc",
        ),
        (
            "fidelity: Fast",
            "fidelity: Cells(arc: 200000, axial: 200)",
            "memory cap",
        ),
        (
            "youngs_modulus_kpa: 800.0, poisson: 0.1",
            "material: \"unobtainium\", thickness_mm: 5.0, poisson: 0.1",
            "",
        ),
        (
            "shell_radius_mm: 65.0",
            "shell_radus_mm: 65.0",
            "shell_radus_mm",
        ),
    ];
    for (i, (from, to, expect)) in cases.iter().enumerate() {
        let dir = tempfile::tempdir().expect("tempdir");
        let scene = dir.path().join("s.ron");
        let text = SCENE.replacen(from, to, 1);
        // the unknown-material case: drop the explicit thickness duplicated by the replacement
        let text = text.replace(
            "thickness_mm: 5.0, poisson: 0.1, thickness_mm: 5.0",
            "thickness_mm: 5.0, poisson: 0.1",
        );
        assert_ne!(text, SCENE, "case {i} changed nothing");
        std::fs::write(&scene, text).expect("write");
        let out = dir.path().join("out");
        let o = cuff(&["run", s(&scene), "--out", s(&out)]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "case {i} ({to}): {stderr}");
        let expect = if expect.is_empty() {
            "unknown material \"unobtainium\""
        } else {
            expect
        };
        assert!(
            stderr.contains(expect),
            "case {i}: stderr must contain {expect:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!out.exists(), "case {i}: output folder must not be created");
    }
}

#[test]
fn a_missing_scene_file_names_the_path() {
    let o = cuff(&[
        "run",
        "no/such/scene.ron",
        "--out",
        "/nonexistent-out-dir-for-cuff-test",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("no/such/scene.ron"), "{stderr}");
}

#[test]
fn every_shipped_scene_runs() {
    for e in std::fs::read_dir(designs("")).expect("designs folder") {
        let path = e.expect("entry").path();
        if path.extension().and_then(|x| x.to_str()) != Some("ron") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("read");
        if !text
            .trim_start_matches(|c: char| c.is_whitespace())
            .lines()
            .any(|l| l.starts_with("Scene("))
        {
            continue; // not a scene (design spaces, indentation cases, ...)
        }
        let dir = tempfile::tempdir().expect("tempdir");
        let o = cuff(&["run", s(&path), "--out", s(dir.path()), "--json"]);
        assert!(
            o.status.success(),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        let s: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        assert_eq!(s["converged"], true, "{}", path.display());
    }
}

#[test]
fn regression_an_unroutable_strap_reports_its_status_and_no_residual_instead_of_infinity() {
    // 1° conforming shells put the strap anchors inside the limb's outline: no force can be
    // evaluated anywhere, so the solve ends at once with its status; summary.json said `null` for an
    // infinite residual before, now `null` is documented as "not evaluated" and the text says so.
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    let text = std::fs::read_to_string(designs("custom-shank.ron")).expect("shipped scene");
    assert!(text.contains("wrap_angle_deg: 180.0"));
    std::fs::write(
        &scene,
        text.replace("wrap_angle_deg: 180.0", "wrap_angle_deg: 1.0"),
    )
    .expect("write scene");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out)]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("strap cannot be routed") && stdout.contains("not evaluated"),
        "{stdout}"
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["converged"], false);
    assert!(summary["equilibrium_residual_n"].is_null(), "{summary}");
    assert!(!std::fs::read_to_string(out.join("summary.json"))
        .expect("summary")
        .contains("NaN"));
}
