//! One design on one limb: what happened (fitted, loose, not held, does not fit, failed) and
//! the figures a maker reads, in the per-limb table's units (kPa, mm).
//!
//! The figures are those of the optimiser's objective ([`cuff_optimise::objective`]): the
//! worst peak cell pressure over the secured state and every load case, the worst CoP shift,
//! the limb's largest displacement under a load case, the secured state's peak and the strap's
//! skin pressure. A limb **fits** when the cuffs can be secured on it (the scene is valid, the
//! limb goes in and the strap closes); it **holds** when moreover no cuff separates or slips
//! under any load case. The share that is *fitted* counts the limbs that fit and hold.

use crate::limb::{Draw, PreparedLimb};
use crate::model::Population;
use cuff_foundation::SolveStatus;
use cuff_geometry::limb::analytic::Station;
use cuff_geometry::limb::LimbSurface;
use cuff_optimise::objective::{kpa, mm};
use cuff_optimise::{evaluate, EvalStatus, Failure, Metrics};
use cuff_strap::scene::scan::{load_scan, LoadedScan};
use cuff_strap::scene::{Resolution, SceneFile};
use cuff_strap::SceneError;

/// What securing the limb into the design and loading it gave.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Outcome {
    /// It fits, and holds under every load case.
    Fitted,
    /// It fits, but a cuff separates or slips under a load case.
    Loose,
    /// It goes in, but the cuffs do not hold it (no tension or no contact after securing).
    NotHeld,
    /// It does not fit: too wide for a shell, the strap cannot close, a cuff past the limb's end.
    DoesNotFit,
    /// A solver ended early (its status is the reason).
    Failed,
}

impl Outcome {
    /// The word in tables.
    pub fn word(self) -> &'static str {
        match self {
            Outcome::Fitted => "fitted",
            Outcome::Loose => "loose",
            Outcome::NotHeld => "not_held",
            Outcome::DoesNotFit => "does_not_fit",
            Outcome::Failed => "failed",
        }
    }

    /// The outcome of a table word.
    pub(crate) fn from_word(w: &str) -> Option<Outcome> {
        [
            Outcome::Fitted,
            Outcome::Loose,
            Outcome::NotHeld,
            Outcome::DoesNotFit,
            Outcome::Failed,
        ]
        .into_iter()
        .find(|o| o.word() == w)
    }

    /// The cuffs can be secured on the limb.
    pub fn fits(self) -> bool {
        matches!(self, Outcome::Fitted | Outcome::Loose | Outcome::NotHeld)
    }

    /// They fit and hold it.
    pub fn holds(self) -> bool {
        self == Outcome::Fitted
    }

    /// The outcome of an evaluation's metrics, with the reason when not fitted.
    pub fn of(m: &Metrics) -> (Outcome, String) {
        match &m.status {
            EvalStatus::Solved if m.separations + m.slips == 0 => (Outcome::Fitted, String::new()),
            EvalStatus::Solved => (
                Outcome::Loose,
                format!(
                    "{} cuff separations and {} slips over the load cases",
                    m.separations, m.slips
                ),
            ),
            EvalStatus::Invalid(e) => (Outcome::DoesNotFit, e.to_string()),
            EvalStatus::Failed(f) => {
                let o = match f {
                    Failure::Securing(SolveStatus::DoesNotFit | SolveStatus::StrapUnroutable) => {
                        Outcome::DoesNotFit
                    }
                    Failure::Securing(SolveStatus::NoContact) | Failure::NotHeld => {
                        Outcome::NotHeld
                    }
                    Failure::LoadCase {
                        status: SolveStatus::NoContact,
                        ..
                    } => Outcome::Loose,
                    _ => Outcome::Failed,
                };
                (o, f.to_string())
            }
        }
    }
}

/// The figures of a solved limb (kPa, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// Worst peak pressure over the secured state and the load cases (kPa).
    pub worst_peak_kpa: f64,
    /// Worst CoP shift over load cases and cuffs (mm).
    pub cop_shift_mm: f64,
    /// Largest limb displacement under a load case (mm).
    pub displacement_mm: f64,
    /// Peak pressure of the secured state (kPa).
    pub secured_peak_kpa: f64,
    /// Largest strap skin pressure (kPa).
    pub strap_skin_kpa: f64,
}

