//! The rectification field: its values, C¹ continuity at the taper edges, derivatives against
//! finite differences, the exact reduction to the skin copy without controls, the fold check and
//! the thinnest-tissue search.

use super::*;
use crate::conforming::{ConformingSurface, Relief};
use crate::fold::{tightest_fold, FoldDirection};
use crate::limb::bones::{Bone, BoneSection};
use crate::limb::Station;

fn ellipse() -> LimbSurface {
    let st = |z_m, a_m, b_m| Station { z_m, a_m, b_m };
    LimbSurface::new(0.4, vec![st(0.0, 0.05, 0.04), st(0.4, 0.06, 0.045)]).expect("limb")
}

fn circle(r: Real) -> LimbSurface {
    LimbSurface::new(
        0.4,
        vec![Station {
            z_m: 0.0,
            a_m: r,
            b_m: r,
        }],
    )
    .expect("limb")
}

fn surface(limb: LimbSurface, rectification: Rectification) -> ConformingSurface {
    ConformingSurface {
        limb,
        standoff_m: 0.001,
        reliefs: Vec::new(),
        rectification,
        facing_rad: PI,
        wrap_rad: 160f64.to_radians(),
        z_centre_m: 0.2,
        width_m: 0.04,
    }
}

/// A posterior reduction over the distal band, a wrap flare and an end flare.
fn rectified() -> Rectification {
    Rectification {
        reductions: vec![Reduction {
            arc_rad: 0.1,
            span_rad: 1.0,
            taper_rad: 0.5,
            band: AxialBand {
                from_m: None,
                to_m: Some(0.004),
                taper_m: 0.01,
            },
            depth_m: 0.002,
        }],
        wrap_flare: Some(WrapFlare {
            lift_m: 0.003,
            length_m: 0.015,
        }),
        end_flare: Some(WrapFlare {
            lift_m: 0.002,
            length_m: 0.008,
        }),
    }
}

#[test]
fn the_smooth_step_is_one_then_zero_c1_and_a_partition_of_unity() {
    let tau = 0.3;
    assert_eq!(smooth_step(-0.2, tau), (1.0, 0.0));
    assert_eq!(smooth_step(0.2, tau), (0.0, 0.0));
    assert!((smooth_step(0.0, tau).0 - 0.5).abs() < 1e-15);
    assert_eq!(smooth_step(Real::NAN, tau), (1.0, 0.0));
    let eps = 1e-9;
    for edge in [-0.5 * tau, 0.5 * tau] {
        let (a, b) = (smooth_step(edge - eps, tau), smooth_step(edge + eps, tau));
        assert!((a.0 - b.0).abs() < 1e-12, "value jumps at {edge}");
        assert!((a.1 - b.1).abs() < 1e-7, "slope jumps at {edge}");
    }
    for x in [-0.14, -0.07, 0.0, 0.03, 0.1] {
        assert!((smooth_step(x, tau).0 + smooth_step(-x, tau).0 - 1.0).abs() < 1e-15);
        let h = 1e-7;
        let fd = (smooth_step(x + h, tau).0 - smooth_step(x - h, tau).0) / (2.0 * h);
        assert!((smooth_step(x, tau).1 - fd).abs() < 1e-7, "{x}");
    }
}

#[test]
fn a_reduction_is_its_depth_inside_half_at_its_edge_and_nothing_past_its_taper() {
    let s = surface(ellipse(), rectified());
    let bare = surface(ellipse(), Rectification::default());
    let r = rectified().reductions[0];
    let centre = PI + r.arc_rad;
    let z_in = 0.2 - 0.01; // distal of the band's upper end less half its taper
    let dr = |t: Real, z: Real| s.radius_at(t, z).r_m - bare.radius_at(t, z).r_m;
    assert!((dr(centre, z_in) + 0.002).abs() < 1e-15);
    assert!((dr(centre + 0.5 * r.span_rad, z_in) + 0.001).abs() < 1e-15);
    assert_eq!(
        dr(centre + 0.5 * (r.span_rad + r.taper_rad) + 1e-6, z_in),
        0.0
    );
    assert!(
        (dr(centre, 0.204) + 0.001).abs() < 1e-15,
        "half at the band's end"
    );
    assert_eq!(dr(centre, 0.2095), 0.0, "nothing past the band's taper");
}

