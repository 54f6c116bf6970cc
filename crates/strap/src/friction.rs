//! Friction at the foam–skin interface under tangential loads: cuff migration.
//!
//! The normal contact problem is frictionless (pressures from [`crate::equilibrium`]); the
//! tangential part of a load case — axial force `F_z` along the limb and torsion `M_z` about its
//! axis — can only be carried by Coulomb friction at the cells in contact. Level of the model:
//! a **stick–slip distribution over cells** (a Cattaneo–Mindlin-type partial-slip solve), with
//! the normal pressures held fixed (decoupled normal/tangential problems; no friction in the
//! in-plane normal solve; strap–skin friction conservatively ignored).
//!
//! The limb slides rigidly by `w` along `ẑ` and twists by `θ` about the segment axis, so a skin
//! point at cell `i` moves tangentially by `s_i = P_i (w ẑ + θ ẑ × x_i)` (`P_i` projects onto the
//! cell's tangent plane). The foam's shear spring per unit area is `k_t = 1 / Σ h/G` over the
//! foam (and tissue) layers, `G = E / (2(1 + ν))`, capped by Coulomb:
//!
//! ```text
//! τ_i = −k_t s_i                 if k_t |s_i| ≤ μ p_i     (stick)
//! τ_i = −μ p_i s_i / |s_i|       otherwise                 (slip)
//! ```
//!
//! Equilibrium `F_z + Σ A_i τ_i·ẑ = 0`, `M_z + Σ A_i (x_i × τ_i)·ẑ = 0` is the stationarity of the
//! convex potential `Π(w, θ) = Σ A_i ψ(|s_i|) − F_z w − M_z θ` (`ψ` quadratic up to the slip
//! limit, linear after), minimised by Newton with a line search. When the load exceeds what
//! friction can carry, `Π` has no minimum (the limb migrates): the iteration runs away and the
//! result is flagged `slipped`. Per cuff, the utilisation is `Σ A |τ| / (μ Σ A p)`.

use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::math::Vec3;
use nalgebra::{Matrix2, Vector2};

/// Newton iterations of the stick–slip solve; a load friction cannot carry ends it earlier
/// (runaway), and exhausting it reports `holds = false`.
pub const MAX_FRICTION_ITERATIONS: usize = 200;
/// Step halvings of its line search per iteration.
pub const MAX_FRICTION_LINE_SEARCH_HALVINGS: usize = 40;
/// Relative tolerance on the scaled gradient of `Π`.
pub(crate) const FRICTION_REL_TOL: f64 = 1e-9;
/// Reference arm that scales moments into forces in the convergence test (m).
const FRICTION_MOMENT_ARM_M: f64 = 0.05;
/// Absolute floor of the load scale in the convergence test (N).
const MIN_LOAD_N: f64 = 1e-12;
/// With memory, the floor of the load scale is this share of the friction capacity `Σ A μ p`:
/// an unloaded step still has springs stretched by earlier ones to balance.
const MEMORY_LOAD_FLOOR_SHARE: f64 = 1e-6;
/// Hessian regularisation relative to its largest entry (a descent direction when fully slipping).
const HESSIAN_REGULARISATION: f64 = 1e-12;
/// Sufficient decrease of `Π` per unit step (Armijo).
const ARMIJO_SLOPE: f64 = 1e-4;
/// A slide (m) or twist (rad) past this is further than any foam could shear: runaway.
const RUNAWAY: f64 = 1.0;
/// A cell within this share of its slip limit counts as slipping.
const SLIP_LIMIT_SHARE: f64 = 1e-9;
/// Guard against a zero Hessian.
const TINY: f64 = 1e-300;

/// One cuff's contact as the friction solve sees it.
pub(crate) struct FrictionPatch<'a> {
    /// The cuff's cells.
    pub grid: &'a CellGrid,
    /// The normal pressure per cell (Pa), held fixed.
    pub pressures_pa: &'a [f64],
    /// Tangential stiffness per unit area `k_t` (Pa/m).
    pub k_t_pa_per_m: f64,
}

