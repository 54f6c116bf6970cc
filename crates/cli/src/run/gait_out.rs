//! A gait sequence's outputs (`sol.gait`): `gait.csv` (one row per step), each sensor's sequence
//! as a Tekscan recording `gait_sensor_<name>.asf` with the thesis' ch. 4 metrics over it, the
//! `gait` block of `summary.json` and its paragraph of the readable summary. The picture is in
//! [`crate::run::gait_plot`].
//!
//! Figures over the sequence, from the steps `k = 1..n` (θ_k the sagittal angle offset
//! `rotation_rad.y`):
//! * angle RMSE `√(Σ θ_k² / n)` and range `max θ_k − min θ_k`, over every step simulated;
//! * RMSE growth: the last complete cycle's RMSE minus the first's;
//! * per cycle, the energy balance `W + W_capstan + W_n − ΔU − (D_friction + D_strap + D_viscous)`
//!   (`imbalance_j`), and its share of the cycle's gross work `Σ |dW|`;
//! * the cost per step: the solve's wall-clock time (securing-in included) over the steps.

use crate::common::output::slug;
use crate::common::status::status_name;
use crate::common::units::{kpa, mm};
use cuff_sensors::map_metrics::{self, MapMetrics, MetricsSettings};
use cuff_sensors::tekscan;
use cuff_strap::gait::{GaitCycle, GaitResult, GaitStep};
use cuff_strap::scene::Scene;
use serde::Serialize;
use std::fmt::Write as _;

/// A gait cycle's energies are millijoules: the text shows them so.
const MJ_PER_J: f64 = 1e3;

/// The per-step table.
pub const CSV_FILE: &str = "gait.csv";
/// The figure-3.5-like picture.
pub const PNG_FILE: &str = "gait.png";

/// `gait_sensor_<name>.asf`
pub fn sensor_file_name(name: &str) -> String {
    format!("gait_sensor_{}.asf", slug(name))
}

/// The `gait` block of `summary.json`.
#[derive(Debug, Serialize)]
pub struct GaitSummary {
    pub rate_hz: f64,
    pub cycles: usize,
    pub steps_per_cycle: usize,
    /// Steps simulated (fewer than `cycles × steps_per_cycle` when a step failed).
    pub steps: usize,
    /// The memories carried from step to step (the scene's flags).
    pub friction_memory: bool,
    pub strap_slip: bool,
    pub viscosity: bool,
    pub converged: bool,
    pub status: &'static str,
    /// The first step (0-based) that did not converge; the sequence stops there (absent when
    /// every step converged).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failed_step: Option<usize>,
    /// Why it stopped, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// What the sequence could not model as asked (e.g. viscosity on a cuff off the Winkler rung).
    pub notes: Vec<String>,
    /// Per complete cycle.
    pub per_cycle: Vec<GaitCycleSummary>,
    /// RMS of the sagittal angle offset over every step simulated (deg).
    pub angle_rmse_deg: f64,
    /// Its max − min over every step simulated (deg).
    pub angle_range_deg: f64,
    /// Last complete cycle's angle RMSE minus the first's (deg); `null` without a cycle.
    pub angle_rmse_growth_deg: Option<f64>,
    /// Per cuff: CoP variance over the steps with contact.
    pub cuffs: Vec<GaitCuffSummary>,
    /// Per strap: the band paid out at its fastener.
    pub straps: Vec<GaitStrapSummary>,
    /// Accumulated axial slide of the limb in its cuffs at the last step (mm).
    pub final_migration_mm: f64,
    /// Accumulated twist at the last step (deg).
    pub final_migration_deg: f64,
    /// Each scene sensor's sequence: thesis metrics, keys as `cuff metrics --json`.
    pub sensors: Vec<GaitSensorSummary>,
    /// The files of the sequence in the output folder.
    pub files: Vec<String>,
    /// The whole solve's wall-clock time (securing-in included) over the steps (s).
    pub solve_seconds_per_step: f64,
    /// The damped coupling laws fitted to the sequence, per sagittal axis, and their exports
    /// ([`crate::run::gait_laws`]).
    pub coupling_laws: Vec<crate::run::gait_laws::AxisLaws>,
}

