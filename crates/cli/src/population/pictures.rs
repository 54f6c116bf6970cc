//! The pictures of a population run (issue 16): one cuff design evaluated on every limb of a
//! population.
//!
//! - [`write_peak_vs_girth`]: each limb's worst peak pressure over the load cases against its
//!   girth at the cuffs. Limbs the cuffs do not fit or hold are crosses in a strip below the
//!   zero line (their peak means nothing); the pain threshold is a solid line, the population's
//!   P95 a dashed one.
//! - [`write_genericity`]: per limb both designs hold, the generic design against the limb's own
//!   conforming custom cuff. Left, both worst peaks against girth, a limb's pair joined by a thin
//!   line; right, the empirical CDFs of the ratios r = custom / generic of the peak and of the
//!   CoP shift, F(r) = #{i : r_i ≤ r} / n, on a log axis where r = 1 is "custom no better".
//!
//! Non-finite values, and ratios ≤ 0 on the log axis, are left out (and counted in the legend);
//! empty and one-point sets and zero ranges still give a picture. Files are written atomically
//! through [`write_atomic_with`].

use crate::common::output::write_atomic_with;
use crate::common::plot::{init_fonts, FONT};
use anyhow::{anyhow, Result};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Pixel size of the peak-against-girth picture.
pub(crate) const PEAK_PX: (u32, u32) = (1000, 650);
/// Pixel size of the generic-against-custom picture (two panels).
pub(crate) const GENERICITY_PX: (u32, u32) = (1400, 600);
/// Fraction of a data span added on each side of an axis.
const PAD: f64 = 0.05;
/// Fraction of the peak axis kept free above the data for the legend.
const HEADROOM: f64 = 0.32;
/// Half-width of an axis around a single value `v`: this fraction of |v|, at least `MIN_HALF`.
const ZERO_SPAN_FRAC: f64 = 0.05;
/// Smallest half-width of an axis around a single value (in the axis' unit).
const MIN_HALF: f64 = 1.0;
/// Factor a log axis extends beyond its extreme ratios (and beyond 1).
const LOG_PAD: f64 = 1.15;

/// Generic design, fitted limbs, peak ratio (tab10 blue).
const BLUE: RGBColor = RGBColor(31, 119, 180);
/// Custom cuff, CoP ratio (tab10 orange).
const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// Limbs the cuffs do not fit or hold, the pain threshold.
const RED: RGBColor = RGBColor(214, 39, 40);
/// The P95 line and the reference ratio 1.
const GREY: RGBColor = RGBColor(70, 70, 70);
/// The thin line joining a limb's two peaks.
const PAIR: RGBColor = RGBColor(200, 200, 200);

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing the population picture failed: {e:?}")
}

/// One limb of a population, as the peak-against-girth picture shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LimbPoint {
    /// The limb's girth at the cuffs (mm).
    pub girth_mm: f64,
    /// The limb's worst peak pressure over the load cases (kPa); meaningless when not `fitted`.
    pub worst_peak_kpa: f64,
    /// Whether the cuffs fit and hold this limb.
    pub fitted: bool,
}

/// What the peak-against-girth picture shows.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PeakPlot<'a> {
    /// The caption.
    pub title: &'a str,
    /// The x axis' label, e.g. "girth at the distal cuff (mm)".
    pub girth_label: &'a str,
    /// Every limb of the population.
    pub points: &'a [LimbPoint],
    /// The pain threshold (kPa), a solid line; `None` draws none.
    pub limit_kpa: Option<f64>,
    /// The fitted limbs' 95th percentile worst peak (kPa), a dashed line; `None` draws none.
    pub p95_kpa: Option<f64>,
}

/// One limb both the generic design and its own custom cuff hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GenericityPoint {
    /// The limb's girth at the cuffs (mm).
    pub girth_mm: f64,
    /// The generic design's worst peak pressure on this limb (kPa).
    pub generic_peak_kpa: f64,
    /// The custom cuff's worst peak pressure on this limb (kPa).
    pub custom_peak_kpa: f64,
    /// The generic design's worst CoP shift on this limb (mm).
    pub generic_cop_mm: f64,
    /// The custom cuff's worst CoP shift on this limb (mm).
    pub custom_cop_mm: f64,
}

/// A chart with a linear x and y axis.
type Linear<'a> = ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Write the worst peak against girth of `plot`'s limbs to `path` (PNG, [`PEAK_PX`]).
pub(crate) fn write_peak_vs_girth(path: &Path, plot: &PeakPlot<'_>) -> Result<()> {
    write_atomic_with(path, |tmp| draw_peak_vs_girth(tmp, plot))
}

