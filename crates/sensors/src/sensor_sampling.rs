//! A pressure-sensor array (e.g. a Tekscan 9811E, 16 × 6 sensels) lying on a cuff's foam surface:
//! the simulated pressure map sampled onto its sensels.
//!
//! ## Geometry
//!
//! The foam surface is unrolled to the plane `(s, z)`: `s` the arc length from the cuff's centre
//! line, `z` the axial offset from its mid-plane (the coordinates of
//! [`cuff_geometry::cuff_grid::Cell`]). The simulated map is piecewise constant on the regular
//! cell grid: cell `(i, j)` (stored at `j · n_arc + i`) covers
//!
//! ```text
//! C_ij = [s₀ + i Δs, s₀ + (i+1) Δs] × [z₀ + j Δz, z₀ + (j+1) Δz]
//! ```
//!
//! with pressure `p_ij`; outside the grid there is no foam and no pressure. A conforming shell's
//! grid (`cuff_geometry::conforming`) has its cells equal in angle, so along the arc they are
//! not equal in length and differ from row to row: there row `j`'s cell `i` spans
//! `[e_j,i, e_j,i+1]`, the arc lengths of its edge angles, which the grid carries
//! (`CellGrid::arc_edges_m`), so that the cells still tile each row without gaps.
//!
//! The sensor is centred at `(s_c, z_c)` and turned by `θ` from the arc direction towards the
//! axis. In its own frame, columns run along `X` and rows along `Y`; sensel `(r, c)` of an
//! `R × C` array with pitches `Δr` (rows) and `Δc` (columns) has its centre at
//!
//! ```text
//! x = (c + ½ − C/2) Δc,   y = (r + ½ − R/2) Δr
//! s = s_c + x cos θ − y sin θ,   z = z_c + x sin θ + y cos θ
//! ```
//!
//! so at `θ = 0` columns run along the arc and rows along the axis, row 0 at the `−z` end. Its
//! footprint `F_rc` is the `Δc × Δr` rectangle around that centre (the full pitch: the sensels
//! tile the sensor without gaps), of area `A_s = Δr Δc`.
//!
//! ## Sampling
//!
//! Each sensel reads the area-average pressure over its footprint, with no pressure where the
//! footprint hangs off the foam:
//!
//! ```text
//! p_rc = (1/A_s) Σ_ij p_ij |F_rc ∩ C_ij|
//! ```
//!
//! The overlaps `|F_rc ∩ C_ij|` are computed **exactly**: the footprint (a convex quadrilateral)
//! is clipped against each cell rectangle it can reach (Sutherland–Hodgman) and the clipped
//! polygon's area taken with the shoelace formula. So a uniform map reads exactly uniform on
//! every sensel that lies wholly on the foam, and `Σ_rc p_rc A_s` is exactly the map's force
//! over the sensor's footprint, `Σ_ij p_ij |F ∩ C_ij|` (up to rounding).
//!
//! A sensel whose footprint does not touch the foam surface at all (covered area below
//! [`MIN_COVERED_FRACTION`] of `A_s`) is masked (`None`, Tekscan's `B`). A sensel partly off the
//! foam reads the force on its covered part over its whole area, as a real sensel hanging over
//! the foam's edge would.
//!
//! Pressures come in Pa (the solver's unit) and leave in kPa (the unit of
//! [`crate::map_metrics`]); lengths come in m, and the sensor grid of the sequence is in mm with
//! the sensel area `Δr Δc`.

use crate::SensorsError;
use cuff_geometry::cuff_grid::CellGrid;

use crate::map_metrics::{PressureFrame, PressureSequence, SensorGrid};

/// A sensel whose footprint covers less than this fraction of its area on the foam surface is
/// masked: it lies off the cuff (the fraction guards against slivers from rounding).
pub const MIN_COVERED_FRACTION: f64 = 1e-9;

/// Relative tolerance (of the grid's span) of the checks that every cell lies on its row's axial
/// centre, and, for a regular grid, where the first cell and the cell size put it.
const GRID_REGULARITY_REL_TOL: f64 = 1e-9;

const KPA_PER_PA: f64 = 1e-3;
const MM_PER_M: f64 = 1e3;

