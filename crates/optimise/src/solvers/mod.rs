//! The search: argmin's Nelder–Mead and particle swarm over a design space's unit cube, and the
//! driver they share (evaluation log, budget, progress, checkpoint).
//!
//! The optimisers minimise [`score`] (feasibility first) of the design at `u ∈ [0, 1]^d`. A
//! point outside the cube is evaluated at its clamp, plus
//! `OUT_OF_BOX_PENALTY · Σ |u − clamp(u)|`, so Nelder–Mead is drawn back inside.
//!
//! * [`nelder_mead`] for continuous spaces, from the base scene's values.
//! * [`particle_swarm`] when a parameter is discrete (the default `Auto` choice), or when asked.
//!
//! **Determinism.** Evaluations of a batch (the swarm's particles, the initial simplex) run in
//! parallel on the current rayon pool and are collected in index order, never in completion
//! order; every evaluation is a pure function of its design. So the sequence of designs, the
//! scores and the answer are the same for any thread count.
//!
//! **Budget.** The run stops before an iteration that could exceed `max_evals` evaluations
//! (a swarm iteration costs one per particle, a Nelder–Mead step at most `d + 2`), and argmin's
//! own iteration cap is `max_evals` too (every iteration evaluates at least one design), so a
//! search ends after at most `max_evals` evaluations and says so in [`Termination`]. In Pareto
//! mode the budget is shared evenly between the weighted searches.
//!
//! **Checkpoint and resume.** Every distinct design evaluated is logged with its metrics, in the
//! order first asked for ([`Checkpoint`]). A run given a checkpoint answers the designs it holds
//! from it instead of solving them again; since the search is deterministic it retraces the same
//! path, so an interrupted run resumed from its checkpoint ends exactly where the uninterrupted
//! run would have. The library hands checkpoints to a [`ProgressSink`]; writing them is the
//! caller's business.

mod finish;
pub mod nelder_mead;
pub mod particle_swarm;
mod rerank;
pub use rerank::Rerank;

use crate::error::OptimiseError;
use crate::objective::{evaluate, score, Constraints, Metrics, Weights};
use crate::space::{DesignSpace, SolverChoice};
use argmin::core::observers::Observe;
use argmin::core::{
    CostFunction, Error, Problem, Solver, State, TerminationReason, TerminationStatus, KV,
};
use cuff_foundation::SolveStatus;
use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::SceneFile;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, HashSet};
use std::sync::{Arc, Mutex, MutexGuard};

/// Penalty per unit of distance outside the unit cube.
pub(crate) const OUT_OF_BOX_PENALTY: f64 = 1.0e7;

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluated {
    /// Unit coordinates (inside the cube).
    pub point: Vec<f64>,
    /// What the evaluation measured.
    pub metrics: Metrics,
}

/// Everything evaluated so far, in the order first asked for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The design space's fingerprint: a checkpoint only resumes the space it came from.
    pub fingerprint: String,
    /// The designs, in the order first asked for.
    pub evaluations: Vec<Evaluated>,
}

impl Checkpoint {
    /// Parse a checkpoint (JSON) and check it belongs to `space`.
    pub fn from_json(
        text: &str,
        file: &str,
        space: &DesignSpace,
    ) -> Result<Checkpoint, OptimiseError> {
        let err = |message: String| OptimiseError::Checkpoint {
            file: file.to_string(),
            message,
        };
        let c: Checkpoint =
            serde_json::from_str(text).map_err(|e| err(format!("does not parse: {e}")))?;
        if c.fingerprint != space.fingerprint {
            return Err(err(format!(
                "was written for another design space or base scene (fingerprint {} ≠ {}): \
                 delete it or point --checkpoint elsewhere",
                c.fingerprint, space.fingerprint
            )));
        }
        if let Some(e) = c
            .evaluations
            .iter()
            .find(|e| e.point.len() != space.dimension())
        {
            return Err(err(format!(
                "holds a design of {} coordinates; the space has {}",
                e.point.len(),
                space.dimension()
            )));
        }
        Ok(c)
    }

    /// The checkpoint as JSON (floats round-trip exactly).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// Progress of a search, after every iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Evaluations asked for so far (resumed ones included).
    pub evaluations: usize,
    /// The evaluation budget.
    pub max_evals: usize,
    /// Best score so far.
    pub best_score: f64,
    /// Whether the best design so far meets every constraint.
    pub best_feasible: bool,
    /// Worst peak pressure of the best design so far (Pa).
    pub best_peak_pa: f64,
    /// Which weighted search this is (Pareto mode runs several), from 0.
    pub search: usize,
    /// How many weighted searches there are.
    pub searches: usize,
}