/// One cycle's figures (cycle numbered from 1).
#[derive(Debug, Serialize)]
pub struct GaitCycleSummary {
    pub cycle: usize,
    pub angle_rmse_deg: f64,
    pub angle_range_deg: f64,
    pub offset_rmse_mm: f64,
    pub offset_range_mm: f64,
    /// Work of the applied loads over the cycle (J).
    pub work_j: f64,
    /// Work of the fastened bands' friction-held end-tension difference (J).
    pub capstan_work_j: f64,
    /// The contact forces' direction term `W_n`: what the foam took in beyond the work of the
    /// forces the rungs apply along its normal (J).
    pub direction_work_j: f64,
    /// Change of the stored elastic energy over the cycle (J).
    pub stored_change_j: f64,
    pub friction_j: f64,
    pub strap_j: f64,
    pub viscous_j: f64,
    /// `work + capstan_work + direction_work − stored_change − dissipated` (J): zero up to the
    /// time steps.
    pub imbalance_j: f64,
    /// `Σ |dW|` over the cycle's steps (J).
    pub gross_work_j: f64,
    /// `|imbalance| / gross_work`; `null` when no work was done.
    pub imbalance_fraction: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct GaitCuffSummary {
    pub name: String,
    /// Sample variance of the CoP `[arc, axial]` (mm²).
    pub cop_variance_mm2: [f64; 2],
}

#[derive(Debug, Serialize)]
pub struct GaitStrapSummary {
    pub name: String,
    /// The largest pay-out over the sequence (mm): the band never shortens again.
    pub max_payout_mm: f64,
}

/// One sensor's sequence in summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct GaitSensorSummary {
    pub name: String,
    pub cuff: String,
    /// The recording in the output folder.
    pub file: String,
    /// One per step.
    pub frames: usize,
    /// The thesis metrics over the sequence; `None` when no sensel is ever loaded.
    pub metrics: Option<MapMetrics>,
    /// Why there are no metrics.
    pub note: Option<String>,
}

/// A sensor's gait recording and its summary.
pub struct GaitSensorOutput {
    pub file: String,
    pub asf: String,
    pub summary: GaitSensorSummary,
}

/// The header of `gait.csv`: units in every name, cuffs and straps by their slugs.
fn csv_header(scene: &Scene) -> String {
    let mut h = String::from(
        "time_s,cycle,force_x_n,force_y_n,force_z_n,moment_x_nm,moment_y_nm,moment_z_nm",
    );
    if prescribes(scene) {
        h.push_str(",reaction_force_x_n,reaction_force_y_n,reaction_force_z_n,reaction_moment_x_nm,reaction_moment_y_nm,reaction_moment_z_nm");
    }
    for c in &scene.cuffs {
        let n = slug(&c.name);
        let _ = write!(
            h,
            ",{n}_peak_kpa,{n}_mean_active_kpa,{n}_active_fraction,{n}_cop_arc_mm,{n}_cop_axial_mm,{n}_force_n"
        );
    }
    for s in &scene.straps {
        let n = slug(&s.name);
        let _ = write!(
            h,
            ",{n}_tension_a_n,{n}_tension_b_n,{n}_payout_mm,{n}_length_mm"
        );
    }
    h.push_str(",offset_x_mm,offset_y_mm,offset_z_mm,angle_x_deg,angle_y_deg,angle_z_deg,migration_mm,migration_deg,status,residual_n\n");
    h
}

/// Whether the scene's gait prescribes pose DOFs (the exo's reaction then has columns).
fn prescribes(scene: &Scene) -> bool {
    scene
        .gait
        .as_ref()
        .is_some_and(|g| g.prescribed.iter().any(|&p| p))
}

