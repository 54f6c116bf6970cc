//! The per-limb table (`limbs.csv`): one row per limb, sorted by `limb_index`, floats in their
//! shortest round-trip form, so that a table parsed back gives the same numbers and a summary
//! computed from merged shards is the unsharded run's, byte for byte.
//!
//! Columns: `limb_index, group, <parameters>, girth_<cuff>_mm…, outcome, fits, holds`, the
//! generic design's figures, `reason`, then the custom cuff's outcome and figures and the ratios
//! custom / generic (empty where not evaluated or not both held). A run that rectifies its
//! custom cuffs ([`crate::rectify`]) adds `custom_kind, rectified_evaluations,
//! skin_copy_outcome`, the skin copy's figures (`skin_copy_*`), the best design's parameter
//! values (`rectified_<parameter>`) and `custom_reason`; a run that does not writes none of
//! them (its table is as before rectification existed).

use crate::error::PopulationError;
use crate::evaluate::{CustomKind, Evaluation, Figures, LimbResult, Outcome, Rectified};

/// The figures' column names, in order.
const FIGURES: [&str; 5] = [
    "worst_peak_pressure_kpa",
    "worst_cop_shift_mm",
    "max_displacement_mm",
    "secured_peak_pressure_kpa",
    "max_strap_skin_pressure_kpa",
];

/// The table's header for a population with these parameter and cuff names, and with the
/// rectification's parameter names when the run rectifies its custom cuffs.
pub fn header(parameters: &[String], cuffs: &[String], rectified: Option<&[String]>) -> String {
    let mut h = vec!["limb_index".to_string(), "group".to_string()];
    h.extend(parameters.iter().cloned());
    h.extend(
        cuffs
            .iter()
            .map(|c| format!("girth_{}_mm", cell(c).replace(' ', "_"))),
    );
    h.extend(["outcome", "fits", "holds"].map(String::from));
    h.extend(FIGURES.map(String::from));
    h.push("reason".into());
    h.push("custom_outcome".into());
    h.extend(FIGURES.map(|f| format!("custom_{f}")));
    h.extend(["peak_ratio", "cop_shift_ratio"].map(String::from));
    if let Some(names) = rectified {
        h.extend(["custom_kind", "rectified_evaluations", "skin_copy_outcome"].map(String::from));
        h.extend(FIGURES.map(|f| format!("skin_copy_{f}")));
        h.extend(names.iter().map(|n| format!("rectified_{}", cell(n))));
        h.push("custom_reason".into());
    }
    h.join(",")
}

/// The rectification's cells of a row: `n` parameter values.
fn rectified_cells(r: &LimbResult, n: usize) -> Vec<String> {
    let Some(x) = &r.rectified else {
        return vec![String::new(); 3 + FIGURES.len() + n + 1];
    };
    let mut c = vec![
        x.kind.word().to_string(),
        x.evaluations.to_string(),
        x.skin_copy.outcome.word().to_string(),
    ];
    c.extend(figures(x.skin_copy.figures));
    c.extend((0..n).map(|k| x.values.get(k).map(|v| cell(v)).unwrap_or_default()));
    c.push(
        r.custom
            .as_ref()
            .map(|e| cell(&e.reason))
            .unwrap_or_default(),
    );
    c
}

fn cell(s: &str) -> String {
    s.replace([',', '\n', '\r'], ";")
}

fn num(x: f64) -> String {
    format!("{x}")
}

fn opt(x: Option<f64>) -> String {
    x.map(num).unwrap_or_default()
}

fn figures(f: Option<Figures>) -> [String; 5] {
    match f {
        Some(f) => [
            f.worst_peak_kpa,
            f.cop_shift_mm,
            f.displacement_mm,
            f.secured_peak_kpa,
            f.strap_skin_kpa,
        ]
        .map(num),
        None => Default::default(),
    }
}

/// `custom / generic` of both designs' figures, when both hold the limb.
pub fn ratios(r: &LimbResult) -> Option<(f64, f64)> {
    let c = r.custom.as_ref()?;
    if !(r.generic.outcome.holds() && c.outcome.holds()) {
        return None;
    }
    let (g, c) = (r.generic.figures?, c.figures?);
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::NAN };
    Some((
        ratio(c.worst_peak_kpa, g.worst_peak_kpa),
        ratio(c.cop_shift_mm, g.cop_shift_mm),
    ))
}

/// One row (no newline); `rectified`: the number of the rectification's parameters, when the
/// run rectifies its custom cuffs.
pub fn row(r: &LimbResult, rectified: Option<usize>) -> String {
    let mut c = vec![r.index.to_string(), cell(&r.group)];
    c.extend(r.parameters.iter().map(|p| num(*p)));
    c.extend(r.girth_mm.iter().map(|g| opt(*g)));
    let o = r.generic.outcome;
    c.push(o.word().into());
    c.push(u8::from(o.fits()).to_string());
    c.push(u8::from(o.holds()).to_string());
    c.extend(figures(r.generic.figures));
    c.push(cell(&r.generic.reason));
    c.push(
        r.custom
            .as_ref()
            .map(|e| e.outcome.word().to_string())
            .unwrap_or_default(),
    );
    c.extend(figures(r.custom.as_ref().and_then(|e| e.figures)));
    let (pr, cr) = match ratios(r) {
        Some((p, q)) => (
            Some(p).filter(|x| x.is_finite()),
            Some(q).filter(|x| x.is_finite()),
        ),
        None => (None, None),
    };
    c.push(opt(pr));
    c.push(opt(cr));
    if let Some(n) = rectified {
        c.extend(rectified_cells(r, n));
    }
    c.join(",")
}

