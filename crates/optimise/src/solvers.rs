//! The search: argmin's Nelder–Mead and particle swarm over a design space's unit cube.
//!
//! The optimisers minimise [`score`](crate::objective::score) (feasibility first) of the design
//! at `u ∈ [0, 1]^d`. A point outside the cube is evaluated at its clamp, plus
//! `OUT_OF_BOX_PENALTY · Σ |u − clamp(u)|`, so Nelder–Mead is drawn back inside.
//!
//! * **Nelder–Mead** (`argmin::solver::neldermead`) for continuous spaces: the simplex starts
//!   at the base scene's values with steps of `SIMPLEX_STEP` of each range (inwards at a bound).
//! * **Particle swarm** (`argmin::solver::particleswarm`) when a parameter is discrete (the
//!   default `Auto` choice), or when asked: particle 0 is the base design, the others and the
//!   swarm's random draws come from a Xoshiro256++ generator seeded with the space's `seed`.
//!
//! **Determinism.** Evaluations of a batch (the swarm's particles, the initial simplex) run in
//! parallel on the current rayon pool and are collected in index order, never in completion
//! order; every evaluation is a pure function of its design. So the sequence of designs, the
//! scores and the answer are the same for any thread count.
//!
//! **Budget.** The run stops before an iteration that could exceed `max_evals` evaluations
//! (a swarm iteration costs one per particle, a Nelder–Mead step at most `d + 2`).
//!
//! **Checkpoint and resume.** Every distinct design evaluated is logged with its metrics, in the
//! order first asked for ([`Checkpoint`]). A run given a checkpoint answers the designs it holds
//! from it instead of solving them again; since the search is deterministic it retraces the same
//! path, so an interrupted run resumed from its checkpoint ends exactly where the uninterrupted
//! run would have. The library hands checkpoints to a [`ProgressSink`]; writing them is the
//! caller's business.

use crate::error::SpaceError;
use crate::objective::{evaluate, pareto_front, score, Metrics};
use crate::space::DesignSpace;
use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{
    CostFunction, Error, Executor, IterState, PopulationState, Problem, Solver, State,
    TerminationReason, TerminationStatus, KV,
};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, MutexGuard};

/// Penalty per unit of distance outside the unit cube.
pub const OUT_OF_BOX_PENALTY: f64 = 1.0e7;
/// Initial simplex step, as a fraction of each parameter's range.
pub const SIMPLEX_STEP: f64 = 0.25;
/// Nelder–Mead stops when the standard deviation of the simplex's scores falls below this.
pub const SIMPLEX_SD_TOLERANCE: f64 = 1.0e-6;

/// Which optimiser to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
pub enum SolverChoice {
    /// Nelder–Mead when every parameter is continuous, particle swarm otherwise.
    #[default]
    Auto,
    NelderMead,
    /// Particle swarm; `particles` defaults to `max(8, 2 d)`.
    ParticleSwarm {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        particles: Option<usize>,
    },
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluated {
    /// Unit coordinates (inside the cube).
    pub point: Vec<f64>,
    pub metrics: Metrics,
}

/// Everything evaluated so far, in the order first asked for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The design space's fingerprint: a checkpoint only resumes the space it came from.
    pub fingerprint: String,
    pub evaluations: Vec<Evaluated>,
}

