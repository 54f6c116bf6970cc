//! Sampling a simulated cuff map onto a sensor array (`cuff_sensors::sensor_sampling`):
//! the area average is exact (polygon clipping), so a uniform map reads uniform, a ramp reads
//! its centre value, and the force over the footprint is kept; checked against closed forms and
//! against brute-force sub-sampling of the same cell map.

use cuff_geometry::conforming::ConformingSurface;
use cuff_geometry::cuff_grid::{CellGrid, CuffSurface};
use cuff_geometry::limb::{LimbSurface, Station};
use cuff_geometry::math::Vec2;
use cuff_sensors::map_metrics::{self, MetricsSettings};
use cuff_sensors::sensor_sampling::{sample_sequence, CuffMap, SensorFootprint, SensorPlacement};
use cuff_sensors::tekscan::{self, SyntheticOptions, TekscanRecording};
use cuff_sensors::SensorsError;
use proptest::prelude::*;

/// Relative tolerance of results that are exact up to rounding.
const EXACT_REL: f64 = 1e-12;

/// Foam surface 120 mm of arc × 40 mm wide, cells 0.5 mm × 2 mm (`s₀` = −60 mm, `z₀` = −20 mm).
fn grid() -> CellGrid {
    let r = 0.07;
    let s = CuffSurface {
        centre_m: Vec2::new(0.0, 0.0),
        foam_radius_m: r,
        facing_rad: std::f64::consts::PI,
        wrap_rad: 0.12 / r,
        z_centre_m: 0.1,
        width_m: 0.04,
    };
    match s.grid(240, 20) {
        Ok(g) => g,
        Err(e) => panic!("{e}"),
    }
}

fn map(g: &CellGrid, f: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    g.cells.iter().map(|c| f(c.arc_m, c.axial_m)).collect()
}

fn footprint(p: &SensorPlacement, g: &CellGrid) -> SensorFootprint {
    match SensorFootprint::new(p, g) {
        Ok(f) => f,
        Err(e) => panic!("{e}"),
    }
}

fn sample(fp: &SensorFootprint, pressures: &[f64]) -> Vec<Option<f64>> {
    match fp.sample_kpa(pressures) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    }
}

fn nine_by(angle_rad: f64, centre_m: [f64; 2], rows: usize, cols: usize) -> SensorPlacement {
    SensorPlacement {
        centre_m,
        angle_rad,
        rows,
        cols,
        row_spacing_m: 5.08e-3,
        col_spacing_m: 5.08e-3,
    }
}

/// The cell-map pressure (Pa) at a surface point, 0 off the grid.
fn cell_pressure(g: &CellGrid, pressures: &[f64], s: f64, z: f64) -> f64 {
    let s0 = g.cells[0].arc_m - 0.5 * g.d_arc_m;
    let z0 = g.cells[0].axial_m - 0.5 * g.d_axial_m;
    let i = ((s - s0) / g.d_arc_m).floor();
    let j = ((z - z0) / g.d_axial_m).floor();
    if i < 0.0 || j < 0.0 || i >= g.n_arc as f64 || j >= g.n_axial as f64 {
        return 0.0;
    }
    pressures[j as usize * g.n_arc + i as usize]
}

/// Brute force: the mean of the cell map at `n × n` midpoints of sensel `(r, c)` (kPa).
fn subsampled_kpa(
    p: &SensorPlacement,
    g: &CellGrid,
    pressures: &[f64],
    r: usize,
    c: usize,
    n: usize,
) -> f64 {
    let [a, b, _, d] = p.sensel_corners_m(r, c);
    let (ex, ey) = ([b[0] - a[0], b[1] - a[1]], [d[0] - a[0], d[1] - a[1]]);
    let mut sum = 0.0;
    for u in 0..n {
        for v in 0..n {
            let (fu, fv) = ((u as f64 + 0.5) / n as f64, (v as f64 + 0.5) / n as f64);
            let s = a[0] + fu * ex[0] + fv * ey[0];
            let z = a[1] + fu * ex[1] + fv * ey[1];
            sum += cell_pressure(g, pressures, s, z);
        }
    }
    sum / (n * n) as f64 * 1e-3
}

