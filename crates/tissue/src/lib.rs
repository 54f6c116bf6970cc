//! The soft tissue of a limb between its skin and its bones, as finite elements of the limb's
//! cross-section, Fourier-transformed along the axis and condensed onto the skin (issue 14).
//!
//! A stretch of limb under a cuff is prismatic: its cross-section (skin outline, bone outlines)
//! does not change along the axis `z`. A displacement `∝ cos kz` then separates into one 2-D
//! problem per axial wavenumber `k`, three displacement amplitudes per node
//! ([`element`]). The tissue is bonded to rigid bones (held fixed) and loaded by normal
//! pressure on the skin; [`skin`] condenses each `K(k)⁻¹` onto the skin's nodes under the
//! cuffs, the surface compliance the contact rung applies by FFT along the axis.
//!
//! * [`material`]: the material `(E, ν)` and its moduli (the workspace's one material type).
//! * [`outline`]: closed curves (circle, ellipse, polar radii) for skin and bones.
//! * [`mesh`]: the P2 triangle mesh between them (`spade`: constrained Delaunay, Ruppert).
//! * [`element`]: the P2 element of one mode, mean dilatation against locking.
//! * [`section`]: assembly and sparse Cholesky (`faer`) per wavenumber.
//! * [`skin`]: hats on the skin, the condensed compliance `H(k)`.
//! * [`field`]: the pressure on the bone and the largest compressive strain, with places.
//! * [`cells`]: `H(k)` moved onto a cuff's cell columns, interpolated in `k`.
//!
//! SI throughout (m, Pa, N/m); this crate reads no files and prints nothing.

#![warn(missing_docs)]

pub mod cells;
pub mod element;
pub mod error;
pub mod field;
pub mod material;
pub mod mesh;
pub mod outline;
pub mod section;
pub mod skin;

pub use cells::{
    midpoint_intervals, transfer, wavenumber_samples, wavenumber_samples_on_bins, CellCompliance,
    SkinCell,
};
pub use error::{FactorFault, MeshProblem, OutlineProblem, TissueError};
pub use field::{DeepTissue, MidPlaneField};
pub use material::Material;
pub use mesh::{Mesh, MeshSettings};
pub use outline::Outline;
pub use section::{Factorised, TissueSection};
pub use skin::{SkinCompliance, SkinHats};
