//! Winkler contact of a rigid limb on a cuff's foam: the explicit fast path of the ladder.
//!
//! Each cell of the foam surface is an independent spring bed of modulus `k` (Pa/m, from
//! [`crate::layers::series_stiffness`]). With `δ_i(q)` the overlap of cell `i` along its normal
//! at limb pose `q` (minus the analytic gap of [`cuff_geometry::limb::LimbSurface::ray_gap`]):
//!
//! ```text
//! p_i = k ⟨δ_i⟩₊                           pressure, Pa (⟨x⟩₊ = max(x, 0))
//! f_i = p_i A_i n_i                        force of the foam on the limb, along the foam normal
//! Q   = Σ_i [f_i ; p_i^c × f_i]            generalised force on the limb (about the segment origin)
//! ∂Q/∂q = Σ_{δ_i > 0} k A_i [n_i ; p_i^c × n_i] (∂δ_i/∂q)ᵀ
//! ```
//!
//! Sign convention: `n_i` points out of the foam into the cavity, so a compressed cell pushes
//! the limb along `+n_i`. The Jacobian is exact except on the measure-zero set where a cell sits
//! exactly at `δ = 0` (there `p` has a kink; the securing-in Newton's line search copes).

use crate::spring_law::SpringLaw;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::limb::LimbSurface;
use cuff_geometry::math::{Mat6, Vec6};
use cuff_geometry::pose::{chain_to_pose, wrench, Pose};

/// The Winkler response of one cuff at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct WinklerEval {
    /// Generalised force of the foam on the limb `[F; M]` (N, N·m).
    pub wrench: Vec6,
    /// `∂wrench/∂q` (N/m, N, N·m/m, N·m).
    pub jacobian: Mat6,
    /// Largest overlap over the cells (m); negative when nothing touches.
    pub max_overlap_m: f64,
    /// Cells in contact.
    pub n_active: usize,
}

/// Cells per work chunk. Chunks are fixed by the grid, not by the thread count, and their
/// partial sums are added in chunk order, so results are bit-identical for any number of threads.
pub const CHUNK_CELLS: usize = 2048;

/// Evaluate pressures (written into `pressures_pa`, one per cell) and the generalised force and
/// its Jacobian for foundation modulus `k_pa_per_m`.
pub fn evaluate(
    limb: &LimbSurface,
    grid: &CellGrid,
    k_pa_per_m: f64,
    pose: &Pose,
    pressures_pa: &mut [f64],
) -> WinklerEval {
    evaluate_with(
        limb,
        grid,
        &SpringLaw::Linear { k_pa_per_m },
        pose,
        pressures_pa,
        true,
    )
}

