//! Sampling a scanned skin into a polar height field by ray casts from the segment axis, and
//! bridging the holes the rays find.
//!
//! **Rays.** For each row height `zⱼ` and angle `θᵢ` a ray leaves the axis point `(0, 0, zⱼ)`
//! along `(cos θᵢ, sin θᵢ, 0)` (limb frame) and meets the skin (a parry BVH over its triangles)
//! at `t₁`, so `s[j][i] = t₁`. The skin's triangles are wound outward ([`crate::mesh::prepare`]),
//! so the first hit of a ray from inside must *leave* the skin, `n · d > 0`; and a star-shaped
//! section is met once, so a second cast from `t₁ + ε` must find nothing. Either failing is
//! [`GeometryError::ScanNotStarShaped`] with the place.
//!
//! **Holes.** A ray that meets nothing within the skin's reach passes through a hole (or beyond
//! a cut). Missing samples are grouped into 4-connected regions of the grid (periodic in `θ`);
//! each region is a [`ScanHole`] with its heights, angles and size — the larger of its arc
//! length at the mean radius and its axial extent — and its samples are filled with the mean of
//! the linear interpolations between the nearest samples present above and below it (same `θ`)
//! and before and after it (same row), whichever exist. The solver never sees a gap in the
//! field; whether a hole may be bridged is the caller's decision, per cuff
//! ([`super::ScanLimb::check_cover`]).

use super::holes::Sampled;
use super::phong::{vertex_normals, Facet};
use crate::error::GeometryError;
use crate::math::{Real, Vec3};
use crate::mesh::{PreparedScan, SegmentFrame};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::query::Ray;
use parry3d_f64::shape::{CompositeShapeRef, TriMesh};
use rayon::prelude::*;
use std::f64::consts::TAU;

/// How far past a hit the second cast starts (m): clear of the hit triangle and its neighbours'
/// shared edges, far below a skin fold's width.
const RECAST_OFFSET_M: Real = 1e-5;
/// The angle a missed ray is turned by to try again (rad): a ray exactly through a shared edge
/// or vertex can slip between the triangles' own tests; 1e-7 rad moves it 5 nm at 50 mm.
const EDGE_NUDGE_RAD: Real = 1e-7;
/// The smallest `n · d` of a ray leaving the skin (a grazing ray is still a crossing).
const MIN_EXIT_COSINE: Real = 0.0;

/// The skin in the limb frame, indexed for ray casts, with its facets' normals.
struct Skin {
    mesh: TriMesh,
    facets: Vec<Facet>,
    reach_m: Real,
}

fn skin_in_frame(
    scan: &PreparedScan,
    frame: &SegmentFrame,
    z_origin_m: Real,
) -> Result<Skin, GeometryError> {
    let body = scan.skin().ok_or(GeometryError::SkinDegenerate {
        why: "the scan has no body",
    })?;
    let local = |v: u32| {
        let p = frame.to_local(scan.mesh.vertices[v as usize]);
        Vec3::new(p.x, p.y, p.z - z_origin_m)
    };
    let tris: Vec<[u32; 3]> = body
        .triangles
        .iter()
        .map(|&t| scan.mesh.triangles[t as usize])
        .collect();
    let points: Vec<Vec3> = (0..scan.mesh.vertices.len() as u32).map(local).collect();
    let vertex_normals = vertex_normals(&points, &tris);
    let mut vertices = Vec::with_capacity(3 * tris.len());
    let mut facets = Vec::with_capacity(tris.len());
    let mut reach_m: Real = 0.0;
    for t in &tris {
        let corners = t.map(|v| points[v as usize]);
        let n = (corners[1] - corners[0]).cross(&(corners[2] - corners[0]));
        facets.push(Facet {
            corners,
            vertex_normals: t.map(|v| vertex_normals[v as usize]),
            normal: n.normalize(),
        });
        for p in corners {
            reach_m = reach_m.max(p.xy().norm());
            vertices.push(PVec::new(p.x, p.y, p.z));
        }
    }
    let n = facets.len() as u32;
    let indices = (0..n).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    let mesh = TriMesh::new(vertices, indices)
        .map_err(|e| GeometryError::ScanIndex { why: e.to_string() })?;
    Ok(Skin {
        mesh,
        facets,
        reach_m: 2.0 * reach_m,
    })
}

