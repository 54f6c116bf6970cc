//! Physics of the securing-in solve against conservation laws, symmetry and closed forms.

use cuff_foundation::ladder::winkler::cell_contact;
use cuff_foundation::SolveStatus;
use cuff_geometry::math::{Vec3, Vec6};
use cuff_geometry::pose::Pose;
use cuff_strap::equilibrium::MOMENT_ARM_M;
use cuff_strap::scene::Scene;
use cuff_strap::solve::solve;

/// Read a scene file and validate its text (the library reads no files).
fn read_scene(path: &std::path::Path) -> Result<Scene, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Scene::from_str_static(&text, &path.display().to_string()).map_err(|e| e.to_string())
}

fn designs(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../designs")
        .join(name)
}

fn scene(text: &str) -> Scene {
    Scene::from_str_named(text, "test.ron")
        .unwrap_or_else(|e| panic!("test scene must validate: {e}"))
}

/// One circular limb section, one cuff, one strap; `{..}` placeholders filled by the caller.
fn one_cuff(
    shell_radius_mm: f64,
    wrap_deg: f64,
    facing_deg: f64,
    tension_n: f64,
    fidelity: &str,
) -> String {
    format!(
        r#"Scene(
            limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
            cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: {shell_radius_mm},
                         wrap_angle_deg: {wrap_deg}, facing_angle_deg: {facing_deg},
                         foam: [(youngs_modulus_kpa: 500.0, poisson: 0.2, thickness_mm: 6.0)])],
            straps: [Strap(cuff: "c", width_mm: 30.0, tension_n: {tension_n})],
            fidelity: {fidelity},
        )"#
    )
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn forces_balance_per_cuff_on_a_single_cuff_scene() {
    for (shell, wrap, facing) in [
        (56.0, 180.0, 180.0),
        (70.0, 120.0, 200.0),
        (80.0, 90.0, 30.0),
    ] {
        let sc = scene(&one_cuff(shell, wrap, facing, 40.0, "Balanced"));
        let sol = solve(&sc);
        assert_eq!(sol.status, SolveStatus::Converged, "shell {shell}");
        let cell_sum: Vec3 = sol.cuffs[0]
            .grid
            .cells
            .iter()
            .zip(&sol.cuffs[0].pressures_pa)
            .map(|(c, p)| c.normal * (p * c.area_m2))
            .sum();
        let strap = sol.straps[0].force_n;
        let scale = strap.norm();
        assert!(scale > 10.0);
        // Σ cell forces + strap force = 0 (in-plane: the free DOFs)
        let imbalance = (cell_sum + strap).xy().norm() / scale;
        assert!(
            imbalance < 1e-6,
            "shell {shell}: relative imbalance {imbalance:e}"
        );
    }
}

#[test]
fn forces_and_moments_balance_on_the_two_cuff_segment() {
    for file in ["h3-shank.ron", "custom-shank.ron"] {
        let sc = read_scene(&designs(file)).expect("shipped scene validates");
        let sol = solve(&sc);
        assert!(sol.converged(), "{file}");
        let mut total = Vec6::zeros();
        for c in &sol.cuffs {
            // recompute the wrench from the cells, independently of the solver's bookkeeping
            for (cell, p) in c.grid.cells.iter().zip(&c.pressures_pa) {
                let f = cell.normal * (p * cell.area_m2);
                let m = cell.centre.cross(&f);
                total += Vec6::new(f.x, f.y, f.z, m.x, m.y, m.z);
            }
        }
        let strap_scale: f64 = sol.straps.iter().map(|s| s.force_n.norm()).sum();
        for s in &sol.straps {
            total += s.wrench;
        }
        for i in [0usize, 1] {
            assert!(
                total[i].abs() / strap_scale < 1e-6,
                "{file}: force {i} residual {:e}",
                total[i]
            );
        }
        for i in [3usize, 4] {
            assert!(
                total[i].abs() / (strap_scale * MOMENT_ARM_M) < 1e-6,
                "{file}: moment {i} residual {:e}",
                total[i]
            );
        }
    }
}

