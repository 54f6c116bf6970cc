//! `cuff`: facade over the engine's library crates, so the workspace's top-level `tests/` and
//! `benches/` exercise the whole engine through one path.
pub use cuff_fit as fit;
pub use cuff_foundation as foundation;
pub use cuff_geometry as geometry;
pub use cuff_optimise as optimise;
pub use cuff_population as population;
pub use cuff_sensors as sensors;
pub use cuff_strap as strap;
pub use cuff_verify as verify;
