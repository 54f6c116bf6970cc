//! The gait writers on a hand-built sequence: 1 cuff, 1 strap, 1 sensor of 2 × 2 sensels,
//! 2 cycles of 3 steps.
use super::*;
use cuff_foundation::SolveStatus;
use cuff_geometry::math::{Vec3, Vec6};
use cuff_strap::gait::{GaitCuff, GaitEnergy, GaitMemory, GaitSensor, GaitStrap};

const SCENE: &str = r#"Scene(
    name: "gait unit",
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [Cuff(name: "front cuff", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(youngs_modulus_kpa: 800.0, poisson: 0.1, thickness_mm: 5.0)])],
    straps: [Strap(name: "band", cuff: "front cuff", width_mm: 40.0, tension_n: 39.2)],
    sensors: [Sensor(name: "pad 1", cuff: "front cuff", arc_mm: 0.0, axial_mm: 0.0,
                     angle_deg: 0.0, rows: 2, cols: 2, row_spacing_mm: 5.0, col_spacing_mm: 5.0)],
    fidelity: Fast,
)"#;
const STEPS_PER_CYCLE: usize = 3;
const RATE_HZ: f64 = 10.0;
/// Printed numbers are rounded to 6 decimals.
const PRINTED: f64 = 1e-6;

fn scene() -> Scene {
    let raw = cuff_strap::scene::parse_scene(SCENE, "unit.ron").expect("parses");
    cuff_strap::scene::validate(&raw, "unit.ron").expect("valid")
}

fn step(k: usize) -> GaitStep {
    let x = k as f64;
    GaitStep {
        time_s: (k + 1) as f64 / RATE_HZ,
        cycle: k / STEPS_PER_CYCLE,
        applied: Vec6::new(x, 0.0, 0.0, 0.0, 0.1 * x, 0.0),
        reaction: Vec6::zeros(),
        status: SolveStatus::Converged,
        residual_n: 1e-9,
        iterations: 3,
        offset_m: Vec3::new(1e-4 * x, 0.0, 0.0),
        rotation_rad: Vec3::new(0.0, 1e-3 * (x - 2.0), 0.0),
        migration_m: 1e-5 * x,
        migration_rad: 1e-4 * x,
        cuffs: vec![GaitCuff {
            peak_pa: 4000.0 + 100.0 * x,
            mean_active_pa: 2000.0,
            active_fraction: 0.5,
            // no contact at the third step
            cop_m: (k != 2).then_some([1e-3 * x, -2e-4]),
            force_n: 30.0,
        }],
        straps: vec![GaitStrap {
            tension_n: [39.2, 39.2 - x],
            payout_m: 1e-4 * x,
            length_m: 0.3,
        }],
        energy: GaitEnergy::default(),
    }
}

fn cycle(c: usize, rmse_rad: f64) -> GaitCycle {
    GaitCycle {
        cycle: c,
        angle_rmse_rad: rmse_rad,
        angle_range_rad: 2e-3,
        offset_rmse_m: 1e-4,
        offset_range_m: 2e-4,
        energy: GaitEnergy {
            work_j: 0.1,
            capstan_work_j: 0.0,
            direction_work_j: 0.001,
            stored_j: 0.02,
            friction_j: 0.05,
            strap_j: 0.02,
            viscous_j: 0.009,
        },
        gross_work_j: 0.2,
    }
}

fn result() -> GaitResult {
    let steps: Vec<GaitStep> = (0..2 * STEPS_PER_CYCLE).map(step).collect();
    let frames = (0..steps.len())
        .map(|k| vec![Some(k as f64), Some(1.5), None, Some(0.25 * k as f64)])
        .collect();
    GaitResult {
        rate_hz: RATE_HZ,
        cycles: 2,
        steps_per_cycle: STEPS_PER_CYCLE,
        memory: GaitMemory {
            friction: true,
            strap_slip: false,
            viscosity: true,
        },
        status: SolveStatus::Converged,
        failed_step: None,
        failure: None,
        steps,
        cycle_stats: vec![cycle(0, 1e-3), cycle(1, 1.5e-3)],
        cop_variance_m2: vec![[4e-6, 1e-8]],
        sensors: vec![GaitSensor {
            sensor: 0,
            frames_kpa: frames,
        }],
        notes: vec!["a note".into()],
        fits: Vec::new(),
        segment: (3.5, 0.05),
    }
}

