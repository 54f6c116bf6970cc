//! The files of a population run (`limbs.csv`, `summary.json`, `peak_vs_girth.png`,
//! `genericity.png`) and its text, all from the per-limb rows, so that `cuff merge` of shard
//! folders writes the unsharded run's bytes.

use crate::common::output::write_atomic;
use crate::population::pictures::{
    write_genericity, write_peak_vs_girth, GenericityPoint, LimbPoint, PeakPlot,
};
use crate::Failure;
use anyhow::{Context, Result};
use cuff_population::table::{self, ratios};
use cuff_population::{LimbResult, Meta, Spread, Summary};
use std::fmt::Write as _;
use std::path::Path;

/// The pain threshold drawn on the peak picture (kPa): the optimiser's default peak limit.
const LIMIT_KPA: f64 = cuff_optimise::objective::DEFAULT_MAX_PEAK_PRESSURE_KPA;

/// A population run's rows and their summary.
pub(crate) struct Report {
    pub rows: Vec<LimbResult>,
    pub summary: Summary,
}

impl Report {
    pub fn new(meta: Meta, mut rows: Vec<LimbResult>) -> Report {
        rows.sort_by_key(|r| r.index);
        Report {
            summary: Summary::new(meta, &rows),
            rows,
        }
    }

    /// The cuff whose girth the pictures show: the one with the largest mean girth (the
    /// calf's on a shank, where the widest limbs stop fitting).
    fn girth_cuff(&self) -> Option<(usize, &str)> {
        let m = &self.summary.run;
        m.cuffs
            .iter()
            .enumerate()
            .filter_map(|(k, c)| {
                self.summary
                    .girth_mm
                    .get(c)
                    .map(|s| (k, c.as_str(), s.mean))
            })
            .max_by(|a, b| a.2.total_cmp(&b.2).then(b.0.cmp(&a.0)))
            .map(|(k, c, _)| (k, c))
    }

    /// The run as text (a paragraph and a table).
    pub fn text(&self) -> String {
        let s = &self.summary;
        let m = &s.run;
        let mut t = String::new();
        let _ = writeln!(
            t,
            "population: {} ({} limbs, seed {})",
            m.population, m.limbs, m.seed
        );
        let _ = writeln!(t, "  {}", m.model);
        let _ = writeln!(t, "design: {} at {}", m.design, m.fidelity);
        let outcomes: Vec<String> = s.outcomes.iter().map(|(k, v)| format!("{k} {v}")).collect();
        let _ = writeln!(
            t,
            "fitted (fits and holds): {:.1} % of {} limbs; fits: {:.1} %  ({})",
            100.0 * s.fitted_fraction,
            s.evaluated,
            100.0 * s.fits_fraction,
            outcomes.join(", ")
        );
        let _ = writeln!(
            t,
            "over the fitted limbs:        P50      P95      max     mean"
        );
        for (name, sp) in &s.figures {
            let _ = writeln!(
                t,
                "  {name:<28} {:>8.2} {:>8.2} {:>8.2} {:>8.2}",
                sp.p50, sp.p95, sp.max, sp.mean
            );
        }
        for w in &s.worst_served {
            let params: Vec<String> = w
                .parameters
                .iter()
                .map(|(k, v)| format!("{k} {v:.3}"))
                .collect();
            let _ = writeln!(
                t,
                "  worst served: limb {} ({}): {:.1} kPa, CoP shift {:.2} mm; {}",
                w.limb_index,
                w.group,
                w.worst_peak_kpa.unwrap_or(f64::NAN),
                w.worst_cop_shift_mm.unwrap_or(f64::NAN),
                params.join(", ")
            );
        }
        if let Some(g) = &s.genericity {
            let fmt = |sp: &Option<Spread>| {
                sp.map_or("-".to_string(), |x| {
                    format!("P50 {:.2}, P95 {:.2}, max {:.2}", x.p50, x.p95, x.max)
                })
            };
            let _ = writeln!(
                t,
                "cost of genericity on {} limbs (held by the generic design {}, by their own custom cuff {}, both {}):",
                g.limbs, g.generic_fitted, g.custom_fitted, g.both_fitted
            );
            let _ = writeln!(t, "  peak ratio custom/generic: {}", fmt(&g.peak_ratio));
            let _ = writeln!(
                t,
                "  CoP-shift ratio custom/generic: {}",
                fmt(&g.cop_shift_ratio)
            );
            if let (Some(x), Some(r)) = (&g.rectified, &m.rectify) {
                let _ = writeln!(
                    t,
                    "  custom cuffs rectified by {} (at most {} evaluations per limb): {} rectified, {} kept the skin copy, {} not searched",
                    r.space_file, r.max_evals, x.rectified, x.skin_copy, x.not_searched
                );
                let _ = writeln!(
                    t,
                    "  peak ratio custom/skin copy: {}; skin copies held {}",
                    fmt(&x.rectified_peak_ratio),
                    x.skin_copy_fitted
                );
            }
        }
        t
    }
}

/// The pictures a population folder may hold.
const PICTURES: [&str; 2] = ["peak_vs_girth.png", "genericity.png"];

