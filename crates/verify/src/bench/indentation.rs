//! (a) Indentation: every rung × fidelity against the FE and Hertz references.

use super::*;

/// One indentation solve against its reference.
#[derive(Debug, Clone, Serialize)]
pub struct IndentRow {
    /// The case's name in its reference.
    pub case: String,
    /// `FE` or `Hertz`.
    pub reference: String,
    /// The rung; `Auto→X` names the one `Auto` picked.
    pub model: String,
    /// The ladder fidelity (`Fast`, `Balanced`, `Reference`).
    pub fidelity: String,
    /// `F/F_ref − 1`.
    pub force_error: f64,
    /// `p/p_ref − 1` (peak pressure).
    pub peak_error: f64,
    /// `a/a_ref − 1` (contact half-width).
    pub width_error: f64,
    /// Largest of the three, absolute.
    pub error: f64,
    /// Median wall time of the solve (ms).
    pub time_ms: f64,
    /// The finite-element solve's wall time, where the reference has one.
    pub fe_wall_s: Option<f64>,
    /// `fe_wall_s / time`.
    pub speedup_vs_fe: Option<f64>,
}

/// One reference of the indentation study: the case and its reference `(F, p, a)`.
struct Ref {
    name: String,
    label: &'static str,
    indenter: Indenter,
    body: Body,
    depth_m: f64,
    force: f64,
    p_max: f64,
    half_width: f64,
    fe_wall_s: Option<f64>,
}

/// Smallest solve time a speed-up is divided by (s), so a too-quick-to-time solve gives a
/// finite speed-up.
const MIN_TIMED_S: f64 = 1e-9;

/// The finite-element cases of the reference (every fourth in a quick run), with their FE wall
/// times.
fn fe_refs(cfg: &Config) -> Result<Vec<Ref>, VerifyError> {
    let fe_cases = parse_fe_cases(&cfg.fe_reference_json, &cfg.fe_reference_name).map_err(|e| {
        VerifyError::Input {
            path: cfg.fe_reference_name.clone(),
            reason: e.to_string(),
        }
    })?;
    // The FE wall times are not part of `FeCase`: read them beside it.
    let fe_wall: Vec<Option<f64>> =
        serde_json::from_str::<serde_json::Value>(&cfg.fe_reference_json)
            .ok()
            .and_then(|v| v.get("cases").and_then(|c| c.as_array()).cloned())
            .map(|cases| {
                cases
                    .iter()
                    .map(|c| c.get("fe_wall_s").and_then(|x| x.as_f64()))
                    .collect()
            })
            .unwrap_or_default();
    let mut refs = Vec::new();
    for (i, fe) in fe_cases.iter().enumerate() {
        if cfg.quick && i % 4 != 0 {
            continue;
        }
        let case = fe.as_case(Model::Auto, LadderFidelity::Balanced);
        refs.push(Ref {
            name: fe.name.clone(),
            label: "FE",
            indenter: case.indenter,
            body: case.body,
            depth_m: fe.depth_m,
            force: fe.force_per_length_n_per_m,
            p_max: fe.p_max_pa,
            half_width: fe.contact_half_width_m,
            fe_wall_s: fe_wall.get(i).copied().flatten(),
        });
    }
    Ok(refs)
}

/// Hertz spheres on half-spaces (Johnson §4.2): `a = √(Rδ)`, `F = 4/3 E* √R δ^{3/2}`,
/// `p₀ = 3F/(2πa²)`, `E* = E/(1 − ν²)`.
fn hertz_refs() -> Vec<Ref> {
    let mut refs = Vec::new();
    for (name, r, d, e, nu) in [
        (
            "hertz_sphere_R100_d1_nu0.30",
            0.1_f64,
            1e-3_f64,
            1e6_f64,
            0.3_f64,
        ),
        ("hertz_sphere_R20_d0.2_nu0.45", 0.02, 2e-4, 2e5, 0.45),
    ] {
        let e_star: f64 = e / (1.0 - nu * nu);
        let a = (r * d).sqrt();
        let f = 4.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5);
        refs.push(Ref {
            name: name.into(),
            label: "Hertz",
            indenter: Indenter::Sphere { radius_m: r },
            body: Body::HalfSpace {
                youngs_modulus_pa: e,
                poisson: nu,
            },
            depth_m: d,
            force: f,
            p_max: 1.5 * f / (std::f64::consts::PI * a * a),
            half_width: a,
            fe_wall_s: None,
        });
    }
    refs
}

/// One rung at one fidelity on one reference, timed over `repeats`; `None` when the rung does
/// not apply to the body (a layer rung on a half-space is not a point of the trade).
fn indent_row(r: &Ref, model: Model, fid: LadderFidelity, repeats: usize) -> Option<IndentRow> {
    let case = ValidCase {
        indenter: r.indenter,
        body: r.body.clone(),
        depth_m: r.depth_m,
        model,
        fidelity: fid,
    };
    let mut times = Vec::new();
    let mut solved = None;
    for _ in 0..repeats {
        let t = Instant::now();
        let s = solve_with(&case, model);
        times.push(t.elapsed().as_secs_f64());
        solved = Some(s);
    }
    let Some(Ok(s)) = solved else { return None };
    let label = if model == Model::Auto {
        let m = auto::choose(&case.indenter, &case.body, case.depth_m, fid);
        format!("Auto→{}", m.model.name())
    } else {
        model.name().to_string()
    };
    let fe_err = rel(s.force, r.force);
    let pe = rel(s.p_max_pa, r.p_max);
    let we = rel(s.contact_half_width_m, r.half_width);
    let t = median(times);
    Some(IndentRow {
        case: r.name.clone(),
        reference: r.label.into(),
        model: label,
        fidelity: ladder_fidelity_name(fid).into(),
        force_error: fe_err,
        peak_error: pe,
        width_error: we,
        error: fe_err.abs().max(pe.abs()).max(we.abs()),
        time_ms: t * 1e3,
        fe_wall_s: r.fe_wall_s,
        speedup_vs_fe: r.fe_wall_s.map(|w| w / t.max(MIN_TIMED_S)),
    })
}

/// (a) Indentation: every rung × fidelity against FE and Hertz.
pub fn indentation(cfg: &Config, progress: &dyn Fn(&str)) -> Result<Vec<IndentRow>, VerifyError> {
    let fidelities: &[LadderFidelity] = if cfg.quick {
        &[LadderFidelity::Fast, LadderFidelity::Balanced]
    } else {
        &[
            LadderFidelity::Fast,
            LadderFidelity::Balanced,
            LadderFidelity::Reference,
        ]
    };
    let models = [
        Model::Winkler,
        Model::Pasternak,
        Model::LayeredElastic,
        Model::HalfSpace,
        Model::Auto,
    ];
    let repeats = if cfg.quick { 1 } else { 3 };
    let mut refs = fe_refs(cfg)?;
    refs.extend(hertz_refs());
    let mut rows = Vec::new();
    for r in &refs {
        progress(&format!("indentation: {}", r.name));
        for &fid in fidelities {
            for &model in &models {
                rows.extend(indent_row(r, model, fid, repeats));
            }
        }
    }
    Ok(rows)
}
