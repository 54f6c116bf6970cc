//! A sensor array on a cuff: its name, cuff, sensel grid and placement in range, and its
//! footprint on the cuff's cell grid (at least part of it on the foam). This is the only place
//! a sensor is checked: the CLI uses the validated [`SensorSpec`].

use super::check::Check;
use super::{ANGLE_DEG, POSITION_MM, SENSEL_SPACING_MM};
use crate::error::SceneError;
use crate::scene::file::SensorFile;
use crate::scene::spec::{CuffSpec, SensorSpec};
use cuff_sensors::sensor_sampling::{SensorFootprint, SensorPlacement};

/// Most sensel rows or columns (more than any Tekscan array has).
const MAX_SENSELS_PER_DIRECTION: usize = 1024;

/// Validate sensor `i` against the cuffs and the sensors validated before it.
pub(crate) fn validate_sensor(
    ck: &Check<'_>,
    i: usize,
    se: &SensorFile,
    cuffs: &[CuffSpec],
    earlier: &[SensorSpec],
) -> Result<SensorSpec, SceneError> {
    let f = format!("sensors[{i}]");
    let cuff = cuffs
        .iter()
        .position(|c| c.name == se.cuff)
        .ok_or_else(|| {
            ck.err(
                format!("{f}.cuff"),
                format!("{:?}", se.cuff),
                "no cuff of that name",
            )
        })?;
    if se.name.trim().is_empty() || earlier.iter().any(|o| o.name == se.name) {
        return Err(ck.err(
            format!("{f}.name"),
            format!("{:?}", se.name),
            "give each sensor a unique, non-empty name",
        ));
    }
    for (name, n) in [("rows", se.rows), ("cols", se.cols)] {
        if !(1..=MAX_SENSELS_PER_DIRECTION).contains(&n) {
            return Err(ck.err(
                format!("{f}.{name}"),
                n,
                format!("sensel counts must lie in 1..={MAX_SENSELS_PER_DIRECTION}"),
            ));
        }
    }
    let row_spacing_m = ck.length_mm(
        format!("{f}.row_spacing_mm"),
        se.row_spacing_mm,
        &SENSEL_SPACING_MM,
    )?;
    let col_spacing_m = ck.length_mm(
        format!("{f}.col_spacing_mm"),
        se.col_spacing_mm,
        &SENSEL_SPACING_MM,
    )?;
    let arc_mm = ck.bounded(
        format!("{f}.arc_mm"),
        se.arc_mm.unwrap_or(0.0),
        &POSITION_MM,
        "must be finite",
    )?;
    let axial_mm = ck.bounded(
        format!("{f}.axial_mm"),
        se.axial_mm.unwrap_or(0.0),
        &POSITION_MM,
        "must be finite",
    )?;
    let angle_deg = ck.bounded(
        format!("{f}.angle_deg"),
        se.angle_deg.unwrap_or(0.0),
        &ANGLE_DEG,
        "must be finite",
    )?;
    let placement = SensorPlacement {
        centre_m: [arc_mm * 1e-3, axial_mm * 1e-3],
        angle_rad: angle_deg.to_radians(),
        rows: se.rows,
        cols: se.cols,
        row_spacing_m,
        col_spacing_m,
    };
    // `cuff` came from `position` over `cuffs`
    check_footprint(ck, &f, &se.name, &cuffs[cuff], &placement)?;
    Ok(SensorSpec {
        name: se.name.clone(),
        cuff,
        placement,
    })
}

/// The sensor touches its cuff's foam: its footprint on the cuff's cell grid covers part of a
/// sensel (`SensorFootprint::new`).
fn check_footprint(
    ck: &Check<'_>,
    f: &str,
    sensor: &str,
    c: &CuffSpec,
    placement: &SensorPlacement,
) -> Result<(), SceneError> {
    let placed = |reason: String| SceneError::Placement {
        file: ck.file.to_string(),
        field: f.to_string(),
        sensor: sensor.to_string(),
        cuff: c.name.clone(),
        reason,
    };
    let grid = c.grid().map_err(|e| placed(e.to_string()))?;
    SensorFootprint::new(placement, &grid).map_err(|e| placed(e.to_string()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::validate::fixture;

    #[test]
    fn a_sensor_needs_a_unique_name_and_its_cuff() {
        let (raw, scene) = fixture::scene();
        let ck = Check { file: "t.ron" };
        let s = validate_sensor(&ck, 0, &raw.sensors[0], &scene.cuffs, &[]).expect("valid");
        assert_eq!(s, scene.sensors[0]);
        let dup = validate_sensor(&ck, 1, &raw.sensors[0], &scene.cuffs, &[s]).expect_err("dup");
        assert_eq!(dup.field(), Some("sensors[1].name"));
        let mut off = raw.sensors[0].clone();
        off.axial_mm = Some(500.0);
        let e = validate_sensor(&ck, 0, &off, &scene.cuffs, &[]).expect_err("off the foam");
        assert!(matches!(e, SceneError::Placement { .. }), "{e}");
        off.cuff = "z".into();
        let e = validate_sensor(&ck, 0, &off, &scene.cuffs, &[]).expect_err("no cuff");
        assert_eq!(e.field(), Some("sensors[0].cuff"));
    }
}