/// Where a sensor array lies on a cuff's unrolled foam surface, and its sensel layout (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorPlacement {
    /// Sensor centre `[s_c, z_c]`: arc length from the cuff's centre line and axial offset from
    /// its mid-plane (m).
    pub centre_m: [f64; 2],
    /// Turn `θ` of the sensor's X (column) axis from the arc direction towards the axis (rad).
    pub angle_rad: f64,
    /// Number of sensel rows `R` (along the sensor's Y).
    pub rows: usize,
    /// Number of sensel columns `C` (along the sensor's X).
    pub cols: usize,
    /// Row pitch `Δr` (m), > 0.
    pub row_spacing_m: f64,
    /// Column pitch `Δc` (m), > 0.
    pub col_spacing_m: f64,
}

impl SensorPlacement {
    /// Check the numbers: at least one sensel, finite centre and angle, positive pitches.
    pub fn validate(&self) -> Result<(), SensorsError> {
        if self.rows == 0 || self.cols == 0 {
            return Err(SensorsError::EmptySensor {
                rows: self.rows,
                cols: self.cols,
            });
        }
        let finite = "a finite number";
        for (what, value) in [
            ("centre arc (m)", self.centre_m[0]),
            ("centre axial (m)", self.centre_m[1]),
            ("angle (rad)", self.angle_rad),
        ] {
            if !value.is_finite() {
                return Err(SensorsError::BadPlacement {
                    what,
                    value,
                    expected: finite,
                });
            }
        }
        for (what, value) in [
            ("row spacing (m)", self.row_spacing_m),
            ("column spacing (m)", self.col_spacing_m),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(SensorsError::BadPlacement {
                    what,
                    value,
                    expected: "a positive finite number",
                });
            }
        }
        Ok(())
    }

    /// The sensel grid of the sampled sequence: mm, sensel area `Δr Δc`.
    pub fn sensor_grid(&self) -> SensorGrid {
        SensorGrid {
            rows: self.rows,
            cols: self.cols,
            row_spacing_mm: self.row_spacing_m * MM_PER_M,
            col_spacing_mm: self.col_spacing_m * MM_PER_M,
            sensel_area_mm2: Some(self.row_spacing_m * self.col_spacing_m * MM_PER_M * MM_PER_M),
        }
    }

    /// A point given in the sensor's own frame as [`crate::map_metrics`] reports it (mm from the
    /// sensor's corner: `X = (c + ½) Δc`, `Y = (r + ½) Δr` at sensel centres, e.g. a CoP) on the
    /// unrolled foam surface `[s, z]` (m).
    pub fn sensor_mm_to_surface_m(&self, xy_mm: [f64; 2]) -> [f64; 2] {
        let x = xy_mm[0] / MM_PER_M - 0.5 * self.cols as f64 * self.col_spacing_m;
        let y = xy_mm[1] / MM_PER_M - 0.5 * self.rows as f64 * self.row_spacing_m;
        self.local_to_surface(x, y)
    }

    /// Centre of sensel `(row, col)` on the unrolled surface `[s, z]` (m).
    pub fn sensel_centre_m(&self, row: usize, col: usize) -> [f64; 2] {
        let (x, y) = self.local_centre(row, col);
        self.local_to_surface(x, y)
    }

    /// Corners of sensel `(row, col)`'s footprint on the unrolled surface `[s, z]` (m),
    /// counter-clockwise in `(s, z)` (for any θ: the map is a rotation).
    pub fn sensel_corners_m(&self, row: usize, col: usize) -> [[f64; 2]; 4] {
        let (x, y) = self.local_centre(row, col);
        let (hx, hy) = (0.5 * self.col_spacing_m, 0.5 * self.row_spacing_m);
        [
            self.local_to_surface(x - hx, y - hy),
            self.local_to_surface(x + hx, y - hy),
            self.local_to_surface(x + hx, y + hy),
            self.local_to_surface(x - hx, y + hy),
        ]
    }

    fn local_centre(&self, row: usize, col: usize) -> (f64, f64) {
        (
            (col as f64 + 0.5 - 0.5 * self.cols as f64) * self.col_spacing_m,
            (row as f64 + 0.5 - 0.5 * self.rows as f64) * self.row_spacing_m,
        )
    }

    fn local_to_surface(&self, x: f64, y: f64) -> [f64; 2] {
        let (sin, cos) = self.angle_rad.sin_cos();
        [
            self.centre_m[0] + x * cos - y * sin,
            self.centre_m[1] + x * sin + y * cos,
        ]
    }
}

