//! Slightly wrong copies of a binary PLY mesh (issue 27's slice of the campaign).
//!
//! The file is `binary_little_endian 1.0`: a text header (`element vertex N` with `float x y
//! z`, `element face M` with `list uchar int vertex_indices`, `end_header`), then per vertex
//! three `f32`, per face a `u8` corner count (3) and three `i32` indices. A draw is a byte-level
//! mistake (a byte flipped, in the body 7 times in 8; the file cut short; a header count that
//! lies: off by one, doubled, zero or huge) or a mistake in the mesh written back faithfully (a
//! coordinate NaN, ±∞ or huge; a face index past the last vertex or negative; faces dropped
//! or duplicated; two corners of a face swapped; a face with a corner repeated, of zero area; a
//! face added on an existing edge, non-manifold). Each draw is a pure function of its
//! generator, as in `mutate.rs`.

use crate::mutate::{Kind, Mutation, Rng};

/// A triangle mesh as a PLY file holds it: `f32` coordinates, `i32` corner indices.
#[derive(Clone)]
pub struct PlyMesh {
    pub vertices: Vec<[f32; 3]>,
    pub faces: Vec<[i32; 3]>,
}

/// The kinds a binary PLY draws, each with its weight.
pub const KINDS: [(Kind, usize); 11] = [
    (Kind::ByteFlip, 2),
    (Kind::Truncate, 1),
    (Kind::CountLies, 2),
    (Kind::NonFiniteFacet, 2),
    (Kind::IndexOutOfRange, 1),
    (Kind::DropFace, 1),
    (Kind::DuplicateFacets, 1),
    (Kind::SwapCorners, 1),
    (Kind::ZeroAreaFace, 1),
    (Kind::NonManifoldFace, 1),
    (Kind::Hole, 1),
];

/// What a coordinate is set to.
const BAD_F32: [f32; 6] = [
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    1e30,
    -1e15,
    f32::MAX,
];

fn header(nv: &str, nf: &str) -> String {
    format!(
        "ply\nformat binary_little_endian 1.0\ncomment the synthetic limb (mm)\n\
         element vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {nf}\nproperty list uchar int vertex_indices\nend_header\n"
    )
}

impl PlyMesh {
    /// The mesh as a binary little-endian PLY file.
    pub fn bytes(&self) -> Vec<u8> {
        self.bytes_with_counts(
            &self.vertices.len().to_string(),
            &self.faces.len().to_string(),
        )
    }

