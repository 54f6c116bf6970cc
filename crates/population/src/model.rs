//! The validated population: how its limbs are drawn, and the statistic a robust design
//! minimises. SI throughout (metres).

use crate::shape_model::ShapeModel;

/// A validated population (built by [`crate::config::validate()`]).
#[derive(Debug, Clone)]
pub struct Population {
    /// Its name in reports.
    pub name: String,
    /// The file it was read from, as named.
    pub file: String,
    /// Seed of every draw.
    pub seed: u64,
    /// How many limbs.
    pub limbs: usize,
    /// How a limb is drawn.
    pub model: Model,
    /// The statistic a robust optimisation minimises.
    pub statistic: Statistic,
    /// Least share of the limbs a robust design must fit and hold.
    pub min_fitted: f64,
    /// Limbs a robust optimisation evaluates each design on (the first ones).
    pub robust_limbs: usize,
    /// Hash of its file and data files: a robust search's checkpoint resumes only on the same.
    pub fingerprint: String,
}

impl Population {
    /// How its limbs are drawn, in a line.
    pub fn describe(&self) -> String {
        match &self.model {
            Model::Anthropometric(a) => format!(
                "Anthropometric: the design's limb scaled to girths at {} stations, {} groups ({}), \
                 ellipticity {} ± {}, scores within ±{} SD",
                a.groups[0].axial_m.len(),
                a.groups.len(),
                a.groups.iter().map(|g| format!("{} {:.3}", g.name, g.share)).collect::<Vec<_>>().join(", "),
                a.ellipticity.0,
                a.ellipticity.1,
                a.truncate_sd
            ),
            Model::ShapeModel(s) => format!(
                "ShapeModel: {} modes ({}), scores within ±{} SD, tibia {}-{} mm",
                s.names.len(),
                s.names.join(", "),
                s.truncate_sd,
                s.tibia_m.0 * 1e3,
                s.tibia_m.1 * 1e3
            ),
        }
    }
}

/// How a limb is drawn.
#[derive(Debug, Clone)]
pub enum Model {
    /// The design's analytic limb scaled to drawn girths.
    Anthropometric(Anthropometric),
    /// A shape model's mean plus drawn mode scores, scaled to a drawn tibia length.
    ShapeModel(ShapeLimbs),
}

/// Girths drawn per group from a multivariate normal.
#[derive(Debug, Clone)]
pub struct Anthropometric {
    /// The groups, shares summing to 1, all with the same stations.
    pub groups: Vec<Group>,
    /// Ellipticity `(mean, sd)`: the AP/ML semi-axis ratio relative to the design's.
    pub ellipticity: (f64, f64),
    /// Standard-normal scores are drawn within `±truncate_sd`.
    pub truncate_sd: f64,
}

/// One group's girth distribution.
#[derive(Debug, Clone)]
pub struct Group {
    /// Its name.
    pub name: String,
    /// Its share of the population (the shares sum to 1).
    pub share: f64,
    /// Stations along the segment (m), increasing.
    pub axial_m: Vec<f64>,
    /// Mean girth at each station (m).
    pub mean_m: Vec<f64>,
    /// Its standard deviation (m).
    pub sd_m: Vec<f64>,
    /// Lower Cholesky factor of the girths' correlation matrix.
    pub chol: Vec<Vec<f64>>,
}

/// A shape model's population.
#[derive(Debug, Clone)]
pub struct ShapeLimbs {
    /// The modes' names.
    pub names: Vec<String>,
    /// The mean and the modes.
    pub shape: ShapeModel,
    /// Scores are drawn within `±truncate_sd`.
    pub truncate_sd: f64,
    /// The tibia length's range (m), drawn uniformly.
    pub tibia_m: (f64, f64),
    /// The tibia length the design's positions are written for (m).
    pub design_tibia_m: f64,
    /// The segment axis's two points at the design tibia (m), distal first.
    pub axis_m: ([f64; 3], [f64; 3]),
    /// The crop at the design tibia along that axis (m), if it replaces the design's.
    pub crop_m: Option<(f64, f64)>,
}

/// A statistic over the fitted limbs' figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Statistic {
    /// The 95th percentile.
    P95,
    /// The largest value.
    Max,
    /// The mean.
    Mean,
}

impl Statistic {
    /// Its value over `values` (`None` when empty); see [`percentile`].
    pub fn of(self, values: &[f64]) -> Option<f64> {
        match self {
            Statistic::P95 => percentile(values, 0.95),
            Statistic::Max => percentile(values, 1.0),
            Statistic::Mean => {
                (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
            }
        }
    }

    /// Its name in reports.
    pub fn word(self) -> &'static str {
        match self {
            Statistic::P95 => "P95",
            Statistic::Max => "max",
            Statistic::Mean => "mean",
        }
    }
}

/// The `p`-quantile of `values` in the populations' convention (NumPy's linear, as the ANSUR
/// tables): [`cuff_foundation::stats::quantile`], the workspace's one statistics module.
pub use cuff_foundation::stats::quantile as percentile;
