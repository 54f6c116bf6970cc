//! The limb: an analytic one (its length, its cross-sections — circles or ellipses — in
//! increasing axial order) or a scan loaded by [`super::scan`], and its optional soft tissue;
//! and the check that a cuff lies on it.
//!
//! The `tissue` block means one of two things. On a limb **with bones** it is the material of
//! the tissue between skin and bones ([`SoftTissue`]): its thickness is the skin-to-bone
//! distance, so `thickness_mm` is refused, and it is no layer of the foam stack. On a limb
//! **without bones** it is a uniform layer of `thickness_mm` in series with every cuff's foam.

use super::check::{section_axes, Check};
use super::layer::{layer_of, validate_law, validate_material};
use super::scan::{key_of, LoadedScan};
use super::{LIMB_LENGTH_MM, LIMB_RADIUS_MM};
use crate::error::SceneError;
use crate::scene::file::{LawFile, LimbFile, SectionFile, TissueFile};
use crate::scene::spec::SoftTissue;
use cuff_foundation::ladder::nonlinear::StressStrainLaw;
use cuff_foundation::material::Layer;
use cuff_geometry::limb::bones::BoneShape;
use cuff_geometry::limb::{LimbSurface, Station};

/// A validated limb, what the later stages need of it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LimbSpec {
    /// The surface through the stations (m).
    pub(crate) surface: LimbSurface,
    /// The soft-tissue layer of a limb without bones, in series with every cuff's foam.
    pub(crate) tissue: Option<Layer>,
    /// That layer's nonlinear law, `None` when linear or absent.
    pub(crate) tissue_law: Option<StressStrainLaw>,
    /// That layer's viscous branch, if it has one.
    pub(crate) tissue_viscosity: Option<cuff_foundation::material::Viscosity>,
    /// The tissue between skin and bones of a limb with bones.
    pub(crate) soft_tissue: Option<SoftTissue>,
    /// The axial span of the surface (mm), for the cuffs' placement checks.
    pub(crate) z_range_mm: (f64, f64),
    /// The bones inside it: an analytic limb's `bones`, a scan's other bodies.
    pub(crate) bones: Vec<BoneShape>,
}

impl LimbSpec {
    /// `Ok` when a cuff spanning `z ∈ [z0, z1]` mm and the angles `theta_rad` round the axis
    /// lies on the limb: within its span, and over no hole too large to bridge.
    pub(crate) fn check_cuff_span(
        &self,
        ck: &Check<'_>,
        f: &str,
        axial_mm: f64,
        (z0, z1): (f64, f64),
        theta_rad: (f64, f64),
    ) -> Result<(), SceneError> {
        let (lo, hi) = self.z_range_mm;
        if !(axial_mm.is_finite() && z0 >= lo && z1 <= hi) {
            let what = match self.surface {
                LimbSurface::Analytic(_) => "the limb segment",
                LimbSurface::Scan(_) => "the scanned limb's crop (axial_mm counts from the distal landmark, or from the crop's start with `axis: Auto`)",
            };
            return Err(ck.err(
                format!("{f}.axial_mm"),
                axial_mm,
                format!("the cuff ({z0} to {z1} mm) must lie on {what}, [{lo}, {hi}] mm"),
            ));
        }
        self.surface
            .check_cover((z0 * 1e-3, z1 * 1e-3), theta_rad)
            .map_err(|e| ck.err(format!("{f}.axial_mm"), axial_mm, e.to_string()))
    }
}

