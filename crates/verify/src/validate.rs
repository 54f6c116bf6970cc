//! The built-in validation suite: every rung against closed forms and finite elements.
//!
//! Rows are `(case, model, quantity, value, reference, relative error, tolerance, pass,
//! seconds)`. References come from
//!
//! * **Hertz** (Johnson, *Contact Mechanics*, 1985, §4.2 and §4.3), computed here:
//!   sphere `a = √(Rδ)`, `F = (4/3)E*√R δ^{3/2}`, `p₀ = 3F/(2πa²)`, `p̄ = F/(πa²)`;
//!   plane-strain cylinder under load `W'`: `a = √(4W'R/(πE*))`, `p₀ = 2W'/(πa)`.
//!   cuff's indenters are exact circles, Hertz's are parabolae: the difference is of order
//!   `(a/R)²` (0.1 % in force for the sphere cases), inside the 1 % tolerance.
//! * **Finite elements**: `fe_thin_layer.json`, embedded from `crates/verify/reference/`
//!   ([`builtin_fe_cases`]) or parsed from text the caller read ([`parse_fe_cases`]); its
//!   numbers are expected values only, never copied into the engine.
//! * **The thesis case** (ch. 8, Table 8.1): sphere R = 100 mm, 1 mm into foam with ν = 0.05,
//!   every model side by side as ratios to Hertz, next to the ratios the thesis published.
//!   The thesis does not state its foam thickness; its foundation depth `H` "can also be
//!   treated as the width of the contact arc" (thesis §8.2), so the Winkler and Pasternak rows
//!   use a layer of thickness `2a_Hertz`. The published ratios are shown for comparison only
//!   and never used as an expected value (the thesis' absolute numbers are not self-consistent,
//!   DESIGN §1).
//!
//! Tolerances: layered elastic and half-space 1 % (issue 3), `Auto` at Balanced 2 %; Winkler
//! and Pasternak have no tolerance (their errors are reported, not hidden, and never fail the
//! suite).

use serde::Serialize;
use std::f64::consts::PI;
use std::time::Instant;

use crate::error::VerifyError;
use cuff_foundation::ladder::elastic::kernel::Compliance;
use cuff_foundation::ladder::elastic::{self, Control};
use cuff_foundation::ladder::indentation::Solved;
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{auto, Body, Indenter};
use cuff_foundation::material::plane_strain_modulus;
use cuff_foundation::material::Layer;
use cuff_foundation::FoundationError;
use cuff_foundation::{Fidelity, Model};

/// The finite-element reference of bonded thin layers, embedded in the binary.
pub const FE_THIN_LAYER_JSON: &str = include_str!("../reference/fe_thin_layer.json");
/// The Hertz closed-form reference, embedded in the binary.
pub const HERTZ_CLOSED_FORM_JSON: &str = include_str!("../reference/hertz_closed_form.json");
/// The name the embedded finite-element reference is reported under.
pub const BUILTIN_FE_SOURCE: &str = "built-in fe_thin_layer.json";

/// Tolerance of the exact rungs (layered elastic, half-space).
pub(crate) const EXACT_RUNG_TOLERANCE: f64 = 0.01;
/// Tolerance of `Auto` at Balanced.
pub(crate) const AUTO_BALANCED_TOLERANCE: f64 = 0.02;

/// Ratios to Hertz published in the thesis, Table 8.1 (Winkler and Pasternak rows):
/// `(model, quantity, ratio)`. Display only (module docs).
pub(crate) const THESIS_TABLE_8_1_RATIOS: [(&str, &str, f64); 6] = [
    ("Winkler", "p_max", 0.56),
    ("Winkler", "p_mean", 0.37),
    ("Winkler", "force", 1.7),
    ("Pasternak", "p_max", 1.03),
    ("Pasternak", "p_mean", 1.11),
    ("Pasternak", "force", 2.6),
];

