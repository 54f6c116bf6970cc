//! The population file as written (millimetres, standard deviations), before any check.
//! [`super::validate()`] turns it into a [`crate::Population`].

use crate::model::Statistic;
use serde::{Deserialize, Serialize};

/// A population as written: `Population(name, seed, limbs, model, statistic, min_fitted)`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Population")]
pub struct PopulationFile {
    /// Its name in reports (default: the file's name).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Seed of every draw: the same seed gives the same limbs.
    pub seed: u64,
    /// How many limbs (`1..=MAX_LIMBS`).
    pub limbs: usize,
    /// How a limb is drawn.
    pub model: ModelFile,
    /// The statistic a robust optimisation minimises over the fitted limbs (default `P95`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub statistic: Option<Statistic>,
    /// Least share of the limbs a robust design must fit and hold (default 0.9).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_fitted: Option<f64>,
    /// Limbs a robust optimisation evaluates each design on: the first this many (default all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robust_limbs: Option<usize>,
}

/// How a limb is drawn.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub enum ModelFile {
    /// The design's own analytic limb, scaled section by section to girths drawn from a
    /// multivariate normal per group, with an ellipticity.
    Anthropometric {
        /// Groups (e.g. female and male) with their shares of the population.
        groups: Vec<GroupFile>,
        /// The ratio of each section's anterior–posterior to its medial–lateral semi-axis, times
        /// the design's (default: 1, sd 0).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ellipticity: Option<NormalFile>,
        /// Scores beyond this many SD are drawn again (default 2.5).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        truncate_sd: Option<f64>,
    },
    /// A statistical shape model in vertex correspondence: the mean mesh plus mode scores ×
    /// mode offsets, scaled to a tibia length.
    ShapeModel {
        /// The mean mesh (binary STL, in fractions of the tibia length), relative to the file.
        mean: String,
        /// The modes, each by its meshes at ± `at_sd` standard deviations.
        modes: Vec<ModeFile>,
        /// Scores beyond this many SD are drawn again (default 2.5).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        truncate_sd: Option<f64>,
        /// The tibia length, drawn uniformly in `(from, to)`.
        tibia_length_mm: (f64, f64),
        /// The tibia length the design's positions (crop, cuffs) are written for: a limb's
        /// positions scale by its tibia length over this one (default 380.8, OpenLimbTT's mean).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        design_tibia_mm: Option<f64>,
        /// The segment axis through two points of the normalised mesh × the design tibia
        /// (mm): the design's positions count from the first; each limb's axis is these points
        /// scaled by its tibia length (so positions keep their distance from the knee).
        axis_mm: ((f64, f64, f64), (f64, f64, f64)),
        /// The part of the skin that is the segment, `(from, to)` mm along that axis from its
        /// first point at the design tibia (scaled with each limb, clipped to its skin);
        /// default the design's crop.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        crop_mm: Option<(f64, f64)>,
    },
}

/// A group of the population.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Group")]
pub struct GroupFile {
    /// Its name (`"female"`).
    pub name: String,
    /// Its share of the population, > 0 (shares are normalised to sum to 1).
    pub share: f64,
    /// Girths at stations along the segment.
    pub girths: Vec<GirthFile>,
    /// Correlation matrix of the girths (row by row), symmetric positive definite with a unit
    /// diagonal; default the identity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation: Option<Vec<Vec<f64>>>,
}

/// A girth at a station: normal with this mean and standard deviation.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Girth")]
pub struct GirthFile {
    /// Position along the segment (as the design's sections).
    pub axial_mm: f64,
    /// Mean circumference.
    pub mean_mm: f64,
    /// Its standard deviation.
    pub sd_mm: f64,
}

/// A normal distribution.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Normal")]
pub struct NormalFile {
    /// Mean.
    pub mean: f64,
    /// Standard deviation, ≥ 0.
    pub sd: f64,
}

/// A shape mode by its meshes at ± `at_sd` standard deviations.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Mode")]
pub struct ModeFile {
    /// Its name in reports (`"mode 1"`).
    pub name: String,
    /// The mesh at `+at_sd`.
    pub plus: String,
    /// The mesh at `−at_sd`.
    pub minus: String,
    /// The score of those meshes, in SD.
    pub at_sd: f64,
}
