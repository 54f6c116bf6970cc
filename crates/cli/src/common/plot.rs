//! Pictures, drawn with plotters' bitmap backend and the DejaVu font shipped inside the `dejavu`
//! crate (no fontconfig or freetype needed on the machine).

use anyhow::{anyhow, Result};
use cuff_strap::solution::CuffResult;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;
use std::sync::Once;

use crate::common::units::KPA_PER_MMHG;

/// The font family name every picture uses.
pub const FONT: &str = "sans-serif";

/// Register the bundled DejaVu Sans once per process.
pub fn init_fonts() -> Result<()> {
    static ONCE: Once = Once::new();
    let mut result = Ok(());
    ONCE.call_once(|| {
        result = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .and_then(|_| {
                plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold())
            })
            .map_err(|_| anyhow!("the bundled DejaVu font failed to load"));
    });
    result
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// Pool a cell field (arc-fastest, `n_arc × n_axial`) onto at most `max_a × max_z` bins by max.
pub(crate) fn pool(
    values: &[f64],
    n_arc: usize,
    n_axial: usize,
    max_a: usize,
    max_z: usize,
) -> (Vec<f64>, usize, usize) {
    let ba = n_arc.min(max_a);
    let bz = n_axial.min(max_z);
    let mut out = vec![0.0f64; ba * bz];
    for j in 0..n_axial {
        let bj = j * bz / n_axial;
        for i in 0..n_arc {
            let bi = i * ba / n_arc;
            let v = values[j * n_arc + i];
            let o = &mut out[bj * ba + bi];
            *o = o.max(v);
        }
    }
    (out, ba, bz)
}

