//! Scanned limb meshes: read STL, OBJ and PLY bytes the caller read, and prepare the triangle
//! soup a scanner writes into welded, clean, consistently wound bodies.
//!
//! **Reading.** [`read_stl`] (binary and ASCII, through `stl_io`), [`read_obj`] (through `tobj`)
//! and [`read_ply`] (ASCII and binary, through `ply-rs-bw`) return a [`ScanMesh`] in metres: every
//! coordinate is multiplied by the [`LengthUnit`] the caller names. A parse error is a
//! [`GeometryError::MeshParse`] naming the format and the line (PLY's parser gives it; for OBJ
//! it is found again by the rule `tobj` broke; `stl_io` gives none, so an STL error names the
//! facet); a
//! coordinate that is not finite, a face naming a vertex the file lacks, an empty file or more
//! than [`MAX_SCAN_TRIANGLES`] triangles are their own variants. Polygons are split into a fan
//! of triangles `(p₀, pᵢ, pᵢ₊₁)`.
//!
//! **Units.** [`ScanMesh::check_limb_size`]: the largest side `E` of the bounding box must lie in
//! `[LIMB_MIN_M, LIMB_MAX_M]` = [0.05, 1.5] m (a limb is 50–1500 mm long). If not, the error lists
//! the units `u` for which `E / s_given · s_u` would (mm = 1e-3, in = 0.0254, m = 1): a limb in
//! metres read as millimetres is 0.25 mm across and the error says `units: M`.
//!
//! **Preparing** ([`prepare`]), in stages, each loop over a count fixed before it starts:
//! 1. *weld* ([`WELD_M`](crate::math::WELD_M) `= h`): a vertex bit-identical to an earlier one
//!    takes its index; otherwise it is hashed into a cube of side `2h`, `c = ⌊p / 2h⌋`, and joins
//!    the first earlier representative within `h` in the 8 cubes its ball of radius `h` can reach
//!    (its own and, per axis, the neighbour on the side of the half it lies in), else it becomes
//!    one. Order-stable: the first copy's position wins.
//! 2. *clean*: a triangle with a repeated welded vertex, or whose height over its longest edge
//!    `|(b − a) × (c − a)| / ℓ_max` is at most [`LENGTH_EPS`](crate::math::LENGTH_EPS), is
//!    degenerate and dropped; of triangles with the same three vertices (in any order, so either
//!    winding) the first is kept. Both counts are reported.
//! 3. *bodies*: vertices joined by a triangle are one body (union–find with path halving); bodies
//!    are sorted by triangle count, largest first: the skin is the first, the rest (bones, scan
//!    debris) are reported by triangle count and bounding box.
//! 4. *winding*: within each edge-connected patch, a breadth-first walk over manifold edges
//!    (edges with exactly two triangles) makes each neighbour traverse the shared edge opposite
//!    to the triangle it came from (`a→b` in one, `b→a` in the other), flipping it if not. The
//!    patch is then turned outward: with `c` the body's vertex centroid, its signed volume
//!    `V = ⅙ Σ (a − c)·((b − c) × (c' − c))` over its triangles `(a, b, c')` must be positive,
//!    else all its triangles flip. The triangles that end up reversed against the file are
//!    counted (flipped or mixed normals).
//! 5. *holes*: edges used by one triangle only are chained head to tail into boundary loops;
//!    each is reported with its edge count, length and centre (the length-weighted mean of its
//!    edge midpoints). An open scan (the proximal cut of a limb) is one large loop.
//!
//! **Frame** ([`frame`]): the segment frame of the skin ([`SegmentFrame::fit`], fitted or through
//! landmarks, `x` toward a given anterior) and a crop of the skin along its axis.

mod clean;
pub mod frame;
mod read;
mod topology;

use crate::math::{Real, Vec3};
use crate::GeometryError;

pub use frame::{Axis, SegmentFrame};
pub use read::{read_obj, read_ply, read_stl};

/// The most triangles a scan may have (2²² ≈ 4.2 million): four times a fine limb scan
/// (10⁵–10⁶), about 4 GB to load and sample at [`SCAN_PEAK_BYTES_PER_TRIANGLE`]; a
/// 10⁷-triangle scan (about 10 GB) is refused before it is read.
pub const MAX_SCAN_TRIANGLES: usize = 1 << 22;
/// Peak resident memory per triangle of `cuff run` on a scanned limb (bytes): the file's bytes,
/// the triangle soup, the welded mesh, its bodies and their search structures. Measured on
/// binary STLs of a tapered shank: 85 MB peak at 0.1 million triangles, 783 MB at 1 million,
/// about 775 bytes per triangle; rounded up (the CLI's `resources_cli` test measures it again).
pub const SCAN_PEAK_BYTES_PER_TRIANGLE: u64 = 1000;
/// The largest scan file read (1 GiB): the readers hold the whole file, so a larger one is
/// refused before it is read (an ASCII STL of [`MAX_SCAN_TRIANGLES`] is ~1 GB).
pub const MAX_SCAN_FILE_BYTES: u64 = 1 << 30;

