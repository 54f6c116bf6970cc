//! The three readers: bytes or text the caller read → a [`ScanMesh`] in metres.

use std::borrow::Cow;
use std::io::Cursor;

use super::{LengthUnit, MeshFormat, ScanMesh, MAX_SCAN_TRIANGLES};
use crate::math::Vec3;
use crate::GeometryError;

/// Bytes in a binary STL header (80) plus its triangle count (4).
const STL_HEADER_BYTES: u64 = 84;
/// Bytes per binary STL triangle: normal and three vertices as `f32`, and a 2-byte attribute.
const STL_TRIANGLE_BYTES: u64 = 50;

/// Read an STL mesh, binary or ASCII, with coordinates in `units`.
///
/// A file is binary when its length is exactly what its triangle count says (`84 + 50 n`
/// bytes) — many binary files start with `solid` too — and ASCII when it starts with `solid`
/// otherwise. `stl_io` gives no line numbers, so an ASCII error names the facet.
pub fn read_stl(bytes: &[u8], units: LengthUnit) -> Result<ScanMesh, GeometryError> {
    let parse = |message: String| GeometryError::MeshParse {
        format: MeshFormat::Stl,
        line: None,
        message,
    };
    let binary_count = binary_stl_count(bytes);
    let ascii = binary_count.is_none() && bytes.starts_with(b"solid");
    let input: Cow<[u8]> = if ascii {
        ascii_with_name(bytes)
    } else {
        let count = binary_count.ok_or_else(|| parse(binary_size_message(bytes)))?;
        if count > MAX_SCAN_TRIANGLES as u64 {
            return Err(GeometryError::MeshTooLarge {
                triangles: usize::try_from(count).unwrap_or(usize::MAX),
                max: MAX_SCAN_TRIANGLES,
            });
        }
        if bytes.starts_with(b"solid") {
            // stl_io probes for ASCII by the header's first word: blank it for a binary file
            let mut owned = bytes.to_vec();
            owned.iter_mut().take(5).for_each(|b| *b = b' ');
            Cow::Owned(owned)
        } else {
            Cow::Borrowed(bytes)
        }
    };
    let mut cursor = Cursor::new(input.as_ref());
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| parse(e.to_string()))?;
    let mut soup = Soup::new(MeshFormat::Stl, units);
    for (facet, triangle) in reader.enumerate() {
        let triangle = triangle.map_err(|e| parse(format!("facet {}: {e}", facet + 1)))?;
        let corners = triangle.vertices.map(|v| v.0.map(f64::from));
        soup.push_triangle_soup(corners)?;
    }
    soup.finish()
}

/// The triangle count of a binary STL whose length matches it exactly (`84 + 50 n` bytes).
fn binary_stl_count(bytes: &[u8]) -> Option<u64> {
    let count_bytes: [u8; 4] = bytes.get(80..84)?.try_into().ok()?;
    let count = u64::from(u32::from_le_bytes(count_bytes));
    let expected = STL_HEADER_BYTES + STL_TRIANGLE_BYTES * count;
    (bytes.len() as u64 == expected).then_some(count)
}

/// Why a file that is not ASCII is not a binary STL either.
fn binary_size_message(bytes: &[u8]) -> String {
    match bytes.get(80..84).and_then(|b| <[u8; 4]>::try_from(b).ok()) {
        None => format!(
            "{} bytes is too short for a binary STL (84 at least) and it does not start with `solid`",
            bytes.len()
        ),
        Some(count) => {
            let count = u32::from_le_bytes(count);
            format!(
                "the binary header says {count} triangles ({} bytes) but the file has {} bytes: it is truncated or not an STL",
                STL_HEADER_BYTES + STL_TRIANGLE_BYTES * u64::from(count),
                bytes.len()
            )
        }
    }
}

/// `stl_io` wants `solid <name>`: give a nameless `solid` line a name.
fn ascii_with_name(bytes: &[u8]) -> Cow<'_, [u8]> {
    match bytes.get(5) {
        Some(b' ') => Cow::Borrowed(bytes),
        _ => {
            let mut owned = b"solid scan".to_vec();
            owned.extend_from_slice(bytes.get(5..).unwrap_or_default());
            Cow::Owned(owned)
        }
    }
}

