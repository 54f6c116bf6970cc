//! [`CuffContact`]: the contact of a rigid limb on one cuff's foam grid (arc length × axial
//! length) for any rung of the ladder, the one entry point the scene solve calls. The rungs'
//! grid operators live with the rungs: `elastic::grid_operator` (layered elastic and
//! half-space) and `pasternak::grid` (Pasternak/Vlasov).
//!
//! # Contact of a rigid limb on the foam (all rungs)
//!
//! Cells `i` of a regular `n_arc × n_axial` grid (arc-fastest, `i = j n_arc + i_arc`), sizes
//! `Δs × Δz`, areas `A_i`, rigid overlap `δ_i` \[m\] (positive where the undeformed foam surface
//! lies inside the limb). The foam surface deflection `u_i` (into the foam) must satisfy
//!
//! ```text
//!     u_i ≥ δ_i,    p_i ≥ 0,    p_i (u_i − δ_i) = 0.
//! ```
//!
//! * Winkler: `u_i = p_i/k`, so `p_i = k δ_i⁺`, `k = 1/Σ h/M` ([`super::winkler`]).
//! * Layered elastic / half-space: `u = C p` with the influence coefficients of
//!   `elastic::grid_operator`; solved by the projected conjugate gradient of
//!   `super::elastic::projected_cg` (Polonsky & Keer 1999) with
//!   `z_i = D − δ_i`, `D = max δ`, warm-started from the previous pressures.
//! * Pasternak: `min ½ wᵀ H w` subject to `w_i ≥ δ_i`, `H = diag(k A_i) + G L` (DESIGN §2,
//!   `pasternak::grid`); the multipliers are the cell forces, `p_i = λ_i / A_i`
//!   (`pasternak::active_set`).
//!
//! # Tangent (pressure sensitivity)
//!
//! On a fixed contact set `A` (cells with `p > 0`): Winkler `dp = k 1[δ>0] v`; elastic
//! `C_AA dp_A = v_A` (CG with the same FFT operator), `dp = 0` off `A`; Pasternak
//! `dw_A = v_A`, `H_FF dw_F = −H_FA v_A`, `dp_A = (H dw)_A / A`. Exact except where a cell
//! enters or leaves the contact (a kink of `p(δ)`).
//!
//! Units: SI (m, Pa, N).

use super::cg::{masked_cg, masked_pcg, CgWorkspace};
use super::elastic::grid_operator::GridOperator;
use super::elastic::influence::ComplianceOperator;
use super::elastic::kernel::Compliance;
use super::elastic::projected_cg::{self, Control, PcgSettings, PcgWorkspace};
use super::pasternak::active_set::{pasternak_solve, ActiveSetWorkspace};
use super::pasternak::grid::PasternakGrid;
use super::pasternak::vlasov_parameters;
use super::soft_tissue::basis::NodeBasis;
use super::soft_tissue::grid::MAX_NODES;
use super::soft_tissue::TissueGrid;
use super::winkler::winkler_modulus;
use crate::material::plane_strain_modulus;
use crate::material::Layer;
use crate::FoundationError;
use crate::Model;
use crate::SolveStatus;
use checks::{check_grid, check_layers, invalid};

mod checks;

/// Largest grid the operator accepts (cells).
pub const MAX_CELLS: usize = 4_000_000;
/// The accepted range of [`CuffSolveSettings::tolerance`]: below it the projected CG chases
/// rounding, above it the pressures are not worth having.
pub(crate) const SOLVER_TOLERANCE_RANGE: std::ops::RangeInclusive<f64> = 1e-14..=1e-2;

/// Settings of a cuff solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuffSolveSettings {
    /// Relative tolerance of the elastic projected CG (`Σ A|Δp| / Σ A p`; default 1e-8, range
    /// 1e-14..1e-2).
    pub tolerance: f64,
    /// Iteration cap of the elastic projected CG and the tangent CG solves (default 5000).
    pub max_iterations: usize,
}

