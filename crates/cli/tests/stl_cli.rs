//! End-to-end: `cuff run --stl` writes a closed, outward, millimetre STL of every cuff's shell
//! and foam insert, checked from the files alone.

use std::collections::HashMap;
use std::path::Path;
mod common;
use common::{cuff, designs, s};

/// Parse an STL file, weld vertices by position, check every edge is shared by exactly two
/// consistently oriented triangles; return (signed volume mm³, z range mm).
fn closed_volume_mm3(path: &Path) -> (f64, [f64; 2]) {
    let bytes = std::fs::read(path).expect("the STL exists");
    let mut cursor = std::io::Cursor::new(bytes);
    let mesh = stl_io::read_stl(&mut cursor).expect("the STL parses");
    assert!(!mesh.faces.is_empty(), "{} is empty", path.display());
    mesh.validate()
        .expect("stl_io finds no hole or zero-area face");
    let mut directed: HashMap<(usize, usize), usize> = HashMap::new();
    let p = |i: usize| mesh.vertices[i].0.map(f64::from);
    let mut volume = 0.0;
    for f in &mesh.faces {
        let [a, b, c] = f.vertices;
        for e in [(a, b), (b, c), (c, a)] {
            *directed.entry(e).or_default() += 1;
        }
        let (pa, pb, pc) = (p(a), p(b), p(c));
        volume += (pa[0] * (pb[1] * pc[2] - pb[2] * pc[1])
            + pa[1] * (pb[2] * pc[0] - pb[0] * pc[2])
            + pa[2] * (pb[0] * pc[1] - pb[1] * pc[0]))
            / 6.0;
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "{}: directed edge used {n} times", path.display());
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "{}: open or inconsistently oriented edge",
            path.display()
        );
    }
    let zs = mesh.vertices.iter().map(|v| f64::from(v.0[2]));
    let z = [
        zs.clone().fold(f64::INFINITY, f64::min),
        zs.fold(f64::NEG_INFINITY, f64::max),
    ];
    (volume, z)
}

#[test]
fn run_stl_writes_closed_shell_and_foam_for_every_cuff() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let o = cuff(&[
        "run",
        s(&designs("h3-shank.ron")),
        "--out",
        s(&out),
        "--no-pictures",
        "--stl",
    ]);
    assert!(
        o.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    // h3-shank.ron: 120° wrap, 40 mm wide, shell radius 75 mm, shell 5 mm, foam 5 mm
    let wrap = 120f64.to_radians();
    let sector = |r_i: f64, r_o: f64| 0.5 * wrap * (r_o * r_o - r_i * r_i) * 40.0;
    for (cuff_name, axial_mm) in [("distal", 120.0), ("proximal", 285.0)] {
        for (kind, exact) in [("shell", sector(75.0, 80.0)), ("foam", sector(70.0, 75.0))] {
            let path = out.join(format!("{kind}_{cuff_name}.stl"));
            let (v, z) = closed_volume_mm3(&path);
            let err = (v - exact) / exact;
            assert!(
                v > 0.0 && err.abs() < 1e-3,
                "{}: volume {v} mm³ vs {exact} mm³",
                path.display()
            );
            // millimetres, segment frame: the solid spans the cuff's axial width
            assert!(
                (z[0] - (axial_mm - 20.0)).abs() < 1e-3 && (z[1] - (axial_mm + 20.0)).abs() < 1e-3,
                "{}: z range {z:?} mm",
                path.display()
            );
        }
    }
    assert!(out.join("summary.json").exists());
}

#[test]
fn run_without_stl_writes_no_stl() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let o = cuff(&[
        "run",
        s(&designs("h3-shank.ron")),
        "--out",
        s(&out),
        "--no-pictures",
    ]);
    assert!(o.status.success());
    let stls = std::fs::read_dir(&out)
        .expect("out exists")
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "stl"))
        .count();
    assert_eq!(stls, 0);
}

#[test]
fn run_stl_on_an_unprintable_shell_exits_2_writing_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(designs("h3-shank.ron"))
        .expect("scene")
        .replacen("shell_thickness_mm: 5.0", "shell_thickness_mm: 0.0001", 1);
    let scene = dir.path().join("thin.ron");
    std::fs::write(&scene, text).expect("write scene");
    let out = dir.path().join("out");
    let o = cuff(&["run", s(&scene), "--out", s(&out), "--stl"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {stderr}");
    // 0.1 µm is below the scene's 1 µm floor for any length (the smallest printable feature
    // too), so validation refuses it, naming the cuff's field and the range.
    assert!(
        stderr.contains("cuffs[0].shell_thickness_mm") && stderr.contains("[0.001, 100] mm"),
        "{stderr}"
    );
    assert!(!out.exists(), "nothing is written on bad input");
}
