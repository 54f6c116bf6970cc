//! Scalar type, vector aliases and the named tolerances shared by all of cuff.
//!
//! ## Tolerances
//! A tolerance is a threshold that absorbs floating-point error or decides a degenerate case; it
//! is not a physical constant, a unit conversion or a default setting (those are named where they
//! are used). cuff's lengths are metres and its limbs and cuffs measure centimetres to decimetres,
//! so the absolute tolerances are chosen against that scale:
//!
//! | name | value | unit | guards |
//! |---|---|---|---|
//! | [`LENGTH_EPS`] | 1e-9 | m | a length that counts as zero (degenerate segment, tangency) |
//! | [`TOUCH_M`] | 1e-9 | m | a gap that counts as contact (surfaces "touching") |
//! | [`ANGLE_EPS`] | 1e-9 | rad | an angle that counts as zero (parallel directions, empty arcs) |
//! | [`REL_EPS`] | 1e-12 | 1 | round-off of a few dozen flops, relative to the quantities' scale |
//! | [`REL_TOL`] | 1e-9 | 1 | a relative margin that must outlast an iterative computation's error |
//! | [`WELD_M`] | 1e-6 | m | two scanned-mesh vertices closer than this are one vertex |
//!
//! Why these values: an `f64` carries about 16 significant digits, so at the 0.1 m scale of a
//! limb a length is known to ~1e-17 m after one operation and to ~1e-14 m after a long chain;
//! 1 nm ([`LENGTH_EPS`], [`TOUCH_M`]) is five orders above that and six below the 1 mm that
//! matters to a cuff. [`ANGLE_EPS`] is the same nanometre seen at 1 m. [`REL_EPS`] is about
//! 4500 ulp: above the error of a short closed-form computation, far below any physical change.
//! [`REL_TOL`] leaves three more orders for results of iterations and series. [`WELD_M`] is set
//! by the files a scan comes in, not by `f64`: an STL stores `f32` coordinates (7 digits, ~0.03 µm
//! at 0.25 m) and exporters round, so 1 µm joins the copies of one corner and stays a thousand
//! times below the 1 mm a cuff cares about and the ~1 mm edges of a scanned skin.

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

/// Lengths below this (1 nm, in metres) count as zero when deciding tangency or degeneracy.
pub const LENGTH_EPS: Real = 1e-9;
/// Two surfaces closer than this (1 nm, in metres) touch: a gap `≤ TOUCH_M` is contact.
/// Same size as [`LENGTH_EPS`], different question (contact, not degeneracy).
pub const TOUCH_M: Real = 1e-9;
/// Angles below this (1 nrad, in radians) count as zero: the [`LENGTH_EPS`] of a 1 m lever.
pub const ANGLE_EPS: Real = 1e-9;
/// Relative tolerance for round-off in closed-form geometric tests (dimensionless): `x` and
/// `y` are equal when `|x − y| ≤ REL_EPS · scale`, and `x > 1 + REL_EPS` is "surely above 1".
pub const REL_EPS: Real = 1e-12;
/// Relative tolerance for results of iterations or series (dimensionless), and the margin
/// that keeps a value "just inside" a bound: `r (1 − REL_TOL)`.
pub const REL_TOL: Real = 1e-9;

/// Two vertices of a scanned mesh closer than this (1 µm, in metres) are welded into one.
pub const WELD_M: Real = 1e-6;

/// Rotate a 2-vector by +90° (the `J` of the derivations: `J (x, y) = (−y, x)`).
#[inline]
pub(crate) fn perp(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}
