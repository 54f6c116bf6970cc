//! `report.html`: the orthotist's view of a run, an optimisation or a population, one
//! self-contained page written beside the other outputs (`--no-report` skips it).
//!
//! The page holds its data as JSON ([`view`]: the summary, every cuff's cells as in its CSV,
//! the painted skin mesh of [`crate::view3d`] with the cell under each vertex) and draws it
//! with an inlined script and three.js ([`html`]): the summary with the thresholds passed or
//! not, the pressure maps with the value under the pointer, the limb in 3-D (rotate, zoom,
//! click a cell for its pressure, tissue and position), the load cases, spring curves and gait
//! plots; side by side for optimise's before and after; distributions and the worst-served
//! limbs for a population. The studio ([`crate::studio`]) serves the same page and script.
//!
//! The page holds no timing and no date, so the same inputs give the same bytes.

pub(crate) mod html;
pub(crate) mod view;

use crate::common::output::write_atomic;
use anyhow::{Context, Result};
use serde::Serialize;
use std::path::Path;
pub(crate) use view::DesignView;

/// The file this module writes.
pub(crate) const FILE: &str = "report.html";

/// A `cuff run`'s page.
#[derive(Serialize)]
struct RunPage<'a> {
    kind: &'static str,
    design: &'a DesignView,
}

/// A `cuff optimise`'s page: the search's summary (its timings left out) and the two designs.
#[derive(Serialize)]
struct OptimisePage<'a> {
    kind: &'static str,
    summary: serde_json::Value,
    before: &'a DesignView,
    after: &'a DesignView,
}

/// A `cuff population`'s page: its summary and one row per limb.
#[derive(Serialize)]
struct PopulationPage<'a> {
    kind: &'static str,
    summary: &'a cuff_population::Summary,
    limbs: Vec<LimbRow>,
    limit_kpa: f64,
}

/// One limb's figures for the distributions (the design's generic cuff).
#[derive(Serialize)]
struct LimbRow {
    index: usize,
    outcome: String,
    worst_peak_kpa: Option<f64>,
    secured_peak_kpa: Option<f64>,
    displacement_mm: Option<f64>,
    strap_skin_kpa: Option<f64>,
}

fn write_page(dir: &Path, title: &str, what: &str, data: &impl Serialize) -> Result<()> {
    let text = html::page(title, what, data).context("serialising report.html")?;
    write_atomic(&dir.join(FILE), text.as_bytes())
}

/// Remove an earlier run's `report.html` from `dir` (a rerun with `--no-report` must not leave
/// a page of another result beside its files).
pub(crate) fn remove_stale(dir: &Path) -> Result<()> {
    match std::fs::remove_file(dir.join(FILE)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("removing the old {FILE}"))
        }
        _ => Ok(()),
    }
}

/// `dir/report.html` of `design`, or with none, no stale page left.
pub(crate) fn write_or_remove(dir: &Path, design: Option<&DesignView>) -> Result<()> {
    match design {
        Some(d) => write_run(dir, d),
        None => remove_stale(dir),
    }
}

/// Write `dir/report.html` of one solved design.
pub(crate) fn write_run(dir: &Path, design: &DesignView) -> Result<()> {
    let name = design.summary["scene"].as_str().unwrap_or("cuff run");
    let page = RunPage {
        kind: "run",
        design,
    };
    write_page(dir, name, "cuff run: the limb secured in its cuffs", &page)
}

/// Write `dir/report.html` of an optimisation: the search's summary, before and after.
pub(crate) fn write_optimise(
    dir: &Path,
    summary: &impl Serialize,
    before: &DesignView,
    after: &DesignView,
) -> Result<()> {
    let summary = view::without_timings(serde_json::to_value(summary).context("the summary")?);
    let page = OptimisePage {
        kind: "optimise",
        summary,
        before,
        after,
    };
    let name = after.summary["scene"].as_str().unwrap_or("cuff optimise");
    write_page(
        dir,
        name,
        "cuff optimise: the design before and after",
        &page,
    )
}

/// Write `dir/report.html` of a population run.
pub(crate) fn write_population(
    dir: &Path,
    summary: &cuff_population::Summary,
    rows: &[cuff_population::LimbResult],
) -> Result<()> {
    let limbs = rows
        .iter()
        .map(|r| {
            let f = r.generic.figures.as_ref();
            LimbRow {
                index: r.index,
                outcome: r.generic.outcome.word().to_string(),
                worst_peak_kpa: f.map(|f| f.worst_peak_kpa),
                secured_peak_kpa: f.map(|f| f.secured_peak_kpa),
                displacement_mm: f.map(|f| f.displacement_mm),
                strap_skin_kpa: f.map(|f| f.strap_skin_kpa),
            }
        })
        .collect();
    let page = PopulationPage {
        kind: "population",
        summary,
        limbs,
        limit_kpa: cuff_optimise::objective::DEFAULT_MAX_PEAK_PRESSURE_KPA,
    };
    let name = format!("population {}", summary.run.population);
    write_page(
        dir,
        &name,
        "cuff population: one design on every limb",
        &page,
    )
}
