//! The soft-tissue rung in plane strain: one row of cells round a cuff's arc, forces per unit
//! length along the axis, `G = G(k = 0)` (module docs of [`super`]). Used to check the rung
//! against plane-strain finite-element references.

use super::super::elastic::influence::ComplianceOperator;
use super::super::elastic::projected_cg::{self, Control, PcgSettings};
use crate::FoundationError;
use crate::SolveStatus;
use cuff_tissue::CellCompliance;

/// `u = p/k_f + G (w ⊙ p)` on one row of cells of widths `w`.
struct PlaneStrainOperator<'a> {
    g: &'a [f64],
    widths: &'a [f64],
    foam_compliance: f64,
}

impl ComplianceOperator for PlaneStrainOperator<'_> {
    fn len(&self) -> usize {
        self.widths.len()
    }

    fn apply(&mut self, p: &[f64], u: &mut [f64]) {
        let n = self.widths.len();
        for (i, ui) in u.iter_mut().enumerate().take(n) {
            let row = &self.g[i * n..(i + 1) * n];
            *ui = self.foam_compliance * p[i]
                + row
                    .iter()
                    .zip(self.widths)
                    .zip(p)
                    .map(|((g, w), p)| g * w * p)
                    .sum::<f64>();
        }
    }

    fn diagonal(&self, i: usize) -> f64 {
        let n = self.widths.len();
        self.foam_compliance + self.g[i * n + i] * self.widths[i]
    }
}

/// A plane-strain contact solved: pressures \[Pa\] and how the solve ended.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneStrainContact {
    /// Pressure per cell \[Pa\].
    pub pressures_pa: Vec<f64>,
    /// How the projected CG ended.
    pub status: SolveStatus,
    /// Its iterations.
    pub iterations: usize,
    /// Its complementarity residual relative to the largest overlap.
    pub residual: f64,
}

/// The contact of the cells (widths `widths_m` along the arc \[m\]) with overlap `overlap_m`
/// \[m\] on tissue `tissue` (its `k = 0` matrix, one cell per width) behind foam of modulus
/// `k_f` \[Pa/m\] (`∞`: a rigid cuff), to relative tolerance `tolerance` within
/// `max_iterations`.
pub fn solve(
    tissue: &CellCompliance,
    widths_m: &[f64],
    foam_modulus_pa_per_m: f64,
    overlap_m: &[f64],
    (tolerance, max_iterations): (f64, usize),
) -> Result<PlaneStrainContact, FoundationError> {
    let n = widths_m.len();
    if tissue.n != n || overlap_m.len() != n {
        return Err(FoundationError::InvalidField {
            field: "cells".into(),
            value: overlap_m.len() as f64,
            valid: format!("one overlap and one width per tissue cell ({})", tissue.n),
        });
    }
    let mut g = vec![0.0; n * n];
    tissue.at(0.0, &mut g);
    let mut op = PlaneStrainOperator {
        g: &g,
        widths: widths_m,
        foam_compliance: 1.0 / foam_modulus_pa_per_m,
    };
    let d_max = overlap_m.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if d_max <= 0.0 {
        return Ok(PlaneStrainContact {
            pressures_pa: vec![0.0; n],
            status: SolveStatus::NoContact,
            iterations: 0,
            residual: 0.0,
        });
    }
    let profile: Vec<f64> = overlap_m.iter().map(|d| d_max - d).collect();
    let sol = projected_cg::solve(
        &mut op,
        widths_m,
        &profile,
        Control::Depth { approach_m: d_max },
        PcgSettings {
            tolerance,
            max_iterations,
        },
    );
    Ok(PlaneStrainContact {
        pressures_pa: sol.pressure,
        status: sol.status,
        iterations: sol.iterations,
        residual: sol.residual,
    })
}