/// One step's row (cycle numbered from 1, a CoP without contact left empty; the exo's reaction
/// along prescribed DOFs with `reaction`).
fn csv_row(s: &mut String, st: &GaitStep, reaction: bool) {
    let a = st.applied;
    let _ = write!(
        s,
        "{:.6},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
        st.time_s,
        st.cycle + 1,
        a[0],
        a[1],
        a[2],
        a[3],
        a[4],
        a[5]
    );
    if reaction {
        for r in st.reaction.iter() {
            let _ = write!(s, ",{r:.6}");
        }
    }
    for c in &st.cuffs {
        let _ = write!(
            s,
            ",{:.6},{:.6},{:.6}",
            kpa(c.peak_pa),
            kpa(c.mean_active_pa),
            c.active_fraction
        );
        match c.cop_m {
            Some([arc, axial]) => {
                let _ = write!(s, ",{:.6},{:.6}", mm(arc), mm(axial));
            }
            None => s.push_str(",,"),
        }
        let _ = write!(s, ",{:.6}", c.force_n);
    }
    for t in &st.straps {
        let _ = write!(
            s,
            ",{:.6},{:.6},{:.6},{:.6}",
            t.tension_n[0],
            t.tension_n[1],
            mm(t.payout_m),
            mm(t.length_m)
        );
    }
    let (d, r) = (st.offset_m, st.rotation_rad);
    let _ = writeln!(
        s,
        ",{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{},{:.6e}",
        mm(d.x),
        mm(d.y),
        mm(d.z),
        r.x.to_degrees(),
        r.y.to_degrees(),
        r.z.to_degrees(),
        mm(st.migration_m),
        st.migration_rad.to_degrees(),
        st.status.name(),
        st.residual_n
    );
}

/// `gait.csv`: one row per step; with prescribed pose DOFs, the exo's reaction after the loads.
pub fn csv(scene: &Scene, g: &GaitResult) -> String {
    let mut s = csv_header(scene);
    s.reserve(g.steps.len() * 40 * (8 + 6 * scene.cuffs.len() + 3 * scene.straps.len()));
    let reaction = prescribes(scene);
    for st in &g.steps {
        csv_row(&mut s, st, reaction);
    }
    s
}

/// Every sensor's gait recording (one frame per step, `1 / rate_hz` apart) and the metrics
/// over it. A sensor without frames (no step simulated) writes nothing.
pub fn sensor_outputs(scene: &Scene, g: &GaitResult) -> Result<Vec<GaitSensorOutput>, String> {
    let mut out = Vec::with_capacity(g.sensors.len());
    for gs in g.sensors.iter() {
        if gs.frames_kpa.is_empty() || g.steps.is_empty() {
            continue;
        }
        let spec = &scene.sensors[gs.sensor];
        // a frame per step simulated (a failed step's frame is left out, as its CSV row is)
        let seq = cuff_strap::gait::sensor_sequence(scene, g, gs)
            .map_err(|e| format!("gait sensor {:?}: {e}", spec.name))?;
        let first = g.steps.first().map_or(0.0, |s| s.time_s);
        let frames = format!(
            "one per gait step at {} Hz; frame 1 = step 1 at t = {first} s",
            g.rate_hz
        );
        let rec =
            crate::run::sensors::synthetic(scene, spec, &seq, &frames, Some(1.0 / g.rate_hz))?;
        let (metrics, note) = match map_metrics::compute(&seq, &MetricsSettings::default()) {
            Ok(r) => (Some(r.metrics), None),
            Err(e) => (None, Some(e.to_string())),
        };
        let file = sensor_file_name(&spec.name);
        out.push(GaitSensorOutput {
            asf: tekscan::write(&rec),
            summary: GaitSensorSummary {
                name: spec.name.clone(),
                cuff: scene.cuffs[spec.cuff].name.clone(),
                file: file.clone(),
                frames: seq.frames().len(),
                metrics,
                note,
            },
            file,
        });
    }
    Ok(out)
}

/// One cycle's block.
fn cycle_summary(c: &GaitCycle) -> GaitCycleSummary {
    let e = &c.energy;
    let imbalance = e.imbalance_j();
    GaitCycleSummary {
        cycle: c.cycle + 1,
        angle_rmse_deg: c.angle_rmse_rad.to_degrees(),
        angle_range_deg: c.angle_range_rad.to_degrees(),
        offset_rmse_mm: mm(c.offset_rmse_m),
        offset_range_mm: mm(c.offset_range_m),
        work_j: e.work_j,
        capstan_work_j: e.capstan_work_j,
        direction_work_j: e.direction_work_j,
        stored_change_j: e.stored_j,
        friction_j: e.friction_j,
        strap_j: e.strap_j,
        viscous_j: e.viscous_j,
        imbalance_j: imbalance,
        gross_work_j: c.gross_work_j,
        imbalance_fraction: (c.gross_work_j > 0.0).then(|| imbalance.abs() / c.gross_work_j),
    }
}

