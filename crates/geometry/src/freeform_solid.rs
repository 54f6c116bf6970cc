//! Printable free-form solids: the closed solid between two offsets of a sampled surface patch
//! (a conforming cuff's foam insert and shell), as a watertight, outward-wound [`TriMesh`].
//!
//! ## The patch
//! A [`SurfacePatch`] is a grid of `n_u × n_v` samples `p_ij` with unit normals `n_ij`
//! (`i = u` around the arc, fastest; `j = v` along the axis; sample `k = i + n_u j`), the normals
//! pointing away from the limb. Its *sense* `s = ±1` is the side the grid's own orientation
//! takes: `s = sign(((p_{i+1,j} − p_ij) × (p_{i,j+1} − p_ij)) · n)`, so a patch may run either
//! way around the arc. It must be the same over the whole patch: for every mesh triangle (below)
//! with base edges `e₁, e₂`, each of its three normals satisfies `s n · (e₁ × e₂) > 2 A_min`
//! (every normal on the outer side of every triangle at it, every triangle of some area), else
//! [`GeometryError::PatchDegenerate`] names the quad.
//!
//! ## Offsets
//! The solid between offsets `0 ≤ t_i < t_o` is the region swept by
//!
//! ```text
//! x(u, v, t) = p(u, v) + t n(u, v),    t_i ≤ t ≤ t_o
//! ```
//!
//! Its inner face is the grid `p + t_i n`, its outer face `p + t_o n`, and four side walls
//! (ruled: straight segments along `n`) join them over the patch's boundary. For a cuff
//! ([`cuff_solids`]) with the foam surface as the patch, foam thickness `h` and shell thickness
//! `t_s`: the foam insert is `[0, h]` and the shell `[h, h + t_s]`, so the shell's outer face
//! is its inner face offset by its thickness.
//!
//! ## Folding
//! An offset surface folds where `1 + t κ ≤ 0` for a principal curvature `κ` (negative where
//! the surface is concave seen from outside: an offset larger than the radius `1/|κ|` of a
//! groove makes neighbouring offset points cross). It is detected per mesh triangle: with
//! `e₁, e₂` the base edges from its first corner, `d₁, d₂` the same differences of the normals
//! and `m` the unit mean of its three normals, its offset at `t` keeps its orientation while
//!
//! ```text
//! g(t) = s m · ((e₁ + t d₁) × (e₂ + t d₂)) − 2 A_min > 0
//! ```
//!
//! a quadratic in `t`, checked exactly on `[t_i, t_o]` (at both ends and at its vertex;
//! `g(0) > 0` follows from the patch check). `A_min` = [`MIN_TRIANGLE_AREA_M2`], so every face
//! triangle has at least that area at every offset. The first offset at which a quad folds is
//! named in [`GeometryError::OffsetFolds`]. Only this local folding is detected: a patch whose
//! far-apart parts come close (a wrap over a full turn) can give intersecting offsets.
//!
//! ## Mesh and winding
//! Vertices: the inner grid (`k`) then the outer grid (`n_u n_v + k`). Each quad
//! `A = (i, j), B = (i+1, j), C = (i+1, j+1), D = (i, j+1)` gives the triangles `(A, B, C)`,
//! `(A, C, D)`, whose normal `(B − A) × (C − A)` points along `s n`: they are used as they are
//! on the outer face when `s = +1` and reversed on the inner face (and the other way round when
//! `s = −1`), so both faces look out of the solid. The boundary is walked as the outer face
//! traverses it; an edge `a → b` there gets the wall quad `O_b → O_a → I_a → I_b` (triangles
//! `(O_b, O_a, I_a)`, `(O_b, I_a, I_b)`), which traverses each of its four edges opposite to its
//! neighbour (outer face, inner face, the two adjacent walls). Every edge is then in exactly two
//! triangles with opposite directions, and with `V = 2 n_u n_v`, `F = 4 (n_u n_v − 1)`,
//! `E = 3F/2`,
//!
//! ```text
//! V − E + F = 2 n_u n_v − 2 (n_u n_v − 1) = 2
//! ```
//!
//! (a closed surface of genus 0). Its volume is [`TriMesh::signed_volume`] `Σ a·(b × c)/6 > 0`.
//!
//! ## An independent volume
//! [`offset_volume_m3`] integrates the Jacobian of `x(u, v, t)` instead of meshing:
//!
//! ```text
//! V = ∫∫ ∫_{t_i}^{t_o} s (x_u × x_v) · n dt du dv,   x_u = p_u + t n_u,  x_v = p_v + t n_v
//!   = Σ_cells s [J₀ (t_o − t_i) + J₁ (t_o² − t_i²)/2 + J₂ (t_o³ − t_i³)/3]
//! J₀ = (p_u × p_v)·n,   J₁ = (p_u × n_v + n_u × p_v)·n,   J₂ = (n_u × n_v)·n
//! ```
//!
//! (`det[x_u, x_v, n]`; for a normal field `x_u × x_v ∥ n`, so it equals `|x_u × x_v|`). The
//! polynomial in `t` is integrated exactly; over each grid cell (unit steps in `u`, `v`) the
//! derivatives are central differences of the four corners (`p_u = ½(p₁₀ − p₀₀ + p₁₁ − p₀₁)`,
//! likewise `p_v`, `n_u`, `n_v`) and `n` is the normalised mean of the four normals: a
//! second-order rule with an error unlike the mesh's (the mesh's chords lose `≈ Δ²/6` of a
//! circle's area over a step `Δ`, this rule `≈ Δ²/24`).

