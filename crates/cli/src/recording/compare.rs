//! `cuff compare SCENE RECORDING --sensor NAME [--json] [--active-threshold-kpa X]`: the scene's
//! simulated map on one of its sensors (secured state, then each load case) against a Tekscan
//! recording: differences in total force, active area and CoP per frame and on average
//! (simulated − measured; definitions in `cuff_sensors::map_comparison`).
//!
//! Everything about the input is checked before the solve (scene, sensor name, recording, grids
//! and placement); a mismatch exits 2. A solve that does not converge still compares, exit 1.

use crate::Failure;
use cuff_sensors::map_comparison::{self, Comparison, Difference};
use cuff_sensors::tekscan;
use cuff_strap::sensor_maps;
use cuff_strap::solve::solve as solve_scene;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Scene file (RON) with a `sensors: [Sensor(..)]` block, e.g. designs/h3-shank.ron
    pub scene: PathBuf,
    /// Tekscan ASCII export (.asf or .csv) on the same sensel grid
    pub recording: PathBuf,
    /// Which sensor of the scene (may be left out when the scene has exactly one)
    #[arg(long)]
    pub sensor: Option<String>,
    /// Print the comparison as JSON on stdout instead of the table
    #[arg(long)]
    pub json: bool,
    /// A sensel is active when its pressure exceeds this (kPa)
    #[arg(long, default_value_t = 0.0)]
    pub active_threshold_kpa: f64,
}

#[derive(Serialize)]
struct CompareFile<'a> {
    scene: &'a str,
    sensor: &'a str,
    recording: String,
    converged: bool,
    /// What each simulated frame is: `secured`, then the load cases.
    simulated_frames: &'a [String],
    #[serde(flatten)]
    comparison: &'a Comparison,
}

