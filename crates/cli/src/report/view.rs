//! What the page shows of one solved design, as data for its script: the summary (without its
//! timings, so the same inputs give the same bytes), every cuff's cells as in its CSV, the
//! painted skin mesh with the cell under each vertex, and the spring curves and gait series.

use crate::view3d::{paint, surface::LimbMesh};
use cuff_strap::scene::Scene;
use cuff_strap::solution::{dof_name, Solution, SpringCurve};
use serde::Serialize;

/// One design as the page's script reads it (units in the field names).
#[derive(Debug, Serialize)]
pub(crate) struct DesignView {
    /// `summary.json`'s content, its `*_seconds` timings left out.
    pub summary: serde_json::Value,
    pub cuffs: Vec<CuffCells>,
    pub limb: LimbView,
    pub spring_curves: Vec<CurveView>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait: Option<GaitView>,
    /// The thresholds the summary is judged against.
    pub thresholds: Thresholds,
}

/// A cuff's cells, arc-fastest, with the values of its `pressure_<cuff>.csv` row by row.
#[derive(Debug, Serialize)]
pub(crate) struct CuffCells {
    pub name: String,
    pub n_arc: usize,
    pub n_axial: usize,
    pub arc_mm: Vec<f64>,
    pub axial_mm: Vec<f64>,
    /// Cell centres `[x, y, z]` in the exo frame, as the CSV's `x_mm, y_mm, z_mm`.
    pub centre_mm: Vec<[f64; 3]>,
    pub pressure_kpa: Vec<f64>,
    /// The tissue from skin to bone under each cell (`null` where the normal meets no bone);
    /// absent when the limb has no bones.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tissue_mm: Option<Vec<Option<f64>>>,
}

/// The skin mesh in the limb frame (mm), flattened for a WebGL buffer, with the cell under
/// each vertex (`cuff = −1` where none).
#[derive(Debug, Serialize)]
pub(crate) struct LimbView {
    pub positions_mm: Vec<f32>,
    pub triangles: Vec<u32>,
    pub cuff: Vec<i32>,
    pub cell: Vec<i32>,
}

/// A spring curve: displacement (mm or deg) against restoring force (N or N·m).
#[derive(Debug, Serialize)]
pub(crate) struct CurveView {
    pub axis: &'static str,
    pub displacement_unit: &'static str,
    pub force_unit: &'static str,
    pub displacement: Vec<f64>,
    pub force: Vec<f64>,
}

/// The gait sequence's per-step series.
#[derive(Debug, Serialize)]
pub(crate) struct GaitView {
    pub time_s: Vec<f64>,
    /// Per cuff, the peak pressure at each step (kPa).
    pub peak_kpa: Vec<Vec<f64>>,
    /// Per strap, the larger end tension at each step (N).
    pub strap_tension_n: Vec<Vec<f64>>,
}

/// The limits a design is judged against (kPa).
#[derive(Debug, Serialize)]
pub(crate) struct Thresholds {
    /// Pain onset: the optimiser's default peak limit.
    pub max_peak_kpa: f64,
    /// The same limit for the skin under a strap.
    pub max_strap_skin_kpa: f64,
    /// The sustained capillary closing pressure (32 mmHg).
    pub capillary_kpa: f64,
}

/// The thresholds in force.
fn thresholds() -> Thresholds {
    use cuff_optimise::objective::{
        DEFAULT_MAX_PEAK_PRESSURE_KPA, DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA,
    };
    Thresholds {
        max_peak_kpa: DEFAULT_MAX_PEAK_PRESSURE_KPA,
        max_strap_skin_kpa: DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA,
        capillary_kpa: CAPILLARY_KPA,
    }
}

/// 32 mmHg in kPa, the level `area_fraction_above_4_3_kpa` counts from.
const CAPILLARY_KPA: f64 = 4.3;

impl DesignView {
    /// The view of `sol`, solved from `scene`, with its summary (`summary.json`'s content, which
    /// `cuff run` builds in `run/summary.rs`) and per-cuff tissue.
    pub(crate) fn new<S: Serialize>(
        scene: &Scene,
        sol: &Solution,
        sum: &S,
        tissue: &[Option<Vec<Option<f64>>>],
    ) -> DesignView {
        DesignView {
            summary: without_timings(serde_json::to_value(sum).unwrap_or_default()),
            cuffs: sol
                .cuffs
                .iter()
                .zip(tissue.iter().chain(std::iter::repeat(&None)))
                .map(|(c, t)| cuff_cells(c, t.as_deref()))
                .collect(),
            limb: limb_view(scene, sol),
            spring_curves: sol.spring_curves.iter().map(curve_view).collect(),
            gait: sol.gait.as_ref().map(gait_view),
            thresholds: thresholds(),
        }
    }
}

