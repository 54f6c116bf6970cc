//! The soft-tissue rung's pressure maps on the user's path: no stripes (empty cells between
//! loaded neighbours) on the shipped tissue scenes and on a scanned limb with its bones, and the
//! securing's P95 and active area the same at Balanced and Reference.

mod common;
use common::{cuff, designs, json, s};
use std::collections::BTreeMap;
use std::path::Path;

/// A map: pressure \[kPa\] by (axial index, arc index), from a pressure CSV.
fn map(path: &Path) -> BTreeMap<(usize, usize), f64> {
    let text = std::fs::read_to_string(path).expect("the pressure CSV");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
    let (a, z, p) = (col("arc_mm"), col("axial_mm"), col("pressure_kpa"));
    let rows: Vec<(f64, f64, f64)> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |i: usize| f[i].parse::<f64>().expect("a number");
            (v(a), v(z), v(p))
        })
        .collect();
    // the grid's rows and columns by their order (a conforming grid's arc positions differ from
    // row to row, so columns are counted along each row)
    let mut axial: Vec<f64> = rows.iter().map(|r| r.1).collect();
    axial.sort_by(f64::total_cmp);
    axial.dedup();
    let mut out = BTreeMap::new();
    for (ri, &z0) in axial.iter().enumerate() {
        let mut row: Vec<&(f64, f64, f64)> = rows.iter().filter(|r| r.1 == z0).collect();
        row.sort_by(|u, v| u.0.total_cmp(&v.0));
        for (ci, r) in row.iter().enumerate() {
            out.insert((ri, ci), r.2);
        }
    }
    out
}

/// Empty cells with loaded neighbours on both sides (round the arc or along the axis), over
/// the loaded cells.
fn stripe_fraction(m: &BTreeMap<(usize, usize), f64>) -> (f64, usize) {
    let loaded = |k: (usize, usize)| m.get(&k).is_some_and(|&p| p > 0.0);
    let mut holes = 0;
    for (&(r, c), &p) in m {
        if p > 0.0 || r == 0 || c == 0 {
            continue;
        }
        if (loaded((r, c - 1)) && loaded((r, c + 1))) || (loaded((r - 1, c)) && loaded((r + 1, c)))
        {
            holes += 1;
        }
    }
    let n = m.values().filter(|&&p| p > 0.0).count();
    (holes as f64 / n.max(1) as f64, n)
}

/// Run `scene` into `out` and check every pressure map it wrote.
fn check_no_stripes(scene: &Path, out: &Path) {
    let o = cuff(&["run", s(scene), "--out", s(out), "--no-report"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sum = json(&out.join("summary.json"));
    for c in sum["cuffs"].as_array().expect("cuffs") {
        assert_eq!(c["model"], "SoftTissue", "{}", c["model_reason"]);
    }
    let mut maps = 0;
    for e in std::fs::read_dir(out).expect("out") {
        let p = e.expect("entry").path();
        let name = p
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("")
            .to_string();
        if name.starts_with("pressure_") && name.ends_with(".csv") {
            let (f, n) = stripe_fraction(&map(&p));
            eprintln!(
                "{}: {name}: {n} loaded cells, {:.3} % empty between loaded neighbours",
                scene.display(),
                100.0 * f
            );
            assert!(n > 0, "{name}: nothing loaded");
            assert!(
                f < 0.01,
                "{name}: {:.2} % of the contact is striped",
                100.0 * f
            );
            maps += 1;
        }
    }
    assert!(maps > 0, "no pressure map in {}", out.display());
}

#[test]
fn the_shipped_tissue_scenes_have_no_striped_maps() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (i, name) in [
        "h3-shank-tissue.ron",
        "h3-shank-tissue-custom.ron",
        "fe-tissue-conforming.ron",
    ]
    .iter()
    .enumerate()
    {
        check_no_stripes(&designs(name), &dir.path().join(format!("out-{i}")));
    }
}

#[test]
fn a_scanned_limb_with_its_bones_has_no_striped_map() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (i, name) in ["openlimb-custom.ron", "openlimb-generic.ron"]
        .iter()
        .enumerate()
    {
        // the shipped scan scenes are soft: the scan's own bone bodies under a tissue block
        let text = std::fs::read_to_string(designs(name)).expect("design");
        assert!(text.contains("tissue: ("), "{name}: no tissue block");
        check_no_stripes(&designs(name), &dir.path().join(format!("out-{i}")));
    }
}

/// `h3-shank-tissue.ron` securing only (no load cases, curves or sensors) at `fidelity`.
fn securing_only(fidelity: &str) -> String {
    let text = std::fs::read_to_string(designs("h3-shank-tissue.ron")).expect("design");
    let cut = text.find("    ramp_steps:").expect("the ramp steps");
    format!(
        "{}    ramp_steps: 10,\n)\n",
        text[..cut].replace("fidelity: Balanced", &format!("fidelity: {fidelity}"))
    )
}

#[test]
fn balanced_and_reference_agree_in_p95_mean_and_active_area() {
    let dir = tempfile::tempdir().expect("tempdir");
    let mut got = Vec::new();
    for fidelity in ["Balanced", "Reference"] {
        let scene = dir.path().join(format!("{fidelity}.ron"));
        std::fs::write(&scene, securing_only(fidelity)).expect("write");
        let out = dir.path().join(fidelity);
        let o = cuff(&["run", s(&scene), "--out", s(&out), "--no-report"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        got.push(json(&out.join("summary.json")));
    }
    for ci in 0..2 {
        let v = |k: usize, f: &str| got[k]["cuffs"][ci][f].as_f64().expect(f);
        for (field, bound) in [
            ("p95_pressure_kpa", 0.05),
            ("mean_active_pressure_kpa", 0.05),
            ("active_area_fraction", 0.05),
        ] {
            let (b, r) = (v(0, field), v(1, field));
            eprintln!(
                "cuff {ci} {field}: Balanced {b:.3}, Reference {r:.3} ({:+.2} %)",
                100.0 * (b / r - 1.0)
            );
            assert!(
                (b / r - 1.0).abs() < bound,
                "cuff {ci} {field}: {b} against {r}"
            );
        }
    }
    let travel = |k: usize| got[k]["limb_displacement_mm"][0].as_f64().expect("x");
    assert!(
        (travel(0) / travel(1) - 1.0).abs() < 0.01,
        "{} {}",
        travel(0),
        travel(1)
    );
}
