//! End-to-end: `report.html` in the output folders of `cuff run`, `cuff optimise` and
//! `cuff population` (the browser tests open it; these read its data): the same inputs give
//! the same bytes, its cells are the CSV's, `--no-report` leaves it out.

mod common;
use common::{cuff, designs, json, s};
use std::path::Path;

const SCENE: &str = r#"Scene(
    name: "report cli test",
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [Cuff(name: "back cuff", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(youngs_modulus_kpa: 800.0, poisson: 0.1, thickness_mm: 5.0)])],
    straps: [Strap(cuff: "back cuff", width_mm: 40.0, tension_n: 39.2)],
    load_cases: [LoadCase(name: "push", force_n: (20.0, 0.0, 0.0))],
    fidelity: Fast,
)"#;

/// The JSON the page draws (its `#cuff-data` script element).
fn page_data(html: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"cuff-data\">";
    let start = html.find(open).expect("the data element") + open.len();
    let end = start + html[start..].find("</script>").expect("it closes");
    serde_json::from_str(&html[start..end]).expect("valid JSON")
}

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "status {:?}\n{}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn a_run_writes_one_self_contained_deterministic_page_holding_the_csv_cells() {
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, SCENE).expect("write scene");
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    ok(&cuff(&["run", s(&scene), "--out", s(&a)]));
    ok(&cuff(&["run", s(&scene), "--out", s(&b), "--no-pictures"]));
    let html = std::fs::read_to_string(a.join("report.html")).expect("report.html");
    let again = std::fs::read_to_string(b.join("report.html")).expect("report.html");
    assert!(html == again, "two runs of one scene wrote different pages");
    // everything inline: no script or style from elsewhere
    for outside in ["<script src", "<link ", "import(\"http", "import('http"] {
        assert!(!html.contains(outside), "the page loads {outside}");
    }
    assert_eq!(html.matches("id=\"three-src\"").count(), 1);
    let data = page_data(&html);
    assert_eq!(data["kind"], "run");
    let d = &data["design"];
    assert!(
        d["summary"].get("solve_seconds").is_none(),
        "a timing in the page"
    );
    let summary = json(&a.join("summary.json"));
    assert_eq!(d["summary"]["cuffs"], summary["cuffs"]);
    assert_eq!(d["summary"]["load_cases"], summary["load_cases"]);
    // the cells are the CSV's rows
    let csv = std::fs::read_to_string(a.join("pressure_back_cuff.csv")).expect("the CSV");
    let cells = &d["cuffs"][0];
    let p = cells["pressure_kpa"].as_array().expect("pressures");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(p.len(), rows.len());
    for (row, p) in rows.iter().zip(p) {
        let csv_p: f64 = row
            .split(',')
            .nth(9)
            .expect("pressure_kpa")
            .parse()
            .expect("number");
        let page_p = p.as_f64().expect("number");
        assert!(
            (csv_p - page_p).abs() <= 1e-9 * csv_p.abs().max(1.0),
            "{csv_p} vs {page_p}"
        );
    }
    // the skin mesh names cells that exist, and some vertices lie under the cuff
    let limb = &d["limb"];
    let n_vertices = limb["positions_mm"].as_array().expect("positions").len() / 3;
    let cell = limb["cell"].as_array().expect("cells");
    assert_eq!(cell.len(), n_vertices);
    let under = cell.iter().filter(|c| c.as_i64() >= Some(0)).count();
    assert!(
        under > 0
            && cell
                .iter()
                .all(|c| c.as_i64().is_some_and(|k| k < p.len() as i64))
    );
    // --no-report leaves it out
    let none = dir.path().join("none");
    ok(&cuff(&["run", s(&scene), "--out", s(&none), "--no-report"]));
    assert!(none.join("summary.json").is_file() && !none.join("report.html").exists());
}

/// The population test's shipped file with `limbs` limbs and its scan paths made absolute.
fn small_population(dir: &Path, limbs: usize) -> std::path::PathBuf {
    let text = std::fs::read_to_string(designs("shank-population.ron")).expect("shipped");
    let scans = designs("scans");
    let text: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("limbs:") {
                format!("    limbs: {limbs},")
            } else if l.trim_start().starts_with("robust_limbs:") {
                String::new()
            } else {
                l.replace("\"scans/", &format!("\"{}/", s(&scans)))
            }
        })
        .collect();
    let path = dir.join("pop.ron");
    std::fs::write(&path, text.join("\n")).expect("write the population");
    path
}

#[test]
fn a_population_page_holds_every_limb_and_the_worst_served() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = small_population(dir.path(), 4);
    let out = dir.path().join("out");
    let design = designs("h3-shank.ron");
    let args = [
        "population",
        s(&design),
        s(&pop),
        "--fidelity",
        "Fast",
        "--no-pictures",
    ];
    ok(&cuff(&[&args[..], &["--out", s(&out)]].concat()));
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    let data = page_data(&html);
    assert_eq!(data["kind"], "population");
    assert_eq!(data["limbs"].as_array().map(Vec::len), Some(4));
    assert_eq!(data["summary"], json(&out.join("summary.json")));
    let none = dir.path().join("none");
    ok(&cuff(
        &[&args[..], &["--out", s(&none), "--no-report"]].concat(),
    ));
    assert!(!none.join("report.html").exists());
}

#[test]
fn an_optimise_page_holds_the_design_before_and_after() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let space = designs("h3-shank-space.ron");
    let o = cuff(&[
        "optimise",
        s(&space),
        "--out",
        s(&out),
        "--max-evals",
        "28",
        "--threads",
        "2",
        "--no-pictures",
    ]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let html = std::fs::read_to_string(out.join("report.html")).expect("report.html");
    let data = page_data(&html);
    assert_eq!(data["kind"], "optimise");
    let summary = json(&out.join("summary.json"));
    for side in ["before", "after"] {
        let peak = data[side]["summary"]["cuffs"][0]["peak_pressure_kpa"].as_f64();
        assert_eq!(
            peak,
            summary[side]["cuffs"][0]["peak_pressure_kpa"].as_f64(),
            "{side}"
        );
    }
    assert_eq!(data["summary"]["parameters"], summary["parameters"]);
    assert!(data["summary"].get("wall_seconds").is_none());
}
