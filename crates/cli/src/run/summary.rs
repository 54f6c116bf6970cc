//! `summary.json`: the machine-readable result of `cuff run` (units in every key).

use crate::common::status::status_name;
use crate::common::units::{kpa, mm, mmhg};
use crate::report::DesignView;
use crate::run::limits_out::{CuffLimitsSummary, LimitsSummary};
use cuff_fit::{PerfectlyCoupled, SpringModels};
use cuff_foundation::limits::dti_threshold_pa;
use cuff_foundation::SolveStatus;
use cuff_strap::scene::Scene;
use cuff_strap::solution::{dof_name, LoadCaseResult, Solution, SpringCurve, SpringModelFit};
use serde::Serialize;

#[derive(Debug, Serialize)]
pub struct Summary {
    pub scene: String,
    pub converged: bool,
    pub status: &'static str,
    /// Why a foundation contact solve failed, when the status says so.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_failure: Option<String>,
    pub held: bool,
    /// Max-norm of the unbalanced generalised force where the solve stopped (N); `null` when no
    /// force could be evaluated there (the status says why, e.g. a strap that cannot be routed).
    pub equilibrium_residual_n: Option<f64>,
    pub newton_iterations: usize,
    /// Limb displacement from first contact, `[x, y, z]` (mm).
    pub limb_displacement_mm: [f64; 3],
    /// Limb rotation `[θx, θy, θz]` (degrees).
    pub limb_rotation_deg: [f64; 3],
    /// First-contact translation from the nominal (mounted) pose (mm).
    pub first_contact_offset_mm: [f64; 3],
    pub initial_overlap_mm: f64,
    /// The injury and comfort thresholds and the wear time (`docs/limits.md`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limits: Option<LimitsSummary>,
    pub cuffs: Vec<CuffSummary>,
    pub straps: Vec<StrapSummary>,
    /// Gait loads on the secured limb (empty when the scene names none).
    pub load_cases: Vec<LoadCaseSummary>,
    /// Load cases whose limb could not be evaluated at all (absent when every one was).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unsolved_load_cases: Vec<UnsolvedLoadCaseSummary>,
    /// Per cuff, across the load cases: CoP and active-area variances (thesis ch. 4).
    pub load_case_variability: Vec<VariabilitySummary>,
    /// Separation and slack points of each spring curve (the curves are in spring_curves.csv).
    pub spring_curves: Vec<SpringCurveSummary>,
    /// The scene's sensor arrays: thesis metrics of the sampled maps (`cuff metrics --json` keys).
    pub sensors: Vec<crate::run::sensors::SensorSummary>,
    /// Baseline models fitted to each translational spring curve, with RMS residuals in N.
    pub spring_models: Vec<SpringModelSummary>,
    pub total_cells: usize,
    pub solve_seconds: f64,
    /// What loading a scanned limb found (absent for an analytic limb).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scan: Option<crate::common::scan::ScanSummary>,
    /// The gait sequence (absent when the scene has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait: Option<crate::run::gait_out::GaitSummary>,
}

/// A load case with no result: its name, status and why.
#[derive(Debug, Serialize)]
pub struct UnsolvedLoadCaseSummary {
    pub name: String,
    pub status: &'static str,
    /// The contact or clamp failure behind a `ContactFailed`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_failure: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct LoadCaseSummary {
    pub name: String,
    pub converged: bool,
    pub status: &'static str,
    /// As the secured state's: `null` when no force could be evaluated.
    pub equilibrium_residual_n: Option<f64>,
    /// Limb displacement relative to the secured state (mm).
    pub limb_displacement_mm: [f64; 3],
    pub limb_rotation_deg: [f64; 3],
    pub applied_force_n: [f64; 3],
    pub applied_moment_nm: [f64; 3],
    pub cuffs: Vec<LoadCaseCuffSummary>,
    pub strap_tensions_n: Vec<[f64; 2]>,
    /// Axial slide and twist of the limb carried by friction (stick–slip solve).
    pub friction_holds: bool,
    pub axial_slide_mm: f64,
    pub twist_deg: f64,
    /// Any cuff separated or slipped.
    pub warnings: Vec<String>,
}

