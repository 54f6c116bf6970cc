//! The limb pose equilibrium: Newton's method on the free generalised coordinates.
//!
//! The generalised force on the limb is `r(q) = Σ_cuffs Q_foam(q) + Σ_straps Q_strap(q) + Q_ext`
//! (each `[F; M]` about the segment origin). Free motions are the columns of a basis `B`
//! (`q = q₀ + B ξ`): translations `e_i`, and rotations about the pivot `x_p`, `[x_p × e_j; e_j]`
//! (so `u(x) = θ × (x − x_p)`). Newton solves `Bᵀ r = 0` with `Bᵀ J B Δξ = −Bᵀ r` using the
//! analytic Jacobian `J = ∂r/∂q`, a step cap (a quarter of the thinnest foam, or that over
//! [`MOMENT_ARM_M`] in rotation) and a backtracking line search on the scaled merit `½|S Bᵀ r|²`
//! (`S` divides moments by [`MOMENT_ARM_M`]), so cells entering and leaving contact between
//! iterates cannot throw the pose away. A free coordinate with neither stiffness nor load
//! (e.g. the twist of a circular limb) is indeterminate and is held.
//!
//! * [`Evaluator::evaluate`] (`evaluate.rs`): `r(q)` and `J(q)` from every cuff
//!   (Winkler, a ladder rung, or a floating clamp condensed onto the limb) and every strap, into
//!   reused buffers: nothing is allocated per evaluation.
//! * `Evaluator::equilibrate` (`newton.rs`): the Newton solve. `B` has at
//!   most six columns, so every reduced matrix is a stack `6 × 6` (unused columns zero).
//!
//! ## Budgets
//! Every loop is bounded: at most [`MAX_NEWTON_ITERATIONS`] Newton steps, each with at most
//! [`MAX_LINE_SEARCH_HALVINGS`] trials of at most [`MAX_VALLEY_CORRECTIONS`] corrections, and a
//! solve may use at most [`MAX_FOUNDATION_EVALUATIONS_PER_SOLVE`] foundation evaluations (one
//! cuff grid, or one clamp iterate, each); past that it returns
//! [`SolveStatus::MaxIterations`] with its residual.

mod evaluate;
mod newton;

pub use evaluate::Evaluation;

use crate::clamp::ClampWarm;
use crate::error::{ContactFailure, RungError, TissueRungError};
pub use crate::routing::BAND_ROUNDOFF_PER_N;
use crate::routing::{StrapLoad, Tensioning};
use crate::scene::Scene;
use cuff_foundation::ladder::cuff_contact::{CuffContact, CuffSolveSettings};
use cuff_foundation::ladder::winkler::cell_contact::ChunkSums;
use cuff_foundation::ladder::winkler::viscous::ViscousBed;
use cuff_foundation::material::Layer;
use cuff_foundation::stack::Stack;
use cuff_foundation::SolveStatus;
use cuff_foundation::{Model, ModelChoice};
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::{Mat6, Vec3, Vec6};
use cuff_geometry::pose::Pose;
use nalgebra::DMatrix;

