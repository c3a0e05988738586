//! Typed errors for invalid contact parameters.

use thiserror::Error;

/// An invalid parameter given to a contact law, naming the parameter, the
/// value and the range it must lie in.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContactError {
    /// A parameter outside its valid range (or not finite).
    #[error("invalid {name} = {value}: must be {expected}")]
    InvalidParameter {
        /// Name of the parameter as the API (and scene files) spell it.
        name: &'static str,
        /// The value that was given.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
    /// The damping mapping found no damping coefficient for the requested
    /// restitution (only possible for restitution outside the solvable range).
    #[error("no damping coefficient gives restitution {restitution} with the no-attraction clamp")]
    NoDampingForRestitution {
        /// The requested coefficient of restitution.
        restitution: f64,
    },
}

/// Check that `value` is finite and `ok` (its range), or refuse it by
/// `name` with the range `expected` in words.
pub(crate) fn checked(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, ContactError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(ContactError::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}

/// Check `value > 0` and finite.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ContactError::InvalidParameter {
            name,
            value,
            expected: "finite and > 0",
        })
    }
}

/// Check `value >= 0` and finite.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ContactError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ContactError::InvalidParameter {
            name,
            value,
            expected: "finite and >= 0",
        })
    }
}