#[test]
fn a_uniform_map_reads_exactly_uniform() {
    let g = grid();
    let p_pa = 12_345.0;
    let pressures = vec![p_pa; g.cells.len()];
    // the 16 × 6 array turned so its 81 mm run along the arc, tilted 0.1 rad off, off-centre:
    // wholly on the foam (z extent ±19.2 mm + 0.5 mm < 20 mm)
    for angle in [
        0.0,
        std::f64::consts::FRAC_PI_2 + 0.1,
        std::f64::consts::FRAC_PI_2,
    ] {
        let (rows, cols) = if angle == 0.0 { (6, 16) } else { (16, 6) };
        let p = nine_by(angle, [0.002, 0.0005], rows, cols);
        let fp = footprint(&p, &g);
        for (k, f) in fp.covered_fractions().iter().enumerate() {
            assert!((f - 1.0).abs() < EXACT_REL, "sensel {k} covered {f}");
        }
        for (k, v) in sample(&fp, &pressures).iter().enumerate() {
            let Some(v) = v else {
                panic!("sensel {k} masked")
            };
            assert!(
                (v - p_pa * 1e-3).abs() < EXACT_REL * p_pa * 1e-3,
                "angle {angle}, sensel {k}: {v} kPa"
            );
        }
    }
}

#[test]
fn a_ramp_aligned_with_the_cells_reads_its_centre_value_exactly() {
    // p = 50 kPa + 200 kPa/m · s + 300 kPa/m · z, sampled at cell centres (the midpoint rule is
    // exact for a linear field over whole cells). Sensel edges on cell boundaries: columns
    // 1.5 mm = 3 cells, rows 4 mm = 2 cells, the sensor's corner on a cell corner.
    let g = grid();
    let f = |s: f64, z: f64| 50e3 + 200e3 * s + 300e3 * z;
    let pressures = map(&g, f);
    let p = SensorPlacement {
        centre_m: [0.0, 0.0],
        angle_rad: 0.0,
        rows: 4,
        cols: 6,
        row_spacing_m: 4e-3,
        col_spacing_m: 1.5e-3,
    };
    let fp = footprint(&p, &g);
    let read = sample(&fp, &pressures);
    for r in 0..p.rows {
        for c in 0..p.cols {
            let [s, z] = p.sensel_centre_m(r, c);
            let expect = f(s, z) * 1e-3;
            let got = read[r * p.cols + c].unwrap_or(f64::NAN);
            assert!(
                (got - expect).abs() < EXACT_REL * expect,
                "({r},{c}): {got} vs {expect}"
            );
        }
    }
}

#[test]
fn a_ramp_under_a_turned_sensor_reads_its_centre_value_to_the_cell_size() {
    // The cell map of a linear field is the field plus a zero-mean sawtooth of amplitude
    // (|a| Δs + |b| Δz)/2 = (100 + 600)/2 Pa; whole cells cancel it, so only the cells cut by a
    // sensel's edge (a band of width ≤ the cell diagonal along its perimeter P) err:
    //   |p_rc − f(centre)| ≤ (|a| Δs + |b| Δz)/2 · 2 P diag / A_s  ≈ 1.1 kPa here.
    // (Seen: 1.2 Pa.) Against brute-force sub-sampling of the same cell map (400 × 400 points
    // per sensel), the exact overlap agrees to 1 Pa in 50 kPa (seen: 0.013 Pa, the sub-sampling's
    // own error: jumps ≤ 600 Pa across a cell edge, misassigned over strips 0.0127 mm wide).
    let g = grid();
    let (a, b) = (200e3, 300e3);
    let f = |s: f64, z: f64| 50e3 + a * s + b * z;
    let pressures = map(&g, f);
    let p = nine_by(0.7, [0.0031, -0.0013], 4, 3);
    let fp = footprint(&p, &g);
    let read = sample(&fp, &pressures);
    let (ds, dz) = (g.d_arc_m, g.d_axial_m);
    let perimeter = 2.0 * (p.row_spacing_m + p.col_spacing_m);
    let area = p.row_spacing_m * p.col_spacing_m;
    let bound_pa = 0.5 * (a * ds + b * dz) * 2.0 * perimeter * ds.hypot(dz) / area;
    let mut worst_centre: f64 = 0.0;
    let mut worst_sub: f64 = 0.0;
    for r in 0..p.rows {
        for c in 0..p.cols {
            let [s, z] = p.sensel_centre_m(r, c);
            let got_pa = read[r * p.cols + c].unwrap_or(f64::NAN) * 1e3;
            worst_centre = worst_centre.max((got_pa - f(s, z)).abs());
            let sub_pa = subsampled_kpa(&p, &g, &pressures, r, c, 400) * 1e3;
            worst_sub = worst_sub.max((got_pa - sub_pa).abs());
        }
    }
    assert!(
        worst_centre <= bound_pa,
        "ramp: worst {worst_centre} Pa > bound {bound_pa} Pa"
    );
    assert!(worst_sub < 1.0, "vs sub-sampling: worst {worst_sub} Pa");
}