/// Read a Wavefront OBJ mesh with coordinates in `units`. Only positions (`v`), faces (`f`)
/// and object or group names are read: texture coordinates, normals, materials, points and
/// lines are blanked out first (a face corner `v/vt/vn` keeps its `v`), so line numbers stay.
pub fn read_obj(text: &str, units: LengthUnit) -> Result<ScanMesh, GeometryError> {
    let filtered = obj_positions_and_faces(text);
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..tobj::LoadOptions::default()
    };
    let mut reader = std::io::BufReader::new(filtered.as_bytes());
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| GeometryError::MeshParse {
        format: MeshFormat::Obj,
        line: obj_error_line(text, e),
        message: e.to_string(),
    })?;
    let mut soup = Soup::new(MeshFormat::Obj, units);
    for model in &models {
        let base = soup.vertices.len();
        for p in model.mesh.positions.chunks_exact(3) {
            soup.push_vertex([p[0], p[1], p[2]].map(f64::from))?;
        }
        for t in model.mesh.indices.chunks_exact(3) {
            let corner = |k: usize| i64::from(t[k]) + base as i64;
            soup.push_face(&[corner(0), corner(1), corner(2)])?;
        }
    }
    soup.finish()
}

/// The OBJ text with only `v`, `f`, `o` and `g` lines kept (others blank) and each face corner
/// cut to its position index.
fn obj_positions_and_faces(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v" | "o" | "g") => out.push_str(line),
            Some("f") => {
                out.push('f');
                for corner in words {
                    out.push(' ');
                    out.push_str(corner.split('/').next().unwrap_or_default());
                }
            }
            _ => {}
        }
        out.push('\n');
    }
    out
}

/// The line (1-based) of an OBJ error, found again by the rule `tobj` applied (it gives none):
/// a `v` line without three numbers, an `f` corner that is not an integer, or one naming a
/// vertex the file lacks (relative indices count the `v` lines before). `None` for other errors.
fn obj_error_line(text: &str, error: tobj::LoadError) -> Option<usize> {
    let is_vertex = |line: &str| line.split_whitespace().next() == Some("v");
    let total = text.lines().filter(|l| is_vertex(l)).count() as i64;
    let mut seen = 0i64;
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let corner = |w: &str| w.split('/').next().unwrap_or_default().to_owned();
        let bad = match (words.next(), error) {
            (Some("v"), tobj::LoadError::PositionParseError) => {
                words.take(3).filter(|w| w.parse::<f32>().is_ok()).count() < 3
            }
            (Some("f"), tobj::LoadError::FaceParseError) => {
                words.any(|w| corner(w).parse::<isize>().is_err())
            }
            (Some("f"), tobj::LoadError::FaceVertexOutOfBounds) => words
                .filter_map(|w| corner(w).parse::<i64>().ok())
                .map(|i| if i < 0 { seen + i } else { i - 1 })
                .any(|i| !(0..total).contains(&i)),
            _ => false,
        };
        if bad {
            return Some(number + 1);
        }
        if is_vertex(line) {
            seen += 1;
        }
    }
    None
}

/// Read a PLY mesh (ASCII or binary) with coordinates in `units`: the `vertex` element's `x`,
/// `y`, `z` and the `face` element's `vertex_indices` (or `vertex_index`) lists.
pub fn read_ply(bytes: &[u8], units: LengthUnit) -> Result<ScanMesh, GeometryError> {
    use ply_rs_bw::ply::{DefaultElement, Property};
    let parse = |message: String| GeometryError::MeshParse {
        format: MeshFormat::Ply,
        line: None,
        message,
    };
    let parser = ply_rs_bw::parser::Parser::<DefaultElement>::new();
    let ply = parser
        .read_ply(&mut Cursor::new(bytes))
        .map_err(|e| ply_error(&e.to_string()))?;
    let empty = Vec::new();
    let vertices = ply.payload.get("vertex").unwrap_or(&empty);
    let faces = ply.payload.get("face").unwrap_or(&empty);
    let mut soup = Soup::new(MeshFormat::Ply, units);
    for (index, vertex) in vertices.iter().enumerate() {
        let coordinate = |name: &str| {
            vertex
                .get(name)
                .and_then(scalar)
                .ok_or_else(|| parse(format!("vertex {index} has no number `{name}`")))
        };
        soup.push_vertex([coordinate("x")?, coordinate("y")?, coordinate("z")?])?;
    }
    for (index, face) in faces.iter().enumerate() {
        let list = face
            .get("vertex_indices")
            .or_else(|| face.get("vertex_index"))
            .and_then(list)
            .ok_or_else(|| parse(format!("face {index} has no list `vertex_indices`")))?;
        soup.push_face(&list)?;
    }
    return soup.finish();

    /// A scalar property as `f64`.
    fn scalar(p: &Property) -> Option<f64> {
        Some(match *p {
            Property::Char(x) => x.into(),
            Property::UChar(x) => x.into(),
            Property::Short(x) => x.into(),
            Property::UShort(x) => x.into(),
            Property::Int(x) => x.into(),
            Property::UInt(x) => x.into(),
            Property::Float(x) => x.into(),
            Property::Double(x) => x,
            _ => return None,
        })
    }

    /// An integer list property as `i64`s.
    fn list(p: &Property) -> Option<Vec<i64>> {
        fn all<T: Copy + Into<i64>>(v: &[T]) -> Vec<i64> {
            v.iter().map(|&x| x.into()).collect()
        }
        Some(match p {
            Property::ListChar(v) => all(v),
            Property::ListUChar(v) => all(v),
            Property::ListShort(v) => all(v),
            Property::ListUShort(v) => all(v),
            Property::ListInt(v) => all(v),
            Property::ListUInt(v) => all(v),
            _ => return None,
        })
    }
}

