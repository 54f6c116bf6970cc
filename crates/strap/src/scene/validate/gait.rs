//! A gait sequence: its cycle's keyframes (written in the scene, or a CSV the caller read), the
//! repetitions and the step rate, where the forces act and which memories are on.
//!
//! The CSV: a header line naming `time_s` and any of the load columns (absent ones are zero),
//! then one keyframe per line; blank lines and lines starting with `#` are skipped. Keys
//! increase in time from 0; the last one's time is the period, and `period × rate_hz` must be a
//! whole number of steps (to 10⁻⁹), so every cycle has the same steps.

use super::check::Bound;
use super::check::Check;
use super::{
    FORCE_N, GAIT_PERIOD_S, GAIT_RATE_HZ, MAX_GAIT_KEYS, MAX_GAIT_STEPS, MOMENT_NM, POSITION_MM,
};

const SEGMENT_MASS_KG: Bound = Bound::positive(1000.0, "kg");
const SEGMENT_INERTIA_KG_M2: Bound = Bound::positive(1000.0, "kg·m²");
use crate::error::SceneError;
use crate::scene::file::{CycleFile, Dof, GaitFile, GaitKeyFile};
use crate::scene::spec::{CuffSpec, GaitKey, GaitMemory, GaitSpec};
use cuff_geometry::math::{Vec3, Vec6};

/// Default repetitions of the cycle (the thesis' bench: 10 gait cycles).
pub(crate) const DEFAULT_GAIT_CYCLES: usize = 10;
/// Default step rate (Hz).
pub(crate) const DEFAULT_GAIT_RATE_HZ: f64 = 100.0;
/// Default segment mass (kg): a shank and foot, 6.1 % of a 75 kg body (Winter, Biomechanics and
/// Motor Control of Human Movement, 4th ed., table 4.1: shank 0.0465, foot 0.0145).
pub(crate) const DEFAULT_SEGMENT_MASS_KG: f64 = 4.6;
/// Default segment inertia about the knee (kg·m²): the same table's radii of gyration about the
/// proximal end (shank 0.528 L, L ≈ 0.43 m; the foot ≈ 0.45 m from the knee), rounded.
pub(crate) const DEFAULT_SEGMENT_INERTIA_KG_M2: f64 = 0.4;
/// The CSV's load columns, in the order of `(force; moment)`.
pub(crate) const GAIT_CSV_COLUMNS: [&str; 6] = [
    "force_x_n",
    "force_y_n",
    "force_z_n",
    "moment_x_nm",
    "moment_y_nm",
    "moment_z_nm",
];
/// The CSV's pose columns of prescribed DOFs, in the order of the pose vector.
pub(crate) const GAIT_CSV_POSE_COLUMNS: [&str; 6] = [
    "offset_x_mm",
    "offset_y_mm",
    "offset_z_mm",
    "angle_x_deg",
    "angle_y_deg",
    "angle_z_deg",
];
/// A prescribed translation's range (mm): a limb moves millimetres in its cuffs.
const PRESCRIBED_OFFSET_MM: Bound = Bound::closed(-100.0, 100.0, "mm");
/// A prescribed rotation's range (degrees).
const PRESCRIBED_ANGLE_DEG: Bound = Bound::closed(-45.0, 45.0, "degrees");
/// How close `period × rate` must be to a whole number.
const WHOLE_STEPS_TOL: f64 = 1e-9;

/// Where a scene's gait cycle file is, if it names one (relative to the scene's folder).
pub fn gait_csv_path(g: &GaitFile) -> Option<&str> {
    match &g.cycle {
        CycleFile::File(p) => Some(p),
        CycleFile::Profile(_) => None,
    }
}

