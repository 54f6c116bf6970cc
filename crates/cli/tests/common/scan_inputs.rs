//! The scanned-limb inputs of the mutation campaign: the shipped OpenLimb scene at the
//! campaign's fidelity, and a small synthetic limb written as ASCII STL, OBJ and PLY with a
//! scene of its own.

use crate::mutate::MeshText;
use cuff_geometry::limb::tessellate::closed_mesh;
use cuff_geometry::limb::{LimbSurface, Station};
use cuff_geometry::mesh::ScanMesh;

/// The shipped scan scene, and its mesh at the path the scene names (both under `designs/`).
pub const OPENLIMB_SCENE: &str = "openlimb-generic.ron";
pub const OPENLIMB_MESH: &str = "scans/openlimb-tt-2025-04/mean-limb-full-size.stl";

/// Load-ramp steps of the OpenLimb scene in the campaign (shipped: 10): its run is the slowest
/// of the campaign, and the ramp is most of it.
const OPENLIMB_RAMP_STEPS: usize = 3;

/// The OpenLimb scene at `fidelity: Fast` with a short ramp, or as shipped.
pub fn openlimb_scene(text: &str, shipped: bool) -> String {
    if shipped {
        return text.to_string();
    }
    for needle in ["fidelity: Balanced", "ramp_steps: 10,"] {
        assert!(
            text.contains(needle),
            "{OPENLIMB_SCENE} no longer says `{needle}`"
        );
    }
    text.replace("fidelity: Balanced", "fidelity: Fast")
        .replace(
            "ramp_steps: 10,",
            &format!("ramp_steps: {OPENLIMB_RAMP_STEPS},"),
        )
}

/// A tapered round shank (m): radius 40 → 50 mm over 300 mm, 36 columns, rows 10 mm apart from
/// −10 to 310 mm, closed at both ends (~2 400 triangles: cheap to load).
pub fn synthetic_limb() -> ScanMesh {
    let st = |z: f64, r: f64| Station {
        z_m: z,
        a_m: r,
        b_m: r,
    };
    let limb = match LimbSurface::new(0.3, vec![st(0.0, 0.040), st(0.3, 0.050)]) {
        Ok(l) => l,
        Err(e) => panic!("the synthetic limb: {e}"),
    };
    let rows: Vec<f64> = (0..=32).map(|j| -0.01 + 0.01 * f64::from(j)).collect();
    closed_mesh(&limb, 36, &rows)
}

/// `m` as a text mesh in millimetres.
pub fn mesh_text(m: &ScanMesh, format: MeshText) -> String {
    let mm = |v: cuff_geometry::math::Vec3| {
        format!("{:.4} {:.4} {:.4}", v.x * 1e3, v.y * 1e3, v.z * 1e3)
    };
    let mut o = String::new();
    match format {
        MeshText::Obj => {
            o += "# the synthetic limb (mm)\no limb\n";
            for v in &m.vertices {
                o += &format!("v {}\n", mm(*v));
            }
            for t in &m.triangles {
                o += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
            }
        }
        MeshText::Ply => {
            o += &format!(
                "ply\nformat ascii 1.0\ncomment the synthetic limb (mm)\nelement vertex {}\n\
                 property float x\nproperty float y\nproperty float z\nelement face {}\n\
                 property list uchar int vertex_indices\nend_header\n",
                m.vertices.len(),
                m.triangles.len()
            );
            for v in &m.vertices {
                o += &format!("{}\n", mm(*v));
            }
            for t in &m.triangles {
                o += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
            }
        }
        MeshText::Stl => {
            o += "solid limb\n";
            for t in &m.triangles {
                let [a, b, c] = t.map(|i| m.vertices[i as usize]);
                let n = (b - a).cross(&(c - a)).normalize();
                o += &format!(
                    "  facet normal {:.6} {:.6} {:.6}\n    outer loop\n",
                    n.x, n.y, n.z
                );
                for v in [a, b, c] {
                    o += &format!("      vertex {}\n", mm(v));
                }
                o += "    endloop\n  endfacet\n";
            }
            o += "endsolid limb\n";
        }
    }
    o
}

/// The scene of the synthetic limb in `file`: landmarks on its axis, the crop inside it, one
/// cuff with its strap, `fidelity: Fast`.
pub fn synthetic_scene(file: &str) -> String {
    format!(
        r#"Scene(
    name: "synthetic scan",
    limb: Scan(
        file: "{file}",
        units: Mm,
        anterior: (1.0, 0.0, 0.0),
        axis: Landmarks(distal_mm: (0.0, 0.0, 0.0), proximal_mm: (0.0, 0.0, 300.0)),
        crop_mm: (10.0, 290.0),
    ),
    cuffs: [
        Cuff(
            name: "c0",
            axial_mm: 150.0,
            width_mm: 40.0,
            shell_radius_mm: 60.0,
            wrap_angle_deg: 120.0,
            facing_angle_deg: 180.0,
            foam: [(material: "EVA", thickness_mm: 5.0)],
        ),
    ],
    straps: [Strap(cuff: "c0", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)
"#
    )
}
