//! Tekscan reader/writer and the thesis' pressure-map metrics (issue 6).
//!
//! - metrics on small hand-made frames, answers worked out by hand in the comments;
//! - write → read round trips of synthetic recordings;
//! - each malformed-file defect alone gives its documented error, with its line number;
//! - the sample file `designs/sample-9811e.asf` reads;
//! - properties: metrics invariant to mirroring rows/columns, round trip exact, no panic on
//!   any truncation of a file.

use cuff_sensors::map_metrics::{
    self, MetricsSettings, PressureFrame, PressureSequence, SensorGrid,
};
use cuff_sensors::tekscan::{self, PressureUnit, ReadWarning, SyntheticOptions, TekscanRecording};
use cuff_sensors::SensorsError;
use proptest::prelude::*;

/// Tolerance for sums of a handful of O(10–100) values.
const TOL: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOL * (1.0 + b.abs())
}

macro_rules! assert_close {
    ($a:expr, $b:expr) => {{
        let (a, b): (f64, f64) = ($a, $b);
        assert!(close(a, b), "{} = {a}, expected {b}", stringify!($a));
    }};
}

/// A 2 × 3 recording, 4 frames (line numbers on the right, 1-based).
///
/// Grid: row spacing 2 mm, column spacing 0.1 cm = 1 mm, sensel area 4 mm². Sensel centres:
/// x = (c + ½)·1 = 0.5, 1.5, 2.5 mm; y = (r + ½)·2 = 1, 3 mm. Sensel (1, 0) is masked (`B`),
/// so N = 5 unmasked sensels in every frame.
fn base_lines() -> Vec<String> {
    [
        "DATA_TYPE MOVIE",        // 1
        "SENSOR_TYPE 9811E",      // 2
        "ROWS 2",                 // 3
        "COLS 3",                 // 4
        "ROW_SPACING 2 mm",       // 5
        "COL_SPACING 0.1 cm",     // 6
        "SENSEL_AREA 4 mm2",      // 7
        "SECONDS_PER_FRAME 0.01", // 8
        "START_FRAME 1",          // 9
        "END_FRAME 4",            // 10
        "UNITS kPa",              // 11
        "ASCII_DATA @@",          // 12
        "Frame 1",                // 13
        "10,0,20",                // 14
        "B,30,0",                 // 15
        "",                       // 16
        "Frame 2",                // 17
        "0,0,0",                  // 18
        "B,0,0",                  // 19
        "",                       // 20
        "Frame 3",                // 21
        "0,40,0",                 // 22
        "B,0,0",                  // 23
        "",                       // 24
        "Frame 4",                // 25
        "5,5,0",                  // 26
        "B,5,5",                  // 27
        "",                       // 28
        "@@",                     // 29
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect()
}

fn join(lines: &[String]) -> String {
    let mut s = lines.join("\n");
    s.push('\n');
    s
}

fn read_ok(text: &str) -> TekscanRecording {
    match tekscan::parse(text) {
        Ok(r) => r,
        Err(e) => panic!("valid file rejected: {e}"),
    }
}

fn read_err(text: &str) -> SensorsError {
    match tekscan::parse(text) {
        Ok(r) => panic!("defective file accepted: {:?}", r.header()),
        Err(e) => e,
    }
}

fn metrics_of(rec: &TekscanRecording, threshold_kpa: f64) -> map_metrics::MapReport {
    let seq = match rec.to_sequence() {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let settings = MetricsSettings {
        active_threshold_kpa: threshold_kpa,
    };
    match map_metrics::compute(&seq, &settings) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Metrics by hand

#[test]
fn hand_frames_default_threshold() {
    let rec = read_ok(&join(&base_lines()));
    assert!(rec.warnings().is_empty(), "{:?}", rec.warnings());
    let r = metrics_of(&rec, 0.0);
    let m = &r.metrics;
    // Frame 1: active 10, 20, 30 (n = 3, fraction 3/5 = 0.6); mean 20;
    //   var = ((10−20)² + 0 + (30−20)²) / (3 − 1) = 100;
    //   CoP x = (10·0.5 + 20·2.5 + 30·1.5) / 60 = 100/60 = 5/3,
    //   CoP y = (10·1 + 20·1 + 30·3) / 60 = 120/60 = 2; force = 60 kPa · 4 mm² = 0.24 N.
    // Frame 2: no active sensel → not a contact frame; fraction 0 in the series.
    // Frame 3: active 40 alone (fraction 1/5 = 0.2); mean 40; var 0 (one value);
    //   CoP (1.5, 1).
    // Frame 4: active 5, 5, 5, 5 (fraction 4/5 = 0.8); mean 5; var 0;
    //   CoP x = (0.5 + 1.5 + 1.5 + 2.5)/4 = 1.5, y = (1 + 1 + 3 + 3)/4 = 2.
    assert_eq!(m.frames, 4);
    assert_eq!(r.contact_frames, 3);
    // mean active pressure = (20 + 40 + 5)/3 = 65/3
    assert_close!(m.mean_active_pressure_kpa, 65.0 / 3.0);
    // pressure variance = (100 + 0 + 0)/3
    assert_close!(m.pressure_variance_kpa2, 100.0 / 3.0);
    // mean fraction = (0.6 + 0.2 + 0.8)/3 = 8/15
    assert_close!(m.mean_active_fraction, 8.0 / 15.0);
    // deviations from 8/15: 1/15, −5/15, 4/15 → (1 + 25 + 16)/225 / 2 = 21/225 = 7/75
    assert_close!(m.active_fraction_variance, 7.0 / 75.0);
    // CoP x: 5/3, 3/2, 3/2, mean 14/9; deviations 1/9, −1/18, −1/18
    //   → (4 + 1 + 1)/324 / 2 = 1/108
    assert_close!(m.cop_variance_mm2[0], 1.0 / 108.0);
    // CoP y: 2, 1, 2, mean 5/3; deviations 1/3, −2/3, 1/3 → (1 + 4 + 1)/9 / 2 = 1/3
    assert_close!(m.cop_variance_mm2[1], 1.0 / 3.0);
    // pooled active readings 5,5,5,5,10,20,30,40 (n = 8): peak 40;
    // prctile rank 8·0.95 + ½ = 8.1 ≥ n → the largest, 40
    assert_close!(m.peak_pressure_kpa, 40.0);
    assert_close!(m.p95_pressure_kpa, 40.0);

    let s = &r.series;
    assert_eq!(s.len(), 4);
    assert_eq!(
        s.iter().map(|f| f.active_sensels).collect::<Vec<_>>(),
        [3, 0, 1, 4]
    );
    assert_close!(s[0].active_fraction, 0.6);
    assert_close!(s[1].active_fraction, 0.0);
    assert!(s[1].cop_mm.is_none() && s[1].total_force_n.is_none());
    let Some(cop) = s[0].cop_mm else {
        panic!("frame 1 has contact")
    };
    assert_close!(cop[0], 5.0 / 3.0);
    assert_close!(cop[1], 2.0);
    let Some(force) = s[0].total_force_n else {
        panic!("sensel area is known")
    };
    assert_close!(force, 0.24);
    // times: (N − START_FRAME) · 0.01 s
    let times: Vec<f64> = s.iter().map(|f| f.time_s.unwrap_or(f64::NAN)).collect();
    for (t, want) in times.iter().zip([0.0, 0.01, 0.02, 0.03]) {
        assert_close!(*t, want);
    }
}

#[test]
fn hand_frames_threshold_10_kpa() {
    let rec = read_ok(&join(&base_lines()));
    let r = metrics_of(&rec, 10.0);
    let m = &r.metrics;
    // Active means p > 10 (strict): frame 1 keeps 20, 30 (10 drops out): n = 2, fraction 0.4,
    //   mean 25, var ((−5)² + 5²)/1 = 50, CoP x = (20·2.5 + 30·1.5)/50 = 1.9,
    //   y = (20·1 + 30·3)/50 = 2.2.
    // Frame 3 keeps 40: fraction 0.2, mean 40, var 0, CoP (1.5, 1). Frames 2, 4: no contact.
    assert_eq!(r.contact_frames, 2);
    assert_close!(m.mean_active_pressure_kpa, (25.0 + 40.0) / 2.0);
    assert_close!(m.pressure_variance_kpa2, (50.0 + 0.0) / 2.0);
    assert_close!(m.mean_active_fraction, (0.4 + 0.2) / 2.0);
    // (0.1² + 0.1²)/(2 − 1) = 0.02
    assert_close!(m.active_fraction_variance, 0.02);
    // x: (1.9 − 1.7)² · 2 / 1 = 0.08;  y: (2.2 − 1.6)² · 2 / 1 = 0.72
    assert_close!(m.cop_variance_mm2[0], 0.08);
    assert_close!(m.cop_variance_mm2[1], 0.72);
    // pooled 20, 30, 40: rank 3·0.95 + ½ = 3.35 ≥ 3 → 40
    assert_close!(m.peak_pressure_kpa, 40.0);
    assert_close!(m.p95_pressure_kpa, 40.0);
}

fn grid(rows: usize, cols: usize) -> SensorGrid {
    SensorGrid {
        rows,
        cols,
        row_spacing_mm: 1.0,
        col_spacing_mm: 1.0,
        sensel_area_mm2: None,
    }
}

fn sequence(g: SensorGrid, frames: Vec<Vec<Option<f64>>>) -> PressureSequence {
    let frames = frames
        .into_iter()
        .map(|values_kpa| PressureFrame {
            time_s: None,
            values_kpa,
        })
        .collect();
    match PressureSequence::new(g, frames) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn percentile_interpolates_and_single_frame_variances_are_zero() {
    // One 4 × 5 frame holding 1, 2, …, 20.
    // mean 10.5; sample variance of 1..n is n(n+1)/12 = 20·21/12 = 35;
    // p95: rank 20·0.95 + ½ = 19.5 → halfway between 19 and 20 = 19.5; peak 20.
    // One contact frame → every variance over time is 0 (MATLAB var of a scalar).
    let values: Vec<Option<f64>> = (1..=20).map(|v| Some(f64::from(v))).collect();
    let seq = sequence(grid(4, 5), vec![values]);
    let r = match map_metrics::compute(&seq, &MetricsSettings::default()) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let m = &r.metrics;
    assert_close!(m.mean_active_pressure_kpa, 10.5);
    assert_close!(m.pressure_variance_kpa2, 35.0);
    assert_close!(m.mean_active_fraction, 1.0);
    assert_close!(m.active_fraction_variance, 0.0);
    assert_close!(m.cop_variance_mm2[0], 0.0);
    assert_close!(m.cop_variance_mm2[1], 0.0);
    assert_close!(m.peak_pressure_kpa, 20.0);
    assert_close!(m.p95_pressure_kpa, 19.5);
}

#[test]
fn no_contact_anywhere_is_an_error_not_nan() {
    let seq = sequence(
        grid(1, 2),
        vec![vec![Some(0.0), None], vec![Some(0.0), Some(0.0)]],
    );
    assert_eq!(
        map_metrics::compute(&seq, &MetricsSettings::default()),
        Err(SensorsError::NoActiveSensel {
            frames: 2,
            threshold_kpa: 0.0
        })
    );
}

#[test]
fn sequence_rejects_nan_negative_and_wrong_size() {
    let g = grid(1, 2);
    let frame = |v: Vec<Option<f64>>| PressureFrame {
        time_s: None,
        values_kpa: v,
    };
    assert!(matches!(
        PressureSequence::new(g, vec![frame(vec![Some(f64::NAN), Some(1.0)])]),
        Err(SensorsError::BadReading {
            frame: 0,
            row: 0,
            col: 0,
            ..
        })
    ));
    assert!(matches!(
        PressureSequence::new(g, vec![frame(vec![Some(1.0), Some(-1.0)])]),
        Err(SensorsError::BadReading { col: 1, .. })
    ));
    assert!(matches!(
        PressureSequence::new(g, vec![frame(vec![Some(1.0)])]),
        Err(SensorsError::FrameSize {
            expected: 2,
            found: 1,
            ..
        })
    ));
    assert!(matches!(
        PressureSequence::new(g, vec![frame(vec![None, None])]),
        Err(SensorsError::AllMasked { frame: 0 })
    ));
    let bad_threshold = MetricsSettings {
        active_threshold_kpa: -1.0,
    };
    let seq = sequence(g, vec![vec![Some(1.0), Some(2.0)]]);
    assert!(matches!(
        map_metrics::compute(&seq, &bad_threshold),
        Err(SensorsError::BadThreshold { .. })
    ));
}

#[test]
fn json_keys_are_the_issue_6_names() {
    let rec = read_ok(&join(&base_lines()));
    let r = metrics_of(&rec, 0.0);
    let v = match serde_json::to_value(&r.metrics) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    let Some(obj) = v.as_object() else {
        panic!("metrics serialise to an object")
    };
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "active_fraction_variance",
            "cop_variance_mm2",
            "frames",
            "mean_active_fraction",
            "mean_active_pressure_kpa",
            "p95_pressure_kpa",
            "peak_pressure_kpa",
            "pressure_variance_kpa2",
        ]
    );
    assert_eq!(obj["cop_variance_mm2"].as_array().map(Vec::len), Some(2));
}

// ---------------------------------------------------------------------------------------------
// Header parsing and units

#[test]
fn header_units_normalise() {
    let mut l = base_lines();
    l[4] = "ROW_SPACING 0.2 milimeters".into();
    l[5] = "COL_SPACING 0.508 cm".into();
    l[6] = "SENSEL_AREA 1.2e-05".into(); // bare m² → 12 mm²
    l[10] = "UNITS MPa".into();
    let rec = read_ok(&join(&l));
    let h = rec.header();
    assert_close!(h.row_spacing_mm, 0.2);
    assert_close!(h.col_spacing_mm, 5.08);
    assert_close!(h.sensel_area_mm2.unwrap_or(f64::NAN), 12.0);
    assert_eq!(h.units, PressureUnit::MPa);
    // 10 MPa = 10 000 kPa
    assert_close!(rec.frames()[0].values[0].unwrap_or(f64::NAN), 10_000.0);
    assert_eq!(rec.frames()[0].values[3], None);
    assert_eq!(h.other_value("SENSOR_TYPE"), Some("9811E"));

    for (unit, kpa) in [
        ("psi", 10.0 * 6.894_757_293_168_361),
        ("mmHg", 10.0 * 0.133_322_387_415),
        ("mbar", 1.0),
        ("kPa", 10.0),
    ] {
        l[10] = format!("UNITS {unit}");
        let rec = read_ok(&join(&l));
        assert_close!(rec.frames()[0].values[0].unwrap_or(f64::NAN), kpa);
    }
    l[6] = "SENSEL_AREA 0.258 cm2".into();
    assert_close!(
        read_ok(&join(&l))
            .header()
            .sensel_area_mm2
            .unwrap_or(f64::NAN),
        25.8
    );
}

#[test]
fn raw_counts_stay_raw_and_are_flagged() {
    let mut l = base_lines();
    l[10] = "UNITS raw".into();
    let rec = read_ok(&join(&l));
    assert!(!rec.is_calibrated());
    assert_eq!(rec.frames()[0].values[0], Some(10.0));
    assert!(matches!(
        rec.to_sequence(),
        Err(SensorsError::Uncalibrated { .. })
    ));
    assert!(rec.to_sequence_any_unit().is_ok());
    // UNITS missing altogether: raw as well.
    l.remove(10);
    assert!(!read_ok(&join(&l)).is_calibrated());
}

#[test]
fn optional_keys_may_be_missing() {
    // Only ROWS, COLS and the spacings are required.
    let l: Vec<String> = base_lines()
        .into_iter()
        .filter(|s| {
            ![
                "SENSEL_AREA",
                "SECONDS_PER_FRAME",
                "START_FRAME",
                "END_FRAME",
                "DATA_TYPE",
                "SENSOR",
            ]
            .iter()
            .any(|k| s.starts_with(k))
        })
        .collect();
    let rec = read_ok(&join(&l));
    let h = rec.header();
    assert_eq!(
        (h.sensel_area_mm2, h.seconds_per_frame, h.start_frame),
        (None, None, None)
    );
    assert_eq!(rec.frames()[0].time_s, None);
    let r = metrics_of(&rec, 0.0);
    assert_eq!(r.series[0].total_force_n, None);
    assert!(rec.warnings().is_empty());
}

#[test]
fn csv_frame_line_gives_time_and_keeps_fields() {
    let mut l = base_lines();
    l[12] = "Frame 1,0.50000,sec,12:00:00.500,x,y,Raw Sum=65,".into();
    let rec = read_ok(&join(&l));
    let f = &rec.frames()[0];
    assert_eq!(f.number, 1);
    assert_eq!(f.time_s, Some(0.5));
    assert_eq!(f.extra_fields.len(), 6);
    assert_eq!(f.extra_fields[5], "Raw Sum=65");
    // The other frames fall back on SECONDS_PER_FRAME.
    assert_close!(rec.frames()[1].time_s.unwrap_or(f64::NAN), 0.01);
}

#[test]
fn csv_header_and_row_padding() {
    let mut l = base_lines();
    l[2] = "ROWS,2,,,".into();
    l[13] = "10,0,20,".into();
    let rec = read_ok(&join(&l));
    assert_eq!(rec.header().rows, 2);
    assert_eq!(rec.frames()[0].values[2], Some(20.0));
}

#[test]
fn crlf_is_accepted() {
    let lf = join(&base_lines());
    let crlf = lf.replace('\n', "\r\n");
    assert_eq!(read_ok(&crlf), read_ok(&lf));
}

// ---------------------------------------------------------------------------------------------
// Malformed files: each defect alone

#[test]
fn missing_rows() {
    let mut l = base_lines();
    l.remove(2); // ASCII_DATA moves to line 11
    let e = read_err(&join(&l));
    assert_eq!(
        e,
        SensorsError::MissingKey {
            line: 11,
            key: "ROWS"
        }
    );
    assert!(e.to_string().contains("line 11") && e.to_string().contains("ROWS"));
}

#[test]
fn bad_number_on_line_22() {
    let mut l = base_lines();
    l[21] = "0,4x0,0".into();
    let e = read_err(&join(&l));
    assert!(
        matches!(
            &e,
            SensorsError::BadValue { line: 22, column: 2, frame: 3, text, .. } if text == "4x0"
        ),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("line 22, column 2"));
}

#[test]
fn nan_and_negative_values_are_bad_values() {
    let mut l = base_lines();
    l[13] = "10,NaN,20".into();
    assert!(matches!(
        read_err(&join(&l)),
        SensorsError::BadValue {
            line: 14,
            column: 2,
            reason: "not finite",
            ..
        }
    ));
    l[13] = "10,0,-2".into();
    assert!(matches!(
        read_err(&join(&l)),
        SensorsError::BadValue {
            line: 14,
            column: 3,
            reason: "negative",
            ..
        }
    ));
}

#[test]
fn wrong_column_count() {
    let mut l = base_lines();
    l[25] = "5,5".into();
    assert_eq!(
        read_err(&join(&l)),
        SensorsError::WrongColumnCount {
            line: 26,
            frame: 4,
            expected: 3,
            found: 2
        }
    );
}

#[test]
fn truncated_frame_at_end_of_file() {
    // Cut after the first row of frame 4 (line 26): the missing row would be line 27.
    let l = &base_lines()[..26];
    assert_eq!(
        read_err(&join(l)),
        SensorsError::TruncatedFrame {
            line: 27,
            frame_line: 25,
            frame: 4,
            expected: 2,
            found: 1
        }
    );
}

#[test]
fn blank_frame_block() {
    // Frame 2 has no rows at all: a blank line where its first row should be.
    let mut l = base_lines();
    l.drain(17..19); // remove lines 18, 19
    assert_eq!(
        read_err(&join(&l)),
        SensorsError::TruncatedFrame {
            line: 18,
            frame_line: 17,
            frame: 2,
            expected: 2,
            found: 0
        }
    );
}

#[test]
fn extra_row_in_a_frame() {
    let mut l = base_lines();
    l.insert(15, "1,1,1".into()); // a third row in frame 1, line 16
    assert!(matches!(
        read_err(&join(&l)),
        SensorsError::UnexpectedLine { line: 16, .. }
    ));
}

#[test]
fn missing_ascii_data() {
    let l: Vec<String> = base_lines()
        .into_iter()
        .filter(|s| s != "ASCII_DATA @@")
        .collect();
    // 28 lines remain; the reader reaches the end of the file looking for the marker.
    assert_eq!(
        read_err(&join(&l)),
        SensorsError::MissingAsciiData { line: 28 }
    );
}

#[test]
fn missing_closing_marker_with_complete_frames_is_a_warning() {
    let l = &base_lines()[..28]; // lines 1–28, no `@@`
    let rec = read_ok(&join(l));
    assert_eq!(rec.frames().len(), 4);
    assert_eq!(rec.warnings(), [ReadWarning::MissingEndMarker { line: 28 }]);
}

#[test]
fn missing_closing_marker_with_frames_missing_is_truncation() {
    let l = &base_lines()[..24]; // frames 1–3 of the promised 4, no `@@`
    assert_eq!(
        read_err(&join(l)),
        SensorsError::Truncated {
            line: 24,
            expected: 4,
            found: 3
        }
    );
}

#[test]
fn frame_count_mismatch_with_marker_is_a_warning() {
    let mut l = base_lines();
    l[9] = "END_FRAME 5".into();
    let rec = read_ok(&join(&l));
    assert_eq!(
        rec.warnings(),
        [ReadWarning::FrameCountMismatch {
            line: 29,
            expected: 5,
            found: 4
        }]
    );
}

#[test]
fn unknown_pressure_unit() {
    let mut l = base_lines();
    l[10] = "UNITS bananas".into();
    let e = read_err(&join(&l));
    assert!(
        matches!(&e, SensorsError::UnknownUnit { line: 11, key, unit, .. } if key == "UNITS" && unit == "bananas"),
        "{e:?}"
    );
}

#[test]
fn spacing_without_unit() {
    let mut l = base_lines();
    l[4] = "ROW_SPACING 2".into();
    assert_eq!(
        read_err(&join(&l)),
        SensorsError::MissingUnit {
            line: 5,
            key: "ROW_SPACING".into()
        }
    );
}

#[test]
fn bad_header_value_and_duplicate_key() {
    let mut l = base_lines();
    l[3] = "COLS three".into();
    assert!(matches!(
        read_err(&join(&l)),
        SensorsError::BadHeaderValue { line: 4, ref key, .. } if key == "COLS"
    ));
    let mut l = base_lines();
    l.insert(4, "ROWS 2".into());
    assert!(matches!(
        read_err(&join(&l)),
        SensorsError::DuplicateKey { line: 5, first_line: 3, ref key } if key == "ROWS"
    ));
}

#[test]
fn data_section_without_frames() {
    let l: Vec<String> = base_lines()[..12]
        .iter()
        .cloned()
        .chain(["@@".to_owned()])
        .collect();
    assert_eq!(read_err(&join(&l)), SensorsError::NoFrameBlock { line: 13 });
}

// ---------------------------------------------------------------------------------------------
// Round trips

fn synthetic(rows: usize, cols: usize, frames: usize) -> PressureSequence {
    let g = SensorGrid {
        rows,
        cols,
        row_spacing_mm: 5.08,
        col_spacing_mm: 5.08,
        sensel_area_mm2: Some(25.8),
    };
    let frames = (0..frames)
        .map(|f| {
            (0..rows * cols)
                .map(|i| {
                    if i == 0 {
                        None // a masked corner
                    } else {
                        // 0, and irrational-ish positive values
                        let v = ((i * 7 + f * 3) % 11) as f64 * 1.37 / 3.0;
                        Some(v)
                    }
                })
                .collect()
        })
        .collect();
    sequence(g, frames)
}

#[test]
fn write_then_read_round_trips_a_synthetic_recording() {
    let seq = synthetic(16, 6, 5);
    let options = SyntheticOptions {
        seconds_per_frame: Some(0.01),
        other: vec![
            ("SENSOR_TYPE".into(), "9811E".into()),
            (
                "COMMENTS:".into(),
                "synthetic, written by a cuff test".into(),
            ),
        ],
        ..SyntheticOptions::default()
    };
    let rec = match TekscanRecording::from_sequence(&seq, &options) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let text = tekscan::write(&rec);
    let back = read_ok(&text);
    // kPa values are written with shortest round-trip formatting: bit-exact.
    assert_eq!(back, rec);
    assert!(back.warnings().is_empty());
    assert_eq!(
        back.header().other_value("COMMENTS"),
        Some("synthetic, written by a cuff test")
    );
    // The same metrics from the sequence and from the file.
    let direct = match map_metrics::compute(&seq, &MetricsSettings::default()) {
        Ok(r) => r.metrics,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(metrics_of(&back, 0.0).metrics, direct);

    // In MPa the values pass through a division and a multiplication: equal to ~1 ulp.
    let mpa = SyntheticOptions {
        units: PressureUnit::MPa,
        ..options
    };
    let rec = match TekscanRecording::from_sequence(&seq, &mpa) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let back = read_ok(&tekscan::write(&rec));
    assert_eq!(back.header().units, PressureUnit::MPa);
    for (a, b) in back.frames().iter().zip(rec.frames()) {
        for (x, y) in a.values.iter().zip(&b.values) {
            match (x, y) {
                (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs())),
                (None, None) => {}
                _ => panic!("mask changed in the round trip"),
            }
        }
    }
}

#[test]
fn csv_frame_fields_survive_a_round_trip() {
    let mut l = base_lines();
    l[12] = "Frame 1,0.00000,sec,Raw Sum=60".into();
    let rec = read_ok(&join(&l));
    assert_eq!(read_ok(&tekscan::write(&rec)), rec);
}

// ---------------------------------------------------------------------------------------------
// The sample file

#[test]
fn sample_9811e_reads() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/sample-9811e.asf"
    );
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => panic!("{path}: {e}"),
    };
    let rec = match tekscan::parse_bytes(&bytes) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    assert!(rec.warnings().is_empty(), "{:?}", rec.warnings());
    let h = rec.header();
    assert_eq!((h.rows, h.cols), (16, 6));
    assert_close!(h.row_spacing_mm, 5.08); // 0.508 cm
    assert_close!(h.sensel_area_mm2.unwrap_or(f64::NAN), 25.8); // 0.258 cm²
    assert_eq!(h.units, PressureUnit::KPa);
    assert_eq!(h.other_value("SENSOR_TYPE"), Some("9811E"));
    assert!(h
        .other_value("COMMENTS")
        .is_some_and(|c| c.contains("SYNTHETIC")));
    assert_eq!(rec.frames().len(), 6);
    let r = metrics_of(&rec, 0.0);
    // Counts of non-zero sensels per frame, as generated; frame 4 is the lift-off frame.
    assert_eq!(
        r.series
            .iter()
            .map(|f| f.active_sensels)
            .collect::<Vec<_>>(),
        [54, 58, 60, 0, 56, 58]
    );
    assert_eq!(r.contact_frames, 5);
    assert_close!(r.metrics.peak_pressure_kpa, 47.69);
    assert_close!(r.series[5].time_s.unwrap_or(f64::NAN), 0.05);
    // the blob slides down the sensor (rows = Y): CoP y grows frame to frame.
    let ys: Vec<f64> = r
        .series
        .iter()
        .filter_map(|f| f.cop_mm.map(|c| c[1]))
        .collect();
    assert!(ys.windows(2).all(|w| w[1] > w[0]), "{ys:?}");
}