/// Result of the tangential solve.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionResult {
    /// False when friction cannot carry the load: the limb slips (migrates).
    pub holds: bool,
    /// Axial slide `w` of the limb (m).
    pub axial_slide_m: f64,
    /// Twist `θ` of the limb about its axis (rad).
    pub twist_rad: f64,
    /// Per cuff: `Σ A |τ| / (μ Σ A p)`, 1 when fully slipping.
    pub utilisation: Vec<f64>,
    /// Per cuff: area fraction of the contact at the slip limit.
    pub slip_area_fraction: Vec<f64>,
    /// Newton iterations used.
    pub iterations: usize,
}

struct CellFr {
    x: Vec3,
    n: Vec3,
    a_p: f64, // A μ p
    a_k: f64, // A k_t
    cuff: usize,
    /// The cell's index in its cuff's grid.
    index: usize,
    /// Accumulated slip `s_p` carried from earlier steps (zero for a fresh solve): the shear
    /// spring is stretched by `s − s_p`.
    slip: Vec3,
}

/// Tangential displacement of cell `c` per unit `(w, θ)`: columns `[P ẑ, P (ẑ × x)]`.
fn basis(c: &CellFr) -> (Vec3, Vec3) {
    let z = Vec3::z();
    let proj = |v: Vec3| v - c.n * c.n.dot(&v);
    (proj(z), proj(z.cross(&c.x)))
}

/// The shear spring's stretch `s(ξ) − s_p` of cell `c`.
fn stretch(c: &CellFr, xi: &Vector2<f64>) -> Vec3 {
    let (bw, bt) = basis(c);
    bw * xi[0] + bt * xi[1] - c.slip
}

/// The cells in contact (with `A μ p` and `A k_t`) and each cuff's friction capacity `Σ A μ p`.
fn contact_cells(patches: &[FrictionPatch], mu: f64) -> (Vec<CellFr>, Vec<f64>) {
    let mut cells = Vec::new();
    let mut cap = vec![0.0; patches.len()];
    for (ci, p) in patches.iter().enumerate() {
        for (index, (c, &pr)) in p.grid.cells.iter().zip(p.pressures_pa).enumerate() {
            if pr > 0.0 {
                cells.push(CellFr {
                    x: c.centre,
                    n: c.normal,
                    a_p: c.area_m2 * mu * pr,
                    a_k: c.area_m2 * p.k_t_pa_per_m,
                    cuff: ci,
                    index,
                    slip: Vec3::zeros(),
                });
                cap[ci] += c.area_m2 * mu * pr;
            }
        }
    }
    (cells, cap)
}

/// `Π`, `∇Π`, `∇²Π` at `ξ = (w, θ)` under the tangential load `load = (F_z, M_z)`.
fn potential(
    cells: &[CellFr],
    load: &Vector2<f64>,
    xi: &Vector2<f64>,
) -> (f64, Vector2<f64>, Matrix2<f64>) {
    let mut pi = -load.dot(xi);
    let mut g = -load;
    let mut h = Matrix2::zeros();
    for c in cells {
        let (bw, bt) = basis(c);
        let s = stretch(c, xi);
        let sn = s.norm();
        let s_star = c.a_p / c.a_k; // slip onset |s| = μ p / k_t
        let jt = nalgebra::Matrix3x2::from_columns(&[bw, bt]);
        if sn <= s_star {
            pi += 0.5 * c.a_k * sn * sn;
            g += jt.transpose() * s * c.a_k;
            h += jt.transpose() * jt * c.a_k;
        } else {
            pi += c.a_p * (sn - 0.5 * s_star);
            let u = s / sn;
            g += jt.transpose() * u * c.a_p;
            let proj = nalgebra::Matrix3::identity() - u * u.transpose() - c.n * c.n.transpose();
            h += jt.transpose() * proj * jt * (c.a_p / sn);
        }
    }
    (pi, g, h)
}

