//! Slightly wrong copies of a scanned limb's mesh file (issue 13's slice of the campaign).
//!
//! - A text mesh (ASCII STL, OBJ, PLY): half of the draws are the text mutations of
//!   `mutate.rs` ([`Syntax::Mesh`]), half a mistake only a mesh has: a face dropped (an OBJ `f`
//!   line, an STL `facet … endfacet` block, a PLY face row with the face count lowered to
//!   match: a hole), a face corner pointing past the last vertex (OBJ, PLY), `nan` written into
//!   a coordinate, or every coordinate scaled by 1000 or 0.001 (the file's units wrong); a face
//!   repeated, two corners of a face swapped (that face inside out), a face whose corners
//!   coincide (zero area: an index repeated, an STL vertex line copied), a face added on an
//!   existing edge (three faces on that edge: non-manifold), and in a PLY a header count that
//!   lies (`element vertex` / `element face` off by one, doubled, zero or huge).
//! - A binary STL (80-byte header, `u32` triangle count, then per facet a normal and three
//!   vertices as `f32` and a 2-byte attribute): a byte flipped (in a facet 7 times in 8, else in
//!   the header or count), the file cut short, the count raised above the facets present, a
//!   vertex coordinate set to NaN, ±∞ or a huge finite value, facets duplicated, every facet's
//!   vertex order reversed (normal negated: the file inside out), a facet collapsed to its first
//!   corner, or a run of facets deleted with the count lowered to match (a hole).
//!
//! Each draw is a pure function of its generator, as in `mutate.rs`.

use crate::mutate::{self, Kind, MeshText, Mutation, Rng, Syntax};
use std::ops::Range;

/// Bytes before the first binary STL facet, and per facet.
const HEADER: usize = 84;
const FACET: usize = 50;

/// What a binary STL coordinate is set to: NaN, the infinities, huge finite values and the
/// largest `f32`.
const BAD_F32: [f32; 7] = [
    f32::NAN,
    f32::INFINITY,
    f32::NEG_INFINITY,
    1e30,
    -1e30,
    1e15,
    f32::MAX,
];

/// The kinds a text mesh of `format` draws beside the text ones (no indices in an STL).
pub fn text_kinds(format: MeshText) -> Vec<Kind> {
    let mut k = vec![
        Kind::DropFace,
        Kind::NanCoordinate,
        Kind::ScaleAll,
        Kind::DuplicateFace,
        Kind::SwapCorners,
        Kind::ZeroAreaFace,
        Kind::NonManifoldFace,
    ];
    if format != MeshText::Stl {
        k.push(Kind::IndexOutOfRange);
    }
    if format == MeshText::Ply {
        k.push(Kind::CountLies);
    }
    k
}

/// The kinds a binary STL draws, each with its weight.
pub const BINARY_KINDS: [(Kind, usize); 8] = [
    (Kind::ByteFlip, 2),
    (Kind::Truncate, 1),
    (Kind::CountOverstated, 1),
    (Kind::NonFiniteFacet, 2),
    (Kind::DuplicateFacets, 1),
    (Kind::ReverseWinding, 1),
    (Kind::CollapseFacet, 1),
    (Kind::Hole, 2),
];

/// Where the vertices and faces of a text mesh are: line ranges (without the `\n`).
struct MeshLines {
    lines: Vec<Range<usize>>,
    /// Lines holding one vertex (`v x y z`, `vertex x y z`, a PLY vertex row).
    vertices: Vec<usize>,
    /// Faces, each as its run of lines (one line; an STL facet is seven).
    faces: Vec<Range<usize>>,
    /// PLY: the `element face N` line.
    face_count: Option<usize>,
    /// PLY: the `element vertex N` line.
    vertex_count: Option<usize>,
}

fn first_word(t: &str) -> &str {
    t.split_whitespace().next().unwrap_or("")
}

