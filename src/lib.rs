//! `cuff`: facade over the engine's library crates, so the workspace's top-level `tests/` and
//! `benches/` exercise the whole engine through one path, and the speed/accuracy bench
//! ([`bench`]) that `cuff bench` and `cargo bench --bench tradeoff` share.
pub mod bench;

pub use cuff_foundation as foundation;
pub use cuff_geometry as geometry;
pub use cuff_optimise as optimise;
pub use cuff_strap as strap;
