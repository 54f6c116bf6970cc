//! Population file → [`Population`]: every number inside a physical range, every error naming
//! the field, its value and what would do.

use super::file::{GroupFile, ModelFile, PopulationFile};
use crate::error::PopulationError;
use crate::model::{Anthropometric, Group, Model, Population, ShapeLimbs, Statistic};
use crate::shape_model::{ModeData, ShapeModel};
use std::collections::BTreeMap;

/// The most limbs a population may hold: each is a solve of the design, so 10⁵ limbs already
/// take 1.4–8 h on one core at `LIMB_SOLVE_S`.
pub const MAX_LIMBS: usize = 100_000;
/// What one limb costs at `Fast` on one core (s): 0.04 for the shank population under
/// `h3-shank.ron`, 0.27 for a shape-model limb under `openlimb-generic.ron` (measured; the
/// table and summary hold well under 1 kB per limb, so time is the bound, not memory).
pub(crate) const LIMB_SOLVE_S: (f64, f64) = (0.05, 0.3);

/// The least girth a drawn limb may have anywhere (mm): a mean's lower bound, and what every
/// draw within the truncation must keep.
pub(crate) const MIN_GIRTH_MM: f64 = 50.0;

/// The least ellipticity (aspect of a section) a drawn limb may have.
pub(crate) const MIN_ELLIPTICITY: f64 = 0.3;
const M_PER_MM: f64 = 1e-3;

struct Ck<'a> {
    file: &'a str,
}

impl Ck<'_> {
    fn err(&self, field: &str, value: impl ToString, expected: impl ToString) -> PopulationError {
        PopulationError::Invalid {
            file: self.file.to_string(),
            field: field.to_string(),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }

    /// `v` if finite and in `[lo, hi]`.
    fn range(
        &self,
        field: &str,
        v: f64,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64, PopulationError> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.err(field, v, format!("must lie in {lo}..={hi}{unit}")))
        }
    }
}

/// Validate a population file named `file`, with the bytes of the data files it names
/// ([`super::data_files`]) keyed by name.
pub fn validate(
    raw: &PopulationFile,
    file: &str,
    data: &BTreeMap<String, Vec<u8>>,
) -> Result<Population, PopulationError> {
    let ck = Ck { file };
    if raw.limbs == 0 || raw.limbs > MAX_LIMBS {
        let hours = |s: f64| raw.limbs as f64 * s / 3600.0;
        return Err(ck.err(
            "limbs",
            raw.limbs,
            format!(
                "must lie in 1..={MAX_LIMBS}: each limb is a solve of the design ({}–{} s at Fast), so these would take {:.0}–{:.0} h on one core; split a larger study into populations of other seeds",
                LIMB_SOLVE_S.0,
                LIMB_SOLVE_S.1,
                hours(LIMB_SOLVE_S.0),
                hours(LIMB_SOLVE_S.1)
            ),
        ));
    }
    let min_fitted = ck.range("min_fitted", raw.min_fitted.unwrap_or(0.9), 0.0, 1.0, "")?;
    let robust_limbs = raw.robust_limbs.unwrap_or(raw.limbs);
    if robust_limbs == 0 || robust_limbs > raw.limbs {
        return Err(ck.err(
            "robust_limbs",
            robust_limbs,
            format!("must lie in 1..={} (the population's limbs)", raw.limbs),
        ));
    }
    let model = match &raw.model {
        m @ ModelFile::Anthropometric { .. } => anthropometric_model(&ck, m)?,
        m @ ModelFile::ShapeModel { .. } => shape_model(&ck, m, data)?,
    };
    Ok(Population {
        name: raw.name.clone().unwrap_or_else(|| file.to_string()),
        file: file.to_string(),
        seed: raw.seed,
        limbs: raw.limbs,
        model,
        statistic: raw.statistic.unwrap_or(Statistic::P95),
        min_fitted,
        robust_limbs,
        fingerprint: fingerprint(raw, data),
    })
}

/// The anthropometric model's groups and ellipticity, checked.
fn anthropometric_model(ck: &Ck<'_>, model: &ModelFile) -> Result<Model, PopulationError> {
    let ModelFile::Anthropometric {
        groups,
        ellipticity,
        truncate_sd,
    } = model
    else {
        return Err(ck.err("model", "?", "not this kind of model"));
    };
    let truncate_sd = truncation(ck, *truncate_sd)?;
    let (e_mean, e_sd) = match ellipticity {
        Some(e) => (
            ck.range("model.ellipticity.mean", e.mean, MIN_ELLIPTICITY, 3.0, "")?,
            ck.range("model.ellipticity.sd", e.sd, 0.0, 0.5, "")?,
        ),
        None => (1.0, 0.0),
    };
    // the most elliptic section drawn, μ − t σ, within the range a mean may take
    if e_mean - truncate_sd * e_sd < MIN_ELLIPTICITY {
        return Err(ck.err(
            "model.ellipticity.sd",
            e_sd,
            format!(
                "mean − truncate_sd × sd = {:.3} must stay ≥ {MIN_ELLIPTICITY}",
                e_mean - truncate_sd * e_sd
            ),
        ));
    }
    Ok(Model::Anthropometric(Anthropometric {
        groups: validate_groups(ck, groups, truncate_sd)?,
        ellipticity: (e_mean, e_sd),
        truncate_sd,
    }))
}