impl MeshLines {
    fn new(text: &str, format: MeshText) -> Self {
        let mut lines = Vec::new();
        let mut start = 0;
        for (i, b) in text.bytes().enumerate() {
            if b == b'\n' {
                lines.push(start..i);
                start = i + 1;
            }
        }
        if start < text.len() {
            lines.push(start..text.len());
        }
        let line = |i: usize| &text[lines[i].clone()];
        let (mut vertices, mut faces) = (Vec::new(), Vec::new());
        let (mut face_count, mut vertex_count) = (None, None);
        match format {
            MeshText::Obj => {
                for i in 0..lines.len() {
                    match first_word(line(i)) {
                        "v" => vertices.push(i),
                        "f" => faces.push(i..i + 1),
                        _ => {}
                    }
                }
            }
            MeshText::Stl => {
                let mut open = None;
                for i in 0..lines.len() {
                    match first_word(line(i)) {
                        "vertex" => vertices.push(i),
                        "facet" => open = Some(i),
                        "endfacet" => faces.extend(open.take().map(|s| s..i + 1)),
                        _ => {}
                    }
                }
            }
            MeshText::Ply => {
                let count = |key: &str| {
                    (0..lines.len()).find_map(|i| {
                        let w: Vec<&str> = line(i).split_whitespace().collect();
                        (w.len() == 3 && w[0] == "element" && w[1] == key)
                            .then(|| (i, w[2].parse::<usize>().unwrap_or(0)))
                    })
                };
                let body = (0..lines.len()).find(|&i| line(i).trim() == "end_header");
                if let (Some(end), Some((vl, nv)), Some((fl, nf))) =
                    (body, count("vertex"), count("face"))
                {
                    let v0 = end + 1;
                    vertices = (v0..(v0 + nv).min(lines.len())).collect();
                    let f0 = v0 + nv;
                    faces = (f0..(f0 + nf).min(lines.len())).map(|i| i..i + 1).collect();
                    face_count = Some(fl);
                    vertex_count = Some(vl);
                }
            }
        }
        MeshLines {
            lines,
            vertices,
            faces,
            face_count,
            vertex_count,
        }
    }

    /// The byte range of lines `run`, with the `\n` after the last.
    fn bytes_of(&self, run: &Range<usize>, len: usize) -> Range<usize> {
        let start = self.lines[run.start].start;
        let end = self.lines[run.end - 1].end;
        start..(end + 1).min(len)
    }
}

/// The vertices and faces a text mesh's mutations see (for the campaign's own tests).
pub fn counts(text: &str, format: MeshText) -> (usize, usize) {
    let m = MeshLines::new(text, format);
    (m.vertices.len(), m.faces.len())
}

/// The triangle count in a binary STL's header, and whether the file's length matches it.
pub fn binary_stl_shape(b: &[u8]) -> (usize, bool) {
    let n = stl_count(b);
    (n, b.len() == HEADER + FACET * n)
}

/// `text` with line `i` replaced by `new`.
fn with_line(text: &str, m: &MeshLines, i: usize, new: &str) -> Vec<u8> {
    let r = m.lines[i].clone();
    let mut out = Vec::with_capacity(text.len() + new.len());
    out.extend_from_slice(&text.as_bytes()[..r.start]);
    out.extend_from_slice(new.as_bytes());
    out.extend_from_slice(&text.as_bytes()[r.end..]);
    out
}

/// `line` with its whitespace-separated word `k` replaced by `new`.
fn with_word(line: &str, k: usize, new: &str) -> String {
    let mut w: Vec<&str> = line.split_whitespace().collect();
    if let Some(slot) = w.get_mut(k) {
        *slot = new;
    }
    let indent = &line[..line.len() - line.trim_start().len()];
    format!("{indent}{}", w.join(" "))
}

