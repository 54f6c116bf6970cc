//! `cuff bench --quick --json`: the report has every study, every error and time is finite, and
//! `--out` writes the tables, CSVs and the Pareto picture. Never fails on wall time.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn workspace() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn finite(v: &Value, key: &str, what: &str) -> f64 {
    let x = v
        .get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{what}: `{key}` missing or not a number: {v}"));
    assert!(x.is_finite(), "{what}: `{key}` = {x} is not finite");
    x
}

fn rows<'a>(report: &'a Value, key: &str) -> &'a Vec<Value> {
    let r = report
        .get(key)
        .and_then(Value::as_array)
        .unwrap_or_else(|| panic!("report has no `{key}` array"));
    assert!(!r.is_empty(), "`{key}` is empty");
    r
}

/// `cuff bench --quick --json --study STUDY` from the workspace: it exits 0 and its stdout is the
/// JSON report.
fn quick_study(study: &str) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_cuff"))
        .current_dir(workspace())
        .args(["bench", "--quick", "--json", "--study", study])
        .output()
        .expect("cuff runs");
    assert_eq!(
        o.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("stdout is JSON")
}

#[test]
fn bench_quick_json_has_every_study_with_finite_errors_and_times() {
    let out = tempfile::tempdir().expect("temp dir");
    let o = Command::new(env!("CARGO_BIN_EXE_cuff"))
        .current_dir(workspace())
        .args(["bench", "--quick", "--json", "--out"])
        .arg(out.path())
        .output()
        .expect("cuff runs");
    assert_eq!(
        o.status.code(),
        Some(0),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let report: Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(report["quick"], Value::Bool(true));

    let indentation = rows(&report, "indentation");
    for r in indentation {
        for k in [
            "force_error",
            "peak_error",
            "width_error",
            "error",
            "time_ms",
        ] {
            finite(r, k, "indentation row");
        }
        let e = finite(r, "error", "indentation row");
        let parts = ["force_error", "peak_error", "width_error"]
            .map(|k| finite(r, k, "indentation row").abs());
        assert!((e - parts.iter().cloned().fold(0.0, f64::max)).abs() <= 1e-12 * (1.0 + e));
    }
    for model in [
        "Winkler",
        "Pasternak",
        "LayeredElastic",
        "Auto→LayeredElastic",
    ] {
        assert!(
            indentation
                .iter()
                .any(|r| r["model"] == model && r["reference"] == "FE"),
            "no FE row for {model}"
        );
    }
    assert!(indentation.iter().any(|r| r["reference"] == "Hertz"));

    let scenes = rows(&report, "scenes");
    for r in scenes {
        for k in [
            "peak_kpa",
            "force_n",
            "peak_error",
            "force_error",
            "error",
            "time_ms",
        ] {
            finite(r, k, "scene row");
        }
        assert!(r["cells"].as_u64().is_some_and(|c| c > 0));
        // The reference row is the same solve: zero error against itself.
        if r["resolution"] == r["reference_resolution"] {
            assert!(finite(r, "error", "reference row") <= 1e-12);
        }
    }
    assert_eq!(
        rows(&report, "fronts").len(),
        2,
        "one front per scene model"
    );

    let blocks = rows(&report, "optional_blocks");
    let names: Vec<&str> = blocks.iter().filter_map(|b| b["blocks"].as_str()).collect();
    assert_eq!(
        names,
        ["none", "load_cases", "spring_curves", "sensors", "all"]
    );
    for b in blocks {
        finite(b, "time_ms", "block row");
        finite(b, "extra_ms", "block row");
    }

    for r in rows(&report, "scale") {
        finite(r, "time_ms", "scale row");
        finite(r, "peak_kpa", "scale row");
    }
    finite(&report, "scale_exponent", "report");
    for r in rows(&report, "winkler_eval") {
        assert!(finite(r, "ns_per_cell", "eval row") > 0.0);
        assert!(r["cells"].as_u64().is_some_and(|c| c >= 100_000));
    }
    let space = rows(&report, "space_presets");
    assert!(!space.is_empty(), "presets over the design space");
    for r in space {
        finite(r, "worst_error", "space row");
        finite(r, "median_ms", "space row");
    }
    let sweep = &report["sweep"];
    assert!(sweep["designs"].as_u64().is_some_and(|d| d > 0));
    assert!(finite(sweep, "designs_per_second", "sweep") > 0.0);

    let loading = rows(&report, "scan_loading");
    assert_eq!(loading.len(), 2, "the OpenLimb limb and the synthetic scan");
    assert_eq!(loading[0]["triangles"], 38_910, "the OpenLimbTT mean limb");
    for r in loading {
        for k in [
            "read_s",
            "prepare_s",
            "frame_s",
            "height_field_s",
            "total_s",
        ] {
            assert!(finite(r, k, "scan loading row") > 0.0);
        }
    }
    let securing = rows(&report, "scan_securing");
    assert_eq!(securing.len(), 4, "two scenes at Fast and Balanced");
    for r in securing {
        for k in ["analytic_ms", "scan_ms", "ratio", "peak_difference"] {
            finite(r, k, "scan securing row");
        }
        assert_eq!(r["converged"], Value::Bool(true), "{r}");
        // the physics, not the time: the strap crate's parity test bounds it the same way
        assert_eq!(r["peak_within_target"], Value::Bool(true), "{r}");
    }
    let scene = &report["scan_scene"];
    assert_eq!(scene["scene"], "openlimb-generic.ron");
    assert!(finite(scene, "total_ms", "scan scene") > 0.0);

    for f in [
        "bench.md",
        "bench.json",
        "bench_indentation.csv",
        "bench_scenes.csv",
        "bench_optional_blocks.csv",
        "bench_scale.csv",
        "bench_winkler_eval.csv",
        "bench_sweep.csv",
        "bench_space_presets.csv",
        "bench_scan_loading.csv",
        "bench_scan_securing.csv",
        "pareto.png",
    ] {
        let p = out.path().join(f);
        assert!(p.metadata().is_ok_and(|m| m.len() > 0), "{f} not written");
    }
    let csv = std::fs::read_to_string(out.path().join("bench_scenes.csv")).expect("csv");
    let header_cols = csv.lines().next().map(|l| l.split(',').count());
    assert!(csv
        .lines()
        .skip(1)
        .all(|l| Some(l.split(',').count()) == header_cols));
}

#[test]
fn bench_with_a_missing_reference_exits_2() {
    let o = Command::new(env!("CARGO_BIN_EXE_cuff"))
        .current_dir(workspace())
        .args(["bench", "--quick", "--reference", "/nonexistent/ref"])
        .output()
        .expect("cuff runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fe_thin_layer.json"));
}

