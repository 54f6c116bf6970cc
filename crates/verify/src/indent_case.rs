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
//!
//! ## Ranges
//!
//! Every number must be finite and inside a physical range, or the case is refused with the
//! range in the message; outside these ranges the number is a typo (a unit slip of 10³ or a
//! stray digit), not an experiment, and the solvers are not built for it:
//!
//! | field | range | why |
//! |---|---|---|
//! | `radius_mm` | [`RADIUS_RANGE_MM`]: 1 µm – 10 m | indenters from a probe tip to a limb-sized cylinder |
//! | `youngs_modulus_kpa` | [`MODULUS_RANGE_KPA`]: 1 Pa – 1 TPa | the softest gels to diamond |
//! | `poisson` | (−1, 0.5) | linear compressible elasticity |
//! | `thickness_mm` | [`THICKNESS_RANGE_MM`]: 1 µm – 10 m | coatings to bulk blocks |
//! | `depth_mm` | [`DEPTH_RANGE_MM`]: 1 nm – 10 m, and below the total thickness and the radius | |
//! | layers | 1 to [`MAX_LAYERS`] | a bonded stack, not a mesh |

use serde::{Deserialize, Serialize};
use std::time::Instant;

use crate::error::VerifyError;
use cuff_foundation::ladder::indentation::Solved;
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::{auto, Body, Indenter};
use cuff_foundation::material::Layer;
use cuff_foundation::SolveStatus;
use cuff_foundation::{Fidelity, Model, ModelChoice};

const MM: f64 = 1e-3;
const KPA: f64 = 1e3;

/// Indenter radii accepted (mm): a 1 µm probe tip to a 10 m cylinder.
pub const RADIUS_RANGE_MM: [f64; 2] = [1e-3, 1e4];
/// Young's moduli accepted (kPa): 1 Pa (the softest gels) to 1 TPa (diamond).
pub const MODULUS_RANGE_KPA: [f64; 2] = [1e-3, 1e9];
/// Layer thicknesses accepted (mm): 1 µm to 10 m.
pub const THICKNESS_RANGE_MM: [f64; 2] = [1e-3, 1e4];
/// Indentation depths accepted (mm): 1 nm to 10 m (and below the thickness and the radius).
pub const DEPTH_RANGE_MM: [f64; 2] = [1e-6, 1e4];
/// Most layers a bonded stack may have.
pub const MAX_LAYERS: usize = 64;

/// Indenter as written in the case file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum IndenterSpec {
    /// A rigid cylinder pressed along its side (plane strain; forces per unit length).
    Cylinder {
        /// Radius (mm).
        radius_mm: f64,
    },
    /// A rigid sphere.
    Sphere {
        /// Radius (mm).
        radius_mm: f64,
    },
    /// A rigid flat-ended cylindrical punch.
    FlatPunch {
        /// Radius (mm).
        radius_mm: f64,
    },
}

/// One layer as written in the case file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayerSpec {
    /// Young's modulus (kPa).
    pub youngs_modulus_kpa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Thickness (mm).
    pub thickness_mm: f64,
}

/// Body as written in the case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum BodySpec {
    /// Layers bonded to each other and to a rigid base, top first.
    BondedLayers(Vec<LayerSpec>),
    /// An elastic half-space.
    HalfSpace {
        /// Young's modulus (kPa).
        youngs_modulus_kpa: f64,
        /// Poisson's ratio.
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
    /// The indenter.
    pub indenter: IndenterSpec,
    /// The body indented.
    pub body: BodySpec,
    /// Indentation depth (mm).
    pub depth_mm: f64,
    /// The model rung (default `Auto`).
    #[serde(default = "default_model")]
    pub model: Model,
    /// The fidelity (default `Balanced`).
    #[serde(default = "default_fidelity")]
    pub fidelity: Fidelity,
}

