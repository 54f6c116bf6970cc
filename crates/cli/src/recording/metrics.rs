//! `cuff metrics FILE [--json] [--active-threshold-kpa X] [--out DIR]`: the thesis' pressure-map
//! metrics of a Tekscan ASCII export (`.asf` / `.csv`), and a picture of them over time.
//!
//! Writes `DIR/metrics_<file stem>.json` (metrics, per-frame series, reader warnings) and
//! `DIR/metrics_<file stem>.png` (pressure and active area over time, CoP scatter on the sensor
//! outline). `--json` prints only the metrics object, keys as issue 6 names them.

use crate::common::output::{ensure_dir, slug, write_atomic, write_atomic_with};
use crate::common::plot::{init_fonts, FONT};
use crate::common::units::KPA_PER_MMHG;
use crate::Failure;
use anyhow::{anyhow, Context, Result};
use cuff_sensors::map_metrics::{self, MapReport, MetricsSettings, SensorGrid};
use cuff_sensors::tekscan::{self, ReadWarning, TekscanRecording};
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct MetricsArgs {
    /// Tekscan ASCII export (.asf or .csv), e.g. designs/sample-9811e.asf
    pub file: PathBuf,
    /// Print the metrics as JSON on stdout instead of the readable summary
    #[arg(long)]
    pub json: bool,
    /// A sensel is active when its pressure exceeds this (kPa)
    #[arg(long, default_value_t = 0.0)]
    pub active_threshold_kpa: f64,
    /// Folder for metrics_<name>.json and metrics_<name>.png
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Skip the PNG picture
    #[arg(long)]
    pub no_pictures: bool,
    /// Accept an uncalibrated recording: "kPa" values are then raw sensor counts
    #[arg(long)]
    pub raw_counts: bool,
}

/// What the JSON file holds.
#[derive(Serialize)]
struct MetricsFile<'a> {
    source: String,
    units: &'static str,
    warnings: Vec<String>,
    #[serde(flatten)]
    report: &'a MapReport,
}

fn describe(w: &ReadWarning) -> String {
    match w {
        ReadWarning::MissingEndMarker { line } => {
            format!("line {line}: no closing `@@`; every frame read is complete")
        }
        ReadWarning::FrameCountMismatch {
            line,
            expected,
            found,
        } => format!("line {line}: {found} frames read, START_FRAME/END_FRAME announce {expected}"),
        ReadWarning::TrailingContent { line } => {
            format!("line {line}: text after the closing `@@` ignored")
        }
    }
}

pub fn run(args: &MetricsArgs) -> std::result::Result<i32, Failure> {
    let shown = args.file.display();
    let bytes = std::fs::read(&args.file)
        .map_err(|e| Failure::Input(format!("cannot read {shown}: {e}")))?;
    let rec = tekscan::parse_bytes(&bytes).map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    let seq = if args.raw_counts {
        rec.to_sequence_any_unit()
    } else {
        rec.to_sequence()
    }
    .map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    let settings = MetricsSettings {
        active_threshold_kpa: args.active_threshold_kpa,
    };
    let report = map_metrics::compute(&seq, &settings)
        .map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    let warnings: Vec<String> = rec.warnings().iter().map(describe).collect();

    let stem = args
        .file
        .file_stem()
        .map(|s| slug(&s.to_string_lossy()))
        .unwrap_or_else(|| "recording".to_owned());
    let unit = if rec.is_calibrated() {
        "kPa"
    } else {
        "raw counts"
    };
    write_outputs(args, &stem, &rec, &report, unit, &warnings).map_err(Failure::Output)?;

    if args.json {
        let json =
            serde_json::to_string_pretty(&report.metrics).map_err(|e| Failure::Output(e.into()))?;
        println!("{json}");
    } else {
        for w in &warnings {
            eprintln!("warning: {shown}: {w}");
        }
        print!("{}", render_text(&rec, &report, unit));
        println!(
            "\nwrote {}",
            args.out.join(format!("metrics_{stem}.json")).display()
        );
    }
    Ok(0)
}