/// As [`evaluate`] for any spring law (`p(δ)`, with `p'(δ)` in the Jacobian); with
/// `jacobian = false` the Jacobian is left zero (cheaper line searches).
pub fn evaluate_with(
    limb: &LimbSurface,
    grid: &CellGrid,
    law: &SpringLaw,
    pose: &Pose,
    pressures_pa: &mut [f64],
    jacobian: bool,
) -> WinklerEval {
    use rayon::prelude::*;
    debug_assert_eq!(pressures_pa.len(), grid.cells.len());
    let chunk = |cells: &[cuff_geometry::cuff_grid::Cell], out: &mut [f64]| -> WinklerEval {
        let mut wrench_sum = Vec6::zeros();
        let mut jac = Mat6::zeros();
        let mut max_overlap = f64::NEG_INFINITY;
        let mut n_active = 0;
        for (cell, p_out) in cells.iter().zip(out.iter_mut()) {
            let p_l = pose.point_to_limb(&cell.centre);
            let n_l = pose.dir_to_limb(&cell.normal);
            *p_out = 0.0;
            let Some(g) = limb.ray_gap(&p_l, &n_l) else {
                continue;
            };
            let overlap = -g.gap_m;
            max_overlap = max_overlap.max(overlap);
            if overlap <= 0.0 {
                continue;
            }
            n_active += 1;
            let (p, k_tangent) = law.eval(overlap);
            *p_out = p;
            let dir = wrench(&cell.centre, &cell.normal); // [n; p × n]
            wrench_sum += dir * (p * cell.area_m2);
            if jacobian {
                // ∂δ/∂q = −∂gap/∂q
                let d_gap = chain_to_pose(&cell.centre, &cell.normal, &g.d_point, &g.d_dir);
                jac -= dir * d_gap.transpose() * (k_tangent * cell.area_m2);
            }
        }
        WinklerEval {
            wrench: wrench_sum,
            jacobian: jac,
            max_overlap_m: max_overlap,
            n_active,
        }
    };
    let parts: Vec<WinklerEval> = if grid.cells.len() > 2 * CHUNK_CELLS {
        grid.cells
            .par_chunks(CHUNK_CELLS)
            .zip(pressures_pa.par_chunks_mut(CHUNK_CELLS))
            .map(|(c, o)| chunk(c, o))
            .collect()
    } else {
        grid.cells
            .chunks(CHUNK_CELLS)
            .zip(pressures_pa.chunks_mut(CHUNK_CELLS))
            .map(|(c, o)| chunk(c, o))
            .collect()
    };
    parts.into_iter().fold(
        WinklerEval {
            wrench: Vec6::zeros(),
            jacobian: Mat6::zeros(),
            max_overlap_m: f64::NEG_INFINITY,
            n_active: 0,
        },
        |a, b| WinklerEval {
            wrench: a.wrench + b.wrench,
            jacobian: a.jacobian + b.jacobian,
            max_overlap_m: a.max_overlap_m.max(b.max_overlap_m),
            n_active: a.n_active + b.n_active,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuff_geometry::cuff_grid::CuffSurface;
    use cuff_geometry::limb::Station;
    use cuff_geometry::math::Vec2;

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let limb = LimbSurface::new(
            0.4,
            vec![Station {
                z_m: 0.0,
                a_m: 0.05,
                b_m: 0.048,
            }],
        )
        .expect("limb");
        let surf = CuffSurface {
            centre_m: Vec2::new(0.004, 0.0),
            foam_radius_m: 0.06,
            facing_rad: 3.0,
            wrap_rad: 2.0,
            z_centre_m: 0.25,
            width_m: 0.05,
        };
        let grid = surf.grid(400, 40).expect("grid");
        let pose = Pose {
            q: Vec6::new(-0.0052, 0.0011, 0.0, 0.002, -0.003, 0.0),
        };
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("pool");
            let mut p = vec![0.0; grid.cells.len()];
            let e = pool.install(|| evaluate(&limb, &grid, 2.0e8, &pose, &mut p));
            (e, p)
        };
        let (a, pa) = run(1);
        let (b, pb) = run(2);
        assert_eq!(a, b);
        assert_eq!(pa, pb);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let limb = LimbSurface::new(
            0.4,
            vec![
                Station {
                    z_m: 0.0,
                    a_m: 0.05,
                    b_m: 0.048,
                },
                Station {
                    z_m: 0.4,
                    a_m: 0.056,
                    b_m: 0.05,
                },
            ],
        )
        .expect("limb");
        let surf = CuffSurface {
            centre_m: Vec2::new(0.004, 0.0),
            foam_radius_m: 0.06,
            facing_rad: std::f64::consts::PI,
            wrap_rad: 2.0,
            z_centre_m: 0.25,
            width_m: 0.05,
        };
        let grid = surf.grid(80, 10).expect("grid");
        let k = 2.0e8;
        let mut pres = vec![0.0; grid.cells.len()];
        let pose = Pose {
            q: Vec6::new(-0.0052, 0.0011, 0.0003, 0.002, -0.003, 0.001),
        };
        let e = evaluate(&limb, &grid, k, &pose, &mut pres);
        assert!(
            e.n_active > 50,
            "need contact for the test, got {}",
            e.n_active
        );
        let h = [1e-8, 1e-8, 1e-8, 1e-7, 1e-7, 1e-7];
        for j in 0..6 {
            let mut qp = pose;
            let mut qm = pose;
            qp.q[j] += h[j];
            qm.q[j] -= h[j];
            let ep = evaluate(&limb, &grid, k, &qp, &mut pres);
            let em = evaluate(&limb, &grid, k, &qm, &mut pres);
            let fd = (ep.wrench - em.wrench) / (2.0 * h[j]);
            for i in 0..6 {
                let a = e.jacobian[(i, j)];
                let scale = e.jacobian.column(j).amax().max(1.0);
                // a few cells may cross δ = 0 inside the stencil: allow 1e-3 of the column scale
                assert!(
                    (fd[i] - a).abs() < 1e-3 * scale,
                    "J[{i},{j}]: analytic {a}, fd {}",
                    fd[i]
                );
            }
        }
    }
}