#[test]
fn the_wrap_flare_lifts_each_edge_by_its_lift_and_nothing_past_its_length() {
    let s = surface(ellipse(), rectified());
    let bare = surface(ellipse(), Rectification::default());
    let (lo, hi) = s.edge_angles();
    let dr = |t: Real| s.radius_at(t, 0.2).r_m - bare.radius_at(t, 0.2).r_m;
    assert!((dr(lo) - 0.003).abs() < 1e-15);
    assert!((dr(hi) - 0.003).abs() < 1e-15);
    let r_hi = bare.radius_at(hi, 0.2).r_m;
    assert!((dr(hi - 0.5 * 0.015 / r_hi) - 0.003 * 0.25).abs() < 1e-12);
    assert_eq!(dr(hi - 0.0151 / r_hi), 0.0);
}

#[test]
fn the_end_flare_lifts_each_axial_end_by_its_lift_and_nothing_past_its_length() {
    let s = surface(ellipse(), rectified());
    let bare = surface(ellipse(), Rectification::default());
    let centre = PI + 0.9; // clear of the reduction's sector and the wrap flare
    let dr = |z: Real| s.radius_at(centre, z).r_m - bare.radius_at(centre, z).r_m;
    // the cuff's ends are the mid-plane 0.2 m ± half the 40 mm width
    assert!((dr(0.22) - 0.002).abs() < 1e-15);
    assert!((dr(0.18) - 0.002).abs() < 1e-15);
    assert!(
        (dr(0.22 - 0.004) - 0.002 * 0.25).abs() < 1e-15,
        "F/4 at L/2"
    );
    assert!(
        (dr(0.18 + 0.004) - 0.002 * 0.25).abs() < 1e-15,
        "F/4 at L/2"
    );
    assert_eq!(dr(0.22 - 0.0081), 0.0);
    assert_eq!(dr(0.2), 0.0);
}

#[test]
fn the_rectified_radius_derivatives_match_finite_differences() {
    let mut s = surface(ellipse(), rectified());
    s.reliefs.push(Relief {
        arc_rad: -0.4,
        axial_m: 0.003,
        radius_m: 0.015,
        depth_m: 0.003,
    });
    let h = 1e-7;
    let (lo, _) = s.edge_angles();
    for (theta, z) in [
        (PI + 0.1, 0.19),
        (PI + 0.7, 0.2035),
        (PI - 0.45, 0.207),
        (lo + 0.05, 0.2),
        (lo + 0.2, 0.185),
        (PI + 0.55, 0.198),
        (PI + 0.9, 0.217),
        (PI + 0.9, 0.1815),
    ] {
        let r = s.radius_at(theta, z);
        let dth = (s.radius_at(theta + h, z).r_m - s.radius_at(theta - h, z).r_m) / (2.0 * h);
        let dz = (s.radius_at(theta, z + h).r_m - s.radius_at(theta, z - h).r_m) / (2.0 * h);
        assert!(
            (r.dr_dtheta_m - dth).abs() < 1e-8,
            "θ at {theta} {z}: {} vs {dth}",
            r.dr_dtheta_m
        );
        assert!(
            (r.dr_dz - dz).abs() < 1e-7,
            "z at {theta} {z}: {} vs {dz}",
            r.dr_dz
        );
    }
}

#[test]
fn the_field_is_c1_across_every_taper_edge() {
    let s = surface(ellipse(), rectified());
    let r = rectified().reductions[0];
    let centre = PI + r.arc_rad;
    let (lo, _) = s.edge_angles();
    let bare = surface(ellipse(), Rectification::default());
    let r_lo = bare.radius_at(lo, 0.2).r_m;
    // the field alone: `R` less the skin copy's
    let f = |t: Real, z: Real| {
        let (a, b) = (s.radius_at(t, z), bare.radius_at(t, z));
        (
            a.r_m - b.r_m,
            a.dr_dtheta_m - b.dr_dtheta_m,
            a.dr_dz - b.dr_dz,
        )
    };
    let eps = 1e-9;
    let edges_theta = [
        centre + 0.5 * (r.span_rad - r.taper_rad),
        centre + 0.5 * (r.span_rad + r.taper_rad),
        centre - 0.5 * (r.span_rad - r.taper_rad),
        lo + 0.015 / r_lo,
    ];
    for t in edges_theta {
        let (a, b) = (f(t - eps, 0.19), f(t + eps, 0.19));
        assert!((a.0 - b.0).abs() < 1e-12, "value at θ {t}");
        assert!((a.1 - b.1).abs() < 1e-7, "θ slope at θ {t}");
    }
    for z in [
        0.2 + 0.004 - 0.005,
        0.2 + 0.004 + 0.005,
        0.22 - 0.008,
        0.18 + 0.008,
    ] {
        let (a, b) = (f(centre, z - eps), f(centre, z + eps));
        assert!((a.0 - b.0).abs() < 1e-12, "value at z {z}");
        assert!((a.2 - b.2).abs() < 1e-6, "z slope at z {z}");
    }
}