/// The peak memory (MB) that loading and sampling a scan of `triangles` takes, at
/// [`SCAN_PEAK_BYTES_PER_TRIANGLE`].
pub fn scan_memory_estimate_mb(triangles: usize) -> u64 {
    (triangles as u64).saturating_mul(SCAN_PEAK_BYTES_PER_TRIANGLE) / 1_000_000
}
/// The shortest limb mesh accepted (m): a limb segment is at least 50 mm long.
pub const LIMB_MIN_M: Real = 0.05;
/// The longest limb mesh accepted (m): a whole leg is at most 1.5 m.
pub const LIMB_MAX_M: Real = 1.5;

/// The file format of a mesh, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// Wavefront OBJ.
    Obj,
    /// Stanford PLY, ASCII or binary.
    Ply,
}

impl std::fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            MeshFormat::Stl => "STL",
            MeshFormat::Obj => "OBJ",
            MeshFormat::Ply => "PLY",
        })
    }
}

/// The length unit of a mesh file's coordinates. Displayed as a scene file spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Millimetres.
    Mm,
    /// Metres.
    M,
    /// Inches.
    In,
}

impl LengthUnit {
    /// All units, in the order a units error suggests them.
    pub const ALL: [LengthUnit; 3] = [LengthUnit::Mm, LengthUnit::M, LengthUnit::In];

    /// Metres per unit.
    pub fn metres(self) -> Real {
        match self {
            LengthUnit::Mm => 1e-3,
            LengthUnit::M => 1.0,
            LengthUnit::In => 0.0254,
        }
    }
}

impl std::fmt::Display for LengthUnit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LengthUnit::Mm => "Mm",
            LengthUnit::M => "M",
            LengthUnit::In => "In",
        })
    }
}

/// A triangle mesh in metres: vertex positions and triangles as three vertex indices each
/// (counter-clockwise seen from outside once [`prepare`]d).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScanMesh {
    /// Vertex positions (m).
    pub vertices: Vec<Vec3>,
    /// Triangles, each three indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl ScanMesh {
    /// The bounding box `(min, max)` of the vertices (m); `None` for a mesh without vertices.
    pub fn bounds_m(&self) -> Option<(Vec3, Vec3)> {
        bounds(self.vertices.iter().copied())
    }

    /// Check from its size that the mesh was read in the right units: the largest side of its
    /// bounding box must lie in [[`LIMB_MIN_M`], [`LIMB_MAX_M`]]. `given` is the unit it was read
    /// in; the error lists the units that would make it a limb's size.
    pub fn check_limb_size(&self, given: LengthUnit) -> Result<(), GeometryError> {
        let extent_m = self
            .bounds_m()
            .map(|(lo, hi)| (hi - lo).max())
            .unwrap_or(0.0);
        let is_limb = |e: Real| (LIMB_MIN_M..=LIMB_MAX_M).contains(&e);
        if is_limb(extent_m) {
            return Ok(());
        }
        let raw = extent_m / given.metres();
        let fits = LengthUnit::ALL
            .into_iter()
            .filter(|u| *u != given && is_limb(raw * u.metres()))
            .collect();
        Err(GeometryError::MeshUnits {
            extent_m,
            given,
            fits,
            min_m: LIMB_MIN_M,
            max_m: LIMB_MAX_M,
        })
    }
}

/// An open boundary (a hole, or the cut end of a scan): a loop of edges used by one triangle only.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryLoop {
    /// Edges in the loop.
    pub edges: usize,
    /// Its length (m).
    pub length_m: Real,
    /// The length-weighted mean of its edge midpoints (m).
    pub centre_m: Vec3,
    /// Whether the chain closed on its first vertex (false where the boundary is pinched or
    /// non-manifold and the walk ran out of edges).
    pub closed: bool,
}

