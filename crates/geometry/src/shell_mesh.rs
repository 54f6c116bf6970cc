//! Closed triangle meshes of a cuff's rigid shell and its foam insert, for printing (STL).
//!
//! Both solids are *arc solids*: in cylindrical coordinates `(r, φ, z)` about the cuff's
//! curvature centre `c` (limb-segment frame, DESIGN §2), the region
//!
//! ```text
//! R_i ≤ r ≤ R_o,   φ_f − W/2 ≤ φ ≤ φ_f + W/2,   |z − z_c| ≤ w/2
//! shell:  R_i = R_s,              R_o = R_s + t_shell
//! foam:   R_i = R_f = R_s − h,    R_o = R_s
//! ```
//!
//! with closed end caps at both arc edges (`φ = φ_f ± W/2`, planes through the axis) and both
//! axial ends (`z = z_c ± w/2`). Its volume (Pappus: `V = W ∫∫ r dr dz` over the `(r, z)`
//! section) is
//!
//! ```text
//! V = W/2 (R_o² − R_i²) w
//! ```
//!
//! ## Edge flare
//! Sharp inner edges are where pinch points form (thesis ch. 4; issue 5). The shell's two inner
//! edges at the *axial ends* (the circles `r = R_i, z = z_c ± w/2`) can be rounded with a
//! circular fillet of radius `ρ` (`0 ≤ ρ < min(t_shell, w/2)`), so the inner face rolls outward
//! into the end face. Each fillet removes, from the `(r, z)` section, the corner region between
//! the corner and the quarter circle centred at `(R_i + ρ, ±(w/2 − ρ))`: area `ρ² (1 − π/4)` and
//! first moment about the axis `∫ r dA = R_i ρ² (1 − π/4) + ρ³ (5/6 − π/4)` (square minus
//! quarter disc, whose centroid is `4ρ/3π` from the fillet centre). Hence exactly
//!
//! ```text
//! V = W [ (R_o² − R_i²) w / 2 − 2 R_i ρ² (1 − π/4) − 2 ρ³ (5/6 − π/4) ]
//! ```
//!
//! The arc-end inner edges are not flared (the solid is a section revolved about the axis, so a
//! fillet there would need a corner blend); the foam insert is always the plain solid.
//!
//! ## Resolution
//! Every circle of radius `r` (inner and outer arcs, fillets) is replaced by chords whose
//! chord height `r (1 − cos(Δ/2))` is at most the tolerance `s` (default
//! [`DEFAULT_CHORD_TOLERANCE_M`] = 0.01 mm), and no step exceeds `MAX_STEP_RAD` (10°). The angular
//! step of the sweep is chosen at the outer radius, so at every radius the inscribed polygon's
//! relative area (and volume) deficit is `1 − sin Δ / Δ ≈ Δ²/6 ≈ 4 s / (3 R_o)`:
//! 2·10⁻⁴ (0.02 %) for `R_o` = 69 mm at `s` = 0.01 mm. Fillets use `s / 10`
//! (`FILLET_TOLERANCE_FACTOR`): their deficit, about `(π/3) ρ s` of section area each, is
//! measured against the section `t_shell · w`, which may be small.
//!
//! ## Mesh
//! The section is a convex polygon traversed counter-clockwise in `(r, z)`; it is swept over
//! `n + 1` angles and each end cap is a fan from the section's vertex centroid. Triangles wind
//! counter-clockwise seen from outside (outward normals); the mesh is a closed, oriented
//! 2-manifold with no repeated vertices (checked independently by `tests/stl.rs`).

