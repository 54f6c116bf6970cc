//! The finite-element reference case of tissue over bone ([`super::fe`]) solved the way
//! a finite-element package solves it: the full assembled stiffness of the cross-section, the
//! rigid cuff's contact as constraints on it, refactorised at every contact iteration, with no
//! condensation onto the skin. It is the side-by-side measure of what the condensed rung saves
//! (`cuff bench`, study "tissue"), and a check of the condensed solve: both model the same
//! discretisation, so their answers agree to the solvers' tolerances.
//!
//! # Equations
//!
//! Plane strain is the `k = 0` mode of the section ([`cuff_tissue::TissueSection`]); there the
//! in-plane displacements decouple from the axial one, so the system is the in-plane block
//! `K` of `K(0)` (2 dofs per node off the bone, as an FE package's plane-strain model has).
//! Cell `c` of the cuff presses the skin over its interval with force `F_c` per unit length
//! \[N/m\] along the cuff's normal there; its constraint reads the same weighted mean normal
//! displacement the condensed rung reads:
//!
//! ```text
//!     a_c = Σ_j t_jc b_j         (b_j hat j's load along the cuff's normal, t_jc its weight
//!                                 on the cell: SkinCompliance::transfer)
//!     K U = Σ_c a_c F_c,   g_c = δ_c − a_cᵀ U ≤ 0,   F_c ≥ 0,   F_c g_c = 0
//! ```
//!
//! `δ_c` the cell's rigid overlap at the travel. (Condensing gives `G = Aᵀ K⁻¹ A`, the
//! condensed rung's matrix, so the two agree.) Solved by an augmented Lagrangian with an active
//! set (Simo & Laursen 1992; the "augmented Lagrange" contact of FE packages): for multipliers
//! `λ` and active set `S`
//!
//! ```text
//!     (K + ρ Σ_{c∈S} a_c a_cᵀ) U = Σ_{c∈S} a_c (λ_c + ρ δ_c),
//!     F_c = max(0, λ_c + ρ g_c(U)),    S' = {c : λ_c + ρ g_c(U) > 0};
//! ```
//!
//! while `S'` differs from `S` the matrix is refactorised (a Newton step of the contact
//! iteration); once it holds, `λ ← F` (a solve with the same factors) until `λ` settles to
//! [`CONTACT_TOLERANCE`]. `ρ` is [`PENALTY_FACTOR`] times the stiffest diagonal of `K` per
//! `|a_c|²`, so each augmentation shrinks the multipliers' error by about that factor.
//!
//! Force control as the condensed solve ([`super::fe`]): the travel `u` by the same
//! bracket and secant; the normal at each skin point is the cuff's at the current travel (the
//! condensed solve re-aims at the travel found until it settles, which ends at the same
//! point). The multipliers and active set carry over from one travel to the next, as an FE
//! package carries the contact state between increments.

use super::fe::{
    aimed_directions, answer, case_section, cuff_cells, force_control, skin_cells_at, tissue_mesh,
    TissueAnswer, TissueFeCase,
};
use crate::error::VerifyError;
use cuff_foundation::Fidelity;
use cuff_tissue::{SkinCompliance, TissueSection};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{Argsort, Pair, SparseColMat, SymbolicSparseColMat};
use faer::{Mat, Side};
use std::time::Instant;

/// The penalty `ρ` relative to the stiffest diagonal of `K` per `|a_c|²`.
pub const PENALTY_FACTOR: f64 = 1e3;
/// The contact iteration ends when no multiplier moves by more than this fraction of the
/// largest force: ten times the floor set by rounding `ρ g_c` (`ρ δ_c` is about
/// [`PENALTY_FACTOR`] times the force, so the multipliers carry that much more rounding,
/// about 1e-9 here), and a hundredth of the force loop's tolerance.
pub const CONTACT_TOLERANCE: f64 = 1e-8;
/// Most contact iterations (refactorisations plus augmentations) of one contact solve.
pub(crate) const MAX_CONTACT_ITERATIONS: usize = 200;
/// The in-plane and axial dofs of `K(0)` decouple: their coupling entries, relative to the
/// largest diagonal, are below this.
const DECOUPLED: f64 = 1e-12;