impl Default for CuffSolveSettings {
    fn default() -> Self {
        Self {
            tolerance: projected_cg::DEFAULT_TOLERANCE,
            max_iterations: projected_cg::DEFAULT_MAX_ITERATIONS,
        }
    }
}

/// How a cuff solve went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuffSolveReport {
    /// The rung that solved it.
    pub model: Model,
    /// How the solve ended.
    pub status: SolveStatus,
    /// Iterations of the rung's solver (1 for Winkler; projected-CG iterations; the Pasternak
    /// active set's CG iterations, or Clarabel's when it fell back).
    pub iterations: usize,
    /// Complementarity residual relative to the largest overlap (elastic: max |gap| on the
    /// contact set and max penetration outside it; Pasternak: the same on the polished
    /// solution, or Clarabel's primal/dual residual when polishing was not accepted;
    /// Winkler: 0).
    pub residual: f64,
    /// Cells with `p > 0`.
    pub n_active: usize,
    /// `Σ A_i p_i` \[N\].
    pub force_n: f64,
}

/// A rung on the grid, with the workspaces its solve reuses from pose to pose.
enum Rung {
    Winkler {
        k: f64,
    },
    Pasternak {
        grid: PasternakGrid,
        active_set: Box<ActiveSetWorkspace>,
    },
    Elastic {
        op: Box<GridOperator>,
        pcg: Box<PcgWorkspace>,
        /// `z_i = D − δ_i` of the last solve \[m\].
        profile: Vec<f64>,
    },
    /// The soft-tissue rung: nodal pressures, the dense Galerkin matrix, its exact LCP.
    Tissue {
        op: Box<TissueGrid>,
    },
}

/// The vectors of the tangent solves, reused from pose to pose.
#[derive(Debug, Clone, Default)]
struct TangentWorkspace {
    /// The contact set of the last solve and its complement.
    active: Vec<bool>,
    free: Vec<bool>,
    /// Pasternak: `dw` on the contact set, `H dw`, the free cells' right-hand side, `dw`.
    w_a: Vec<f64>,
    hw: Vec<f64>,
    rhs: Vec<f64>,
    dw: Vec<f64>,
    cg: CgWorkspace,
    line: Vec<f64>,
}

/// Contact of a rigid limb on one cuff's foam grid, for one rung of the ladder. Built once per
/// cuff (influence coefficients, FFT plans, workspaces); [`CuffContact::solve`] is called per
/// pose and warm-starts from the previous pressures. Once built, a solve and a tangent
/// allocate nothing (the Pasternak rung's interior-point fallback excepted: Clarabel builds
/// its own problem).
pub struct CuffContact {
    model: Model,
    n_arc: usize,
    n_axial: usize,
    rung: Rung,
    settings: CuffSolveSettings,
    /// Pressures of the last solve \[Pa\].
    last_pressure: Vec<f64>,
    /// Areas of the last solve \[m²\].
    last_areas: Vec<f64>,
    /// Overlap of the last solve \[m\].
    last_overlap: Vec<f64>,
    /// Pasternak: the foam surface deflection `w` of the last solve \[m\] and the last tangent
    /// solutions `dw` per direction, the CG starting points of the next ones.
    last_deflection: Vec<f64>,
    last_tangents: Vec<Vec<f64>>,
    tangent: TangentWorkspace,
}

