//! Typed errors: the parameter, its value and what it must be.

use thiserror::Error;

/// Invalid input to the spray model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SprayError {
    /// A parameter outside its valid range, or not finite.
    #[error("invalid {name} = {value}: must be {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
    /// Arrays that must have one entry per particle differ in length.
    #[error("{name} has {got} entries, expected {expected} (one per particle)")]
    LengthMismatch {
        /// Which array.
        name: &'static str,
        /// Its length.
        got: usize,
        /// The number of particles.
        expected: usize,
    },
}

pub(crate) fn positive(name: &'static str, v: f64) -> Result<f64, SprayError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(SprayError::InvalidParameter {
            name,
            value: v,
            expected: "finite and > 0",
        })
    }
}

pub(crate) fn non_negative(name: &'static str, v: f64) -> Result<f64, SprayError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(SprayError::InvalidParameter {
            name,
            value: v,
            expected: "finite and >= 0",
        })
    }
}