/// Where the direct solve of a case spent its time, and how much work it did.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct DirectCost {
    /// Meshing the section and assembling `K` (s).
    pub prepare_s: f64,
    /// The force loop: contact vectors, assembly of the contact terms, factorisations and
    /// solves (s).
    pub solve_s: f64,
    /// Of `solve_s`, the numeric Cholesky factorisations (s).
    pub factorise_s: f64,
    /// Of `solve_s`, the symbolic analyses (ordering) of a new sparsity pattern (s).
    pub symbolic_s: f64,
    /// Contact solves (force evaluations of the secant).
    pub contact_solves: usize,
    /// Numeric factorisations over every contact solve.
    pub factorisations: usize,
    /// Forward and back substitutions over every contact solve.
    pub back_solves: usize,
    /// Symbolic analyses (the contact terms' pattern changed).
    pub symbolic_analyses: usize,
    /// Unknowns of the system (in-plane dofs off the bone).
    pub dofs: usize,
}

/// `K`'s in-plane block, lower triangle, as index pairs and values.
struct PlaneStiffness {
    /// In-plane index of each free dof of the section (`None` for the axial ones).
    plane: Vec<Option<usize>>,
    n: usize,
    pairs: Vec<Pair<usize, usize>>,
    values: Vec<f64>,
    /// The largest diagonal entry \[Pa\].
    diagonal_max: f64,
}

fn case_error(case: &TissueFeCase, reason: impl std::fmt::Display) -> VerifyError {
    VerifyError::Case {
        case: case.case.clone(),
        reason: reason.to_string(),
    }
}

fn plane_stiffness(
    case: &TissueFeCase,
    section: &TissueSection,
) -> Result<PlaneStiffness, VerifyError> {
    let mut plane = vec![None; section.n_free()];
    let mut n = 0;
    for node in 0..section.mesh().nodes.len() {
        for c in 0..2 {
            if let Some(d) = section.dof(node, c) {
                plane[d] = Some(n);
                n += 1;
            }
        }
    }
    let k = section.stiffness(0.0)?;
    let (col_ptr, row_idx, val) = (k.symbolic().col_ptr(), k.symbolic().row_idx(), k.val());
    let mut pairs = Vec::with_capacity(val.len());
    let mut values = Vec::with_capacity(val.len());
    let (mut diagonal_max, mut coupling_max) = (0.0_f64, 0.0_f64);
    for col in 0..k.ncols() {
        for e in col_ptr[col]..col_ptr[col + 1] {
            let row = row_idx[e];
            match (plane[row], plane[col]) {
                (Some(r), Some(c)) => {
                    pairs.push(Pair::new(r, c));
                    values.push(val[e]);
                    if r == c {
                        diagonal_max = diagonal_max.max(val[e]);
                    }
                }
                (Some(_), None) | (None, Some(_)) => coupling_max = coupling_max.max(val[e].abs()),
                (None, None) => {}
            }
        }
    }
    if coupling_max > DECOUPLED * diagonal_max {
        return Err(case_error(
            case,
            format!("K(0) couples in-plane and axial dofs ({coupling_max:.3e})"),
        ));
    }
    Ok(PlaneStiffness {
        plane,
        n,
        pairs,
        values,
        diagonal_max,
    })
}

/// The contact state carried from one travel to the next.
struct Warm {
    lambda: Vec<f64>,
    active: Vec<bool>,
}

/// The system with the contact terms' pattern analysed.
struct Pattern {
    contact_pairs: Vec<Pair<usize, usize>>,
    symbolic: SymbolicSparseColMat<usize>,
    argsort: Argsort<usize>,
    llt: SymbolicLlt<usize>,
}

/// The direct contact solver of one case.
struct Direct<'a> {
    case: &'a TissueFeCase,
    k: &'a PlaneStiffness,
    pattern: Option<Pattern>,
    warm: Warm,
    cost: DirectCost,
}