/// Where progress and checkpoints go (the CLI draws a bar and writes the file).
pub trait ProgressSink: Send + Sync {
    /// Called after every iteration.
    fn progress(&self, p: &Progress);
    /// Called after every iteration with everything evaluated so far.
    fn checkpoint(&self, _c: &Checkpoint) {}
}

/// Options of [`optimise`].
#[derive(Clone, Default)]
pub struct OptimiseOptions {
    /// Overrides the space's `max_evals`.
    pub max_evals: Option<usize>,
    /// Designs already evaluated (from a checkpoint).
    pub resume: Option<Checkpoint>,
    /// Where progress and checkpoints go.
    pub sink: Option<Arc<dyn ProgressSink>>,
    /// How a design is scored (default [`BaseLimb`]: on the base scene's limb); a population's
    /// robust evaluation plugs in here.
    pub evaluator: Option<Arc<dyn Evaluator>>,
}

/// How a design (the scene file a point of the space makes) becomes [`Metrics`]. It must be a
/// pure function of the design, so that searches stay deterministic.
pub trait Evaluator: Send + Sync {
    /// The design's metrics; an invalid or unsolvable design is a status in them, not an error.
    fn evaluate(&self, design: &SceneFile) -> Metrics;
}

/// The default evaluation: the design on the base scene's own limb (its loaded scan, if any).
pub struct BaseLimb {
    file: String,
    scan: Option<LoadedScan>,
}

impl BaseLimb {
    /// The evaluation on `space`'s base limb.
    pub fn new(space: &DesignSpace) -> BaseLimb {
        BaseLimb {
            file: space.base_path.display().to_string(),
            scan: space.scan.clone(),
        }
    }
}

impl Evaluator for BaseLimb {
    fn evaluate(&self, design: &SceneFile) -> Metrics {
        evaluate(design, &self.file, self.scan.as_ref())
    }
}

/// Why a search stopped. `Display` gives argmin's wording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Termination {
    /// The solver's own criterion was met (Nelder–Mead: the simplex's score spread).
    Converged,
    /// The evaluation budget ran out before the criterion was met.
    Budget {
        /// The budget of this search (evaluations).
        max_evals: usize,
    },
    /// argmin's iteration cap (`max_evals` iterations) was reached.
    MaxIterations,
    /// Any other reason argmin gives (its own enum: a timeout, an interrupt, a target cost, a
    /// solver's exit, whose reason argmin carries as its words); `None` when argmin gave none.
    Other(Option<TerminationReason>),
}

impl Termination {
    /// The search's end in the workspace's one status: `Converged` when the solver's criterion
    /// was met, `MaxIterations` when a budget (or any other stop argmin gives) ended it first.
    pub fn status(&self) -> SolveStatus {
        match self {
            Termination::Converged => SolveStatus::Converged,
            Termination::Budget { .. } | Termination::MaxIterations | Termination::Other(_) => {
                SolveStatus::MaxIterations
            }
        }
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Termination::Converged => f.write_str(TerminationReason::SolverConverged.text()),
            Termination::Budget { max_evals } => {
                write!(f, "evaluation budget ({max_evals} evaluations)")
            }
            Termination::MaxIterations => f.write_str(TerminationReason::MaxItersReached.text()),
            Termination::Other(r) => f.write_str(r.as_ref().map_or("", TerminationReason::text)),
        }
    }
}

/// The outcome of [`optimise`].
#[derive(Debug, Clone)]
pub struct OptimiseResult {
    /// "Nelder-Mead method" or "Particle Swarm Optimization" (argmin's names).
    pub solver: String,
    /// Why the (last) search stopped.
    pub termination: Termination,
    /// Unit point of the best design.
    pub best_point: Vec<f64>,
    /// Scene of the best design (the base scene's fidelity).
    pub best_design: cuff_strap::scene::SceneFile,
    /// The best design's metrics at the search fidelity.
    pub best: Metrics,
    /// The best design's score under the file's weights.
    pub best_score: f64,
    /// Whether the best design meets every constraint.
    pub best_feasible: bool,
    /// The base scene's metrics at the search fidelity.
    pub before: Metrics,
    /// Whether the base scene meets every constraint.
    pub before_feasible: bool,
    /// Evaluations asked for (≤ the budget).
    pub evaluations: usize,
    /// Distinct designs solved in this run.
    pub solved: usize,
    /// Designs answered from the resumed checkpoint.
    pub resumed: usize,
    /// Pareto mode: indices into `checkpoint.evaluations` of the feasible non-dominated designs
    /// in (worst peak, worst CoP shift), sorted by peak.
    pub pareto: Vec<usize>,
    /// Everything evaluated.
    pub checkpoint: Checkpoint,
    /// With `rerank_best`: the best designs solved again at the base scene's fidelity, and which
    /// of them is the result ([`Rerank`]).
    pub rerank: Option<Rerank>,
}