/// Validate the gait block; `csv` is the text of its `File(..)`, read by the caller.
pub(crate) fn validate_gait(
    ck: &Check<'_>,
    g: &GaitFile,
    (cuffs, free): (&[CuffSpec], &[bool; 6]),
    csv: Option<&str>,
) -> Result<GaitSpec, SceneError> {
    let prescribed = validate_prescribed(ck, g, free)?;
    let keys = match (&g.cycle, csv) {
        (CycleFile::Profile(k), _) => profile_keys(ck, k, &prescribed)?,
        (CycleFile::File(path), Some(text)) => csv_keys(&Check { file: path }, text, &prescribed)?,
        (CycleFile::File(path), None) => {
            return Err(ck.err(
                "gait.cycle",
                format!("File({path:?})"),
                "a gait cycle file must be read by the caller (cuff run does it): this one was not",
            ))
        }
    };
    check_times(ck, &keys)?;
    let rate_hz = ck.bounded(
        "gait.rate_hz",
        g.rate_hz.unwrap_or(DEFAULT_GAIT_RATE_HZ),
        &GAIT_RATE_HZ,
        "must be a step rate in Hz",
    )?;
    let period = keys.last().map_or(0.0, |k| k.t_s);
    let steps = period * rate_hz;
    if (steps - steps.round()).abs() > WHOLE_STEPS_TOL * steps.max(1.0) {
        return Err(ck.err(
            "gait.rate_hz",
            rate_hz,
            format!("the cycle's period ({period} s) × rate_hz must be a whole number of steps, here {steps}"),
        ));
    }
    let steps_per_cycle = steps.round() as usize;
    let cycles = g.cycles.unwrap_or(DEFAULT_GAIT_CYCLES);
    if cycles == 0 || cycles.saturating_mul(steps_per_cycle) > MAX_GAIT_STEPS {
        return Err(ck.err(
            "gait.cycles",
            cycles,
            format!("at least 1, and at most {MAX_GAIT_STEPS} steps in all ({steps_per_cycle} per cycle)"),
        ));
    }
    Ok(GaitSpec {
        keys,
        cycles,
        rate_hz,
        steps_per_cycle,
        point_m: point(ck, g, cuffs)?,
        prescribed,
        segment_mass_kg: ck.bounded(
            "gait.segment_mass_kg",
            g.segment_mass_kg.unwrap_or(DEFAULT_SEGMENT_MASS_KG),
            &SEGMENT_MASS_KG,
            "must be a mass in kg",
        )?,
        segment_inertia_kg_m2: ck.bounded(
            "gait.segment_inertia_kg_m2",
            g.segment_inertia_kg_m2
                .unwrap_or(DEFAULT_SEGMENT_INERTIA_KG_M2),
            &SEGMENT_INERTIA_KG_M2,
            "must be an inertia in kg·m²",
        )?,
        memory: GaitMemory {
            friction: g.friction_memory.unwrap_or(true),
            strap_slip: g.strap_slip.unwrap_or(true),
            viscosity: g.viscosity.unwrap_or(true),
        },
    })
}

/// The point the cycle's forces act at: `at_cuff`'s mid-plane on the axis, or `at_mm`.
fn point(ck: &Check<'_>, g: &GaitFile, cuffs: &[CuffSpec]) -> Result<Vec3, SceneError> {
    match (&g.at_cuff, g.at_mm) {
        (Some(_), Some(_)) => Err(ck.err(
            "gait.at_cuff",
            "(both)",
            "give `at_cuff` or `at_mm`, not both",
        )),
        (Some(name), None) => cuffs
            .iter()
            .find(|c| &c.name == name)
            .map(|c| Vec3::new(0.0, 0.0, c.surface.z_centre_m))
            .ok_or_else(|| ck.err("gait.at_cuff", format!("{name:?}"), "no cuff of that name")),
        (None, p) => Ok(ck.point(
            "gait.at_mm",
            p.unwrap_or((0.0, 0.0, 0.0)),
            &POSITION_MM,
            "must be finite",
        )? * 1e-3),
    }
}