/// A mutation of a text mesh (module docs). Draws until the file changes.
pub fn mutate_text(base: &str, format: MeshText, rng: &mut Rng) -> Mutation {
    let m = MeshLines::new(base, format);
    let kinds = text_kinds(format);
    for _ in 0..64 {
        if rng.below(2) == 0 {
            return mutate::mutate(base, Syntax::Mesh(format), rng);
        }
        let kind = *rng.pick(&kinds);
        if let Some(out) = mesh_text_edit(base, format, &m, kind, rng) {
            if out.bytes != base.as_bytes() {
                return out;
            }
        }
    }
    panic!("no mesh mutation changes this file: has it no vertex or face?")
}

fn mesh_text_edit(
    text: &str,
    format: MeshText,
    m: &MeshLines,
    kind: Kind,
    rng: &mut Rng,
) -> Option<Mutation> {
    let line = |i: usize| &text[m.lines[i].clone()];
    let one = |i: usize, field: &str, new: String, bytes: Vec<u8>| Mutation {
        kind,
        line: i + 1,
        field: field.into(),
        detail: format!("`{}` → `{}`", mutate::shown(line(i)), mutate::shown(&new)),
        bytes,
    };
    match kind {
        Kind::DropFace => {
            let run = rng.pick(&m.faces).clone();
            let mut bytes = text.as_bytes().to_vec();
            let mut detail = format!("deleted `{}`", mutate::shown(line(run.start)));
            if let Some(fl) = m.face_count {
                // keep the PLY header true to the rows left
                let n = m.faces.len() - 1;
                bytes = with_line(text, m, fl, &format!("element face {n}"));
                detail += &format!(" and wrote `element face {n}`");
            }
            // the count line is above the body, so the face's bytes have not moved
            bytes.drain(m.bytes_of(&run, text.len()));
            Some(Mutation {
                kind,
                line: run.start + 1,
                field: "face".into(),
                detail,
                bytes,
            })
        }
        Kind::IndexOutOfRange => {
            let i = rng.pick(&m.faces).start;
            let nv = m.vertices.len() as i64;
            let words = line(i).split_whitespace().count();
            // word 0 is `f` (OBJ) or the corner count (PLY)
            let k = 1 + rng.below(words.saturating_sub(1).max(1));
            let bad = match format {
                MeshText::Obj => *rng.pick(&[nv + 1, 0, -(nv + 1), nv + 1000]),
                _ => *rng.pick(&[nv, -1, nv + 1000, i64::from(i32::MAX)]),
            };
            let new = with_word(line(i), k, &bad.to_string());
            let bytes = with_line(text, m, i, &new);
            Some(one(i, "face", new, bytes))
        }
        Kind::NanCoordinate => {
            let i = *rng.pick(&m.vertices);
            // the first coordinate is word 1 after a keyword (`v`, `vertex`), word 0 in PLY
            let k = rng.below(3) + usize::from(format != MeshText::Ply);
            let new = with_word(line(i), k, "nan");
            let bytes = with_line(text, m, i, &new);
            Some(one(i, "vertex", new, bytes))
        }
        Kind::ScaleAll => {
            let up = rng.below(2) == 0;
            let factor = if up { 1000.0 } else { 0.001 };
            Some(scale_all(text, format, m, factor))
        }
        Kind::DuplicateFace => {
            let run = rng.pick(&m.faces).clone();
            let copy = text[m.bytes_of(&run, text.len())].to_string();
            Some(insert_face(text, m, kind, run.end, &copy, "repeated"))
        }
        Kind::SwapCorners | Kind::ZeroAreaFace => Some(corner_edit(text, format, m, kind, rng)),
        Kind::NonManifoldFace => Some(non_manifold(text, format, m, rng)),
        Kind::CountLies => {
            let (i, n) = if rng.below(2) == 0 {
                (m.vertex_count?, m.vertices.len())
            } else {
                (m.face_count?, m.faces.len())
            };
            let lie = *rng.pick(&[n + 1, n - 1, 2 * n, 0, u32::MAX as usize, usize::MAX]);
            let new = with_word(line(i), 2, &lie.to_string());
            let bytes = with_line(text, m, i, &new);
            Some(one(i, "element", new, bytes))
        }
        _ => None,
    }
}

