//! `cuff run SCENE --out DIR [--json]`: secure a limb into a scene's cuffs and write the results.
//!
//! The folder holds what a run writes besides its CSVs: the summary and its terminal text
//! (`summary`, `summary_text`, `limits_out`), the sensors' synthetic recordings (`sensors`), the
//! gait sequence's files (`gait_out`, `gait_laws`, `gait_plot`) and the tissue map
//! (`tissue_plot`). `cuff optimise` and the studio reuse the summary for their designs' pages.

pub(crate) mod gait_laws;
pub(crate) mod gait_out;
pub(crate) mod gait_plot;
pub(crate) mod limits_out;
pub(crate) mod sensors;
pub(crate) mod summary;
pub(crate) mod summary_text;
pub(crate) mod tissue_plot;

use crate::common::output::{begin_outputs, slug, write_atomic, write_atomic_with};
use crate::Failure;
use anyhow::{Context, Result};
use cuff_strap::scene::Scene;
use cuff_strap::solution::Solution;
use cuff_strap::solve::solve_with_progress;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scene file (RON), e.g. designs/h3-shank.ron
    pub scene: PathBuf,
    /// Folder for summary.json, pressure_<cuff>.csv and pressure_<cuff>.png
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Print summary.json on stdout instead of the readable summary
    #[arg(long)]
    pub json: bool,
    /// Skip the PNG pictures (faster on huge grids)
    #[arg(long)]
    pub no_pictures: bool,
    /// Also write printable STL in mm: shell_<cuff>.stl and foam_<cuff>.stl
    #[arg(long)]
    pub stl: bool,
    /// Skip report.html (the page with the summary, the maps and the limb in 3-D)
    #[arg(long)]
    pub no_report: bool,
}

/// The per-cell CSV: one row per cell, so anyone can integrate the force themselves.
/// Cuff `ci`'s cells as CSV; with `tissue` (the limb has bones) a `tissue_mm` column, so scenes
/// without bones keep their file.
pub fn pressure_csv(sol: &Solution, ci: usize, tissue: Option<&[Option<f64>]>) -> String {
    let c = &sol.cuffs[ci];
    let mut s = String::with_capacity(c.grid.cells.len() * 130);
    s.push_str("arc_mm,axial_mm,x_mm,y_mm,z_mm,nx,ny,nz,area_mm2,pressure_kpa");
    s.push_str(if tissue.is_some() {
        ",tissue_mm\n"
    } else {
        "\n"
    });
    for (k, (cell, p)) in c.grid.cells.iter().zip(&c.pressures_pa).enumerate() {
        let _ = write!(
            s,
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.9},{:.9},{:.9},{:.9},{:.9}",
            cell.arc_m * 1e3,
            cell.axial_m * 1e3,
            cell.centre.x * 1e3,
            cell.centre.y * 1e3,
            cell.centre.z * 1e3,
            cell.normal.x,
            cell.normal.y,
            cell.normal.z,
            cell.area_m2 * 1e6,
            p * 1e-3
        );
        match tissue.as_ref().map(|t| t[k]) {
            // an empty field: the normal meets no bone (the tissue runs through the limb)
            Some(None) => s.push_str(",\n"),
            Some(Some(t)) => {
                let _ = writeln!(s, ",{:.6}", t * 1e3);
            }
            None => s.push('\n'),
        }
    }
    s
}