#[test]
fn bench_with_designs_that_are_not_there_names_the_file_and_the_flag() {
    // Without --designs the shipped scenes and space are built in (the quick bench above runs in
    // crates/cli, which has no designs/); a --designs folder that lacks them must say what is
    // missing, exit 2 and run nothing.
    let dir = tempfile::tempdir().expect("temp dir");
    let o = Command::new(env!("CARGO_BIN_EXE_cuff"))
        .current_dir(dir.path())
        .args(["bench", "--quick", "--json", "--designs", "."])
        .output()
        .expect("cuff runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(
        err.contains("h3-shank.ron") && err.contains("--designs DIR"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn bench_study_tissue_runs_the_tissue_study_alone() {
    let report = quick_study("tissue");
    for r in rows(&report, "prepare") {
        for k in ["mesh_ms", "condense_ms", "total_ms", "factorise_ms"] {
            finite(r, k, "tissue preparation row");
        }
    }
    for r in rows(&report, "scene") {
        finite(r, "total_ms", "tissue scene row");
        assert_eq!(r["converged"], Value::Bool(true));
    }
    for r in rows(&report, "fe") {
        for k in ["direct_ms", "condensed_ms", "ratio", "ratio_solve"] {
            finite(r, k, "tissue FE row");
        }
        // both solve the same discretisation
        let (d, c) = (&r["travel_mm"][0], &r["travel_mm"][1]);
        let (d, c) = (d.as_f64().expect("travel"), c.as_f64().expect("travel"));
        assert!((d / c - 1.0).abs() < 1e-3, "travel {d} against {c}");
    }
    // the loops on the soft limb, each beside the rigid limb: whole scene, scan, gait, optimise
    let loops = rows(&report, "loops");
    let jobs: Vec<&str> = loops.iter().filter_map(|r| r["job"].as_str()).collect();
    assert_eq!(loops.len(), 4, "{jobs:?}");
    assert!(
        jobs[3].starts_with("cuff optimise h3-shank-tissue-space.ron"),
        "{jobs:?}"
    );
    for r in loops {
        let (soft, rigid) = (finite(r, "soft_ms", "loop"), finite(r, "rigid_ms", "loop"));
        assert!(soft > 0.0 && rigid > 0.0, "{r}");
        assert!((finite(r, "ratio", "loop") - soft / rigid).abs() < 1e-9 * soft / rigid);
        assert_eq!(r["converged"], Value::from(true), "{r}");
    }
}

/// `--study gait` times the shipped 10-cycle sequence on h3-shank at Fast: 4 500 steps, the
/// sequence's own cost positive, its per-step cost that cost over the steps, the `.asf` formatted.
#[test]
fn bench_study_gait_times_the_shipped_sequence() {
    let report = quick_study("gait");
    let r = rows(&report, "rows");
    assert_eq!(r.len(), 1, "a quick run times Fast only");
    let row = &r[0];
    assert_eq!(row["fidelity"], Value::from("Fast"));
    assert_eq!(row["steps"], Value::from(4500));
    let (without, with) = (
        finite(row, "without_gait_ms", "gait row"),
        finite(row, "with_gait_ms", "gait row"),
    );
    assert!(with > without && without > 0.0, "{without} / {with} ms");
    let per_step = finite(row, "per_step_us", "gait row");
    assert!((per_step - (with - without) * 1e3 / 4500.0).abs() < 1e-6 * per_step);
    assert!(finite(row, "newton_per_step", "gait row") >= 1.0);
    assert!(
        finite(row, "asf_bytes", "gait row") > 1e6,
        "4 500 frames of 96 sensels"
    );
    assert!(row["within_target"].is_boolean());
}

#[test]
fn bench_study_population_times_the_runs_and_the_robust_search() {
    let report = quick_study("population");
    let runs = rows(&report, "runs");
    assert_eq!(
        runs.len(),
        4,
        "1 and 2 threads, the shape model's limbs rigid, and soft"
    );
    let soft = &runs[3];
    assert!(
        soft["case"].as_str().is_some_and(|c| c.contains("tissue")),
        "{soft}"
    );
    assert!(finite(soft, "target_s", "soft run") > 0.0);
    for r in runs {
        let (wall, per) = (finite(r, "wall_s", "run"), finite(r, "per_limb_ms", "run"));
        let n = finite(r, "limbs", "run");
        assert!(wall > 0.0 && (per - 1e3 * wall / n).abs() < 1e-9 * per.max(1.0));
        let f = finite(r, "fitted_fraction", "run");
        assert!((0.0..=1.0).contains(&f));
    }
    let robust = &report["robust"];
    assert_eq!(robust["error"], Value::Null, "{robust}");
    assert_eq!(robust["limbs"], Value::from(8));
    assert!(
        finite(robust, "evaluations", "robust") >= 28.0,
        "a swarm iteration at least"
    );
}
