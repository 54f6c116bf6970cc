//! The secured pressure carried from the cuffs' cells onto the skin mesh's vertices: nearest
//! cell in (polar angle, height) about the limb axis, within the cell's footprint (module docs
//! of [`super`]).

use super::surface::LimbMesh;
use cuff_geometry::math::Vec3;
use cuff_geometry::pose::Pose;
use cuff_strap::solution::{CuffResult, Solution};
use std::f64::consts::{PI, TAU};

/// The pressure and the cuff at every vertex of a [`LimbMesh`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VertexPressure {
    /// Contact pressure at the vertex (Pa); 0 where no cuff presses.
    pub(crate) pressure_pa: Vec<f64>,
    /// Index of the cuff whose foam lies over the vertex (into `Solution::cuffs`); −1 where none.
    pub(crate) cuff: Vec<i32>,
}

/// One cell as seen from the limb axis: its polar angle, unwrapped along its row.
#[derive(Debug, Clone, Copy)]
struct CellAngle {
    angle_rad: f64,
    /// Index of the cell in the grid.
    cell: usize,
}

/// One row of cells along the arc (one axial index), sorted by angle.
#[derive(Debug, Clone)]
struct Row {
    /// Mean height of the row's cell centres (m).
    z_m: f64,
    /// Angular extent of the row's footprint `[lo, hi]` (rad), `hi − lo < 2π`.
    extent_rad: (f64, f64),
    cells: Vec<CellAngle>,
}

/// A cuff's footprint on the limb: its rows sorted by height.
#[derive(Debug, Clone)]
struct Footprint {
    rows: Vec<Row>,
    /// Axial extent of the footprint `[lo, hi]` (m).
    extent_m: (f64, f64),
}

/// `a` wrapped into `(−π, π]`.
fn wrap_pi(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w == -PI {
        PI
    } else {
        w
    }
}

/// The limb pose relative to a cuff's cells: the secured pose, shifted by a floating clamp's
/// in-plane offset (the clamp's cells are stored at its mounted position).
fn pose_seen_by(cuff: &CuffResult, pose: &Pose) -> Pose {
    let mut q = pose.q;
    if let Some(d) = cuff.clamp_offset_m {
        q[0] -= d.x;
        q[1] -= d.y;
    }
    Pose { q }
}

/// Half the gaps to the neighbours at the two ends of a sorted sequence, or `single` for one.
fn end_half_gaps(sorted: &[f64], single: f64) -> (f64, f64) {
    match sorted {
        [first, second, .., before_last, last] => {
            (0.5 * (second - first), 0.5 * (last - before_last))
        }
        [first, second] => (0.5 * (second - first), 0.5 * (second - first)),
        _ => (0.5 * single, 0.5 * single),
    }
}

impl Footprint {
    /// The footprint of `cuff`'s cells with the limb at `pose`.
    fn of(cuff: &CuffResult, pose: &Pose) -> Footprint {
        let g = &cuff.grid;
        let rel = pose_seen_by(cuff, pose);
        let centres: Vec<Vec3> = g
            .cells
            .iter()
            .map(|c| rel.point_to_limb(&c.centre))
            .collect();
        let mut rows: Vec<Row> = (0..g.n_axial)
            .map(|j| {
                let ks = j * g.n_arc..(j + 1) * g.n_arc;
                let row = &centres[ks.clone()];
                let z_m = row.iter().map(|p| p.z).sum::<f64>() / g.n_arc as f64;
                // unwrap along the arc, so a row across θ = ±π stays in one piece
                let mut cells = Vec::with_capacity(g.n_arc);
                let mut prev: Option<f64> = None;
                for (k, p) in ks.zip(row) {
                    let a = p.y.atan2(p.x);
                    let angle_rad = match prev {
                        Some(pa) => pa + wrap_pi(a - pa),
                        None => a,
                    };
                    prev = Some(angle_rad);
                    cells.push(CellAngle { angle_rad, cell: k });
                }
                cells.sort_by(|a, b| a.angle_rad.total_cmp(&b.angle_rad));
                let angles: Vec<f64> = cells.iter().map(|c| c.angle_rad).collect();
                // one cell round: its arc length over its distance from the axis
                let r_m = row.first().map_or(0.0, |p| p.xy().norm());
                let single = if r_m > 0.0 { g.d_arc_m / r_m } else { TAU };
                let (lo_gap, hi_gap) = end_half_gaps(&angles, single);
                let (lo, hi) = (angles[0] - lo_gap, angles[angles.len() - 1] + hi_gap);
                Row {
                    z_m,
                    extent_rad: (lo, hi.min(lo + TAU)),
                    cells,
                }
            })
            .collect();
        rows.sort_by(|a, b| a.z_m.total_cmp(&b.z_m));
        let zs: Vec<f64> = rows.iter().map(|r| r.z_m).collect();
        let (lo_gap, hi_gap) = end_half_gaps(&zs, g.d_axial_m);
        Footprint {
            extent_m: (zs[0] - lo_gap, zs[zs.len() - 1] + hi_gap),
            rows,
        }
    }