pub fn run(args: &RunArgs) -> std::result::Result<i32, Failure> {
    let (scene, scan) = crate::common::scan::read_scene(&args.scene)?;
    let stl = if args.stl {
        crate::common::stl::stl_files(&scene).map_err(Failure::Input)?
    } else {
        Vec::new()
    };
    let t0 = Instant::now();
    // a gait sequence's steps on a bar (indicatif hides it when stderr is not a terminal)
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} gait steps")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let sol = solve_with_progress(&scene, &|step, steps| {
        bar.set_length(steps as u64);
        bar.set_position(step as u64);
    });
    bar.finish_and_clear();
    let solve_seconds = t0.elapsed().as_secs_f64();
    let mut sum = summary::build(&scene.name, &sol, scene.total_cells(), solve_seconds);
    let sensors = crate::run::sensors::outputs(&scene, &sol).map_err(Failure::Input)?;
    sum.sensors = sensors.iter().map(|s| s.summary.clone()).collect();
    sum.scan = scan
        .as_ref()
        .map(|l| crate::common::scan::summary(&l.report));
    // the tissue under every cell, once: the summary, the CSV and the map read it
    let tissue: Vec<Option<Vec<Option<f64>>>> = sol
        .cuffs
        .iter()
        .map(|c| cuff_strap::tissue::tissue_under_cells(&scene, c, &sol.pose))
        .collect();
    for ((c, t), r) in sum.cuffs.iter_mut().zip(&tissue).zip(&sol.cuffs) {
        if let Some(t) = t {
            let (over, elsewhere) = cuff_strap::tissue::peaks_over_bone(t, &r.pressures_pa);
            c.peak_over_bone_kpa = Some(over * 1e-3);
            c.peak_elsewhere_kpa = Some(elsewhere * 1e-3);
        }
    }
    let gait_sensors = match &sol.gait {
        Some(g) => crate::run::gait_out::sensor_outputs(&scene, g).map_err(Failure::Input)?,
        None => Vec::new(),
    };
    let (gait_laws, axis_laws) = match &sol.gait {
        Some(g) => crate::run::gait_laws::coupling_files(g),
        None => (Vec::new(), Vec::new()),
    };
    sum.gait = sol.gait.as_ref().map(|g| {
        let inputs = crate::run::gait_out::SummaryInputs {
            sensors: &gait_sensors,
            pictures: !args.no_pictures,
            solve_seconds,
            coupling_laws: &axis_laws,
        };
        crate::run::gait_out::summary(&scene, g, &inputs)
    });
    let extras = Extras {
        stl: &stl,
        sensors: &sensors,
        tissue: &tissue,
        gait_sensors: &gait_sensors,
        gait_laws: &gait_laws,
    };
    // the page before the other files, so that summary.json still comes last
    let page = if args.no_report {
        None
    } else {
        Some(crate::report::DesignView::new(&scene, &sol, &sum, &tissue))
    };
    begin_outputs(&args.out, "summary.json")
        .and_then(|()| crate::report::write_or_remove(&args.out, page.as_ref()))
        .map_err(Failure::Output)?;
    write_outputs(&args.out, &scene, &sol, &sum, !args.no_pictures, &extras)
        .map_err(Failure::Output)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&sum).map_err(|e| Failure::Output(e.into()))?
        );
    } else {
        if let Some(s) = &sum.scan {
            print!("{}", crate::common::scan::render_text(s));
        }
        print!("{}", crate::run::summary_text::render_text(&sum));
        for c in &sum.cuffs {
            if let (Some(o), Some(e)) = (c.peak_over_bone_kpa, c.peak_elsewhere_kpa) {
                println!(
                    "{}: peak over bone (tissue < 15 mm) {o:.2} kPa, elsewhere {e:.2} kPa",
                    c.name
                );
            }
            if let Some(d) = &c.deep_tissue {
                let [bx, by, _] = d.bone_pressure_at_mm;
                let [sx, sy, sz] = d.max_compressive_strain_at_mm;
                println!(
                    "{}: at the bone ({}) {:.2} kPa at ({bx:.1}, {by:.1}) mm, {:.2} × the skin's peak; largest compressive strain in the tissue {:.1} % at ({sx:.1}, {sy:.1}, {sz:.1}) mm",
                    c.name,
                    d.bone,
                    d.bone_pressure_kpa,
                    d.bone_to_skin_peak_ratio,
                    100.0 * d.max_compressive_strain
                );
            }
        }
        print!("{}", crate::run::sensors::render_text(&sum.sensors));
        println!("\nwrote {}", args.out.join("summary.json").display());
    }
    let gait_converged = sum.gait.as_ref().is_none_or(|g| g.converged);
    Ok(if sol.converged() && gait_converged {
        0
    } else {
        1
    })
}

/// What a run writes besides the solution itself.
struct Extras<'a> {
    /// `(file name, bytes)` of the printable solids (`--stl`).
    stl: &'a [(String, Vec<u8>)],
    /// The sensors' outputs.
    sensors: &'a [crate::run::sensors::SensorOutput],
    /// Per cuff, the tissue under each cell when the limb has bones.
    tissue: &'a [Option<Vec<Option<f64>>>],
    /// The sensors' gait recordings.
    gait_sensors: &'a [crate::run::gait_out::GaitSensorOutput],
    /// `(file name, bytes)` of the gait's coupling-law exports.
    gait_laws: &'a [(String, Vec<u8>)],
}