/// How one search ended: the solver's name and why.
pub(crate) struct SearchEnd {
    solver: &'static str,
    termination: Termination,
}

impl SearchEnd {
    /// From argmin's termination reason (the budget is a `SolverExit` of [`Budgeted`]).
    fn of(solver: &'static str, reason: Option<&TerminationReason>) -> SearchEnd {
        let termination = match reason {
            Some(TerminationReason::SolverConverged) => Termination::Converged,
            Some(TerminationReason::MaxItersReached) => Termination::MaxIterations,
            other => Termination::Other(other.cloned()),
        };
        SearchEnd {
            solver,
            termination,
        }
    }
}

/// The bit pattern of a unit point: equal points, equal keys.
fn key(u: &[f64]) -> Vec<u64> {
    u.iter().map(|x| x.to_bits()).collect()
}

/// Every design asked for, and the bookkeeping of the budget and the best design.
pub(crate) struct Log {
    /// Designs known (from the checkpoint or solved here), by key.
    known: HashMap<Vec<u64>, Metrics>,
    /// Index in `order` of each design asked for in this run.
    index: HashMap<Vec<u64>, usize>,
    order: Vec<Evaluated>,
    requested: usize,
    solved: usize,
    resumed: usize,
    /// Best `(score, index into order)` of the current search.
    best: Option<(f64, usize)>,
    weights: Weights,
    /// The budget of the current search, once [`Budgeted`] stopped it.
    budget_hit: Option<usize>,
}

/// The cost function argmin sees: the design space and the shared evaluation log.
pub(crate) struct Cost<'a> {
    space: &'a DesignSpace,
    eval: &'a dyn Evaluator,
    log: Arc<Mutex<Log>>,
}

/// The log, even after a panicking evaluation poisoned the lock (the log stays consistent:
/// every update is made under one lock after the evaluations).
fn lock(log: &Mutex<Log>) -> MutexGuard<'_, Log> {
    log.lock().unwrap_or_else(|p| p.into_inner())
}

impl Cost<'_> {
    /// Scores of a batch of unit points, solved in parallel, collected in order.
    fn batch(&self, points: &[Vec<f64>]) -> Vec<f64> {
        let clamped: Vec<Vec<f64>> = points
            .iter()
            .map(|p| p.iter().map(|x| x.clamp(0.0, 1.0)).collect())
            .collect();
        let penalty: Vec<f64> = points
            .iter()
            .zip(&clamped)
            .map(|(p, c)| {
                OUT_OF_BOX_PENALTY
                    * p.iter()
                        .zip(c)
                        .map(|(a, b)| if a.is_nan() { 1.0 } else { (a - b).abs() })
                        .sum::<f64>()
            })
            .collect();
        // `clamped`, `penalty` and `keys` hold one entry per point; every index below (`i`,
        // and the entries of `missing`) is drawn from `0..points.len()`, every `idx` from
        // `log.index`, which only holds indices into `log.order` (it only grows)
        let keys: Vec<Vec<u64>> = clamped.iter().map(|c| key(c)).collect();
        let missing: Vec<usize> = {
            let log = lock(&self.log);
            let mut seen = HashSet::new();
            (0..keys.len())
                .filter(|&i| !log.known.contains_key(&keys[i]) && seen.insert(keys[i].clone()))
                .collect()
        };
        let solved: Vec<Metrics> = missing
            .par_iter()
            .map(|&i| self.eval.evaluate(&self.space.search_design(&clamped[i])))
            .collect();
        let mut log = lock(&self.log);
        log.solved += solved.len();
        for (&i, m) in missing.iter().zip(solved) {
            log.known.insert(keys[i].clone(), m);
        }
        log.requested += points.len();
        let weights = log.weights;
        let mut scores = Vec::with_capacity(points.len());
        for (i, k) in keys.iter().enumerate() {
            let idx = match log.index.get(k) {
                Some(&idx) => idx,
                None => {
                    // every key is known by now: from the checkpoint, or solved just above
                    let metrics = log.known.get(k).cloned().unwrap_or_else(|| {
                        self.eval.evaluate(&self.space.search_design(&clamped[i]))
                    });
                    if !missing.iter().any(|&m| keys[m] == *k) {
                        log.resumed += 1;
                    }
                    let idx = log.order.len();
                    log.order.push(Evaluated {
                        point: clamped[i].clone(),
                        metrics,
                    });
                    log.index.insert(k.clone(), idx);
                    idx
                }
            };
            let s = score(&log.order[idx].metrics, &self.space.constraints, weights);
            if log.best.is_none_or(|(b, _)| s < b) {
                log.best = Some((s, idx));
            }
            scores.push(s + penalty[i]);
        }
        scores
    }
}

