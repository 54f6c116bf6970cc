//! `cuff population` end to end: one limb against a plain `cuff run` of it, shards merged
//! against the unsharded run, `--limb`, `--custom`, and bad input.

mod common;

use common::{cuff, designs, json, s};
use std::path::{Path, PathBuf};

/// A shipped population file with its limb count (and robust subsample) changed, written into
/// `dir`; data paths made absolute (into this repository's designs/).
fn population(dir: &Path, shipped: &str, limbs: usize) -> PathBuf {
    let text = std::fs::read_to_string(designs(shipped)).expect("shipped population");
    let scans = designs("scans");
    let text = text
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
        .collect::<Vec<_>>()
        .join("\n");
    let path = dir.join(format!("{limbs}-{shipped}"));
    std::fs::write(&path, text).expect("write the population");
    path
}

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "status {:?}\nstdout {}\nstderr {}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// The header and first row of a limbs.csv as (column, value) pairs.
fn first_row(dir: &Path) -> Vec<(String, String)> {
    let t = std::fs::read_to_string(dir.join("limbs.csv")).expect("limbs.csv");
    let mut l = t.lines();
    let h: Vec<String> = l
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let r: Vec<String> = l
        .next()
        .expect("a row")
        .split(',')
        .map(String::from)
        .collect();
    h.into_iter().zip(r).collect()
}

