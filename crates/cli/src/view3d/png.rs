//! The painted limb from the front and from behind: two orthographic panels and a shared
//! colour bar (module docs of [`super`] for the projection, the painter's order and the
//! shading).

use super::paint::Painter;
use super::surface::LimbMesh;
use crate::common::plot::{draw_colour_bar, heat_colour, init_fonts, FONT};
use anyhow::{anyhow, Result};
use cuff_geometry::math::Vec3;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::{PI, TAU};
use std::path::Path;

/// The picture's size (px).
pub(crate) const PNG_SIZE_PX: (u32, u32) = (1100, 900);
/// Width of the colour bar's column (px).
const BAR_WIDTH_PX: u32 = 150;
/// Panel margin and the label areas below and left of a panel's plot (px).
const MARGIN_PX: u32 = 10;
const X_LABEL_PX: u32 = 40;
const Y_LABEL_PX: u32 = 56;
/// Blank border around the limb in a panel, a share of its height.
const BORDER: f64 = 0.03;
/// The smallest colour scale (kPa): a scene without contact still gets a bar (as the pressure
/// maps do).
const MIN_SCALE_KPA: f64 = 1e-9;
/// Lambert shading `s = s₀ + (1 − s₀) max(0, n · l)`: the ambient share `s₀`.
const AMBIENT: f64 = 0.35;

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// An orthographic view along `−toward` with `z` up: a point's screen coordinates are
/// `(p · right, p_z)` and its depth `p · toward` (larger is nearer the viewer).
#[derive(Debug, Clone, Copy)]
pub(crate) struct View {
    /// Unit vector from the limb to the viewer.
    pub(crate) toward: Vec3,
    /// Unit screen-right direction, `look × ẑ` with `look = −toward`.
    pub(crate) right: Vec3,
    /// The panel's title.
    pub(crate) title: &'static str,
    /// The horizontal axis' description.
    pub(crate) h_desc: &'static str,
}

/// From the front (looking along −x): screen right is `+y`, the person's left.
pub(crate) const ANTERIOR: View = View {
    toward: Vec3::new(1.0, 0.0, 0.0),
    right: Vec3::new(0.0, 1.0, 0.0),
    title: "anterior (from the front): person's left (+y) on the right",
    h_desc: "y (mm)",
};
/// From behind (looking along +x): screen right is `−y`, the person's right.
pub(crate) const POSTERIOR: View = View {
    toward: Vec3::new(-1.0, 0.0, 0.0),
    right: Vec3::new(0.0, -1.0, 0.0),
    title: "posterior (from behind): person's left (+y) on the left",
    h_desc: "−y (mm)",
};

/// One triangle ready to draw.
struct Drawn {
    /// Screen corners (mm).
    corners_mm: [(f64, f64); 3],
    /// The corners' `(θ, z)` on the skin, `θ` unwrapped across the seam at 0; `None` for an
    /// end cap's triangle, which no cuff covers.
    theta_z: Option<[(f64, f64); 3]>,
    /// Depth of the centroid towards the viewer (m).
    depth_m: f64,
    /// Lambert shade `s`.
    shade: f64,
}

/// `colour` darkened by the shade `s ∈ [0, 1]`.
fn shaded(colour: RGBColor, s: f64) -> RGBColor {
    let f = |c: u8| (c as f64 * s).round().clamp(0.0, 255.0) as u8;
    RGBColor(f(colour.0), f(colour.1), f(colour.2))
}

/// The corners' `(θ, z)` with `θ` unwrapped next to the first corner's.
fn unwrapped(theta_z: [(f64, f64); 3]) -> [(f64, f64); 3] {
    let t0 = theta_z[0].0;
    theta_z.map(|(t, z)| (t0 + (t - t0 + PI).rem_euclid(TAU) - PI, z))
}

/// The triangles facing `view`, shaded, far to near (the painter's order).
fn visible_triangles(mesh: &LimbMesh, view: &View) -> Vec<Drawn> {
    // light from the viewer's side, above and to the left
    let light = (view.toward + 0.5 * Vec3::z() - 0.3 * view.right).normalize();
    let on_skin = mesh.ring_vertices();
    let mut out: Vec<Drawn> = mesh
        .triangles
        .iter()
        .filter_map(|t| {
            let [a, b, c] = mesh.corners(t);
            let n = (b - a).cross(&(c - a));
            let len = n.norm();
            // degenerate (zero or NaN normal) or facing away
            if len.is_nan() || len <= 0.0 || n.dot(&view.toward) <= 0.0 {
                return None;
            }
            let screen = |p: Vec3| (p.dot(&view.right) * 1e3, p.z * 1e3);
            let skin = t.iter().all(|&k| (k as usize) < on_skin);
            Some(Drawn {
                corners_mm: [screen(a), screen(b), screen(c)],
                theta_z: skin.then(|| unwrapped(t.map(|k| mesh.theta_z[k as usize]))),
                depth_m: ((a + b + c) / 3.0).dot(&view.toward),
                shade: AMBIENT + (1.0 - AMBIENT) * (n.dot(&light) / len).max(0.0),
            })
        })
        .collect();
    out.sort_by(|p, q| p.depth_m.total_cmp(&q.depth_m));
    out
}