#[derive(Debug, Serialize)]
pub struct LoadCaseCuffSummary {
    pub name: String,
    pub peak_pressure_kpa: f64,
    pub p95_pressure_kpa: f64,
    pub mean_active_pressure_kpa: f64,
    pub active_area_fraction: f64,
    pub contact_force_n: f64,
    pub cop_mm: Option<[f64; 2]>,
    pub cop_shift_mm: Option<[f64; 2]>,
    /// The map under the load against the injury and comfort limits.
    pub limits: CuffLimitsSummary,
    pub separated: bool,
    pub friction_utilisation: f64,
    pub slip_area_fraction: f64,
    pub slipped: bool,
}

#[derive(Debug, Serialize)]
pub struct VariabilitySummary {
    pub cuff: String,
    /// Sample variance of the CoP `[arc, axial]` over the load cases (mm²).
    pub cop_variance_mm2: [f64; 2],
    pub active_area_variance: f64,
}

#[derive(Debug, Serialize)]
pub struct SpringModelSummary {
    pub axis: &'static str,
    /// The fits (SI: N/m, m, N), or why they could not be made.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub models: Option<SpringModels>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The perfectly coupled (rigid) model under each load case's force along this axis.
    pub perfectly_coupled: Vec<RigidComparison>,
}

#[derive(Debug, Serialize)]
pub struct RigidComparison {
    pub load_case: String,
    #[serde(flatten)]
    pub comparison: PerfectlyCoupled,
}

#[derive(Debug, Serialize)]
pub struct SpringCurveSummary {
    pub axis: &'static str,
    /// `mm` or `deg`.
    pub unit: &'static str,
    /// Tangent stiffness at the secured state (N/mm, or N·m/deg).
    /// `None` when no point of the sweep could be evaluated (a strap unroutable throughout).
    pub stiffness_at_zero: Option<f64>,
    /// Where a cuff loses all contact, on the positive and negative side.
    pub cuff_separation: [Option<f64>; 2],
    /// Where a strap goes slack, on the positive and negative side.
    pub strap_slack: [Option<f64>; 2],
}

#[derive(Debug, Serialize)]
pub struct CuffSummary {
    pub name: String,
    /// The foundation rung used (`Winkler`, `Pasternak`, `LayeredElastic`, `HalfSpace`).
    pub model: String,
    /// Why that rung: the scene asked for it, or the validity rule `Auto` applied.
    pub model_reason: String,
    pub peak_pressure_kpa: f64,
    pub peak_pressure_mmhg: f64,
    pub p95_pressure_kpa: f64,
    pub mean_active_pressure_kpa: f64,
    pub active_area_fraction: f64,
    pub active_area_mm2: f64,
    /// Area fraction above the 32 mmHg (4.3 kPa) capillary closing pressure.
    pub area_fraction_above_4_3_kpa: f64,
    /// Area above each injury and comfort threshold and the worst margin (`docs/limits.md`).
    pub limits: CuffLimitsSummary,
    /// Magnitude of the resultant force of the foam on the limb (N).
    pub contact_force_n: f64,
    pub contact_force_vec_n: [f64; 3],
    /// Sum of the cells' normal forces (N); larger than the resultant on a curved cuff.
    pub normal_force_sum_n: f64,
    /// Centre of pressure `[arc, axial]` from the cuff's centre line and mid-plane (mm).
    pub cop_mm: Option<[f64; 2]>,
    pub foundation_modulus_mpa_per_mm: f64,
    pub max_compression_strain: f64,
    pub cells: [usize; 2],
    /// A floating clamp shell (pressed on by its strap) rather than a shell fixed to the exo.
    pub floating: bool,
    /// For a floating clamp: how far its strap moved it from the mounted position `[x, y]` (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clamp_offset_mm: Option<[f64; 2]>,
    /// With bones: the peak skin pressure where the tissue under the cell is thinner than 15 mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_over_bone_kpa: Option<f64>,
    /// With bones: the peak skin pressure elsewhere.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_elsewhere_kpa: Option<f64>,
    /// On the soft-tissue rung: the tissue's own load at the cuff's mid-plane.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deep_tissue: Option<DeepTissueSummary>,
    /// On the soft-tissue rung, the peak cell on the cuff's trim line (an edge that bears):
    /// there the pressure concentrates and its peak grows with finer cells (written only when
    /// true).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub peak_on_trim_line: bool,
}