use crate::cuff_grid::CuffSurface;
use crate::error::GeometryError;
use crate::math::{Real, Vec2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Default chord-height tolerance (m): 0.01 mm, far under any printer's resolution.
pub const DEFAULT_CHORD_TOLERANCE_M: Real = 1e-5;
/// The largest angular step of any polygonised circle (rad), whatever the tolerance: 10°.
pub(crate) const MAX_STEP_RAD: Real = PI / 18.0;
/// The smallest feature a printable solid may have (m): 1 µm. Thickness, width, arc length, the
/// gap left by the wrap, a non-zero flare and the flat left beside it must all reach it, so no
/// two distinct vertices can meet when the STL rounds them to `f32` millimetres.
pub const MIN_FEATURE_M: Real = 1e-6;
/// Fillets are cut with chord height `s / 10`: their chordal deficit (`≈ ⅔ · (π/2) ρ s` of section
/// area per fillet) is relative to the small section `t_shell · w`, not to the arc, so they get a
/// finer tolerance (they are short, so this costs a few dozen vertices).
pub(crate) const FILLET_TOLERANCE_FACTOR: Real = 0.1;
/// The most segments one circle (sweep or fillet) may be cut into.
pub(crate) const MAX_SEGMENTS: usize = 1 << 20;
/// Millimetres per metre: STL files are written in millimetres.
const MM_PER_M: Real = 1e3;

/// A triangle mesh in metres (limb-segment frame); triangles index `vertices`, counter-clockwise
/// seen from outside. Only [`ArcSolid::mesh`] and
/// [`offset_solid`](crate::freeform_solid::offset_solid) build a non-empty one, so every
/// triangle's indices are in bounds (the fields are private for that reason).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriMesh {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
}

/// What [`TriMesh::topology`] finds: the closed-surface checks of a printable solid.
///
/// Each undirected edge of a closed, consistently oriented surface is in exactly two
/// triangles, which traverse it in opposite directions (`a→b` in one, `b→a` in the other);
/// such a surface of genus 0 (a deformed sphere) has Euler characteristic `V − E + F = 2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshTopology {
    /// Vertices `V`.
    pub vertices: usize,
    /// Undirected edges `E`.
    pub edges: usize,
    /// Triangles `F`.
    pub triangles: usize,
    /// Undirected edges not in exactly two triangles (holes, non-manifold edges).
    pub open_edges: usize,
    /// Edges in two triangles that traverse them the same way (a flipped neighbour).
    pub misoriented_edges: usize,
    /// The smallest triangle area (m²); infinite for a mesh without triangles.
    pub min_area_m2: Real,
    /// [`TriMesh::signed_volume`] (m³).
    pub signed_volume_m3: Real,
}

impl MeshTopology {
    /// `V − E + F`.
    pub fn euler_characteristic(&self) -> i64 {
        // counts are < 2³² (u32 indices), so they fit an i64
        self.vertices as i64 - self.edges as i64 + self.triangles as i64
    }

    /// Every edge in exactly two triangles, traversed oppositely.
    pub fn is_closed_and_oriented(&self) -> bool {
        self.triangles > 0 && self.open_edges == 0 && self.misoriented_edges == 0
    }
}

