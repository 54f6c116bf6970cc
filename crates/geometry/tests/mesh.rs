//! Scanned meshes: the shipped OpenLimbTT mean limb against the numbers measured independently
//! in its README, one synthetic mesh per defect, the three formats against each other, and a
//! fuzz of truncated and mutated files (no panic: only `Ok` or a `GeometryError`).

mod common;
use common::octahedron;
use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::{self, LengthUnit, MeshFormat, PreparedScan, ScanMesh};
use cuff_geometry::GeometryError;
use proptest::prelude::*;

/// The shipped scan, read from the repository.
fn openlimb_bytes() -> Vec<u8> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl"
    );
    std::fs::read(path).expect("the shipped OpenLimbTT mean limb")
}

/// Millimetres per metre, for readable assertions.
const MM: f64 = 1e3;

#[test]
fn openlimb_mean_limb_has_five_bodies_and_an_open_skin() {
    let t0 = std::time::Instant::now();
    let raw = mesh::read_stl(&openlimb_bytes(), LengthUnit::Mm).expect("reads");
    raw.check_limb_size(LengthUnit::Mm).expect("a limb in mm");
    let scan = mesh::prepare(&raw, MeshFormat::Stl).expect("prepares");
    eprintln!("OpenLimb read + prepare: {:?}", t0.elapsed());
    // the numbers of designs/scans/openlimb-tt-2025-04/README.md, measured independently
    assert_eq!(scan.report.input_triangles, 38_910);
    assert_eq!(scan.report.duplicates, 0);
    assert_eq!(scan.report.degenerates, 0);
    let counts: Vec<usize> = scan.bodies.iter().map(|b| b.triangles.len()).collect();
    assert_eq!(counts, [19_161, 7_693, 7_362, 2_448, 2_246]);
    let skin = scan.skin().expect("a skin");
    let (lo, hi) = scan.mesh.bounds_m().expect("vertices");
    // the README's extents are the file's, and the skin's: the bones lie inside it
    for extent in [skin.extent_m(), hi - lo] {
        let mm = extent * MM;
        for (got, want) in mm.iter().zip([127.6, 135.0, 257.1]) {
            assert!((got - want).abs() <= 0.1, "extent {mm:?} mm");
        }
    }
    // open at its proximal cut: one large closed loop, near the top
    assert_eq!(skin.boundaries.len(), 1, "{:?}", skin.boundaries);
    let cut = &skin.boundaries[0];
    assert!(cut.closed && cut.length_m > 0.3, "{cut:?}");
    assert!(cut.centre_m.z * MM > 0.0, "the cut is proximal: {cut:?}");
    assert_eq!(skin.flipped, 0);
    assert_eq!(
        scan.bodies[1].boundaries.len(),
        1,
        "the femur is open at its cut"
    );
    for bone in &scan.bodies[2..] {
        assert!(
            bone.boundaries.is_empty(),
            "tibia, fibula, patella are closed"
        );
    }
    assert!(scan.bodies.iter().all(|b| b.non_manifold_edges == 0));
}

// ---------------------------------------------------------------------------------------------
// synthetic meshes

/// The limb-sized test octahedron: 0.2 m across.
fn limb_octahedron() -> ScanMesh {
    octahedron(0.1, Vec3::new(0.01, -0.02, 0.03))
}

/// As an unwelded soup: three fresh vertices per triangle (as an STL has them).
fn soup(mesh: &ScanMesh) -> ScanMesh {
    let mut out = ScanMesh::default();
    for t in &mesh.triangles {
        let base = out.vertices.len() as u32;
        out.vertices.extend(t.map(|i| mesh.vertices[i as usize]));
        out.triangles.push([base, base + 1, base + 2]);
    }
    out
}

/// The signed volume `⅙ Σ a·(b × c)` of a prepared mesh (positive when wound outward).
fn volume(mesh: &ScanMesh) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            a.dot(&b.cross(&c)) / 6.0
        })
        .sum()
}

/// A prepared mesh as a sorted list of triangles by their corners rounded to 1 µm, each rotated
/// to start at its smallest corner (so the winding is kept): equal for equal surfaces whatever
/// the vertex and triangle order.
fn canonical(scan: &PreparedScan) -> Vec<[[i64; 3]; 3]> {
    let key = |p: Vec3| [p.x, p.y, p.z].map(|x| (x * 1e6).round() as i64);
    let mut tris: Vec<[[i64; 3]; 3]> = scan
        .mesh
        .triangles
        .iter()
        .map(|t| {
            let mut k = t.map(|i| key(scan.mesh.vertices[i as usize]));
            let first = (0..3).min_by_key(|&i| k[i]).unwrap_or(0);
            k.rotate_left(first);
            k
        })
        .collect();
    tris.sort_unstable();
    tris
}