/// One line of the validation table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ValidationRow {
    /// The case's name.
    pub case: String,
    /// The model rung.
    pub model: String,
    /// `force` (N or N/m), `p_max` / `p_mean` (Pa), `contact_half_width` (m).
    pub quantity: String,
    /// The engine's value.
    pub value: f64,
    /// The reference value.
    pub reference: f64,
    /// `value/reference − 1`.
    pub rel_error: f64,
    /// `None`: reported only.
    pub tolerance: Option<f64>,
    /// Whether `|rel_error|` is within the tolerance (true when there is none).
    pub pass: bool,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// The thesis' published ratio to Hertz for this model and quantity, where it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thesis_ratio: Option<f64>,
}

struct Reference {
    force: f64,
    p_max: f64,
    half_width: f64,
    p_mean: Option<f64>,
}

fn rows_for(
    case: &str,
    model: &str,
    s: &Solved,
    seconds: f64,
    r: &Reference,
    tolerance: Option<f64>,
    axisymmetric: bool,
) -> Vec<ValidationRow> {
    let mut out = Vec::new();
    let mut push = |quantity: &str, value: f64, reference: f64| {
        let rel = value / reference - 1.0;
        let thesis_ratio = THESIS_TABLE_8_1_RATIOS
            .iter()
            .find(|(m, q, _)| case.starts_with("thesis") && *m == model && *q == quantity)
            .map(|t| t.2);
        out.push(ValidationRow {
            case: case.into(),
            model: model.into(),
            quantity: quantity.into(),
            value,
            reference,
            rel_error: rel,
            tolerance,
            pass: tolerance.is_none_or(|t| rel.is_finite() && rel.abs() <= t),
            seconds,
            thesis_ratio,
        });
    };
    push("force", s.force, r.force);
    push("p_max", s.p_max_pa, r.p_max);
    push("contact_half_width", s.contact_half_width_m, r.half_width);
    if let Some(pm) = r.p_mean {
        let a = s.contact_half_width_m;
        let area = if axisymmetric { PI * a * a } else { 2.0 * a };
        push("p_mean", s.force / area, pm);
    }
    out
}

fn timed<T>(f: impl FnOnce() -> Result<T, FoundationError>) -> Result<(T, f64), FoundationError> {
    let t = Instant::now();
    let v = f()?;
    Ok((v, t.elapsed().as_secs_f64()))
}

/// Hertz sphere on a half-space, depth-controlled: reference values.
fn hertz_sphere(r: f64, d: f64, e_star: f64) -> Reference {
    let a = (r * d).sqrt();
    let f = 4.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5);
    Reference {
        force: f,
        p_max: 1.5 * f / (PI * a * a),
        half_width: a,
        p_mean: Some(f / (PI * a * a)),
    }
}

/// Plane-strain Hertz cylinder under load `W'` on a half-space, solved by the half-space rung.
pub fn half_space_cylinder_under_load(
    radius_m: f64,
    force_per_length_n_per_m: f64,
    youngs_modulus_pa: f64,
    poisson: f64,
    fidelity: Fidelity,
) -> Result<Solved, FoundationError> {
    let e_star = plane_strain_modulus(youngs_modulus_pa, poisson);
    // Grid guess only: the Hertz width; the grid adapts to the contact it finds.
    let guess = (4.0 * force_per_length_n_per_m * radius_m / (PI * e_star)).sqrt();
    elastic::solve(
        &Indenter::Cylinder { radius_m },
        &Compliance::HalfSpace { e_star_pa: e_star },
        Control::Load {
            force: force_per_length_n_per_m,
        },
        fidelity,
        guess,
    )
}