/// A panel's plotting area as pixels, painted triangle by triangle.
struct Canvas {
    width: usize,
    height: usize,
    /// Row-major, top row first; `None` where nothing was painted.
    pixels: Vec<Option<RGBColor>>,
}

/// `(b − a) × (p − a)`: positive when `p` is left of the edge `a → b` (y down).
fn edge(a: (f64, f64), b: (f64, f64), p: (f64, f64)) -> f64 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

impl Canvas {
    fn new(width: usize, height: usize) -> Canvas {
        Canvas {
            width,
            height,
            pixels: vec![None; width * height],
        }
    }

    /// Paint the pixels whose centres lie in the triangle with corners `px` (pixel units,
    /// x right, y down; either winding), over whatever was there, each with the colour
    /// `colour_at` gives its barycentric weights `(w₀, w₁, w₂)`.
    fn fill_triangle(
        &mut self,
        px: [(f64, f64); 3],
        mut colour_at: impl FnMut([f64; 3]) -> RGBColor,
    ) {
        let area = edge(px[0], px[1], px[2]);
        // no pixel centre lies in a zero-area triangle, and the weights below divide by it
        if area.is_nan() || area.abs() <= 0.0 {
            return;
        }
        let (w, h) = (self.width as f64, self.height as f64);
        let lo = |v: f64, max: f64| v.floor().clamp(0.0, max) as usize;
        let hi = |v: f64, max: f64| v.ceil().clamp(0.0, max) as usize;
        let xs = px.map(|p| p.0);
        let ys = px.map(|p| p.1);
        let (x0, x1) = (
            lo(xs[0].min(xs[1]).min(xs[2]), w),
            hi(xs[0].max(xs[1]).max(xs[2]), w),
        );
        let (y0, y1) = (
            lo(ys[0].min(ys[1]).min(ys[2]), h),
            hi(ys[0].max(ys[1]).max(ys[2]), h),
        );
        for row in y0..y1 {
            for col in x0..x1 {
                let p = (col as f64 + 0.5, row as f64 + 0.5);
                // w_k: the sub-triangle opposite corner k over the whole
                let w = [
                    edge(px[1], px[2], p) / area,
                    edge(px[2], px[0], p) / area,
                    edge(px[0], px[1], p) / area,
                ];
                if w.iter().all(|&wk| wk >= 0.0) {
                    self.pixels[row * self.width + col] = Some(colour_at(w));
                }
            }
        }
    }
}

/// The screen ranges (mm) of a plot `plot_px` pixels big that hold the limb (half-width
/// `half_w_mm`, heights `z_mm`) at one scale along both axes, centred.
fn equal_scale_ranges(
    plot_px: (u32, u32),
    half_w_mm: f64,
    z_mm: (f64, f64),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let pad = BORDER * (z_mm.1 - z_mm.0);
    let (w_mm, h_mm) = (2.0 * (half_w_mm + pad), z_mm.1 - z_mm.0 + 2.0 * pad);
    let (pw, ph) = (plot_px.0.max(1) as f64, plot_px.1.max(1) as f64);
    let mm_per_px = (w_mm / pw).max(h_mm / ph);
    let (half_h, half_v) = (0.5 * pw * mm_per_px, 0.5 * ph * mm_per_px);
    let z_mid = 0.5 * (z_mm.0 + z_mm.1);
    (-half_h..half_h, z_mid - half_v..z_mid + half_v)
}

