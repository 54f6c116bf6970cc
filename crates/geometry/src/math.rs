//! Scalar type, vector aliases and named tolerances shared by all of cuff.

/// The floating-point type of the engine.
pub type Real = f64;
/// A 3-vector in a frame named by the variable (`p_cuff`, `n_limb`, ...).
pub type Vec3 = nalgebra::Vector3<Real>;
/// A 2-vector in a cross-section plane.
pub type Vec2 = nalgebra::Vector2<Real>;
/// Generalised coordinates / forces of a rigid body: `[x, y, z, θx, θy, θz]`.
pub type Vec6 = nalgebra::Vector6<Real>;
/// A 6×6 matrix over generalised coordinates.
pub type Mat6 = nalgebra::Matrix6<Real>;

/// Lengths below this (1 nm) count as zero when deciding tangency or degeneracy.
pub const LENGTH_EPS: Real = 1e-9;
/// Relative tolerance used for geometric degeneracy tests (dimensionless).
pub const REL_EPS: Real = 1e-12;

/// Rotate a 2-vector by +90° (the `J` of the derivations: `J (x, y) = (−y, x)`).
#[inline]
pub fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}