#[test]
fn the_force_over_the_footprint_is_kept() {
    // A sensor (200 × 160 mm, turned 0.4 rad) that holds the whole 120 × 40 mm foam surface:
    // Σ p_rc A_s equals the map's total force Σ p_i A_i; the sensels off the foam are masked.
    let g = grid();
    let bump = |s: f64, z: f64| {
        30e3 * (-((s - 0.01) / 0.015).powi(2) - ((z + 0.004) / 0.01).powi(2)).exp()
            + 500.0 * s.abs() / 0.06
    };
    let pressures = map(&g, bump);
    let total: f64 = g
        .cells
        .iter()
        .zip(&pressures)
        .map(|(c, p)| p * c.area_m2)
        .sum();
    let p = SensorPlacement {
        centre_m: [0.0, 0.0],
        angle_rad: 0.4,
        rows: 16,
        cols: 20,
        row_spacing_m: 0.01,
        col_spacing_m: 0.01,
    };
    let fp = footprint(&p, &g);
    let read = sample(&fp, &pressures);
    let a_s = p.row_spacing_m * p.col_spacing_m;
    let sensed: f64 = read.iter().flatten().map(|kpa| kpa * 1e3 * a_s).sum();
    assert!(
        (sensed - total).abs() < EXACT_REL * total,
        "sensed {sensed} N vs map {total} N"
    );
    let masked = read.iter().filter(|v| v.is_none()).count();
    assert!(masked > 0 && masked < read.len(), "{masked} masked");
    // corner sensel (0, 0) sits at about (−58, −106) mm: off the foam; the centre ones on it
    assert!(read[0].is_none());
    assert!(read[8 * p.cols + 10].is_some());

    // A 16 × 6 array hanging over the arc's end (s = 60 mm): its force equals the brute-force
    // sub-sampled force over its footprint (64 × 64 points per sensel) to 1e-4 (seen: 4e-6).
    let p = nine_by(0.3, [0.05, 0.0], 6, 16);
    let fp = footprint(&p, &g);
    let read = sample(&fp, &pressures);
    let exact: f64 = read.iter().flatten().sum();
    let mut brute = 0.0;
    for r in 0..p.rows {
        for c in 0..p.cols {
            brute += subsampled_kpa(&p, &g, &pressures, r, c, 64);
        }
    }
    assert!(
        (exact - brute).abs() < 1e-4 * brute,
        "exact {exact} vs sub-sampled {brute}"
    );
}

/// A conforming shell's grid on a tapered elliptic shank (semi-axes 55 × 40 mm to 45 × 35 mm
/// over the 50 mm cuff, facing posterior, 2 rad of wrap): its cells are equal in angle, so
/// along the arc they are unequal and differ from row to row.
fn conforming_grid() -> CellGrid {
    let st = |z_m, a_m, b_m| Station { z_m, a_m, b_m };
    let limb = LimbSurface::new(0.4, vec![st(0.175, 0.055, 0.040), st(0.225, 0.045, 0.035)]);
    let surface = ConformingSurface {
        limb: limb.expect("limb"),
        standoff_m: 0.0,
        reliefs: Vec::new(),
        rectification: Default::default(),
        facing_rad: std::f64::consts::PI * 0.8,
        wrap_rad: 2.0,
        z_centre_m: 0.2,
        width_m: 0.05,
    };
    surface.grid(120, 10).expect("grid")
}

