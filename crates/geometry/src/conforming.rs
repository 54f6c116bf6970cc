//! The foam surface of a conforming (custom) cuff: the limb's own skin, offset by a standoff and
//! shaped by reliefs, trimmed to the cuff's wrap and width — and the cell grid on it.
//!
//! ## The surface
//! In the limb segment frame, with `ê(θ) = (cos θ, sin θ, 0)` and `r(θ, z)` the distance from
//! the limb axis to the skin ([`LimbSurface::radius_at`], analytic or scanned):
//!
//! ```text
//! p(θ, z) = R(θ, z) ê(θ) + z ẑ,      R = r(θ, z) + s + ρ(θ, z) + f(θ, z)
//! θ ∈ [φ_f − W/2, φ_f + W/2],        z ∈ [z_c − w/2, z_c + w/2]
//! ```
//!
//! with `s` the standoff (positive: clear of the skin; negative: pressed into it), `f` the
//! rectification field of [`crate::rectify`] (reductions and the wrap flare; 0 without), `φ_f` the
//! facing, `W` the wrap, `z_c` the mid-plane and `w` the width. The shell's inner face is this
//! surface pushed out along its outward normal by the foam stack; this module knows no foam, only
//! the surface.
//!
//! ## Reliefs
//! `ρ = Σ_k ρ_k`, each a smooth bump of depth `D` (positive pushes the surface **out**, away from
//! the limb: a rectification over a bony prominence; negative loads the skin) and radius `a`,
//! centred at angle `θ_k = φ_f + α_k` (`α_k` the relief's `arc` angle from the facing) and height
//! `z_k = z_c + ζ_k` (`ζ_k` its `axial` offset from the mid-plane):
//!
//! ```text
//! u = r_k · wrap(θ − θ_k),   v = z − z_k,   d = √(u² + v²)
//! ρ_k = D · ½ (1 + cos(π d / a))   for d < a,   0 beyond
//! ```
//!
//! `d` is the distance on the surface unrolled about the relief's centre: around the arc at the
//! radius `r_k = r(θ_k, z_k) + s` of the unrelieved surface there, along the axis as it stands;
//! `wrap` brings an angle into `(−π, π]`. The bump is C¹ (value and slope vanish at `d = a`,
//! the slope vanishes at `d = 0`), with
//! `∂ρ_k/∂θ = ρ_k'(d) · r_k u / d` and `∂ρ_k/∂z = ρ_k'(d) · v / d`,
//! `ρ_k'(d) = −D π/(2a) · sin(π d / a)`.
//!
//! ## Normals and areas
//! With `R_θ = ∂R/∂θ`, `R_z = ∂R/∂z` and `ê⊥ = (−sin θ, cos θ, 0)`:
//!
//! ```text
//! p_θ = R_θ ê + R ê⊥,     p_z = R_z ê + ẑ,     p_θ × p_z = R ê − R_θ ê⊥ − R R_z ẑ
//! ```
//!
//! `p_θ × p_z` points away from the axis. A cell's normal is out of the foam, towards the limb:
//! `n = −(p_θ × p_z)/|p_θ × p_z|`, `|p_θ × p_z| = √(R² + R_θ² + R² R_z²)`, and its area is
//! `A = |p_θ × p_z| Δθ Δz` at the cell's parameter centre.
//!
//! ## The grid
//! `n_arc × n_axial` cells, arc-fastest (`index = j n_arc + i`), at parameter centres
//! `θ_i = φ_f − W/2 + (i + ½) Δθ`, `z_j = z_c − w/2 + (j + ½) Δz`, `Δθ = W/n_arc`,
//! `Δz = w/n_axial`. Unrolled coordinates: `axial = z − z_c`, and `arc` the signed arc length of
//! the section curve `θ ↦ p(θ, z_j)` from the centre line `θ = φ_f`,
//! `arc(θ) = ∫_{φ_f}^{θ} √(R² + R_θ²) dθ'`, integrated half-cell by half-cell with 3-point
//! Gauss–Legendre. The grid's nominal cell sizes are `Δs = (mean over rows of the row's arc
//! length) / n_arc` and `Δz`.
//!
//! On a circular limb of radius `R_L`, with `s = 0` and no relief, every formula reduces to the
//! circular grid of [`CuffSurface::grid`] with centre 0 and foam radius `R_L`: `R_θ = R_z = 0`,
//! `n = −ê`, `A = R_L Δθ Δz`, `arc = R_L (θ − φ_f)` (to rounding).

