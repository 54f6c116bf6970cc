//! The checking toolkit of a design space's validation: errors in the space file's words, and the
//! ranges written into every message.

use crate::error::OptimiseError;

/// The smallest constraint limit (kPa or mm, in the file's unit): the score divides a violation by
/// its limit, and a limit of `1e-308` mm made it infinite.
const MIN_LIMIT: f64 = 1e-3;

/// Pa per kPa: the file's pressure limits become SI here.
pub(crate) const PA_PER_KPA: f64 = 1e3;
/// m per mm: the file's length limits become SI here.
pub(crate) const M_PER_MM: f64 = 1e-3;

/// Builds the errors of one space file.
pub(crate) struct Check<'a> {
    /// The space file's name.
    pub file: &'a str,
}

impl Check<'_> {
    /// An `Invalid` error of `field`.
    pub fn err(
        &self,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> OptimiseError {
        OptimiseError::Invalid {
            file: self.file.to_string(),
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// Finite bounds `lower < upper` of `field` (`field.lower_<unit>`, `field.upper_<unit>`)
    /// inside `range`.
    pub(crate) fn bounds(
        &self,
        field: &str,
        unit: &str,
        (lower, upper): (f64, f64),
        range: Range,
    ) -> Result<(), OptimiseError> {
        let lo_name = format!("{field}.lower_{unit}");
        let hi_name = format!("{field}.upper_{unit}");
        if !lower.is_finite() {
            return Err(self.err(lo_name, lower, "must be a finite number"));
        }
        if !upper.is_finite() {
            return Err(self.err(hi_name, upper, "must be a finite number"));
        }
        if lower > upper {
            return Err(self.err(
                lo_name,
                lower,
                format!("the lower bound exceeds the upper bound ({upper} {unit}): swap them"),
            ));
        }
        if lower == upper {
            return Err(self.err(
                hi_name,
                upper,
                format!(
                    "empty bounds: lower = upper = {upper} {unit}; give a range, or set the value \
                     in the base scene and drop the parameter"
                ),
            ));
        }
        let below = if range.open_min {
            lower <= range.min
        } else {
            lower < range.min
        };
        if below {
            let rel = if range.open_min { ">" } else { "≥" };
            return Err(self.err(
                lo_name,
                lower,
                format!("must be {rel} {} {unit}", range.min),
            ));
        }
        if upper > range.max {
            return Err(self.err(hi_name, upper, format!("must be ≤ {} {unit}", range.max)));
        }
        Ok(())
    }

    /// A finite `value` in `[MIN_LIMIT, max]` (`unit` for the message).
    pub(crate) fn limit(
        &self,
        field: &str,
        value: f64,
        max: f64,
        unit: &str,
    ) -> Result<f64, OptimiseError> {
        if value.is_finite() && (MIN_LIMIT..=max).contains(&value) {
            Ok(value)
        } else {
            Err(self.err(
                field,
                value,
                format!("a limit must be finite and lie in [{MIN_LIMIT}, {max}] {unit}"),
            ))
        }
    }

    /// An integer `value` in `range`.
    pub(crate) fn count(
        &self,
        field: &str,
        value: usize,
        range: std::ops::RangeInclusive<usize>,
    ) -> Result<usize, OptimiseError> {
        if range.contains(&value) {
            Ok(value)
        } else {
            Err(self.err(
                field,
                value,
                format!("must lie in {}..={}", range.start(), range.end()),
            ))
        }
    }
}

/// Where a parameter's bounds may lie: `[min, max]`, or `(min, max]` when `open_min`.
#[derive(Clone, Copy)]
pub(crate) struct Range {
    min: f64,
    max: f64,
    open_min: bool,
}

impl Range {
    pub(crate) const fn open(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            open_min: true,
        }
    }
    pub(crate) const fn closed(min: f64, max: f64) -> Range {
        Range {
            min,
            max,
            open_min: false,
        }
    }
}