fn write_outputs(
    args: &MetricsArgs,
    stem: &str,
    rec: &TekscanRecording,
    report: &MapReport,
    unit: &'static str,
    warnings: &[String],
) -> Result<()> {
    ensure_dir(&args.out)?;
    let file = MetricsFile {
        source: args.file.display().to_string(),
        units: unit,
        warnings: warnings.to_vec(),
        report,
    };
    let json = serde_json::to_string_pretty(&file).context("serialising the metrics")?;
    write_atomic(
        &args.out.join(format!("metrics_{stem}.json")),
        json.as_bytes(),
    )?;
    if !args.no_pictures {
        let title = format!("{} — {}", args.file.display(), sensor_name(rec));
        write_atomic_with(&args.out.join(format!("metrics_{stem}.png")), |p| {
            picture(p, &rec.header().grid(), report, unit, &title)
        })?;
    }
    Ok(())
}

fn sensor_name(rec: &TekscanRecording) -> String {
    let h = rec.header();
    let sensor = h.other_value("SENSOR_TYPE").unwrap_or("sensor");
    format!("{sensor}, {} × {} sensels", h.rows, h.cols)
}

fn render_text(rec: &TekscanRecording, r: &MapReport, unit: &str) -> String {
    let m = &r.metrics;
    let g = rec.header().grid();
    let p = |kpa: f64| {
        if unit == "kPa" {
            format!("{kpa:.3} kPa ({:.2} mmHg)", kpa / KPA_PER_MMHG)
        } else {
            format!("{kpa:.3} counts")
        }
    };
    let mut s = String::new();
    let _ = writeln!(s, "{}", sensor_name(rec));
    let _ = writeln!(
        s,
        "frames: {} ({} with contact, active means > {} {unit})",
        m.frames, r.contact_frames, r.active_threshold_kpa
    );
    let _ = writeln!(
        s,
        "sensel spacing: {:.3} mm (rows, Y) × {:.3} mm (cols, X)",
        g.row_spacing_mm, g.col_spacing_mm
    );
    let _ = writeln!(
        s,
        "mean active pressure:     {}",
        p(m.mean_active_pressure_kpa)
    );
    let var_unit = if unit == "kPa" { "kPa²" } else { "counts²" };
    let _ = writeln!(
        s,
        "pressure variance:        {:.3} {var_unit} (within frame, averaged)",
        m.pressure_variance_kpa2
    );
    let _ = writeln!(
        s,
        "mean active area:         {:.1} % of the sensor",
        100.0 * m.mean_active_fraction
    );
    let _ = writeln!(
        s,
        "active-area variance:     {:.6} (fraction²)",
        m.active_fraction_variance
    );
    let _ = writeln!(
        s,
        "CoP variance X, Y:        {:.3}, {:.3} mm²",
        m.cop_variance_mm2[0], m.cop_variance_mm2[1]
    );
    let _ = writeln!(s, "peak pressure:            {}", p(m.peak_pressure_kpa));
    let _ = writeln!(s, "p95 pressure:             {}", p(m.p95_pressure_kpa));
    s
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Pressure and active area over time (left), CoP scatter on the sensor outline (right).
fn picture(path: &Path, grid: &SensorGrid, r: &MapReport, unit: &str, title: &str) -> Result<()> {
    init_fonts()?;
    let series = &r.series;
    let timed = series.iter().all(|f| f.time_s.is_some());
    // One abscissa per frame: its time, or its index when some frame has none.
    let ts: Vec<f64> = series
        .iter()
        .enumerate()
        .map(|(i, f)| match f.time_s {
            Some(t) if timed => t,
            _ => i as f64,
        })
        .collect();
    let t0 = ts.first().copied().unwrap_or(0.0);
    let t1 = ts.last().copied().unwrap_or(t0);
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let axis = TimeAxis {
        ts: &ts,
        range: (t0, t1),
        desc: if timed { "time (s)" } else { "frame" },
    };

    let root = BitMapBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FONT, 20)).map_err(err)?;
    let (left, right) = root.split_horizontally(760);
    let (top, bottom) = left.split_vertically(265);
    draw_pressure(&top, series, &axis, unit)?;
    draw_active_area(&bottom, series, &axis)?;
    draw_cop(&right, grid, series)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The time axis shared by the two left panels.
struct TimeAxis<'a> {
    ts: &'a [f64],
    range: (f64, f64),
    desc: &'static str,
}