use crate::cuff_grid::{Cell, CellGrid, CuffSurface, MAX_CELLS};
use crate::error::GeometryError;
use crate::limb::{LimbSurface, PolarRadius};
use crate::math::{Real, Vec2, Vec3};
use crate::rectify::{wrap_pi, FieldFrame, Rectification};
use std::f64::consts::{PI, TAU};

/// Parameter samples `(around, along)` of the fixed midpoint rule behind
/// [`ConformingSurface::mean_radius_m`].
const MEAN_SAMPLES: (usize, usize) = (64, 16);

/// Nodes and weights of 3-point Gauss–Legendre on `[−1, 1]`.
const GAUSS3: [(Real, Real); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// One relief of a conforming shell: a smooth bump of the foam surface (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relief {
    /// Angle of its centre from the cuff's facing direction, `α` (rad, counter-clockwise).
    pub arc_rad: Real,
    /// Axial offset of its centre from the cuff's mid-plane, `ζ` (m).
    pub axial_m: Real,
    /// Radius `a` of the bump on the unrolled surface (m, > 0).
    pub radius_m: Real,
    /// Depth `D` at its centre (m): positive pushes the surface out (relief), negative in (load).
    pub depth_m: Real,
}

/// A conforming cuff's foam surface about the limb axis (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct ConformingSurface {
    /// The limb it is shaped on.
    pub limb: LimbSurface,
    /// Standoff `s` of the surface from the skin (m; negative presses into it).
    pub standoff_m: Real,
    /// The reliefs, summed.
    pub reliefs: Vec<Relief>,
    /// Reductions and the wrap flare ([`crate::rectify`]); empty for a skin copy.
    pub rectification: Rectification,
    /// Facing angle `φ_f`: the middle of the wrap (rad).
    pub facing_rad: Real,
    /// Wrap angle `W` (rad), in (0, 2π).
    pub wrap_rad: Real,
    /// Axial position of the cuff's mid-plane `z_c` (m).
    pub z_centre_m: Real,
    /// Axial width `w` (m).
    pub width_m: Real,
}

/// The surface sampled at its parameter nodes, for meshing: `(n_arc + 1) × (n_axial + 1)`
/// points, arc-fastest, from the edge `φ_f − W/2, z_c − w/2`.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceNodes {
    /// Points on the surface (m, limb segment frame).
    pub points: Vec<Vec3>,
    /// Unit normals **away from the limb** (outward: towards the shell), one per point.
    pub normals_out: Vec<Vec3>,
    /// Nodes around the arc (`n_arc + 1`).
    pub n_arc_nodes: usize,
    /// Nodes along the axis (`n_axial + 1`).
    pub n_axial_nodes: usize,
}

impl ConformingSurface {
    /// Check the surface's numbers: wrap in (0, 2π), width positive, every value finite, every
    /// relief's radius positive.
    pub fn check(&self) -> Result<(), GeometryError> {
        if !(self.wrap_rad > 0.0 && self.wrap_rad < TAU) {
            return Err(GeometryError::WrapOutOfRange {
                wrap_rad: self.wrap_rad,
            });
        }
        positive("cuff width", self.width_m)?;
        finite("standoff", self.standoff_m)?;
        finite("facing angle", self.facing_rad)?;
        finite("cuff mid-plane", self.z_centre_m)?;
        for r in &self.reliefs {
            positive("relief radius", r.radius_m)?;
            finite("relief arc angle", r.arc_rad)?;
            finite("relief axial offset", r.axial_m)?;
            finite("relief depth", r.depth_m)?;
        }
        self.rectification.check()
    }