/// Hertz rows: two spheres and a cylinder on half-spaces.
pub(crate) fn hertz_rows(fidelity: Fidelity) -> Result<Vec<ValidationRow>, FoundationError> {
    let mut rows = Vec::new();
    for (name, r, d, e, nu) in [
        ("hertz_sphere_R100_d1_nu0.30", 0.1, 1e-3, 1e6, 0.3),
        ("hertz_sphere_R20_d0.2_nu0.45", 0.02, 2e-4, 2e5, 0.45),
    ] {
        let case = ValidCase {
            indenter: Indenter::Sphere { radius_m: r },
            body: Body::HalfSpace {
                youngs_modulus_pa: e,
                poisson: nu,
            },
            depth_m: d,
            model: Model::HalfSpace,
            fidelity,
        };
        let (s, t) = timed(|| solve_with(&case, Model::HalfSpace))?;
        let reference = hertz_sphere(r, d, plane_strain_modulus(e, nu));
        rows.extend(rows_for(
            name,
            "HalfSpace",
            &s,
            t,
            &reference,
            Some(EXACT_RUNG_TOLERANCE),
            true,
        ));
    }
    let (r, w, e, nu) = (0.05, 1000.0, 1e6, 0.3);
    let (s, t) = timed(|| half_space_cylinder_under_load(r, w, e, nu, fidelity))?;
    let e_star = plane_strain_modulus(e, nu);
    let a = (4.0 * w * r / (PI * e_star)).sqrt();
    let reference = Reference {
        force: w,
        p_max: 2.0 * w / (PI * a),
        half_width: a,
        p_mean: None,
    };
    rows.extend(rows_for(
        "hertz_cylinder_R50_W1000_nu0.30",
        "HalfSpace",
        &s,
        t,
        &reference,
        Some(EXACT_RUNG_TOLERANCE),
        false,
    ));
    Ok(rows)
}

/// The thesis case (module docs): every model as ratios to Hertz.
pub fn thesis_rows(fidelity: Fidelity) -> Result<Vec<ValidationRow>, FoundationError> {
    let (r, d, e, nu) = (0.1, 1e-3, 1e6, 0.05);
    let reference = hertz_sphere(r, d, plane_strain_modulus(e, nu));
    let indenter = Indenter::Sphere { radius_m: r };
    let half_space = ValidCase {
        indenter,
        body: Body::HalfSpace {
            youngs_modulus_pa: e,
            poisson: nu,
        },
        depth_m: d,
        model: Model::HalfSpace,
        fidelity,
    };
    let layer = ValidCase {
        body: Body::BondedLayers(vec![Layer {
            youngs_modulus_pa: e,
            poisson: nu,
            thickness_m: 2.0 * reference.half_width,
        }]),
        model: Model::Auto,
        ..half_space.clone()
    };
    let mut rows = Vec::new();
    let (s, t) = timed(|| solve_with(&half_space, Model::HalfSpace))?;
    rows.extend(rows_for(
        "thesis_sphere_R100_d1_nu0.05",
        "HalfSpace",
        &s,
        t,
        &reference,
        Some(EXACT_RUNG_TOLERANCE),
        true,
    ));
    for m in [Model::Winkler, Model::Pasternak, Model::LayeredElastic] {
        let (s, t) = timed(|| solve_with(&layer, m))?;
        rows.extend(rows_for(
            "thesis_sphere_R100_d1_nu0.05_H=2a",
            m.name(),
            &s,
            t,
            &reference,
            None,
            true,
        ));
    }
    Ok(rows)
}

/// One finite-element case of `fe_thin_layer.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct FeCase {
    /// The case's name.
    pub name: String,
    /// Cylinder radius (m).
    pub radius_m: f64,
    /// Layer thickness (m).
    pub thickness_m: f64,
    /// Layer Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Layer Poisson's ratio.
    pub poisson: f64,
    /// Indentation depth (m).
    pub depth_m: f64,
    /// Reference force per unit length (N/m).
    pub force_per_length_n_per_m: f64,
    /// Reference peak pressure (Pa).
    pub p_max_pa: f64,
    /// Reference contact half-width (m).
    pub contact_half_width_m: f64,
}