impl Direct<'_> {
    /// The contact terms' pattern for the vectors `a`: reused when it has not changed.
    fn analyse(&mut self, a: &[Vec<(usize, f64)>]) -> Result<(), VerifyError> {
        let mut contact_pairs = Vec::new();
        for ac in a {
            for &(r, _) in ac {
                for &(s, _) in ac {
                    if r >= s {
                        contact_pairs.push(Pair::new(r, s));
                    }
                }
            }
        }
        if self
            .pattern
            .as_ref()
            .is_some_and(|p| p.contact_pairs == contact_pairs)
        {
            return Ok(());
        }
        let t = Instant::now();
        let all: Vec<Pair<usize, usize>> =
            self.k.pairs.iter().chain(&contact_pairs).copied().collect();
        let (symbolic, argsort) =
            SymbolicSparseColMat::try_new_from_indices(self.k.n, self.k.n, &all)
                .map_err(|e| case_error(self.case, format!("{e:?}")))?;
        let llt = SymbolicLlt::try_new(symbolic.as_ref(), Side::Lower)
            .map_err(|e| case_error(self.case, format!("{e:?}")))?;
        self.cost.symbolic_s += t.elapsed().as_secs_f64();
        self.cost.symbolic_analyses += 1;
        self.pattern = Some(Pattern {
            contact_pairs,
            symbolic,
            argsort,
            llt,
        });
        Ok(())
    }

    /// `K + ρ Σ_{c∈S} a_c a_cᵀ` factorised.
    fn factorise(
        &mut self,
        a: &[Vec<(usize, f64)>],
        rho: f64,
        active: &[bool],
    ) -> Result<Llt<usize, f64>, VerifyError> {
        let p = self
            .pattern
            .as_ref()
            .ok_or_else(|| case_error(self.case, "no sparsity pattern analysed"))?;
        let t = Instant::now();
        let mut values = self.k.values.clone();
        for (ac, &on) in a.iter().zip(active) {
            for &(r, x) in ac {
                for &(s, y) in ac {
                    if r >= s {
                        values.push(if on { rho * x * y } else { 0.0 });
                    }
                }
            }
        }
        let m = SparseColMat::new_from_argsort(p.symbolic.clone(), &p.argsort, &values)
            .map_err(|e| case_error(self.case, format!("{e:?}")))?;
        let llt =
            Llt::try_new_with_symbolic(p.llt.clone(), m.as_ref(), Side::Lower).map_err(|e| {
                case_error(
                    self.case,
                    format!("the contact system does not factorise: {e:?}"),
                )
            })?;
        self.cost.factorise_s += t.elapsed().as_secs_f64();
        self.cost.factorisations += 1;
        Ok(llt)
    }

    /// The contact forces `F_c` \[N/m\] of the cells with constraint vectors `a` and overlaps
    /// `delta` \[m\] (module docs).
    fn contact(&mut self, a: &[Vec<(usize, f64)>], delta: &[f64]) -> Result<Vec<f64>, VerifyError> {
        self.cost.contact_solves += 1;
        self.analyse(a)?;
        let a_max = a
            .iter()
            .map(|ac| ac.iter().map(|(_, x)| x * x).sum::<f64>())
            .fold(0.0, f64::max);
        let rho = PENALTY_FACTOR * self.k.diagonal_max / a_max;
        let mut lambda = self.warm.lambda.clone();
        let mut active = self.warm.active.clone();
        let mut llt: Option<Llt<usize, f64>> = None;
        for _ in 0..MAX_CONTACT_ITERATIONS {
            let mut u = Mat::<f64>::zeros(self.k.n, 1);
            if active.iter().any(|&on| on) {
                if llt.is_none() {
                    llt = Some(self.factorise(a, rho, &active)?);
                }
                for ((ac, &on), (l, d)) in a.iter().zip(&active).zip(lambda.iter().zip(delta)) {
                    if on {
                        for &(r, x) in ac {
                            u[(r, 0)] += x * (l + rho * d);
                        }
                    }
                }
                if let Some(f) = &llt {
                    f.solve_in_place(u.as_mut());
                }
                self.cost.back_solves += 1;
            }
            let trial: Vec<f64> = a
                .iter()
                .zip(lambda.iter().zip(delta))
                .map(|(ac, (l, d))| {
                    l + rho * (d - ac.iter().map(|&(r, x)| x * u[(r, 0)]).sum::<f64>())
                })
                .collect();
            let next: Vec<bool> = trial.iter().map(|&t| t > 0.0).collect();
            let force: Vec<f64> = trial.iter().map(|&t| t.max(0.0)).collect();
            if next != active {
                // a Newton step of the contact iteration: a new matrix
                active = next;
                llt = None;
                continue;
            }
            let f_max = force.iter().cloned().fold(0.0, f64::max);
            let moved = force
                .iter()
                .zip(&lambda)
                .map(|(f, l)| (f - l).abs())
                .fold(0.0, f64::max);
            lambda = force;
            if moved <= CONTACT_TOLERANCE * f_max {
                self.warm = Warm {
                    lambda: lambda.clone(),
                    active,
                };
                return Ok(lambda);
            }
        }
        Err(case_error(
            self.case,
            format!("the contact iteration did not settle in {MAX_CONTACT_ITERATIONS} iterations"),
        ))
    }
}

