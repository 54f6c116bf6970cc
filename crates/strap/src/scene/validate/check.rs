//! The checking toolkit of the stages: an error in the scene's words, and the physical ranges
//! (the table in [`super`]'s docs) with the range written into every message.

use crate::error::SceneError;

/// A physical range of one kind of number, in the file's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bound {
    /// Lower end.
    pub(crate) lo: f64,
    /// Upper end.
    pub(crate) hi: f64,
    /// Whether `lo` itself is excluded.
    pub(crate) lo_open: bool,
    /// Whether `hi` itself is excluded.
    pub(crate) hi_open: bool,
    /// The file's unit, as written after the range (`mm`, `kPa`, `N`, `degrees`, or empty).
    pub(crate) unit: &'static str,
}

impl Bound {
    /// `[lo, hi]`.
    pub(crate) const fn closed(lo: f64, hi: f64, unit: &'static str) -> Bound {
        Bound {
            lo,
            hi,
            lo_open: false,
            hi_open: false,
            unit,
        }
    }
    /// `(0, hi]`: a strictly positive quantity.
    pub(crate) const fn positive(hi: f64, unit: &'static str) -> Bound {
        Bound {
            lo: 0.0,
            hi,
            lo_open: true,
            hi_open: false,
            unit,
        }
    }
    /// `[lo, hi)`.
    pub(crate) const fn right_open(lo: f64, hi: f64, unit: &'static str) -> Bound {
        Bound {
            lo,
            hi,
            lo_open: false,
            hi_open: true,
            unit,
        }
    }
    /// `(lo, hi)`.
    pub(crate) const fn open(lo: f64, hi: f64, unit: &'static str) -> Bound {
        Bound {
            lo,
            hi,
            lo_open: true,
            hi_open: true,
            unit,
        }
    }
    /// Whether `v` is finite and inside.
    pub(crate) fn contains(&self, v: f64) -> bool {
        let above = if self.lo_open {
            v > self.lo
        } else {
            v >= self.lo
        };
        let below = if self.hi_open {
            v < self.hi
        } else {
            v <= self.hi
        };
        v.is_finite() && above && below
    }
    /// The range as written in messages: `(0, 500] mm`.
    pub(crate) fn describe(&self) -> String {
        let open = if self.lo_open { '(' } else { '[' };
        let close = if self.hi_open { ')' } else { ']' };
        let text = format!("{open}{}, {}{close}", number(self.lo), number(self.hi));
        if self.unit.is_empty() {
            text
        } else {
            format!("{text} {}", self.unit)
        }
    }
}

/// A number for a message: plain for everyday magnitudes, `1e8` for large or tiny ones (a
/// bound's end, or a value far outside it).
fn number(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e5).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The validation context: the file named in every error.
pub(crate) struct Check<'a> {
    /// The scene's file name, as given to [`super::validate()`].
    pub(crate) file: &'a str,
}

impl Check<'_> {
    /// An [`SceneError::Invalid`] for `field = value`, saying what was expected.
    pub(crate) fn err(
        &self,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid {
            file: self.file.to_string(),
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// `v` itself when it lies in `bound`; otherwise an error saying `what` is expected and the
    /// range (appended unless `what` already gives it).
    pub(crate) fn bounded(
        &self,
        field: impl Into<String>,
        v: f64,
        bound: &Bound,
        what: &str,
    ) -> Result<f64, SceneError> {
        if bound.contains(v) {
            return Ok(v);
        }
        let range = bound.describe();
        let expected = if what.contains(&range) {
            what.to_string()
        } else {
            format!("{what}; the range is {range}")
        };
        Err(self.err(field, number(v), expected))
    }

    /// A strictly positive length in mm within `bound`, in metres.
    pub(crate) fn length_mm(
        &self,
        field: impl Into<String>,
        v: f64,
        bound: &Bound,
    ) -> Result<f64, SceneError> {
        Ok(self.bounded(field, v, bound, "must be a positive length in mm (> 0)")? * 1e-3)
    }

    /// A finite point `(x, y, z)` (file units) whose coordinates each lie in `bound`.
    pub(crate) fn point(
        &self,
        field: impl Into<String>,
        (x, y, z): (f64, f64, f64),
        bound: &Bound,
        what: &str,
    ) -> Result<cuff_geometry::math::Vec3, SceneError> {
        if [x, y, z].iter().all(|&c| bound.contains(c)) {
            return Ok(cuff_geometry::math::Vec3::new(x, y, z));
        }
        let range = bound.describe();
        Err(self.err(
            field,
            format!("({x}, {y}, {z})"),
            format!("{what}; each coordinate in {range}"),
        ))
    }
}

/// A section's semi-axes (m) from exactly one of `radius_mm` (a circle) or `semi_axes_mm`, each
/// in the limb-radius range; `f` names the section. Shared by the skin and the bones.
pub(crate) fn section_axes(
    ck: &Check<'_>,
    f: &str,
    (radius_mm, semi_axes_mm): (Option<f64>, Option<(f64, f64)>),
    range: &Bound,
) -> Result<(f64, f64), SceneError> {
    match (radius_mm, semi_axes_mm) {
        (Some(r), None) => {
            let r = ck.length_mm(format!("{f}.radius_mm"), r, range)?;
            Ok((r, r))
        }
        (None, Some((a, b))) => Ok((
            ck.length_mm(format!("{f}.semi_axes_mm.0"), a, range)?,
            ck.length_mm(format!("{f}.semi_axes_mm.1"), b, range)?,
        )),
        _ => Err(ck.err(
            f,
            "(radius)",
            "give exactly one of `radius_mm` or `semi_axes_mm: (x, y)`",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_include_and_exclude_their_ends_as_written() {
        let b = Bound::positive(500.0, "mm");
        assert!(b.contains(500.0) && b.contains(1e-300));
        assert!(!b.contains(0.0) && !b.contains(500.000_001) && !b.contains(f64::NAN));
        assert_eq!(b.describe(), "(0, 500] mm");
        let o = Bound::open(0.0, 360.0, "degrees");
        assert!(!o.contains(360.0) && o.contains(359.9));
        assert_eq!(
            Bound::closed(1e-2, 1e8, "kPa").describe(),
            "[0.01, 1e8] kPa"
        );
        assert!(!Bound::closed(-1.0, 1.0, "").contains(f64::INFINITY));
    }

    #[test]
    fn a_message_gives_the_range_once() {
        let ck = Check { file: "f.ron" };
        let b = Bound::open(0.0, 360.0, "degrees");
        let e = ck.bounded("w", 400.0, &b, "must lie in (0, 360) degrees");
        assert_eq!(
            e.expect_err("outside").to_string(),
            "f.ron: w = 400: must lie in (0, 360) degrees"
        );
        let e = ck
            .length_mm("r", 1e308, &Bound::positive(500.0, "mm"))
            .expect_err("outside")
            .to_string();
        assert!(e.starts_with("f.ron: r = 1e308: "), "{e}");
        assert!(e.ends_with("must be a positive length in mm (> 0); the range is (0, 500] mm"));
    }
}