use crate::error::GeometryError;
use crate::math::{Real, Vec3};
use crate::shell_mesh::{TriMesh, MIN_FEATURE_M};

/// The most samples a patch may have (2²² ≈ 4.2 million): the solid's `2 n_u n_v` vertices fit
/// `u32` indices with room to spare.
pub const MAX_PATCH_SAMPLES: usize = 1 << 22;
/// How far a patch normal's length may be from 1 (dimensionless): loose enough for normals
/// stored in `f32`, tight enough that the offset distances are right to a millionth.
pub const UNIT_NORMAL_TOL: Real = 1e-6;
/// The smallest triangle area of a solid (m²): the square of the smallest printable feature
/// ([`MIN_FEATURE_M`], 1 µm).
pub const MIN_TRIANGLE_AREA_M2: Real = MIN_FEATURE_M * MIN_FEATURE_M;

/// A sampled surface with outward unit normals (module docs), validated on construction.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfacePatch {
    n_u: usize,
    n_v: usize,
    points: Vec<Vec3>,
    normals: Vec<Vec3>,
    /// `s`: +1 when the grid's `p_u × p_v` points along the normals, −1 when against.
    sense: Real,
}

/// A free-form cuff's two printable solids (see [`cuff_solids`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CuffSolids {
    /// The foam insert: offsets `[0, h]` of the foam surface.
    pub foam: TriMesh,
    /// The rigid shell: offsets `[h, h + t_shell]`.
    pub shell: TriMesh,
}

impl SurfacePatch {
    /// A patch from its samples (`k = u + n_u v`) and unit normals pointing away from the limb.
    /// Errors: fewer than 2 samples either way, more than [`MAX_PATCH_SAMPLES`], lists of the
    /// wrong length, a coordinate that is not finite, a normal off unit length by more than
    /// [`UNIT_NORMAL_TOL`], a quad without area or turned over (all name the sample).
    pub fn new(
        n_u: usize,
        n_v: usize,
        points: Vec<Vec3>,
        normals: Vec<Vec3>,
    ) -> Result<SurfacePatch, GeometryError> {
        check_counts(n_u, n_v)?;
        for (what, len) in [("points", points.len()), ("normals", normals.len())] {
            if len != n_u * n_v {
                return Err(GeometryError::PatchLength {
                    what,
                    len,
                    n_u,
                    n_v,
                });
            }
        }
        for (k, (p, n)) in points.iter().zip(&normals).enumerate() {
            let (u, v) = (k % n_u, k / n_u);
            for (what, x) in [("point", p), ("normal", n)] {
                if !x.iter().all(|c| c.is_finite()) {
                    return Err(GeometryError::PatchNotFinite { what, u, v });
                }
            }
            let length = n.norm();
            if !((length - 1.0).abs() <= UNIT_NORMAL_TOL) {
                return Err(GeometryError::PatchNormalNotUnit {
                    u,
                    v,
                    length,
                    tolerance: UNIT_NORMAL_TOL,
                });
            }
        }
        let mut patch = SurfacePatch {
            n_u,
            n_v,
            points,
            normals,
            sense: 1.0,
        };
        patch.sense = patch.orientation()?;
        Ok(patch)
    }

