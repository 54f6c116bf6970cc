//! The cell grid on a cuff's foam surface.
//!
//! A cuff's rigid shell is a circular-cylindrical arc (inner radius `R_s`, curvature centre `c`
//! in the cross-section plane) spanning the wrap angle `W` centred on the facing angle `φ_f`;
//! its foam stack of total thickness `h` puts the foam surface on the concentric cylinder of
//! radius `R_f = R_s − h`. The grid has `n_arc` cells around the arc and `n_axial` along the
//! axis, each a patch of the foam surface with
//!
//! ```text
//! centre  p = c + R_f (cos φ, sin φ) + z ẑ,   φ = φ_f − W/2 + (i + ½) W / n_arc
//! normal  n = −(cos φ, sin φ, 0)              (out of the foam, towards the cavity)
//! area    A = R_f (W / n_arc) (w / n_axial)
//! ```
//!
//! and unrolled coordinates `arc = R_f (φ − φ_f)` (arc length from the centre line) and
//! `axial = z − z_c`.

use crate::error::GeometryError;
use crate::math::{Real, Vec2, Vec3};

/// The most cells one grid may have: 2²⁴ ≈ 1.7·10⁷ (about 1.3 GB of cells). Scene validation
/// caps a whole scene below this (4 × 10⁶ cells); this bound is the last line of defence that keeps
/// `n_arc · n_axial` from overflowing or exhausting memory whatever the caller.
pub const MAX_CELLS: usize = 1 << 24;

/// Where a cuff's foam surface is and how big it is (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CuffSurface {
    /// Curvature centre of shell and foam in the cross-section plane (m).
    pub centre_m: Vec2,
    /// Radius of the foam surface `R_f` (m).
    pub foam_radius_m: Real,
    /// Facing angle `φ_f`: direction from the curvature centre to the middle of the arc (rad).
    pub facing_rad: Real,
    /// Wrap angle `W` (rad), in (0, 2π).
    pub wrap_rad: Real,
    /// Axial position of the cuff's mid-plane (m).
    pub z_centre_m: Real,
    /// Axial width (m).
    pub width_m: Real,
}

/// One cell of the foam surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Centre of the patch on the foam surface (m, limb segment frame).
    pub centre: Vec3,
    /// Unit normal out of the foam, towards the cavity.
    pub normal: Vec3,
    /// Patch area (m²).
    pub area_m2: Real,
    /// Arc length from the cuff's centre line (m).
    pub arc_m: Real,
    /// Axial offset from the cuff's mid-plane (m).
    pub axial_m: Real,
}

/// The grid: cells stored arc-fastest (`index = j * n_arc + i`).
#[derive(Debug, Clone, PartialEq)]
pub struct CellGrid {
    /// The cells, arc-fastest.
    pub cells: Vec<Cell>,
    /// Cells around the arc.
    pub n_arc: usize,
    /// Cells along the axis.
    pub n_axial: usize,
    /// Cell size around the arc (m).
    pub d_arc_m: Real,
    /// Cell size along the axis (m).
    pub d_axial_m: Real,
    /// Where cells are unequal along the arc (a conforming shell's, equal in angle): row `j`'s
    /// cell `i` spans arc `[e[j(n_arc + 1) + i], e[j(n_arc + 1) + i + 1]]` (m, from the centre
    /// line). Empty when every cell is `d_arc_m` wide about its `arc_m`.
    pub arc_edges_m: Vec<Real>,
}

impl CellGrid {
    /// Whether cell `k` (arc-fastest) lies on the cuff's trim line: the first or last cell
    /// round the arc (the wrap edges) or along the axis (the axial ends).
    pub fn on_trim_line(&self, k: usize) -> bool {
        let (i, j) = (k % self.n_arc.max(1), k / self.n_arc.max(1));
        i == 0 || j == 0 || i + 1 == self.n_arc || j + 1 == self.n_axial
    }
}

impl CuffSurface {
    /// Angle of the arc's two edges: `(φ_f − W/2, φ_f + W/2)`.
    pub fn edge_angles(&self) -> (Real, Real) {
        (
            self.facing_rad - 0.5 * self.wrap_rad,
            self.facing_rad + 0.5 * self.wrap_rad,
        )
    }
    /// Unit in-plane direction of the facing angle.
    pub fn facing_dir(&self) -> Vec2 {
        Vec2::new(self.facing_rad.cos(), self.facing_rad.sin())
    }
    /// Arc length of the foam surface, `R_f W` (m).
    pub fn arc_length_m(&self) -> Real {
        self.foam_radius_m * self.wrap_rad
    }
    /// Area of the foam surface `R_f W w` (m²).
    pub fn area_m2(&self) -> Real {
        self.arc_length_m() * self.width_m
    }

