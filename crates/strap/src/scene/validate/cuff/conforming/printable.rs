//! The printable checks of a rectified conforming surface (`R − r = s + ρ + f`, module docs of
//! [`cuff_geometry::rectify`]), each naming the control to change:
//!
//! * **Not into bone.** At every place of a lattice over the wrap and width (and at each
//!   relief's and reduction's centre) the press-in `−(R − r)` stays under the foam stack plus
//!   the tissue there: the skin-to-bone distance along the skin's inward normal on a limb with
//!   bones (the whole radius where the ray meets no bone), a tissue layer's thickness without
//!   bones, nothing on a bare rigid limb. Deeper, and the shell would stand in the bone (or, on a
//!   rigid limb, in the skin). The control pressing deepest there is named.
//! * **No fold.** [`cuff_geometry::fold::tightest_fold`] with the offset `T = h_foam +
//!   t_shell` (the shell's outer face). The message gives the control's least size for its
//!   depth from its profile's greatest concave curvature, ignoring the skin's own:
//!   a relief `D π²/(2a²) ≤ 1/T`, i.e. `a ≥ π √(|D| T / 2)`; a reduction's taper (as an arc
//!   length) the same with `τ` for `a`; the wrap flare `2F/L² ≤ 1/T`, `L ≥ √(2 F T)`.

use super::super::super::check::Check;
use super::super::super::limb::LimbSpec;
use super::super::CuffSite;
use crate::error::SceneError;
use cuff_geometry::conforming::ConformingSurface;
use cuff_geometry::fold::{tightest_fold, FoldDirection};
use cuff_geometry::rectify::tissue_at;

/// Lattice of the press-in check: samples round the wrap and along the width, edges included.
const PRESS_SAMPLES: (usize, usize) = (73, 9);
/// Step of the central differences that find which control curves most at a fold (m, rad).
const BLAME_STEP: f64 = 1e-4;

/// A control of a conforming shell, by its place in the file.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Control {
    Relief(usize),
    Reduction(usize),
    WrapFlare,
    EndFlare,
}

/// The parts of `R − r` at `(θ, z)`: each relief's and reduction's, and the flare's.
fn parts(surface: &ConformingSurface, theta: f64, z: f64) -> Vec<(Control, f64)> {
    let p = surface.control_parts(theta, z);
    let reliefs = p.reliefs_m.iter().enumerate();
    let reductions = p.reductions_m.iter().enumerate();
    reliefs
        .map(|(k, v)| (Control::Relief(k), *v))
        .chain(reductions.map(|(k, v)| (Control::Reduction(k), *v)))
        .chain([
            (Control::WrapFlare, p.wrap_flare_m),
            (Control::EndFlare, p.end_flare_m),
        ])
        .collect()
}

/// The places the press-in check visits: `(θ, z)`.
fn press_places(surface: &ConformingSurface) -> Vec<(f64, f64)> {
    let (na, nz) = PRESS_SAMPLES;
    let (theta0, _) = surface.edge_angles();
    let half = 0.5 * surface.width_m;
    let mut at: Vec<(f64, f64)> = (0..nz)
        .flat_map(|j| (0..na).map(move |i| (i, j)))
        .map(|(i, j)| {
            (
                theta0 + surface.wrap_rad * i as f64 / (na - 1) as f64,
                surface.z_centre_m - half + surface.width_m * j as f64 / (nz - 1) as f64,
            )
        })
        .collect();
    for k in &surface.reliefs {
        at.push((
            surface.facing_rad + k.arc_rad,
            surface.z_centre_m + k.axial_m,
        ));
    }
    for r in &surface.rectification.reductions {
        let lo = r.band.from_m.unwrap_or(-half).max(-half);
        let hi = r.band.to_m.unwrap_or(half).min(half);
        let arc = r
            .arc_rad
            .clamp(-0.5 * surface.wrap_rad, 0.5 * surface.wrap_rad);
        at.push((
            surface.facing_rad + arc,
            surface.z_centre_m + 0.5 * (lo + hi),
        ));
    }
    at
}