    /// A patch from `sample(u, v) = (point, outward unit normal)` for `u < n_u`, `v < n_v`
    /// (the counts are checked before `sample` is called).
    pub fn from_fn(
        n_u: usize,
        n_v: usize,
        mut sample: impl FnMut(usize, usize) -> (Vec3, Vec3),
    ) -> Result<SurfacePatch, GeometryError> {
        check_counts(n_u, n_v)?;
        let (points, normals) = (0..n_v)
            .flat_map(|v| (0..n_u).map(move |u| (u, v)))
            .map(|(u, v)| sample(u, v))
            .unzip();
        SurfacePatch::new(n_u, n_v, points, normals)
    }

    /// A patch over the parameter rectangle `[θ₀, θ₁] × [z₀, z₁]`, sampled at the `n_u × n_v`
    /// corners of an even grid (`θ_u = θ₀ + (θ₁ − θ₀) u / (n_u − 1)`, both ends included, and
    /// likewise `z_v`): `surface(θ, z) = (point, outward unit normal)`. With
    /// [`polar_point_normal`] this samples a polar height field `r(θ, z)` about the `z` axis.
    pub fn from_params(
        theta_rad: [Real; 2],
        z_m: [Real; 2],
        n_u: usize,
        n_v: usize,
        mut surface: impl FnMut(Real, Real) -> (Vec3, Vec3),
    ) -> Result<SurfacePatch, GeometryError> {
        for (what, value) in [
            ("the patch's first angle", theta_rad[0]),
            ("the patch's last angle", theta_rad[1]),
            ("the patch's first axial position", z_m[0]),
            ("the patch's last axial position", z_m[1]),
        ] {
            if !value.is_finite() {
                return Err(GeometryError::NotFinite { what, value });
            }
        }
        check_counts(n_u, n_v)?;
        // n_u, n_v ≥ 2 (checked): the divisions are by at least 1
        let lerp =
            |[a, b]: [Real; 2], k: usize, n: usize| a + (b - a) * k as Real / (n - 1) as Real;
        SurfacePatch::from_fn(n_u, n_v, |u, v| {
            surface(lerp(theta_rad, u, n_u), lerp(z_m, v, n_v))
        })
    }