/// The rung `model` on the grid, with its operator (checked layers and grid).
fn build_rung(
    model: Model,
    layers: &[Layer],
    (n_arc, n_axial): (usize, usize),
    (ds, dz): (f64, f64),
) -> Result<Rung, FoundationError> {
    let elastic = |c: Compliance| Rung::Elastic {
        op: Box::new(GridOperator::new(&c, ds, dz, n_arc, n_axial)),
        pcg: Box::default(),
        profile: vec![0.0; n_arc * n_axial],
    };
    Ok(match model {
        Model::Auto => {
            return Err(FoundationError::Unsupported {
                model: "Auto".into(),
                reason: "a cuff contact is built for a rung; resolve Auto first (auto_model)"
                    .into(),
            })
        }
        Model::Winkler => Rung::Winkler {
            k: winkler_modulus(layers),
        },
        Model::Pasternak => {
            let (k, g_s) = vlasov_parameters(layers);
            Rung::Pasternak {
                grid: PasternakGrid {
                    n_arc,
                    n_axial,
                    k,
                    link_arc: g_s * dz / ds,
                    link_axial: g_s * ds / dz,
                },
                active_set: Box::default(),
            }
        }
        Model::LayeredElastic => elastic(Compliance::Layered {
            layers: layers.to_vec(),
        }),
        Model::HalfSpace => {
            // check_layers has seen at least one layer
            let top = layers[0];
            elastic(Compliance::HalfSpace {
                e_star_pa: plane_strain_modulus(top.youngs_modulus_pa, top.poisson),
            })
        }
        Model::SoftTissue => {
            return Err(FoundationError::Unsupported {
                model: "SoftTissue".into(),
                reason:
                    "the soft-tissue rung needs its tissue: build it with CuffContact::soft_tissue"
                        .into(),
            })
        }
    })
}

impl CuffContact {
    /// Build the contact of `model` (a rung, not `Auto`) for foam `layers` (top first, bonded
    /// to the rigid shell) on an `n_arc × n_axial` grid of `ds × dz` cells \[m\]. `HalfSpace`
    /// uses the top layer's `E`, `ν` as a half-space.
    pub fn new(
        model: Model,
        layers: &[Layer],
        n_arc: usize,
        n_axial: usize,
        ds: f64,
        dz: f64,
    ) -> Result<Self, FoundationError> {
        Self::with_settings(
            model,
            layers,
            n_arc,
            n_axial,
            ds,
            dz,
            CuffSolveSettings::default(),
        )
    }

    /// [`CuffContact::new`] with explicit solver settings. Refuses an empty or non-physical
    /// stack, an empty grid or one over [`MAX_CELLS`] cells, non-positive cell sizes, and
    /// settings outside their documented ranges.
    pub fn with_settings(
        model: Model,
        layers: &[Layer],
        n_arc: usize,
        n_axial: usize,
        ds: f64,
        dz: f64,
        settings: CuffSolveSettings,
    ) -> Result<Self, FoundationError> {
        check_layers(layers)?;
        let n = check_grid((n_arc, n_axial), (ds, dz), &settings)?;
        let rung = build_rung(model, layers, (n_arc, n_axial), (ds, dz))?;
        Ok(Self {
            model,
            n_arc,
            n_axial,
            rung,
            settings,
            last_pressure: vec![0.0; n],
            last_areas: vec![0.0; n],
            last_overlap: vec![0.0; n],
            last_deflection: vec![0.0; n],
            last_tangents: Vec::new(),
            tangent: TangentWorkspace::default(),
        })
    }

    /// The soft-tissue rung (module docs of [`super::soft_tissue`]): foam `layers` (top first)
    /// as Winkler springs in series with the tissue's compliance on the arc nodes `tissue`, on
    /// an `n_arc × n_axial` grid of cells of areas `areas_m2` and rows `dz` long \[m\], with a
    /// node every `spacing` cells (arc, axial; at most [`super::soft_tissue::grid::MAX_NODES`]
    /// nodes: see [`super::soft_tissue::grid::node_spacing`]), the limb repeating along the axis
    /// no sooner than `min_period_m` \[m\]. The solves' areas must be these.
    pub fn soft_tissue(
        layers: &[Layer],
        tissue: &cuff_tissue::CellCompliance,
        (n_arc, n_axial, dz): (usize, usize, f64),
        spacing: (usize, usize),
        areas_m2: &[f64],
        min_period_m: f64,
        settings: CuffSolveSettings,
    ) -> Result<Self, FoundationError> {
        check_layers(layers)?;
        let ds = areas_m2.first().map_or(0.0, |a| a / dz);
        let n = check_grid((n_arc, n_axial), (ds, dz), &settings)?;
        if !(min_period_m.is_finite() && min_period_m > 0.0) {
            return Err(invalid(
                "min_period",
                min_period_m,
                "positive and finite [m]",
            ));
        }
        if areas_m2.len() != n || areas_m2.iter().any(|a| !(a.is_finite() && *a > 0.0)) {
            return Err(invalid(
                "areas",
                areas_m2.len() as f64,
                &format!("one positive, finite area per cell ({n} cells)"),
            ));
        }
        let nodes = (
            NodeBasis::new(n_arc, spacing.0).nodes,
            NodeBasis::new(n_axial, spacing.1).nodes,
        );
        if tissue.n != nodes.0 || nodes.0 * nodes.1 > MAX_NODES {
            return Err(invalid(
                "tissue nodes",
                tissue.n as f64,
                &format!(
                    "the arc basis's {} nodes, and at most {MAX_NODES} nodes in all ({} here)",
                    nodes.0,
                    nodes.0 * nodes.1
                ),
            ));
        }
        let op = TissueGrid::new(
            tissue,
            (n_arc, n_axial, dz),
            spacing,
            areas_m2,
            winkler_modulus(layers),
            min_period_m,
        );
        Ok(Self {
            model: Model::SoftTissue,
            n_arc,
            n_axial,
            rung: Rung::Tissue { op: Box::new(op) },
            settings,
            last_pressure: vec![0.0; n],
            last_areas: vec![0.0; n],
            last_overlap: vec![0.0; n],
            last_deflection: vec![0.0; n],
            last_tangents: Vec::new(),
            tangent: TangentWorkspace::default(),
        })
    }