fn prepared(mesh: &ScanMesh) -> PreparedScan {
    mesh::prepare(mesh, MeshFormat::Stl).expect("prepares")
}

#[test]
fn a_clean_soup_welds_to_one_closed_outward_body() {
    let scan = prepared(&soup(&limb_octahedron()));
    assert_eq!(scan.report.input_vertices, 24);
    assert_eq!(scan.report.welded_vertices, 6);
    assert_eq!(scan.bodies.len(), 1);
    let body = &scan.bodies[0];
    assert_eq!((body.flipped, body.boundaries.len()), (0, 0));
    let exact = 4.0 / 3.0 * 0.1_f64.powi(3);
    assert!(
        (volume(&scan.mesh) - exact).abs() <= 1e-12,
        "outward, full volume"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Copies of a corner within half the weld distance of it weld into one vertex wherever they
    /// fall against the welding cubes; copies three weld distances apart stay apart.
    #[test]
    fn copies_closer_than_the_weld_distance_weld(
        shift in proptest::array::uniform3(-1.0f64..1.0),
        offsets in proptest::collection::vec(proptest::array::uniform3(-1.0f64..1.0), 24),
    ) {
        use cuff_geometry::math::WELD_M;
        let mut mesh = limb_octahedron();
        // move the mesh by a fraction of a welding cube so corners sit anywhere in theirs
        mesh.vertices.iter_mut().for_each(|p| *p += Vec3::from(shift) * WELD_M);
        let jitter = |scale: f64| {
            let mut s = soup(&mesh);
            for (p, o) in s.vertices.iter_mut().zip(&offsets) {
                // |o| ≤ √3 in the unit cube: scale keeps every copy within scale·√3·WELD_M
                *p += Vec3::from(*o) * (scale * WELD_M);
            }
            mesh::prepare(&s, MeshFormat::Stl).expect("prepares")
        };
        prop_assert_eq!(jitter(0.25).report.welded_vertices, 6);
        let far = {
            let mut s = soup(&mesh);
            for (k, p) in s.vertices.iter_mut().enumerate() {
                *p += Vec3::new(3.0 * WELD_M * k as f64, 0.0, 0.0);
            }
            mesh::prepare(&s, MeshFormat::Stl).expect("prepares")
        };
        prop_assert_eq!(far.report.welded_vertices, 24);
    }
}

#[test]
fn a_flipped_triangle_is_turned_back_and_reported() {
    let mut mesh = soup(&limb_octahedron());
    mesh.triangles[3].swap(0, 1);
    let scan = prepared(&mesh);
    assert_eq!(scan.bodies[0].flipped, 1);
    assert_eq!(canonical(&scan), canonical(&prepared(&limb_octahedron())));
}

#[test]
fn inward_normals_are_all_turned_outward() {
    let mut mesh = limb_octahedron();
    mesh.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    let scan = prepared(&mesh);
    assert_eq!(scan.bodies[0].flipped, 8);
    assert!(volume(&scan.mesh) > 0.0);
}

#[test]
fn duplicate_triangles_in_either_winding_are_dropped_and_counted() {
    let mut mesh = limb_octahedron();
    let (same, reversed) = (
        mesh.triangles[0],
        [
            mesh.triangles[5][0],
            mesh.triangles[5][2],
            mesh.triangles[5][1],
        ],
    );
    mesh.triangles.extend([same, reversed]);
    let scan = prepared(&soup(&mesh));
    assert_eq!(scan.report.duplicates, 2);
    assert_eq!(scan.mesh.triangles.len(), 8);
    assert_eq!(canonical(&scan), canonical(&prepared(&limb_octahedron())));
}

#[test]
fn degenerate_triangles_are_dropped_and_counted() {
    let mut mesh = limb_octahedron();
    // a repeated vertex, and a sliver through the midpoint of edge 0–2 (zero area)
    mesh.vertices
        .push((mesh.vertices[0] + mesh.vertices[2]) / 2.0);
    mesh.triangles.extend([[0, 0, 4], [0, 6, 2]]);
    let scan = prepared(&mesh);
    assert_eq!(scan.report.degenerates, 2);
    assert_eq!(scan.bodies.len(), 1);
    assert!(scan.bodies[0].boundaries.is_empty());
}

#[test]
fn a_hole_is_found_with_its_size_and_centre() {
    let mut mesh = limb_octahedron();
    let removed = mesh.triangles.remove(6);
    let scan = prepared(&soup(&mesh));
    let body = &scan.bodies[0];
    assert_eq!(body.boundaries.len(), 1);
    let hole = &body.boundaries[0];
    let [a, b, c] = removed.map(|i| mesh.vertices[i as usize]);
    let perimeter = (b - a).norm() + (c - b).norm() + (a - c).norm();
    assert_eq!(hole.edges, 3);
    assert!(hole.closed);
    assert!((hole.length_m - perimeter).abs() <= 1e-12);
    // equal edges: the length-weighted mean of the midpoints is the centroid
    assert!((hole.centre_m - (a + b + c) / 3.0).norm() <= 1e-12);
    assert_eq!(body.flipped, 0, "an open body keeps its outward winding");
}

#[test]
fn bodies_are_sorted_largest_first_with_their_extents() {
    let big = limb_octahedron();
    let mut small = octahedron(0.01, Vec3::new(0.5, 0.0, 0.0));
    // a second, smaller octahedron beside the first, one triangle short (7), given first
    small.triangles.pop();
    let mut mesh = ScanMesh::default();
    for part in [&small, &big] {
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(&part.vertices);
        mesh.triangles
            .extend(part.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    let scan = prepared(&soup(&mesh));
    assert_eq!(scan.bodies.len(), 2);
    assert_eq!(scan.bodies[1].triangles.len(), 7);
    assert_eq!(scan.bodies[0].triangles.len(), 8);
    assert!((scan.bodies[0].extent_m() - Vec3::repeat(0.2)).norm() <= 1e-12);
    let extent = scan.bodies[1].extent_m();
    assert!((extent - Vec3::repeat(0.02)).norm() <= 1e-12, "{extent:?}");
}

#[test]
fn a_mesh_in_metres_read_as_millimetres_says_set_units_m() {
    let in_metres = stl_binary(&limb_octahedron(), 1.0);
    let raw = mesh::read_stl(&in_metres, LengthUnit::Mm).expect("reads");
    let err = raw
        .check_limb_size(LengthUnit::Mm)
        .expect_err("0.2 mm is no limb");
    match &err {
        GeometryError::MeshUnits { fits, extent_m, .. } => {
            assert_eq!(fits, &[LengthUnit::M]);
            assert!(*extent_m < 2e-3);
        }
        other => panic!("wrong error: {other}"),
    }
    assert!(err.to_string().contains("set `units: M`"), "{err}");
    // inches read as millimetres: 0.2 m is 7.87 in
    let in_inches = stl_binary(&limb_octahedron(), 1.0 / 0.0254);
    let raw = mesh::read_stl(&in_inches, LengthUnit::Mm).expect("reads");
    let err = raw
        .check_limb_size(LengthUnit::Mm)
        .expect_err("7.9 mm is no limb");
    assert!(err.to_string().contains("`units: In`"), "{err}");
    // and right units pass
    let raw = mesh::read_stl(&in_metres, LengthUnit::M).expect("reads");
    raw.check_limb_size(LengthUnit::M).expect("0.2 m is a limb");
}

// ---------------------------------------------------------------------------------------------
// the three formats

/// Binary STL of a mesh, coordinates multiplied by `scale` (file units per metre).
fn stl_binary(mesh: &ScanMesh, scale: f64) -> Vec<u8> {
    let tris: Vec<stl_io::Triangle> = mesh
        .triangles
        .iter()
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0; 3]),
            vertices: t.map(|i| {
                let p = mesh.vertices[i as usize] * scale;
                stl_io::Vertex::new([p.x as f32, p.y as f32, p.z as f32])
            }),
        })
        .collect();
    let mut bytes = Vec::new();
    stl_io::write_stl(&mut bytes, tris.iter()).expect("writes");
    bytes
}