/// One panel: the limb seen from `view`.
fn draw_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    mesh: &LimbMesh,
    painter: &Painter,
    view: &View,
    pmax_kpa: f64,
) -> Result<()> {
    let area = area.titled(view.title, (FONT, 15)).map_err(err)?;
    let (w, h) = area.dim_in_pixel();
    let plot_px = (
        w.saturating_sub(2 * MARGIN_PX + Y_LABEL_PX),
        h.saturating_sub(2 * MARGIN_PX + X_LABEL_PX),
    );
    let half_w_mm = mesh
        .vertices_m
        .iter()
        .map(|p| p.xy().norm())
        .fold(0.0, f64::max)
        * 1e3;
    let (z_lo, z_hi) = mesh
        .vertices_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.z), hi.max(p.z))
        });
    let (h_range, z_range) = equal_scale_ranges(plot_px, half_w_mm, (z_lo * 1e3, z_hi * 1e3));
    let mut chart = ChartBuilder::on(&area)
        .margin(MARGIN_PX)
        .x_label_area_size(X_LABEL_PX)
        .y_label_area_size(Y_LABEL_PX)
        .build_cartesian_2d(h_range, z_range)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(view.h_desc)
        .y_desc("z (mm, proximal +)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(err)?;
    // painted on a canvas of the plotting area, then copied in, with the chart's mapping: the
    // range's start on the first pixel, its end on the last (`z` up)
    let plot = chart.plotting_area().strip_coord_spec();
    let (pw, ph) = plot.dim_in_pixel();
    let mut canvas = Canvas::new(pw as usize, ph as usize);
    let (hr, zr) = (chart.x_range(), chart.y_range());
    let (sx, sy) = (pw.saturating_sub(1) as f64, ph.saturating_sub(1) as f64);
    let to_px = |(h, z): (f64, f64)| {
        (
            (h - hr.start) / (hr.end - hr.start) * sx + 0.5,
            (zr.end - z) / (zr.end - zr.start) * sy + 0.5,
        )
    };
    let grey = heat_colour(0.0, pmax_kpa);
    for d in visible_triangles(mesh, view) {
        canvas.fill_triangle(d.corners_mm.map(to_px), |w| {
            // the pixel's point on the skin, and the cell over it
            let pressed = d.theta_z.and_then(|tz| {
                let theta = w[0] * tz[0].0 + w[1] * tz[1].0 + w[2] * tz[2].0;
                let z = w[0] * tz[0].1 + w[1] * tz[1].1 + w[2] * tz[2].1;
                painter.at(theta.rem_euclid(TAU), z)
            });
            let colour = pressed.map_or(grey, |(_, p)| heat_colour(p * 1e-3, pmax_kpa));
            shaded(colour, d.shade)
        });
    }
    for (k, c) in canvas.pixels.iter().enumerate() {
        if let Some(c) = c {
            let (col, row) = (k % canvas.width, k / canvas.width);
            plot.draw_pixel((col as i32, row as i32), c).map_err(err)?;
        }
    }
    Ok(())
}

/// Draw `pressure_3d.png` at `path`: the anterior and posterior panels, the colour bar to
/// `peak_kpa` with the peak written above it.
pub(crate) fn pressure_3d(
    path: &Path,
    mesh: &LimbMesh,
    painter: &Painter,
    peak_kpa: f64,
    title: &str,
) -> Result<()> {
    init_fonts()?;
    let pmax_kpa = peak_kpa.max(MIN_SCALE_KPA);
    let root = BitMapBackend::new(path, PNG_SIZE_PX).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FONT, 20)).map_err(err)?;
    let (panels, bar) = root.split_horizontally(PNG_SIZE_PX.0 - BAR_WIDTH_PX);
    let panels = panels.split_evenly((1, 2));
    for (area, view) in panels.iter().zip([ANTERIOR, POSTERIOR]) {
        draw_panel(area, mesh, painter, &view, pmax_kpa)?;
    }
    bar.draw_text(
        &format!("peak {peak_kpa:.1} kPa"),
        &TextStyle::from((FONT, 14).into_font()),
        (8, 20),
    )
    .map_err(err)?;
    // no contour is drawn on the limb, so the bar marks none (threshold above the scale)
    draw_colour_bar(&bar, pmax_kpa, &[])?;
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_paints_the_pixels_whose_centres_it_holds() {
        let mut c = Canvas::new(4, 4);
        // the lower-left half of the 4 × 4 square, clockwise on the screen
        c.fill_triangle([(0.0, 0.0), (0.0, 4.0), (4.0, 4.0)], |w| {
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            BLACK
        });
        let painted = c.pixels.iter().filter(|p| p.is_some()).count();
        // the diagonal's pixels (centre on the edge) count as inside: 4 + 3 + 2 + 1
        assert_eq!(painted, 10);
        assert!(c.pixels[3 * 4].is_some() && c.pixels[3].is_none());
        // the other winding paints the same
        let mut d = Canvas::new(4, 4);
        d.fill_triangle([(0.0, 0.0), (4.0, 4.0), (0.0, 4.0)], |_| BLACK);
        assert_eq!(c.pixels, d.pixels);
    }

    #[test]
    fn angles_unwrap_across_the_seam() {
        let tz = unwrapped([(TAU - 0.01, 0.0), (0.01, 0.0), (TAU - 0.02, 1.0)]);
        assert!((tz[1].0 - (TAU + 0.01)).abs() < 1e-12);
        assert!((tz[2].0 - (TAU - 0.02)).abs() < 1e-12);
    }

    #[test]
    fn ranges_keep_one_scale_on_both_axes() {
        let (h, v) = equal_scale_ranges((400, 800), 60.0, (0.0, 400.0));
        let sx = (h.end - h.start) / 400.0;
        let sy = (v.end - v.start) / 800.0;
        assert!((sx - sy).abs() < 1e-12 * sx);
        assert!(h.start <= -60.0 && h.end >= 60.0 && v.start <= 0.0 && v.end >= 400.0);
    }

    #[test]
    fn the_two_views_look_at_the_limb_from_opposite_sides() {
        for v in [ANTERIOR, POSTERIOR] {
            // right = look × ẑ, look = −toward
            let right = (-v.toward).cross(&Vec3::z());
            assert!((right - v.right).norm() < 1e-15, "{}", v.title);
        }
        assert!((ANTERIOR.toward + POSTERIOR.toward).norm() < 1e-15);
    }
}
