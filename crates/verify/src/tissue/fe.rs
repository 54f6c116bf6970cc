//! The soft-tissue rung against the plane-strain finite-element reference of tissue over an
//! eccentric bone (`reference/fe_tissue.json`), set up as the FE is.
//!
//! # The case
//!
//! Skin: circle `R_l` at the origin; bone: rigid circle `r_b` at `(x_b, 0)`, the tissue
//! bonded to it; a rigid concave cuff of radius `R_c` and wrap `W` centred on direction `φ`,
//! its centre `c(u) = (R_l − R_c − u)(cos φ, sin φ)`: `u` is the travel toward the limb's
//! centre from first contact. Cell `i` of the cuff at angle `a_i` from `c` sees the skin at
//! distance `d_i = −c·e + √((c·e)² − |c|² + R_l²)` along `e = (cos a_i, sin a_i)`, so its
//! rigid overlap is `δ_i = d_i − R_c`. Force control: `u` is found so that the contact force
//! along the cuff's axis, `F' = Σ p_i w_i cos(a_i − φ)`, equals the load (a safeguarded
//! secant on the monotone `F'(u)`).
//!
//! The answers compared: the travel `u`, the peak pressure, and the contact half-angle `ψ`
//! (midway between the last loaded and the first unloaded cell, measured at the cuff's centre
//! from its axis).

use crate::error::VerifyError;
use cuff_foundation::ladder::soft_tissue::plane_strain;
use cuff_foundation::{Fidelity, FoundationError};
use cuff_tissue::{
    CellCompliance, Material, MeshSettings, Outline, SkinCell, SkinHats, TissueSection,
};
use serde::Deserialize;
use std::time::Instant;

/// The reference file, embedded.
pub(crate) const FE_TISSUE_JSON: &str = include_str!("../../reference/fe_tissue.json");

/// Geometry of the case \[mm, deg\].
#[derive(Debug, Clone, Deserialize)]
#[allow(non_snake_case)]
pub struct TissueGeometry {
    /// Skin radius \[mm\].
    pub R_l: f64,
    /// Bone radius \[mm\].
    pub r_b: f64,
    /// Bone centre's x \[mm\].
    pub x_b: f64,
    /// Cuff radius \[mm\].
    pub R_c: f64,
    /// Cuff wrap \[deg\].
    pub W_deg: f64,
    /// Direction the cuff faces \[deg\].
    pub phi_deg: f64,
}

/// The tissue.
#[derive(Debug, Clone, Deserialize)]
#[allow(non_snake_case)]
pub struct TissueMaterialFile {
    /// `E` \[kPa\].
    pub E_kpa: f64,
    /// `ν`.
    pub nu: f64,
}

/// The converged FE answers.
#[derive(Debug, Clone, Deserialize)]
pub struct TissueFeResult {
    /// Travel \[mm\].
    pub travel_u_mm: f64,
    /// Peak pressure \[kPa\].
    pub p_max_kpa: f64,
    /// Contact half-angle at the cuff's centre \[deg\].
    pub contact_half_angle_deg: f64,
}

/// One FE case of `fe_tissue.json`.
#[derive(Debug, Clone, Deserialize)]
#[allow(non_snake_case)]
pub struct TissueFeCase {
    /// The case's name.
    pub case: String,
    /// Geometry.
    pub geometry_mm: TissueGeometry,
    /// Material.
    pub material: TissueMaterialFile,
    /// Load along the cuff's axis \[N/m\].
    pub load_n_per_m: f64,
    /// The FE answers.
    pub result: TissueFeResult,
    /// `(ψ deg, α deg, p kPa)` along the contact.
    pub profile_psi_deg_alpha_deg_p_kpa: Vec<[f64; 3]>,
}

/// The built-in case.
pub fn builtin_tissue_case() -> Result<TissueFeCase, VerifyError> {
    serde_json::from_str(FE_TISSUE_JSON).map_err(|e| VerifyError::Reference {
        source_name: "fe_tissue.json".into(),
        reason: e.to_string(),
    })
}

/// The model's answer to a case.
#[derive(Debug, Clone, PartialEq)]
pub struct TissueAnswer {
    /// Travel \[mm\].
    pub travel_mm: f64,
    /// Peak pressure \[kPa\].
    pub p_max_kpa: f64,
    /// Contact half-angle \[deg\].
    pub half_angle_deg: f64,
    /// `(ψ deg, p kPa)` per cell.
    pub profile: Vec<(f64, f64)>,
    /// Contact force found along the axis \[N/m\].
    pub force_n_per_m: f64,
    /// Mesh nodes of the cross-section.
    pub mesh_nodes: usize,
}