    /// Samples around the arc.
    pub fn n_u(&self) -> usize {
        self.n_u
    }
    /// Samples along the axis.
    pub fn n_v(&self) -> usize {
        self.n_v
    }
    /// The sample points (m), `k = u + n_u v`.
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }
    /// The outward unit normals, `k = u + n_u v`.
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// The quad `(u, v)`'s triangles `(A, B, C)`, `(A, C, D)` as sample indices (module docs);
    /// `u < n_u − 1`, `v < n_v − 1`.
    fn quad_triangles(&self, u: usize, v: usize) -> [[usize; 3]; 2] {
        let k = |du: usize, dv: usize| u + du + self.n_u * (v + dv);
        let (a, b, c, d) = (k(0, 0), k(1, 0), k(1, 1), k(0, 1));
        [[a, b, c], [a, c, d]]
    }

    /// The quads' first corners `(u, v)`, `u` fastest.
    fn quads(&self) -> impl Iterator<Item = (usize, usize)> {
        let n_u = self.n_u;
        (0..self.n_v - 1).flat_map(move |v| (0..n_u - 1).map(move |u| (u, v)))
    }

    /// `[a, b, c]` of `g(t) = a + b t + c t²` for a triangle, without the sense `s` and the
    /// area margin (module docs); `None` when its normals cancel (no mean direction).
    fn orientation_quadratic(&self, [i, j, k]: [usize; 3]) -> Option<[Real; 3]> {
        // i, j, k < n_u n_v = points.len() = normals.len() (quad_triangles, checked in `new`)
        let (p, n) = (&self.points, &self.normals);
        let (e1, e2) = (p[j] - p[i], p[k] - p[i]);
        let (d1, d2) = (n[j] - n[i], n[k] - n[i]);
        let m = (n[i] + n[j] + n[k]).try_normalize(0.0)?;
        Some([
            m.dot(&e1.cross(&e2)),
            m.dot(&(e1.cross(&d2) + d1.cross(&e2))),
            m.dot(&d1.cross(&d2)),
        ])
    }

    /// `min` over the triangle's three normals of `s n · ((p_j − p_i) × (p_k − p_i))`.
    fn least_alignment(&self, [i, j, k]: [usize; 3], sense: Real) -> Real {
        // i, j, k < n_u n_v = points.len() = normals.len() (quad_triangles, checked in `new`)
        let (p, n) = (&self.points, &self.normals);
        let area_vector = sense * (p[j] - p[i]).cross(&(p[k] - p[i]));
        [i, j, k]
            .map(|x| n[x].dot(&area_vector))
            .into_iter()
            .fold(Real::INFINITY, Real::min)
    }

    /// The sense `s` of the first triangle, checked on every triangle at `t = 0`: each of its
    /// three normals on the side `s` of it, `s n · (e₁ × e₂) > 2 A_min` (which also gives
    /// `g(0) > 0`: `m` is the sum of the normals divided by its length, at most 3).
    fn orientation(&self) -> Result<Real, GeometryError> {
        let first = self.least_alignment(self.quad_triangles(0, 0)[0], 1.0);
        let sense = if first < 0.0 { -1.0 } else { 1.0 };
        for (u, v) in self.quads() {
            for tri in self.quad_triangles(u, v) {
                if !(self.least_alignment(tri, sense) > 2.0 * MIN_TRIANGLE_AREA_M2) {
                    return Err(GeometryError::PatchDegenerate { u, v });
                }
            }
        }
        Ok(sense)
    }
}

/// The point and outward unit normal of the polar height field `r(θ, z)` about the `z` axis,
/// `p = (r cos θ, r sin θ, z)`, from `r` and its derivatives `∂r/∂θ` (m/rad) and `∂r/∂z`:
///
/// ```text
/// p_θ × p_z = r ê_r − ∂r/∂θ ê_θ − r ∂r/∂z ẑ,    n = (p_θ × p_z) / |p_θ × p_z|
/// ```
///
/// (`ê_r = (cos θ, sin θ, 0)`, `ê_θ = (−sin θ, cos θ, 0)`). Increasing `θ` and `z` give the
/// sense `s = +1`. For `r ≤ 0` or values that are not finite the normal is not a unit vector,
/// which [`SurfacePatch::new`] rejects.
pub fn polar_point_normal(
    theta_rad: Real,
    z_m: Real,
    r_m: Real,
    dr_dtheta_m: Real,
    dr_dz: Real,
) -> (Vec3, Vec3) {
    let (sin, cos) = theta_rad.sin_cos();
    let (e_r, e_theta) = (Vec3::new(cos, sin, 0.0), Vec3::new(-sin, cos, 0.0));
    let normal = r_m * e_r - dr_dtheta_m * e_theta - r_m * dr_dz * Vec3::z();
    let n = if r_m > 0.0 {
        normal.normalize()
    } else {
        Vec3::repeat(Real::NAN)
    };
    (r_m * e_r + z_m * Vec3::z(), n)
}

/// Both counts at least 2 and their product at most [`MAX_PATCH_SAMPLES`].
fn check_counts(n_u: usize, n_v: usize) -> Result<(), GeometryError> {
    if n_u < 2 || n_v < 2 {
        return Err(GeometryError::PatchSamples { n_u, n_v });
    }
    if n_u.checked_mul(n_v).is_none_or(|n| n > MAX_PATCH_SAMPLES) {
        return Err(GeometryError::PatchTooLarge {
            n_u,
            n_v,
            max: MAX_PATCH_SAMPLES,
        });
    }
    Ok(())
}