/// The unrolled cuff surface as a heatmap (kPa, with mmHg beside the colour bar), the centre of
/// pressure marked and the limits' contours drawn (`contour_levels`): 32 mmHg (4.3 kPa),
/// discomfort onset, pain onset and the deep-tissue-injury threshold at the wear time, each in
/// the legend and marked on the colour bar.
pub fn pressure_map(path: &Path, cuff: &CuffResult, title: &str) -> Result<()> {
    init_fonts()?;
    let g = &cuff.grid;
    let (bins, ba, bz) = pool(&cuff.pressures_pa, g.n_arc, g.n_axial, 600, 240);
    let half_arc = 0.5 * g.d_arc_m * g.n_arc as f64 * 1e3;
    let half_w = 0.5 * g.d_axial_m * g.n_axial as f64 * 1e3;
    let pmax_kpa = (cuff.metrics.peak_pa * 1e-3).max(1e-9);
    let levels = contour_levels(cuff);

    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(930);
    let mut chart = unrolled_chart(&left, title, (half_arc, half_w))?;
    draw_bins(&mut chart, &bins, (ba, bz), (half_arc, half_w), |b| {
        heat_colour(b * 1e-3, pmax_kpa)
    })?;

    // each limit's contour: bin edges separating above from not-above, and the domain boundary
    for level in &levels {
        let segs = contour_segments(&bins, (ba, bz), (half_arc, half_w), level.kpa);
        let style = level.style;
        chart
            .draw_series(
                segs.into_iter()
                    .map(|s| PathElement::new(s.to_vec(), style)),
            )
            .map_err(err)?
            .label(level.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }

    if let Some([s, z]) = cuff.metrics.cop_m {
        let (s, z) = (s * 1e3, z * 1e3);
        chart
            .draw_series(std::iter::once(Cross::new(
                (s, z),
                9,
                ShapeStyle {
                    color: WHITE.to_rgba(),
                    filled: false,
                    stroke_width: 3,
                },
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Cross::new(
                (s, z),
                8,
                ShapeStyle {
                    color: RED.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                },
            )))
            .map_err(err)?
            .label(format!("centre of pressure ({s:+.1}, {z:+.1}) mm"))
            .legend(|(x, y)| Cross::new((x + 9, y), 6, RED.stroke_width(2)));
    }
    draw_legend(&mut chart)?;
    let marks: Vec<(f64, ShapeStyle)> = levels.iter().map(|l| (l.kpa, l.style)).collect();
    draw_colour_bar(&right, pmax_kpa, &marks)?;
    root.present().map_err(err)?;
    Ok(())
}

/// One contour of the pressure map: a limit's level (kPa), its line and its legend entry.
struct ContourLevel {
    kpa: f64,
    style: ShapeStyle,
    label: String,
}

/// The limits' contours (`cuff_foundation::limits`): capillary closing in red, discomfort onset
/// in orange, pain onset in black, the deep-tissue-injury threshold at the scene's wear time in
/// magenta.
fn contour_levels(cuff: &CuffResult) -> Vec<ContourLevel> {
    use cuff_foundation::limits::Limit;
    let style = |r, g, b| ShapeStyle {
        color: RGBColor(r, g, b).to_rgba(),
        filled: false,
        stroke_width: 2,
    };
    let at = |l: Limit| cuff.limits.get(l).threshold_pa * 1e-3;
    let hours = cuff.limits.wear_time_s / 3600.0;
    vec![
        ContourLevel {
            kpa: at(Limit::CapillaryClosing),
            style: style(255, 60, 60),
            label: format!("32 mmHg ({:.1} kPa)", at(Limit::CapillaryClosing)),
        },
        ContourLevel {
            kpa: at(Limit::DiscomfortOnset),
            style: style(255, 150, 0),
            label: format!("discomfort onset {:.1} kPa", at(Limit::DiscomfortOnset)),
        },
        ContourLevel {
            kpa: at(Limit::PainOnset),
            style: style(20, 20, 20),
            label: format!("pain onset {:.1} kPa", at(Limit::PainOnset)),
        },
        ContourLevel {
            kpa: at(Limit::DeepTissueInjury),
            style: style(255, 0, 255),
            label: format!(
                "deep-tissue injury {:.1} kPa at {hours:.1} h",
                at(Limit::DeepTissueInjury)
            ),
        },
    ]
}

/// The chart of an unrolled cuff surface: arc length × axial position (mm), centred.
pub(crate) type Unrolled<'a> = ChartContext<
    'a,
    BitMapBackend<'a>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// The axes of an unrolled cuff on `area`, `half_mm = (half arc, half width)`.
pub(crate) fn unrolled_chart<'a>(
    area: &DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>,
    title: &str,
    (half_arc, half_w): (f64, f64),
) -> Result<Unrolled<'a>> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 22))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(56)
        .build_cartesian_2d(-half_arc..half_arc, -half_w..half_w)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("arc length from the cuff centre line (mm)")
        .y_desc("axial (mm, proximal +)")
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 16))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// Pooled bins (`pool`'s `ba × bz`) as filled rectangles, coloured by `colour(bin value)`.
pub(crate) fn draw_bins(
    chart: &mut Unrolled<'_>,
    bins: &[f64],
    (ba, bz): (usize, usize),
    (half_arc, half_w): (f64, f64),
    colour: impl Fn(f64) -> RGBColor,
) -> Result<()> {
    let (da, dz) = (2.0 * half_arc / ba as f64, 2.0 * half_w / bz as f64);
    chart
        .draw_series((0..bz).flat_map(|j| {
            let colour = &colour;
            (0..ba).map(move |i| {
                let (x0, y0) = (-half_arc + i as f64 * da, -half_w + j as f64 * dz);
                Rectangle::new(
                    [(x0, y0), (x0 + da, y0 + dz)],
                    colour(bins[j * ba + i]).filled(),
                )
            })
        }))
        .map_err(err)?;
    Ok(())
}

/// A vertical colour scale on `area` from `lo` to `hi` (labelled `label`), each of its 200
/// bands coloured by `colour(value at its middle)`.
pub(crate) fn value_bar(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    (lo, hi): (f64, f64),
    label: &str,
    colour: impl Fn(f64) -> RGBColor,
) -> Result<()> {
    let mut bar = ChartBuilder::on(area)
        .margin_top(46)
        .margin_bottom(54)
        .margin_left(4)
        .margin_right(60)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(err)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(label)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    let n = 200;
    let y = |k: usize| lo + (hi - lo) * k as f64 / n as f64;
    bar.draw_series((0..n).map(|k| {
        Rectangle::new(
            [(0.0, y(k)), (1.0, y(k + 1))],
            colour(0.5 * (y(k) + y(k + 1))).filled(),
        )
    }))
    .map_err(err)?;
    Ok(())
}

