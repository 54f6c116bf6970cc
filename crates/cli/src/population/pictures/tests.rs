//! Tests of the population pictures.

use super::*;

/// The PNG's (width, height) after checking its signature.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("the picture");
    assert!(bytes.len() > 24, "{} bytes", bytes.len());
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // the IHDR chunk first: its length (13), its type, then width and height, big-endian
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
    (be(16), be(20))
}

fn limbs(n: usize, shift_kpa: f64) -> Vec<LimbPoint> {
    (0..n)
        .map(|i| {
            let u = i as f64 / n as f64;
            LimbPoint {
                girth_mm: 300.0 + 120.0 * u,
                worst_peak_kpa: shift_kpa + 20.0 + 30.0 * u + 6.0 * (7.0 * u).sin(),
                fitted: i % 13 != 5,
            }
        })
        .collect()
}

fn pairs(n: usize) -> Vec<GenericityPoint> {
    (0..n)
        .map(|i| {
            let u = i as f64 / n as f64;
            let generic = 25.0 + 30.0 * (u - 0.5).abs();
            GenericityPoint {
                girth_mm: 300.0 + 120.0 * u,
                generic_peak_kpa: generic,
                custom_peak_kpa: generic * (0.6 + 0.3 * (5.0 * u).cos().abs()),
                generic_cop_mm: 4.0 + 3.0 * u,
                custom_cop_mm: 2.0 + 5.0 * (3.0 * u).sin().abs(),
            }
        })
        .collect()
}

fn peak_plot(points: &[LimbPoint]) -> PeakPlot<'_> {
    PeakPlot {
        title: "generic shank cuff on 100 ANSUR II shanks",
        girth_label: "girth at the distal cuff (mm)",
        points,
        limit_kpa: Some(45.0),
        p95_kpa: Some(48.3),
    }
}

fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn the_peak_picture_has_its_size_and_depends_on_the_points() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (a, b) = (limbs(100, 0.0), limbs(100, 9.0));
    let (pa, pb) = (dir.path().join("a.png"), dir.path().join("b.png"));
    write_peak_vs_girth(&pa, &peak_plot(&a)).expect("written");
    write_peak_vs_girth(&pb, &peak_plot(&b)).expect("written");
    assert_eq!(png_size(&pa), PEAK_PX);
    assert_eq!(png_size(&pb), PEAK_PX);
    let read = |p: &Path| std::fs::read(p).expect("read");
    assert_ne!(read(&pa), read(&pb));
    // no temporary file left behind
    assert_eq!(file_names(dir.path()), ["a.png", "b.png"]);
}

