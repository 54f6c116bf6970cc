//! Securing-in history and spring curves: CSV, RON and pictures.

use crate::common::plot::{init_fonts, FONT};
use anyhow::{anyhow, Result};
use cuff_strap::solution::Solution;
use cuff_strap::solution::SpringCurve;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

/// `history.csv`: one row per ramp step.
pub fn history_csv(sol: &Solution, cuff_names: &[String], strap_names: &[String]) -> String {
    let mut s = String::from("step,tension_fraction,limb_x_mm,limb_y_mm,tilt_x_deg,tilt_y_deg,residual_n,newton_iterations");
    for n in strap_names {
        let _ = write!(s, ",{n} tension_a_n,{n} tension_b_n");
    }
    for n in cuff_names {
        let _ = write!(
            s,
            ",{n} peak_pressure_kpa,{n} normal_force_n,{n} active_area_fraction"
        );
    }
    s.push('\n');
    for (k, h) in sol.history.iter().enumerate() {
        let t = h.pose.translation() - sol.placement_m;
        let r = h.pose.rotation();
        let _ = write!(
            s,
            "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.3e},{}",
            k + 1,
            h.tension_fraction,
            t.x * 1e3,
            t.y * 1e3,
            r.x.to_degrees(),
            r.y.to_degrees(),
            h.residual_n,
            h.iterations
        );
        for st in &h.strap_tensions_n {
            let _ = write!(s, ",{:.6},{:.6}", st[0], st[1]);
        }
        for c in 0..cuff_names.len() {
            let _ = write!(
                s,
                ",{:.6},{:.6},{:.6}",
                h.cuff_peak_pa[c] * 1e-3,
                h.cuff_force_n[c],
                h.cuff_active_fraction[c]
            );
        }
        s.push('\n');
    }
    s
}

/// One plotted quantity of a ramp step, per cuff.
type StepValue = Box<dyn Fn(&cuff_strap::solution::RampStep, usize) -> f64>;

/// `history.png`: peak pressure, contact force and limb displacement against strap tension.
pub fn history_png(path: &Path, sol: &Solution, names: &[String], title: &str) -> Result<()> {
    init_fonts()?;
    let root = BitMapBackend::new(path, (1100, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FONT, 20)).map_err(err)?;
    let panels = root.split_evenly((1, 3));
    let x_of = |h: &cuff_strap::solution::RampStep| 100.0 * h.tension_fraction;
    let series: [(&str, StepValue); 3] = [
        (
            "peak pressure (kPa)",
            Box::new(|h, c| h.cuff_peak_pa[c] * 1e-3),
        ),
        (
            "contact force Σ p A (N)",
            Box::new(|h, c| h.cuff_force_n[c]),
        ),
        (
            "active area (%)",
            Box::new(|h, c| 100.0 * h.cuff_active_fraction[c]),
        ),
    ];
    for (panel, (label, f)) in panels.iter().zip(series.iter()) {
        let ymax = sol
            .history
            .iter()
            .flat_map(|h| (0..names.len()).map(|c| f(h, c)))
            .fold(0.0f64, f64::max)
            .max(1e-9)
            * 1.08;
        let mut ch = ChartBuilder::on(panel)
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..100.0, 0.0..ymax)
            .map_err(err)?;
        ch.configure_mesh()
            .x_desc("strap tension (% of final)")
            .y_desc(*label)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .draw()
            .map_err(err)?;
        for (c, name) in names.iter().enumerate() {
            let colour = Palette99::pick(c).to_rgba();
            let pts: Vec<(f64, f64)> = std::iter::once((0.0, 0.0))
                .chain(sol.history.iter().map(|h| (x_of(h), f(h, c))))
                .collect();
            ch.draw_series(LineSeries::new(pts, colour.stroke_width(2)))
                .map_err(err)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2))
                });
        }
        ch.configure_series_labels()
            .label_font((FONT, 13))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Units of a curve for people: `(displacement, force, stiffness)` labels and scale factors.
fn units(c: &SpringCurve) -> (&'static str, f64, &'static str, &'static str, f64) {
    if c.rotational() {
        (
            "rotation_deg",
            1.0f64.to_degrees(),
            "moment_nm",
            "stiffness_nm_per_deg",
            1.0f64.to_radians(),
        )
    } else {
        (
            "displacement_mm",
            1e3,
            "force_n",
            "stiffness_n_per_mm",
            1e-3,
        )
    }
}

/// `spring_curves.csv`: `axis, displacement_mm, force_n, stiffness_n_per_mm` (translations) and
/// `rotation_deg, moment_nm, stiffness_nm_per_deg` (rotations), one row per sweep point.
pub fn spring_csv(curves: &[SpringCurve]) -> String {
    let mut s = String::from("axis,displacement_mm,force_n,stiffness_n_per_mm,rotation_deg,moment_nm,stiffness_nm_per_deg,cuffs_in_contact,straps_taut\n");
    for c in curves {
        for p in &c.points {
            let contact = p.cuff_force_n.iter().filter(|f| **f > 0.0).count();
            let taut = p.strap_tension_n.iter().filter(|t| **t > 0.0).count();
            if c.rotational() {
                let _ = writeln!(
                    s,
                    "{},,,,{:.6},{:.6},{:.6},{contact},{taut}",
                    c.axis_name(),
                    p.displacement.to_degrees(),
                    p.force,
                    p.stiffness * 1.0f64.to_radians()
                );
            } else {
                let _ = writeln!(
                    s,
                    "{},{:.6},{:.6},{:.6},,,,{contact},{taut}",
                    c.axis_name(),
                    p.displacement * 1e3,
                    p.force,
                    p.stiffness * 1e-3
                );
            }
        }
    }
    s
}