/// `(RMS, max − min)` of the sagittal angle offset over `steps` (rad); zeros without steps.
fn angle_rmse_range(steps: &[GaitStep]) -> (f64, f64) {
    if steps.is_empty() {
        return (0.0, 0.0);
    }
    let th = steps.iter().map(|s| s.rotation_rad.y);
    let rms = (th.clone().map(|t| t * t).sum::<f64>() / steps.len() as f64).sqrt();
    let (lo, hi) = th.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
        (lo.min(t), hi.max(t))
    });
    (rms, hi - lo)
}

/// What the summary block needs besides the result.
pub struct SummaryInputs<'a> {
    /// The sensors' gait outputs.
    pub sensors: &'a [GaitSensorOutput],
    /// Whether pictures are drawn (`gait.png` is, when a step was simulated).
    pub pictures: bool,
    /// The solve's wall-clock time (s).
    pub solve_seconds: f64,
    /// The coupling laws' summary, per axis (their files are named in it).
    pub coupling_laws: &'a [crate::run::gait_laws::AxisLaws],
}

/// The `gait` block of `summary.json`.
pub fn summary(scene: &Scene, g: &GaitResult, inputs: &SummaryInputs<'_>) -> GaitSummary {
    let (rmse, range) = angle_rmse_range(&g.steps);
    let growth = match (g.cycle_stats.first(), g.cycle_stats.last()) {
        (Some(a), Some(b)) => Some((b.angle_rmse_rad - a.angle_rmse_rad).to_degrees()),
        _ => None,
    };
    let last = g.steps.last();
    let mut files = vec![CSV_FILE.to_owned()];
    if inputs.pictures && !g.steps.is_empty() {
        files.push(PNG_FILE.to_owned());
    }
    files.extend(inputs.sensors.iter().map(|s| s.file.clone()));
    for f in inputs.coupling_laws.iter().flat_map(|a| &a.files) {
        if !files.contains(f) {
            files.push(f.clone());
        }
    }
    GaitSummary {
        rate_hz: g.rate_hz,
        cycles: g.cycles,
        steps_per_cycle: g.steps_per_cycle,
        steps: g.steps.len(),
        friction_memory: g.memory.friction,
        strap_slip: g.memory.strap_slip,
        viscosity: g.memory.viscosity,
        converged: g.failed_step.is_none() && g.status == cuff_foundation::SolveStatus::Converged,
        status: status_name(g.status),
        failed_step: g.failed_step,
        failure: g.failure.as_ref().map(ToString::to_string),
        notes: g.notes.clone(),
        per_cycle: g.cycle_stats.iter().map(cycle_summary).collect(),
        angle_rmse_deg: rmse.to_degrees(),
        angle_range_deg: range.to_degrees(),
        angle_rmse_growth_deg: growth,
        cuffs: scene
            .cuffs
            .iter()
            .zip(&g.cop_variance_m2)
            .map(|(c, v)| GaitCuffSummary {
                name: c.name.clone(),
                cop_variance_mm2: [v[0] * 1e6, v[1] * 1e6],
            })
            .collect(),
        straps: scene
            .straps
            .iter()
            .enumerate()
            .map(|(i, s)| GaitStrapSummary {
                name: s.name.clone(),
                max_payout_mm: mm(g
                    .steps
                    .iter()
                    .filter_map(|st| st.straps.get(i))
                    .fold(0.0, |m, t| m.max(t.payout_m))),
            })
            .collect(),
        final_migration_mm: last.map_or(0.0, |s| mm(s.migration_m)),
        final_migration_deg: last.map_or(0.0, |s| s.migration_rad.to_degrees()),
        sensors: inputs.sensors.iter().map(|s| s.summary.clone()).collect(),
        files,
        solve_seconds_per_step: if g.steps.is_empty() {
            0.0
        } else {
            inputs.solve_seconds / g.steps.len() as f64
        },
        coupling_laws: inputs.coupling_laws.to_vec(),
    }
}

