//! A cuff: its shell (width, radius or shape, wall, wrap, facing, standoff, edge flare), its
//! foam stack and pressure law, where it mounts on the limb, and its cell counts.
//!
//! A cuff gives exactly one of `shell_radius_mm` (a circular-arc shell) and `shape` (a
//! conforming shell, [`conforming`]).
//!
//! Mount of an arc shell: the foam apex sits `standoff` outside the widest limb section under
//! the cuff, in the facing direction `d = (cos φ, sin φ)`: the foam circle's centre is
//! `c = d (ρ_max + standoff − R_f)` with `R_f = R_shell − Σ h_foam`. A conforming shell needs no
//! mount: its foam surface is placed about the limb axis by construction, and its
//! [`CuffSpec::surface`] is its equivalent arc (centre on the axis, the mean radius).

use super::check::Check;
use super::layer::{validate_law, validate_layer, validate_viscous};
use super::limb::LimbSpec;
use super::{
    cell_counts_for_size, ANGLE_DEG, CUFF_WIDTH_MM, MAX_CELLS_PER_DIRECTION, SHELL_RADIUS_MM,
    SHELL_THICKNESS_MM, STANDOFF_MM, WRAP_ANGLE_DEG,
};
use crate::error::SceneError;
use crate::scene::file::{CuffFile, Resolution, SceneFile};
use crate::scene::spec::{CuffSpec, ShellShape};
use cuff_foundation::ladder::nonlinear::{NonlinearLayer, SeriesStack, StressStrainLaw};
use cuff_foundation::ladder::winkler::spring_law::SpringLaw;
use cuff_foundation::ladder::winkler::viscous::ViscousLayer;
use cuff_foundation::material::Layer;
use cuff_foundation::stack::Stack;
use cuff_foundation::Model;
use cuff_geometry::cuff_grid::CuffSurface;
use cuff_geometry::math::Vec2;

mod conforming;

/// Default shell wall thickness (mm).
const DEFAULT_SHELL_THICKNESS_MM: f64 = 4.0;

/// Validate cuff `i` of `raw` against the limb and the cuffs validated before it.
pub(crate) fn validate_cuff(
    ck: &Check<'_>,
    raw: &SceneFile,
    i: usize,
    c: &CuffFile,
    limb: &LimbSpec,
    earlier: &[CuffSpec],
) -> Result<CuffSpec, SceneError> {
    let f = format!("cuffs[{i}]");
    if c.name.trim().is_empty() {
        return Err(ck.err(format!("{f}.name"), "\"\"", "give the cuff a name"));
    }
    if earlier.iter().any(|o| o.name == c.name) {
        return Err(ck.err(
            format!("{f}.name"),
            format!("{:?}", c.name),
            "cuff names must be unique",
        ));
    }
    let Shell {
        width_m,
        shell_thickness_mm,
        shell_thickness_m,
        wrap_deg,
        facing_deg,
    } = validate_shell(ck, &f, c)?;
    let z0 = c.axial_mm - 0.5 * c.width_mm;
    let z1 = c.axial_mm + 0.5 * c.width_mm;
    let half_wrap = 0.5 * wrap_deg.to_radians();
    let facing = facing_deg.to_radians();
    limb.check_cuff_span(
        ck,
        &f,
        c.axial_mm,
        (z0, z1),
        (facing - half_wrap, facing + half_wrap),
    )?;
    let model = c.model.or(raw.model).unwrap_or_default();
    if model == Model::SoftTissue && limb.soft_tissue.is_none() {
        return Err(ck.err(
            format!("{f}.model"),
            "SoftTissue",
            "the soft-tissue rung needs tissue over bone: give the limb `bones: [...]` and a `tissue: (youngs_modulus_kpa: .., poisson: ..)` block, or use another model",
        ));
    }
    let foam = validate_foam(ck, &f, c, limb, model)?;
    let edge_flare_m = validate_edge_flare(ck, &f, c, shell_thickness_mm)?;
    let site = CuffSite {
        facing_rad: facing_deg.to_radians(),
        wrap_rad: wrap_deg.to_radians(),
        z_centre_m: c.axial_mm * 1e-3,
        width_m,
        foam_thickness_m: foam.layers.thickness_m(),
        shell_thickness_m,
    };
    let (surface, shape) = match (c.shell_radius_mm, &c.shape) {
        (Some(_), Some(_)) => {
            return Err(ck.err(
                format!("{f}.shape"),
                "Conforming(..)",
                "give either shell_radius_mm (a circular-arc shell) or shape (a conforming shell), not both",
            ))
        }
        (None, None) => {
            return Err(ck.err(
                format!("{f}.shell_radius_mm"),
                "(missing)",
                "give shell_radius_mm (a circular-arc shell) or shape: Conforming(standoff_mm: 0.0) (a shell that follows the limb)",
            ))
        }
        (Some(r), None) => arc_shell(ck, &f, c, r, limb, &site)?,
        (None, Some(shape)) => conforming::conforming_shell(ck, &f, c, shape, limb, &site)?,
    };
    let (n_arc, n_axial) = validate_cells(ck, raw.fidelity, &surface)?;
    let spec = CuffSpec {
        name: c.name.clone(),
        surface,
        shape,
        shell_thickness_m,
        foam: foam.layers,
        k_pa_per_m: foam.k_pa_per_m,
        model,
        spring: foam.spring,
        edge_flare_m,
        n_arc,
        n_axial,
        clamp_strap: None,
        viscous: foam.viscous,
    };
    if spec.conforming().is_some() {
        // the free-form surface's radius must stay positive at every cell
        spec.grid()
            .and_then(|_| {
                spec.conforming()
                    .map_or(Ok(()), |s| s.edge_points(0.0).map(|_| ()))
            })
            .map_err(|e| ck.err(format!("{f}.shape"), "Conforming(..)", e.to_string()))?;
    }
    Ok(spec)
}