#[test]
fn no_truncation_of_the_sample_panics() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/sample-9811e.asf"
    );
    let text = std::fs::read_to_string(path).unwrap_or_default();
    assert!(!text.is_empty());
    // Every prefix (the file is ASCII, so every byte is a char boundary) reads or fails cleanly.
    let mut ok = 0;
    for cut in 0..text.len() {
        if tekscan::parse(&text[..cut]).is_ok() {
            ok += 1;
        }
    }
    // Only prefixes that end at or after the last frame's last row read.
    assert!(ok > 0 && ok < 10, "{ok} prefixes accepted");
}

// ---------------------------------------------------------------------------------------------
// Properties

fn arb_sequence() -> impl Strategy<Value = PressureSequence> {
    (1usize..6, 1usize..6, 1usize..5, 0.1f64..10.0, 0.1f64..10.0).prop_flat_map(
        |(rows, cols, n, dr, dc)| {
            let cell = prop_oneof![
                1 => Just(None),
                2 => Just(Some(0.0)),
                5 => (0.0f64..200.0).prop_map(Some),
            ];
            proptest::collection::vec(proptest::collection::vec(cell, rows * cols), n)
                .prop_filter_map("every frame needs an unmasked sensel", move |frames| {
                    let g = SensorGrid {
                        rows,
                        cols,
                        row_spacing_mm: dr,
                        col_spacing_mm: dc,
                        sensel_area_mm2: Some(dr * dc),
                    };
                    let frames = frames
                        .into_iter()
                        .map(|values_kpa| PressureFrame {
                            time_s: None,
                            values_kpa,
                        })
                        .collect();
                    PressureSequence::new(g, frames).ok()
                })
        },
    )
}