/// The gait paragraph of the readable summary.
pub fn render_text(s: &GaitSummary) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\ngait: {} cycles × {} steps at {} Hz ({} steps simulated; friction memory {}, strap slip {}, viscosity {}): {}",
        s.cycles,
        s.steps_per_cycle,
        s.rate_hz,
        s.steps,
        on_off(s.friction_memory),
        on_off(s.strap_slip),
        on_off(s.viscosity),
        s.status
    );
    if let (Some(k), Some(f)) = (s.failed_step, &s.failure) {
        let _ = writeln!(
            o,
            "    stopped at step {} of {}: {f}",
            k + 1,
            s.cycles * s.steps_per_cycle
        );
    }
    for n in &s.notes {
        let _ = writeln!(o, "    note: {n}");
    }
    if !s.per_cycle.is_empty() {
        let _ = writeln!(
            o,
            "{:>7} {:>15} {:>15} {:>15}",
            "cycle", "angle RMSE deg", "angle range deg", "offset RMSE mm"
        );
        for c in &s.per_cycle {
            let _ = writeln!(
                o,
                "{:>7} {:>15.4} {:>15.4} {:>15.4}",
                c.cycle, c.angle_rmse_deg, c.angle_range_deg, c.offset_rmse_mm
            );
        }
    }
    let _ = writeln!(
        o,
        "angle offset over the sequence: RMSE {:.4} deg, range {:.4} deg{}",
        s.angle_rmse_deg,
        s.angle_range_deg,
        s.angle_rmse_growth_deg
            .map(|g| format!(", RMSE growth first → last cycle {g:+.4} deg"))
            .unwrap_or_default()
    );
    for st in &s.straps {
        let _ = writeln!(o, "{}: paid out {:.3} mm", st.name, st.max_payout_mm);
    }
    let _ = writeln!(
        o,
        "migration at the end: {:.3} mm axial, {:.3} deg twist; {:.2e} s per step",
        s.final_migration_mm, s.final_migration_deg, s.solve_seconds_per_step
    );
    if let Some(c) = s.per_cycle.last() {
        let _ = writeln!(
            o,
            "energy of cycle {} (mJ): work {:.4} + capstan {:.4} + contact direction {:+.4} = stored {:+.4} + friction {:.4} + strap {:.4} + viscous {:.4}, imbalance {:+.2e}{}",
            c.cycle,
            MJ_PER_J * c.work_j,
            MJ_PER_J * c.capstan_work_j,
            MJ_PER_J * c.direction_work_j,
            MJ_PER_J * c.stored_change_j,
            MJ_PER_J * c.friction_j,
            MJ_PER_J * c.strap_j,
            MJ_PER_J * c.viscous_j,
            MJ_PER_J * c.imbalance_j,
            c.imbalance_fraction
                .map(|f| format!(" ({:.2} % of the gross work)", 100.0 * f))
                .unwrap_or_default()
        );
    }
    for a in &s.coupling_laws {
        let _ = writeln!(
            o,
            "coupling laws along {}: {}{}",
            a.axis,
            a.opensim_applies
                .map(|l| format!("{l} fits best"))
                .unwrap_or_else(|| "none exported".into()),
            if a.files.is_empty() {
                String::new()
            } else {
                format!(" → {}", a.files.join(", "))
            }
        );
        for n in &a.notes {
            let _ = writeln!(o, "    note: {n}");
        }
    }
    for se in &s.sensors {
        match &se.metrics {
            Some(m) => {
                let _ = writeln!(
                    o,
                    "gait sensor {} ({} frames → {}): mean active {:.2} kPa, peak {:.2} kPa, CoP variance {:.3}, {:.3} mm²",
                    se.name,
                    se.frames,
                    se.file,
                    m.mean_active_pressure_kpa,
                    m.peak_pressure_kpa,
                    m.cop_variance_mm2[0],
                    m.cop_variance_mm2[1]
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "gait sensor {} → {}: no metrics: {}",
                    se.name,
                    se.file,
                    se.note.as_deref().unwrap_or("no contact")
                );
            }
        }
    }
    o
}

fn on_off(b: bool) -> &'static str {
    if b {
        "on"
    } else {
        "off"
    }
}

#[cfg(test)]
mod tests;
