//! [`TissueSection`]: the meshed cross-section with its material, the stiffness of each axial
//! wavenumber assembled and factorised (sparse Cholesky, `faer`), solved for nodal loads.
//!
//! # Equation
//!
//! For mode `k` (see [`crate::element`]) the free dofs (every node off the bones) satisfy
//! `K(k) u = f`, `K = Σ_e K_e` (SPD: the bonded rigid bones remove every rigid motion), `f` the
//! amplitudes of the nodal forces per unit length along the axis \[N/m\]; `u` \[m\] the
//! amplitudes of `(u_x, u_y, u_z)`. The symbolic factorisation (AMD ordering) is shared by every
//! `k`: the sparsity does not depend on it.

use crate::element::{self, DOFS, EDOFS};
use crate::error::{invalid, MeshProblem, OutlineProblem, TissueError};
use crate::material::Material;
use crate::mesh::{Mesh, MeshSettings};
use crate::outline::Outline;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Conj, Mat, Par, Side};
use std::sync::Arc;

/// The largest Poisson's ratio accepted: beyond it `κ/μ` exceeds 10³ and the penalty swamps
/// the deviatoric stiffness in double precision.
pub const MAX_POISSON: f64 = 0.499;

/// A meshed cross-section with its material (module docs).
#[derive(Debug, Clone)]
pub struct TissueSection {
    mesh: Mesh,
    material: Material,
    /// Free-dof index of `(node, component)`, `None` on the bones.
    dof: Vec<Option<usize>>,
    n_free: usize,
    /// The symbolic factorisation shared by every wavenumber (AMD, supernodal).
    symbolic: Option<Arc<SymbolicCholesky<usize>>>,
    /// `K(k) = K₀ + k K₁ + k² K₂` (the strains are linear in `k`): the three on one pattern,
    /// assembled once.
    parts: Option<Arc<[SparseColMat<usize, f64>; 3]>>,
}

/// `K(k)` factorised: the values of `L` on the section's symbolic structure.
pub struct Factorised {
    /// The axial wavenumber \[1/m\].
    pub wavenumber_per_m: f64,
    symbolic: Arc<SymbolicCholesky<usize>>,
    values: Vec<f64>,
}

/// The symbolic Cholesky of `k`'s pattern: AMD ordering, supernodal always (the section's
/// fill makes its dense blocks pay: 3–4× faster factorisations and multi-load solves than
/// the simplicial variant faer picks by default for a few thousand dofs).
fn symbolic_of(k: &SparseColMat<usize, f64>) -> Result<SymbolicCholesky<usize>, TissueError> {
    factorize_symbolic_cholesky(
        k.symbolic(),
        Side::Lower,
        SymmetricOrdering::Amd,
        CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        },
    )
    .map_err(|e| TissueError::Mesh(MeshProblem::Symbolic(e)))
}

fn check_material(m: &Material) -> Result<(), TissueError> {
    if !(m.youngs_modulus_pa.is_finite() && m.youngs_modulus_pa > 0.0) {
        return Err(invalid(
            "tissue.youngs_modulus",
            m.youngs_modulus_pa,
            "positive and finite [Pa]",
        ));
    }
    if !(m.poisson > -1.0 && m.poisson <= MAX_POISSON) {
        return Err(invalid("tissue.poisson", m.poisson, "in (−1, 0.499]"));
    }
    Ok(())
}

impl TissueSection {
    /// Mesh the tissue between `skin` and `bones` ([`Mesh::new`]) and prepare its stiffness.
    pub fn new(
        skin: &Outline,
        bones: &[Outline],
        material: Material,
        settings: &MeshSettings,
    ) -> Result<Self, TissueError> {
        check_material(&material)?;
        if bones.is_empty() {
            return Err(TissueError::Geometry(OutlineProblem::NoBone));
        }
        let mesh = Mesh::new(skin, bones, settings)?;
        Self::from_mesh(mesh, material)
    }

