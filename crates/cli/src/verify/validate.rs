//! `cuff validate [--json] [--reference DIR] [--fidelity F]`: the built-in validation suite of
//! the model ladder (issue 3 item 6): Hertz closed forms, the thesis' Table 8.1 case with every
//! model beside the published ratios, and every case of `fe_thin_layer.json`.
//!
//! The finite-element reference is the one embedded in the binary unless `--reference` names
//! another. Exit 0 when every row with a tolerance is inside it, 1 when one is not, 2 when the reference
//! data cannot be found or read.

use crate::common::fidelity::FidelityArg;
use crate::common::units::{kpa, mm};
use crate::Failure;
use cuff_foundation::Fidelity;
use cuff_verify::validate::{
    all_pass, parse_fe_cases, run_suite, ValidationRow, BUILTIN_FE_SOURCE, FE_THIN_LAYER_JSON,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The finite-element reference file inside a reference folder.
const FE_FILE: &str = "fe_thin_layer.json";

#[derive(Debug, clap::Args)]
pub struct ValidateArgs {
    /// Print the rows as JSON instead of the tables
    #[arg(long)]
    pub json: bool,
    /// Folder holding fe_thin_layer.json (or the file itself); default: the built-in reference
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Grid resolution and contact-solver tolerance of every model
    #[arg(long, value_enum, ignore_case = true, default_value = "Balanced")]
    pub fidelity: FidelityArg,
}

/// The finite-element reference as `(name, JSON text)`: the file given with `--reference`
/// (`DIR/fe_thin_layer.json`, or the file itself), else the one embedded in the binary.
pub(crate) fn fe_reference(given: Option<&Path>) -> Result<(String, String), Failure> {
    let Some(given) = given else {
        return Ok((
            BUILTIN_FE_SOURCE.to_string(),
            FE_THIN_LAYER_JSON.to_string(),
        ));
    };
    let path = if given.is_dir() {
        given.join(FE_FILE)
    } else {
        given.to_path_buf()
    };
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Failure::Input(format!(
            "cannot read the finite-element reference {}: {e}; pass --reference DIR (the folder holding {FE_FILE}) or leave it out to use the built-in one",
            path.display()
        ))
    })?;
    Ok((path.display().to_string(), text))
}

/// The JSON printed by `--json`.
#[derive(Debug, Serialize)]
struct Report<'a> {
    reference: String,
    fidelity: &'static str,
    all_pass: bool,
    suite_seconds: f64,
    rows: &'a [ValidationRow],
}

/// Whether a case is axisymmetric (force in N) rather than plane strain (N/m).
fn is_sphere(case: &str) -> bool {
    case.contains("sphere")
}

/// One (case, model) group of rows: the quantities of one solve.
struct Group<'a> {
    case: &'a str,
    model: &'a str,
    rows: Vec<&'a ValidationRow>,
}

impl Group<'_> {
    fn get(&self, quantity: &str) -> Option<&ValidationRow> {
        self.rows.iter().copied().find(|r| r.quantity == quantity)
    }
}

fn groups(rows: &[ValidationRow]) -> Vec<Group<'_>> {
    let mut out: Vec<Group<'_>> = Vec::new();
    for r in rows {
        match out.last_mut() {
            Some(g) if g.case == r.case && g.model == r.model => g.rows.push(r),
            _ => out.push(Group {
                case: &r.case,
                model: &r.model,
                rows: vec![r],
            }),
        }
    }
    out
}