/// Write the generic design against the custom cuffs on `points` to `path` (PNG,
/// [`GENERICITY_PX`]): both peaks against girth, and the CDFs of the ratios custom / generic.
pub(crate) fn write_genericity(
    path: &Path,
    title: &str,
    girth_label: &str,
    points: &[GenericityPoint],
) -> Result<()> {
    write_atomic_with(path, |tmp| draw_genericity(tmp, title, girth_label, points))
}

/// The range of the finite `values`, padded by [`PAD`] of its span on each side; a zero span
/// (one value, equal values) widened to ±max([`ZERO_SPAN_FRAC`]·|v|, [`MIN_HALF`]); no finite
/// value gives `fallback`.
fn padded_range(values: impl IntoIterator<Item = f64>, fallback: (f64, f64)) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return fallback;
    }
    let span = hi - lo;
    if span > 0.0 && span.is_finite() {
        (lo - PAD * span, hi + PAD * span)
    } else {
        let half = (ZERO_SPAN_FRAC * lo.abs()).max(MIN_HALF);
        (lo - half, hi + half)
    }
}

/// The peak axis (kPa): from below zero (the strip of the unfitted crosses) to the largest of
/// the drawn peaks and lines, with [`HEADROOM`] for the legend. Returns `(lo, hi, cross_y)`.
fn peak_axis(levels: impl IntoIterator<Item = f64>) -> (f64, f64, f64) {
    let (lo, hi) = levels
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((0.0f64, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let span = if hi - lo > 0.0 && (hi - lo).is_finite() {
        hi - lo
    } else {
        MIN_HALF
    };
    let strip = 2.0 * PAD * span;
    (lo - strip, lo + span * (1.0 + HEADROOM), lo - 0.5 * strip)
}

/// The population's counts for the legend.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Counts {
    /// Every limb.
    total: usize,
    /// Limbs the cuffs fit and hold.
    fitted: usize,
    /// Limbs with a non-finite girth, or fitted with a non-finite peak: not drawn.
    skipped: usize,
}

impl Counts {
    fn of(points: &[LimbPoint]) -> Self {
        let drawable =
            |p: &&LimbPoint| p.girth_mm.is_finite() && (!p.fitted || p.worst_peak_kpa.is_finite());
        Counts {
            total: points.len(),
            fitted: points.iter().filter(|p| p.fitted).count(),
            skipped: points.len() - points.iter().filter(drawable).count(),
        }
    }
}

fn draw_peak_vs_girth(path: &Path, plot: &PeakPlot<'_>) -> Result<()> {
    init_fonts()?;
    let root = BitMapBackend::new(path, PEAK_PX).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let fitted: Vec<(f64, f64)> = plot
        .points
        .iter()
        .filter(|p| p.fitted)
        .map(|p| (p.girth_mm, p.worst_peak_kpa))
        .filter(|(g, k)| g.is_finite() && k.is_finite())
        .collect();
    let unfitted: Vec<f64> = plot
        .points
        .iter()
        .filter(|p| !p.fitted && p.girth_mm.is_finite())
        .map(|p| p.girth_mm)
        .collect();
    let (x0, x1) = padded_range(plot.points.iter().map(|p| p.girth_mm), (0.0, 1.0));
    let levels = fitted
        .iter()
        .map(|p| p.1)
        .chain(plot.limit_kpa)
        .chain(plot.p95_kpa);
    let (y0, y1, cross_y) = peak_axis(levels);
    let mut ch = ChartBuilder::on(&root)
        .caption(plot.title, (FONT, 22))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(68)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    ch.configure_mesh()
        .light_line_style(RGBColor(235, 235, 235))
        .x_desc(plot.girth_label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .y_desc("worst peak pressure over the load cases (kPa)")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    let counts = Counts::of(plot.points);
    draw_limbs(&mut ch, &fitted, &unfitted, cross_y, counts)?;
    draw_levels(&mut ch, plot, (x0, x1))?;
    if plot.points.is_empty() {
        note(&ch, "no limbs", ((x0 + x1) / 2.0, (y0 + y1) / 2.0))?;
    }
    legend(&mut ch, SeriesLabelPosition::UpperRight)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The fitted limbs as dots, the others as crosses at `cross_y`, labelled with their counts.
fn draw_limbs(
    ch: &mut Linear<'_>,
    fitted: &[(f64, f64)],
    unfitted: &[f64],
    cross_y: f64,
    c: Counts,
) -> Result<()> {
    let not_drawn = if c.skipped > 0 {
        format!(" ({} not drawn: non-finite)", c.skipped)
    } else {
        String::new()
    };
    ch.draw_series(
        fitted
            .iter()
            .map(|&p| Circle::new(p, 4, BLUE.mix(0.8).filled())),
    )
    .map_err(err)?
    .label(format!("fitted {} of {}{not_drawn}", c.fitted, c.total))
    .legend(|(x, y)| Circle::new((x + 9, y), 4, BLUE.filled()));
    ch.draw_series(
        unfitted
            .iter()
            .map(|&g| Cross::new((g, cross_y), 5, RED.stroke_width(2))),
    )
    .map_err(err)?
    .label(format!(
        "not fitted or not held {} of {} (crosses below 0)",
        c.total - c.fitted,
        c.total
    ))
    .legend(|(x, y)| Cross::new((x + 9, y), 5, RED.stroke_width(2)));
    Ok(())
}

/// The pain threshold (solid) and the P95 (dashed, labelled at its right end) across `x`.
fn draw_levels(ch: &mut Linear<'_>, plot: &PeakPlot<'_>, (x0, x1): (f64, f64)) -> Result<()> {
    if let Some(l) = plot.limit_kpa.filter(|l| l.is_finite()) {
        let style = RED.stroke_width(2);
        ch.draw_series(LineSeries::new([(x0, l), (x1, l)], style))
            .map_err(err)?
            .label(format!("pain threshold {l:.0} kPa"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], style));
    }
    if let Some(p) = plot.p95_kpa.filter(|p| p.is_finite()) {
        let style = GREY.stroke_width(2);
        ch.draw_series(DashedLineSeries::new([(x0, p), (x1, p)], 10, 6, style))
            .map_err(err)?
            .label(format!("P95 of the fitted limbs {p:.1} kPa"))
            .legend(move |(x, y)| DashedPathElement::new([(x, y), (x + 18, y)], 6, 3, style));
        let text = TextStyle::from((FONT, 15))
            .color(&GREY)
            .pos(Pos::new(HPos::Right, VPos::Bottom));
        let right = x1 - 0.01 * (x1 - x0);
        ch.draw_series(std::iter::once(Text::new("P95", (right, p), text)))
            .map_err(err)?;
    }
    Ok(())
}

/// A centred remark at `at` (e.g. why the chart is empty).
fn note<X: Ranged<ValueType = f64>, Y: Ranged<ValueType = f64>>(
    ch: &ChartContext<'_, BitMapBackend<'_>, Cartesian2d<X, Y>>,
    text: &str,
    at: (f64, f64),
) -> Result<()> {
    let style = TextStyle::from((FONT, 20))
        .color(&GREY)
        .pos(Pos::new(HPos::Center, VPos::Center));
    ch.plotting_area()
        .draw(&Text::new(text, at, style))
        .map_err(err)?;
    Ok(())
}

/// The series legend at `pos`.
fn legend<'a, X: Ranged, Y: Ranged>(
    ch: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    pos: SeriesLabelPosition,
) -> Result<()> {
    ch.configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(pos)
        .draw()
        .map_err(err)?;
    Ok(())
}

fn draw_genericity(
    path: &Path,
    title: &str,
    girth_label: &str,
    points: &[GenericityPoint],
) -> Result<()> {
    init_fonts()?;
    let root = BitMapBackend::new(path, GENERICITY_PX).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FONT, 22)).map_err(err)?;
    let (left, right) = root.split_horizontally(GENERICITY_PX.0 / 2);
    draw_both_peaks(&left, girth_label, points)?;
    draw_ratio_cdfs(&right, points)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Left panel: the generic and the custom worst peak of each limb against its girth.