#[test]
fn a_mirror_symmetric_scene_gives_a_mirror_symmetric_map() {
    // facing 180°: the mirror is y → −y, i.e. arc index i ↔ n_arc − 1 − i
    for shell in [50.0 + 6.0, 68.0] {
        let sc = scene(&one_cuff(shell, 140.0, 180.0, 39.2, "Balanced"));
        let sol = solve(&sc);
        assert!(sol.converged());
        let c = &sol.cuffs[0];
        let n = c.grid.n_arc;
        let peak = c.metrics.peak_pa;
        for j in 0..c.grid.n_axial {
            for i in 0..n / 2 {
                let a = c.pressures_pa[j * n + i];
                let b = c.pressures_pa[j * n + n - 1 - i];
                assert!(
                    (a - b).abs() <= 1e-9 * peak,
                    "cells {i} and {} differ: {a} vs {b}",
                    n - 1 - i
                );
            }
        }
        assert!(
            sol.displacement_m().y.abs() < 1e-12,
            "lateral displacement {}",
            sol.displacement_m().y
        );
        assert!(c.metrics.cop_m.expect("contact")[0].abs() < 1e-9);
    }
}

#[test]
fn conforming_cuff_matches_the_exact_winkler_pressure_cell_by_cell() {
    // Shell concentric with the limb: R_f = R_s − h = r. Push the limb by u; a foam point at polar
    // angle φ (point r e_φ, normal −e_φ) is overlapped by the shifted circle by
    //   δ(φ) = u·e_φ − r + √(r² − (u·e_⊥)²)        (ray–circle intersection, exact)
    // which is u·e_φ − |u_⊥|²/(2r) + O(u⁴), the linear "k (u·n)⁺" to first order.
    let sc = scene(&one_cuff(
        56.0,
        200.0,
        180.0,
        0.0,
        "Cells(arc: 400, axial: 4)",
    ));
    let cuff = &sc.cuffs[0];
    assert!((cuff.surface.centre_m.norm()) < 1e-15, "mounted concentric");
    let grid = cuff.surface.grid(cuff.n_arc, cuff.n_axial).expect("grid");
    let r = 0.05;
    let k = cuff.k_pa_per_m;
    // constrained modulus of E = 500 kPa, ν = 0.2 over 6 mm
    let m = 500.0e3 * 0.8 / (1.2 * 0.6);
    assert!(rel(k, m / 0.006) < 1e-12);
    for u in [
        Vec3::new(-0.0008, 0.0, 0.0),
        Vec3::new(-0.0005, 0.0003, 0.0),
    ] {
        let mut p = vec![0.0; grid.cells.len()];
        cell_contact::evaluate(&sc.limb, &grid, k, &Pose::from_translation(u), &mut p);
        let mut max_lin_err: f64 = 0.0;
        for (cell, &pc) in grid.cells.iter().zip(&p) {
            let e_phi = -cell.normal;
            let u_phi = u.dot(&e_phi);
            let u_perp2 = u.norm_squared() - u_phi * u_phi;
            let delta = u_phi - r + (r * r - u_perp2).sqrt();
            let exact = k * delta.max(0.0);
            assert!(
                (pc - exact).abs() <= 1e-9 * k * u.norm(),
                "cell at {:?}: {pc} vs {exact}",
                cell.centre
            );
            max_lin_err = max_lin_err.max((pc - k * u_phi.max(0.0)).abs());
        }
        // the linear form is right to O(u²/r)
        assert!(
            max_lin_err <= k * u.norm_squared() / r,
            "linearised form off by {max_lin_err}"
        );
    }
}

#[test]
fn conforming_cuff_displacement_matches_the_integrated_closed_form() {
    // Linear Winkler on a concentric cuff of wrap W, facing φ_f, pushed by u along the facing:
    //   F = ∫ k u cos²ψ r w dψ over ψ ∈ [−W/2, W/2] = k u r w (W + sin W) / 2
    // so the limb settles where F equals the strap's pull: u = F_strap / (k r w (W + sin W)/2).
    // Beyond ±90° from the push the foam lifts off (u·e_φ < 0), so W is capped at π.
    for wrap in [120.0f64, 180.0, 240.0] {
        let sc = scene(&one_cuff(56.0, wrap, 180.0, 30.0, "Reference"));
        let sol = solve(&sc);
        assert!(sol.converged());
        let w = wrap.to_radians().min(std::f64::consts::PI);
        let k = sc.cuffs[0].k_pa_per_m;
        let f = sol.straps[0].force_n.norm();
        let u_formula = f / (k * 0.05 * 0.04 * (w + w.sin()) / 2.0);
        let u = sol.displacement_m().norm();
        // tolerance: discretisation (cells) and the O(u/r) nonlinearity of the exact gap
        assert!(
            rel(u, u_formula) < 5e-3,
            "wrap {wrap}: u {u:e} vs closed form {u_formula:e}"
        );
    }
}