#[test]
fn with_no_controls_or_zero_ones_it_is_exactly_the_skin_copy() {
    let bare = surface(ellipse(), Rectification::default());
    let mut zero = rectified();
    zero.reductions[0].depth_m = 0.0;
    zero.wrap_flare = Some(WrapFlare {
        lift_m: 0.0,
        length_m: 0.015,
    });
    zero.end_flare = Some(WrapFlare {
        lift_m: 0.0,
        length_m: 0.008,
    });
    let z = surface(ellipse(), zero);
    let (a, b) = (
        bare.grid(60, 8).expect("grid"),
        z.grid(60, 8).expect("grid"),
    );
    assert_eq!(a, b);
    assert_eq!(
        bare.nodes(30, 4).expect("nodes"),
        z.nodes(30, 4).expect("nodes")
    );
}

#[test]
fn two_equal_reductions_meeting_at_a_sector_edge_press_in_uniformly() {
    let side = |arc_rad| Reduction {
        arc_rad,
        span_rad: FRAC_PI_2,
        taper_rad: 0.6,
        band: AxialBand::WHOLE,
        depth_m: 0.002,
    };
    let s = surface(
        ellipse(),
        Rectification {
            reductions: vec![side(-0.25 * PI), side(0.25 * PI)],
            wrap_flare: None,
            end_flare: None,
        },
    );
    let bare = surface(ellipse(), Rectification::default());
    for t in [-0.5, -0.2, 0.0, 0.1, 0.29, 0.5] {
        let d = s.radius_at(PI + t, 0.2).r_m - bare.radius_at(PI + t, 0.2).r_m;
        assert!((d + 0.002).abs() < 1e-15, "{t}: {d}");
    }
}

use std::f64::consts::FRAC_PI_2;

#[test]
fn a_sharp_relief_folds_the_offset_and_a_gentle_one_or_the_skin_does_not() {
    let mut s = surface(circle(0.05), Rectification::default());
    assert_eq!(tightest_fold(&s, 0.01), None);
    s.reliefs.push(Relief {
        arc_rad: 0.0,
        axial_m: 0.0,
        radius_m: 0.02,
        depth_m: 0.002,
    });
    assert_eq!(
        tightest_fold(&s, 0.01),
        None,
        "gentle: curvature radius ≫ 10 mm"
    );
    s.reliefs[0] = Relief {
        radius_m: 0.006,
        depth_m: 0.004,
        ..s.reliefs[0]
    };
    let fold = tightest_fold(&s, 0.01).expect("folds");
    // the bump's concave foot: D π²/(2a²) = 548 /m against the circle's 20 /m
    assert!(fold.radius_m < 0.01 && fold.radius_m > 0.001, "{fold:?}");
    let mut flare = surface(circle(0.05), Rectification::default());
    flare.rectification.wrap_flare = Some(WrapFlare {
        lift_m: 0.004,
        length_m: 0.006,
    });
    let f = tightest_fold(&flare, 0.01).expect("a tight flare folds");
    assert_eq!(f.direction, FoldDirection::Around);
    // an end flare folds along the axis where 2F/L² > 1/T: 4 mm over 6 mm under 10 mm does,
    // 2 mm over 8 mm (2F/L² = 62.5 /m < 100 /m) does not
    let mut end = surface(circle(0.05), Rectification::default());
    end.rectification.end_flare = Some(WrapFlare {
        lift_m: 0.004,
        length_m: 0.006,
    });
    let f = tightest_fold(&end, 0.01).expect("a tight end flare folds");
    assert_eq!(f.direction, FoldDirection::Along);
    end.rectification.end_flare = Some(WrapFlare {
        lift_m: 0.002,
        length_m: 0.008,
    });
    assert_eq!(tightest_fold(&end, 0.01), None);
}

#[test]
fn the_thinnest_tissue_lies_towards_an_off_centre_bone() {
    let limb = circle(0.05);
    let sec = |z_m| BoneSection {
        z_m,
        centre_m: Vec2::new(0.02 * 0.6, 0.02 * 0.8),
        a_m: 0.01,
        b_m: 0.01,
    };
    let bones = vec![BoneShape::Sections(
        Bone::new("tibia", vec![sec(0.0), sec(0.4)]).expect("bone"),
    )];
    let (theta, t) = thinnest_tissue(&limb, &bones, (0.0, 2.0), 0.2, 64).expect("found");
    let expect = 0.8f64.atan2(0.6);
    assert!((theta - expect).abs() < 1e-6, "{theta} vs {expect}");
    assert!((t - 0.02).abs() < 1e-9, "{t}");
    assert_eq!(thinnest_tissue(&limb, &[], (0.0, 2.0), 0.2, 64), None);
}