/// Write a report's files into `dir` (created if missing): the table, the pictures (a picture
/// this run does not draw is removed, so none is left from an earlier run into the folder), and
/// `summary.json` last, the file a merge trusts, so that a crash leaves no summary over another
/// run's table.
pub(crate) fn write_population(dir: &Path, r: &Report, pictures: bool, page: bool) -> Result<()> {
    crate::common::output::begin_outputs(dir, "summary.json")?;
    if page {
        crate::report::write_population(dir, &r.summary, &r.rows)?;
    } else {
        crate::report::remove_stale(dir)?;
    }
    let m = &r.summary.run;
    let rectified = m.rectify.as_ref().map(|x| &x.parameters[..]);
    let csv = table::table(&m.parameters, &m.cuffs, rectified, &r.rows);
    write_atomic(&dir.join("limbs.csv"), csv.as_bytes())?;
    let drawn = if pictures {
        write_pictures(dir, r)?
    } else {
        Vec::new()
    };
    for name in PICTURES.iter().filter(|n| !drawn.contains(n)) {
        match std::fs::remove_file(dir.join(name)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(e).with_context(|| format!("removing the old {name}"))
            }
            _ => {}
        }
    }
    let mut json = serde_json::to_string_pretty(&r.summary).context("summary.json")?;
    json.push('\n');
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    Ok(())
}

/// Draw the pictures the report has data for; their names.
fn write_pictures(dir: &Path, r: &Report) -> Result<Vec<&'static str>> {
    let Some((k, cuff)) = r.girth_cuff() else {
        return Ok(Vec::new());
    };
    let girth = |row: &LimbResult| row.girth_mm.get(k).copied().flatten();
    let points: Vec<LimbPoint> = r
        .rows
        .iter()
        .filter_map(|row| {
            Some(LimbPoint {
                girth_mm: girth(row)?,
                worst_peak_kpa: row.generic.figures.map_or(0.0, |f| f.worst_peak_kpa),
                fitted: row.generic.outcome.holds(),
            })
        })
        .collect();
    let s = &r.summary;
    let label = format!("girth at the {cuff} cuff (mm)");
    let title = format!("{} on {}", s.run.design, s.run.population);
    write_peak_vs_girth(
        &dir.join(PICTURES[0]),
        &PeakPlot {
            title: &title,
            girth_label: &label,
            points: &points,
            limit_kpa: Some(LIMIT_KPA),
            p95_kpa: s.figures.get("worst_peak_pressure_kpa").map(|x| x.p95),
        },
    )?;
    if s.genericity.is_some() {
        let g: Vec<GenericityPoint> = r
            .rows
            .iter()
            .filter_map(|row| {
                ratios(row)?;
                let (a, b) = (row.generic.figures?, row.custom.as_ref()?.figures?);
                Some(GenericityPoint {
                    girth_mm: girth(row)?,
                    generic_peak_kpa: a.worst_peak_kpa,
                    custom_peak_kpa: b.worst_peak_kpa,
                    generic_cop_mm: a.cop_shift_mm,
                    custom_cop_mm: b.cop_shift_mm,
                })
            })
            .collect();
        let own = if s.run.rectify.is_some() {
            "rectified custom cuff"
        } else {
            "custom cuff"
        };
        let title = format!(
            "the cost of genericity: {} against each limb's own {own}",
            s.run.design
        );
        write_genericity(&dir.join(PICTURES[1]), &title, &label, &g)?;
        return Ok(PICTURES.to_vec());
    }
    Ok(PICTURES[..1].to_vec())
}

/// Merge population shard folders into `out`: their runs must agree, their tables join.
pub(crate) fn merge_dirs(
    dirs: &[std::path::PathBuf],
    out: &Path,
    pictures: bool,
    page: bool,
) -> Result<Report, Failure> {
    let (meta, rows) = read_shards(dirs).map_err(Failure::Input)?;
    let report = Report::new(meta, rows);
    write_population(out, &report, pictures, page).map_err(Failure::Output)?;
    Ok(report)
}

/// The shards' common run and their rows, merged and checked complete.
fn read_shards(dirs: &[std::path::PathBuf]) -> Result<(Meta, Vec<LimbResult>), String> {
    let mut meta: Option<(String, Meta)> = None;
    let mut tables = Vec::with_capacity(dirs.len());
    for d in dirs {
        let shown = d.display().to_string();
        let read = |name: &str| {
            std::fs::read_to_string(d.join(name)).map_err(|e| {
                format!("{shown}: cannot read {name} ({e}): is it a `cuff population` folder?")
            })
        };
        let summary: Summary = serde_json::from_str(&read("summary.json")?)
            .map_err(|e| format!("{shown}/summary.json: not a population summary ({e})"))?;
        match &meta {
            None => meta = Some((shown.clone(), summary.run)),
            Some((first, m)) if *m != summary.run => {
                return Err(format!(
                    "{shown} was run differently from {first} (another design, population, fidelity or --custom): its summary's `run` blocks differ"
                ))
            }
            Some(_) => {}
        }
        tables.push((format!("{shown}/limbs.csv"), read("limbs.csv")?));
    }
    let Some((_, meta)) = meta else {
        return Err("give at least one folder to merge".into());
    };
    let (n_params, n_cuffs) = (meta.parameters.len(), meta.cuffs.len());
    let n_rect = meta.rectify.as_ref().map(|x| x.parameters.len());
    for (name, text) in &tables {
        table::parse(text, name, n_params, n_cuffs, n_rect).map_err(|e| e.to_string())?;
    }
    let merged = table::merge(&tables).map_err(|e| e.to_string())?;
    let rows = table::parse(&merged, "merged limbs.csv", n_params, n_cuffs, n_rect)
        .map_err(|e| e.to_string())?;
    if rows.len() != meta.limbs {
        return Err(format!(
            "the folders hold {} of the population's {} limbs: is a shard missing?",
            rows.len(),
            meta.limbs
        ));
    }
    Ok((meta, rows))
}