/// Why an indentation case was solved on its rung. `Display` (and the JSON) give
/// `"requested"` or `Auto`'s sentence.
#[derive(Debug, Clone, PartialEq)]
pub enum IndentReason {
    /// The case named its rung.
    Requested,
    /// `Auto` chose it.
    Auto(ModelChoice),
}

impl std::fmt::Display for IndentReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IndentReason::Requested => f.write_str("requested"),
            IndentReason::Auto(c) => write!(f, "{c}"),
        }
    }
}

impl Serialize for IndentReason {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The answer, in the units of the JSON output (issue 3 item 5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IndentResult {
    /// The rung that solved the case.
    pub model: String,
    /// Why that rung (for `Auto`), or "requested" (a string in the JSON).
    pub model_reason: IndentReason,
    /// Sphere and punch: force (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_n: Option<f64>,
    /// Cylinder: force per unit length (N/m).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_per_length_n_per_m: Option<f64>,
    /// Peak contact pressure (kPa).
    pub p_max_kpa: f64,
    /// Sphere and punch: contact radius (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_radius_mm: Option<f64>,
    /// Cylinder: contact half-width (mm).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_half_width_mm: Option<f64>,
    /// Pressure through the centre, `[[x_mm, p_kpa], ...]`.
    pub profile: Vec<[f64; 2]>,
    /// Wall time of the solve (s).
    pub solve_seconds: f64,
    /// How the contact solve ended (`"Converged"`, `"MaxIterations"` or `"NoContact"` in JSON).
    pub status: SolveStatus,
    /// Iterations of the contact solver.
    pub iterations: usize,
}

/// `value` finite and within `[lo, hi]` (every range here has `lo > 0`); the message gives the
/// range and its unit.
fn in_range(field: &str, value: f64, [lo, hi]: [f64; 2], unit: &str) -> Result<f64, VerifyError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(VerifyError::InvalidField {
            field: field.into(),
            value,
            valid: format!("a finite number > 0, within [{lo}, {hi}] {unit}"),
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
        ron::from_str(text).map_err(|e: ron::error::SpannedError| VerifyError::Parse {
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
    }

    /// Check every field and convert to SI.
    pub fn validate(&self) -> Result<ValidCase, VerifyError> {
        let indenter = match self.indenter {
            IndenterSpec::Cylinder { radius_mm } => Indenter::Cylinder {
                radius_m: in_range("indenter.radius_mm", radius_mm, RADIUS_RANGE_MM, "mm")? * MM,
            },
            IndenterSpec::Sphere { radius_mm } => Indenter::Sphere {
                radius_m: in_range("indenter.radius_mm", radius_mm, RADIUS_RANGE_MM, "mm")? * MM,
            },
            IndenterSpec::FlatPunch { radius_mm } => Indenter::FlatPunch {
                radius_m: in_range("indenter.radius_mm", radius_mm, RADIUS_RANGE_MM, "mm")? * MM,
            },
        };
        let body = match &self.body {
            BodySpec::BondedLayers(layers) => {
                if layers.is_empty() || layers.len() > MAX_LAYERS {
                    return Err(VerifyError::InvalidField {
                        field: "body.BondedLayers".into(),
                        value: layers.len() as f64,
                        valid: format!("1 to {MAX_LAYERS} layers"),
                    });
                }
                let mut out = Vec::with_capacity(layers.len());
                for (i, l) in layers.iter().enumerate() {
                    out.push(Layer {
                        youngs_modulus_pa: in_range(
                            &format!("body.BondedLayers[{i}].youngs_modulus_kpa"),
                            l.youngs_modulus_kpa,
                            MODULUS_RANGE_KPA,
                            "kPa",
                        )? * KPA,
                        poisson: poisson(&format!("body.BondedLayers[{i}].poisson"), l.poisson)?,
                        thickness_m: in_range(
                            &format!("body.BondedLayers[{i}].thickness_mm"),
                            l.thickness_mm,
                            THICKNESS_RANGE_MM,
                            "mm",
                        )? * MM,
                    });
                }
                Body::BondedLayers(out)
            }
            BodySpec::HalfSpace {
                youngs_modulus_kpa,
                poisson: nu,
            } => Body::HalfSpace {
                youngs_modulus_pa: in_range(
                    "body.HalfSpace.youngs_modulus_kpa",
                    *youngs_modulus_kpa,
                    MODULUS_RANGE_KPA,
                    "kPa",
                )? * KPA,
                poisson: poisson("body.HalfSpace.poisson", *nu)?,
            },
        };
        let depth_m = in_range("depth_mm", self.depth_mm, DEPTH_RANGE_MM, "mm")? * MM;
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
        Model::Auto => {
            let c = auto::choose(&case.indenter, &case.body, case.depth_m, case.fidelity);
            (c.model, IndentReason::Auto(c))
        }
        m => (m, IndentReason::Requested),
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
    reason: IndentReason,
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
            Err(VerifyError::Parse { line: 1, .. })
        ));
        // the place is kept: a bad token on the third line, fifth column
        match IndentCase::from_ron("IndentCase(\n    indenter: Cylinder(radius_mm: 1.0),\n    ]") {
            Err(VerifyError::Parse { line, column, .. }) => assert_eq!((line, column), (3, 5)),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn numbers_outside_their_physical_range_are_refused_with_the_range() {
        for (from, to, field) in [
            ("radius_mm: 50.0", "radius_mm: 1e300", "indenter.radius_mm"),
            ("radius_mm: 50.0", "radius_mm: 1e-9", "indenter.radius_mm"),
            (
                "youngs_modulus_kpa: 1000.0",
                "youngs_modulus_kpa: 1e15",
                "body.BondedLayers[0].youngs_modulus_kpa",
            ),
            (
                "thickness_mm: 5.0",
                "thickness_mm: 1e7",
                "body.BondedLayers[0].thickness_mm",
            ),
            ("depth_mm: 0.5", "depth_mm: 1e-300", "depth_mm"),
            ("depth_mm: 0.5", "depth_mm: inf", "depth_mm"),
            ("depth_mm: 0.5", "depth_mm: NaN", "depth_mm"),
        ] {
            let bad = ISSUE_EXAMPLE.replace(from, to);
            match IndentCase::from_ron(&bad).and_then(|c| c.validate()) {
                Err(VerifyError::InvalidField {
                    field: f, valid, ..
                }) => {
                    assert_eq!(f, field, "{to}");
                    assert!(valid.contains('['), "{to}: {valid}");
                }
                other => panic!("{to}: expected InvalidField, got {other:?}"),
            }
        }
        let many = format!(
            "IndentCase(indenter: Sphere(radius_mm: 10.0), body: BondedLayers([{}]), depth_mm: 0.1)",
            vec!["(youngs_modulus_kpa: 100.0, poisson: 0.3, thickness_mm: 1.0)"; MAX_LAYERS + 1].join(",")
        );
        assert!(IndentCase::from_ron(&many)
            .and_then(|c| c.validate())
            .is_err());
    }

    #[test]
    fn mutated_numbers_validate_or_fail_without_panicking() {
        // Every number of the example replaced by each extreme: validation answers, never panics,
        // and what it accepts is finite SI.
        let extremes = [
            "NaN",
            "inf",
            "-inf",
            "1e308",
            "-1e308",
            "1e-308",
            "0.0",
            "-0.0",
            "-1.0",
            "1e6",
            "1e-6",
            "0.5",
            "0.4999999",
        ];
        let numbers = ["50.0", "1000.0", "0.30", "5.0", "0.5"];
        for n in numbers {
            for e in extremes {
                let text = ISSUE_EXAMPLE.replacen(n, e, 1);
                if let Ok(v) = IndentCase::from_ron(&text).and_then(|c| c.validate()) {
                    assert!(v.depth_m.is_finite() && v.depth_m > 0.0, "{text}");
                    assert!(v.indenter.radius_m().is_finite(), "{text}");
                    assert!(v.body.total_thickness_m().is_finite(), "{text}");
                }
            }
        }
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