/// Where a grid's cells lie along the arc of the unrolled foam surface.
#[derive(Debug, Clone, PartialEq)]
enum ArcEdges {
    /// Every row alike, cells `Δs` wide from `s₀` (a circular-arc shell's grid).
    Regular { s0: f64, ds: f64 },
    /// Row `j`'s cell `i` spans `[e[j(n+1) + i], e[j(n+1) + i + 1]]`, `n` cells a row: a
    /// conforming shell's rows, equal in angle but not in arc length (the grid's
    /// `arc_edges_m`).
    Rows(Vec<f64>),
}

/// The cell lattice of a grid: rows `Δz` apart from `z₀`, each row's cells along the arc.
#[derive(Debug, Clone, PartialEq)]
struct Lattice {
    z0: f64,
    dz: f64,
    n_arc: usize,
    n_axial: usize,
    arc: ArcEdges,
}

impl Lattice {
    fn of(grid: &CellGrid) -> Result<Self, SensorsError> {
        let n = grid.n_arc * grid.n_axial;
        if n == 0 || grid.cells.len() != n {
            return Err(SensorsError::GridSize {
                n_arc: grid.n_arc,
                n_axial: grid.n_axial,
                cells: grid.cells.len(),
            });
        }
        let (ds, dz) = (grid.d_arc_m, grid.d_axial_m);
        if !(ds.is_finite() && ds > 0.0 && dz.is_finite() && dz > 0.0) {
            return Err(SensorsError::IrregularGrid {
                what: "cell size not positive",
            });
        }
        // n ≥ 1 and `cells.len() == n` (checked above).
        let first = &grid.cells[0];
        let s0 = first.arc_m - 0.5 * ds;
        let z0 = first.axial_m - 0.5 * dz;
        if !(s0.is_finite() && z0.is_finite()) {
            return Err(SensorsError::IrregularGrid {
                what: "first cell not finite",
            });
        }
        let span = (grid.n_arc as f64 * ds).max(grid.n_axial as f64 * dz);
        let tol = GRID_REGULARITY_REL_TOL * span;
        let near = |a: f64, b: f64| (a - b).abs() <= tol; // false for NaN
        for (j, row) in grid.cells.chunks(grid.n_arc).enumerate() {
            let z = z0 + (j as f64 + 0.5) * dz;
            if !row.iter().all(|c| near(c.axial_m, z)) {
                return Err(SensorsError::IrregularGrid {
                    what: "a cell not on its row's axial centre z₀ + (j + ½) Δz",
                });
            }
        }
        let arc = if grid.arc_edges_m.is_empty() {
            let regular = grid.cells.chunks(grid.n_arc).all(|row| {
                let at = |i: usize| s0 + (i as f64 + 0.5) * ds;
                row.iter().enumerate().all(|(i, c)| near(c.arc_m, at(i)))
            });
            if !regular {
                return Err(SensorsError::IrregularGrid {
                    what: "cells unequal along the arc, and no arc edges given",
                });
            }
            ArcEdges::Regular { s0, ds }
        } else {
            check_edges(grid)?;
            ArcEdges::Rows(grid.arc_edges_m.clone())
        };
        Ok(Self {
            z0,
            dz,
            n_arc: grid.n_arc,
            n_axial: grid.n_axial,
            arc,
        })
    }

    /// Row `j`'s cell `i` along the arc, `[lo, hi]` (m).
    fn cell_arc(&self, j: usize, i: usize) -> (f64, f64) {
        match &self.arc {
            ArcEdges::Regular { s0, ds } => {
                let s_a = s0 + i as f64 * ds;
                (s_a, s_a + ds)
            }
            ArcEdges::Rows(e) => {
                let k = j * (self.n_arc + 1) + i;
                (e[k], e[k + 1])
            }
        }
    }

    /// Row `j`'s cell index range `[lo, hi)` that the arc interval `[a, b]` can reach.
    fn arc_range(&self, j: usize, a: f64, b: f64) -> (usize, usize) {
        match &self.arc {
            ArcEdges::Regular { s0, ds } => Self::range(a, b, *s0, *ds, self.n_arc),
            ArcEdges::Rows(e) => {
                let row = &e[j * (self.n_arc + 1)..(j + 1) * (self.n_arc + 1)];
                // the first cell whose upper edge passes `a`, and the cells whose lower edge is
                // before `b` (edges increase, checked in `row_edges`)
                let lo = row[1..].partition_point(|&x| x <= a);
                let hi = row[..self.n_arc].partition_point(|&x| x < b);
                (lo, hi.max(lo))
            }
        }
    }