/// Where a cuff sits and how much foam it has (SI), shared by both shell shapes.
pub(super) struct CuffSite {
    pub(super) facing_rad: f64,
    pub(super) wrap_rad: f64,
    pub(super) z_centre_m: f64,
    pub(super) width_m: f64,
    pub(super) foam_thickness_m: f64,
    pub(super) shell_thickness_m: f64,
}

/// A circular-arc shell of inner radius `radius_mm`, mounted (module docs).
fn arc_shell(
    ck: &Check<'_>,
    f: &str,
    c: &CuffFile,
    radius_mm: f64,
    limb: &LimbSpec,
    at: &CuffSite,
) -> Result<(CuffSurface, ShellShape), SceneError> {
    let shell_radius_m =
        ck.length_mm(format!("{f}.shell_radius_mm"), radius_mm, &SHELL_RADIUS_MM)?;
    let standoff_m = match c.standoff_mm {
        Some(s) => {
            ck.bounded(
                format!("{f}.standoff_mm"),
                s,
                &STANDOFF_MM,
                "must be a finite length in mm",
            )? * 1e-3
        }
        None => 0.0,
    };
    let foam_radius_m = shell_radius_m - at.foam_thickness_m;
    // both terms are finite and bounded (their ranges): `<=` is the negation of `>`
    if foam_radius_m <= 0.0 {
        return Err(ck.err(
            format!("{f}.shell_radius_mm"),
            radius_mm,
            format!(
                "must exceed the total foam thickness ({} mm)",
                at.foam_thickness_m * 1e3
            ),
        ));
    }
    let half_width = 0.5 * at.width_m;
    let rho = limb.surface.max_radius_towards(
        at.z_centre_m - half_width,
        at.z_centre_m + half_width,
        at.facing_rad,
    );
    let dir = Vec2::new(at.facing_rad.cos(), at.facing_rad.sin());
    let surface = CuffSurface {
        centre_m: dir * (rho + standoff_m - foam_radius_m),
        foam_radius_m,
        facing_rad: at.facing_rad,
        wrap_rad: at.wrap_rad,
        z_centre_m: at.z_centre_m,
        width_m: at.width_m,
    };
    Ok((
        surface,
        ShellShape::Arc {
            radius_m: shell_radius_m,
        },
    ))
}

/// A cuff's shell, its numbers in range.
struct Shell {
    width_m: f64,
    /// As written (or the default), for the flare's limit.
    shell_thickness_mm: f64,
    shell_thickness_m: f64,
    wrap_deg: f64,
    facing_deg: f64,
}

/// The shell's width, wall, wrap and facing, each in its range.
fn validate_shell(ck: &Check<'_>, f: &str, c: &CuffFile) -> Result<Shell, SceneError> {
    let width_m = ck.length_mm(format!("{f}.width_mm"), c.width_mm, &CUFF_WIDTH_MM)?;
    let shell_thickness_mm = c.shell_thickness_mm.unwrap_or(DEFAULT_SHELL_THICKNESS_MM);
    let shell_thickness_m = ck.length_mm(
        format!("{f}.shell_thickness_mm"),
        shell_thickness_mm,
        &SHELL_THICKNESS_MM,
    )?;
    let wrap_deg = ck.bounded(
        format!("{f}.wrap_angle_deg"),
        c.wrap_angle_deg,
        &WRAP_ANGLE_DEG,
        "must lie in (0, 360) degrees",
    )?;
    let facing_deg = ck.bounded(
        format!("{f}.facing_angle_deg"),
        c.facing_angle_deg,
        &ANGLE_DEG,
        "must be a finite angle in degrees",
    )?;
    Ok(Shell {
        width_m,
        shell_thickness_mm,
        shell_thickness_m,
        wrap_deg,
        facing_deg,
    })
}

