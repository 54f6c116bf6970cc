//! `cuff bench [--json] [--out DIR] [--quick] [--study tissue|gait]`: the speed/accuracy trade
//! (issue 7), the same cases as `cargo bench --bench tradeoff` ([`cuff::bench`]); `--study`
//! runs one study alone.
//!
//! Prints the Markdown tables (or with `--json` the whole report); with `--out DIR` also writes
//! `bench.md`, `bench.json`, one CSV per study and `pareto.png` (error against solve time per
//! model, log axes). Progress goes to stderr. Exit 2 when the designs or the finite-element
//! reference cannot be found; 3 when an output cannot be written.

use crate::common::output::{ensure_dir, write_atomic, write_atomic_with};
use crate::common::plot::{init_fonts, FONT};
use crate::Failure;
use anyhow::{anyhow, Result};
use cuff_optimise::DesignSpace;
use cuff_verify::bench::{
    csv, gait, markdown, markdown_gait, markdown_tissue, run, tissue, Config, MemoryProbe, Report,
    SCENES, TISSUE_SCENE,
};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The shipped scenes of the studies ([`SCENES`]), embedded so that `cuff bench` runs from any
/// directory.
const EMBEDDED_SCENES: [(&str, &str); 2] = [
    (
        "h3-shank.ron",
        include_str!("../../../../designs/h3-shank.ron"),
    ),
    (
        "custom-shank.ron",
        include_str!("../../../../designs/custom-shank.ron"),
    ),
];

/// The OpenLimbTT mean limb (CC BY-SA 4.0, see its folder's README) and the shipped scene on it,
/// embedded for the scan studies.
const OPENLIMB_STL: &[u8] =
    include_bytes!("../../../../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl");
const OPENLIMB_SCENE: (&str, &str) = (
    "openlimb-generic.ron",
    include_str!("../../../../designs/openlimb-generic.ron"),
);

/// The soft-tissue scene of the tissue study, embedded.
const TISSUE_SCENE_TEXT: &str = include_str!("../../../../designs/h3-shank-tissue.ron");

/// The tissue study's design space (its base is the scene above), embedded.
const TISSUE_SPACE_FILE: &str = "h3-shank-tissue-space.ron";
const TISSUE_SPACE_TEXT: &str = include_str!("../../../../designs/h3-shank-tissue-space.ron");

/// The gait study's scene and its cycle, embedded.
const GAIT_SCENE_TEXT: &str = include_str!("../../../../designs/h3-shank.ron");
const GAIT_CYCLE_CSV: &str = include_str!("../../../../designs/gait/h3-cycle.csv");

/// The studies `--study` runs alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Study {
    /// The soft-tissue rung: preparing sections, the secured h3-shank-tissue, the FE case both
    /// ways
    Tissue,
    /// A 10-cycle gait at 100 Hz on h3-shank: its cost per step, with the sensor's .asf
    Gait,
    /// h3-shank on 100 ANSUR II limbs, a shape-model population, the robust search over 64 limbs
    Population,
}

/// The population study's populations, embedded with the shape model's meshes.
const SHANK_POPULATION: &str = include_str!("../../../../designs/shank-population.ron");
const OPENLIMB_POPULATION: &str = include_str!("../../../../designs/openlimb-population.ron");
const SHAPE_FILES: [(&str, &[u8]); 5] = [
    (
        "scans/openlimb-tt-2025-04/normalised-mean-limb-shape.stl",
        include_bytes!(
            "../../../../designs/scans/openlimb-tt-2025-04/normalised-mean-limb-shape.stl"
        ),
    ),
    (
        "scans/openlimb-tt-2025-04/normalised-1p20.stl",
        include_bytes!("../../../../designs/scans/openlimb-tt-2025-04/normalised-1p20.stl"),
    ),
    (
        "scans/openlimb-tt-2025-04/normalised-1m20.stl",
        include_bytes!("../../../../designs/scans/openlimb-tt-2025-04/normalised-1m20.stl"),
    ),
    (
        "scans/openlimb-tt-2025-04/normalised-102p.stl",
        include_bytes!("../../../../designs/scans/openlimb-tt-2025-04/normalised-102p.stl"),
    ),
    (
        "scans/openlimb-tt-2025-04/normalised-102m.stl",
        include_bytes!("../../../../designs/scans/openlimb-tt-2025-04/normalised-102m.stl"),
    ),
];