/// `face` (its text, ending in `\n`) inserted before line `at`; a PLY's face count raised to match.
fn insert_face(
    text: &str,
    m: &MeshLines,
    kind: Kind,
    at: usize,
    face: &str,
    what: &str,
) -> Mutation {
    let mut bytes = text.as_bytes().to_vec();
    let offset = m.lines.get(at).map_or(text.len(), |r| r.start);
    bytes.splice(offset..offset, face.bytes());
    let mut detail = format!(
        "{what} `{}`",
        mutate::shown(face.lines().next().unwrap_or(""))
    );
    if let Some(fl) = m.face_count {
        let n = m.faces.len() + 1;
        let new = format!("element face {n}");
        // the count line is above the body: the insertion has not moved it
        let r = m.lines[fl].clone();
        bytes.splice(r, new.bytes());
        detail += &format!(" and wrote `{new}`");
    }
    Mutation {
        kind,
        line: at + 1,
        field: "face".into(),
        detail,
        bytes,
    }
}

/// The corner lines (STL) or index words (OBJ, PLY) of face `run`: `(line, word)` per corner.
fn corners(text: &str, format: MeshText, m: &MeshLines, run: &Range<usize>) -> Vec<(usize, usize)> {
    match format {
        MeshText::Stl => (run.clone())
            .filter(|&i| first_word(&text[m.lines[i].clone()]) == "vertex")
            .map(|i| (i, 0))
            .collect(),
        MeshText::Obj | MeshText::Ply => {
            let n = text[m.lines[run.start].clone()].split_whitespace().count();
            (1..n).map(|w| (run.start, w)).collect()
        }
    }
}

/// Two corners of a face swapped, or one corner set to another's (zero area).
fn corner_edit(text: &str, format: MeshText, m: &MeshLines, kind: Kind, rng: &mut Rng) -> Mutation {
    let run = rng.pick(&m.faces).clone();
    let c = corners(text, format, m, &run);
    let a = rng.below(c.len());
    let b = (a + 1 + rng.below(c.len() - 1)) % c.len();
    let (bytes, detail) = if format == MeshText::Stl {
        let (la, lb) = (c[a].0, c[b].0);
        let (ta, tb) = (&text[m.lines[la].clone()], &text[m.lines[lb].clone()]);
        let mut out = String::with_capacity(text.len());
        for (i, r) in m.lines.iter().enumerate() {
            out.push_str(match i {
                _ if i == la && kind == Kind::SwapCorners => tb,
                _ if i == lb => ta,
                _ => &text[r.clone()],
            });
            if r.end < text.len() {
                out.push('\n');
            }
        }
        let verb = if kind == Kind::SwapCorners {
            "swapped"
        } else {
            "copied over"
        };
        let detail = format!(
            "facet at line {}: `{}` {verb} `{}`",
            run.start + 1,
            mutate::shown(ta),
            mutate::shown(tb)
        );
        (out.into_bytes(), detail)
    } else {
        let t = &text[m.lines[run.start].clone()];
        let w: Vec<&str> = t.split_whitespace().collect();
        let (wa, wb) = (w[c[a].1], w[c[b].1]);
        let mut new = with_word(t, c[b].1, wa);
        if kind == Kind::SwapCorners {
            new = with_word(&new, c[a].1, wb);
        }
        let detail = format!("`{}` → `{}`", mutate::shown(t), mutate::shown(&new));
        (with_line(text, m, run.start, &new), detail)
    };
    Mutation {
        kind,
        line: run.start + 1,
        field: "face".into(),
        detail,
        bytes,
    }
}

