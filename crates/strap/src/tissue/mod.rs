//! The strap crate's share of the soft tissue over bone (issue 14): what a cuff's cells see of
//! it, and the soft-tissue rung built from the scene.
//!
//! * [`thickness`]: the tissue thickness under each cell (skin to bone along the cell's
//!   normal) and the peak pressures over bone and elsewhere; re-exported here.
//! * [`rung`]: a cuff's soft-tissue rung, the limb's cross-section at the cuff meshed and
//!   condensed onto the skin under its cell columns.
//!
//! The tissue's material is validated once, into [`crate::scene::SoftTissue`]; the
//! cross-section itself is `cuff-tissue`'s, its contact solve `cuff-foundation`'s
//! (`ladder::soft_tissue`).

pub mod rung;
pub mod thickness;

pub(crate) use thickness::tissue_under_grid;
pub use thickness::{peaks_over_bone, tissue_under_cells, OVER_BONE_M};