/// One sample: the ray at `theta`, or, if it slips through an edge or vertex of the mesh
/// exactly, one of its two neighbours [`EDGE_NUDGE_RAD`] away.
fn cast(skin: &Skin, z: Real, theta: Real) -> Result<Option<Real>, GeometryError> {
    for th in [theta, theta + EDGE_NUDGE_RAD, theta - EDGE_NUDGE_RAD] {
        if let Some(r) = cast_one(skin, z, th)? {
            return Ok(Some(r));
        }
    }
    Ok(None)
}

/// One ray: the radius, `None` through a hole, or the star-shape failure.
fn cast_one(skin: &Skin, z: Real, theta: Real) -> Result<Option<Real>, GeometryError> {
    let d = PVec::new(theta.cos(), theta.sin(), 0.0);
    let shape = CompositeShapeRef(&skin.mesh);
    let ray = Ray::new(PVec::new(0.0, 0.0, z), d);
    let Some((tri, t1)) = shape.cast_local_ray(&ray, skin.reach_m, false) else {
        return Ok(None);
    };
    let place = |why: String| GeometryError::ScanNotStarShaped {
        z_m: z,
        theta_deg: theta.to_degrees(),
        why,
    };
    // `tri` indexes the mesh built from `facets`, one entry per triangle
    let facet = &skin.facets[tri as usize];
    let n = facet.normal;
    if !(n.x * d.x + n.y * d.y > MIN_EXIT_COSINE) {
        return Err(place(format!(
            "the ray from the axis enters the skin at {:.1} mm (the axis is outside the limb there)",
            t1 * 1e3
        )));
    }
    let again = Ray::new(ray.origin + d * (t1 + RECAST_OFFSET_M), d);
    if let Some((_, t2)) = shape.cast_local_ray(&again, skin.reach_m, false) {
        return Err(place(format!(
            "the ray from the axis leaves the skin at {:.1} mm and meets it again at {:.1} mm",
            t1 * 1e3,
            (t1 + RECAST_OFFSET_M + t2) * 1e3
        )));
    }
    let hit = Vec3::new(0.0, 0.0, z) + Vec3::new(d.x, d.y, d.z) * t1;
    Ok(Some(t1 + facet.lift_along(hit, Vec3::new(d.x, d.y, d.z))))
}

/// Cast every ray of an `n_theta × n_z` grid over the scan heights `rows_m` (along the frame's
/// `z` from its origin), fill the holes, and report them. Rows are cast in parallel and
/// gathered in order: the result does not depend on the thread count.
///
/// With `trim_ends`, rows at either end that are not star-shaped or meet no skin at all (the
/// cap of a residual limb, the far side of a cut) are dropped instead of refused; the rows
/// kept are `kept` (a failure between kept rows is still an error, the lowest one's).
pub(crate) fn sample(
    scan: &PreparedScan,
    frame: &SegmentFrame,
    n_theta: usize,
    rows_m: &[Real],
    trim_ends: bool,
) -> Result<Sampled, GeometryError> {
    let skin = skin_in_frame(scan, frame, 0.0)?;
    let rows: Vec<Result<Vec<Option<Real>>, GeometryError>> = rows_m
        .par_iter()
        .map(|&z| {
            (0..n_theta)
                .map(|i| cast(&skin, z, TAU * i as Real / n_theta as Real))
                .collect()
        })
        .collect();
    let usable = |r: &Result<Vec<Option<Real>>, GeometryError>| matches!(r, Ok(v) if v.iter().any(Option::is_some));
    let (j0, j1) = if trim_ends {
        let first = rows.iter().position(usable).unwrap_or(0);
        let last = rows.iter().rposition(usable).unwrap_or(rows.len() - 1);
        (first, last.max(first))
    } else {
        (0, rows.len() - 1)
    };
    let mut raw = Vec::with_capacity(n_theta * (j1 + 1 - j0));
    // in row order, so the error reported is the lowest row's whatever the thread count
    for row in rows.into_iter().take(j1 + 1).skip(j0) {
        raw.extend(row?);
    }
    let kept = &rows_m[j0..=j1];
    let mut sampled = super::holes::fill(raw, n_theta, kept)?;
    sampled.kept = (j0, j1);
    Ok(sampled)
}