fn mirrored(seq: &PressureSequence, flip_rows: bool, flip_cols: bool) -> PressureSequence {
    let g = *seq.grid();
    let frames = seq
        .frames()
        .iter()
        .map(|f| {
            (0..g.len())
                .map(|i| {
                    let (r, c) = (i / g.cols, i % g.cols);
                    let r = if flip_rows { g.rows - 1 - r } else { r };
                    let c = if flip_cols { g.cols - 1 - c } else { c };
                    f.values_kpa[r * g.cols + c]
                })
                .collect()
        })
        .collect();
    sequence(g, frames)
}

fn rel_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #[test]
    fn metrics_invariant_to_mirroring(seq in arb_sequence(), rows in any::<bool>(), cols in any::<bool>()) {
        let s = MetricsSettings::default();
        let a = map_metrics::compute(&seq, &s);
        let b = map_metrics::compute(&mirrored(&seq, rows, cols), &s);
        match (a, b) {
            (Ok(a), Ok(b)) => {
                let (a, b) = (a.metrics, b.metrics);
                prop_assert_eq!(a.frames, b.frames);
                for (x, y) in [
                    (a.mean_active_pressure_kpa, b.mean_active_pressure_kpa),
                    (a.pressure_variance_kpa2, b.pressure_variance_kpa2),
                    (a.mean_active_fraction, b.mean_active_fraction),
                    (a.active_fraction_variance, b.active_fraction_variance),
                    (a.cop_variance_mm2[0], b.cop_variance_mm2[0]),
                    (a.cop_variance_mm2[1], b.cop_variance_mm2[1]),
                    (a.peak_pressure_kpa, b.peak_pressure_kpa),
                    (a.p95_pressure_kpa, b.p95_pressure_kpa),
                ] {
                    prop_assert!(rel_close(x, y), "{} vs {}", x, y);
                }
            }
            (Err(a), Err(b)) => prop_assert_eq!(a, b),
            (a, b) => prop_assert!(false, "mirroring changed success: {:?} / {:?}", a, b),
        }
    }

    #[test]
    fn metrics_are_bounded(seq in arb_sequence()) {
        if let Ok(r) = map_metrics::compute(&seq, &MetricsSettings::default()) {
            let m = r.metrics;
            prop_assert!(m.mean_active_fraction > 0.0 && m.mean_active_fraction <= 1.0);
            prop_assert!(m.p95_pressure_kpa <= m.peak_pressure_kpa);
            prop_assert!(m.mean_active_pressure_kpa <= m.peak_pressure_kpa);
            prop_assert!(m.pressure_variance_kpa2 >= 0.0 && m.cop_variance_mm2.iter().all(|v| *v >= 0.0));
            let [w, h] = seq.grid().extent_mm();
            for f in r.series.iter().filter_map(|f| f.cop_mm) {
                prop_assert!(f[0] > 0.0 && f[0] < w && f[1] > 0.0 && f[1] < h);
            }
        }
    }

    #[test]
    fn round_trip_is_exact(seq in arb_sequence(), spf in proptest::option::of(0.001f64..1.0)) {
        let options = SyntheticOptions { seconds_per_frame: spf, ..SyntheticOptions::default() };
        let rec = TekscanRecording::from_sequence(&seq, &options);
        prop_assert!(rec.is_ok());
        if let Ok(rec) = rec {
            let back = tekscan::parse(&tekscan::write(&rec));
            prop_assert_eq!(back, Ok(rec));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Mutation campaign (issue 12): the reader never panics on a mutated or truncated file, and
// whatever it accepts is finite and inside the documented ranges.

const SAMPLE: &str = include_str!("../../../designs/sample-9811e.asf");

/// Spellings a careless edit or a corrupt export puts where a number stood.
const EXTREMES: &[&str] = &[
    "NaN",
    "nan",
    "-NaN",
    "inf",
    "-inf",
    "Infinity",
    "-infinity",
    "1e308",
    "-1e308",
    "1e309",
    "1e-308",
    "5e-324",
    "0",
    "-0",
    "-1",
    "4096",
    "4097",
    "1000000000",
    "1000000001",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "0x10",
    "1,5",
    "",
    "B",
    "1e",
    "--1",
    "+1",
];

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    /// Replace the k-th number token of line l by `EXTREMES[e]`.
    ReplaceNumber(usize, usize, usize),
    /// Scale the k-th number token of line l by 10⁶ (true) or 10⁻⁶ (false).
    ScaleNumber(usize, usize, bool),
    DeleteChar(usize),
    Truncate(usize),
}

fn arb_mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0usize..200).prop_map(Mutation::DeleteLine),
        (0usize..200).prop_map(Mutation::DuplicateLine),
        (0usize..200, 0usize..8, 0..EXTREMES.len())
            .prop_map(|(l, k, e)| Mutation::ReplaceNumber(l, k, e)),
        (0usize..200, 0usize..8, any::<bool>())
            .prop_map(|(l, k, up)| Mutation::ScaleNumber(l, k, up)),
        (0usize..4000).prop_map(Mutation::DeleteChar),
        (0usize..4000).prop_map(Mutation::Truncate),
    ]
}