/// The cell-map pressure (Pa) at a surface point of a grid with unequal cells along the arc:
/// the cell of the point's row between whose edges (the grid's `arc_edges_m`) it lies, 0 off
/// the grid.
fn edge_cell_pressure(g: &CellGrid, pressures: &[f64], s: f64, z: f64) -> f64 {
    let z0 = g.cells[0].axial_m - 0.5 * g.d_axial_m;
    let j = ((z - z0) / g.d_axial_m).floor();
    if j < 0.0 || j >= g.n_axial as f64 {
        return 0.0;
    }
    let j = j as usize;
    let edges = &g.arc_edges_m[j * (g.n_arc + 1)..(j + 1) * (g.n_arc + 1)];
    edges
        .windows(2)
        .position(|e| e[0] <= s && s < e[1])
        .map_or(0.0, |i| pressures[j * g.n_arc + i])
}

#[test]
fn a_conforming_grid_with_unequal_cells_is_sampled_exactly() {
    let g = conforming_grid();
    let widths: Vec<f64> = g.arc_edges_m[..=g.n_arc]
        .windows(2)
        .map(|e| e[1] - e[0])
        .collect();
    let (wmin, wmax) = widths
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(a, b), &w| (a.min(w), b.max(w)));
    assert!(
        wmax / wmin > 1.1,
        "cells unequal along the arc: {wmin} .. {wmax} m"
    );
    // uniform: exactly uniform on a 16 × 6 array wholly on the foam, turned a little
    let uniform = vec![12_345.0; g.cells.len()];
    let p = nine_by(0.05, [0.004, 0.001], 6, 16);
    let fp = footprint(&p, &g);
    for (k, v) in sample(&fp, &uniform).iter().enumerate() {
        let v = v.unwrap_or_else(|| panic!("sensel {k} masked"));
        assert!(
            (v - 12.345).abs() < EXACT_REL * 12.345,
            "sensel {k}: {v} kPa"
        );
    }
    // a bump, under an array hanging over the arc's end: each sensel equals the brute-force
    // sub-sampling of its footprint on the grid's own cell edges (48 × 48 points) to 2 % of the peak, and the
    // total to 1e-3 (the sub-sampling's own error)
    let bump = |s: f64, z: f64| {
        30e3 * (-((s - 0.03) / 0.02).powi(2) - ((z + 0.004) / 0.015).powi(2)).exp() + 2e3
    };
    let pressures = map(&g, bump);
    let p = nine_by(0.3, [0.06, 0.0], 6, 16);
    let read = sample(&footprint(&p, &g), &pressures);
    assert!(read.iter().any(Option::is_none) && read.iter().any(Option::is_some));
    let (mut exact, mut brute) = (0.0, 0.0);
    for r in 0..p.rows {
        for c in 0..p.cols {
            let [a, b, _, d] = p.sensel_corners_m(r, c);
            let (ex, ey) = ([b[0] - a[0], b[1] - a[1]], [d[0] - a[0], d[1] - a[1]]);
            let n = 48;
            let mut sum = 0.0;
            for u in 0..n {
                for v in 0..n {
                    let (fu, fv) = ((u as f64 + 0.5) / n as f64, (v as f64 + 0.5) / n as f64);
                    let (s, z) = (
                        a[0] + fu * ex[0] + fv * ey[0],
                        a[1] + fu * ex[1] + fv * ey[1],
                    );
                    sum += edge_cell_pressure(&g, &pressures, s, z);
                }
            }
            let sub = sum / (n * n) as f64 * 1e-3;
            let got = read[r * p.cols + c].unwrap_or(0.0);
            assert!(
                (got - sub).abs() < 0.02 * 32.0,
                "sensel ({r}, {c}): {got} vs {sub} kPa"
            );
            exact += got;
            brute += sub;
        }
    }
    assert!(
        (exact - brute).abs() < 1e-3 * brute,
        "exact {exact} vs sub-sampled {brute}"
    );
}