    /// The soft-tissue rung's axial period \[m\]; `None` on other rungs.
    pub fn tissue_period_m(&self) -> Option<f64> {
        match &self.rung {
            Rung::Tissue { op } => Some(op.period_m()),
            _ => None,
        }
    }

    /// On the soft-tissue rung, solve from now on with the foam modulus `k` \[Pa/m\] (a
    /// viscous foam's step law `p = k̂ ⟨δ − δ_f⟩₊`: the caller passes `k̂` here and `δ − δ_f` as
    /// the overlap); false, and nothing changed, on other rungs.
    pub fn set_tissue_foam_modulus(&mut self, k_pa_per_m: f64) -> bool {
        match &mut self.rung {
            Rung::Tissue { op } => {
                op.set_foam_modulus(k_pa_per_m);
                true
            }
            _ => false,
        }
    }

    /// The rung this contact solves.
    pub fn model(&self) -> Model {
        self.model
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.n_arc * self.n_axial
    }

    /// True for a grid without cells (never, after a successful [`CuffContact::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn check_field(&self, what: &str, v: &[f64], positive: bool) -> Result<(), FoundationError> {
        let n = self.len();
        if v.len() != n {
            return Err(invalid(
                what,
                v.len() as f64,
                &format!("one value per cell ({n} cells)"),
            ));
        }
        if let Some(&bad) = v
            .iter()
            .find(|x| !x.is_finite() || (positive && **x <= 0.0))
        {
            return Err(invalid(
                what,
                bad,
                if positive {
                    "positive and finite in every cell"
                } else {
                    "finite in every cell"
                },
            ));
        }
        Ok(())
    }

    /// Pressures \[Pa\] for the overlap field `overlap_m` \[m\] on cells of area `areas_m2` \[m²\]
    /// (module docs), warm-started from the previous call. `Err` only for a wrong call
    /// (lengths, non-finite values, non-positive areas); a solver that stops early is a status
    /// (the elastic projected CG after `settings.max_iterations`, the Pasternak active set after
    /// its passes and CG budget, with the residual).
    pub fn solve(
        &mut self,
        overlap_m: &[f64],
        areas_m2: &[f64],
        pressures_pa: &mut [f64],
    ) -> Result<CuffSolveReport, FoundationError> {
        self.check_field("overlap", overlap_m, false)?;
        self.check_field("areas", areas_m2, true)?;
        let n = self.len();
        if pressures_pa.len() != n {
            return Err(invalid(
                "pressures",
                pressures_pa.len() as f64,
                &format!("one value per cell ({n} cells)"),
            ));
        }
        // every field now has one value per cell, so the rungs index them freely
        self.last_areas.copy_from_slice(areas_m2);
        self.last_overlap.copy_from_slice(overlap_m);
        let d_max = overlap_m.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let mut report = CuffSolveReport {
            model: self.model,
            status: SolveStatus::NoContact,
            iterations: 0,
            residual: 0.0,
            n_active: 0,
            force_n: 0.0,
        };
        if d_max <= 0.0 {
            pressures_pa.iter_mut().for_each(|p| *p = 0.0);
            self.last_pressure.iter_mut().for_each(|p| *p = 0.0);
            return Ok(report);
        }
        (report.status, report.iterations, report.residual) =
            self.solve_rung((overlap_m, areas_m2, d_max), pressures_pa)?;
        self.last_pressure.copy_from_slice(pressures_pa);
        report.n_active = pressures_pa.iter().filter(|&&p| p > 0.0).count();
        report.force_n = areas_m2
            .iter()
            .zip(pressures_pa.iter())
            .map(|(a, p)| a * p)
            .sum();
        if report.n_active == 0 {
            report.status = SolveStatus::NoContact;
        }
        Ok(report)
    }

    /// The rung's solve for a checked field that touches (`d_max > 0`): (status, iterations,
    /// residual), pressures into `pressures_pa`.
    fn solve_rung(
        &mut self,
        (overlap_m, areas_m2, d_max): (&[f64], &[f64], f64),
        pressures_pa: &mut [f64],
    ) -> Result<(SolveStatus, usize, f64), FoundationError> {
        match &mut self.rung {
            Rung::Winkler { k } => {
                for (p, &d) in pressures_pa.iter_mut().zip(overlap_m) {
                    *p = *k * d.max(0.0);
                }
                Ok((SolveStatus::Converged, 1, 0.0))
            }
            Rung::Elastic { op, pcg, profile } => Ok(pcg_solve(
                op.as_mut(),
                (overlap_m, areas_m2, d_max),
                (profile, pcg),
                &self.last_pressure,
                &self.settings,
                pressures_pa,
            )),
            Rung::Tissue { op } => Ok(op.solve(
                (overlap_m, areas_m2, d_max),
                self.settings.max_iterations,
                pressures_pa,
            )),
            Rung::Pasternak { grid, active_set } => pasternak_solve(
                grid,
                (overlap_m, areas_m2, d_max),
                &self.last_pressure,
                &mut self.last_deflection,
                pressures_pa,
                active_set,
            ),
        }
    }

    /// Tangent of the last [`CuffContact::solve`]: for each overlap-derivative field in
    /// `directions` (one per pose DOF, `∂δ_i/∂q_k`), the pressure response `∂p/∂q_k` [Pa per
    /// unit of `q_k`] on the fixed contact set of that solve (module docs), written into `out`
    /// (resized to one field per cell). The caller forms `∂F/∂q_k = Σ A_i n_i ∂p_i/∂q_k`.
    /// Each CG runs at most `settings.max_iterations` iterations and stops with its last
    /// iterate.
    pub fn pressure_sensitivity(
        &mut self,
        directions: &[Vec<f64>],
        out: &mut Vec<Vec<f64>>,
    ) -> Result<(), FoundationError> {
        let n = self.len();
        for d in directions {
            self.check_field("direction", d, false)?;
        }
        out.resize(directions.len(), Vec::new());
        if self.last_tangents.len() != directions.len() {
            self.last_tangents = vec![vec![0.0; n]; directions.len()];
        }
        if let Rung::Tissue { op } = &mut self.rung {
            // one blocked back-substitution for every direction
            for dp in out.iter_mut() {
                dp.clear();
                dp.resize(n, 0.0);
            }
            op.tangents(&self.last_areas, directions, out);
            return Ok(());
        }
        let ws = &mut self.tangent;
        ws.active.clear();
        ws.active
            .extend(self.last_pressure.iter().map(|&p| p > 0.0));
        let max_it = self.settings.max_iterations;
        for ((v, dp), start) in directions
            .iter()
            .zip(out.iter_mut())
            .zip(self.last_tangents.iter_mut())
        {
            dp.clear();
            dp.resize(n, 0.0);
            match &mut self.rung {
                Rung::Winkler { k } => {
                    for i in 0..n {
                        if self.last_overlap[i] > 0.0 {
                            dp[i] = *k * v[i];
                        }
                    }
                }
                Rung::Elastic { op, .. } => elastic_tangent(op.as_mut(), v, dp, max_it, ws),
                Rung::Tissue { .. } => {} // all directions at once, above
                Rung::Pasternak { grid, .. } => {
                    pasternak_tangent(grid, &self.last_areas, (v, dp, start), max_it, ws)
                }
            }
        }
        Ok(())
    }
}

