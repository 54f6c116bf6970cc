//! End-to-end: `cuff indent` on the shipped indentation cases and on bad cases, and
//! `cuff validate --json`, running the real binary.
//!
//! References are read or computed here, never taken from the engine: the cylinder against the
//! finite-element case of the same parameters in `crates/verify/reference/fe_thin_layer.json`, the
//! thesis sphere against Hertz `F = 4/3 E* √R d^{3/2}` (Johnson, *Contact Mechanics*, §4.2).

use std::path::{Path, PathBuf};
use std::process::Output;
mod common;
use common::{cuff, designs, s};

/// Relative tolerance of the shipped cases against their references (issue 3: 1 %).
const REFERENCE_TOLERANCE: f64 = 0.01;
/// Relative tolerance when matching an FE case's parameters.
const PARAMETER_MATCH: f64 = 1e-9;

fn fe_reference() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../verify/reference/fe_thin_layer.json")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn indent_json(case: &Path) -> serde_json::Value {
    let o = cuff(&["indent", s(case), "--json"]);
    assert!(o.status.success(), "{}: {}", case.display(), stderr(&o));
    serde_json::from_slice(&o.stdout).expect("indent --json prints JSON")
}

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    ((a - b) / b).abs() <= tol
}

fn common_keys(v: &serde_json::Value) {
    for key in [
        "model",
        "model_reason",
        "p_max_kpa",
        "profile",
        "solve_seconds",
    ] {
        assert!(v.get(key).is_some(), "indent JSON lacks `{key}`: {v}");
    }
    let profile = v["profile"].as_array().expect("profile is an array");
    assert!(profile.len() > 2);
    for pt in profile {
        let pt = pt.as_array().expect("[x_mm, p_kpa]");
        assert_eq!(pt.len(), 2);
        assert!(pt[1].as_f64().expect("p_kpa") >= 0.0);
    }
}

#[test]
fn shipped_cylinder_matches_the_fe_case_of_the_same_parameters() {
    let v = indent_json(&designs("indent-cylinder-layer.ron"));
    common_keys(&v);
    for key in ["force_per_length_n_per_m", "contact_half_width_mm"] {
        assert!(v.get(key).is_some(), "cylinder JSON lacks `{key}`: {v}");
    }
    for key in ["force_n", "contact_radius_mm"] {
        assert!(v.get(key).is_none(), "cylinder JSON has sphere key `{key}`");
    }
    // The shipped case: R 50 mm, h 5 mm, E 1000 kPa, ν 0.30, depth 0.5 mm (SI below).
    let (r, h, e, nu, d) = (0.05, 0.005, 1e6, 0.30, 0.0005);
    let text = std::fs::read_to_string(fe_reference()).expect("fe_thin_layer.json is readable");
    let fe: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    let same = |c: &&serde_json::Value| {
        [
            ("R_m", r),
            ("h_m", h),
            ("E_pa", e),
            ("nu", nu),
            ("depth_m", d),
        ]
        .iter()
        .all(|(k, x)| {
            c[*k]
                .as_f64()
                .is_some_and(|y| close(y, *x, PARAMETER_MATCH))
        })
    };
    let case = fe["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .find(same)
        .expect("an FE case with the shipped cylinder's parameters");
    let reference = num(case, "force_per_length_n_per_m");
    let force = num(&v, "force_per_length_n_per_m");
    assert!(
        close(force, reference, REFERENCE_TOLERANCE),
        "force per length {force} N/m vs FE {reference} N/m ({})",
        case["case"]
    );
    let p_fe = num(case, "p_max_pa") * 1e-3;
    assert!(close(num(&v, "p_max_kpa"), p_fe, REFERENCE_TOLERANCE));
    let a_fe = num(case, "contact_half_width_m") * 1e3;
    assert!(close(
        num(&v, "contact_half_width_mm"),
        a_fe,
        REFERENCE_TOLERANCE
    ));
}

#[test]
fn shipped_thesis_sphere_matches_hertz() {
    let v = indent_json(&designs("indent-thesis-sphere.ron"));
    common_keys(&v);
    for key in ["force_n", "contact_radius_mm"] {
        assert!(v.get(key).is_some(), "sphere JSON lacks `{key}`: {v}");
    }
    for key in ["force_per_length_n_per_m", "contact_half_width_mm"] {
        assert!(v.get(key).is_none(), "sphere JSON has cylinder key `{key}`");
    }
    // R 100 mm, d 1 mm, E 1 MPa, ν 0.05.
    let (r, d, e, nu): (f64, f64, f64, f64) = (0.1, 1e-3, 1e6, 0.05);
    let e_star = e / (1.0 - nu * nu);
    let hertz_force = 4.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5);
    let force = num(&v, "force_n");
    assert!(
        close(force, hertz_force, REFERENCE_TOLERANCE),
        "force {force} N vs Hertz {hertz_force} N"
    );
    let hertz_a_mm = (r * d).sqrt() * 1e3;
    assert!(close(
        num(&v, "contact_radius_mm"),
        hertz_a_mm,
        REFERENCE_TOLERANCE
    ));
}

