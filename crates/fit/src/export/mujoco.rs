//! MuJoCo parameters for the fitted laws, and the mapping.
//!
//! **Linear spring–damper → joint.** A MuJoCo joint's passive force is
//! `−stiffness (qpos − springref) − damping qvel` in physical units (N/m and N·s/m on a
//! `slide` joint, N·m/rad and N·m·s/rad on a `hinge`), so the law maps exactly:
//! `stiffness = k`, `damping = b`, `springref = 0` (the joint's `qpos = 0` must be the secured
//! state; the joint is the limb's motion relative to the shells along the axis).
//!
//! **Precompression spring–damper → joint.** A joint spring is one straight line. The joint gets
//! the two-sided stiffness `k₁ + k₂` (with `damping = b`, `springref = 0`), which is exact inside
//! the preload band `−x_static1 ≤ q ≤ x_static2` — at rest the two sides' preloads `P` cancel,
//! so the joint is right there too. What it misses: beyond the band one side separates and the
//! stiffness drops to `k₁` (q > x_static2) or `k₂` (q < −x_static1), with the preload `P`
//! carried on; the joint stays at `k₁ + k₂`, so it over-predicts the force beyond separation.
//! The band and the one-sided stiffnesses are in [`MujocoPrecompression`] (the JSON) for a user who models them otherwise
//! (e.g. a tendon or an actuator with its own law).
//!
//! **Hunt–Crossley → contact `solref` in the direct form.** MuJoCo's contact is a soft
//! constraint: with `solref = "−stiffness −damping"` (both negative) the solver drives the
//! penetration `r` towards the reference acceleration `a_ref = −B ṙ − K d(r) r`, with
//! `K = stiffness / d_width²`, `B = damping / d_width` and the impedance `d(r)` from `solimp`
//! (MuJoCo's documentation recommends this form for system identification). We write
//! `solimp = "0.9999 0.9999 0.001 0.5 2"` (a constant impedance at MuJoCo's maximum, so the
//! contact follows its reference) and pre-multiply by `d_width²` and `d_width`, so that MuJoCo's
//! `K` and `B` are exactly `k_op / m` and `c_op / m`:
//!
//! ```text
//! k_op = k δ_opⁿ⁻¹          (secant stiffness: k_op δ_op = k δ_opⁿ)
//! c_op = k λ δ_opⁿ          (Hunt–Crossley damping at δ_op)
//! solref = "−k_op/m·d_width²  −c_op/m·d_width"
//! ```
//!
//! where `δ_op` is the side's RMS indentation over the fitted series and `m` the effective mass
//! the contact moves (kg, or kg·m² for a rotational axis; the caller gives it — e.g. the limb
//! segment's mass). The contact surface belongs at the side's contact origin `x₀` (penetration
//! `r = δ`). Caveats — what MuJoCo's soft contact cannot represent: (1) its force is linear in
//! penetration and velocity, so the exponent `n` is lost (exact at `δ_op` only; `solimp`'s
//! depth-dependent impedance stiffens with depth but is not a power law); (2) the damping is
//! not scaled by `δⁿ`, so the contact does not start at zero damping as Hunt–Crossley's does;
//! (3) `K` and `B` are accelerations per unit penetration and velocity, so the force scales
//! with the contact's actual effective mass in the model (MuJoCo's inverse of the constraint's
//! `diagApprox`); if it differs from `m`, so does the force; (4) the contact force never pulls.

use serde::{Deserialize, Serialize};

use super::{num, xml_escape};
use crate::{DampedModel, DampedModels, FitError, HuntCrossleySide, Side};

/// `solimp` written with every contact: constant impedance `d = 0.9999` (MuJoCo's maximum).
pub(crate) const SOLIMP_CONSTANT: [f64; 5] = [0.9999, 0.9999, 0.001, 0.5, 2.0];

/// A joint's passive spring and damper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MujocoJoint {
    /// `true`: `hinge`; `false`: `slide`.
    pub hinge: bool,
    /// `stiffness` (N/m or N·m/rad).
    pub stiffness: f64,
    /// `damping` (N·s/m or N·m·s/rad).
    pub damping: f64,
    /// `springref` (m or rad).
    pub springref: f64,
}

/// The precompression model on a joint, with what the joint misses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MujocoPrecompression {
    /// The joint: the two-sided stiffness `k₁ + k₂`, damping `b`.
    pub joint: MujocoJoint,
    /// Lower end of the preload band, where side 1 separates: `−x_static1`.
    pub band_lower: f64,
    /// Upper end of the preload band, where side 2 separates: `x_static2`.
    pub band_upper: f64,
    /// Stiffness beyond the upper end (`k₁`), which the joint does not have.
    pub stiffness_above_band: f64,
    /// Stiffness beyond the lower end (`k₂`), which the joint does not have.
    pub stiffness_below_band: f64,
    /// Preload each side carries at the secured state.
    pub preload: f64,
}

/// One Hunt–Crossley side as a MuJoCo contact in `solref`'s direct form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MujocoContact {
    /// The side.
    pub side: Side,
    /// `solref = [−stiffness, −damping]` (direct form, see the module docs).
    pub solref: [f64; 2],
    /// `solimp`.
    pub solimp: [f64; 5],
    /// Where the contact surface goes: the side's contact origin `x₀` (m or rad).
    pub contact_origin: f64,
    /// Indentation the law is linearised at, `δ_op` (m or rad).
    pub operating_indentation: f64,
    /// Secant stiffness at `δ_op`, `k δ_opⁿ⁻¹` (N/m or N·m/rad).
    pub stiffness_at_operating_point: f64,
    /// Damping at `δ_op`, `k λ δ_opⁿ` (N·s/m or N·m·s/rad).
    pub damping_at_operating_point: f64,
    /// Effective mass the reference accelerations were divided by (kg or kg·m²).
    pub effective_mass: f64,
}

