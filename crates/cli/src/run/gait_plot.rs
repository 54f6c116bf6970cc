//! `gait.png`, after the thesis' figure 3.5: quantities of a gait sequence against the time
//! within the cycle, every cycle its own line (viridis, first cycle dark, last bright) so a drift
//! from cycle to cycle shows as a fan. Panels, all on the same time axis: the sagittal angle
//! offset (deg), the limb–shell offset x (mm), per cuff its peak pressure (kPa) and CoP arc (mm),
//! per strap its end tensions (N; end A thick, end B thin) and its pay-out (mm).

use crate::common::plot::{init_fonts, FONT};
use anyhow::{anyhow, Result};
use cuff_strap::gait::{GaitResult, GaitStep};
use cuff_strap::scene::Scene;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::path::Path;

/// Cycles up to this many are each named in the legend; beyond it only the first and last.
const LEGEND_CYCLES: usize = 12;
/// A panel whose values span less than this (relative to their size) is drawn as a constant.
const FLAT_SPAN: f64 = 1e-9;
/// Pixel size of one panel.
const PANEL_PX: (u32, u32) = (640, 300);

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing the gait picture failed: {e:?}")
}

/// A quantity of a step (`None`: no point there, e.g. a CoP without contact).
type Value = Box<dyn Fn(&GaitStep) -> Option<f64>>;

/// One panel: a caption, a y label and its lines as `(stroke width, value)`.
struct Panel {
    caption: String,
    y_label: &'static str,
    lines: Vec<(u32, Value)>,
}

impl Panel {
    fn one(
        caption: String,
        y_label: &'static str,
        f: impl Fn(&GaitStep) -> Option<f64> + 'static,
    ) -> Self {
        Panel {
            caption,
            y_label,
            lines: vec![(2, Box::new(f))],
        }
    }
}

/// The panels of `scene`'s sequence.
fn panels(scene: &Scene) -> Vec<Panel> {
    let mut p = vec![
        Panel::one("sagittal angle offset".into(), "angle y (deg)", |s| {
            Some(s.rotation_rad.y.to_degrees())
        }),
        Panel::one("limb–shell offset x".into(), "offset x (mm)", |s| {
            Some(s.offset_m.x * 1e3)
        }),
    ];
    for (i, c) in scene.cuffs.iter().enumerate() {
        p.push(Panel::one(
            format!("{}: peak pressure", c.name),
            "peak (kPa)",
            move |s| s.cuffs.get(i).map(|c| c.peak_pa * 1e-3),
        ));
        p.push(Panel::one(
            format!("{}: CoP arc", c.name),
            "CoP arc (mm)",
            move |s| s.cuffs.get(i).and_then(|c| c.cop_m).map(|[a, _]| a * 1e3),
        ));
    }
    for (i, st) in scene.straps.iter().enumerate() {
        p.push(Panel {
            caption: format!("{}: end tensions (A thick, B thin)", st.name),
            y_label: "tension (N)",
            lines: vec![
                (
                    2,
                    Box::new(move |s: &GaitStep| s.straps.get(i).map(|t| t.tension_n[0])),
                ),
                (
                    1,
                    Box::new(move |s: &GaitStep| s.straps.get(i).map(|t| t.tension_n[1])),
                ),
            ],
        });
        p.push(Panel::one(
            format!("{}: pay-out at the fastener", st.name),
            "pay-out (mm)",
            move |s| s.straps.get(i).map(|t| t.payout_m * 1e3),
        ));
    }
    p
}

/// The colour of cycle `c` of `n`.
fn cycle_colour(c: usize, n: usize) -> RGBColor {
    let u = if n > 1 {
        c as f64 / (n - 1) as f64
    } else {
        0.0
    };
    // viridis' last tenth is a pale yellow that vanishes on white
    ViridisRGB.get_color_normalized((0.9 * u) as f32, 0.0, 1.0)
}

/// Write `gait.png` of `g` to `path`.
pub fn gait_png(path: &Path, scene: &Scene, g: &GaitResult, title: &str) -> Result<()> {
    init_fonts()?;
    let panels = panels(scene);
    let rows = panels.len().div_ceil(2);
    let size = (2 * PANEL_PX.0, rows as u32 * PANEL_PX.1 + 40);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FONT, 20)).map_err(err)?;
    let areas = root.split_evenly((rows, 2));
    let period_s = g.steps_per_cycle as f64 / g.rate_hz;
    let n_cycles = g.steps.last().map_or(0, |s| s.cycle + 1);
    for (k, (panel, area)) in panels.iter().zip(&areas).enumerate() {
        draw_panel(area, panel, g, (period_s, n_cycles), k == 0)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// One panel: every line of it, once per cycle, against the time within the cycle.
fn draw_panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    panel: &Panel,
    g: &GaitResult,
    (period_s, n_cycles): (f64, usize),
    legend: bool,
) -> Result<()> {
    let t_in = |s: &GaitStep| s.time_s - s.cycle as f64 * period_s;
    let values = || {
        g.steps
            .iter()
            .flat_map(|s| panel.lines.iter().filter_map(move |(_, f)| f(s)))
    };
    let lo = values().fold(f64::INFINITY, f64::min);
    let hi = values().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
    let pad = if hi - lo > FLAT_SPAN * (1.0 + hi.abs()) {
        0.06 * (hi - lo)
    } else {
        // a constant line (e.g. no pay-out): a span around it that prints readable ticks
        if hi == 0.0 {
            1.0
        } else {
            0.1 * hi.abs()
        }
    };
    let t0 = g.steps.iter().map(t_in).fold(0.0, f64::min);
    let mut ch = ChartBuilder::on(area)
        .caption(&panel.caption, (FONT, 15))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(64)
        .build_cartesian_2d(t0..period_s.max(t0 + 1e-9), (lo - pad)..(hi + pad))
        .map_err(err)?;
    ch.configure_mesh()
        .x_desc("time in the cycle (s)")
        .y_desc(panel.y_label)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .draw()
        .map_err(err)?;
    for c in 0..n_cycles {
        let colour = cycle_colour(c, n_cycles);
        for (j, (width, f)) in panel.lines.iter().enumerate() {
            let pts: Vec<(f64, f64)> = g
                .steps
                .iter()
                .filter(|s| s.cycle == c)
                .filter_map(|s| f(s).map(|v| (t_in(s), v)))
                .collect();
            let style = colour.stroke_width(*width);
            let drawn = ch.draw_series(LineSeries::new(pts, style)).map_err(err)?;
            let named = n_cycles <= LEGEND_CYCLES || c == 0 || c + 1 == n_cycles;
            if legend && j == 0 && named {
                drawn
                    .label(format!("cycle {}", c + 1))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2))
                    });
            }
        }
    }
    if legend && n_cycles > 0 {
        ch.configure_series_labels()
            .label_font((FONT, 11))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::LowerLeft)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}