    /// The arc the grid covers, `[lo, hi]` (m), over all rows.
    fn arc_extent(&self) -> (f64, f64) {
        match &self.arc {
            ArcEdges::Regular { s0, ds } => (*s0, s0 + self.n_arc as f64 * ds),
            ArcEdges::Rows(e) => e
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                    (lo.min(x), hi.max(x))
                }),
        }
    }

    /// Cell index range `[lo, hi)` along one direction that `[a, b]` can reach.
    fn range(a: f64, b: f64, origin: f64, d: f64, n: usize) -> (usize, usize) {
        // Clamped to [0, n] (NaN → 0: `max` drops it) before the cast, so the index range stays
        // inside the grid whatever the placement.
        let clamp = |v: f64| v.max(0.0).min(n as f64) as usize;
        (
            clamp(((a - origin) / d).floor()),
            clamp(((b - origin) / d).ceil()),
        )
    }
}

/// A grid's `arc_edges_m`: `n_arc + 1` a row, finite, increasing, each cell's centre within
/// its edges.
fn check_edges(grid: &CellGrid) -> Result<(), SensorsError> {
    let n = grid.n_arc + 1;
    if grid.arc_edges_m.len() != n * grid.n_axial {
        return Err(SensorsError::IrregularGrid {
            what: "arc edges not n_arc + 1 a row",
        });
    }
    let rows = grid
        .arc_edges_m
        .chunks(n)
        .zip(grid.cells.chunks(grid.n_arc));
    for (edges, cells) in rows {
        let ok = edges.iter().all(|e| e.is_finite())
            && edges
                .windows(2)
                .zip(cells)
                .all(|(e, c)| e[0] < e[1] && (e[0]..=e[1]).contains(&c.arc_m));
        if !ok {
            return Err(SensorsError::IrregularGrid {
                what: "arc edges not increasing about their cells' centres",
            });
        }
    }
    Ok(())
}

/// A convex polygon of at most [`Poly::CAP`] vertices (a quadrilateral clipped by four
/// half-planes has at most eight).
#[derive(Clone, Copy)]
struct Poly {
    pts: [[f64; 2]; Poly::CAP],
    n: usize,
}

impl Poly {
    const CAP: usize = 8;

    fn quad(q: [[f64; 2]; 4]) -> Self {
        let mut pts = [[0.0; 2]; Self::CAP];
        pts[..4].copy_from_slice(&q);
        Self { pts, n: 4 }
    }

    /// Keep the part with `sign · (p[axis] − bound) ≤ 0` (Sutherland–Hodgman, one edge).
    fn clip(&self, axis: usize, bound: f64, sign: f64) -> Self {
        let mut out = Self {
            pts: [[0.0; 2]; Self::CAP],
            n: 0,
        };
        if self.n == 0 {
            return out;
        }
        let inside = |p: &[f64; 2]| sign * (p[axis] - bound) <= 0.0;
        let mut push = |p: [f64; 2]| {
            if out.n < Self::CAP {
                out.pts[out.n] = p;
                out.n += 1;
            }
        };
        for k in 0..self.n {
            let a = self.pts[k];
            let b = self.pts[(k + 1) % self.n];
            let (ia, ib) = (inside(&a), inside(&b));
            if ia {
                push(a);
            }
            if ia != ib {
                // the edge crosses the bound: a[axis] ≠ b[axis] here
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            }
        }
        out
    }

    /// Part inside `[lo, hi]` along `axis`.
    fn slab(&self, axis: usize, lo: f64, hi: f64) -> Self {
        self.clip(axis, lo, -1.0).clip(axis, hi, 1.0)
    }

    /// Shoelace area (positive for counter-clockwise vertices).
    fn area(&self) -> f64 {
        if self.n < 3 {
            return 0.0;
        }
        let mut twice = 0.0;
        for k in 0..self.n {
            let a = self.pts[k];
            let b = self.pts[(k + 1) % self.n];
            twice += a[0] * b[1] - b[0] * a[1];
        }
        0.5 * twice.abs()
    }

