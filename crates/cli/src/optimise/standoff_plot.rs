//! The standoff map of a conforming (custom) shell: how far its foam surface stands off the skin
//! at each place, `R − r = s + Σ ρ_k + Σ (−D_j A_j B_j) + f_wrap` (the standoff, the reliefs, the
//! reductions and the wrap flare of `cuff_geometry::conforming`), over the unrolled cuff —
//! negative where the shell presses in (material taken off the positive model), positive where it
//! is relieved (built up). A skin copy is 0 everywhere.

use crate::common::plot::{draw_bins, init_fonts, unrolled_chart};
use anyhow::{anyhow, Result};
use cuff_geometry::conforming::ConformingSurface;
use plotters::prelude::*;
use std::path::Path;

/// Samples of the map around the arc and along the axis.
const SAMPLES: (usize, usize) = (180, 60);

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// `R − r` (mm) of `surface` on a `SAMPLES` grid over its wrap and width, arc-fastest.
pub fn standoff_mm(surface: &ConformingSurface) -> Vec<f64> {
    let (na, nz) = SAMPLES;
    let mut out = Vec::with_capacity(na * nz);
    for j in 0..nz {
        let z = surface.z_centre_m + surface.width_m * ((j as f64 + 0.5) / nz as f64 - 0.5);
        for i in 0..na {
            let theta =
                surface.facing_rad + surface.wrap_rad * ((i as f64 + 0.5) / na as f64 - 0.5);
            let p = surface.control_parts(theta, z);
            let sum = p.standoff_m
                + p.reliefs_m.iter().sum::<f64>()
                + p.reductions_m.iter().sum::<f64>()
                + p.wrap_flare_m;
            out.push(sum * 1e3);
        }
    }
    out
}

/// Blue (pressed in) through white (on the skin) to red (relieved), symmetric about 0 at ±`span`.
fn diverging(mm: f64, span: f64) -> RGBColor {
    let t = (mm / span).clamp(-1.0, 1.0);
    let fade = |c: u8, t: f64| (255.0 + (f64::from(c) - 255.0) * t.abs()) as u8;
    if t < 0.0 {
        RGBColor(fade(33, t), fade(102, t), fade(172, t))
    } else {
        RGBColor(fade(178, t), fade(24, t), fade(43, t))
    }
}

/// Write the standoff map of `surface` to `path` (arc length at the mean radius against the
/// axial position, mm).
pub fn standoff_map(path: &Path, surface: &ConformingSurface, title: &str) -> Result<()> {
    init_fonts()?;
    let values = standoff_mm(surface);
    let span = values.iter().fold(0.5_f64, |m, v| m.max(v.abs()));
    let half_arc = 0.5 * surface.wrap_rad * surface.mean_radius_m() * 1e3;
    let half_w = 0.5 * surface.width_m * 1e3;
    let root = BitMapBackend::new(path, (1100, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (left, right) = root.split_horizontally(930);
    let mut chart = unrolled_chart(&left, title, (half_arc, half_w))?;
    draw_bins(&mut chart, &values, SAMPLES, (half_arc, half_w), |v| {
        diverging(v, span)
    })?;
    crate::common::plot::value_bar(
        &right,
        (-span, span),
        "off the skin (mm): − pressed in, + relieved",
        |v| diverging(v, span),
    )?;
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuff_geometry::limb::{LimbSurface, Station};

    #[test]
    fn a_skin_copy_stands_off_by_its_standoff_everywhere() {
        let station = |z_m| Station {
            z_m,
            a_m: 0.05,
            b_m: 0.05,
        };
        let limb = LimbSurface::new(0.4, vec![station(0.0), station(0.4)]).expect("limb");
        let s = ConformingSurface {
            limb,
            standoff_m: -0.001,
            reliefs: Vec::new(),
            rectification: Default::default(),
            facing_rad: std::f64::consts::PI,
            wrap_rad: 2.8,
            z_centre_m: 0.2,
            width_m: 0.04,
        };
        let v = standoff_mm(&s);
        assert_eq!(v.len(), SAMPLES.0 * SAMPLES.1);
        assert!(v.iter().all(|x| (x + 1.0).abs() < 1e-12), "{:?}", &v[..3]);
    }
}
