//! Small-displacement pose of the limb relative to the exo segment.
//!
//! The limb is displaced by the field `u(x) = t + θ × x` (translation `t`, small rotation vector
//! `θ` about the segment origin). To first order, the limb seen from the cuff is the same as the
//! cuff seen from an undisplaced limb and displaced by `−u`; cuff points therefore map into the
//! limb frame as
//!
//! ```text
//! p_limb = p − t − θ × p,      n_limb = n − θ × n
//! ```
//!
//! which is *linear* in `q = [t, θ]`, so every Jacobian below is exact for this kinematic model
//! (the small-rotation approximation is the model, not a numerical error). Rotations of a few
//! milliradians are what securing-in and gait loads produce.

use crate::math::{Vec3, Vec6};

/// Names of the six generalised coordinates, in order.
pub const DOF_NAMES: [&str; 6] = ["x", "y", "z", "tilt_x", "tilt_y", "twist_z"];

/// The limb pose `q = [t_x, t_y, t_z, θ_x, θ_y, θ_z]` (metres, radians).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// `[t_x, t_y, t_z, θ_x, θ_y, θ_z]` (m, rad).
    pub q: Vec6,
}

impl Pose {
    /// A pure translation `t` (m), no rotation.
    pub fn from_translation(t: Vec3) -> Self {
        Pose {
            q: Vec6::new(t.x, t.y, t.z, 0.0, 0.0, 0.0),
        }
    }
    /// The translation `t` (m).
    #[inline]
    pub fn translation(&self) -> Vec3 {
        // constant indices < 6 into a Vec6: in bounds by the type
        Vec3::new(self.q[0], self.q[1], self.q[2])
    }
    /// The small rotation vector `θ` (rad).
    #[inline]
    pub fn rotation(&self) -> Vec3 {
        // constant indices < 6 into a Vec6: in bounds by the type
        Vec3::new(self.q[3], self.q[4], self.q[5])
    }
    /// A cuff point in the limb frame: `p − t − θ × p`.
    #[inline]
    pub fn point_to_limb(&self, p: &Vec3) -> Vec3 {
        p - self.translation() - self.rotation().cross(p)
    }
    /// A cuff direction in the limb frame: `n − θ × n`.
    #[inline]
    pub fn dir_to_limb(&self, n: &Vec3) -> Vec3 {
        n - self.rotation().cross(n)
    }
    /// Displacement of the limb material point at `x`: `u(x) = t + θ × x`.
    pub fn displacement_at(&self, x: &Vec3) -> Vec3 {
        self.translation() + self.rotation().cross(x)
    }
}

/// The generalised-force direction of a force `f` applied at point `p`: `[f, p × f]`.
/// Its dot product with a pose increment `Δq` is the work `f · u(p)`.
#[inline]
pub fn wrench(p: &Vec3, f: &Vec3) -> Vec6 {
    let m = p.cross(f);
    Vec6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// Chain rule through the pose: given `∂g/∂p_limb` and `∂g/∂n_limb` of a scalar `g` evaluated at
/// the mapped cuff point `p` with direction `n`, return `∂g/∂q` (6-vector).
///
/// From `∂p_limb/∂t = −I`, `∂p_limb/∂θ = [p]×`, `∂n_limb/∂θ = [n]×`:
/// `∂g/∂t = −g_p`, `∂g/∂θ = g_p × p + g_n × n`.
#[inline]
pub fn chain_to_pose(p: &Vec3, n: &Vec3, g_p: &Vec3, g_n: &Vec3) -> Vec6 {
    let r = g_p.cross(p) + g_n.cross(n);
    Vec6::new(-g_p.x, -g_p.y, -g_p.z, r.x, r.y, r.z)
}
