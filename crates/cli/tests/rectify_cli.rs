//! `cuff optimise designs/openlimb-rectify-space.ron`: rectifying the soft custom cuffs of
//! `openlimb-custom.ron` for its patient in one command. A short search (60 evaluations at the
//! space's Fast, the particle swarm's first generations) must already hold every load case, lower
//! the worst skin peak by a third and each cuff's secured peak, and write the rectified scene, its
//! STL shells and foam and the standoff maps before and after (exiting 1 if its best design
//! misses the space's uniformity limit, as `cuff optimise` does for any unmet constraint).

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
    // exit 1: the best design misses a constraint (in 60 evaluations, the uniformity limit)
    let code = met_or_missed(&o);
    let sum = json(&out.join("summary.json"));
    let (before, after) = (&sum["before"], &sum["after"]);
    assert_eq!(before["status"], "solved", "{before}");
    assert_eq!(after["status"], "solved", "{after}");
    assert_eq!(after["constraints_met"], code == Some(0), "{after}");
    // held: no separation, no slip, travel within the default 10 mm
    assert_eq!(after["separations"], 0, "{after}");
    assert_eq!(after["slips"], 0, "{after}");
    assert!(
        after["max_displacement_mm"].as_f64().expect("mm") <= 10.0,
        "{after}"
    );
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