/// Whether a soft-tissue cuff's peak is on its trim line ([`CuffSummary`]): the trim line's
/// largest pressure is the map's peak.
fn peak_on_trim_line(c: &cuff_strap::solution::CuffResult) -> bool {
    c.deep_tissue.is_some() && c.metrics.peak_pa > 0.0 && c.trim_line_peak_pa() == c.metrics.peak_pa
}

/// The tissue's own answers under a soft-tissue cuff (limb frame, mm).
#[derive(Debug, Serialize)]
pub struct DeepTissueSummary {
    /// The largest compressive stress on a bone's surface (kPa): deep tissue is injured first
    /// near bone, where the skin pressure understates the load.
    pub bone_pressure_kpa: f64,
    pub bone_pressure_mmhg: f64,
    /// Its ratio to the cuff's peak skin pressure.
    pub bone_to_skin_peak_ratio: f64,
    pub bone: String,
    pub bone_pressure_at_mm: [f64; 3],
    /// The largest compressive principal strain in the tissue, and where.
    pub max_compressive_strain: f64,
    pub max_compressive_strain_at_mm: [f64; 3],
    /// The DTI threshold at the wear time, and threshold − bone pressure (kPa; < 0: exceeded).
    pub dti_threshold_kpa: f64,
    pub dti_margin_kpa: f64,
}

#[derive(Debug, Serialize)]
pub struct StrapSummary {
    pub name: String,
    pub tension_n: f64,
    /// The strap's net pull: on the limb, or on its clamp shell when `over_clamp` names one.
    pub net_force_n: [f64; 3],
    /// Skin pressure under the strap; 0 over a clamp shell (the strap does not touch the skin).
    pub skin_pressure_kpa: f64,
    pub skin_pressure_mmhg: f64,
    /// The floating clamp shell the strap closes over.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub over_clamp: Option<String>,
    /// Over a clamp: a leg from an anchor to the clamp crosses the limb's outline (it would press
    /// on the skin, which the model leaves out).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub leg_on_skin: bool,
}

fn v3(v: cuff_geometry::math::Vec3, f: impl Fn(f64) -> f64) -> [f64; 3] {
    [f(v.x), f(v.y), f(v.z)]
}