#[test]
fn a_sensel_half_off_the_foam_reads_half_and_one_wholly_off_is_rejected() {
    let g = grid();
    let pressures = vec![8_000.0; g.cells.len()];
    let one = |arc_m: f64| SensorPlacement {
        centre_m: [arc_m, 0.0],
        angle_rad: 0.0,
        rows: 1,
        cols: 1,
        row_spacing_m: 4e-3,
        col_spacing_m: 4e-3,
    };
    // the foam ends at s = 60 mm
    let fp = footprint(&one(0.06), &g);
    assert!((fp.covered_fractions()[0] - 0.5).abs() < EXACT_REL);
    let v = sample(&fp, &pressures)[0].unwrap_or(f64::NAN);
    assert!((v - 4.0).abs() < EXACT_REL * 4.0, "{v}");
    match SensorFootprint::new(&one(0.07), &g) {
        Err(SensorsError::OffSurface { arc_mm, .. }) => assert!((arc_mm - 70.0).abs() < 1e-9),
        other => panic!("expected OffSurface, got {other:?}"),
    }
    // a two-sensel array with one sensel off the foam: that one is masked
    let p = SensorPlacement {
        cols: 2,
        centre_m: [0.06, 0.0],
        ..one(0.0)
    };
    let fp = footprint(&p, &g);
    assert_eq!(fp.masked(), vec![false, true]);
    let v = sample(&fp, &pressures);
    assert!(v[1].is_none() && (v[0].unwrap_or(f64::NAN) - 8.0).abs() < EXACT_REL * 8.0);
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let g = grid();
    let p = nine_by(0.0, [0.0, 0.0], 6, 16);
    let fp = footprint(&p, &g);
    assert!(matches!(
        fp.sample_kpa(&[1.0; 3]),
        Err(SensorsError::PressureCount { found: 3, .. })
    ));
    let mut nan = vec![1.0; g.cells.len()];
    nan[17] = f64::NAN;
    assert!(matches!(
        fp.sample_kpa(&nan),
        Err(SensorsError::BadPressure { cell: 17, .. })
    ));
    let empty = SensorPlacement { rows: 0, ..p };
    assert!(matches!(
        SensorFootprint::new(&empty, &g),
        Err(SensorsError::EmptySensor { .. })
    ));
    let turned = SensorPlacement {
        angle_rad: f64::INFINITY,
        ..p
    };
    assert!(matches!(
        SensorFootprint::new(&turned, &g),
        Err(SensorsError::BadPlacement { .. })
    ));
    // a cell off its row's axial centre, and centres that turn back along a row
    let mut bent = g.clone();
    if let Some(last) = bent.cells.last_mut() {
        last.axial_m += 1e-3;
    }
    let mut folded = g.clone();
    folded.cells[g.n_arc - 1].arc_m = folded.cells[g.n_arc - 3].arc_m;
    for bad in [bent, folded] {
        assert!(matches!(
            SensorFootprint::new(&p, &bad),
            Err(SensorsError::IrregularGrid { .. })
        ));
    }
    let mut short = g.clone();
    short.cells.pop();
    assert!(matches!(
        SensorFootprint::new(&p, &short),
        Err(SensorsError::GridSize { .. })
    ));
    assert!(matches!(
        sample_sequence(&p, &[]),
        Err(SensorsError::NoMaps)
    ));
}

