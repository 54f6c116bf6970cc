//! The damped coupling laws fitted to a gait sequence, in the forms multibody users load: per
//! sagittal axis an OpenSim `<ForceSet>` (`coupling_<axis>_opensim.xml`, one
//! `ExpressionBasedCoordinateForce` per law, the best-fitting one applying), a MuJoCo `<default>`
//! snippet (`coupling_<axis>_mujoco.xml`) and the plain table (`coupling_<axis>.csv`: one row
//! per law, its errors and parameters with units), and for all axes `coupling_laws.json` (the
//! tables, the MuJoCo numbers, which law OpenSim applies).
//! The mapping onto MuJoCo is documented in `cuff_fit::export::mujoco`.

use crate::common::output::slug;
use cuff_fit::export::mujoco::{self, MujocoParameters};
use cuff_fit::export::{opensim, table};
use cuff_fit::{DampedModel, DampedModels};
use cuff_strap::gait::GaitResult;
use cuff_strap::solution::dof_name;
use serde::Serialize;

/// One axis in `coupling_laws.json` and summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct AxisLaws {
    /// `x` (the anterior displacement at the load point) or `tilt_y` (the sagittal angle).
    pub axis: &'static str,
    /// The fitted laws, or why none could be.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table: Option<table::ParameterTable>,
    /// The law the OpenSim force set applies: the best R².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub opensim_applies: Option<&'static str>,
    /// MuJoCo's numbers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mujoco: Option<MujocoParameters>,
    /// Why an axis or an export is missing.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// The files written for it.
    pub files: Vec<String>,
}

/// The best-fitting law (highest R²).
fn best(m: &DampedModels) -> DampedModel {
    DampedModel::ALL
        .into_iter()
        .filter_map(|d| m.quality(d).map(|q| (d, q.r_squared)))
        .fold(
            (DampedModel::LinearSpringDamper, f64::NEG_INFINITY),
            |a, b| {
                if b.1 > a.1 {
                    b
                } else {
                    a
                }
            },
        )
        .0
}

/// Every export of the sequence's fits: `(file name, bytes)` and the per-axis summary.
pub fn coupling_files(g: &GaitResult) -> (Vec<(String, Vec<u8>)>, Vec<AxisLaws>) {
    let mut files = Vec::new();
    let mut axes = Vec::new();
    for f in &g.fits {
        let axis = dof_name(f.axis);
        let mut a = AxisLaws {
            axis,
            table: None,
            opensim_applies: None,
            mujoco: None,
            notes: Vec::new(),
            files: Vec::new(),
        };
        let m = match &f.models {
            Ok(m) => m,
            Err(e) => {
                a.notes.push(format!("no law fitted: {e}"));
                axes.push(a);
                continue;
            }
        };
        a.notes.extend(
            m.unfitted
                .iter()
                .map(|u| format!("{}: {}", u.model.name(), u.reason)),
        );
        let active = best(m);
        let coordinate = format!("cuff_{}", slug(axis));
        match opensim::force_set(m, &coordinate, active) {
            Ok(xml) => {
                let name = format!("coupling_{}_opensim.xml", slug(axis));
                files.push((name.clone(), xml.into_bytes()));
                a.files.push(name);
                a.opensim_applies = Some(active.name());
            }
            Err(e) => a.notes.push(format!("OpenSim: {e}")),
        }
        let mass = if m.rotational {
            g.segment.1
        } else {
            g.segment.0
        };
        match mujoco::parameters(m, mass) {
            Ok(p) => {
                let name = format!("coupling_{}_mujoco.xml", slug(axis));
                files.push((name.clone(), mujoco::xml(&p).into_bytes()));
                a.files.push(name);
                a.mujoco = Some(p);
            }
            Err(e) => a.notes.push(format!("MuJoCo: {e}")),
        }
        let name = format!("coupling_{}.csv", slug(axis));
        files.push((name.clone(), table::csv(m).into_bytes()));
        a.files.push(name);
        a.table = Some(table::table(m));
        a.files.push("coupling_laws.json".to_owned());
        axes.push(a);
    }
    if let Ok(json) = serde_json::to_string_pretty(&axes) {
        files.push(("coupling_laws.json".to_owned(), json.into_bytes()));
    }
    (files, axes)
}