/// Newton on `Π` from `start`: `(ξ, holds, iterations)`; `holds` is false when the iteration
/// ran away (friction cannot carry the load), stalled, or used up [`MAX_FRICTION_ITERATIONS`].
fn minimise(
    cells: &[CellFr],
    cap: &[f64],
    load: Vector2<f64>,
    (start, load_floor): (Vector2<f64>, f64),
) -> (Vector2<f64>, bool, usize) {
    let eval = |xi: &Vector2<f64>| potential(cells, &load, xi);
    // Regularise the Hessian so fully slipping states still give a descent direction.
    let mut xi = start;
    let mut holds = false;
    let mut iterations = 0;
    let total_cap: f64 = cap.iter().sum();
    let scale = Vector2::new(1.0, 1.0 / FRICTION_MOMENT_ARM_M);
    for it in 0..MAX_FRICTION_ITERATIONS {
        iterations = it + 1;
        let (pi0, g, h) = eval(&xi);
        if g.component_mul(&scale).amax()
            <= FRICTION_REL_TOL * (load.component_mul(&scale).amax() + load_floor)
        {
            holds = true;
            break;
        }
        let reg = HESSIAN_REGULARISATION * h.amax().max(TINY);
        let step = (h + Matrix2::identity() * reg)
            .lu()
            .solve(&(-g))
            .unwrap_or(-g);
        let mut alpha = 1.0;
        let mut moved = false;
        // Π is a sum over every cell: its rounding, bounded by γ_n Σ|terms| ≈ n ε Σ|terms| for
        // n terms, grows with the grid. Near the minimum the decrease a Newton step buys
        // (½ g·Δξ) falls below it and the value test can no longer judge the step; there the
        // full step is taken if it reduces the scaled gradient (Π is convex and C¹, so Newton
        // converges on its gradient). Without this a fine grid stalls short of the tolerance
        // and reports a holding contact as slipping.
        let noise = (cells.len() + 2) as f64
            * f64::EPSILON
            * ((pi0 + load.dot(&xi)).abs() + load.dot(&xi).abs());
        for _ in 0..MAX_FRICTION_LINE_SEARCH_HALVINGS {
            let trial = xi + step * alpha;
            let (pi_t, g_t, _) = eval(&trial);
            let rounding_level = alpha == 1.0 && (pi_t - pi0).abs() <= noise;
            if pi_t <= pi0 + ARMIJO_SLOPE * alpha * g.dot(&step)
                || (rounding_level
                    && g_t.component_mul(&scale).amax() < g.component_mul(&scale).amax())
            {
                xi = trial;
                moved = true;
                break;
            }
            alpha *= 0.5;
        }
        // runaway: slid further than any foam could shear, or no descent possible
        let moved_by = xi - start;
        if !moved || moved_by[0].abs() > RUNAWAY || moved_by[1].abs() > RUNAWAY || total_cap == 0.0
        {
            break;
        }
    }
    (xi, holds, iterations)
}

/// Per cuff: friction utilisation and slip-area fraction at the solution `ξ`.
fn per_cuff(cells: &[CellFr], cap: &[f64], xi: &Vector2<f64>, holds: bool) -> (Vec<f64>, Vec<f64>) {
    let n_cuffs = cap.len();
    let mut used = vec![0.0; n_cuffs];
    let mut slip_area = vec![0.0; n_cuffs];
    let mut area = vec![0.0; n_cuffs];
    for c in cells {
        let s = stretch(c, xi).norm();
        let tau_a = (c.a_k * s).min(c.a_p);
        used[c.cuff] += tau_a;
        area[c.cuff] += c.a_k;
        if !holds || c.a_k * s >= c.a_p * (1.0 - SLIP_LIMIT_SHARE) {
            slip_area[c.cuff] += c.a_k;
        }
    }
    let utilisation = (0..n_cuffs)
        .map(|i| {
            if cap[i] > 0.0 {
                if holds {
                    used[i] / cap[i]
                } else {
                    1.0
                }
            } else {
                0.0
            }
        })
        .collect();
    let slip_area_fraction = (0..n_cuffs)
        .map(|i| {
            if area[i] > 0.0 {
                slip_area[i] / area[i]
            } else {
                0.0
            }
        })
        .collect();
    (utilisation, slip_area_fraction)
}