/// One connected body of a prepared scan.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Indices into the prepared mesh's `triangles`.
    pub triangles: Vec<u32>,
    /// Bounding box corner, smallest coordinates (m).
    pub min_m: Vec3,
    /// Bounding box corner, largest coordinates (m).
    pub max_m: Vec3,
    /// Triangles whose winding was reversed against the file to make the body consistent and
    /// outward.
    pub flipped: usize,
    /// Edges shared by more than two triangles (left as they are).
    pub non_manifold_edges: usize,
    /// Open boundaries, longest first.
    pub boundaries: Vec<BoundaryLoop>,
}

impl Body {
    /// The sides of the bounding box (m).
    pub fn extent_m(&self) -> Vec3 {
        self.max_m - self.min_m
    }
}

/// What preparing a mesh changed.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PrepareReport {
    /// Vertices before welding.
    pub input_vertices: usize,
    /// Triangles in the input.
    pub input_triangles: usize,
    /// Vertices after welding.
    pub welded_vertices: usize,
    /// Triangles dropped as copies of another (either winding).
    pub duplicates: usize,
    /// Triangles dropped as degenerate (a repeated vertex or no area).
    pub degenerates: usize,
}

/// A welded, cleaned, consistently wound scan split into bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedScan {
    /// The welded mesh, without duplicate or degenerate triangles, wound outward.
    pub mesh: ScanMesh,
    /// Connected bodies, most triangles first: the skin is `bodies[0]`.
    pub bodies: Vec<Body>,
    /// What was changed.
    pub report: PrepareReport,
}

impl PreparedScan {
    /// The skin: the body with the most triangles.
    pub fn skin(&self) -> Option<&Body> {
        self.bodies.first()
    }
}

/// Weld, clean, split into bodies, orient and find the holes of a mesh (see the module docs).
/// `format` names the source in an error. Fails only if no triangle is left.
pub fn prepare(mesh: &ScanMesh, format: MeshFormat) -> Result<PreparedScan, GeometryError> {
    let (vertices, remap) = clean::weld(&mesh.vertices);
    let cleaned = clean::clean_triangles(&vertices, &mesh.triangles, &remap);
    if cleaned.triangles.is_empty() {
        return Err(GeometryError::MeshEmpty {
            format,
            why: "all of its triangles are degenerate",
        });
    }
    let report = PrepareReport {
        input_vertices: mesh.vertices.len(),
        input_triangles: mesh.triangles.len(),
        welded_vertices: vertices.len(),
        duplicates: cleaned.duplicates,
        degenerates: cleaned.degenerates,
    };
    let mut welded = ScanMesh {
        vertices,
        triangles: cleaned.triangles,
    };
    let bodies = topology::bodies(&mut welded);
    Ok(PreparedScan {
        mesh: welded,
        bodies,
        report,
    })
}

/// A hash map with [`FastHasher`]: the meshes' maps are keyed by indices and cube coordinates
/// from a file the user chose, so the standard hasher's resistance to crafted keys buys nothing
/// and costs most of the preparing time of a large scan.
pub(crate) type FastMap<K, V> =
    std::collections::HashMap<K, V, std::hash::BuildHasherDefault<FastHasher>>;

/// A multiply–rotate hasher over 64-bit words (the scheme of rustc's `FxHasher`, written here):
/// `h ← (rotl(h, 5) ⊕ w) · K` with `K` an odd constant that spreads bits into the high half,
/// and the splitmix64 finaliser at the end (a multiply alone leaves the low bits, which pick
/// the bucket, depending on the low input bits only).
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl FastHasher {
    /// An odd 64-bit multiplier with well-mixed bits.
    const K: u64 = 0x517c_c1b7_2722_0a95;

    fn add(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(Self::K);
    }
}

impl std::hash::Hasher for FastHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.add(u64::from_le_bytes(word));
        }
    }
    fn write_u32(&mut self, x: u32) {
        self.add(u64::from(x));
    }
    fn write_u64(&mut self, x: u64) {
        self.add(x);
    }
    fn write_i64(&mut self, x: i64) {
        self.add(x as u64);
    }
    fn write_usize(&mut self, x: usize) {
        self.add(x as u64);
    }
    fn finish(&self) -> u64 {
        // the splitmix64 finaliser: every input bit reaches the low bits a table indexes by and
        // the high bits it compares
        let mut x = self.0;
        x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        x ^ (x >> 31)
    }
}

/// The bounding box of points; `None` for none.
pub(crate) fn bounds(points: impl Iterator<Item = Vec3>) -> Option<(Vec3, Vec3)> {
    points.fold(None, |acc, p| match acc {
        None => Some((p, p)),
        Some((lo, hi)) => Some((lo.inf(&p), hi.sup(&p))),
    })
}