type Panel<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Mean active and peak pressure per frame.
fn draw_pressure(
    top: &Panel,
    series: &[map_metrics::FrameSample],
    axis: &TimeAxis,
    unit: &str,
) -> Result<()> {
    let (t0, t1) = axis.range;
    let (ts, x_desc) = (axis.ts, axis.desc);
    // pressure over time: mean active and peak per frame
    let pmax = series
        .iter()
        .filter_map(|f| f.peak_pressure_kpa)
        .fold(0.0f64, f64::max)
        .max(1e-9);
    let mut chart = ChartBuilder::on(top)
        .margin(10)
        .x_label_area_size(34)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, 0.0..pmax * 1.05)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(format!("pressure ({unit})"))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    let line = |f: fn(&map_metrics::FrameSample) -> Option<f64>| {
        // no contact: the pressure is drawn as 0
        ts.iter()
            .zip(series)
            .map(|(&t, s)| (t, f(s).unwrap_or(0.0)))
            .collect::<Vec<_>>()
    };
    chart
        .draw_series(LineSeries::new(
            line(|f| f.mean_active_pressure_kpa),
            BLUE.stroke_width(2),
        ))
        .map_err(err)?
        .label("mean active")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLUE.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(
            line(|f| f.peak_pressure_kpa),
            RED.stroke_width(1),
        ))
        .map_err(err)?
        .label("peak")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED.stroke_width(1)));
    chart
        .configure_series_labels()
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;

    Ok(())
}

/// Active area per frame.
fn draw_active_area(
    bottom: &Panel,
    series: &[map_metrics::FrameSample],
    axis: &TimeAxis,
) -> Result<()> {
    let (t0, t1) = axis.range;
    let (ts, x_desc) = (axis.ts, axis.desc);
    // active area over time
    let mut chart = ChartBuilder::on(bottom)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, 0.0..100.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("active area (%)")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            ts.iter()
                .zip(series)
                .map(|(&t, s)| (t, 100.0 * s.active_fraction)),
            RGBColor(0, 130, 60).stroke_width(2),
        ))
        .map_err(err)?;

    Ok(())
}

/// CoP scatter on the sensor outline.
fn draw_cop(right: &Panel, grid: &SensorGrid, series: &[map_metrics::FrameSample]) -> Result<()> {
    // CoP scatter on the sensor outline; row 0 at the top, as the file lists the rows
    // Equal mm per pixel on both axes: pad the shorter side of the outline.
    let [w, h] = grid.extent_mm();
    let (margin, x_area, y_area, caption) = (14u32, 40u32, 50u32, 30u32);
    let (pw, ph) = right.dim_in_pixel();
    let plot_w = f64::from(pw.saturating_sub(2 * margin + y_area).max(1));
    let plot_h = f64::from(ph.saturating_sub(2 * margin + x_area + caption).max(1));
    let mm_per_px = (1.08 * w / plot_w).max(1.08 * h / plot_h);
    let (half_x, half_y) = (0.5 * plot_w * mm_per_px, 0.5 * plot_h * mm_per_px);
    let (cx, cy) = (0.5 * w, 0.5 * h);
    let mut chart = ChartBuilder::on(right)
        .caption("centre of pressure", (FONT, 16))
        .margin(margin)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d((cx - half_x)..(cx + half_x), (cy + half_y)..(cy - half_y))
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("X, columns (mm)")
        .y_desc("Y, rows (mm)")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    let grey = RGBColor(215, 215, 215);
    chart
        .draw_series(
            (1..grid.cols)
                .map(|c| {
                    let x = c as f64 * grid.col_spacing_mm;
                    PathElement::new(vec![(x, 0.0), (x, h)], grey)
                })
                .chain((1..grid.rows).map(|rw| {
                    let y = rw as f64 * grid.row_spacing_mm;
                    PathElement::new(vec![(0.0, y), (w, y)], grey)
                })),
        )
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)],
            BLACK.stroke_width(2),
        )))
        .map_err(err)?;
    chart
        .draw_series(
            series
                .iter()
                .filter_map(|f| f.cop_mm)
                .map(|[x, y]| Circle::new((x, y), 3, BLUE.mix(0.6).filled())),
        )
        .map_err(err)?;
    Ok(())
}
