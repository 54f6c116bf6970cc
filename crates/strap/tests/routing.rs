//! The strap's load: Jacobian against finite differences, force against the wrap geometry.

use cuff_geometry::math::Vec6;
use cuff_geometry::pose::Pose;
use cuff_strap::routing::{anchors, skin_pressure_pa, strap_load};
use cuff_strap::scene::Scene;

fn scene(limb: &str, wrap: f64, facing: f64) -> Scene {
    Scene::from_str_named(
        &format!(
            r#"Scene(
                limb: Limb(length_mm: 400.0, sections: [{limb}]),
                cuffs: [Cuff(name: "c", axial_mm: 250.0, width_mm: 40.0, shell_radius_mm: 72.0,
                             wrap_angle_deg: {wrap}, facing_angle_deg: {facing},
                             foam: [(material: "EVA", thickness_mm: 5.0)])],
                straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2)],
                fidelity: Fast,
            )"#
        ),
        "routing.ron",
    )
    .expect("valid scene")
}

#[test]
fn strap_jacobian_matches_finite_differences() {
    for (limb, wrap, facing) in [
        ("(axial_mm: 0.0, radius_mm: 52.0)", 120.0, 180.0),
        ("(axial_mm: 0.0, semi_axes_mm: (58.0, 50.0)), (axial_mm: 400.0, semi_axes_mm: (54.0, 47.0))", 150.0, 160.0),
    ] {
        let sc = scene(limb, wrap, facing);
        let cuff = &sc.cuffs[0];
        let pose = Pose { q: Vec6::new(-0.003, 0.001, 0.0, 0.004, -0.002, 0.0) };
        let load = strap_load(&sc.limb, cuff, 39.2, &pose).expect("routable");
        let h = [1e-7, 1e-7, 1e-7, 1e-6, 1e-6, 1e-6];
        for j in 0..6 {
            let mut qp = pose;
            let mut qm = pose;
            qp.q[j] += h[j];
            qm.q[j] -= h[j];
            let fd = (strap_load(&sc.limb, cuff, 39.2, &qp).expect("routable").wrench - strap_load(&sc.limb, cuff, 39.2, &qm).expect("routable").wrench) / (2.0 * h[j]);
            for i in 0..6 {
                let a = load.jacobian[(i, j)];
                assert!((fd[i] - a).abs() < 1e-5 * (1.0 + fd.abs().max()), "J[{i},{j}] analytic {a} vs fd {}", fd[i]);
            }
        }
    }
}

#[test]
fn frictionless_wrap_pulls_with_both_end_tensions() {
    // Circular limb centred: by symmetry the net pull is along the facing direction, and its
    // magnitude is T |t_A + t_B| = 2 T cos(β), β the half-angle between the two legs.
    let sc = scene("(axial_mm: 0.0, radius_mm: 52.0)", 120.0, 180.0);
    let cuff = &sc.cuffs[0];
    let load = strap_load(&sc.limb, cuff, 39.2, &Pose::default()).expect("routable");
    assert!(load.force_n.y.abs() < 1e-12 && load.force_n.x < 0.0);
    let (a, b) = anchors(cuff);
    let leg_a = (a - load.tangent_points[0]).normalize();
    let leg_b = (b - load.tangent_points[1]).normalize();
    let expected = 39.2 * (leg_a + leg_b).norm();
    assert!((load.force_n.norm() - expected).abs() < 1e-12 * expected);
    // each tangent point is on the limb and its leg is perpendicular to the radius there
    for (t, leg) in load.tangent_points.iter().zip([leg_a, leg_b]) {
        assert!((t.norm() - 0.052).abs() < 1e-14);
        assert!(t.dot(&leg).abs() < 1e-12);
    }
    // skin pressure T / (w R)
    let p = skin_pressure_pa(&sc.limb, cuff, &sc.straps[0], 39.2);
    assert!((p - 39.2 / (0.04 * 0.052)).abs() < 1e-9 * p);
}