fn draw_both_peaks(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    girth_label: &str,
    points: &[GenericityPoint],
) -> Result<()> {
    let pick = |f: fn(&GenericityPoint) -> f64| -> Vec<(f64, f64)> {
        points
            .iter()
            .map(|p| (p.girth_mm, f(p)))
            .filter(|(g, k)| g.is_finite() && k.is_finite())
            .collect()
    };
    let generic = pick(|p| p.generic_peak_kpa);
    let custom = pick(|p| p.custom_peak_kpa);
    let (x0, x1) = padded_range(points.iter().map(|p| p.girth_mm), (0.0, 1.0));
    let (_, y1, _) = peak_axis(generic.iter().chain(&custom).map(|p| p.1));
    let y0 = generic
        .iter()
        .chain(&custom)
        .map(|p| p.1)
        .fold(0.0, f64::min);
    let mut ch = ChartBuilder::on(area)
        .caption("worst peak pressure per limb", (FONT, 17))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    ch.configure_mesh()
        .light_line_style(RGBColor(235, 235, 235))
        .x_desc(girth_label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .y_desc("worst peak pressure (kPa)")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(err)?;
    let pairs = points.iter().filter(|p| {
        p.girth_mm.is_finite() && p.generic_peak_kpa.is_finite() && p.custom_peak_kpa.is_finite()
    });
    ch.draw_series(pairs.map(|p| {
        PathElement::new(
            [
                (p.girth_mm, p.generic_peak_kpa),
                (p.girth_mm, p.custom_peak_kpa),
            ],
            PAIR.stroke_width(1),
        )
    }))
    .map_err(err)?;
    for (pts, colour, name) in [
        (&generic, BLUE, "generic design"),
        (&custom, ORANGE, "each limb's own custom cuff"),
    ] {
        ch.draw_series(
            pts.iter()
                .map(move |&p| Circle::new(p, 4, colour.mix(0.85).filled())),
        )
        .map_err(err)?
        .label(format!("{name} ({})", limbs_label(pts.len(), points.len())))
        .legend(move |(x, y)| Circle::new((x + 9, y), 4, colour.filled()));
    }
    if points.is_empty() {
        note(
            &ch,
            "no limb both designs hold",
            ((x0 + x1) / 2.0, y1 / 2.0),
        )?;
    }
    legend(&mut ch, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

/// The ratios `num / den` over `points`, those finite and > 0 only (a log axis shows no
/// other), sorted ascending.
fn sorted_ratios(points: &[GenericityPoint], f: fn(&GenericityPoint) -> (f64, f64)) -> Vec<f64> {
    let mut r: Vec<f64> = points
        .iter()
        .map(|p| {
            let (num, den) = f(p);
            num / den
        })
        .filter(|r| r.is_finite() && *r > 0.0)
        .collect();
    r.sort_by(f64::total_cmp);
    r
}

/// The median of ascending `sorted`: its middle value, or the mean of its two middle values.
fn median(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => sorted.get(n / 2).copied(),
        _ => Some(0.5 * (sorted.get(n / 2 - 1)? + sorted.get(n / 2)?)),
    }
}

/// The empirical CDF of ascending `sorted` as a staircase: F jumps from i/n to (i+1)/n at r_i.
fn ecdf_steps(sorted: &[f64]) -> Vec<(f64, f64)> {
    let n = sorted.len() as f64;
    sorted
        .iter()
        .enumerate()
        .flat_map(|(i, &r)| [(r, i as f64 / n), (r, (i + 1) as f64 / n)])
        .collect()
}

/// Top of the CDF panel's fraction axis: the band above 1 holds the legend.
const LEGEND_BAND_TOP: f64 = 1.32;

/// Right panel: the CDFs of the peak and the CoP-shift ratio custom / generic, log x, with 1.
fn draw_ratio_cdfs(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    points: &[GenericityPoint],
) -> Result<()> {
    let peak = sorted_ratios(points, |p| (p.custom_peak_kpa, p.generic_peak_kpa));
    let cop = sorted_ratios(points, |p| (p.custom_cop_mm, p.generic_cop_mm));
    // limbs whose ratio is non-finite or ≤ 0 are counted in the legend, not drawn
    let n = points.len();
    let all = || peak.iter().chain(&cop).copied();
    let lo = all().fold(1.0, f64::min).max(1.0 / RATIO_CLAMP) / LOG_PAD;
    let hi = all().fold(1.0, f64::max).min(RATIO_CLAMP) * LOG_PAD;
    let mut ch = ChartBuilder::on(area)
        .caption("custom / generic, per limb (sorted)", (FONT, 17))
        .margin(12)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(
            (lo..hi).log_scale().with_key_points(ratio_ticks(lo, hi)),
            // a band above F = 1 keeps the legend off the curves
            -0.02..LEGEND_BAND_TOP,
        )
        .map_err(err)?;
    ch.configure_mesh()
        .light_line_style(RGBColor(235, 235, 235))
        .x_desc("ratio custom / generic (log scale; < 1: custom better)")
        .y_desc("fraction of limbs at or below")
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| {
            if *v > 1.0 + 1e-9 {
                String::new()
            } else {
                tick(*v)
            }
        })
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()
        .map_err(err)?;
    let one = GREY.stroke_width(2);
    ch.draw_series(LineSeries::new([(1.0, 0.0), (1.0, 1.0)], one))
        .map_err(err)?
        .label("1: custom as generic")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], one));
    for (r, colour, name) in [(&peak, BLUE, "peak"), (&cop, ORANGE, "CoP shift")] {
        let style = colour.stroke_width(2);
        let label = match median(r) {
            Some(m) => format!("{name}: median {m:.2} ({})", limbs_label(r.len(), n)),
            None => format!("{name}: no ratio ({})", limbs_label(0, n)),
        };
        ch.draw_series(LineSeries::new(ecdf_steps(r), style))
            .map_err(err)?
            .label(label)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], style));
        let tops = r
            .iter()
            .enumerate()
            .map(|(i, &v)| (v, (i + 1) as f64 / r.len() as f64));
        ch.draw_series(tops.map(|p| Circle::new(p, 2, colour.filled())))
            .map_err(err)?;
    }
    if points.is_empty() {
        note(&ch, "no limb both designs hold", ((lo * hi).sqrt(), 0.5))?;
    }
    legend(&mut ch, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

/// "1 limb", "93 limbs"; "91 of 93 limbs" when only `drawn` of `n` could be drawn.
fn limbs_label(drawn: usize, n: usize) -> String {
    let noun = if n == 1 { "limb" } else { "limbs" };
    if drawn == n {
        format!("{n} {noun}")
    } else {
        format!("{drawn} of {n} {noun}")
    }
}

/// Significant digits of a tick label.
const TICK_DIGITS: i32 = 6;
/// At most this many ticks on the ratio axis.
const MAX_TICKS: usize = 12;
/// Adjacent ratio ticks are at least 1/this of the axis apart (≈ 30 px of 600).
const MIN_GAP_DIV: f64 = 20.0;
/// The ratio axis shows no ratio beyond `[1 / RATIO_CLAMP, RATIO_CLAMP]`.
const RATIO_CLAMP: f64 = 1e12;

/// A tick label: the value rounded to [`TICK_DIGITS`] significant digits, printed without
/// trailing zeros ("70", "0.95", "352.5"); very large or small values in e-notation.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-4..1e6).contains(&a) {
        return format!("{v:.2e}");
    }
    let scale = 10f64.powi(TICK_DIGITS - 1 - a.log10().floor() as i32);
    format!("{}", (v * scale).round() / scale)
}

