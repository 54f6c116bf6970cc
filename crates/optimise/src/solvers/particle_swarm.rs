//! Particle swarm (`argmin::solver::particleswarm`) over the unit cube: the default when a
//! parameter is discrete.
//!
//! Particle 0 is the base design; the other positions (uniform in the cube), every velocity
//! (uniform in `[−1, 1)^d`) and the swarm's own random draws come from Xoshiro256++ generators
//! seeded with the space's seed (plus the search index in Pareto mode), so a run is repeatable.

use super::{argmin_error, Budgeted, Cost, Observer, SearchEnd};
use crate::error::OptimiseError;
use argmin::core::observers::ObserverMode;
use argmin::core::{Executor, PopulationState, State};
use argmin::solver::particleswarm::{Particle, ParticleSwarm};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// argmin's name of the solver.
pub(crate) const NAME: &str = "Particle Swarm Optimization";

/// Mixed into the seed of the swarm's own generator (the golden-ratio constant), so its draws
/// differ from those of the initial positions.
const SWARM_SEED_MIX: u64 = 0x9e37_79b9_7f4a_7c15;

/// A uniform draw in `[0, 1)` from 53 random bits.
pub(crate) fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// One swarm search of `n` particles from `x0` until `budget_end` evaluations have been asked
/// for (`None`: not even the first swarm fits in the budget).
pub(crate) fn run(
    cost: Cost<'_>,
    observer: Option<Observer>,
    x0: &[f64],
    n: usize,
    seed: u64,
    budget_end: usize,
    max_iters: u64,
) -> Result<Option<SearchEnd>, OptimiseError> {
    let log = cost.log.clone();
    if super::lock(&log).requested + n > budget_end {
        return Ok(None);
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let d = x0.len();
    let mut positions: Vec<Vec<f64>> = vec![x0.to_vec()];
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
    let pso = ParticleSwarm::new((vec![0.0; d], vec![1.0; d]), n)
        .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(seed ^ SWARM_SEED_MIX));
    let solver = Budgeted {
        inner: pso,
        log,
        max_evals: budget_end,
        per_iteration: n,
    };
    let mut ex = Executor::new(cost, solver)
        .configure(|s: PopulationState<_, f64>| s.population(particles).max_iters(max_iters));
    if let Some(o) = observer {
        ex = ex.add_observer(o, ObserverMode::Always);
    }
    let res = ex.run().map_err(argmin_error)?;
    Ok(Some(SearchEnd::of(
        NAME,
        res.state().get_termination_reason(),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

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
