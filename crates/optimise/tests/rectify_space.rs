//! Design-space parameters of a conforming shell's rectification (`Standoff`, `Reduction`,
//! `ReliefDepth`, `WrapFlare`): names, bounds, how a unit point lands in the scene and reads
//! back, on an analytic shank with bones and on the shipped soft scan; bad bounds and targets
//! refused naming the field.

use cuff_optimise::config::{parse, validate, validate_with_scan};
use cuff_optimise::{DesignSpace, OptimiseError};
use cuff_strap::scene::{ReliefAtFile, Scene, ShapeFile, SideFile};
use std::path::{Path, PathBuf};

/// An analytic shank of radius 50 mm with the tibia and fibula of `h3-shank-tissue-custom.ron`,
/// a conforming distal cuff facing anterior (its base rectification `shape`) and an arc one.
fn base_text(shape: &str) -> String {
    format!(
        r#"Scene(
            limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)],
                tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45),
                bones: [
                    Bone(name: "tibia", sections: [(axial_mm: 0.0, centre_mm: (22.93, -1.17), radius_mm: 16.99)]),
                    Bone(name: "fibula", sections: [(axial_mm: 0.0, centre_mm: (-7.57, -31.17), radius_mm: 4.06)]),
                ]),
            cuffs: [
                Cuff(name: "distal", axial_mm: 100.0, width_mm: 40.0, shape: Conforming({shape}),
                     wrap_angle_deg: 160.0, facing_angle_deg: 0.0, shell_thickness_mm: 5.0,
                     foam: [(material: "EVA", thickness_mm: 5.0)]),
                Cuff(name: "proximal", axial_mm: 220.0, width_mm: 40.0, shell_radius_mm: 60.0,
                     wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                     foam: [(material: "EVA", thickness_mm: 5.0)]),
            ],
            straps: [Strap(cuff: "distal", width_mm: 40.0, tension_n: 39.2),
                     Strap(cuff: "proximal", width_mm: 40.0, tension_n: 39.2)],
            fidelity: Fast,
        )"#
    )
}

fn space(params: &str, shape: &str) -> Result<DesignSpace, OptimiseError> {
    let text = format!("DesignSpace(base: \"base.ron\", parameters: [{params}])");
    let raw = parse(&text, "space.ron")?;
    validate(
        &raw,
        "space.ron",
        &base_text(shape),
        PathBuf::from("base.ron"),
    )
}

const PARAMS: &str = r#"
    Standoff(cuff: "distal", lower_mm: -1.0, upper_mm: 1.0),
    Reduction(cuff: "distal", side: Medial, band: Distal, lower_mm: 0.0, upper_mm: 1.5),
    ReliefDepth(cuff: "distal", at: Bone("tibia"), radius_mm: 15.0, lower_mm: 0.0, upper_mm: 4.0),
    WrapFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 3.0),
    EndFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 4.0),
    Standoff(cuff: "proximal", lower_mm: 0.0, upper_mm: 2.0),
"#;

