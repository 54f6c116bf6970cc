//! Checks of what `cuff` wrote: no NaN or infinity in JSON, CSV, Tekscan or RON outputs.
//!
//! - JSON cannot hold a non-finite number, and serde_json writes NaN and ±∞ as `null`. So a
//!   JSON output is scanned as text for bare words other than `true`, `false`, `null` outside
//!   strings, parsed, and walked: every number must be finite, and a `null` may only stand where
//!   the output's type has an optional field ([`NULLABLE`]); anywhere else it is taken for a NaN.
//! - CSV: every field of a data row outside the name columns must be empty, a finite number or a
//!   word without `nan`/`inf` in it (a `NaN` in a name is not a failure: names are in the header
//!   row and the [`TEXT_COLUMNS`]).
//! - Tekscan export: the numeric header values and every sensel (`B` = masked) are finite.
//! - RON: no `NaN` or `inf` word outside strings and comments.
//!
//! Each check returns its problems as sentences; an empty list means the file is clean.

use serde_json::Value;

/// Keys whose value is an `Option` in the serialised type, so `null` is a legitimate value:
/// `cop_mm`, `cop_shift_mm` (no contact), `cuff_separation`, `strap_slack` (never reached),
/// `metrics`, `note` (a sensor with or without load), `curve_displacement_m`,
/// `power_law_positive`/`_negative` (spring-model fits that may not exist), `sensel_area_mm2`
/// and `time_s` (Tekscan headers without them), a gait's `angle_rmse_growth_deg` (no complete
/// cycle) and a cycle's `imbalance_fraction` (no work done).
pub const NULLABLE: [&str; 22] = [
    "cop_mm",
    "cop_shift_mm",
    "cuff_separation",
    "strap_slack",
    "metrics",
    "note",
    "curve_displacement_m",
    "power_law_positive",
    "power_law_negative",
    "sensel_area_mm2",
    "time_s",
    "angle_rmse_growth_deg",
    "imbalance_fraction",
    // a gait's MuJoCo export when the precompression model could not be fitted
    "precompression_spring_damper",
    // a population run without `--custom` has no cost-of-genericity block
    "genericity",
    // a design's deep-tissue measures: none on a limb without soft tissue over bone
    "max_bone_pressure_pa",
    "max_tissue_strain",
    "min_dti_margin_pa",
    // per cuff (a checkpoint's `per_cuff`): none for a cuff off the soft-tissue rung or not
    // touching
    "peak_to_mean",
    "secured_peak_pa",
    "bone_pressure_pa",
    "tissue_strain",
];

/// Optional only in an object whose `converged` is false: a solve that stopped where no force
/// could be evaluated (e.g. a strap that cannot be routed) has no residual.
pub const UNCONVERGED_NULLABLE: [&str; 1] = ["equilibrium_residual_n"];

/// Optional only inside a per-frame `series` (a frame without contact has no pressure).
pub const SERIES_NULLABLE: [&str; 4] = [
    "mean_active_pressure_kpa",
    "peak_pressure_kpa",
    "total_force_n",
    "cop_mm",
];

/// Optional only for a limb a population summary names (`not_fitted`, `worst_served`): a limb
/// whose solve failed has no figures, and one whose frame failed no girth at a cuff
/// (`girth_mm.<cuff>`).
pub const SERVED_NULLABLE: [&str; 2] = ["worst_peak_kpa", "worst_cop_shift_mm"];

/// CSV columns that hold words: a spring curve's axis, a sweep's status and material choices.
pub const TEXT_COLUMNS: [&str; 2] = ["axis", "status"];

/// At most this many problems are reported per file (the rest are counted).
const MAX_PER_FILE: usize = 3;

fn capped(label: &str, mut problems: Vec<String>) -> Vec<String> {
    if problems.len() > MAX_PER_FILE {
        let more = problems.len() - MAX_PER_FILE;
        problems.truncate(MAX_PER_FILE);
        problems.push(format!("{label}: ... and {more} more"));
    }
    problems
}

/// Problems of a JSON text: non-JSON words, unparsable text, non-finite numbers, stray nulls.
pub fn json(label: &str, text: &str) -> Vec<String> {
    let mut problems = bare_words(text)
        .into_iter()
        .filter(|(w, _)| !matches!(w.as_str(), "true" | "false" | "null"))
        .map(|(w, at)| format!("{label}: `{w}` outside a string at byte {at}"))
        .collect::<Vec<_>>();
    match serde_json::from_str::<Value>(text) {
        Ok(v) => walk(&v, &mut String::new(), &[], label, &mut problems),
        Err(e) => problems.push(format!("{label}: not valid JSON: {e}")),
    }
    capped(label, problems)
}

/// Words of letters outside `"…"` strings (JSON and RON string rules agree on `\"`).
fn bare_words(text: &str) -> Vec<(String, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            c if c.is_ascii_alphabetic() => {
                let start = i;
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                // an exponent (`1e-5`) is part of a number
                let glued = start > 0 && (b[start - 1].is_ascii_digit() || b[start - 1] == b'.');
                let word = &text[start..i];
                if !(glued
                    && (word == "e"
                        || word == "E"
                        || word
                            .trim_start_matches(['e', 'E'])
                            .bytes()
                            .all(|d| d.is_ascii_digit())))
                {
                    out.push((word.to_string(), start));
                }
            }
            _ => i += 1,
        }
    }
    out
}

