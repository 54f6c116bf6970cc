//! One indentation experiment: the `IndentCase` file, parsed, validated, converted to SI and
//! solved with the requested (or automatically chosen) rung of the ladder.
//!
//! The file shape is fixed (issue 3 item 5) so that external scripts can generate cases:
//!
//! ```text
//! IndentCase(
//!     indenter: Cylinder(radius_mm: 50.0), // or Sphere(radius_mm: ..) or FlatPunch(radius_mm: ..)
//!     body: BondedLayers([(youngs_modulus_kpa: 1000.0, poisson: 0.30, thickness_mm: 5.0)]),
//!           // top layer first, on a rigid base; or HalfSpace(youngs_modulus_kpa: .., poisson: ..)
//!     depth_mm: 0.5,
//!     model: Auto,         // or Winkler, Pasternak, LayeredElastic, HalfSpace
//!     fidelity: Balanced,  // Fast | Balanced | Reference
//! )
//! ```
//!
//! Cylinder = plane strain, results per unit length. Depth is measured at the first-contact
//! point; the cylinder and sphere are exact circles. Parse → [`IndentCase::validate`] (the only
//! place units convert) → [`solve`].

use serde::{Deserialize, Serialize};
use std::time::Instant;

use crate::error::VerifyError;
use cuff_foundation::ladder::indentation::Solved;
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{auto, Body, Indenter};
use cuff_foundation::material::Layer;
use cuff_foundation::SolveStatus;
use cuff_foundation::{Fidelity, Model};

const MM: f64 = 1e-3;
const KPA: f64 = 1e3;

/// Indenter as written in the case file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum IndenterSpec {
    Cylinder { radius_mm: f64 },
    Sphere { radius_mm: f64 },
    FlatPunch { radius_mm: f64 },
}

/// One layer as written in the case file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    pub youngs_modulus_kpa: f64,
    pub poisson: f64,
    pub thickness_mm: f64,
}

/// Body as written in the case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum BodySpec {
    BondedLayers(Vec<LayerSpec>),
    HalfSpace {
        youngs_modulus_kpa: f64,
        poisson: f64,
    },
}

fn default_model() -> Model {
    Model::Auto
}

fn default_fidelity() -> Fidelity {
    Fidelity::Balanced
}

/// The case file (issue 3 item 5), exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndentCase {
    pub indenter: IndenterSpec,
    pub body: BodySpec,
    pub depth_mm: f64,
    #[serde(default = "default_model")]
    pub model: Model,
    #[serde(default = "default_fidelity")]
    pub fidelity: Fidelity,
}

/// The answer, in the units of the JSON output (issue 3 item 5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IndentResult {
    /// The rung that solved the case.
    pub model: String,
    /// Why that rung (for `Auto`), or "requested".
    pub model_reason: String,
    /// Sphere and punch: force [N].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_n: Option<f64>,
    /// Cylinder: force per unit length [N/m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_per_length_n_per_m: Option<f64>,
    /// Peak contact pressure [kPa].
    pub p_max_kpa: f64,
    /// Sphere and punch: contact radius [mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_radius_mm: Option<f64>,
    /// Cylinder: contact half-width [mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_half_width_mm: Option<f64>,
    /// Pressure through the centre, `[[x_mm, p_kpa], ...]`.
    pub profile: Vec<[f64; 2]>,
    /// Wall time of the solve [s].
    pub solve_seconds: f64,
    /// How the contact solve ended (`"Converged"`, `"MaxIterations"` or `"NoContact"` in JSON).
    pub status: SolveStatus,
    /// Iterations of the contact solver.
    pub iterations: usize,
}

fn positive(field: &str, value: f64) -> Result<f64, VerifyError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(VerifyError::InvalidField {
            field: field.into(),
            value,
            valid: "a finite number > 0".into(),
        })
    }
}

fn poisson(field: &str, value: f64) -> Result<f64, VerifyError> {
    if value.is_finite() && value > -1.0 && value < 0.5 {
        Ok(value)
    } else {
        Err(VerifyError::InvalidField {
            field: field.into(),
            value,
            valid: "in (−1, 0.5) (0.5 is incompressible, outside linear compressible elasticity)"
                .into(),
        })
    }
}

impl IndentCase {
    /// Parse a case from RON text.
    pub fn from_ron(text: &str) -> Result<Self, VerifyError> {
        ron::from_str(text).map_err(|e| VerifyError::Parse(e.to_string()))
    }

