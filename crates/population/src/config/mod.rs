//! Population files: RON text → [`file`](mod@file) structs → a validated [`crate::Population`].
//!
//! ```ron
//! Population(
//!     name: "ANSUR II shanks",
//!     seed: 1,
//!     limbs: 100,
//!     model: Anthropometric(
//!         groups: [Group(name: "male", share: 1.0, girths: [
//!             Girth(axial_mm: 0.0, mean_mm: 229.0, sd_mm: 15.0),
//!             Girth(axial_mm: 285.0, mean_mm: 392.0, sd_mm: 30.0),
//!         ], correlation: [[1.0, 0.6], [0.6, 1.0]])],
//!     ),
//! )
//! ```
//!
//! The library reads no files: a shape model's meshes are named by [`data_files`], read by the
//! caller (relative to the population file) and handed to [`validate()`] as bytes.

pub mod file;
mod validate;

pub use file::{GirthFile, GroupFile, ModeFile, ModelFile, NormalFile, PopulationFile};
pub use validate::{validate, MAX_LIMBS};

use crate::error::PopulationError;

/// Parse RON text into a population file; `file` names the text in errors.
pub fn parse(text: &str, file: &str) -> Result<PopulationFile, PopulationError> {
    cuff_strap::scene::parse_ron::<PopulationFile>(text).map_err(|e| PopulationError::Parse {
        file: file.to_string(),
        line: e.line,
        col: e.col,
        message: e.message,
    })
}

/// The data files a population names (a shape model's meshes), relative to its file, in the
/// order they are written.
pub fn data_files(raw: &PopulationFile) -> Vec<String> {
    match &raw.model {
        ModelFile::Anthropometric { .. } => Vec::new(),
        ModelFile::ShapeModel { mean, modes, .. } => std::iter::once(mean.clone())
            .chain(modes.iter().flat_map(|m| [m.plus.clone(), m.minus.clone()]))
            .collect(),
    }
}
