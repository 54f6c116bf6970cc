//! A viscoelastic Winkler bed: every cell a stack of standard-linear-solid layers in series,
//! stepped in time by backward Euler. Its per-cell law at a step is the Winkler spring shifted
//! by the cell's unrecovered compression, so the contact evaluation stays explicit.
//!
//! # Equations
//! Layer `l` (thickness `h`, constrained modulus `M`, Maxwell modulus `G = ratio · M`, relaxation
//! time `τ`) at compressive strain `ε` with dashpot strain `ε_v`:
//!
//! ```text
//! σ = M ε + G (ε − ε_v),        τ ε̇_v = ε − ε_v                     (Zener)
//! ε_v⁺ = (ε_v + (Δt/τ) ε⁺) / (1 + Δt/τ)                              (backward Euler)
//! σ⁺ = K ε⁺ − c,   K = M + Ĝ,   Ĝ = G / (1 + Δt/τ),   c = Ĝ ε_v        (the step's affine law)
//! ```
//!
//! In series every layer carries the same `σ` and the compressions add, `δ = Σ h ε`, so the
//! cell's pressure at the step is
//!
//! ```text
//! p(δ) = k̂ ⟨δ − δ_f⟩₊,    k̂ = 1 / Σ h/K,    δ_f = Σ h c / K
//! ```
//!
//! `δ_f` is the compression the foam has not yet recovered: a limb that retreats faster than the
//! dashpots let the foam spring back leaves the foam (`p = 0`, each layer then relaxes at `σ = 0`).
//! Without viscous layers `k̂ = 1/Σ h/M` and `δ_f = 0`: the linear Winkler law exactly.
//!
//! Energies per unit area: stored `Σ h (½ M ε² + ½ G (ε − ε_v)²)`; dissipated over a step
//! `Σ h ½ (q + q⁺)(ε_v⁺ − ε_v)` with `q = G (ε − ε_v)` the Maxwell stress: the trapezoidal
//! rule of `∫ q dε_v = ∫ η ε̇_v² dt`, which with the trapezoidal work `Σ h ½ (σ + σ⁺)(ε⁺ − ε)`
//! closes the layer's energy balance exactly (`q` is linear in the strains).
//!
//! Only linear layers: a nonlinear law's viscous branch is not modelled (refused by the scene).

use super::cell_contact::CellLaw;
use crate::material::{Layer, Viscosity};

/// One layer of a viscous stack: its elastic layer and, if it has one, its Maxwell branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscousLayer {
    /// The layer (its constrained modulus is the long-time spring).
    pub layer: Layer,
    /// Its viscous branch.
    pub viscosity: Option<Viscosity>,
}

impl ViscousLayer {
    /// `(M, G, τ)`; `G = 0` without a branch (then `τ` is unused and 1).
    fn moduli(&self) -> (f64, f64, f64) {
        let m = self.layer.constrained_modulus_pa();
        match self.viscosity {
            Some(v) => (m, v.modulus_ratio * m, v.relaxation_s),
            None => (m, 0.0, 1.0),
        }
    }
}

/// The per-cell state of a viscous bed over a cuff's grid (layer-major per cell).
#[derive(Debug, Clone, PartialEq)]
pub struct ViscousBed {
    layers: Vec<ViscousLayer>,
    n_cells: usize,
    /// Strain `ε` per cell and layer at the last committed step.
    strain: Vec<f64>,
    /// Dashpot strain `ε_v` per cell and layer at the last committed step.
    dashpot: Vec<f64>,
    /// Time step of the step being solved (s).
    dt_s: f64,
    /// The step's `k̂` (Pa/m).
    k_hat: f64,
    /// The step's unrecovered compression `δ_f` per cell (m).
    free_m: Vec<f64>,
}

impl ViscousBed {
    /// A relaxed bed (every dashpot at its spring's strain) holding `pressures_pa` per cell:
    /// each layer at `ε = p / M`, as the static (long-time) solve left it.
    pub fn relaxed(layers: &[ViscousLayer], pressures_pa: &[f64]) -> Self {
        let nl = layers.len();
        let mut strain = vec![0.0; pressures_pa.len() * nl];
        for (i, &p) in pressures_pa.iter().enumerate() {
            for (l, vl) in layers.iter().enumerate() {
                strain[i * nl + l] = p.max(0.0) / vl.moduli().0;
            }
        }
        let mut bed = ViscousBed {
            layers: layers.to_vec(),
            n_cells: pressures_pa.len(),
            dashpot: strain.clone(),
            strain,
            dt_s: 0.0,
            k_hat: 0.0,
            free_m: vec![0.0; pressures_pa.len()],
        };
        bed.begin_step(0.0);
        bed
    }

    /// Prepare the law of a step of `dt_s` (≥ 0) from the committed state.
    pub fn begin_step(&mut self, dt_s: f64) {
        self.dt_s = dt_s;
        let nl = self.layers.len();
        let coeffs: Vec<(f64, f64)> = self.layers.iter().map(|l| step_coeffs(l, dt_s)).collect();
        self.k_hat = 1.0
            / self
                .layers
                .iter()
                .zip(&coeffs)
                .map(|(l, &(k, _))| l.layer.thickness_m / k)
                .sum::<f64>();
        for i in 0..self.n_cells {
            self.free_m[i] = self
                .layers
                .iter()
                .zip(&coeffs)
                .enumerate()
                .map(|(l, (vl, &(k, g_hat)))| {
                    vl.layer.thickness_m * g_hat * self.dashpot[i * nl + l] / k
                })
                .sum();
        }
    }