/// Most secant steps of the force loop.
const FORCE_STEPS: usize = 80;
/// Relative force tolerance of the loop.
const FORCE_TOLERANCE: f64 = 1e-7;
/// The first travel tried when bracketing the load \[m\]; doubled until the force exceeds it.
const FIRST_TRAVEL_M: f64 = 1e-3;
/// Doublings of the bracket before the case is given up.
const MAX_DOUBLINGS: usize = 20;
/// The relative tolerance of the projected CG's contact solves.
const PCG_TOLERANCE: f64 = 1e-10;
/// Most iterations of a projected CG contact solve.
const PCG_MAX_ITERATIONS: usize = 20_000;
/// The angular margin of skin hats kept either side of the wrap \[rad\], for the cells' skin
/// points moving with the travel.
const HAT_MARGIN_RAD: f64 = 0.35;

/// The cuff's cells: angles `a_i` from its centre, width `w` along its arc.
pub(crate) struct CuffCells {
    pub(crate) angles: Vec<f64>,
    pub(crate) width_m: f64,
}

pub(crate) fn cuff_cells(g: &TissueGeometry, fidelity: Fidelity) -> CuffCells {
    let (r_c, wrap) = (g.R_c * 1e-3, g.W_deg.to_radians());
    let n = ((r_c * wrap) / fidelity.cuff_cell_size_m().0).ceil() as usize;
    let phi = g.phi_deg.to_radians();
    let da = wrap / n as f64;
    CuffCells {
        angles: (0..n)
            .map(|i| phi - 0.5 * wrap + (i as f64 + 0.5) * da)
            .collect(),
        width_m: r_c * da,
    }
}

/// The cuff's centre `c(u)` at travel `u` \[m\].
pub(crate) fn cuff_centre(g: &TissueGeometry, u: f64) -> [f64; 2] {
    let (r_l, r_c, phi) = (g.R_l * 1e-3, g.R_c * 1e-3, g.phi_deg.to_radians());
    [(r_l - r_c - u) * phi.cos(), (r_l - r_c - u) * phi.sin()]
}

/// The skin point seen by each cell at travel `u` \[m\]: overlap, polar angle, cos β.
fn cell_geometry(g: &TissueGeometry, cells: &CuffCells, u: f64) -> Vec<(f64, f64, f64)> {
    let (r_l, r_c) = (g.R_l * 1e-3, g.R_c * 1e-3);
    let c = cuff_centre(g, u);
    cells
        .angles
        .iter()
        .map(|&a| {
            let e = [a.cos(), a.sin()];
            let ce = c[0] * e[0] + c[1] * e[1];
            let d = -ce + (ce * ce - (c[0] * c[0] + c[1] * c[1]) + r_l * r_l).sqrt();
            let x = [c[0] + d * e[0], c[1] + d * e[1]];
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            (d - r_c, x[1].atan2(x[0]), (e[0] * x[0] + e[1] * x[1]) / r)
        })
        .collect()
}

/// The cross-section's mesh at a fidelity: skin spacing, bone spacing, interior edge \[m\].
///
/// The rigid cuff of the FE case has no foam to smooth the contact, so the skin's hats must be
/// finer than the cells (a cell wider than a hat spreads its force over several, and one as
/// narrow as a hat makes the pressure zig-zag from cell to cell by up to 12 %): the skin spacing
/// is at most the cell's width (midside hats at half of it). In scenes the foam in series and
/// the tissue blocks do this.
pub(crate) fn tissue_mesh(fidelity: Fidelity) -> MeshSettings {
    let m = cuff_foundation::ladder::soft_tissue::mesh_settings(fidelity);
    let cell = fidelity.cuff_cell_size_m().0;
    MeshSettings {
        skin_spacing_m: m.skin_spacing_m.min(cell.max(1e-3)),
        ..m
    }
}

/// The hats whose angles lie within `margin` of the cells' skin span.
fn hats_under(hats: &SkinHats, lo: f64, hi: f64) -> Vec<usize> {
    let tau = std::f64::consts::TAU;
    let first = hats.angles_rad[0];
    // bring the span onto the hats' branch
    let shift = ((first - lo) / tau).ceil() * tau;
    let (lo, hi) = (lo + shift - tau, hi + shift - tau);
    let mut v: Vec<usize> = (0..hats.angles_rad.len())
        .filter(|&j| {
            let a = hats.angles_rad[j];
            (a >= lo && a <= hi)
                || (a - tau >= lo && a - tau <= hi)
                || (a + tau >= lo && a + tau <= hi)
        })
        .collect();
    v.sort_unstable();
    v
}