/// A face on an edge of face `i` and a corner of another face: that edge then has three faces.
fn non_manifold(text: &str, format: MeshText, m: &MeshLines, rng: &mut Rng) -> Mutation {
    let (i, j) = (rng.below(m.faces.len()), rng.below(m.faces.len()));
    let ci = corners(text, format, m, &m.faces[i]);
    let cj = corners(text, format, m, &m.faces[j]);
    let word = |(l, w): (usize, usize)| -> String {
        let t = &text[m.lines[l].clone()];
        match format {
            MeshText::Stl => t.trim().to_string(),
            _ => t.split_whitespace().nth(w).unwrap_or("1").to_string(),
        }
    };
    let (a, b, c) = (word(ci[0]), word(ci[1]), word(cj[2 % cj.len()]));
    let face = match format {
        MeshText::Stl => format!(
            "  facet normal 0 0 0\n    outer loop\n      {a}\n      {b}\n      {c}\n    endloop\n  endfacet\n"
        ),
        MeshText::Obj => format!("f {a} {b} {c}\n"),
        MeshText::Ply => format!("3 {a} {b} {c}\n"),
    };
    let at = m.faces.last().map_or(m.lines.len(), |r| r.end);
    insert_face(text, m, Kind::NonManifoldFace, at, &face, "added")
}

/// Every vertex coordinate × `factor`.
fn scale_all(text: &str, format: MeshText, m: &MeshLines, factor: f64) -> Mutation {
    let skip = usize::from(format != MeshText::Ply);
    let mut out = String::with_capacity(text.len() + text.len() / 4);
    let mut next = m.vertices.iter().peekable();
    for (i, r) in m.lines.iter().enumerate() {
        let t = &text[r.clone()];
        if next.peek() == Some(&&i) {
            next.next();
            let indent = &t[..t.len() - t.trim_start().len()];
            let words: Vec<String> = t
                .split_whitespace()
                .enumerate()
                .map(|(k, w)| match w.parse::<f64>() {
                    Ok(v) if (skip..skip + 3).contains(&k) => format!("{}", v * factor),
                    _ => w.to_string(),
                })
                .collect();
            out.push_str(indent);
            out.push_str(&words.join(" "));
        } else {
            out.push_str(t);
        }
        if r.end < text.len() {
            out.push('\n');
        }
    }
    Mutation {
        kind: Kind::ScaleAll,
        line: m.vertices.first().map_or(1, |i| i + 1),
        field: "vertex".into(),
        detail: format!("all {} vertices × {factor}", m.vertices.len()),
        bytes: out.into_bytes(),
    }
}

/// The triangle count a binary STL's header gives.
fn stl_count(b: &[u8]) -> usize {
    b.get(80..84)
        .and_then(|c| <[u8; 4]>::try_from(c).ok())
        .map_or(0, |c| u32::from_le_bytes(c) as usize)
}

fn set_count(b: &mut [u8], n: usize) {
    let n = u32::try_from(n).unwrap_or(u32::MAX);
    b[80..84].copy_from_slice(&n.to_le_bytes());
}

/// Facet `i`'s bytes.
fn facet(i: usize) -> Range<usize> {
    HEADER + FACET * i..HEADER + FACET * (i + 1)
}

/// What byte `at` of a binary STL is.
fn byte_field(at: usize) -> String {
    if at < 80 {
        return "header".into();
    }
    if at < HEADER {
        return "count".into();
    }
    let (f, o) = ((at - HEADER) / FACET, (at - HEADER) % FACET);
    let part = match o {
        0..=11 => "normal".to_string(),
        12..=47 => format!("vertex {}", (o - 12) / 12 + 1),
        _ => "attribute".to_string(),
    };
    format!("facet {} {part}", f + 1)
}

/// A mutation of a binary STL (module docs); `base` must be a well-formed one.
pub fn mutate_binary_stl(base: &[u8], rng: &mut Rng) -> Mutation {
    let n = stl_count(base);
    assert!(
        n > 0 && base.len() == HEADER + FACET * n,
        "the base is not a well-formed binary STL"
    );
    let total: usize = BINARY_KINDS.iter().map(|(_, w)| w).sum();
    for _ in 0..64 {
        let mut roll = rng.below(total);
        let mut kind = Kind::ByteFlip;
        for (k, w) in BINARY_KINDS {
            if roll < w {
                kind = k;
                break;
            }
            roll -= w;
        }
        let m = binary_edit(base, n, kind, rng);
        if m.bytes != base {
            return m;
        }
    }
    panic!("no mutation changes this STL")
}