    /// Angle of the wrap's two edges: `(φ_f − W/2, φ_f + W/2)`.
    pub fn edge_angles(&self) -> (Real, Real) {
        (
            self.facing_rad - 0.5 * self.wrap_rad,
            self.facing_rad + 0.5 * self.wrap_rad,
        )
    }

    /// The surface with its reliefs' centres found on the limb, for many queries.
    fn shaped(&self) -> Shaped<'_> {
        let centres = self
            .reliefs
            .iter()
            .map(|k| {
                let (theta_k, z_k) = (self.facing_rad + k.arc_rad, self.z_centre_m + k.axial_m);
                let r_k = self.limb.radius_at(theta_k, z_k).r_m + self.standoff_m;
                (theta_k, z_k, r_k)
            })
            .collect();
        let (lo, hi) = self.edge_angles();
        let edge = |t: Real| self.limb.radius_at(t, self.z_centre_m).r_m + self.standoff_m;
        Shaped {
            surface: self,
            centres,
            frame: FieldFrame {
                facing_rad: self.facing_rad,
                wrap_rad: self.wrap_rad,
                z_centre_m: self.z_centre_m,
                edge_radii_m: (edge(lo), edge(hi)),
                half_width_m: 0.5 * self.width_m,
            },
        }
    }

    /// The reliefs' sum `ρ(θ, z)` with its derivatives (in a [`PolarRadius`]: `r_m = ρ`).
    pub fn relief_at(&self, theta: Real, z: Real) -> PolarRadius {
        self.shaped().relief_at(theta, z)
    }

    /// `R(θ, z) = r + s + ρ + f`, the distance from the axis to the foam surface, with
    /// derivatives.
    pub fn radius_at(&self, theta: Real, z: Real) -> PolarRadius {
        self.shaped().radius_at(theta, z)
    }

    /// Each control's share of `R − r` at `(θ, z)` (m): what a validation names when the sum
    /// presses too deep or folds.
    pub fn control_parts(&self, theta: Real, z: Real) -> ControlParts {
        let shaped = self.shaped();
        let reliefs = shaped
            .centres
            .iter()
            .zip(&self.reliefs)
            .map(|(c, k)| relief_value(k, *c, theta, z).r_m)
            .collect();
        let reductions = self
            .rectification
            .reductions
            .iter()
            .map(|r| -r.depth_m * r.window(theta, z, self.facing_rad, self.z_centre_m).r_m)
            .collect();
        let only = |wrap_flare, end_flare| {
            Rectification {
                reductions: Vec::new(),
                wrap_flare,
                end_flare,
            }
            .offset_at(&shaped.frame, theta, z)
            .r_m
        };
        ControlParts {
            standoff_m: self.standoff_m,
            reliefs_m: reliefs,
            reductions_m: reductions,
            wrap_flare_m: only(self.rectification.wrap_flare, None),
            end_flare_m: only(None, self.rectification.end_flare),
        }
    }

    /// The point `p(θ, z)` on the surface.
    pub fn point(&self, theta: Real, z: Real) -> Result<Vec3, GeometryError> {
        self.shaped().frame_at(theta, z).map(|(p, _)| p)
    }

    /// Build the `n_arc × n_axial` cell grid (see the module docs). Errors on an empty or
    /// oversized grid, on numbers [`Self::check`] refuses, and where the surface's radius is not
    /// positive at a cell.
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
        self.check()?;
        let shaped = self.shaped();
        let d_theta = self.wrap_rad / n_arc as Real;
        let d_z = self.width_m / n_axial as Real;
        let (theta0, _) = self.edge_angles();
        let mut cells = Vec::with_capacity(n_arc * n_axial);
        let mut arc_edges_m = Vec::with_capacity((n_arc + 1) * n_axial);
        let mut row_lengths = 0.0;
        for j in 0..n_axial {
            let axial = -0.5 * self.width_m + (j as Real + 0.5) * d_z;
            let z = self.z_centre_m + axial;
            let (arcs, edges, length) = shaped.row_arcs(n_arc, d_theta, z);
            row_lengths += length;
            arc_edges_m.extend(edges);
            for (i, arc_m) in arcs.into_iter().enumerate() {
                let theta = theta0 + (i as Real + 0.5) * d_theta;
                let (centre, out) = shaped.frame_at(theta, z)?;
                let jacobian = out.norm();
                cells.push(Cell {
                    centre,
                    normal: -out / jacobian,
                    area_m2: jacobian * d_theta * d_z,
                    arc_m,
                    axial_m: axial,
                });
            }
        }
        Ok(CellGrid {
            cells,
            n_arc,
            n_axial,
            d_arc_m: row_lengths / (n_axial as Real * n_arc as Real),
            d_axial_m: d_z,
            arc_edges_m,
        })
    }

    /// The surface at its `(n_arc + 1) × (n_axial + 1)` parameter nodes (edges included) with
    /// outward unit normals: what a mesher of free-form solids needs.
    pub fn nodes(&self, n_arc: usize, n_axial: usize) -> Result<SurfaceNodes, GeometryError> {
        if n_arc == 0 || n_axial == 0 {
            return Err(GeometryError::EmptyGrid { n_arc, n_axial });
        }
        let count = (n_arc + 1).checked_mul(n_axial + 1);
        if count.is_none_or(|n| n > MAX_CELLS) {
            return Err(GeometryError::GridTooLarge {
                n_arc,
                n_axial,
                max: MAX_CELLS,
            });
        }
        self.check()?;
        let shaped = self.shaped();
        let (theta0, _) = self.edge_angles();
        let (d_theta, d_z) = (
            self.wrap_rad / n_arc as Real,
            self.width_m / n_axial as Real,
        );
        let n = (n_arc + 1) * (n_axial + 1);
        let (mut points, mut normals_out) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for j in 0..=n_axial {
            let z = self.z_centre_m - 0.5 * self.width_m + j as Real * d_z;
            for i in 0..=n_arc {
                let (p, out) = shaped.frame_at(theta0 + i as Real * d_theta, z)?;
                points.push(p);
                normals_out.push(out.normalize());
            }
        }
        Ok(SurfaceNodes {
            points,
            normals_out,
            n_arc_nodes: n_arc + 1,
            n_axial_nodes: n_axial + 1,
        })
    }

    /// Mean of `R` over the parameter rectangle (m): a midpoint rule on a fixed
    /// `64 × 16` lattice. On a circular limb without relief, `R_L + s`.
    pub fn mean_radius_m(&self) -> Real {
        let (na, nz) = MEAN_SAMPLES;
        let (theta0, _) = self.edge_angles();
        let shaped = self.shaped();
        let mut sum = 0.0;
        for j in 0..nz {
            let z = self.z_centre_m + self.width_m * ((j as Real + 0.5) / nz as Real - 0.5);
            for i in 0..na {
                let theta = theta0 + self.wrap_rad * (i as Real + 0.5) / na as Real;
                sum += shaped.radius_at(theta, z).r_m;
            }
        }
        sum / (na * nz) as Real
    }

    /// The circular surface of the same facing, wrap, mid-plane and width, centred on the axis,
    /// with the mean radius: what reporting and the kernels that need one radius see.
    pub fn equivalent_arc(&self) -> CuffSurface {
        CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: self.mean_radius_m(),
            facing_rad: self.facing_rad,
            wrap_rad: self.wrap_rad,
            z_centre_m: self.z_centre_m,
            width_m: self.width_m,
        }
    }

    /// The two points at the wrap's edges in the mid-plane, pushed out along the outward normal
    /// by `offset_m` (e.g. foam stack + shell wall: where a strap anchors), projected on the
    /// cross-section plane: `(A, B)` at `φ_f + W/2` and `φ_f − W/2`.
    pub fn edge_points(&self, offset_m: Real) -> Result<(Vec2, Vec2), GeometryError> {
        let (lo, hi) = self.edge_angles();
        let shaped = self.shaped();
        let at = |theta: Real| -> Result<Vec2, GeometryError> {
            let (p, out) = shaped.frame_at(theta, self.z_centre_m)?;
            let q = p + out.normalize() * offset_m;
            Ok(Vec2::new(q.x, q.y))
        };
        Ok((at(hi)?, at(lo)?))
    }
}

