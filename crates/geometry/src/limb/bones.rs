//! Bones inside a limb (issue 14, item 1): on an analytic limb each a generalised cylinder of
//! elliptical sections with their own centres, linearly interpolated along the segment axis and
//! held constant beyond its first and last section; on a scanned limb the scan's other bodies as
//! meshes (ray casts on a BVH); and the tissue thickness from a skin point to the nearest bone.
//!
//! **Tissue thickness along a direction.** From a skin point `P` along the in-plane unit
//! direction `d` (into the limb), a bone's section at `P_z` (centre `c`, semi-axes `a`, `b`) is
//! met at the smallest positive root of
//!
//! ```text
//! ((P_x + t d_x − c_x)/a)² + ((P_y + t d_y − c_y)/b)² = 1,   i.e.  A t² + B t + C = 0,
//! A = (d_x/a)² + (d_y/b)²,  B = 2 ((P_x − c_x) d_x/a² + (P_y − c_y) d_y/b²),
//! C = ((P_x − c_x)/a)² + ((P_y − c_y)/b)² − 1,
//! ```
//! and the thickness is the least such `t` over the bones (`None` when the ray meets none: the
//! tissue there runs through to the other side of the limb).

use crate::error::GeometryError;
use crate::math::{Real, Vec2, Vec3};

/// One section of a bone: its axial position, centre in the cross-section and semi-axes (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoneSection {
    /// Axial position (m).
    pub z_m: Real,
    /// Centre in the cross-section (m).
    pub centre_m: Vec2,
    /// Semi-axis along `x` (m).
    pub a_m: Real,
    /// Semi-axis along `y` (m).
    pub b_m: Real,
}

/// A bone: named sections in increasing axial order.
#[derive(Debug, Clone, PartialEq)]
pub struct Bone {
    /// Its name, for reports.
    pub name: String,
    sections: Vec<BoneSection>,
}

impl Bone {
    /// A bone through `sections` (at least one, strictly increasing in `z`, semi-axes positive
    /// and every number finite).
    pub fn new(name: &str, sections: Vec<BoneSection>) -> Result<Bone, GeometryError> {
        if sections.is_empty() {
            return Err(GeometryError::NoStations);
        }
        for s in &sections {
            for (what, v) in [("bone semi-axis a", s.a_m), ("bone semi-axis b", s.b_m)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(GeometryError::NonPositive { what, value: v });
                }
            }
            for (what, v) in [
                ("bone section z", s.z_m),
                ("bone centre x", s.centre_m.x),
                ("bone centre y", s.centre_m.y),
            ] {
                if !v.is_finite() {
                    return Err(GeometryError::NotFinite { what, value: v });
                }
            }
        }
        for (i, w) in sections.windows(2).enumerate() {
            if !(w[1].z_m > w[0].z_m) {
                return Err(GeometryError::StationOrder {
                    index: i + 1,
                    z_m: w[1].z_m,
                    previous_z_m: w[0].z_m,
                    min_spacing_m: 0.0,
                });
            }
        }
        Ok(Bone {
            name: name.to_string(),
            sections,
        })
    }

    /// The section at height `z`: linear between sections, constant beyond the ends (a NaN `z`
    /// gets the first section).
    pub fn section_at(&self, z: Real) -> BoneSection {
        let s = &self.sections;
        // non-empty: `new` rejects an empty list
        let (first, last) = (s[0], s[s.len() - 1]);
        if s.len() == 1 || !(z > first.z_m) {
            return BoneSection { z_m: z, ..first };
        }
        if z >= last.z_m {
            return BoneSection { z_m: z, ..last };
        }
        // first.z < z < last.z, strictly increasing: 1 ≤ hi ≤ len − 1
        let hi = s.partition_point(|x| x.z_m <= z);
        let (p, q) = (s[hi - 1], s[hi]);
        let w = (z - p.z_m) / (q.z_m - p.z_m);
        BoneSection {
            z_m: z,
            centre_m: p.centre_m + (q.centre_m - p.centre_m) * w,
            a_m: p.a_m + (q.a_m - p.a_m) * w,
            b_m: p.b_m + (q.b_m - p.b_m) * w,
        }
    }

    /// The distance from `p` along the in-plane unit direction `d` to this bone's surface (module
    /// docs); `None` when the ray misses it or it lies behind.
    pub(crate) fn ray_distance_m(&self, p: &Vec3, d: Vec2) -> Option<Real> {
        let s = self.section_at(p.z);
        let (ia2, ib2) = (1.0 / (s.a_m * s.a_m), 1.0 / (s.b_m * s.b_m));
        let (rx, ry) = (p.x - s.centre_m.x, p.y - s.centre_m.y);
        let qa = d.x * d.x * ia2 + d.y * d.y * ib2;
        let qb = 2.0 * (rx * d.x * ia2 + ry * d.y * ib2);
        let qc = rx * rx * ia2 + ry * ry * ib2 - 1.0;
        let disc = qb * qb - 4.0 * qa * qc;
        if !(qa > 0.0 && disc >= 0.0) {
            return None;
        }
        let sd = disc.sqrt();
        let (t1, t2) = ((-qb - sd) / (2.0 * qa), (-qb + sd) / (2.0 * qa));
        if t1 >= 0.0 {
            Some(t1)
        } else if t2 >= 0.0 {
            Some(0.0) // the point is inside the bone: no tissue
        } else {
            None
        }
    }
}

