//! The injury and comfort limits through `cuff run` (issue 24, item 3; `docs/limits.md`): the
//! thresholds and per-cuff measures in summary.json, the area above 4.3 kPa against the pressure
//! CSV's own cells, the deep-tissue margin at the scene's wear time, and the text.

mod common;
use common::{cuff, designs, json, s};

/// `(area mm², pressure kPa)` of every cell of a pressure CSV.
fn cells(csv: &str) -> Vec<(f64, f64)> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let (a, p) = (col("area_mm2"), col("pressure_kpa"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[a].parse().expect("area"), f[p].parse().expect("pressure"))
        })
        .collect()
}

#[test]
fn tissue_run_reports_the_limits_and_the_area_above_matches_the_csv() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let o = cuff(&[
        "run",
        s(&designs("h3-shank-tissue.ron")),
        "--out",
        s(&out),
        "--no-report",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("limits (wear time 1.0 h)"), "{text}");
    assert!(
        text.contains("against the deep-tissue-injury threshold 32.0 kPa"),
        "{text}"
    );
    let sum = json(&out.join("summary.json"));
    let t = &sum["limits"];
    assert_eq!(t["wear_time_h"].as_f64(), Some(1.0));
    assert_eq!(t["capillary_closing_kpa"].as_f64(), Some(4.3));
    assert_eq!(t["discomfort_onset_kpa"].as_f64(), Some(13.7));
    assert_eq!(t["pain_onset_kpa"].as_f64(), Some(52.9));
    let dti = t["dti_threshold_kpa"].as_f64().expect("dti");
    assert!((dti - 32.0).abs() < 1e-3, "{dti}");
    for c in sum["cuffs"].as_array().expect("cuffs") {
        let name = c["name"].as_str().expect("name");
        let l = &c["limits"];
        let cap = &l["capillary_closing"];
        let above = cap["area_above_mm2"].as_f64().expect("area above");
        let active = c["active_area_mm2"].as_f64().expect("active");
        assert!(above > 0.0 && above <= active, "{name}: {above} > {active}");
        // the same area from the CSV's cells (9 decimals of mm² and kPa)
        let csv = std::fs::read_to_string(out.join(format!("pressure_{name}.csv"))).expect("csv");
        let cells = cells(&csv);
        let from_csv: f64 = cells.iter().filter(|(_, p)| *p > 4.3).map(|(a, _)| a).sum();
        assert!(
            (above - from_csv).abs() <= 1e-6 * above,
            "{name}: {above} against {from_csv} mm² from the CSV"
        );
        // the share is of the cuff's whole surface, and equals the older 4.3 kPa key
        let total: f64 = cells.iter().map(|(a, _)| a).sum();
        let pct = cap["area_above_pct"].as_f64().expect("pct");
        assert!(
            (pct - 100.0 * from_csv / total).abs() < 1e-6,
            "{name}: {pct}"
        );
        let old = c["area_fraction_above_4_3_kpa"].as_f64().expect("old key");
        assert!(
            (pct - 100.0 * old).abs() < 1e-9,
            "{name}: {pct} against {old}"
        );
        // the worst margin: threshold − peak, for every limit
        let peak = c["peak_pressure_kpa"].as_f64().expect("peak");
        for key in [
            "capillary_closing",
            "discomfort_onset",
            "pain_onset",
            "deep_tissue_injury",
        ] {
            let m = &l[key];
            let thr = m["threshold_kpa"].as_f64().expect("threshold");
            let margin = m["margin_kpa"].as_f64().expect("margin");
            assert!((margin - (thr - peak)).abs() < 1e-9, "{name} {key}");
        }
        // the soft-tissue rung: the bone's pressure against the DTI threshold at 1 h
        let d = &c["deep_tissue"];
        let bone = d["bone_pressure_kpa"].as_f64().expect("bone pressure");
        let margin = d["dti_margin_kpa"].as_f64().expect("dti margin");
        assert!((margin - (dti - bone)).abs() < 1e-9, "{name}: {margin}");
        assert!(
            margin > 0.0,
            "{name}: 20.7 kPa at the fibula is within 32 kPa"
        );
        assert!(d["max_compressive_strain"].as_f64().expect("strain") > 0.0);
    }
    // every load case's cuffs carry the measures too
    let lc = &sum["load_cases"][0]["cuffs"][0]["limits"]["pain_onset"];
    assert!(lc["margin_kpa"].as_f64().is_some());
    let png = std::fs::read(out.join("pressure_distal.png")).expect("the map with its contours");
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn a_longer_wear_time_lowers_the_dti_threshold_below_the_bone_pressure() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(designs("h3-shank-tissue.ron")).expect("scene");
    // after 4 h the threshold is at its 9 kPa plateau, below the 20.7 kPa at the fibula
    let text = text.replacen("fidelity:", "wear_time_h: 4.0,\n    fidelity:", 1);
    assert!(
        text.contains("wear_time_h: 4.0"),
        "the scene names a fidelity"
    );
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, text).expect("write");
    let out = dir.path().join("out");
    let o = cuff(&[
        "run",
        s(&scene),
        "--out",
        s(&out),
        "--no-pictures",
        "--no-report",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sum = json(&out.join("summary.json"));
    assert_eq!(sum["limits"]["wear_time_h"].as_f64(), Some(4.0));
    let dti = sum["limits"]["dti_threshold_kpa"].as_f64().expect("dti");
    assert!((dti - 9.0).abs() < 1e-3, "{dti}");
    let d = &sum["cuffs"][0]["deep_tissue"];
    assert!(d["dti_margin_kpa"].as_f64().expect("margin") < 0.0);
    assert!(String::from_utf8_lossy(&o.stdout).contains("EXCEEDED"));
}

#[test]
fn a_wear_time_out_of_range_is_an_input_error_naming_field_and_range() {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = std::fs::read_to_string(designs("h3-shank-tissue.ron")).expect("scene");
    let text = text.replacen("fidelity:", "wear_time_h: 48.0,\n    fidelity:", 1);
    let scene = dir.path().join("s.ron");
    std::fs::write(&scene, text).expect("write");
    let o = cuff(&["run", s(&scene), "--out", s(&dir.path().join("out"))]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("wear_time_h") && err.contains("(0, 24] h"),
        "{err}"
    );
}