/// The prescribed DOFs: free ones of the scene, in the plane (the axial slide and the twist are
/// the friction solve's).
fn validate_prescribed(
    ck: &Check<'_>,
    g: &GaitFile,
    free: &[bool; 6],
) -> Result<[bool; 6], SceneError> {
    let mut out = [false; 6];
    for d in g.prescribed.iter().flatten() {
        let i = d.index();
        if matches!(d, Dof::Z | Dof::TwistZ) || !free[i] {
            return Err(ck.err(
                "gait.prescribed",
                format!("{d:?}"),
                "a prescribed DOF must be one of the scene's free in-plane DOFs (X, Y, TiltX, TiltY; the axial slide and the twist belong to the friction solve)",
            ));
        }
        out[i] = true;
    }
    Ok(out)
}

/// A written `(x, y, z)`.
type Triple = (f64, f64, f64);

/// A key's pose `[t; θ]` (m, rad) from its written offset and angle: every prescribed DOF given
/// (its triple present), no triple given that prescribes nothing.
fn key_pose(
    ck: &Check<'_>,
    f: &str,
    (offset_mm, angle_deg): (Option<Triple>, Option<Triple>),
    prescribed: &[bool; 6],
) -> Result<Vec6, SceneError> {
    let mut pose = Vec6::zeros();
    for (name, triple, range, scale, base) in [
        ("offset_mm", offset_mm, &PRESCRIBED_OFFSET_MM, 1e-3, 0),
        (
            "angle_deg",
            angle_deg,
            &PRESCRIBED_ANGLE_DEG,
            std::f64::consts::PI / 180.0,
            3,
        ),
    ] {
        let wanted = prescribed[base..base + 3].iter().any(|&p| p);
        match (triple, wanted) {
            (None, false) => {}
            (None, true) => {
                return Err(ck.err(
                    format!("{f}.{name}"),
                    "(missing)",
                    "every keyframe gives the prescribed DOFs' pose (gait.prescribed)",
                ))
            }
            (Some(_), false) => {
                return Err(ck.err(
                    format!("{f}.{name}"),
                    "(given)",
                    "name the DOFs it prescribes in `gait.prescribed` (e.g. [TiltY])",
                ))
            }
            (Some(t), true) => {
                let v = ck.point(format!("{f}.{name}"), t, range, "must be finite")? * scale;
                for j in 0..3 {
                    pose[base + j] = v[j];
                }
            }
        }
    }
    Ok(pose)
}

/// Keyframes written in the scene.
fn profile_keys(
    ck: &Check<'_>,
    keys: &[GaitKeyFile],
    prescribed: &[bool; 6],
) -> Result<Vec<GaitKey>, SceneError> {
    let zero = (0.0, 0.0, 0.0);
    keys.iter()
        .enumerate()
        .map(|(i, k)| {
            let f = format!("gait.cycle[{i}]");
            Ok(GaitKey {
                pose: key_pose(ck, &f, (k.offset_mm, k.angle_deg), prescribed)?,
                t_s: k.t_s,
                force_n: ck.point(
                    format!("{f}.force_n"),
                    k.force_n.unwrap_or(zero),
                    &FORCE_N,
                    "must be finite",
                )?,
                moment_nm: ck.point(
                    format!("{f}.moment_nm"),
                    k.moment_nm.unwrap_or(zero),
                    &MOMENT_NM,
                    "must be finite",
                )?,
            })
        })
        .collect()
}

