//! Geometry of the limb and the cuff: surfaces, cell grids, frames and exact geometric queries.
//!
//! This crate knows shapes and nothing of physics: no materials, no forces, no straps' tension.
//! Everything is in SI (metres, radians) in the limb segment frame of DESIGN §2: `z` along the
//! segment axis (proximal), `x` anterior, `y = z × x`.
//!
//! * [`limb`]: the limb surface as a generalised cylinder (circle or ellipse per axial station,
//!   linearly interpolated) and the analytic gap along a ray, with its derivatives.
//! * [`cuff_grid`]: the cell grid on a cuff's foam surface (around the arc × along the axis).
//! * [`pose`]: the small-displacement pose of the limb relative to the exo segment.
//! * [`tangent`]: tangent lines from an anchor point to an elliptical cross-section (strap
//!   routing), with derivatives.

pub mod cuff_grid;
pub mod error;
pub mod limb;
pub mod math;
pub mod pose;
pub mod shell_mesh;
pub mod tangent;

pub use error::GeometryError;