/// The case's cross-section meshed by `mesh`, its skin hats and the hats under the wrap
/// (with [`HAT_MARGIN_RAD`] either side).
pub(crate) fn case_section(
    case: &TissueFeCase,
    mesh: &MeshSettings,
) -> Result<(TissueSection, SkinHats, Vec<usize>), VerifyError> {
    let g = &case.geometry_mm;
    let skin = Outline::Circle {
        centre_m: [0.0, 0.0],
        radius_m: g.R_l * 1e-3,
    };
    let bone = Outline::Circle {
        centre_m: [g.x_b * 1e-3, 0.0],
        radius_m: g.r_b * 1e-3,
    };
    let material = Material {
        youngs_modulus_pa: case.material.E_kpa * 1e3,
        poisson: case.material.nu,
    };
    let section = TissueSection::new(&skin, &[bone], material, mesh)?;
    let hats = section.skin_hats();
    let phi = g.phi_deg.to_radians();
    let half = 0.5 * g.W_deg.to_radians() + HAT_MARGIN_RAD;
    let chosen = hats_under(&hats, phi - half, phi + half);
    Ok((section, hats, chosen))
}

/// Each chosen hat's load direction: along the cuff's normal where it meets the skin, toward
/// the cuff's centre at travel `u` \[m\].
pub(crate) fn aimed_directions(
    g: &TissueGeometry,
    section: &TissueSection,
    hats: &SkinHats,
    chosen: &[usize],
    u: f64,
) -> Vec<[f64; 2]> {
    let c = cuff_centre(g, u);
    chosen
        .iter()
        .map(|&j| {
            let x = section.mesh().nodes[hats.nodes[j]];
            let v = [c[0] - x[0], c[1] - x[1]];
            let l = (v[0] * v[0] + v[1] * v[1]).sqrt();
            [v[0] / l, v[1] / l]
        })
        .collect()
}

/// The cells on the skin at travel `u` \[m\]: their skin intervals (between neighbours'
/// midpoints, on the branch of the hats' `span`), their rigid overlaps \[m\], and the skin
/// length each covers \[m\].
pub(crate) fn skin_cells_at(
    g: &TissueGeometry,
    cells: &CuffCells,
    u: f64,
    span: (f64, f64),
) -> (Vec<SkinCell>, Vec<f64>, Vec<f64>) {
    let geo = cell_geometry(g, cells, u);
    let mut theta: Vec<f64> = geo.iter().map(|x| x.1).collect();
    // onto the hats' branch, increasing
    for t in theta.iter_mut() {
        while *t < span.0 {
            *t += std::f64::consts::TAU;
        }
        while *t > span.1 {
            *t -= std::f64::consts::TAU;
        }
    }
    let skin_cells: Vec<SkinCell> = cuff_tissue::midpoint_intervals(&theta)
        .into_iter()
        .map(|(lo, hi)| SkinCell {
            theta_lo_rad: lo,
            theta_hi_rad: hi,
            cos_beta: 1.0,
        })
        .collect();
    let skin_len = skin_cells
        .iter()
        .map(|c| g.R_l * 1e-3 * (c.theta_hi_rad - c.theta_lo_rad))
        .collect();
    (skin_cells, geo.iter().map(|x| x.0).collect(), skin_len)
}

/// The travel `u` \[m\] at which `force_at(u)` (the contact force along the cuff's axis,
/// \[N/m\], monotone in `u`) carries the case's load: bracket from [`FIRST_TRAVEL_M`] by
/// doubling, then a secant inside the bracket (bisection when it strays) to
/// [`FORCE_TOLERANCE`]. Returns `(u, F(u))`.
pub(crate) fn force_control(
    case: &TissueFeCase,
    force_at: &mut dyn FnMut(f64) -> Result<f64, VerifyError>,
) -> Result<(f64, f64), VerifyError> {
    let target = case.load_n_per_m;
    // bracket: F(0) = 0, grow u until F ≥ target
    let (mut lo, mut hi) = (0.0, FIRST_TRAVEL_M);
    let mut f_hi = force_at(hi)?;
    let mut grow = 0;
    while f_hi < target {
        lo = hi;
        hi *= 2.0;
        f_hi = force_at(hi)?;
        grow += 1;
        if grow > MAX_DOUBLINGS {
            return Err(VerifyError::Case {
                case: case.case.clone(),
                reason: "no travel below 1 m carries the load".into(),
            });
        }
    }
    let mut f_lo = if lo == 0.0 { 0.0 } else { force_at(lo)? };
    let mut best = (hi, f_hi);
    for _ in 0..FORCE_STEPS {
        let mut u = lo + (target - f_lo) * (hi - lo) / (f_hi - f_lo);
        if !(u > lo && u < hi) {
            u = 0.5 * (lo + hi);
        }
        let f = force_at(u)?;
        best = (u, f);
        if ((f - target) / target).abs() < FORCE_TOLERANCE {
            break;
        }
        if f < target {
            lo = u;
            f_lo = f;
        } else {
            hi = u;
            f_hi = f;
        }
    }
    Ok(best)
}

