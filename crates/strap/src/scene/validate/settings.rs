//! Scene-wide settings: the tension ramp, the free pose DOFs, the pivot, the foam–skin
//! friction, and the spring-curve sweeps.

use super::check::Check;
use super::{DEFAULT_SKIN_FRICTION, POSITION_MM, SKIN_FRICTION, SWEEP_RANGE_DEG, SWEEP_RANGE_MM};
use super::{DEFAULT_WEAR_TIME_H, WEAR_TIME_H};
use crate::error::SceneError;
use crate::scene::file::{SceneFile, SpringCurvesFile};
use crate::scene::spec::{CuffSpec, SpringCurveSpec};
use cuff_geometry::math::Vec3;

/// Default tension ramp steps.
const DEFAULT_RAMP_STEPS: usize = 10;
/// Most tension ramp steps.
const MAX_RAMP_STEPS: usize = 10_000;
/// Default points per spring-curve sweep.
const DEFAULT_SWEEP_POINTS: usize = 81;
/// Fewest and most points per spring-curve sweep.
const SWEEP_POINTS: std::ops::RangeInclusive<usize> = 5..=10_001;

/// The validated scene-wide pose settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PoseSettings {
    /// Tension ramp steps, in `1..=MAX_RAMP_STEPS`.
    pub(crate) ramp_steps: usize,
    /// Free pose DOFs `[x, y, z, θx, θy, θz]`.
    pub(crate) free: [bool; 6],
    /// The pivot (m).
    pub(crate) pivot_m: Vec3,
    /// Foam–skin friction coefficient.
    pub(crate) skin_friction: f64,
}

/// Ramp steps, free DOFs (default `[X, Y]`, plus the tilts with two or more fixed shells),
/// pivot and skin friction, each in its range.
pub(crate) fn validate_pose_settings(
    ck: &Check<'_>,
    raw: &SceneFile,
    cuffs: &[CuffSpec],
) -> Result<PoseSettings, SceneError> {
    let ramp_steps = raw.ramp_steps.unwrap_or(DEFAULT_RAMP_STEPS);
    if !(1..=MAX_RAMP_STEPS).contains(&ramp_steps) {
        return Err(ck.err(
            "ramp_steps",
            ramp_steps,
            format!("must lie in 1..={MAX_RAMP_STEPS}"),
        ));
    }
    let mut free = [false; 6];
    match &raw.free_dofs {
        Some(list) => {
            if list.is_empty() {
                return Err(ck.err("free_dofs", "[]", "free at least one DOF, e.g. [X, Y]"));
            }
            for d in list {
                // `Dof::index` is in 0..6 by its match
                free[d.index()] = true;
            }
        }
        None => {
            free[0] = true;
            free[1] = true;
            if cuffs.iter().filter(|c| !c.is_floating()).count() >= 2 {
                free[3] = true;
                free[4] = true;
            }
        }
    }
    let pivot_m = match raw.pivot_mm {
        Some(p) => ck.point("pivot_mm", p, &POSITION_MM, "must be a finite point in mm")? * 1e-3,
        None => Vec3::zeros(),
    };
    let skin_friction = ck.bounded(
        "skin_friction",
        raw.skin_friction.unwrap_or(DEFAULT_SKIN_FRICTION),
        &SKIN_FRICTION,
        "the foam–skin friction coefficient must lie in (0, 3]",
    )?;
    Ok(PoseSettings {
        ramp_steps,
        free,
        pivot_m,
        skin_friction,
    })
}

/// The wear time (s): `wear_time_h` in (0, 24] h, default [`DEFAULT_WEAR_TIME_H`].
pub(crate) fn validate_wear_time(ck: &Check<'_>, raw: &SceneFile) -> Result<f64, SceneError> {
    let h = ck.bounded(
        "wear_time_h",
        raw.wear_time_h.unwrap_or(DEFAULT_WEAR_TIME_H),
        &WEAR_TIME_H,
        "the time the cuff is worn without relief must be positive, in hours",
    )?;
    Ok(h * 3600.0)
}

/// Spring-curve sweeps: points in `5..=10001` (made odd), half-ranges in range when given.
pub(crate) fn validate_spring_curves(
    ck: &Check<'_>,
    sc: &SpringCurvesFile,
) -> Result<SpringCurveSpec, SceneError> {
    let points = sc.points.unwrap_or(DEFAULT_SWEEP_POINTS);
    if !SWEEP_POINTS.contains(&points) {
        return Err(ck.err(
            "spring_curves.points",
            points,
            format!(
                "must lie in {}..={}",
                SWEEP_POINTS.start(),
                SWEEP_POINTS.end()
            ),
        ));
    }
    let range_m = match sc.range_mm {
        Some(r) => Some(ck.length_mm("spring_curves.range_mm", r, &SWEEP_RANGE_MM)?),
        None => None,
    };
    let range_rad = match sc.range_deg {
        Some(r) => Some(
            ck.bounded(
                "spring_curves.range_deg",
                r,
                &SWEEP_RANGE_DEG,
                "must lie in (0, 90) degrees",
            )?
            .to_radians(),
        ),
        None => None,
    };
    Ok(SpringCurveSpec {
        points: points | 1,
        range_m,
        range_rad,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::validate::fixture;

    #[test]
    fn two_fixed_shells_free_the_tilts_by_default() {
        let (mut raw, scene) = fixture::scene();
        let ck = Check { file: "t.ron" };
        let pose = validate_pose_settings(&ck, &raw, &scene.cuffs).expect("defaults");
        assert_eq!(pose.free, [true, true, false, true, true, false]);
        assert_eq!(
            (pose.ramp_steps, pose.skin_friction),
            (10, DEFAULT_SKIN_FRICTION)
        );
        raw.free_dofs = Some(vec![]);
        let e = validate_pose_settings(&ck, &raw, &scene.cuffs).expect_err("none free");
        assert_eq!(e.field(), Some("free_dofs"));
    }

    #[test]
    fn wear_time_is_hours_in_range_and_the_message_names_field_and_range() {
        let (mut raw, _) = fixture::scene();
        let ck = Check { file: "t.ron" };
        assert_eq!(validate_wear_time(&ck, &raw).expect("default"), 3600.0);
        raw.wear_time_h = Some(8.0);
        assert_eq!(validate_wear_time(&ck, &raw).expect("8 h"), 8.0 * 3600.0);
        for bad in [0.0, -1.0, 25.0, f64::NAN, f64::INFINITY] {
            raw.wear_time_h = Some(bad);
            let e = validate_wear_time(&ck, &raw).expect_err("outside");
            assert_eq!(e.field(), Some("wear_time_h"), "{bad}");
            let text = e.to_string();
            assert!(
                text.contains("wear_time_h") && text.contains("(0, 24] h"),
                "{text}"
            );
        }
    }

    #[test]
    fn sweep_points_are_made_odd() {
        let ck = Check { file: "t.ron" };
        let sc = SpringCurvesFile {
            points: Some(10),
            range_mm: None,
            range_deg: Some(2.0),
        };
        let spec = validate_spring_curves(&ck, &sc).expect("valid");
        assert_eq!(spec.points, 11);
        assert!((spec.range_rad.expect("given") - 2f64.to_radians()).abs() < 1e-15);
    }
}