fn write_outputs(
    dir: &Path,
    scene: &Scene,
    sol: &Solution,
    sum: &summary::Summary,
    pictures: bool,
    extras: &Extras<'_>,
) -> Result<()> {
    let &Extras {
        stl,
        sensors,
        tissue,
        gait_sensors,
        gait_laws,
    } = extras;
    begin_outputs(dir, "summary.json")?;
    for (file, bytes) in stl {
        write_atomic(&dir.join(file), bytes)?;
    }
    for s in sensors {
        write_atomic(&dir.join(&s.file), s.asf.as_bytes())?;
    }
    let json = serde_json::to_string_pretty(sum).context("serialising the summary")?;
    for (ci, c) in sol.cuffs.iter().enumerate() {
        let name = slug(&c.name);
        write_atomic(
            &dir.join(format!("pressure_{name}.csv")),
            pressure_csv(sol, ci, tissue[ci].as_deref()).as_bytes(),
        )?;
        if pictures {
            let title = format!(
                "{} — {}: peak {:.1} kPa, {:.0} % active",
                scene.name,
                c.name,
                c.metrics.peak_pa * 1e-3,
                100.0 * c.metrics.active_area_fraction
            );
            write_atomic_with(&dir.join(format!("pressure_{name}.png")), |tmp| {
                crate::common::plot::pressure_map(tmp, c, &title)
            })?;
            if let Some(t) = &tissue[ci] {
                let title = format!("{} — {}: tissue from skin to bone", scene.name, c.name);
                write_atomic_with(&dir.join(format!("tissue_{name}.png")), |tmp| {
                    crate::run::tissue_plot::tissue_map(tmp, c, t, &title)
                })?;
            }
        }
    }
    crate::view3d::write(dir, scene, sol, pictures)?;
    let cuff_names: Vec<String> = sol.cuffs.iter().map(|c| c.name.clone()).collect();
    let strap_names: Vec<String> = sol.straps.iter().map(|s| s.name.clone()).collect();
    write_atomic(
        &dir.join("history.csv"),
        crate::common::curves::history_csv(sol, &cuff_names, &strap_names).as_bytes(),
    )?;
    if pictures && !sol.history.is_empty() {
        let title = format!("{} — securing-in", scene.name);
        write_atomic_with(&dir.join("history.png"), |tmp| {
            crate::common::curves::history_png(tmp, sol, &cuff_names, &title)
        })?;
    }
    if !sol.spring_curves.is_empty() {
        crate::common::curves::write_spring_files(dir, &scene.name, &sol.spring_curves)?;
        let models = serde_json::to_string_pretty(&sum.spring_models)
            .context("serialising spring models")?;
        write_atomic(&dir.join("spring_models.json"), models.as_bytes())?;
        if pictures {
            let title = format!("{} — spring curves from the secured state", scene.name);
            write_atomic_with(&dir.join("spring_curves.png"), |tmp| {
                crate::common::curves::spring_png(tmp, &sol.spring_curves, &title)
            })?;
        }
    }
    if let Some(g) = &sol.gait {
        write_gait(dir, scene, g, pictures, gait_sensors)?;
        for (file, bytes) in gait_laws {
            write_atomic(&dir.join(file), bytes)?;
        }
    }
    // summary last: its presence means every other file is complete
    write_atomic(&dir.join("summary.json"), json.as_bytes())
}

/// A gait sequence's files: `gait.csv`, `gait.png` and each sensor's `gait_sensor_<name>.asf`.
fn write_gait(
    dir: &Path,
    scene: &Scene,
    g: &cuff_strap::gait::GaitResult,
    pictures: bool,
    sensors: &[crate::run::gait_out::GaitSensorOutput],
) -> Result<()> {
    use crate::run::gait_out::{csv, CSV_FILE, PNG_FILE};
    write_atomic(&dir.join(CSV_FILE), csv(scene, g).as_bytes())?;
    for s in sensors {
        write_atomic(&dir.join(&s.file), s.asf.as_bytes())?;
    }
    if pictures && !g.steps.is_empty() {
        let title = format!(
            "{} — gait: {} cycles of {:.2} s, cycles overlaid",
            scene.name,
            g.cycles,
            g.steps_per_cycle as f64 / g.rate_hz
        );
        write_atomic_with(&dir.join(PNG_FILE), |tmp| {
            crate::run::gait_plot::gait_png(tmp, scene, g, &title)
        })?;
    }
    Ok(())
}