#[test]
fn rectification_parameters_set_the_shape_and_read_the_base_back() {
    // the base has its own tibia relief (2 mm, radius 20 mm) and no posterior reduction
    let own =
        r#"standoff_mm: 0.5, relief: [Relief(at: Bone("tibia"), radius_mm: 20.0, depth_mm: 2.0)]"#;
    let s = space(PARAMS, own).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = s.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "distal.standoff_mm",
            "distal.reduction_medial_distal_mm",
            "distal.relief_tibia_depth_mm",
            "distal.wrap_flare_mm",
            "distal.end_flare_mm",
            "proximal.standoff_mm"
        ]
    );
    // the base's own values as unit coordinates: 0.5 of [−1, 1], none, 2 of [0, 4], none ×3
    let base = s.base_point();
    let expect = [0.75, 0.0, 0.5, 0.0, 0.0, 0.0];
    for (b, e) in base.iter().zip(expect) {
        assert!((b - e).abs() < 1e-12, "{base:?}");
    }
    let top = s.design(&[1.0; 6]);
    let ShapeFile::Conforming {
        standoff_mm,
        relief,
        reduction,
        wrap_flare_mm,
        end_flare_mm,
        ..
    } = top.cuffs[0].shape.clone().expect("conforming");
    assert_eq!(standoff_mm, 1.0);
    assert_eq!(
        relief.len(),
        1,
        "the base's own relief is varied, not a second one"
    );
    assert_eq!((relief[0].depth_mm, relief[0].radius_mm), (4.0, 20.0));
    assert_eq!(reduction.len(), 1);
    assert_eq!(reduction[0].side, Some(SideFile::Medial));
    assert_eq!(reduction[0].depth_mm, 1.5);
    assert_eq!(wrap_flare_mm, 3.0);
    assert_eq!(end_flare_mm, 4.0);
    assert_eq!(
        top.cuffs[1].standoff_mm,
        Some(2.0),
        "an arc shell's own standoff"
    );
    // every corner of the space is a valid scene
    for u in [[0.0; 6], [1.0; 6], [0.3, 0.7, 0.2, 0.9, 0.6, 0.5]] {
        let d = s.design(&u);
        let text = cuff_strap::scene::to_ron(&d).expect("writes");
        Scene::from_str_named(&text, "design.ron").unwrap_or_else(|e| panic!("{u:?}: {e}"));
    }
    // a base without a tibia relief gets one of the parameter's radius
    let s = space(PARAMS, "standoff_mm: 0.0").expect("valid");
    let d = s.design(&[0.5; 6]);
    let Some(ShapeFile::Conforming { relief, .. }) = &d.cuffs[0].shape else {
        panic!("conforming")
    };
    assert_eq!(relief[0].at, Some(ReliefAtFile::Bone("tibia".into())));
    assert_eq!((relief[0].radius_mm, relief[0].depth_mm), (15.0, 2.0));
}

#[test]
fn bad_rectification_parameters_name_the_field() {
    let cases = [
        (
            r#"Reduction(cuff: "distal", side: Posterior, lower_mm: 3.0, upper_mm: 1.0)"#,
            "parameters[0].lower_mm",
            "swap",
        ),
        (
            r#"Reduction(cuff: "distal", side: Posterior, lower_mm: 0.0, upper_mm: 200.0)"#,
            "parameters[0].upper_mm",
            "≤ 100",
        ),
        (
            r#"Reduction(cuff: "proximal", side: Posterior, lower_mm: 0.0, upper_mm: 2.0)"#,
            "parameters[0].cuff",
            "circular arc",
        ),
        (
            r#"ReliefDepth(cuff: "distal", at: ThinnestTissue, lower_mm: 0.0, upper_mm: 2.0)"#,
            "parameters[0].radius_mm",
            "no relief there",
        ),
        (
            r#"ReliefDepth(cuff: "distal", at: ThinnestTissue, radius_mm: -2.0, lower_mm: 0.0, upper_mm: 2.0)"#,
            "parameters[0].radius_mm",
            "(0, 1000]",
        ),
        (
            r#"WrapFlare(cuff: "distal", lower_mm: -1.0, upper_mm: 2.0)"#,
            "parameters[0].lower_mm",
            "≥ 0",
        ),
        (
            r#"EndFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 60.0)"#,
            "parameters[0].upper_mm",
            "≤ 50",
        ),
        (
            r#"Standoff(cuff: "distal", lower_mm: -1.0, upper_mm: f64::NAN)"#,
            "",
            "",
        ),
        (
            r#"Standoff(cuff: "distal", lower_mm: -101.0, upper_mm: 1.0)"#,
            "parameters[0].lower_mm",
            "≥ -100",
        ),
    ];
    for (params, field, says) in cases {
        if field.is_empty() {
            assert!(space(params, "standoff_mm: 0.0").is_err(), "{params}");
            continue;
        }
        match space(params, "standoff_mm: 0.0") {
            Err(OptimiseError::Invalid {
                field: f, expected, ..
            }) => {
                assert_eq!(f, field, "{params}: {expected}");
                assert!(expected.contains(says), "{params}: {expected}");
            }
            other => panic!("{params}: {other:?}"),
        }
    }
}