/// ASCII STL in mm.
fn stl_ascii(mesh: &ScanMesh) -> String {
    let mut s = String::from("solid test\n");
    for t in &mesh.triangles {
        s.push_str("facet normal 0 0 0\nouter loop\n");
        for i in t {
            let p = mesh.vertices[*i as usize] * MM;
            s.push_str(&format!("vertex {} {} {}\n", p.x, p.y, p.z));
        }
        s.push_str("endloop\nendfacet\n");
    }
    s + "endsolid test\n"
}

/// OBJ in mm, with texture/normal indices, a material library and a comment to be skipped.
fn obj(mesh: &ScanMesh) -> String {
    let mut s = String::from("# test\nmtllib none.mtl\no limb\nvt 0 0\nvn 0 0 1\n");
    for p in &mesh.vertices {
        let p = p * MM;
        s.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    for t in &mesh.triangles {
        s.push_str(&format!(
            "f {}/1/1 {}/1/1 {}/1/1\n",
            t[0] + 1,
            t[1] + 1,
            t[2] + 1
        ));
    }
    s
}

/// ASCII PLY in mm.
fn ply_ascii(mesh: &ScanMesh) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        mesh.vertices.len(),
        mesh.triangles.len()
    );
    for p in &mesh.vertices {
        let p = p * MM;
        s.push_str(&format!("{} {} {}\n", p.x, p.y, p.z));
    }
    for t in &mesh.triangles {
        s.push_str(&format!("3 {} {} {}\n", t[0], t[1], t[2]));
    }
    s
}

