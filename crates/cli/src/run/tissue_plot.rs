//! The tissue thickness map beside the pressure map (issue 14, item 3): the unrolled cuff with
//! the skin-to-bone distance under each cell, the 15 mm "over bone" contour, and grey where the
//! cell's normal meets no bone.

use crate::common::plot::{
    contour_segments, draw_bins, draw_legend, init_fonts, pool, unrolled_chart,
};
use anyhow::{anyhow, Result};
use cuff_strap::solution::CuffResult;
use cuff_strap::tissue::OVER_BONE_M;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing the tissue map: {e}")
}

/// The colour of a thickness `t_mm` on a scale to `t_max_mm`: thin tissue bright, none grey.
fn colour(t_mm: f64, t_max_mm: f64) -> RGBColor {
    if t_mm.is_finite() {
        ViridisRGB.get_color_normalized((1.0 - t_mm / t_max_mm).clamp(0.0, 1.0) as f32, 0.0, 1.0)
    } else {
        RGBColor(225, 225, 225)
    }
}

/// Write the map of `tissue` (m per cell, `None` where no bone is met) of `cuff` to `path`.
pub fn tissue_map(
    path: &Path,
    cuff: &CuffResult,
    tissue: &[Option<f64>],
    title: &str,
) -> Result<()> {
    init_fonts()?;
    let g = &cuff.grid;
    let t_max_mm = tissue.iter().flatten().fold(OVER_BONE_M, |m, &t| m.max(t)) * 1e3;
    // pooled by the thinnest tissue in a bin: `pool` keeps the largest of `t_max − t`
    let thinness: Vec<f64> = tissue
        .iter()
        .map(|t| t.map_or(f64::NEG_INFINITY, |t| t_max_mm - t * 1e3))
        .collect();
    let (bins, ba, bz) = pool(&thinness, g.n_arc, g.n_axial, 600, 240);
    let half_arc = 0.5 * g.d_arc_m * g.n_arc as f64 * 1e3;
    let half_w = 0.5 * g.d_axial_m * g.n_axial as f64 * 1e3;
    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(930);
    let mut chart = unrolled_chart(&left, title, (half_arc, half_w))?;
    draw_bins(&mut chart, &bins, (ba, bz), (half_arc, half_w), |b| {
        colour(t_max_mm - b, t_max_mm)
    })?;
    // the over-bone contour: thinner than 15 mm is `t_max − t` above `t_max − 15` (the contour
    // helper reads its bins in Pa against a level in kPa)
    let scaled: Vec<f64> = bins.iter().map(|b| b * 1e3).collect();
    let level = t_max_mm - OVER_BONE_M * 1e3;
    let style = ShapeStyle {
        color: RGBColor(255, 60, 60).to_rgba(),
        filled: false,
        stroke_width: 2,
    };
    chart
        .draw_series(
            contour_segments(&scaled, (ba, bz), (half_arc, half_w), level)
                .into_iter()
                .map(|s| PathElement::new(s.to_vec(), style)),
        )
        .map_err(err)?
        .label("tissue 15 mm: thinner inside")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    draw_legend(&mut chart)?;
    // the thickness scale, mm
    crate::common::plot::value_bar(&right, (0.0, t_max_mm), "tissue to bone (mm)", |t| {
        colour(t, t_max_mm)
    })?;
    root.present().map_err(err)?;
    Ok(())
}