    fn bytes_with_counts(&self, nv: &str, nf: &str) -> Vec<u8> {
        let mut b = header(nv, nf).into_bytes();
        for v in &self.vertices {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        for f in &self.faces {
            b.push(3);
            for i in f {
                b.extend_from_slice(&i.to_le_bytes());
            }
        }
        b
    }

    /// The length of the text header in bytes.
    fn header_len(&self) -> usize {
        header(
            &self.vertices.len().to_string(),
            &self.faces.len().to_string(),
        )
        .len()
    }
}

/// A mutation of `base` (module docs). Draws until the file changes.
pub fn mutate(base: &PlyMesh, rng: &mut Rng) -> Mutation {
    let original = base.bytes();
    let total: usize = KINDS.iter().map(|(_, w)| w).sum();
    for _ in 0..64 {
        let mut roll = rng.below(total);
        let mut kind = Kind::ByteFlip;
        for (k, w) in KINDS {
            if roll < w {
                kind = k;
                break;
            }
            roll -= w;
        }
        let m = edit(base, &original, kind, rng);
        if m.bytes != original {
            return m;
        }
    }
    panic!("no mutation changes this PLY")
}

fn mk(kind: Kind, field: &str, detail: String, bytes: Vec<u8>) -> Mutation {
    Mutation {
        kind,
        line: 0,
        field: field.into(),
        detail,
        bytes,
    }
}

fn edit(base: &PlyMesh, original: &[u8], kind: Kind, rng: &mut Rng) -> Mutation {
    let (nv, nf) = (base.vertices.len(), base.faces.len());
    let mut m = base.clone();
    match kind {
        Kind::ByteFlip => {
            let h = base.header_len();
            let at = if rng.below(8) == 0 {
                rng.below(h)
            } else {
                h + rng.below(original.len() - h)
            };
            let mask = 1 + rng.below(255) as u8;
            let mut b = original.to_vec();
            b[at] ^= mask;
            let field = if at < h { "header" } else { "body" };
            mk(
                kind,
                field,
                format!("byte {at} ({field}) xor {mask:#04x}"),
                b,
            )
        }
        Kind::Truncate => {
            let at = rng.below(original.len());
            let detail = format!("cut at byte {at} of {}", original.len());
            mk(kind, "cut", detail, original[..at].to_vec())
        }
        Kind::CountLies => {
            let vertex = rng.below(2) == 0;
            let n = if vertex { nv } else { nf };
            let lie = rng
                .pick(&[n + 1, n - 1, 2 * n, 0, u32::MAX as usize, usize::MAX])
                .to_string();
            let (v, f) = (nv.to_string(), nf.to_string());
            let b = if vertex {
                base.bytes_with_counts(&lie, &f)
            } else {
                base.bytes_with_counts(&v, &lie)
            };
            let what = if vertex { "vertex" } else { "face" };
            mk(
                kind,
                "element",
                format!("`element {what} {lie}` ({n} present)"),
                b,
            )
        }
        Kind::NonFiniteFacet => {
            let (i, axis) = (rng.below(nv), rng.below(3));
            let v = *rng.pick(&BAD_F32);
            m.vertices[i][axis] = v;
            let detail = format!("vertex {i} coordinate {}: → {v}", ["x", "y", "z"][axis]);
            mk(kind, "vertex", detail, m.bytes())
        }
        Kind::IndexOutOfRange => {
            let (i, c) = (rng.below(nf), rng.below(3));
            let bad = *rng.pick(&[nv as i32, -1, nv as i32 + 1000, i32::MAX, i32::MIN]);
            m.faces[i][c] = bad;
            mk(
                kind,
                "face",
                format!("face {i} corner {c} → {bad}"),
                m.bytes(),
            )
        }
        Kind::DropFace => {
            let i = rng.below(nf);
            m.faces.remove(i);
            mk(
                kind,
                "face",
                format!("face {i} deleted, count lowered"),
                m.bytes(),
            )
        }
        Kind::Hole => {
            let len = (1 + rng.below(nf / 20)).min(nf - 1);
            let from = rng.below(nf - len);
            m.faces.drain(from..from + len);
            let detail = format!("faces {from}..{} deleted, count lowered", from + len);
            mk(kind, "face", detail, m.bytes())
        }
        Kind::DuplicateFacets => {
            let k = 1 + rng.below(20);
            for _ in 0..k {
                let f = m.faces[rng.below(nf)];
                m.faces.push(f);
            }
            mk(kind, "face", format!("{k} faces appended again"), m.bytes())
        }
        Kind::SwapCorners => {
            let i = rng.below(nf);
            m.faces[i].swap(0, 1 + rng.below(2));
            mk(
                kind,
                "face",
                format!("face {i}'s corners swapped"),
                m.bytes(),
            )
        }
        Kind::ZeroAreaFace => {
            let i = rng.below(nf);
            let c = 1 + rng.below(2);
            m.faces[i][c] = m.faces[i][0];
            mk(
                kind,
                "face",
                format!("face {i}'s corner {c} set to its first"),
                m.bytes(),
            )
        }
        Kind::NonManifoldFace => {
            let (i, j) = (rng.below(nf), rng.below(nf));
            let f = [m.faces[i][0], m.faces[i][1], m.faces[j][2]];
            m.faces.push(f);
            let detail = format!("face {f:?} added on face {i}'s first edge");
            mk(kind, "face", detail, m.bytes())
        }
        _ => unreachable!("not a binary PLY kind: {kind:?}"),
    }
}
