//! A load case: a force at a point (or on the axis at a cuff's mid-plane) and a moment, applied
//! to the secured limb.

use super::check::Check;
use super::{FORCE_N, MOMENT_NM, POSITION_MM};
use crate::error::SceneError;
use crate::scene::file::LoadCaseFile;
use crate::scene::spec::{CuffSpec, LoadCase};
use cuff_geometry::math::Vec3;

/// Validate load case `i`: a unique name, `at_cuff` or `at_mm` (not both), force, point and
/// moment in range (absent ones are zero).
pub(crate) fn validate_load_case(
    ck: &Check<'_>,
    i: usize,
    l: &LoadCaseFile,
    cuffs: &[CuffSpec],
    earlier: &[LoadCase],
) -> Result<LoadCase, SceneError> {
    let f = format!("load_cases[{i}]");
    let zero = (0.0, 0.0, 0.0);
    if l.name.trim().is_empty() || earlier.iter().any(|o| o.name == l.name) {
        return Err(ck.err(
            format!("{f}.name"),
            format!("{:?}", l.name),
            "give each load case a unique, non-empty name",
        ));
    }
    let point_m = match (&l.at_cuff, l.at_mm) {
        (Some(_), Some(_)) => {
            return Err(ck.err(
                format!("{f}.at_cuff"),
                "(both)",
                "give `at_cuff` or `at_mm`, not both",
            ))
        }
        (Some(name), None) => {
            let c = cuffs.iter().find(|c| &c.name == name).ok_or_else(|| {
                ck.err(
                    format!("{f}.at_cuff"),
                    format!("{name:?}"),
                    "no cuff of that name",
                )
            })?;
            Vec3::new(0.0, 0.0, c.surface.z_centre_m)
        }
        (None, p) => {
            ck.point(
                format!("{f}.at_mm"),
                p.unwrap_or(zero),
                &POSITION_MM,
                "must be finite",
            )? * 1e-3
        }
    };
    let force_n = ck.point(
        format!("{f}.force_n"),
        l.force_n.unwrap_or(zero),
        &FORCE_N,
        "must be finite",
    )?;
    let moment_nm = ck.point(
        format!("{f}.moment_nm"),
        l.moment_nm.unwrap_or(zero),
        &MOMENT_NM,
        "must be finite",
    )?;
    Ok(LoadCase {
        name: l.name.clone(),
        force_n,
        point_m,
        moment_nm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::validate::fixture;

    #[test]
    fn a_load_at_a_cuff_acts_on_the_axis_at_its_mid_plane() {
        let (_, scene) = fixture::scene();
        let ck = Check { file: "t.ron" };
        let mut l = LoadCaseFile {
            name: "push".into(),
            force_n: Some((10.0, 0.0, 0.0)),
            at_mm: None,
            at_cuff: Some("b".into()),
            moment_nm: None,
        };
        let lc = validate_load_case(&ck, 0, &l, &scene.cuffs, &[]).expect("valid");
        assert_eq!(
            lc.point_m,
            Vec3::new(0.0, 0.0, scene.cuffs[1].surface.z_centre_m)
        );
        assert_eq!(lc.moment_nm, Vec3::zeros());
        let dup = validate_load_case(&ck, 1, &l, &scene.cuffs, &[lc]).expect_err("same name");
        assert_eq!(dup.field(), Some("load_cases[1].name"));
        l.at_mm = Some((0.0, 0.0, 1.0));
        let both = validate_load_case(&ck, 0, &l, &scene.cuffs, &[]).expect_err("both");
        assert_eq!(both.field(), Some("load_cases[0].at_cuff"));
    }
}