#[test]
fn csv_has_a_row_per_step_and_a_column_per_header_name() {
    let text = csv(&scene(), &result());
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    // 8 load columns, 6 per cuff, 4 per strap, 8 pose columns, status, residual
    assert_eq!(header.len(), 8 + 6 + 4 + 8 + 2);
    for name in [
        "time_s",
        "front_cuff_peak_kpa",
        "front_cuff_cop_arc_mm",
        "band_tension_b_n",
        "band_payout_mm",
        "band_length_mm",
        "angle_y_deg",
        "migration_deg",
        "status",
    ] {
        assert!(header.contains(&name), "no column {name} in {header:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2 * STEPS_PER_CYCLE);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    let col = |name: &str| header.iter().position(|h| *h == name).expect("column");
    let num = |r: &[&str], name: &str| r[col(name)].parse::<f64>().expect("number");
    // step 5 (0-based 4): cycle 2, angle 2 mrad, peak 4.4 kPa, pay-out 0.4 mm
    let r = &rows[4];
    assert_eq!(r[col("cycle")], "2");
    assert!((num(r, "angle_y_deg") - 2e-3f64.to_degrees()).abs() < PRINTED);
    assert!((num(r, "front_cuff_peak_kpa") - 4.4).abs() < PRINTED);
    assert!((num(r, "band_payout_mm") - 0.4).abs() < PRINTED);
    assert!((num(r, "moment_y_nm") - 0.4).abs() < PRINTED);
    assert_eq!(r[col("status")], "Converged");
    // no contact: the CoP fields are empty
    assert_eq!(rows[2][col("front_cuff_cop_arc_mm")], "");
}

#[test]
fn summary_block_converts_units_and_names_its_files() {
    let (sc, g) = (scene(), result());
    let sensors = sensor_outputs(&sc, &g).expect("sensor outputs");
    let inputs = SummaryInputs {
        sensors: &sensors,
        pictures: true,
        solve_seconds: 1.2,
        coupling_laws: &[],
    };
    let s = summary(&sc, &g, &inputs);
    assert_eq!(s.steps, 6);
    assert!(s.converged && !s.strap_slip);
    assert_eq!(s.per_cycle.len(), 2);
    assert_eq!(s.per_cycle[1].cycle, 2);
    assert!((s.per_cycle[0].imbalance_j - 0.002).abs() < 1e-12);
    assert!((s.per_cycle[0].imbalance_fraction.expect("work done") - 0.01).abs() < 1e-12);
    assert!((s.angle_rmse_growth_deg.expect("cycles") - 0.5e-3f64.to_degrees()).abs() < 1e-12);
    // θ = (k − 2) mrad for k = 0..5: RMS √(19/6) mrad, range 5 mrad
    assert!((s.angle_rmse_deg - (19.0f64 / 6.0).sqrt() * 1e-3f64.to_degrees()).abs() < 1e-12);
    assert!((s.angle_range_deg - 5e-3f64.to_degrees()).abs() < 1e-12);
    assert!((s.cuffs[0].cop_variance_mm2[0] - 4.0).abs() < 1e-9);
    assert!((s.straps[0].max_payout_mm - 0.5).abs() < 1e-12);
    assert!((s.final_migration_mm - 0.05).abs() < 1e-12);
    assert!((s.solve_seconds_per_step - 0.2).abs() < 1e-12);
    assert_eq!(s.files, ["gait.csv", "gait.png", "gait_sensor_pad_1.asf"]);
    let text = render_text(&s);
    assert!(text.contains("2 cycles × 3 steps"), "{text}");
    assert!(text.contains("band: paid out 0.500 mm"), "{text}");
    assert!(text.contains("note: a note"), "{text}");
}

#[test]
fn sensor_recording_reads_back_to_the_same_metrics() {
    let (sc, g) = (scene(), result());
    let out = sensor_outputs(&sc, &g).expect("sensor outputs");
    assert_eq!(out.len(), 1);
    assert_eq!(out[0].file, "gait_sensor_pad_1.asf");
    let rec = tekscan::parse_bytes(out[0].asf.as_bytes()).expect("reads back");
    assert_eq!(rec.frames().len(), 6);
    assert_eq!(rec.header().seconds_per_frame, Some(0.1));
    let seq = rec.to_sequence().expect("calibrated");
    let m = map_metrics::compute(&seq, &MetricsSettings::default()).expect("metrics");
    assert_eq!(Some(m.metrics), out[0].summary.metrics);
}

#[test]
fn the_picture_is_drawn() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("gait.png");
    crate::run::gait_plot::gait_png(&path, &scene(), &result(), "unit").expect("drawn");
    let bytes = std::fs::read(&path).expect("written");
    assert!(bytes.starts_with(b"\x89PNG"));
}