impl FeCase {
    /// The case as an indentation experiment.
    pub fn as_case(&self, model: Model, fidelity: Fidelity) -> ValidCase {
        ValidCase {
            indenter: Indenter::Cylinder {
                radius_m: self.radius_m,
            },
            body: Body::BondedLayers(vec![Layer {
                youngs_modulus_pa: self.youngs_modulus_pa,
                poisson: self.poisson,
                thickness_m: self.thickness_m,
            }]),
            depth_m: self.depth_m,
            model,
            fidelity,
        }
    }
}

/// The embedded finite-element cases.
pub fn builtin_fe_cases() -> Result<Vec<FeCase>, VerifyError> {
    parse_fe_cases(FE_THIN_LAYER_JSON, BUILTIN_FE_SOURCE)
}

/// Parse finite-element cases from the text of a `fe_thin_layer.json`-shaped file;
/// `source_name` names it in errors.
pub fn parse_fe_cases(text: &str, source_name: &str) -> Result<Vec<FeCase>, VerifyError> {
    let err = |reason: String| VerifyError::Reference {
        source_name: source_name.to_string(),
        reason,
    };
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| err(e.to_string()))?;
    let cases = v
        .get("cases")
        .and_then(|c| c.as_array())
        .ok_or_else(|| err("no `cases` array".into()))?;
    let mut out = Vec::with_capacity(cases.len());
    for (i, c) in cases.iter().enumerate() {
        let num = |key: &str| -> Result<f64, VerifyError> {
            c.get(key)
                .and_then(|x| x.as_f64())
                .ok_or_else(|| err(format!("case {i}: missing number `{key}`")))
        };
        out.push(FeCase {
            name: c
                .get("case")
                .and_then(|x| x.as_str())
                .unwrap_or("unnamed")
                .to_string(),
            radius_m: num("R_m")?,
            thickness_m: num("h_m")?,
            youngs_modulus_pa: num("E_pa")?,
            poisson: num("nu")?,
            depth_m: num("depth_m")?,
            force_per_length_n_per_m: num("force_per_length_n_per_m")?,
            p_max_pa: num("p_max_pa")?,
            contact_half_width_m: num("contact_half_width_m")?,
        });
    }
    Ok(out)
}

/// Every model on every finite-element case.
pub(crate) fn fe_rows(
    cases: &[FeCase],
    fidelity: Fidelity,
) -> Result<Vec<ValidationRow>, FoundationError> {
    let mut rows = Vec::new();
    for fe in cases {
        let reference = Reference {
            force: fe.force_per_length_n_per_m,
            p_max: fe.p_max_pa,
            half_width: fe.contact_half_width_m,
            p_mean: None,
        };
        for (model, tol) in [
            (Model::LayeredElastic, Some(EXACT_RUNG_TOLERANCE)),
            (
                Model::Auto,
                (fidelity == Fidelity::Balanced).then_some(AUTO_BALANCED_TOLERANCE),
            ),
            (Model::Winkler, None),
            (Model::Pasternak, None),
        ] {
            let case = fe.as_case(model, fidelity);
            let (s, t) = timed(|| solve_with(&case, model))?;
            let label = if model == Model::Auto {
                let m = auto::choose(&case.indenter, &case.body, case.depth_m, fidelity);
                format!("Auto→{}", m.model.name())
            } else {
                model.name().to_string()
            };
            rows.extend(rows_for(&fe.name, &label, &s, t, &reference, tol, false));
        }
    }
    Ok(rows)
}

/// The whole suite: Hertz, the thesis case, and every finite-element case given.
pub fn run_suite(
    fe_cases: &[FeCase],
    fidelity: Fidelity,
) -> Result<Vec<ValidationRow>, FoundationError> {
    let mut rows = hertz_rows(fidelity)?;
    rows.extend(thesis_rows(fidelity)?);
    rows.extend(fe_rows(fe_cases, fidelity)?);
    Ok(rows)
}

/// True when every row with a tolerance passes.
pub fn all_pass(rows: &[ValidationRow]) -> bool {
    rows.iter().all(|r| r.pass)
}