fn field(row: &[(String, String)], name: &str) -> f64 {
    row.iter()
        .find(|(h, _)| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .1
        .parse()
        .unwrap_or_else(|_| panic!("{name} is not a number"))
}

/// The figures of a `cuff run` summary, as the population computes them (kPa, mm).
fn run_figures(summary: &serde_json::Value) -> (f64, f64, f64, f64) {
    let num = |v: &serde_json::Value| v.as_f64().expect("a number");
    let secured = summary["cuffs"]
        .as_array()
        .expect("cuffs")
        .iter()
        .map(|c| num(&c["peak_pressure_kpa"]))
        .fold(0.0, f64::max);
    let (mut peak, mut cop, mut disp) = (secured, 0.0f64, 0.0f64);
    for lc in summary["load_cases"].as_array().expect("load cases") {
        let d: Vec<f64> = lc["limb_displacement_mm"]
            .as_array()
            .expect("displacement")
            .iter()
            .map(num)
            .collect();
        disp = disp.max((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
        for c in lc["cuffs"].as_array().expect("cuffs") {
            peak = peak.max(num(&c["peak_pressure_kpa"]));
            if let Some(v) = c["cop_shift_mm"].as_array() {
                cop = cop.max(num(&v[0]).hypot(num(&v[1])));
            }
        }
    }
    (peak, secured, cop, disp)
}

/// A population of one limb equals a plain `cuff run` of that limb's scene (written by
/// `--limb 0`), and its own custom cuff a plain run of `--limb 0 --custom 1`'s second scene: the
/// peaks to the byte, the CoP shift and displacement to 1e-12 (the run's JSON gives their
/// components in mm, whose norm can differ from the norm in metres in the last ulp).
fn one_limb_equals_a_plain_run(design: &str, shipped_population: &str) {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = population(dir.path(), shipped_population, 1);
    let out = dir.path().join("pop");
    let (d, p, o) = (designs(design), pop.clone(), out.clone());
    let args = ["population", s(&d), s(&p), "--out", s(&o), "--custom", "1"];
    ok(&cuff(&[&args[..], &["--no-pictures"]].concat()));
    ok(&cuff(&[&args[..], &["--limb", "0"]].concat()));
    // at another fidelity, the scene written is at that fidelity, and says so
    let fast = dir.path().join("fast");
    let (d, p, f) = (designs(design), pop.clone(), fast.clone());
    let flags = ["--limb", "0", "--fidelity", "Fast"];
    ok(&cuff(
        &[&["population", s(&d), s(&p), "--out", s(&f)][..], &flags].concat(),
    ));
    let text = std::fs::read_to_string(fast.join("limb-00000.ron")).expect("scene");
    assert!(
        text.contains("fidelity: Fast") && text.contains("--limb 0 --fidelity Fast`"),
        "{design}: {}",
        &text[..400.min(text.len())]
    );
    let row = first_row(&out);
    for (scene, prefix) in [("limb-00000", ""), ("limb-00000-custom", "custom_")] {
        let run = dir.path().join(scene);
        let o = cuff(&[
            "run",
            s(&out.join(format!("{scene}.ron"))),
            "--out",
            s(&run),
        ]);
        assert!(
            o.status.code().is_some_and(|c| c <= 1),
            "{scene}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let (peak, secured, cop, disp) = run_figures(&json(&run.join("summary.json")));
        for (name, v) in [
            ("worst_peak_pressure_kpa", peak),
            ("secured_peak_pressure_kpa", secured),
        ] {
            let p = field(&row, &format!("{prefix}{name}"));
            assert_eq!(
                p.to_bits(),
                v.to_bits(),
                "{design} {scene} {name}: {p} vs {v}"
            );
        }
        for (name, v) in [("worst_cop_shift_mm", cop), ("max_displacement_mm", disp)] {
            let p = field(&row, &format!("{prefix}{name}"));
            assert!(
                (p - v).abs() <= 1e-12 * v.abs().max(1.0),
                "{design} {scene} {name}: {p} vs {v}"
            );
        }
    }
}

#[test]
fn a_population_of_one_anthropometric_limb_equals_a_plain_run_of_it() {
    one_limb_equals_a_plain_run("h3-shank.ron", "shank-population.ron");
}

#[test]
fn a_population_of_one_shape_model_limb_equals_a_plain_run_of_it() {
    one_limb_equals_a_plain_run("openlimb-generic.ron", "openlimb-population.ron");
}

/// Shards (3, on 2 threads) merged are byte-identical to the unsharded run on 1 thread: the
/// table, the summary and both pictures.
#[test]
fn shards_merged_are_the_unsharded_run_byte_for_byte() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = population(dir.path(), "shank-population.ron", 10);
    let design = designs("h3-shank.ron");
    let base = [
        "population",
        s(&design),
        s(&pop),
        "--fidelity",
        "Fast",
        "--custom",
        "4",
    ];
    let whole = dir.path().join("whole");
    let mut args = base.to_vec();
    args.extend(["--threads", "1", "--out", s(&whole)]);
    ok(&cuff(&args));
    let mut shards = Vec::new();
    for k in 1..=3 {
        let d = dir.path().join(format!("shard{k}"));
        let spec = format!("{k}/3");
        let mut args = base.to_vec();
        args.extend(["--threads", "2", "--shard", &spec, "--out", s(&d)]);
        ok(&cuff(&args));
        shards.push(d);
    }
    let merged = dir.path().join("merged");
    let mut args = vec!["merge"];
    // in another order than the shards': merging sorts
    for d in shards.iter().rev() {
        args.push(s(d));
    }
    args.extend(["--out", s(&merged)]);
    ok(&cuff(&args));
    for f in [
        "limbs.csv",
        "summary.json",
        "peak_vs_girth.png",
        "genericity.png",
    ] {
        let a = std::fs::read(whole.join(f)).expect("unsharded file");
        let b = std::fs::read(merged.join(f)).expect("merged file");
        assert!(
            a == b,
            "{f} differs between the unsharded run and the merged shards"
        );
    }
    let summary = json(&merged.join("summary.json"));
    assert_eq!(summary["evaluated"], 10);
    assert_eq!(summary["genericity"]["limbs"], 4);
    // a missing shard is refused, naming what is missing
    let o = cuff(&[
        "merge",
        s(&shards[0]),
        s(&shards[1]),
        "--out",
        s(&dir.path().join("bad")),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("missing"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn bad_population_input_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cases = [
        ("limbs: 100,", "limbs: 0,", "limbs"),
        (
            "[[1.0, 0.7], [0.7, 1.0]],\n            ),\n            Group(",
            "[[1.0, 1.0], [1.0, 1.0]],\n            ),\n            Group(",
            "positive definite",
        ),
        (
            "sd_mm: 15.0),\n                    Girth(axial_mm: 285.0, mean_mm: 373.0",
            "sd_mm: 150.0),\n                    Girth(axial_mm: 285.0, mean_mm: 373.0",
            "sd_mm",
        ),
        ("min_fitted: 0.9", "min_fitted: 1.5", "min_fitted"),
        ("seed: 1,", "seed: \"one\",", "seed"),
    ];
    let text = std::fs::read_to_string(designs("shank-population.ron")).expect("shipped");
    for (from, to, expect) in cases {
        assert!(text.contains(from), "{from}");
        let p = dir.path().join("bad.ron");
        std::fs::write(&p, text.replacen(from, to, 1)).expect("write");
        let o = cuff(&[
            "population",
            s(&designs("h3-shank.ron")),
            s(&p),
            "--out",
            s(&dir.path().join("o")),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{expect}: {err}");
        assert!(
            err.contains(expect) && err.contains("bad.ron"),
            "{expect}: {err}"
        );
        assert!(
            !dir.path().join("o").exists(),
            "nothing is written on bad input"
        );
    }
    // a shape model on an analytic design, an anthropometric one on a scan, a limb not drawn
    let out = dir.path().join("o");
    for (design, population, extra, expect) in [
        (
            "h3-shank.ron",
            "openlimb-population.ron",
            &[][..],
            "limb: Scan",
        ),
        (
            "openlimb-generic.ron",
            "shank-population.ron",
            &[][..],
            "limb: Limb",
        ),
        (
            "h3-shank.ron",
            "shank-population.ron",
            &["--limb", "100"][..],
            "0..=99",
        ),
    ] {
        let (d, p) = (designs(design), designs(population));
        let mut args = vec!["population", s(&d), s(&p), "--out", s(&out)];
        args.extend_from_slice(extra);
        let o = cuff(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{expect}: {err}");
        assert!(err.contains(expect), "{expect}: {err}");
    }
}

/// `cuff optimise SPACE --population POP`: the search scores each design on the population, and
/// its `population_before/` and `population_after/` folders are what `cuff population` says of
/// the base scene and of `best.ron` at the search's fidelity: the same outcomes and parameters,
/// and the figures to 1e-9 (the search also ramps the straps in its own fewer steps, so the
/// solver reaches the same equilibrium by another path: seen 1e-13).
#[test]
fn a_robust_search_writes_the_population_runs_of_its_base_and_best_designs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = population(dir.path(), "shank-population.ron", 4);
    let out = dir.path().join("opt");
    let space = designs("h3-shank-space.ron");
    let o = cuff(&[
        "optimise",
        s(&space),
        "--population",
        s(&pop),
        "--max-evals",
        "30",
        "--no-pictures",
        "--out",
        s(&out),
    ]);
    // 1 when the best of 30 designs misses a constraint: still a result
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let summary = json(&out.join("summary.json"));
    let block = &summary["population"];
    assert_eq!(block["search_limbs"], serde_json::Value::from(4));
    assert_eq!(block["limbs"], serde_json::Value::from(4));
    assert_eq!(block["statistic"], serde_json::Value::from("P95"));
    for (tag, design) in [
        ("before", designs("h3-shank.ron")),
        ("after", out.join("best.ron")),
    ] {
        let plain = dir.path().join(format!("plain-{tag}"));
        ok(&cuff(&[
            "population",
            s(&design),
            s(&pop),
            "--fidelity",
            "Fast",
            "--no-pictures",
            "--out",
            s(&plain),
        ]));
        let read = |d: &Path| std::fs::read_to_string(d.join("limbs.csv")).expect("limbs.csv");
        let (search, run) = (read(&out.join(format!("population_{tag}"))), read(&plain));
        assert_eq!(search.lines().count(), run.lines().count(), "{tag}");
        for (a, b) in search.lines().zip(run.lines()) {
            for (x, y) in a.split(',').zip(b.split(',')) {
                match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(x), Ok(y)) => assert!(
                        (x - y).abs() <= 1e-9 * x.abs().max(1.0),
                        "{tag}: {x} vs {y}\n{a}\n{b}"
                    ),
                    _ => assert_eq!(x, y, "{tag}:\n{a}\n{b}"),
                }
            }
        }
        let fitted = json(&plain.join("summary.json"))["fitted_fraction"].clone();
        assert_eq!(block[tag]["fitted_fraction"], fitted, "{tag}");
    }
    // its checkpoint resumes only the same robust search: not a population whose calf SD was
    // changed, and not the plain search of the same space
    let text = std::fs::read_to_string(&pop).expect("population");
    let changed = dir.path().join("changed.ron");
    std::fs::write(&changed, text.replacen("sd_mm: 29.0", "sd_mm: 30.0", 1)).expect("write");
    assert!(out.join("checkpoint.json").exists());
    for extra in [&["--population", s(&changed)][..], &[][..]] {
        let args = [
            &["optimise", s(&space), "--no-pictures", "--out", s(&out)][..],
            extra,
        ];
        let o = cuff(&args.concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains("fingerprint"), "{extra:?}: {err}");
    }
}

/// A run into a folder of an earlier run leaves none of that run's pictures: without `--custom`
/// no genericity picture, with `--no-pictures` none at all.
#[test]
fn a_rerun_into_the_same_folder_leaves_no_stale_picture() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = population(dir.path(), "shank-population.ron", 3);
    let out = dir.path().join("pop");
    let (d, p, o) = (designs("h3-shank.ron"), pop.clone(), out.clone());
    let base = [
        "population",
        s(&d),
        s(&p),
        "--out",
        s(&o),
        "--fidelity",
        "Fast",
    ];
    let present = || ["peak_vs_girth.png", "genericity.png"].map(|n| out.join(n).exists());
    ok(&cuff(&[&base[..], &["--custom", "3"]].concat()));
    assert_eq!(present(), [true, true]);
    ok(&cuff(&base));
    assert_eq!(present(), [true, false]);
    ok(&cuff(&[&base[..], &["--no-pictures"]].concat()));
    assert_eq!(present(), [false, false]);
    assert!(out.join("summary.json").exists() && out.join("limbs.csv").exists());
}

/// Every row of a limbs.csv as (column, value) pairs.
fn rows(dir: &Path) -> Vec<Vec<(String, String)>> {
    let t = std::fs::read_to_string(dir.join("limbs.csv")).expect("limbs.csv");
    let mut l = t.lines();
    let h: Vec<String> = l
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    l.map(|r| {
        h.iter()
            .cloned()
            .zip(r.split(',').map(String::from))
            .collect()
    })
    .collect()
}

fn text(row: &[(String, String)], name: &str) -> String {
    row.iter()
        .find(|(h, _)| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .1
        .clone()
}

/// A tiny rectification space over the distal custom cuff: a posterior reduction and the wrap
/// edges' lift, both from 0 (the skin copy), with constraints loose enough that every solved
/// design is feasible (so the score is the worst peak alone). Its `base:` is not read.
const RECTIFY_SPACE: &str = r#"DesignSpace(
    base: "not-read.ron",
    parameters: [
        Reduction(cuff: "distal", side: Posterior, band: Whole, lower_mm: 0.0, upper_mm: 2.0),
        WrapFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 3.0),
    ],
    constraints: Constraints(max_peak_pressure_kpa: 1000.0, max_strap_skin_pressure_kpa: 1000.0,
        max_displacement_mm: 1000.0, allow_separation: true, allow_slip: true),
)"#;

/// `--custom 2 --rectify SPACE --rectify-evals 8` on two OpenLimbTT limbs at Fast: each
/// limb's custom cuff is at most as bad as its skin copy (the search evaluates the skin copy,
/// its base point, first, and keeps it unless something scores better), the skin copy's
/// columns are the plain `--custom` run's custom figures to the bit, the output is the same on
/// 1 and 2 threads, `--limb 0` writes limb 0's rectified cuff (a plain run of it gives the
/// population's custom peaks to the bit), and two shards merge to the unsharded folder.
#[test]
fn rectified_custom_cuffs_are_no_worse_than_their_skin_copies_on_any_thread_count() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = population(dir.path(), "openlimb-population.ron", 2);
    let space = dir.path().join("rectify.ron");
    std::fs::write(&space, RECTIFY_SPACE).expect("write the space");
    let design = designs("openlimb-generic.ron");
    let base = [
        "population",
        s(&design),
        s(&pop),
        "--fidelity",
        "Fast",
        "--custom",
        "2",
        "--no-pictures",
        "--no-report",
    ];
    let skin = dir.path().join("skin");
    ok(&cuff(&[&base[..], &["--out", s(&skin)]].concat()));
    let rect = ["--rectify", s(&space), "--rectify-evals", "8"];
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let o = dir.path().join(format!("rect{threads}"));
        let t0 = std::time::Instant::now();
        ok(&cuff(
            &[&base[..], &rect, &["--threads", threads, "--out", s(&o)]].concat(),
        ));
        eprintln!(
            "rectified on {threads} thread(s): {:.2} s",
            t0.elapsed().as_secs_f64()
        );
        outs.push(o);
    }
    for f in ["limbs.csv", "summary.json"] {
        let a = std::fs::read(outs[0].join(f)).expect("1 thread");
        let b = std::fs::read(outs[1].join(f)).expect("2 threads");
        assert!(a == b, "{f} differs between 1 and 2 threads");
    }
    let plain = rows(&skin);
    assert!(plain[0].iter().all(|(h, _)| h != "custom_kind"));
    for (p, r) in plain.iter().zip(rows(&outs[0])) {
        let skin_peak = field(p, "custom_worst_peak_pressure_kpa");
        let own = field(&r, "custom_worst_peak_pressure_kpa");
        let copy = field(&r, "skin_copy_worst_peak_pressure_kpa");
        let kind = text(&r, "custom_kind");
        eprintln!(
            "limb {}: skin copy {skin_peak:.3} kPa, custom ({kind}) {own:.3} kPa, reduction {} mm, flare {} mm",
            text(&r, "limb_index"),
            text(&r, "rectified_distal.reduction_posterior_mm"),
            text(&r, "rectified_distal.wrap_flare_mm"),
        );
        assert_eq!(copy.to_bits(), skin_peak.to_bits(), "the skin copy's peak");
        assert!(own <= skin_peak, "rectified {own} > skin copy {skin_peak}");
        assert!(kind == "rectified" || kind == "skin_copy", "{kind}");
        assert!(field(&r, "rectified_evaluations") <= 8.0);
    }
    let summary = json(&outs[0].join("summary.json"));
    assert_eq!(summary["run"]["rectify"]["max_evals"], 8);
    assert_eq!(summary["genericity"]["rectified"]["not_searched"], 0);
    // `--limb 0` writes limb 0's rectified cuff; a plain run of it gives the run's custom peaks
    let one = dir.path().join("limb0");
    ok(&cuff(
        &[&base[..], &rect, &["--limb", "0", "--out", s(&one)]].concat(),
    ));
    let r0 = &rows(&outs[0])[0];
    assert_eq!(text(r0, "custom_kind"), "rectified", "limb 0 is rectified");
    let run = dir.path().join("limb0-run");
    let scene = one.join("limb-00000-rectified.ron");
    let o = cuff(&["run", s(&scene), "--out", s(&run)]);
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (peak, secured, _, _) = run_figures(&json(&run.join("summary.json")));
    assert_eq!(
        peak.to_bits(),
        field(r0, "custom_worst_peak_pressure_kpa").to_bits()
    );
    assert_eq!(
        secured.to_bits(),
        field(r0, "custom_secured_peak_pressure_kpa").to_bits()
    );
    // shards merged: the unsharded folder, byte for byte (the rectify columns parse back)
    let mut shards = Vec::new();
    for k in 1..=2 {
        let d = dir.path().join(format!("shard{k}"));
        let spec = format!("{k}/2");
        ok(&cuff(
            &[&base[..], &rect, &["--shard", &spec, "--out", s(&d)]].concat(),
        ));
        shards.push(d);
    }
    let merged = dir.path().join("merged");
    let o = cuff(&[
        "merge",
        s(&shards[0]),
        s(&shards[1]),
        "--no-pictures",
        "--no-report",
        "--out",
        s(&merged),
    ]);
    ok(&o);
    for f in ["limbs.csv", "summary.json"] {
        let a = std::fs::read(outs[0].join(f)).expect("unsharded");
        let b = std::fs::read(merged.join(f)).expect("merged");
        assert!(
            a == b,
            "{f} differs between the unsharded run and the merged shards"
        );
    }
}

/// `--rectify` input that cannot work is refused before any limb is solved: a space naming a
/// cuff the design lacks (with its field), `--rectify` without `--custom`, a budget of 0 or
/// too small to start the search, `--rectify-evals` without `--rectify`.
#[test]
fn bad_rectify_input_is_refused_with_its_field() {
    let dir = tempfile::tempdir().expect("tempdir");
    let pop = population(dir.path(), "openlimb-population.ron", 2);
    let good = dir.path().join("rectify.ron");
    std::fs::write(&good, RECTIFY_SPACE).expect("write the space");
    let bad = dir.path().join("bad.ron");
    let text = RECTIFY_SPACE.replacen("cuff: \"distal\"", "cuff: \"elbow\"", 1);
    std::fs::write(&bad, text).expect("write the space");
    let design = designs("openlimb-generic.ron");
    let out = dir.path().join("out");
    let base = ["population", s(&design), s(&pop), "--out", s(&out)];
    for (flags, want) in [
        (
            vec!["--custom", "1", "--rectify", s(&bad)],
            "parameters[0].cuff = \"elbow\"",
        ),
        (vec!["--rectify", s(&good)], "--rectify needs --custom N"),
        (
            vec![
                "--custom",
                "1",
                "--rectify",
                s(&good),
                "--rectify-evals",
                "0",
            ],
            "--rectify-evals) = 0",
        ),
        (
            vec![
                "--custom",
                "1",
                "--rectify",
                s(&good),
                "--rectify-evals",
                "2",
            ],
            "needs at least 3 evaluations",
        ),
        (
            vec!["--custom", "1", "--rectify-evals", "5"],
            "--rectify-evals needs --rectify",
        ),
    ] {
        let o = cuff(&[&base[..], &flags].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{flags:?}: {err}");
        assert!(err.contains(want), "{flags:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!out.join("limbs.csv").exists());
}
