//! Scanned limbs end to end: `cuff run` on meshes written to a temporary folder, one per defect
//! a real scan brings, each with its documented message and exit code 2 (or, for defects that
//! are repaired, exit 0 and the repair reported in summary.json).

mod common;
use common::{cuff, json, s};
use cuff_geometry::limb::tessellate::closed_mesh;
use cuff_geometry::limb::{LimbSurface, Station};
use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::ScanMesh;
use std::f64::consts::TAU;
use std::path::Path;

/// A tapered round shank (m): r 40 → 50 mm over 300 mm, meshed with rows 2 mm apart from
/// −10 to 310 mm.
fn shank() -> ScanMesh {
    let st = |z: f64, r: f64| Station {
        z_m: z,
        a_m: r,
        b_m: r,
    };
    let limb = LimbSurface::new(0.3, vec![st(0.0, 0.040), st(0.3, 0.050)]).expect("limb");
    let rows: Vec<f64> = (0..=160).map(|j| -0.01 + 0.002 * j as f64).collect();
    closed_mesh(&limb, 120, &rows)
}

/// `m` as an OBJ file, coordinates multiplied by `scale` (1000 for millimetres).
fn obj(m: &ScanMesh, scale: f64) -> String {
    let mut o = String::new();
    for v in &m.vertices {
        o += &format!("v {} {} {}\n", v.x * scale, v.y * scale, v.z * scale);
    }
    for t in &m.triangles {
        o += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    o
}

/// A scene on the scan `file` with cuffs at the given `axial_mm` (from the distal landmark at
/// the limb's z = 0).
fn scene(file: &str, cuffs_at_mm: &[f64]) -> String {
    let cuffs: Vec<String> = cuffs_at_mm
        .iter()
        .enumerate()
        .map(|(i, z)| {
            format!(
                r#"Cuff(name: "c{i}", axial_mm: {z}, width_mm: 40.0, shell_radius_mm: 60.0,
                    wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                    foam: [(material: "EVA", thickness_mm: 5.0)])"#
            )
        })
        .collect();
    format!(
        r#"Scene(
    name: "scan test",
    limb: Scan(file: "{file}", units: Mm, anterior: (1.0, 0.0, 0.0),
               axis: Landmarks(distal_mm: (0.0, 0.0, 0.0), proximal_mm: (0.0, 0.0, 300.0)),
               crop_mm: (10.0, 290.0)),
    cuffs: [{}],
    straps: [Strap(cuff: "c0", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#,
        cuffs.join(", ")
    )
}

/// Write `files` and the scene into a temporary folder and run `cuff run` on it.
fn run(dir: &Path, files: &[(&str, &[u8])], scene_text: &str) -> (i32, String, String) {
    for (name, bytes) in files {
        std::fs::write(dir.join(name), bytes).expect("write");
    }
    let scene = dir.join("scene.ron");
    std::fs::write(&scene, scene_text).expect("write scene");
    let out = dir.join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out), "--no-pictures"]);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_messy_scan_is_repaired_and_the_repairs_reported() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut m = shank();
    let n = m.triangles.len();
    // three flipped triangles, two duplicates (one reversed), one degenerate
    for k in [10, 500, 3000] {
        m.triangles[k].swap(1, 2);
    }
    let (a, b) = (m.triangles[20], m.triangles[40]);
    m.triangles.push(a);
    m.triangles.push([b[0], b[2], b[1]]);
    m.triangles.push([b[0], b[0], b[1]]);
    let (code, stdout, stderr) = run(
        dir.path(),
        &[("limb.obj", obj(&m, 1e3).as_bytes())],
        &scene("limb.obj", &[150.0]),
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("2 duplicate, 1 degenerate, 3 re-wound"),
        "{stdout}"
    );
    let sum = json(&dir.path().join("out/summary.json"));
    let scan = &sum["scan"];
    assert_eq!(scan["input_triangles"], n + 3);
    assert_eq!(scan["duplicate_triangles"], 2);
    assert_eq!(scan["degenerate_triangles"], 1);
    assert_eq!(scan["flipped_triangles"], 3);
    assert_eq!(scan["holes"].as_array().map(Vec::len), Some(0));
}

#[test]
fn a_scan_in_metres_read_as_millimetres_says_which_units_to_set() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (code, _, stderr) = run(
        dir.path(),
        &[("limb.obj", obj(&shank(), 1.0).as_bytes())],
        &scene("limb.obj", &[150.0]),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("limb.units") && stderr.contains("set `units: M`"),
        "{stderr}"
    );
}