/// A cuff's validated foam: its layers, their series stiffness with the tissue, its law.
#[derive(Debug)]
struct FoamSpec {
    layers: Vec<Layer>,
    k_pa_per_m: f64,
    spring: SpringLaw,
    viscous: Option<Vec<ViscousLayer>>,
}

/// The foam layers (≥ 1), the Winkler modulus `k = 1 / Σ h_i/M_i` of foam and tissue in series,
/// and the Winkler rung's pressure law: linear `k`, or the tabulated nonlinear stack when a
/// foam or tissue layer has a law (then only the Winkler rung, or `Auto`, may solve it).
fn validate_foam(
    ck: &Check<'_>,
    f: &str,
    c: &CuffFile,
    limb: &LimbSpec,
    model: Model,
) -> Result<FoamSpec, SceneError> {
    if c.foam.is_empty() {
        return Err(ck.err(
            format!("{f}.foam"),
            "[]",
            "give at least one foam layer, e.g. (material: \"EVA\", thickness_mm: 5.0)",
        ));
    }
    let mut layers = Vec::with_capacity(c.foam.len());
    for (j, l) in c.foam.iter().enumerate() {
        layers.push(validate_layer(ck, &format!("{f}.foam[{j}]"), l)?);
    }
    let stack: Vec<Layer> = layers.iter().chain(limb.tissue.iter()).copied().collect();
    let k_pa_per_m = stack
        .series_stiffness()
        .map_err(|e| ck.err(format!("{f}.foam"), "(stack)", e.to_string()))?;
    let mut laws = Vec::with_capacity(layers.len());
    let mut viscosities = Vec::with_capacity(layers.len());
    for (j, (lf, layer)) in c.foam.iter().zip(&layers).enumerate() {
        let field = format!("{f}.foam[{j}]");
        laws.push(validate_law(
            ck,
            &field,
            lf.law.as_ref(),
            &layer.material(),
        )?);
        viscosities.push(validate_viscous(ck, &field, lf.viscous.as_ref(), &laws[j])?);
    }
    let viscous = (viscosities.iter().any(Option::is_some) || limb.tissue_viscosity.is_some())
        .then(|| {
            let foam = layers
                .iter()
                .zip(&viscosities)
                .map(|(&layer, &viscosity)| ViscousLayer { layer, viscosity });
            let tissue = limb.tissue.iter().map(|&layer| ViscousLayer {
                layer,
                viscosity: limb.tissue_viscosity,
            });
            foam.chain(tissue).collect()
        });
    if viscous.is_some() && (laws.iter().any(Option::is_some) || limb.tissue_law.is_some()) {
        return Err(ck.err(
            format!("{f}.foam"),
            "(viscous with a nonlinear law)",
            "a stack with a viscous branch must be linear throughout (its foam layers' and the tissue's `law`): the viscous Winkler bed is solved for linear springs",
        ));
    }
    let spring = if laws.iter().any(|l| l.is_some()) || limb.tissue_law.is_some() {
        if !matches!(model, Model::Auto | Model::Winkler) {
            return Err(ck.err(format!("{f}.model"), format!("{model:?}"), "nonlinear layer laws are solved on the Winkler rung in scenes: use model Winkler or Auto"));
        }
        let as_nonlinear = |layer: &Layer, law: &Option<StressStrainLaw>| NonlinearLayer {
            law: law.clone().unwrap_or(StressStrainLaw::Linear {
                modulus_pa: layer.constrained_modulus_pa(),
            }),
            thickness_m: layer.thickness_m,
        };
        let mut nonlinear: Vec<NonlinearLayer> = layers
            .iter()
            .zip(&laws)
            .map(|(l, law)| as_nonlinear(l, law))
            .collect();
        if let Some(t) = &limb.tissue {
            nonlinear.push(as_nonlinear(t, &limb.tissue_law));
        }
        SpringLaw::from_stack(&SeriesStack { layers: nonlinear }, stack.thickness_m())
    } else {
        SpringLaw::Linear { k_pa_per_m }
    };
    Ok(FoamSpec {
        layers,
        k_pa_per_m,
        spring,
        viscous,
    })
}

/// The edge flare radius (m): in `[0, min(width/2, shell thickness))`, 0 when not given.
fn validate_edge_flare(
    ck: &Check<'_>,
    f: &str,
    c: &CuffFile,
    shell_thickness_mm: f64,
) -> Result<f64, SceneError> {
    let limit = (0.5 * c.width_mm).min(shell_thickness_mm);
    match c.edge_flare_mm {
        None => Ok(0.0),
        Some(r) if r.is_finite() && r >= 0.0 && r < limit => Ok(r * 1e-3),
        Some(r) => Err(ck.err(
            format!("{f}.edge_flare_mm"),
            r,
            format!("the flare radius must lie in [0, {limit}) mm: under half the width and under the shell thickness (the shell's edge rolls round it)"),
        )),
    }
}