    fn bounds(&self, axis: usize) -> (f64, f64) {
        self.pts[..self.n]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[axis]), hi.max(p[axis]))
            })
    }
}

/// The overlap weights of a sensor on one cell grid: for each sensel, the cells its footprint
/// touches and the exact overlap areas `|F_rc ∩ C_ij|`.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorFootprint {
    placement: SensorPlacement,
    lattice: Lattice,
    /// Row-major per sensel: `(cell index, overlap area m²)`.
    weights: Vec<Vec<(usize, f64)>>,
    /// Row-major per sensel: covered area / sensel area.
    covered: Vec<f64>,
}

impl SensorFootprint {
    /// The overlaps of `placement` with `grid`; [`SensorsError::OffSurface`] when no sensel
    /// touches the foam.
    pub fn new(placement: &SensorPlacement, grid: &CellGrid) -> Result<Self, SensorsError> {
        Self::on_lattice(placement, Lattice::of(grid)?)
    }

    fn on_lattice(placement: &SensorPlacement, lat: Lattice) -> Result<Self, SensorsError> {
        placement.validate()?;
        let area_s = placement.row_spacing_m * placement.col_spacing_m;
        let n_sensels = placement.rows * placement.cols;
        let mut weights = Vec::with_capacity(n_sensels);
        let mut covered = Vec::with_capacity(n_sensels);
        for r in 0..placement.rows {
            for c in 0..placement.cols {
                let quad = Poly::quad(placement.sensel_corners_m(r, c));
                let mut w = Vec::new();
                let mut sum = 0.0;
                let (zlo, zhi) = quad.bounds(1);
                let (j0, j1) = Lattice::range(zlo, zhi, lat.z0, lat.dz, lat.n_axial);
                for j in j0..j1 {
                    let z_a = lat.z0 + j as f64 * lat.dz;
                    let strip = quad.slab(1, z_a, z_a + lat.dz);
                    if strip.n < 3 {
                        continue;
                    }
                    let (slo, shi) = strip.bounds(0);
                    let (i0, i1) = lat.arc_range(j, slo, shi);
                    for i in i0..i1 {
                        let (s_a, s_b) = lat.cell_arc(j, i);
                        let a = strip.slab(0, s_a, s_b).area();
                        if a > 0.0 {
                            w.push((j * lat.n_arc + i, a));
                            sum += a;
                        }
                    }
                }
                weights.push(w);
                covered.push(sum / area_s);
            }
        }
        if covered.iter().all(|&f| f < MIN_COVERED_FRACTION) {
            let (arc_lo, arc_hi) = lat.arc_extent();
            return Err(SensorsError::OffSurface {
                arc_mm: placement.centre_m[0] * MM_PER_M,
                axial_mm: placement.centre_m[1] * MM_PER_M,
                arc_range_mm: [arc_lo * MM_PER_M, arc_hi * MM_PER_M],
                axial_range_mm: [
                    lat.z0 * MM_PER_M,
                    (lat.z0 + lat.n_axial as f64 * lat.dz) * MM_PER_M,
                ],
            });
        }
        Ok(Self {
            placement: *placement,
            lattice: lat,
            weights,
            covered,
        })
    }

    /// The placement these weights belong to.
    pub fn placement(&self) -> &SensorPlacement {
        &self.placement
    }

    /// Per sensel (row-major): the share of its footprint on the foam surface, in [0, 1].
    pub fn covered_fractions(&self) -> &[f64] {
        &self.covered
    }

    /// Per sensel (row-major): `true` when it is masked (off the foam).
    pub fn masked(&self) -> Vec<bool> {
        self.covered
            .iter()
            .map(|&f| f < MIN_COVERED_FRACTION)
            .collect()
    }

