//! The one pipeline of a scene: `solve(scene) -> Solution`.
//!
//! ```text
//! secure  →  load cases  →  spring curves  →  variability  →  spring-model fits
//! ```
//!
//! 1. [`crate::securing`]: first contact, the tension ramp, the foundation ladder;
//! 2. [`crate::load_cases`]: the scene's gait loads on the secured limb, straps fastened;
//! 3. [`crate::spring_curves`]: displacement sweeps of the secured interface;
//! 4. the across-load-case variability per cuff ([`crate::load_cases::variability`]);
//! 5. the baseline coupling models of [`cuff_fit`] fitted to each translational curve, and the
//!    perfectly coupled model under every load case with a force along that axis;
//! 6. the scene's gait sequence, step by step with memory ([`crate::gait`]).
//!
//! Stages 2–3 run only on a converged, fully routed securing-in. Everything is physics: when
//! `solve` returns, a caller only formats the [`Solution`].

use crate::equilibrium::Evaluator;
use crate::load_cases::{solve_load_cases, variability};
use crate::scene::Scene;
use crate::securing::secure;
use crate::solution::{
    dof_is_rotation, LoadCaseResult, RigidComparison, Solution, SpringCurve, SpringModelFit,
};
use crate::spring_curves::{fit_models, sweep_all, to_points};

/// Solve everything the scene names (see the module docs).
pub fn solve(scene: &Scene) -> Solution {
    solve_with_progress(scene, &|_, _| {})
}

/// [`solve`], calling `progress(step, steps)` as a gait sequence advances (every step; a
/// caller shows what it likes of it — the library prints nothing).
pub fn solve_with_progress(scene: &Scene, progress: &dyn Fn(usize, usize)) -> Solution {
    let mut ev = Evaluator::new(scene);
    let mut sol = secure(scene, &mut ev);
    if sol.converged() && sol.straps.len() == scene.straps.len() {
        if !scene.load_cases.is_empty() {
            (sol.load_cases, sol.unsolved_load_cases) = solve_load_cases(scene, &mut ev, &sol);
        }
        if let Some(spec) = scene.spring_curves {
            sol.spring_curves = sweep_all(scene, &mut ev, &sol, &spec);
        }
        // last: the sequence replaces the Winkler cuffs' spring laws by viscous beds
        sol.gait = crate::gait::simulate(scene, &mut ev, &sol, progress);
    }
    if !sol.load_cases.is_empty() {
        sol.variability = variability(&sol.load_cases, sol.cuffs.len());
    }
    sol.spring_models = sol
        .spring_curves
        .iter()
        .filter(|c| !c.rotational())
        .map(|c| fit_curve(c, &sol.load_cases))
        .collect();
    sol
}

/// The fits to one translational curve, and the rigid model under each load case that pushes
/// along its axis.
fn fit_curve(curve: &SpringCurve, load_cases: &[LoadCaseResult]) -> SpringModelFit {
    let axis = curve.axis.index();
    let models = fit_models(curve);
    let perfectly_coupled = match &models {
        Ok(m) if !dof_is_rotation(curve.axis) => {
            let points = to_points(curve);
            load_cases
                .iter()
                .filter(|l| l.applied[axis].abs() > 0.0)
                .filter_map(|l| {
                    m.perfectly_coupled(&points, l.applied[axis])
                        .ok()
                        .map(|comparison| RigidComparison {
                            load_case: l.name.clone(),
                            comparison,
                        })
                })
                .collect()
        }
        _ => Vec::new(),
    };
    SpringModelFit {
        axis: curve.axis,
        models,
        perfectly_coupled,
    }
}
