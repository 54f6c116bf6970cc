//! The cross-section's six-node triangle mesh: the region between the skin and the bones,
//! triangulated once per scene.
//!
//! The skin and each bone are sampled at equal arc lengths (`skin_spacing_m`,
//! `bone_spacing_m`) and joined as constraint edges of a constrained Delaunay triangulation
//! (`spade`), refined by Ruppert's algorithm to a minimum angle and a largest triangle, with the
//! bones' insides and the outside excluded (odd winding). Boundary segments are kept as given,
//! so every boundary node lies on its outline; the midside nodes of boundary edges are placed
//! on the curve at the mid-parameter (isoparametric P2), interior midsides at the chord's
//! middle. The mesh grades itself from the fine skin to the coarse interior.

use crate::error::{invalid, MeshProblem, OutlineProblem, TissueError};
use crate::outline::Outline;
use spade::{
    AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation,
};
use std::collections::{HashMap, HashSet};

/// How finely the cross-section is meshed \[m, deg\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSettings {
    /// Corner-node spacing along the skin \[m\] (midside nodes halve it).
    pub skin_spacing_m: f64,
    /// Corner-node spacing along each bone \[m\].
    pub bone_spacing_m: f64,
    /// Largest triangle edge in the interior \[m\] (its equilateral area bounds the refinement).
    pub max_edge_m: f64,
    /// Smallest triangle angle the refinement aims for \[deg\] (≤ 30 for Ruppert to end).
    pub min_angle_deg: f64,
}

impl Default for MeshSettings {
    /// 2 mm along the skin, 3 mm on bone, ≤ 10 mm inside, 25°.
    fn default() -> Self {
        Self {
            skin_spacing_m: 2e-3,
            bone_spacing_m: 3e-3,
            max_edge_m: 10e-3,
            min_angle_deg: 25.0,
        }
    }
}

/// Most Steiner points the refinement may add: a section of a limb at the finest preset has
/// a few thousand; a bone far smaller than the spacings would make the refinement grade
/// down to it without end, so such bones are refused first ([`MIN_BONE_RADIUS_M`]).
const MAX_STEINER_POINTS: usize = 100_000;

/// The smallest bone the mesher takes, as the radius of the circle of its perimeter \[m\]: a
/// section below it (a bone's tapering tip) is mechanically nothing to the tissue round it,
/// and meshing it would grade the elements down to its size.
pub const MIN_BONE_RADIUS_M: f64 = 1e-3;
/// Points an outline is sampled at for the inside and clearance checks.
const CHECK_POINTS: usize = 720;

/// A boundary edge: its three nodes (corner, midside, corner, counter-clockwise along its
/// outline) and the element it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryEdge {
    /// Corner, midside, corner.
    pub nodes: [usize; 3],
    /// The element whose side it is.
    pub element: usize,
}

/// The P2 mesh of a cross-section (module docs).
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Node positions \[m\].
    pub nodes: Vec<[f64; 2]>,
    /// Elements: corners counter-clockwise, then the midsides of 0–1, 1–2, 2–0.
    pub elements: Vec<[usize; 6]>,
    /// The skin's edges in order, counter-clockwise round the skin.
    pub skin: Vec<BoundaryEdge>,
    /// Each bone's edges.
    pub bones: Vec<Vec<BoundaryEdge>>,
    /// Nodes on a bone (fixed: the bones are rigid and the tissue bonded to them).
    pub fixed: Vec<bool>,
}

/// Settings in their ranges: spacings positive and finite, interior ≥ the spacings, angle in
/// (0, 30].
fn check_settings(s: &MeshSettings) -> Result<(), TissueError> {
    for (f, v) in [
        ("skin_spacing_m", s.skin_spacing_m),
        ("bone_spacing_m", s.bone_spacing_m),
        ("max_edge_m", s.max_edge_m),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid(f, v, "positive and finite [m]"));
        }
    }
    if !(s.min_angle_deg > 0.0 && s.min_angle_deg <= 30.0) {
        return Err(invalid(
            "min_angle_deg",
            s.min_angle_deg,
            "in (0, 30] degrees",
        ));
    }
    Ok(())
}

