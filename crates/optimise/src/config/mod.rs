//! Design-space files: the RON types as written, how they parse, and (in [`validate`]) how they
//! become a [`DesignSpace`](crate::DesignSpace).
//!
//! A design space names a base scene (a path relative to the space file) and lists the
//! parameters to vary:
//!
//! ```ron
//! DesignSpace(
//!     base: "h3-shank.ron",
//!     fidelity: Fast,                  // optional: resolution of the search's evaluations
//!     ramp_steps: 3,                   // optional: tension ramp steps of the search's evaluations
//!     parameters: [
//!         ConformityOffset(cuff: "distal", lower_mm: 0.0, upper_mm: 20.0),
//!         WrapAngle(cuff: "distal", lower_deg: 100.0, upper_deg: 200.0),
//!         Width(cuff: "distal", lower_mm: 30.0, upper_mm: 70.0),
//!         FoamThickness(cuff: "distal", layer: 0, lower_mm: 3.0, upper_mm: 12.0),
//!         FoamMaterial(cuff: "distal", layer: 0, choices: ["EVA", "Pelite", "PU_foam"]),
//!         StrapTension(cuff: "distal", lower_n: 20.0, upper_n: 60.0),
//!         // a conforming cuff's rectification (docs/rectification.md):
//!         // Standoff(cuff: "distal", lower_mm: -1.0, upper_mm: 1.0),
//!         // Reduction(cuff: "distal", side: Posterior, band: Distal, lower_mm: 0.0, upper_mm: 4.0),
//!         // ReliefDepth(cuff: "distal", at: Bone("tibia"), radius_mm: 15.0, lower_mm: 0.0, upper_mm: 4.0),
//!         // WrapFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 4.0),
//!         // EndFlare(cuff: "distal", lower_mm: 0.0, upper_mm: 4.0),
//!     ],
//!     objective: Objective(peak_weight: 1.0, cop_shift_weight: 0.5),
//!     constraints: Constraints(max_peak_pressure_kpa: 45.0),
//!     solver: Auto,                    // Auto | NelderMead | ParticleSwarm(particles: 16)
//!     seed: 1,
//!     max_evals: 200,
//! )
//! ```
//!
//! The library never reads a file: the caller reads the space's text, [`parse`]s it, reads the
//! base scene at [`SpaceFile::base_path`] and hands both texts to [`validate`].
//!
//! **Ranges.** Every number is finite and inside a physical range; the message names the range.
//! The ranges are wide enough for any cuff on a human limb and narrow enough that a typo (a
//! factor 10³ or 10⁶, a sign) is caught here rather than deep in a solve:
//!
//! | value | range | why |
//! |---|---|---|
//! | `ShellRadius` bounds | `(0, 1000]` mm | a thigh is ~80 mm in radius; a 1 m shell is no cuff |
//! | `ConformityOffset` bounds | `[−1000, 1000]` mm | the same scale, either side of conforming |
//! | `WrapAngle` bounds | `(0, 359]` ° | the scene needs a gap in the shell (`< 360°`) |
//! | `Width` bounds | `(0, limb length]` mm | a cuff lies on the limb |
//! | `Axial` bounds | `[0, limb length]` mm; the cuff's sweep (bounds ± half its widest width) clear of every other cuff's | a cuff lies on the limb, and two cuffs cannot share a place |
//! | `EdgeFlare` bounds | `[0, min(W/2, t))` mm | the scene's rule, `W` the narrowest width the space gives the cuff, `t` its shell thickness |
//! | `FoamThickness` bounds | `(0, 200]` mm | orthotic foams are millimetres to centimetres thick |
//! | `StrapTension` bounds | `[0, 2000]` N | ~2.5 body weights; straps are tightened by hand |
//! | `Standoff` bounds | `[−100, 100]` mm | the scene's standoff range |
//! | `Reduction`, `ReliefDepth` bounds | `[−100, 100]` mm, a conforming cuff | the scene's depth range; how deep a design may press is the scene's check (`Invalid`) |
//! | `ReliefDepth.radius_mm` | `(0, 1000]` mm, needed for a new relief | the scene's relief radius range |
//! | `WrapFlare`, `EndFlare` bounds | `[0, 50]` mm, a conforming cuff | the scene's lift range |
//! | `ramp_steps` | `1..=1000` | the shipped scenes use 3–10; each step is a full solve |
//! | `fidelity: Cells` | `1..=200000` per direction | the scene's own `MAX_CELLS_PER_DIRECTION` |
//! | objective weights | `[0, 100]`, not all 0 | keeps a feasible score below [`INFEASIBLE_OFFSET`](crate::objective::INFEASIBLE_OFFSET) |
//! | `max_bone_pressure_kpa` | `[0.001, 1000]` kPa | as the pressure limits |
//! | `max_tissue_strain` | `(0, 1]` | a compressive strain is below 1 |
//! | `min_dti_margin_kpa` | `[0, 32]` kPa | 0: never above the threshold; 32 kPa is its largest value |
//! | `max_area_above_discomfort_pct` | `[0, 100]` % | a share of the cuff |
//! | `max_peak_to_mean` | `[1, 1000]` | a peak is at least its map's mean |
//! | `max_trim_line_pressure_kpa` | `[0, 1000]` kPa | 0: edges that bear nothing |
//! | `pareto_points` | `2..=100` | each point is a whole search |
//! | pressure limits | `[0.001, 1000]` kPa | 20× the pain threshold of the default |
//! | length limits | `[0.001, 1000]` mm | the scale of a limb |
//! | `solver.particles` | `2..=10000` | a swarm needs two particles |
//! | `max_evals` | `1..=10⁷` | bounds the run: at most `max_evals` solves |
//!
//! Why the weight bound: a feasible design has `P ≤ 1000` kPa (the largest peak limit) and a CoP shift `C` below a metre,
//! so `J = w_P P + w_C C ≤ 100 · 1000 + 100 · 1000 = 2·10⁵ < INFEASIBLE_OFFSET = 10⁶`, and
//! feasibility-first ordering holds.
//!
//! A foam thickness profile around the arc is not a parameter: the scene model has one
//! thickness per layer, not per arc position.