    /// Advance the state to the end of the step, the cells carrying `pressures_pa` (their
    /// contact pressures at the step's solution); returns the energy the dashpots dissipated
    /// over the step (J), with `areas_m2` per cell.
    pub fn commit(&mut self, pressures_pa: &[f64], areas_m2: &[f64]) -> f64 {
        let nl = self.layers.len();
        let mut dissipated = 0.0;
        for (i, (&p, &a)) in pressures_pa.iter().zip(areas_m2).enumerate() {
            for (l, vl) in self.layers.iter().enumerate() {
                let (_, g, tau) = vl.moduli();
                let (k, g_hat) = step_coeffs(vl, self.dt_s);
                let j = i * nl + l;
                let eps = (p.max(0.0) + g_hat * self.dashpot[j]) / k;
                let r = self.dt_s / tau;
                let eps_v = (self.dashpot[j] + r * eps) / (1.0 + r);
                if g > 0.0 {
                    let q0 = g * (self.strain[j] - self.dashpot[j]);
                    let q1 = g * (eps - eps_v);
                    dissipated +=
                        a * vl.layer.thickness_m * 0.5 * (q0 + q1) * (eps_v - self.dashpot[j]);
                }
                self.strain[j] = eps;
                self.dashpot[j] = eps_v;
            }
        }
        dissipated
    }

    /// Elastic energy stored in the springs and Maxwell branches at the committed state (J).
    pub fn stored_energy(&self, areas_m2: &[f64]) -> f64 {
        let nl = self.layers.len();
        let mut e = 0.0;
        for (i, &a) in areas_m2.iter().enumerate() {
            for (l, vl) in self.layers.iter().enumerate() {
                let (m, g, _) = vl.moduli();
                let j = i * nl + l;
                let (eps, ev) = (self.strain[j], self.dashpot[j]);
                e += a * vl.layer.thickness_m * 0.5 * (m * eps * eps + g * (eps - ev).powi(2));
            }
        }
        e
    }

    /// The step's stiffness `k̂` \[Pa/m\] (module docs).
    pub fn step_modulus_pa_per_m(&self) -> f64 {
        self.k_hat
    }

    /// The step's unrecovered compression `δ_f` per cell \[m\] (module docs).
    pub fn unrecovered_m(&self) -> &[f64] {
        &self.free_m
    }
}

/// A layer's step coefficients `(K, Ĝ)` for a step of `dt_s`.
fn step_coeffs(l: &ViscousLayer, dt_s: f64) -> (f64, f64) {
    let (m, g, tau) = l.moduli();
    let g_hat = g / (1.0 + dt_s / tau);
    (m + g_hat, g_hat)
}

impl CellLaw for ViscousBed {
    #[inline]
    fn eval_cell(&self, cell: usize, delta_m: f64) -> (f64, f64) {
        let d = delta_m - self.free_m[cell];
        if d > 0.0 {
            (self.k_hat * d, self.k_hat)
        } else {
            (0.0, 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Material;

    fn layer(e_kpa: f64, h_mm: f64, visc: Option<(f64, f64)>) -> ViscousLayer {
        ViscousLayer {
            layer: Layer::new(
                Material::new(e_kpa * 1e3, 0.2).expect("material"),
                h_mm * 1e-3,
            )
            .expect("layer"),
            viscosity: visc.map(|(r, t)| Viscosity::new(r, t).expect("viscosity")),
        }
    }

    /// One cell pressed by a sinusoidal overlap that lifts it off the foam half the time: the
    /// trapezoidal work `Σ ½ (p + p⁺)(δ⁺ − δ)` equals the change of stored energy plus the
    /// dissipation, to round-off while the cell stays in contact.
    #[test]
    fn a_pressed_cell_balances_its_energy() {
        let layers = [
            layer(300.0, 3.0, Some((1.0, 0.5))),
            layer(1000.0, 5.0, Some((0.5, 0.1))),
        ];
        let area = [1e-4];
        let mut bed = ViscousBed::relaxed(&layers, &[0.0]);
        let (dt, mut w, mut d) = (1e-3, 0.0, 0.0);
        let (mut p0, mut delta0) = (0.0, 0.0);
        let e0 = bed.stored_energy(&area);
        for n in 1..=3000 {
            let t = n as f64 * dt;
            let delta = 1e-3 * (1.0 + (t * 6.0).sin()) * 0.5 + 1e-4;
            bed.begin_step(dt);
            let (p, _) = bed.eval_cell(0, delta);
            w += 0.5 * (p0 + p) * (delta - delta0) * area[0];
            d += bed.commit(&[p], &area);
            (p0, delta0) = (p, delta);
        }
        let du = bed.stored_energy(&area) - e0;
        assert!(d > 0.0);
        assert!(
            (w - du - d).abs() < 1e-5 * w.abs().max(d),
            "W {w} ΔU {du} D {d}"
        );
    }
}
