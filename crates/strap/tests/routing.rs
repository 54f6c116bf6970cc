//! The strap's load: Jacobians against finite differences in every tensioning mode, the capstan
//! law, the frictionless wrap force and the band's path length against independent geometry.

use cuff_geometry::math::Vec6;
use cuff_geometry::pose::Pose;
use cuff_strap::routing::{anchors, skin_pressure_pa, strap_load, Tensioning};
use cuff_strap::scene::Scene;
use std::f64::consts::PI;

fn scene(limb: &str, wrap: f64, facing: f64, strap_extra: &str) -> Scene {
    Scene::from_str_named(
        &format!(
            r#"Scene(
                limb: Limb(length_mm: 400.0, sections: [{limb}]),
                cuffs: [Cuff(name: "c", axial_mm: 250.0, width_mm: 40.0, shell_radius_mm: 72.0,
                             wrap_angle_deg: {wrap}, facing_angle_deg: {facing},
                             foam: [(material: "EVA", thickness_mm: 5.0)])],
                straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2 {strap_extra})],
                fidelity: Fast,
            )"#
        ),
        "routing.ron",
    )
    .expect("valid scene")
}

const CIRCLE: &str = "(axial_mm: 0.0, radius_mm: 52.0)";
const ELLIPSE: &str =
    "(axial_mm: 0.0, semi_axes_mm: (58.0, 50.0)), (axial_mm: 400.0, semi_axes_mm: (54.0, 47.0))";

#[test]
fn strap_jacobian_matches_finite_differences_in_every_mode() {
    let cases = [
        (
            CIRCLE,
            120.0,
            180.0,
            "",
            Tensioning::Tightening { pulled_n: 39.2 },
        ),
        (
            ELLIPSE,
            150.0,
            160.0,
            "",
            Tensioning::Tightening { pulled_n: 39.2 },
        ),
        (
            ELLIPSE,
            150.0,
            160.0,
            ", friction: 0.4",
            Tensioning::Tightening { pulled_n: 39.2 },
        ),
        (
            ELLIPSE,
            150.0,
            160.0,
            ", friction: 0.4, pulled_edge: Cw",
            Tensioning::Tightening { pulled_n: 39.2 },
        ),
        // stretched band (secured length shorter than the current path)
        (
            ELLIPSE,
            150.0,
            160.0,
            ", axial_stiffness_n: 3000.0",
            Tensioning::Fastened {
                t_a0_n: 30.0,
                t_b0_n: 25.0,
                length0_m: 0.25,
            },
        ),
    ];
    for (limb, wrap, facing, extra, mode) in cases {
        let sc = scene(limb, wrap, facing, extra);
        let cuff = &sc.cuffs[0];
        let strap = &sc.straps[0];
        let pose = Pose {
            q: Vec6::new(-0.003, 0.001, 0.0, 0.004, -0.002, 0.0),
        };
        let load = strap_load(&sc.limb, cuff, strap, mode, &pose).expect("routable");
        let h = [1e-7, 1e-7, 1e-7, 1e-6, 1e-6, 1e-6];
        for (j, hj) in h.iter().enumerate() {
            let mut qp = pose;
            let mut qm = pose;
            qp.q[j] += hj;
            qm.q[j] -= hj;
            let wp = strap_load(&sc.limb, cuff, strap, mode, &qp)
                .expect("routable")
                .wrench;
            let wm = strap_load(&sc.limb, cuff, strap, mode, &qm)
                .expect("routable")
                .wrench;
            let fd = (wp - wm) / (2.0 * h[j]);
            for i in 0..6 {
                let a = load.jacobian[(i, j)];
                assert!(
                    (fd[i] - a).abs() < 1e-5 * (1.0 + fd.abs().max()),
                    "{extra} J[{i},{j}] analytic {a} vs fd {}",
                    fd[i]
                );
            }
        }
    }
}

/// Independent geometry of a strap on a centred circle: the tangent points' polar angles.
fn circle_wrap(sc: &Scene) -> (f64, f64) {
    let cuff = &sc.cuffs[0];
    let (a, b) = anchors(cuff);
    let r = 0.052;
    let (ta, tb) = (
        a.y.atan2(a.x) + (r / a.norm()).acos(),
        b.y.atan2(b.x) - (r / b.norm()).acos(),
    );
    let mut phi = tb - ta;
    while phi <= 0.0 {
        phi += 2.0 * PI;
    }
    let legs = (a.norm().powi(2) - r * r).sqrt() + (b.norm().powi(2) - r * r).sqrt();
    (phi, legs + r * phi)
}