    /// Check every field and convert to SI.
    pub fn validate(&self) -> Result<ValidCase, VerifyError> {
        let indenter = match self.indenter {
            IndenterSpec::Cylinder { radius_mm } => Indenter::Cylinder {
                radius_m: positive("indenter.radius_mm", radius_mm)? * MM,
            },
            IndenterSpec::Sphere { radius_mm } => Indenter::Sphere {
                radius_m: positive("indenter.radius_mm", radius_mm)? * MM,
            },
            IndenterSpec::FlatPunch { radius_mm } => Indenter::FlatPunch {
                radius_m: positive("indenter.radius_mm", radius_mm)? * MM,
            },
        };
        let body = match &self.body {
            BodySpec::BondedLayers(layers) => {
                if layers.is_empty() {
                    return Err(VerifyError::InvalidField {
                        field: "body.BondedLayers".into(),
                        value: 0.0,
                        valid: "at least one layer".into(),
                    });
                }
                let mut out = Vec::with_capacity(layers.len());
                for (i, l) in layers.iter().enumerate() {
                    out.push(Layer {
                        youngs_modulus_pa: positive(
                            &format!("body.BondedLayers[{i}].youngs_modulus_kpa"),
                            l.youngs_modulus_kpa,
                        )? * KPA,
                        poisson: poisson(&format!("body.BondedLayers[{i}].poisson"), l.poisson)?,
                        thickness_m: positive(
                            &format!("body.BondedLayers[{i}].thickness_mm"),
                            l.thickness_mm,
                        )? * MM,
                    });
                }
                Body::BondedLayers(out)
            }
            BodySpec::HalfSpace {
                youngs_modulus_kpa,
                poisson: nu,
            } => Body::HalfSpace {
                youngs_modulus_pa: positive(
                    "body.HalfSpace.youngs_modulus_kpa",
                    *youngs_modulus_kpa,
                )? * KPA,
                poisson: poisson("body.HalfSpace.poisson", *nu)?,
            },
        };
        let depth_m = positive("depth_mm", self.depth_mm)? * MM;
        let total = body.total_thickness_m();
        if depth_m >= total {
            return Err(VerifyError::InvalidField {
                field: "depth_mm".into(),
                value: self.depth_mm,
                valid: format!("< the total layer thickness {} mm", total / MM),
            });
        }
        if !matches!(indenter, Indenter::FlatPunch { .. }) && depth_m >= indenter.radius_m() {
            return Err(VerifyError::InvalidField {
                field: "depth_mm".into(),
                value: self.depth_mm,
                valid: format!(
                    "< the indenter radius {} mm (an exact circle cannot sink past its equator)",
                    indenter.radius_m() / MM
                ),
            });
        }
        Ok(ValidCase {
            indenter,
            body,
            depth_m,
            model: self.model,
            fidelity: self.fidelity,
        })
    }
}

/// Solve a validated case and report it in the output units.
pub fn solve(case: &ValidCase) -> Result<IndentResult, VerifyError> {
    let start = Instant::now();
    let (model, reason) = match case.model {
        Model::Auto => auto::choose(&case.indenter, &case.body, case.depth_m, case.fidelity),
        m => (m, "requested".to_string()),
    };
    let s = solve_with(case, model)?;
    let seconds = start.elapsed().as_secs_f64();
    Ok(report(case, model, reason, &s, seconds))
}

/// Parse, validate and solve RON text.
pub fn run_ron(text: &str) -> Result<IndentResult, VerifyError> {
    solve(&IndentCase::from_ron(text)?.validate()?)
}