fn binary_edit(base: &[u8], n: usize, kind: Kind, rng: &mut Rng) -> Mutation {
    let mut b = base.to_vec();
    let mk = |field: String, detail: String, bytes: Vec<u8>| Mutation {
        kind,
        line: 0,
        field,
        detail,
        bytes,
    };
    let f32_at = |b: &[u8], at: usize| f32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]);
    match kind {
        Kind::ByteFlip => {
            let at = if rng.below(8) == 0 {
                rng.below(HEADER)
            } else {
                HEADER + rng.below(FACET * n)
            };
            let mask = 1 + rng.below(255) as u8;
            b[at] ^= mask;
            let detail = format!("byte {at} ({}) xor {mask:#04x}", byte_field(at));
            mk(byte_field(at), detail, b)
        }
        Kind::Truncate => {
            let at = rng.below(base.len());
            b.truncate(at);
            let detail = format!("cut at byte {at} of {} ({})", base.len(), byte_field(at));
            mk("cut".into(), detail, b)
        }
        Kind::CountOverstated => {
            let more = *rng.pick(&[1, 2, 100, n, u32::MAX as usize - n]);
            set_count(&mut b, n + more);
            let detail = format!("the header says {} triangles; {n} are present", n + more);
            mk("count".into(), detail, b)
        }
        Kind::NonFiniteFacet => {
            let (i, corner, axis) = (rng.below(n), rng.below(3), rng.below(3));
            let at = facet(i).start + 12 + 12 * corner + 4 * axis;
            let v = *rng.pick(&BAD_F32);
            let old = f32_at(&b, at);
            b[at..at + 4].copy_from_slice(&v.to_le_bytes());
            let detail = format!(
                "facet {} vertex {} coordinate {}: {old} → {v}",
                i + 1,
                corner + 1,
                ["x", "y", "z"][axis]
            );
            mk("vertex".into(), detail, b)
        }
        Kind::DuplicateFacets => {
            let k = 1 + rng.below(50);
            for _ in 0..k {
                let i = rng.below(n);
                b.extend_from_within(facet(i));
            }
            set_count(&mut b, n + k);
            mk("facets".into(), format!("{k} facets appended again"), b)
        }
        Kind::ReverseWinding => {
            for i in 0..n {
                let f = facet(i).start;
                for axis in 0..3 {
                    let at = f + 4 * axis;
                    let flipped = -f32_at(&b, at);
                    b[at..at + 4].copy_from_slice(&flipped.to_le_bytes());
                }
                // vertices 2 and 3 swap places
                let (v2, v3) = (f + 24, f + 36);
                let tmp: Vec<u8> = b[v2..v2 + 12].to_vec();
                b.copy_within(v3..v3 + 12, v2);
                b[v3..v3 + 12].copy_from_slice(&tmp);
            }
            mk(
                "facets".into(),
                format!("all {n} facets wound the other way, normals negated"),
                b,
            )
        }
        Kind::CollapseFacet => {
            let i = rng.below(n);
            let v1 = facet(i).start + 12;
            let first: Vec<u8> = b[v1..v1 + 12].to_vec();
            b[v1 + 12..v1 + 24].copy_from_slice(&first);
            b[v1 + 24..v1 + 36].copy_from_slice(&first);
            let detail = format!("facet {}'s corners all at its first", i + 1);
            mk("vertex".into(), detail, b)
        }
        Kind::Hole => {
            let len = (1 + rng.below(n / 20)).min(n - 1);
            let from = rng.below(n - len);
            b.drain(facet(from).start..facet(from + len - 1).end);
            set_count(&mut b, n - len);
            let detail = format!("facets {} to {} deleted", from + 1, from + len);
            mk("facets".into(), detail, b)
        }
        _ => unreachable!("not a binary STL kind: {kind:?}"),
    }
}