/// The series legend in the upper right.
pub(crate) fn draw_legend(chart: &mut Unrolled<'_>) -> Result<()> {
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    Ok(())
}

/// The heatmap's colour of `kpa` on a scale to `pmax_kpa`; light grey where nothing presses.
pub(crate) fn heat_colour(kpa: f64, pmax_kpa: f64) -> RGBColor {
    if kpa <= 0.0 {
        RGBColor(225, 225, 225)
    } else {
        ViridisRGB.get_color_normalized((kpa / pmax_kpa) as f32, 0.0, 1.0)
    }
}

/// The contour at `thr_kpa` of the pooled bins: the edges between a bin above and one not
/// above, and the domain boundary where a bin is above (mm).
pub(crate) fn contour_segments(
    bins: &[f64],
    bins_dim: (usize, usize),
    half_mm: (f64, f64),
    thr_kpa: f64,
) -> Vec<[(f64, f64); 2]> {
    let (ba, bz) = bins_dim;
    let (half_arc, half_w) = half_mm;
    let da = 2.0 * half_arc / ba as f64;
    let dz = 2.0 * half_w / bz as f64;
    // Indices stay below (ba, bz): `bins` holds ba × bz values (`pool`).
    let above = |i: usize, j: usize| bins[j * ba + i] * 1e-3 > thr_kpa;
    let mut segs: Vec<[(f64, f64); 2]> = Vec::new();
    for j in 0..bz {
        for i in 0..ba {
            let x0 = -half_arc + i as f64 * da;
            let y0 = -half_w + j as f64 * dz;
            let a = above(i, j);
            let right_differs = if i + 1 < ba { a != above(i + 1, j) } else { a };
            let up_differs = if j + 1 < bz { a != above(i, j + 1) } else { a };
            if right_differs {
                segs.push([(x0 + da, y0), (x0 + da, y0 + dz)]);
            }
            if up_differs {
                segs.push([(x0, y0 + dz), (x0 + da, y0 + dz)]);
            }
            if i == 0 && a {
                segs.push([(x0, y0), (x0, y0 + dz)]);
            }
            if j == 0 && a {
                segs.push([(x0, y0), (x0 + da, y0)]);
            }
        }
    }
    segs
}

/// The colour bar: kPa on the left axis, mmHg on the right, each `(level kPa, line)` of `marks`
/// drawn across it where it lies below `pmax_kpa`.
pub(crate) fn draw_colour_bar(
    right: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    pmax_kpa: f64,
    marks: &[(f64, ShapeStyle)],
) -> Result<()> {
    let pmax_mmhg = pmax_kpa / KPA_PER_MMHG;
    let mut bar = ChartBuilder::on(right)
        .margin_top(46)
        .margin_bottom(54)
        .margin_left(4)
        .margin_right(4)
        .y_label_area_size(52)
        .right_y_label_area_size(52)
        .build_cartesian_2d(0.0..1.0, 0.0..pmax_kpa)
        .map_err(err)?
        .set_secondary_coord(0.0..1.0, 0.0..pmax_mmhg);
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc("kPa")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    bar.configure_secondary_axes()
        .y_desc("mmHg")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    let n = 200;
    bar.draw_series((0..n).map(|k| {
        let y0 = pmax_kpa * k as f64 / n as f64;
        let y1 = pmax_kpa * (k + 1) as f64 / n as f64;
        Rectangle::new(
            [(0.0, y0), (1.0, y1)],
            heat_colour(0.5 * (y0 + y1), pmax_kpa).filled(),
        )
    }))
    .map_err(err)?;
    bar.draw_series(
        marks
            .iter()
            .filter(|(kpa, _)| *kpa < pmax_kpa)
            .map(|&(kpa, style)| PathElement::new(vec![(0.0, kpa), (1.0, kpa)], style)),
    )
    .map_err(err)?;
    Ok(())
}
