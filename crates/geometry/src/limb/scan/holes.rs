//! Finding and bridging the holes of a sampled height field (see `sample.rs`'s docs).

use crate::error::GeometryError;
use crate::math::Real;
use std::f64::consts::TAU;

/// A region of the height field with no skin, bridged by interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanHole {
    /// Lowest and highest sample heights in it (m, limb `z`).
    pub z_range_m: (Real, Real),
    /// First and last angle in it, counter-clockwise from anterior (rad, in `[0, 2π)`; the
    /// first may exceed the last when it wraps through anterior).
    pub theta_range_rad: (Real, Real),
    /// Its samples.
    pub samples: usize,
    /// The larger of its arc length at the mean radius and its axial extent (m), both counted
    /// to the neighbouring samples present (a single missing sample has the size of its cell).
    pub size_m: Real,
}

/// The sampled field before interpolation.
pub(crate) struct Sampled {
    /// `s[j * n_theta + i]` (m), holes filled.
    pub samples: Vec<Real>,
    /// The holes that were filled.
    pub holes: Vec<ScanHole>,
    /// The first and last row kept (see `sample::sample`'s `trim_ends`).
    pub kept: (usize, usize),
}

/// The raw samples on a grid of `n_theta` columns over the heights `rows_m`.
struct Raw<'a> {
    s: &'a [Option<Real>],
    n_theta: usize,
    rows_m: &'a [Real],
}

impl Raw<'_> {
    fn at(&self, i: usize, j: usize) -> Option<Real> {
        self.s[j * self.n_theta + i]
    }
    /// Nearest present sample from `(i, j)` stepping by `step` columns (periodic), within a turn.
    fn along_row(&self, i: usize, j: usize, forward: bool) -> Option<(usize, Real)> {
        let n = self.n_theta;
        (1..n).find_map(|k| {
            let ii = if forward {
                (i + k) % n
            } else {
                (i + n - k) % n
            };
            self.at(ii, j).map(|r| (k, r))
        })
    }
    /// Nearest present sample above or below `(i, j)` in its column.
    fn along_column(&self, i: usize, j: usize, up: bool) -> Option<(usize, Real)> {
        let m = self.rows_m.len();
        let steps: Box<dyn Iterator<Item = usize>> = if up {
            Box::new(j + 1..m)
        } else {
            Box::new((0..j).rev())
        };
        steps
            .map(|jj| (jj, self.at(i, jj)))
            .find_map(|(jj, r)| r.map(|r| (jj.abs_diff(j), r)))
    }
    /// The fill value of a missing sample: the mean of the row and column interpolations.
    fn fill_value(&self, i: usize, j: usize, fallback: Real) -> Real {
        let lerp = |a: Option<(usize, Real)>, b: Option<(usize, Real)>| match (a, b) {
            (Some((ka, ra)), Some((kb, rb))) => {
                Some(ra + (rb - ra) * ka as Real / (ka + kb) as Real)
            }
            (Some((_, r)), None) | (None, Some((_, r))) => Some(r),
            (None, None) => None,
        };
        let row = lerp(self.along_row(i, j, false), self.along_row(i, j, true));
        let col = lerp(
            self.along_column(i, j, false),
            self.along_column(i, j, true),
        );
        match (row, col) {
            (Some(a), Some(b)) => 0.5 * (a + b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => fallback,
        }
    }
}

/// The 4-connected regions of missing samples (periodic in `θ`), each as its sample indices in
/// increasing order; regions ordered by their first sample.
fn regions(raw: &Raw<'_>) -> Vec<Vec<usize>> {
    let (n, m) = (raw.n_theta, raw.rows_m.len());
    let mut seen = vec![false; n * m];
    let mut out = Vec::new();
    for start in 0..n * m {
        if seen[start] || raw.s[start].is_some() {
            continue;
        }
        seen[start] = true;
        let mut region = vec![start];
        let mut k = 0;
        while k < region.len() {
            let (i, j) = (region[k] % n, region[k] / n);
            let mut near = vec![j * n + (i + 1) % n, j * n + (i + n - 1) % n];
            if j > 0 {
                near.push((j - 1) * n + i);
            }
            if j + 1 < m {
                near.push((j + 1) * n + i);
            }
            for q in near {
                if !seen[q] && raw.s[q].is_none() {
                    seen[q] = true;
                    region.push(q);
                }
            }
            k += 1;
        }
        region.sort_unstable();
        out.push(region);
    }
    out
}

/// The span of a set of columns round the circle, as `(first, count)`: the complement of the
/// largest run of absent columns.
fn column_span(cols: &[bool]) -> (usize, usize) {
    let n = cols.len();
    let (mut best_gap, mut best_end) = (0, 0);
    let (mut run, mut k) = (0, 0);
    // two turns, so a gap through column 0 is counted whole
    while k < 2 * n {
        if cols[k % n] {
            run = 0;
        } else {
            run += 1;
            if run > best_gap && run <= n {
                best_gap = run;
                best_end = k % n;
            }
        }
        k += 1;
    }
    ((best_end + 1) % n, n - best_gap)
}

fn describe(raw: &Raw<'_>, region: &[usize], mean_r: Real) -> ScanHole {
    let (n, dz) = (raw.n_theta, row_step(raw.rows_m));
    let mut cols = vec![false; n];
    let (mut j_lo, mut j_hi) = (usize::MAX, 0);
    for &q in region {
        cols[q % n] = true;
        j_lo = j_lo.min(q / n);
        j_hi = j_hi.max(q / n);
    }
    let (first, count) = column_span(&cols);
    let d_theta = TAU / n as Real;
    let arc_m = (count + 1) as Real * d_theta * mean_r;
    let axial_m = (j_hi - j_lo + 2) as Real * dz;
    ScanHole {
        z_range_m: (raw.rows_m[j_lo], raw.rows_m[j_hi]),
        theta_range_rad: (
            first as Real * d_theta,
            ((first + count - 1) % n) as Real * d_theta,
        ),
        samples: region.len(),
        size_m: arc_m.max(axial_m),
    }
}

fn row_step(rows_m: &[Real]) -> Real {
    match rows_m {
        [a, b, ..] => b - a,
        _ => 0.0,
    }
}

/// Fill the missing samples of `raw` and report its holes. A field with no sample at all is
/// [`GeometryError::SkinDegenerate`].
pub(crate) fn fill(
    raw: Vec<Option<Real>>,
    n_theta: usize,
    rows_m: &[Real],
) -> Result<Sampled, GeometryError> {
    let present: Vec<Real> = raw.iter().flatten().copied().collect();
    if present.is_empty() {
        return Err(GeometryError::SkinDegenerate {
            why: "no ray from the axis meets the skin within the crop",
        });
    }
    let mean_r = present.iter().sum::<Real>() / present.len() as Real;
    let grid = Raw {
        s: &raw,
        n_theta,
        rows_m,
    };
    let regions = regions(&grid);
    let mut samples: Vec<Real> = raw.iter().map(|r| r.unwrap_or(0.0)).collect();
    let mut holes = Vec::with_capacity(regions.len());
    for region in &regions {
        for &q in region {
            samples[q] = grid.fill_value(q % n_theta, q / n_theta, mean_r);
        }
        holes.push(describe(&grid, region, mean_r));
    }
    Ok(Sampled {
        samples,
        holes,
        kept: (0, rows_m.len().saturating_sub(1)),
    })
}
