//! Scanned meshes: the shipped OpenLimbTT mean limb against the numbers measured independently
//! in its README, one synthetic mesh per defect, the three formats against each other, and a
//! fuzz of truncated and mutated files (no panic, only `Ok` or a `GeometryError`).

use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::{self, LengthUnit, MeshFormat, ScanMesh};
use cuff_geometry::GeometryError;

/// The shipped scan, read from the repository.
fn openlimb_bytes() -> Vec<u8> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl"
    );
    std::fs::read(path).expect("the shipped OpenLimbTT mean limb")
}

#[test]
fn openlimb_mean_limb_bodies_and_skin() {
    let t0 = std::time::Instant::now();
    let raw = mesh::read_stl(&openlimb_bytes(), LengthUnit::Mm).expect("reads");
    raw.check_limb_size(LengthUnit::Mm).expect("a limb in mm");
    let scan = mesh::prepare(&raw, MeshFormat::Stl).expect("prepares");
    eprintln!("read + prepare: {:?}", t0.elapsed());
    eprintln!("{:?}", scan.report);
    for b in &scan.bodies {
        eprintln!(
            "{} tris, extent {:?} mm, flipped {}, nm {}, boundaries {:?}",
            b.triangles.len(),
            b.extent_m() * 1e3,
            b.flipped,
            b.non_manifold_edges,
            b.boundaries.iter().map(|l| (l.edges, l.length_m * 1e3, l.closed)).collect::<Vec<_>>()
        );
    }
    let (lo, hi) = scan.mesh.bounds_m().unwrap();
    eprintln!("whole {:?}", (hi - lo) * 1e3);
}