#[derive(Serialize)]
struct RonCurve {
    axis: &'static str,
    unit: &'static str,
    /// `(displacement, force, stiffness)` in mm, N, N/mm (or deg, N·m, N·m/deg).
    points: Vec<(f64, f64, f64)>,
    cuff_separation: (Option<f64>, Option<f64>),
    strap_slack: (Option<f64>, Option<f64>),
}

#[derive(Serialize)]
struct RonCurves {
    scene: String,
    curves: Vec<RonCurve>,
}

/// `spring_curves.ron`: the same curves as a table a simulator can read.
pub fn spring_ron(scene: &str, curves: &[SpringCurve]) -> Result<String> {
    let doc = RonCurves {
        scene: scene.to_string(),
        curves: curves
            .iter()
            .map(|c| {
                let (_, d, _, _, k) = units(c);
                RonCurve {
                    axis: c.axis_name(),
                    unit: if c.rotational() {
                        "deg, N*m, N*m/deg"
                    } else {
                        "mm, N, N/mm"
                    },
                    points: c
                        .points
                        .iter()
                        .map(|p| (p.displacement * d, p.force, p.stiffness * k))
                        .collect(),
                    cuff_separation: (
                        c.cuff_separation[0].map(|x| x * d),
                        c.cuff_separation[1].map(|x| x * d),
                    ),
                    strap_slack: (
                        c.strap_slack[0].map(|x| x * d),
                        c.strap_slack[1].map(|x| x * d),
                    ),
                }
            })
            .collect(),
    };
    ron::ser::to_string_pretty(&doc, ron::ser::PrettyConfig::default())
        .map_err(|e| anyhow!("serialising spring curves: {e}"))
}

/// `spring_curves.csv` and `spring_curves.ron` of `scene` in `dir` (`cuff run` and `cuff
/// optimise`'s best design write the same two files).
pub fn write_spring_files(dir: &Path, scene: &str, curves: &[SpringCurve]) -> Result<()> {
    use crate::common::output::write_atomic;
    write_atomic(
        &dir.join("spring_curves.csv"),
        spring_csv(curves).as_bytes(),
    )?;
    write_atomic(
        &dir.join("spring_curves.ron"),
        spring_ron(scene, curves)?.as_bytes(),
    )
}

/// `spring_curves.png`: force and tangent stiffness against displacement for every axis, with
/// the separation and slack points marked.
pub fn spring_png(path: &Path, curves: &[SpringCurve], title: &str) -> Result<()> {
    init_fonts()?;
    let n = curves.len().max(1);
    let root = BitMapBackend::new(path, (520 * n as u32, 760)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (FONT, 20)).map_err(err)?;
    let cols = root.split_evenly((2, n));
    for (i, c) in curves.iter().enumerate() {
        let (dl, d, fl, kl, k) = units(c);
        let xs: Vec<f64> = c.points.iter().map(|p| p.displacement * d).collect();
        let (x0, x1) = (
            xs.first().copied().unwrap_or(-1.0),
            xs.last().copied().unwrap_or(1.0),
        );
        for (row, (label, vals)) in [
            (fl, c.points.iter().map(|p| p.force).collect::<Vec<_>>()),
            (kl, c.points.iter().map(|p| p.stiffness * k).collect()),
        ]
        .into_iter()
        .enumerate()
        {
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min).min(0.0);
            let hi = vals
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .max(0.0);
            let pad = 0.06 * (hi - lo).max(1e-9);
            let mut ch = ChartBuilder::on(&cols[row * n + i])
                .caption(
                    format!(
                        "{} — {}",
                        c.axis_name(),
                        if row == 0 {
                            "restoring force"
                        } else {
                            "tangent stiffness"
                        }
                    ),
                    (FONT, 16),
                )
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(64)
                .build_cartesian_2d(x0..x1, (lo - pad)..(hi + pad))
                .map_err(err)?;
            ch.configure_mesh()
                .x_desc(dl.replace('_', " "))
                .y_desc(label.replace('_', " "))
                .label_style((FONT, 12))
                .axis_desc_style((FONT, 13))
                .draw()
                .map_err(err)?;
            ch.draw_series(LineSeries::new(
                xs.iter().copied().zip(vals.iter().copied()),
                BLUE.stroke_width(2),
            ))
            .map_err(err)?;
            let marks = [
                (c.cuff_separation, RED, "cuff separates"),
                (c.strap_slack, RGBColor(0, 150, 0), "strap slack"),
            ];
            let any_mark = marks
                .iter()
                .any(|(pair, _, _)| pair.iter().any(|x| x.is_some()));
            for (pair, colour, name) in marks {
                let mut first = true;
                for x in pair.iter().flatten() {
                    let xv = x * d;
                    let s = ch
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(xv, lo - pad), (xv, hi + pad)],
                            colour.stroke_width(1),
                        )))
                        .map_err(err)?;
                    if first && row == 0 {
                        s.label(name).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2))
                        });
                        first = false;
                    }
                }
            }
            if row == 0 && any_mark {
                ch.configure_series_labels()
                    .label_font((FONT, 12))
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()
                    .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)?;
    Ok(())
}
