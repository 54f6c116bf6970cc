//! Each limb its own *rectified* cuff: the cost of genericity measured against what a good
//! orthotist would make, not against a skin copy.
//!
//! For a custom limb, its skin copy ([`crate::custom::custom_design`] on that limb, at the run's
//! fidelity) becomes the base scene of a design space whose parameters name the custom cuffs'
//! controls (`Standoff`, `Reduction`, `ReliefDepth`, `WrapFlare`, `EndFlare`, or any other parameter of
//! [`cuff_optimise::config::ParameterFile`]). The space file's own `base:`, `fidelity:`,
//! `ramp_steps:` and `max_evals:` are replaced: the base by the limb's skin copy, the fidelity
//! and ramp steps by the run's (so that the rectified figures and the skin copy's are taken
//! alike), the budget by [`Rectify::max_evals`]. The seed is the space's plus the limb index,
//! so a limb's search is the same whichever shard or thread count runs it.
//!
//! **Never worse than the skin copy.** The search starts from the base point (the skin copy's
//! own values: zero reduction, relief and lift when the bounds include 0), which is evaluated
//! first; and the limb's custom cuff is the search's best design only when it *scores better*
//! than the skin copy under the space's objective and constraints (feasibility first), else the
//! skin copy itself ([`CustomKind::SkinCopy`]). So, by construction, the custom cuff's score is
//! at most the skin copy's; with the default objective (the worst peak alone) and a skin copy
//! that meets the constraints, its worst peak is at most the skin copy's.
//!
//! A limb whose search cannot run (its skin copy is not a valid scene, the space does not
//! validate against it) gets the reason, never a panic ([`CustomKind::NotSearched`]).

use crate::error::PopulationError;
use crate::evaluate::{
    evaluate_limb_by, for_population, load, one_line, CustomKind, Evaluation, Outcome, Rectified,
};
use crate::limb::Draw;
use crate::model::Population;
use cuff_optimise::config::{validate_with_scan, SpaceFile, DEFAULT_SEED};
use cuff_optimise::objective::score;
use cuff_optimise::solvers::resolve_solver;
use cuff_optimise::{evaluate, optimise, DesignSpace, OptimiseError, OptimiseOptions, Value};
use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::{to_ron, Resolution, SceneFile};
use std::path::PathBuf;

/// Default evaluation budget of a limb's search.
pub const DEFAULT_RECTIFY_EVALS: usize = 60;
/// Largest evaluation budget of a limb's search (each evaluation is a full solve).
pub(crate) const MAX_RECTIFY_EVALS: usize = 100_000;

/// How the custom cuffs are rectified: a design space over their controls and a budget.
#[derive(Debug, Clone)]
pub struct Rectify {
    /// The design space as parsed ([`cuff_optimise::config::parse`]); its `base`, `fidelity`,
    /// `ramp_steps` and `max_evals` are replaced (see the module docs).
    pub space: SpaceFile,
    /// The space file's name, in messages.
    pub space_file: String,
    /// Evaluations per limb, at most.
    pub max_evals: usize,
}

impl Rectify {
    /// A rectification of the custom cuffs by `space` (read from `space_file`) in at most
    /// `max_evals` evaluations per limb.
    pub fn new(
        space: SpaceFile,
        space_file: &str,
        max_evals: usize,
    ) -> Result<Rectify, PopulationError> {
        if !(1..=MAX_RECTIFY_EVALS).contains(&max_evals) {
            return Err(PopulationError::Rectify {
                message: format!(
                    "the evaluations per limb (--rectify-evals) = {max_evals}: give \
                     1..={MAX_RECTIFY_EVALS} (each is a full solve)"
                ),
            });
        }
        Ok(Rectify {
            space,
            space_file: space_file.to_string(),
            max_evals,
        })
    }

    /// The space of limb `index`'s search over its skin copy `scene` (named `file`, on `scan`).
    fn space_for(
        &self,
        scene: &SceneFile,
        file: &str,
        scan: Option<&LoadedScan>,
        index: usize,
    ) -> Result<DesignSpace, OptimiseError> {
        let mut raw = self.space.clone();
        raw.base = file.to_string();
        raw.fidelity = None;
        raw.ramp_steps = None;
        raw.max_evals = Some(self.max_evals);
        raw.seed = Some(raw.seed.unwrap_or(DEFAULT_SEED).wrapping_add(index as u64));
        let text = to_ron(scene).map_err(|e| OptimiseError::Solver {
            message: format!("the limb's custom cuff cannot be written as a scene: {e}"),
        })?;
        let space = validate_with_scan(
            &raw,
            &self.space_file,
            &text,
            PathBuf::from(file),
            scan.cloned(),
        )?;
        let (solver, first) = resolve_solver(&space);
        if self.max_evals < first {
            return Err(OptimiseError::Sweep {
                field: "--rectify-evals".into(),
                value: self.max_evals.to_string(),
                expected: format!(
                    "the space's {solver:?} search needs at least {first} evaluations to start"
                ),
            });
        }
        Ok(space)
    }