    /// Sample one map (cell pressures in Pa, in the grid's cell order) onto the sensels:
    /// row-major readings in kPa, `None` for masked sensels.
    pub fn sample_kpa(&self, pressures_pa: &[f64]) -> Result<Vec<Option<f64>>, SensorsError> {
        let expected = self.lattice.n_arc * self.lattice.n_axial;
        if pressures_pa.len() != expected {
            return Err(SensorsError::PressureCount {
                expected,
                found: pressures_pa.len(),
            });
        }
        if let Some((cell, &value)) = pressures_pa
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.is_finite() && **p >= 0.0))
        {
            return Err(SensorsError::BadPressure { cell, value });
        }
        let area_s = self.placement.row_spacing_m * self.placement.col_spacing_m;
        Ok(self
            .weights
            .iter()
            .zip(&self.covered)
            .map(|(w, &f)| {
                (f >= MIN_COVERED_FRACTION).then(|| {
                    // Weights index cells of the lattice, < n_arc · n_axial = `pressures_pa.len()`
                    // (checked above).
                    let force: f64 = w.iter().map(|&(i, a)| pressures_pa[i] * a).sum();
                    force / area_s * KPA_PER_PA
                })
            })
            .collect())
    }
}

/// One simulated pressure map of a cuff: its cell grid and the cell pressures (Pa).
#[derive(Debug, Clone, Copy)]
pub struct CuffMap<'a> {
    /// The cuff's cell grid.
    pub grid: &'a CellGrid,
    /// One pressure per cell of `grid` (Pa).
    pub pressures_pa: &'a [f64],
}

/// Sample a series of maps of one cuff (e.g. the secured state, then each load case) onto a
/// sensor: one frame per map, in order, no frame times. The overlaps are computed once per
/// distinct grid geometry.
pub fn sample_sequence(
    placement: &SensorPlacement,
    maps: &[CuffMap<'_>],
) -> Result<PressureSequence, SensorsError> {
    if maps.is_empty() {
        return Err(SensorsError::NoMaps);
    }
    let mut footprint: Option<(&CellGrid, SensorFootprint)> = None;
    let mut frames = Vec::with_capacity(maps.len());
    for m in maps {
        // the same grid (the usual case: one cuff's maps) keeps its overlaps unchecked
        let fp = match footprint.take() {
            Some((g, fp)) if std::ptr::eq(g, m.grid) => fp,
            Some((_, fp)) => match Lattice::of(m.grid)? {
                lattice if lattice == fp.lattice => fp,
                lattice => SensorFootprint::on_lattice(placement, lattice)?,
            },
            None => SensorFootprint::on_lattice(placement, Lattice::of(m.grid)?)?,
        };
        frames.push(PressureFrame {
            time_s: None,
            values_kpa: fp.sample_kpa(m.pressures_pa)?,
        });
        footprint = Some((m.grid, fp));
    }
    PressureSequence::new(placement.sensor_grid(), frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn clipping_a_unit_square() {
        let sq = Poly::quad([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert!((sq.area() - 1.0).abs() < TOL);
        assert!((sq.slab(0, 0.25, 0.5).area() - 0.25).abs() < TOL);
        assert!((sq.slab(0, 0.25, 0.5).slab(1, -1.0, 0.5).area() - 0.125).abs() < TOL);
        assert!(sq.slab(0, 2.0, 3.0).area().abs() < TOL);
        // a diamond (square turned 45°) cut in half along x = 0
        let d = Poly::quad([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]);
        assert!((d.area() - 2.0).abs() < TOL);
        assert!((d.slab(0, 0.0, 5.0).area() - 1.0).abs() < TOL);
        // and its corner x > 0.5: a triangle of base 1, height 0.5
        assert!((d.slab(0, 0.5, 5.0).area() - 0.25).abs() < TOL);
    }

    #[test]
    fn sensel_layout_follows_the_angle() {
        let p = SensorPlacement {
            centre_m: [0.01, -0.002],
            angle_rad: std::f64::consts::FRAC_PI_2,
            rows: 4,
            cols: 2,
            row_spacing_m: 0.005,
            col_spacing_m: 0.003,
        };
        // at 90°, X (columns) points along +axial and Y (rows) along −arc
        let c00 = p.sensel_centre_m(0, 0);
        assert!((c00[0] - (0.01 + 1.5 * 0.005)).abs() < TOL);
        assert!((c00[1] - (-0.002 - 0.5 * 0.003)).abs() < TOL);
        let corner = p.sensor_mm_to_surface_m([0.5 * 3.0, 0.5 * 5.0]);
        assert!((corner[0] - c00[0]).abs() < TOL && (corner[1] - c00[1]).abs() < TOL);
        let bad = SensorPlacement {
            row_spacing_m: 0.0,
            ..p
        };
        assert!(matches!(
            bad.validate(),
            Err(SensorsError::BadPlacement { .. })
        ));
    }
}