/// A Markdown table with every column padded to its widest cell; `right[i]` right-aligns.
fn table(header: &[&str], right: &[bool], body: &[Vec<String>]) -> String {
    let width = |i: usize| {
        body.iter()
            .map(|row| row.get(i).map_or(0, |c| c.chars().count()))
            .chain(std::iter::once(header[i].chars().count()))
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..header.len()).map(width).collect();
    let line = |cells: Vec<String>| {
        let padded: Vec<String> = cells
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let pad = widths[i].saturating_sub(c.chars().count());
                if right[i] {
                    format!("{}{c}", " ".repeat(pad))
                } else {
                    format!("{c}{}", " ".repeat(pad))
                }
            })
            .collect();
        format!("| {} |\n", padded.join(" | "))
    };
    let mut s = line(header.iter().map(|h| h.to_string()).collect());
    let rule: Vec<String> = widths
        .iter()
        .zip(right)
        .map(|(w, r)| {
            if *r {
                format!("{}:", "-".repeat(w + 1))
            } else {
                "-".repeat(w + 2)
            }
        })
        .collect();
    s.push_str(&format!("|{}|\n", rule.join("|")));
    for row in body {
        s.push_str(&line(row.clone()));
    }
    s
}

fn pct(rel: f64) -> String {
    format!("{:+.2} %", 100.0 * rel)
}

/// Display value of a quantity: force as is (N or N/m), pressures in kPa, widths in mm.
fn shown(quantity: &str, v: f64) -> f64 {
    match quantity {
        "p_max" | "p_mean" => kpa(v),
        "contact_half_width" => mm(v),
        _ => v,
    }
}

fn sig(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.1}")
    } else if a >= 1.0 {
        format!("{v:.3}")
    } else {
        format!("{v:.4}")
    }
}

/// The main table: for every case a reference line, then every model's values and errors.
pub fn render_main(rows: &[ValidationRow]) -> String {
    let header = [
        "case",
        "model",
        "force",
        "err",
        "p_max kPa",
        "err",
        "half-width mm",
        "err",
        "ms",
        "tol",
        "pass",
    ];
    let right = [
        false, false, true, true, true, true, true, true, true, true, false,
    ];
    let mut body: Vec<Vec<String>> = Vec::new();
    let mut last_case = "";
    for g in groups(rows) {
        if g.case != last_case {
            last_case = g.case;
            let unit = if is_sphere(g.case) { "N" } else { "N/m" };
            let reference = if g.case.starts_with("hertz") || g.case.starts_with("thesis") {
                "Hertz"
            } else {
                "FE"
            };
            let val = |q: &str| {
                g.get(q)
                    .map(|r| sig(shown(q, r.reference)))
                    .unwrap_or_default()
            };
            body.push(vec![
                g.case.to_string(),
                reference.to_string(),
                format!("{} {unit}", val("force")),
                String::new(),
                val("p_max"),
                String::new(),
                val("contact_half_width"),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
            ]);
        }
        let cell = |q: &str| -> (String, String) {
            g.get(q).map_or((String::new(), String::new()), |r| {
                (sig(shown(q, r.value)), pct(r.rel_error))
            })
        };
        let (f, fe) = cell("force");
        let (p, pe) = cell("p_max");
        let (a, ae) = cell("contact_half_width");
        let seconds = g.rows.first().map_or(0.0, |r| r.seconds);
        let tol = g
            .rows
            .first()
            .and_then(|r| r.tolerance)
            .map_or("—".to_string(), |t| format!("{:.1} %", 100.0 * t));
        let pass = if g.rows.iter().all(|r| r.tolerance.is_none()) {
            "reported"
        } else if g.rows.iter().all(|r| r.pass) {
            "ok"
        } else {
            "FAIL"
        };
        body.push(vec![
            String::new(),
            g.model.to_string(),
            f,
            fe,
            p,
            pe,
            a,
            ae,
            format!("{:.2}", 1e3 * seconds),
            tol,
            pass.to_string(),
        ]);
    }
    table(&header, &right, &body)
}