/// Solve the stick–slip problem for tangential load `(f_z, m_z)` with friction `mu`.
pub(crate) fn solve(patches: &[FrictionPatch], mu: f64, f_z: f64, m_z: f64) -> FrictionResult {
    let (cells, cap) = contact_cells(patches, mu);
    let n_cuffs = patches.len();
    if f_z == 0.0 && m_z == 0.0 {
        return FrictionResult {
            holds: true,
            axial_slide_m: 0.0,
            twist_rad: 0.0,
            utilisation: vec![0.0; n_cuffs],
            slip_area_fraction: vec![0.0; n_cuffs],
            iterations: 0,
        };
    }
    let (xi, holds, iterations) = minimise(
        &cells,
        &cap,
        Vector2::new(f_z, m_z),
        (Vector2::zeros(), MIN_LOAD_N),
    );
    let (utilisation, slip_area_fraction) = per_cuff(&cells, &cap, &xi, holds);
    FrictionResult {
        holds,
        axial_slide_m: xi[0],
        twist_rad: xi[1],
        utilisation,
        slip_area_fraction,
        iterations,
    }
}

/// The tangential state a gait sequence carries from step to step: the limb's accumulated
/// slide and twist and every cell's accumulated slip.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionMemory {
    /// Accumulated axial slide `w` (m) and twist `θ` (rad) of the limb in its cuffs.
    pub xi: Vector2<f64>,
    /// Per cuff, per cell: accumulated slip `s_p` (m, tangential).
    pub slip: Vec<Vec<Vec3>>,
    /// Per cuff, per cell: the shear spring's force `A k_t (s − s_p)` at the last step (N).
    pub force: Vec<Vec<Vec3>>,
}

impl FrictionMemory {
    /// Nothing slipped yet, for cuffs of `cells[i]` cells.
    pub fn new(cells: &[usize]) -> Self {
        FrictionMemory {
            xi: Vector2::zeros(),
            slip: cells.iter().map(|&n| vec![Vec3::zeros(); n]).collect(),
            force: cells.iter().map(|&n| vec![Vec3::zeros(); n]).collect(),
        }
    }
}

/// One step of the tangential solve with memory: its result, the shear springs' stored energy
/// after it and the energy friction dissipated in it (J).
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryStep {
    /// The step's result (`axial_slide_m`, `twist_rad` are the accumulated totals).
    pub result: FrictionResult,
    /// `Σ ½ A k_t |s − s_p|²` after the step.
    pub stored_j: f64,
    /// `Σ ½ (f_n + f_{n+1})·Δs_p` over the step, `f` each cell's spring force: the trapezoidal
    /// rule of `∫ f·ds_p`, which with the trapezoidal work and the springs' energy closes the
    /// balance cell by cell (a cell leaving contact dissipates what its spring held).
    pub dissipated_j: f64,
}