/// Each control's share of a conforming surface's `R − r` at one place (m).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlParts {
    /// The standoff `s`.
    pub standoff_m: Real,
    /// Each relief's `ρ_k`, in order.
    pub reliefs_m: Vec<Real>,
    /// Each reduction's `−D_j A_j B_j`, in order.
    pub reductions_m: Vec<Real>,
    /// The wrap flare's lift.
    pub wrap_flare_m: Real,
    /// The end flare's lift.
    pub end_flare_m: Real,
}

/// One relief's `ρ_k` with its derivatives, its centre `(θ_k, z_k, r_k)` found (module docs).
fn relief_value(
    k: &Relief,
    (theta_k, z_k, r_k): (Real, Real, Real),
    theta: Real,
    z: Real,
) -> PolarRadius {
    let mut out = PolarRadius {
        r_m: 0.0,
        dr_dtheta_m: 0.0,
        dr_dz: 0.0,
    };
    let (u, v) = (r_k * wrap_pi(theta - theta_k), z - z_k);
    let d = u.hypot(v);
    if !(d < k.radius_m) {
        return out;
    }
    let phase = PI * d / k.radius_m;
    out.r_m = k.depth_m * 0.5 * (1.0 + phase.cos());
    // ρ'(d)/d: the slope vanishes at d = 0, where u = v = 0 too
    if d > 0.0 {
        let slope_over_d = -k.depth_m * PI / (2.0 * k.radius_m) * phase.sin() / d;
        out.dr_dtheta_m = slope_over_d * r_k * u;
        out.dr_dz = slope_over_d * v;
    }
    out
}