fn report(
    case: &ValidCase,
    model: Model,
    reason: String,
    s: &Solved,
    seconds: f64,
) -> IndentResult {
    let plane = case.indenter.is_plane_strain();
    let mut profile: Vec<[f64; 2]> = Vec::with_capacity(2 * s.positions_m.len());
    if plane {
        for (x, p) in s.positions_m.iter().zip(&s.pressure_pa) {
            profile.push([x / MM, p / KPA]);
        }
    } else {
        for (r, p) in s.positions_m.iter().zip(&s.pressure_pa).rev() {
            profile.push([-r / MM, p / KPA]);
        }
        for (r, p) in s.positions_m.iter().zip(&s.pressure_pa) {
            profile.push([r / MM, p / KPA]);
        }
    }
    let width_mm = s.contact_half_width_m / MM;
    IndentResult {
        model: model.name().into(),
        model_reason: reason,
        force_n: (!plane).then_some(s.force),
        force_per_length_n_per_m: plane.then_some(s.force),
        p_max_kpa: s.p_max_pa / KPA,
        contact_radius_mm: (!plane).then_some(width_mm),
        contact_half_width_mm: plane.then_some(width_mm),
        profile,
        solve_seconds: seconds,
        status: s.status,
        iterations: s.iterations,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ISSUE_EXAMPLE: &str = r#"IndentCase(
        indenter: Cylinder(radius_mm: 50.0),
        body: BondedLayers([(youngs_modulus_kpa: 1000.0, poisson: 0.30, thickness_mm: 5.0)]),
        depth_mm: 0.5,
        model: Auto,
        fidelity: Balanced,
    )"#;

    #[test]
    fn issue_example_parses_and_converts_to_si() {
        let c = IndentCase::from_ron(ISSUE_EXAMPLE).expect("parses");
        let v = c.validate().expect("valid");
        assert_eq!(v.indenter, Indenter::Cylinder { radius_m: 0.05 });
        assert!((v.depth_m - 0.5e-3).abs() < 1e-15);
        match v.body {
            Body::BondedLayers(l) => {
                assert!((l[0].youngs_modulus_pa - 1e6).abs() < 1e-6);
                assert!((l[0].thickness_m - 5e-3).abs() < 1e-15);
            }
            Body::HalfSpace { .. } => panic!("expected layers"),
        }
    }

    #[test]
    fn other_shapes_parse() {
        let s = r#"IndentCase(indenter: Sphere(radius_mm: 100.0),
            body: HalfSpace(youngs_modulus_kpa: 1000.0, poisson: 0.05),
            depth_mm: 1.0, model: HalfSpace, fidelity: Fast)"#;
        assert!(IndentCase::from_ron(s).and_then(|c| c.validate()).is_ok());
        let s = r#"IndentCase(indenter: FlatPunch(radius_mm: 5.0),
            body: BondedLayers([(youngs_modulus_kpa: 100.0, poisson: 0.3, thickness_mm: 2.0),
                                (youngs_modulus_kpa: 50.0, poisson: 0.45, thickness_mm: 8.0)]),
            depth_mm: 0.1, model: LayeredElastic, fidelity: Reference)"#;
        assert!(IndentCase::from_ron(s).and_then(|c| c.validate()).is_ok());
    }

    #[test]
    fn errors_name_the_field_and_range() {
        let bad = ISSUE_EXAMPLE.replace("poisson: 0.30", "poisson: 0.5");
        let e = IndentCase::from_ron(&bad).and_then(|c| c.validate());
        match e {
            Err(VerifyError::InvalidField { field, valid, .. }) => {
                assert_eq!(field, "body.BondedLayers[0].poisson");
                assert!(valid.contains("(−1, 0.5)"));
            }
            other => panic!("expected InvalidField, got {other:?}"),
        }
        let bad = ISSUE_EXAMPLE.replace("depth_mm: 0.5", "depth_mm: 5.0");
        let e = IndentCase::from_ron(&bad).and_then(|c| c.validate());
        assert!(
            matches!(e, Err(VerifyError::InvalidField { ref field, .. }) if field == "depth_mm")
        );
        let bad = ISSUE_EXAMPLE.replace("radius_mm: 50.0", "radius_mm: -1.0");
        let e = IndentCase::from_ron(&bad).and_then(|c| c.validate());
        assert!(
            matches!(e, Err(VerifyError::InvalidField { ref field, .. }) if field == "indenter.radius_mm")
        );
        let bad = ISSUE_EXAMPLE.replace("thickness_mm: 5.0", "thickness_mm: 0.0");
        assert!(IndentCase::from_ron(&bad)
            .and_then(|c| c.validate())
            .is_err());
        assert!(matches!(
            IndentCase::from_ron("IndentCase(nonsense)"),
            Err(VerifyError::Parse(_))
        ));
    }

    #[test]
    fn issue_example_solves_and_reports_cylinder_fields() {
        let r = run_ron(ISSUE_EXAMPLE).expect("solves");
        assert!(r.force_per_length_n_per_m.is_some() && r.force_n.is_none());
        assert!(r.contact_half_width_mm.is_some() && r.contact_radius_mm.is_none());
        assert!(r.p_max_kpa > 0.0 && !r.profile.is_empty());
        let json = serde_json::to_string(&r).expect("serialises");
        assert!(json.contains("\"force_per_length_n_per_m\"") && json.contains("\"model_reason\""));
    }
}
