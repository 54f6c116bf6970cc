//! `cuff optimise designs/openlimb-rectify-space.ron`: rectifying the soft custom cuffs of
//! `openlimb-custom.ron` for its patient in one command. A short search (60 evaluations at the
//! space's Fast, the particle swarm's first generations) must already hold every load case, lower
//! the worst skin peak by a third and each cuff's secured peak, and write the rectified scene, its
//! STL shells and foam and the standoff maps before and after.

mod common;
use common::{cuff, designs, json, s};

#[test]
fn the_shipped_rectify_space_rectifies_the_soft_custom_cuffs_in_one_command() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("rectify");
    let o = cuff(&[
        "optimise",
        s(&designs("openlimb-rectify-space.ron")),
        "--max-evals",
        "60",
        "--no-report",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sum = json(&out.join("summary.json"));
    let (before, after) = (&sum["before"], &sum["after"]);
    assert_eq!(before["status"], "solved", "{before}");
    assert_eq!(after["status"], "solved", "{after}");
    // held: no separation, no slip, travel within the default 10 mm
    assert_eq!(after["constraints_met"], true, "{after}");
    let worst = |d: &serde_json::Value| d["worst_peak_pressure_kpa"].as_f64().expect("kPa");
    assert!(
        worst(after) < 0.7 * worst(before),
        "worst peak {} → {} kPa",
        worst(before),
        worst(after)
    );
    let cuffs = |d: &serde_json::Value| d["cuffs"].as_array().expect("cuffs").clone();
    for (b, a) in cuffs(before).iter().zip(&cuffs(after)) {
        let peak = |c: &serde_json::Value| c["peak_pressure_kpa"].as_f64().expect("kPa");
        assert!(
            peak(a) < peak(b),
            "{}: {} → {} kPa",
            b["name"],
            peak(b),
            peak(a)
        );
    }
    let best = std::fs::read_to_string(out.join("best.ron")).expect("best.ron");
    assert!(
        best.contains("Reduction(") && best.contains("ThinnestTissue"),
        "{best}"
    );
    for name in ["distal", "proximal"] {
        for file in [
            format!("shell_{name}.stl"),
            format!("foam_{name}.stl"),
            format!("standoff_before_{name}.png"),
            format!("standoff_after_{name}.png"),
            format!("pressure_after_{name}.png"),
        ] {
            assert!(out.join(&file).is_file(), "{file} not written");
        }
    }
}