impl TriMesh {
    /// A mesh from its parts; the caller guarantees every index is `< vertices.len()`.
    pub fn from_parts(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> TriMesh {
        debug_assert!(triangles
            .iter()
            .all(|t| t.iter().all(|&i| (i as usize) < vertices.len())));
        TriMesh {
            vertices,
            triangles,
        }
    }

    /// Count edges by their triangles, and measure areas and the volume ([`MeshTopology`]).
    pub fn topology(&self) -> MeshTopology {
        // undirected edge (lo, hi) → (triangles using it, of which traverse it lo→hi)
        let mut edges: std::collections::HashMap<(u32, u32), (u32, u32)> =
            std::collections::HashMap::with_capacity(3 * self.triangles.len() / 2);
        let mut min_area_m2 = Real::INFINITY;
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let e = edges.entry((a.min(b), a.max(b))).or_default();
                e.0 += 1;
                e.1 += u32::from(a < b);
            }
            // indices < vertices.len() (see `TriMesh`)
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            let n = cross(sub(b, a), sub(c, a));
            min_area_m2 = min_area_m2.min(0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt());
        }
        MeshTopology {
            vertices: self.vertices.len(),
            edges: edges.len(),
            triangles: self.triangles.len(),
            open_edges: edges.values().filter(|e| e.0 != 2).count(),
            misoriented_edges: edges.values().filter(|e| e.0 == 2 && e.1 != 1).count(),
            min_area_m2,
            signed_volume_m3: self.signed_volume(),
        }
    }

    /// The vertices (m).
    pub fn vertices(&self) -> &[[f64; 3]] {
        &self.vertices
    }
    /// The triangles: three indices into [`Self::vertices`] each, counter-clockwise seen from
    /// outside.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Signed enclosed volume `Σ a · (b × c) / 6` (m³); positive for outward normals.
    pub fn signed_volume(&self) -> Real {
        self.triangles
            .iter()
            .map(|t| {
                // indices < vertices.len(): `mesh` builds them so (see `TriMesh`)
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                triple(a, b, c) / 6.0
            })
            .sum()
    }

    /// Binary STL in millimetres, facet normals from the winding.
    pub fn to_stl_bytes_mm(&self) -> Result<Vec<u8>, GeometryError> {
        let to_mm = |p: [f64; 3]| stl_io::Vertex::new(p.map(|x| (x * MM_PER_M) as f32));
        let tris: Vec<stl_io::Triangle> = self
            .triangles
            .iter()
            .map(|t| {
                // indices < vertices.len(): `mesh` builds them so (see `TriMesh`)
                let [a, b, c] = t.map(|i| self.vertices[i as usize]);
                let n = cross(sub(b, a), sub(c, a));
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                let n = if len > 0.0 {
                    n.map(|x| (x / len) as f32)
                } else {
                    [0.0; 3]
                };
                stl_io::Triangle {
                    normal: stl_io::Normal::new(n),
                    vertices: [to_mm(a), to_mm(b), to_mm(c)],
                }
            })
            .collect();
        let mut bytes = Vec::with_capacity(84 + 50 * tris.len());
        stl_io::write_stl(&mut bytes, tris.iter()).map_err(|e| GeometryError::StlWrite {
            message: e.to_string(),
        })?;
        Ok(bytes)
    }
}

/// An arc solid: `R_i ≤ r ≤ R_o` over the wrap `W` and the axial width `w` (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcSolid {
    /// Curvature centre in the cross-section plane (m).
    pub centre_m: Vec2,
    /// Facing angle `φ_f` of the arc's middle (rad).
    pub facing_rad: Real,
    /// Wrap angle `W` (rad), in (0, 2π).
    pub wrap_rad: Real,
    /// Axial mid-plane `z_c` (m).
    pub z_centre_m: Real,
    /// Axial width `w` (m).
    pub width_m: Real,
    /// Inner radius `R_i` (m).
    pub inner_radius_m: Real,
    /// Outer radius `R_o` (m).
    pub outer_radius_m: Real,
    /// Fillet radius `ρ` of the inner edges at both axial ends (m); 0 for sharp edges.
    pub edge_flare_m: Real,
}

/// `W/2 (R_o² − R_i²) w` (m³): volume of the plain arc solid.
pub(crate) fn annular_sector_volume_m3(
    wrap_rad: Real,
    r_i: Real,
    r_o: Real,
    width_m: Real,
) -> Real {
    0.5 * wrap_rad * (r_o * r_o - r_i * r_i) * width_m
}

/// `2 W [R_i ρ² (1 − π/4) + ρ³ (5/6 − π/4)]` (m³): what the two axial-end inner fillets of
/// radius `ρ` remove from an arc solid of inner radius `R_i` over the wrap `W`.
pub(crate) fn edge_flare_volume_removed_m3(wrap_rad: Real, r_i: Real, rho: Real) -> Real {
    let corner_first_moment =
        r_i * rho * rho * (1.0 - PI / 4.0) + rho.powi(3) * (5.0 / 6.0 - PI / 4.0);
    2.0 * wrap_rad * corner_first_moment
}