/// Every fitted law in MuJoCo's terms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MujocoParameters {
    /// Rotational axis (`hinge`, rad, N·m) or translational (`slide`, m, N).
    pub rotational: bool,
    /// The linear spring–damper as a joint (exact).
    pub linear_spring_damper: MujocoJoint,
    /// The precompression spring–damper as a joint (exact inside the preload band).
    pub precompression_spring_damper: Option<MujocoPrecompression>,
    /// Hunt–Crossley, one contact per fitted side.
    pub hunt_crossley: Vec<MujocoContact>,
}

fn contact(side: &HuntCrossleySide, effective_mass: f64) -> MujocoContact {
    let d = side.operating_indentation_m;
    let k_op = side.k_n_per_m_pow_n * d.powf(side.exponent - 1.0);
    let c_op = side.k_n_per_m_pow_n * side.lambda_s_per_m * d.powf(side.exponent);
    let d_width = SOLIMP_CONSTANT[1];
    MujocoContact {
        side: side.side,
        solref: [
            -k_op / effective_mass * d_width * d_width,
            -c_op / effective_mass * d_width,
        ],
        solimp: SOLIMP_CONSTANT,
        contact_origin: side.x0_m,
        operating_indentation: d,
        stiffness_at_operating_point: k_op,
        damping_at_operating_point: c_op,
        effective_mass,
    }
}

/// The MuJoCo parameters of every fitted law; `effective_mass` (kg, or kg·m² for a rotational
/// axis) scales the Hunt–Crossley contacts' `solref` (see the module docs).
pub fn parameters(
    models: &DampedModels,
    effective_mass: f64,
) -> Result<MujocoParameters, FitError> {
    if !(effective_mass.is_finite() && effective_mass > 0.0) {
        return Err(FitError::InvalidEffectiveMass {
            value: effective_mass,
        });
    }
    let hinge = models.rotational;
    let l = &models.linear_spring_damper;
    let precompression = models
        .precompression_spring_damper
        .map(|p| MujocoPrecompression {
            joint: MujocoJoint {
                hinge,
                stiffness: p.two_sided_stiffness_n_per_m,
                damping: p.b_n_s_per_m,
                springref: 0.0,
            },
            band_lower: -p.x_static1_m,
            band_upper: p.x_static2_m,
            stiffness_above_band: p.k1_n_per_m,
            stiffness_below_band: p.k2_n_per_m,
            preload: p.preload_n,
        });
    let hunt_crossley = models
        .hunt_crossley
        .map(|h| h.sides().map(|s| contact(s, effective_mass)).collect())
        .unwrap_or_default();
    Ok(MujocoParameters {
        rotational: models.rotational,
        linear_spring_damper: MujocoJoint {
            hinge,
            stiffness: l.k_n_per_m,
            damping: l.b_n_s_per_m,
            springref: 0.0,
        },
        precompression_spring_damper: precompression,
        hunt_crossley,
    })
}

/// The default class each law gets: `cuff_<model>` (and `_positive`/`_negative` per contact).
pub(crate) fn class_name(model: DampedModel, side: Option<Side>) -> String {
    match side {
        Some(s) => format!("cuff_{}_{s}", model.name()),
        None => format!("cuff_{}", model.name()),
    }
}

fn joint_element(j: &MujocoJoint) -> String {
    format!(
        "<joint type=\"{}\" stiffness=\"{}\" damping=\"{}\" springref=\"{}\"/>",
        if j.hinge { "hinge" } else { "slide" },
        num(j.stiffness),
        num(j.damping),
        num(j.springref)
    )
}

fn join_nums(values: &[f64]) -> String {
    values.iter().map(|&v| num(v)).collect::<Vec<_>>().join(" ")
}

/// An `<mujoco><default>` snippet: one default class per law, a `<joint>` for the spring–dampers
/// and a `<geom>` with `solref`/`solimp` per Hunt–Crossley side.
pub fn xml(p: &MujocoParameters) -> String {
    let mut out = String::from(
        "<mujoco model=\"cuff coupling laws\">\n\
         \t<!-- alternatives: give the limb-to-shell joint ONE of the joint classes; the \
         contact classes go on the contact geoms, placed at their contact origin -->\n\
         \t<default>\n",
    );
    let mut class = |name: String, element: String| {
        out.push_str(&format!(
            "\t\t<default class=\"{}\">\n\t\t\t{element}\n\t\t</default>\n",
            xml_escape(&name)
        ));
    };
    class(
        class_name(DampedModel::LinearSpringDamper, None),
        joint_element(&p.linear_spring_damper),
    );
    if let Some(pc) = &p.precompression_spring_damper {
        class(
            class_name(DampedModel::PrecompressionSpringDamper, None),
            joint_element(&pc.joint),
        );
    }
    for c in &p.hunt_crossley {
        class(
            class_name(DampedModel::HuntCrossley, Some(c.side)),
            format!(
                "<geom solref=\"{}\" solimp=\"{}\"/>",
                join_nums(&c.solref),
                join_nums(&c.solimp)
            ),
        );
    }
    out.push_str("\t</default>\n</mujoco>\n");
    out
}