/// The shank with a window cut out of it at angle `theta` (rad) and height `z` (m), `half_rad`
/// wide round the axis and `half_z` high.
fn with_window(theta: f64, z: f64, half_rad: f64, half_z: f64) -> ScanMesh {
    let mut m = shank();
    let v = m.vertices.clone();
    m.triangles.retain(|t| {
        let c = (v[t[0] as usize] + v[t[1] as usize] + v[t[2] as usize]) / 3.0;
        let d = (c.y.atan2(c.x) - theta + TAU / 2.0).rem_euclid(TAU) - TAU / 2.0;
        !(d.abs() < half_rad && (c.z - z).abs() < half_z)
    });
    m
}

#[test]
fn a_large_hole_under_a_cuff_is_refused_naming_the_cuff_height_and_angle() {
    let dir = tempfile::tempdir().expect("tempdir");
    // 30 mm of arc × 20 mm behind the limb (180°), under the cuff at 150 mm
    let m = with_window(TAU / 2.0, 0.15, 0.35, 0.01);
    let (code, _, stderr) = run(
        dir.path(),
        &[("limb.obj", obj(&m, 1e3).as_bytes())],
        &scene("limb.obj", &[150.0]),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("cuffs[0].axial_mm") && stderr.contains("hole of"),
        "{stderr}"
    );
    assert!(
        stderr.contains("heights 14") && stderr.contains("°"),
        "{stderr}"
    );
}

#[test]
fn a_small_hole_is_bridged_and_reported_with_its_size_and_place() {
    let dir = tempfile::tempdir().expect("tempdir");
    // a 6 mm window in front of the limb, away from the rear shell
    let m = with_window(0.0, 0.15, 0.06, 0.003);
    let (code, stdout, stderr) = run(
        dir.path(),
        &[("limb.obj", obj(&m, 1e3).as_bytes())],
        &scene("limb.obj", &[150.0]),
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("hole bridged"), "{stdout}");
    let sum = json(&dir.path().join("out/summary.json"));
    let holes = sum["scan"]["holes"].as_array().expect("holes").clone();
    assert_eq!(holes.len(), 1, "{holes:?}");
    let size = holes[0]["size_mm"].as_f64().expect("size");
    assert!(size > 3.0 && size < 10.0, "{size}");
    let z = holes[0]["axial_mm"][0].as_f64().expect("z");
    assert!((z - 148.0).abs() < 3.0, "{z}");
}

#[test]
fn a_section_that_is_not_star_shaped_is_refused_with_its_place() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut m = shank();
    // push a fold into the skin between 100 and 120 mm: a ray from the axis meets it twice
    for v in &mut m.vertices {
        let th = v.y.atan2(v.x);
        if th.abs() < 0.3 && (0.1..0.12).contains(&v.z) {
            let r = v.xy().norm();
            *v = Vec3::new(-0.5 * r * th.cos(), v.y, v.z);
        }
    }
    let (code, _, stderr) = run(
        dir.path(),
        &[("limb.obj", obj(&m, 1e3).as_bytes())],
        &scene("limb.obj", &[150.0]),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("limb.crop_mm") && stderr.contains("not star-shaped"),
        "{stderr}"
    );
    // the fold spans 100–120 mm; its triangles reach a row below it
    let at = stderr
        .split("at height ")
        .nth(1)
        .and_then(|t| t.split(' ').next());
    let z: f64 = at
        .and_then(|t| t.parse().ok())
        .expect("a height in the message");
    assert!((96.0..=124.0).contains(&z), "{stderr}");
}

#[test]
fn a_cuff_beyond_the_crop_is_refused_naming_the_cuff() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (code, _, stderr) = run(
        dir.path(),
        &[("limb.obj", obj(&shank(), 1e3).as_bytes())],
        &scene("limb.obj", &[150.0, 280.0]),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("cuffs[1].axial_mm") && stderr.contains("crop"),
        "{stderr}"
    );
}

#[test]
fn missing_unreadable_or_unknown_mesh_files_are_clear_errors() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (code, _, stderr) = run(dir.path(), &[], &scene("nowhere.stl", &[150.0]));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("limb.file") && stderr.contains("relative to the scene file"),
        "{stderr}"
    );
    let (code, _, stderr) = run(
        dir.path(),
        &[("limb.xyz", b"1 2 3")],
        &scene("limb.xyz", &[150.0]),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains(".stl, .obj or .ply"), "{stderr}");
    let (code, _, stderr) = run(
        dir.path(),
        &[("limb.stl", b"solid x\n facet normal 0 0 1\n garbage\n")],
        &scene("limb.stl", &[150.0]),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("limb.file") && stderr.contains("STL"),
        "{stderr}"
    );
}