/// No place pressed deeper than the foam stack and the tissue there (module docs).
pub(super) fn check_press_in(
    ck: &Check<'_>,
    g: &str,
    surface: &ConformingSurface,
    limb: &LimbSpec,
    at: &CuffSite,
) -> Result<(), SceneError> {
    let foam = at.foam_thickness_m;
    // the place pressed furthest past what the foam and tissue there allow
    type Place = (f64, f64, f64, f64, Vec<(Control, f64)>);
    let mut worst: Option<Place> = None;
    for (theta, z) in press_places(surface) {
        let ps = parts(surface, theta, z);
        let press = -(surface.standoff_m + ps.iter().map(|(_, v)| v).sum::<f64>());
        let tissue = if !limb.bones.is_empty() {
            tissue_at(&limb.surface, &limb.bones, theta, z)
                .unwrap_or_else(|| limb.surface.radius_at(theta, z).r_m)
        } else {
            limb.tissue.as_ref().map_or(0.0, |l| l.thickness_m)
        };
        let excess = press - (foam + tissue);
        if excess >= 0.0 && worst.as_ref().is_none_or(|w| excess > w.2 - (foam + w.3)) {
            worst = Some((theta, z, press, tissue, ps));
        }
    }
    let Some((theta, z, press, tissue, ps)) = worst else {
        return Ok(());
    };
    // the control pressing deepest here (the standoff alone is under the foam)
    let worst = ps
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(Control::WrapFlare, |p| p.0);
    let (field, depth) = match worst {
        Control::Relief(k) => (
            format!("{g}.relief[{k}].depth_mm"),
            surface.reliefs[k].depth_m,
        ),
        Control::Reduction(k) => (
            format!("{g}.reduction[{k}].depth_mm"),
            surface.rectification.reductions[k].depth_m,
        ),
        Control::WrapFlare | Control::EndFlare => (format!("{g}.standoff_mm"), surface.standoff_m),
    };
    let what = if limb.bones.is_empty() {
        "the shell would stand in the limb"
    } else {
        "the shell would stand in the bone"
    };
    Err(ck.err(
        field,
        format!("{}", depth * 1e3),
        format!(
            "at {:.1}° from the facing, {:.1} mm from the mid-plane the surface presses {:.2} mm into the skin (standoff, reliefs and reductions together), but the foam stack ({:.2} mm) and the tissue there ({:.2} mm) allow less than {:.2} mm: {what}; make it shallower",
            (theta - surface.facing_rad).to_degrees(),
            (z - surface.z_centre_m) * 1e3,
            press * 1e3,
            foam * 1e3,
            tissue * 1e3,
            (foam + tissue) * 1e3
        ),
    ))
}

/// No fold of the shell's offset made by a control (module docs).
pub(super) fn check_folds(
    ck: &Check<'_>,
    g: &str,
    surface: &ConformingSurface,
    at: &CuffSite,
) -> Result<(), SceneError> {
    let t = at.foam_thickness_m + at.shell_thickness_m;
    let Some(site) = tightest_fold(surface, t) else {
        return Ok(());
    };
    let (theta, z) = (
        surface.facing_rad + site.arc_rad,
        surface.z_centre_m + site.axial_m,
    );
    // the control bending most concavely there: the largest second difference of its part
    let h = BLAME_STEP;
    let step = |s: f64| match site.direction {
        FoldDirection::Around => {
            parts(surface, theta + s / surface.limb.radius_at(theta, z).r_m, z)
        }
        FoldDirection::Along => parts(surface, theta, z + s),
    };
    let (lo, mid, hi) = (step(-h), step(0.0), step(h));
    let worst = (0..mid.len())
        .max_by(|&a, &b| {
            let d2 = |k: usize| lo[k].1 - 2.0 * mid[k].1 + hi[k].1;
            d2(a).total_cmp(&d2(b))
        })
        .map_or(Control::WrapFlare, |k| mid[k].0);
    let t_mm = t * 1e3;
    let place = format!(
        "the shell's offset (foam + shell, {t_mm:.1} mm) folds at {:.1}° from the facing, {:.1} mm from the mid-plane: the surface's radius of curvature {} there is {:.1} mm, under {t_mm:.1} mm",
        site.arc_rad.to_degrees(),
        site.axial_m * 1e3,
        match site.direction {
            FoldDirection::Around => "round the arc",
            FoldDirection::Along => "along the axis",
        },
        site.radius_m * 1e3
    );
    let least = |depth_m: f64| std::f64::consts::PI * (0.5 * depth_m.abs() * t).sqrt() * 1e3;
    let (field, value, fix) = match worst {
        Control::Relief(k) => {
            let r = &surface.reliefs[k];
            (
                format!("{g}.relief[{k}].radius_mm"),
                r.radius_m * 1e3,
                format!("widen it: at its depth the radius must be at least π √(|depth| T / 2) = {:.1} mm", least(r.depth_m)),
            )
        }
        Control::Reduction(k) => {
            let r = &surface.rectification.reductions[k];
            let radius = surface.limb.radius_at(theta, z).r_m;
            match site.direction {
                FoldDirection::Around => (
                    format!("{g}.reduction[{k}].taper_deg"),
                    r.taper_rad.to_degrees(),
                    format!("lengthen the taper: at its depth it must be at least π √(|depth| T / 2) = {:.1} mm of arc, {:.1}° here", least(r.depth_m), (least(r.depth_m) * 1e-3 / radius).to_degrees()),
                ),
                FoldDirection::Along => (
                    format!("{g}.reduction[{k}].taper_mm"),
                    r.band.taper_m * 1e3,
                    format!("lengthen the taper: at its depth it must be at least π √(|depth| T / 2) = {:.1} mm", least(r.depth_m)),
                ),
            }
        }
        Control::WrapFlare | Control::EndFlare => {
            let (flare, stem) = match worst {
                Control::WrapFlare => (surface.rectification.wrap_flare, "wrap_flare"),
                _ => (surface.rectification.end_flare, "end_flare"),
            };
            let f = flare.map_or((0.0, 0.0), |f| (f.lift_m, f.length_m));
            (
                format!("{g}.{stem}_length_mm"),
                f.1 * 1e3,
                format!(
                    "lengthen the roll: for its lift it must be at least √(2 lift T) = {:.1} mm",
                    (2.0 * f.0 * t).sqrt() * 1e3
                ),
            )
        }
    };
    Err(ck.err(field, format!("{value:.3}"), format!("{place}; {fix}")))
}
