//! Errors: a parameter outside its range, named.

/// A refused input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PbeError {
    /// A parameter outside its valid range.
    #[error("invalid {name} = {value}: must be {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
}

pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, PbeError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(PbeError::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}