/// A surface with its reliefs' centres `(θ_k, z_k, r_k)` found once (see the module docs).
struct Shaped<'a> {
    surface: &'a ConformingSurface,
    centres: Vec<(Real, Real, Real)>,
    frame: FieldFrame,
}

impl Shaped<'_> {
    /// The reliefs' sum `ρ(θ, z)` with its derivatives (`r_m = ρ`).
    fn relief_at(&self, theta: Real, z: Real) -> PolarRadius {
        let mut out = PolarRadius {
            r_m: 0.0,
            dr_dtheta_m: 0.0,
            dr_dz: 0.0,
        };
        for (k, &c) in self.surface.reliefs.iter().zip(&self.centres) {
            let part = relief_value(k, c, theta, z);
            out.r_m += part.r_m;
            out.dr_dtheta_m += part.dr_dtheta_m;
            out.dr_dz += part.dr_dz;
        }
        out
    }

    /// `R(θ, z) = r + s + ρ + f`, the distance from the axis to the foam surface, with
    /// derivatives.
    fn radius_at(&self, theta: Real, z: Real) -> PolarRadius {
        let skin = self.surface.limb.radius_at(theta, z);
        let relief = self.relief_at(theta, z);
        let mut out = PolarRadius {
            r_m: skin.r_m + self.surface.standoff_m + relief.r_m,
            dr_dtheta_m: skin.dr_dtheta_m + relief.dr_dtheta_m,
            dr_dz: skin.dr_dz + relief.dr_dz,
        };
        if !self.surface.rectification.is_empty() {
            let f = self.surface.rectification.offset_at(&self.frame, theta, z);
            out.r_m += f.r_m;
            out.dr_dtheta_m += f.dr_dtheta_m;
            out.dr_dz += f.dr_dz;
        }
        out
    }

    /// The point `p(θ, z)` and the unnormalised outward normal `p_θ × p_z` there.
    fn frame_at(&self, theta: Real, z: Real) -> Result<(Vec3, Vec3), GeometryError> {
        let rad = self.radius_at(theta, z);
        if !(rad.r_m.is_finite() && rad.r_m > 0.0) {
            return Err(GeometryError::NonPositive {
                what: "conforming foam surface's radius (limb radius + standoff + relief)",
                value: rad.r_m,
            });
        }
        let (s, c) = theta.sin_cos();
        let (e, e_perp) = (Vec3::new(c, s, 0.0), Vec3::new(-s, c, 0.0));
        let point = e * rad.r_m + Vec3::new(0.0, 0.0, z);
        let out = e * rad.r_m - e_perp * rad.dr_dtheta_m - Vec3::z() * (rad.r_m * rad.dr_dz);
        Ok((point, out))
    }

    /// Speed of the section curve `|∂p/∂θ|` in the plane `z`: `√(R² + R_θ²)`.
    fn arc_speed(&self, theta: Real, z: Real) -> Real {
        let rad = self.radius_at(theta, z);
        rad.r_m.hypot(rad.dr_dtheta_m)
    }

    /// Arc length of the section curve at height `z` from `θ0` to `θ0 + h` (3-point Gauss).
    fn arc_piece(&self, theta0: Real, h: Real, z: Real) -> Real {
        let mid = theta0 + 0.5 * h;
        0.5 * h
            * GAUSS3
                .iter()
                .map(|(x, w)| w * self.arc_speed(mid + 0.5 * h * x, z))
                .sum::<Real>()
    }

    /// Signed arc lengths from the centre line, at height `z`, of the cell centres `θ_i` and of
    /// the `n_arc + 1` cell edges, and the row's whole arc length.
    fn row_arcs(&self, n_arc: usize, d_theta: Real, z: Real) -> (Vec<Real>, Vec<Real>, Real) {
        let (theta0, _) = self.surface.edge_angles();
        let half = 0.5 * d_theta;
        let mut at_centre = Vec::with_capacity(n_arc);
        let mut at_edge = Vec::with_capacity(n_arc + 1);
        let mut run = 0.0;
        let mut centre_line = 0.0;
        for i in 0..n_arc {
            let edge = theta0 + i as Real * d_theta;
            at_edge.push(run);
            if 2 * i == n_arc {
                centre_line = run; // an even count: the centre line is this cell's lower edge
            }
            run += self.arc_piece(edge, half, z);
            if 2 * i + 1 == n_arc {
                centre_line = run; // an odd count: the centre line is this cell's centre
            }
            at_centre.push(run);
            run += self.arc_piece(edge + half, half, z);
        }
        at_edge.push(run);
        for a in at_centre.iter_mut().chain(&mut at_edge) {
            *a -= centre_line;
        }
        (at_centre, at_edge, run)
    }
}