/// The cells' constraint vectors `a_c` over the in-plane dofs (module docs), sorted by dof.
fn constraint_vectors(
    section: &TissueSection,
    k: &PlaneStiffness,
    chosen: &[usize],
    directions: &[[f64; 2]],
    weights: &[Vec<(usize, f64)>],
) -> Vec<Vec<(usize, f64)>> {
    let loads: Vec<Vec<(usize, f64)>> = chosen
        .iter()
        .zip(directions)
        .map(|(&j, &d)| {
            section
                .hat_load_along(j, Some(d))
                .iter()
                .enumerate()
                .filter(|(_, x)| **x != 0.0)
                .filter_map(|(i, &x)| k.plane[i].map(|p| (p, x)))
                .collect()
        })
        .collect();
    weights
        .iter()
        .map(|row| {
            let mut v: Vec<(usize, f64)> = row
                .iter()
                .flat_map(|&(i, t)| loads[i].iter().map(move |&(p, x)| (p, t * x)))
                .collect();
            v.sort_by_key(|e| e.0);
            let mut merged: Vec<(usize, f64)> = Vec::with_capacity(v.len());
            for (p, x) in v {
                match merged.last_mut() {
                    Some(last) if last.0 == p => last.1 += x,
                    _ => merged.push((p, x)),
                }
            }
            merged
        })
        .collect()
}

/// Solve `case` with the full finite-element model and a direct contact solve at `fidelity`'s
/// mesh and cells (module docs): the answer and its cost.
pub fn solve_tissue_case_direct(
    case: &TissueFeCase,
    fidelity: Fidelity,
) -> Result<(TissueAnswer, DirectCost), VerifyError> {
    let start = Instant::now();
    let g = &case.geometry_mm;
    let (section, hats, chosen) = case_section(case, &tissue_mesh(fidelity))?;
    let k = plane_stiffness(case, &section)?;
    let prepare_s = start.elapsed().as_secs_f64();
    let cells = cuff_cells(g, fidelity);
    let n_cells = cells.angles.len();
    let span = (
        hats.angles_rad[chosen[0]],
        hats.angles_rad[chosen[chosen.len() - 1]],
    );
    let phi = g.phi_deg.to_radians();
    let axial: Vec<f64> = cells.angles.iter().map(|a| (a - phi).cos()).collect();
    // the cells' weights on the hats depend on the hats used alone, not on any compliance
    let hats_used = SkinCompliance {
        hats: chosen.clone(),
        wavenumbers_per_m: Vec::new(),
        matrices: Vec::new(),
    };
    let mut direct = Direct {
        case,
        k: &k,
        pattern: None,
        warm: Warm {
            lambda: vec![0.0; n_cells],
            active: vec![false; n_cells],
        },
        cost: DirectCost {
            dofs: k.n,
            ..DirectCost::default()
        },
    };
    let mut force_at = |u: f64| -> Result<(f64, Vec<f64>, Vec<f64>), VerifyError> {
        let (skin_cells, overlap, skin_len) = skin_cells_at(g, &cells, u, span);
        let weights = hats_used.transfer(&hats, &skin_cells)?;
        let dirs = aimed_directions(g, &section, &hats, &chosen, u);
        let a = constraint_vectors(&section, &k, &chosen, &dirs, &weights);
        let forces = direct.contact(&a, &overlap)?;
        let f = forces.iter().zip(&axial).map(|(f, c)| f * c).sum();
        let p = forces.iter().map(|f| f / cells.width_m).collect();
        Ok((f, p, skin_len))
    };
    let (u, f) = force_control(case, &mut |u| force_at(u).map(|r| r.0))?;
    let (_, p, skin_len) = force_at(u)?;
    let a = answer(
        case,
        &cells,
        (u, f),
        (&p, &skin_len),
        section.mesh().nodes.len(),
    );
    let mut cost = direct.cost;
    cost.prepare_s = prepare_s;
    cost.solve_s = start.elapsed().as_secs_f64() - prepare_s;
    Ok((a, cost))
}