mod check;
mod objective;
mod validate;

pub use objective::{MAX_CONSTRAINT_LENGTH_MM, MAX_CONSTRAINT_PRESSURE_KPA, MAX_WEIGHT};
pub use validate::{fnv1a_hex, validate, validate_with_scan};
pub use validate::{
    MAX_CONFORMITY_OFFSET_MM, MAX_EVALS, MAX_FOAM_THICKNESS_MM, MAX_PARTICLES, MAX_RAMP_STEPS,
    MAX_SHELL_RADIUS_MM, MAX_STRAP_TENSION_N,
};

use crate::error::OptimiseError;
use crate::space::SolverChoice;
use cuff_strap::scene::{BandFile, ReliefAtFile, Resolution, SideFile};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Default evaluation budget of an optimisation.
pub const DEFAULT_MAX_EVALS: usize = 200;
/// Default seed of the stochastic parts (particle swarm, Latin hypercube).
pub const DEFAULT_SEED: u64 = 1;

/// A design space as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "DesignSpace")]
pub struct SpaceFile {
    /// The base scene, relative to the space file's folder.
    pub base: String,
    /// Resolution of the search's evaluations (default: the base scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fidelity: Option<Resolution>,
    /// Tension ramp steps of the search's evaluations (default: the base scene's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_steps: Option<usize>,
    /// The varied parameters (at least one).
    pub parameters: Vec<ParameterFile>,
    /// What to minimise (default: the worst peak pressure alone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveFile>,
    /// The limits a design must meet (default: see [`ConstraintsFile`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constraints: Option<ConstraintsFile>,
    /// Which optimiser (default `Auto`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverChoice>,
    /// Seed of the stochastic parts (default [`DEFAULT_SEED`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Evaluation budget of an optimisation (default [`DEFAULT_MAX_EVALS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_evals: Option<usize>,
    /// After the search, solve its best `n` designs again at the base scene's own fidelity and
    /// keep the best there (default none; `1..=1000`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rerank_best: Option<usize>,
    /// The limits a re-ranked design must meet at the base scene's fidelity (default: the
    /// search's `constraints`); needs `rerank_best`. A `deep_tissue_below_base` here is measured
    /// against the base design at the base scene's fidelity.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rerank_constraints: Option<ConstraintsFile>,
}