/// The answer from the travel `u` \[m\], force `f` \[N/m\] and the cells' pressures `p` \[Pa,
/// force per cuff width\] with the skin length each covers (module docs: peak, half-angle).
pub(crate) fn answer(
    case: &TissueFeCase,
    cells: &CuffCells,
    (u, f): (f64, f64),
    (p, skin_len): (&[f64], &[f64]),
    mesh_nodes: usize,
) -> TissueAnswer {
    let phi = case.geometry_mm.phi_deg.to_radians();
    // the FE's pressure is the skin's traction per unit undeformed skin length (small
    // strain): a cell's force over the skin length it covers, not over its own width
    let p: Vec<f64> = p
        .iter()
        .zip(skin_len)
        .map(|(p, l)| p * cells.width_m / l)
        .collect();
    let psi: Vec<f64> = cells
        .angles
        .iter()
        .map(|a| (a - phi).to_degrees())
        .collect();
    let p_max = p.iter().cloned().fold(0.0, f64::max);
    // half-angle: on the side of larger ψ, midway between the last loaded and first unloaded cell
    let mut half_angle = psi[psi.len() - 1];
    let centre = p
        .iter()
        .enumerate()
        .fold(0, |b, (i, &x)| if x > p[b] { i } else { b });
    for i in centre..p.len() - 1 {
        if p[i] > 0.0 && p[i + 1] <= 0.0 {
            half_angle = 0.5 * (psi[i] + psi[i + 1]);
            break;
        }
    }
    TissueAnswer {
        travel_mm: u * 1e3,
        p_max_kpa: p_max * 1e-3,
        half_angle_deg: half_angle,
        profile: psi.into_iter().zip(p.iter().map(|x| x * 1e-3)).collect(),
        force_n_per_m: f,
        mesh_nodes,
    }
}

/// Where the condensed solve of a case spent its time.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct CondensedCost {
    /// Meshing the section and condensing `K(0)⁻¹` onto the skin's hats, every pass (s).
    pub prepare_s: f64,
    /// The rest: the cells placed on the skin and the contact solves of the force loop (s).
    pub solve_s: f64,
    /// Passes of re-aiming the hats' loads (each its own condensation).
    pub passes: usize,
    /// Contact solves over every pass (force evaluations of the secant).
    pub contact_solves: usize,
    /// Projected-CG iterations over every contact solve.
    pub pcg_iterations: usize,
}

/// Solve `case` with the soft-tissue rung in plane strain at `fidelity` (module docs).
pub fn solve_tissue_case(
    case: &TissueFeCase,
    fidelity: Fidelity,
) -> Result<TissueAnswer, VerifyError> {
    solve_tissue_case_on(case, fidelity, &tissue_mesh(fidelity))
}

/// [`solve_tissue_case`] with the cross-section meshed by `mesh` and the cuff's cells at
/// `fidelity` (a mesh-convergence check refines the mesh, not the cells).
pub fn solve_tissue_case_on(
    case: &TissueFeCase,
    fidelity: Fidelity,
    mesh: &MeshSettings,
) -> Result<TissueAnswer, VerifyError> {
    costed_on(case, fidelity, mesh).map(|(a, _)| a)
}

/// [`solve_tissue_case`] with where its time went.
pub(crate) fn solve_tissue_case_costed(
    case: &TissueFeCase,
    fidelity: Fidelity,
) -> Result<(TissueAnswer, CondensedCost), VerifyError> {
    costed_on(case, fidelity, &tissue_mesh(fidelity))
}

