//! The cost of genericity: each limb's own custom cuff, to hold the generic design against.
//!
//! A limb's custom cuff keeps the generic design's width, wrap, facing, foam, strap and load
//! cases and changes one thing: each shell follows that limb (`shape: Conforming(standoff_mm:
//! 0)`, its foam surface the skin), as an orthotist's cast-based shell would.

use cuff_strap::scene::{SceneFile, ShapeFile};

/// The design with every cuff's shell made conforming to whatever limb it is put on.
pub fn custom_design(design: &SceneFile) -> SceneFile {
    let mut d = design.clone();
    for c in &mut d.cuffs {
        c.shell_radius_mm = None;
        c.shape = Some(ShapeFile::conforming(0.0));
    }
    d
}