/// A bone of either kind: elliptical sections (an analytic limb's) or a closed triangle mesh (a
/// scanned limb's other bodies).
#[derive(Debug, Clone, PartialEq)]
pub enum BoneShape {
    /// Sections, interpolated.
    Sections(Bone),
    /// A mesh in the limb frame.
    Mesh(BoneMesh),
}

impl BoneShape {
    /// Its name.
    pub fn name(&self) -> &str {
        match self {
            BoneShape::Sections(b) => &b.name,
            BoneShape::Mesh(m) => &m.name,
        }
    }

    /// The distance from `p` along the in-plane unit direction `d` to its surface, if met.
    pub(crate) fn ray_distance_m(&self, p: &Vec3, d: Vec2) -> Option<Real> {
        match self {
            BoneShape::Sections(b) => b.ray_distance_m(p, d),
            BoneShape::Mesh(m) => m.ray_distance_m(p, d),
        }
    }
}

/// A bone as a triangle mesh in the limb frame, indexed for ray casts (parry3d-f64's BVH).
#[derive(Clone)]
pub struct BoneMesh {
    /// Its name, for reports.
    pub name: String,
    mesh: std::sync::Arc<parry3d_f64::shape::TriMesh>,
    reach_m: Real,
}

impl PartialEq for BoneMesh {
    /// The same bone: the same name and the same shared mesh.
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && std::sync::Arc::ptr_eq(&self.mesh, &other.mesh)
    }
}

impl std::fmt::Debug for BoneMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "BoneMesh({:?}, {} triangles)",
            self.name,
            self.mesh.indices().len()
        )
    }
}

impl BoneMesh {
    /// A bone from its triangles (limb frame, m).
    pub fn new(
        name: &str,
        vertices: &[Vec3],
        triangles: &[[u32; 3]],
    ) -> Result<BoneMesh, GeometryError> {
        use parry3d_f64::math::Vector as PVec;
        let mut reach_m: Real = 0.0;
        let pts: Vec<PVec> = vertices
            .iter()
            .map(|v| {
                reach_m = reach_m.max(v.norm());
                PVec::new(v.x, v.y, v.z)
            })
            .collect();
        let mesh = parry3d_f64::shape::TriMesh::new(pts, triangles.to_vec())
            .map_err(|e| GeometryError::ScanIndex { why: e.to_string() })?;
        Ok(BoneMesh {
            name: name.to_string(),
            mesh: std::sync::Arc::new(mesh),
            reach_m: 4.0 * reach_m + 1.0,
        })
    }

    /// Its cross-section at height `z` as polar radii about the section's centre: the centre is
    /// the length-weighted mean of the plane's cuts through the triangles, the radii the
    /// distances from it to the mesh along `n` equally spaced in-plane directions (a section
    /// star-shaped about its centre, as a long bone's shaft is). `None` when the plane misses
    /// the bone or a ray from the centre meets no surface.
    pub fn section_at(&self, z: Real, n: usize) -> Option<(Vec2, Vec<Real>)> {
        let (mut sum, mut len) = (Vec2::zeros(), 0.0);
        for t in self.mesh.triangles() {
            let v = [t.a, t.b, t.c];
            let mut cut = Vec::with_capacity(2);
            for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                let (a, b) = (v[i], v[j]);
                if (a.z - z) * (b.z - z) < 0.0 {
                    let f = (z - a.z) / (b.z - a.z);
                    cut.push(Vec2::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)));
                }
            }
            if let [p, q] = cut[..] {
                let l = (q - p).norm();
                sum += (p + q) * (0.5 * l);
                len += l;
            }
        }
        if len <= 0.0 {
            return None;
        }
        let c = sum / len;
        let radii = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as Real / n as Real;
                self.ray_distance_m(&Vec3::new(c.x, c.y, z), Vec2::new(a.cos(), a.sin()))
            })
            .collect::<Option<Vec<Real>>>()?;
        Some((c, radii))
    }

    /// Whether the plane at height `z` passes through the bone's bounding box.
    pub fn spans(&self, z: Real) -> bool {
        let b = self.mesh.local_aabb();
        b.mins.z < z && z < b.maxs.z
    }

    /// The distance from `p` along the in-plane unit direction `d` to the mesh, if met.
    pub(crate) fn ray_distance_m(&self, p: &Vec3, d: Vec2) -> Option<Real> {
        use parry3d_f64::math::Vector as PVec;
        use parry3d_f64::query::{Ray, RayCast};
        let ray = Ray::new(PVec::new(p.x, p.y, p.z), PVec::new(d.x, d.y, 0.0));
        self.mesh.cast_local_ray(&ray, self.reach_m, false)
    }
}

/// The tissue thickness from the skin point `p` along the in-plane unit direction `d` into the
/// limb: the distance to the nearest bone it meets, `None` if it meets none.
pub fn tissue_thickness_m(bones: &[BoneShape], p: &Vec3, d: Vec2) -> Option<Real> {
    bones
        .iter()
        .filter_map(|b| b.ray_distance_m(p, d))
        .fold(None, |m: Option<Real>, t| Some(m.map_or(t, |m| m.min(t))))
}