fn walk(v: &Value, path: &mut String, keys: &[&str], label: &str, problems: &mut Vec<String>) {
    walk_in(v, path, keys, false, label, problems);
}

/// [`walk`], knowing whether the enclosing object says `converged: false`.
fn walk_in(
    v: &Value,
    path: &mut String,
    keys: &[&str],
    unconverged: bool,
    label: &str,
    problems: &mut Vec<String>,
) {
    match v {
        Value::Number(n) => {
            if !n.as_f64().is_some_and(f64::is_finite) {
                problems.push(format!("{label}: {path} = {n} is not a finite number"));
            }
        }
        Value::Null => {
            let key = keys.last().copied().unwrap_or("");
            let in_series = keys.contains(&"series");
            let in_served = keys.contains(&"not_fitted") || keys.contains(&"worst_served");
            let girth = keys.len() >= 2 && keys[keys.len() - 2] == "girth_mm";
            if !(NULLABLE.contains(&key)
                || in_series && SERIES_NULLABLE.contains(&key)
                || in_served && (SERVED_NULLABLE.contains(&key) || girth)
                || unconverged && UNCONVERGED_NULLABLE.contains(&key))
            {
                problems.push(format!(
                    "{label}: {path} is null, where a number or value belongs (serde_json writes \
                     NaN and infinity as null; if this field is optional, add `{key}` to \
                     check::NULLABLE)"
                ));
            }
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{i}]"));
                walk_in(item, path, keys, false, label, problems);
                path.truncate(len);
            }
        }
        Value::Object(map) => {
            let unconverged = map.get("converged") == Some(&Value::Bool(false));
            for (k, item) in map {
                let len = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(k);
                let mut inner = keys.to_vec();
                inner.push(k);
                walk_in(item, path, &inner, unconverged, label, problems);
                path.truncate(len);
            }
        }
        Value::Bool(_) | Value::String(_) => {}
    }
}

/// A field that spells a non-finite number, or parses to one.
fn non_finite(field: &str) -> bool {
    let lower = field.to_ascii_lowercase();
    lower.contains("nan")
        || lower.contains("inf")
        || field.parse::<f64>().is_ok_and(|v| !v.is_finite())
}

/// Problems of a CSV text (header row first).
pub fn csv(label: &str, text: &str) -> Vec<String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let text_column = |c: usize| {
        header.get(c).is_some_and(|h| {
            let h = h.trim();
            TEXT_COLUMNS.contains(&h) || h.ends_with(".material")
        })
    };
    let mut problems = Vec::new();
    for (r, line) in lines.enumerate() {
        for (c, field) in line.split(',').enumerate() {
            let f = field.trim();
            if !f.is_empty() && !text_column(c) && non_finite(f) {
                let column = header.get(c).map_or("?", |h| h.trim());
                problems.push(format!(
                    "{label}: row {} column {} ({column}) is `{f}`",
                    r + 2,
                    c + 1
                ));
            }
        }
    }
    capped(label, problems)
}

/// Header keys of a Tekscan export whose values are numbers.
const TEKSCAN_NUMERIC_KEYS: [&str; 10] = [
    "ROWS",
    "COLS",
    "ROW_SPACING",
    "COL_SPACING",
    "SENSEL_AREA",
    "NOISE_THRESHOLD",
    "SECONDS_PER_FRAME",
    "START_FRAME",
    "END_FRAME",
    "SATURATION_PRESSURE",
];

/// Problems of a Tekscan export written by `cuff run` (a simulated sensor).
pub fn tekscan(label: &str, text: &str) -> Vec<String> {
    let mut problems = Vec::new();
    let mut in_data = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        let fields: Vec<&str> = if in_data {
            if t.is_empty() || t == "@@" || t.to_ascii_lowercase().starts_with("frame") {
                continue;
            }
            t.split(',')
                .map(str::trim)
                .filter(|f| !f.eq_ignore_ascii_case("b"))
                .collect()
        } else {
            if t.starts_with("ASCII_DATA") {
                in_data = true;
                continue;
            }
            let mut words = t.split_whitespace();
            let key = words.next().unwrap_or_default();
            if !TEKSCAN_NUMERIC_KEYS.contains(&key) {
                continue;
            }
            words.take(1).collect()
        };
        for f in fields {
            if f.is_empty() || f.parse::<f64>().is_ok_and(f64::is_finite) {
                continue;
            }
            problems.push(format!(
                "{label}: line {} has `{f}`, not a finite number",
                i + 1
            ));
        }
    }
    capped(label, problems)
}

/// Problems of a RON text: `NaN` or `inf` outside strings and comments.
pub fn ron(label: &str, text: &str) -> Vec<String> {
    let without_comments: String = text
        .lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n");
    let problems = bare_words(&without_comments)
        .into_iter()
        .filter(|(w, _)| non_finite(w))
        .map(|(w, at)| format!("{label}: `{w}` at byte {at}"))
        .collect();
    capped(label, problems)
}