pub fn run(args: &CompareArgs) -> Result<i32, Failure> {
    // the scene validation also places every sensor on its cuff; the simulated frames are the
    // secured state and the load cases, so a gait sequence is checked but not run
    let (mut scene, _) = crate::common::scan::read_scene(&args.scene)?;
    scene.gait = None;
    let names = || {
        scene
            .sensors
            .iter()
            .map(|s| format!("{:?}", s.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let spec = match &args.sensor {
        Some(n) => scene.sensors.iter().find(|s| &s.name == n).ok_or_else(|| {
            Failure::Input(if scene.sensors.is_empty() {
                format!(
                    "{}: the scene places no sensor; add a `sensors: [Sensor(..)]` block",
                    args.scene.display()
                )
            } else {
                format!(
                    "{}: no sensor named {n:?}; the scene's sensors: {}",
                    args.scene.display(),
                    names()
                )
            })
        })?,
        None => match scene.sensors.as_slice() {
            [one] => one,
            [] => {
                return Err(Failure::Input(format!(
                    "{}: the scene places no sensor; add a `sensors: [Sensor(..)]` block",
                    args.scene.display()
                )))
            }
            _ => {
                return Err(Failure::Input(format!(
                    "{}: the scene has several sensors; choose one with --sensor ({})",
                    args.scene.display(),
                    names()
                )))
            }
        },
    };
    let t = args.active_threshold_kpa;
    if !(t.is_finite() && t >= 0.0) {
        return Err(Failure::Input(format!(
            "--active-threshold-kpa must be a finite number ≥ 0, got {t}"
        )));
    }
    let shown = args.recording.display();
    let bytes = std::fs::read(&args.recording)
        .map_err(|e| Failure::Input(format!("cannot read {shown}: {e}")))?;
    let measured = tekscan::parse_bytes(&bytes)
        .and_then(|r| r.to_sequence())
        .map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    let grid = spec.placement.sensor_grid();
    map_comparison::check_grids(&grid, measured.grid()).map_err(|e| {
        Failure::Input(format!(
            "sensor {:?} of {} against {shown}: {e}",
            spec.name,
            args.scene.display()
        ))
    })?;

    let sol = solve_scene(&scene);
    let simulated = sensor_maps::sequence(spec, &sol).map_err(|e| Failure::Input(e.to_string()))?;
    let frames = sensor_maps::frame_names(&sol);
    let cmp = map_comparison::compare(&simulated, &measured, t)
        .map_err(|e| Failure::Input(format!("{shown}: {e}")))?;

    if args.json {
        let file = CompareFile {
            scene: &scene.name,
            sensor: &spec.name,
            recording: shown.to_string(),
            converged: sol.converged(),
            simulated_frames: &frames,
            comparison: &cmp,
        };
        let json = serde_json::to_string_pretty(&file).map_err(|e| Failure::Output(e.into()))?;
        println!("{json}");
    } else {
        print!(
            "{}",
            render_text(&scene.name, &spec.name, &shown.to_string(), &frames, &cmp)
        );
        if !sol.converged() {
            println!(
                "warning: the solve did not converge ({}); the simulated maps are not equilibria",
                crate::common::status::status_name(sol.status)
            );
        }
    }
    Ok(if sol.converged() { 0 } else { 1 })
}

fn render_text(
    scene: &str,
    sensor: &str,
    recording: &str,
    frames: &[String],
    c: &Comparison,
) -> String {
    let d = |x: &Difference, prec: usize| {
        format!(
            "{:>9.prec$} {:>9.prec$} {:>+9.prec$}",
            x.simulated, x.measured, x.difference
        )
    };
    let mut o = String::new();
    let _ = writeln!(o, "scene: {scene}, sensor {sensor}");
    let _ = writeln!(
        o,
        "recording: {recording} ({} frames; simulated: {} frames; {} compared pairwise, differences simulated − measured)",
        c.frames_measured, c.frames_simulated, c.paired_frames
    );
    let _ = writeln!(
        o,
        "active: > {} kPa; sensel area for forces {:.3} mm² (simulated), {:.3} mm² (recording)",
        c.active_threshold_kpa, c.sensel_area_mm2[0], c.sensel_area_mm2[1]
    );
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{:<5} {:<34} {:>29} {:>29} {:>10}",
        "frame", "simulated", "force N  sim, meas, Δ", "active %  sim, meas, Δ", "CoP Δ mm"
    );
    for f in &c.per_frame {
        let pct = |x: &Difference| Difference {
            simulated: 100.0 * x.simulated,
            measured: 100.0 * x.measured,
            difference: 100.0 * x.difference,
        };
        let _ = writeln!(
            o,
            "{:<5} {:<34} {} {} {:>10}",
            f.index + 1,
            frames.get(f.index).map(String::as_str).unwrap_or(""),
            d(&f.force_n, 3),
            d(&pct(&f.active_fraction), 1),
            f.cop_distance_mm
                .map(|x| format!("{x:.2}"))
                .unwrap_or_else(|| "-".into())
        );
    }
    let m = &c.mean;
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "mean force:        {:.3} N simulated, {:.3} N measured, difference {:+.3} N (mean |ΔF| per frame {:.3} N)",
        m.force_n.simulated, m.force_n.measured, m.force_n.difference, m.mean_abs_force_difference_n
    );
    let _ = writeln!(
        o,
        "mean active area:  {:.1} % simulated, {:.1} % measured, difference {:+.1} points ({:+.1} mm²; mean |Δ| per frame {:.1} points)",
        100.0 * m.active_fraction.simulated,
        100.0 * m.active_fraction.measured,
        100.0 * m.active_fraction.difference,
        m.active_area_mm2.difference,
        100.0 * m.mean_abs_active_fraction_difference
    );
    match (&m.cop_mm, m.mean_cop_distance_mm, m.max_cop_distance_mm) {
        (Some([x, y]), dist, max) => {
            let _ = writeln!(
                o,
                "mean CoP X, Y:     ({:.2}, {:.2}) mm simulated, ({:.2}, {:.2}) mm measured, difference ({:+.2}, {:+.2}) mm{}",
                x.simulated,
                y.simulated,
                x.measured,
                y.measured,
                x.difference,
                y.difference,
                match (dist, max) {
                    (Some(a), Some(b)) => format!("; per frame mean distance {a:.2} mm, max {b:.2} mm"),
                    _ => String::new(),
                }
            );
        }
        _ => {
            let _ = writeln!(
                o,
                "mean CoP:          not defined (a side has no loaded sensel)"
            );
        }
    }
    o
}