    /// A section on a given mesh (its `fixed` nodes held).
    pub fn from_mesh(mesh: Mesh, material: Material) -> Result<Self, TissueError> {
        check_material(&material)?;
        let mut dof = vec![None; mesh.nodes.len() * DOFS];
        let mut n_free = 0;
        for (n, &fixed) in mesh.fixed.iter().enumerate() {
            if !fixed {
                for c in 0..DOFS {
                    dof[n * DOFS + c] = Some(n_free);
                    n_free += 1;
                }
            }
        }
        if n_free == 0 {
            return Err(TissueError::Mesh(MeshProblem::AllFixed));
        }
        let mut section = Self {
            mesh,
            material,
            dof,
            n_free,
            symbolic: None,
            parts: None,
        };
        // K(±s) and K(0) give the three parts; s = 1/(the mesh's size) keeps k² K₂ of the
        // order of K₀, so the differences lose nothing to rounding
        let scale = 1.0 / section.mesh.span_m().max(1e-6);
        let (k0, kp, km) = (
            section.assemble_elements(0.0)?,
            section.assemble_elements(scale)?,
            section.assemble_elements(-scale)?,
        );
        section.symbolic = Some(Arc::new(symbolic_of(&k0)?));
        let same = |a: &SparseColMat<usize, f64>, b: &SparseColMat<usize, f64>| {
            a.symbolic().col_ptr() == b.symbolic().col_ptr()
                && a.symbolic().row_idx() == b.symbolic().row_idx()
        };
        if !(same(&k0, &kp) && same(&k0, &km)) {
            // (the triplets keep their zeros, so the patterns agree; if they did not, every
            // wavenumber is assembled element by element)
            return Ok(section);
        }
        let mut k1 = kp.clone();
        let mut k2 = kp.clone();
        for (((a, b), (p, m)), z) in k1
            .val_mut()
            .iter_mut()
            .zip(k2.val_mut().iter_mut())
            .zip(kp.val().iter().zip(km.val()))
            .zip(k0.val())
        {
            *a = 0.5 * (p - m) / scale;
            *b = (0.5 * (p + m) - z) / (scale * scale);
        }
        section.parts = Some(Arc::new([k0, k1, k2]));
        Ok(section)
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The material.
    pub fn material(&self) -> Material {
        self.material
    }

    /// Free dofs (3 per node off the bones).
    pub fn n_free(&self) -> usize {
        self.n_free
    }

    /// The free-dof index of `(node, component)`.
    pub fn dof(&self, node: usize, component: usize) -> Option<usize> {
        self.dof[node * DOFS + component]
    }

    /// `K(k)`, lower triangle, free dofs.
    /// `K(k)` from its parts (or element by element before they exist).
    fn assemble(&self, k: f64) -> Result<SparseColMat<usize, f64>, TissueError> {
        let Some(parts) = &self.parts else {
            return self.assemble_elements(k);
        };
        let mut m = parts[0].clone();
        for ((v, b), c) in m
            .val_mut()
            .iter_mut()
            .zip(parts[1].val())
            .zip(parts[2].val())
        {
            *v += k * b + k * k * c;
        }
        Ok(m)
    }

    /// `K(k)` summed over the elements.
    fn assemble_elements(&self, k: f64) -> Result<SparseColMat<usize, f64>, TissueError> {
        let (mu, kappa) = element::moduli(self.material.youngs_modulus_pa, self.material.poisson);
        let mut triplets = Vec::with_capacity(self.mesh.elements.len() * EDOFS * (EDOFS + 1) / 2);
        for e in &self.mesh.elements {
            let x = self.mesh.element_nodes(e);
            let ke = element::stiffness(&x, k, mu, kappa);
            let map: Vec<Option<usize>> = (0..EDOFS)
                .map(|d| self.dof[e[d / DOFS] * DOFS + d % DOFS])
                .collect();
            for p in 0..EDOFS {
                let Some(gp) = map[p] else { continue };
                for q in 0..EDOFS {
                    let Some(gq) = map[q] else { continue };
                    if gp >= gq {
                        triplets.push(Triplet::new(gp, gq, ke[p * EDOFS + q]));
                    }
                }
            }
        }
        SparseColMat::try_new_from_triplets(self.n_free, self.n_free, &triplets)
            .map_err(|e| TissueError::Mesh(MeshProblem::Assembly(e)))
    }

    /// `K(k)` assembled, lower triangle, over the free dofs ([`TissueSection::dof`]): for a
    /// caller that solves the full finite-element system itself (the direct contact solve the
    /// condensed rung is benchmarked against). `k ≥ 0` and finite.
    pub fn stiffness(&self, k: f64) -> Result<SparseColMat<usize, f64>, TissueError> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(invalid("wavenumber", k, "finite and ≥ 0 [1/m]"));
        }
        self.assemble(k)
    }

    /// `K(k)` assembled and factorised. `k ≥ 0` and finite.
    pub fn factorise(&self, k: f64) -> Result<Factorised, TissueError> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(invalid("wavenumber", k, "finite and ≥ 0 [1/m]"));
        }
        let m = self.assemble(k)?;
        let symbolic = match &self.symbolic {
            Some(s) => s.clone(),
            None => Arc::new(symbolic_of(&m)?),
        };
        let mut values = vec![0.0; symbolic.len_val()];
        let mut buf = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_llt(
                &mut values,
                m.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map_err(|e| TissueError::Factorisation {
                wavenumber_per_m: k,
                fault: e.into(),
            })?;
        Ok(Factorised {
            wavenumber_per_m: k,
            symbolic,
            values,
        })
    }

    /// Nodal load amplitudes `[f_x, f_y, f_z]` per node \[N/m\] as a free-dof vector (loads on
    /// the bones are taken by them).
    pub fn load_vector(&self, nodal: &[[f64; 3]]) -> Vec<f64> {
        let mut f = vec![0.0; self.n_free];
        for (n, v) in nodal.iter().enumerate() {
            for (c, vc) in v.iter().enumerate() {
                if let Some(d) = self.dof[n * DOFS + c] {
                    f[d] += vc;
                }
            }
        }
        f
    }

    /// Nodal displacement amplitudes `[a, b, c]` \[m\] from a free-dof solution (0 on bones).
    pub fn nodal(&self, u: &[f64]) -> Vec<[f64; 3]> {
        (0..self.mesh.nodes.len())
            .map(|n| {
                let mut v = [0.0; 3];
                for (c, x) in v.iter_mut().enumerate() {
                    if let Some(d) = self.dof[n * DOFS + c] {
                        *x = u[d];
                    }
                }
                v
            })
            .collect()
    }
}