/// Solve the stick–slip problem from the state `mem` (incremental elastoplasticity: the same
/// convex `Π` with every cell's spring stretched by `s(ξ) − s_p`, minimised from the last `ξ`),
/// then return-map every cell: one stretched past its slip limit `μ p / k_t` slips to it
/// (`s_p ← s − (μ p/k_t) e/|e|`), one out of contact lets go (`s_p ← s`, its spring's energy
/// dissipated). When friction cannot
/// carry the load the memory is left as it was and the result says `holds = false`.
pub(crate) fn solve_with_memory(
    patches: &[FrictionPatch],
    mu: f64,
    (f_z, m_z): (f64, f64),
    mem: &mut FrictionMemory,
) -> MemoryStep {
    let (mut cells, cap) = contact_cells(patches, mu);
    for c in &mut cells {
        c.slip = mem.slip[c.cuff][c.index];
    }
    // the springs may carry load from earlier steps: the tolerance's floor is their capacity's
    let floor = MIN_LOAD_N.max(MEMORY_LOAD_FLOOR_SHARE * cap.iter().sum::<f64>());
    let (xi, holds, iterations) = minimise(&cells, &cap, Vector2::new(f_z, m_z), (mem.xi, floor));
    let (utilisation, slip_area_fraction) = per_cuff(&cells, &cap, &xi, holds);
    let result = |xi: Vector2<f64>| FrictionResult {
        holds,
        axial_slide_m: xi[0],
        twist_rad: xi[1],
        utilisation: utilisation.clone(),
        slip_area_fraction: slip_area_fraction.clone(),
        iterations,
    };
    if !holds {
        return MemoryStep {
            result: result(xi),
            stored_j: 0.0,
            dissipated_j: 0.0,
        };
    }
    let (mut stored_j, mut dissipated_j) = (0.0, 0.0);
    // out of contact: the skin lets go of the foam (no stretch)
    for (ci, p) in patches.iter().enumerate() {
        for (i, (c, &pr)) in p.grid.cells.iter().zip(p.pressures_pa).enumerate() {
            if pr <= 0.0 {
                let free = CellFr {
                    x: c.centre,
                    n: c.normal,
                    a_p: 0.0,
                    a_k: 0.0,
                    cuff: ci,
                    index: i,
                    slip: Vec3::zeros(),
                };
                let new_slip = stretch(&free, &xi);
                dissipated_j += 0.5 * mem.force[ci][i].dot(&(new_slip - mem.slip[ci][i]));
                mem.slip[ci][i] = new_slip;
                mem.force[ci][i] = Vec3::zeros();
            }
        }
    }
    for c in &cells {
        let e = stretch(c, &xi);
        let (en, limit) = (e.norm(), c.a_p / c.a_k);
        let (e1, new_slip) = if en > limit {
            (e * (limit / en), c.slip + e * (1.0 - limit / en))
        } else {
            (e, c.slip)
        };
        let f1 = e1 * c.a_k;
        let f0 = mem.force[c.cuff][c.index];
        dissipated_j += 0.5 * (f0 + f1).dot(&(new_slip - c.slip));
        stored_j += 0.5 * c.a_k * e1.norm_squared();
        mem.slip[c.cuff][c.index] = new_slip;
        mem.force[c.cuff][c.index] = f1;
    }
    mem.xi = xi;
    MemoryStep {
        result: result(xi),
        stored_j,
        dissipated_j,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuff_geometry::cuff_grid::CuffSurface;
    use cuff_geometry::math::Vec2;

    /// A concentric cuff of radius `R` twisted about its axis carries `M = R Σ A τ` with every
    /// `τ` along the twist, so a holding contact has utilisation `M / (R μ Σ A p)` exactly,
    /// whatever its stick–slip split; checked on a fine (32 000-cell) grid in partial slip.
    /// (The grid-size regression itself is `tests/load_cases.rs`.)
    #[test]
    fn a_fine_grid_with_partial_slip_still_holds_with_the_exact_utilisation() {
        let r = 0.05;
        let surf = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: r,
            facing_rad: std::f64::consts::PI,
            wrap_rad: 2.0,
            z_centre_m: 0.2,
            width_m: 0.04,
        };
        let grid = surf.grid(1000, 32).expect("grid");
        // a pressure falling to the arc ends, so the ends slip first (partial slip)
        let half = 0.5 * surf.arc_length_m();
        let p: Vec<f64> = grid
            .cells
            .iter()
            .map(|c| 20e3 * (1.0 - (c.arc_m / half).powi(2)).max(0.0) + 100.0)
            .collect();
        let mu = 0.5;
        let cap: f64 = grid
            .cells
            .iter()
            .zip(&p)
            .map(|(c, &pi)| c.area_m2 * mu * pi)
            .sum();
        let m_z = 0.6 * r * cap;
        let patch = FrictionPatch {
            grid: &grid,
            pressures_pa: &p,
            k_t_pa_per_m: 2e6,
        };
        let fr = solve(&[patch], mu, 0.0, m_z);
        assert!(fr.holds, "{fr:?}");
        assert!(
            fr.slip_area_fraction[0] > 0.05 && fr.slip_area_fraction[0] < 0.95,
            "partial slip expected: {}",
            fr.slip_area_fraction[0]
        );
        assert!(
            (fr.utilisation[0] - 0.6).abs() < 1e-6,
            "utilisation {}",
            fr.utilisation[0]
        );
    }
}