/// Binary little-endian PLY in mm, double coordinates, one quad face (fanned by the reader).
fn ply_binary_quad() -> Vec<u8> {
    let mut b = b"ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n".to_vec();
    for p in [
        [0.0, 0.0, 0.0],
        [100.0, 0.0, 0.0],
        [100.0, 100.0, 0.0],
        [0.0, 100.0, 0.0],
    ] {
        p.iter().for_each(|x: &f64| b.extend(x.to_le_bytes()));
    }
    b.push(4);
    (0u32..4).for_each(|i| b.extend(i.to_le_bytes()));
    b
}

#[test]
fn the_same_mesh_as_stl_obj_and_ply_prepares_to_the_same_welded_mesh() {
    let mesh = limb_octahedron();
    let reads = [
        (
            MeshFormat::Stl,
            mesh::read_stl(&stl_binary(&mesh, MM), LengthUnit::Mm),
        ),
        (
            MeshFormat::Stl,
            mesh::read_stl(stl_ascii(&mesh).as_bytes(), LengthUnit::Mm),
        ),
        (MeshFormat::Obj, mesh::read_obj(&obj(&mesh), LengthUnit::Mm)),
        (
            MeshFormat::Ply,
            mesh::read_ply(ply_ascii(&mesh).as_bytes(), LengthUnit::Mm),
        ),
    ];
    let want = canonical(&prepared(&mesh));
    for (format, read) in reads {
        let raw = read.unwrap_or_else(|e| panic!("{format}: {e}"));
        raw.check_limb_size(LengthUnit::Mm).expect("a limb's size");
        let scan = mesh::prepare(&raw, format).expect("prepares");
        assert_eq!(scan.mesh.vertices.len(), 6, "{format}");
        assert_eq!(canonical(&scan), want, "{format}");
    }
}

#[test]
fn a_binary_stl_whose_header_starts_with_solid_reads_as_binary() {
    let mut bytes = stl_binary(&limb_octahedron(), MM);
    bytes[..11].copy_from_slice(b"solid scan ");
    let raw = mesh::read_stl(&bytes, LengthUnit::Mm).expect("binary");
    assert_eq!(raw.triangles.len(), 8);
    // and an ASCII file whose `solid` line has no name
    let nameless = stl_ascii(&limb_octahedron()).replacen("solid test", "solid", 1);
    let raw = mesh::read_stl(nameless.as_bytes(), LengthUnit::Mm).expect("ASCII");
    assert_eq!(raw.triangles.len(), 8);
}