/// One varied parameter as written in the file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub enum ParameterFile {
    /// Inner radius of curvature of the shell.
    ShellRadius {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Shell radius relative to a conforming shell (see the module docs).
    ConformityOffset {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Wrap angle of the shell round the limb.
    WrapAngle {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (degrees).
        lower_deg: f64,
        /// Upper bound (degrees).
        upper_deg: f64,
    },
    /// Axial width of the cuff.
    Width {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Where the cuff sits along the limb: its mid-plane's `axial_mm` (where the cuff bears).
    Axial {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Radius of the flare rolling the cuff's axial edges away from the limb.
    EdgeFlare {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Thickness of one foam layer (0 = the layer touching the limb).
    FoamThickness {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// The foam layer, 0 = the one touching the limb.
        layer: usize,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Material of one foam layer, from a list of named materials (discrete).
    FoamMaterial {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// The foam layer, 0 = the one touching the limb.
        layer: usize,
        /// Named materials to choose from.
        choices: Vec<String>,
    },
    /// Tension of every strap that closes this cuff.
    StrapTension {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (N).
        lower_n: f64,
        /// Upper bound (N).
        upper_n: f64,
    },
    /// Standoff of the cuff's foam surface from the skin (a conforming shell's
    /// `shape.standoff_mm`, an arc shell's `standoff_mm`).
    Standoff {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Depth of a conforming shell's reduction over a side (and band): the base cuff's own
    /// reduction there, or a new one with the default span and tapers.
    Reduction {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// The side of the limb.
        side: SideFile,
        /// The band (default: the whole width).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        band: Option<BandFile>,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Depth of a conforming shell's relief at a bone or the thinnest tissue: the base cuff's
    /// own relief there, or a new one of `radius_mm`.
    ReliefDepth {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Where the relief is found: `Bone("tibia")` or `ThinnestTissue`.
        at: ReliefAtFile,
        /// Radius of a new relief (needed when the base cuff has none there; else its own).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        radius_mm: Option<f64>,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Lift of a conforming shell's wrap edges (`shape.wrap_flare_mm`).
    WrapFlare {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
    /// Lift of a conforming shell's axial ends (`shape.end_flare_mm`), rolled over the base's
    /// `end_flare_length_mm` (default 15 mm).
    EndFlare {
        /// The cuff, by name in the base scene.
        cuff: String,
        /// Lower bound (mm).
        lower_mm: f64,
        /// Upper bound (mm).
        upper_mm: f64,
    },
}

/// The objective block as written.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Objective")]
pub struct ObjectiveFile {
    /// Weight of the worst peak pressure (per kPa), default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_weight: Option<f64>,
    /// Weight of the worst CoP shift (per mm), default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cop_shift_weight: Option<f64>,
    /// Pareto mode: this many weighted searches from pure peak to pure CoP shift, and the
    /// non-dominated set of everything evaluated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto_points: Option<usize>,
    /// Weight of the worst P95 pressure (per kPa), default 0 (`docs/limits.md`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p95_weight: Option<f64>,
    /// Weight of the largest bone-surface pressure (per kPa), default 0; needs a base scene on
    /// the soft-tissue rung.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bone_pressure_weight: Option<f64>,
    /// Weight of the least uniform cuff's secured peak over its own mean active pressure (per
    /// unit of that ratio), default 0: a flat map on every cuff, not only a low worst peak.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_to_mean_weight: Option<f64>,
    /// Weight of the sum over cuffs of each cuff's secured peak (per kPa), default 0: every
    /// cuff's own peak, where the worst peak sees only the worst cuff and load case.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub secured_peak_sum_weight: Option<f64>,
}

/// The constraints block as written; every limit is optional.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Constraints")]
pub struct ConstraintsFile {
    /// Default [`DEFAULT_MAX_PEAK_PRESSURE_KPA`](crate::objective::DEFAULT_MAX_PEAK_PRESSURE_KPA).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_peak_pressure_kpa: Option<f64>,
    /// Default [`DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA`](crate::objective::DEFAULT_MAX_STRAP_SKIN_PRESSURE_KPA).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_strap_skin_pressure_kpa: Option<f64>,
    /// Default [`DEFAULT_MAX_DISPLACEMENT_MM`](crate::objective::DEFAULT_MAX_DISPLACEMENT_MM).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_displacement_mm: Option<f64>,
    /// Largest distance of the shell's outer face from the limb axis (mm); default no envelope.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_outer_extent_mm: Option<f64>,
    /// Allow a cuff to separate fully under a load case (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allow_separation: Option<bool>,
    /// Allow a cuff to slip under a load case (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub allow_slip: Option<bool>,
    /// Largest bone-surface pressure (kPa); default none. Needs the soft-tissue rung.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_bone_pressure_kpa: Option<f64>,
    /// Largest compressive tissue strain, in (0, 1]; default none (no strain threshold is cited:
    /// the user's choice). Needs the soft-tissue rung.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tissue_strain: Option<f64>,
    /// Least margin of the bone-surface pressure below the deep-tissue-injury threshold at the
    /// base scene's wear time (kPa, ≥ 0); default none. Needs the soft-tissue rung.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_dti_margin_kpa: Option<f64>,
    /// Largest share of a cuff's surface above the discomfort onset, 13.7 kPa (%); default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_area_above_discomfort_pct: Option<f64>,
    /// Largest secured peak of a cuff over its own mean active pressure, in [1, 1000]; default
    /// none (no source: a uniformity the user asks for).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_peak_to_mean: Option<f64>,
    /// No cuff's bone-surface pressure or largest tissue strain above the base design's own
    /// (the skin copy's, for a rectification space), default false. Needs the soft-tissue rung.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deep_tissue_below_base: Option<bool>,
    /// Largest secured pressure on a cuff's trim line (its wrap edges and axial ends, kPa, ≥ 0);
    /// default none (no source: 0 asks for edges that bear nothing, where a bearing edge
    /// concentrates pressure).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_trim_line_pressure_kpa: Option<f64>,
}

impl SpaceFile {
    /// Where the base scene of a space read from `space_path` lies: `base` relative to the
    /// space file's folder.
    pub fn base_path(&self, space_path: &Path) -> PathBuf {
        let dir = space_path.parent().unwrap_or_else(|| Path::new("."));
        dir.join(&self.base)
    }
}

/// Parse RON text into the raw design space (implicit `Some`); `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<SpaceFile, OptimiseError> {
    cuff_strap::scene::parse_ron::<SpaceFile>(text).map_err(|e| {
        let (line, col) = (e.line, e.col);
        let mut message = e.message;
        if message.contains("variant") {
            message = format!(
                "{message}; the parameters are ShellRadius, ConformityOffset, WrapAngle, \
                     Width, Axial, EdgeFlare, FoamThickness, FoamMaterial, StrapTension, Standoff, \
                     Reduction, ReliefDepth, WrapFlare, EndFlare"
            );
        }
        OptimiseError::Parse {
            file: file.to_string(),
            line,
            col,
            message,
        }
    })
}
