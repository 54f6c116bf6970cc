//! Bones in an analytic limb's scene: parsed, validated (each defect names its field), and the
//! tissue thickness under a cuff's cells with the peak over bone.

use cuff_strap::scene::Scene;

fn scene(bones: &str) -> Result<Scene, cuff_strap::SceneError> {
    let text = format!(
        r#"Scene(
    limb: Limb(length_mm: 400.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)], bones: [{bones}]),
    cuffs: [Cuff(name: "front", axial_mm: 200.0, width_mm: 40.0, shell_radius_mm: 70.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 0.0, foam: [(material: "EVA", thickness_mm: 5.0)])],
    straps: [Strap(cuff: "front", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#
    );
    Scene::from_str_named(&text, "bones.ron")
}

const TIBIA: &str =
    r#"Bone(name: "tibia", sections: [(axial_mm: 0.0, centre_mm: (25.0, 0.0), radius_mm: 12.0)])"#;

#[test]
fn the_tissue_over_the_tibia_is_the_skin_to_bone_distance_and_its_peak_is_reported() {
    let s = scene(TIBIA).expect("valid");
    assert_eq!(s.bones.len(), 1);
    let sol = cuff_strap::solve::solve(&s);
    assert!(sol.converged());
    let t = cuff_strap::tissue::tissue_under_cells(&s, &sol.cuffs[0], &sol.pose).expect("bones");
    let thinnest = t.iter().flatten().fold(f64::INFINITY, |m, &x| m.min(x));
    // the cell nearest the front faces the skin at (50, ~0) mm: 50 − 25 − 12 = 13 mm, and a
    // cell half a cell off the centre line sees a little more
    assert!((thinnest - 0.013).abs() < 2e-4, "{thinnest}");
    let (over, elsewhere) = cuff_strap::tissue::peaks_over_bone(&t, &sol.cuffs[0].pressures_pa);
    let peak = sol.cuffs[0].metrics.peak_pa;
    assert_eq!(over.max(elsewhere), peak);
    assert!(over > 0.0 && elsewhere > 0.0, "{over} {elsewhere}");
    // without bones: no thickness map at all
    let plain = scene("").expect("valid");
    let sol = cuff_strap::solve::solve(&plain);
    assert!(cuff_strap::tissue::tissue_under_cells(&plain, &sol.cuffs[0], &sol.pose).is_none());
}

#[test]
fn bad_bones_name_their_field() {
    let field = |bones: &str| {
        scene(bones)
            .expect_err("refused")
            .field()
            .unwrap_or_default()
            .to_string()
    };
    assert_eq!(
        field(
            r#"Bone(name: "t", sections: [(axial_mm: 0.0, centre_mm: (45.0, 0.0), radius_mm: 12.0)])"#
        ),
        "limb.bones[0].sections[0]"
    );
    assert_eq!(field(&format!("{TIBIA}, {TIBIA}")), "limb.bones[1].name");
    assert_eq!(
        field(r#"Bone(name: "t", sections: [])"#),
        "limb.bones[0].sections"
    );
    assert_eq!(
        field(
            r#"Bone(name: "t", sections: [(axial_mm: 100.0, centre_mm: (25.0, 0.0), radius_mm: 12.0), (axial_mm: 50.0, centre_mm: (25.0, 0.0), radius_mm: 12.0)])"#
        ),
        "limb.bones[0].sections[1].axial_mm"
    );
    assert_eq!(
        field(
            r#"Bone(name: "t", sections: [(axial_mm: 0.0, centre_mm: (25.0, 0.0), radius_mm: -1.0)])"#
        ),
        "limb.bones[0].sections[0].radius_mm"
    );
    assert_eq!(
        field(r#"Bone(name: "t", sections: [(axial_mm: 0.0, centre_mm: (25.0, 0.0))])"#),
        "limb.bones[0].sections[0]"
    );
}