#[test]
fn doubling_the_cells_changes_peak_and_force_by_under_two_percent_at_balanced() {
    for file in ["h3-shank.ron", "custom-shank.ron"] {
        let base = read_scene(&designs(file)).expect("shipped scene validates");
        let sol = solve(&base);
        // twice the cells in each direction of every cuff (4× the cells)
        let mut fine = base.clone();
        for c in &mut fine.cuffs {
            c.n_arc *= 2;
            c.n_axial *= 2;
        }
        let sol2 = solve(&fine);
        for (a, b) in sol.cuffs.iter().zip(&sol2.cuffs) {
            let dp = rel(a.metrics.peak_pa, b.metrics.peak_pa);
            let df = rel(a.metrics.normal_force_sum_n, b.metrics.normal_force_sum_n);
            assert!(
                dp < 0.02 && df < 0.02,
                "{file} {}: peak changes {dp:.4}, force {df:.4}",
                a.name
            );
        }
    }
}

#[test]
fn the_custom_conforming_scene_has_more_active_area_and_a_lower_peak() {
    let generic = solve(&read_scene(&designs("h3-shank.ron")).expect("valid"));
    let custom = solve(&read_scene(&designs("custom-shank.ron")).expect("valid"));
    assert!(generic.converged() && custom.converged());
    for (g, c) in generic.cuffs.iter().zip(&custom.cuffs) {
        assert!(
            c.metrics.active_area_fraction > g.metrics.active_area_fraction,
            "{}",
            g.name
        );
        assert!(c.metrics.peak_pa < g.metrics.peak_pa, "{}", g.name);
    }
}

#[test]
fn zero_tension_is_not_held_and_stays_finite() {
    let sc = scene(&one_cuff(70.0, 120.0, 180.0, 0.0, "Fast"));
    let sol = solve(&sc);
    assert!(!sol.held);
    assert!(sol.converged());
    // nothing pushes: the residual is round-off of the pose (Newton stops at its floor)
    assert!(
        sol.residual_n.is_finite() && sol.residual_n < 1e-9,
        "{}",
        sol.residual_n
    );
    let peak = sol.cuffs[0]
        .pressures_pa
        .iter()
        .fold(0.0_f64, |m, p| m.max(*p));
    // the limb rests at first contact: what pressure there is, is the overlap's round-off
    // (1e-17 m on a foam of 8e7 Pa/m is ~1e-9 Pa)
    assert!(
        sol.cuffs[0].pressures_pa.iter().all(|p| p.is_finite()) && peak < 1e-6,
        "peak {peak} Pa"
    );
}

#[test]
fn first_contact_is_exact() {
    // Shell radius 70, foam 6 → foam radius 64 around a 50 mm limb, mounted so the apex touches:
    // moving along the pull must not change the contact (first contact at s ≈ 0), and a
    // stand-off of 2 mm moves the limb exactly 2 mm (to the nearest cell centre).
    let text = one_cuff(70.0, 120.0, 180.0, 10.0, "Cells(arc: 301, axial: 4)");
    let sol = solve(&scene(&text));
    assert!(
        sol.placement_m.norm() < 1e-12,
        "placement {:?}",
        sol.placement_m
    );
    let sol2 = solve(&scene(
        &text.replace("wrap_angle_deg", "standoff_mm: 2.0, wrap_angle_deg"),
    ));
    assert!(
        (sol2.placement_m.x + 0.002).abs() < 1e-12,
        "placement {:?}",
        sol2.placement_m
    );
    // the solved state does not depend on where the limb started
    assert!(
        (sol.pose.translation() - sol2.pose.translation() - Vec3::new(0.002, 0.0, 0.0)).norm()
            < 1e-9
    );
}