/// The cuff's cell counts: the file's explicit `Cells`, or the preset's cell size on this
/// surface; each in `1..=MAX_CELLS_PER_DIRECTION`.
fn validate_cells(
    ck: &Check<'_>,
    resolution: Resolution,
    surface: &CuffSurface,
) -> Result<(usize, usize), SceneError> {
    let (n_arc, n_axial) = match resolution {
        Resolution::Cells { arc, axial } => (arc, axial),
        preset => cell_counts_for_size(surface, preset.fidelity().cuff_cell_size_m()),
    };
    for (name, n) in [("arc", n_arc), ("axial", n_axial)] {
        if n == 0 || n > MAX_CELLS_PER_DIRECTION {
            return Err(ck.err(
                format!("fidelity.Cells.{name}"),
                n,
                format!("cell counts must lie in 1..={MAX_CELLS_PER_DIRECTION}"),
            ));
        }
    }
    Ok((n_arc, n_axial))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::validate::fixture;

    #[test]
    fn cells_come_from_the_preset_or_the_file_and_are_range_checked() {
        let (_, scene) = fixture::scene();
        let ck = Check { file: "t.ron" };
        let surface = &scene.cuffs[0].surface;
        let (a, z) = validate_cells(&ck, Resolution::Fast, surface).expect("preset");
        assert!(a >= 8 && z >= 2);
        let cells = Resolution::Cells { arc: 3, axial: 1 };
        assert_eq!(
            validate_cells(&ck, cells, surface).expect("explicit"),
            (3, 1)
        );
        let zero = Resolution::Cells { arc: 3, axial: 0 };
        let e = validate_cells(&ck, zero, surface).expect_err("zero cells");
        assert_eq!(e.field(), Some("fidelity.Cells.axial"));
    }

    #[test]
    fn a_conforming_shell_sits_about_the_limb_axis_with_its_mean_radius() {
        let (mut raw, _) = fixture::scene();
        raw.cuffs[0].shell_radius_mm = None;
        raw.cuffs[0].shape = Some(crate::scene::file::ShapeFile::conforming(0.5));
        let scene = crate::scene::validate(&raw, "t.ron").expect("valid");
        let c = &scene.cuffs[0];
        assert!(c.conforming().is_some());
        assert_eq!(c.surface.centre_m, Vec2::zeros());
        // the fixture's limb is a 50 mm circle under 5 mm of EVA
        assert!((c.surface.foam_radius_m - 0.0505).abs() < 1e-15);
        assert!((c.shell_radius_m() - 0.0555).abs() < 1e-15);
        let g = c.grid().expect("grid");
        assert_eq!(g.cells.len(), c.n_arc * c.n_axial);
    }

    #[test]
    fn the_edge_flare_stays_under_half_the_width_and_the_shell_wall() {
        let (raw, _) = fixture::scene();
        let ck = Check { file: "t.ron" };
        let mut c = raw.cuffs[0].clone();
        assert_eq!(
            validate_edge_flare(&ck, "cuffs[0]", &c, 4.0).expect("none"),
            0.0
        );
        c.edge_flare_mm = Some(3.9);
        assert!(
            (validate_edge_flare(&ck, "cuffs[0]", &c, 4.0).expect("inside") - 3.9e-3).abs() < 1e-15
        );
        c.edge_flare_mm = Some(4.0);
        let e = validate_edge_flare(&ck, "cuffs[0]", &c, 4.0).expect_err("at the wall");
        assert!(e.to_string().contains("[0, 4) mm"), "{e}");
    }

    #[test]
    fn a_nonlinear_foam_on_an_elastic_rung_is_refused() {
        let (raw, scene) = fixture::scene();
        let ck = Check { file: "t.ron" };
        let limb = crate::scene::validate::limb::validate_limb(&ck, &raw.limb, None).expect("limb");
        let mut c = raw.cuffs[0].clone();
        c.foam[0].law = Some(crate::scene::file::LawFile::Densifying {
            densification_strain: 0.8,
        });
        let foam = validate_foam(&ck, "cuffs[0]", &c, &limb, Model::Auto).expect("Auto takes it");
        assert!(!matches!(foam.spring, SpringLaw::Linear { .. }));
        assert!((foam.k_pa_per_m - scene.cuffs[0].k_pa_per_m).abs() < 1e-9 * foam.k_pa_per_m);
        let e = validate_foam(&ck, "cuffs[0]", &c, &limb, Model::Pasternak).expect_err("refused");
        assert_eq!(e.field(), Some("cuffs[0].model"));
    }
}