/// `v` with every timing key (`*_seconds`, `*_seconds_per_*`) removed, at any depth.
pub(crate) fn without_timings(v: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Object(m) => Value::Object(
            m.into_iter()
                .filter(|(k, _)| !(k.ends_with("_seconds") || k.contains("_seconds_")))
                .map(|(k, v)| (k, without_timings(v)))
                .collect(),
        ),
        Value::Array(a) => Value::Array(a.into_iter().map(without_timings).collect()),
        other => other,
    }
}

fn cuff_cells(c: &cuff_strap::solution::CuffResult, tissue: Option<&[Option<f64>]>) -> CuffCells {
    let cells = &c.grid.cells;
    CuffCells {
        name: c.name.clone(),
        n_arc: c.grid.n_arc,
        n_axial: c.grid.n_axial,
        arc_mm: cells.iter().map(|k| k.arc_m * 1e3).collect(),
        axial_mm: cells.iter().map(|k| k.axial_m * 1e3).collect(),
        centre_mm: cells
            .iter()
            .map(|k| [k.centre.x * 1e3, k.centre.y * 1e3, k.centre.z * 1e3])
            .collect(),
        pressure_kpa: c.pressures_pa.iter().map(|p| p * 1e-3).collect(),
        tissue_mm: tissue.map(|t| t.iter().map(|d| d.map(|d| d * 1e3)).collect()),
    }
}

/// The painted skin mesh ([`crate::view3d`]'s, which the `.vtp` holds).
fn limb_view(scene: &Scene, sol: &Solution) -> LimbView {
    let mesh = LimbMesh::of_limb(&scene.limb);
    let painter = paint::Painter::new(sol);
    let mut cuff = vec![-1; mesh.theta_z.len()];
    let mut cell = vec![-1; mesh.theta_z.len()];
    for (v, &(theta, z)) in mesh.theta_z.iter().enumerate().take(mesh.ring_vertices()) {
        if let Some((ci, k, _)) = painter.cell_at(theta, z) {
            cuff[v] = ci as i32;
            cell[v] = k as i32;
        }
    }
    LimbView {
        // f32 at 0.01 mm: ample for a picture, and half the text of f64
        positions_mm: mesh
            .vertices_m
            .iter()
            .flat_map(|p| [p.x, p.y, p.z])
            .map(|x| ((x * 1e5).round() * 1e-2) as f32)
            .collect(),
        triangles: mesh.triangles.iter().flatten().copied().collect(),
        cuff,
        cell,
    }
}

fn curve_view(c: &SpringCurve) -> CurveView {
    let rot = c.rotational();
    let (du, fu, scale) = if rot {
        ("deg", "N·m", 180.0 / std::f64::consts::PI)
    } else {
        ("mm", "N", 1e3)
    };
    CurveView {
        axis: dof_name(c.axis),
        displacement_unit: du,
        force_unit: fu,
        displacement: c.points.iter().map(|p| p.displacement * scale).collect(),
        force: c.points.iter().map(|p| p.force).collect(),
    }
}

fn gait_view(g: &cuff_strap::gait::GaitResult) -> GaitView {
    let n_cuffs = g.steps.first().map_or(0, |s| s.cuffs.len());
    let n_straps = g.steps.first().map_or(0, |s| s.straps.len());
    GaitView {
        time_s: g.steps.iter().map(|s| s.time_s).collect(),
        peak_kpa: (0..n_cuffs)
            .map(|k| {
                g.steps
                    .iter()
                    .map(|s| s.cuffs.get(k).map_or(0.0, |c| c.peak_pa * 1e-3))
                    .collect()
            })
            .collect(),
        strap_tension_n: (0..n_straps)
            .map(|k| {
                g.steps
                    .iter()
                    .map(|s| {
                        s.straps
                            .get(k)
                            .map_or(0.0, |t| t.tension_n[0].max(t.tension_n[1]))
                    })
                    .collect()
            })
            .collect(),
    }
}
