//! Typed errors: the parameter, file or line, and what is wrong.

use thiserror::Error;

/// Invalid wall input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WallError {
    /// A dimension or direction outside its valid range.
    #[error("invalid {name} = {value}: must be {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// The valid range, in words.
        expected: &'static str,
    },
    /// A malformed STL file.
    #[error("STL {file}: {message} (at {location})")]
    Stl {
        /// The file (or "<memory>").
        file: String,
        /// Line (ASCII) or byte offset (binary), in words.
        location: String,
        /// What is wrong.
        message: String,
    },
    /// A mesh that cannot be used as asked.
    #[error("mesh {name}: {message}")]
    Mesh {
        /// The mesh's name (its file, or what the caller called it).
        name: String,
        /// What is wrong.
        message: String,
    },
}

pub(crate) fn positive(name: &'static str, v: f64) -> Result<f64, WallError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(WallError::InvalidParameter {
            name,
            value: v,
            expected: "finite and > 0",
        })
    }
}

pub(crate) fn non_negative(name: &'static str, v: f64) -> Result<f64, WallError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(WallError::InvalidParameter {
            name,
            value: v,
            expected: "finite and >= 0",
        })
    }
}

pub(crate) fn unit(
    name: &'static str,
    v: nalgebra::Vector3<f64>,
) -> Result<nalgebra::Vector3<f64>, WallError> {
    let n = v.norm();
    if n.is_finite() && n > 0.0 {
        Ok(v / n)
    } else {
        Err(WallError::InvalidParameter {
            name,
            value: n,
            expected: "a direction of non-zero, finite length",
        })
    }
}