/// `Ok` when `value` is finite and positive, else [`GeometryError::NonPositive`] naming `what`.
fn positive(what: &'static str, value: Real) -> Result<(), GeometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::NonPositive { what, value })
    }
}

/// `Ok` when `value` is finite, else [`GeometryError::NotFinite`] naming `what`.
fn finite(what: &'static str, value: Real) -> Result<(), GeometryError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NotFinite { what, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limb::Station;

    fn ellipse() -> LimbSurface {
        LimbSurface::new(
            0.4,
            vec![
                Station {
                    z_m: 0.0,
                    a_m: 0.05,
                    b_m: 0.04,
                },
                Station {
                    z_m: 0.4,
                    a_m: 0.06,
                    b_m: 0.045,
                },
            ],
        )
        .expect("limb")
    }

    fn surface(reliefs: Vec<Relief>) -> ConformingSurface {
        ConformingSurface {
            limb: ellipse(),
            standoff_m: 0.001,
            reliefs,
            rectification: Rectification::default(),
            facing_rad: 2.5,
            wrap_rad: 3.0,
            z_centre_m: 0.2,
            width_m: 0.05,
        }
    }

    /// `R_θ`, `R_z` are the derivatives of `R` (central differences), reliefs included.
    #[test]
    fn radius_derivatives_match_finite_differences() {
        let s = surface(vec![Relief {
            arc_rad: 0.2,
            axial_m: 0.004,
            radius_m: 0.012,
            depth_m: 0.003,
        }]);
        let h = 1e-6;
        for (theta, z) in [(2.6, 0.2), (2.75, 0.21), (2.9, 0.196), (1.5, 0.18)] {
            let r = s.radius_at(theta, z);
            let dth = (s.radius_at(theta + h, z).r_m - s.radius_at(theta - h, z).r_m) / (2.0 * h);
            let dz = (s.radius_at(theta, z + h).r_m - s.radius_at(theta, z - h).r_m) / (2.0 * h);
            assert!((r.dr_dtheta_m - dth).abs() < 1e-8, "{theta} {z}");
            assert!((r.dr_dz - dz).abs() < 1e-7, "{theta} {z}");
        }
    }

    /// The relief's bump: full depth at its centre, zero at and beyond its radius.
    #[test]
    fn a_relief_is_its_depth_at_the_centre_and_nothing_past_its_radius() {
        let k = Relief {
            arc_rad: 0.0,
            axial_m: 0.0,
            radius_m: 0.01,
            depth_m: -0.002,
        };
        let s = surface(vec![k]);
        assert!((s.relief_at(2.5, 0.2).r_m + 0.002).abs() < 1e-15);
        assert_eq!(s.relief_at(2.5, 0.2 + 0.0101).r_m, 0.0);
        assert_eq!(s.relief_at(2.5 + PI, 0.2).r_m, 0.0);
    }

    /// Normals are unit, point towards the axis, and are orthogonal to the surface's tangents.
    #[test]
    fn normals_are_unit_inward_and_normal_to_the_surface() {
        let s = surface(vec![Relief {
            arc_rad: -0.3,
            axial_m: 0.0,
            radius_m: 0.015,
            depth_m: 0.002,
        }]);
        let g = s.grid(40, 6).expect("grid");
        let h = 1e-6;
        let (theta0, _) = s.edge_angles();
        for (k, c) in g.cells.iter().enumerate() {
            let (i, j) = (k % 40, k / 40);
            let theta = theta0 + (i as Real + 0.5) * s.wrap_rad / 40.0;
            let z = s.z_centre_m + c.axial_m;
            assert!((c.normal.norm() - 1.0).abs() < 1e-14);
            assert!(c.normal.xy().dot(&c.centre.xy()) < 0.0, "cell {i},{j}");
            let pt = (s.point(theta + h, z).expect("p") - s.point(theta - h, z).expect("p")) / h;
            let pz = (s.point(theta, z + h).expect("p") - s.point(theta, z - h).expect("p")) / h;
            assert!(c.normal.dot(&pt.normalize()).abs() < 1e-7);
            assert!(c.normal.dot(&pz.normalize()).abs() < 1e-7);
        }
    }

    /// Arc coordinates are monotone, centred, and their spacing is the local arc speed.
    #[test]
    fn arcs_increase_from_the_centre_line() {
        let s = surface(Vec::new());
        for n in [9, 10] {
            let g = s.grid(n, 2).expect("grid");
            let row = &g.cells[0..n];
            assert!(row.windows(2).all(|w| w[1].arc_m > w[0].arc_m));
            if n % 2 == 1 {
                assert!(row[n / 2].arc_m.abs() < 1e-15);
            } else {
                assert!(row[n / 2 - 1].arc_m < 0.0 && row[n / 2].arc_m > 0.0);
            }
        }
        assert!(s.grid(0, 1).is_err());
        let mut bad = s.clone();
        bad.standoff_m = -1.0;
        assert!(matches!(
            bad.grid(4, 1),
            Err(GeometryError::NonPositive { .. })
        ));
    }
}