impl Figures {
    /// The figures of solved metrics; `None` unless solved.
    pub fn of(m: &Metrics) -> Option<Figures> {
        (m.status == EvalStatus::Solved).then(|| Figures {
            worst_peak_kpa: kpa(m.worst_peak_pressure_pa),
            cop_shift_mm: mm(m.worst_cop_shift_m),
            displacement_mm: mm(m.max_displacement_m),
            secured_peak_kpa: kpa(m.secured_peak_pressure_pa),
            strap_skin_kpa: kpa(m.max_strap_skin_pressure_pa),
        })
    }
}

/// One design on one limb.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// What happened.
    pub outcome: Outcome,
    /// Why, when not fitted (one line).
    pub reason: String,
    /// The figures, when solved.
    pub figures: Option<Figures>,
}

impl Evaluation {
    /// The evaluation of an evaluation's metrics.
    pub(crate) fn of(m: &Metrics) -> Evaluation {
        let (outcome, reason) = Outcome::of(m);
        Evaluation {
            outcome,
            reason: one_line(&reason),
            figures: Figures::of(m),
        }
    }
}

/// A message on one line without commas (a table cell).
pub(crate) fn one_line(s: &str) -> String {
    s.replace(['\n', '\r'], " ").replace(',', ";")
}

/// One limb of a population with the generic design's evaluation and, when asked, its own
/// custom cuff's.
#[derive(Debug, Clone, PartialEq)]
pub struct LimbResult {
    /// The limb's index.
    pub index: usize,
    /// Its group.
    pub group: String,
    /// Its drawn parameters, in [`Population::parameter_names`] order.
    pub parameters: Vec<f64>,
    /// Its girth at each cuff's mid-plane (mm), when the limb could be built.
    pub girth_mm: Vec<Option<f64>>,
    /// The design on it.
    pub generic: Evaluation,
    /// Its own conforming cuff on it, when asked ([`crate::custom::custom_design`]), or its
    /// rectified cuff ([`crate::rectify`]).
    pub custom: Option<Evaluation>,
    /// How its custom cuff was rectified, when the run rectifies them.
    pub rectified: Option<Rectified>,
}

/// Which custom cuff a limb got when the run rectifies them ([`crate::rectify`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CustomKind {
    /// The search's best design, which scores better than the skin copy.
    Rectified,
    /// The skin copy: nothing the search evaluated scored better.
    SkinCopy,
    /// The search could not run on this limb (the custom cuff's reason says why).
    NotSearched,
}

impl CustomKind {
    /// The word in tables.
    pub fn word(self) -> &'static str {
        match self {
            CustomKind::Rectified => "rectified",
            CustomKind::SkinCopy => "skin_copy",
            CustomKind::NotSearched => "not_searched",
        }
    }

    /// The kind of a table word.
    pub(crate) fn from_word(w: &str) -> Option<CustomKind> {
        [
            CustomKind::Rectified,
            CustomKind::SkinCopy,
            CustomKind::NotSearched,
        ]
        .into_iter()
        .find(|k| k.word() == w)
    }
}

/// A limb's rectification: which custom cuff it got, the skin copy's evaluation beside it, the
/// search's size and the best design's parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Rectified {
    /// Which custom cuff the limb's custom figures are of.
    pub kind: CustomKind,
    /// The skin copy on the limb (the search's base point).
    pub skin_copy: Evaluation,
    /// Evaluations the search asked for.
    pub evaluations: usize,
    /// The custom cuff's parameter values, in the space's order, as the table writes them (a
    /// number in the parameter's unit, or a material's name); empty unless
    /// [`CustomKind::Rectified`].
    pub values: Vec<String>,
}

/// A limb's custom cuff evaluated otherwise than as it is (rectified): its scene on the limb,
/// the limb's scan and index → its evaluation and how it was rectified.
pub(crate) type CustomSearch<'a> =
    &'a (dyn Fn(&SceneFile, Option<&LoadedScan>, usize) -> (Evaluation, Rectified) + Sync);

/// Evaluate `design` (named `file`) on limb `draw`, at `fidelity` when given; with `custom`,
/// that custom design too.
pub fn evaluate_limb(
    population: &Population,
    design: &SceneFile,
    file: &str,
    draw: &Draw,
    fidelity: Option<Resolution>,
    custom: Option<&SceneFile>,
) -> LimbResult {
    evaluate_limb_by(population, design, file, draw, fidelity, custom, None)
}