impl ArcSolid {
    /// The rigid shell behind a cuff's foam: `R_i = R_s`, `R_o = R_s + t_shell`.
    pub fn shell(
        surface: &CuffSurface,
        shell_radius_m: Real,
        shell_thickness_m: Real,
        edge_flare_m: Real,
    ) -> Result<ArcSolid, GeometryError> {
        positive("shell thickness", shell_thickness_m)?;
        let s = ArcSolid {
            inner_radius_m: shell_radius_m,
            outer_radius_m: shell_radius_m + shell_thickness_m,
            edge_flare_m,
            ..ArcSolid::from_surface(surface)
        };
        s.validate()?;
        Ok(s)
    }

    /// The foam insert: `R_i = R_f` (the surface's foam radius), `R_o = R_s`.
    pub fn foam(surface: &CuffSurface, shell_radius_m: Real) -> Result<ArcSolid, GeometryError> {
        let s = ArcSolid {
            inner_radius_m: surface.foam_radius_m,
            outer_radius_m: shell_radius_m,
            edge_flare_m: 0.0,
            ..ArcSolid::from_surface(surface)
        };
        s.validate()?;
        Ok(s)
    }

    fn from_surface(surface: &CuffSurface) -> ArcSolid {
        ArcSolid {
            centre_m: surface.centre_m,
            facing_rad: surface.facing_rad,
            wrap_rad: surface.wrap_rad,
            z_centre_m: surface.z_centre_m,
            width_m: surface.width_m,
            inner_radius_m: 0.0,
            outer_radius_m: 0.0,
            edge_flare_m: 0.0,
        }
    }

    /// Check sizes and angles; every mesh request goes through this.
    pub fn validate(&self) -> Result<(), GeometryError> {
        for (what, value) in [
            ("curvature centre x", self.centre_m.x),
            ("curvature centre y", self.centre_m.y),
            ("facing angle", self.facing_rad),
            ("axial centre", self.z_centre_m),
        ] {
            if !value.is_finite() {
                return Err(GeometryError::NotFinite { what, value });
            }
        }
        if !(self.wrap_rad.is_finite() && self.wrap_rad > 0.0 && self.wrap_rad < TAU) {
            return Err(GeometryError::WrapOutOfRange {
                wrap_rad: self.wrap_rad,
            });
        }
        positive("cuff width", self.width_m)?;
        let (r_i, r_o) = (self.inner_radius_m, self.outer_radius_m);
        if !(r_i.is_finite() && r_o.is_finite() && r_i > 0.0 && r_o > r_i) {
            return Err(GeometryError::RadiiOrder {
                inner_m: r_i,
                outer_m: r_o,
            });
        }
        let max_m = (r_o - r_i).min(0.5 * self.width_m);
        let rho = self.edge_flare_m;
        if !(rho.is_finite() && rho >= 0.0 && rho < max_m) {
            return Err(GeometryError::FlareOutOfRange {
                flare_m: rho,
                max_m,
            });
        }
        let mut features = vec![
            ("the solid's thickness", r_o - r_i),
            ("the solid's width", self.width_m),
            ("the inner arc length", r_i * self.wrap_rad),
            ("the gap the wrap leaves", r_o * (TAU - self.wrap_rad)),
        ];
        if rho > 0.0 {
            features.push(("the edge flare radius", rho));
            features.push(("the flat face beside the flare", max_m - rho));
        }
        for (what, value_m) in features {
            if value_m < MIN_FEATURE_M {
                return Err(GeometryError::TooSmall {
                    what,
                    value_m,
                    min_m: MIN_FEATURE_M,
                });
            }
        }
        Ok(())
    }

    /// Exact volume of the solid (m³), flare included (module docs).
    pub fn analytic_volume_m3(&self) -> Real {
        annular_sector_volume_m3(
            self.wrap_rad,
            self.inner_radius_m,
            self.outer_radius_m,
            self.width_m,
        ) - edge_flare_volume_removed_m3(self.wrap_rad, self.inner_radius_m, self.edge_flare_m)
    }