/// Validate the limb of either kind; a scan must come loaded (`scan`) from the same entry.
pub(crate) fn validate_limb(
    ck: &Check<'_>,
    limb: &LimbFile,
    scan: Option<&LoadedScan>,
) -> Result<LimbSpec, SceneError> {
    let (surface, z_range_mm, bones) = match limb {
        LimbFile::Limb {
            length_mm,
            sections,
            bones,
            ..
        } => {
            let surface = validate_analytic(ck, *length_mm, sections)?;
            let bones = super::bones::validate_bones(ck, bones, &surface, *length_mm)?;
            (surface, (0.0, *length_mm), bones)
        }
        LimbFile::Scan { file, .. } => {
            let Some(loaded) = scan.filter(|l| l.key == key_of(limb)) else {
                return Err(ck.err(
                    "limb.file",
                    format!("{file:?}"),
                    "a scanned limb must be loaded by the caller (cuff run does it): this entry was not",
                ));
            };
            let (lo, hi) = loaded.limb.z_range_m();
            let surface = LimbSurface::Scan(loaded.limb.clone());
            (surface, (lo * 1e3, hi * 1e3), loaded.bones.clone())
        }
    };
    let (mut tissue, mut tissue_law, mut soft_tissue) = (None, None, None);
    let mut tissue_viscosity = None;
    match limb.tissue() {
        Some(t) if !bones.is_empty() => {
            if t.viscous.is_some() {
                return Err(ck.err(
                    "limb.tissue.viscous",
                    "(with bones)",
                    "the tissue over bone (the SoftTissue rung) is elastic: a viscous branch is modelled for a tissue layer without bones only",
                ));
            }
            soft_tissue = Some(validate_soft_tissue(ck, t)?)
        }
        Some(t) => {
            (tissue, tissue_law) = validate_tissue_layer(ck, t)?;
            tissue_viscosity =
                super::layer::validate_viscous(ck, "limb.tissue", t.viscous.as_ref(), &tissue_law)?;
        }
        None => {}
    }
    Ok(LimbSpec {
        surface,
        tissue,
        tissue_law,
        tissue_viscosity,
        soft_tissue,
        z_range_mm,
        bones,
    })
}

/// The tissue of a limb without bones: a layer of `thickness_mm`, in series with the foam.
fn validate_tissue_layer(
    ck: &Check<'_>,
    t: &TissueFile,
) -> Result<(Option<Layer>, Option<StressStrainLaw>), SceneError> {
    let Some(thickness_mm) = t.thickness_mm else {
        return Err(ck.err(
            "limb.tissue.thickness_mm",
            "(missing)",
            "a limb without bones needs the tissue layer's `thickness_mm` (or give the limb `bones`, and the thickness is the skin-to-bone distance)",
        ));
    };
    let layer = layer_of(ck, "limb.tissue", t.into(), thickness_mm)?;
    let law = validate_law(ck, "limb.tissue", t.law.as_ref(), &layer.material())?;
    Ok((Some(layer), law))
}

/// The tissue of a limb with bones: its material and law only (`Linear`, `ExponentialTissue`
/// or `Table`); a `thickness_mm` is refused, the thickness being the skin-to-bone distance.
fn validate_soft_tissue(ck: &Check<'_>, t: &TissueFile) -> Result<SoftTissue, SceneError> {
    if let Some(h) = t.thickness_mm {
        return Err(ck.err(
            "limb.tissue.thickness_mm",
            h,
            "with bones the tissue's thickness is the skin-to-bone distance: give the material only, e.g. `tissue: (youngs_modulus_kpa: 50.0, poisson: 0.45)`",
        ));
    }
    if let Some(LawFile::Densifying { .. }) = &t.law {
        return Err(ck.err(
            "limb.tissue.law",
            format!("{:?}", t.law),
            "soft tissue over bone takes `Linear`, `ExponentialTissue(..)` or `Table(..)`: `Densifying` is a foam's law",
        ));
    }
    let material = validate_material(ck, "limb.tissue", t.into())?;
    let law = validate_law(ck, "limb.tissue", t.law.as_ref(), &material)?;
    if material.poisson > cuff_tissue::section::MAX_POISSON {
        return Err(ck.err(
            "limb.tissue.poisson",
            material.poisson,
            format!(
                "soft tissue over bone takes ν up to {} (near-incompressible tissue, 0.45–0.49, is fine; beyond it the bulk modulus swamps the shear modulus in double precision)",
                cuff_tissue::section::MAX_POISSON
            ),
        ));
    }
    Ok(SoftTissue { material, law })
}