/// The ticks of a log ratio axis `lo..hi` (0 < lo < hi): m·10^d on the finest mantissa grid
/// (1 | 1, 2, 5 | 1, 2, …, 9 | 1, 1.5, 2, 3, …, 9 | 1, 1.5, …, 9.5 | 1, 1.1, …, 9.9) that puts
/// 2 to [`MAX_TICKS`] ticks in range, no two closer than 1/[`MIN_GAP_DIV`] of the axis (their
/// labels would overlap); when even the decades are too many, every k-th decade.
fn ratio_ticks(lo: f64, hi: f64) -> Vec<f64> {
    // mantissas in tenths, so m·10^d = k·10^(d−1) for whole k
    let grids: [Vec<u32>; 6] = [
        vec![10],
        vec![10, 20, 50],
        (1..10).map(|m| 10 * m).collect(),
        std::iter::once(10)
            .chain((3..19).map(|m| 5 * m).filter(|k| k % 10 == 0 || *k == 15))
            .collect(),
        (2..20).map(|m| 5 * m).collect(),
        (10..100).collect(),
    ];
    let (d0, d1) = (lo.log10().floor() as i32, hi.log10().floor() as i32);
    let on = |grid: &[u32], stride: i32| -> Vec<f64> {
        (d0..=d1)
            .filter(|d| (d - d0) % stride == 0)
            .flat_map(|d| grid.iter().map(move |&k| f64::from(k) * 10f64.powi(d - 1)))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    };
    let finest = grids
        .iter()
        .rev()
        .map(|g| on(g, 1))
        .find(|t| (2..=MAX_TICKS).contains(&t.len()) && spaced(t, (hi / lo).log10()));
    finest.unwrap_or_else(|| {
        let decades = on(&grids[0], 1).len().max(1);
        let stride = decades.div_ceil(MAX_TICKS).max(1) as i32;
        on(&grids[0], stride)
    })
}

/// Whether ascending log-axis ticks `t` on an axis of `decades` keep their labels apart.
fn spaced(t: &[f64], decades: f64) -> bool {
    t.windows(2)
        .all(|w| (w[1] / w[0]).log10() * MIN_GAP_DIV >= decades)
}

#[cfg(test)]
mod tests;