    /// The `(r, z − z_c)` section, convex, counter-clockwise with `r` as the first axis.
    fn section(&self, tol_m: Real) -> Result<Vec<[Real; 2]>, GeometryError> {
        let (r_i, r_o, hw, rho) = (
            self.inner_radius_m,
            self.outer_radius_m,
            0.5 * self.width_m,
            self.edge_flare_m,
        );
        if rho == 0.0 {
            return Ok(vec![[r_i, -hw], [r_o, -hw], [r_o, hw], [r_i, hw]]);
        }
        let n_f = segments(FRAC_PI_2, rho, FILLET_TOLERANCE_FACTOR * tol_m)?;
        let mut p = vec![[r_i + rho, -hw], [r_o, -hw], [r_o, hw]];
        // top fillet: centre (R_i + ρ, w/2 − ρ), angle π/2 → π
        for k in 0..=n_f {
            let a = FRAC_PI_2 + FRAC_PI_2 * k as Real / n_f as Real;
            p.push([r_i + rho + rho * a.cos(), hw - rho + rho * a.sin()]);
        }
        // bottom fillet: centre (R_i + ρ, −w/2 + ρ), angle π → 3π/2 (end point is p[0])
        for k in 0..n_f {
            let a = PI + FRAC_PI_2 * k as Real / n_f as Real;
            p.push([r_i + rho + rho * a.cos(), -hw + rho + rho * a.sin()]);
        }
        // the exact tangent points replace the rounded trig values at the joins; `p` has
        // 3 + (n_f + 1) + n_f entries and n_f ≥ 1 (`segments` returns at least 1), so the
        // largest index, 4 + n_f ≤ 3 + 2 n_f, is in bounds
        p[3] = [r_i + rho, hw];
        p[3 + n_f] = [r_i, hw - rho];
        p[4 + n_f] = [r_i, -hw + rho];
        Ok(p)
    }

    /// Mesh the solid with chord height at most `chord_tolerance_m` (module docs).
    pub fn mesh(&self, chord_tolerance_m: Real) -> Result<TriMesh, GeometryError> {
        self.validate()?;
        positive("chord tolerance", chord_tolerance_m)?;
        let section = self.section(chord_tolerance_m)?;
        let n_seg = segments(self.wrap_rad, self.outer_radius_m, chord_tolerance_m)?;
        let n_p = section.len();
        let n_vert = n_p * (n_seg + 1) + 2;
        if n_vert > u32::MAX as usize / 2 {
            return Err(GeometryError::MeshTooFine {
                tolerance_m: chord_tolerance_m,
                segments: n_vert as Real,
                max: u32::MAX as usize / 2,
            });
        }
        let phi0 = self.facing_rad - 0.5 * self.wrap_rad;
        let point = |rz: [Real; 2], phi: Real| {
            let (s, c) = phi.sin_cos();
            [
                self.centre_m.x + rz[0] * c,
                self.centre_m.y + rz[0] * s,
                self.z_centre_m + rz[1],
            ]
        };
        let mut vertices = Vec::with_capacity(n_vert);
        for j in 0..=n_seg {
            let phi = phi0 + self.wrap_rad * j as Real / n_seg as Real;
            vertices.extend(section.iter().map(|&rz| point(rz, phi)));
        }
        let g = section
            .iter()
            .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]])
            .map(|x| x / n_p as Real);
        // every vertex index is < n_vert ≤ u32::MAX / 2 (checked above): the `as u32` below
        // and in `v` cannot truncate
        let g0 = vertices.len() as u32;
        vertices.push(point(g, phi0));
        vertices.push(point(g, phi0 + self.wrap_rad));
        let g1 = g0 + 1;

        let v = |k: usize, j: usize| (j * n_p + k % n_p) as u32;
        let mut triangles = Vec::with_capacity(2 * n_p * (n_seg + 1));
        for j in 0..n_seg {
            for k in 0..n_p {
                let (a, b, c, d) = (v(k, j), v(k + 1, j), v(k + 1, j + 1), v(k, j + 1));
                // (b − a) runs along the CCW section, (d − a) along +φ: (a, c, b) faces out
                triangles.push([a, c, b]);
                triangles.push([a, d, c]);
            }
        }
        for k in 0..n_p {
            // cap at φ0 faces −φ̂, cap at φ1 faces +φ̂
            triangles.push([g0, v(k, 0), v(k + 1, 0)]);
            triangles.push([g1, v(k + 1, n_seg), v(k, n_seg)]);
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }
}