    /// The space's parameter names (the `rectified_*` columns), checked on limb 0 of
    /// `population` with `design`'s custom cuff (named `file`) at `fidelity`: a space that does
    /// not fit the design (a cuff it lacks, a bound out of range, a budget too small to start)
    /// is refused here, before any search.
    pub fn check(
        &self,
        population: &Population,
        design: &SceneFile,
        file: &str,
        fidelity: Option<Resolution>,
    ) -> Result<Vec<String>, PopulationError> {
        let custom = crate::custom::custom_design(design);
        let prepared = population.prepare(&custom, file, &population.draw(0))?;
        let scene = for_population(prepared.apply(&custom), fidelity);
        let scan = load(&prepared, &scene, file).map_err(|e| PopulationError::Rectify {
            message: format!("limb 0's scan: {}", one_line(&e.to_string())),
        })?;
        let space = self
            .space_for(&scene, file, scan.as_ref(), 0)
            .map_err(|e| self.error(&e))?;
        Ok(space.parameters.iter().map(|p| p.name.clone()).collect())
    }

    fn error(&self, e: &OptimiseError) -> PopulationError {
        PopulationError::Rectify {
            message: format!(
                "{e} (rectifying the custom cuffs with {}: the space's base is each limb's \
                 custom cuff, its own `base:` is not read)",
                self.space_file
            ),
        }
    }

    /// [`crate::evaluate_limb`] of `design` on limb `draw`, the custom cuff `custom` (the skin
    /// copy) rectified on the limb.
    pub fn evaluate_limb(
        &self,
        population: &Population,
        design: &SceneFile,
        file: &str,
        draw: &Draw,
        fidelity: Option<Resolution>,
        custom: &SceneFile,
    ) -> crate::LimbResult {
        let search = |scene: &SceneFile, scan: Option<&LoadedScan>, index: usize| {
            self.limb(scene, file, scan, index)
        };
        evaluate_limb_by(
            population,
            design,
            file,
            draw,
            fidelity,
            Some(custom),
            Some(&search),
        )
    }

    /// Limb `index`'s custom cuff: the search over its skin copy `scene` (named `file`, on
    /// `scan`), and its evaluation; a search that cannot run is the custom cuff's reason.
    pub fn limb(
        &self,
        scene: &SceneFile,
        file: &str,
        scan: Option<&LoadedScan>,
        index: usize,
    ) -> (Evaluation, Rectified) {
        let (e, r, _) = self.search(scene, file, scan, index);
        (e, r)
    }

    /// [`Rectify::limb`], with the rectified cuff's scene on the limb when the search found one
    /// better than the skin copy (at `scene`'s fidelity, without spring curves, sensors or
    /// gait, as the population evaluates it).
    pub fn search(
        &self,
        scene: &SceneFile,
        file: &str,
        scan: Option<&LoadedScan>,
        index: usize,
    ) -> (Evaluation, Rectified, Option<SceneFile>) {
        let not_searched = |outcome: Outcome, reason: String| {
            let skin_copy = Evaluation::of(&evaluate(scene, file, scan));
            let custom = Evaluation {
                outcome,
                reason: crate::evaluate::one_line(&reason),
                figures: None,
            };
            let r = Rectified {
                kind: CustomKind::NotSearched,
                skin_copy,
                evaluations: 0,
                values: Vec::new(),
            };
            (custom, r, None)
        };
        let space = match self.space_for(scene, file, scan, index) {
            Ok(s) => s,
            // the skin copy itself is not a valid scene on this limb: it does not fit
            Err(e @ OptimiseError::Scene { .. }) => {
                return not_searched(Outcome::DoesNotFit, e.to_string())
            }
            Err(e) => return not_searched(Outcome::Failed, format!("rectifying: {e}")),
        };
        let opts = OptimiseOptions {
            max_evals: Some(self.max_evals),
            ..OptimiseOptions::default()
        };
        let result = match optimise(&space, &opts) {
            Ok(r) => r,
            Err(e) => return not_searched(Outcome::Failed, format!("rectifying: {e}")),
        };
        let weights = space.objective.weights();
        let skin_score = score(&result.before, &space.constraints, weights);
        let skin_copy = Evaluation::of(&result.before);
        let better = result.best_score < skin_score;
        let (custom, kind, values, best) = if better {
            let values = space
                .values(&result.best_point)
                .into_iter()
                .map(|v| match v {
                    Value::Real(x) => format!("{x}"),
                    Value::Choice(_, name) => crate::evaluate::one_line(&name),
                })
                .collect();
            let best = Some(result.best_design);
            (
                Evaluation::of(&result.best),
                CustomKind::Rectified,
                values,
                best,
            )
        } else {
            (skin_copy.clone(), CustomKind::SkinCopy, Vec::new(), None)
        };
        let r = Rectified {
            kind,
            skin_copy,
            evaluations: result.evaluations,
            values,
        };
        (custom, r, best)
    }
}