/// The shape model: its meshes (from `data`), tibia lengths, axis and crop, checked.
fn shape_model(
    ck: &Ck<'_>,
    model: &ModelFile,
    data: &BTreeMap<String, Vec<u8>>,
) -> Result<Model, PopulationError> {
    let ModelFile::ShapeModel {
        mean,
        modes,
        truncate_sd,
        tibia_length_mm,
        design_tibia_mm,
        axis_mm,
        crop_mm,
    } = model
    else {
        return Err(ck.err("model", "?", "not this kind of model"));
    };
    let bytes = |name: &str| {
        data.get(name)
            .map(Vec::as_slice)
            .ok_or_else(|| PopulationError::Data {
                file: name.to_string(),
                message: "not read (the caller hands over every file data_files names)".into(),
            })
    };
    let mean_bytes = bytes(mean)?;
    let mut mode_data = Vec::with_capacity(modes.len());
    for m in modes {
        mode_data.push(ModeData {
            name: &m.name,
            plus: (&m.plus, bytes(&m.plus)?),
            minus: (&m.minus, bytes(&m.minus)?),
            at_sd: m.at_sd,
        });
    }
    if modes.is_empty() {
        return Err(ck.err("model.modes", "[]", "give at least one mode"));
    }
    let shape = ShapeModel::from_stl((mean, mean_bytes), &mode_data)?;
    let lo = ck.range(
        "model.tibia_length_mm.0",
        tibia_length_mm.0,
        100.0,
        700.0,
        " mm",
    )?;
    let hi = ck.range(
        "model.tibia_length_mm.1",
        tibia_length_mm.1,
        lo,
        700.0,
        " mm",
    )?;
    let design = ck.range(
        "model.design_tibia_mm",
        design_tibia_mm.unwrap_or(380.8),
        100.0,
        700.0,
        " mm",
    )?;
    let point = |name: &str, p: (f64, f64, f64)| -> Result<[f64; 3], PopulationError> {
        let mut out = [0.0; 3];
        for (k, v) in [p.0, p.1, p.2].into_iter().enumerate() {
            out[k] = ck.range(
                &format!("model.axis_mm.{name}.{k}"),
                v,
                -5000.0,
                5000.0,
                " mm",
            )?;
        }
        Ok(out)
    };
    let a = point("0", axis_mm.0)?;
    let b = point("1", axis_mm.1)?;
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
    if len < 10.0 {
        return Err(ck.err(
            "model.axis_mm",
            format!("{axis_mm:?}"),
            "two points at least 10 mm apart (distal first)",
        ));
    }
    Ok(Model::ShapeModel(ShapeLimbs {
        names: modes.iter().map(|m| m.name.clone()).collect(),
        shape,
        truncate_sd: truncation(ck, *truncate_sd)?,
        tibia_m: (lo * M_PER_MM, hi * M_PER_MM),
        design_tibia_m: design * M_PER_MM,
        axis_m: (a.map(|v| v * M_PER_MM), b.map(|v| v * M_PER_MM)),
        crop_m: match crop_mm {
            None => None,
            Some((from, to)) => {
                let f = ck.range("model.crop_mm.0", *from, -5000.0, 5000.0, " mm")?;
                let t = ck.range(
                    "model.crop_mm.1",
                    *to,
                    f + 10.0,
                    5000.0,
                    " mm (10 mm past the start)",
                )?;
                Some((f * M_PER_MM, t * M_PER_MM))
            }
        },
    }))
}

/// The hash of everything a population's limbs and robust search depend on: its parsed file
/// and the bytes of the data files it names, in the order [`super::data_files`] gives them.
fn fingerprint(raw: &PopulationFile, data: &BTreeMap<String, Vec<u8>>) -> String {
    let mut bytes = format!("{raw:?}").into_bytes();
    for name in super::data_files(raw) {
        bytes.extend_from_slice(name.as_bytes());
        bytes.extend_from_slice(data.get(&name).map_or(&[][..], Vec::as_slice));
    }
    cuff_optimise::config::fnv1a_hex(&bytes)
}

fn truncation(ck: &Ck<'_>, t: Option<f64>) -> Result<f64, PopulationError> {
    ck.range("model.truncate_sd", t.unwrap_or(2.5), 0.5, 10.0, " SD")
}