/// The shell and foam meshes of one cuff at the given chord tolerance.
pub fn cuff_meshes(
    surface: &CuffSurface,
    shell_radius_m: Real,
    shell_thickness_m: Real,
    edge_flare_m: Real,
    chord_tolerance_m: Real,
) -> Result<(TriMesh, TriMesh), GeometryError> {
    let shell = ArcSolid::shell(surface, shell_radius_m, shell_thickness_m, edge_flare_m)?;
    let foam = ArcSolid::foam(surface, shell_radius_m)?;
    Ok((
        shell.mesh(chord_tolerance_m)?,
        foam.mesh(chord_tolerance_m)?,
    ))
}

/// Segments for an arc of `angle` at `radius` with chord height ≤ `tol`, steps ≤ MAX_STEP_RAD.
fn segments(angle: Real, radius: Real, tol: Real) -> Result<usize, GeometryError> {
    let step = if tol < radius {
        (2.0 * (1.0 - tol / radius).acos()).min(MAX_STEP_RAD)
    } else {
        MAX_STEP_RAD
    };
    let n = (angle / step).ceil().max(1.0);
    if !(n <= MAX_SEGMENTS as Real) {
        return Err(GeometryError::MeshTooFine {
            tolerance_m: tol,
            segments: n,
            max: MAX_SEGMENTS,
        });
    }
    // 1 ≤ n ≤ MAX_SEGMENTS and not NaN (`!(n <= MAX)` catches NaN): the cast is exact
    Ok(n as usize)
}