/// The design space of the sweep and space studies, embedded with the scene it is based on.
const SPACE_FILE: &str = "h3-shank-space.ron";
const EMBEDDED_SPACE: &str = include_str!("../../../../designs/h3-shank-space.ron");

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Print the whole report as JSON instead of the tables
    #[arg(long)]
    pub json: bool,
    /// Also write bench.md, bench.json, the CSVs and pareto.png into this folder
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A CI-sized run (seconds): fewer cases and resolutions, Balanced as the scene reference
    #[arg(long)]
    pub quick: bool,
    /// Folder holding h3-shank.ron, custom-shank.ron and h3-shank-space.ron; default: the
    /// built-in copies of the shipped ones
    #[arg(long)]
    pub designs: Option<PathBuf>,
    /// Folder holding fe_thin_layer.json (or the file); default: the built-in reference
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Run this study alone (default: every study)
    #[arg(long, value_enum)]
    pub study: Option<Study>,
}

/// Peak memory from Linux's `/proc/self` (none elsewhere).
const PROC_SELF_MEMORY: MemoryProbe = MemoryProbe {
    reset_peak: reset_peak_rss,
    peak_mib: peak_rss_mib,
};

/// Peak resident memory (`VmHWM`) of this process in MiB, where Linux reports it.
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Reset the peak-RSS mark (Linux: writing 5 to `/proc/self/clear_refs`); false when it cannot.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The scenes of the studies: read from `--designs DIR`, else the embedded shipped ones.
fn scene_texts(designs: Option<&Path>) -> Result<Vec<(String, String)>, Failure> {
    let Some(dir) = designs else {
        return Ok(EMBEDDED_SCENES
            .iter()
            .map(|(name, text)| ((*name).to_owned(), (*text).to_owned()))
            .collect());
    };
    SCENES
        .iter()
        .map(|name| {
            let path = dir.join(name);
            std::fs::read_to_string(&path)
                .map(|text| ((*name).to_owned(), text))
                .map_err(|e| {
                    Failure::Input(format!(
                        "cannot read {}: {e}; --designs DIR must hold {}",
                        path.display(),
                        SCENES.join(", ")
                    ))
                })
        })
        .collect()
}

/// The design space of the studies: `h3-shank-space.ron` in `--designs DIR` (with its base scene
/// beside it), else the embedded shipped one on the embedded `h3-shank.ron`.
fn design_space(designs: Option<&Path>) -> Result<DesignSpace, Failure> {
    if let Some(dir) = designs {
        return crate::optimise::load_space(&dir.join(SPACE_FILE));
    }
    embedded_space(SPACE_FILE, EMBEDDED_SPACE, &EMBEDDED_SCENES)
}

/// The tissue study's space: `h3-shank-tissue-space.ron` in `--designs DIR` when it is there,
/// else the embedded one on the embedded `h3-shank-tissue.ron`.
fn tissue_space(designs: Option<&Path>) -> Result<DesignSpace, Failure> {
    if let Some(path) = designs
        .map(|d| d.join(TISSUE_SPACE_FILE))
        .filter(|p| p.exists())
    {
        return crate::optimise::load_space(&path);
    }
    let bases = [(TISSUE_SCENE, TISSUE_SCENE_TEXT)];
    embedded_space(TISSUE_SPACE_FILE, TISSUE_SPACE_TEXT, &bases)
}

/// A built-in space `text` (named `file`) validated on its base, one of the built-in `bases`.
fn embedded_space(file: &str, text: &str, bases: &[(&str, &str)]) -> Result<DesignSpace, Failure> {
    let input = |e: cuff_optimise::OptimiseError| Failure::Input(e.to_string());
    let raw = cuff_optimise::config::parse(text, file).map_err(input)?;
    let base = Path::new(file).with_file_name(&raw.base);
    let base_name = base
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    let base_text = bases
        .iter()
        .find(|(name, _)| *name == base_name)
        .map(|(_, text)| *text)
        .ok_or_else(|| {
            Failure::Input(format!(
                "the built-in {file} names base {base_name:?}, which is not built in"
            ))
        })?;
    cuff_optimise::config::validate(&raw, file, base_text, base).map_err(input)
}