impl Factorised {
    /// Solve `K u = f` in place for each column of `rhs` (free dofs × columns).
    pub fn solve_in_place(&self, rhs: &mut Mat<f64>) {
        let mut buf = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq),
        );
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut buf),
        );
    }

    /// `C = Bᵀ K⁻¹ B` for the sparse load columns `loads` (free dofs: `(dof, value)`), row-major
    /// `m × m`, symmetrised.
    ///
    /// With `K = Pᵀ L Lᵀ P` (`P` the fill-reducing ordering), `C = Yᵀ Y`, `Y = L⁻¹ P B`: the
    /// forward substitution alone. The loads sit on the skin, so most of the section's
    /// supernodes (deep tissue, skin outside the wrap) are reached by no load and skipped, and
    /// within a reached one only the range of load columns that reaches it is worked on (a
    /// row's nonzero columns lie in the range its own and its descendants' loads span; the
    /// rest of the block is exactly zero). The same numbers as `Bᵀ (K⁻¹ B)` up to rounding.
    pub fn condense(&self, loads: &[Vec<(usize, f64)>]) -> Vec<f64> {
        let SymbolicCholeskyRaw::Supernodal(sym) = self.symbolic.raw() else {
            return self.condense_by_solves(loads);
        };
        let (n, m) = (self.symbolic.nrows(), loads.len());
        let inv: Vec<usize> = match self.symbolic.perm() {
            Some(p) => p.arrays().1.iter().map(|&i| i).collect(),
            None => (0..n).collect(),
        };
        let mut y = Mat::<f64>::zeros(n, m);
        // per row, the load columns that can be nonzero there: [lo, hi)
        let mut span = vec![(usize::MAX, 0usize); n];
        for (j, b) in loads.iter().enumerate() {
            for &(r, v) in b {
                let i = inv[r];
                y[(i, j)] += v;
                span[i] = (span[i].0.min(j), span[i].1.max(j + 1));
            }
        }
        let l = SupernodalLltRef::new(sym, &self.values);
        let mut tmp = Mat::<f64>::zeros(0, 0);
        for s in 0..sym.n_supernodes() {
            let sn = l.supernode(s);
            let (start, size) = (sn.start(), sn.val().ncols());
            let (lo, hi) = span[start..start + size]
                .iter()
                .fold((usize::MAX, 0), |(a, b), &(c, d)| (a.min(c), b.max(d)));
            if lo >= hi {
                continue;
            }
            let (top, bot) = sn.val().split_at_row(size);
            let mut x = y.as_mut().subrows_mut(start, size).subcols_mut(lo, hi - lo);
            solve_lower_triangular_in_place(top, x.as_mut(), Par::Seq);
            let pattern = sn.pattern();
            tmp.resize_with(pattern.len(), hi - lo, |_, _| 0.0);
            matmul(tmp.as_mut(), Accum::Replace, bot, x.as_ref(), 1.0, Par::Seq);
            for (idx, &i) in pattern.iter().enumerate() {
                for c in 0..hi - lo {
                    y[(i, lo + c)] -= tmp[(idx, c)];
                }
                span[i] = (span[i].0.min(lo), span[i].1.max(hi));
            }
            span[start..start + size].fill((lo, hi));
        }
        let live: Vec<usize> = (0..n).filter(|&i| span[i].0 < span[i].1).collect();
        let z = Mat::from_fn(live.len(), m, |r, j| y[(live[r], j)]);
        let mut c = Mat::<f64>::zeros(m, m);
        matmul(
            c.as_mut(),
            Accum::Replace,
            z.transpose(),
            z.as_ref(),
            1.0,
            Par::Seq,
        );
        symmetrised(m, |i, j| c[(i, j)])
    }

    /// [`Factorised::condense`] by full solves `X = K⁻¹ B` and `C = Bᵀ X` (a simplicial
    /// factorisation: never chosen by [`TissueSection`], kept so the method is total).
    fn condense_by_solves(&self, loads: &[Vec<(usize, f64)>]) -> Vec<f64> {
        let (n, m) = (self.symbolic.nrows(), loads.len());
        let mut x = Mat::zeros(n, m);
        for (j, b) in loads.iter().enumerate() {
            for &(r, v) in b {
                x[(r, j)] += v;
            }
        }
        self.solve_in_place(&mut x);
        symmetrised(m, |i, j| loads[i].iter().map(|&(r, v)| v * x[(r, j)]).sum())
    }

    /// Solve `K u = f` for one load vector.
    pub fn solve(&self, f: &[f64]) -> Vec<f64> {
        let mut m = Mat::from_fn(f.len(), 1, |i, _| f[i]);
        self.solve_in_place(&mut m);
        (0..f.len()).map(|i| m[(i, 0)]).collect()
    }
}

/// The row-major `m × m` matrix of `f(i, j)`, symmetrised (its rounding: `C` is symmetric by
/// Betti).
fn symmetrised(m: usize, f: impl Fn(usize, usize) -> f64) -> Vec<f64> {
    let mut h = vec![0.0; m * m];
    for i in 0..m {
        for j in 0..=i {
            let s = if i == j {
                f(i, i)
            } else {
                0.5 * (f(i, j) + f(j, i))
            };
            h[i * m + j] = s;
            h[j * m + i] = s;
        }
    }
    h
}