/// The thesis' Table 8.1 case: every model as ratios to Hertz, beside the published ratios.
pub fn render_thesis(rows: &[ValidationRow]) -> String {
    let header = [
        "model",
        "layer",
        "p_max/Hertz",
        "thesis",
        "p_mean/Hertz",
        "thesis",
        "force/Hertz",
        "thesis",
        "radius/Hertz",
        "ms",
    ];
    let right = [false, false, true, true, true, true, true, true, true, true];
    let mut body = Vec::new();
    for g in groups(rows)
        .into_iter()
        .filter(|g| g.case.starts_with("thesis"))
    {
        let ratio = |q: &str| {
            g.get(q)
                .map_or(String::new(), |r| format!("{:.3}", 1.0 + r.rel_error))
        };
        let thesis = |q: &str| {
            g.get(q)
                .and_then(|r| r.thesis_ratio)
                .map_or("—".to_string(), |t| format!("{t}"))
        };
        let layer = if g.case.contains("H=2a") {
            "h = 2a_Hertz"
        } else {
            "half-space"
        };
        body.push(vec![
            g.model.to_string(),
            layer.to_string(),
            ratio("p_max"),
            thesis("p_max"),
            ratio("p_mean"),
            thesis("p_mean"),
            ratio("force"),
            thesis("force"),
            ratio("contact_half_width"),
            format!("{:.2}", 1e3 * g.rows.first().map_or(0.0, |r| r.seconds)),
        ]);
    }
    table(&header, &right, &body)
}

fn render_text(reference: &str, fidelity: Fidelity, rows: &[ValidationRow], secs: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "cuff validate: fidelity {}, finite-element reference {}\n",
        fidelity.name(),
        reference
    );
    s.push_str(&render_main(rows));
    let _ = writeln!(
        s,
        "\nforce in N (spheres) or N/m (cylinders); err = model / reference − 1; ms = solve time.\n\
         Winkler and Pasternak are reported, never failed; HalfSpace and LayeredElastic must be\n\
         within 1 %, Auto within 2 % at Balanced."
    );
    let _ = writeln!(
        s,
        "\nThesis Table 8.1 case: sphere R = 100 mm, 1 mm into foam with ν = 0.05, E = 1 MPa\n\
         (ratios to Hertz; the thesis' published ratios for comparison, never as expected values)\n"
    );
    s.push_str(&render_thesis(rows));
    let checked = rows.iter().filter(|r| r.tolerance.is_some()).count();
    let failed: Vec<&ValidationRow> = rows.iter().filter(|r| !r.pass).collect();
    if failed.is_empty() {
        let _ = writeln!(
            s,
            "\nall {checked} checked rows within tolerance ({} rows, suite {secs:.2} s)",
            rows.len()
        );
    } else {
        let _ = writeln!(
            s,
            "\n{} of {checked} checked rows OUT OF TOLERANCE:",
            failed.len()
        );
        for r in failed {
            let _ = writeln!(
                s,
                "  {} {} {}: error {} > {}",
                r.case,
                r.model,
                r.quantity,
                pct(r.rel_error),
                r.tolerance.map_or("—".to_string(), pct)
            );
        }
    }
    s
}

pub fn run(args: &ValidateArgs) -> Result<i32, Failure> {
    let (reference, text) = fe_reference(args.reference.as_deref())?;
    let cases = parse_fe_cases(&text, &reference).map_err(|e| Failure::Input(e.to_string()))?;
    let fidelity: Fidelity = args.fidelity.into();
    let t0 = Instant::now();
    let rows = match run_suite(&cases, fidelity) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("error: the validation suite could not run: {e}");
            return Ok(1);
        }
    };
    let secs = t0.elapsed().as_secs_f64();
    let pass = all_pass(&rows);
    if args.json {
        let report = Report {
            reference: reference.clone(),
            fidelity: fidelity.name(),
            all_pass: pass,
            suite_seconds: secs,
            rows: &rows,
        };
        let json = serde_json::to_string_pretty(&report)
            .map_err(|e| Failure::Output(anyhow::Error::from(e)))?;
        println!("{json}");
    } else {
        print!("{}", render_text(&reference, fidelity, &rows, secs));
    }
    Ok(if pass { 0 } else { 1 })
}
