//! Behaviour goldens: the outputs recorded by `tests/golden/record.sh` before the workspace
//! redesign (issue 11) are reproduced by the current binary.
//!
//! Every file is compared token by token: text must match to the byte, and a number must equal
//! its recorded value to 1e-12 relative (where an operation order changed, round-off may move the
//! last bits of a printed `f64`). Timings (`seconds`, `solve_seconds`, `suite_seconds`, the gait
//! block's `solve_seconds_per_step`) and the reference data's location (`validate.json`'s
//! `reference`) are not results and are skipped.

mod common;

use common::{cuff, designs, s};
use std::path::{Path, PathBuf};

const REL_TOL: f64 = 1e-12;
const SKIPPED_KEYS: [&str; 5] = [
    "seconds",
    "solve_seconds",
    "suite_seconds",
    "solve_seconds_per_step",
    "reference",
];
/// Outputs added after the goldens were recorded and not compared here: the painted limb
/// (issue 13) is the recorded per-cell pressures carried onto a skin mesh, checked by its own
/// tests (`cuff`'s `view3d` module); `report.html` (issue 25) is a page drawing the summary and
/// the CSVs' cells, checked by `report_cli.rs` and `browser_cli.rs`. Pictures (`.png`) are
/// never compared.
const UNRECORDED: [&str; 2] = ["limb_pressure.vtp", "report.html"];
/// Gait sequences' step-by-step files (issue 15), megabytes each, are not recorded either: the
/// recorded `gait` block of summary.json holds the sequence's figures (to 1e-12), the
/// coupling-law exports are recorded, and `gait_cli.rs` checks that gait.csv and the recordings
/// agree with that block.
const UNRECORDED_PREFIXES: [&str; 2] = ["gait.csv", "gait_sensor_"];

/// Whether a written file is compared.
fn recorded(name: &str) -> bool {
    !name.ends_with(".png")
        && !UNRECORDED.contains(&name)
        && !UNRECORDED_PREFIXES.iter().any(|p| name.starts_with(p))
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden")
}

/// A token of a text file: a number, or the text between numbers.
#[derive(Debug, PartialEq)]
enum Token<'a> {
    Text(&'a str),
    Number(&'a str),
}

/// Splits `text` into numbers and the text between them. A number starts at a digit (or a sign
/// or point before one) that does not continue an identifier (`foam0` stays text).
fn tokens(text: &str) -> Vec<Token<'_>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let (mut i, mut text_start) = (0, 0);
    while i < b.len() {
        let prev_ident = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        let digit_at = |j: usize| j < b.len() && b[j].is_ascii_digit();
        let starts = !prev_ident
            && (b[i].is_ascii_digit()
                || (matches!(b[i], b'-' | b'+' | b'.') && digit_at(i + 1))
                || (matches!(b[i], b'-' | b'+') && b.get(i + 1) == Some(&b'.') && digit_at(i + 2)));
        if !starts {
            i += 1;
            continue;
        }
        if text_start < i {
            out.push(Token::Text(&text[text_start..i]));
        }
        let start = i;
        i += 1;
        while i < b.len() {
            let c = b[i];
            let exp_sign = matches!(c, b'-' | b'+') && matches!(b[i - 1], b'e' | b'E');
            let exp = matches!(c, b'e' | b'E')
                && (digit_at(i + 1)
                    || (matches!(b.get(i + 1), Some(b'-' | b'+')) && digit_at(i + 2)));
            if c.is_ascii_digit() || c == b'.' || exp || exp_sign {
                i += 1;
            } else {
                break;
            }
        }
        out.push(Token::Number(&text[start..i]));
        text_start = i;
    }
    if text_start < b.len() {
        out.push(Token::Text(&text[text_start..]));
    }
    out
}

fn numbers_agree(a: &str, b: &str) -> bool {
    if a == b {
        return true;
    }
    match (a.parse::<f64>(), b.parse::<f64>()) {
        (Ok(x), Ok(y)) => (x - y).abs() <= REL_TOL * x.abs().max(y.abs()),
        _ => false,
    }
}

/// Compares two text files token by token; the first difference, if any.
fn compare_text(name: &str, got: &str, want: &str) -> Result<(), String> {
    let (g, w) = (tokens(got), tokens(want));
    for (k, (tg, tw)) in g.iter().zip(&w).enumerate() {
        let same = match (tg, tw) {
            (Token::Number(a), Token::Number(b)) => numbers_agree(a, b),
            _ => tg == tw,
        };
        if !same {
            return Err(format!(
                "{name}: token {k} differs: got {tg:?}, recorded {tw:?}"
            ));
        }
    }
    if g.len() != w.len() {
        return Err(format!("{name}: {} tokens, recorded {}", g.len(), w.len()));
    }
    Ok(())
}