/// Finite offsets with `0 ≤ t_i` and `t_o − t_i ≥` [`MIN_FEATURE_M`].
fn check_offsets(inner_m: Real, outer_m: Real) -> Result<(), GeometryError> {
    let ok = inner_m.is_finite() && outer_m.is_finite() && inner_m >= 0.0;
    if !(ok && outer_m - inner_m >= MIN_FEATURE_M) {
        return Err(GeometryError::OffsetOrder {
            inner_m,
            outer_m,
            min_m: MIN_FEATURE_M,
        });
    }
    Ok(())
}

/// The smallest `t` in `[t₀, t₁]` with `g(t) = a + b t + c t² ≤ 0`, if any (`g` is checked at
/// both ends and at its vertex; a NaN counts as folded).
fn first_fold([a, b, c]: [Real; 3], t0: Real, t1: Real) -> Option<Real> {
    let g = |t: Real| a + t * (b + t * c);
    let vertex = -b / (2.0 * c);
    let vertex = if c > 0.0 && vertex > t0 && vertex < t1 {
        vertex
    } else {
        t0
    };
    if [t0, t1, vertex].iter().all(|&t| g(t) > 0.0) {
        return None;
    }
    if !(g(t0) > 0.0) {
        return Some(t0);
    }
    // g(t₀) > 0 ≥ g somewhere in (t₀, t₁]: the first crossing is the smallest root above t₀
    // (roots by the cancellation-free form q = −(b + sign(b) √(b² − 4ac))/2: q/c and a/q)
    let disc = (b * b - 4.0 * a * c).max(0.0);
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let roots = if c == 0.0 {
        [-a / b, Real::NAN]
    } else {
        [q / c, a / q]
    };
    let root = roots
        .into_iter()
        .filter(|&t| t.is_finite() && t > t0 && t <= t1)
        .fold(t1, Real::min);
    Some(root)
}

/// Every face triangle keeps its orientation and [`MIN_TRIANGLE_AREA_M2`] over `[t_i, t_o]`; the
/// error names the quad that folds at the smallest offset.
fn check_folds(patch: &SurfacePatch, inner_m: Real, outer_m: Real) -> Result<(), GeometryError> {
    let mut worst: Option<(Real, usize, usize)> = None;
    for (u, v) in patch.quads() {
        for tri in patch.quad_triangles(u, v) {
            let g = patch
                .orientation_quadratic(tri)
                .map_or([Real::NAN; 3], |g| g.map(|x| patch.sense * x));
            let g = [g[0] - 2.0 * MIN_TRIANGLE_AREA_M2, g[1], g[2]];
            if let Some(t) = first_fold(g, inner_m, outer_m) {
                if worst.is_none_or(|(w, _, _)| t < w) {
                    worst = Some((t, u, v));
                }
            }
        }
    }
    match worst {
        None => Ok(()),
        Some((fold_m, u, v)) => Err(GeometryError::OffsetFolds {
            u,
            v,
            inner_m,
            outer_m,
            fold_m,
        }),
    }
}

/// The boundary of the sample grid as directed edges `(a, b)` of sample indices, counter-
/// clockwise in `(u, v)`: the way the outer face traverses it when `s = +1`.
fn boundary_loop(n_u: usize, n_v: usize) -> Vec<(usize, usize)> {
    let k = |u: usize, v: usize| u + n_u * v;
    let top = n_v - 1;
    let right = n_u - 1;
    let bottom = (0..right).map(|u| (k(u, 0), k(u + 1, 0)));
    let east = (0..top).map(|v| (k(right, v), k(right, v + 1)));
    let north = (0..right).rev().map(|u| (k(u + 1, top), k(u, top)));
    let west = (0..top).rev().map(|v| (k(0, v + 1), k(0, v)));
    bottom.chain(east).chain(north).chain(west).collect()
}