#[test]
fn a_sequence_gives_the_thesis_metrics_and_survives_a_tekscan_round_trip() {
    let g = grid();
    let uniform = vec![10_000.0; g.cells.len()];
    // contact on a strip |s| < 10 mm only
    let strip = map(&g, |s, _| if s.abs() < 0.01 { 20_000.0 } else { 0.0 });
    let p = nine_by(std::f64::consts::FRAC_PI_2, [0.0, 0.0], 16, 6);
    let seq = match sample_sequence(
        &p,
        &[
            CuffMap {
                grid: &g,
                pressures_pa: &uniform,
            },
            CuffMap {
                grid: &g,
                pressures_pa: &strip,
            },
        ],
    ) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let sg = seq.grid();
    assert_eq!((sg.rows, sg.cols, seq.frames().len()), (16, 6, 2));
    assert!((sg.row_spacing_mm - 5.08).abs() < 1e-12 && (sg.col_spacing_mm - 5.08).abs() < 1e-12);
    assert!((sg.sensel_area_mm2.unwrap_or(f64::NAN) - 5.08 * 5.08).abs() < 1e-9);
    let report = match map_metrics::compute(&seq, &MetricsSettings::default()) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    // frame 1: all 96 sensels at 10 kPa. Frame 2: rows run along −arc at 90°; the strip
    // |s| < 10 mm covers sensel rows 6..=9 (centres at s = ±2.54, ±7.62 mm; rows 5 and 10 span
    // 10.16..15.24 mm, outside), rows 6 and 9 only partly: [5.08, 10.16] ∩ [−10, 10] = 4.92 mm
    // of 5.08 mm. So 4 rows × 6 active, reading 20 kPa (rows 7, 8) and 20 · 4.92/5.08 kPa.
    assert_eq!(report.series[0].active_sensels, 96);
    assert_eq!(report.series[1].active_sensels, 24);
    let edge = 20.0 * 4.92 / 5.08;
    let mean2 = (12.0 * 20.0 + 12.0 * edge) / 24.0;
    let m = &report.metrics;
    assert!((m.mean_active_pressure_kpa - 0.5 * (10.0 + mean2)).abs() < 1e-9);
    assert!((m.peak_pressure_kpa - 20.0).abs() < 1e-9);
    assert!((m.mean_active_fraction - 0.5 * (1.0 + 0.25)).abs() < 1e-12);
    // write → read: the recording reads back bit for bit
    let rec = match TekscanRecording::from_sequence(&seq, &SyntheticOptions::default()) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let text = tekscan::write(&rec);
    let back = match tekscan::parse(&text).and_then(|r| r.to_sequence()) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(back.frames(), seq.frames());
    match map_metrics::compute(&back, &MetricsSettings::default()) {
        Ok(r) => assert_eq!(r.metrics, report.metrics),
        Err(e) => panic!("{e}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any turn, centre and pitch: every sensel wholly on the foam reads a uniform map exactly,
    /// covered fractions lie in [0, 1], and the sensed force is the uniform pressure times the
    /// covered area, never more than the map's total.
    #[test]
    fn uniform_maps_read_uniform_under_any_placement(
        angle in 0.0f64..std::f64::consts::TAU,
        s in -0.07f64..0.07,
        z in -0.025f64..0.025,
        pitch_r in 0.5e-3f64..12e-3,
        pitch_c in 0.5e-3f64..12e-3,
        rows in 1usize..9,
        cols in 1usize..9,
    ) {
        let g = grid();
        let p_pa = 7_000.0;
        let pressures = vec![p_pa; g.cells.len()];
        let p = SensorPlacement {
            centre_m: [s, z],
            angle_rad: angle,
            rows,
            cols,
            row_spacing_m: pitch_r,
            col_spacing_m: pitch_c,
        };
        let fp = match SensorFootprint::new(&p, &g) {
            Ok(f) => f,
            Err(SensorsError::OffSurface { .. }) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        let read = sample(&fp, &pressures);
        let a_s = pitch_r * pitch_c;
        let mut sensed = 0.0;
        let mut covered = 0.0;
        for (v, f) in read.iter().zip(fp.covered_fractions()) {
            prop_assert!(*f >= 0.0 && *f <= 1.0 + 1e-12, "covered {}", f);
            if let Some(v) = v {
                if (f - 1.0).abs() < 1e-12 {
                    prop_assert!((v - 7.0).abs() < 1e-9 * 7.0, "interior reads {}", v);
                }
                sensed += v * 1e3 * a_s;
                covered += f * a_s;
            }
        }
        prop_assert!((sensed - p_pa * covered).abs() < 1e-9 * p_pa * covered.max(a_s));
        prop_assert!(sensed <= p_pa * 0.12 * 0.04 * (1.0 + 1e-9));
    }
}