pub fn build(scene_name: &str, sol: &Solution, total_cells: usize, solve_seconds: f64) -> Summary {
    let rot = sol.pose.rotation();
    Summary {
        scene: scene_name.to_string(),
        converged: sol.converged(),
        status: status_name(sol.status),
        contact_failure: sol.contact_failure.as_ref().map(ToString::to_string),
        held: sol.held,
        equilibrium_residual_n: sol.residual_n.is_finite().then_some(sol.residual_n),
        newton_iterations: sol.iterations,
        limb_displacement_mm: v3(sol.displacement_m(), mm),
        limb_rotation_deg: v3(rot, f64::to_degrees),
        first_contact_offset_mm: v3(sol.placement_m, mm),
        initial_overlap_mm: mm(sol.initial_overlap_m),
        limits: sol
            .cuffs
            .first()
            .map(|c| LimitsSummary::at(c.limits.wear_time_s)),
        cuffs: sol
            .cuffs
            .iter()
            .zip(&sol.models)
            .map(|(c, choice)| {
                let m = &c.metrics;
                CuffSummary {
                    name: c.name.clone(),
                    model: choice.model.name().to_string(),
                    model_reason: choice.to_string(),
                    peak_pressure_kpa: kpa(m.peak_pa),
                    peak_pressure_mmhg: mmhg(m.peak_pa),
                    p95_pressure_kpa: kpa(m.p95_pa),
                    mean_active_pressure_kpa: kpa(m.mean_active_pa),
                    active_area_fraction: m.active_area_fraction,
                    active_area_mm2: m.active_area_m2 * 1e6,
                    area_fraction_above_4_3_kpa: m.fraction_above_threshold,
                    limits: (&c.limits).into(),
                    contact_force_n: m.force_n.norm(),
                    contact_force_vec_n: v3(m.force_n, |x| x),
                    normal_force_sum_n: m.normal_force_sum_n,
                    cop_mm: m.cop_m.map(|[s, z]| [mm(s), mm(z)]),
                    foundation_modulus_mpa_per_mm: c.k_pa_per_m * 1e-9,
                    max_compression_strain: c.max_strain,
                    cells: [c.grid.n_arc, c.grid.n_axial],
                    floating: c.clamp_offset_m.is_some(),
                    clamp_offset_mm: c.clamp_offset_m.map(|d| [mm(d.x), mm(d.y)]),
                    peak_over_bone_kpa: None,
                    peak_elsewhere_kpa: None,
                    deep_tissue: c.deep_tissue.as_ref().map(|d| DeepTissueSummary {
                        bone_pressure_kpa: kpa(d.bone_pressure_pa),
                        bone_pressure_mmhg: mmhg(d.bone_pressure_pa),
                        bone_to_skin_peak_ratio: if m.peak_pa > 0.0 {
                            d.bone_pressure_pa / m.peak_pa
                        } else {
                            0.0
                        },
                        bone: d.bone.clone(),
                        bone_pressure_at_mm: v3(d.bone_pressure_at_m, mm),
                        max_compressive_strain: d.max_compressive_strain,
                        max_compressive_strain_at_mm: v3(d.strain_at_m, mm),
                        dti_threshold_kpa: dti_threshold_pa(c.limits.wear_time_s) / 1e3,
                        dti_margin_kpa: kpa(d.dti_margin_pa(c.limits.wear_time_s)),
                    }),
                    peak_on_trim_line: peak_on_trim_line(c),
                }
            })
            .collect(),
        straps: sol
            .straps
            .iter()
            .map(|s| StrapSummary {
                name: s.name.clone(),
                tension_n: s.tension_n,
                net_force_n: v3(s.force_n, |x| x),
                skin_pressure_kpa: kpa(s.skin_pressure_pa),
                skin_pressure_mmhg: mmhg(s.skin_pressure_pa),
                over_clamp: s.clamp.clone(),
                leg_on_skin: s.leg_on_skin,
            })
            .collect(),
        load_cases: sol.load_cases.iter().map(load_case_summary).collect(),
        unsolved_load_cases: sol
            .unsolved_load_cases
            .iter()
            .map(|u| UnsolvedLoadCaseSummary {
                name: u.name.clone(),
                status: status_name(u.status),
                contact_failure: u.contact_failure.as_ref().map(ToString::to_string),
            })
            .collect(),
        load_case_variability: sol
            .variability
            .iter()
            .zip(&sol.cuffs)
            .map(|(v, c)| VariabilitySummary {
                cuff: c.name.clone(),
                cop_variance_mm2: [v.cop_variance_m2[0] * 1e6, v.cop_variance_m2[1] * 1e6],
                active_area_variance: v.active_area_variance,
            })
            .collect(),
        spring_curves: sol.spring_curves.iter().map(spring_summary).collect(),
        spring_models: sol.spring_models.iter().map(spring_model_summary).collect(),
        // filled by `cuff run` (run/mod.rs) from crate::run::sensors (needs the scene's sensors)
        sensors: Vec::new(),
        total_cells,
        solve_seconds,
        scan: None,
        // filled by `cuff run` (run/mod.rs) from crate::run::gait_out (needs the sensors' outputs)
        gait: None,
    }
}

/// One curve's fits as the summary writes them (the fits were made by the solve).
/// The page view of `sol` with a summary of its own (no sensors, no timing): for designs that
/// `cuff run` did not solve (optimise's before and after, the studio's).
pub(crate) fn design_view(scene: &Scene, sol: &Solution) -> DesignView {
    let sum = build(&scene.name, sol, scene.total_cells(), 0.0);
    let tissue: Vec<Option<Vec<Option<f64>>>> = sol
        .cuffs
        .iter()
        .map(|c| cuff_strap::tissue::tissue_under_cells(scene, c, &sol.pose))
        .collect();
    DesignView::new(scene, sol, &sum, &tissue)
}