/// `C_AA dp_A = v_A` by Jacobi-preconditioned CG with the FFT operator, `dp = 0` off the
/// contact set `ws.active` (module docs).
fn elastic_tangent(
    op: &mut dyn ComplianceOperator,
    v: &[f64],
    dp: &mut [f64],
    max_iterations: usize,
    ws: &mut TangentWorkspace,
) {
    ws.line.clear();
    ws.line.extend((0..v.len()).map(|i| op.diagonal(i)));
    let diag = std::mem::take(&mut ws.line);
    for i in 0..v.len() {
        if ws.active[i] {
            dp[i] = v[i] / diag[i];
        }
    }
    masked_cg(
        |x, y| op.apply(x, y),
        &|i| diag[i],
        (&ws.active, v, dp),
        max_iterations,
        &mut ws.cg,
    );
    ws.line = diag;
}

/// The projected CG of the elastic and soft-tissue rungs on `op`, warm-started from `last`:
/// (status, iterations, residual), pressures into `pressures_pa`.
fn pcg_solve(
    op: &mut dyn ComplianceOperator,
    (overlap_m, areas_m2, d_max): (&[f64], &[f64], f64),
    (profile, pcg): (&mut [f64], &mut PcgWorkspace),
    last: &[f64],
    settings: &CuffSolveSettings,
    pressures_pa: &mut [f64],
) -> (SolveStatus, usize, f64) {
    for (z, d) in profile.iter_mut().zip(overlap_m) {
        *z = d_max - d;
    }
    let sol = projected_cg::solve_in(
        op,
        areas_m2,
        profile,
        Control::Depth { approach_m: d_max },
        PcgSettings {
            tolerance: settings.tolerance,
            max_iterations: settings.max_iterations,
        },
        Some(last),
        pcg,
    );
    pressures_pa.copy_from_slice(&pcg.pressure);
    (sol.status, sol.iterations, sol.residual)
}