/// A named limb set with its pain threshold and P95.
type LimbCase = (&'static str, Vec<LimbPoint>, Option<f64>, Option<f64>);

#[test]
fn degenerate_limb_sets_still_give_a_picture() {
    let dir = tempfile::tempdir().expect("temp dir");
    let one = LimbPoint {
        girth_mm: 350.0,
        worst_peak_kpa: 30.0,
        fitted: true,
    };
    let unfit = LimbPoint {
        fitted: false,
        worst_peak_kpa: f64::NAN,
        ..one
    };
    let cases: Vec<LimbCase> = vec![
        ("empty", vec![], Some(45.0), Some(40.0)),
        ("empty_no_lines", vec![], None, None),
        ("single", vec![one], Some(45.0), Some(30.0)),
        (
            "equal_girths",
            vec![
                one,
                unfit,
                one,
                LimbPoint {
                    worst_peak_kpa: 50.0,
                    ..one
                },
            ],
            Some(45.0),
            None,
        ),
        ("all_unfitted", vec![unfit; 5], Some(45.0), None),
        (
            "zero_peaks",
            vec![
                LimbPoint {
                    worst_peak_kpa: 0.0,
                    ..one
                };
                3
            ],
            None,
            Some(0.0),
        ),
        (
            "non_finite",
            vec![
                one,
                LimbPoint {
                    girth_mm: f64::NAN,
                    ..one
                },
                LimbPoint {
                    worst_peak_kpa: f64::INFINITY,
                    ..one
                },
                LimbPoint {
                    girth_mm: f64::NEG_INFINITY,
                    ..unfit
                },
                LimbPoint {
                    girth_mm: 1e308,
                    worst_peak_kpa: -1e308,
                    ..one
                },
            ],
            Some(f64::NAN),
            Some(f64::INFINITY),
        ),
    ];
    for (name, points, limit_kpa, p95_kpa) in &cases {
        let path = dir.path().join(format!("{name}.png"));
        let plot = PeakPlot {
            limit_kpa: *limit_kpa,
            p95_kpa: *p95_kpa,
            ..peak_plot(points)
        };
        write_peak_vs_girth(&path, &plot).unwrap_or_else(|e| panic!("{name}: {e:#}"));
        assert_eq!(png_size(&path), PEAK_PX, "{name}");
    }
    assert_eq!(file_names(dir.path()).len(), cases.len());
}

#[test]
fn the_genericity_picture_has_its_size_and_depends_on_the_points() {
    let dir = tempfile::tempdir().expect("temp dir");
    let a = pairs(93);
    let mut b = a.clone();
    b[10].custom_peak_kpa *= 0.5;
    let (pa, pb) = (dir.path().join("a.png"), dir.path().join("b.png"));
    write_genericity(&pa, "generic against custom", "girth (mm)", &a).expect("written");
    write_genericity(&pb, "generic against custom", "girth (mm)", &b).expect("written");
    assert_eq!(png_size(&pa), GENERICITY_PX);
    assert_eq!(png_size(&pb), GENERICITY_PX);
    let read = |p: &Path| std::fs::read(p).expect("read");
    assert_ne!(read(&pa), read(&pb));
    assert_eq!(file_names(dir.path()), ["a.png", "b.png"]);
}

#[test]
fn degenerate_pair_sets_still_give_a_picture() {
    let dir = tempfile::tempdir().expect("temp dir");
    let one = GenericityPoint {
        girth_mm: 350.0,
        generic_peak_kpa: 30.0,
        custom_peak_kpa: 24.0,
        generic_cop_mm: 5.0,
        custom_cop_mm: 3.0,
    };
    let cases: Vec<(&str, Vec<GenericityPoint>)> = vec![
        ("empty", vec![]),
        ("single", vec![one]),
        ("equal_girths_and_ratios", vec![one; 4]),
        (
            "bad_ratios",
            vec![
                one,
                GenericityPoint {
                    generic_cop_mm: 0.0,
                    ..one
                },
                GenericityPoint {
                    custom_cop_mm: 0.0,
                    generic_cop_mm: 0.0,
                    ..one
                },
                GenericityPoint {
                    custom_peak_kpa: -3.0,
                    ..one
                },
                GenericityPoint {
                    custom_peak_kpa: 0.0,
                    ..one
                },
                GenericityPoint {
                    girth_mm: f64::NAN,
                    generic_peak_kpa: f64::INFINITY,
                    ..one
                },
                GenericityPoint {
                    custom_cop_mm: 1e-300,
                    generic_cop_mm: 1e300,
                    ..one
                },
            ],
        ),
        (
            "no_ratio_at_all",
            vec![GenericityPoint {
                custom_peak_kpa: 0.0,
                custom_cop_mm: f64::NAN,
                ..one
            }],
        ),
    ];
    for (name, points) in &cases {
        let path = dir.path().join(format!("{name}.png"));
        write_genericity(&path, name, "girth (mm)", points)
            .unwrap_or_else(|e| panic!("{name}: {e:#}"));
        assert_eq!(png_size(&path), GENERICITY_PX, "{name}");
    }
    assert_eq!(file_names(dir.path()).len(), cases.len());
}

#[test]
fn ratios_keep_only_finite_positive_values_sorted() {
    let one = pairs(1)[0];
    let pts = [
        GenericityPoint {
            custom_peak_kpa: 30.0,
            generic_peak_kpa: 20.0,
            ..one
        },
        GenericityPoint {
            custom_peak_kpa: 10.0,
            generic_peak_kpa: 40.0,
            ..one
        },
        GenericityPoint {
            custom_peak_kpa: 0.0,
            ..one
        },
        GenericityPoint {
            custom_peak_kpa: -1.0,
            ..one
        },
        GenericityPoint {
            generic_peak_kpa: 0.0,
            ..one
        },
        GenericityPoint {
            custom_peak_kpa: f64::NAN,
            ..one
        },
    ];
    let r = sorted_ratios(&pts, |p| (p.custom_peak_kpa, p.generic_peak_kpa));
    assert_eq!(r, [0.25, 1.5]);
}

#[test]
fn median_and_cdf_follow_their_definitions() {
    assert_eq!(median(&[]), None);
    assert_eq!(median(&[0.7]), Some(0.7));
    assert_eq!(median(&[1.0, 2.0, 4.0]), Some(2.0));
    assert_eq!(median(&[1.0, 2.0, 3.0, 10.0]), Some(2.5));
    let steps = ecdf_steps(&[0.5, 0.8, 2.0, 3.0]);
    assert_eq!(steps.len(), 8);
    assert_eq!(steps[0], (0.5, 0.0));
    assert_eq!(steps[3], (0.8, 0.5));
    assert_eq!(steps[7], (3.0, 1.0));
    assert!(ecdf_steps(&[]).is_empty());
}

#[test]
fn ranges_pad_spans_and_widen_single_values() {
    let (lo, hi) = padded_range([300.0, 400.0, f64::NAN], (0.0, 1.0));
    assert!(
        (lo - 295.0).abs() < 1e-12 && (hi - 405.0).abs() < 1e-12,
        "{lo} {hi}"
    );
    let (lo, hi) = padded_range([350.0, 350.0], (0.0, 1.0));
    assert!(
        (lo - 332.5).abs() < 1e-12 && (hi - 367.5).abs() < 1e-12,
        "{lo} {hi}"
    );
    assert_eq!(padded_range([0.0], (0.0, 1.0)), (-1.0, 1.0));
    assert_eq!(padded_range([f64::INFINITY], (0.0, 1.0)), (0.0, 1.0));
    // peak axis: 0..50 kPa data, a strip of 10 % of the span below 0, the headroom above
    let (y0, y1, cross) = peak_axis([10.0, 50.0, f64::NAN]);
    assert!(
        (y0 + 5.0).abs() < 1e-12 && (cross + 2.5).abs() < 1e-12,
        "{y0} {cross}"
    );
    assert!((y1 - 50.0 * (1.0 + HEADROOM)).abs() < 1e-12, "{y1}");
    assert!(peak_axis([]).1 > 0.0);
}

#[test]
fn limb_counts_read_as_english() {
    assert_eq!(limbs_label(1, 1), "1 limb");
    assert_eq!(limbs_label(0, 1), "0 of 1 limb");
    assert_eq!(limbs_label(93, 93), "93 limbs");
    assert_eq!(limbs_label(91, 93), "91 of 93 limbs");
}

#[test]
fn tick_labels_print_the_digits_their_value_needs() {
    assert_eq!(tick(70.0), "70");
    assert_eq!(tick(352.5), "352.5");
    assert_eq!(tick(0.95), "0.95");
    assert_eq!(tick(3.0 * 0.1), "0.3");
    assert_eq!(tick(-0.0), "0");
    assert_eq!(tick(2.5e7), "2.50e7");
}

#[test]
fn ratio_ticks_fit_the_range_on_a_readable_grid() {
    let close = |a: &[f64], b: &[f64]| {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    };
    // 0.3..2: the 1, 1.5, 2, 3.. grid gives 10 ticks, the 0.5 grid 17
    let t = ratio_ticks(0.29, 2.1);
    let want = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.5, 2.0];
    assert!(close(&t, &want), "{t:?}");
    // 0.1..5: the 1..9 grid gives 14 ticks, 0.8 and 0.9 too close, so 1, 2, 5
    let t = ratio_ticks(0.1, 5.0);
    let want = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0];
    assert!(close(&t, &want), "{t:?}");
    // all ratios 1: the axis 1/1.15..1.15 still gets several ticks
    let t = ratio_ticks(1.0 / LOG_PAD, LOG_PAD);
    assert!(
        (2..=MAX_TICKS).contains(&t.len()) && t.contains(&1.0),
        "{t:?}"
    );
    // twenty decades: every second decade
    let t = ratio_ticks(1e-10, 1e10);
    assert!(t.len() <= MAX_TICKS && t.len() >= 6, "{t:?}");
    assert!(t.iter().all(|v| (1e-10..=1e10).contains(v)));
}

/// Not a check: renders one example of each picture into the temporary folder for a look
/// (`cargo test --release -p cuff-cli population::pictures -- --ignored`).
#[test]
#[ignore]
fn render_examples() {
    let dir = std::env::temp_dir();
    let a = limbs(100, 0.0);
    write_peak_vs_girth(&dir.join("popplot-peak.png"), &peak_plot(&a)).expect("peak");
    write_genericity(
        &dir.join("popplot-genericity.png"),
        "generic shank cuff against each limb's custom cuff (93 limbs both hold)",
        "girth at the distal cuff (mm)",
        &pairs(93),
    )
    .expect("genericity");
    // degenerate: no limb, and one limb held with a CoP ratio that cannot be drawn
    write_peak_vs_girth(&dir.join("popplot-peak-empty.png"), &peak_plot(&[])).expect("peak");
    let one = GenericityPoint {
        generic_cop_mm: 0.0,
        ..pairs(1)[0]
    };
    write_genericity(
        &dir.join("popplot-genericity-one.png"),
        "one limb",
        "girth at the distal cuff (mm)",
        &[one],
    )
    .expect("genericity");
}