fn spring_model_summary(f: &SpringModelFit) -> SpringModelSummary {
    SpringModelSummary {
        axis: dof_name(f.axis),
        models: f.models.as_ref().ok().copied(),
        error: f.models.as_ref().err().map(|e| e.to_string()),
        perfectly_coupled: f
            .perfectly_coupled
            .iter()
            .map(|r| RigidComparison {
                load_case: r.load_case.clone(),
                comparison: r.comparison,
            })
            .collect(),
    }
}

fn spring_summary(c: &SpringCurve) -> SpringCurveSummary {
    let (unit, d, k): (&'static str, fn(f64) -> f64, f64) = if c.rotational() {
        ("deg", f64::to_degrees, 1.0f64.to_radians())
    } else {
        ("mm", mm, 1e-3)
    };
    // the sweep is symmetric with an odd point count: its middle point is the secured state
    let mid = c.points.get(c.points.len() / 2);
    SpringCurveSummary {
        axis: c.axis_name(),
        unit,
        stiffness_at_zero: mid.map(|p| p.stiffness * k),
        cuff_separation: [c.cuff_separation[0].map(d), c.cuff_separation[1].map(d)],
        strap_slack: [c.strap_slack[0].map(d), c.strap_slack[1].map(d)],
    }
}

fn load_case_summary(l: &LoadCaseResult) -> LoadCaseSummary {
    let mut warnings = Vec::new();
    let cuffs = l
        .cuffs
        .iter()
        .map(|c| {
            let m = &c.result.metrics;
            if c.separated {
                warnings.push(format!(
                    "cuff {} SEPARATED: it lost contact entirely",
                    c.result.name
                ));
            }
            if c.slipped {
                warnings.push(format!(
                    "cuff {} SLIPPED: friction cannot hold the axial/torsion load (migration)",
                    c.result.name
                ));
            }
            LoadCaseCuffSummary {
                name: c.result.name.clone(),
                peak_pressure_kpa: kpa(m.peak_pa),
                p95_pressure_kpa: kpa(m.p95_pa),
                mean_active_pressure_kpa: kpa(m.mean_active_pa),
                active_area_fraction: m.active_area_fraction,
                contact_force_n: m.force_n.norm(),
                cop_mm: m.cop_m.map(|[s, z]| [mm(s), mm(z)]),
                cop_shift_mm: c.cop_shift_m.map(|[s, z]| [mm(s), mm(z)]),
                limits: (&c.result.limits).into(),
                separated: c.separated,
                friction_utilisation: c.friction_utilisation,
                slip_area_fraction: c.slip_area_fraction,
                slipped: c.slipped,
            }
        })
        .collect();
    if l.status != SolveStatus::Converged {
        warnings.push(format!(
            "{} (residual {})",
            status_name(l.status),
            residual_text(l.residual_n.is_finite().then_some(l.residual_n))
        ));
    }
    let a = l.applied;
    LoadCaseSummary {
        name: l.name.clone(),
        converged: l.status == SolveStatus::Converged,
        status: status_name(l.status),
        equilibrium_residual_n: l.residual_n.is_finite().then_some(l.residual_n),
        limb_displacement_mm: v3(l.displacement_m, mm),
        limb_rotation_deg: v3(l.rotation_rad, f64::to_degrees),
        applied_force_n: [a[0], a[1], a[2]],
        applied_moment_nm: [a[3], a[4], a[5]],
        cuffs,
        strap_tensions_n: l.strap_tensions_n.clone(),
        friction_holds: l.friction.holds,
        axial_slide_mm: mm(l.friction.axial_slide_m),
        twist_deg: l.friction.twist_rad.to_degrees(),
        warnings,
    }
}

pub(crate) fn residual_text(r: Option<f64>) -> String {
    match r {
        Some(r) => format!("{r:.2e} N"),
        None => "not evaluated: no force can be computed there".into(),
    }
}
