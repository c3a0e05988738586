//! Typed errors: the parameter, its value and what it must be.

use thiserror::Error;

/// Invalid input to a drag law.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DragError {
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
    /// A gas fraction below the law's range, with the policy "error".
    #[error("gas fraction {eps} is below the validity of {law} (eps >= {min})")]
    BelowValidity {
        /// The law.
        law: &'static str,
        /// Given gas fraction.
        eps: f64,
        /// The law's smallest valid gas fraction.
        min: f64,
    },
    /// A root finder (u_mf, terminal velocity) found no bracket.
    #[error("no solution for {what} below {limit} m/s")]
    NoSolution {
        /// What was solved for.
        what: &'static str,
        /// The largest speed tried (m/s).
        limit: f64,
    },
}

pub(crate) fn positive(name: &'static str, v: f64) -> Result<f64, DragError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(DragError::InvalidParameter {
            name,
            value: v,
            expected: "finite and > 0",
        })
    }
}

pub(crate) fn non_negative(name: &'static str, v: f64) -> Result<f64, DragError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(DragError::InvalidParameter {
            name,
            value: v,
            expected: "finite and >= 0",
        })
    }
}
