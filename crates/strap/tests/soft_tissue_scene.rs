//! Soft tissue over bone in the scene (issue 14, items 1 and 4): with bones the `tissue` block is
//! the material only and lands in `Scene::soft_tissue`, not in the foam stack; without bones it is
//! the series layer it always was. The shipped designs with tissue validate, and the tissue
//! thickness under their cells is that of an independent ray–circle computation.

use cuff_foundation::ladder::nonlinear::StressStrainLaw;
use cuff_foundation::material::constrained_modulus;
use cuff_geometry::math::{Vec2, Vec3};
use cuff_strap::scene::{parse_scene, to_ron, validate, Scene};
use cuff_strap::SceneError;

/// The tibia of the issue's FE shank: radius 12 mm, 25 mm to the front.
const TIBIA: &str = r#"bones: [Bone(name: "tibia", sections: [(axial_mm: 0.0, centre_mm: (25.0, 0.0), radius_mm: 12.0)])]"#;

/// A one-cuff scene on a 50 mm limb with `limb_extra` (bones, tissue) in its limb.
fn scene(limb_extra: &str) -> Result<Scene, SceneError> {
    let text = format!(
        r#"Scene(
    limb: Limb(length_mm: 400.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]{limb_extra}),
    cuffs: [Cuff(name: "back", axial_mm: 200.0, width_mm: 40.0, shell_radius_mm: 70.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0, foam: [(material: "EVA", thickness_mm: 5.0)])],
    straps: [Strap(cuff: "back", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#
    );
    Scene::from_str_named(&text, "tissue.ron")
}

/// The field an invalid scene names, and its message.
fn refusal(limb_extra: &str) -> (String, String) {
    let e = scene(limb_extra).expect_err("refused");
    (e.field().unwrap_or_default().to_string(), e.to_string())
}

#[test]
fn with_bones_the_tissue_block_is_the_material_between_skin_and_bones_not_a_foam_layer() {
    let s = scene(&format!(
        ", {TIBIA}, tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45)"
    ))
    .expect("valid");
    let t = s.soft_tissue.as_ref().expect("soft tissue");
    assert_eq!(
        (t.material.youngs_modulus_pa, t.material.poisson, &t.law),
        (50.0e3, 0.45, &None)
    );
    assert!(s.tissue.is_none(), "no series layer: {:?}", s.tissue);
    // the foam stack is the foam alone: the same modulus as without any tissue
    let bare = scene(&format!(", {TIBIA}")).expect("valid");
    assert!(bare.soft_tissue.is_none() && bare.tissue.is_none());
    assert_eq!(s.cuffs[0].k_pa_per_m, bare.cuffs[0].k_pa_per_m);
    assert_eq!(s.cuffs[0].spring, bare.cuffs[0].spring);
    // a named material and a law: the law's initial modulus is the confined modulus of E, ν
    let s = scene(&format!(
        ", {TIBIA}, tissue: (material: \"soft_tissue\", law: ExponentialTissue(stiffening: 6.0))"
    ))
    .expect("valid");
    let t = s.soft_tissue.expect("soft tissue");
    assert_eq!(
        (t.material.youngs_modulus_pa, t.material.poisson),
        (30.0e3, 0.45)
    );
    assert_eq!(
        t.law,
        Some(StressStrainLaw::ExponentialTissue {
            initial_modulus_pa: constrained_modulus(30.0e3, 0.45),
            stiffening: 6.0,
        })
    );
    let table = ", law: Table(strain: [0.1, 0.3], stress_kpa: [5.0, 30.0])";
    let s = scene(&format!(
        ", {TIBIA}, tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45{table})"
    ))
    .expect("a table law");
    assert!(matches!(
        s.soft_tissue.expect("soft tissue").law,
        Some(StressStrainLaw::Table { .. })
    ));
}

#[test]
fn a_thickness_with_bones_is_refused_naming_the_field() {
    let (field, message) = refusal(&format!(
        ", {TIBIA}, tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45, thickness_mm: 10.0)"
    ));
    assert_eq!(field, "limb.tissue.thickness_mm");
    assert!(message.contains("skin-to-bone distance"), "{message}");
    // a foam's law is not a tissue's over bone
    let (field, _) = refusal(&format!(
        ", {TIBIA}, tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45, law: Densifying(densification_strain: 0.8))"
    ));
    assert_eq!(field, "limb.tissue.law");
    // the material is checked as a layer's
    let (field, _) = refusal(&format!(", {TIBIA}, tissue: (poisson: 0.45)"));
    assert_eq!(field, "limb.tissue");
    let (field, _) = refusal(&format!(
        ", {TIBIA}, tissue: (youngs_modulus_kpa: 50.0, poisson: 0.5)"
    ));
    assert_eq!(field, "limb.tissue.poisson");
}

#[test]
fn without_bones_the_tissue_is_the_series_layer_and_needs_its_thickness() {
    let (field, message) = refusal(", tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45)");
    assert_eq!(field, "limb.tissue.thickness_mm");
    assert!(message.contains("thickness_mm"), "{message}");
    let s = scene(", tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45, thickness_mm: 10.0)")
        .expect("valid");
    assert!(s.soft_tissue.is_none());
    let layer = s.tissue.expect("the series layer");
    assert_eq!(
        (layer.youngs_modulus_pa, layer.poisson, layer.thickness_m),
        (50.0e3, 0.45, 10.0e-3)
    );
    // in series with the foam: softer than the foam alone
    let bare = scene("").expect("valid");
    assert!(s.cuffs[0].k_pa_per_m < bare.cuffs[0].k_pa_per_m);
}

#[test]
fn near_incompressible_tissue_is_accepted() {
    for nu in [0.45, 0.49, 0.499] {
        let s = scene(&format!(
            ", {TIBIA}, tissue: (youngs_modulus_kpa: 50.0, poisson: {nu})"
        ))
        .unwrap_or_else(|e| panic!("ν = {nu}: {e}"));
        assert_eq!(s.soft_tissue.expect("soft tissue").material.poisson, nu);
        let s = scene(&format!(
            ", tissue: (youngs_modulus_kpa: 50.0, poisson: {nu}, thickness_mm: 10.0)"
        ))
        .unwrap_or_else(|e| panic!("ν = {nu} without bones: {e}"));
        assert_eq!(s.tissue.expect("layer").poisson, nu);
    }
}

fn designs(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../designs")
        .join(name)
}

const SHIPPED: [&str; 2] = ["h3-shank-tissue.ron", "h3-shank-tissue-custom.ron"];

#[test]
fn the_shipped_tissue_designs_validate_and_read_back_the_same() {
    for file in SHIPPED {
        let text = std::fs::read_to_string(designs(file)).expect("the shipped scene");
        let raw = parse_scene(&text, file).expect("parses");
        let scene = validate(&raw, file).expect("valid");
        let t = scene.soft_tissue.as_ref().expect("soft tissue");
        assert_eq!(
            (t.material.youngs_modulus_pa, t.material.poisson),
            (50.0e3, 0.45),
            "{file}"
        );
        assert!(scene.tissue.is_none(), "{file}");
        let names: Vec<&str> = scene.bones.iter().map(|b| b.name()).collect();
        assert_eq!(names, ["tibia", "fibula"], "{file}");
        let again = to_ron(&raw).expect("serialises");
        assert_eq!(
            Scene::from_str_named(&again, file).expect("reads back"),
            scene
        );
    }
}

/// A bone's circular section, as written in the shipped file under a prismatic stretch (m).
struct Circle {
    centre: Vec2,
    radius: f64,
}

fn circle(x_mm: f64, y_mm: f64, r_mm: f64) -> Circle {
    Circle {
        centre: Vec2::new(x_mm, y_mm) * 1e-3,
        radius: r_mm * 1e-3,
    }
}

/// The least `t ≥ 0` with `|o + t d − c| = r` over the circles (`d` a unit vector), if any:
/// `t = −b − √(b² − q)`, `b = (o − c)·d`, `q = |o − c|² − r²`, a point outside every circle.
fn first_hit(o: Vec2, d: Vec2, circles: &[Circle]) -> Option<f64> {
    circles
        .iter()
        .filter_map(|c| {
            let w = o - c.centre;
            let (b, q) = (w.dot(&d), w.norm_squared() - c.radius * c.radius);
            let disc = b * b - q;
            let t = -b - disc.max(0.0).sqrt();
            (disc >= 0.0 && t >= 0.0).then_some(t)
        })
        .reduce(f64::min)
}

/// How far the library's thickness may lie from the ray–circle one (m): both solve the same
/// quadratics, the skin point by another route (the surface's gap along the normal).
const THICKNESS_TOL_M: f64 = 1e-9;

#[test]
fn the_tissue_under_the_shipped_cells_is_the_ray_circle_distance_to_the_bones() {
    // skin radii and bone circles of the prismatic stretches under the cuffs (the files'
    // sections at 80–160 mm and 230–340 mm)
    let distal = (
        50.0e-3,
        [circle(22.93, -1.17, 16.99), circle(-7.57, -31.17, 4.06)],
    );
    let proximal = (
        58.0e-3,
        [circle(25.34, -2.04, 22.44), circle(-9.03, -36.61, 7.19)],
    );
    for file in SHIPPED {
        let text = std::fs::read_to_string(designs(file)).expect("the shipped scene");
        let mut raw = parse_scene(&text, file).expect("parses");
        raw.load_cases.clear();
        raw.spring_curves = None;
        let scene = validate(&raw, file).expect("valid");
        let sol = cuff_strap::solve::solve(&scene);
        assert!(sol.converged(), "{file}: {:?}", sol.status);
        let mut hits = [0usize; 2];
        for (cuff, (skin_r, bones)) in sol.cuffs.iter().zip([&distal, &proximal]) {
            let got =
                cuff_strap::tissue::tissue_under_cells(&scene, cuff, &sol.pose).expect("bones");
            for (cell, got) in cuff.grid.cells.iter().zip(&got) {
                let p = sol.pose.point_to_limb(&cell.centre);
                let n: Vec3 = sol.pose.dir_to_limb(&cell.normal);
                // the skin point: where p + g n meets the circle of radius skin_r (in plane)
                let (pxy, nxy) = (p.xy(), n.xy());
                let (a, b, c) = (
                    nxy.norm_squared(),
                    pxy.dot(&nxy),
                    pxy.norm_squared() - skin_r * skin_r,
                );
                // the nearer root along n: ahead of a cell off the skin, behind one pressed in
                let g = (-b - (b * b - a * c).sqrt()) / a;
                let skin = (p + n * g).xy();
                let want = first_hit(skin, nxy.normalize(), bones);
                match (got, want) {
                    (Some(x), Some(y)) => {
                        assert!((x - y).abs() < THICKNESS_TOL_M, "{file}: {x} vs {y}")
                    }
                    (None, None) => {}
                    _ => panic!("{file} {}: {got:?} vs {want:?}", cuff.name),
                }
                if let Some(t) = want {
                    let on_tibia = first_hit(skin, nxy.normalize(), &bones[..1])
                        .is_some_and(|t0| (t0 - t).abs() < THICKNESS_TOL_M);
                    hits[usize::from(!on_tibia)] += 1;
                }
            }
        }
        // the rays meet the tibia and, behind the lateral side, the fibula
        assert!(hits[0] > 0 && hits[1] > 0, "{file}: {hits:?}");
    }
}
#[test]
fn regression_a_tissue_block_written_as_a_named_layer_still_reads() {
    // before the tissue block had a type of its own it was a `Layer`, and RON checks the name
    let s = scene(", tissue: Layer(material: \"soft_tissue\", thickness_mm: 8.0)").expect("valid");
    assert_eq!(s.tissue.expect("layer").thickness_m, 8.0e-3);
    let s = scene(&format!(
        ", {TIBIA}, tissue: Layer(youngs_modulus_kpa: 50.0, poisson: 0.45)"
    ))
    .expect("valid");
    assert!(s.soft_tissue.is_some());
}
