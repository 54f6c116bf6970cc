//! `cuff indent CASE.ron [--json] [--out DIR]`: one indentation experiment (issue 3 item 5).
//!
//! Parse (RON errors name `file:line:col`) → validate (errors name the field and its valid
//! range) → solve with the requested or automatically chosen rung → print a summary or the
//! JSON; with `--out`, write `indent.json` (last) and `pressure_profile.png`.

use crate::common::output::{ensure_dir, write_atomic, write_atomic_with};
use crate::common::plot::{init_fonts, FONT};
use crate::common::units::KPA_PER_MMHG;
use crate::Failure;
use anyhow::{anyhow, Context, Result};
use cuff_foundation::ladder::indentation::ValidCase;
use cuff_foundation::FoundationError;
use cuff_foundation::SolveStatus;
use cuff_verify::indent_case::{solve, BodySpec, IndentCase, IndentResult, IndenterSpec};
use cuff_verify::VerifyError;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct IndentArgs {
    /// Indentation case (RON), e.g. designs/indent-cylinder-layer.ron
    pub case: PathBuf,
    /// Print the result as JSON instead of the readable summary
    #[arg(long)]
    pub json: bool,
    /// Also write indent.json and pressure_profile.png into this folder
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Read, parse and validate the case file; every failure is a message for the user.
fn load(path: &Path) -> std::result::Result<(IndentCase, ValidCase), String> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read the indentation case {file}: {e}"))?;
    let case = IndentCase::from_ron(&text).map_err(|e| match e {
        VerifyError::Parse {
            line,
            column,
            message,
        } => format!("{file}:{line}:{column}: {message}"),
        other => format!("{file}: {other}"),
    })?;
    let valid = case.validate().map_err(|e| format!("{file}: {e}"))?;
    Ok((case, valid))
}

/// One line describing the case as written (mm, kPa).
fn describe(case: &IndentCase) -> String {
    let indenter = match case.indenter {
        IndenterSpec::Cylinder { radius_mm } => {
            format!("cylinder R = {radius_mm} mm (plane strain, per unit length)")
        }
        IndenterSpec::Sphere { radius_mm } => format!("sphere R = {radius_mm} mm"),
        IndenterSpec::FlatPunch { radius_mm } => format!("flat punch radius {radius_mm} mm"),
    };
    let body = match &case.body {
        BodySpec::BondedLayers(layers) => {
            let list: Vec<String> = layers
                .iter()
                .map(|l| {
                    format!(
                        "{} mm (E {} kPa, ν {})",
                        l.thickness_mm, l.youngs_modulus_kpa, l.poisson
                    )
                })
                .collect();
            format!("bonded layers on a rigid base [{}]", list.join(", "))
        }
        BodySpec::HalfSpace {
            youngs_modulus_kpa,
            poisson,
        } => format!("half-space (E {youngs_modulus_kpa} kPa, ν {poisson})"),
    };
    format!(
        "{indenter} into {body}, depth {} mm, fidelity {}",
        case.depth_mm,
        case.fidelity.name()
    )
}

/// The readable summary.
pub fn render_text(file: &Path, case: &IndentCase, r: &IndentResult) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "case: {}", file.display());
    let _ = writeln!(s, "{}", describe(case));
    let _ = writeln!(s, "model: {}", r.model);
    let _ = writeln!(s, "why: {}", r.model_reason);
    let _ = writeln!(
        s,
        "status: {} ({} contact iterations, solved in {:.4} s)",
        r.status.name(),
        r.iterations,
        r.solve_seconds
    );
    if let Some(f) = r.force_per_length_n_per_m {
        let _ = writeln!(s, "force per length: {f:.4} N/m");
    }
    if let Some(f) = r.force_n {
        let _ = writeln!(s, "force: {f:.5} N");
    }
    let _ = writeln!(
        s,
        "peak pressure: {:.3} kPa ({:.1} mmHg)",
        r.p_max_kpa,
        r.p_max_kpa / KPA_PER_MMHG
    );
    if let Some(a) = r.contact_half_width_mm {
        let _ = writeln!(s, "contact half-width: {a:.4} mm");
    }
    if let Some(a) = r.contact_radius_mm {
        let _ = writeln!(s, "contact radius: {a:.4} mm");
    }
    s
}

fn draw_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// The pressure profile through the centre: kPa on the left axis, mmHg on the right.
pub fn profile_png(path: &Path, r: &IndentResult, title: &str) -> Result<()> {
    init_fonts()?;
    let (mut x0, mut x1) = r
        .profile
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[0]), hi.max(p[0]))
        });
    if !(x0.is_finite() && x1.is_finite() && x1 > x0) {
        (x0, x1) = (-1.0, 1.0);
    }
    let pmax = r.p_max_kpa.max(1e-9) * 1.1;
    let root = BitMapBackend::new(path, (900, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 19))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .right_y_label_area_size(60)
        .build_cartesian_2d(x0..x1, 0.0..pmax)
        .map_err(draw_err)?
        .set_secondary_coord(x0..x1, 0.0..pmax / KPA_PER_MMHG);
    let x_desc = if r.contact_half_width_mm.is_some() {
        "x across the cylinder axis (mm)"
    } else {
        "distance along a diameter (mm)"
    };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("contact pressure (kPa)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(draw_err)?;
    chart
        .configure_secondary_axes()
        .y_desc("mmHg")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(draw_err)?;
    let pts: Vec<(f64, f64)> = r.profile.iter().map(|p| (p[0], p[1])).collect();
    chart
        .draw_series(LineSeries::new(pts, BLUE.stroke_width(2)))
        .map_err(draw_err)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

fn write_outputs(dir: &Path, r: &IndentResult, json: &str, title: &str) -> Result<()> {
    ensure_dir(dir)?;
    write_atomic_with(&dir.join("pressure_profile.png"), |tmp| {
        profile_png(tmp, r, title)
    })?;
    // indent.json last: its presence means the picture is complete
    write_atomic(&dir.join("indent.json"), json.as_bytes())
}

pub fn run(args: &IndentArgs) -> std::result::Result<i32, Failure> {
    let (case, valid) = load(&args.case).map_err(Failure::Input)?;
    let result = match solve(&valid) {
        Ok(r) => r,
        // the solver itself gave up: not the user's input
        Err(e @ VerifyError::Ladder(FoundationError::SolverFailed { .. })) => {
            eprintln!("error: {}: {e}", args.case.display());
            return Ok(1);
        }
        Err(e) => return Err(Failure::Input(format!("{}: {e}", args.case.display()))),
    };
    let json = serde_json::to_string_pretty(&result)
        .context("serialising the result")
        .map_err(Failure::Output)?;
    if let Some(dir) = &args.out {
        let force = match (result.force_per_length_n_per_m, result.force_n) {
            (Some(f), _) => format!("{f:.1} N/m"),
            (None, Some(f)) => format!("{f:.3} N"),
            (None, None) => String::new(),
        };
        let title = format!(
            "{} — {}: {force}, peak {:.2} kPa",
            args.case
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            result.model,
            result.p_max_kpa
        );
        write_outputs(dir, &result, &json, &title).map_err(Failure::Output)?;
    }
    if args.json {
        println!("{json}");
    } else {
        print!("{}", render_text(&args.case, &case, &result));
        if let Some(dir) = &args.out {
            println!("\nwrote {}", dir.join("indent.json").display());
        }
    }
    Ok(if result.status == SolveStatus::MaxIterations {
        1
    } else {
        0
    })
}
