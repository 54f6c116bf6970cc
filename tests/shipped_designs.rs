//! Issue-level claims about the shipped scenes, through the facade crate.

use cuff::strap::scene::Scene;
use cuff::strap::solve::solve;
use std::path::Path;

/// Read a scene file and validate its text (the library reads no files).
fn read_scene(path: &std::path::Path) -> Result<Scene, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Scene::from_str_static(&text, &path.display().to_string()).map_err(|e| e.to_string())
}

fn load(name: &str) -> Scene {
    read_scene(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("designs")
            .join(name),
    )
    .expect("shipped scene validates")
}

#[test]
fn the_custom_conforming_cuffs_beat_the_generic_ones() {
    // Thesis ch. 4: conforming custom surfaces give more active area and lower peaks.
    let generic = solve(&load("h3-shank.ron"));
    let custom = solve(&load("custom-shank.ron"));
    assert!(generic.converged() && custom.converged());
    for (g, c) in generic.cuffs.iter().zip(&custom.cuffs) {
        assert_eq!(g.name, c.name);
        assert!(
            c.metrics.active_area_fraction > 2.0 * g.metrics.active_area_fraction,
            "{}: active area",
            g.name
        );
        assert!(
            c.metrics.peak_pa < 0.5 * g.metrics.peak_pa,
            "{}: peak",
            g.name
        );
    }
}

#[test]
fn the_generic_scene_is_the_h3_bench_setup() {
    // issue 2: two cuffs, shell radius larger than the limb, ~120° wrap, ~40 mm wide, 39.2 N straps
    let s = load("h3-shank.ron");
    assert_eq!(s.cuffs.len(), 2);
    for c in &s.cuffs {
        let r_limb = s.limb.section_at(c.surface.z_centre_m).mean_radius();
        assert!(c.shell_radius_m() > r_limb + c.foam.iter().map(|l| l.thickness_m).sum::<f64>());
        assert!((c.surface.wrap_rad.to_degrees() - 120.0).abs() < 1.0);
        assert!((c.surface.width_m - 0.040).abs() < 1e-9);
    }
    assert!(s
        .straps
        .iter()
        .all(|st| (st.tension_n - 39.2).abs() < 1e-12));
}

#[test]
fn the_readme_scene_example_parses_and_solves() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README");
    let start = readme.find("```ron\n").expect("a ron block in the README") + "```ron\n".len();
    let end = start + readme[start..].find("```").expect("closed block");
    let scene = Scene::from_str_named(&readme[start..end], "README.md")
        .unwrap_or_else(|e| panic!("README example: {e}"));
    assert!(scene.tissue.is_some());
    let sol = solve(&scene);
    assert!(sol.converged() && sol.held);
}

#[test]
fn under_the_same_in_plane_load_the_custom_cuffs_let_the_limb_move_less() {
    // Thesis ch. 3–4: conforming custom interfaces keep the limb and the exoskeleton coupled
    // (smaller kinematic offset). In cuff's model this shows as the relative limb displacement
    // under each in-plane load case. (The CoP shift in mm does not follow: the custom cuffs' broad,
    // low contact moves its centroid as much or more — see the issue notes.)
    let generic = solve(&load("h3-shank.ron"));
    for custom_name in ["custom-shank.ron", "custom-clamp-shank.ron"] {
        let custom = solve(&load(custom_name));
        assert_eq!(generic.load_cases.len(), custom.load_cases.len());
        assert_custom_moves_less(&generic, &custom, custom_name);
    }
}

fn assert_custom_moves_less(
    generic: &cuff_strap::solution::Solution,
    custom: &cuff_strap::solution::Solution,
    custom_name: &str,
) {
    let mut compared = 0;
    for (g, c) in generic.load_cases.iter().zip(&custom.load_cases) {
        assert_eq!(g.name, c.name);
        let in_plane =
            g.applied[0].abs() + g.applied[1].abs() + g.applied[3].abs() + g.applied[4].abs() > 0.0;
        if !in_plane {
            continue;
        }
        let dg = g.displacement_m.xy().norm();
        let dc = c.displacement_m.xy().norm();
        assert!(
            dc < dg,
            "{}: {custom_name} moves the limb {:.3} mm, generic {:.3} mm",
            g.name,
            dc * 1e3,
            dg * 1e3
        );
        compared += 1;
    }
    assert!(compared >= 4);
}

#[test]
fn under_the_stance_load_the_two_shell_custom_cuff_shifts_its_cop_less() {
    // Thesis ch. 4: CoP location varies less on the custom interface. The stance load pushes the
    // shank back into the distal rear shell; the generic shell's narrow strip rolls under it,
    // while the two-shell custom design (a floating clamp in front) keeps the whole arc loaded.
    // This holds for the loaded shell under this load; it is not true of every cuff under every
    // load case in this quasi-static model (the unloading cuff's CoP moves more on a broad
    // contact: see the CoP comparison in docs/straps-and-gait.md).
    let generic = solve(&load("h3-shank.ron"));
    let custom = solve(&load("custom-clamp-shank.ron"));
    let name = "stance: 50 N posterior at distal";
    let shift = |s: &cuff_strap::solution::Solution| {
        let lc = s
            .load_cases
            .iter()
            .find(|l| l.name == name)
            .expect("load case");
        let c = lc
            .cuffs
            .iter()
            .find(|c| c.result.name == "distal")
            .expect("distal cuff");
        let [a, z] = c.cop_shift_m.expect("in contact");
        (a * a + z * z).sqrt()
    };
    let (g, c) = (shift(&generic), shift(&custom));
    assert!(
        c < 0.75 * g,
        "distal CoP shift: custom two-shell {:.3} mm vs generic {:.3} mm",
        c * 1e3,
        g * 1e3
    );
}
