//! Typed errors: the parameter, its value and the valid range.

use thiserror::Error;

/// Invalid input to a psychrometric, property or film function.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PsychroError {
    /// A value outside the range where the function is valid.
    #[error("{name} = {value} is outside the valid range [{min}, {max}]")]
    OutOfRange {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
}

/// Check `min <= value <= max` (NaN fails).
pub(crate) fn in_range(
    name: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, PsychroError> {
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(PsychroError::OutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}

/// Check `value >= 0` and finite.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, PsychroError> {
    in_range(name, value, 0.0, f64::MAX)
}

/// Check `value > 0` and finite.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, PsychroError> {
    in_range(name, value, f64::MIN_POSITIVE, f64::MAX)
}