    /// The cell whose footprint holds the point at polar angle `theta_rad`, height `z_m`.
    fn cell_at(&self, theta_rad: f64, z_m: f64) -> Option<usize> {
        let (z_lo, z_hi) = self.extent_m;
        if !(z_m >= z_lo && z_m <= z_hi) {
            return None;
        }
        let row = nearest(&self.rows, z_m, |r| r.z_m)?;
        let (lo, hi) = row.extent_rad;
        let a = lo + (theta_rad - lo).rem_euclid(TAU);
        if a > hi {
            return None;
        }
        nearest(&row.cells, a, |c| c.angle_rad).map(|c| c.cell)
    }
}

/// The item of `sorted` (increasing in `key`) whose key is nearest `x`.
fn nearest<T>(sorted: &[T], x: f64, key: impl Fn(&T) -> f64) -> Option<&T> {
    let k = sorted.partition_point(|t| key(t) < x);
    let below = k.checked_sub(1).and_then(|i| sorted.get(i));
    match (below, sorted.get(k)) {
        (Some(b), Some(a)) => Some(if x - key(b) <= key(a) - x { b } else { a }),
        (b, a) => b.or(a),
    }
}

/// The cuffs' footprints on the limb in the secured state: which cell lies over a point of the
/// skin, and its pressure.
pub(crate) struct Painter<'a> {
    sol: &'a Solution,
    /// `(index into sol.cuffs, footprint)` of every cuff with cells.
    footprints: Vec<(usize, Footprint)>,
}

impl<'a> Painter<'a> {
    /// The footprints of `sol`'s cuffs at its secured pose.
    pub(crate) fn new(sol: &'a Solution) -> Painter<'a> {
        let footprints = sol
            .cuffs
            .iter()
            .enumerate()
            // a grid holds n_arc × n_axial ≥ 1 cells; anything else (never built) is skipped
            // rather than indexed out of bounds
            .filter(|(_, c)| {
                let g = &c.grid;
                !g.cells.is_empty() && g.cells.len() == g.n_arc * g.n_axial
            })
            .map(|(ci, c)| (ci, Footprint::of(c, &sol.pose)))
            .collect();
        Painter { sol, footprints }
    }

    /// `(cuff index, pressure in Pa)` of the cell over the skin point at polar angle
    /// `theta_rad` and height `z_m`; where several cuffs' footprints overlap, the cuff pressing
    /// hardest (the first of them when none presses); `None` where no cuff lies.
    pub(crate) fn at(&self, theta_rad: f64, z_m: f64) -> Option<(usize, f64)> {
        self.cell_at(theta_rad, z_m).map(|(ci, _, p)| (ci, p))
    }

    /// As [`Painter::at`], with the cell's index in its cuff's grid: `(cuff, cell, Pa)`.
    pub(crate) fn cell_at(&self, theta_rad: f64, z_m: f64) -> Option<(usize, usize, f64)> {
        let mut best: Option<(usize, usize, f64)> = None;
        for (ci, fp) in &self.footprints {
            let Some(k) = fp.cell_at(theta_rad, z_m) else {
                continue;
            };
            let p = self.sol.cuffs[*ci]
                .pressures_pa
                .get(k)
                .copied()
                .unwrap_or(0.0);
            if best.is_none_or(|(_, _, q)| p > q) {
                best = Some((*ci, k, p));
            }
        }
        best
    }
}

/// The secured state's pressure at every vertex of `mesh` ([`Painter::at`]).
pub(crate) fn paint(mesh: &LimbMesh, painter: &Painter) -> VertexPressure {
    let n = mesh.theta_z.len();
    let mut out = VertexPressure {
        pressure_pa: vec![0.0; n],
        cuff: vec![-1; n],
    };
    // the axis points of the end caps (the last two vertices) are off the skin: never under a cuff
    for (v, &(theta, z)) in mesh.theta_z.iter().enumerate().take(mesh.ring_vertices()) {
        if let Some((ci, p)) = painter.at(theta, z) {
            out.pressure_pa[v] = p;
            out.cuff[v] = ci as i32;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_picks_the_closer_neighbour_and_the_ends() {
        let xs = [0.0, 1.0, 3.0];
        let id = |x: &f64| *x;
        assert_eq!(nearest(&xs, -5.0, id), Some(&0.0));
        assert_eq!(nearest(&xs, 0.4, id), Some(&0.0));
        assert_eq!(nearest(&xs, 2.1, id), Some(&3.0));
        assert_eq!(nearest(&xs, 9.0, id), Some(&3.0));
        assert_eq!(nearest::<f64>(&[], 1.0, id), None);
    }

    #[test]
    fn wrap_pi_maps_into_the_half_open_interval() {
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert_eq!(wrap_pi(-PI), PI);
        assert!((wrap_pi(0.1) - 0.1).abs() < 1e-15);
    }
}