/// An analytic limb: length in range, ≥ 1 section, each on the segment after the previous,
/// with exactly one of `radius_mm` or `semi_axes_mm` in range.
fn validate_analytic(
    ck: &Check<'_>,
    length_mm: f64,
    sections: &[SectionFile],
) -> Result<LimbSurface, SceneError> {
    let length_m = ck.length_mm("limb.length_mm", length_mm, &LIMB_LENGTH_MM)?;
    if sections.is_empty() {
        return Err(ck.err(
            "limb.sections",
            "[]",
            "give at least one cross-section, e.g. (axial_mm: 0.0, radius_mm: 55.0)",
        ));
    }
    let mut stations = Vec::with_capacity(sections.len());
    let mut previous_mm: Option<f64> = None;
    for (i, s) in sections.iter().enumerate() {
        let f = format!("limb.sections[{i}]");
        if !(s.axial_mm.is_finite() && s.axial_mm >= 0.0 && s.axial_mm <= length_mm) {
            return Err(ck.err(
                format!("{f}.axial_mm"),
                s.axial_mm,
                format!("must lie on the segment, in [0, {length_mm}] mm"),
            ));
        }
        if let Some(prev) = previous_mm {
            // both finite (checked above): `<=` is the negation of `>`
            if s.axial_mm <= prev {
                return Err(ck.err(
                    format!("{f}.axial_mm"),
                    s.axial_mm,
                    format!("sections must be in increasing axial order (previous at {prev} mm)"),
                ));
            }
        }
        previous_mm = Some(s.axial_mm);
        let (a, b) = section_axes(ck, &f, (s.radius_mm, s.semi_axes_mm), &LIMB_RADIUS_MM)?;
        stations.push(Station {
            z_m: s.axial_mm * 1e-3,
            a_m: a,
            b_m: b,
        });
    }
    LimbSurface::new(length_m, stations).map_err(|e| ck.err("limb", "(sections)", e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(
        axial_mm: f64,
        radius_mm: Option<f64>,
        semi_axes_mm: Option<(f64, f64)>,
    ) -> SectionFile {
        SectionFile {
            axial_mm,
            radius_mm,
            semi_axes_mm,
        }
    }

    fn field_of(limb: &LimbFile) -> String {
        let ck = Check { file: "t.ron" };
        let e = validate_limb(&ck, limb, None).expect_err("refused");
        e.field().unwrap_or_default().to_string()
    }

    #[test]
    fn an_ellipse_converts_to_metres_and_sections_must_increase() {
        let ck = Check { file: "t.ron" };
        let mut sections = vec![
            section(0.0, None, Some((60.0, 50.0))),
            section(300.0, Some(55.0), None),
        ];
        let limb = |sections: &[SectionFile]| LimbFile::Limb {
            length_mm: 300.0,
            sections: sections.to_vec(),
            tissue: None,
            bones: Vec::new(),
        };
        let spec = validate_limb(&ck, &limb(&sections), None).expect("valid");
        let st = spec.surface.section_at(0.0);
        assert_eq!((st.a_m, st.b_m), (60.0 * 1e-3, 50.0 * 1e-3));
        assert!(spec.tissue.is_none() && spec.tissue_law.is_none());
        sections[1].axial_mm = 0.0;
        assert_eq!(field_of(&limb(&sections)), "limb.sections[1].axial_mm");
        sections[1] = section(300.0, Some(55.0), Some((1.0, 1.0)));
        assert_eq!(field_of(&limb(&sections)), "limb.sections[1]");
        sections.clear();
        assert_eq!(field_of(&limb(&sections)), "limb.sections");
    }
}