impl Checkpoint {
    /// Parse a checkpoint (JSON) and check it belongs to `space`.
    pub fn from_json(
        text: &str,
        file: &str,
        space: &DesignSpace,
    ) -> Result<Checkpoint, SpaceError> {
        let c: Checkpoint = serde_json::from_str(text).map_err(|e| SpaceError::Checkpoint {
            file: file.to_string(),
            message: format!("does not parse: {e}"),
        })?;
        if c.fingerprint != space.fingerprint {
            return Err(SpaceError::Checkpoint {
                file: file.to_string(),
                message: format!(
                    "was written for another design space or base scene (fingerprint {} ≠ {}): \
                     delete it or point --checkpoint elsewhere",
                    c.fingerprint, space.fingerprint
                ),
            });
        }
        if let Some(e) = c
            .evaluations
            .iter()
            .find(|e| e.point.len() != space.dimension())
        {
            return Err(SpaceError::Checkpoint {
                file: file.to_string(),
                message: format!(
                    "holds a design of {} coordinates; the space has {}",
                    e.point.len(),
                    space.dimension()
                ),
            });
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
    pub max_evals: usize,
    /// Best score so far and whether that design meets every constraint.
    pub best_score: f64,
    pub best_feasible: bool,
    /// Worst peak pressure of the best design so far (kPa).
    pub best_peak_kpa: f64,
    /// Which weighted search (Pareto mode runs several) and how many.
    pub search: usize,
    pub searches: usize,
}

/// Where progress and checkpoints go (the CLI draws a bar and writes the file).
pub trait ProgressSink: Send + Sync {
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
    pub sink: Option<Arc<dyn ProgressSink>>,
}

/// The outcome of [`optimise`].
#[derive(Debug, Clone)]
pub struct OptimiseResult {
    /// "Nelder-Mead method" or "Particle Swarm Optimization" (argmin's names).
    pub solver: String,
    /// Why the (last) search stopped.
    pub termination: String,
    /// Unit point, parameter values and scene of the best design (base fidelity).
    pub best_point: Vec<f64>,
    pub best_design: cuff_strap::scene::SceneFile,
    /// The best design's metrics and score at the search fidelity.
    pub best: Metrics,
    pub best_score: f64,
    pub best_feasible: bool,
    /// The base scene's metrics at the search fidelity.
    pub before: Metrics,
    pub before_feasible: bool,
    /// Evaluations asked for (≤ the budget), distinct designs solved in this run, and designs
    /// answered from the resumed checkpoint.
    pub evaluations: usize,
    pub solved: usize,
    pub resumed: usize,
    /// Pareto mode: indices into `checkpoint.evaluations` of the feasible non-dominated designs
    /// in (worst peak, worst CoP shift), sorted by peak.
    pub pareto: Vec<usize>,
    pub checkpoint: Checkpoint,
}

fn key(u: &[f64]) -> Vec<u64> {
    u.iter().map(|x| x.to_bits()).collect()
}

struct Log {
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
    weights: (f64, f64),
}

/// The cost function argmin sees: the design space, shared evaluation log and weights.
struct Cost<'a> {
    space: &'a DesignSpace,
    log: Arc<Mutex<Log>>,
}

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
        let keys: Vec<Vec<u64>> = clamped.iter().map(|c| key(c)).collect();
        let missing: Vec<usize> = {
            let log = lock(&self.log);
            let mut seen = std::collections::HashSet::new();
            (0..keys.len())
                .filter(|&i| !log.known.contains_key(&keys[i]) && seen.insert(keys[i].clone()))
                .collect()
        };
        let file = self.space.base_path.display().to_string();
        let solved: Vec<Metrics> = missing
            .par_iter()
            .map(|&i| evaluate(&self.space.search_design(&clamped[i]), &file))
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
                    let metrics =
                        log.known.get(k).cloned().unwrap_or_else(|| {
                            evaluate(&self.space.search_design(&clamped[i]), &file)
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
struct Budgeted<S> {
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
        if lock(&self.log).requested + self.per_iteration > self.max_evals {
            return TerminationStatus::Terminated(TerminationReason::SolverExit(format!(
                "evaluation budget ({} evaluations)",
                self.max_evals
            )));
        }
        TerminationStatus::NotTerminated
    }
}

/// Forwards progress and checkpoints to the sink after every iteration.
struct Observer {
    log: Arc<Mutex<Log>>,
    sink: Arc<dyn ProgressSink>,
    fingerprint: String,
    max_evals: usize,
    search: usize,
    searches: usize,
    constraints: crate::objective::Constraints,
}

impl Observer {
    fn report(&self) {
        let (progress, checkpoint) = {
            let log = lock(&self.log);
            let (best_score, best) = match log.best {
                Some((s, i)) => (s, Some(&log.order[i].metrics)),
                None => (f64::INFINITY, None),
            };
            (
                Progress {
                    evaluations: log.requested,
                    max_evals: self.max_evals,
                    best_score,
                    best_feasible: best.is_some_and(|m| self.constraints.met(m)),
                    best_peak_kpa: best.map_or(f64::NAN, |m| m.worst_peak_pressure_kpa),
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

/// Which optimiser a space gets, and the swarm size.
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

/// Initial simplex round the base point: `x0`, and `x0 ± SIMPLEX_STEP e_i` (inwards).
fn simplex(x0: &[f64]) -> Vec<Vec<f64>> {
    let mut s = vec![x0.to_vec()];
    for i in 0..x0.len() {
        let mut v = x0.to_vec();
        v[i] = if x0[i] + SIMPLEX_STEP <= 1.0 {
            x0[i] + SIMPLEX_STEP
        } else {
            x0[i] - SIMPLEX_STEP
        };
        s.push(v);
    }
    s
}

fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    // 53 random bits → [0, 1)
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

fn argmin_error(e: Error) -> SpaceError {
    SpaceError::Sweep {
        field: "solver".into(),
        value: "argmin".into(),
        expected: format!("the optimiser failed: {e}"),
    }
}

/// Optimise a design space: see the module docs. Runs on the current rayon pool (wrap the call
/// in `ThreadPool::install` to choose the thread count).
pub fn optimise(space: &DesignSpace, opts: &OptimiseOptions) -> Result<OptimiseResult, SpaceError> {
    let max_evals = opts.max_evals.unwrap_or(space.max_evals);
    if max_evals == 0 {
        return Err(SpaceError::Sweep {
            field: "max_evals".into(),
            value: "0".into(),
            expected: "give at least 1 evaluation".into(),
        });
    }
    let mut known = HashMap::new();
    if let Some(c) = &opts.resume {
        for e in &c.evaluations {
            known.insert(key(&e.point), e.metrics.clone());
        }
    }
    let log = Arc::new(Mutex::new(Log {
        known,
        index: HashMap::new(),
        order: Vec::new(),
        requested: 0,
        solved: 0,
        resumed: 0,
        best: None,
        weights: (
            space.objective.peak_weight,
            space.objective.cop_shift_weight,
        ),
    }));
    let x0 = space.base_point();
    let before_file = space.base_path.display().to_string();
    let before = evaluate(&space.search_base(), &before_file);
    let (choice, per_iteration) = resolve_solver(space);
    let weights = space.objective.search_weights();
    let searches = weights.len();
    let mut solver_name = String::new();
    let mut termination = String::new();
    let mut best_overall: Option<(f64, usize)> = None;
    for (si, w) in weights.iter().enumerate() {
        // the budget is shared evenly between the weighted searches
        let budget_end = max_evals * (si + 1) / searches;
        {
            let mut l = lock(&log);
            l.weights = *w;
            l.best = None;
        }
        let observer = opts.sink.clone().map(|sink| Observer {
            log: log.clone(),
            sink,
            fingerprint: space.fingerprint.clone(),
            max_evals,
            search: si,
            searches,
            constraints: space.constraints,
        });
        let cost = Cost {
            space,
            log: log.clone(),
        };
        let seed = space.seed.wrapping_add(si as u64);
        match choice {
            SolverChoice::ParticleSwarm { .. } => {
                let n = per_iteration;
                if lock(&log).requested + n > budget_end {
                    continue;
                }
                let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
                let d = space.dimension();
                let mut positions: Vec<Vec<f64>> = vec![x0.clone()];
                for _ in 1..n {
                    positions.push((0..d).map(|_| uniform(&mut rng)).collect());
                }
                let velocities: Vec<Vec<f64>> = (0..n)
                    .map(|_| (0..d).map(|_| 2.0 * uniform(&mut rng) - 1.0).collect())
                    .collect();
                let costs = cost.batch(&positions);
                let particles: Vec<Particle<Vec<f64>, f64>> = positions
                    .into_iter()
                    .zip(velocities)
                    .zip(costs)
                    .map(|((p, v), c)| Particle::new(p, c, v))
                    .collect();
                let pso = ParticleSwarm::new((vec![0.0; d], vec![1.0; d]), n).with_rng_generator(
                    Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15),
                );
                let solver = Budgeted {
                    inner: pso,
                    log: log.clone(),
                    max_evals: budget_end,
                    per_iteration: n,
                };
                let mut ex = Executor::new(cost, solver).configure(|s: PopulationState<_, f64>| {
                    s.population(particles).max_iters(max_evals as u64)
                });
                if let Some(o) = observer {
                    ex = ex.add_observer(o, ObserverMode::Always);
                }
                let res = ex.run().map_err(argmin_error)?;
                solver_name = "Particle Swarm Optimization".into();
                termination = res
                    .state()
                    .get_termination_reason()
                    .map(|r| r.text().to_string())
                    .unwrap_or_default();
            }
            _ => {
                let start = match best_overall {
                    Some((_, i)) => lock(&log).order[i].point.clone(),
                    None => x0.clone(),
                };
                let vertices = simplex(&start);
                if lock(&log).requested + vertices.len() > budget_end {
                    continue;
                }
                // the initial simplex in parallel: NelderMead's own init then reads the log
                cost.batch(&vertices);
                {
                    let mut l = lock(&log);
                    l.requested -= vertices.len();
                }
                let nm = NelderMead::new(vertices)
                    .with_sd_tolerance(SIMPLEX_SD_TOLERANCE)
                    .map_err(argmin_error)?;
                let solver = Budgeted {
                    inner: nm,
                    log: log.clone(),
                    max_evals: budget_end,
                    per_iteration: space.dimension() + 2,
                };
                let mut ex = Executor::new(cost, solver).configure(
                    |s: IterState<Vec<f64>, (), (), (), (), f64>| s.max_iters(max_evals as u64),
                );
                if let Some(o) = observer {
                    ex = ex.add_observer(o, ObserverMode::Always);
                }
                let res = ex.run().map_err(argmin_error)?;
                solver_name = "Nelder-Mead method".into();
                termination = res
                    .state()
                    .get_termination_reason()
                    .map(|r| r.text().to_string())
                    .unwrap_or_default();
            }
        }
        // the best of this search under the file's weights joins the overall comparison
        let l = lock(&log);
        let file_w = (
            space.objective.peak_weight,
            space.objective.cop_shift_weight,
        );
        if let Some((_, i)) = l.best {
            let s = score(&l.order[i].metrics, &space.constraints, file_w);
            if best_overall.is_none_or(|(b, _)| s < b) {
                best_overall = Some((s, i));
            }
        }
    }
    let l = lock(&log);
    let file_w = (
        space.objective.peak_weight,
        space.objective.cop_shift_weight,
    );
    // the best under the file's weights over everything evaluated (first one wins ties)
    let mut best: Option<(f64, usize)> = None;
    for (i, e) in l.order.iter().enumerate() {
        let s = score(&e.metrics, &space.constraints, file_w);
        if best.is_none_or(|(b, _)| s < b) {
            best = Some((s, i));
        }
    }
    let Some((best_score, bi)) = best else {
        return Err(SpaceError::Sweep {
            field: "max_evals".into(),
            value: max_evals.to_string(),
            expected: format!(
                "too small to start the search: it needs at least {per_iteration} evaluations"
            ),
        });
    };
    let pareto = if space.objective.pareto_points.is_some() {
        let feasible: Vec<usize> = (0..l.order.len())
            .filter(|&i| space.constraints.met(&l.order[i].metrics))
            .collect();
        let pts: Vec<(f64, f64)> = feasible
            .iter()
            .map(|&i| {
                let m = &l.order[i].metrics;
                (m.worst_peak_pressure_kpa, m.worst_cop_shift_mm)
            })
            .collect();
        pareto_front(&pts)
            .into_iter()
            .map(|k| feasible[k])
            .collect()
    } else {
        Vec::new()
    };
    let best_point = l.order[bi].point.clone();
    let best_metrics = l.order[bi].metrics.clone();
    Ok(OptimiseResult {
        solver: solver_name,
        termination,
        best_design: space.design(&best_point),
        best_point,
        best_feasible: space.constraints.met(&best_metrics),
        best: best_metrics,
        best_score,
        before_feasible: space.constraints.met(&before),
        before,
        evaluations: l.requested,
        solved: l.solved,
        resumed: l.resumed,
        pareto,
        checkpoint: Checkpoint {
            fingerprint: space.fingerprint.clone(),
            evaluations: l.order.clone(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplex_steps_inwards_at_the_upper_bound() {
        let s = simplex(&[0.5, 0.9]);
        assert_eq!(s.len(), 3);
        assert_eq!(s[1], vec![0.75, 0.9]);
        assert!((s[2][1] - 0.65).abs() < 1e-15);
    }

    #[test]
    fn uniform_draws_lie_in_the_unit_interval_and_repeat_with_the_seed() {
        let mut a = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut b = Xoshiro256PlusPlus::seed_from_u64(7);
        for _ in 0..1000 {
            let x = uniform(&mut a);
            assert!((0.0..1.0).contains(&x));
            assert_eq!(x.to_bits(), uniform(&mut b).to_bits());
        }
    }
}