#[test]
fn obj_polygons_are_fanned_and_objects_keep_their_own_vertices() {
    let quad = mesh::read_obj(
        "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nf 1 2 3 4\n",
        LengthUnit::Mm,
    )
    .expect("reads");
    assert_eq!(quad.triangles.len(), 2);
    // two octahedra as two objects, the second with relative indices
    let one = limb_octahedron();
    let mut text = obj(&one);
    text.push_str("o second\n");
    for p in &one.vertices {
        let p = (p + Vec3::new(0.5, 0.0, 0.0)) * MM;
        text.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    for t in &one.triangles {
        let rel = t.map(|i| i as i64 - 6);
        text.push_str(&format!("f {} {} {}\n", rel[0], rel[1], rel[2]));
    }
    let raw = mesh::read_obj(&text, LengthUnit::Mm).expect("reads");
    let scan = mesh::prepare(&raw, MeshFormat::Obj).expect("prepares");
    let counts: Vec<usize> = scan.bodies.iter().map(|b| b.triangles.len()).collect();
    assert_eq!(counts, [8, 8]);
    assert!(scan
        .bodies
        .iter()
        .all(|b| b.boundaries.is_empty() && b.flipped == 0));
    assert!((scan.bodies[1].min_m.x - (0.5 + 0.01 - 0.1)).abs() <= 1e-9);
}

#[test]
fn a_ply_quad_is_split_into_two_triangles() {
    let raw = mesh::read_ply(&ply_binary_quad(), LengthUnit::Mm).expect("reads");
    assert_eq!(raw.triangles, [[0, 1, 2], [0, 2, 3]]);
    assert!((raw.vertices[2] - Vec3::new(0.1, 0.1, 0.0)).norm() <= 1e-15);
}

#[test]
fn parse_errors_name_the_format() {
    let cases: [(MeshFormat, Result<ScanMesh, GeometryError>); 4] = [
        (
            MeshFormat::Stl,
            mesh::read_stl(
                b"solid x\nfacet normal 0 0 0\nouter loop\nvertex 1 2\n",
                LengthUnit::Mm,
            ),
        ),
        (MeshFormat::Stl, mesh::read_stl(&[0u8; 90], LengthUnit::Mm)),
        (
            MeshFormat::Obj,
            mesh::read_obj("v 1 2 x\nf 1 2 3\n", LengthUnit::Mm),
        ),
        (
            MeshFormat::Ply,
            mesh::read_ply(
                b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\nabc\n",
                LengthUnit::Mm,
            ),
        ),
    ];
    for (want, result) in cases {
        match result {
            Err(GeometryError::MeshParse {
                format,
                ref message,
                ..
            }) => {
                assert_eq!(format, want);
                let text = result.as_ref().expect_err("an error").to_string();
                assert!(text.contains(&format!("{want} mesh")), "{text}");
                assert!(!message.is_empty());
            }
            other => panic!("{want}: expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn bad_values_and_indices_are_their_own_errors() {
    // binary STL with a NaN coordinate (stl_io's ASCII reader rejects one itself, as a parse error)
    let mut nan = limb_octahedron();
    nan.vertices[3].y = f64::NAN;
    // vertex 3 is first used by triangle 2 ([1, 3, 4]) as its second corner: soup vertex 7
    let first_use = 7;
    assert!(matches!(
        mesh::read_stl(&stl_binary(&nan, MM), LengthUnit::Mm),
        Err(GeometryError::MeshNotFinite { format: MeshFormat::Stl, vertex }) if vertex == first_use
    ));
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    assert!(matches!(
        mesh::read_ply(ply.as_bytes(), LengthUnit::Mm),
        Err(GeometryError::MeshIndexOutOfRange {
            format: MeshFormat::Ply,
            face: 0,
            index: 7,
            vertices: 3
        })
    ));
    assert!(matches!(
        mesh::read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", LengthUnit::Mm),
        Err(GeometryError::MeshParse {
            format: MeshFormat::Obj,
            ..
        })
    ));
    assert!(matches!(
        mesh::read_obj("# nothing\n", LengthUnit::Mm),
        Err(GeometryError::MeshEmpty {
            format: MeshFormat::Obj,
            ..
        })
    ));
    let flat = ScanMesh {
        vertices: vec![Vec3::zeros(), Vec3::x(), Vec3::x() * 2.0],
        triangles: vec![[0, 1, 2]],
    };
    assert!(matches!(
        mesh::prepare(&flat, MeshFormat::Obj),
        Err(GeometryError::MeshEmpty { .. })
    ));
}

// ---------------------------------------------------------------------------------------------
// fuzz: truncated and mutated files never panic

/// Read and prepare bytes as each format; any `Err` is fine, a panic is not.
fn read_everything(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    let reads = [
        (MeshFormat::Stl, mesh::read_stl(bytes, LengthUnit::Mm)),
        (MeshFormat::Obj, mesh::read_obj(&text, LengthUnit::Mm)),
        (MeshFormat::Ply, mesh::read_ply(bytes, LengthUnit::Mm)),
    ];
    for (format, read) in reads {
        if let Ok(raw) = read {
            let _ = raw.check_limb_size(LengthUnit::Mm);
            let _ = mesh::prepare(&raw, format);
        }
    }
}

fn samples() -> Vec<Vec<u8>> {
    let mut mesh = limb_octahedron();
    mesh.triangles.remove(2);
    vec![
        stl_binary(&mesh, MM),
        stl_ascii(&mesh).into_bytes(),
        obj(&mesh).into_bytes(),
        ply_ascii(&mesh).into_bytes(),
        ply_binary_quad(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn truncated_or_mutated_files_never_panic(
        which in 0usize..5,
        cut in 0.0f64..=1.0,
        edits in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 0..6),
    ) {
        let mut bytes = samples().swap_remove(which);
        for (at, byte) in edits {
            let i = ((bytes.len() as f64 * at) as usize).min(bytes.len().saturating_sub(1));
            if let Some(b) = bytes.get_mut(i) {
                *b = byte;
            }
        }
        bytes.truncate((bytes.len() as f64 * cut) as usize);
        read_everything(&bytes);
    }
}

#[test]
fn hostile_counts_and_indices_are_errors_not_panics_or_huge_allocations() {
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-9223372036854775807 2/9223372036854775807 3/0\nf 0 -1 99999999999999999999\n";
    assert!(mesh::read_obj(obj, LengthUnit::Mm).is_err());
    let ply = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 4000000000\nproperty list uint uint vertex_indices\nend_header\n";
    assert!(mesh::read_ply(ply.as_bytes(), LengthUnit::Mm).is_err());
    let mut stl = vec![0u8; 84 + 50];
    stl[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(matches!(
        mesh::read_stl(&stl, LengthUnit::Mm),
        Err(GeometryError::MeshParse {
            format: MeshFormat::Stl,
            ..
        })
    ));
    let face_list = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n";
    assert!(matches!(
        mesh::read_ply(face_list.as_bytes(), LengthUnit::Mm),
        Err(GeometryError::MeshIndexOutOfRange { index: -1, .. })
    ));
}
#[test]
fn obj_and_ply_errors_give_the_line() {
    let line_of = |r: Result<ScanMesh, GeometryError>| match r {
        Err(GeometryError::MeshParse { line, .. }) => line,
        other => panic!("expected a parse error, got {other:?}"),
    };
    let obj = |s: &str| line_of(mesh::read_obj(s, LengthUnit::Mm));
    assert_eq!(obj("# c\nv 0 0 0\nv 1 2 x\nf 1 2 3\n"), Some(3));
    assert_eq!(obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n"), Some(5));
    assert_eq!(obj("v 0 0 0\nf a b c\n"), Some(2));
    let ply = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\nabc\n";
    assert_eq!(
        line_of(mesh::read_ply(ply.as_bytes(), LengthUnit::Mm)),
        Some(6)
    );
    let err = mesh::read_ply(ply.as_bytes(), LengthUnit::Mm).expect_err("bad");
    assert!(
        err.to_string()
            .starts_with("cannot read the PLY mesh at line 6: "),
        "{err}"
    );
    assert!(!err.to_string().contains('\n'), "one line: {err}");
}

#[test]
#[ignore = "a measurement, not a test"]
fn measure_a_million_triangles() {
    // a torus of n × m quads as an unwelded soup
    let (n, m) = (1000usize, 500usize);
    let (big_r, small_r) = (0.15, 0.05);
    let p = |i: usize, j: usize| {
        let (u, v) = (
            std::f64::consts::TAU * (i % n) as f64 / n as f64,
            std::f64::consts::TAU * (j % m) as f64 / m as f64,
        );
        Vec3::new(
            (big_r + small_r * v.cos()) * u.cos(),
            (big_r + small_r * v.cos()) * u.sin(),
            small_r * v.sin(),
        )
    };
    let mut mesh = ScanMesh::default();
    for i in 0..n {
        for j in 0..m {
            for tri in [
                [p(i, j), p(i + 1, j), p(i + 1, j + 1)],
                [p(i, j), p(i + 1, j + 1), p(i, j + 1)],
            ] {
                let base = mesh.vertices.len() as u32;
                mesh.vertices.extend(tri);
                mesh.triangles.push([base, base + 1, base + 2]);
            }
        }
    }
    let bytes = stl_binary(&mesh, MM);
    let t0 = std::time::Instant::now();
    let raw = mesh::read_stl(&bytes, LengthUnit::Mm).expect("reads");
    let t1 = t0.elapsed();
    let scan = mesh::prepare(&raw, MeshFormat::Stl).expect("prepares");
    eprintln!(
        "{} triangles: read {:?}, read + prepare {:?}, {} bodies, {} boundaries",
        raw.triangles.len(),
        t1,
        t0.elapsed(),
        scan.bodies.len(),
        scan.bodies[0].boundaries.len()
    );
}