/// Byte ranges of the number tokens of `line` (runs of digits, `.`, `e`, `-`, `+`).
fn number_tokens(line: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let b = line.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let mut s = i;
            if s > 0 && b[s - 1] == b'-' {
                s -= 1;
            }
            let mut e = i;
            while e < b.len() && (b[e].is_ascii_digit() || matches!(b[e], b'.' | b'e' | b'E')) {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

fn mutate(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        // an earlier mutation (a truncation) left nothing to mutate
        return String::new();
    }
    let n = lines.len();
    let pick = |l: usize| l % n;
    match *m {
        Mutation::DeleteLine(l) => {
            lines.remove(pick(l));
        }
        Mutation::DuplicateLine(l) => {
            let l = pick(l);
            let dup = lines[l].clone();
            lines.insert(l, dup);
        }
        Mutation::ReplaceNumber(l, k, e) => {
            let l = pick(l);
            let toks = number_tokens(&lines[l]);
            if let Some(&(s, t)) = toks.get(k % toks.len().max(1)) {
                lines[l].replace_range(s..t, EXTREMES[e]);
            }
        }
        Mutation::ScaleNumber(l, k, up) => {
            let l = pick(l);
            let toks = number_tokens(&lines[l]);
            if let Some(&(s, t)) = toks.get(k % toks.len().max(1)) {
                if let Ok(v) = lines[l][s..t].parse::<f64>() {
                    let scaled = if up { v * 1e6 } else { v * 1e-6 };
                    lines[l].replace_range(s..t, &scaled.to_string());
                }
            }
        }
        Mutation::DeleteChar(c) | Mutation::Truncate(c) => {
            let mut joined = lines.join("\n");
            joined.push('\n');
            let c = c % joined.len();
            if matches!(m, Mutation::Truncate(_)) {
                joined.truncate(c);
            } else {
                joined.remove(c);
            }
            return joined;
        }
    }
    let mut joined = lines.join("\n");
    joined.push('\n');
    joined
}

/// What an accepted recording must satisfy: every number finite and inside its range.
fn check_accepted(rec: &TekscanRecording) -> Result<(), TestCaseError> {
    let h = rec.header();
    prop_assert!(h.rows >= 1 && h.rows <= tekscan::MAX_SENSEL_COUNT_PER_SIDE);
    prop_assert!(h.cols >= 1 && h.cols <= tekscan::MAX_SENSEL_COUNT_PER_SIDE);
    for s in [h.row_spacing_mm, h.col_spacing_mm] {
        prop_assert!((tekscan::SPACING_RANGE_MM[0]..=tekscan::SPACING_RANGE_MM[1]).contains(&s));
    }
    if let Some(a) = h.sensel_area_mm2 {
        prop_assert!(a > 0.0 && a <= tekscan::MAX_SENSEL_AREA_MM2);
    }
    for f in rec.frames() {
        prop_assert_eq!(f.values.len(), h.rows * h.cols);
        prop_assert!(f.number.abs() <= tekscan::MAX_FRAME_NUMBER);
        prop_assert!(f.time_s.is_none_or(f64::is_finite));
        for v in f.values.iter().flatten() {
            prop_assert!(v.is_finite() && *v >= 0.0 && *v <= tekscan::MAX_VALUE_KPA);
        }
    }
    // Downstream stages take it without panicking either.
    if let Ok(seq) = rec.to_sequence_any_unit() {
        let _ = map_metrics::compute(&seq, &MetricsSettings::default());
    }
    let _ = tekscan::parse(&tekscan::write(rec));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    #[test]
    fn mutated_sample_reads_or_fails_cleanly(m in arb_mutation()) {
        let text = mutate(SAMPLE, &m);
        if let Ok(rec) = tekscan::parse(&text) {
            check_accepted(&rec)?;
        }
    }

    #[test]
    fn two_mutations_read_or_fail_cleanly(a in arb_mutation(), b in arb_mutation()) {
        let text = mutate(&mutate(SAMPLE, &a), &b);
        if let Ok(rec) = tekscan::parse(&text) {
            check_accepted(&rec)?;
        }
    }
}

#[test]
fn header_numbers_outside_their_ranges_are_refused_with_the_range() {
    for (from, to, needle) in [
        ("ROWS 16", "ROWS 5000", "≤ 4096"),
        ("COLS 6", "COLS 100000000000", "≤ 4096"),
        ("ROW_SPACING 0.508 cm", "ROW_SPACING 5e7 cm", "1000 mm"),
        ("SENSEL_AREA 0.258 cm2", "SENSEL_AREA 1e30 cm2", "10⁶ mm²"),
        ("SECONDS_PER_FRAME 0.01", "SECONDS_PER_FRAME 1e9", "86400"),
        ("NOISE_THRESHOLD 2", "NOISE_THRESHOLD -2", "[0, 1e6]"),
        (
            "START_FRAME 1",
            "START_FRAME -9223372036854775808",
            "±1000000000",
        ),
        ("Frame 1\r\n", "Frame 9223372036854775807\r\n", "1000000000"),
        ("0,0,1.63,1.63,0,0", "0,0,1e300,1.63,0,0", "10⁶ kPa"),
    ] {
        assert!(SAMPLE.contains(from), "{from}");
        let text = SAMPLE.replacen(from, to, 1);
        let e = read_err(&text).to_string();
        assert!(e.contains(needle), "{to}: {e}");
    }
}

#[test]
fn the_range_messages_name_the_constants_values() {
    // The messages are static text; this keeps them in step with the constants.
    assert_eq!(tekscan::MAX_SENSEL_COUNT_PER_SIDE, 4096);
    assert_eq!(tekscan::SPACING_RANGE_MM, [1e-3, 1e3]);
    assert_eq!(tekscan::MAX_SENSEL_AREA_MM2, 1e6);
    assert_eq!(tekscan::MAX_SECONDS_PER_FRAME, 86_400.0);
    assert_eq!(tekscan::MAX_FRAME_NUMBER, 1_000_000_000);
    assert_eq!(tekscan::MAX_NOISE_THRESHOLD, 1e6);
    assert_eq!(tekscan::MAX_VALUE_KPA, 1e6);
}

/// The exhaustive, deterministic campaign on the sample: every line deleted and duplicated, every
/// number token replaced by every extreme and scaled by 10⁶ and 10⁻⁶, every character deleted,
/// every truncation. No panic; everything accepted is in range. Counts with `--nocapture`.
#[test]
fn exhaustive_mutation_campaign_on_the_sample() {
    let n_lines = SAMPLE.lines().count();
    let mut mutations = Vec::new();
    for l in 0..n_lines {
        mutations.push(Mutation::DeleteLine(l));
        mutations.push(Mutation::DuplicateLine(l));
        let line = SAMPLE.lines().nth(l).unwrap_or_default();
        for k in 0..number_tokens(line).len() {
            for e in 0..EXTREMES.len() {
                mutations.push(Mutation::ReplaceNumber(l, k, e));
            }
            mutations.push(Mutation::ScaleNumber(l, k, true));
            mutations.push(Mutation::ScaleNumber(l, k, false));
        }
    }
    let n_chars: usize = SAMPLE.lines().map(|l| l.len() + 1).sum();
    for c in 0..n_chars {
        mutations.push(Mutation::DeleteChar(c));
        mutations.push(Mutation::Truncate(c));
    }
    let (mut accepted, mut rejected) = (0usize, 0usize);
    for m in &mutations {
        match tekscan::parse(&mutate(SAMPLE, m)) {
            Ok(rec) => {
                accepted += 1;
                if let Err(e) = check_accepted(&rec) {
                    panic!("{m:?}: {e}");
                }
            }
            Err(_) => rejected += 1,
        }
    }
    println!(
        "tekscan mutation campaign: {} mutations, {accepted} read, {rejected} refused",
        mutations.len()
    );
    assert_eq!(accepted + rejected, mutations.len());
    assert!(rejected > 0 && accepted > 0);
}