/// A PLY parse error: `ply-rs-bw` writes `Line N: what` over several lines; the line number
/// goes to its field and the rest onto one line.
fn ply_error(text: &str) -> GeometryError {
    let (line, rest) = text
        .strip_prefix("Line ")
        .and_then(|t| t.split_once(':'))
        .and_then(|(n, rest)| Some((n.trim().parse::<usize>().ok()?, rest)))
        .map_or((None, text), |(n, rest)| (Some(n), rest));
    let message: Vec<&str> = rest
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    GeometryError::MeshParse {
        format: MeshFormat::Ply,
        line,
        message: message.join(" "),
    }
}

/// A triangle soup being built: vertices scaled to metres and checked, faces checked and fanned.
struct Soup {
    format: MeshFormat,
    metres_per_unit: f64,
    vertices: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    faces: usize,
}

impl Soup {
    fn new(format: MeshFormat, units: LengthUnit) -> Self {
        Soup {
            format,
            metres_per_unit: units.metres(),
            vertices: Vec::new(),
            triangles: Vec::new(),
            faces: 0,
        }
    }

    /// Add a vertex (file units), rejecting a non-finite coordinate.
    fn push_vertex(&mut self, p: [f64; 3]) -> Result<(), GeometryError> {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(GeometryError::MeshNotFinite {
                format: self.format,
                vertex: self.vertices.len(),
            });
        }
        if self.vertices.len() >= 3 * MAX_SCAN_TRIANGLES {
            return Err(self.too_large());
        }
        self.vertices.push(Vec3::from(p) * self.metres_per_unit);
        Ok(())
    }

    /// Add a triangle given by its corners (an STL facet): three new vertices.
    fn push_triangle_soup(&mut self, corners: [[f64; 3]; 3]) -> Result<(), GeometryError> {
        let base = self.vertices.len() as i64;
        for c in corners {
            self.push_vertex(c)?;
        }
        self.push_face(&[base, base + 1, base + 2])
    }

    /// Add a polygon by vertex indices, split into the fan `(p₀, pᵢ, pᵢ₊₁)`. Fewer than three
    /// corners add nothing (a point or a line is not a surface).
    fn push_face(&mut self, corners: &[i64]) -> Result<(), GeometryError> {
        let face = self.faces;
        self.faces += 1;
        let n = self.vertices.len();
        let index = |i: i64| {
            u32::try_from(i).ok().filter(|&k| (k as usize) < n).ok_or(
                GeometryError::MeshIndexOutOfRange {
                    format: self.format,
                    face,
                    index: i,
                    vertices: n,
                },
            )
        };
        let Some((&first, rest)) = corners.split_first() else {
            return Ok(());
        };
        let p0 = index(first)?;
        let rest: Vec<u32> = rest.iter().map(|&i| index(i)).collect::<Result<_, _>>()?;
        for pair in rest.windows(2) {
            if self.triangles.len() >= MAX_SCAN_TRIANGLES {
                return Err(self.too_large());
            }
            self.triangles.push([p0, pair[0], pair[1]]);
        }
        Ok(())
    }

    fn too_large(&self) -> GeometryError {
        GeometryError::MeshTooLarge {
            triangles: self.triangles.len().max(self.vertices.len() / 3),
            max: MAX_SCAN_TRIANGLES,
        }
    }

    /// The finished mesh, or an error when it has no triangle.
    fn finish(self) -> Result<ScanMesh, GeometryError> {
        if self.triangles.is_empty() {
            return Err(GeometryError::MeshEmpty {
                format: self.format,
                why: "the file holds no triangle",
            });
        }
        Ok(ScanMesh {
            vertices: self.vertices,
            triangles: self.triangles,
        })
    }
}