/// `dw_A = v_A`; `H_FF dw_F = −H_FA v_A` (line-preconditioned CG from the last tangent along
/// this direction, `start`, which it updates); `dp_A = (H dw)_A / A` (module docs).
fn pasternak_tangent(
    grid: &PasternakGrid,
    areas: &[f64],
    (v, dp, start): (&[f64], &mut [f64], &mut [f64]),
    max_iterations: usize,
    ws: &mut TangentWorkspace,
) {
    let n = v.len();
    let TangentWorkspace {
        active,
        free,
        w_a,
        hw,
        rhs,
        dw,
        cg,
        line,
    } = ws;
    for vec in [&mut *w_a, &mut *hw, &mut *rhs, &mut *dw] {
        vec.resize(n, 0.0);
    }
    free.clear();
    free.extend(active.iter().map(|a| !a));
    for i in 0..n {
        w_a[i] = if active[i] { v[i] } else { 0.0 };
    }
    grid.apply(areas, w_a, hw);
    for i in 0..n {
        rhs[i] = if free[i] { -hw[i] } else { 0.0 };
    }
    let w_f = start;
    masked_pcg(
        |x, y| grid.apply(areas, x, y),
        |r, z| grid.line_precondition(areas, (free, r, z), line),
        (free, rhs, w_f),
        max_iterations,
        cg,
    );
    for i in 0..n {
        dw[i] = w_a[i] + w_f[i];
    }
    grid.apply(areas, dw, hw);
    for i in 0..n {
        if active[i] {
            dp[i] = hw[i] / areas[i];
        }
    }
}