#[test]
fn readable_summary_and_out_folder() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let case = designs("indent-cylinder-layer.ron");
    let o = cuff(&["indent", s(&case), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for word in ["model:", "N/m", "kPa", "mmHg", "half-width"] {
        assert!(text.contains(word), "summary lacks {word}: {text}");
    }
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("indent.json")).expect("indent.json written"),
    )
    .expect("valid JSON");
    assert!(json.get("force_per_length_n_per_m").is_some());
    let png = std::fs::read(out.join("pressure_profile.png")).expect("PNG written");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .expect("out")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

/// Runs a bad variant of the shipped cylinder; it must exit 2, name `what`, write nothing.
fn rejects(replace: (&str, &str), what: &[&str]) {
    let good = std::fs::read_to_string(designs("indent-cylinder-layer.ron")).expect("read");
    assert!(
        good.contains(replace.0),
        "the shipped case lacks {:?}",
        replace.0
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let case = dir.path().join("bad.ron");
    std::fs::write(&case, good.replacen(replace.0, replace.1, 1)).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&["indent", s(&case), "--out", s(&out)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{replace:?}: {err}");
    assert!(
        err.contains("bad.ron"),
        "{replace:?}: message lacks the file: {err}"
    );
    for w in what {
        assert!(err.contains(w), "{replace:?}: message lacks {w:?}: {err}");
    }
    assert!(!out.exists(), "{replace:?}: wrote {}", out.display());
}

#[test]
fn bad_cases_exit_2_naming_the_field_or_line() {
    rejects(
        ("poisson: 0.30", "poisson: 0.5"),
        &["body.BondedLayers[0].poisson", "0.5"],
    );
    rejects(("depth_mm: 0.5", "depth_mm: -0.5"), &["depth_mm", "> 0"]);
    // line 5 (after the 3 comment lines and `IndentCase(`), column of the variant
    rejects(
        ("Cylinder(radius_mm", "Cone(radius_mm"),
        &["bad.ron:5:", "Cone", "Cylinder"],
    );
    // missing comma after the depth: ron reports it where the next field starts (line 8)
    rejects(("depth_mm: 0.5,", "depth_mm: 0.5"), &["bad.ron:8:"]);
}

#[test]
fn missing_case_file_names_the_path() {
    let dir = tempfile::tempdir().expect("tempdir");
    let case = dir.path().join("no-such-case.ron");
    let o = cuff(&["indent", s(&case)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no-such-case.ron"), "{}", stderr(&o));
}

#[test]
fn validate_json_passes_with_every_fe_case() {
    let reference = fe_reference();
    let dir = reference.parent().expect("reference folder");
    let o = cuff(&["validate", "--json", "--reference", s(dir)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("validate --json");
    assert_eq!(v["all_pass"], true);
    let rows = v["rows"].as_array().expect("rows");
    for r in rows {
        for key in [
            "case",
            "model",
            "quantity",
            "value",
            "reference",
            "rel_error",
            "pass",
            "seconds",
        ] {
            assert!(r.get(key).is_some(), "row lacks {key}: {r}");
        }
    }
    let fe: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&reference).expect("fe_thin_layer.json is readable"),
    )
    .expect("valid JSON");
    let fe_cases = fe["cases"].as_array().expect("cases");
    assert!(!fe_cases.is_empty());
    for c in fe_cases {
        let name = c["case"].as_str().expect("case name");
        for model in ["LayeredElastic", "Winkler", "Pasternak"] {
            assert!(
                rows.iter()
                    .any(|r| r["case"] == name && r["model"] == model),
                "no {model} row for FE case {name}"
            );
        }
        assert!(
            rows.iter()
                .any(|r| r["case"] == name
                    && r["model"].as_str().is_some_and(|m| m.starts_with("Auto"))),
            "no Auto row for FE case {name}"
        );
    }
    // the thesis case, every model, with its published ratios beside Winkler and Pasternak
    for model in ["HalfSpace", "Winkler", "Pasternak", "LayeredElastic"] {
        assert!(
            rows.iter().any(
                |r| r["case"].as_str().is_some_and(|c| c.starts_with("thesis"))
                    && r["model"] == model
            ),
            "no thesis row for {model}"
        );
    }
    assert!(rows.iter().any(|r| r.get("thesis_ratio").is_some()));
}

#[test]
fn validate_table_and_missing_reference() {
    let o = cuff(&["validate", "--fidelity", "Balanced"]);
    assert!(o.status.code() == Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("| case") && text.contains("Table 8.1"),
        "{text}"
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let o = cuff(&["validate", "--reference", s(dir.path())]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(&dir.path().join("fe_thin_layer.json").display().to_string()),
        "{}",
        stderr(&o)
    );
}
