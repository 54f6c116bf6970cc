//! OpenSim 4 forces: each fitted law as an `ExpressionBasedCoordinateForce`, and the linear
//! spring–damper also as OpenSim's native `SpringGeneralizedForce`, in a `<ForceSet>` snippet a
//! user pastes into a model's `.osim`.
//!
//! `ExpressionBasedCoordinateForce` (OpenSim's `Simulation/Model/ExpressionBasedCoordinateForce.h`)
//! has the properties `coordinate` (the coordinate's name) and `expression` (the force in the
//! coordinate's value `q` and its speed `qdot`, parsed by Lepton: `+ - * / ^`, `max`, `min`,
//! `exp`, `sqrt`, …; written without whitespace, which older versions required). The force is
//! the generalised force applied to the coordinate, i.e. our restoring force; the coordinate
//! must be the limb's motion relative to the shells with `q = 0` at the secured state.
//!
//! ```text
//! linear:          -k*q-b*qdot
//! precompression:  -k1*max(0,x_static1+q)+k2*max(0,x_static2-q)-b*qdot
//! Hunt–Crossley:   -k₊*max(0,q-x0₊)^n₊*(1+λ₊*qdot) + k₋*max(0,x0₋-q)^n₋*(1-λ₋*qdot)
//! ```
//!
//! `SpringGeneralizedForce` (`Actuators/SpringGeneralizedForce.cpp`) applies
//! `-stiffness*(q - rest_length) - viscosity*qdot`: the linear law with `stiffness = k`,
//! `viscosity = b`, `rest_length = 0`. It is the more natural form of that law in OpenSim (no
//! expression to parse) and is written beside the expression form.
//!
//! The laws are alternatives: in the force set only the chosen one applies
//! (`<appliesForce>true</appliesForce>`); the others are there switched off
//! (`appliesForce` false), so a user compares them by switching.

use super::{operand, xml_escape};
use crate::{DampedModel, DampedModels, FitError, HuntCrossleySide, Side};

/// The force name each law gets in the force set: `cuff_<model>`.
pub(crate) fn force_name(model: DampedModel) -> String {
    format!("cuff_{}", model.name())
}

/// The name of the `SpringGeneralizedForce` form of the linear law.
pub(crate) const SPRING_GENERALIZED_FORCE_NAME: &str = "cuff_linear_spring_damper_native";

fn side_expression(side: &HuntCrossleySide) -> String {
    let (k, n, l, x0) = (
        operand(side.k_n_per_m_pow_n),
        operand(side.exponent),
        operand(side.lambda_s_per_m),
        operand(side.x0_m),
    );
    match side.side {
        Side::Positive => format!("-{k}*max(0,q-{x0})^{n}*(1+{l}*qdot)"),
        Side::Negative => format!("{k}*max(0,{x0}-q)^{n}*(1-{l}*qdot)"),
    }
}

/// The `expression` of `model` in `q` and `qdot` (see the module docs).
pub fn expression(models: &DampedModels, model: DampedModel) -> Result<String, FitError> {
    match model {
        DampedModel::LinearSpringDamper => {
            let m = &models.linear_spring_damper;
            Ok(format!(
                "-{}*q-{}*qdot",
                operand(m.k_n_per_m),
                operand(m.b_n_s_per_m)
            ))
        }
        DampedModel::PrecompressionSpringDamper => {
            let m = models
                .precompression_spring_damper
                .ok_or_else(|| models.not_fitted(model))?;
            Ok(format!(
                "-{}*max(0,{}+q)+{}*max(0,{}-q)-{}*qdot",
                operand(m.k1_n_per_m),
                operand(m.x_static1_m),
                operand(m.k2_n_per_m),
                operand(m.x_static2_m),
                operand(m.b_n_s_per_m)
            ))
        }
        DampedModel::HuntCrossley => {
            let m = models
                .hunt_crossley
                .ok_or_else(|| models.not_fitted(model))?;
            let terms: Vec<String> = m.sides().map(side_expression).collect();
            // A negative side's term starts with its (positive) stiffness: join with `+`.
            Ok(terms.join("+"))
        }
    }
}

/// One `ExpressionBasedCoordinateForce` element for `model` on `coordinate`.
pub(crate) fn expression_force(
    models: &DampedModels,
    model: DampedModel,
    coordinate: &str,
    applies: bool,
) -> Result<String, FitError> {
    Ok(format!(
        "<ExpressionBasedCoordinateForce name=\"{}\">\n\
         \t<appliesForce>{applies}</appliesForce>\n\
         \t<coordinate>{}</coordinate>\n\
         \t<expression>{}</expression>\n\
         </ExpressionBasedCoordinateForce>",
        force_name(model),
        xml_escape(coordinate),
        xml_escape(&expression(models, model)?)
    ))
}

/// The linear law as a `SpringGeneralizedForce` on `coordinate`.
pub(crate) fn spring_generalized_force(
    models: &DampedModels,
    coordinate: &str,
    applies: bool,
) -> String {
    let m = &models.linear_spring_damper;
    format!(
        "<SpringGeneralizedForce name=\"{SPRING_GENERALIZED_FORCE_NAME}\">\n\
         \t<appliesForce>{applies}</appliesForce>\n\
         \t<coordinate>{}</coordinate>\n\
         \t<stiffness>{}</stiffness>\n\
         \t<rest_length>0e0</rest_length>\n\
         \t<viscosity>{}</viscosity>\n\
         </SpringGeneralizedForce>",
        xml_escape(coordinate),
        super::num(m.k_n_per_m),
        super::num(m.b_n_s_per_m)
    )
}

/// A `<ForceSet>` with every fitted law on `coordinate`, `active` applying and the others
/// switched off; the `SpringGeneralizedForce` form of the linear law is written switched off.
pub fn force_set(
    models: &DampedModels,
    coordinate: &str,
    active: DampedModel,
) -> Result<String, FitError> {
    if models.force(active, 0.0, 0.0).is_none() {
        return Err(models.not_fitted(active));
    }
    let mut out = String::from(
        "<!-- cuff coupling laws: alternatives, only one should apply; q = limb motion relative \
         to the shells, 0 at the secured state -->\n<ForceSet>\n\t<objects>\n",
    );
    for model in DampedModel::ALL {
        if models.force(model, 0.0, 0.0).is_none() {
            continue;
        }
        let element = expression_force(models, model, coordinate, model == active)?;
        out.push_str(&indent(&element, 2));
    }
    out.push_str(&indent(
        &spring_generalized_force(models, coordinate, false),
        2,
    ));
    out.push_str("\t</objects>\n\t<groups />\n</ForceSet>\n");
    Ok(out)
}

fn indent(block: &str, tabs: usize) -> String {
    let pad = "\t".repeat(tabs);
    block.lines().map(|l| format!("{pad}{l}\n")).collect()
}
