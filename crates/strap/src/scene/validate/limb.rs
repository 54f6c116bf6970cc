//! The limb: its length, its cross-sections (circles or ellipses) in increasing axial order,
//! and its optional soft-tissue layer.

use super::check::Check;
use super::layer::{validate_law, validate_layer};
use super::{LIMB_LENGTH_MM, LIMB_RADIUS_MM};
use crate::error::SceneError;
use crate::scene::file::LimbFile;
use cuff_foundation::ladder::nonlinear::StressStrainLaw;
use cuff_foundation::material::Layer;
use cuff_geometry::limb::{LimbSurface, Station};

/// A validated limb, what the later stages need of it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LimbSpec {
    /// The surface through the stations (m).
    pub(crate) surface: LimbSurface,
    /// The soft-tissue layer, in series with every cuff's foam.
    pub(crate) tissue: Option<Layer>,
    /// The tissue's nonlinear law, `None` when linear or absent.
    pub(crate) tissue_law: Option<StressStrainLaw>,
    /// The segment length as written (mm), for the cuffs' placement messages.
    pub(crate) length_mm: f64,
}

/// Validate the limb: length in range, ≥ 1 section, each on the segment after the previous,
/// with exactly one of `radius_mm` or `semi_axes_mm` in range.
pub(crate) fn validate_limb(ck: &Check<'_>, limb: &LimbFile) -> Result<LimbSpec, SceneError> {
    let length_m = ck.length_mm("limb.length_mm", limb.length_mm, &LIMB_LENGTH_MM)?;
    if limb.sections.is_empty() {
        return Err(ck.err(
            "limb.sections",
            "[]",
            "give at least one cross-section, e.g. (axial_mm: 0.0, radius_mm: 55.0)",
        ));
    }
    let mut stations = Vec::with_capacity(limb.sections.len());
    let mut previous_mm: Option<f64> = None;
    for (i, s) in limb.sections.iter().enumerate() {
        let f = format!("limb.sections[{i}]");
        if !(s.axial_mm.is_finite() && s.axial_mm >= 0.0 && s.axial_mm <= limb.length_mm) {
            return Err(ck.err(
                format!("{f}.axial_mm"),
                s.axial_mm,
                format!("must lie on the segment, in [0, {}] mm", limb.length_mm),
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
        let (a, b) = match (s.radius_mm, s.semi_axes_mm) {
            (Some(r), None) => {
                let r = ck.length_mm(format!("{f}.radius_mm"), r, &LIMB_RADIUS_MM)?;
                (r, r)
            }
            (None, Some((a, b))) => (
                ck.length_mm(format!("{f}.semi_axes_mm.0"), a, &LIMB_RADIUS_MM)?,
                ck.length_mm(format!("{f}.semi_axes_mm.1"), b, &LIMB_RADIUS_MM)?,
            ),
            _ => {
                return Err(ck.err(
                    f,
                    "(radius)",
                    "give exactly one of `radius_mm` or `semi_axes_mm: (x, y)`",
                ))
            }
        };
        stations.push(Station {
            z_m: s.axial_mm * 1e-3,
            a_m: a,
            b_m: b,
        });
    }
    let surface = LimbSurface::new(length_m, stations)
        .map_err(|e| ck.err("limb", "(sections)", e.to_string()))?;
    let (tissue, tissue_law) = match &limb.tissue {
        Some(t) => {
            let layer = validate_layer(ck, "limb.tissue", t)?;
            let law = validate_law(ck, "limb.tissue", t, &layer)?;
            (Some(layer), law)
        }
        None => (None, None),
    };
    Ok(LimbSpec {
        surface,
        tissue,
        tissue_law,
        length_mm: limb.length_mm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::file::SectionFile;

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
        let e = validate_limb(&ck, limb).expect_err("refused");
        e.field().unwrap_or_default().to_string()
    }

    #[test]
    fn an_ellipse_converts_to_metres_and_sections_must_increase() {
        let ck = Check { file: "t.ron" };
        let mut limb = LimbFile {
            length_mm: 300.0,
            sections: vec![
                section(0.0, None, Some((60.0, 50.0))),
                section(300.0, Some(55.0), None),
            ],
            tissue: None,
        };
        let spec = validate_limb(&ck, &limb).expect("valid");
        let st = spec.surface.section_at(0.0);
        assert_eq!((st.a_m, st.b_m), (60.0 * 1e-3, 50.0 * 1e-3));
        assert!(spec.tissue.is_none() && spec.tissue_law.is_none());
        limb.sections[1].axial_mm = 0.0;
        assert_eq!(field_of(&limb), "limb.sections[1].axial_mm");
        limb.sections[1] = section(300.0, Some(55.0), Some((1.0, 1.0)));
        assert_eq!(field_of(&limb), "limb.sections[1]");
        limb.sections.clear();
        assert_eq!(field_of(&limb), "limb.sections");
    }
}