/// [`evaluate_limb`], the custom design's evaluation given by `search` when given.
pub(crate) fn evaluate_limb_by(
    population: &Population,
    design: &SceneFile,
    file: &str,
    draw: &Draw,
    fidelity: Option<Resolution>,
    custom: Option<&SceneFile>,
    search: Option<CustomSearch<'_>>,
) -> LimbResult {
    let mut result = LimbResult {
        index: draw.index,
        group: one_line(&draw.group),
        parameters: draw.parameters.iter().map(|p| p.1).collect(),
        girth_mm: vec![None; design.cuffs.len()],
        generic: Evaluation {
            outcome: Outcome::DoesNotFit,
            reason: String::new(),
            figures: None,
        },
        custom: None,
        rectified: None,
    };
    let prepared = match population.prepare(design, file, draw) {
        Ok(p) => p,
        Err(e) => {
            result.generic.reason = one_line(&e.to_string());
            return result;
        }
    };
    let scene = for_population(prepared.apply(design), fidelity);
    let scan = match load(&prepared, &scene, file) {
        Ok(s) => s,
        Err(e) => {
            result.generic.reason = one_line(&e.to_string());
            result.custom = custom.map(|_| result.generic.clone());
            result.rectified = custom.and(search).map(|_| Rectified {
                kind: CustomKind::NotSearched,
                skin_copy: result.generic.clone(),
                evaluations: 0,
                values: Vec::new(),
            });
            return result;
        }
    };
    result.girth_mm = girths(&scene, scan.as_ref());
    result.generic = Evaluation::of(&evaluate(&scene, file, scan.as_ref()));
    if let Some(c) = custom {
        let cs = for_population(prepared.apply(c), fidelity);
        match search {
            Some(f) => {
                let (e, r) = f(&cs, scan.as_ref(), draw.index);
                result.custom = Some(e);
                result.rectified = Some(r);
            }
            None => result.custom = Some(Evaluation::of(&evaluate(&cs, file, scan.as_ref()))),
        }
    }
    result
}

/// A scene as a population evaluates it: no spring curves, sensors or gait (no figure reads
/// them), at `fidelity` when given.
pub fn for_population(mut scene: SceneFile, fidelity: Option<Resolution>) -> SceneFile {
    scene.spring_curves = None;
    scene.sensors.clear();
    scene.gait = None;
    if let Some(f) = fidelity {
        scene.fidelity = f;
    }
    scene
}

/// The limb's scan, loaded from its mesh (none for an analytic limb); a scan that cannot be
/// used is the reason the limb does not fit.
pub fn load(
    p: &PreparedLimb,
    scene: &SceneFile,
    file: &str,
) -> Result<Option<LoadedScan>, SceneError> {
    match &p.mesh {
        None => Ok(None),
        Some((_, bytes)) => load_scan(scene, file, bytes).map(Some),
    }
}

/// Samples round the section for a girth.
const GIRTH_SAMPLES: usize = 720;

/// The limb's girth at each cuff's mid-plane (mm): the perimeter of the polygon through the
/// skin at [`GIRTH_SAMPLES`] directions, `Σ |r(θ_{k+1}) u_{k+1} − r(θ_k) u_k|`.
fn girths(scene: &SceneFile, scan: Option<&LoadedScan>) -> Vec<Option<f64>> {
    let surface = match (scan, &scene.limb) {
        (Some(s), _) => Some(LimbSurface::Scan(s.limb.clone())),
        // the limb block alone: a scene whose cuffs do not fit still has a limb
        (
            None,
            cuff_strap::scene::LimbFile::Limb {
                length_mm,
                sections,
                ..
            },
        ) => {
            let stations = sections
                .iter()
                .map(|s| {
                    let (a, b) = match (s.radius_mm, s.semi_axes_mm) {
                        (Some(r), _) => (r, r),
                        (None, Some(ab)) => ab,
                        (None, None) => (0.0, 0.0),
                    };
                    Station {
                        z_m: s.axial_mm * 1e-3,
                        a_m: a * 1e-3,
                        b_m: b * 1e-3,
                    }
                })
                .collect();
            LimbSurface::new(length_mm * 1e-3, stations).ok()
        }
        _ => None,
    };
    scene
        .cuffs
        .iter()
        .map(|c| {
            let s = surface.as_ref()?;
            let z = c.axial_mm * 1e-3;
            let (lo, hi) = s.z_range_m();
            if !(lo..=hi).contains(&z) {
                return None;
            }
            let pt = |k: usize| {
                let t = 2.0 * std::f64::consts::PI * k as f64 / GIRTH_SAMPLES as f64;
                let r = s.radius_at(t, z).r_m;
                (r * t.cos(), r * t.sin())
            };
            let mut p = 0.0;
            for k in 0..GIRTH_SAMPLES {
                let (a, b) = (pt(k), pt(k + 1));
                p += (b.0 - a.0).hypot(b.1 - a.1);
            }
            Some(p * 1e3)
        })
        .collect()
}