/// Twice the area of the triangle `(a, b, c)`.
fn doubled_area(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Real {
    let (a, b, c) = (Vec3::from(a), Vec3::from(b), Vec3::from(c));
    (b - a).cross(&(c - a)).norm()
}

/// The side walls over the boundary (module docs), each triangle at least
/// [`MIN_TRIANGLE_AREA_M2`].
fn side_walls(patch: &SurfacePatch, vertices: &[[f64; 3]]) -> Result<Vec<[u32; 3]>, GeometryError> {
    let n = patch.points.len();
    let mut walls = Vec::with_capacity(4 * (patch.n_u + patch.n_v));
    for (a, b) in boundary_loop(patch.n_u, patch.n_v) {
        let (a, b) = if patch.sense > 0.0 { (a, b) } else { (b, a) };
        let (ia, ib, oa, ob) = (a, b, n + a, n + b);
        for [x, y, z] in [[ob, oa, ia], [ob, ia, ib]] {
            // x, y, z < 2n = vertices.len()
            let area_m2 = 0.5 * doubled_area(vertices[x], vertices[y], vertices[z]);
            if !(area_m2 >= MIN_TRIANGLE_AREA_M2) {
                return Err(GeometryError::SideWallDegenerate {
                    u: a % patch.n_u,
                    v: a / patch.n_u,
                    area_m2,
                    min_m2: MIN_TRIANGLE_AREA_M2,
                });
            }
            // every index < 2n ≤ 2 MAX_PATCH_SAMPLES < u32::MAX: the casts are exact
            walls.push([x as u32, y as u32, z as u32]);
        }
    }
    Ok(walls)
}

/// The closed solid between the offsets `t_i = inner_offset_m` and `t_o = outer_offset_m` of the
/// patch (module docs): watertight, outward-wound, Euler characteristic 2, every triangle at
/// least [`MIN_TRIANGLE_AREA_M2`]. Errors: offsets not `0 ≤ t_i < t_o` at least
/// [`MIN_FEATURE_M`] apart ([`GeometryError::OffsetOrder`]), an offset that folds the surface
/// ([`GeometryError::OffsetFolds`], naming the quad and the offset), a degenerate side wall.
pub fn offset_solid(
    patch: &SurfacePatch,
    inner_offset_m: Real,
    outer_offset_m: Real,
) -> Result<TriMesh, GeometryError> {
    check_offsets(inner_offset_m, outer_offset_m)?;
    check_folds(patch, inner_offset_m, outer_offset_m)?;
    let n = patch.points.len();
    let layer = |t: Real| {
        patch
            .points
            .iter()
            .zip(&patch.normals)
            .map(move |(p, nrm)| <[f64; 3]>::from(p + t * nrm))
    };
    let vertices: Vec<[f64; 3]> = layer(inner_offset_m).chain(layer(outer_offset_m)).collect();
    let mut triangles = Vec::with_capacity(4 * n);
    for (u, v) in patch.quads() {
        for [a, b, c] in patch.quad_triangles(u, v) {
            // indices < 2n ≤ 2 MAX_PATCH_SAMPLES < u32::MAX: the casts are exact
            let inner = [a, b, c].map(|k| k as u32);
            let outer = [a, b, c].map(|k| (n + k) as u32);
            let flip = |[x, y, z]: [u32; 3]| [x, z, y];
            if patch.sense > 0.0 {
                triangles.extend([outer, flip(inner)]);
            } else {
                triangles.extend([flip(outer), inner]);
            }
        }
    }
    triangles.extend(side_walls(patch, &vertices)?);
    Ok(TriMesh::from_parts(vertices, triangles))
}

/// A conforming cuff's foam insert (`[0, h]`) and shell (`[h, h + t_shell]`) from its foam
/// surface (the face against the skin), so the shell's outer face is its inner face offset by
/// `t_shell`:
///
/// ```
/// use cuff_geometry::freeform_solid::{cuff_solids, polar_point_normal, SurfacePatch};
/// // a 58 mm foam surface over 180° and 60 mm of the axis; 8 mm foam, 3 mm shell
/// let patch = SurfacePatch::from_params([0.0, std::f64::consts::PI], [0.0, 0.06], 90, 7,
///     |theta, z| polar_point_normal(theta, z, 0.058, 0.0, 0.0))?;
/// let solids = cuff_solids(&patch, 0.008, 0.003)?;
/// assert!(solids.foam.topology().is_closed_and_oriented());
/// assert!(solids.shell.signed_volume() > 0.0);
/// # Ok::<(), cuff_geometry::GeometryError>(())
/// ```
pub fn cuff_solids(
    foam_surface: &SurfacePatch,
    foam_thickness_m: Real,
    shell_thickness_m: Real,
) -> Result<CuffSolids, GeometryError> {
    Ok(CuffSolids {
        foam: offset_solid(foam_surface, 0.0, foam_thickness_m)?,
        shell: offset_solid(
            foam_surface,
            foam_thickness_m,
            foam_thickness_m + shell_thickness_m,
        )?,
    })
}

/// The volume between the offsets `[t_i, t_o]` of the patch (m³) by the Jacobian integral of the
/// module docs, independent of [`offset_solid`]'s mesh. Same offset errors as
/// [`offset_solid`]; folding is not checked (a folded layer's volume is not a solid's).
pub fn offset_volume_m3(
    patch: &SurfacePatch,
    inner_offset_m: Real,
    outer_offset_m: Real,
) -> Result<Real, GeometryError> {
    check_offsets(inner_offset_m, outer_offset_m)?;
    let moment = |k: i32| (outer_offset_m.powi(k) - inner_offset_m.powi(k)) / Real::from(k);
    let (m1, m2, m3) = (moment(1), moment(2), moment(3));
    let mut volume = 0.0;
    for (u, v) in patch.quads() {
        // the quad's corners are samples of the grid (u < n_u − 1, v < n_v − 1)
        let k = |du: usize, dv: usize| u + du + patch.n_u * (v + dv);
        let corners = [k(0, 0), k(1, 0), k(0, 1), k(1, 1)];
        let diffs = |f: &[Vec3]| {
            let [f00, f10, f01, f11] = corners.map(|c| f[c]);
            (0.5 * (f10 - f00 + f11 - f01), 0.5 * (f01 - f00 + f11 - f10))
        };
        let (p_u, p_v) = diffs(&patch.points);
        let (n_u, n_v) = diffs(&patch.normals);
        let mean: Vec3 = corners.iter().map(|&c| patch.normals[c]).sum();
        let n = mean.try_normalize(0.0).unwrap_or_else(Vec3::zeros);
        let j0 = p_u.cross(&p_v).dot(&n);
        let j1 = (p_u.cross(&n_v) + n_u.cross(&p_v)).dot(&n);
        let j2 = n_u.cross(&n_v).dot(&n);
        volume += j0 * m1 + j1 * m2 + j2 * m3;
    }
    Ok(patch.sense * volume)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_fold_finds_the_first_non_positive_offset() {
        // g = 1 − t: folds at t = 1 (linear), not before 1
        assert_eq!(first_fold([1.0, -1.0, 0.0], 0.0, 0.5), None);
        assert_eq!(first_fold([1.0, -1.0, 0.0], 0.0, 2.0), Some(1.0));
        assert_eq!(first_fold([1.0, -1.0, 0.0], 1.5, 2.0), Some(1.5));
        // g = (1 − t)(1 − 2t) = 1 − 3t + 2t²: positive at both ends of [0, 0.9] and
        // [0.55, 0.95], negative at its vertex 0.75; first root 0.5
        let g = [1.0, -3.0, 2.0];
        assert_eq!(first_fold(g, 0.0, 0.45), None);
        let t = first_fold(g, 0.0, 0.9).expect("dips between the ends");
        assert!((t - 0.5).abs() < 1e-15, "{t}");
        assert_eq!(first_fold(g, 0.55, 0.95), Some(0.55));
        assert_eq!(first_fold(g, 1.2, 3.0), None);
        // a NaN counts as folded
        assert_eq!(first_fold([Real::NAN; 3], 0.0, 1.0), Some(0.0));
    }

    #[test]
    fn boundary_loop_is_one_closed_counter_clockwise_chain() {
        for (n_u, n_v) in [(2, 2), (5, 3), (3, 7)] {
            let edges = boundary_loop(n_u, n_v);
            assert_eq!(edges.len(), 2 * (n_u - 1) + 2 * (n_v - 1));
            for (e, next) in edges.iter().zip(edges.iter().cycle().skip(1)) {
                assert_eq!(e.1, next.0, "{n_u} x {n_v}: {edges:?}");
            }
            assert_eq!(edges[0], (0, 1));
        }
    }
}