pub fn run_cmd(a: &BenchArgs) -> Result<i32, Failure> {
    let scenes = scene_texts(a.designs.as_deref())?;
    let space = design_space(a.designs.as_deref())?;
    let (fe_reference_name, fe_reference_json) =
        crate::verify::validate::fe_reference(a.reference.as_deref())?;
    let cfg = Config {
        quick: a.quick,
        scenes,
        space,
        fe_reference_json,
        fe_reference_name,
        memory: Some(PROC_SELF_MEMORY),
        sweep_threads: 2,
        openlimb_stl: OPENLIMB_STL.to_vec(),
        openlimb_scene: Some((OPENLIMB_SCENE.0.to_owned(), OPENLIMB_SCENE.1.to_owned())),
        tissue_scene: Some((TISSUE_SCENE.to_owned(), TISSUE_SCENE_TEXT.to_owned())),
        gait_scene: Some((
            "h3-shank.ron".to_owned(),
            GAIT_SCENE_TEXT.to_owned(),
            GAIT_CYCLE_CSV.to_owned(),
        )),
        tissue_space: Some(tissue_space(a.designs.as_deref())?),
    };
    if a.study == Some(Study::Tissue) {
        return run_tissue(a, &cfg);
    }
    if a.study == Some(Study::Gait) {
        return run_gait(a, &cfg);
    }
    if a.study == Some(Study::Population) {
        return run_population(a, cfg.space);
    }
    let report =
        run(&cfg, &|msg| eprintln!("bench: {msg}")).map_err(|e| Failure::Input(e.to_string()))?;
    if let Some(dir) = &a.out {
        ensure_dir(dir).map_err(Failure::Output)?;
        for (name, text) in csv(&report) {
            write_atomic(&dir.join(name), text.as_bytes()).map_err(Failure::Output)?;
        }
        write_atomic_with(&dir.join("pareto.png"), |p| pareto_png(p, &report))
            .map_err(Failure::Output)?;
    }
    emit_study(a, &markdown(&report), &report)
}

/// `--study tissue`: the tissue study alone, its tables (or JSON); with `--out DIR`
/// `bench.md` and `bench.json` of it.
fn run_tissue(a: &BenchArgs, cfg: &Config) -> Result<i32, Failure> {
    let report = tissue(cfg, &|msg| eprintln!("bench: {msg}"))
        .map_err(|e| Failure::Input(e.to_string()))?
        .ok_or_else(|| Failure::Input("the tissue study was given no scene".into()))?;
    let mut md = String::new();
    markdown_tissue(&mut md, &report);
    emit_study(a, &md, &report)
}

/// `--study gait`: the gait study alone, its table (or JSON); with `--out DIR` `bench.md` and
/// `bench.json` of it.
fn run_gait(a: &BenchArgs, cfg: &Config) -> Result<i32, Failure> {
    let report = gait(cfg, &|msg| eprintln!("bench: {msg}"))
        .map_err(|e| Failure::Input(e.to_string()))?
        .ok_or_else(|| Failure::Input("the gait study was given no scene".into()))?;
    let mut md = String::new();
    markdown_gait(&mut md, &report);
    emit_study(a, &md, &report)
}

/// `--study population`: the population study alone (embedded populations and designs).
fn run_population(a: &BenchArgs, space: cuff_optimise::DesignSpace) -> Result<i32, Failure> {
    use cuff_population::config::{parse, validate};
    let input = |e: &dyn std::fmt::Display| Failure::Input(e.to_string());
    let load = |text: &str, file: &str| {
        let raw = parse(text, file).map_err(|e| input(&e))?;
        let data = SHAPE_FILES
            .iter()
            .map(|(n, b)| ((*n).to_string(), b.to_vec()))
            .collect();
        validate(&raw, file, &data).map_err(|e| input(&e))
    };
    let scene =
        |text: &str, file: &str| cuff_strap::scene::parse_scene(text, file).map_err(|e| input(&e));
    let bench = cuff_verify::bench::PopulationBench {
        anthropometric: (
            load(SHANK_POPULATION, "shank-population.ron")?,
            "h3-shank.ron".into(),
            scene(GAIT_SCENE_TEXT, "h3-shank.ron")?,
        ),
        shape_model: Some((
            load(OPENLIMB_POPULATION, "openlimb-population.ron")?,
            OPENLIMB_SCENE.0.into(),
            scene(OPENLIMB_SCENE.1, OPENLIMB_SCENE.0)?,
        )),
        space,
        quick: a.quick,
    };
    let report = cuff_verify::bench::population_study(&bench, &|msg| eprintln!("bench: {msg}"));
    let mut md = String::new();
    cuff_verify::bench::markdown_population(&mut md, &report);
    emit_study(a, &md, &report)
}