/// The groups: shares normalised, stations the same in every group, correlations factorised,
/// and every girth a draw can reach, `μ_k − t σ_k Σ_j |L_kj|` with scores within `±t`, at least
/// [`MIN_GIRTH_MM`].
fn validate_groups(
    ck: &Ck<'_>,
    groups: &[GroupFile],
    truncate_sd: f64,
) -> Result<Vec<Group>, PopulationError> {
    if groups.is_empty() {
        return Err(ck.err("model.groups", "[]", "give at least one group"));
    }
    let total: f64 = groups.iter().map(|g| g.share.max(0.0)).sum();
    let mut out = Vec::with_capacity(groups.len());
    for (gi, g) in groups.iter().enumerate() {
        let f = format!("model.groups[{gi}]");
        ck.range(&format!("{f}.share"), g.share, 1e-9, 1e9, "")?;
        if g.girths.is_empty() {
            return Err(ck.err(&format!("{f}.girths"), "[]", "give at least one girth"));
        }
        let mut axial = Vec::new();
        let mut mean = Vec::new();
        let mut sd = Vec::new();
        for (k, s) in g.girths.iter().enumerate() {
            let gf = format!("{f}.girths[{k}]");
            let z = ck.range(&format!("{gf}.axial_mm"), s.axial_mm, 0.0, 5000.0, " mm")?;
            if axial.last().is_some_and(|&p: &f64| z <= p * 1e3) {
                return Err(ck.err(
                    &format!("{gf}.axial_mm"),
                    z,
                    "stations in increasing axial_mm",
                ));
            }
            let m = ck.range(
                &format!("{gf}.mean_mm"),
                s.mean_mm,
                MIN_GIRTH_MM,
                2000.0,
                " mm",
            )?;
            let d = ck.range(
                &format!("{gf}.sd_mm"),
                s.sd_mm,
                0.0,
                m / 4.0,
                " mm (a quarter of the mean)",
            )?;
            axial.push(z * M_PER_MM);
            mean.push(m * M_PER_MM);
            sd.push(d * M_PER_MM);
        }
        if let Some(first) = out.first() {
            let first: &Group = first;
            if first.axial_m != axial {
                return Err(ck.err(
                    &format!("{f}.girths"),
                    format!("{} stations", axial.len()),
                    "the same stations (axial_mm) as the first group's",
                ));
            }
        }
        let n = axial.len();
        let corr = match &g.correlation {
            None => (0..n)
                .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
                .collect(),
            Some(c) => c.clone(),
        };
        let chol = cholesky(ck, &format!("{f}.correlation"), &corr, n)?;
        for (k, row) in chol.iter().enumerate() {
            let reach = truncate_sd * sd[k] * row.iter().map(|v| v.abs()).sum::<f64>();
            let least_mm = (mean[k] - reach) / M_PER_MM;
            if least_mm < MIN_GIRTH_MM {
                return Err(ck.err(
                    &format!("{f}.girths[{k}].sd_mm"),
                    sd[k] / M_PER_MM,
                    format!(
                        "draws within ±{truncate_sd} SD reach a girth of {least_mm:.1} mm; \
                         it must stay ≥ {MIN_GIRTH_MM} mm"
                    ),
                ));
            }
        }
        out.push(Group {
            name: g.name.clone(),
            share: g.share / total,
            axial_m: axial,
            mean_m: mean,
            sd_m: sd,
            chol,
        });
    }
    Ok(out)
}

/// The lower Cholesky factor `L` (`L Lᵀ = R`) of a correlation matrix `R`, checked square,
/// symmetric, unit-diagonal, entries in [−1, 1], positive definite.
fn cholesky(
    ck: &Ck<'_>,
    field: &str,
    r: &[Vec<f64>],
    n: usize,
) -> Result<Vec<Vec<f64>>, PopulationError> {
    let bad = |why: &str| ck.err(field, format!("{r:?}"), why);
    if r.len() != n || r.iter().any(|row| row.len() != n) {
        return Err(bad(&format!(
            "a {n} × {n} matrix, one row and column per girth"
        )));
    }
    for (i, row) in r.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            if !v.is_finite() || v.abs() > 1.0 || (v - r[j][i]).abs() > 1e-9 {
                return Err(bad("a symmetric matrix of correlations in [−1, 1]"));
            }
        }
        if (row[i] - 1.0).abs() > 1e-12 {
            return Err(bad("ones on the diagonal"));
        }
    }
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = r[i][i] - s;
                if d <= 1e-10 {
                    return Err(bad(
                        "a positive definite matrix (these correlations cannot all hold at once)",
                    ));
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (r[i][j] - s) / l[j][j];
            }
        }
    }
    Ok(l)
}