/// Reference length that turns moments into forces in residual norms (m).
pub const MOMENT_ARM_M: f64 = 0.1;
/// Relative equilibrium tolerance on the scaled residual.
pub(crate) const RESIDUAL_REL_TOL: f64 = 1e-10;
/// Relative tolerance of the ladder's projected CG inside the pose loop.
pub(crate) const LADDER_PCG_TOL: f64 = 1e-12;
/// Equilibrium tolerance when a cuff is solved iteratively (its pressures carry the CG's
/// round-off).
pub const LADDER_RESIDUAL_REL_TOL: f64 = 1e-9;
/// Newton iterations allowed per solve.
pub const MAX_NEWTON_ITERATIONS: usize = 200;
/// Step halvings of the line search per Newton iteration.
pub const MAX_LINE_SEARCH_HALVINGS: usize = 30;
/// Stiff-direction corrections per line-search trial (see `onto_valley`).
pub const MAX_VALLEY_CORRECTIONS: usize = 8;
/// Foundation evaluations (one cuff grid or one clamp iterate each) allowed per equilibrium
/// solve: about 3.4 times the most a shipped scene's solve uses (295, the first ramp step of
/// `custom-clamp-shank` at Balanced), so only a solve that cannot converge meets it. It is
/// checked between evaluations, so a solve ends within one evaluation of it.
pub const MAX_FOUNDATION_EVALUATIONS_PER_SOLVE: usize = 1_000;
/// The Newton step cap is a quarter of the thinnest foam, but never below this (m): rolling modes
/// of a non-conforming cuff need millimetre steps even on thin foam.
pub(crate) const MIN_STEP_CAP_M: f64 = 2e-3;
/// Share of the thinnest foam a Newton step may move the limb.
pub(crate) const STEP_CAP_THICKNESSES: f64 = 0.25;
/// Force scale below which the relative tolerance is taken on this many newtons instead (N).
pub(crate) const MIN_FORCE_SCALE_N: f64 = 1e-6;
/// The straps' state for an evaluation.
#[derive(Debug, Clone, PartialEq)]
pub enum StrapMode {
    /// Being tightened: every strap pulled with this fraction of its tension.
    Ramp(f64),
    /// Fastened bands: per strap `(T_A⁰, T_B⁰, L₀)`.
    Fastened(Vec<(f64, f64, f64)>),
}

impl StrapMode {
    /// Strap `i`'s tensioning in this mode. `i` indexes `scene.straps`; a `Fastened` mode holds
    /// one band per strap ([`crate::solution::Solution::bands`] of a solution whose straps all
    /// routed, which `solve` checks before any fastened evaluation).
    fn tensioning(&self, scene: &Scene, i: usize) -> Tensioning {
        match self {
            StrapMode::Ramp(frac) => Tensioning::Tightening {
                pulled_n: scene.straps[i].tension_n * frac,
            },
            StrapMode::Fastened(b) => Tensioning::Fastened {
                t_a0_n: b[i].0,
                t_b0_n: b[i].1,
                length0_m: b[i].2,
            },
        }
    }
}

/// The outcome of one equilibrium solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium {
    /// How the solve ended.
    pub status: SolveStatus,
    /// The pose it ended on.
    pub pose: Pose,
    /// Max-norm of the scaled free residual (N; moments over [`MOMENT_ARM_M`]).
    pub residual_n: f64,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Evaluates the scene's forces, owning the cell grids and pressure buffers.
pub struct Evaluator<'a> {
    /// The scene evaluated.
    pub scene: &'a Scene,
    /// Per cuff: its cell grid (edge flare applied).
    pub grids: Vec<CellGrid>,
    /// Per cuff: the pressures of the last evaluation (Pa).
    pub pressures: Vec<Vec<f64>>,
    /// Per cuff: the rung it is solved with and why.
    pub models: Vec<ModelChoice>,
    solvers: Vec<Option<Box<LadderCuff>>>,
    /// Set when a ladder contact solve rejected its input (a bug, reported as a status), or a
    /// floating clamp's force balance failed.
    pub contact_failure: Option<ContactFailure>,
    /// Per cuff: a floating clamp's offset from its mounted position and the warm start of its
    /// next solve (unused for shells fixed to the exo).
    pub clamps: Vec<ClampWarm>,
    /// The evaluation a converged `equilibrate` ended on, with its pose: the pressure
    /// buffers hold it, so a caller needing it need not evaluate again.
    pub last_converged: Option<(Pose, Evaluation)>,
    /// Free-motion basis `B` (6 × 6; columns past `n_free` are zero).
    basis: Mat6,
    /// `(BᵀB)⁻¹ Bᵀ` (rows past `n_free` zero), to spread a Jacobian known on the free motions
    /// back to `q`.
    basis_pinv: Mat6,
    /// Residual scale per free coordinate (1 for forces, 1/L for moments; 0 past `n_free`).
    scale: Vec6,
    /// Number of free coordinates (columns of `B`).
    n_free: usize,
    max_step_m: f64,
    tol_rel: f64,
    /// Foundation evaluations so far (see [`MAX_FOUNDATION_EVALUATIONS_PER_SOLVE`]).
    pub(crate) work: usize,
    /// Per strap, reused by every evaluation: a clamp strap's load, set by its clamp's solve.
    clamp_loads: Vec<Option<StrapLoad>>,
    /// Per cuff: the Winkler contact's per-chunk partial sums, kept so that a parallel
    /// evaluation allocates nothing once they have grown.
    chunk_sums: Vec<ChunkSums>,
    /// Per cuff on the Winkler rung (or a floating clamp): a viscous bed that replaces its
    /// spring law, set by a gait sequence (`None`: the cuff's own spring law); on the
    /// soft-tissue rung, the foam in series with the tissue.
    pub(crate) beds: Vec<Option<ViscousBed>>,
}