#[test]
fn a_sweep_over_a_design_on_the_shipped_scan_loads_the_scan_once_and_solves_every_design() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = common::designs("openlimb-generic.ron");
    let space = format!(
        r#"DesignSpace(
    base: {:?},
    fidelity: Fast,
    ramp_steps: 3,
    parameters: [
        // from 5 mm: on the soft limb a shell within 1 mm of conforming lets the limb sink 16 mm
        // into it at 27 N, and under 5 N·m flexion a strap anchor ends inside the limb (the test
        // below)
        ConformityOffset(cuff: "distal", lower_mm: 5.0, upper_mm: 25.0),
        StrapTension(cuff: "distal", lower_n: 20.0, upper_n: 60.0),
    ],
    objective: Objective(peak_weight: 1.0, cop_shift_weight: 0.5),
    seed: 1,
    max_evals: 20,
)"#,
        s(&base)
    );
    let path = dir.path().join("space.ron");
    std::fs::write(&path, space).expect("write");
    let csv = dir.path().join("sweep.csv");
    let o = cuff(&[
        "sweep",
        s(&path),
        "--lhs",
        "3",
        "--seed",
        "1",
        "--threads",
        "1",
        "--out",
        s(&csv),
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    let text = std::fs::read_to_string(&csv).expect("csv");
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 3, "{text}");
    for r in rows {
        assert!(r.contains("Solved") || r.contains("solved"), "{r}");
    }
}

#[test]
fn a_scanned_limb_gives_the_same_bytes_on_one_thread_and_on_two() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = common::designs("openlimb-custom.ron");
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(format!("t{threads}"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_cuff"))
            .args(["run", s(&scene), "--out", s(&out), "--stl", "--no-pictures"])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .expect("runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        outputs.push(out);
    }
    for file in [
        "pressure_distal.csv",
        "pressure_proximal.csv",
        "shell_distal.stl",
        "foam_proximal.stl",
        "limb_pressure.vtp",
        "spring_curves.csv",
    ] {
        let (a, b) = (
            std::fs::read(outputs[0].join(file)).expect("written"),
            std::fs::read(outputs[1].join(file)).expect("written"),
        );
        assert!(a == b, "{file} differs between 1 and 2 threads");
    }
    // summary.json: the same but for the timing
    let strip = |p: &Path| {
        let mut v = json(&p.join("summary.json"));
        v["solve_seconds"] = serde_json::Value::Null;
        v
    };
    assert_eq!(strip(&outputs[0]), strip(&outputs[1]));
}

/// A load case whose limb cannot be evaluated where its solve ends is reported, not dropped: the
/// soft OpenLimbTT limb in a near-conforming generic shell (49.5 mm, 27 N) sinks 16 mm at
/// securing, and under 5 N·m flexion the distal strap's anchor ends inside the limb.
#[test]
fn a_load_case_that_cannot_be_evaluated_is_reported_not_solved() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(common::designs("openlimb-generic.ron"))
        .expect("design")
        .replacen(
            "shell_radius_mm: 75.0",
            "shell_radius_mm: 49.45665385377209",
            1,
        )
        .replacen("tension_n: 39.2", "tension_n: 26.9789", 1)
        .replace("fidelity: Balanced", "fidelity: Fast")
        .replace("ramp_steps: 10", "ramp_steps: 3")
        .replace("spring_curves: SpringCurves(points: 41),", "");
    let mesh = "scans/openlimb-tt-2025-04/mean-limb-full-size.stl";
    let text = text.replace(mesh, s(&common::designs(mesh)));
    let scene = dir.path().join("sunk.ron");
    std::fs::write(&scene, text).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out), "--no-pictures"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = stdout
        .lines()
        .find(|l| l.contains("NOT SOLVED"))
        .unwrap_or_else(|| panic!("no unsolved load case reported:\n{stdout}"));
    assert!(
        line.starts_with("5 N·m flexion") && line.contains("strap cannot be routed"),
        "{line}"
    );
    let sum = json(&out.join("summary.json"));
    let unsolved = sum["unsolved_load_cases"].as_array().expect("listed");
    assert_eq!(unsolved.len(), 1, "{unsolved:?}");
    assert_eq!(unsolved[0]["name"], "5 N·m flexion");
    // every load case is in one list or the other
    assert_eq!(sum["load_cases"].as_array().expect("solved").len() + 1, 7);
}