/// Keyframes from the CSV text; errors name the file, the line and the column.
fn csv_keys(
    ck: &Check<'_>,
    text: &str,
    prescribed: &[bool; 6],
) -> Result<Vec<GaitKey>, SceneError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err(ck.err(
            "line 1",
            "(empty)",
            "a header line `time_s,force_x_n,...` and keyframes",
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| names.iter().position(|&n| n == name);
    let Some(t_col) = col("time_s") else {
        return Err(ck.err(
            format!("line {hline}"),
            header,
            "a header naming the column `time_s`",
        ));
    };
    if let Some(bad) = names.iter().find(|n| {
        **n != "time_s" && !GAIT_CSV_COLUMNS.contains(n) && !GAIT_CSV_POSE_COLUMNS.contains(n)
    }) {
        return Err(ck.err(
            format!("line {hline}"),
            bad,
            format!(
                "columns are time_s, {} and, for prescribed DOFs, {}",
                GAIT_CSV_COLUMNS.join(", "),
                GAIT_CSV_POSE_COLUMNS.join(", ")
            ),
        ));
    }
    for (d, name) in GAIT_CSV_POSE_COLUMNS.iter().enumerate() {
        if prescribed[d] != col(name).is_some() {
            let why = if prescribed[d] {
                "a prescribed DOF needs its column"
            } else {
                "a pose column needs its DOF in `gait.prescribed`"
            };
            return Err(ck.err(format!("line {hline}"), name, why));
        }
    }
    let pose_cols: Vec<Option<usize>> = GAIT_CSV_POSE_COLUMNS.iter().map(|c| col(c)).collect();
    let load_cols: Vec<Option<usize>> = GAIT_CSV_COLUMNS.iter().map(|c| col(c)).collect();
    let mut keys = Vec::new();
    for (line, l) in lines {
        if keys.len() >= MAX_GAIT_KEYS {
            return Err(ck.err(
                format!("line {line}"),
                "(more keys)",
                format!("at most {MAX_GAIT_KEYS} keyframes"),
            ));
        }
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(ck.err(
                format!("line {line}"),
                l,
                format!(
                    "{} comma-separated values, as the header names",
                    names.len()
                ),
            ));
        }
        let num = |c: usize| -> Result<f64, SceneError> {
            cells[c]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    ck.err(
                        format!("line {line}, column {}", names[c]),
                        cells[c],
                        "a finite number",
                    )
                })
        };
        let mut v = [0.0; 6];
        for (j, c) in load_cols.iter().enumerate() {
            if let Some(c) = *c {
                let x = num(c)?;
                let bound = if j < 3 { &FORCE_N } else { &MOMENT_NM };
                v[j] = ck.bounded(
                    format!("line {line}, column {}", names[c]),
                    x,
                    bound,
                    "a load in range",
                )?;
            }
        }
        let mut pose = Vec6::zeros();
        for (d, c) in pose_cols.iter().enumerate() {
            if let Some(c) = *c {
                let (bound, scale) = if d < 3 {
                    (&PRESCRIBED_OFFSET_MM, 1e-3)
                } else {
                    (&PRESCRIBED_ANGLE_DEG, std::f64::consts::PI / 180.0)
                };
                let field = format!("line {line}, column {}", names[c]);
                pose[d] = ck.bounded(field, num(c)?, bound, "a pose in range")? * scale;
            }
        }
        keys.push(GaitKey {
            pose,
            t_s: num(t_col)?,
            force_n: Vec3::new(v[0], v[1], v[2]),
            moment_nm: Vec3::new(v[3], v[4], v[5]),
        });
    }
    Ok(keys)
}

/// At least two keys, the first at 0, strictly increasing, the period in range.
fn check_times(ck: &Check<'_>, keys: &[GaitKey]) -> Result<(), SceneError> {
    if keys.len() < 2 {
        return Err(ck.err(
            "gait.cycle",
            keys.len(),
            "at least two keyframes (the first at t_s = 0, the last at the period)",
        ));
    }
    if keys[0].t_s != 0.0 {
        return Err(ck.err(
            "gait.cycle[0].t_s",
            keys[0].t_s,
            "the first keyframe is at 0 s",
        ));
    }
    for (i, w) in keys.windows(2).enumerate() {
        if w[1].t_s.partial_cmp(&w[0].t_s) != Some(std::cmp::Ordering::Greater) {
            return Err(ck.err(
                format!("gait.cycle[{}].t_s", i + 1),
                w[1].t_s,
                format!("keyframe times increase: after {} s", w[0].t_s),
            ));
        }
    }
    let period = keys[keys.len() - 1].t_s;
    ck.bounded(
        "gait.cycle period",
        period,
        &GAIT_PERIOD_S,
        "the last keyframe's time, the period in s",
    )?;
    Ok(())
}