#[test]
fn capstan_tension_falls_as_exp_minus_mu_phi() {
    for (mu, edge) in [(0.3, "Ccw"), (0.6, "Cw"), (0.0, "Ccw")] {
        let sc = scene(
            CIRCLE,
            120.0,
            180.0,
            &format!(", friction: {mu}, pulled_edge: {edge}"),
        );
        let load = strap_load(
            &sc.limb,
            &sc.cuffs[0],
            &sc.straps[0],
            Tensioning::Tightening { pulled_n: 39.2 },
            &Pose::default(),
        )
        .expect("routable");
        let (phi, _) = circle_wrap(&sc);
        assert!(
            (load.wrap_angle_rad - phi).abs() < 1e-12,
            "Φ {} vs {phi}",
            load.wrap_angle_rad
        );
        let (pulled, far) = if edge == "Ccw" {
            (load.end_tensions_n[0], load.end_tensions_n[1])
        } else {
            (load.end_tensions_n[1], load.end_tensions_n[0])
        };
        assert_eq!(pulled, 39.2);
        assert!(
            (far - 39.2 * (-mu * phi).exp()).abs() < 1e-12 * 39.2,
            "μ {mu}: far end {far}"
        );
    }
}

#[test]
fn frictionless_wrap_pulls_with_two_t_sin_half_phi() {
    for (limb, wrap, facing) in [
        (CIRCLE, 120.0, 180.0),
        (ELLIPSE, 200.0, 150.0),
        (ELLIPSE, 60.0, 10.0),
    ] {
        let sc = scene(limb, wrap, facing, "");
        let cuff = &sc.cuffs[0];
        let load = strap_load(
            &sc.limb,
            cuff,
            &sc.straps[0],
            Tensioning::Tightening { pulled_n: 39.2 },
            &Pose::default(),
        )
        .expect("routable");
        let expected = 2.0 * 39.2 * (0.5 * load.wrap_angle_rad).sin();
        assert!(
            (load.force_n.norm() - expected).abs() < 1e-10 * expected,
            "{} vs {expected}",
            load.force_n.norm()
        );
    }
    // on the centred circle the pull is along the facing direction, and each leg is tangent
    let sc = scene(CIRCLE, 120.0, 180.0, "");
    let cuff = &sc.cuffs[0];
    let load = strap_load(
        &sc.limb,
        cuff,
        &sc.straps[0],
        Tensioning::Tightening { pulled_n: 39.2 },
        &Pose::default(),
    )
    .expect("routable");
    assert!(load.force_n.y.abs() < 1e-12 && load.force_n.x < 0.0);
    let (a, b) = anchors(cuff);
    for (t, anchor) in load.tangent_points.iter().zip([a, b]) {
        assert!((t.norm() - 0.052).abs() < 1e-14);
        assert!(t.dot(&(anchor - t)).abs() < 1e-12);
    }
    let p = skin_pressure_pa(&sc.limb, cuff, &sc.straps[0], 39.2);
    assert!((p - 39.2 / (0.04 * 0.052)).abs() < 1e-9 * p);
}

#[test]
fn band_length_and_tension_follow_the_geometry() {
    let sc = scene(CIRCLE, 120.0, 180.0, ", axial_stiffness_n: 2500.0");
    let (_, length) = circle_wrap(&sc);
    let l0 = 0.9 * length;
    let mode = Tensioning::Fastened {
        t_a0_n: 20.0,
        t_b0_n: 10.0,
        length0_m: l0,
    };
    let load = strap_load(
        &sc.limb,
        &sc.cuffs[0],
        &sc.straps[0],
        mode,
        &Pose::default(),
    )
    .expect("routable");
    assert!(
        (load.length_m - length).abs() < 1e-12,
        "{} vs {length}",
        load.length_m
    );
    let dt = 2500.0 * (length - l0) / l0;
    assert!((load.end_tensions_n[0] - (20.0 + dt)).abs() < 1e-9);
    assert!((load.end_tensions_n[1] - (10.0 + dt)).abs() < 1e-9);
    // a slack band pulls nothing
    let slack = Tensioning::Fastened {
        t_a0_n: 1.0,
        t_b0_n: 1.0,
        length0_m: 1.1 * length,
    };
    let load = strap_load(
        &sc.limb,
        &sc.cuffs[0],
        &sc.straps[0],
        slack,
        &Pose::default(),
    )
    .expect("routable");
    assert_eq!(load.end_tensions_n, [0.0, 0.0]);
    assert_eq!(load.force_n.norm(), 0.0);
}