#[test]
fn on_the_soft_scan_a_rectification_space_gives_valid_designs() {
    let designs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let base_path = designs.join("openlimb-custom.ron");
    let base = std::fs::read_to_string(&base_path).expect("base");
    let text = r#"DesignSpace(base: "openlimb-custom.ron", parameters: [
        Reduction(cuff: "distal", side: Posterior, lower_mm: 0.0, upper_mm: 4.0),
        ReliefDepth(cuff: "distal", at: Bone("body 3"), radius_mm: 15.0, lower_mm: 0.0, upper_mm: 3.0),
        Standoff(cuff: "proximal", lower_mm: -1.0, upper_mm: 1.0),
    ])"#;
    let raw = parse(text, "space.ron").expect("parses");
    let scene_raw = cuff_strap::scene::parse_scene(&base, "base").expect("base parses");
    let mesh = designs.join(cuff_strap::scene::scan::scan_path(&scene_raw).expect("a scan"));
    let loaded =
        cuff_strap::scene::scan::load_scan(&scene_raw, "base", &std::fs::read(mesh).expect("stl"))
            .expect("loads");
    let s = validate_with_scan(&raw, "space.ron", &base, base_path, Some(loaded))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.base_point(), vec![0.0, 0.0, 0.5]);
    for u in [[0.0; 3], [1.0; 3], [0.5, 0.25, 0.75]] {
        let d = s.search_design(&u);
        let scene = cuff_strap::scene::validate_with(&d, "design", s.scan.as_ref())
            .unwrap_or_else(|e| panic!("{u:?}: {e}"));
        let c = scene.cuffs[0].conforming().expect("conforming");
        assert_eq!(c.rectification.reductions.len(), 1);
        assert!((c.rectification.reductions[0].depth_m - 4e-3 * u[0]).abs() < 1e-15);
        assert!((c.reliefs[0].depth_m - 3e-3 * u[1]).abs() < 1e-15);
    }
}

/// A design whose shell the STL mesher folds (see `cuff-strap`'s rectify test of the same
/// design: an end flare and a relief whose curvatures add past the foam and shell) is an
/// `Invalid` evaluation naming `cuffs[0].shape`, not a best design that cannot be written.
#[test]
fn an_evaluated_design_the_mesher_folds_is_invalid() {
    let designs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs");
    let base = std::fs::read_to_string(designs.join("openlimb-custom.ron")).expect("base");
    let distal = r#"width_mm: 32.17,
            shape: Conforming(standoff_mm: 0.0,
                reduction: [Reduction(side: Posterior, depth_mm: 2.43), Reduction(side: Medial, depth_mm: 0.3),
                            Reduction(side: Lateral, depth_mm: 0.55)],
                relief: [Relief(at: ThinnestTissue, radius_mm: 15.0, depth_mm: 2.96)],
                wrap_flare_mm: 0.29, end_flare_mm: 5.52),"#;
    let plain = "width_mm: 40.0,\n            shape: Conforming(standoff_mm: 0.0),";
    assert!(
        base.contains(plain),
        "openlimb-custom.ron's distal cuff changed"
    );
    let text = base.replacen(plain, distal, 1).replacen(
        r#"(material: "EVA", thickness_mm: 5.0)"#,
        r#"(material: "Pelite", thickness_mm: 3.81)"#,
        1,
    );
    let raw = cuff_strap::scene::parse_scene(&text, "design").expect("parses");
    let mesh = designs.join(cuff_strap::scene::scan::scan_path(&raw).expect("a scan"));
    let loaded =
        cuff_strap::scene::scan::load_scan(&raw, "design", &std::fs::read(mesh).expect("stl"))
            .expect("loads");
    cuff_strap::scene::validate_with(&raw, "design", Some(&loaded)).expect("the scene validates");
    let m = cuff_optimise::evaluate(&raw, "design", Some(&loaded));
    match &m.status {
        cuff_optimise::EvalStatus::Invalid(e) => {
            assert_eq!(e.field(), Some("cuffs[0].shape"), "{e}")
        }
        other => panic!("expected Invalid, got {other:?}"),
    }
}