    /// Build the `n_arc × n_axial` grid.
    pub fn grid(&self, n_arc: usize, n_axial: usize) -> Result<CellGrid, GeometryError> {
        if n_arc == 0 || n_axial == 0 {
            return Err(GeometryError::EmptyGrid { n_arc, n_axial });
        }
        if n_arc.checked_mul(n_axial).is_none_or(|n| n > MAX_CELLS) {
            return Err(GeometryError::GridTooLarge {
                n_arc,
                n_axial,
                max: MAX_CELLS,
            });
        }
        for (what, v) in [
            ("foam radius", self.foam_radius_m),
            ("wrap angle", self.wrap_rad),
            ("cuff width", self.width_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(GeometryError::NonPositive { what, value: v });
            }
        }
        let d_phi = self.wrap_rad / n_arc as Real;
        let d_z = self.width_m / n_axial as Real;
        let area = self.foam_radius_m * d_phi * d_z;
        let (phi0, _) = self.edge_angles();
        let mut cells = Vec::with_capacity(n_arc * n_axial);
        for j in 0..n_axial {
            let axial = -0.5 * self.width_m + (j as Real + 0.5) * d_z;
            for i in 0..n_arc {
                let phi = phi0 + (i as Real + 0.5) * d_phi;
                let (s, c) = phi.sin_cos();
                cells.push(Cell {
                    centre: Vec3::new(
                        self.centre_m.x + self.foam_radius_m * c,
                        self.centre_m.y + self.foam_radius_m * s,
                        self.z_centre_m + axial,
                    ),
                    normal: Vec3::new(-c, -s, 0.0),
                    area_m2: area,
                    arc_m: self.foam_radius_m * (phi - self.facing_rad),
                    axial_m: axial,
                });
            }
        }
        Ok(CellGrid {
            cells,
            n_arc,
            n_axial,
            d_arc_m: self.foam_radius_m * d_phi,
            d_axial_m: d_z,
            arc_edges_m: Vec::new(),
        })
    }
}

/// Roll the foam surface away from the limb near both axial edges with a circular flare of
/// radius `flare_m` (tangent to the flat surface `flare_m` from each edge): a cell at distance
/// `e < ρ` from its nearer edge moves back along its normal by `ρ − √(ρ² − (ρ − e)²)`, so the edge
/// itself stands `ρ` clear. Sharp edges (`ρ = 0`) are where pinch points form (thesis ch. 4).
pub fn apply_edge_flare(grid: &mut CellGrid, flare_m: Real) {
    if !(flare_m > 0.0) {
        return;
    }
    let half = 0.5 * grid.d_axial_m * grid.n_axial as Real;
    for c in &mut grid.cells {
        let e = half - c.axial_m.abs();
        if e < flare_m {
            let s = flare_m - e;
            let drop = flare_m - (flare_m * flare_m - s * s).max(0.0).sqrt();
            c.centre -= c.normal * drop;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a 5 × 4 grid the trim line is the outer ring: 2 (5 + 4) − 4 = 14 cells; the six inner
    /// ones (arc 1–3, axial 1–2) are not on it.
    #[test]
    fn the_trim_line_is_the_outer_ring_of_cells() {
        let s = CuffSurface {
            centre_m: Vec2::new(0.0, 0.0),
            foam_radius_m: 0.05,
            facing_rad: 0.0,
            wrap_rad: 2.0,
            z_centre_m: 0.0,
            width_m: 0.04,
        };
        let g = s.grid(5, 4).expect("grid");
        let on: Vec<usize> = (0..g.cells.len()).filter(|&k| g.on_trim_line(k)).collect();
        assert_eq!(on.len(), 14);
        for k in [6, 7, 8, 11, 12, 13] {
            assert!(!g.on_trim_line(k), "{k}");
        }
    }

    #[test]
    fn grid_area_normals_and_symmetry() {
        let s = CuffSurface {
            centre_m: Vec2::new(-0.01, 0.0),
            foam_radius_m: 0.065,
            facing_rad: std::f64::consts::PI,
            wrap_rad: 120f64.to_radians(),
            z_centre_m: 0.3,
            width_m: 0.04,
        };
        let g = s.grid(60, 8).expect("grid");
        let total: f64 = g.cells.iter().map(|c| c.area_m2).sum();
        assert!((total - s.area_m2()).abs() < 1e-12 * s.area_m2());
        for c in &g.cells {
            assert!((c.normal.norm() - 1.0).abs() < 1e-14);
            // the normal points at the curvature centre
            let to_c = Vec3::new(s.centre_m.x, s.centre_m.y, c.centre.z) - c.centre;
            assert!((to_c.normalize() - c.normal).norm() < 1e-12);
        }
        // arc coordinates are antisymmetric about the centre line
        let row = &g.cells[0..60];
        for i in 0..30 {
            assert!((row[i].arc_m + row[59 - i].arc_m).abs() < 1e-14);
        }
        assert!(s.grid(0, 3).is_err());
    }

    /// `n_arc · n_axial` may not overflow or ask for more than `MAX_CELLS` cells.
    #[test]
    fn oversized_grid_is_an_error_not_an_overflow() {
        let s = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: 0.06,
            facing_rad: 0.0,
            wrap_rad: 1.0,
            z_centre_m: 0.1,
            width_m: 0.04,
        };
        for (n_arc, n_axial) in [(usize::MAX, 2), (MAX_CELLS, 2), (1 << 13, (1 << 11) + 1)] {
            assert!(matches!(
                s.grid(n_arc, n_axial),
                Err(GeometryError::GridTooLarge { .. })
            ));
        }
        assert!(s.grid(MAX_CELLS / 4096, 4).is_ok());
    }
}

#[cfg(test)]
mod flare_tests {
    use super::*;

    #[test]
    fn flare_lifts_only_the_edge_band_by_the_circle() {
        let s = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: 0.06,
            facing_rad: 0.0,
            wrap_rad: 1.0,
            z_centre_m: 0.1,
            width_m: 0.04,
        };
        let flat = s.grid(10, 40).expect("grid");
        let mut g = flat.clone();
        apply_edge_flare(&mut g, 0.005);
        for (a, b) in flat.cells.iter().zip(&g.cells) {
            let e = 0.02 - a.axial_m.abs();
            let drop = (a.centre - b.centre).dot(&a.normal);
            if e >= 0.005 {
                assert_eq!(drop, 0.0);
            } else {
                let s = 0.005 - e;
                assert!((drop - (0.005 - (0.005f64.powi(2) - s * s).sqrt())).abs() < 1e-15);
                assert!(drop > 0.0);
            }
        }
    }
}