impl CostFunction for Cost<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, Error> {
        // a batch of one point gives one score
        Ok(self.batch(std::slice::from_ref(u))[0])
    }

    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, Error>
    where
        P: std::borrow::Borrow<Vec<f64>> + argmin::core::SyncAlias,
        f64: argmin::core::SendAlias,
        Self: argmin::core::SyncAlias,
    {
        let points: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        Ok(self.batch(&points))
    }
}

/// Stops a solver before an iteration that could overrun the evaluation budget.
pub(crate) struct Budgeted<S> {
    inner: S,
    log: Arc<Mutex<Log>>,
    max_evals: usize,
    per_iteration: usize,
}

impl<O, I: State, S: Solver<O, I>> Solver<O, I> for Budgeted<S> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn init(&mut self, problem: &mut Problem<O>, state: I) -> Result<(I, Option<KV>), Error> {
        self.inner.init(problem, state)
    }
    fn next_iter(&mut self, problem: &mut Problem<O>, state: I) -> Result<(I, Option<KV>), Error> {
        self.inner.next_iter(problem, state)
    }
    fn terminate(&mut self, state: &I) -> TerminationStatus {
        let inner = self.inner.terminate(state);
        if inner.terminated() {
            return inner;
        }
        let mut log = lock(&self.log);
        if log.requested + self.per_iteration > self.max_evals {
            log.budget_hit = Some(self.max_evals);
            return TerminationStatus::Terminated(TerminationReason::SolverExit(
                Termination::Budget {
                    max_evals: self.max_evals,
                }
                .to_string(),
            ));
        }
        TerminationStatus::NotTerminated
    }
}

/// Forwards progress and checkpoints to the sink after every iteration.
pub(crate) struct Observer {
    log: Arc<Mutex<Log>>,
    sink: Arc<dyn ProgressSink>,
    fingerprint: String,
    max_evals: usize,
    search: usize,
    searches: usize,
    constraints: Constraints,
}

impl Observer {
    fn report(&self) {
        let (progress, checkpoint) = {
            let log = lock(&self.log);
            // `best` indexes `order`, which only grows
            let (best_score, best) = match log.best {
                Some((s, i)) => (s, log.order.get(i).map(|e| &e.metrics)),
                None => (f64::INFINITY, None),
            };
            (
                Progress {
                    evaluations: log.requested,
                    max_evals: self.max_evals,
                    best_score,
                    best_feasible: best.is_some_and(|m| self.constraints.met(m)),
                    best_peak_pa: best.map_or(f64::NAN, |m| m.worst_peak_pressure_pa),
                    search: self.search,
                    searches: self.searches,
                },
                Checkpoint {
                    fingerprint: self.fingerprint.clone(),
                    evaluations: log.order.clone(),
                },
            )
        };
        self.sink.progress(&progress);
        self.sink.checkpoint(&checkpoint);
    }
}

impl<I> Observe<I> for Observer {
    fn observe_init(&mut self, _name: &str, _state: &I, _kv: &KV) -> Result<(), Error> {
        self.report();
        Ok(())
    }
    fn observe_iter(&mut self, _state: &I, _kv: &KV) -> Result<(), Error> {
        self.report();
        Ok(())
    }
}

