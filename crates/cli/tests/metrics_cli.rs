//! `cuff metrics` end to end: the real binary on the shipped sample and on broken files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/sample-9811e.asf")
}

fn cuff(args: &[&std::ffi::OsStr]) -> Output {
    match Command::new(env!("CARGO_BIN_EXE_cuff")).args(args).output() {
        Ok(o) => o,
        Err(e) => panic!("cannot run cuff: {e}"),
    }
}

fn tempdir() -> tempfile::TempDir {
    match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn metrics_json_on_the_sample() {
    let dir = tempdir();
    let out = cuff(&[
        "metrics".as_ref(),
        sample().as_os_str(),
        "--json".as_ref(),
        "--out".as_ref(),
        dir.path().as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let v: serde_json::Value = match serde_json::from_slice(&out.stdout) {
        Ok(v) => v,
        Err(e) => panic!(
            "stdout is not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        ),
    };
    let Some(obj) = v.as_object() else {
        panic!("not an object: {v}")
    };
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "active_fraction_variance",
            "cop_variance_mm2",
            "frames",
            "mean_active_fraction",
            "mean_active_pressure_kpa",
            "p95_pressure_kpa",
            "peak_pressure_kpa",
            "pressure_variance_kpa2",
        ]
    );
    // 6 frames in the sample; its largest reading is 47.69 kPa.
    assert_eq!(v["frames"].as_u64(), Some(6));
    let peak = v["peak_pressure_kpa"].as_f64().unwrap_or(f64::NAN);
    assert!((peak - 47.69).abs() < 1e-9, "peak {peak}");
    // active sensels per contact frame 54, 58, 60, 56, 58 of 96 → mean 286/480
    let frac = v["mean_active_fraction"].as_f64().unwrap_or(f64::NAN);
    assert!((frac - 286.0 / 480.0).abs() < 1e-12, "fraction {frac}");
    assert!(dir.path().join("metrics_sample-9811e.json").is_file());
    let png = dir.path().join("metrics_sample-9811e.png");
    let bytes = std::fs::read(&png).unwrap_or_default();
    assert!(bytes.starts_with(b"\x89PNG"), "no PNG at {}", png.display());
}

#[test]
fn threshold_changes_the_active_area() {
    let dir = tempdir();
    let args = |thr: &'static str| {
        cuff(&[
            "metrics".as_ref(),
            sample().as_os_str(),
            "--json".as_ref(),
            "--no-pictures".as_ref(),
            "--active-threshold-kpa".as_ref(),
            thr.as_ref(),
            "--out".as_ref(),
            dir.path().as_os_str(),
        ])
    };
    let frac = |o: &Output| -> f64 {
        serde_json::from_slice::<serde_json::Value>(&o.stdout)
            .ok()
            .and_then(|v| v["mean_active_fraction"].as_f64())
            .unwrap_or(f64::NAN)
    };
    let (low, high) = (args("0"), args("10"));
    assert_eq!((low.status.code(), high.status.code()), (Some(0), Some(0)));
    assert!(
        frac(&high) < frac(&low),
        "{} vs {}",
        frac(&high),
        frac(&low)
    );
}

#[test]
fn readable_summary_on_the_sample() {
    let dir = tempdir();
    let out = cuff(&[
        "metrics".as_ref(),
        sample().as_os_str(),
        "--no-pictures".as_ref(),
        "--out".as_ref(),
        dir.path().as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("9811E") && text.contains("5 with contact"),
        "{text}"
    );
    assert!(text.contains("mmHg"), "{text}");
}

#[test]
fn bad_input_exits_2_with_the_line() {
    let dir = tempdir();
    let text = std::fs::read_to_string(sample()).unwrap_or_default();
    // Break one value in the first frame's first row (line 28 of the sample).
    let broken = text.replacen("0,0,1.63,1.63,0,0", "0,0,1.63,x,0,0", 1);
    assert_ne!(broken, text);
    let file = dir.path().join("broken.asf");
    if let Err(e) = std::fs::write(&file, broken) {
        panic!("{e}");
    }
    let out = cuff(&[
        "metrics".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        dir.path().as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("line 28, column 4"), "{stderr}");
    assert!(!dir.path().join("metrics_broken.json").exists());

    // A missing file is bad input too.
    let out = cuff(&["metrics".as_ref(), dir.path().join("nope.asf").as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read"));
}
