//! The soft tissue of a limb between its skin and its bones, as finite elements of the limb's
//! cross-section (issue 14). Placeholder while the crate is written.