/// A report's `bench.md` and `bench.json` into `--out DIR` (the JSON last), and its tables (or
/// the JSON with `--json`) on stdout.
fn emit_study(a: &BenchArgs, md: &str, report: &impl serde::Serialize) -> Result<i32, Failure> {
    let json = serde_json::to_string_pretty(report)
        .map_err(|e| Failure::Output(anyhow!("cannot serialise the report: {e}")))?;
    if let Some(dir) = &a.out {
        ensure_dir(dir).map_err(Failure::Output)?;
        write_atomic(&dir.join("bench.md"), md.as_bytes()).map_err(Failure::Output)?;
        write_atomic(&dir.join("bench.json"), json.as_bytes()).map_err(Failure::Output)?;
    }
    if a.json {
        println!("{json}");
    } else {
        println!("{md}");
    }
    Ok(0)
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Errors below this are drawn at it (a reference point has error 0 against itself).
const ERROR_FLOOR: f64 = 1e-5;

/// `pareto.png`: error against wall time per model, log axes; left the indentation study
/// (against FE and Hertz), right the scenes (against each model's own finest solve).
fn pareto_png(path: &Path, r: &Report) -> Result<()> {
    init_fonts()?;
    let root = BitMapBackend::new(path, (1300, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            "speed against accuracy (2 shared cores, under load)",
            (FONT, 20),
        )
        .map_err(err)?;
    let panels = root.split_evenly((1, 2));
    let indent = indentation_points(r);
    let scenes: Vec<(String, f64, f64)> = r
        .scenes
        .iter()
        .map(|x| (x.model.clone(), x.time_ms, x.error))
        .collect();
    let models = [
        "Winkler",
        "Pasternak",
        "LayeredElastic",
        "HalfSpace",
        "Auto",
    ];
    for (panel, (title, pts)) in panels.iter().zip([
        (
            "indentation: worst error over the FE cases, per preset",
            &indent,
        ),
        (
            "scenes: max(peak, force) error vs own finest grid (which is drawn at 1e-5)",
            &scenes,
        ),
    ]) {
        draw_panel(panel, title, pts, &models)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// (model, time ms, error) of the indentation study: per model and fidelity, the worst error
/// over the FE cases against the median time (one point per preset, comparable across models).
fn indentation_points(r: &Report) -> Vec<(String, f64, f64)> {
    let mut indent: Vec<(String, f64, f64)> = Vec::new();
    let mut keys: Vec<(String, String)> = Vec::new();
    for x in r.indentation.iter().filter(|x| x.reference == "FE") {
        let m = x.model.split('→').next().unwrap_or(&x.model).to_string();
        if !keys.contains(&(m.clone(), x.fidelity.clone())) {
            keys.push((m, x.fidelity.clone()));
        }
    }
    for (m, f) in keys {
        let sel: Vec<_> = r
            .indentation
            .iter()
            .filter(|x| {
                x.reference == "FE"
                    && x.fidelity == f
                    && x.model.split('→').next().unwrap_or(&x.model) == m
            })
            .collect();
        let mut times: Vec<f64> = sel.iter().map(|x| x.time_ms).collect();
        times.sort_by(f64::total_cmp);
        let worst = sel.iter().map(|x| x.error).fold(0.0, f64::max);
        if let Some(&t) = times.get(times.len() / 2) {
            indent.push((m, t, worst));
        }
    }
    indent
}

/// One panel of `pareto.png`: the points of each model and its front, log axes.
fn draw_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    pts: &[(String, f64, f64)],
    models: &[&str],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let finite: Vec<&(String, f64, f64)> = pts
        .iter()
        .filter(|p| p.1.is_finite() && p.2.is_finite())
        .collect();
    let t_min = finite
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min)
        .max(1e-4);
    let t_max = finite.iter().map(|p| p.1).fold(t_min * 10.0, f64::max);
    let e_max = finite
        .iter()
        .map(|p| p.2)
        .fold(ERROR_FLOOR * 10.0, f64::max);
    let mut ch = ChartBuilder::on(panel)
        .caption(title, (FONT, 15))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(
            (t_min * 0.5..t_max * 2.0).log_scale(),
            (ERROR_FLOOR * 0.5..e_max * 30.0).log_scale(),
        )
        .map_err(err)?;
    ch.configure_mesh()
        .x_desc("solve time (ms)")
        .y_desc("relative error")
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    for (i, m) in models.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        let mut mine: Vec<(f64, f64)> = finite
            .iter()
            .filter(|p| p.0 == *m)
            .map(|p| (p.1, p.2.max(ERROR_FLOOR)))
            .collect();
        if mine.is_empty() {
            continue;
        }
        ch.draw_series(
            mine.iter()
                .map(|&(t, e)| Circle::new((t, e), 4, colour.filled())),
        )
        .map_err(err)?
        .label(*m)
        .legend(move |(x, y)| Circle::new((x + 8, y), 4, colour.filled()));
        // The front: sorted by time, keep each point more accurate than every quicker one.
        mine.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut front = Vec::new();
        let mut best = f64::INFINITY;
        for (t, e) in mine {
            if e < best {
                best = e;
                front.push((t, e));
            }
        }
        ch.draw_series(LineSeries::new(front, colour.stroke_width(2)))
            .map_err(err)?;
    }
    ch.configure_series_labels()
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_scenes_are_the_bench_scenes() {
        let names: Vec<&str> = EMBEDDED_SCENES.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, SCENES);
    }
}