/// The whole table: header, then the rows sorted by limb index (`rectified`: the
/// rectification's parameter names, when the run rectifies its custom cuffs).
pub fn table(
    parameters: &[String],
    cuffs: &[String],
    rectified: Option<&[String]>,
    rows: &[LimbResult],
) -> String {
    let mut out = header(parameters, cuffs, rectified);
    out.push('\n');
    let mut sorted: Vec<&LimbResult> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        out.push_str(&row(r, rectified.map(<[String]>::len)));
        out.push('\n');
    }
    out
}

/// Parse a table back (`file` names it in errors): the rows, given the number of parameters
/// and cuffs its header holds and, for a run that rectifies its custom cuffs, the number of
/// the rectification's parameters.
pub fn parse(
    text: &str,
    file: &str,
    parameters: usize,
    cuffs: usize,
    rectified: Option<usize>,
) -> Result<Vec<LimbResult>, PopulationError> {
    let err = |line: usize, message: String| PopulationError::Table {
        file: file.to_string(),
        message: format!("line {line}: {message}"),
    };
    let base_width = 2 + parameters + cuffs + 3 + FIGURES.len() + 1 + 1 + FIGURES.len() + 2;
    let width = base_width + rectified.map_or(0, |n| 3 + FIGURES.len() + n + 1);
    let mut rows = Vec::new();
    for (ln, line) in text.lines().enumerate().skip(1) {
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != width {
            return Err(err(
                ln + 1,
                format!("{} fields, the header has {width}", f.len()),
            ));
        }
        let real = |k: usize| -> Result<f64, PopulationError> {
            f[k].parse::<f64>().map_err(|_| {
                err(
                    ln + 1,
                    format!("field {} = {:?} is not a number", k + 1, f[k]),
                )
            })
        };
        let maybe = |k: usize| (!f[k].is_empty()).then(|| real(k)).transpose();
        let index = f[0]
            .parse::<usize>()
            .map_err(|_| err(ln + 1, format!("limb_index {:?}", f[0])))?;
        let mut k = 2;
        let params = (k..k + parameters)
            .map(real)
            .collect::<Result<Vec<_>, _>>()?;
        k += parameters;
        let girth = (k..k + cuffs).map(maybe).collect::<Result<Vec<_>, _>>()?;
        k += cuffs;
        let outcome = |k: usize| {
            Outcome::from_word(f[k]).ok_or_else(|| err(ln + 1, format!("outcome {:?}", f[k])))
        };
        let figs = |k: usize| -> Result<Option<Figures>, PopulationError> {
            if f[k].is_empty() {
                return Ok(None);
            }
            Ok(Some(Figures {
                worst_peak_kpa: real(k)?,
                cop_shift_mm: real(k + 1)?,
                displacement_mm: real(k + 2)?,
                secured_peak_kpa: real(k + 3)?,
                strap_skin_kpa: real(k + 4)?,
            }))
        };
        let generic = Evaluation {
            outcome: outcome(k)?,
            figures: figs(k + 3)?,
            reason: f[k + 3 + FIGURES.len()].to_string(),
        };
        k += 3 + FIGURES.len() + 1;
        let mut custom = if f[k].is_empty() {
            None
        } else {
            Some(Evaluation {
                outcome: outcome(k)?,
                figures: figs(k + 1)?,
                reason: String::new(),
            })
        };
        let mut rect = None;
        if let (Some(n), Some(kind)) = (rectified, f.get(base_width)) {
            let k = base_width;
            if !kind.is_empty() {
                let kind = CustomKind::from_word(kind)
                    .ok_or_else(|| err(ln + 1, format!("custom_kind {kind:?}")))?;
                let evaluations = f[k + 1]
                    .parse::<usize>()
                    .map_err(|_| err(ln + 1, format!("rectified_evaluations {:?}", f[k + 1])))?;
                let skin_copy = Evaluation {
                    outcome: outcome(k + 2)?,
                    figures: figs(k + 3)?,
                    reason: String::new(),
                };
                let v0 = k + 3 + FIGURES.len();
                let values = if kind == CustomKind::Rectified {
                    f[v0..v0 + n].iter().map(|v| v.to_string()).collect()
                } else {
                    Vec::new()
                };
                rect = Some(Rectified {
                    kind,
                    skin_copy,
                    evaluations,
                    values,
                });
            }
            if let Some(c) = custom.as_mut() {
                c.reason = f[width - 1].to_string();
            }
        }
        rows.push(LimbResult {
            index,
            group: f[1].to_string(),
            parameters: params,
            girth_mm: girth,
            generic,
            custom,
            rectified: rect,
        });
    }
    Ok(rows)
}

/// Merge shard tables (`(file name, text)`): headers must match; rows sorted by `limb_index`;
/// duplicates and gaps (a missing shard) are errors.
pub fn merge(files: &[(String, String)]) -> Result<String, PopulationError> {
    cuff_optimise::sweep::merge_rows(files, "limb_index").map_err(|e| match e {
        cuff_optimise::OptimiseError::Merge { file, message } => {
            PopulationError::Table { file, message }
        }
        other => PopulationError::Table {
            file: files.first().map(|f| f.0.clone()).unwrap_or_default(),
            message: other.to_string(),
        },
    })
}