/// A cuff solved on a rung above Winkler, with its workspaces.
struct LadderCuff {
    contact: CuffContact,
    /// The soft-tissue rung's section and transfer, for the deep-tissue answers.
    tissue: Option<Box<crate::tissue::rung::CuffTissue>>,
    overlap: Vec<f64>,
    /// The overlap less a viscous foam's unrecovered compression (a gait step's solve).
    shifted: Vec<f64>,
    d_overlap: Vec<Vec6>,
    areas: Vec<f64>,
    dirs: Vec<Vec<f64>>,
    sens: Vec<Vec<f64>>,
}

/// The ladder's stack for a cuff: its foam layers, then the limb's tissue layer (thin-layer
/// approximation: the tissue's compliance joins the stack rather than forming a second body).
pub(crate) fn ladder_layers(scene: &Scene, ci: usize) -> Vec<Layer> {
    scene.cuffs[ci]
        .foam
        .iter()
        .chain(scene.tissue.iter())
        .copied()
        .collect()
}

impl<'a> Evaluator<'a> {
    /// An evaluator for `scene`: every cuff on the Winkler rung until `set_model`.
    pub fn new(scene: &'a Scene) -> Self {
        let mut grids: Vec<CellGrid> = scene
            .cuffs
            .iter()
            .map(|c| {
                c.grid()
                    // validation sizes every cuff (n_arc ≥ 8, n_axial ≥ 2, positive arc and width)
                    // and builds a conforming cuff's grid once
                    .expect("validated scene has a non-empty grid with positive sizes")
            })
            .collect();
        for (g, c) in grids.iter_mut().zip(&scene.cuffs) {
            cuff_geometry::cuff_grid::apply_edge_flare(g, c.edge_flare_m);
        }
        let pressures = grids.iter().map(|g| vec![0.0; g.cells.len()]).collect();
        let (basis, scale, n_free) = free_basis(&scene.free, &scene.pivot_m);
        let min_foam = scene
            .cuffs
            .iter()
            .map(|c| c.foam.thickness_m())
            .fold(f64::INFINITY, f64::min);
        let n = scene.cuffs.len();
        Evaluator {
            scene,
            grids,
            pressures,
            models: vec![ModelChoice::fast_path(); n],
            solvers: (0..n).map(|_| None).collect(),
            contact_failure: None,
            clamps: vec![ClampWarm::default(); n],
            last_converged: None,
            basis_pinv: pseudo_inverse(&basis, n_free),
            basis,
            scale,
            n_free,
            max_step_m: (STEP_CAP_THICKNESSES * min_foam).max(MIN_STEP_CAP_M),
            tol_rel: RESIDUAL_REL_TOL,
            work: 0,
            chunk_sums: vec![ChunkSums::default(); scene.cuffs.len()],
            beds: vec![None; n],
            clamp_loads: vec![None; scene.straps.len()],
        }
    }