/// `cuff optimise`'s exit code, which must be 0 (the result meets the space's constraints) or 1
/// (it misses one, and says so).
fn met_or_missed(o: &std::process::Output) -> Option<i32> {
    let code = o.status.code();
    assert!(
        matches!(code, Some(0 | 1)),
        "{code:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    code
}

/// `cuff run SCENE --json` (no pictures): its summary.
fn run_summary(scene: &std::path::Path, out: &std::path::Path) -> serde_json::Value {
    let o = cuff(&[
        "run",
        s(scene),
        "--no-pictures",
        "--no-report",
        "--out",
        s(out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    json(&out.join("summary.json"))
}

/// Issue 24's row of one limb, per cuff: the rectified cuff's secured peak at least 3× below
/// the generic cuff's and at most `allow(name).0` × its own mean active pressure, its
/// bone-surface pressure below the skin copy's, its largest tissue strain below the skin copy's
/// plus `allow(name).1`.
fn assert_issue_row(
    after: &serde_json::Value,
    generic: &serde_json::Value,
    copy: &serde_json::Value,
    allow: impl Fn(&str) -> (f64, f64),
) {
    let (r, g, c) = (per_cuff(after), per_cuff(generic), per_cuff(copy));
    for (((name, r), (_, g)), (_, c)) in r.iter().zip(&g).zip(&c) {
        let [peak, mean, bone, strain] = *r;
        let (uniformity, strain_allowance) = allow(name);
        assert!(
            3.0 * peak <= g[0],
            "{name}: peak {peak:.2} kPa, generic {:.2}",
            g[0]
        );
        assert!(
            peak <= uniformity * mean,
            "{name}: peak {peak:.2}, mean {mean:.2} kPa"
        );
        assert!(
            bone < c[2],
            "{name}: bone {bone:.2} kPa, skin copy {:.2}",
            c[2]
        );
        assert!(
            strain < c[3] + strain_allowance,
            "{name}: strain {strain:.3}, skin copy {:.3}",
            c[3]
        );
    }
}

/// What issue 24 asks of a rectified cuff, per cuff: `(peak, mean active, bone pressure, strain)`.
fn per_cuff(sum: &serde_json::Value) -> Vec<(String, [f64; 4])> {
    let f = |c: &serde_json::Value, k: &str| c[k].as_f64().unwrap_or(f64::NAN);
    sum["cuffs"]
        .as_array()
        .expect("cuffs")
        .iter()
        .map(|c| {
            let d = &c["deep_tissue"];
            (
                c["name"].as_str().expect("name").to_string(),
                [
                    f(c, "peak_pressure_kpa"),
                    f(c, "mean_active_pressure_kpa"),
                    f(d, "bone_pressure_kpa"),
                    f(d, "max_compressive_strain"),
                ],
            )
        })
        .collect()
}

/// Issue 24's done-when on the soft mean limb, through the user's path: the shipped space at its
/// own budget (400 evaluations at Fast, its 20 best re-ranked at Balanced), then `cuff run` of
/// its best.ron (at the scene's Balanced, from the output folder: the scan path is rebased
/// there), of the generic cuffs and of the skin copy, all at the shipped 39.2 N. Measured
/// (docs/rectification.md): secured peaks 17.5 / 15.1 kPa against the generic cuffs'
/// 72.5 / 46.2 (4.14× / 3.06×), each 1.99× its own mean active pressure; bone-surface pressure
/// 26.0 / 12.0 kPa against the skin copy's 30.3 / 12.9; every load case held. The largest
/// tissue strain is 47.4 % against 54.1 % on the distal cuff, but 18.3 % against 17.2 % on the
/// proximal one at Balanced, so the test holds the proximal cuff there to what was measured (at
/// most 1.5 percentage points above the skin copy's) and says so. Why, checked at Reference:
/// the skin copy's proximal strain sits at its sharp wrap edge, a stress singularity of a rigid
/// edge on soft tissue, and doubles with the finer mesh (34.4 %), while the rectified cuff's,
/// whose edges roll away, stays at 18.3 %: where the mesh resolves it, the rectified strain is
/// well below the skin copy's.
#[test]
fn the_shipped_rectify_space_meets_the_issue_on_the_soft_mean_limb() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("rectify");
    let o = cuff(&[
        "optimise",
        s(&designs("openlimb-rectify-space.ron")),
        "--no-report",
        "--no-pictures",
        "--out",
        s(&out),
    ]);
    // exit 1: the proximal strain at Balanced (below) misses the space's "no deeper than the
    // skin copy", and `cuff optimise` says so
    let code = met_or_missed(&o);
    let sum = json(&out.join("summary.json"));
    assert_eq!(
        sum["after"]["constraints_met"],
        code == Some(0),
        "{}",
        sum["after"]
    );
    let after = run_summary(&out.join("best.ron"), &dir.path().join("after"));
    assert_eq!(after["held"], true);
    for lc in after["load_cases"].as_array().expect("load cases") {
        for c in lc["cuffs"].as_array().expect("cuffs") {
            assert_eq!(c["separated"], false, "{}: {}", lc["name"], c["name"]);
            assert_eq!(c["slipped"], false, "{}: {}", lc["name"], c["name"]);
        }
    }
    let generic = run_summary(
        &designs("openlimb-generic.ron"),
        &dir.path().join("generic"),
    );
    let copy = run_summary(&designs("openlimb-custom.ron"), &dir.path().join("copy"));
    // the proximal cuff's strain: the measured, not the target (see above)
    assert_issue_row(&after, &generic, &copy, |name| {
        (2.0, if name == "proximal" { 0.015 } else { 0.0 })
    });
    // the same two at Reference: the skin copy's singular edge strain grows (> 10 points), the
    // rectified one's stays (< 1 point), and is below the skin copy's there
    let at_reference = |scene: &std::path::Path, name: &str| {
        let text = std::fs::read_to_string(scene).expect("scene");
        assert!(text.contains("fidelity: Balanced"), "{name}");
        let fine = scene.with_file_name(format!("{name}-reference.ron"));
        std::fs::write(
            &fine,
            text.replace("fidelity: Balanced", "fidelity: Reference"),
        )
        .expect("write");
        run_summary(&fine, &dir.path().join(format!("{name}-reference")))
    };
    let copy_in_dir = dir.path().join("openlimb-custom.ron");
    let text = std::fs::read_to_string(designs("openlimb-custom.ron")).expect("scene");
    let rebased = text.replace("\"scans/", &format!("\"{}/", s(&designs("scans"))));
    std::fs::write(&copy_in_dir, rebased).expect("write");
    let strain = |sum: &serde_json::Value| per_cuff(sum)[1].1[3];
    let (after_ref, copy_ref) = (
        at_reference(&out.join("best.ron"), "after"),
        at_reference(&copy_in_dir, "copy"),
    );
    assert!(
        strain(&copy_ref) > strain(&copy) + 0.10,
        "{} → {}",
        strain(&copy),
        strain(&copy_ref)
    );
    assert!(
        (strain(&after_ref) - strain(&after)).abs() < 0.01,
        "{} → {}",
        strain(&after),
        strain(&after_ref)
    );
    assert!(
        strain(&after_ref) < strain(&copy_ref),
        "{} vs {}",
        strain(&after_ref),
        strain(&copy_ref)
    );
}

/// `base` (a shipped scene on the OpenLimbTT mean limb) with its limb swapped for the shape
/// model's mode 1 at −2 SD (a normalised mesh, read at full size with `scale: 380.8`) and
/// `scale` as given, written in `dir`.
fn minus_2sd_scene(dir: &std::path::Path, base: &str, scale: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(designs(base)).expect("scene");
    let mean = "file: \"scans/openlimb-tt-2025-04/mean-limb-full-size.stl\",\n        units: Mm,";
    assert!(text.contains(mean));
    let mesh = designs("scans/openlimb-tt-2025-04/normalised-1m20.stl");
    let swapped = text.replace(
        mean,
        &format!(
            "file: {:?},\n        units: Mm,\n        scale: {scale},",
            s(&mesh)
        ),
    );
    let path = dir.join(format!("minus-2sd-{scale}-{base}"));
    std::fs::write(&path, swapped).expect("write");
    path
}

#[test]
fn a_normalised_shape_model_limb_is_read_at_full_size_and_a_bad_scale_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let o = cuff(&[
        "run",
        s(&minus_2sd_scene(dir.path(), "openlimb-custom.ron", "0.0")),
        "--out",
        s(dir.path()),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("limb.scale") && err.contains("(0, 10000]"),
        "{err}"
    );
    let sum = run_summary(
        &minus_2sd_scene(dir.path(), "openlimb-custom.ron", "380.8"),
        &dir.path().join("run"),
    );
    // the skin's length: 215.3 mm measured for this file (designs/scans/openlimb-tt-2025-04)
    let skin = &sum["scan"]["bodies"][0]["extent_mm"];
    let z = skin[2].as_f64().expect("mm");
    assert!((z - 215.3).abs() < 0.5, "{skin}");
    assert_eq!(sum["held"], true);
}

/// The shipped space unchanged on another patient (only `limb:` swapped, given with `--base`):
/// the shape model's short limb (mode 1, −2 SD), where the old fixed cuff positions left the
/// distal cuff half off its foam. Measured (docs/rectification.md): secured peaks 19.7 / 13.6 kPa
/// against the generic cuffs' 75.9 / 61.4 (3.85× / 4.51×), 2.00× and 1.89× their own means,
/// bone-surface pressure 19.6 / 9.3 kPa against the skin copy's 25.1 / 10.8, tissue strain
/// 30.6 / 15.3 % against 44.1 / 15.6 %, every load case held: every target of the issue, and
/// `cuff optimise` exits 0 (the re-ranked design meets the space's limits at Balanced).
#[test]
fn the_shipped_rectify_space_on_the_short_shape_model_limb() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = minus_2sd_scene(dir.path(), "openlimb-custom.ron", "380.8");
    let out = dir.path().join("rectify");
    let o = cuff(&[
        "optimise",
        s(&designs("openlimb-rectify-space.ron")),
        "--base",
        s(&base),
        "--no-report",
        "--no-pictures",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let after = run_summary(&out.join("best.ron"), &dir.path().join("after"));
    assert_eq!(after["held"], true);
    let generic = run_summary(
        &minus_2sd_scene(dir.path(), "openlimb-generic.ron", "380.8"),
        &dir.path().join("generic"),
    );
    let copy = run_summary(&base, &dir.path().join("copy"));
    assert_issue_row(&after, &generic, &copy, |_| (2.0, 0.0));
    // its distal cuff's peak is inside the map (19.7 kPa; 18.5 on the trim line), unflagged;
    // the generic distal cuff's sits on its trim line
    assert!(
        after["cuffs"][0].get("peak_on_trim_line").is_none(),
        "{}",
        after["cuffs"][0]
    );
    assert_eq!(generic["cuffs"][0]["peak_on_trim_line"], true);
}

/// On the soft-tissue rung a cuff whose peak cell is on its trim line (an edge that bears) is
/// flagged in the text and `summary.json`: the generic H3-like cuffs on the soft mean limb peak
/// on their axial ends (72.5 / 46.2 kPa at Balanced, 91.7 / 58.4 at Reference:
/// docs/rectification.md). A rigid limb has no such note (its Winkler pressure is local, not
/// singular at an edge), and the key is left out.
#[test]
fn a_soft_tissue_peak_on_the_trim_line_is_flagged() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (scene, flagged) in [("openlimb-generic.ron", true), ("h3-shank.ron", false)] {
        let out = dir.path().join(scene);
        let o = cuff(&[
            "run",
            s(&designs(scene)),
            "--no-pictures",
            "--no-report",
            "--out",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8_lossy(&o.stdout);
        let sum = json(&out.join("summary.json"));
        for c in sum["cuffs"].as_array().expect("cuffs") {
            let name = c["name"].as_str().expect("name");
            let note = format!("note: {name}'s peak is on its trim line");
            assert_eq!(text.contains(&note), flagged, "{scene}: {text}");
            let key = c.get("peak_on_trim_line");
            assert_eq!(key.is_some(), flagged, "{scene}: {c}");
            if flagged {
                assert_eq!(key, Some(&serde_json::Value::Bool(true)));
            }
        }
    }
}