fn positive(what: &'static str, value: Real) -> Result<(), GeometryError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(GeometryError::NonPositive { what, value })
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn triple(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let bc = cross(b, c);
    a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(wrap_deg: Real, flare_m: Real) -> ArcSolid {
        ArcSolid {
            centre_m: Vec2::new(-0.01, 0.02),
            facing_rad: 2.0,
            wrap_rad: wrap_deg.to_radians(),
            z_centre_m: 0.15,
            width_m: 0.04,
            inner_radius_m: 0.065,
            outer_radius_m: 0.069,
            edge_flare_m: flare_m,
        }
    }

    /// `W ∫∫ r dA` over the section by the polygon first-moment formula on a very fine section:
    /// an independent check of the closed-form flare terms.
    #[test]
    fn flare_volume_formula_matches_section_integral() {
        for (r_i, t, w, rho) in [
            (0.065, 0.004, 0.04, 0.002),
            (0.03, 0.01, 0.02, 0.0099),
            (0.1, 0.003, 0.05, 0.0005),
        ] {
            let s = ArcSolid {
                inner_radius_m: r_i,
                outer_radius_m: r_i + t,
                width_m: w,
                edge_flare_m: rho,
                ..solid(120.0, 0.0)
            };
            let sec = s.section(1e-11 * rho).expect("section");
            // ∫ r dA = Σ over edges of (z_{k+1} − z_k) (r_k² + r_k r_{k+1} + r_{k+1}²) / 6 (CCW)
            let m: f64 = (0..sec.len())
                .map(|k| {
                    let (p, q) = (sec[k], sec[(k + 1) % sec.len()]);
                    (q[1] - p[1]) * (p[0] * p[0] + p[0] * q[0] + q[0] * q[0]) / 6.0
                })
                .sum();
            let v_poly = s.wrap_rad * m;
            let v = s.analytic_volume_m3();
            assert!(
                ((v_poly - v) / v).abs() < 1e-9,
                "{v_poly} vs {v} (r_i {r_i}, rho {rho})"
            );
        }
        // no flare: the plain formula, by hand
        let s = solid(90.0, 0.0);
        let by_hand = 0.25 * PI * (0.069f64.powi(2) - 0.065f64.powi(2)) * 0.04;
        assert!((s.analytic_volume_m3() - by_hand).abs() < 1e-15);
        assert_eq!(edge_flare_volume_removed_m3(1.0, 0.065, 0.0), 0.0);
    }

    #[test]
    fn counts_and_volume_sign() {
        let m = solid(120.0, 0.0)
            .mesh(DEFAULT_CHORD_TOLERANCE_M)
            .expect("mesh");
        let n_seg = segments(120f64.to_radians(), 0.069, DEFAULT_CHORD_TOLERANCE_M).expect("n");
        assert_eq!(m.vertices.len(), 4 * (n_seg + 1) + 2);
        assert_eq!(m.triangles.len(), 8 * n_seg + 8);
        assert!(m.signed_volume() > 0.0);
    }

    #[test]
    fn topology_finds_holes_and_flipped_triangles() {
        let m = solid(120.0, 0.001)
            .mesh(DEFAULT_CHORD_TOLERANCE_M)
            .expect("mesh");
        let top = m.topology();
        assert!(top.is_closed_and_oriented(), "{top:?}");
        assert_eq!(top.euler_characteristic(), 2);
        assert_eq!(top.signed_volume_m3, m.signed_volume());
        let mut holed = m.clone();
        holed.triangles.pop();
        let top = holed.topology();
        assert_eq!((top.open_edges, top.misoriented_edges), (3, 0));
        assert!(!top.is_closed_and_oriented());
        let mut flipped = m.clone();
        flipped.triangles[0].swap(1, 2);
        let top = flipped.topology();
        assert_eq!((top.open_edges, top.misoriented_edges), (0, 3));
        assert!(!TriMesh::default().topology().is_closed_and_oriented());
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let tol = DEFAULT_CHORD_TOLERANCE_M;
        for wrap in [0.0, -10.0, 360.0, 400.0, f64::NAN] {
            assert!(matches!(
                solid(wrap, 0.0).mesh(tol),
                Err(GeometryError::WrapOutOfRange { .. })
            ));
        }
        let bad = [
            ArcSolid {
                width_m: 0.0,
                ..solid(90.0, 0.0)
            },
            ArcSolid {
                inner_radius_m: -0.01,
                ..solid(90.0, 0.0)
            },
            ArcSolid {
                outer_radius_m: 0.06,
                ..solid(90.0, 0.0)
            },
            ArcSolid {
                facing_rad: f64::INFINITY,
                ..solid(90.0, 0.0)
            },
            solid(90.0, -0.001),
            solid(90.0, 0.0041),
            solid(90.0, 0.004 - 1e-7),
            solid(90.0, 1e-8),
            solid(359.999_999_9, 0.0),
            solid(1e-6, 0.0),
            solid(90.0, f64::NAN),
        ];
        for s in bad {
            assert!(s.mesh(tol).is_err(), "{s:?}");
        }
        assert!(solid(90.0, 0.0).mesh(0.0).is_err());
        assert!(matches!(
            solid(90.0, 0.001).mesh(1e-300),
            Err(GeometryError::MeshTooFine { .. })
        ));
        let surface = CuffSurface {
            centre_m: Vec2::zeros(),
            foam_radius_m: 0.06,
            facing_rad: 0.0,
            wrap_rad: 2.0,
            z_centre_m: 0.1,
            width_m: 0.04,
        };
        assert!(ArcSolid::shell(&surface, 0.065, 0.0, 0.0).is_err());
        assert!(ArcSolid::foam(&surface, 0.05).is_err());
        assert!(cuff_meshes(&surface, 0.065, 0.004, 0.001, tol).is_ok());
    }
}