/// Which optimiser a space gets, and the evaluations of one of its iterations (the swarm size,
/// or `d + 1` for Nelder–Mead's initial simplex).
pub fn resolve_solver(space: &DesignSpace) -> (SolverChoice, usize) {
    let d = space.dimension();
    let particles = |p: Option<usize>| p.unwrap_or((2 * d).max(8));
    match space.solver {
        SolverChoice::Auto if space.has_discrete() => (
            SolverChoice::ParticleSwarm { particles: None },
            particles(None),
        ),
        SolverChoice::Auto | SolverChoice::NelderMead => (SolverChoice::NelderMead, d + 1),
        SolverChoice::ParticleSwarm { particles: p } => {
            (SolverChoice::ParticleSwarm { particles: p }, particles(p))
        }
    }
}

fn argmin_error(e: Error) -> OptimiseError {
    OptimiseError::Solver {
        message: e.to_string(),
    }
}

/// Optimise a design space: see the module docs. Runs on the current rayon pool (wrap the call
/// in `ThreadPool::install` to choose the thread count).
pub fn optimise(
    space: &DesignSpace,
    opts: &OptimiseOptions,
) -> Result<OptimiseResult, OptimiseError> {
    let max_evals = opts.max_evals.unwrap_or(space.max_evals);
    if max_evals == 0 {
        return Err(OptimiseError::Sweep {
            field: "max_evals".into(),
            value: "0".into(),
            expected: "give at least 1 evaluation".into(),
        });
    }
    let log = Arc::new(Mutex::new(new_log(space, opts)));
    let base_limb: Arc<dyn Evaluator> = Arc::new(BaseLimb::new(space));
    let eval: &dyn Evaluator = opts.evaluator.as_deref().unwrap_or(&*base_limb);
    let before = eval.evaluate(&space.search_base());
    let (choice, per_iteration) = resolve_solver(space);
    let weights = space.objective.search_weights();
    let searches = weights.len();
    let mut last_end: Option<SearchEnd> = None;
    let mut best_overall: Option<(f64, usize)> = None;
    for (si, w) in weights.iter().enumerate() {
        // the budget is shared evenly between the weighted searches
        let budget_end = max_evals * (si + 1) / searches;
        {
            let mut l = lock(&log);
            l.weights = *w;
            l.best = None;
            l.budget_hit = None;
        }
        let observer = opts.sink.clone().map(|sink| Observer {
            log: log.clone(),
            sink,
            fingerprint: space.fingerprint.clone(),
            max_evals,
            search: si,
            searches,
            constraints: space.constraints.clone(),
        });
        let cost = Cost {
            space,
            eval,
            log: log.clone(),
        };
        // every argmin iteration evaluates at least one design: the budget caps them too
        let max_iters = max_evals as u64;
        let end = match choice {
            SolverChoice::ParticleSwarm { .. } => {
                let seed = space.seed.wrapping_add(si as u64);
                let x0 = space.base_point();
                let n = per_iteration;
                particle_swarm::run(cost, observer, &x0, n, seed, budget_end, max_iters)?
            }
            _ => {
                // `best_overall` indexes `order`, which only grows
                let start = match best_overall {
                    Some((_, i)) => lock(&log).order[i].point.clone(),
                    None => space.base_point(),
                };
                nelder_mead::run(cost, observer, &start, budget_end, max_iters)?
            }
        };
        let Some(mut end) = end else { continue };
        if let Some(b) = lock(&log).budget_hit {
            end.termination = Termination::Budget { max_evals: b };
        }
        last_end = Some(end);
        // the best of this search under the file's weights joins the overall comparison
        let l = lock(&log);
        // `l.best` indexes `order`
        if let Some((_, i)) = l.best {
            let s = score(&l.order[i].metrics, &space.constraints, file_weights(space));
            if best_overall.is_none_or(|(b, _)| s < b) {
                best_overall = Some((s, i));
            }
        }
    }
    let l = lock(&log);
    finish::finish(
        space,
        eval,
        &l,
        before,
        last_end,
        (max_evals, per_iteration),
    )
}

/// The evaluation log of a run, seeded with the resumed checkpoint's designs.
fn new_log(space: &DesignSpace, opts: &OptimiseOptions) -> Log {
    let mut known = HashMap::new();
    if let Some(c) = &opts.resume {
        for e in &c.evaluations {
            known.insert(key(&e.point), e.metrics.clone());
        }
    }
    Log {
        known,
        index: HashMap::new(),
        order: Vec::new(),
        requested: 0,
        solved: 0,
        resumed: 0,
        best: None,
        weights: file_weights(space),
        budget_hit: None,
    }
}

/// The objective weights of the space file.
pub(super) fn file_weights(space: &DesignSpace) -> Weights {
    space.objective.weights()
}