/// Compares two JSON values, skipping timing keys.
fn compare_json(
    path: &str,
    got: &serde_json::Value,
    want: &serde_json::Value,
) -> Result<(), String> {
    use serde_json::Value;
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            let keys = |m: &serde_json::Map<String, Value>| {
                m.keys()
                    .filter(|k| !SKIPPED_KEYS.contains(&k.as_str()))
                    .cloned()
                    .collect::<Vec<_>>()
            };
            if keys(g) != keys(w) {
                return Err(format!(
                    "{path}: keys {:?}, recorded {:?}",
                    keys(g),
                    keys(w)
                ));
            }
            for k in keys(w) {
                compare_json(&format!("{path}.{k}"), &g[&k], &w[&k])?;
            }
            Ok(())
        }
        (Value::Array(g), Value::Array(w)) => {
            if g.len() != w.len() {
                return Err(format!("{path}: {} items, recorded {}", g.len(), w.len()));
            }
            for (i, (a, b)) in g.iter().zip(w).enumerate() {
                compare_json(&format!("{path}[{i}]"), a, b)?;
            }
            Ok(())
        }
        (Value::Number(a), Value::Number(b)) => {
            let (x, y) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            if x == y || (x - y).abs() <= REL_TOL * x.abs().max(y.abs()) {
                Ok(())
            } else {
                Err(format!("{path}: {x:e}, recorded {y:e}"))
            }
        }
        _ if got == want => Ok(()),
        _ => Err(format!("{path}: {got}, recorded {want}")),
    }
}

fn compare_file(name: &str, got: &Path, want: &Path) -> Result<(), String> {
    let read =
        |p: &Path| std::fs::read_to_string(p).map_err(|e| format!("{name}: {}: {e}", p.display()));
    let (g, w) = (read(got)?, read(want)?);
    if name.ends_with(".json") {
        let parse = |t: &str| {
            serde_json::from_str::<serde_json::Value>(t).map_err(|e| format!("{name}: {e}"))
        };
        compare_json(name, &parse(&g)?, &parse(&w)?)
    } else {
        compare_text(name, &g, &w)
    }
}

/// Compares every recorded file of `want_dir` with the same name in `got_dir`, and checks no
/// recorded result file is missing or new (pictures and [`UNRECORDED`] aside).
fn compare_dirs(got_dir: &Path, want_dir: &Path) -> Vec<String> {
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .map(|it| {
                it.filter_map(|e| e.ok())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .filter(|n| recorded(n))
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    };
    let (g, w) = (names(got_dir), names(want_dir));
    let mut errors = Vec::new();
    if g != w {
        errors.push(format!(
            "{}: files {g:?}, recorded {w:?}",
            want_dir.display()
        ));
    }
    for n in &w {
        if let Err(e) = compare_file(n, &got_dir.join(n), &want_dir.join(n)) {
            errors.push(e);
        }
    }
    errors
}

#[test]
fn tokenizer_splits_numbers_from_identifiers() {
    let t = tokens("foam0.thickness_mm,-1.5e-3,x 2E+4.");
    assert_eq!(
        t,
        vec![
            Token::Text("foam0.thickness_mm,"),
            Token::Number("-1.5e-3"),
            Token::Text(",x "),
            Token::Number("2E+4."),
        ]
    );
    assert!(compare_text("t", "a 1.0000000000000002", "a 1.0").is_ok());
    assert!(compare_text("t", "a 1.000001", "a 1.0").is_err());
    assert!(compare_text("t", "b 1.0", "a 1.0").is_err());
}

#[test]
fn shipped_scenes_reproduce_the_recorded_outputs() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let mut errors = Vec::new();
    for scene in ["h3-shank", "custom-shank", "custom-clamp-shank"] {
        let out = tmp.path().join(scene);
        let run = cuff(&[
            "run",
            s(&designs(&format!("{scene}.ron"))),
            "--out",
            s(&out),
        ]);
        assert_eq!(
            run.status.code(),
            Some(0),
            "{scene}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        errors.extend(compare_dirs(&out, &golden_dir().join(scene)));
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

#[test]
fn sweep_validate_indent_and_metrics_reproduce_the_recorded_outputs() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let sweep = tmp.path().join("sweep.csv");
    let space = designs("h3-shank-space.ron");
    let run = cuff(&[
        "sweep",
        s(&space),
        "--lhs",
        "48",
        "--seed",
        "7",
        "--threads",
        "2",
        "--out",
        s(&sweep),
    ]);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let mut errors = Vec::new();
    errors.extend(compare_file("sweep.csv", &sweep, &golden_dir().join("sweep.csv")).err());
    let mut json_cmds: Vec<(String, Vec<String>)> = vec![(
        "validate.json".into(),
        vec!["validate".into(), "--json".into()],
    )];
    for case in ["indent-cylinder-layer", "indent-thesis-sphere"] {
        let file = s(&designs(&format!("{case}.ron"))).to_string();
        json_cmds.push((
            format!("{case}.json"),
            vec!["indent".into(), file, "--json".into()],
        ));
    }
    let asf = s(&designs("sample-9811e.asf")).to_string();
    json_cmds.push((
        "metrics.json".into(),
        vec![
            "metrics".into(),
            asf,
            "--json".into(),
            "--out".into(),
            s(tmp.path()).to_string(),
        ],
    ));
    for (name, args) in json_cmds {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = cuff(&args);
        let got = tmp.path().join(&name);
        std::fs::write(&got, &run.stdout).expect("write");
        errors.extend(compare_file(&name, &got, &golden_dir().join(&name)).err());
    }
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}