fn costed_on(
    case: &TissueFeCase,
    fidelity: Fidelity,
    mesh: &MeshSettings,
) -> Result<(TissueAnswer, CondensedCost), VerifyError> {
    let start = Instant::now();
    let mut cost = CondensedCost::default();
    let (section, hats, chosen) = case_section(case, mesh)?;
    cost.prepare_s += start.elapsed().as_secs_f64();
    let cells = cuff_cells(&case.geometry_mm, fidelity);
    // the hats' loads act along the cuff's normal where it meets the skin, which moves with
    // the travel: solve, re-aim at the travel found, until the travel settles
    let mut u_dir = 0.0;
    let mut last = None;
    for _ in 0..DIRECTION_PASSES {
        let aimed = Aimed {
            case,
            section: &section,
            hats: &hats,
            chosen: &chosen,
            cells: &cells,
        };
        let (u, f, p, skin_len) = aimed.solve(u_dir, &mut cost)?;
        cost.passes += 1;
        let settled = ((u - u_dir) / u).abs() < DIRECTION_TOLERANCE;
        u_dir = u;
        last = Some((u, f, p, skin_len));
        if settled {
            break;
        }
    }
    let Some((u, f, p, skin_len)) = last else {
        return Err(VerifyError::Case {
            case: case.case.clone(),
            reason: "no pass".into(),
        });
    };
    let a = answer(
        case,
        &cells,
        (u, f),
        (&p, &skin_len),
        section.mesh().nodes.len(),
    );
    cost.solve_s = start.elapsed().as_secs_f64() - cost.prepare_s;
    Ok((a, cost))
}

/// Passes of re-aiming the loads at the travel found.
const DIRECTION_PASSES: usize = 6;
/// The relative travel change at which the aim has settled.
const DIRECTION_TOLERANCE: f64 = 1e-4;

/// What one force-controlled pass needs.
struct Aimed<'a> {
    case: &'a TissueFeCase,
    section: &'a TissueSection,
    hats: &'a SkinHats,
    chosen: &'a [usize],
    cells: &'a CuffCells,
}

impl Aimed<'_> {
    /// One force-controlled solve with the hats' loads aimed at the cuff's centre at travel
    /// `u_dir`: (travel, force, cell pressures, each cell's skin length).
    #[allow(clippy::type_complexity)]
    fn solve(
        &self,
        u_dir: f64,
        cost: &mut CondensedCost,
    ) -> Result<(f64, f64, Vec<f64>, Vec<f64>), VerifyError> {
        let g = &self.case.geometry_mm;
        let phi = g.phi_deg.to_radians();
        let t0 = Instant::now();
        let dirs = aimed_directions(g, self.section, self.hats, self.chosen, u_dir);
        let compliance =
            self.section
                .skin_compliance_along(self.chosen, Some(dirs.as_slice()), &[0.0])?;
        cost.prepare_s += t0.elapsed().as_secs_f64();
        let span = (
            self.hats.angles_rad[self.chosen[0]],
            self.hats.angles_rad[self.chosen[self.chosen.len() - 1]],
        );
        let widths = vec![self.cells.width_m; self.cells.angles.len()];
        let axial: Vec<f64> = self.cells.angles.iter().map(|a| (a - phi).cos()).collect();
        let mut force_at = |u: f64| -> Result<(f64, Vec<f64>, Vec<f64>), VerifyError> {
            let (skin_cells, overlap, skin_len) = skin_cells_at(g, self.cells, u, span);
            let cc: CellCompliance = compliance.on_cells(self.hats, &skin_cells, g.R_l * 1e-3)?;
            let sol = plane_strain::solve(
                &cc,
                &widths,
                f64::INFINITY,
                &overlap,
                (PCG_TOLERANCE, PCG_MAX_ITERATIONS),
            )?;
            cost.contact_solves += 1;
            cost.pcg_iterations += sol.iterations;
            if !sol.status.is_converged() && sol.status != cuff_foundation::SolveStatus::NoContact {
                return Err(FoundationError::Unsupported {
                    model: "SoftTissue".into(),
                    reason: format!(
                        "plane-strain contact ended {:?}, residual {:.2e}",
                        sol.status, sol.residual
                    ),
                }
                .into());
            }
            let f = sol
                .pressures_pa
                .iter()
                .zip(&widths)
                .zip(&axial)
                .map(|((p, w), c)| p * w * c)
                .sum();
            Ok((f, sol.pressures_pa, skin_len))
        };
        let (u, f) = force_control(self.case, &mut |u| force_at(u).map(|r| r.0))?;
        let (_, p, lens) = force_at(u)?;
        Ok((u, f, p, lens))
    }
}