fn point_in_polygon(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn min_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let mut d = f64::INFINITY;
    for p in a {
        for q in b {
            d = d.min(((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt());
        }
    }
    d
}

/// The thinnest tissue the mesher takes between a bone and the skin or another bone \[m\].
pub const MIN_GAP_M: f64 = 0.5e-3;

/// Every bone inside the skin and clear of the skin and of each other by at least
/// [`MIN_GAP_M`]; the narrowest gap \[m\] (the spacings shrink to it, so that elements fit).
fn check_outlines(skin: &Outline, bones: &[Outline]) -> Result<f64, TissueError> {
    if !skin.is_well_formed() {
        return Err(TissueError::Geometry(OutlineProblem::SkinMalformed));
    }
    let skin_poly = skin.polygon(CHECK_POINTS);
    let clearance = MIN_GAP_M;
    let mut narrowest = f64::INFINITY;
    let mut polys: Vec<Vec<[f64; 2]>> = Vec::new();
    for (i, b) in bones.iter().enumerate() {
        if !b.is_well_formed() {
            return Err(TissueError::Geometry(OutlineProblem::BoneMalformed {
                bone: i,
            }));
        }
        let r_eq = b.perimeter_m() / std::f64::consts::TAU;
        if r_eq < MIN_BONE_RADIUS_M {
            return Err(TissueError::Geometry(OutlineProblem::BoneTooThin {
                bone: i,
                radius_m: r_eq,
                min_radius_m: MIN_BONE_RADIUS_M,
            }));
        }
        let poly = b.polygon(CHECK_POINTS);
        if poly.iter().any(|p| !point_in_polygon(*p, &skin_poly)) {
            return Err(TissueError::Geometry(OutlineProblem::BoneOutsideSkin {
                bone: i,
            }));
        }
        let d = min_distance(&poly, &skin_poly);
        if d < clearance {
            return Err(TissueError::Geometry(OutlineProblem::BoneNearSkin {
                bone: i,
                gap_m: d,
                min_gap_m: clearance,
            }));
        }
        narrowest = narrowest.min(d);
        for (j, other) in polys.iter().enumerate() {
            let d = min_distance(&poly, other);
            if d < clearance || point_in_polygon(poly[0], other) {
                return Err(TissueError::Geometry(OutlineProblem::BonesTouch {
                    first: j,
                    second: i,
                    gap_m: d,
                }));
            }
            narrowest = narrowest.min(d);
        }
        polys.push(poly);
    }
    Ok(narrowest)
}

/// An outline sampled for the triangulation: spade handles and parameters.
struct Sampled {
    handles: Vec<usize>,
    params: Vec<f64>,
}

fn insert_outline(
    cdt: &mut ConstrainedDelaunayTriangulation<Point2<f64>>,
    outline: &Outline,
    spacing: f64,
) -> Result<Sampled, TissueError> {
    let n = ((outline.perimeter_m() / spacing).ceil() as usize).max(12);
    let params = outline.equal_arc_parameters(n);
    let mut handles = Vec::with_capacity(n);
    for &t in &params {
        let p = outline.point(t);
        let h = cdt
            .insert(Point2::new(p[0], p[1]))
            .map_err(|e| TissueError::Mesh(MeshProblem::Insertion(e)))?;
        handles.push(h);
    }
    for i in 0..n {
        let (from, to) = (handles[i], handles[(i + 1) % n]);
        if from == to {
            continue; // two samples closer than the triangulation's resolution
        }
        // spade panics on a constraint that crosses another: refuse the outline instead
        if !cdt.can_add_constraint(from, to) {
            let p = outline.point(params[i]);
            return Err(TissueError::Mesh(MeshProblem::OutlinesCross {
                from_m: [p[0], p[1]],
            }));
        }
        cdt.add_constraint(from, to);
    }
    Ok(Sampled {
        handles: handles.iter().map(|h| h.index()).collect(),
        params,
    })
}

impl Mesh {
    /// Mesh the tissue between `skin` and `bones` (module docs); where the tissue between a bone
    /// and the skin or another bone is thinner than the spacings, the spacings shrink to it.
    /// Refuses settings outside their ranges, a bone that leaves the skin or comes closer to it
    /// (or to another bone) than [`MIN_GAP_M`], and a refinement that does not finish.
    pub fn new(
        skin: &Outline,
        bones: &[Outline],
        settings: &MeshSettings,
    ) -> Result<Mesh, TissueError> {
        check_settings(settings)?;
        // where the tissue is thinner than the spacings, the spacings shrink to it
        let gap = check_outlines(skin, bones)?;
        let settings = &MeshSettings {
            skin_spacing_m: settings.skin_spacing_m.min(gap),
            bone_spacing_m: settings.bone_spacing_m.min(gap),
            ..*settings
        };
        let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::new();
        let mut outlines = vec![(
            skin,
            insert_outline(&mut cdt, skin, settings.skin_spacing_m)?,
        )];
        for b in bones {
            outlines.push((b, insert_outline(&mut cdt, b, settings.bone_spacing_m)?));
        }
        let params = RefinementParameters::<f64>::new()
            .exclude_outer_faces(true)
            .keep_constraint_edges()
            .with_angle_limit(AngleLimit::from_deg(settings.min_angle_deg))
            .with_max_allowed_area(0.25 * 3f64.sqrt() * settings.max_edge_m.powi(2))
            .with_max_additional_vertices(MAX_STEINER_POINTS);
        let result = cdt.refine(params);
        if !result.refinement_complete {
            return Err(TissueError::Mesh(MeshProblem::RefinementStopped {
                max_points: MAX_STEINER_POINTS,
            }));
        }
        let excluded: HashSet<_> = result.excluded_faces.iter().copied().collect();
        let triangles: Vec<[usize; 3]> = cdt
            .inner_faces()
            .filter(|f| !excluded.contains(&f.fix()))
            .map(|f| f.vertices().map(|v| v.fix().index()))
            .collect();
        let positions: Vec<[f64; 2]> = cdt
            .vertices()
            .map(|v| [v.position().x, v.position().y])
            .collect();
        Ok(assemble_p2(&positions, &triangles, &outlines))
    }

    /// The largest extent of the nodes along x or y \[m\].
    pub fn span_m(&self) -> f64 {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &self.nodes {
            for c in 0..2 {
                lo[c] = lo[c].min(p[c]);
                hi[c] = hi[c].max(p[c]);
            }
        }
        (hi[0] - lo[0]).max(hi[1] - lo[1])
    }

    /// The tissue's area \[m²\] (by the elements' quadrature).
    pub fn area_m2(&self) -> f64 {
        self.elements
            .iter()
            .map(|e| {
                let x = self.element_nodes(e);
                crate::element::quadrature()
                    .iter()
                    .map(|&(xi, eta, w)| w * crate::element::basis_at(&x, xi, eta).det_j)
                    .sum::<f64>()
            })
            .sum()
    }

    pub(crate) fn element_nodes(&self, e: &[usize; 6]) -> [[f64; 2]; 6] {
        e.map(|i| self.nodes[i])
    }
}

/// Where a boundary vertex sits: (outline, position in its sample).
type BoundaryIndex = HashMap<usize, (usize, usize)>;

/// The P2 mesh from the triangulation's corners: used vertices renumbered, triangles
/// counter-clockwise, a midside node per edge (on the curve for boundary edges).
fn assemble_p2(
    positions: &[[f64; 2]],
    triangles: &[[usize; 3]],
    outlines: &[(&Outline, Sampled)],
) -> Mesh {
    let mut boundary: BoundaryIndex = HashMap::new();
    for (o, (_, s)) in outlines.iter().enumerate() {
        for (i, &h) in s.handles.iter().enumerate() {
            boundary.insert(h, (o, i));
        }
    }
    let mut renumber: HashMap<usize, usize> = HashMap::new();
    let mut nodes: Vec<[f64; 2]> = Vec::new();
    let mut corner = |v: usize, nodes: &mut Vec<[f64; 2]>| {
        *renumber.entry(v).or_insert_with(|| {
            nodes.push(positions[v]);
            nodes.len() - 1
        })
    };
    let mut mids: HashMap<(usize, usize), usize> = HashMap::new();
    let mut edge_owner: HashMap<(usize, usize), usize> = HashMap::new();
    let mut elements = Vec::with_capacity(triangles.len());
    for t in triangles {
        let mut t = *t;
        let area2 = |t: &[usize; 3]| {
            let (a, b, c) = (positions[t[0]], positions[t[1]], positions[t[2]]);
            (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        };
        if area2(&t) < 0.0 {
            t.swap(1, 2);
        }
        let c = t.map(|v| corner(v, &mut nodes));
        let mut e = [c[0], c[1], c[2], 0, 0, 0];
        for (k, (a, b)) in [(0, 1), (1, 2), (2, 0)].into_iter().enumerate() {
            let key = (t[a].min(t[b]), t[a].max(t[b]));
            edge_owner.insert((t[a], t[b]), elements.len());
            e[3 + k] = *mids.entry(key).or_insert_with(|| {
                nodes.push(midside(positions, (t[a], t[b]), &boundary, outlines));
                nodes.len() - 1
            });
        }
        elements.push(e);
    }
    let edges_of = |o: usize| -> Vec<BoundaryEdge> {
        let h = &outlines[o].1.handles;
        let n = h.len();
        (0..n)
            .filter_map(|i| {
                let (a, b) = (h[i], h[(i + 1) % n]);
                let key = (a.min(b), a.max(b));
                let element = edge_owner
                    .get(&(a, b))
                    .or_else(|| edge_owner.get(&(b, a)))?;
                Some(BoundaryEdge {
                    nodes: [renumber[&a], mids[&key], renumber[&b]],
                    element: *element,
                })
            })
            .collect()
    };
    let skin = edges_of(0);
    let bones: Vec<Vec<BoundaryEdge>> = (1..outlines.len()).map(edges_of).collect();
    let mut fixed = vec![false; nodes.len()];
    for e in bones.iter().flatten() {
        for &n in &e.nodes {
            fixed[n] = true;
        }
    }
    Mesh {
        nodes,
        elements,
        skin,
        bones,
        fixed,
    }
}

/// The midside node of edge `(a, b)`: on the outline when both are consecutive samples of it.
fn midside(
    positions: &[[f64; 2]],
    (a, b): (usize, usize),
    boundary: &BoundaryIndex,
    outlines: &[(&Outline, Sampled)],
) -> [f64; 2] {
    if let (Some(&(oa, ia)), Some(&(ob, ib))) = (boundary.get(&a), boundary.get(&b)) {
        let (outline, s) = &outlines[oa];
        let n = s.params.len();
        if oa == ob && ((ia + 1) % n == ib || (ib + 1) % n == ia) {
            let (i, j) = if (ia + 1) % n == ib {
                (ia, ib)
            } else {
                (ib, ia)
            };
            let (ti, mut tj) = (s.params[i], s.params[j]);
            if tj <= ti {
                tj += 1.0;
            }
            return outline.point(0.5 * (ti + tj));
        }
    }
    let (p, q) = (positions[a], positions[b]);
    [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1])]
}