    /// Solve cuff `ci` with `model` from now on (built once: influence coefficients, plans).
    pub(crate) fn set_model(
        &mut self,
        ci: usize,
        choice: ModelChoice,
        pose: &Pose,
    ) -> Result<(), RungError> {
        let model = choice.model;
        self.models[ci] = choice;
        if model == Model::Winkler {
            self.solvers[ci] = None;
            return Ok(());
        }
        let g = &self.grids[ci];
        let settings = CuffSolveSettings {
            tolerance: LADDER_PCG_TOL,
            ..CuffSolveSettings::default()
        };
        let layers = ladder_layers(self.scene, ci);
        let (contact, tissue) = if model == Model::SoftTissue {
            // a rebuild at another pose keeps the cuff's meshed, factorised cross-section
            let prepared = self.solvers[ci]
                .as_ref()
                .and_then(|l| l.tissue.as_ref())
                .map(|t| t.prepared());
            crate::tissue::rung::tissue_contact(self.scene, g, &layers, pose, (settings, prepared))
                .map(|(c, t)| (c, Some(Box::new(t))))
        } else {
            CuffContact::with_settings(
                model,
                &layers,
                g.n_arc,
                g.n_axial,
                g.d_arc_m,
                g.d_axial_m,
                settings,
            )
            .map(|c| (c, None))
            .map_err(TissueRungError::from)
        }
        .map_err(|source| RungError {
            cuff: self.scene.cuffs[ci].name.clone(),
            source,
        })?;
        let n = g.cells.len();
        self.solvers[ci] = Some(Box::new(LadderCuff {
            contact,
            tissue,
            overlap: vec![0.0; n],
            shifted: Vec::new(),
            d_overlap: vec![Vec6::zeros(); n],
            areas: g.cells.iter().map(|c| c.area_m2).collect(),
            dirs: vec![vec![0.0; n]; self.n_free],
            sens: Vec::new(),
        }));
        // iterative contact solves carry round-off of their own tolerance
        self.tol_rel = LADDER_RESIDUAL_REL_TOL;
        Ok(())
    }

    /// Cuff `ci`'s deep-tissue answers at its current pressures (`None` off the soft-tissue
    /// rung), with the section's height \[m\].
    pub(crate) fn deep_tissue(&self, ci: usize) -> Option<(cuff_tissue::DeepTissue, f64)> {
        let t = self.solvers[ci].as_ref()?.tissue.as_ref()?;
        let areas: Vec<f64> = self.grids[ci].cells.iter().map(|c| c.area_m2).collect();
        Some((t.deep_tissue(&self.pressures[ci], &areas), t.z_m()))
    }

    /// Cuff `ci`'s overlap field at its last evaluation when it is on a ladder rung (m).
    pub(crate) fn ladder_overlaps(&self, ci: usize) -> Option<&[f64]> {
        self.solvers[ci].as_ref().map(|l| &l.overlap[..])
    }

    /// Scaled free residual `S Bᵀ r` (entries past the free coordinates are zero).
    pub(crate) fn reduced(&self, r: &Vec6) -> Vec6 {
        (self.basis.transpose() * r).component_mul(&self.scale)
    }

    /// Max-norm of the scaled free residual.
    pub(crate) fn residual_norm(&self, r: &Vec6) -> f64 {
        self.reduced(r).amax()
    }
}

/// Basis of the free motions (the first `n` columns of a `6 × 6`, the rest zero), the residual
/// scale of each (1 for forces, 1/L for moments, 0 past `n`) and `n`.
pub(crate) fn free_basis(free: &[bool; 6], pivot: &Vec3) -> (Mat6, Vec6, usize) {
    let mut basis = Mat6::zeros();
    let mut scale = Vec6::zeros();
    let mut n = 0;
    for i in 0..3 {
        if free[i] {
            basis[(i, n)] = 1.0;
            scale[n] = 1.0;
            n += 1;
        }
    }
    for j in 0..3 {
        if free[3 + j] {
            let mut e = Vec3::zeros();
            e[j] = 1.0;
            let t = pivot.cross(&e);
            basis.set_column(n, &Vec6::new(t.x, t.y, t.z, e.x, e.y, e.z));
            scale[n] = 1.0 / MOMENT_ARM_M;
            n += 1;
        }
    }
    (basis, scale, n)
}

/// `(BᵀB)⁻¹ Bᵀ` of the first `n` columns of `basis`, as a `6 × 6` with rows past `n` zero (or
/// `Bᵀ` if `BᵀB` were singular, which independent unit motions cannot make it). Built once.
fn pseudo_inverse(basis: &Mat6, n: usize) -> Mat6 {
    let b = DMatrix::from_fn(6, n, |r, c| basis[(r, c)]);
    let pinv = (b.transpose() * &b)
        .try_inverse()
        .map(|inv| inv * b.transpose())
        .unwrap_or_else(|| b.transpose());
    let mut out = Mat6::zeros();
    for r in 0..n {
        for c in 0..6 {
            out[(r, c)] = pinv[(r, c)];
        }
    }
    out
}
