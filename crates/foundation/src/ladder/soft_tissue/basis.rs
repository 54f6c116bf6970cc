//! [`NodeBasis`]: the piecewise-linear pressure basis of the soft-tissue rung along one
//! direction of a cuff's cell grid.
//!
//! # Equation
//!
//! `n` cells in a row carry `m` nodes (`2 ≤ m ≤ n`) spaced evenly in the cells' index,
//! `x_j = j (n − 1)/(m − 1)`; node `j`'s hat `ψ_j` is 1 at `x_j`, 0 at its neighbours, linear
//! between. A cell `i` takes the pressure
//!
//! ```text
//!     p_i = Σ_j ψ_j(i) x_j          (two nodes per cell, weights ≥ 0 summing to 1)
//! ```
//!
//! so nodal pressures `x ≥ 0` give cell pressures `p ≥ 0` that are continuous and linear
//! between nodes: the map cannot alternate from cell to cell, whatever the cells' size against
//! the tissue's mesh. `m = n` is the cell-level basis (`ψ_j(i) = δ_ij`).

/// Nodes and each cell's two weights along one direction (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct NodeBasis {
    /// Nodes `m`.
    pub nodes: usize,
    /// Per cell: `(node, weight)` for its lower and upper node.
    pub weights: Vec<[(usize, f64); 2]>,
}

impl NodeBasis {
    /// The basis on `cells ≥ 1` cells with a node every `spacing ≥ 1` cells or closer (the
    /// ends always nodes; one cell gets one node).
    pub fn new(cells: usize, spacing: usize) -> Self {
        if cells <= 1 {
            return Self {
                nodes: 1,
                weights: vec![[(0, 1.0), (0, 0.0)]; cells],
            };
        }
        let spacing = spacing.max(1);
        let nodes = (cells - 1).div_ceil(spacing) + 1;
        let step = (cells - 1) as f64 / (nodes - 1) as f64;
        let weights = (0..cells)
            .map(|i| {
                let x = i as f64 / step;
                let j = (x.floor() as usize).min(nodes - 2);
                let t = (x - j as f64).clamp(0.0, 1.0);
                [(j, 1.0 - t), (j + 1, t)]
            })
            .collect();
        Self { nodes, weights }
    }

    /// Cells.
    pub fn cells(&self) -> usize {
        self.weights.len()
    }

    /// `Σ_j ψ_j(i) x_j` for every cell `i` (used by the unit tests: a linear field is reproduced).
    #[cfg(test)]
    pub(crate) fn interpolate(&self, x: &[f64], out: &mut [f64]) {
        for (o, w) in out.iter_mut().zip(&self.weights) {
            *o = w[0].1 * x[w[0].0] + w[1].1 * x[w[1].0];
        }
    }

    /// The cell-by-node matrix `ψ_j(i)`, row-major `cells × nodes`.
    pub fn dense(&self) -> Vec<f64> {
        let m = self.nodes;
        let mut d = vec![0.0; self.cells() * m];
        for (i, w) in self.weights.iter().enumerate() {
            for &(j, v) in w {
                d[i * m + j] += v;
            }
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_a_partition_of_unity_and_reproduce_linear_fields() {
        for (cells, spacing) in [(1, 1), (2, 1), (9, 1), (9, 2), (10, 3), (97, 4), (48, 3)] {
            let b = NodeBasis::new(cells, spacing);
            assert!(b.nodes >= 1 && b.nodes <= cells);
            if cells > 1 {
                assert!(b.nodes >= 2);
                let step = (cells - 1) as f64 / (b.nodes - 1) as f64;
                assert!(
                    step <= spacing as f64 + 1e-12,
                    "{cells} {spacing}: step {step}"
                );
            }
            for w in &b.weights {
                assert!(w[0].1 >= 0.0 && w[1].1 >= 0.0);
                assert!((w[0].1 + w[1].1 - 1.0).abs() < 1e-12);
            }
            // a linear field in the cell index is reproduced exactly
            if cells > 1 {
                let step = (cells - 1) as f64 / (b.nodes - 1) as f64;
                let x: Vec<f64> = (0..b.nodes).map(|j| 2.0 + 0.5 * j as f64 * step).collect();
                let mut p = vec![0.0; cells];
                b.interpolate(&x, &mut p);
                for (i, v) in p.iter().enumerate() {
                    assert!((v - (2.0 + 0.5 * i as f64)).abs() < 1e-12, "cell {i}: {v}");
                }
            }
        }
    }

    #[test]
    fn spacing_one_is_the_identity() {
        let b = NodeBasis::new(7, 1);
        assert_eq!(b.nodes, 7);
        let d = b.dense();
        for i in 0..7 {
            for j in 0..7 {
                assert_eq!(d[i * 7 + j], if i == j { 1.0 } else { 0.0 });
            }
        }
    }
}
